task: fixture_ladder
robot: libra
units: {length: in, angle: deg, torque: oz-in}
world:
start:
  body: {at: [0, 3], theta: 0}
goal:
  body: {at: [0, 40], tolerance: 1}
