# A task for the "failing" fixture robot, whose create() always fails.
task: failing_robot
robot: failing
world: {}
start: {}
goal: {}
