# The H task's "human" plan (paper, section 3.3: a person's plan, not the
# planner's). UNFINISHED: it goes from A up the left bar to SG1 only; the walk
# along the cross bar and down the right bar is not written yet (see below).
#
# How it was written (12 Dec 2026, before any GA run on the H task, and
# without reading the bfs plan's modules; only its length and peak were seen):
# the gait (which leg steps to which peg, in what order) was chosen by hand,
# leg by leg: leg 3 up the inner rail (20 -> 21 -> 22 -> 23), leg 2 straight
# from 23 to 26 across the inner rail's gap while legs 1 and 3 hold, leg 1 up
# the outer rail (13 -> 14 -> 16). Each step lifts the foot first (N00) and
# then places it (NXX): a foot dragged straight along its rail sweeps its shin
# over the peg it leaves. The body moves between steps were found with a rough
# kinematic sketch (reach, joint ranges, link/peg interference, no torques),
# then every step checked with `amplan --replay` and fixed where it failed.
# Torque was never looked at while writing it.
#
# Measured (`amplan -t tasks/h_task.yaml --replay tasks/h_task_human.plan.yaml`):
# 47 modules, SG1 reached (1 of 3 stages), peak joint torque 559 oz-in; the same
# on tests/fixtures/tasks/h_task_3000.yaml.
#
# Phase 1, A to SG1 (modules 1-47):
#   r+*3, leg 3 lift, to 21                          (1-5)
#   leg 2 lift; body +x 4, +y 14 (interleaved)       (6-25); leg 2 to 26 (26)
#   leg 3 lift, body +y, rotate -, leg 3 to 22       (27-30)
#   leg 1 lift, to 14                                (31-32)
#   leg 3 lift, body -x 3, rotate + 2, leg 3 to 23   (33-39)
#   leg 1 lift, body +y 3, -x, leg 1 to 16           (40-45)
#   body +y 2: (-21, 27) in, theta 20 deg = SG1      (46-47)
format: amplan-plan/1
robot: libra
task: h_task
task_file: "tasks/h_task.yaml"
modules: ["005", "005", "005", "300", "321", "200", "001", "003", "001", "003", "003", "003", "003", "001", "003", "003", "001", "003", "001", "003", "003", "003", "003", "003", "003", "226", "300", "003", "006", "322", "100", "114", "300", "002", "005", "002", "005", "002", "323", "100", "003", "002", "003", "003", "116", "003", "003"]
