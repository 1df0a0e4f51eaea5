# tasks/ladder.yaml with a joint torque limit low enough that releasing a leg
# saturates a joint (tests/test_libra_modules.c).
task: ladder_weak
description: The ladder with a 130 oz-in joint torque limit (saturation test)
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
start:
  body: {at: [0, 6], theta: 0}
  legs: {1: 7, 2: 8, 3: 2}
goal:
  body: {at: [0, 30], tolerance: 1}
inventory:
  body_step: 1
  rotate_step: 5
limits:
  joint_torque: 130
planner: {name: ga, seed: 1}
fitness: {name: weighted}
