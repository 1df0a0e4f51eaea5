# Only the required keys; default units (m, deg, N*m).
task: minimal
robot: libra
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
