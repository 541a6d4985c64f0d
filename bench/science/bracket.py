"""Bracketing an asymptotic IS that the runs do not reach (shear_study.py).

A bed started layered mixes (its IS falls); the same bed started mixed segregates (its IS rises). If
both approach one asymptotic state, it lies between the two runs' current values: the mixed start's
IS is a lower bound and the layered start's an upper bound. Two conditions (wet fast, wet slow; dry,
wet) are then ordered at the asymptote, without reaching it, when their brackets do not overlap.

Each bound is the mean over the last eighth of the sheared time (4 blocks, ± the standard error of the
block means), with the drift over the last half (tumbler_study.window_stats) to show which way it
still moves; from the two drift rates, the further shearing that would close the bracket if neither
slowed down (a lower bound: approaches to an asymptote slow down). A bound is only a bound if it moves towards the other one (or not at all): a layered
start whose IS still rises, or a mixed start whose IS falls, is flagged.
"""
import math

from tumbler_study import window_stats


def end_value(t, v):
    """The mean of v over the last eighth of t (4 blocks) with its standard error, or None."""
    if len(t) < 16 or not t[-1] > t[0]:
        return None
    return window_stats(t, v, (t[-1] - t[0]) / 8, blocks=4)


def bracket(layered, mixed):
    """The bracket [lower, upper] of the asymptotic IS from the end values and last-half drifts of a
    layered and a mixed start ({"end": window_stats, "half": window_stats}); None if either is missing."""
    if not layered or not mixed or not layered["end"] or not mixed["end"]:
        return None
    up, lo = layered["end"], mixed["end"]
    gap = up["mean"] - lo["mean"]
    gap_se = math.hypot(up["sem"], lo["sem"])
    notes = []
    if layered["half"] and layered["half"]["drift"] > 2 * layered["half"]["drift_se"]:
        notes.append("the layered start's IS still rises")
    if mixed["half"] and mixed["half"]["drift"] < -2 * mixed["half"]["drift_se"]:
        notes.append("the mixed start's IS still falls")
    if gap < -2 * gap_se:
        notes.append("the mixed start is the more segregated: the starts do not bracket one state")
    # How fast each bound moves (the last half's drift per second of shearing) and how much more shearing
    # would close the bracket at those rates (a lower bound on the time if the approach slows down).
    def rate(side):
        h = side["half"]
        return h["drift"] / (h["window"][1] - h["window"][0]) if h and h["window"][1] > h["window"][0] else math.nan
    r_up, r_lo = rate(layered), rate(mixed)
    closing = r_lo - r_up
    return {"lower": lo["mean"], "lower_sem": lo["sem"], "upper": up["mean"], "upper_sem": up["sem"],
            "width": gap, "width_sem": gap_se, "closed": abs(gap) <= 2 * gap_se, "notes": notes,
            "rate_lower_per_s": r_lo, "rate_upper_per_s": r_up,
            "seconds_to_close": gap / closing if closing > 0 else math.inf}


def order(a, b):
    """How two brackets order their asymptotes: '>' (a's lies above b's: a more segregated), '<', or
    'overlap' (not decided yet); the separation is measured between the nearer bounds, with 2 sigma."""
    if not a or not b:
        return "not run", None
    above = a["lower"] - b["upper"], math.hypot(a["lower_sem"], b["upper_sem"])
    below = b["lower"] - a["upper"], math.hypot(b["lower_sem"], a["upper_sem"])
    if above[0] > 2 * above[1]:
        return ">", above
    if below[0] > 2 * below[1]:
        return "<", below
    return "overlap", None
