# The H task (paper, section 3.3, Figures 10 and 11): move LIBRA from A, at
# the foot of the H's left bar, to B, at the foot of its right bar, across the
# bar that joins them, keeping every joint torque within half the actuators'
# saturation (1500 of 3000 oz-in).
# This file is tasks/h_task.yaml without its sub-goals: the planner sees only
# the goal B.
#
# A reconstruction (the paper publishes no coordinates): tasks/README.md, "The
# H task", gives the grid, why the layout is as it is and which dimensions are
# guesses. Each stroke of the H is a pair of peg rails with the robot between
# them; the bars' rails are tasks/ladder.yaml's (22 in apart, rows every 6 in),
# the cross bar's are rows 3 and 6 of the bars (18 in apart), pegs every 6 in.
#
# Peg ids: 10 * column + row; columns 1..7 at x = -34, -12, -6, 0, 6, 12, 34 in,
# rows 0..9 at y = 0, 6, ..., 54 in.
#
#   y=54  19 29  .  .  . 69 79
#   y=48  18 28  .  .  . 68 78
#   y=42  17 27  .  .  . 67 77
#   y=36  16 26 36 46 56 66 76
#   y=30  15  .  .  .  .  . 75
#   y=24  14  .  .  .  .  . 74
#   y=18  13 23 33 43 53 63 73
#   y=12  12 22  .  .  . 62 72
#   y= 6  11 21  .  .  . 61 71
#   y= 0  10 20  .  .  . 60 70
#        x=-34 -12 -6  0  6 12 34
#
#   A: body at (-23, 7), legs on 13, 23, 20 (tasks/ladder.yaml's start, in the left bar)
#   B: body at (23, 7), A's place in the right bar
task: h_task_nosub
description: A to B across an H of pegs, joint torque within 1500 oz-in, no sub-goals
robot: libra
units: {length: in, angle: deg, torque: oz-in}
world:
  pegs:
    - {id: 10, at: [-34, 0]}
    - {id: 11, at: [-34, 6]}
    - {id: 12, at: [-34, 12]}
    - {id: 13, at: [-34, 18]}
    - {id: 14, at: [-34, 24]}
    - {id: 15, at: [-34, 30]}
    - {id: 16, at: [-34, 36]}
    - {id: 17, at: [-34, 42]}
    - {id: 18, at: [-34, 48]}
    - {id: 19, at: [-34, 54]}
    - {id: 20, at: [-12, 0]}
    - {id: 21, at: [-12, 6]}
    - {id: 22, at: [-12, 12]}
    - {id: 23, at: [-12, 18]}
    - {id: 26, at: [-12, 36]}
    - {id: 27, at: [-12, 42]}
    - {id: 28, at: [-12, 48]}
    - {id: 29, at: [-12, 54]}
    - {id: 33, at: [-6, 18]}
    - {id: 36, at: [-6, 36]}
    - {id: 43, at: [0, 18]}
    - {id: 46, at: [0, 36]}
    - {id: 53, at: [6, 18]}
    - {id: 56, at: [6, 36]}
    - {id: 60, at: [12, 0]}
    - {id: 61, at: [12, 6]}
    - {id: 62, at: [12, 12]}
    - {id: 63, at: [12, 18]}
    - {id: 66, at: [12, 36]}
    - {id: 67, at: [12, 42]}
    - {id: 68, at: [12, 48]}
    - {id: 69, at: [12, 54]}
    - {id: 70, at: [34, 0]}
    - {id: 71, at: [34, 6]}
    - {id: 72, at: [34, 12]}
    - {id: 73, at: [34, 18]}
    - {id: 74, at: [34, 24]}
    - {id: 75, at: [34, 30]}
    - {id: 76, at: [34, 36]}
    - {id: 77, at: [34, 42]}
    - {id: 78, at: [34, 48]}
    - {id: 79, at: [34, 54]}
start:
  body: {at: [-23, 7], theta: 0}
  legs: {1: 13, 2: 23, 3: 20}
goal:
  body: {at: [23, 7], tolerance: 1}       # B
inventory:
  body_step: 1
  rotate_step: 5
limits:
  joint_torque: 1500
# No workspace filter: the way from A to B leaves the box around A, B (and the
# sub-goals) by more than its default margin; without sub-goals it would drop
# the cross bar's upper rail. Both H task files use the same chain.
filters: [reach, support]
planner: {name: ga, seed: 1}
fitness: {name: weighted}
