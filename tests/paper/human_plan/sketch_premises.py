"""A kinematic sketch of LIBRA's `premises` model (robots/libra/models/premises.yaml)
on a task's pegboard, in inches and degrees.

sketch.py's idea with premises' numbers, and closer to what robots/libra checks,
since the crossing written with it (tasks/h_crossbar_human.plan.yaml) grabs
straight from peg to peg: each held leg's inverse kinematics within its joint ranges;
no link or body within clearance of a peg (the held foot's own peg excepted); no
link within clearance of another leg's link or of the body (Box2D checks every pair
of bodies that no joint joins); a released leg tucked at its stowed angles; and a
leg's joint-linear swing from where it is (on a peg or tucked) to its new peg,
checked at the knots between (libra_plugin.c's check_swing, 8 samples). It knows
nothing of torques or stability: `amplan --replay` is the judge of every plan.

Run as a script it prints the analysis of the README's section "The crossing on
premises": the tucked legs' extents against the rails for every body turn.
"""
import math
import os
import re
import sys
from collections import deque

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sketch import seg_d as seg_pt  # noqa: E402  (a point's distance to a segment)

IN = 0.0254
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..', '..', '..'))
NUM = r'(-?[0-9.]+)'


def _find(pattern, text, what):
    m = re.search(pattern, text)
    if not m:
        sys.exit('sketch_premises: no %s in the model file' % what)
    return m.groups()


# The model's numbers, read from its file with the standard library only: comments
# dropped, then each key found by name, in block or flow style (a model file that
# nests them otherwise needs this reader changed).
with open(os.path.join(ROOT, 'robots/libra/models/premises.yaml')) as f:
    _M = re.sub(r'#[^\n]*', '', f.read())
L1 = float(_find(r'link1:\s*\{\s*length: ' + NUM, _M, 'link1 length')[0]) / IN   # 7.638 in
L2 = float(_find(r'link2:\s*\{\s*length: ' + NUM, _M, 'link2 length')[0]) / IN   # 4.961 in
R = float(_find(r'circumradius: ' + NUM, _M, 'circumradius')[0]) / IN              # 3.740 in
RL = float(_find(r'links:\s*\{?\s*radius: ' + NUM, _M, 'link radius')[0]) / IN    # 0.252 in
RP = float(_find(r'peg:\s*\{?\s*radius: ' + NUM, _M, 'peg radius')[0]) / IN      # 0.441 in
CLR = RP + RL                                 # link to peg centre: 0.693 in
LEGS = (1, 2, 3)
_legs = re.split(r'\n\s*- ', _M[_M.index('legs:'):])[1:]
if len(_legs) != 3:
    sys.exit('sketch_premises: the model file does not give three legs as expected')


def _leg(text, key, n):
    """key's value (n numbers, or a word for n == 0) in one leg's text"""
    if n == 0:
        return _find(key + r': (cw|ccw)', text, key)[0]
    pat = key + r': ' + (r'\[' + ', '.join([NUM] * n) + r'\]' if n > 1 else NUM)
    return tuple(float(v) for v in _find(pat, text, key))


HIP = {i + 1: _leg(t, 'hip_direction', 1)[0] for i, t in enumerate(_legs)}      # 145, 35, 270
HIP_RANGE = {i + 1: _leg(t, 'hip_range', 2) for i, t in enumerate(_legs)}
KNEE_RANGE = {i + 1: _leg(t, 'knee_range', 2) for i, t in enumerate(_legs)}
BEND = {i + 1: (-1 if _leg(t, 'knee_bend', 0) == 'cw' else 1) for i, t in enumerate(_legs)}
TUCK = {i + 1: _leg(t, 'stowed', 2) for i, t in enumerate(_legs)}
SWING_SAMPLES = 8
MOVES = {'001': (1, 0, 0), '002': (-1, 0, 0), '003': (0, 1, 0), '004': (0, -1, 0),
         '005': (0, 0, 5), '006': (0, 0, -5)}


def load_pegs(task):
    """{peg id: (x, y)} of a task file written in inches, as tasks/*.yaml are"""
    with open(os.path.join(ROOT, task)) as f:
        t = f.read()
    if not re.search(r'units: \{length: in\b', t):
        sys.exit('sketch_premises: %s is not written in inches' % task)
    pegs = re.findall(r'\{id: (\d+), at: \[' + NUM + ', ' + NUM + r'\]\}', t)
    return {int(i): (float(x), float(y)) for i, x, y in pegs}, t


def wrap(a):
    return (a + 180) % 360 - 180


def hip(pose, leg):
    a = math.radians(pose[2] + HIP[leg])
    return pose[0] + R * math.cos(a), pose[1] + R * math.sin(a)


def ik(pose, leg, at):
    """(q1, q2) in degrees for leg's foot at `at`, or None out of reach or range"""
    hx, hy = hip(pose, leg)
    dx, dy = at[0] - hx, at[1] - hy
    d = math.hypot(dx, dy)
    if d > L1 + L2 or d < abs(L1 - L2):
        return None
    c = max(-1.0, min(1.0, (d * d - L1 * L1 - L2 * L2) / (2 * L1 * L2)))
    q2 = BEND[leg] * math.acos(c)
    q1 = math.degrees(math.atan2(dy, dx) - math.atan2(L2 * math.sin(q2), L1 + L2 * math.cos(q2)))
    q1 = wrap(q1 - pose[2] - HIP[leg])
    q2 = math.degrees(q2)
    k, h = KNEE_RANGE[leg], HIP_RANGE[leg]
    if not (k[0] <= q2 <= k[1] and h[0] <= q1 <= h[1]):
        return None
    return q1, q2


def points(pose, leg, q):
    """hip, knee, foot"""
    h = hip(pose, leg)
    a1 = math.radians(pose[2] + HIP[leg] + q[0])
    a2 = a1 + math.radians(q[1])
    k = (h[0] + L1 * math.cos(a1), h[1] + L1 * math.sin(a1))
    return h, k, (k[0] + L2 * math.cos(a2), k[1] + L2 * math.sin(a2))


def _cross(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def seg_seg(a, b, c, d):
    if (_cross(a, b, c) > 0) != (_cross(a, b, d) > 0) and (_cross(c, d, a) > 0) != (_cross(c, d, b) > 0):
        return 0.0
    return min(seg_pt(a, c, d), seg_pt(b, c, d), seg_pt(c, a, b), seg_pt(d, a, b))


def tri(pose):
    return [hip(pose, l) for l in LEGS]


def in_tri(p, v):
    s = [_cross(v[i], v[(i + 1) % 3], p) for i in range(3)]
    return all(x > 0 for x in s) or all(x < 0 for x in s)


def seg_tri(a, b, v):
    if in_tri(a, v) or in_tri(b, v):
        return 0.0
    return min(seg_seg(a, b, v[i], v[(i + 1) % 3]) for i in range(3))


class Board:
    def __init__(self, task):
        self.P, self.task = load_pegs(task)
        self._reach, self._stance = {}, {}

    def hits(self, pose, q, held, swing=None):
        """What touches what at (pose, q {leg: (q1, q2)}) with pegs held {leg: peg or None};
        swing = (leg, pegs near its foot) as check_swing's ignore list. [] if nothing."""
        out = []
        v = tri(pose)
        pts = {l: points(pose, l, q[l]) for l in LEGS}
        for pid, pp in self.P.items():
            if math.hypot(pp[0] - pose[0], pp[1] - pose[1]) > R + L1 + L2 + 2:
                continue
            if in_tri(pp, v) or min(seg_pt(pp, v[i], v[(i + 1) % 3]) for i in range(3)) < RP:
                out.append(('body', pid))
            for l in LEGS:
                h, k, f = pts[l]
                if seg_pt(pp, h, k) < CLR:
                    out.append(('%d.1' % l, pid))
                if seg_pt(pp, k, f) < CLR and held.get(l) != pid:
                    if swing and swing[0] == l and pid in swing[1] and math.hypot(f[0] - pp[0], f[1] - pp[1]) <= CLR:
                        continue
                    out.append(('%d.2' % l, pid))
        for l in LEGS:
            h, k, f = pts[l]
            if seg_tri(k, f, v) < RL:
                out.append(('%d.2' % l, 'body'))
            for m in LEGS:
                if m <= l:
                    continue
                for i, (a, b) in enumerate(((h, k), (k, f))):
                    for j, (c, d) in enumerate(((pts[m][0], pts[m][1]), (pts[m][1], pts[m][2]))):
                        if seg_seg(a, b, c, d) < 2 * RL:
                            out.append(('%d.%d' % (l, i + 1), '%d.%d' % (m, j + 1)))
        return out

    def angles(self, pose, held):
        q = {}
        for l in LEGS:
            if held[l] is None:
                q[l] = TUCK[l]
            else:
                q[l] = ik(pose, l, self.P[held[l]])
                if q[l] is None:
                    return None
        return q

    def ok(self, pose, held, why=False):
        """valid state: held legs reach, nothing touches, two legs or more hold"""
        if sum(v is not None for v in held.values()) < 2:
            return 'fewer than two legs hold' if why else False
        q = self.angles(pose, held)
        if q is None:
            return 'a held leg is out of reach or range' if why else False
        h = self.hits(pose, q, held)
        return (h or None) if why else not h

    def swing(self, pose, held, qnow, leg, peg, why=False):
        """leg's joint-linear swing from qnow[leg] to peg, the others as held"""
        qt = ik(pose, leg, self.P[peg])
        if qt is None:
            return 'out of reach or range' if why else False
        near = {peg} | ({held[leg]} if held[leg] is not None else set())
        h2 = dict(held); h2[leg] = None
        q = dict(qnow)
        q0 = qnow[leg]
        for i in range(1, SWING_SAMPLES):
            s = i / SWING_SAMPLES
            q[leg] = (q0[0] + s * (qt[0] - q0[0]), q0[1] + s * (qt[1] - q0[1]))
            h = self.hits(pose, q, h2, swing=(leg, near))
            if h:
                return ('knot %d: %s' % (i, h)) if why else False
        return None if why else True

    def run(self, pose, held, modules, verbose=False):
        """Apply modules as libra_plugin.c does (no statics): (pose, held, None) or
        (pose, held, (step, module, why)) at the first failure."""
        pose = tuple(pose); held = dict(held)
        q = self.angles(pose, held)
        for n, m in enumerate(modules, 1):
            if m in MOVES:
                d = MOVES[m]
                pose = (pose[0] + d[0], pose[1] + d[1], wrap(pose[2] + d[2]))
                q = self.angles(pose, held)
                if q is None:
                    return pose, held, (n, m, 'a held leg cannot follow')
            elif m[1:] == '00':
                leg = int(m[0]); held[leg] = None; q[leg] = TUCK[leg]
            else:
                leg, peg = int(m[0]), int(m[1:])
                if peg in held.values():
                    return pose, held, (n, m, 'peg held')
                w = self.swing(pose, held, q, leg, peg, why=True)
                if w:
                    return pose, held, (n, m, 'swing: %s' % (w,))
                held[leg] = peg; q[leg] = ik(pose, leg, self.P[peg])
            w = self.ok(pose, held, why=True)
            if w:
                return pose, held, (n, m, w)
            if verbose:
                print(n, m, pose, held)
        return pose, held, None

    def poses(self, held, xs, ys, ths=range(-180, 180, 5)):
        return {(x, y, t) for t in ths for x in xs for y in ys if self.ok((x, y, t), held)}

    def path(self, start, goal, held, box=None):
        """shortest body moves holding `held` from pose start to pose goal: modules or None"""
        start, goal = tuple(start), tuple(goal)
        prev = {start: None}; todo = deque([start])
        while todo:
            p = todo.popleft()
            if p == goal:
                mods = []
                while prev[p]:
                    p, m = prev[p]; mods.append(m)
                return mods[::-1]
            for m, d in MOVES.items():
                n = (p[0] + d[0], p[1] + d[1], wrap(p[2] + d[2]))
                if n in prev or (box and not box(n)) or not self.ok(n, held):
                    continue
                prev[n] = (p, m); todo.append(n)
        return None


    # ---- stances: the valid body poses holding given pegs, and one re-grip between them ----

    def reach(self, leg, peg):
        """body poses (1-in, 5-deg lattice) from which leg reaches peg within its ranges"""
        key = (leg, peg)
        if key not in self._reach:
            px, py = self.P[peg]
            self._reach[key] = {(x, y, th) for x in range(int(px) - 17, int(px) + 18)
                                for y in range(int(py) - 17, int(py) + 18)
                                for th in range(-180, 180, 5) if ik((x, y, th), leg, (px, py))}
        return self._reach[key]

    def stance(self, held):
        """every valid body pose holding `held` {leg: peg or None}"""
        key = tuple(sorted(held.items()))
        if key not in self._stance:
            s = None
            for leg, peg in held.items():
                if peg is not None:
                    s = self.reach(leg, peg) if s is None else s & self.reach(leg, peg)
            self._stance[key] = {p for p in s if self.ok(p, held)}
        return self._stance[key]

    def regrip(self, pose, held, leg, peg):
        """Every way to move `leg` to `peg` from pose: body moves holding every grip, release,
        body moves with the leg tucked, grab. One shortest module list per connected region
        of the new stance it can end in: [(end pose, modules, region size)]."""
        free = dict(held); free[leg] = None
        new = dict(held); new[leg] = peg
        SA, SF, SN = self.stance(held), self.stance(free), self.stance(new)
        regions = components(SN)
        start = (tuple(pose), 0); prev = {start: None}; todo = deque([start]); found = {}
        while todo:
            s = todo.popleft(); p, phase = s
            if phase == 1 and p in SN and self.swing(p, free, self.angles(p, free), leg, peg):
                ci = next(i for i, c in enumerate(regions) if p in c)
                if ci not in found:
                    mods = ['%d%02d' % (leg, peg)]; x = s
                    while prev[x]:
                        x, m = prev[x]; mods.append(m)
                    found[ci] = (p, mods[::-1], len(regions[ci]))
            nxt = [((p, 1), '%d00' % leg)] if phase == 0 and p in SF else []
            for m, d in MOVES.items():
                n = (p[0] + d[0], p[1] + d[1], wrap(p[2] + d[2]))
                if n in (SA if phase == 0 else SF):
                    nxt.append(((n, phase), m))
            for x, m in nxt:
                if x not in prev:
                    prev[x] = (s, m); todo.append(x)
        return list(found.values())

    def chain(self, pose, held, gait, log=None):
        """The re-grips `gait` [(leg, peg)] in order from pose, each by regrip(); where a
        re-grip can end in several regions of its stance, the largest first, then the
        others (back-tracking within the given gait only). (modules, end pose, held) or None."""
        if not gait:
            return [], tuple(pose), dict(held)
        leg, peg = gait[0]
        ends = sorted(self.regrip(pose, held, leg, peg), key=lambda e: -e[2])
        if log is not None:
            log.append((dict(held), tuple(pose), leg, peg, [(e, len(m), n) for e, m, n in ends]))
        for end, mods, _ in ends:
            new = dict(held); new[leg] = peg
            rest = self.chain(end, new, gait[1:], log)
            if rest:
                return mods + rest[0], rest[1], rest[2]
        return None

    def to_goal(self, pose, held, goal, tol=1.0):
        """fewest body moves holding `held` to within tol of goal (x, y): modules or None"""
        targets = [p for p in self.stance(held) if math.hypot(p[0] - goal[0], p[1] - goal[1]) <= tol + 1e-9]
        best = None
        for t in sorted(targets):
            m = self.path(pose, t, held)
            if m is not None and (best is None or len(m) < len(best)):
                best = m
        return best


def components(poses):
    """the connected regions of a set of body poses under the body moves 001-006"""
    left = set(poses); out = []
    while left:
        s = left.pop(); c = {s}; todo = [s]
        while todo:
            p = todo.pop()
            for d in MOVES.values():
                n = (p[0] + d[0], p[1] + d[1], wrap(p[2] + d[2]))
                if n in left:
                    left.remove(n); c.add(n); todo.append(n)
        out.append(c)
    return out


def tucked_extent(th, leg):
    """lowest and highest y of leg's tucked links about the centroid, body turned th"""
    ys = [p[1] for p in points((0, 0, th), leg, TUCK[leg])]
    return min(ys), max(ys)


def rails_clear(th, legs, rails=(18, 36), step=0.25):
    """body heights (in, on a `step` grid between the rails) at which the body and the
    tucked `legs` clear both rails' lines by the clearance whatever x is: [(lo, hi)]"""
    bad = []
    v = [points((0, 0, th), l, (0, 0))[0] for l in LEGS]
    lo, hi = min(p[1] for p in v), max(p[1] for p in v)
    for r in rails:
        bad.append((r - hi - RP, r - lo + RP))        # the body (no skin) and a peg
    for l in legs:
        lo, hi = tucked_extent(th, l)
        for r in rails:
            bad.append((r - hi - CLR, r - lo + CLR))  # a tucked link and a peg
    out = []
    y = rails[0]
    while y <= rails[1] + 1e-9:
        if all(not (a < y < b) for a, b in bad):
            if out and abs(y - out[-1][1] - step) < 1e-9:
                out[-1][1] = y
            else:
                out.append([y, y])
        y += step
    return [tuple(x) for x in out]


if __name__ == '__main__':
    print('l1 %.3f in, l2 %.3f in, R %.3f in, clearance link-peg %.3f in, body-peg %.3f in'
          % (L1, L2, R, CLR, RP))
    print('rails at y = 18 and 36 in. Body heights clearing both rails for every x:')
    print('theta  tucked y extent about the centroid (in): leg 1, leg 2, leg 3;'
          ' with leg 1 / 2 / 3 tucked; all three')
    for th in range(-180, 180, 5):
        e = [tucked_extent(th, l) for l in LEGS]
        bands = [rails_clear(th, (l,)) for l in LEGS] + [rails_clear(th, LEGS)]
        print('%4d  ' % th + '  '.join('[%6.2f, %6.2f]' % x for x in e) + '  ' +
              ' / '.join(' '.join('%g-%g' % b for b in bs) or '-' for bs in bands))
    sys.exit(0)
