# tasks/ladder.yaml made 2 times taller, written by tests/bench/tall_ladder.sh 2:
# 17 rows of two pegs, the goal 48 in above the start.
task: ladder_k2
description: Climb a two-column ladder of pegs 2 times as tall
robot: libra
units: {length: in, angle: deg, torque: oz-in}
world:
  pegs:
    - {id: 1, at: [-11, 0]}
    - {id: 2, at: [11, 0]}
    - {id: 3, at: [-11, 6]}
    - {id: 4, at: [11, 6]}
    - {id: 5, at: [-11, 12]}
    - {id: 6, at: [11, 12]}
    - {id: 7, at: [-11, 18]}
    - {id: 8, at: [11, 18]}
    - {id: 9, at: [-11, 24]}
    - {id: 10, at: [11, 24]}
    - {id: 11, at: [-11, 30]}
    - {id: 12, at: [11, 30]}
    - {id: 13, at: [-11, 36]}
    - {id: 14, at: [11, 36]}
    - {id: 15, at: [-11, 42]}
    - {id: 16, at: [11, 42]}
    - {id: 17, at: [-11, 48]}
    - {id: 18, at: [11, 48]}
    - {id: 19, at: [-11, 54]}
    - {id: 20, at: [11, 54]}
    - {id: 21, at: [-11, 60]}
    - {id: 22, at: [11, 60]}
    - {id: 23, at: [-11, 66]}
    - {id: 24, at: [11, 66]}
    - {id: 25, at: [-11, 72]}
    - {id: 26, at: [11, 72]}
    - {id: 27, at: [-11, 78]}
    - {id: 28, at: [11, 78]}
    - {id: 29, at: [-11, 84]}
    - {id: 30, at: [11, 84]}
    - {id: 31, at: [-11, 90]}
    - {id: 32, at: [11, 90]}
    - {id: 33, at: [-11, 96]}
    - {id: 34, at: [11, 96]}
start:
  body: {at: [0, 7], theta: 0}
  legs: {1: 7, 2: 8, 3: 2}
goal:
  body: {at: [0, 55], tolerance: 1}
inventory:
  body_step: 1
  rotate_step: 5
limits:
  joint_torque: 3000
planner: {name: ga, seed: 1}
fitness: {name: weighted}
