#!/usr/bin/env python3
"""What accuracy costs, on the tumbler's stationary statistics (issue 14).

For every accuracy knob (time step, neighbour skin, reorder interval, normal, tangential and
rolling laws, precision, capillary table resolution, lubrication regularisation) this measures
the effect on the statistics a tumbler study reports, time-averaged over a stationary window and
over an ensemble of seeds, with a 95 % confidence interval, and its cost relative to the default.
Impacts are measured against their closed forms (bench/accuracy/study.py's formulas).

Design (docs/accuracy.md, "The stationary study"):
  1. Spin-up, once per seed and bed (dry: scenes/tumbler.toml, wet: scenes/tumbler_wet.toml): the
     default scene from its segregated insertion with run.seed = k, for SPINUP revolutions; its
     final.data is the seed's start state (the ensemble is a perturbation of the initial state).
  2. Window runs: every setting, from every seed's start state (initial.lammps_data), for
     TRANSIENT + WINDOW revolutions; the first TRANSIENT revolutions (the bed forgetting the
     default settings it was spun up with) are dropped, the statistics are averaged over the rest.
  3. The effect of a setting is paired by seed: d_k = m_k(setting) - m_k(default), its mean and
     t(n-1) sd(d)/sqrt(n). Cost: the child's CPU seconds per simulated revolution (os.wait4),
     the median over seeds, over the default's. Everything in stationary_analysis.py.

Resumable: a run whose directory holds summary.json and cost.json is not repeated; results are
re-analysed from the run directories each time (--analyse-only skips running).
Quick mode (CI smoke test): a 3 cm drum, hundredths of a revolution, 2 seeds, one setting per knob.

Usage: stationary_study.py [--quick] [--fresh] [--dem PATH] [--dem-float PATH] [--runs DIR]
                           [--out DIR] [--seeds N] [--jobs N] [--only knob,knob] [--analyse-only]
"""
import argparse
import concurrent.futures as cf
import json
import os
import shutil
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import stationary_analysis as sa  # noqa: E402

DRY, WET = "scenes/tumbler.toml", "scenes/tumbler_wet.toml"
ROLL = {"species.0.rolling_friction": "0.1", "species.1.rolling_friction": "0.1", "wall.rolling_friction": "0.1"}

# (knob, setting label, bed, overrides, precision). The first entry of each bed is its default.
# The defaults are those of scenes/tumbler.toml: dt_fraction 0.25, skin 0.05, reorder_every 20,
# thornton + mindlin, no rolling resistance, double; the wet bed adds table_points 64, min_gap 1e-3.
SETTINGS = [
    ("default", "default", "dry", {}, "double"),
    ("dt_fraction", "0.1", "dry", {"run.dt_fraction": "0.1"}, "double"),
    # 0.4 is refused by the engine: at max_impact_speed 0.5 m/s it resolves a small-small collision in
    # 8.1 steps (< 10); the largest it accepts is 0.325.
    ("dt_fraction", "0.32", "dry", {"run.dt_fraction": "0.32"}, "double"),
    ("skin", "0.02", "dry", {"run.skin": "0.02"}, "double"),
    ("skin", "0.2", "dry", {"run.skin": "0.2"}, "double"),
    ("reorder_every", "0", "dry", {"run.reorder_every": "0"}, "double"),
    ("reorder_every", "200", "dry", {"run.reorder_every": "200"}, "double"),
    ("normal", "hertz", "dry", {"model.normal": '"hertz"'}, "double"),
    ("tangential", "linear_coulomb", "dry", {"model.tangential": '"linear_coulomb"'}, "double"),
    ("tangential", "none", "dry", {"model.tangential": '"none"'}, "double"),
    ("rolling", "constant_torque", "dry", dict(ROLL, **{"model.rolling": '"constant_torque"'}), "double"),
    ("rolling", "epsd", "dry", dict(ROLL, **{"model.rolling": '"epsd"'}), "double"),
    ("precision", "float", "dry", {}, "float"),
    ("default", "default", "wet", {}, "double"),
    ("table_points", "16", "wet", {"capillary.table_points": "16"}, "double"),
    ("table_points", "256", "wet", {"capillary.table_points": "256"}, "double"),
    ("min_gap", "1e-4", "wet", {"lubrication.min_gap": "1e-4"}, "double"),
    ("min_gap", "1e-2", "wet", {"lubrication.min_gap": "1e-2"}, "double"),
]
# The order the full study runs them in (the question a newcomer asks first: the time step).
PRIORITY = ["default", "dt_fraction", "precision", "normal", "tangential", "rolling", "skin", "reorder_every",
            "table_points", "min_gap"]
QUICK_SKIP = {("dt_fraction", "0.32"), ("skin", "0.2"), ("reorder_every", "200"), ("tangential", "none"),
              ("rolling", "epsd"), ("table_points", "256"), ("min_gap", "1e-2")}


def setting_id(knob, label, bed):
    return "%s_%s_%s" % (bed, knob, label) if knob != "default" else "%s_default" % bed


class Study:
    def __init__(self, args):
        self.a = args
        q = args.quick
        self.spinup = 0.02 if q else args.spinup
        self.transient = 0.005 if q else args.transient
        self.window = 0.02 if q else args.window
        self.series = 0.002 if q else 0.05       # s between series rows (1/40 rev at 30 rpm in full)
        self.base = {"run.snapshot_interval": "0"}
        if q:  # a 3 cm drum (about a quarter of the beds' particles)
            self.base.update({"tumbler.diameter": "0.03"})
        self.lock = threading.Lock()
        self.failures = []
        self.warned = False

    def binary(self, precision):
        return self.a.dem_float if precision == "float" else self.a.dem

    def run(self, out, scene, sets, precision, need_cost=True):
        """One dem run into `out` (skipped when it is complete: summary.json, and cost.json where the
        cost is measured); returns None or the failure text."""
        if os.path.exists(os.path.join(out, "summary.json")) and (
                not need_cost or os.path.exists(os.path.join(out, "cost.json"))):
            return None
        shutil.rmtree(out, ignore_errors=True)
        os.makedirs(os.path.dirname(out), exist_ok=True)
        cmd = [self.binary(precision), "run", os.path.join(ROOT, scene), "--out", out, "--force", "--threads", "1",
               "--quiet"]
        for k, v in dict(self.base, **sets).items():
            cmd += ["--set", "%s=%s" % (k, v)]
        t0 = time.perf_counter()
        with open(out + ".log", "w") as log:
            p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
            _, status, ru = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t0
        rc = os.waitstatus_to_exitcode(status)
        if rc != 0:
            with open(out + ".log") as f:
                tail = (f.read().strip().splitlines() or ["exit %d" % rc])[-1]
            return "%s: exit %d: %s" % (os.path.basename(out), rc, tail)
        with open(os.path.join(out, "cost.json"), "w") as f:
            json.dump({"cpu_s": ru.ru_utime + ru.ru_stime, "wall_s": wall, "load_after": os.getloadavg()[0],
                       "command": cmd}, f, indent=1)
        # Keep the numbers, not the HDF5 snapshots (start and end only, but a few MB per run).
        for name in ("particles.h5", "particles.xdmf"):
            try:
                os.remove(os.path.join(out, name))
            except FileNotFoundError:
                pass
        return None

    def spinup_dir(self, bed, seed):
        return os.path.join(self.a.runs, "spinup", "%s_s%d" % (bed, seed))

    def spin(self, bed, seed):
        scene = DRY if bed == "dry" else WET
        sets = {"run.seed": str(seed), "tumbler.revolutions": repr(self.spinup), "run.series_interval": repr(self.series)}
        return self.run(self.spinup_dir(bed, seed), scene, sets, "double", need_cost=False)

    def window_run(self, st, seed):
        knob, label, bed, over, prec = st
        scene = DRY if bed == "dry" else WET
        data = os.path.join(self.spinup_dir(bed, seed), "final.data")
        sets = dict(over, **{"initial.lammps_data": '"%s"' % data,
                             "tumbler.revolutions": repr(self.transient + self.window),
                             "run.series_interval": repr(self.series)})
        out = os.path.join(self.a.runs, setting_id(knob, label, bed), "s%d" % seed)
        return self.run(out, scene, sets, prec)

    def is_asymptote(self, beds):
        """The default of each bed per seed from its segregated insertion until its IS is stationary
        (tumbler.until_stationary, the engine's criterion: the drift over the last half within twice
        its standard error), up to --max-rev revolutions: how long the IS takes to settle, and its
        stationary value (the analysis writes is_asymptote.csv)."""
        jobs = []
        for bed in beds:
            for k in range(1, self.a.seeds + 1):
                sets = {"run.seed": str(k), "tumbler.revolutions": repr(0.02 if self.a.quick else 2.0),
                        "tumbler.until_stationary": "true",
                        "tumbler.max_revolutions": repr(0.04 if self.a.quick else self.a.max_rev),
                        "run.series_interval": repr(self.series)}
                jobs.append((os.path.join(self.a.runs, "is_asymptote", "%s_s%d" % (bed, k)), DRY if bed == "dry" else WET,
                             sets))
        with cf.ThreadPoolExecutor(self.a.jobs) as ex:
            for err in ex.map(lambda j: self.run(j[0], j[1], j[2], "double"), jobs):
                if err:
                    self.failures.append(err)

    def cost_pass(self):
        """The cost of every setting measured apart from the window runs (which share the machine
        with each other and with whatever else runs): ROUNDS interleaved rounds, one run at a time,
        COST_REV revolutions from seed 1's start state; cost.json of each run as for the window runs."""
        sts = self.settings()
        rounds = 1 if self.a.quick else 3
        rev = 0.01 if self.a.quick else self.a.cost_rev
        t0 = time.time()
        for r in range(1, rounds + 1):
            for st in sts:
                knob, label, bed, over, prec = st
                data = os.path.join(self.spinup_dir(bed, 1), "final.data")
                if not os.path.exists(data):
                    continue
                sets = dict(over, **{"initial.lammps_data": '"%s"' % data, "tumbler.revolutions": repr(rev),
                                     "run.series_interval": repr(self.series)})
                out = os.path.join(self.a.runs, "cost", setting_id(knob, label, bed), "r%d" % r)
                err = self.run(out, DRY if bed == "dry" else WET, sets, prec)
                if err:
                    self.failures.append(err)
            print("[%4.0f s] cost round %d/%d done" % (time.time() - t0, r, rounds), flush=True)

    def settings(self, to_run=True):
        """The settings chosen (--quick, --only); to_run: without those whose binary is missing (the
        analysis keeps them: their results may be stored)."""
        only = set(self.a.only.split(",")) if self.a.only else None
        out = []
        for st in SETTINGS:
            if self.a.quick and (st[0], st[1]) in QUICK_SKIP:
                continue
            if only is not None and st[0] not in only and st[0] != "default":
                continue
            if to_run and st[4] == "float" and not os.access(self.a.dem_float, os.X_OK):
                if not self.warned:
                    self.warned = True
                    print("no float binary at %s: precision skipped (cmake --preset float && cmake --build --preset "
                          "float --target dem)" % self.a.dem_float, flush=True)
                continue
            out.append(st)
        if only is not None:  # a bed's default only where one of its knobs runs
            beds = {st[2] for st in out if st[0] != "default"}
            out = [st for st in out if st[0] != "default" or st[2] in beds]
        return sorted(out, key=lambda s: (PRIORITY.index(s[0]), s[2] != "dry"))

    def go(self):
        seeds = list(range(1, self.a.seeds + 1))
        sts = self.settings()
        beds = sorted({s[2] for s in sts})
        jobs = [("spin", bed, k) for bed in beds for k in seeds]
        t0 = time.time()
        done = [0]
        total = len(jobs) + len(sts) * len(seeds)

        def report(tag, err):
            with self.lock:
                done[0] += 1
                if err:
                    self.failures.append(err)
                print("[%4.0f s] %d/%d %s%s" % (time.time() - t0, done[0], total, tag, ("  FAILED: " + err) if err else ""),
                      flush=True)

        with cf.ThreadPoolExecutor(self.a.jobs) as ex:
            futs = {ex.submit(self.spin, bed, k): "spin-up %s seed %d" % (bed, k) for _, bed, k in jobs}
            for f in cf.as_completed(futs):
                report(futs[f], f.result())
            ok_beds = {bed for bed in beds if all(os.path.exists(os.path.join(self.spinup_dir(bed, k), "final.data"))
                                                  for k in seeds)}
            futs = {}
            for st in sts:  # seed-major inside each setting, settings in priority order
                if st[2] not in ok_beds:
                    continue
                for k in seeds:
                    futs[ex.submit(self.window_run, st, k)] = "%s seed %d" % (setting_id(st[0], st[1], st[2]), k)
            for f in cf.as_completed(futs):
                report(futs[f], f.result())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="smoke test: small drum, short runs, 2 seeds")
    ap.add_argument("--fresh", action="store_true", help="delete the run directory first")
    ap.add_argument("--dem", default=os.environ.get("DEM", os.path.join(ROOT, "build/openmp/dem")))
    ap.add_argument("--dem-float", default=os.environ.get("DEM_FLOAT", os.path.join(ROOT, "build/float/dem")))
    ap.add_argument("--runs", default=None, help="run directory (default runs/accuracy/stationary[_quick])")
    ap.add_argument("--out", default=None, help="results (default docs/accuracy/stationary; quick: RUNS/results)")
    ap.add_argument("--seeds", type=int, default=None, help="ensemble size (full 3, quick 2)")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time, one thread each")
    ap.add_argument("--spinup", type=float, default=1.5, help="revolutions of the spin-up (full mode)")
    ap.add_argument("--transient", type=float, default=0.5, help="revolutions dropped from each window run")
    ap.add_argument("--window", type=float, default=1.5, help="revolutions averaged over")
    ap.add_argument("--only", default="", help="comma-separated knobs (the defaults always run)")
    ap.add_argument("--analyse-only", action="store_true", help="only analyse the runs already there")
    ap.add_argument("--no-impacts", action="store_true", help="skip the impact closed-form rows")
    ap.add_argument("--readme", default=None, help="README whose table to rewrite (full mode: README.md; 'none')")
    ap.add_argument("--no-cost", action="store_true", help="skip the separate cost pass")
    ap.add_argument("--cost-only", action="store_true", help="only the cost pass (and the impacts), no window runs")
    ap.add_argument("--cost-rev", type=float, default=0.2, help="revolutions of each cost-pass run")
    ap.add_argument("--is-asymptote", default="", metavar="BEDS",
                    help="comma-separated beds (dry, wet): run each seed's default until its IS is stationary")
    ap.add_argument("--max-rev", type=float, default=10.0, help="the cap of an --is-asymptote run (revolutions)")
    a = ap.parse_args()
    a.seeds = a.seeds or (2 if a.quick else 3)
    a.readme = a.readme or ("none" if a.quick else os.path.join(ROOT, "README.md"))
    a.runs = os.path.abspath(a.runs or os.path.join(ROOT, "runs/accuracy", "stationary_quick" if a.quick else "stationary"))
    a.out = os.path.abspath(a.out or (os.path.join(a.runs, "results") if a.quick else os.path.join(ROOT, "docs/accuracy/stationary")))
    if not os.access(a.dem, os.X_OK):
        sys.exit("stationary_study.py: no dem binary at %s (--dem or DEM=...)" % a.dem)
    if a.fresh:
        shutil.rmtree(a.runs, ignore_errors=True)
    os.makedirs(a.runs, exist_ok=True)
    st = Study(a)
    print("# %s  %s, %d seeds, spin-up %.3g rev, transient %.3g rev, window %.3g rev, %d jobs; load %.2f" % (
        time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "quick" if a.quick else "full", a.seeds, st.spinup,
        st.transient, st.window, a.jobs, os.getloadavg()[0]), flush=True)
    if a.is_asymptote and not a.analyse_only:
        st.is_asymptote([b for b in a.is_asymptote.split(",") if b])
    elif not a.analyse_only:
        if not a.cost_only:
            st.go()
        if not a.no_cost:
            st.cost_pass()
        if not a.no_impacts:
            sa.impact_rows(a, os.path.join(a.runs, "impacts"))
        if a.quick:  # the smoke test covers the until-stationary runs too (capped at 0.04 revolution)
            st.is_asymptote(["dry"])
    meta = {"quick": a.quick, "seeds": a.seeds, "cost_rev": 0.01 if a.quick else a.cost_rev, "spinup_rev": st.spinup, "transient_rev": st.transient,
            "window_rev": st.window, "series_interval_s": st.series, "jobs": a.jobs,
            "dem": os.path.relpath(a.dem, ROOT) if a.dem.startswith(ROOT) else a.dem}
    n = sa.analyse(a.runs, a.out, [(s, setting_id(s[0], s[1], s[2])) for s in st.settings(to_run=False)], a.seeds, meta)
    if n and a.readme != "none":
        sa.update_readme(a.readme, os.path.join(a.out, "table.md"))
    if st.failures:
        print("failed runs:\n  " + "\n  ".join(st.failures), file=sys.stderr)
        sys.exit(1)
    if n == 0:
        sys.exit("stationary_study.py: nothing to analyse yet")
    if a.quick:  # the smoke test: every setting analysed, every output written
        missing = check_outputs(a.out, st.settings(), not a.no_impacts)
        missing += check_store(a, st, meta)
        if missing:
            sys.exit("stationary_study.py --quick: missing: " + "; ".join(missing))
        print("quick study complete: %d settings, outputs in %s" % (n, a.out))


def check_store(a, st, meta):
    """The results again from the store alone (runs.json, no run directories), as on a fresh machine
    that has the committed results but not runs/: every text output must come out byte for byte."""
    again, empty = a.out + "_from_store", a.runs + "_empty"
    for d in (again, empty):
        shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(a.out, again)
    os.makedirs(empty)
    sa.analyse(empty, again, [(s, setting_id(s[0], s[1], s[2])) for s in st.settings(to_run=False)], a.seeds, meta)
    bad = []
    for name in sorted(os.listdir(a.out)):
        if name.endswith((".csv", ".json", ".md")):
            with open(os.path.join(a.out, name), "rb") as f, open(os.path.join(again, name), "rb") as g:
                if f.read() != g.read():
                    bad.append("%s differs when analysed from %s alone" % (name, sa.STORE))
    return bad


def check_outputs(out, settings, impacts):
    missing = []
    rows = []
    if os.path.exists(os.path.join(out, "stationary.csv")):
        import csv
        with open(os.path.join(out, "stationary.csv")) as f:
            rows = list(csv.DictReader(f))
    for knob, label, bed, _, _ in settings:
        n = sum(1 for r in rows if r["knob"] == knob and r["setting"] == label and r["bed"] == bed)
        if n != len(sa.STATS):
            missing.append("stationary.csv rows of %s %s (%s): %d of %d" % (knob, label, bed, n, len(sa.STATS)))
        if knob != "default" and not os.path.exists(os.path.join(out, "panel_%s_%s.png" % (bed, knob))):
            missing.append("panel_%s_%s.png" % (bed, knob))
    for name in ["table.md", "expected_error.json", "resolution.csv", "overview.png", "savings.png",
                 "is_asymptote.csv"] + (
            ["impacts.csv"] if impacts else []):
        if not os.path.exists(os.path.join(out, name)):
            missing.append(name)
    return missing


if __name__ == "__main__":
    main()
