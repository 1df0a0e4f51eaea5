# The toy robot with the fixture planner and fitness plugins, whose
# parameters the task sets; the mutation share is out of range.
task: toy_planner_params
robot: toy
world:
  pegs:
    - {id: 1, at: [-0.1, 0]}
start:
  body: {at: [0, 0.1]}
  legs: {1: 1}
goal:
  body: {at: [0, 1], tolerance: 0.02}
planner:
  name: fixplan
  seed: 12
  mutation: 1.5
fitness:
  name: fixfit
  w_body: 2
