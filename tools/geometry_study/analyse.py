#!/usr/bin/env python3
"""The geometry study's report (robots/libra/README.md, "The geometry study").

analyse.py OUT [STUDY_PLOT]

Reads OUT/samples.tsv (generate.py) and the sweep's records and plan files under
OUT/sweep/runs/, and writes:
  OUT/geometries.tsv   one row per sample: its parameters, every question's answer
                       (plan / none / unknown / unposed) and the plans' figures
  OUT/findings.md      per finding: where it holds, of the posed samples, and the
                       parameters that decide it (first-order sensitivity); the
                       same figures as TSV in OUT/findings.tsv
  OUT/plots/F*.svg     per finding: the share holding over its two most decisive
                       parameters (STUDY_PLOT, the report's plotting code)
  OUT/choice.md        the default model by the rule, and today's, side by side
  OUT/study.db         (when study.sh made the OMPL database) a table "geometries"
                       beside OMPL's: geometries.tsv's rows
Answers: "plan" (the search found one), "none" (it explored every reachable state:
a proof), "unknown" (it spent its budget or time: no proof either way), "unposed"
(the layout has no valid start stance for the sample).
"""
import glob
import os
import re
import sqlite3
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import generate as G  # noqa: E402

OZIN = 141.6119  # oz-in per N*m
UNITS = {"l1": "m", "R": "m", "spread": "deg", "hip_off": "deg", "knee_off": "deg",
         "stow": "of the knee's travel", "m_link": "kg", "r_link": "m", "r_peg": "in",
         "cols": "in", "pitch": "in"}


def record(path):
    text = open(path).read()
    m = re.search(r"^result: \{(.*)\}$", text, re.M)
    fields = dict(kv.split(": ", 1) for kv in m.group(1).split(", ")) if m else {}
    return fields


def plan_info(path):
    out = {"outcome": "", "modules": []}
    if not os.path.exists(path):
        return out
    for line in open(path):
        if line.startswith("outcome: "):
            out["outcome"] = line[9:].strip().strip('"')
        elif line.startswith("modules: ["):
            out["modules"] = re.findall(r'"([^"]*)"', line)
        elif line.startswith("result: "):
            m = re.search(r"peak_torque: ([0-9.e+-]+)", line)
            out["peak"] = float(m.group(1)) * OZIN if m else None
    return out


def periodic(modules):
    """The legs of the grab modules, a leg's consecutive re-grips merged, repeat
    one cyclic order of the three legs (robots/libra/README.md, the rule)."""
    legs = []
    for mid in modules:
        if len(mid) == 3 and mid[0] in "123" and mid[1:] != "00" and mid[:1] != "0":
            if not legs or legs[-1] != mid[0]:
                legs.append(mid[0])
    if len(legs) < 4 or len(set(legs[:3])) != 3:
        return False
    return all(legs[i] == legs[i - 3] for i in range(3, len(legs)))


def answers(out, samples):
    runs = {}
    for rec in glob.glob(out + "/sweep/runs/*.result.yaml"):
        name = os.path.basename(rec)[:-len("-astar-s1.result.yaml")]
        tag, q = name.split("_", 1)
        r = record(rec)
        info = plan_info(rec.replace(".result.yaml", ".plan.yaml"))
        if r.get("reached") == "true":
            a = "plan"
        elif info["outcome"].startswith("no plan:"):
            a = "none"
        else:
            a = "unknown"
        runs[(int(tag[1:]), q)] = (a, r, info)
    rows = []
    for s in samples:
        i = int(s["sample"])
        row = dict(s)
        for q in G.QUESTIONS:
            posed = (s["h_start"] if q == "h" else s["ladder_start"]) != "none"
            a, r, info = runs.get((i, q), ("unposed" if not posed else "missing", {}, {}))
            row[q] = a
            if a == "plan":
                row[q + "_len"] = r.get("length", "")
                if q in ("ladder", "ladder_norot"):
                    row[q + "_periodic"] = "yes" if periodic(info["modules"]) else "no"
                if q == "h":
                    row["h_peak_ozin"] = "%.0f" % info["peak"]
        rows.append(row)
    return rows


def tri(*conds):
    """Three-valued and: False if any is False, None (unknown) if any is None."""
    if any(c is False for c in conds):
        return False
    return None if any(c is None for c in conds) else True


def yes(row, q):
    return {"plan": True, "none": False}.get(row[q])


def no(row, q):
    return {"plan": False, "none": True}.get(row[q])


def gait(row, q):
    if row[q] != "plan":
        return yes(row, q)
    return row.get(q + "_periodic") == "yes"


FINDINGS = [
    ("P", "premise: the plain ladder climbable without rotation, with a periodic gait",
     lambda r: gait(r, "ladder_norot")),
    ("F1", "1 ladder: a periodic gait (rotation allowed)", lambda r: gait(r, "ladder")),
    ("F2", "2 modified ladder, no 005/006: no plan", lambda r: no(r, "mod_norot")),
    ("F2'", "2 with the paper's logic: no plan without 005/006 on the modified ladder, "
            "but one on the plain ladder", lambda r: tri(no(r, "mod_norot"), yes(r, "ladder_norot"))),
    ("F3", "3 modified ladder with 005/006: a plan", lambda r: yes(r, "mod")),
    ("F4", "4 6-in body step: no plan; a finer one (3 or 1 in): a plan",
     lambda r: tri(no(r, "mod_step6"),
                   True if (yes(r, "mod_step3") or yes(r, "mod")) else
                   (None if None in (yes(r, "mod_step3"), yes(r, "mod")) else False))),
    ("F6", "6 H task with sub-goals: a plan under 1500 oz-in", lambda r: yes(r, "h")),
]


def plausible(row):
    """Posed on the ladder and climbing it (robots/libra/README.md, "plausible")."""
    return row["ladder_start"] != "none" and row["ladder"] == "plan"


def posed(row, fid):
    need = "h_start" if fid == "F6" else "ladder_start"
    return row[need] != "none"


def numeric(name):
    return next(p for p in G.PARAMS if p[0] == name)[1] != "cat"


def bins_of(name, values, k):
    """Bin edges (numeric: k quantile bins) or the levels (categorical)."""
    if not numeric(name):
        return sorted(set(values), key=str)
    vs = sorted(values)
    edges = [vs[min(len(vs) - 1, (len(vs) * j) // k)] for j in range(k)] + [vs[-1]]
    return sorted(set(edges))


def bin_index(name, v, bins):
    if not numeric(name):
        return bins.index(v)
    for j in range(len(bins) - 2, -1, -1):
        if v >= bins[j]:
            return j
    return 0


def value(row, name):
    v = row[name]
    return float(v) if numeric(name) else v


def sensitivity(known, name):
    """First-order index: the share of the holds' variance the parameter's bins explain."""
    ys = [y for _, y in known]
    n = len(ys)
    if n < 2:
        return 0.0
    mean = sum(ys) / n
    var = sum((y - mean) ** 2 for y in ys) / n
    if var == 0:
        return 0.0
    vals = [value(r, name) for r, _ in known]
    bins = bins_of(name, vals, 4)
    groups = {}
    for (r, y), v in zip(known, vals):
        groups.setdefault(bin_index(name, v, bins), []).append(y)
    between = sum(len(g) * (sum(g) / len(g) - mean) ** 2 for g in groups.values()) / n
    return between / var


def plot(out, plotter, fid, title, known, a, b):
    va = [value(r, a) for r, _ in known]
    vb = [value(r, b) for r, _ in known]
    ba, bb = bins_of(a, va, 5), bins_of(b, vb, 3)
    lines = ["title %s: %s" % (fid, title[:110]),
             "xlabel %s%s" % (a, " (%s)" % UNITS[a] if numeric(a) else " (" + ", ".join(
                 "%d = %s" % (j, lv) for j, lv in enumerate(ba)) + ")"),
             "ylabel % of the samples where it holds"]
    for jb in range(max(1, len(bb) - 1) if numeric(b) else len(bb)):
        if not numeric(b) or len(bb) == 1:
            label = "%s = %s" % (b, bb[jb])
        else:
            label = "%s %g..%g" % (b, bb[jb], bb[jb + 1])
        pts = {}
        for (r, y), x, w in zip(known, va, vb):
            if bin_index(b, w, bb) != jb:
                continue
            ja = bin_index(a, x, ba)
            pts.setdefault(ja, []).append((x, y))
        if not pts:
            continue
        lines.append("series " + label)
        for ja in sorted(pts):
            xs = [x for x, _ in pts[ja]]
            ys = [y for _, y in pts[ja]]
            xm = sum(xs) / len(xs) if numeric(a) else ja
            lines.append("%g %g" % (xm, 100.0 * sum(ys) / len(ys)))
    os.makedirs(out + "/plots", exist_ok=True)
    name = fid.replace("'", "b")
    with open("%s/plots/%s.txt" % (out, name), "w") as f:
        f.write("\n".join(lines) + "\n")
    if plotter:
        subprocess.run([plotter, "%s/plots/%s.txt" % (out, name), "%s/plots/%s.svg" % (out, name)],
                       check=True)
    return "plots/%s.svg" % name


def distance(row):
    d = 0.0
    for name, kind, lo, hi, today, _ in G.PARAMS:
        if kind == "cat":
            d += 1 if row[name] != today else 0
        else:
            d += abs(float(row[name]) - today) / (hi - lo)
    return d


def main():
    out = sys.argv[1]
    plotter = sys.argv[2] if len(sys.argv) > 2 else None
    lines = open(out + "/samples.tsv").read().splitlines()
    head = lines[0].split("\t")
    samples = [dict(zip(head, line.split("\t"))) for line in lines[1:]]
    rows = answers(out, samples)
    cols = head + G.QUESTIONS + ["ladder_len", "ladder_periodic", "ladder_norot_len",
                                 "ladder_norot_periodic", "mod_len", "h_len", "h_peak_ozin"]
    with open(out + "/geometries.tsv", "w") as f:
        f.write("\t".join(cols) + "\n")
        for r in rows:
            f.write("\t".join(str(r.get(c, "")) for c in cols) + "\n")
    if os.path.exists(out + "/study.db"):
        # Beside the OMPL tables (one experiment a search): one row a sample.
        db = sqlite3.connect(out + "/study.db")
        db.execute("DROP TABLE IF EXISTS geometries")
        db.execute("CREATE TABLE geometries (%s)" % ", ".join('"%s"' % c for c in cols))
        db.executemany("INSERT INTO geometries VALUES (%s)" % ", ".join("?" * len(cols)),
                       [[str(r.get(c, "")) for c in cols] for r in rows])
        db.commit()
        db.close()
    names = [p[0] for p in G.PARAMS]
    md = ["| finding | holds in X % of plausible samples (range if the unknowns went either way) | "
          "of every posed sample | plausible: holds / no / unknown (unposed) | "
          "most decisive parameters (first-order index, plausible samples) | plot |",
          "| --- | --- | --- | --- | --- | --- |"]
    summary = {}

    def share(vals):
        known = [(r, 1.0 if v else 0.0) for r, v in vals if v is not None]
        h = sum(1 for _, v in vals if v is True)
        unk = sum(1 for _, v in vals if v is None)
        pct = 100.0 * h / len(known) if known else float("nan")
        lo = 100.0 * h / len(vals) if vals else float("nan")
        hi = 100.0 * (h + unk) / len(vals) if vals else float("nan")
        return known, h, len(known) - h, unk, pct, lo, hi

    plaus = [r for r in rows if plausible(r)]
    # Two rows of context first, over their own populations: which samples can
    # stand on the ladder at all (every sample), and which climb it (the posed).
    context = [("A", "(context) the ladder can be posed: a valid start stance, over every sample",
                lambda r: r["ladder_start"] != "none", rows),
               ("B", "(context) the plain ladder is climbed (rotation allowed), over the posed samples",
                lambda r: yes(r, "ladder"), [r for r in rows if r["ladder_start"] != "none"])]
    for fid, title, fn, pop in context:
        known, h, n_no, unk, pct, lo, hi = share([(r, fn(r)) for r in pop])
        s1 = sorted(((sensitivity(known, p), p) for p in names), reverse=True)
        svg = plot(out, plotter, fid, title, known, s1[0][1], s1[1][1]) if known else ""
        md.append("| %s | %.1f %% (%.1f-%.1f %%) | | %d / %d / %d | %s | %s |" % (
            title, pct, lo, hi, h, n_no, unk, ", ".join("%s %.2f" % (p, v) for v, p in s1[:3]), svg))
    for fid, title, fn in FINDINGS:
        vals = [(r, fn(r)) for r in plaus if posed(r, fid)]
        known, h, n_no, unk, pct, lo, hi = share(vals)
        unposed = len(plaus) - len(vals)
        _, _, _, _, all_pct, _, _ = share([(r, fn(r)) for r in rows if posed(r, fid)])
        s1 = sorted(((sensitivity(known, p), p) for p in names), reverse=True)
        svg = plot(out, plotter, fid, title, known, s1[0][1], s1[1][1]) if known else ""
        summary[fid] = (pct, lo, hi, all_pct, h, n_no, unk, unposed, s1[0][1], s1[1][1])
        md.append("| %s | %.1f %% (%.1f-%.1f %%) | %.1f %% | %d / %d / %d (%d) | %s | %s |" % (
            title, pct, lo, hi, all_pct, h, n_no, unk, unposed,
            ", ".join("%s %.2f" % (p, v) for v, p in s1[:3]), svg))
    n_posed = sum(1 for r in rows if r["ladder_start"] != "none")
    n_unk = sum(1 for r in rows if r["ladder_start"] != "none" and r["ladder"] == "unknown")
    md.append("")
    md.append("%d samples: %d posed on the ladder, %d of them plausible (climb the plain ladder), "
              "%d whose ladder climb is unknown." % (len(rows), n_posed, len(plaus), n_unk))
    # The rule (robots/libra/README.md): the premise, every task posed, nearest today's.
    def posed_all(r):
        return r["ladder_start"] != "none" and r["h_start"] != "none"
    step = "periodic gait without rotation"
    ok = [r for r in rows if posed_all(r) and gait(r, "ladder_norot") is True]
    if not ok:
        step = "a plan without rotation (periodicity dropped: no sample had both)"
        ok = [r for r in rows if posed_all(r) and yes(r, "ladder_norot") is True]
    choice = min(ok, key=lambda r: (distance(r), int(r["sample"]))) if ok else None
    today = rows[0]
    cm = ["| | " + " | ".join(names + G.QUESTIONS + ["h_peak_ozin"]) + " |",
          "| --- |" + " --- |" * (len(names) + len(G.QUESTIONS) + 1)]
    for label, r in (("today (sample 0)", today), ("by the rule", choice)):
        if r is None:
            cm.append("| %s | none meets the premises |" % label)
            continue
        cm.append("| %s, sample %s | " % (label, r["sample"]) + " | ".join(
            str(r.get(c, "")) + (" (%s)" % r.get(c + "_periodic") if c in ("ladder", "ladder_norot")
                                 and r.get(c) == "plan" else "")
            for c in names + G.QUESTIONS + ["h_peak_ozin"]) + " |")
    with open(out + "/findings.md", "w") as f:
        f.write("\n".join(md) + "\n")
    with open(out + "/findings.tsv", "w") as f:
        f.write("finding\tholds_pct\tlow_pct\thigh_pct\tposed_pct\tholds\tno\tunknown\tunposed\tfirst\tsecond\n")
        for fid, v in summary.items():
            f.write("%s\t%.1f\t%.1f\t%.1f\t%.1f\t%d\t%d\t%d\t%d\t%s\t%s\n" % ((fid,) + v))
    with open(out + "/choice.md", "w") as f:
        f.write("The rule's step used: %s; %d samples meet it.\n\n" % (step, len(ok)))
        f.write("\n".join(cm) + "\n")
        if choice:
            f.write("\nchosen: sample %s, distance %.3f from today's\n" % (choice["sample"], distance(choice)))
    print("\n".join(md))
    print()
    print(open(out + "/choice.md").read())


if __name__ == "__main__":
    main()
