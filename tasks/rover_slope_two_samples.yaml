# The rover (robots/rover) on a 20-degree slope: a heavy sample (rock 1,
# 3 kg) half-way down and a lighter one (rock 2) on the flat below; both go
# in the bin and the rover drives back up to where it started.
#
# Tip-over matters here: facing downhill, the rover's centre of mass is
# already forward, and the arm holding rock 1's sample at full reach pulls
# it past the front wheel's contact. Grabbing rock 1 tips the rover from 7
# to 10 steps down (0.7..1.0 m); from 11 to 13 steps it holds; from 14 on
# the arm's second link hits the front wheel. (Measured with
# --replay; tests/test_rover.c replays the 10-step grab.)
task: rover_slope_two_samples
description: Sample a heavy rock on a slope and a light one below it, return up the slope
robot: rover
units: {length: m, mass: kg, torque: N*m}
world:
  terrain: [[-1, 0], [0.8, 0], [1.0, -0.04], [2.6, -0.62], [2.8, -0.64], [5.0, -0.64]]
  rocks:
    - {id: 1, x: 1.9, radius: 0.06, mass: 3.0}
    - {id: 2, x: 3.6, radius: 0.05, mass: 1.0}
start:
  x: 0                       # the rear wheel centre's x
goal:
  samples: [1, 2]
  home: {x: 0, tolerance: 0.05}
inventory:
  drive_step: 0.1
planner: {name: ga, seed: 1}
fitness: {name: weighted}
