task: fixture_ladder
robot: libra
units: {length: in, angle: deg, torque: oz-in}
world:
  pegs:
    - {id: 1, at: [-5, 0]}
    - {id: 2, at: [5, 0]}
start:
  body: {at: [0, 3], theta: 0}
  legs: {1: 1, 2: 2, 3: ~}
goal:
  body: {at: [0, 40], tolerance: 1}
plannr: {name: ga, seed: 1}
