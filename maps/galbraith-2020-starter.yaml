# The Galbraith loop with the colours of the course's 2020 final-project starter code.
#
# The same building, line and office positions as galbraith.yaml (see its comment for how they were
# sized), but the offices carry the starter code's colour order and codes instead of the report's:
#   color_maps  = [3, 0, 1, 2, 2, 0, 1, 2, 3, 0, 1]
#   color_codes = green [72, 255, 72], orange [255, 144, 0], purple [145, 145, 255], yellow [255, 255, 0]
# (the starter's comment line reads "0: Green, 1: Purple, 2: Orange", but its color_codes list, which is
# what a node's classifier indexes, has orange at 1 and purple at 2; this map follows color_codes). A team
# whose node kept the starter's map can run it here unchanged: office k is the starter's cell k + 2.
#
# The starter's fifth code, the line at [133, 133, 133], is not an office colour and is not in the palette.
# mailsim's line reads (223, 223, 223) here, as in galbraith.yaml, where the report's detector wants it:
# above its 210 office threshold.
#
# On these colours the report's controller works unchanged: the darkest channel of every code is at most
# 145 (well under 210), the two closest codes (orange and yellow) are 111 RGB units apart, and the colour
# order tells every office from the others after four offices in a row, as the report's does. Offices 3
# and 4 are both purple: at the second, a robot that knew where it was believes 0.948 that it is there
# (5% goes to "it stayed at office 3"), still above the 0.92 it delivers at.
name: galbraith-2020-starter
description: Galbraith loop with the 2020 starter code's colour order and codes (orange 255, 144, 0)
resolution: 0.005            # metres per pixel of the rasterised floor
floor: [255, 255, 255]

palette:                     # the starter's color_codes, in its index order
  green: [72, 255, 72]
  orange: [255, 144, 0]
  purple: [145, 145, 255]
  yellow: [255, 255, 0]

line:
  colour: [0, 0, 0]
  width: 0.03                # 12.5% of the camera's 0.24 m view: the line reads (223, 223, 223)
  corner_radius: 0.5
  path: [[0, 0], [4.6, 0], [4.6, 4.6], [0, 4.6], [0, 0]]

office_size: {length: 0.5, width: 0.4}
doors: inside

offices:                     # color_maps: 3 0 1 2 2 0 1 2 3 0 1
  - {colour: yellow, at: [1.2, 0]}    # 0  bottom left (the starter's cell 2)
  - {colour: green,  at: [3.4, 0]}    # 1  bottom right
  - {colour: orange, at: [4.6, 1.2]}  # 2
  - {colour: purple, at: [4.6, 2.3]}  # 3
  - {colour: purple, at: [4.6, 3.4]}  # 4
  - {colour: green,  at: [3.4, 4.6]}  # 5
  - {colour: orange, at: [2.3, 4.6]}  # 6
  - {colour: purple, at: [1.2, 4.6]}  # 7
  - {colour: yellow, at: [0, 3.4]}    # 8
  - {colour: green,  at: [0, 2.3]}    # 9
  - {colour: orange, at: [0, 1.2]}    # 10 (the starter's cell 12)

defaults:
  start: {at: 0.5}           # bottom middle, just after office 0
