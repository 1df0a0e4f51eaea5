# The H task's comparison plan (paper, section 3.3: the "human" plan, against
# which the GA's plan with sub-goals is compared). It goes from A to B through
# SG1 and SG2. Only its first part is a person's work; how each part was made:
#
# Phase 1, A to SG1 (modules 1-47), by hand (12 Dec 2026, before any GA run on
# the H task): the gait chosen leg by leg (leg 3 up the inner rail 20 -> 21 ->
# 22 -> 23, leg 2 straight from 23 to 26 across the rail's gap, leg 1 up the
# outer rail 13 -> 14 -> 16), each foot lifted first (N00) and then placed
# (NXX), the body moves found with a rough kinematic sketch, every step checked
# with `amplan --replay`. Torque was never looked at.
#
# Phase 2, SG1 to SG2 (modules 48-228), and phase 3, SG2 to B (229-276), by a
# search, not by hand. Three hand-written gaits along the cross bar dead-ended
# within two to four re-grips in our model (tests/paper/human_plan/README.md
# says which and why). These modules are a best-first search over single-leg
# re-grips on a kinematic sketch of what LIBRA checks: reach, joint ranges, link,
# body and swing clearances. The search sees no torque, power or stability, and
# minimises only its distance to the target. Scratch versions of the tools in
# tests/paper/human_plan/ wrote these modules; every step was checked with
# `amplan --replay`. The search turns the robot over as it crosses: the body goes
# from -55 deg through 180 deg, which no person would do. It enters the right
# bar at -110 deg and climbs down it turned, legs 1 and 2 below, leg 3 above.
#
# So past SG1 this is not a person's plan. It is a torque-blind plan that
# nobody optimised, and that is what finding 6 compares. It was finished before
# the GA's plan for the H task was looked at (README.md here, "Reproducing").
#
# Measured (`amplan --param libra.model=reconstruction -t tests/fixtures/tasks/reconstruction/h_task_3000.yaml --replay
# tasks/reconstruction/h_task_human.plan.yaml`, the actuators' 3000 oz-in saturation): 276
# modules, all 3 stages, peak joint torque 2338 oz-in. On tasks/reconstruction/h_task.yaml
# (1500 oz-in) it fails where a state first needs more than 1500.
#
# Re-grips (step: leg -> peg, body x, y in, theta deg):
#   64: 1 -> 27 (-13, 28, -10); 66: 2 -> 36 (-13, 28, -10);
#   83: 1 -> 46 (-10, 31, -55); 87: 2 -> 56 (-8, 31, -55); 90: 3 -> 33 (-7, 31, -55);
#   99: 1 -> 27 (-5, 28, -45); 110: 3 -> 53 (-2, 29, -20); 115: 1 -> 26 (-2, 29, -5);
#   133: 2 -> 36 (0, 32, 40); 137: 3 -> 66 (1, 32, 45); 154: 1 -> 43 (7, 30, 80);
#   159: 3 -> 67 (7, 32, 85); 165: 1 -> 53 (8, 32, 100); 182: 2 -> 46 (14, 29, 130);
#   184: 1 -> 63 (14, 29, 130); 199: 2 -> 62 (14, 26, 180);
#   207: 1 -> 74 (16, 27, -165); 216: 3 -> 66 (18, 25, -150);
#   223: 2 -> 63 (19, 28, -155); 243: 2 -> 72 (22, 24, -110);
#   251: 3 -> 62 (23, 21, -100); 259: 3 -> 61 (23, 15, -100);
#   265: 2 -> 70 (23, 11, -100); 272: 1 -> 71 (23, 8, -90)
format: amplan-plan/1
robot: libra
task: h_task
task_file: "tasks/reconstruction/h_task.yaml"
modules: ["005", "005", "005", "300", "321", "200", "001", "003", "001", "003", "003", "003", "003", "001", "003", "003", "001", "003", "001", "003", "003", "003", "003", "003", "003", "226", "300", "003", "006", "322", "100", "114", "300", "002", "005", "002", "005", "002", "323", "100", "003", "002", "003", "003", "116", "003", "003", "100", "001", "001", "001", "001", "006", "006", "006", "006", "001", "006", "003", "001", "001", "006", "001", "127", "200", "236", "003", "006", "001", "006", "001", "001", "006", "006", "006", "003", "006", "006", "006", "100", "003", "006", "146", "200", "001", "001", "256", "300", "001", "333", "100", "004", "005", "001", "004", "005", "001", "004", "127", "300", "001", "003", "001", "005", "005", "005", "001", "005", "005", "353", "100", "005", "005", "005", "126", "200", "002", "005", "005", "005", "003", "003", "001", "001", "003", "001", "005", "005", "005", "005", "005", "005", "236", "300", "005", "001", "366", "100", "005", "001", "004", "001", "005", "001", "004", "005", "001", "005", "001", "005", "005", "005", "001", "143", "300", "003", "005", "003", "367", "100", "005", "005", "001", "005", "153", "005", "001", "200", "004", "001", "005", "004", "001", "005", "001", "005", "001", "005", "001", "005", "004", "246", "100", "163", "200", "005", "004", "005", "005", "004", "005", "005", "005", "005", "005", "004", "005", "005", "262", "100", "001", "005", "005", "003", "005", "001", "174", "005", "005", "005", "300", "004", "001", "004", "001", "366", "200", "001", "003", "003", "003", "006", "263", "001", "001", "006", "004", "001", "200", "005", "004", "005", "005", "005", "004", "005", "005", "004", "005", "005", "005", "005", "272", "300", "001", "005", "004", "005", "004", "004", "362", "300", "004", "004", "004", "004", "004", "004", "361", "200", "004", "004", "004", "004", "270", "100", "005", "004", "005", "004", "004", "171", "002", "006", "006", "004"]
