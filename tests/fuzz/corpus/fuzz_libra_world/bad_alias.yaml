task: fixture_ladder
robot: libra
units: {length: in, angle: deg, torque: oz-in}
world:
  pegs:
    - &left {id: 1, at: [-5, 0]}
    - *left
start:
  body: {at: [0, 3], theta: 0}
  legs: {1: 1, 2: 2, 3: ~}
goal:
  body: {at: [0, 40], tolerance: 1}
