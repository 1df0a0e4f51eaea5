# The whole H task on the model "premises" (tasks/h_task.yaml, A through SG1 and
# SG2 to B), written by hand around the cross bar's crossing. "premises" is
# the default model (no --param needed).
#
# Modules 1-96: A to SG1's stance, up the left bar. The level ladder gait (leg 3,
# leg 2, leg 1 up a row in turn) would need leg 2 to climb the inner rail, which has no
# pegs at y = 24, 30 in; so after leg 3's first row leg 2 crosses to the outer rail
# above leg 1 (14) and the robot climbs turned +40 to +75 deg (legs 1 and 2 on the
# outer rail, leg 3 on the inner one), leg 3, leg 2, leg 1 up a row in turn; at the top
# leg 2 goes back to the inner rail above the gap (26), leg 1 up to 16, and the body
# levels off at SG1's pose (-23, 27) in, 0 deg.
# Modules 97-268: tasks/h_crossbar_human.plan.yaml, unchanged.
# Modules 269-314: SG2 to B, down the right bar in the crossing's last posture
# (about +90 deg: legs 1 and 2 on the inner rail, leg 3 on the outer one): leg 1 down
# a row, leg 2 across the gap (66 to 63), leg 3 down three rows, the body down to B.
#
# Written by hand: the gait (tests/paper/human_plan/crossing_premises.py, CLIMB,
# CROSS, DESCEND); the body moves of each re-grip are the fewest the kinematic sketch
# finds for it. Torque was never looked at; every step was checked with
# `amplan --replay`.
#
# Measured (`amplan -r libra -t tests/fixtures/tasks/h_task_3000.yaml
# --param libra.model=premises --replay tasks/h_task_human.plan.yaml`, the
# 3000 oz-in saturation): 314 modules, all 3 stages; peak joint torque 2001 oz-in at
# step 254, leg 2's hip, the body at (20, 30) in, 45 deg, hanging from legs 1
# and 2 on the upper rail (56, 66) with leg 3 tucked: the move before leg 3 reaches 75
# (the cross bar's step 158).
# On tasks/h_task.yaml (1500 oz-in) it fails at step 250, the same state.
#
# Re-grips (step: leg -> peg, body x, y in, theta deg):
#   7: 3 -> 21 (-21, 10, 0); 24: 2 -> 14 (-26, 12, 40); 26: 3 -> 22 (-26, 12, 40);
#   40: 2 -> 15 (-25, 17, 70); 53: 1 -> 14 (-23, 23, 75); 56: 3 -> 23 (-24, 23, 75);
#   59: 2 -> 16 (-25, 23, 75); 71: 1 -> 15 (-23, 29, 75); 84: 2 -> 26 (-23, 25, 40);
#   90: 1 -> 16 (-23, 25, 20); 111: 1 -> 27 (-14, 28, -15); 113: 2 -> 36 (-14, 28, -15);
#   115: 1 -> 26 (-14, 28, -15); 119: 3 -> 22 (-15, 27, -15); 134: 2 -> 53 (-8, 25, -35);
#   137: 1 -> 36 (-8, 24, -35); 147: 1 -> 46 (-8, 25, -70); 150: 3 -> 23 (-8, 26, -70);
#   164: 1 -> 56 (-3, 24, -65); 168: 2 -> 63 (-2, 25, -65); 172: 3 -> 33 (-2, 26, -70);
#   178: 3 -> 43 (1, 27, -70); 185: 2 -> 66 (1, 28, -50); 192: 3 -> 53 (1, 30, -35);
#   201: 1 -> 36 (3, 27, -25); 210: 3 -> 63 (3, 30, -5); 218: 1 -> 46 (3, 28, 15);
#   226: 3 -> 62 (6, 25, 15); 230: 1 -> 56 (8, 25, 15); 255: 3 -> 75 (20, 30, 45);
#   260: 1 -> 63 (20, 31, 55); 279: 1 -> 62 (22, 24, 95); 285: 2 -> 63 (22, 21, 100);
#   287: 3 -> 74 (22, 21, 100); 291: 3 -> 73 (20, 21, 100); 301: 3 -> 72 (21, 16, 90);
format: amplan-plan/1
robot: libra
task: h_task
task_file: "tasks/h_task.yaml"
modules: [
  "300", "003", "001", "003", "001", "003", "321", "200", "005", "002", "003", "002", "003", "005", "002", "005",
  "002", "005", "005", "005", "002", "005", "005", "214", "300", "322", "200", "001", "003", "003", "005", "005",
  "005", "003", "005", "005", "003", "005", "003", "215", "005", "005", "003", "001", "003", "003", "003", "003",
  "006", "001", "100", "003", "114", "300", "002", "323", "200", "002", "216", "005", "003", "001", "003", "003",
  "003", "003", "006", "001", "100", "003", "115", "200", "004", "006", "004", "004", "004", "006", "006", "006",
  "006", "006", "006", "226", "006", "100", "006", "006", "006", "116", "003", "003", "006", "006", "006", "006",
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
  "005", "003", "005", "163", "005", "005", "001", "004", "001", "004", "004", "004", "100", "004", "004", "005",
  "005", "004", "005", "005", "005", "005", "162", "200", "004", "004", "004", "005", "263", "300", "374", "300",
  "002", "002", "373", "300", "001", "004", "004", "004", "006", "004", "006", "004", "372", "004", "001", "004",
  "001", "004", "004", "004", "006", "004", "006", "004", "006", "004"
]
