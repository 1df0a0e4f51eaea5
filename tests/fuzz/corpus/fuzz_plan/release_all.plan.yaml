# Releases two of the three legs: the second release leaves one leg on a peg.
format: amplan-plan/1
robot: libra
task: ladder
modules: ["300", "200", "100"]
