"""Pictures of the stationary accuracy study (Debian python3-matplotlib, Agg backend).

- overview.png: one row per knob, one small panel per headline statistic: the effect of each
  setting (setting - default, 95 % interval) against its cost relative to the default (log axis);
  the grey band is the noise (what two default ensembles differ by); the recommended setting is
  the filled star.
- panel_<bed>_<knob>.png: the same row alone, larger.
- savings.png: for every non-default setting, the cost saved against the error added (the largest
  effect over the headline statistics in units of its noise band); below 1 the effect is in the noise.
The recommended setting of a numerical knob is the cheapest whose intervals all include zero on
the headline statistics (the default when none is). Where the knob has a most accurate setting
(dt_fraction, table_points, min_gap), against that setting, walking from it towards coarser ones
and stopping at the first that differs; of those quiet settings the cheapest that saves beyond the
cost's spread, else the default where it is quiet, else the coarsest. Of a law knob (normal,
tangential, rolling: a physics choice, not a numerical one) it is the default.
"""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FixedFormatter, FixedLocator, NullLocator  # noqa: E402

from stationary_analysis import DEFAULTS  # noqa: E402

HEADLINE = [("angle_deg", "angle [deg]"), ("layer_mm", "layer [mm]"), ("u_surface_mm_s", "u_surface [mm/s]"),
            ("is", "IS"), ("core_small", "core small fraction")]
LAW_KNOBS = {"normal", "tangential", "rolling"}
# From the most accurate setting to the cheapest, for the knobs with a reference.
ACCURACY_ORDER = {"dt_fraction": float, "table_points": lambda s: -float(s), "min_gap": float}


def group(rows):
    """{(bed, knob): {setting: {stat: row}}} with the bed's default under each knob's default label."""
    by, defaults = {}, {}
    for r in rows:
        if r["knob"] == "default":
            defaults.setdefault(r["bed"], {})[r["statistic"]] = r
        else:
            by.setdefault((r["bed"], r["knob"]), {}).setdefault(r["setting"], {})[r["statistic"]] = r
    for (bed, knob), sets in by.items():
        if bed in defaults:
            sets[DEFAULTS.get(knob, "default")] = defaults[bed]
    return by


def recommended(knob, sets):
    if knob in LAW_KNOBS:
        return DEFAULTS.get(knob)
    dflt = DEFAULTS.get(knob)
    ref = next((st["angle_deg"]["reference"] for s, st in sets.items() if s != dflt and st["angle_deg"].get("reference")), "")

    def quiet(s, st):
        if ref:  # a knob with a most accurate setting: quiet against it
            if s == ref:
                return True
            if s == dflt:  # the default against the reference: the reference row's effect
                r = sets.get(ref)
                return r is not None and all(not r[k]["significant"] for k, _ in HEADLINE if k in r)
            return all(not st[k]["significant_vs_reference"] for k, _ in HEADLINE if k in st)
        return s == dflt or all(not st[k]["significant"] for k, _ in HEADLINE if k in st)

    if ref:  # walk from the reference towards coarser settings; stop at the first that differs
        # from it: a setting coarser than one that already differs is not taken on a wide interval
        ok = []
        for s in sorted(sets, key=ACCURACY_ORDER[knob]):
            if not quiet(s, sets[s]):
                break
            ok.append(s)
        if not ok:
            return ref
        # Of those, a coarser one only where it saves beyond the cost's spread: else the default
        # where it is among them (no reason to change), else the coarsest.
        saving = [s for s in ok if s != dflt and sets[s]["angle_deg"]["cost_ratio_max"] < 1.0]
        if saving:
            return min(saving, key=lambda s: sets[s]["angle_deg"]["cost_ratio"])
        return dflt if dflt in ok else ok[-1]
    # Quiet on every headline statistic, and (unless it is the default) cheaper than the default on
    # every round (a saving inside the cost's own spread is not one).
    ok = [s for s, st in sets.items() if quiet(s, st) and (s == dflt or st["angle_deg"]["cost_ratio_max"] < 1.0)]
    if not ok:
        return DEFAULTS.get(knob)
    return min(ok, key=lambda s: sets[s]["angle_deg"]["cost_ratio"] if s != DEFAULTS.get(knob) else 1.0)


def cost(knob, s, st):
    return 1.0 if s == DEFAULTS.get(knob) else st["angle_deg"]["cost_ratio"]


def draw_row(axes, bed, knob, sets, first_row=True):
    rec = recommended(knob, sets)
    xs = [cost(knob, s, st) for s, st in sets.items()]
    lo, hi = min(xs + [1.0]) / 1.3, max(xs + [1.0]) * 1.3
    for ax, (key, label) in zip(axes, HEADLINE):
        dflt = sets.get(DEFAULTS.get(knob), {}).get(key)
        band = dflt["noise_band95"] if dflt else float("nan")
        if math.isfinite(band):
            ax.axhspan(-band, band, color="0.85", zorder=0, lw=0)
        ax.axhline(0, color="0.5", lw=0.6, zorder=1)
        for s, st in sets.items():
            r = st.get(key)
            if r is None:
                continue
            x = cost(knob, s, st)
            is_def = s == DEFAULTS.get(knob)
            y = 0.0 if is_def else r["effect"]
            e = 0.0 if is_def else r["effect_ci95"]
            col = "tab:red" if (not is_def and r["significant"]) else "tab:blue"
            ax.errorbar([x], [y], yerr=[[e if math.isfinite(e) else 0], [e if math.isfinite(e) else 0]], fmt="o",
                        color=col, ms=4, capsize=2, zorder=3, mfc="white" if s != rec else col)
            if s == rec:
                ax.plot([x], [y], marker="*", ms=12, color="gold", mec="k", zorder=4)
            ax.annotate(s, (x, y), textcoords="offset points", xytext=(4, 4), fontsize=6)
        ax.set_xscale("log")
        ax.set_xlim(lo, hi)
        ticks = [t for t in (0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 3.0, 4.0, 6.0) if lo <= t <= hi]
        ax.xaxis.set_major_locator(FixedLocator(ticks))
        ax.xaxis.set_major_formatter(FixedFormatter(["x%g" % t for t in ticks]))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.tick_params(labelsize=6)
        ax.set_title(label, fontsize=7) if first_row else None
    axes[0].set_ylabel("%s\n(%s bed)\neffect" % (knob, bed), fontsize=7)


def draw(rows, impacts, per, settings, out):
    by = group(rows)
    keys = sorted(by, key=lambda k: (k[0] != "dry", k[1]))
    if not keys:
        return
    fig, axs = plt.subplots(len(keys), len(HEADLINE), figsize=(2.3 * len(HEADLINE), 1.7 * len(keys) + 0.8), squeeze=False)
    for i, (bed, knob) in enumerate(keys):
        draw_row(axs[i], bed, knob, by[(bed, knob)], first_row=(i == 0))
    for ax in axs[-1]:
        ax.set_xlabel("cost / default", fontsize=7)
    fig.suptitle("What each knob changes (setting - default, 95 % interval) and what it costs; grey: noise band; "
                 "star: recommended; red: effect beyond its interval", fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    fig.savefig(os.path.join(out, "overview.png"), dpi=110)
    plt.close(fig)
    for bed, knob in keys:
        fig, axs = plt.subplots(1, len(HEADLINE), figsize=(2.6 * len(HEADLINE), 2.4), squeeze=False)
        draw_row(axs[0], bed, knob, by[(bed, knob)])
        for ax in axs[0]:
            ax.set_xlabel("cost / default", fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "panel_%s_%s.png" % (bed, knob)), dpi=110)
        plt.close(fig)
    # Cost saved against error added.
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for (bed, knob), sets in sorted(by.items()):
        for s, st in sets.items():
            if s == DEFAULTS.get(knob):
                continue
            ratios = [abs(st[k]["effect"]) / st[k]["noise_band95"] for k, _ in HEADLINE
                      if k in st and st[k]["noise_band95"] and math.isfinite(st[k]["noise_band95"])]
            if not ratios:
                continue
            y = max(ratios)
            x = 100 * (1 - st["angle_deg"]["cost_ratio"])
            sig = any(st[k]["significant"] for k, _ in HEADLINE if k in st)
            ax.plot([x], [y], "o", color="tab:red" if sig else "tab:blue", ms=5)
            ax.annotate("%s %s%s" % (knob, s, "" if bed == "dry" else " (wet)"), (x, y), textcoords="offset points",
                        xytext=(4, 3), fontsize=6)
    ax.axhline(1.0, color="0.4", lw=0.8, ls="--")
    ax.axvline(0.0, color="0.4", lw=0.6)
    ax.set_yscale("log")
    ax.set_xlabel("cost saved against the default [%] (negative: dearer)")
    ax.set_ylabel("largest effect / noise band (headline statistics)")
    ax.set_title("Cost saved against error added: right and below the dashed line is a free saving", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "savings.png"), dpi=110)
    plt.close(fig)
