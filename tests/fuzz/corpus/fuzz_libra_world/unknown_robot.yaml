# A valid task for a robot that no plugin provides.
task: unknown_robot
robot: walker9
world: {pegs: []}
start: {}
goal: {}
