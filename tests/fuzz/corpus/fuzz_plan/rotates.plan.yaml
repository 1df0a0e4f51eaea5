format: amplan-plan/1
robot: libra
task: ladder
modules: ["005", "005", "003"]
