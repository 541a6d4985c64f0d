"""Analysis of the stationary accuracy study (bench/accuracy/stationary_study.py); standard library
only (the pictures are in stationary_plots.py).

Per run: the window is the series rows with revolutions >= TRANSIENT; each statistic is the mean of
its non-NaN rows there, and the mean of each of BLOCKS equal spans of the window (the within-run
spread, for the resolution table). The segregation profile is radial_profile.csv's small-species
concentration against distance from the centre of circulation, averaged over the window's rows
bin by bin (weighted by the bin's particles); its scalar is the core concentration (the bins within
two large diameters of the centre), where a size-segregating drum gathers its small beads.

Per setting: the effect is paired by seed (the same start state): d_k = m_k(setting) - m_k(default),
effect = mean d, ci = t_{0.975, n-1} sd(d) / sqrt(n). The noise band is what two ensembles of the
default would differ by: t sd(m_default) sqrt(2 / n). A setting's effect counts where |effect| > ci
(its interval excludes zero). Cost: CPU seconds of the run per simulated revolution, the median
over seeds, over the default's (same bed, same machine, same study run).
"""
import csv
import json
import math
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# (key, series column or special, label, unit, scale to the unit)
STATS = [
    ("angle_deg", "angle_of_repose_deg", "dynamic angle of repose", "deg", 1.0),
    ("layer_mm", "flowing_layer_thickness_m", "flowing-layer thickness", "mm", 1e3),
    ("u_surface_mm_s", "surface_velocity_m_s", "surface velocity", "mm/s", 1e3),
    ("is", "intensity_of_segregation", "intensity of segregation (eq. 6.11)", "-", 1.0),
    ("core_small", "@core", "small fraction in the core (r < 2 d_large)", "-", 1.0),
    ("torque_mNm", "drum_torque_Nm", "drum torque", "mN m", 1e3),
    ("ke_uJ", "kinetic_energy", "kinetic energy", "uJ", 1e6),
]
BLOCKS = 3
# The most accurate setting of a knob that has an order (a finer step, a finer table, a smaller
# regularisation gap): the defaults are also compared with it. Skin and reorder interval change
# rounding only; the laws and the precision are compared with the default.
REFERENCE = {"dt_fraction": "0.1", "table_points": "256", "min_gap": "1e-4"}
# Each knob's default as the study labels it (scenes/tumbler.toml and scenes/tumbler_wet.toml).
DEFAULTS = {"dt_fraction": "0.25", "skin": "0.05", "reorder_every": "20", "normal": "thornton",
            "tangential": "mindlin", "rolling": "none", "precision": "double", "table_points": "64", "min_gap": "1e-3"}
R_CORE = 4.8e-3  # m: two large diameters of scenes/tumbler.toml (2.4 mm beads); its profile bins are 2.4 mm
# Two-sided 95 % Student t quantiles by degrees of freedom.
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228,
       15: 2.131, 20: 2.086, 30: 2.042}


def t95(df):
    if df <= 0:
        return float("nan")
    if df in T95:
        return T95[df]
    return T95[max(k for k in T95 if k <= df)] if df < 30 else 1.96 + 2.4 / df


def read_csv(path):
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        cols = {h: [] for h in head}
        for row in r:
            for h, v in zip(head, row):
                try:
                    cols[h].append(float(v))
                except ValueError:
                    cols[h].append(float("nan"))
    return cols


def mean_finite(v):
    v = [x for x in v if math.isfinite(x)]
    return sum(v) / len(v) if v else float("nan")


def run_stats(run_dir, transient):
    """{stat: (window mean, [block means])} and the window's mean radial profile {r_mm: c}."""
    s = read_csv(os.path.join(run_dir, "series.csv"))
    rev = s["revolutions"]
    keep = [i for i, r in enumerate(rev) if r >= transient - 1e-9]
    if len(keep) < 2 * BLOCKS:
        raise ValueError("%s: %d series rows in the window (need >= %d)" % (run_dir, len(keep), 2 * BLOCKS))
    r0, r1 = rev[keep[0]], rev[keep[-1]]
    out = {}
    p = read_csv(os.path.join(run_dir, "radial_profile.csv"))
    prof_rows = [i for i, r in enumerate(p["revolutions"]) if r >= transient - 1e-9]
    with open(os.path.join(run_dir, "summary.json")) as f:
        summ = json.load(f)

    def core(rows):
        num = sum(p["small_concentration"][i] * p["particles"][i] for i in rows if p["distance_m"][i] < R_CORE)
        den = sum(p["particles"][i] for i in rows if p["distance_m"][i] < R_CORE)
        return num / den if den > 0 else float("nan")

    for key, col, _, _, scale in STATS:
        if col == "@core":
            whole = core(prof_rows)
            blocks = []
            for b in range(BLOCKS):
                lo, hi = r0 + (r1 - r0) * b / BLOCKS, r0 + (r1 - r0) * (b + 1) / BLOCKS
                blocks.append(core([i for i in prof_rows if lo <= p["revolutions"][i] <= hi]))
        else:
            v = s[col]
            whole = mean_finite([v[i] for i in keep]) * scale
            blocks = []
            for b in range(BLOCKS):
                lo, hi = r0 + (r1 - r0) * b / BLOCKS, r0 + (r1 - r0) * (b + 1) / BLOCKS
                blocks.append(mean_finite([v[i] for i in keep if lo <= rev[i] <= hi]) * scale)
        out[key] = (whole, blocks)
    prof = {}
    for i in prof_rows:
        k = round(p["distance_m"][i] * 1e3, 3)
        a = prof.setdefault(k, [0.0, 0.0])
        a[0] += p["small_concentration"][i] * p["particles"][i]
        a[1] += p["particles"][i]
    profile = {k: v[0] / v[1] for k, v in sorted(prof.items()) if v[1] > 0}
    with open(os.path.join(run_dir, "cost.json")) as f:
        cost = json.load(f)
    revs = summ["revolutions"]
    return {"stats": out, "profile": profile, "cpu_per_rev": cost["cpu_s"] / revs, "wall_per_rev": cost["wall_s"] / revs,
            "window": (r0, r1), "steps": summ["steps"], "dt": summ["dt"], "rebuilds": summ.get("neighbour_rebuilds", 0),
            "particles": summ["particles"]}


def pass_runs(runs, sid):
    """{round: (CPU seconds, revolutions)} of a setting's cost-pass runs (runs/cost/SID/rN)."""
    out = {}
    d = os.path.join(runs, "cost", sid)
    for name in sorted(os.listdir(d)) if os.path.isdir(d) else []:
        try:
            with open(os.path.join(d, name, "cost.json")) as f:
                cpu = json.load(f)["cpu_s"]
            with open(os.path.join(d, name, "summary.json")) as f:
                out[int(name[1:])] = (cpu, json.load(f)["revolutions"])
        except (OSError, ValueError, KeyError):
            continue
    return out


def sd(v):
    """Sample standard deviation; NaN with fewer than two values or any non-finite one."""
    if len(v) < 2 or not all(math.isfinite(x) for x in v):
        return float("nan")
    m = sum(v) / len(v)
    return math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))


def fmt(x, digits=3):
    return "" if x is None or (isinstance(x, float) and not math.isfinite(x)) else "%.*g" % (digits, x)


# The study's memory across machines (`out`/runs.json, committed with the results): every run's
# statistics, the cost pass's CPU and every cost.json, so that the run directories (runs/, not
# committed, gone on a fresh machine) are needed only for runs not yet stored. "carried" holds the
# rows of an earlier machine whose per-seed values were never stored (the dry bed of December 2026):
# they are written again as they were, never recomputed.
STORE = "runs.json"
NUMERIC = ("default_mean", "setting_mean", "effect", "effect_ci95", "noise_band95", "cost_ratio", "cost_ratio_min",
           "cost_ratio_max", "cpu_s_per_rev", "effect_vs_reference", "ci95_vs_reference")


def load_store(out):
    path = os.path.join(out, STORE)
    if not os.path.exists(path):
        return {"runs": {}, "cost_pass": {}, "cost_files": {}, "carried": {}, "is_asymptote": {}}
    with open(path) as f:
        st = json.load(f)
    for k in ("runs", "cost_pass", "cost_files", "carried", "is_asymptote"):
        st.setdefault(k, {})
    for v in st["runs"].values():  # JSON made the tuples lists and the profile's radii strings
        v["stats"] = {k: (w, b) for k, (w, b) in v["stats"].items()}
        v["window"] = tuple(v["window"])
        v["profile"] = {float(r): c for r, c in v["profile"].items()}
    return st


def typed_row(r):
    """A stationary.csv row read back (strings) with its numbers as numbers ('' is NaN)."""
    r = dict(r)
    for k in NUMERIC:
        r[k] = float(r[k]) if r.get(k, "") != "" else float("nan")
    for k in ("significant", "significant_vs_reference", "seeds"):
        r[k] = int(r[k]) if r.get(k, "") != "" else 0
    return r


def asymptote_rows(runs, out, seeds, store):
    """is_asymptote.csv: per bed and seed, the until-stationary run of the default (its directory, else
    the store's "is_asymptote", which it updates): revolutions run, why it stopped, the block-averaged
    IS (eq. 6.11, is_li) over the last half with its standard error and drift over that half."""
    found = store["is_asymptote"]
    for bed in ("dry", "wet"):
        for k in range(1, seeds + 1):
            d = os.path.join(runs, "is_asymptote", "%s_s%d" % (bed, k))
            try:
                with open(os.path.join(d, "summary.json")) as f:
                    sm = json.load(f)
                with open(os.path.join(d, "cost.json")) as f:
                    cpu = json.load(f)["cpu_s"]
            except (OSError, ValueError):
                continue
            w = sm["asymptotic"]["intensity_of_segregation_li"]
            found["%s_s%d" % (bed, k)] = {"bed": bed, "seed": k, "revolutions": sm["revolutions"],
                                          "stopped_because": sm["stopped_because"], "is_li": w["mean"],
                                          "is_li_se": w["standard_error"], "drift_over_window": w["drift"],
                                          "drift_se": w["drift_standard_error"], "stationary": w["stationary"],
                                          "window": sm["asymptotic"]["window_revolutions"], "cpu_s": cpu}
    if not found:
        return
    fields = ["bed", "seed", "revolutions", "stopped_because", "is_li", "is_li_se", "drift_over_window", "drift_se",
              "stationary", "window", "cpu_s"]
    with open(os.path.join(out, "is_asymptote.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for _, r in sorted(found.items()):
            w.writerow({k: (fmt(v, 5) if isinstance(v, float) else "%.4g-%.4g" % tuple(v) if k == "window" else v)
                        for k, v in r.items()})


def analyse(runs, out, settings, seeds, meta):
    """Reads every complete run (from its directory, else from the store), writes stationary.csv,
    resolution.csv, expected_error.json, table.md, is_asymptote.csv, the pictures and the store into
    `out`; returns the number of settings analysed."""
    os.makedirs(out, exist_ok=True)
    store = load_store(out)
    asymptote_rows(runs, out, seeds, store)
    transient = meta["transient_rev"]
    per = {}  # setting id -> {seed: run stats}
    for st, sid in settings:
        for k in range(1, seeds + 1):
            d = os.path.join(runs, sid, "s%d" % k)
            if os.path.exists(os.path.join(d, "summary.json")) and os.path.exists(os.path.join(d, "cost.json")):
                try:
                    per.setdefault(sid, {})[k] = store["runs"]["%s/s%d" % (sid, k)] = run_stats(d, transient)
                except (ValueError, KeyError, ZeroDivisionError) as e:
                    print("  skipped %s: %s" % (d, e), file=sys.stderr)
            elif "%s/s%d" % (sid, k) in store["runs"]:
                per.setdefault(sid, {})[k] = store["runs"]["%s/s%d" % (sid, k)]
    passes = {}  # setting id -> {round: (CPU s, revolutions)}
    for st, sid in settings:
        stored = {int(r): tuple(v) for r, v in store["cost_pass"].get(sid, {}).items()}
        passes[sid] = {**stored, **pass_runs(runs, sid)}
        if passes[sid]:
            store["cost_pass"][sid] = {str(r): list(v) for r, v in sorted(passes[sid].items())}
    carried = {}
    for r in store["carried"].get("rows", []):
        carried.setdefault((r["knob"], r["setting"], r["bed"]), []).append(typed_row(r))
    rows, expected, done = [], {}, 0
    for st, sid in settings:
        knob, label, bed, over, prec = st
        base = per.get("%s_default" % bed, {})
        mine = per.get(sid, {})
        common = sorted(set(base) & set(mine))
        if not common:
            for r in carried.get((knob, label, bed), []):
                rows.append(r)
                e = expected.setdefault(knob, {}).setdefault(bed if knob == "default" else label, {
                    "bed": bed, "cost_ratio": round(r["cost_ratio"], 4), "seeds": r["seeds"], "statistics": {}})
                e["statistics"][r["statistic"]] = {"effect": float(fmt(r["effect"], 4) or "nan"),
                                                   "ci95": float(fmt(r["effect_ci95"], 4) or "nan"),
                                                   "unit": r["unit"], "significant": bool(r["significant"])}
            done += 1 if (knob, label, bed) in carried else 0
            continue
        done += 1
        n = len(common)
        pc_mine = {r: cpu / rev for r, (cpu, rev) in passes[sid].items()}
        pc_base = {r: cpu / rev for r, (cpu, rev) in passes.get("%s_default" % bed, {}).items()}
        rounds = sorted(set(pc_mine) & set(pc_base))
        if rounds:  # the cost pass: paired by round (interleaved, one run at a time)
            cost_spread = [pc_mine[r] / pc_base[r] for r in rounds]
            cost_source = "cost pass, %d rounds" % len(rounds)
        else:  # the window runs (two at a time, beside whatever else ran)
            cost_spread = [mine[k]["cpu_per_rev"] / base[k]["cpu_per_rev"] for k in common]
            cost_source = "window runs, %d seeds" % n
        cost_ratio = statistics.median(cost_spread)
        for key, _, name, unit, _ in STATS:
            m_def = [base[k]["stats"][key][0] for k in common]
            m_set = [mine[k]["stats"][key][0] for k in common]
            d = [a - b for a, b in zip(m_set, m_def)]
            eff = statistics.mean(d)
            ci = t95(n - 1) * sd(d) / math.sqrt(n) if n > 1 else float("nan")
            noise = t95(n - 1) * sd(m_def) * math.sqrt(2.0 / n) if n > 1 else float("nan")
            sig = math.isfinite(ci) and abs(eff) > ci
            # Against the knob's most accurate setting (REFERENCE), where it has one, paired the same way.
            ref = per.get("%s_%s_%s" % (bed, knob, REFERENCE[knob]), {}) if knob in REFERENCE else {}
            cr = sorted(set(common) & set(ref))
            if len(cr) > 1 and label != REFERENCE.get(knob):
                dr = [mine[k]["stats"][key][0] - ref[k]["stats"][key][0] for k in cr]
                eff_r, ci_r = statistics.mean(dr), t95(len(cr) - 1) * sd(dr) / math.sqrt(len(cr))
            else:
                eff_r, ci_r = (0.0 if label == REFERENCE.get(knob) else float("nan")), float("nan")
            sig_r = math.isfinite(ci_r) and abs(eff_r) > ci_r
            rows.append({"reference": REFERENCE.get(knob, ""), "effect_vs_reference": eff_r, "ci95_vs_reference": ci_r,
                         "significant_vs_reference": int(sig_r),"knob": knob, "setting": label, "bed": bed, "precision": prec, "statistic": key, "name": name,
                         "unit": unit, "default_mean": statistics.mean(m_def), "setting_mean": statistics.mean(m_set),
                         "effect": eff if knob != "default" else 0.0, "effect_ci95": ci if knob != "default" else noise,
                         "noise_band95": noise, "significant": int(sig) if knob != "default" else 0,
                         "cost_ratio": cost_ratio, "cost_ratio_min": min(cost_spread), "cost_ratio_max": max(cost_spread),
                         "cpu_s_per_rev": statistics.median(pc_mine.values()) if rounds else statistics.median(
                             mine[k]["cpu_per_rev"] for k in common), "cost_source": cost_source, "seeds": n,
                         "window_rev": "%.3g-%.3g" % mine[common[0]]["window"],
                         "overrides": " ".join("%s=%s" % kv for kv in over.items()) + (" (float build)" if prec == "float" else "")})
            # The defaults are keyed by bed (knobs.default.dry, knobs.default.wet), the settings by label.
            e = expected.setdefault(knob, {}).setdefault(bed if knob == "default" else label, {
                "bed": bed, "cost_ratio": round(cost_ratio, 4), "seeds": n, "statistics": {}})
            e["statistics"][key] = {"effect": float(fmt(eff if knob != "default" else 0.0, 4) or "nan"),
                                    "ci95": float(fmt(ci if knob != "default" else noise, 4) or "nan"),
                                    "unit": unit, "significant": bool(sig) if knob != "default" else False}
    fields = ["knob", "setting", "bed", "precision", "statistic", "name", "unit", "default_mean", "setting_mean",
              "effect", "effect_ci95", "noise_band95", "significant", "cost_ratio", "cost_ratio_min", "cost_ratio_max",
              "cpu_s_per_rev", "cost_source", "reference", "effect_vs_reference", "ci95_vs_reference",
              "significant_vs_reference", "seeds", "window_rev", "overrides"]
    with open(os.path.join(out, "stationary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: (fmt(v, 6) if isinstance(v, float) else v) for k, v in r.items()})
    cost_revs = sorted({round(v, 4) for st, sid in settings for _, v in passes[sid].values()})
    if cost_revs:  # what the cost pass actually ran (an --analyse-only call does not know)
        meta = dict(meta, cost_rev=cost_revs[0] if len(cost_revs) == 1 else cost_revs)
    res = resolution(per, seeds, meta)
    res_beds = {r["bed"] for r in res}
    res = sorted(res + [r for r in store["carried"].get("resolution", []) if r["bed"] not in res_beds],
                 key=lambda r: r["bed"] != "dry")
    with open(os.path.join(out, "resolution.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(res[0].keys()) if res else ["bed"])
        w.writeheader()
        for r in res:
            w.writerow({k: (fmt(v, 4) if isinstance(v, float) else v) for k, v in r.items()})
    impacts = []
    ip = os.path.join(out, "impacts.csv")
    if os.path.exists(ip):
        with open(ip) as f:
            impacts = list(csv.DictReader(f))
    with open(os.path.join(out, "expected_error.json"), "w") as f:
        json.dump({"measured_on": {"dry": "scenes/tumbler.toml", "wet": "scenes/tumbler_wet.toml"},
                   "defaults": DEFAULTS, "study": meta, "statistics": {k: {"name": n, "unit": u} for k, _, n, u, _ in STATS},
                   "knobs": expected,
                   "impacts": [{k: r[k] for k in ("knob", "setting", "scene", "metric", "error", "cost_ratio")} for r in impacts]},
                  f, indent=1, sort_keys=True)
    write_table(rows, res, impacts, meta, os.path.join(out, "table.md"))
    for dirpath, _, files in os.walk(runs):  # what the study cost: every run's cost.json
        if "cost.json" in files:
            with open(os.path.join(dirpath, "cost.json")) as f:
                c = json.load(f)
            b = os.path.relpath(c["command"][0], ROOT) if c["command"][0].startswith(ROOT) else c["command"][0]
            store["cost_files"][os.path.relpath(dirpath, runs)] = {"cpu_s": c["cpu_s"], "wall_s": c["wall_s"], "binary": b}
    old = store["carried"].get("meta", {})
    cpu, wall = old.get("total_cpu_s_of_timed_runs", 0.0), old.get("total_wall_s_of_timed_runs", 0.0)
    binaries = {b: set(v) for b, v in old.get("binaries", {}).items()}  # binary -> the settings (and passes) it ran
    for rel, c in store["cost_files"].items():
        cpu += c["cpu_s"]
        wall += c["wall_s"]
        kind = rel.split(os.sep)[0]
        binaries.setdefault(c["binary"], set()).add("cost pass" if kind == "cost" else "spin-up" if kind == "spinup" else kind)
    with open(os.path.join(out, "meta.json"), "w") as f:
        json.dump(dict(meta, settings_analysed=done, runs=sum(len(v) for v in per.values()) + old.get("runs", 0),
                       total_cpu_s_of_timed_runs=round(cpu), total_wall_s_of_timed_runs=round(wall),
                       binaries={b: sorted(v) for b, v in sorted(binaries.items())}), f, indent=1)
    for k in ("runs", "cost_pass", "cost_files", "is_asymptote"):  # the same file in whatever order runs were found
        store[k] = dict(sorted(store[k].items()))
    with open(os.path.join(out, STORE), "w") as f:
        json.dump(store, f, indent=0)
    try:
        import stationary_plots
        stationary_plots.draw(rows, impacts, per, settings, out)
    except ImportError as e:
        print("no pictures: %s (Debian python3-matplotlib; make test installs it)" % e, file=sys.stderr)
    print("analysed %d settings, %d runs -> %s" % (done, sum(len(v) for v in per.values()), out), flush=True)
    return done


def resolution(per, seeds, meta):
    """How many revolutions and seeds an effect needs: for each default statistic the spread of the
    seeds' window means (sd_seed, over a window of W revolutions) and of the blocks inside a run.
    If the window is longer than the correlation time, sd of a W-revolution mean ~ sigma sqrt(tau/W):
    the 95 % interval of a difference of two ensembles of n seeds of W revolutions each is
    ci(n, W) = t sd_seed sqrt(W0/W) sqrt(2/n); resolving an effect delta needs n W >= 2 (1.96 sd_seed / delta)^2 W0
    revolutions per setting (large n)."""
    out = []
    W0 = meta["window_rev"]
    for bed in ("dry", "wet"):
        base = per.get("%s_default" % bed, {})
        if len(base) < 2:
            continue
        cpu = statistics.median(v["cpu_per_rev"] for v in base.values())
        for key, _, name, unit, _ in STATS:
            ms = [v["stats"][key][0] for v in base.values()]
            blocks = [sd(v["stats"][key][1]) for v in base.values()
                      if all(math.isfinite(x) for x in v["stats"][key][1])]
            s = sd(ms)
            n = len(ms)
            ci_now = t95(n - 1) * s * math.sqrt(2.0 / n)
            ci_10x3 = 1.96 * s * math.sqrt(W0 / 10.0) * math.sqrt(2.0 / 3.0)
            # Drift: last block mean - first block mean over the 2/3 of the window between their centres,
            # per revolution, the mean over seeds (a relaxing statistic is not stationary yet).
            drifts = [(v["stats"][key][1][-1] - v["stats"][key][1][0]) / (W0 * (BLOCKS - 1) / BLOCKS)
                      for v in base.values() if all(math.isfinite(x) for x in v["stats"][key][1])]
            out.append({"bed": bed, "statistic": key, "unit": unit, "default_mean": statistics.mean(ms), "sd_seed": s,
                        "drift_per_rev": statistics.mean(drifts) if drifts else float("nan"),
                        "drift_per_rev_sd": sd(drifts),
                        "sd_block_in_run": statistics.mean(blocks) if blocks else float("nan"),
                        "seeds": n, "window_rev": W0, "ci95_of_difference_now": ci_now,
                        "ci95_10rev_3seeds": ci_10x3, "cpu_s_per_rev": cpu})
    return out


def write_table(rows, res, impacts, meta, path):
    """The README's table: one line per setting, the effect on each statistic (or 'noise'), cost."""
    keys = ["angle_deg", "layer_mm", "u_surface_mm_s", "is", "core_small"]
    by = {}
    for r in rows:
        by.setdefault((r["bed"], r["knob"], r["setting"]), {})[r["statistic"]] = r
    lines = ["| knob | setting (default) | cost | angle [deg] | layer [mm] | u_surface [mm/s] | IS | core small fraction |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for (bed, knob, setting), st in by.items():
        if knob == "default":
            cells = ["**%s bed, default** (%d seeds)" % (bed, st["angle_deg"]["seeds"]), "", "%.3g s/rev" % st["angle_deg"]["cpu_s_per_rev"]]
            for k in keys:
                r = st.get(k)
                cells.append("%s ± %s" % (fmt(r["default_mean"]), fmt(r["noise_band95"], 2)) if r else "")
        else:
            c = st["angle_deg"]["cost_ratio"]
            cells = [knob, "%s (%s)" % (setting, DEFAULTS.get(knob, "")), "%+.0f %%" % (100 * (c - 1))]
            for k in keys:
                r = st.get(k)
                if r is None:
                    cells.append("")
                    continue
                txt = "%+.2g ± %.2g" % (r["effect"], r["effect_ci95"]) if math.isfinite(r["effect_ci95"]) else "%+.2g" % r["effect"]
                cells.append("**%s**" % txt if r["significant"] else txt)
        lines.append("| " + " | ".join(cells) + " |")
    note = ("Effects are setting minus default, paired by seed, with 95 %% intervals over %d seeds of %.3g revolutions "
            "(after %.3g dropped); **bold** where the interval excludes zero. The default rows give the mean ± the noise "
            "band (what two default ensembles differ by). Cost: CPU time per revolution against the default. Where a knob "
            "has a most accurate setting (%s), the default's own error is minus that row's effect."
            % (meta["seeds"], meta["window_rev"], meta["transient_rev"],
               ", ".join("%s %s" % kv for kv in REFERENCE.items())))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n\n" + note + "\n")


def impact_rows(a, work):
    """Impacts against closed forms (study.py's formulas): restitution at three time steps, Hertz
    against Thornton, the tangential laws on the oblique impact, float against double."""
    sys.path.insert(0, HERE)
    import study
    os.makedirs(work, exist_ok=True)
    el, pl, ob = "scenes/impact_plane_elastic.toml", "scenes/impact_plane_plastic.toml", "scenes/impact_oblique.toml"
    rows = []

    def run(binary, scene, sets, tag):
        out = os.path.join(work, tag)
        cmd = [binary, "run", os.path.join(ROOT, scene), "--out", out, "--force", "--quiet", "--threads", "1"]
        for k, v in sets.items():
            cmd += ["--set", "%s=%s" % (k, v)]
        cpus = []
        for _ in range(1 if a.quick else 3):
            p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            _, status, ru = os.wait4(p.pid, 0)
            if os.waitstatus_to_exitcode(status) != 0:
                raise RuntimeError("impact run failed: %s" % " ".join(cmd))
            cpus.append(ru.ru_utime + ru.ru_stime)
        with open(os.path.join(out, "summary.json")) as f:
            return json.load(f), statistics.median(cpus)

    cf_el = study.impact_closed_forms(os.path.join(ROOT, el), {})
    cf_pl = study.impact_closed_forms(os.path.join(ROOT, pl), {})
    base = {}
    for f in ("0.1", "0.25", "0.4"):
        for scene, cfm, name in ((el, cf_el, "elastic"), (pl, cf_pl, "plastic")):
            s, cpu = run(a.dem, scene, {"run.dt_fraction": f}, "%s_dt%s" % (name, f))
            base.setdefault(name, {})[f] = cpu
            rows.append(("dt_fraction", f, os.path.basename(scene), "restitution_abs", abs(s["restitution_normal"] - cfm["e"]), cpu, name))
            if name == "elastic":
                rows.append(("dt_fraction", f, os.path.basename(scene), "contact_duration_rel",
                             abs(s["contact_duration"] - cfm["t_c"]) / cfm["t_c"], cpu, name))
    for n in ("thornton", "hertz"):
        s, cpu = run(a.dem, pl, {"model.normal": '"%s"' % n}, "plastic_%s" % n)
        rows.append(("normal", n, os.path.basename(pl), "restitution_abs_vs_thornton_closed_form",
                     abs(s["restitution_normal"] - cf_pl["e"]), cpu, "plastic"))
    ref, _ = run(a.dem, ob, {"run.dt_fraction": "0.02"}, "oblique_ref")
    s0 = None
    for t in ("mindlin", "linear_coulomb", "none"):
        s, cpu = run(a.dem, ob, {"model.tangential": '"%s"' % t}, "oblique_%s" % t)
        s0 = s0 or cpu
        rows.append(("tangential", t, os.path.basename(ob), "tangential_restitution_abs_vs_mindlin_dt0.02",
                     abs(s["restitution_tangential"]["contact_point"] - ref["restitution_tangential"]["contact_point"]), cpu, "oblique"))
    if os.access(a.dem_float, os.X_OK):
        for scene, cfm, name in ((el, cf_el, "elastic"), (pl, cf_pl, "plastic")):
            s, cpu = run(a.dem_float, scene, {}, "%s_float" % name)
            rows.append(("precision", "float", os.path.basename(scene), "restitution_abs", abs(s["restitution_normal"] - cfm["e"]), cpu, name))
    path = os.path.join(a.out, "impacts.csv")
    os.makedirs(a.out, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["knob", "setting", "scene", "metric", "error", "cpu_s", "cost_ratio"])
        for knob, setting, scene, metric, err, cpu, name in rows:
            ref_cpu = {"dt_fraction": base[name].get("0.25") if name in base else None}.get(knob)
            if knob == "normal":
                ref_cpu = [r[5] for r in rows if r[0] == "normal" and r[1] == "thornton"][0]
            elif knob == "tangential":
                ref_cpu = s0
            elif knob == "precision":
                ref_cpu = base[name]["0.25"]
            w.writerow([knob, setting, scene, metric, "%.4g" % err, "%.4g" % cpu, "%.3f" % (cpu / ref_cpu) if ref_cpu else ""])
    print("impacts: %d rows -> %s" % (len(rows), path), flush=True)


BEGIN, END = "<!-- accuracy-table:begin (bench/accuracy/stationary_study.py writes this) -->", "<!-- accuracy-table:end -->"


def update_readme(readme, table_md):
    """Replace the README's table between the markers with table.md; False when the markers are missing."""
    with open(readme) as f:
        text = f.read()
    if BEGIN not in text or END not in text:
        print("README: no markers %s ... %s: table not updated" % (BEGIN, END), file=sys.stderr)
        return False
    with open(table_md) as f:
        table = f.read().strip()
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    with open(readme, "w") as f:
        f.write(head + BEGIN + "\n" + table + "\n" + END + tail)
    return True
