#!/usr/bin/env python3
"""The geometry study's samples (robots/libra/README.md, "The geometry study").

generate.py AMPLAN N OUT [BUDGET H_BUDGET]

Writes OUT/models/gNNN.yaml (one LIBRA model per sample), OUT/tasks/gNNN_*.yaml
(the paper's layouts scaled to the sample's ladder), OUT/samples.tsv (every
parameter of every sample, and whether it could be posed) and OUT/study_sweep.yaml,
the sweep that asks every question (amplan --sweep). Sample 0 is the first
reconstruction and its layout (robots/libra/models/reconstruction.yaml,
tasks/reconstruction/*.yaml); samples 1..N-1 are a scrambled
Halton sequence over the ranges. The start stance of each layout is the first of a
fixed list of candidates that amplan itself accepts (--list-modules). Deterministic:
the same N gives the same files.
"""
import math
import os
import random
import subprocess
import sys

# name, kind, low, high (or levels), today's value, decimals
PARAMS = [
    ("l1", "real", 0.12, 0.20, 0.16, 3),
    ("R", "real", 0.06, 0.14, 0.10, 3),
    ("spread", "real", 45, 75, 60, 0),
    ("layout", "cat", ["Y", "inverted"], None, "Y", None),
    ("hip_off", "real", -20, 20, 0, 0),
    ("knee_off", "real", 0, 20, 10, 0),
    ("pair_knees", "cat", ["up", "down"], None, "up", None),
    ("single_knee", "cat", ["ccw", "cw"], None, "ccw", None),
    ("stow", "real", 0.5, 1.0, 1.0, 2),
    ("m_link", "real", 0.15, 0.40, 0.25, 2),
    ("r_link", "real", 0.005, 0.015, 0.01, 4),
    ("r_peg", "real", 0.125, 0.5, 0.25, 3),   # in
    ("cols", "int", 14, 24, 20, 0),           # in
    ("pitch", "int", 5, 8, 6, 0),             # in
]
TODAY = {p[0]: p[4] for p in PARAMS}
PRIMES = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43]
IN = 0.0254


def halton(i, base, perm):
    """The i-th point of a Halton sequence in base, its digits permuted (0 stays 0)."""
    f, r = 1.0, 0.0
    while i > 0:
        f /= base
        r += f * perm[i % base]
        i //= base
    return r


def sample(n):
    rng = random.Random(19)
    perms = []
    for b in PRIMES:
        p = list(range(1, b))
        rng.shuffle(p)
        perms.append([0] + p)
    out = [dict(TODAY)]
    for i in range(1, n):
        g = {}
        for d, (name, kind, lo, hi, _, dec) in enumerate(PARAMS):
            u = halton(i + 20, PRIMES[d], perms[d])  # skip the first points (all near 0)
            if kind == "cat":
                g[name] = lo[min(int(u * len(lo)), len(lo) - 1)]
            elif kind == "int":
                g[name] = lo + min(int(u * (hi - lo + 1)), hi - lo)
            else:
                v = round(lo + u * (hi - lo), dec)
                g[name] = int(v) if dec == 0 else v
        out.append(g)
    return out


# ---- the robot --------------------------------------------------------------

def legs_of(g):
    """Per leg: hip direction, hip range, knee side (+1 ccw, -1 cw), knee range, stowed."""
    s, h, o = g["spread"], g["hip_off"], g["knee_off"]
    if g["layout"] == "Y":
        dirs = [90 + s, 90 - s, 270]
    else:
        dirs = [270 - s, 270 + s, 90]
    pair = [-1, +1] if g["pair_knees"] == "up" else [+1, -1]
    sides = pair + [+1 if g["single_knee"] == "ccw" else -1]
    hip = [(-55 + h, 55 + h), (-55 - h, 55 - h), (-55, 55)]
    legs = []
    for i in range(3):
        k = sides[i]
        kr = (o, o + 110) if k > 0 else (-o - 110, -o)
        stow_q2 = k * round(o + g["stow"] * 110)
        legs.append({"dir": dirs[i] % 360, "hip": hip[i], "side": k, "knee": kr,
                     "stowed": (0, stow_q2)})
    return legs


def model_text(i, g):
    l1 = g["l1"]
    l2 = round(0.32 - l1, 3)
    lines = [
        "# Geometry study sample %d (tools/geometry_study/generate.py): %s" % (
            i, ", ".join("%s=%s" % (k, g[k]) for k, *_ in PARAMS)),
        "units: {length: m, angle: deg, torque: N*m, mass: kg, force: N}",
        "gravity: 9.81", "total_weight: 40",
        "body: {circumradius: %g}" % g["R"],
        "links:", "  radius: %g" % g["r_link"],
        "  link1: {length: %g, mass: %g, com: 0.5}" % (l1, g["m_link"]),
        "  link2: {length: %g, mass: %g, com: 0.5}" % (l2, g["m_link"]),
        "peg: {radius: %.6g}" % (g["r_peg"] * IN),
        "actuators:",
    ]
    for j in ("hip", "knee"):
        lines.append("  %s: {torque_limit: 21.18, torque_constant: 0.03, gear_ratio: 200, "
                     "winding_resistance: 2.0}" % j)
    lines.append("legs:")
    for L in legs_of(g):
        lines.append("  - {hip_direction: %g, hip_range: [%g, %g], knee_bend: %s, "
                     "knee_range: [%g, %g], stowed: [%g, %g]}" % (
                         L["dir"], L["hip"][0], L["hip"][1], "ccw" if L["side"] > 0 else "cw",
                         L["knee"][0], L["knee"][1], L["stowed"][0], L["stowed"][1]))
    return "\n".join(lines) + "\n"


def ik_margin(g, legs, body, leg, foot):
    """The least margin (deg) of a foot's joint angles to their ranges, or None."""
    L = legs[leg]
    l1, l2 = g["l1"], 0.32 - g["l1"]
    phi = math.radians(L["dir"])
    hx, hy = body[0] + g["R"] * math.cos(phi), body[1] + g["R"] * math.sin(phi)
    dx, dy = foot[0] - hx, foot[1] - hy
    d2 = dx * dx + dy * dy
    c = (d2 - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    if c <= -1 or c >= 1:
        return None
    q2 = L["side"] * math.acos(c)
    q1 = math.atan2(dy, dx) - math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2)) - phi
    q1 = math.degrees(math.atan2(math.sin(q1), math.cos(q1)))
    q2 = math.degrees(q2)
    m = min(q1 - L["hip"][0], L["hip"][1] - q1, q2 - L["knee"][0], L["knee"][1] - q2)
    return m if m >= 0 else None


# ---- the layouts ---------------------------------------------------------------

def ladder_pegs(g, rows, removed=()):
    c, p = g["cols"], g["pitch"]
    pegs = []
    for r in range(rows):
        for k, x in enumerate((-c / 2, c / 2)):
            if k == 1 and r in removed:
                continue
            pegs.append((2 * r + k + 1, x, r * p))
    return pegs


def h_pegs(g):
    c, p = g["cols"], g["pitch"]
    n = max(2, round(24 / p))
    xs = [-12 - c, -12] + [round(-12 + 24 * k / n) for k in range(1, n)] + [12, 12 + c]
    pegs = []
    for col, x in enumerate(xs, start=1):
        inner = col in (2, len(xs) - 1)
        bar = col in (1, 2, len(xs) - 1, len(xs))
        for r in range(10):
            on_rail = r in (3, 6)
            if bar and not (inner and r in (4, 5)) or (not bar and on_rail):
                pegs.append((10 * col + r, x, r * p))
    return pegs


def candidates(g, pegs, cx):
    """Start stances (body y, {leg: peg id}) on the ladder centred at x = cx, best first."""
    legs = legs_of(g)
    p = g["pitch"]
    by_place = {(round(x - cx, 3), round(y, 3)): i for i, x, y in pegs}
    left, right = -g["cols"] / 2, g["cols"] / 2
    # The tasks' own stance (tasks/ladder.yaml), scaled to the pitch, first.
    y0 = round(7 * p / 6)
    if g["layout"] == "Y":
        nominal = {0: (left, 3 * p), 1: (right, 3 * p), 2: (right, 0)}
    else:
        nominal = {0: (left, 0), 1: (right, 0), 2: (right, 3 * p)}
    ranked = []
    for yb in range(1, 4 * p + 1):
        for rp in range(0, 7):
            for r3 in range(0, 7):
                for x3 in (left, right):
                    up_pair = g["layout"] == "Y"
                    if up_pair and not (rp * p > yb > r3 * p):
                        continue
                    if not up_pair and not (rp * p < yb < r3 * p):
                        continue
                    stance = {0: (left, rp * p), 1: (right, rp * p), 2: (x3, r3 * p)}
                    ranked.append((yb, stance))
    seen, scored = set(), []
    for k, (yb, stance) in enumerate([(y0, nominal)] + ranked):
        ids, margin = {}, 1e9
        for leg, (x, y) in stance.items():
            pid = by_place.get((round(x, 3), round(y, 3)))
            m = None if pid is None else ik_margin(g, legs, (0, yb * IN), leg, (x * IN, y * IN))
            if m is None:
                break
            ids[leg + 1] = pid
            margin = min(margin, m)
        else:
            key = (yb, tuple(sorted(ids.items())))
            if key not in seen:
                seen.add(key)
                # The nominal stance first, then the largest joint margin.
                scored.append((k > 0, -margin, yb, ids))
    scored.sort(key=lambda t: t[:3])
    return [(yb, ids) for _, _, yb, ids in scored]


def task_text(name, desc, pegs, start, legs, subgoals, goal, step, exclude, limit):
    lines = ["# Geometry study task (tools/geometry_study/generate.py)",
             "task: %s" % name, "description: %s" % desc, "robot: libra",
             "units: {length: in, angle: deg, torque: oz-in}", "world:", "  pegs:"]
    for i, x, y in pegs:
        lines.append("    - {id: %d, at: [%g, %g]}" % (i, x, y))
    lines += ["start:", "  body: {at: [%g, %g], theta: 0}" % start,
              "  legs: {%s}" % ", ".join("%d: %d" % kv for kv in sorted(legs.items()))]
    if subgoals:
        lines.append("subgoals:")
        for sx, sy in subgoals:
            lines.append("  - body: {at: [%g, %g], tolerance: 1}" % (sx, sy))
    lines += ["goal:", "  body: {at: [%g, %g], tolerance: 1}" % goal,
              "inventory:", "  body_step: %d" % step, "  rotate_step: 5"]
    if exclude:
        lines.append('  exclude: ["005", "006"]')
    lines += ["limits:", "  joint_torque: %d" % limit, "filters: [reach, support]"]
    return "\n".join(lines) + "\n"


def valid(amplan, model, path):
    r = subprocess.run([amplan, "-t", path, "--param", "libra.model=" + model,
                        "--list-modules", "--no-lcm"], stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    return r.returncode == 0, r.stderr.strip().splitlines()[-1:] if r.returncode else []


def pose(amplan, model, tmp, cands, write, tries=12):
    """The first candidate amplan accepts: (yb, legs), or None."""
    for yb, ids in cands[:tries]:
        with open(tmp, "w") as f:
            f.write(write(yb, ids))
        if valid(amplan, model, tmp)[0]:
            return yb, ids
    return None


QUESTIONS = ["ladder", "ladder_norot", "mod", "mod_norot", "mod_step6", "mod_step3", "h"]


def main():
    amplan, n, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    budget = int(sys.argv[4]) if len(sys.argv) > 4 else 200000
    h_budget = int(sys.argv[5]) if len(sys.argv) > 5 else 60000
    os.makedirs(out + "/models", exist_ok=True)
    os.makedirs(out + "/tasks", exist_ok=True)
    samples = sample(n)
    rows, tasks, entries = [], [], []
    tmp = out + "/tasks/.candidate.yaml"
    for i, g in enumerate(samples):
        tag = "g%03d" % i
        model = "%s/models/%s.yaml" % (out, tag)
        with open(model, "w") as f:
            f.write(model_text(i, g))
        p = g["pitch"]
        # Ladder and modified ladder: one layout, at least one row above the
        # modified ladder's goal (tasks/ladder.yaml's 9 rows for today's).
        lad = ladder_pegs(g, 12)
        cands = candidates(g, lad, 0)

        def ladder_of(yb, rows, removed):
            return ladder_pegs(g, rows, removed)

        def rows_for(yb):
            return max(9, (yb + 6 * p) // p + 2)

        def w_lad(yb, ids):
            return task_text(tag + "_check", "geometry study", ladder_of(yb, rows_for(yb), ()), (0, yb), ids,
                             None, (0, yb + 4 * p), 1, False, 3000)
        st = pose(amplan, model, tmp, cands, w_lad)
        hp = h_pegs(g)
        cx = -12 - g["cols"] / 2
        hc = candidates(g, hp, cx)

        def w_h(yb, ids):
            return task_text(tag + "_check", "geometry study", hp, (cx, yb), ids, [(cx, 4.5 * p), (-cx, 4.5 * p)],
                             (-cx, yb), 1, False, 1500)
        sh = pose(amplan, model, tmp, hc, w_h)
        row = dict(g)
        row["sample"] = i
        row["ladder_start"] = "%d:%s" % (st[0], ",".join("%d" % st[1][k] for k in (1, 2, 3))) if st else "none"
        row["h_start"] = "%d:%s" % (sh[0], ",".join("%d" % sh[1][k] for k in (1, 2, 3))) if sh else "none"
        rows.append(row)
        mine = []
        if st:
            yb, ids = st
            rows_n = rows_for(yb)
            # Four pegs removed from the right column, the four rows above the
            # start's highest peg (tasks/modified_ladder.yaml: rows 4..7 above row 3).
            top = max(y for i, x, y in lad if i in ids.values()) // p
            gap = tuple(range(top + 1, top + 5))
            specs = [("ladder", (), 4, 1, False), ("ladder_norot", (), 4, 1, True),
                     ("mod", gap, 6, 1, False), ("mod_norot", gap, 6, 1, True),
                     ("mod_step6", gap, 6, 6, False), ("mod_step3", gap, 6, 3, False)]
            for q, removed, up, step, norot in specs:
                path = "%s/tasks/%s_%s.yaml" % (out, tag, q)
                with open(path, "w") as f:
                    f.write(task_text("%s_%s" % (tag, q), "geometry study", ladder_of(yb, rows_n, removed),
                                      (0, yb), ids, None, (0, yb + up * p), step, norot, 3000))
                mine.append(path)
        hpath = None
        if sh:
            yb, ids = sh
            hpath = "%s/tasks/%s_h.yaml" % (out, tag)
            with open(hpath, "w") as f:
                f.write(w_h(yb, ids).replace(tag + "_check", tag + "_h"))
        tasks += mine + ([hpath] if hpath else [])
        if mine:
            entries.append("  - {name: astar, tasks: [%s], params: {libra.model: %s, astar.anytime: 0, "
                           "astar.max_states: %d}}" % (", ".join(mine), model, budget))
        if hpath:
            entries.append("  - {name: astar, tasks: [%s], params: {libra.model: %s, astar.weight: 10, "
                           "astar.anytime: 0, astar.max_states: %d}}" % (hpath, model, h_budget))
    if os.path.exists(tmp):
        os.remove(tmp)
    names = [p[0] for p in PARAMS]
    with open(out + "/samples.tsv", "w") as f:
        f.write("\t".join(["sample"] + names + ["ladder_start", "h_start"]) + "\n")
        for r in rows:
            f.write("\t".join(str(r[k]) for k in ["sample"] + names + ["ladder_start", "h_start"]) + "\n")
    with open(out + "/study_sweep.yaml", "w") as f:
        f.write("# The geometry study's searches (tools/geometry_study/generate.py writes this file).\n")
        f.write("sweep: geometry_study\nrobot: libra\njobs: 1\ntime_limit: 40\n")
        f.write("tasks: [%s]\n" % ", ".join(tasks))
        f.write("planners:\n" + "\n".join(entries) + "\n")
    posed = sum(1 for r in rows if r["ladder_start"] != "none")
    print("geometry study: %d samples, %d with a ladder start, %d with an H start, %d searches"
          % (n, posed, sum(1 for r in rows if r["h_start"] != "none"), len(tasks)))


if __name__ == "__main__":
    main()
