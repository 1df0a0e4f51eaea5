format: amplan-plan/1
robot: toy
task: toy_good
modules: ["001"]
