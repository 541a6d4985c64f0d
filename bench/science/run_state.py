"""A study's unfinished runs carried from one machine to the next (a session's machine is new each
time; a run longer than a session must go on where the last one stopped).

A case's run tree is <runs>/<case>/ with resume segments <case>/resume_<k>/ (tumbler_study.segments).
save() copies, per case, every segment's small text outputs (series, profiles, summary, the study's
start stamp) and the newest checkpoint.h5 into <state>/<case>/, with state.json saying when, from
which binary and how far each case got. restore() puts a saved case back into a runs directory that
lacks it; the study then resumes it from that checkpoint as it would on the machine that wrote it.
Segments after the newest checkpoint are not saved (the resume recomputes them, bit for bit). A
checkpoint resumes only with a build that has the same state layout: a later build that changed it
refuses the file with a clear message, and state.json names the commit whose binary wrote it.
"""
import json
import os
import shutil
import subprocess
import time

from tumbler_study import finished, segments

KEEP_EXT = (".csv", ".json", ".txt")
KEEP_MAX_BYTES = 4 << 20


def newest_checkpoint(segs):
    """Index of the last segment that has a checkpoint.h5, or None."""
    have = [k for k, d in enumerate(segs) if os.path.exists(os.path.join(d, "checkpoint.h5"))]
    return have[-1] if have else None


def save(runs, cases, state, binary, commit):
    """Copy each case's segments (up to its newest checkpoint) into state/<case>/; returns {case: info}."""
    os.makedirs(state, exist_ok=True)
    path = os.path.join(state, "state.json")
    info = {}
    if os.path.exists(path):
        with open(path) as f:
            info = json.load(f)
    for c in cases:
        segs = segments(runs, c)
        done = finished(runs, c)
        last = len(segs) - 1 if done else newest_checkpoint(segs)
        if last is None:
            continue
        dst_case = os.path.join(state, c)
        shutil.rmtree(dst_case, ignore_errors=True)
        for k, d in enumerate(segs[:last + 1]):
            dst = os.path.join(dst_case, os.path.relpath(d, os.path.join(runs, c)))
            os.makedirs(dst, exist_ok=True)
            for name in sorted(os.listdir(d)):
                src = os.path.join(d, name)
                if os.path.isfile(src) and name.endswith(KEEP_EXT) and os.path.getsize(src) <= KEEP_MAX_BYTES:
                    shutil.copy2(src, dst)
            if k == last and os.path.exists(os.path.join(d, "checkpoint.h5")):  # (a finished run: to extend it)
                shutil.copy2(os.path.join(d, "checkpoint.h5"), dst)
        t_end = last_time(segs[:last + 1])
        info[c] = {"saved_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "binary": binary,
                   "commit": commit, "segments": last + 1, "finished": done, "simulated_time_s": t_end}
    with open(path, "w") as f:
        json.dump(info, f, indent=1, sort_keys=True)
    return info


def last_time(segs):
    """The last series row's time over the segments (s), or None."""
    t = None
    for d in segs:
        p = os.path.join(d, "series.csv")
        if os.path.exists(p):
            with open(p) as f:
                head = f.readline().strip().split(",")
                rows = [r for r in f.read().splitlines() if r]
            if rows and "time" in head:
                t = float(rows[-1].split(",")[head.index("time")])
    return t


def restore(runs, case, state):
    """Put state/<case>/ back into runs/<case>/ where the runs lack the case; True when restored."""
    src, dst = os.path.join(state, case), os.path.join(runs, case)
    if os.path.isdir(dst) or not os.path.isdir(src):
        return False
    shutil.copytree(src, dst)
    return True


def add_arguments(ap):
    """The studies' --state / --save-state options."""
    ap.add_argument("--state", default=None, help="carried runs (run_state.py): a case missing from the runs "
                                                  "directory is restored from here and resumed")
    ap.add_argument("--save-state", default=None, metavar="DIR", help="copy the chosen cases' runs (up to their "
                                                                      "newest checkpoint) into DIR and exit")


def apply(a, root, runs, cases):
    """--save-state: save the cases and return True (the study exits); --state: restore the cases the runs
    directory lacks and return False."""
    if a.save_state:
        # The commit whose binary wrote the checkpoints: a pinned binary's folder (runs/science/bin/<commit>/),
        # else the checkout's HEAD.
        pinned = os.path.basename(os.path.dirname(os.path.abspath(a.dem)))
        commit = pinned if len(pinned) >= 7 and all(ch in "0123456789abcdef" for ch in pinned) else subprocess.run(
            ["git", "-C", root, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
        saved = save(runs, cases, a.save_state, os.path.relpath(a.dem, root), commit)
        for c, v in sorted(saved.items()):
            if c in cases:
                print("  %-10s %d segment(s), %s s simulated%s" % (c, v["segments"], v["simulated_time_s"],
                                                                  ", finished" if v["finished"] else ""))
        return True
    os.makedirs(runs, exist_ok=True)
    for c in cases if a.state else []:
        if restore(runs, c, a.state):
            print("  %-10s restored from %s" % (c, a.state), flush=True)
    return False
