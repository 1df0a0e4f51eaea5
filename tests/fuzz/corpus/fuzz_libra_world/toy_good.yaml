# A task for the "toy" fixture robot (tests/fixtures/plugins/toy_robot.c).
task: toy_good
robot: toy
units: {length: in}
world:
  pegs:
    - {id: 1, at: [-5, 0]}
    - {id: 2, at: [5, 0]}
    - {id: 3, at: [0, -6]}
start:
  body: {at: [0, 3]}
  legs: {1: 1, 2: 2, 3: ~}
goal:
  body: {at: [0, 40], tolerance: 1}
inventory:
  exclude: ["004"]
planner:
  name: ga
  seed: 7
