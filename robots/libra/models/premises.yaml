# Named model "premises" (--param libra.model=premises): the geometry study's
# choice by its rule (robots/libra/README.md, "The geometry study"): of the
# sampled geometries that climb the plain ladder without rotation with a
# periodic gait and can be posed on every layout, the one nearest today's model
# (sample 99 of `make geometry-study`). Its layouts: tasks/premises_*.yaml
# (the ladder's columns 22 in apart, rows every 6 in).
# Differences from robots/libra/libra.yaml (models/reconstruction.yaml): link
# split 0.194 / 0.126 m (not 0.16 / 0.16), body circumradius 0.095 m (0.10),
# upper hips at 145 / 35 deg (150 / 30), hip ranges 1 deg off centre, stowed
# knee 118 deg (120), links 0.29 kg (0.25) of radius 6.4 mm (10), pegs of
# radius 0.441 in (0.25). Every other number as today's.
units: {length: m, angle: deg, torque: N*m, mass: kg, force: N}
gravity: 9.81
total_weight: 40
body: {circumradius: 0.095}
links:
  radius: 0.0064
  link1: {length: 0.194, mass: 0.29, com: 0.5}
  link2: {length: 0.126, mass: 0.29, com: 0.5}
peg: {radius: 0.0112014}
actuators:
  hip: {torque_limit: 21.18, torque_constant: 0.03, gear_ratio: 200, winding_resistance: 2.0}
  knee: {torque_limit: 21.18, torque_constant: 0.03, gear_ratio: 200, winding_resistance: 2.0}
legs:
  - {hip_direction: 145, hip_range: [-54, 56], knee_bend: cw, knee_range: [-120, -10], stowed: [0, -118]}
  - {hip_direction: 35, hip_range: [-56, 54], knee_bend: ccw, knee_range: [10, 120], stowed: [0, 118]}
  - {hip_direction: 270, hip_range: [-55, 55], knee_bend: ccw, knee_range: [10, 120], stowed: [0, 118]}
