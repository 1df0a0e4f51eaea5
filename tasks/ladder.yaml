# The ladder (paper, section 3.1): two columns of pegs 22 in apart, rows
# every 6 in, nine rows. A reconstruction: tasks/README.md gives the grid, why
# the columns are 22 in apart (the geometry study's choice for the premises model), and
# which dimensions are guesses.
task: ladder
description: Climb a two-column ladder of pegs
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
start:
  body: {at: [0, 7], theta: 0}
  legs: {1: 7, 2: 8, 3: 2}
goal:
  body: {at: [0, 31], tolerance: 1}
inventory:
  body_step: 1
  rotate_step: 5
limits:
  joint_torque: 3000
planner: {name: ga, seed: 1}
fitness: {name: weighted}
