# The mail loop of the Galbraith Building, after Figure 1 of the ROB301 final project report.
#
# A square black line, 4.6 m a side, run counter-clockwise, with 11 office patches across it and the doors
# on the inside of the loop. Offices are listed in travel order; their colours are the report's
# color_maps [3, 1, 0, 3, 1, 2, 0, 2, 1, 0, 3] and the palette is its color_codes (Appendix A).
# Office 0 is the bottom-left yellow office and office 1 the bottom-right orange one; the robot starts
# at the bottom middle between them, heading counter-clockwise (Appendix B, note 3).
#
# The sizes make the report's timing constants work unchanged at 0.10 m/s. Around a corner offices are
# 2.4 m apart, which gives the 24.5 s between detections that the report's log shows. Along a side they
# are 1.1 m apart: the log's 13.1 s gaps say the report's robot met each next office just as its 13 s
# detection interval ended; 1.1 m (14 s) leaves a second of slack, so a robot that detected one office
# late does not stay locked onto late detections for the rest of the side. Each patch is 0.5 m long:
# long enough to roll 0.3 m into it and measure, short enough to be left well before the 9 s straight
# drive ends. The 0.5 m corner radius keeps the line's grey reading well above the 210 office threshold
# while the robot follows the curve (0.2 m still does; at 0.15 m a corner reads 209, a phantom office).
name: galbraith
description: ROB301 mail-delivery loop, Galbraith Building (seed report, Figure 1)
resolution: 0.005            # metres per pixel of the rasterised floor
floor: [255, 255, 255]

palette:                     # the colours offices are classified into, in the report's index order
  green: [72, 255, 72]
  orange: [255, 174, 0]
  purple: [145, 145, 255]
  yellow: [255, 255, 0]

line:
  colour: [0, 0, 0]
  width: 0.03                # 12.5% of the camera's 0.24 m view: the line reads (223, 223, 223)
  corner_radius: 0.5
  path: [[0, 0], [4.6, 0], [4.6, 4.6], [0, 4.6], [0, 0]]

office_size: {length: 0.5, width: 0.4}
doors: inside

offices:
  - {colour: yellow, at: [1.2, 0]}    # 0  bottom left
  - {colour: orange, at: [3.4, 0]}    # 1  bottom right
  - {colour: green,  at: [4.6, 1.2]}  # 2
  - {colour: yellow, at: [4.6, 2.3]}  # 3
  - {colour: orange, at: [4.6, 3.4]}  # 4
  - {colour: purple, at: [3.4, 4.6]}  # 5
  - {colour: green,  at: [2.3, 4.6]}  # 6
  - {colour: purple, at: [1.2, 4.6]}  # 7
  - {colour: orange, at: [0, 3.4]}    # 8
  - {colour: green,  at: [0, 2.3]}    # 9
  - {colour: yellow, at: [0, 1.2]}    # 10

defaults:
  start: {at: 0.5}           # bottom middle, just after office 0
