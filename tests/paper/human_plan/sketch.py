"""A kinematic sketch of LIBRA on the H task's pegboard, in inches and degrees.

It mirrors what robots/libra checks for a state (the first reconstruction's numbers, robots/libra/models/reconstruction.yaml): each held
leg's inverse kinematics within its joint ranges, no link or body within the
peg clearance of another peg, a free leg tucked at its stowed angles, and a
leg's joint-linear swing from the tuck to a peg (the knots between, as
libra_plugin.c's check_swing). It knows nothing of torques, power or stability
and ignores link-to-link contact: amplan --replay is the judge of every plan.

Used to write the H task's comparison plan (tasks/reconstruction/h_task_human.plan.yaml);
see README.md here.
"""
import math
from collections import deque
import functools

L = 0.16 / 0.0254             # link length, both links
R = 0.10 / 0.0254             # centroid to hip
HIP = {1: 150, 2: 30, 3: 270}  # hip directions, body frame
CW = {1: True, 2: False, 3: False}  # knee bend side
TUCK = {1: (0, -120), 2: (0, 120), 3: (0, 120)}
CLR = 0.25 + 0.3937           # peg radius + link radius (Box2D's polygon skin is the same for the body)
SWING_KNOTS = 8

# tasks/h_task.yaml's pegs: id = 10 * column + row
COLS = {1: -32, 2: -12, 3: -6, 4: 0, 5: 6, 6: 12, 7: 32}
PEGS = {10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 26, 27, 28, 29, 33, 36, 43, 46,
        53, 56, 60, 61, 62, 63, 66, 67, 68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79}
P = {p: (COLS[p // 10], 6 * (p % 10)) for p in PEGS}

# the body moves, as modules 001-006 (inventory body_step 1 in, rotate_step 5 deg)
MOVES = {'001': (1, 0, 0), '002': (-1, 0, 0), '003': (0, 1, 0), '004': (0, -1, 0),
         '005': (0, 0, 5), '006': (0, 0, -5)}


def hip(body, th, leg):
    a = math.radians(th + HIP[leg])
    return body[0] + R * math.cos(a), body[1] + R * math.sin(a)


def ik(body, th, leg, peg):
    """(q1, q2) in degrees for leg's foot on peg, or None out of reach or range"""
    hx, hy = hip(body, th, leg)
    dx, dy = P[peg][0] - hx, P[peg][1] - hy
    d = math.hypot(dx, dy)
    if d > 2 * L:
        return None
    b = math.degrees(2 * math.acos(d / (2 * L)))
    phi = math.degrees(math.atan2(dy, dx))
    l1 = phi + b / 2 if CW[leg] else phi - b / 2
    q1 = (l1 - th - HIP[leg] + 180) % 360 - 180
    if not (10 <= b <= 120 and abs(q1) <= 55):
        return None
    return q1, (-b if CW[leg] else b)


def points(body, th, leg, q):
    h = hip(body, th, leg)
    a1 = math.radians(th + HIP[leg] + q[0]); a2 = a1 + math.radians(q[1])
    k = (h[0] + L * math.cos(a1), h[1] + L * math.sin(a1))
    return h, k, (k[0] + L * math.cos(a2), k[1] + L * math.sin(a2))


def seg_d(p, a, b):
    vx, vy = b[0] - a[0], b[1] - a[1]
    t = max(0, min(1, ((p[0] - a[0]) * vx + (p[1] - a[1]) * vy) / (vx * vx + vy * vy)))
    return math.hypot(p[0] - a[0] - t * vx, p[1] - a[1] - t * vy)


def body_clear(body, th):
    v = [hip(body, th, l) for l in (1, 2, 3)]
    for pid in PEGS:
        pp = P[pid]
        if math.hypot(pp[0] - body[0], pp[1] - body[1]) > R + 1:
            continue
        inside = all((v[(i + 1) % 3][0] - v[i][0]) * (pp[1] - v[i][1]) -
                     (v[(i + 1) % 3][1] - v[i][1]) * (pp[0] - v[i][0]) > 0 for i in range(3))
        if inside or min(seg_d(pp, v[i], v[(i + 1) % 3]) for i in range(3)) < CLR:
            return False
    return True


@functools.lru_cache(maxsize=None)
def _ok(body, th, legs):
    if not body_clear(body, th):
        return False
    held = 0
    for leg, peg in legs:
        q = TUCK[leg] if peg is None else ik(body, th, leg, peg)
        if q is None:
            return False
        held += peg is not None
        h, k, f = points(body, th, leg, q)
        for pid in PEGS:
            if seg_d(P[pid], h, k) < CLR or (pid != peg and seg_d(P[pid], k, f) < CLR):
                return False
    return held >= 2


def ok(pose, legs):
    """pose (x, y, theta) valid with legs {leg: peg or None (tucked)}"""
    return _ok(pose[:2], pose[2], tuple(sorted(legs.items())))


@functools.lru_cache(maxsize=None)
def swing_clear(pose, leg, peg):
    q = ik(pose[:2], pose[2], leg, peg)
    if q is None:
        return False
    q0 = TUCK[leg]
    for i in range(1, SWING_KNOTS):
        t = i / SWING_KNOTS
        h, k, f = points(pose[:2], pose[2], leg, (q0[0] + t * (q[0] - q0[0]), q0[1] + t * (q[1] - q0[1])))
        for pid in PEGS:
            pp = P[pid]
            if seg_d(pp, h, k) < CLR:
                return False
            if seg_d(pp, k, f) < CLR and not (pid == peg and math.hypot(f[0] - pp[0], f[1] - pp[1]) <= CLR):
                return False
    return True


def step(pose, d):
    return (pose[0] + d[0], pose[1] + d[1], pose[2] + d[2])


_comps = {}


def component(legs, pose):
    """(index, size) of the connected region of valid body poses holding legs that holds pose"""
    key = tuple(sorted(legs.items()))
    if key not in _comps:
        held = [P[v] for v in legs.values() if v is not None]
        xs = range(int(max(h[0] for h in held) - 17), int(min(h[0] for h in held) + 18))
        ys = range(int(max(h[1] for h in held) - 17), int(min(h[1] for h in held) + 18))
        left = {(x, y, th) for th in range(-180, 180, 5) for x in xs for y in ys if ok((x, y, th), legs)}
        cs = []
        while left:
            s = left.pop(); c = {s}; todo = [s]
            while todo:
                p = todo.pop()
                for d in MOVES.values():
                    n = step(p, d)
                    n = (n[0], n[1], (n[2] + 180) % 360 - 180)
                    if n in left:
                        left.remove(n); c.add(n); todo.append(n)
            cs.append(c)
        _comps[key] = cs
    w = (pose[0], pose[1], (pose[2] + 180) % 360 - 180)
    for i, c in enumerate(_comps[key]):
        if w in c:
            return i, len(c)
    return None, 0


def regrips(pose, legs, leg, peg, box=9):
    """Every way to move `leg` to `peg`: body moves holding every grip, release, body moves
    with the leg tucked, grab. One shortest module list per connected region it can end in:
    [(end pose, modules)]."""
    free = dict(legs); free[leg] = None
    new = dict(legs); new[leg] = peg
    release, grab = '%d00' % leg, '%d%02d' % (leg, peg)
    start = (tuple(pose), 0); prev = {start: None}; todo = deque([start]); found = {}
    while todo:
        st = todo.popleft(); p, phase = st
        if phase == 1 and ok(p, new) and swing_clear(p, leg, peg):
            ci = component(new, p)[0]
            if ci not in found:
                mods = [grab]; s = st
                while prev[s]:
                    s, m = prev[s]; mods.append(m)
                found[ci] = (p, mods[::-1])
        nxt = []
        if phase == 0 and ok(p, free):
            nxt.append(((p, 1), release))
        for m, d in MOVES.items():
            n = step(p, d)
            if abs(n[0] - pose[0]) <= box and abs(n[1] - pose[1]) <= box and ok(n, legs if phase == 0 else free):
                nxt.append(((n, phase), m))
        for s, m in nxt:
            if s not in prev:
                prev[s] = (st, m); todo.append(s)
    return list(found.values())


def moves(pose, legs, reach=20):
    """every single re-grip from here: [(leg, old peg, new peg, end pose, new legs, modules)]"""
    out = []
    for leg, peg in legs.items():
        if peg is None or sum(v is not None for v in legs.values()) < 3:
            continue
        for pid in sorted(PEGS - set(legs.values())):
            if math.hypot(P[pid][0] - pose[0], P[pid][1] - pose[1]) > reach:
                continue
            for end, mods in regrips(pose, legs, leg, pid):
                new = dict(legs); new[leg] = pid
                out.append((leg, peg, pid, end, new, mods))
    return out


def body_path(pose, legs, goal, tol=0.5):
    """body moves holding every grip to within tol in of goal (x, y): modules, or None"""
    start = tuple(pose); prev = {start: None}; todo = deque([start])
    while todo:
        p = todo.popleft()
        if math.hypot(p[0] - goal[0], p[1] - goal[1]) <= tol:
            mods = []
            while prev[p]:
                p, m = prev[p]; mods.append(m)
            return mods[::-1]
        for m, d in MOVES.items():
            n = step(p, d)
            if n not in prev and ok(n, legs):
                prev[n] = (p, m); todo.append(n)
    return None
