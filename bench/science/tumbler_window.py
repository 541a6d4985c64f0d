#!/usr/bin/env python3
"""IS of the tumbler study's runs over a trailing window of revolutions, and the dry -> wet change.

    bench/science/tumbler_window.py --window 6 [--runs runs/science/tumbler] [--pairs 6.8a:6.8b,6.8c:6.8d]

The study (tumbler_study.py) reports each run's asymptotic IS over the last half of the run. A wet
bed that needed 20 revolutions to reach its level has the decline in that half, and the study calls
it not stationary however flat its end is. This script applies the same block average and drift
test (tumbler_study.window_stats: 8 blocks, stationary when the drift of a line through the block
means is within twice its standard error) to the last `--window` revolutions of each case instead (the last half of a run shorter than twice
the window, as the study).
It reads finished and unfinished runs alike (series.csv of every segment, as the study does; a case
without runs is read from its committed is_<case>.csv). Prints a Markdown table per case and per pair,
with the change % of eq. 6.12, (IS_dry - IS_wet) / IS_dry x 100, and its propagated uncertainty.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tumbler_study as ts  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", default=os.path.join(ts.ROOT, "runs", "science", "tumbler"))
    ap.add_argument("--window", type=float, default=6.0, help="trailing window [revolutions] (default 6)")
    ap.add_argument("--pairs", default="6.8a:6.8b,6.8a-D60:6.8b-D60,6.8c:6.8d",
                    help="dry:wet case pairs, comma-separated")
    a = ap.parse_args()
    if not a.window > 0:
        sys.exit("tumbler_window: --window must be > 0 revolutions, got %g" % a.window)
    pairs = []
    for p in a.pairs.split(","):
        dry, sep, wet = p.partition(":")
        if not sep or dry not in ts.CASES or wet not in ts.CASES:
            sys.exit("tumbler_window: pair %r is not dry:wet of known cases (%s)" % (p, ", ".join(ts.CASES)))
        pairs.append((dry, wet))
    stats = {}
    print("| case | revolutions run | window | IS (mean ± se) | drift over the window (± se) | stationary |")
    print("|---|---|---|---|---|---|")
    for c in dict.fromkeys(x for p in pairs for x in p):
        rev, isl = ts.read_series(a.runs, c)
        if len(rev) < 16:
            print("| %s | %.1f | - | too short for the window | | |" % (c, rev[-1] if rev else 0))
            continue
        st = ts.window_stats(rev, isl, min(a.window, 0.5 * (rev[-1] - rev[0])))
        if st is None:
            print("| %s | %.1f | - | a block of the window is empty | | |" % (c, rev[-1]))
            continue
        stats[c] = st
        print("| %s | %.1f | %.1f-%.1f | %.3f ± %.3f | %+.3f ± %.3f | %s |" % (
            c, rev[-1], st["window"][0], st["window"][1], st["mean"], st["sem"], st["drift"], st["drift_se"],
            "yes" if st["stationary"] else "no"))
    print()
    print("| pair | IS dry | IS wet | change % (eq. 6.12) |")
    print("|---|---|---|---|")
    for dry, wet in pairs:
        if dry not in stats or wet not in stats:
            print("| %s -> %s | | | not available |" % (dry, wet))
            continue
        d, w = stats[dry], stats[wet]
        ch = (d["mean"] - w["mean"]) / d["mean"] * 100
        err = 100 * math.hypot(w["mean"] / d["mean"] ** 2 * d["sem"], w["sem"] / d["mean"])
        print("| %s -> %s | %.3f ± %.3f | %.3f ± %.3f | %+.1f ± %.1f |" % (dry, wet, d["mean"], d["sem"], w["mean"],
                                                                         w["sem"], ch, err))


if __name__ == "__main__":
    main()
