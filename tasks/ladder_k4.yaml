# tasks/ladder.yaml made 4 times taller, written by tests/bench/tall_ladder.sh 4:
# 33 rows of two pegs, the goal 96 in above the start.
task: ladder_k4
description: Climb a two-column ladder of pegs 4 times as tall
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
    - {id: 35, at: [-11, 102]}
    - {id: 36, at: [11, 102]}
    - {id: 37, at: [-11, 108]}
    - {id: 38, at: [11, 108]}
    - {id: 39, at: [-11, 114]}
    - {id: 40, at: [11, 114]}
    - {id: 41, at: [-11, 120]}
    - {id: 42, at: [11, 120]}
    - {id: 43, at: [-11, 126]}
    - {id: 44, at: [11, 126]}
    - {id: 45, at: [-11, 132]}
    - {id: 46, at: [11, 132]}
    - {id: 47, at: [-11, 138]}
    - {id: 48, at: [11, 138]}
    - {id: 49, at: [-11, 144]}
    - {id: 50, at: [11, 144]}
    - {id: 51, at: [-11, 150]}
    - {id: 52, at: [11, 150]}
    - {id: 53, at: [-11, 156]}
    - {id: 54, at: [11, 156]}
    - {id: 55, at: [-11, 162]}
    - {id: 56, at: [11, 162]}
    - {id: 57, at: [-11, 168]}
    - {id: 58, at: [11, 168]}
    - {id: 59, at: [-11, 174]}
    - {id: 60, at: [11, 174]}
    - {id: 61, at: [-11, 180]}
    - {id: 62, at: [11, 180]}
    - {id: 63, at: [-11, 186]}
    - {id: 64, at: [11, 186]}
    - {id: 65, at: [-11, 192]}
    - {id: 66, at: [11, 192]}
start:
  body: {at: [0, 7], theta: 0}
  legs: {1: 7, 2: 8, 3: 2}
goal:
  body: {at: [0, 103], tolerance: 1}
inventory:
  body_step: 1
  rotate_step: 5
limits:
  joint_torque: 3000
planner: {name: ga, seed: 1}
fitness: {name: weighted}
