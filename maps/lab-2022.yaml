# A lab loop with the tile colours of the course's later real-robot starter code (2022).
#
# The starter's colour_codes, which its comments ask each team to calibrate on their own robot:
#   red [167, 146, 158], green [163, 184, 100], blue [173, 166, 171], yellow [167, 170, 117],
#   line [150, 150, 150]
# and the 2020 starter's colour order, colour_map = [3, 0, 1, 2, 2, 0, 1, 2, 3, 0, 1], here over red,
# green, blue, yellow. The layout is this map's own: a 5.7 x 3.5 m rectangle, a lab room rather than a
# corridor, its offices spaced by the generator's rule (docs/maps.md): at least 1.1 m apart along a side,
# at least 0.7 m from a curve, 0.5 m corner radii. Office k is the starter's cell k + 2.
#
# What the report's perception does on these colours:
# - Its detector (an office when any channel is at or below 210) sees every tile: their darkest channels
#   are 146, 100, 166 and 117. It fires a little later than on the report's saturated colours (the view
#   must be a quarter on a blue tile before its mean reaches 210, against a twentieth for orange): 2 cm.
# - Its classifier (the nearest code in RGB) has little room: green and yellow are 22 RGB units apart,
#   red and blue 25, red and yellow 47; the report's closest pair, orange and yellow, is 81 apart. With
#   mailsim's default noise (2 units per frame) every colour is still measured right and the seed
#   controller delivers from every start, as the tests check. Light that changes from visit to visit
#   (camera.patch_noise, sigma per channel) is another matter: at 10, 20 and 30 the classifier names a
#   tile right 88%, 66% and 54% of the time (galbraith's codes: 100%, 99%, 96%), and of 30 episodes
#   delivering to 7 9 0 from random starts 100%, 90% and 57% succeed, a third of them at 30 delivering
#   at a wrong office (galbraith: all succeed at every level). Measured with
#   mailsim sweep --map lab-2022 --deliver 7 9 0 --episodes 30 --seed 1 --vary camera.patch_noise=0,10,20,30
# - The line: the starter's fifth code says that lab's camera read its line as about [150, 150, 150].
#   To the report's detector that is an office everywhere (150 <= 210), and no threshold separates the
#   line from the tiles, since blue's darkest channel, 166, is lighter than the line. So this map keeps
#   mailsim's white floor and black line, which read (223, 223, 223) as in galbraith.yaml. To see the
#   real floor instead, set floor: [171, 171, 171], where the line reads about 150: maps check then warns
#   along the whole line, and the seed controller "detects an office" at once and every 13 s after,
#   wherever it is, measures the bare line as red (the code nearest grey 150), drives straight for 9 s
#   after each such stop and so leaves the loop at a corner (outcome left_map), as a test checks.
name: lab-2022
description: 5.7 x 3.5 m lab room with the 2022 real-robot starter code's close tile colours
resolution: 0.005            # metres per pixel of the rasterised floor
floor: [255, 255, 255]       # white, so that the line reads (223, 223, 223); see above

palette:                     # the starter's colour_codes, in its index order, without the line
  red: [167, 146, 158]
  green: [163, 184, 100]
  blue: [173, 166, 171]
  yellow: [167, 170, 117]

line:
  colour: [0, 0, 0]
  width: 0.03                # 12.5% of the camera's 0.24 m view
  corner_radius: 0.5
  path: [[0, 0], [5.7, 0], [5.7, 3.5], [0, 3.5], [0, 0]]

office_size: {length: 0.5, width: 0.4}
doors: inside

offices:                     # colour_map: 3 0 1 2 2 0 1 2 3 0 1
  - {colour: yellow, at: [1.2, 0]}    # 0
  - {colour: red,    at: [2.3, 0]}    # 1
  - {colour: green,  at: [3.4, 0]}    # 2
  - {colour: blue,   at: [4.5, 0]}    # 3
  - {colour: blue,   at: [5.7, 1.2]}  # 4
  - {colour: red,    at: [5.7, 2.3]}  # 5
  - {colour: green,  at: [4.5, 3.5]}  # 6
  - {colour: blue,   at: [2.85, 3.5]} # 7
  - {colour: yellow, at: [1.2, 3.5]}  # 8
  - {colour: red,    at: [0, 2.3]}    # 9
  - {colour: green,  at: [0, 1.2]}    # 10

defaults:
  start: {at: 0.5}           # between office 0 and office 1
