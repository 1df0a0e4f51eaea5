# A robot named by a path: only -r on the command line takes one.
task: minimal
robot: ./evil.so
world:
  pegs:
    - id: 1
      at: [0.5, 0]
start:
  body:
    at: [0, 0.1]
    theta: 90
  legs:
    1: 1
    2:
    3: null
goal:
  body: {at: [0, 1], tolerance: 0.05}
