# The course's rubric, which students see (and can run themselves: mailsim grade . --rubric rubric.yaml).
# The grader's seeds are its own (seeds.txt), so the episodes graded are not the ones students ran.
seed: 2026
episodes: 20
tests:
  - name: demo
    map: galbraith
    targets: [7, 9, 0]
    start: between
    max_time: 600
    weight: 4
    criteria:
      success: 0.9
      wrong_deliveries: 1
  - name: three random offices
    map: galbraith
    targets: random:3
    start: between
    max_time: 600
    weight: 4
    criteria:
      success: {at_least: 0.8, rule: plausible}
      median_time: 400
