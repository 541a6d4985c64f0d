#!/usr/bin/env python3
"""The source's tumbler reproductions 6.8a-d (Li 2005, sec. 6.5, table 3), run to their asymptotic
state, compared with the Bond-number phase prediction (`dem phase`).

    bench/science/tumbler_study.py [--quick] [--workers 2] [--runs DIR] [--out DIR] [--only 6.8a,6.8b]

Runs (scenes/li2005/tumbler_6.8*.toml, one thread each, `--workers` at a time) go to --runs
(default runs/science/tumbler; snapshots and checkpoints, not committed). The summarised results
go to --out (default docs/science/tumbler, committed): table.csv, table.md, is_<case>.csv,
is_vs_revolutions.png, change_vs_R.png (as fig. 20), end_states.png (as fig. 21), timing.json, and the
cell-size check (cell_size.py, `dem mix`): cell_size.csv, cell_size_change_<dry>_<wet>.csv, cell_size.png.

Resumable: a case with a summary.json is done; an interrupted one (Ctrl-C, SIGTERM or a killed
session: every run writes checkpoint.h5 every 5 minutes of wall time) continues from its newest
checkpoint into <case>/resume_<k>/. Run it again with the same arguments to continue. Across machines:
`--save-state DIR --only CASES` copies the runs up to their newest checkpoint into DIR (committed),
`--state DIR` restores the cases a new machine lacks and resumes them (run_state.py).

Statistics (the same as src/analysis/stationary.hpp, so the per-run summary.json agrees): IS is
eq. 6.11 verbatim (`is_li`: the standard deviation of the cell concentrations, not normalised, as
tables 2-3 report it). The asymptotic IS is the block average over the last half of the run (8 blocks
of 1/2 revolution in the full study), with the standard error of the block means; stationary when the
drift of a line through the block means is within twice its standard error. change % is
eq. 6.12, (IS_dry - IS_wet)/IS_dry x 100, its uncertainty propagated from both standard errors.

--quick: 0.02 revolutions per case with dense sampling: a smoke test of the whole pipeline (CI).
"""
import argparse
import concurrent.futures as cf
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import time

import cell_size

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENES = os.path.join(ROOT, "scenes", "li2005")
COMMITTED = os.path.join(ROOT, "docs", "science", "tumbler")

# case -> (scene, extra --set overrides, revolutions or None for --revolutions). The "-E4" pair repeats
# 6.8a/b with 4x the Young's modulus (yield stress scaled by 4^0.8 to keep Thornton's yield velocity)
# for 2 revolutions (twice the steps per revolution: the full length did not fit the 2-hour budget);
# the table compares it with the soft pair over the same first 2 revolutions.
STIFF = ["species.0.youngs_modulus=4.0e7", "species.1.youngs_modulus=4.0e7", "wall.youngs_modulus=4.0e7",
         "species.0.yield_stress=1.18e6", "species.1.yield_stress=1.18e6"]
# The "-D60" pair repeats 6.8a/b in a 60 mm drum (30 large diameters instead of 20, 2969 particles) at the
# same Froude number (rpm 14 sqrt(40/60)), the series and snapshots at the same fractions of a revolution,
# 8 revolutions as the 40 mm pairs: is the wet bed's slumping (and the sign of the change) a drum-size effect?
D60 = ["tumbler.diameter=0.06", "tumbler.rpm=11.431", "run.series_interval=0.13122",
       "run.snapshot_interval=0.65611"]
# The "-NV" case repeats 6.8b with the viscous force a million times weaker (lubrication.viscosity 1e-9 Pa s:
# the table must stay named, the value > 0) for 2 revolutions: is it the viscous force that slows the wet mixing?
NV = ["lubrication.viscosity=1e-9"]
CASES = {
    "6.8a": ("tumbler_6.8a.toml", [], None),
    "6.8b": ("tumbler_6.8b.toml", [], None),
    "6.8c": ("tumbler_6.8c.toml", [], None),
    "6.8d": ("tumbler_6.8d.toml", [], None),
    "6.8a-E4": ("tumbler_6.8a.toml", STIFF, 2.0),
    "6.8b-E4": ("tumbler_6.8b.toml", STIFF, 2.0),
    "6.8a-D60": ("tumbler_6.8a.toml", D60, None),
    "6.8b-D60": ("tumbler_6.8b.toml", D60, None),
    "6.8b-NV": ("tumbler_6.8b.toml", NV, 2.0),
}
# (dry, wet, the source's IS dry, IS wet, change %, only the first N revolutions or None)
PAIRS = [("6.8a", "6.8b", 0.39, 0.30, 23.0, None), ("6.8c", "6.8d", 0.25, 0.33, -29.0, None),
         ("6.8a", "6.8b", 0.39, 0.30, 23.0, 8.0), ("6.8c", "6.8d", 0.25, 0.33, -29.0, 8.0),
         ("6.8a", "6.8b", 0.39, 0.30, 23.0, 2.0), ("6.8a-E4", "6.8b-E4", 0.39, 0.30, 23.0, 2.0),
         ("6.8a-D60", "6.8b-D60", 0.39, 0.30, 23.0, None), ("6.8a-D60", "6.8b-D60", 0.39, 0.30, 23.0, 2.0),
         ("6.8a", "6.8b-NV", 0.39, 0.30, 23.0, 2.0)]


def segments(runs, case):
    """The run directories of a case, oldest first: <case>/, <case>/resume_1/, ..."""
    d = os.path.join(runs, case)
    out = [d] if os.path.isdir(d) else []
    k = 1
    while os.path.isdir(os.path.join(d, "resume_%d" % k)):
        out.append(os.path.join(d, "resume_%d" % k))
        k += 1
    return out


def run_case(dem, runs, case, revs, quick):
    scene, sets, own = CASES[case]
    if own and not quick:
        revs = own
    segs = segments(runs, case)
    if segs and os.path.exists(os.path.join(segs[-1], "summary.json")):
        return case, "done before", 0.0
    base = [dem, "run", "--threads", "1", "--quiet"]
    t0 = time.time()
    if segs and os.path.exists(os.path.join(segs[-1], "checkpoint.h5")):
        out = os.path.join(runs, case, "resume_%d" % len(segs))
        cmd = base + ["--resume", os.path.join(segs[-1], "checkpoint.h5"), "--out", out, "--force"]
        how = "resumed"
    else:
        cmd = base + [os.path.join(SCENES, scene), "--out", os.path.join(runs, case), "--force",
                      "--set", "tumbler.revolutions=%g" % revs]
        for s in sets:
            cmd += ["--set", s]
        if quick:
            cmd += ["--set", "run.series_interval=0.002", "--set", "run.snapshot_interval=0.05"]
        how = "ran"
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("%s: %s exited %d:\n%s" % (case, " ".join(cmd), r.returncode, r.stderr[-2000:]))
    return case, how, time.time() - t0


def finished(runs, case):
    segs = segments(runs, case)
    return bool(segs) and os.path.exists(os.path.join(segs[-1], "summary.json"))


def read_series(runs, case, upto=None, column="is_li"):
    """revolutions and `column` over all segments, up to `upto`. A resumed segment repeats no earlier row, and
    its first row (the state at the checkpoint, off the series cadence) is left out, as in shear_study.
    A case without runs here (a new machine) is read from its committed is_<case>.csv, where that has the
    column (the files of before 2026-12-18 carry is_li only)."""
    rev, isl = [], []
    files = [os.path.join(d, "series.csv") for d in segments(runs, case)]
    if not files and os.path.exists(os.path.join(COMMITTED, "is_%s.csv" % case)):
        files = [os.path.join(COMMITTED, "is_%s.csv" % case)]
    for seg, path in enumerate(files):
        with open(path) as f:
            if column not in (csv.DictReader(f).fieldnames or []):
                return [], []
            f.seek(0)
            for n, row in enumerate(csv.DictReader(f)):
                x = float(row["revolutions"])
                if (seg > 0 and n == 0) or (rev and x <= rev[-1]) or (upto is not None and x > upto + 1e-9):
                    continue
                rev.append(x)
                isl.append(float(row[column]))
    return rev, isl


def window_stats(t, v, window, blocks=8):
    """Block-averaged mean of the last `window` of t, and the drift test (src/analysis/stationary.hpp)."""
    t0 = t[-1] - window
    sums, cnt = [0.0] * blocks, [0] * blocks
    for x, y in zip(t, v):
        if x < t0 or not math.isfinite(y):
            continue
        k = min(blocks - 1, max(0, int((x - t0) / window * blocks)))
        sums[k] += y
        cnt[k] += 1
    if min(cnt) == 0:
        return None
    m = [s / c for s, c in zip(sums, cnt)]
    mean = sum(m) / blocks
    sd = math.sqrt(sum((x - mean) ** 2 for x in m) / (blocks - 1))
    cb = 0.5 * (blocks - 1)
    sxx = sum((k - cb) ** 2 for k in range(blocks))
    slope = sum((k - cb) * (m[k] - mean) for k in range(blocks)) / sxx
    rss = sum((m[k] - mean - slope * (k - cb)) ** 2 for k in range(blocks))
    drift, drift_se = slope * blocks, math.sqrt(rss / (blocks - 2)) / math.sqrt(sxx) * blocks
    return {"mean": mean, "sem": sd / math.sqrt(blocks), "drift": drift, "drift_se": drift_se,
            "stationary": abs(drift) <= 2 * drift_se, "window": [t0, t[-1]], "samples": sum(cnt)}


def case_stats(runs, case, upto=None):
    """window_stats of IS over the last half of the case's series (up to `upto` revolutions), and the flow
    regime beside it: the dynamic angle of repose over the same window, whose spread tells a continuously
    rolling surface (small) from avalanches or slumping (large); NaN where the series has no angles."""
    rev, isl = read_series(runs, case, upto)
    if len(rev) < 16:
        return None
    span = rev[-1] - rev[0]
    st = window_stats(rev, isl, 0.5 * span)
    ra, ang = read_series(runs, case, upto, column="angle_of_repose_deg")
    win = [v for x, v in zip(ra, ang) if x >= ra[-1] - 0.5 * span and math.isfinite(v)] if ra else []
    if st:
        st["angle_mean_deg"] = st["angle_sd_deg"] = float("nan")
        if len(win) > 1:
            mu = sum(win) / len(win)
            st["angle_mean_deg"] = mu
            st["angle_sd_deg"] = math.sqrt(sum((v - mu) ** 2 for v in win) / (len(win) - 1))
    return st


def phase_of(dem, case):
    scene, sets, _ = CASES[case]
    cmd = [dem, "phase", os.path.join(SCENES, scene), "--json"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    rep = json.loads(r.stdout)[0]
    return rep["static"]["R1"], rep["static"]["R2"], rep["predicted_phase"]


def main():
    import run_state  # imports segments() from here
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--dem", default=os.path.join(ROOT, "build", "openmp", "dem"))
    ap.add_argument("--figure", default=None, help="dem_figure binary (default: next to --dem)")
    ap.add_argument("--runs", default=None)
    ap.add_argument("--out", default=None)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--revolutions", type=float, default=None, help="per case (default 8; quick 0.04)")
    ap.add_argument("--only", default="", help="comma-separated cases (default: all)")
    ap.add_argument("--fresh", action="store_true", help="delete the runs directory first (no resuming)")
    run_state.add_arguments(ap)
    a = ap.parse_args()
    revs = a.revolutions or (0.02 if a.quick else 8.0)
    runs = a.runs or os.path.join(ROOT, "runs", "science", "tumbler_quick" if a.quick else "tumbler")
    out = a.out or (os.path.join(runs, "results") if a.quick else os.path.join(ROOT, "docs", "science", "tumbler"))
    fig = a.figure or os.path.join(os.path.dirname(a.dem), "dem_figure")
    cases = [c for c in CASES if not a.only or c in a.only.split(",")]
    if a.fresh and os.path.isdir(runs) and not a.save_state:
        shutil.rmtree(runs)
    if run_state.apply(a, ROOT, runs, cases):
        return
    os.makedirs(out, exist_ok=True)
    t_start = time.time()
    print("# %s: %d cases, %g revolutions each, %d workers, runs in %s" % (time.strftime("%FT%TZ", time.gmtime()),
          len(cases), revs, a.workers, runs), flush=True)
    failed = []
    with cf.ThreadPoolExecutor(max_workers=a.workers) as ex:
        futs = [ex.submit(run_case, a.dem, runs, c, revs, a.quick) for c in cases]
        for f in cf.as_completed(futs):
            try:
                case, how, wall = f.result()
                print("  %-11s %s (%.0f s)" % (case, how, wall), flush=True)
            except RuntimeError as e:
                failed.append(str(e))
                print("  FAILED: %s" % e, file=sys.stderr, flush=True)
    study_wall = time.time() - t_start

    # A runs directory that lacks cases with committed results (a new machine) must not overwrite the
    # committed tables with fewer rows: its results go to OUT/partial/. The pairs compared over their
    # first revolutions read a missing case from its committed is_<case>.csv.
    lost = [c for c in CASES if not finished(runs, c) and os.path.exists(os.path.join(COMMITTED, "is_%s.csv" % c))]
    if not a.quick and a.out is None and lost:
        out = os.path.join(out, "partial")
        os.makedirs(out, exist_ok=True)
        print("  the committed results have cases these runs lack (%s): results in %s" % (", ".join(lost), out))
    # Per case: the IS series (committed as CSV, with the angle of repose) and its asymptotic statistics.
    stats, timing = {}, {}
    for c in cases:
        if not finished(runs, c):
            continue
        segs = segments(runs, c)
        rev, isl = read_series(runs, c)
        _, ang = read_series(runs, c, column="angle_of_repose_deg")
        with open(os.path.join(out, "is_%s.csv" % c), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["revolutions", "is_li", "angle_of_repose_deg"])
            w.writerows(zip(rev, isl, ang))
        stats[c] = case_stats(runs, c)
        walls = [json.load(open(os.path.join(d, "summary.json")))["wall_seconds"]
                 for d in segs if os.path.exists(os.path.join(d, "summary.json"))]
        summ = json.load(open(os.path.join(segs[-1], "summary.json")))
        timing[c] = {"particles": summ["particles"], "revolutions": summ["revolutions"],
                     "wall_seconds_last_segment": walls[-1], "segments": len(segs)}

    rows = []
    for dry, wet, src_dry, src_wet, src_change, upto in PAIRS:
        if upto is not None and not a.quick:  # the same first `upto` revolutions of both runs
            d_, w_ = case_stats(runs, dry, upto), case_stats(runs, wet, upto)
            if not d_ or not w_ or min(d_["window"][1], w_["window"][1]) < 0.95 * upto:  # both runs got there
                continue
            pair_stats = (d_, w_)
        elif stats.get(dry) and stats.get(wet):
            pair_stats = (stats[dry], stats[wet])
        else:
            continue
        r1, r2, ph = phase_of(a.dem, wet)
        d, w = pair_stats
        ch = (d["mean"] - w["mean"]) / d["mean"] * 100
        err = 100 * math.hypot(w["mean"] / d["mean"] ** 2 * d["sem"], w["sem"] / d["mean"])
        agrees = (ch > 0) == (ph == "M")
        label = "%s -> %s" % (dry, wet) + ("" if upto is None or a.quick else " (first %g rev)" % upto)
        rows.append({"pair": label, "R1": r1, "R2": r2, "predicted_phase": ph,
                     "is_dry": d["mean"], "is_dry_sem": d["sem"], "is_wet": w["mean"], "is_wet_sem": w["sem"],
                     "change_percent": ch, "change_sem": err, "significant": abs(ch) > 2 * err,
                     "sign_agrees": agrees, "dry_stationary": d["stationary"], "wet_stationary": w["stationary"],
                     "angle_dry_deg": d["angle_mean_deg"], "angle_dry_sd": d["angle_sd_deg"],
                     "angle_wet_deg": w["angle_mean_deg"], "angle_wet_sd": w["angle_sd_deg"],
                     "source_is_dry": src_dry, "source_is_wet": src_wet, "source_change_percent": src_change})
    with open(os.path.join(out, "table.csv"), "w", newline="") as f:
        if rows:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("| pair | R1 | R2 | predicted | IS dry | IS wet | change % (eq. 6.12) | sign as predicted | "
                "angle of repose dry / wet (mean, sd) | source: IS dry -> wet, change |\n"
                "|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write("| %s | %.2f | %.2f | %s | %.3f ± %.3f%s | %.3f ± %.3f%s | %+.1f ± %.1f%s | %s | %.1f (%.1f) / %.1f (%.1f) deg | %.2f -> %.2f, %+.0f %% |\n" % (
                r["pair"], r["R1"], r["R2"], r["predicted_phase"], r["is_dry"], r["is_dry_sem"],
                "" if r["dry_stationary"] else " (not stationary)", r["is_wet"], r["is_wet_sem"],
                "" if r["wet_stationary"] else " (not stationary)", r["change_percent"], r["change_sem"],
                "" if r["significant"] else " (within 2 sigma of 0)", ("yes" if r["sign_agrees"] else "**no**") if r["significant"] else "not resolved",
                r["angle_dry_deg"], r["angle_dry_sd"], r["angle_wet_deg"], r["angle_wet_sd"],
                r["source_is_dry"], r["source_is_wet"], r["source_change_percent"]))
    # The cell size of eq. 6.11: IS and the change of the full-length pairs at other cells, same snapshots.
    scans = {}
    for c in [c for p in PAIRS if p[5] is None for c in p[:2]]:
        if stats.get(c) and c not in scans:
            rv, tm = read_series(runs, c, column="time")
            t_from = next(t for r_, t in zip(rv, tm) if r_ >= stats[c]["window"][0] - 1e-9)
            scans[c] = cell_size.scan_case(a.dem, segments(runs, c), t_from)
    cell_md, cell_curves = cell_size.write_tables(scans, [(p[0], p[1]) for p in PAIRS if p[5] is None], out)
    with open(os.path.join(out, "table.md"), "a") as f:
        f.write("\n" + cell_md)
    json.dump({"study_wall_seconds_this_invocation": study_wall, "revolutions": revs, "workers": a.workers,
               "machine": "%s, %d cores" % (os.uname().nodename, os.cpu_count()), "cases": timing,
               "statistics": stats}, open(os.path.join(out, "timing.json"), "w"), indent=1)

    # Figures (dem_figure: the engine's cairo plotting).
    if os.access(fig, os.X_OK) and stats:
        series = ["%s=%s:revolutions:is_li" % (c, os.path.join(out, "is_%s.csv" % c)) for c in cases if c in stats]
        subprocess.run([fig, "xy", os.path.join(out, "is_vs_revolutions.png"), "--title",
                        "Intensity of segregation (eq. 6.11) against revolutions", "--xlabel", "revolutions",
                        "--ylabel", "IS"] + series, check=True)
        with open(os.path.join(out, "change_vs_R.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["pair", "R1", "R2", "change_percent"])
            for r in rows:
                w.writerow([r["pair"], r["R1"], r["R2"], r["change_percent"]])
        if rows:
            cv = os.path.join(out, "change_vs_R.csv")
            subprocess.run([fig, "xy", os.path.join(out, "change_vs_R.png"), "--scatter", "--hline", "0",
                            "--title", "Mixing extent change against R (as fig. 20): >0 more mixed",
                            "--xlabel", "R1, R2 (static, eq. 6.4-6.5)", "--ylabel", "change % (eq. 6.12)",
                            "R1=%s:R1:change_percent" % cv, "R2=%s:R2:change_percent" % cv], check=True)
        if cell_curves:
            subprocess.run([fig, "xy", os.path.join(out, "cell_size.png"), "--hline", "0", "--title",
                            "Change % (eq. 6.12) against the cell size of eq. 6.11 (runs: 3 large diameters)",
                            "--xlabel", "cell size [large diameters]", "--ylabel", "change %"]
                           + ["%s=%s:cell_diameters:change_percent" % cv for cv in cell_curves], check=True)
        tiles = []
        shown = set()
        for dry, wet, *_ in PAIRS:
            for c in (dry, wet):
                png = os.path.join(segments(runs, c)[-1], "drum.png") if stats.get(c) else ""
                if stats.get(c) and c not in shown and os.path.exists(png):  # (a carried run keeps no picture)
                    shown.add(c)
                    tiles.append("%s %s, %.1f rev, IS %.3f=%s" % (c, "dry" if c == dry else "wet", stats[c]["window"][1],
                                                                  stats[c]["mean"], png))
        if tiles:
            subprocess.run([fig, "montage", os.path.join(out, "end_states.png"), "--columns", "2", "--tile-width", "420", "--title",
                            "End states (as fig. 21): dry | wet; IS = eq. 6.11 over the last half"] + tiles, check=True)
    else:
        print("tumbler_study: no dem_figure at %s: tables only" % fig, file=sys.stderr)
    print(open(os.path.join(out, "table.md")).read())
    print("# study wall time (this invocation): %.0f s; results in %s" % (study_wall, out))
    # A smoke test must be able to fail: every pair in the table, every figure written.
    missing = [p for p, *_ in PAIRS if not any(r["pair"].startswith(p + " ") for r in rows)]
    if os.access(fig, os.X_OK):
        missing += [f for f in ("is_vs_revolutions.png", "change_vs_R.png", "end_states.png", "cell_size.png")
                    if not os.path.exists(os.path.join(out, f))]
    if failed or (not a.only and missing):
        print("tumbler_study: FAILED runs: %d, missing: %s" % (len(failed), ", ".join(missing) or "-"), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
