# The rover (robots/rover) drives out over gently rolling ground, takes a
# sample of rock 3 and brings it back to where it started. Rocks 1 and 2
# lie on the way; rock 1 is small enough to roll over.
task: rover_one_sample
description: Drive out, sample rock 3, return home
robot: rover
units: {length: m, mass: kg, torque: N*m}
world:
  terrain: [[-1, 0], [0.5, 0], [1.0, 0.04], [1.6, 0.02], [2.2, 0.10], [3.0, 0.06], [4.0, 0.06]]
  rocks:
    - {id: 1, x: 0.9, radius: 0.03, mass: 0.2}
    - {id: 2, x: 1.5, radius: 0.06, mass: 0.5}
    - {id: 3, x: 2.6, radius: 0.05, mass: 0.8}
start:
  x: 0                       # the rear wheel centre's x
goal:
  samples: [3]
  home: {x: 0, tolerance: 0.05}
inventory:
  drive_step: 0.1
planner: {name: ga, seed: 1}
fitness: {name: weighted}
