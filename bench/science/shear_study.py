#!/usr/bin/env python3
"""The source's shear-cell reproductions (Li 2005, ch. 7, table 5): dry and wet beds sheared under the
ring to their asymptotic state, the change in IS compared with the phase prediction.

    bench/science/shear_study.py [--quick] [--workers 2] [--runs DIR] [--out DIR] [--only 7.6a,7.6c]

Cases (scenes/li2005/shear_7.*.toml, one thread each, `--workers` at a time, the most important first:
a cut-off session still leaves a table of what is done):
  7.6a, 7.6c          dry and wet at 0.18 rps (Co dominant), 3 s of shearing;
  7.6e                wet at 0.02 rps (Bo_g dominant), 5 s (the source ran it 2 h instead of 1 h:
                      twice the time, ~1/4.5 of the strain);
  7.6a-slow           our control: 7.6a at 0.02 rps, 5 s (the source compares 7.6e with the fast 7.6a);
  7.6a/c/e-mixed      the same three started mixed (shear_cell.initial = "mixed"): with the layered starts
                      they bracket the asymptotic IS the runs do not reach (bracket.py);
  7.4a-d              dry and the three wettings, 3 s;
  7.4a-W2, 7.4c-W2    the second scale: twice the gap (shear_cell.width = 0.02 m, 10 large diameters), 3 s.
Pairs (dry -> wet): 7.4a->7.4b, 7.4a->7.4c, 7.4a->7.4d, 7.6a->7.6c, 7.6a->7.6e, 7.6a-slow->7.6e,
7.4a-W2->7.4c-W2, 7.6a-mixed->7.6c-mixed. Brackets (layered, mixed): 7.6a, 7.6c, 7.6e; bracket.csv.

Runs go to --runs (default runs/science/shear; not committed), the results to --out (default
docs/science/shear, committed): table.csv (one row per pair), cases.csv (one row per case), table.md,
is_<case>.csv (sheared time, is_li, small_height_ratio), timing.json, and the figures
is_vs_time.png (as fig. 28), change_vs_R.png (as fig. 29), end_states.png (side views, dry | wet,
as figs 25-27 left) and profiles.png (the profiles of every case, figs 25-27 right), drawn by dem_figure.

Resumable: a case with a summary.json is done; an interrupted one (Ctrl-C, SIGTERM or a killed
session: the scenes write checkpoint.h5 every 300 s of wall time) continues from its newest
checkpoint into <case>/resume_<k>/. Run it again with the same arguments to continue. Across machines:
`--save-state DIR` copies the runs up to their newest checkpoint into DIR (committed), `--state DIR`
restores the cases a new machine lacks and resumes them (run_state.py).

Statistics: over all segments of a run, from series.csv (so a resumed run is analysed whole; the
per-segment summary.json only sees its own segment). Sheared time = time - settle_time. The asymptotic
value of every quantity is the block average over the last half of the sheared time (8 blocks), with the
standard error of the block means; stationary when the drift of a line through the block means is within
twice its standard error (tumbler_study.window_stats = src/analysis/stationary.hpp). IS is eq. 6.11
(`is_li`, the side-view cells); change % = (IS_dry - IS_wet)/IS_dry x 100 (eq. 6.12), its uncertainty
propagated from both standard errors; significant when |change| > 2 sigma; positive = more mixed = the
M phase. The predicted phase is the wet run's summary.json `phase_prediction` (the scene's own estimate of
the shear rate, lid_speed/bed_height) and `phase_prediction_measured_shear` (the shear rate measured in
the run; recomputed with `dem phase --shear-rate` over all segments when the run was resumed).

--quick: every case 0.05 s of settling (shear_cell.settle_time = 0.05, load_ramp = 0.01) and 0.05 s of
shearing, a smoke test of the whole pipeline (CI, well under 3 minutes on 2 cores), 2 ms series rows. The
bed is 8 mm deep (shear_cell.bed_height = 0.008: fewer particles) and the lid is lowered at 0.05 m/s
(shear_cell.approach_speed = 0.05), not dropped: dropped freely (approach_speed = 0) it meets the loose pile
at ~0.28 m/s under its full load and overloads a bead under a lid bead (the guard stops 7.6c, 7.4a-W2 at an
overlap > 0.3 of the small radius, at either bed height); lowered at 0.1 m/s it still does for some seeds of
7.4b-d and W2, or with a 0.01 s speed ramp. The lid does not land in that time (in the 7.6 cases it has not
yet reached the pile); the table's numbers mean nothing. The test fails when a run fails, a pair is missing
from the table or a figure is missing.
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tumbler_study import finished, segments, window_stats  # noqa: E402  (the same resume layout and statistics)
import bracket  # noqa: E402
import run_state  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENES = os.path.join(ROOT, "scenes", "li2005")
NAN = float("nan")

# case -> (scene, extra --set overrides, seconds of shearing in the full study, wet), most important first.
SLOW = ["shear_cell.rps=0.02"]
W2 = ["shear_cell.width=0.02"]
MIXED = ['shear_cell.initial="mixed"']
CASES = {
    "7.6a": ("shear_7.6a.toml", [], 3.0, False),
    "7.6c": ("shear_7.6c.toml", [], 3.0, True),
    "7.6e": ("shear_7.6e.toml", [], 5.0, True),
    "7.6a-slow": ("shear_7.6a.toml", SLOW, 5.0, False),
    "7.6e-mixed": ("shear_7.6e.toml", MIXED, 5.0, True),
    "7.6c-mixed": ("shear_7.6c.toml", MIXED, 3.0, True),
    "7.6a-mixed": ("shear_7.6a.toml", MIXED, 3.0, False),
    "7.4a": ("shear_7.4a.toml", [], 3.0, False),
    "7.4b": ("shear_7.4b.toml", [], 3.0, True),
    "7.4c": ("shear_7.4c.toml", [], 3.0, True),
    "7.4d": ("shear_7.4d.toml", [], 3.0, True),
    "7.4a-W2": ("shear_7.4a.toml", W2, 3.0, False),
    "7.4c-W2": ("shear_7.4c.toml", W2, 3.0, True),
}
QUICK = ["shear_cell.settle_time=0.05", "shear_cell.load_ramp=0.01", "shear_cell.approach_speed=0.05",
         "shear_cell.bed_height=0.008", "run.series_interval=0.002"]
QUICK_DURATION = 0.05
# (dry, wet, the source's (table 5) R1, R2, IS dry, IS wet, change %, note). The source gives no R for 7.6e
# (static diagram, M) and compares it with the fast dry 7.6a; the W2 pair is our second scale of 7.4a->c.
PAIRS = [
    ("7.6a", "7.6c", 19.3, 2.02, 0.382, 0.407, -6.54, ""),
    ("7.6a", "7.6e", NAN, NAN, 0.382, 0.342, 10.47, ""),
    ("7.6a-slow", "7.6e", NAN, NAN, 0.382, 0.342, 10.47, "source: against the fast 7.6a"),
    ("7.4a", "7.4b", 1.65, 0.59, 0.421, 0.434, -3.09, ""),
    ("7.4a", "7.4c", 0.88, 0.59, 0.421, 0.357, 15.2, ""),
    ("7.4a", "7.4d", 0.88, 0.65, 0.421, 0.392, 6.89, ""),
    ("7.4a-W2", "7.4c-W2", 0.88, 0.59, 0.421, 0.357, 15.2, "source: 7.4a -> 7.4c"),
    ("7.6a-mixed", "7.6c-mixed", 19.3, 2.02, 0.382, 0.407, -6.54, "mixed start; source: layered"),
]
# (condition, layered start, mixed start): the two runs bracket the condition's asymptotic IS.
BRACKETS = [("dry, 0.18 rps", "7.6a", "7.6a-mixed"), ("wet, 0.18 rps", "7.6c", "7.6c-mixed"),
            ("wet, 0.02 rps", "7.6e", "7.6e-mixed")]
FIGURES = ("is_vs_time.png", "change_vs_R.png", "end_states.png", "profiles.png", "bracket.png")


def case_sets(case, quick):
    return CASES[case][1] + (QUICK if quick else [])


def run_case(dem, runs, case, duration, quick):
    """Run (or resume, or skip) one case; returns (case, how, wall seconds)."""
    scene, sets, full, _ = CASES[case]
    dur = duration if duration is not None else (QUICK_DURATION if quick else full)
    segs = segments(runs, case)
    if segs and os.path.exists(os.path.join(segs[-1], "summary.json")):
        return case, "done before", 0.0
    # A trailing segment with neither a summary nor a checkpoint (killed before its first checkpoint)
    # cannot be continued: drop it, the run goes on from the newest checkpoint before it.
    while len(segs) > 1 and not os.path.exists(os.path.join(segs[-1], "checkpoint.h5")):
        shutil.rmtree(segs.pop())
    base = [dem, "run", "--threads", "1", "--quiet"]
    if segs and os.path.exists(os.path.join(segs[-1], "checkpoint.h5")):
        out = os.path.join(runs, case, "resume_%d" % len(segs))
        cmd = base + ["--resume", os.path.join(segs[-1], "checkpoint.h5"), "--out", out, "--force"]
        how = "resumed from %s" % os.path.relpath(segs[-1], runs)
    else:
        out = os.path.join(runs, case)
        if os.path.isdir(out):
            shutil.rmtree(out)
        cmd = base + [os.path.join(SCENES, scene), "--out", out, "--force", "--set", "run.duration=%g" % dur]
        for s in case_sets(case, quick):
            cmd += ["--set", s]
        how = "ran"
    os.makedirs(out, exist_ok=True)
    t0 = time.time()
    with open(os.path.join(out, "study_started.json"), "w") as f:  # the wall time of a killed segment
        json.dump({"unix_time": t0, "command": cmd}, f)
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError("%s: %s exited %d:\n%s" % (case, " ".join(cmd), r.returncode, r.stderr[-2000:]))
    return case, how, time.time() - t0


def settle_time(runs, case):
    s = json.load(open(os.path.join(segments(runs, case)[-1], "summary.json")))
    return s["simulated_time"] - s["sheared_time"]


def read_columns(runs, case, t0=None):
    """Sheared time and every series column over all segments, only the rows while shearing. A resumed
    segment repeats no earlier row, and its first row (the state at the checkpoint, off the series
    cadence, its stresses the mean over one step) is left out. t0: the settling time (default: from
    the finished run's summary.json)."""
    t0 = settle_time(runs, case) if t0 is None else t0
    cols, last = {}, None
    for seg, d in enumerate(segments(runs, case)):
        with open(os.path.join(d, "series.csv")) as f:
            for n, row in enumerate(csv.DictReader(f)):
                t = float(row["time"])
                if (seg > 0 and n == 0) or (last is not None and t <= last) or float(row["shearing"]) < 0.5:
                    continue
                last = t
                cols.setdefault("sheared_time", []).append(t - t0)
                for k, v in row.items():
                    cols.setdefault(k, []).append(float(v) if v not in ("", None) else NAN)
    return cols


def stat(cols, name):
    t, v = cols.get("sheared_time", []), cols.get(name, [])
    if len(t) < 16 or not t[-1] > t[0]:
        return None
    return window_stats(t, v, 0.5 * (t[-1] - t[0]))


def first_report(block):
    """The capillary report of a summary.json phase block (an array), or None."""
    if not isinstance(block, list) or not block:
        return None
    for r in block:
        if r.get("effect") == "capillary":
            return r
    return block[0]


def phase_fields(rep, prefix):
    """R1, R2 of the governing diagram, the phase, the diagram and the shear rate of a phase report."""
    keys = ["R1", "R2", "phase", "diagram", "shear_rate", "shear_rate_source", "static_R1", "static_R2",
            "dynamic_R1", "dynamic_R2", "weight_to_collision_large"]
    if rep is None:
        return {prefix + k: (NAN if k not in ("phase", "diagram", "shear_rate_source") else "-") for k in keys}
    dyn = rep.get("governing_diagram", "").startswith("dynamic")
    gov = rep["dynamic" if dyn else "static"]
    col = rep.get("collision", {})
    return {prefix + "R1": float(gov["R1"]), prefix + "R2": float(gov["R2"]),
            prefix + "phase": rep["predicted_phase"], prefix + "diagram": "dynamic" if dyn else "static",
            prefix + "shear_rate": col.get("shear_rate", NAN),
            prefix + "shear_rate_source": col.get("shear_rate_source", "none"),
            prefix + "static_R1": float(rep["static"]["R1"]), prefix + "static_R2": float(rep["static"]["R2"]),
            prefix + "dynamic_R1": float(rep.get("dynamic", {}).get("R1", NAN)),
            prefix + "dynamic_R2": float(rep.get("dynamic", {}).get("R2", NAN)),
            prefix + "weight_to_collision_large": col.get("weight_to_collision_large", NAN)}


def phase_at_rate(dem, case, rate, quick):
    scene = CASES[case][0]
    cmd = [dem, "phase", os.path.join(SCENES, scene), "--json", "--shear-rate", "%.9g" % rate]
    for s in case_sets(case, quick):
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return first_report(json.loads(r.stdout))


def fmt(v, d=3):
    return "-" if v is None or not isinstance(v, (int, float)) or not math.isfinite(v) else "%.*f" % (d, v)


def pm(s, d=3, scale=1.0, flag=True):
    """'mean ± se' of a window_stats dict (scaled), with '(not stationary)' when flagged."""
    if not s:
        return "-"
    return "%s ± %s%s" % (fmt(s["mean"] * scale, d), fmt(s["sem"] * scale, d),
                         "" if s["stationary"] or not flag else " (not stationary)")


def mean_of(s):
    return s["mean"] if s else NAN


def sem_of(s):
    return s["sem"] if s else NAN


def difference(a, b):
    """a - b of two window_stats with its standard error, or None."""
    if not a or not b:
        return None
    return a["mean"] - b["mean"], math.hypot(a["sem"], b["sem"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--dem", default=os.path.join(ROOT, "build", "openmp", "dem"))
    ap.add_argument("--figure", default=None, help="dem_figure binary (default: next to --dem)")
    ap.add_argument("--runs", default=None)
    ap.add_argument("--out", default=None)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--duration", type=float, default=None,
                    help="seconds of shearing for every case (default: per case, 3-5 s; quick 0.05)")
    ap.add_argument("--only", default="", help="comma-separated cases to run (default: all; the tables show every "
                                               "case with results)")
    ap.add_argument("--fresh", action="store_true", help="delete the runs directory first (no resuming)")
    run_state.add_arguments(ap)
    a = ap.parse_args()
    runs = a.runs or os.path.join(ROOT, "runs", "science", "shear_quick" if a.quick else "shear")
    out = a.out or (os.path.join(runs, "results") if a.quick else os.path.join(ROOT, "docs", "science", "shear"))
    fig = a.figure or os.path.join(os.path.dirname(a.dem), "dem_figure")
    only = [c for c in a.only.split(",") if c]
    unknown = [c for c in only if c not in CASES]
    if unknown:
        ap.error("unknown case(s) %s (known: %s)" % (", ".join(unknown), ", ".join(CASES)))
    cases = [c for c in CASES if not only or c in only]
    if a.fresh and os.path.isdir(runs) and not a.save_state:
        shutil.rmtree(runs)
    if run_state.apply(a, ROOT, runs, cases):
        return
    os.makedirs(out, exist_ok=True)
    t_start = time.time()
    print("# %s: %d cases (%s), %s of shearing, %d workers, runs in %s" % (
        time.strftime("%FT%TZ", time.gmtime()), len(cases), ", ".join(cases),
        "%g s" % a.duration if a.duration else ("%g s" % QUICK_DURATION if a.quick else "3-5 s"), a.workers, runs),
        flush=True)
    failed = []
    with cf.ThreadPoolExecutor(max_workers=a.workers) as ex:
        futs = [ex.submit(run_case, a.dem, runs, c, a.duration, a.quick) for c in cases]  # submitted in order
        for f in cf.as_completed(futs):
            try:
                case, how, wall = f.result()
                print("  %-10s %s (%.0f s)" % (case, how, wall), flush=True)
            except RuntimeError as e:
                failed.append(str(e))
                print("  FAILED: %s" % e, file=sys.stderr, flush=True)
    study_wall = time.time() - t_start

    # A runs directory that lacks cases the committed tables have (a new machine, some cases carried by
    # --state) must not overwrite them with fewer: its results go to OUT/partial/ instead.
    prev = os.path.join(out, "cases.csv")
    if not a.quick and a.out is None and os.path.exists(prev):
        have = {c for c in CASES if finished(runs, c)}
        lost = sorted({r["case"] for r in csv.DictReader(open(prev))} - have)
        if lost:
            out = os.path.join(out, "partial")
            os.makedirs(out, exist_ok=True)
            print("  the committed tables have cases these runs lack (%s): results in %s" % (", ".join(lost), out))
    # Per case: the series over all segments and the asymptotic statistics of each quantity. Every case
    # with results is analysed (--only chooses what runs, not what the tables show).
    cases = list(CASES)
    info, timing = {}, {}
    for c in cases:
        segs = segments(runs, c)
        if not segs or not os.path.exists(os.path.join(segs[-1], "summary.json")):
            continue
        summ = json.load(open(os.path.join(segs[-1], "summary.json")))
        cols = read_columns(runs, c)
        t = cols.get("sheared_time", [])
        with open(os.path.join(out, "is_%s.csv" % c), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["sheared_time_s", "lid_travel_m", "is_li", "small_height_ratio"])
            u = summ.get("lid", {}).get("speed_m_s", NAN)
            w.writerows(zip(t, [u * x for x in t], cols.get("is_li", []), cols.get("small_height_ratio", [])))
        st = {k: stat(cols, k) for k in ("is_li", "small_height_ratio", "shear_rate_1_s", "lid_height_m",
                                          "lid_normal_stress_Pa", "lid_shear_stress_Pa", "floor_normal_stress_Pa",
                                          "floor_shear_stress_Pa", "side_shear_stress_Pa")}
        h = cols.get("lid_height_m", [])
        lid = summ.get("lid", {})
        sheared = t[-1] if t else 0.0
        # Wall time per segment: its summary's, else (killed) from the study's start stamp to the series' last write.
        walls = []
        for d in segs:
            sj, started = os.path.join(d, "summary.json"), os.path.join(d, "study_started.json")
            if os.path.exists(sj):
                walls.append(json.load(open(sj))["wall_seconds"])
            elif os.path.exists(started) and os.path.exists(os.path.join(d, "series.csv")):
                walls.append(os.path.getmtime(os.path.join(d, "series.csv")) - json.load(open(started))["unix_time"])
            else:
                walls.append(NAN)
        info[c] = {"stats": st, "summary": summ, "segments": len(segs),
                   "is_end": bracket.end_value(t, cols.get("is_li", [])),
                   "lid_height_start": h[0] if h else NAN, "sheared_time": sheared,
                   "lid_travel": lid.get("speed_m_s", NAN) * sheared,
                   "phase": first_report(summ.get("phase_prediction")),
                   "phase_measured": first_report(summ.get("phase_prediction_measured_shear")),
                   "phase_measured_how": "run"}
        # The measured-shear prediction of a resumed run: its summary saw only the last segment.
        rate = mean_of(st["shear_rate_1_s"])
        if CASES[c][3] and len(segs) > 1 and rate > 0:
            try:
                info[c]["phase_measured"] = phase_at_rate(a.dem, c, rate, a.quick)
                info[c]["phase_measured_how"] = "dem phase over all segments"
            except (subprocess.CalledProcessError, ValueError) as e:
                print("shear_study: %s: dem phase --shear-rate failed: %s" % (c, e), file=sys.stderr)
        pm_ = info[c]["phase_measured"]
        if pm_ is not None and pm_.get("collision", {}).get("shear_rate_source") != "given":
            info[c]["phase_measured_how"] = "no measured rate: the scene's estimate"
        timing[c] = {"particles": summ["particles"], "bed_particles": summ.get("bed_particles"),
                     "sheared_time_s": sheared, "simulated_time_s": summ["simulated_time"], "steps": summ["steps"],
                     "segments": len(segs), "wall_seconds_per_segment": walls,
                     "wall_seconds": sum(x for x in walls if math.isfinite(x)),
                     "segments_of_unknown_wall_time": sum(1 for x in walls if not math.isfinite(x)),
                     "stopped_because": summ.get("stopped_because")}

    # Per pair: the change in IS and the two predictions of the wet case.
    rows = []
    for dry, wet, src_r1, src_r2, src_dry, src_wet, src_change, note in PAIRS:
        if dry not in info or wet not in info:
            continue
        d, w = info[dry]["stats"]["is_li"], info[wet]["stats"]["is_li"]
        if not d or not w:
            continue
        ch = (d["mean"] - w["mean"]) / d["mean"] * 100
        err = 100 * math.hypot(w["mean"] / d["mean"] ** 2 * d["sem"], w["sem"] / d["mean"])
        row = {"pair": "%s -> %s" % (dry, wet), "dry": dry, "wet": wet}
        row.update(phase_fields(info[wet]["phase"], "est_"))
        row.update(phase_fields(info[wet]["phase_measured"], "meas_"))
        row["meas_how"] = info[wet]["phase_measured_how"]
        row["measured_shear_rate_1_s"] = mean_of(info[wet]["stats"]["shear_rate_1_s"])
        row["measured_shear_rate_sem"] = sem_of(info[wet]["stats"]["shear_rate_1_s"])
        sig = abs(ch) > 2 * err
        row.update({"is_dry": d["mean"], "is_dry_sem": d["sem"], "dry_stationary": d["stationary"],
                    "is_wet": w["mean"], "is_wet_sem": w["sem"], "wet_stationary": w["stationary"],
                    "change_percent": ch, "change_sem": err, "significant": sig,
                    "sign_agrees_estimate": (ch > 0) == (row["est_phase"] == "M"),
                    "sign_agrees_measured": (ch > 0) == (row["meas_phase"] == "M"),
                    "sheared_time_dry_s": info[dry]["sheared_time"], "sheared_time_wet_s": info[wet]["sheared_time"],
                    "source_R1": src_r1, "source_R2": src_r2, "source_is_dry": src_dry, "source_is_wet": src_wet,
                    "source_change_percent": src_change, "note": note})
        rows.append(row)
    with open(os.path.join(out, "table.csv"), "w", newline="") as f:
        if rows:
            wr = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            wr.writeheader()
            wr.writerows(rows)
    case_rows = []
    for c in cases:
        if c not in info:
            continue
        i, st = info[c], info[c]["stats"]
        r = {"case": c, "wet": CASES[c][3], "particles": i["summary"]["particles"], "sheared_time_s": i["sheared_time"],
             "lid_travel_m": i["lid_travel"], "lid_landed": i["summary"].get("lid", {}).get("landed")}
        for k in ("is_li", "small_height_ratio", "shear_rate_1_s", "lid_height_m", "lid_normal_stress_Pa",
                  "lid_shear_stress_Pa", "floor_normal_stress_Pa", "floor_shear_stress_Pa", "side_shear_stress_Pa"):
            r[k] = mean_of(st[k])
            r[k + "_sem"] = sem_of(st[k])
            r[k + "_stationary"] = st[k]["stationary"] if st[k] else None
        r["lid_height_start_of_shear_m"] = i["lid_height_start"]
        r["dilation_m"] = r["lid_height_m"] - i["lid_height_start"]
        r["lid_friction"] = r["lid_shear_stress_Pa"] / r["lid_normal_stress_Pa"] if r["lid_normal_stress_Pa"] else NAN
        r["wall_seconds"] = timing[c]["wall_seconds"]
        case_rows.append(r)
    with open(os.path.join(out, "cases.csv"), "w", newline="") as f:
        if case_rows:
            wr = csv.DictWriter(f, fieldnames=list(case_rows[0].keys()))
            wr.writeheader()
            wr.writerows(case_rows)

    # The answer to "harder shearing segregates more?" (7.6c fast wet against 7.6e slow wet; the dry controls).
    def verdict(fast, slow):
        dd = difference(info[fast]["stats"]["is_li"], info[slow]["stats"]["is_li"]) \
            if fast in info and slow in info else None
        if not dd:
            return None, "not run"
        diff, se = dd
        if abs(diff) <= 2 * se:
            return dd, "not resolved (IS fast - slow = %+.3f ± %.3f, within 2 sigma)" % dd
        return dd, "%s (IS fast - slow = %+.3f ± %.3f)" % (
            "yes: the faster-sheared bed is the more segregated" if diff > 0 else
            "no: the faster-sheared bed is the more mixed", diff, se)

    wet_dd, wet_v = verdict("7.6c", "7.6e")
    dry_dd, dry_v = verdict("7.6a", "7.6a-slow")

    # The asymptote bracketed by the layered and the mixed start, and what the brackets order.
    def ends(c):
        return {"end": info[c]["is_end"], "half": info[c]["stats"]["is_li"]} if c in info else None
    brackets = {cond: bracket.bracket(ends(lay), ends(mix)) for cond, lay, mix in BRACKETS}
    with open(os.path.join(out, "bracket.csv"), "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(["condition", "layered", "mixed", "lower", "lower_sem", "upper", "upper_sem", "width",
                     "width_sem", "closed", "rate_lower_per_s", "rate_upper_per_s", "seconds_to_close", "notes"])
        for cond, lay, mix in BRACKETS:
            b = brackets[cond]
            if b:
                wr.writerow([cond, lay, mix, b["lower"], b["lower_sem"], b["upper"], b["upper_sem"], b["width"],
                             b["width_sem"], b["closed"], b["rate_lower_per_s"], b["rate_upper_per_s"],
                             b["seconds_to_close"], "; ".join(b["notes"])])
    orders = {(x, y): bracket.order(brackets[x], brackets[y])
              for x, y in (("wet, 0.18 rps", "wet, 0.02 rps"), ("wet, 0.18 rps", "dry, 0.18 rps"))}

    def is_of(c):
        return pm(info[c]["stats"]["is_li"]) if c in info else "not run"

    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("Shear cell, Li 2005 table 5" + (" (QUICK MODE: a smoke test, the numbers mean nothing)" if a.quick else "")
                + ". IS = eq. 6.11 (`is_li`, side view), the block mean over the last half of the sheared time ± its "
                "standard error; change % = eq. 6.12 (> 0: more mixed than dry, the M phase). Predicted phase of the "
                "wet case: the scene's estimate of the shear rate (lid speed / bed height) and the rate measured in "
                "the run; R1, R2 of the governing diagram.\n\n")
        f.write("| pair | predicted, scene estimate: diagram, R1, R2 -> phase | predicted, measured shear: rate 1/s, "
                "diagram, R1, R2 -> phase | IS dry | IS wet | change % | sign as predicted (estimate / measured) | "
                "source (table 5): R1, R2; IS dry -> wet, change |\n|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            def agree(key):
                return ("yes" if r[key] else "**no**") if r["significant"] else "not resolved"
            src_r = "%s, %s" % (fmt(r["source_R1"], 2), fmt(r["source_R2"], 2))
            f.write("| %s | %s, %s, %s -> %s | %s ± %s, %s, %s, %s -> %s%s | %s ± %s%s | %s ± %s%s | %+.1f ± %.1f%s | "
                    "%s / %s | %s; %.3f -> %.3f, %+.2f %%%s |\n" % (
                        r["pair"], r["est_diagram"], fmt(r["est_R1"], 2), fmt(r["est_R2"], 2), r["est_phase"],
                        fmt(r["measured_shear_rate_1_s"], 2), fmt(r["measured_shear_rate_sem"], 2), r["meas_diagram"],
                        fmt(r["meas_R1"], 2), fmt(r["meas_R2"], 2), r["meas_phase"],
                        "" if r["meas_how"] == "run" else " (%s)" % r["meas_how"],
                        fmt(r["is_dry"]), fmt(r["is_dry_sem"]), "" if r["dry_stationary"] else " (not stationary)",
                        fmt(r["is_wet"]), fmt(r["is_wet_sem"]), "" if r["wet_stationary"] else " (not stationary)",
                        r["change_percent"], r["change_sem"], "" if r["significant"] else " (within 2 sigma of 0)",
                        agree("sign_agrees_estimate"), agree("sign_agrees_measured"), src_r, r["source_is_dry"],
                        r["source_is_wet"], r["source_change_percent"], " (%s)" % r["note"] if r["note"] else ""))
        missing_pairs = ["%s -> %s" % (p[0], p[1]) for p in PAIRS if not any(r["dry"] == p[0] and r["wet"] == p[1]
                                                                           for r in rows)]
        if missing_pairs:
            f.write("\nNot (yet) in the table: %s.\n" % ", ".join(missing_pairs))
        f.write("\nPer case (asymptotic means over the last half of the sheared time ± standard errors; lid travel = "
                "lid speed x sheared time; dilation = asymptotic lid height - lid height when shearing starts; stresses "
                "per floor area, side = both side walls' drag):\n\n"
                "| case | particles | sheared s (lid travel m) | IS | COM height small/large | shear rate 1/s | "
                "lid height mm (dilation mm) | lid normal Pa | lid shear Pa | floor shear Pa | side shear Pa | "
                "lid shear/normal | wall s |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in case_rows:
            st = info[r["case"]]["stats"]
            f.write("| %s (%s) | %d | %.2f (%.3f) | %s | %s | %s | %s (%+.2f) | %s | %s | %s | %s | %s | %.0f |\n" % (
                r["case"], "wet" if r["wet"] else "dry", r["particles"], r["sheared_time_s"], r["lid_travel_m"],
                pm(st["is_li"]), pm(st["small_height_ratio"]), pm(st["shear_rate_1_s"], 2, flag=False),
                pm(st["lid_height_m"], 2, 1e3, flag=False), 1e3 * r["dilation_m"] if math.isfinite(r["dilation_m"]) else NAN,
                pm(st["lid_normal_stress_Pa"], 0, flag=False), pm(st["lid_shear_stress_Pa"], 0, flag=False),
                pm(st["floor_shear_stress_Pa"], 0, flag=False), pm(st["side_shear_stress_Pa"], 0, flag=False),
                fmt(r["lid_friction"], 2), r["wall_seconds"]))
        f.write("\n**Harder shearing segregates more?** Wet (θ 60/60°): 7.6c at 0.18 rps IS %s, 7.6e at 0.02 rps IS %s: "
                "%s. Dry controls: 7.6a at 0.18 rps IS %s, 7.6a-slow at 0.02 rps IS %s: %s. "
                "(The source: 7.6c 0.407, 7.6e 0.342, dry 7.6a 0.382 at 0.18 rps only: the fast wet bed more segregated "
                "than dry, -6.54 %%, the slow one more mixed, +10.47 %%; 7.6e ran twice as long, ~1/4.5 of the strain.)\n"
                % (is_of("7.6c"), is_of("7.6e"), wet_v, is_of("7.6a"), is_of("7.6a-slow"), dry_v))
        f.write("\n**The asymptote bracketed** (IS over the last eighth of the sheared time ± standard error: the mixed "
                "start's is a lower bound, the layered start's an upper bound of the asymptotic IS while each moves "
                "towards the other); rates = each bound's drift over the last half per second of shearing; closing = the "
                "further shearing that would close the bracket at those rates (a lower bound):\n\n"
                "| condition | mixed start (lower) | layered start (upper) | width | rate lower / upper 1/s | "
                "closing s (lid travel m) | notes |\n|---|---|---|---|---|---|---|\n")
        for cond, lay, mix in BRACKETS:
            b = brackets[cond]
            if not b:
                f.write("| %s | %s | %s | not run | | | |\n" % (cond, mix, lay))
                continue
            speed = info[lay]["summary"].get("lid", {}).get("speed_m_s", NAN)
            f.write("| %s | %s %s ± %s | %s %s ± %s | %s ± %s%s | %+.4f / %+.4f | %.0f (%.1f) | %s |\n" % (
                cond, mix, fmt(b["lower"]), fmt(b["lower_sem"]), lay, fmt(b["upper"]), fmt(b["upper_sem"]),
                fmt(b["width"]), fmt(b["width_sem"]), " (closed)" if b["closed"] else "", b["rate_lower_per_s"],
                b["rate_upper_per_s"], b["seconds_to_close"], b["seconds_to_close"] * speed, "; ".join(b["notes"])))
        for (x, y), (rel, sep) in orders.items():
            f.write("\nAt the asymptote, %s against %s: %s.\n" % (x, y, {
                ">": "the first is the more segregated (brackets apart by %.3f ± %.3f)" % sep if sep else "",
                "<": "the first is the more mixed (brackets apart by %.3f ± %.3f)" % sep if sep else "",
                "overlap": "not decided: the brackets overlap", "not run": "not run"}[rel]))
    json.dump({"study_wall_seconds_this_invocation": study_wall, "workers": a.workers, "quick": a.quick,
               "dem": os.path.abspath(a.dem),
               "machine": "%s, %d cores%s" % (os.uname().nodename, os.cpu_count(), cpu_model()), "cases": timing,
               "statistics": {c: info[c]["stats"] for c in info},
               "harder_shearing": {"wet_fast_minus_slow": wet_dd, "dry_fast_minus_slow": dry_dd},
               "brackets": brackets, "bracket_order": {"%s vs %s" % k: v[0] for k, v in orders.items()}},
              open(os.path.join(out, "timing.json"), "w"), indent=1)

    # Figures (dem_figure: the engine's cairo plotting).
    have_fig = os.access(fig, os.X_OK)
    for name in FIGURES:  # a figure left from an earlier invocation must not pass for this one's
        if os.path.exists(os.path.join(out, name)):
            os.remove(os.path.join(out, name))
    if have_fig and info:
        series = ["%s=%s:sheared_time_s:is_li" % (c, os.path.join(out, "is_%s.csv" % c)) for c in cases if c in info]
        subprocess.run([fig, "xy", os.path.join(out, "is_vs_time.png"), "--title",
                        "Intensity of segregation (eq. 6.11) against sheared time (as fig. 28)", "--xlabel",
                        "sheared time [s]", "--ylabel", "IS"] + series, check=True)
        series = ["%s%s=%s:lid_travel_m:is_li" % (c, "" if c == mix else " (layered)", os.path.join(out, "is_%s.csv" % c))
                  for _, lay, mix in BRACKETS for c in (lay, mix) if c in info]
        if series:
            subprocess.run([fig, "xy", os.path.join(out, "bracket.png"), "--title",
                            "IS (eq. 6.11), layered and mixed starts, against the lid's travel", "--xlabel",
                            "lid travel [m] (0.61 m = one ring revolution at the mean radius)", "--ylabel", "IS"]
                           + series, check=True)
        cv = os.path.join(out, "change_vs_R.csv")
        with open(cv, "w", newline="") as f:
            wr = csv.writer(f)
            wr.writerow(["pair", "R1", "R2", "R1_measured_shear", "R2_measured_shear", "change_percent", "change_sem"])
            for r in rows:
                wr.writerow([r["pair"], r["est_R1"], r["est_R2"], r["meas_R1"], r["meas_R2"], r["change_percent"],
                             r["change_sem"]])
        if rows:
            subprocess.run([fig, "xy", os.path.join(out, "change_vs_R.png"), "--scatter", "--hline", "0",
                            "--title", "Mixing extent change against R (as fig. 29): > 0 more mixed",
                            "--xlabel", "R1, R2 of the governing diagram", "--ylabel", "change % (eq. 6.12)",
                            "R1 (scene estimate)=%s:R1:change_percent" % cv,
                            "R2 (scene estimate)=%s:R2:change_percent" % cv,
                            "R1 (measured shear)=%s:R1_measured_shear:change_percent" % cv,
                            "R2 (measured shear)=%s:R2_measured_shear:change_percent" % cv], check=True)
        tiles = []
        for r in rows:  # one row per pair: dry | wet (a dry control shared by pairs is repeated)
            for c, kind in ((r["dry"], "dry"), (r["wet"], "wet")):
                s = info[c]["stats"]["is_li"]
                tiles.append("%s %s, %.3g s sheared, IS %.3f=%s" % (c, kind, info[c]["sheared_time"], s["mean"],
                                                                   os.path.join(segments(runs, c)[-1], "side.png")))
        if tiles:
            subprocess.run([fig, "montage", os.path.join(out, "end_states.png"), "--columns", "2", "--tile-width", "480",
                            "--title", "End states (as figs 25-27 left): dry | wet per pair; IS over the last half"] + tiles,
                           check=True)
        tiles = ["%s %s=%s" % (c, "wet" if CASES[c][3] else "dry", os.path.join(segments(runs, c)[-1], "profiles.png"))
                 for c in cases if c in info and os.path.exists(os.path.join(segments(runs, c)[-1], "profiles.png"))]
        if tiles:
            subprocess.run([fig, "montage", os.path.join(out, "profiles.png"), "--columns", "2", "--tile-width", "560",
                            "--title", "Small-bead concentration and velocity against height (as figs 25-27 right)"]
                           + tiles, check=True)
    elif not have_fig:
        print("shear_study: no dem_figure at %s: tables only" % fig, file=sys.stderr)
    print(open(os.path.join(out, "table.md")).read())
    print("# study wall time (this invocation): %.0f s; results in %s" % (study_wall, out))
    # A smoke test must be able to fail: every pair in the table, every figure written.
    missing = list(missing_pairs)
    if have_fig:
        missing += [f for f in FIGURES if not os.path.exists(os.path.join(out, f))]
    elif a.quick:
        missing.append("dem_figure (%s)" % fig)
    if failed or (not only and missing):
        print("shear_study: FAILED runs: %d, missing: %s" % (len(failed), ", ".join(missing) or "-"), file=sys.stderr)
        sys.exit(1)


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return ", " + line.split(":", 1)[1].strip()
    except OSError:
        pass
    return ""


if __name__ == "__main__":
    main()
