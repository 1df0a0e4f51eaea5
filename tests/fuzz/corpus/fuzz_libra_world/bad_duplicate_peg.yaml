# Valid for the core; the libra robot plugin refuses the duplicate peg id 1.
task: fixture_ladder
robot: libra
units: {length: in, angle: deg, torque: oz-in}
world:
  pegs:
    - {id: 1, at: [-5, 0]}
    - {id: 1, at: [5, 0]}
start:
  body: {at: [0, 3], theta: 0}
  legs: {1: 1, 2: 1, 3: ~}
goal:
  body: {at: [0, 40], tolerance: 1}
