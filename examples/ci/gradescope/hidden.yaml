# Tests students do not see before grades are published: a loop they have not driven.
tests:
  - name: another building
    map: lab-2022
    targets: random:2
    start: between
    max_time: 600
    episodes: 10
    weight: 2
    criteria:
      success: {at_least: 0.5, rule: plausible}
