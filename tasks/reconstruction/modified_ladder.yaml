# For the model "reconstruction" (run with --param libra.model=reconstruction):
# the first reconstruction's layout, the ladder's columns 20 in apart
# (tasks/modified_ladder.yaml is the default model's, 22 in).
# The modified ladder (paper, section 3.2, Figure 8): tasks/reconstruction/ladder.yaml with
# four pegs removed from the right column (x = 10 in, y = 24..42 in: ids 10,
# 12, 14, 16). A reconstruction: tasks/README.md says which dimensions are
# guesses.
task: modified_ladder
description: Ladder with four pegs removed on the right
robot: libra
units: {length: in, angle: deg, torque: oz-in}
world:
  pegs:
    - {id: 1, at: [-10, 0]}
    - {id: 2, at: [10, 0]}
    - {id: 3, at: [-10, 6]}
    - {id: 4, at: [10, 6]}
    - {id: 5, at: [-10, 12]}
    - {id: 6, at: [10, 12]}
    - {id: 7, at: [-10, 18]}
    - {id: 8, at: [10, 18]}
    - {id: 9, at: [-10, 24]}
    - {id: 11, at: [-10, 30]}
    - {id: 13, at: [-10, 36]}
    - {id: 15, at: [-10, 42]}
    - {id: 17, at: [-10, 48]}
    - {id: 18, at: [10, 48]}
start:
  body: {at: [0, 7], theta: 0}
  legs: {1: 7, 2: 8, 3: 2}
goal:
  body: {at: [0, 43], tolerance: 1}
inventory:
  body_step: 1
  rotate_step: 5
limits:
  joint_torque: 3000
planner: {name: ga, seed: 1}
fitness: {name: weighted}
