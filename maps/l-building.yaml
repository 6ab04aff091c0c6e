# An L-shaped building: a loop of six corners, one of them concave, with 16 offices in 5 colours and the
# doors on the outside.
#
# Made by `mailsim maps new --offices 16 --colours 5 --size 7 7 --shape L --doors outside --seed 4`, then
# named and described here. The generator's spacing rule (docs/maps.md) sizes it for the seed report's
# constants unchanged: office centres 1.1 to 1.5 m apart along a side, each at least 0.7 m from a curve,
# 0.5 m corner radii (maps check finds no phantom office).
#
# What it exercises that the Galbraith maps do not: a concave corner at [3.5, 3.5], where the robot turns
# right while following the line; the doors outside the loop, so a delivery turns the robot right, away
# from the loop's inside (negative angular velocity); a fifth colour (red, [220, 40, 40]); and a lap of
# 16 offices, about 315 s (267 s of driving and 3 s standing at each office), so sim.max_time is raised to
# three laps. No colour comes three times in a row, and any two offices in a row have colours no other two
# have, so the report's Bayes filter localizes after a few offices from any start.
name: l-building
description: L-shaped building, 16 offices in 5 colours, a concave corner, doors outside
resolution: 0.005
floor: [255, 255, 255]

palette:                     # the first colours of the generator's palette, the report's four first
  green: [72, 255, 72]
  orange: [255, 174, 0]
  purple: [145, 145, 255]
  yellow: [255, 255, 0]
  red: [220, 40, 40]

line:
  colour: [0, 0, 0]
  width: 0.03                # 12.5% of the camera's 0.24 m view: the line reads (223, 223, 223)
  corner_radius: 0.5
  path: [[0, 0], [7, 0], [7, 3.5], [3.5, 3.5], [3.5, 7], [0, 7], [0, 0]]

office_size: {length: 0.5, width: 0.4}
doors: outside

offices:
  - {colour: orange, at: [1.25, 0]}         # 0
  - {colour: green,  at: [2.75, 0]}         # 1
  - {colour: yellow, at: [4.25, 0]}         # 2
  - {colour: green,  at: [5.75, 0]}         # 3
  - {colour: red,    at: [7, 1.2]}          # 4
  - {colour: orange, at: [7, 2.3]}          # 5
  - {colour: red,    at: [5.8, 3.5]}        # 6
  - {colour: green,  at: [4.7, 3.5]}        # 7
  - {colour: purple, at: [3.5, 4.7]}        # 8
  - {colour: red,    at: [3.5, 5.8]}        # 9
  - {colour: purple, at: [2.3, 7]}          # 10
  - {colour: yellow, at: [1.2, 7]}          # 11
  - {colour: yellow, at: [0, 5.75]}         # 12
  - {colour: orange, at: [0, 4.25]}         # 13
  - {colour: purple, at: [0, 2.75]}         # 14
  - {colour: purple, at: [0, 1.25]}         # 15

defaults:
  start: {at: 0.5}           # between office 0 and office 1
  sim: {max_time: 1000}       # three laps: the default 900 s is less
