task: toy_planner_typo
robot: toy
world:
  pegs:
    - {id: 1, at: [-0.1, 0]}
start:
  body: {at: [0, 0.1]}
  legs: {1: 1}
goal:
  body: {at: [0, 1], tolerance: 0.02}
planner: {name: fixplan, sede: 3}
fitness: {name: fixfit}
