"""Writes the hand-written crossing of the H task's cross bar on the `premises` model
(tasks/h_crossbar_human.plan.yaml) and the whole H built around it
(tasks/h_task_human.plan.yaml). README.md here, "The crossing on premises",
says how the gait below was chosen.

The gait is written here by hand: which leg goes to which peg, in which order, in
which body posture. The script only fills in the body moves of each re-grip: the
fewest 1-in / 5-deg body moves (sketch_premises.Board.regrip, a breadth-first walk
of the valid poses of that one re-grip's three stances) that take the body from
where the last re-grip left it to a pose where the leg can be let go, and on to one
where it can swing to its new peg. Where a re-grip can end in several separate
regions of valid poses it takes the largest that lets the next re-grip of the gait
go on. It looks at no torque: `amplan --replay` measures the plans.

    python3 tests/paper/human_plan/crossing_premises.py   (about a minute)
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from sketch_premises import Board, MOVES, ROOT  # noqa: E402

# SG1's stance (tasks/h_crossbar.yaml's start): legs 1 and 2 on the left bar's
# pegs 16 and 26 at y = 36 in, leg 3 on its inner rail's peg 23, body (-23, 27), level.
SG1 = ((-23, 27, 0), {1: 16, 2: 26, 3: 23})

# The cross bar, SG1 to SG2, as (leg, peg).
CROSS = [
    # Entry, body turning from level to -15 deg and on to -70 deg: leg 1 up to the left
    # bar's 27 so that leg 2 can step onto the upper rail (36); leg 1 back to 26; leg 3
    # down to 22, below the lower rail, which leaves room for leg 2 to come down to the
    # lower rail ahead (53); leg 1 along the upper rail to 36 and 46; leg 3 back up to 23.
    (1, 27), (2, 36), (1, 26), (3, 22), (2, 53), (1, 36), (1, 46), (3, 23),
    # The turned period (body -65 to -70 deg: legs 1 and 2 ahead, leg 1 on the upper
    # rail and leg 2 on the lower one, leg 3 behind on the lower rail): each leg one peg
    # (6 in) on, leading leg first. The bar is short: one period, to x = 6 / 12 / -6 in.
    (1, 56), (2, 63), (3, 33),
    # Exit: turning back through level to +55 deg. Leg 3 closes up (43, 53); leg 2 from
    # the lower rail to the upper one (66); leg 1 steps back to 36 so that leg 3 can
    # pass under it to 63 and on to the right bar's inner rail below the cross bar (62);
    # leg 1 forward again (46, 56); then leg 3 across the gap to the right bar's outer
    # rail (75), on two legs, both on the upper rail; leg 1 down to 63.
    (3, 43), (2, 66), (3, 53), (1, 36), (3, 63), (1, 46), (3, 62), (1, 56), (3, 75), (1, 63),
]
SG2 = (23, 27)

# A to SG1, up the left bar. The level ladder gait (leg 3, leg 2, leg 1 up a row in turn)
# needs leg 2 to climb the inner rail, which has no pegs at y = 24 and 30 in: so after
# leg 3's first row leg 2 crosses to the outer rail above leg 1 (14), the body turning
# to +40 deg, and the robot climbs turned +40 to +75 deg (legs 1 and 2 on the outer
# rail, leg 2 above; leg 3 on the inner rail): leg 3, leg 2, leg 1 up a row in turn;
# at the top leg 2 goes back to the inner rail above the gap (26), leg 1 up to 16, and
# the body levels off at SG1.
A = ((-23, 7, 0), {1: 13, 2: 23, 3: 20})
CLIMB = [(3, 21), (2, 14), (3, 22), (2, 15), (1, 14), (3, 23), (2, 16), (1, 15), (2, 26), (1, 16)]

# SG2 to B, down the right bar in the crossing's last posture (about +90 deg: legs 1 and 2
# on the inner rail, leg 1 below, leg 3 on the outer rail): leg 1 down a row, leg 2
# down across the gap (66 to 63), leg 3 down three rows.
DESCEND = [(1, 62), (2, 63), (3, 74), (3, 73), (3, 72)]
B_GOAL = (23, 7)


def build(board, start, gait, goal):
    pose, held = start
    mods, end, held = board.chain(pose, held, gait)
    tail = board.to_goal(end, held, goal)
    return mods + tail, held


def grabs(board, start, mods):
    """[(step, leg, peg, x, y, theta)] of every grab, by the sketch's own bookkeeping"""
    pose, held = start
    pose = tuple(pose); out = []
    for n, m in enumerate(mods, 1):
        if m in MOVES:
            d = MOVES[m]
            pose = (pose[0] + d[0], pose[1] + d[1], (pose[2] + d[2] + 180) % 360 - 180)
        elif m[1:] != '00':
            out.append((n, int(m[0]), int(m[1:])) + pose)
    return out


def table(rows, per_line=3):
    cells = ['%d: %d -> %d (%d, %d, %d)' % r for r in rows]
    return ['  ' + '; '.join(cells[i:i + per_line]) + ';' for i in range(0, len(cells), per_line)]


def write(path, task, task_file, header, mods):
    lines = ['# ' + h if h else '#' for h in header]
    body = ['format: amplan-plan/1', 'robot: libra', 'task: %s' % task,
            'task_file: "%s"' % task_file, 'modules: [']
    for i in range(0, len(mods), 16):
        body.append('  ' + ', '.join('"%s"' % m for m in mods[i:i + 16]) +
                    (',' if i + 16 < len(mods) else ''))
    body.append(']')
    with open(os.path.join(ROOT, path), 'w') as f:
        f.write('\n'.join(lines + body) + '\n')


CROSS_HEADER = """The H task's cross bar on the model "premises" (robots/libra/models/premises.yaml),
written by hand: tasks/h_crossbar.yaml, from SG1's stance (body (-23, 27) in,
level; legs 1, 2, 3 on pegs 16, 26, 23) to SG2 (23, 27) in. "premises" is
the default model (no --param needed).

Why the body turns. No crossing exists without 005/006 (the complete search with them
excluded: 307 states, all explored). A tucked leg (link 1 radial, knee bent 118 deg)
spans 5 to 8 in of height. For each turn there is a band of body heights in which
one tucked leg and the body clear both rails whatever x is
(tests/paper/human_plan/sketch_premises.py prints them): level, 22.25-26.5 in for
leg 1 or 2 but 30.25-33.25 for leg 3, so a level gait must move the body 4 in up or
down between the re-grips of an upper and the lower leg; turned -65 deg, 20.5-24
(leg 1), 24.5-31.75 (leg 2), 26.5-31.75 (leg 3), next to each other at the heights
the legs' reach allows there (mostly 24-27 in). There the period "leg 1, leg 2,
leg 3 one peg on" (legs 1 and 2 ahead, one on each rail, leg 3 behind on the lower
rail) has 64 to 159 valid poses per stance. The first grab onto the right bar's
outer rail exists only for leg 3 from the right bar's inner rail (62 below the
cross bar, or 63 in a stance of 4 poses) with legs 1 and 2 on the upper rail (56
and 66 or 67), the jump at +40 to +60 deg, or with the robot turned over (+125 to
+180 deg): so the crossing turns back through level at the end. Gait and reasons:
tests/paper/human_plan/crossing_premises.py (CROSS) and README.md there, "The
crossing on premises" (numbers: analysis_premises.py).

Written by hand: the gait (which leg to which peg, in which order, in which
posture). The body moves of each re-grip are the fewest moves the kinematic
sketch finds for that one re-grip (crossing_premises.py writes this file). Torque
was never looked at; every step was checked with `amplan --replay`.

Measured (`amplan -r libra -t tests/fixtures/tasks/h_crossbar_3000.yaml
--param libra.model=premises --replay tasks/h_crossbar_human.plan.yaml`,
the actuators' 3000 oz-in saturation): {n} modules, reaches SG2; peak joint torque
{peak} oz-in at step {peak_step}, {peak_where}.
On tasks/h_crossbar.yaml (1500 oz-in) it fails at step {fail1500}, the first
state that needs more than 1500.

Re-grips (step: leg -> peg, body x, y in, theta deg):"""

H_HEADER = """The whole H task on the model "premises" (tasks/h_task.yaml, A through SG1 and
SG2 to B), written by hand around the cross bar's crossing. "premises" is
the default model (no --param needed).

Modules 1-{climb_end}: A to SG1's stance, up the left bar. The level ladder gait (leg 3,
leg 2, leg 1 up a row in turn) would need leg 2 to climb the inner rail, which has no
pegs at y = 24, 30 in; so after leg 3's first row leg 2 crosses to the outer rail
above leg 1 (14) and the robot climbs turned +40 to +75 deg (legs 1 and 2 on the
outer rail, leg 3 on the inner one), leg 3, leg 2, leg 1 up a row in turn; at the top
leg 2 goes back to the inner rail above the gap (26), leg 1 up to 16, and the body
levels off at SG1's pose (-23, 27) in, 0 deg.
Modules {cross_start}-{cross_end}: tasks/h_crossbar_human.plan.yaml, unchanged.
Modules {down_start}-{n}: SG2 to B, down the right bar in the crossing's last posture
(about +90 deg: legs 1 and 2 on the inner rail, leg 3 on the outer one): leg 1 down
a row, leg 2 across the gap (66 to 63), leg 3 down three rows, the body down to B.

Written by hand: the gait (tests/paper/human_plan/crossing_premises.py, CLIMB,
CROSS, DESCEND); the body moves of each re-grip are the fewest the kinematic sketch
finds for it. Torque was never looked at; every step was checked with
`amplan --replay`.

Measured (`amplan -r libra -t tests/fixtures/tasks/h_task_3000.yaml
--param libra.model=premises --replay tasks/h_task_human.plan.yaml`, the
3000 oz-in saturation): {n} modules, all 3 stages; peak joint torque {peak} oz-in at
step {peak_step}, {peak_where}.
On tasks/h_task.yaml (1500 oz-in) it fails at step {fail1500}, the same state.

Re-grips (step: leg -> peg, body x, y in, theta deg):"""

# Filled in from `amplan --replay` (see the headers' commands); the script does not
# measure torque.
WHERE = ('leg 2\'s hip, the body at (20, 30) in, 45 deg, hanging from legs 1\n'
         'and 2 on the upper rail (56, 66) with leg 3 tucked: the move before leg 3 reaches 75')
MEASURED = {
    'cross': dict(peak=2001, peak_step=158, peak_where=WHERE, fail1500=154),
    'h': dict(peak=2001, peak_step=254, peak_where=WHERE + '\n(the cross bar\'s step 158)',
              fail1500=250),
}


def main():
    bar = Board('tasks/h_crossbar.yaml')
    cross, held = build(bar, SG1, CROSS, SG2)
    hdr = CROSS_HEADER.format(n=len(cross), **MEASURED['cross']).split('\n')
    write('tasks/h_crossbar_human.plan.yaml', 'h_crossbar',
          'tasks/h_crossbar.yaml', hdr + table(grabs(bar, SG1, cross)), cross)
    print('cross bar: %d modules' % len(cross))

    h = Board('tasks/h_task.yaml')
    climb, pose, held = h.chain(A[0], A[1], CLIMB)
    assert held == SG1[1], held
    climb += h.path(pose, SG1[0], held)
    pose, held, bad = h.run(SG1[0], SG1[1], cross)
    assert bad is None, bad
    down, end, held2 = h.chain(pose, held, DESCEND)
    down += h.to_goal(end, held2, B_GOAL)
    mods = climb + cross + down
    hdr = H_HEADER.format(n=len(mods), climb_end=len(climb), cross_start=len(climb) + 1,
                          cross_end=len(climb) + len(cross),
                          down_start=len(climb) + len(cross) + 1,
                          **MEASURED['h']).split('\n')
    write('tasks/h_task_human.plan.yaml', 'h_task', 'tasks/h_task.yaml',
          hdr + table(grabs(h, A, mods)), mods)
    print('H: %d modules (climb %d, cross %d, descend %d)' % (len(mods), len(climb), len(cross), len(down)))


if __name__ == '__main__':
    main()
