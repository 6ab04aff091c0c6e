# A team's GitHub Actions workflow: grade the node on every push and pull request, show the grade in the run's
# summary, report each criterion as a JUnit test, and keep the failing episodes: their recordings (ROS 2 bags, for
# Foxglove), the episodes' table and the reports.
# Copy it to .github/workflows/grade.yml and rubric.yaml to the repository's root; "mailsim grade ." grades the
# repository's own launch file, package, node file or controller (docs/grading.md says which it picks).
name: grade
on: [push, pull_request]
jobs:
  grade:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.12"
      - name: Install mailsim
        # (or the course's copy: "mailsim[record] @ git+https://github.com/COURSE/mailsim")
        run: python -m pip install "mailsim[record]"
      - name: Grade
        run: >-
          mailsim grade . --rubric rubric.yaml --junit grade.xml --summary "$GITHUB_STEP_SUMMARY"
          --out grades.csv --record-failures failures
      - name: Keep the failing episodes
        if: failure()
        uses: actions/upload-artifact@v4
        with:
          name: failing-episodes
          path: |
            grade.xml
            grades.csv
            grades.episodes.csv
            failures/
