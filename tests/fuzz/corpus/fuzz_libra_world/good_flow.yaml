{task: flow, robot: libra, units: {length: mm, angle: rad, torque: N*mm},
 world: {pegs: [{id: 1, at: [-127, 0]}]}, start: {body: {at: [0, 3], theta: 1.5}, legs: {1: 1, 2: "~", 3: ~}},
 goal: {body: {at: [0, 40]}}, limits: {joint_torque: 2500}, planner: {name: bfs}, subgoals: [], sim: {}}
