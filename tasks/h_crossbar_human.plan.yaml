# The H task's cross bar on the model "premises" (robots/libra/models/premises.yaml),
# written by hand: tasks/h_crossbar.yaml, from SG1's stance (body (-23, 27) in,
# level; legs 1, 2, 3 on pegs 16, 26, 23) to SG2 (23, 27) in. "premises" is
# the default model (no --param needed).
#
# Why the body turns. No crossing exists without 005/006 (the complete search with them
# excluded: 307 states, all explored). A tucked leg (link 1 radial, knee bent 118 deg)
# spans 5 to 8 in of height. For each turn there is a band of body heights in which
# one tucked leg and the body clear both rails whatever x is
# (tests/paper/human_plan/sketch_premises.py prints them): level, 22.25-26.5 in for
# leg 1 or 2 but 30.25-33.25 for leg 3, so a level gait must move the body 4 in up or
# down between the re-grips of an upper and the lower leg; turned -65 deg, 20.5-24
# (leg 1), 24.5-31.75 (leg 2), 26.5-31.75 (leg 3), next to each other at the heights
# the legs' reach allows there (mostly 24-27 in). There the period "leg 1, leg 2,
# leg 3 one peg on" (legs 1 and 2 ahead, one on each rail, leg 3 behind on the lower
# rail) has 64 to 159 valid poses per stance. The first grab onto the right bar's
# outer rail exists only for leg 3 from the right bar's inner rail (62 below the
# cross bar, or 63 in a stance of 4 poses) with legs 1 and 2 on the upper rail (56
# and 66 or 67), the jump at +40 to +60 deg, or with the robot turned over (+125 to
# +180 deg): so the crossing turns back through level at the end. Gait and reasons:
# tests/paper/human_plan/crossing_premises.py (CROSS) and README.md there, "The
# crossing on premises" (numbers: analysis_premises.py).
#
# Written by hand: the gait (which leg to which peg, in which order, in which
# posture). The body moves of each re-grip are the fewest moves the kinematic
# sketch finds for that one re-grip (crossing_premises.py writes this file). Torque
# was never looked at; every step was checked with `amplan --replay`.
#
# Measured (`amplan -r libra -t tests/fixtures/tasks/h_crossbar_3000.yaml
# --param libra.model=premises --replay tasks/h_crossbar_human.plan.yaml`,
# the actuators' 3000 oz-in saturation): 172 modules, reaches SG2; peak joint torque
# 2001 oz-in at step 158, leg 2's hip, the body at (20, 30) in, 45 deg, hanging from legs 1
# and 2 on the upper rail (56, 66) with leg 3 tucked: the move before leg 3 reaches 75.
# On tasks/h_crossbar.yaml (1500 oz-in) it fails at step 154, the first
# state that needs more than 1500.
#
# Re-grips (step: leg -> peg, body x, y in, theta deg):
#   15: 1 -> 27 (-14, 28, -15); 17: 2 -> 36 (-14, 28, -15); 19: 1 -> 26 (-14, 28, -15);
#   23: 3 -> 22 (-15, 27, -15); 38: 2 -> 53 (-8, 25, -35); 41: 1 -> 36 (-8, 24, -35);
#   51: 1 -> 46 (-8, 25, -70); 54: 3 -> 23 (-8, 26, -70); 68: 1 -> 56 (-3, 24, -65);
#   72: 2 -> 63 (-2, 25, -65); 76: 3 -> 33 (-2, 26, -70); 82: 3 -> 43 (1, 27, -70);
#   89: 2 -> 66 (1, 28, -50); 96: 3 -> 53 (1, 30, -35); 105: 1 -> 36 (3, 27, -25);
#   114: 3 -> 63 (3, 30, -5); 122: 1 -> 46 (3, 28, 15); 130: 3 -> 62 (6, 25, 15);
#   134: 1 -> 56 (8, 25, 15); 159: 3 -> 75 (20, 30, 45); 164: 1 -> 63 (20, 31, 55);
format: amplan-plan/1
robot: libra
task: h_crossbar
task_file: "tasks/h_crossbar.yaml"
modules: [
  "100", "001", "001", "001", "001", "001", "001", "006", "001", "006", "006", "003", "001", "001", "127", "200",
  "236", "100", "126", "002", "300", "004", "322", "200", "001", "001", "004", "001", "001", "001", "001", "004",
  "006", "006", "001", "006", "006", "253", "004", "100", "136", "003", "006", "006", "006", "006", "006", "006",
  "006", "100", "146", "300", "003", "323", "001", "003", "001", "001", "005", "005", "004", "001", "004", "006",
  "001", "004", "100", "156", "200", "001", "003", "263", "300", "003", "006", "333", "300", "001", "003", "001",
  "001", "343", "200", "005", "005", "005", "005", "003", "266", "300", "005", "005", "003", "005", "003", "353",
  "100", "004", "004", "001", "004", "005", "001", "005", "136", "005", "003", "005", "003", "005", "300", "005",
  "003", "363", "004", "004", "100", "005", "005", "005", "005", "146", "001", "001", "004", "004", "004", "300",
  "001", "362", "100", "001", "001", "156", "001", "001", "001", "300", "001", "001", "001", "001", "001", "003",
  "003", "005", "001", "005", "001", "005", "003", "003", "005", "001", "005", "003", "005", "001", "375", "100",
  "005", "003", "005", "163", "005", "005", "001", "004", "001", "004", "004", "004"
]
