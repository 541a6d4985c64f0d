#!/usr/bin/env python3
"""How far the long shear-cell runs have got, finished or not (the study's tables show finished
runs only): IS (eq. 6.11, `is_li`) and the small/large centre-of-mass height ratio averaged over
spans of sheared time, from every segment of each case (carried ones included).

    bench/science/shear_progress.py [--runs runs/science/shear] [--span 2] [--out docs/science/shear/progress.csv]
    bench/science/shear_progress.py --travel 0.01 [--upto 0.06]   # the committed is_<case>.csv, by lid travel

Prints a markdown table (one row per case, one column per span) and writes the same numbers as CSV
(case, span_start_s, span_end_s, rows, is_li, small_height_ratio, lid_travel_m). The settling time is
the run's (summary.json), or for an unfinished run its scene's `shear_cell.settle_time` with the
study's overrides.

--travel DX: instead, IS from the committed docs/science/shear/is_<case>.csv of every case, averaged
over bins of DX metres of lid travel (the strain the lid has imposed), up to --upto metres (default: the
shortest case's travel): fast and slow shearing compared at equal strain rather than equal time.
"""
import argparse
import csv
import math
import os
import sys
import tomllib

sys.dont_write_bytecode = True
import shear_study as ss  # noqa: E402


def settle_of(runs, case):
    if ss.finished(runs, case):
        return ss.settle_time(runs, case)
    scene, sets, *_ = ss.CASES[case]
    with open(os.path.join(ss.SCENES, scene), "rb") as f:
        t = tomllib.load(f)["shear_cell"].get("settle_time")
    for s in sets:
        if s.startswith("shear_cell.settle_time="):
            t = float(s.split("=", 1)[1])
    return float(t)


def by_travel(dx, upto):
    """{case: [(bin start m, mean IS)]} from the committed is_<case>.csv files."""
    d = os.path.join(ss.ROOT, "docs", "science", "shear")
    series = {}
    for c in ss.CASES:
        p = os.path.join(d, "is_%s.csv" % c)
        if os.path.exists(p):
            with open(p) as f:
                series[c] = [(float(r["lid_travel_m"]), float(r["is_li"])) for r in csv.DictReader(f)]
    if upto is None:
        upto = min(s[-1][0] for s in series.values())
    bins = [k * dx for k in range(int(upto / dx + 1e-9))]
    out = {}
    for c, s in series.items():
        row = []
        for b0 in bins:
            v = [y for x, y in s if b0 <= x < b0 + dx]
            row.append((b0, sum(v) / len(v) if v else float("nan")))
        out[c] = row
    print("| case | " + " | ".join("%.3g-%.3g m" % (b, b + dx) for b in bins) + " |")
    print("|---|" + "---|" * len(bins))
    for c, row in out.items():
        print("| %s | " % c + " | ".join("%.3f" % v for _, v in row) + " |")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", default=os.path.join(ss.ROOT, "runs", "science", "shear"))
    ap.add_argument("--span", type=float, default=2.0, help="seconds of shearing per column")
    ap.add_argument("--out", default=None, help="CSV (default: print only)")
    ap.add_argument("--travel", type=float, default=None, metavar="DX", help="by lid travel, bins of DX m")
    ap.add_argument("--upto", type=float, default=None, help="with --travel: up to this travel (m)")
    a = ap.parse_args()
    if a.travel:
        by_travel(a.travel, a.upto)
        return
    table = []
    for c in ss.CASES:
        if not ss.segments(a.runs, c):
            continue
        cols = ss.read_columns(a.runs, c, settle_of(a.runs, c))
        t = cols.get("sheared_time", [])
        for k in range(int(math.ceil(t[-1] / a.span)) if t else 0):
            lo, hi = k * a.span, (k + 1) * a.span
            idx = [n for n, x in enumerate(t) if lo <= x < hi]
            if not idx:
                continue
            mean = lambda name: sum(cols[name][n] for n in idx) / len(idx) if name in cols else float("nan")
            table.append({"case": c, "span_start_s": lo, "span_end_s": min(hi, t[-1]), "rows": len(idx),
                          "is_li": mean("is_li"), "small_height_ratio": mean("small_height_ratio"),
                          "lid_travel_m": cols["lid_travel_m"][idx[-1]] if "lid_travel_m" in cols else float("nan")})
    if a.out:
        with open(a.out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(table[0].keys()) if table else ["case"])
            w.writeheader()
            w.writerows(table)
    spans = sorted({r["span_start_s"] for r in table})
    print("| case | sheared s | " + " | ".join("%g-%g s" % (s, s + a.span) for s in spans) + " |")
    print("|---|---|" + "---|" * len(spans))
    for c in dict.fromkeys(r["case"] for r in table):
        rs = {r["span_start_s"]: r for r in table if r["case"] == c}
        last = max(r["span_end_s"] for r in rs.values())
        print("| %s | %.1f | " % (c, last) + " | ".join("%.3f" % rs[s]["is_li"] if s in rs else "" for s in spans) + " |")


if __name__ == "__main__":
    main()
