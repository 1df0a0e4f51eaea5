# A filter named by a path: tasks name plugins, never files.
task: filter_path
robot: libra
world:
  pegs:
    - {id: 1, at: [0.5, 0]}
start:
  body: {at: [0, 0.1], theta: 90}
  legs: {1: 1, 2: ~, 3: ~}
goal:
  body: {at: [0, 1], tolerance: 0.05}
filters: [workspace, /tmp/evil/filter.so]
