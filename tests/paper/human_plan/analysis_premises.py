"""The numbers README.md here quotes for the crossing on `premises` ("The crossing on
premises"), from the kinematic sketch (sketch_premises.py; no torque):

1. every stance of the hand-written crossing (crossing_premises.CROSS): its valid body
   poses on the 1-in / 5-deg lattice, their turn range, and its connected regions;
2. every first grab onto the right bar's outer rail (x = 34 in, y = 12..42 in) from a
   stance whose three pegs lie in x = 0..12 in: the stances it can leave, and whether
   one re-grip (release, body moves, swing, grab) gets there from each of their regions.

    python3 tests/paper/human_plan/analysis_premises.py   (about a minute)
"""
import itertools
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sketch_premises import Board, LEGS, components  # noqa: E402
from crossing_premises import CROSS, SG1  # noqa: E402


def turns(S):
    """the turns of poses S as the shortest arc holding them: 'lo..hi deg'"""
    a = sorted({p[2] for p in S})
    if not a:
        return '-'
    gaps = [((a[(i + 1) % len(a)] - a[i]) % 360, i) for i in range(len(a))]
    _, i = max(gaps)                  # the arc starts after the widest gap
    return '%d..%d deg' % (a[(i + 1) % len(a)], a[i])


def main():
    b = Board('tasks/h_crossbar.yaml')
    print('1. the crossing\'s stances (legs 1, 2, 3 on pegs): valid poses, turns, regions')
    held = dict(SG1[1])
    for leg, peg in [(None, None)] + CROSS:
        if leg:
            held[leg] = peg
        S = b.stance(held)
        print('  %-12s %4d poses, %-14s regions %s' % (
            tuple(held[l] for l in LEGS), len(S), turns(S),
            sorted((len(c) for c in components(S)), reverse=True)[:4]))
    print('2. first grabs onto the right bar\'s outer rail')
    inner = sorted(p for p in b.P if 0 <= b.P[p][0] <= 12)
    outer = sorted(p for p in b.P if b.P[p][0] == 34 and 12 <= b.P[p][1] <= 42)
    for pegs in itertools.permutations(inner, 3):
        held = dict(zip(LEGS, pegs))
        S = b.stance(held)
        if not S:
            continue
        for leg in LEGS:
            for o in outer:
                new = dict(held); new[leg] = o
                if not b.stance(new):
                    continue
                ok = [len(c) for c in components(S) if b.regrip(next(iter(c)), held, leg, o)]
                if ok:
                    print('  %-12s (%d poses, %s): leg %d -> %d, from regions of %s poses'
                          % (pegs, len(S), turns(S), leg, o, ok))


if __name__ == '__main__':
    main()
