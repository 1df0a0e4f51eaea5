# A LIBRA-style task in the paper's units (inches, degrees, oz-in), with
# every optional section the core knows, in block style.
task: fixture_ladder
description: Two pegs, climb to the top
robot: libra
units: {length: in, angle: deg, torque: oz-in}
world:
  pegs:
    - {id: 1, at: [-5, 0]}
    - {id: 2, at: [5, 0]}
start:
  body: {at: [0, 3], theta: 90}
  legs: {1: 1, 2: 2, 3: ~}
goal:
  body: {at: [0, 40], tolerance: 1}
subgoals:
  - body: {at: [0, 20], tolerance: 2}
inventory:
  exclude: ["005", "006"]
  extra_peg_modules: true
limits:
  joint_torque: 1500
planner:
  name: ga
  seed: 1
  population: 40
fitness:
  name: weighted
  torque: 1.0
sim:
  step: 0.01
