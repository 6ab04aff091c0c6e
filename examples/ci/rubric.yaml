# A team's rubric: what their CI grades on every push (mailsim grade . --rubric rubric.yaml).
# Ten episodes a test keep a push's check to a few minutes; the claims they can make are in docs/grading.md.
seed: 301
episodes: 10
tests:
  - name: demo
    map: galbraith
    targets: [7, 9, 0]
    start: between
    max_time: 600
    weight: 2
    criteria:
      success: 0.9
      wrong_deliveries: 0
  - name: three random offices
    map: galbraith
    targets: random:3
    start: between
    max_time: 600
    criteria:
      success: 0.8
      median_time: 400
