# GitHub Classroom autograding: one command-grader step per rubric test, each worth the test's weight, and the
# reporter that hands the points to Classroom. Copy it to the assignment's template as
# .github/workflows/classroom.yml, with rubric.yaml at the repository's root.
name: Autograding Tests
"on": [push, repository_dispatch]
permissions:
  checks: write
  actions: read
  contents: read
jobs:
  run-autograding-tests:
    runs-on: ubuntu-latest
    if: github.actor != 'github-classroom[bot]'
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.12"
      - name: demo
        id: demo
        uses: classroom-resources/autograding-command-grader@v1
        with:
          test-name: demo
          setup-command: python -m pip install "${MAILSIM_PACKAGE:-mailsim}"
          command: mailsim grade . --rubric rubric.yaml --test demo
          timeout: 15
          max-score: 2
      - name: three random offices
        id: three-random-offices
        uses: classroom-resources/autograding-command-grader@v1
        with:
          test-name: three random offices
          setup-command: ""
          command: mailsim grade . --rubric rubric.yaml --test "three random offices"
          timeout: 15
          max-score: 1
      - name: Autograding Reporter
        uses: classroom-resources/autograding-grading-reporter@v1
        env:
          DEMO_RESULTS: "${{steps.demo.outputs.result}}"
          THREE-RANDOM-OFFICES_RESULTS: "${{steps.three-random-offices.outputs.result}}"
        with:
          runners: demo,three-random-offices
