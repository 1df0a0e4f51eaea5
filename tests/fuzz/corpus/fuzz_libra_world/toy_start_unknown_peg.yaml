task: toy_start_unknown_peg
robot: toy
world:
  pegs:
    - {id: 1, at: [-0.1, 0]}
    - {id: 2, at: [0.1, 0]}
start:
  body: {at: [0, 0.1]}
  legs: {1: 1, 2: 9}
goal:
  body: {at: [0, 1], tolerance: 0.02}
