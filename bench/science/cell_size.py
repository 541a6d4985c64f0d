"""How the tumbler study's IS and its dry/wet change depend on the cell size of eq. 6.11 (tumbler_study.py).

The source gives no cell size ("multiple spot concentration measurements" on a photograph); the runs
use cells of 3 large diameters. `dem mix` recomputes Li's IS of every snapshot in a run's last half at
other cell sizes; per case the mean over those snapshots (± the standard error of 4 block means, or of
the snapshots when there are too few for blocks), per pair the change % (eq. 6.12) at each size, and
the random-mixture floor (the IS a perfectly mixed bed would show in the same cells).
"""
import csv
import io
import math
import os
import subprocess

CELLS = (1.5, 2.0, 3.0, 4.0, 6.0)  # large diameters; the runs' own is 3


def _mean_sem(v):
    """Mean and standard error: of 4 consecutive block means when there are >= 8 values, else of the values."""
    n = len(v)
    if n == 0:
        return float("nan"), float("nan")
    if n >= 8:
        b = [v[k * n // 4:(k + 1) * n // 4] for k in range(4)]
        v = [sum(x) / len(x) for x in b]
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, float("nan")
    return m, math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v))


def scan_case(dem, segs, from_time, cells=CELLS):
    """{cell: {"is_li": (mean, sem), "random_floor": mean, "snapshots": n}} over the snapshots from from_time on."""
    per = {c: {"is_li": [], "random_floor": []} for c in cells}
    for d in segs:
        idx = os.path.join(d, "particles.h5")
        if not os.path.exists(idx):
            continue
        r = subprocess.run([dem, "mix", idx, "--cells", ",".join("%g" % c for c in cells), "--from", "%.17g" % from_time],
                           capture_output=True, text=True, check=True)
        for row in csv.DictReader(io.StringIO(r.stdout)):
            c = float(row["cell_diameters"])
            if math.isfinite(float(row["is_li"])):
                per[c]["is_li"].append(float(row["is_li"]))
                per[c]["random_floor"].append(float(row["random_floor"]))
    out = {}
    for c, v in per.items():
        fl = v["random_floor"]
        out[c] = {"is_li": _mean_sem(v["is_li"]), "random_floor": sum(fl) / len(fl) if fl else float("nan"),
                  "snapshots": len(v["is_li"])}
    return out


def change(dry, wet):
    """eq. 6.12 with its propagated standard error, from (mean, sem) pairs."""
    (d, ds), (w, ws) = dry, wet
    ch = (d - w) / d * 100
    se = 100 * math.hypot(w / d ** 2 * ds, ws / d) if math.isfinite(ds) and math.isfinite(ws) else float("nan")
    return ch, se


def write_tables(scans, pairs, out):
    """cell_size.csv (one row per case and cell size) and cell_size_change_<dry>_<wet>.csv (per pair: the
    change at each size); returns the markdown section and the (label, csv) curves of the change."""
    with open(os.path.join(out, "cell_size.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "cell_diameters", "is_li", "is_li_sem", "random_floor", "snapshots"])
        for case, by in scans.items():
            for c, s in sorted(by.items()):
                w.writerow([case, c, s["is_li"][0], s["is_li"][1], s["random_floor"], s["snapshots"]])
    rows = []
    for dry, wet in pairs:
        if dry in scans and wet in scans:
            for c in sorted(scans[dry]):
                ch, se = change(scans[dry][c]["is_li"], scans[wet][c]["is_li"])
                rows.append({"pair": "%s -> %s" % (dry, wet), "cell_diameters": c, "change_percent": ch, "change_sem": se})
    curves = []  # one CSV per pair (dem_figure draws a file's columns)
    for dry, wet in pairs:
        sel = [r for r in rows if r["pair"] == "%s -> %s" % (dry, wet)]
        if not sel:
            continue
        path = os.path.join(out, "cell_size_change_%s_%s.csv" % (dry, wet))
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["cell_diameters", "change_percent", "change_sem"])
            for r in sel:
                w.writerow([r["cell_diameters"], r["change_percent"], r["change_sem"]])
        curves.append(("%s -> %s" % (dry, wet), path))
    cells = sorted({c for by in scans.values() for c in by})
    md = ["IS (eq. 6.11) against the cell size, over the snapshots of each run's last half (mean ± standard error; "
          "in brackets the random-mixture floor of the same cells):", "",
          "| case | " + " | ".join("%g d" % c for c in cells) + " |", "|---|" + "---|" * len(cells)]
    for case, by in scans.items():
        md.append("| %s | " % case + " | ".join(
            "%.3f ± %.3f (%.3f)" % (by[c]["is_li"][0], by[c]["is_li"][1], by[c]["random_floor"]) for c in cells) + " |")
    for dry, wet in pairs:
        sel = [r for r in rows if r["pair"] == "%s -> %s" % (dry, wet)]
        if sel:
            md.append("| change %% %s -> %s | " % (dry, wet) + " | ".join(
                "%+.1f ± %.1f" % (r["change_percent"], r["change_sem"]) for r in sel) + " |")
    return "\n".join(md) + "\n", curves
