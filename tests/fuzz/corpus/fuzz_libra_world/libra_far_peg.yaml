# Test fixture: tasks/ladder.yaml plus three pegs to the right of the ladder,
# for the workspace filter (tests/test_filters.c). With the default margin
# (0.15 m) the body's region reaches x = 0.15 m and no LIBRA leg holds a peg
# beyond 0.10 + 0.3188 m of it: peg 88 (22 in = 0.559 m) is just within,
# peg 89 (23 in = 0.584 m) just beyond, peg 90 (60 in) far beyond.
task: libra_far_peg
description: The ladder with three extra pegs to its right (workspace filter test)
robot: libra
units: {length: in, angle: deg, torque: oz-in}
world:
  pegs:
    - {id: 1, at: [-6, 0]}
    - {id: 2, at: [6, 0]}
    - {id: 3, at: [-6, 6]}
    - {id: 4, at: [6, 6]}
    - {id: 5, at: [-6, 12]}
    - {id: 6, at: [6, 12]}
    - {id: 7, at: [-6, 18]}
    - {id: 8, at: [6, 18]}
    - {id: 9, at: [-6, 24]}
    - {id: 10, at: [6, 24]}
    - {id: 11, at: [-6, 30]}
    - {id: 12, at: [6, 30]}
    - {id: 13, at: [-6, 36]}
    - {id: 14, at: [6, 36]}
    - {id: 15, at: [-6, 42]}
    - {id: 16, at: [6, 42]}
    - {id: 17, at: [-6, 48]}
    - {id: 18, at: [6, 48]}
    - {id: 88, at: [22, 20]}
    - {id: 89, at: [23, 20]}
    - {id: 90, at: [60, 20]}
start:
  body: {at: [0, 6], theta: 0}
  legs: {1: 7, 2: 8, 3: 2}
goal:
  body: {at: [0, 30], tolerance: 1}
subgoals:                  # inside the body's region; for the stage_target query
  - body: {at: [0, 18], tolerance: 1}
inventory:
  body_step: 1
  rotate_step: 5
limits:
  joint_torque: 3000
planner: {name: ga, seed: 1}
fitness: {name: weighted}
