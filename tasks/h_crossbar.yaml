# The H task's cross bar alone: tasks/h_task.yaml from SG1 to SG2.
# The start is a stance at SG1 (-23, 27) in: legs 1 and 2 on the left bar's pegs at
# y = 36 in, leg 3 on its inner rail at y = 18 in. The goal is SG2 (23, 27) in.
task: h_crossbar
description: across the H's cross bar, SG1 to SG2
robot: libra
units: {length: in, angle: deg, torque: oz-in}
world:
  pegs:
    - {id: 10, at: [-34, 0]}
    - {id: 11, at: [-34, 6]}
    - {id: 12, at: [-34, 12]}
    - {id: 13, at: [-34, 18]}
    - {id: 14, at: [-34, 24]}
    - {id: 15, at: [-34, 30]}
    - {id: 16, at: [-34, 36]}
    - {id: 17, at: [-34, 42]}
    - {id: 18, at: [-34, 48]}
    - {id: 19, at: [-34, 54]}
    - {id: 20, at: [-12, 0]}
    - {id: 21, at: [-12, 6]}
    - {id: 22, at: [-12, 12]}
    - {id: 23, at: [-12, 18]}
    - {id: 26, at: [-12, 36]}
    - {id: 27, at: [-12, 42]}
    - {id: 28, at: [-12, 48]}
    - {id: 29, at: [-12, 54]}
    - {id: 33, at: [-6, 18]}
    - {id: 36, at: [-6, 36]}
    - {id: 43, at: [0, 18]}
    - {id: 46, at: [0, 36]}
    - {id: 53, at: [6, 18]}
    - {id: 56, at: [6, 36]}
    - {id: 60, at: [12, 0]}
    - {id: 61, at: [12, 6]}
    - {id: 62, at: [12, 12]}
    - {id: 63, at: [12, 18]}
    - {id: 66, at: [12, 36]}
    - {id: 67, at: [12, 42]}
    - {id: 68, at: [12, 48]}
    - {id: 69, at: [12, 54]}
    - {id: 70, at: [34, 0]}
    - {id: 71, at: [34, 6]}
    - {id: 72, at: [34, 12]}
    - {id: 73, at: [34, 18]}
    - {id: 74, at: [34, 24]}
    - {id: 75, at: [34, 30]}
    - {id: 76, at: [34, 36]}
    - {id: 77, at: [34, 42]}
    - {id: 78, at: [34, 48]}
    - {id: 79, at: [34, 54]}
start:
  body: {at: [-23, 27], theta: 0}
  legs: {1: 16, 2: 26, 3: 23}
goal:
  body: {at: [23, 27], tolerance: 1}
inventory:
  body_step: 1
  rotate_step: 5
limits:
  joint_torque: 1500
filters: [reach, support]
