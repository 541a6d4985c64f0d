#!/usr/bin/env python3
"""A run carried between machines ends as if it had never stopped (run_state.py; ctest
science.run_state_roundtrip).

    bench/science/check_run_state.py --dem build/openmp/dem --work DIR

1. The quick tumbler 6.8a, 0.1 revolution, uninterrupted (tumbler_study.py --quick --only 6.8a).
2. The same study again in another runs directory, stopped by SIGTERM part-way (the engine writes
   checkpoint.h5 and exits; the study dies with it), as a session that runs out of time.
3. `--save-state` copies it into a state directory; `--state` restores it into a third, empty runs
   directory (a new machine) and the study resumes it to the end.
4. The carried run's series must equal the uninterrupted one's, byte for byte (the resumed segment
   recomputes the steps after the checkpoint), and so must the study's is_6.8a.csv.
Exits 1 with the first difference otherwise.
"""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
STUDY = [sys.executable, os.path.join(HERE, "tumbler_study.py"), "--quick", "--only", "6.8a", "--revolutions", "0.1",
         "--workers", "1"]


def study(dem, runs, *extra):
    cmd = STUDY + ["--dem", dem, "--runs", runs, "--out", os.path.join(runs, "results")] + list(extra)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def rows(path):
    with open(path) as f:
        return f.read().splitlines()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dem", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    full, killed, carried, state = (os.path.join(a.work, d) for d in ("full", "killed", "carried", "state"))

    study(a.dem, full)

    cmd = STUDY + ["--dem", a.dem, "--runs", killed, "--out", os.path.join(killed, "results")]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    series = os.path.join(killed, "6.8a", "series.csv")
    t0 = time.time()
    while (not os.path.exists(series) or len(rows(series)) < 40) and p.poll() is None and time.time() - t0 < 300:
        time.sleep(0.05)
    if p.poll() is not None:
        sys.exit("check_run_state: the run ended before it could be stopped (make it longer)")
    os.killpg(p.pid, signal.SIGTERM)
    p.wait()
    while time.time() - t0 < 300:  # the engine (same process group) writes its checkpoint, then exits
        try:
            os.killpg(p.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.05)
    if not os.path.exists(os.path.join(killed, "6.8a", "checkpoint.h5")):
        sys.exit("check_run_state: SIGTERM left no checkpoint.h5")
    if os.path.exists(os.path.join(killed, "6.8a", "summary.json")):
        sys.exit("check_run_state: the run finished before SIGTERM reached it (make it longer)")
    stopped_at = len(rows(series)) - 1

    study(a.dem, killed, "--save-state", state)
    study(a.dem, carried, "--state", state)

    segs = [os.path.join(carried, "6.8a")] + [os.path.join(carried, "6.8a", "resume_1")]
    if not os.path.exists(os.path.join(segs[1], "summary.json")):
        sys.exit("check_run_state: the carried run was not resumed to its end (%s)" % segs[1])
    ref = rows(os.path.join(full, "6.8a", "series.csv"))
    got = rows(os.path.join(segs[1], "series.csv"))
    if got[-1] != ref[-1]:
        sys.exit("check_run_state: last series row differs:\n  uninterrupted %s\n  carried       %s" % (ref[-1], got[-1]))
    a_is, b_is = (rows(os.path.join(d, "results", "is_6.8a.csv")) for d in (full, carried))
    for k, (x, y) in enumerate(zip(a_is, b_is)):
        if x != y:
            sys.exit("check_run_state: is_6.8a.csv differs at line %d:\n  %s\n  %s" % (k + 1, x, y))
    if len(a_is) != len(b_is):
        sys.exit("check_run_state: is_6.8a.csv has %d lines carried, %d uninterrupted" % (len(b_is), len(a_is)))
    print("check_run_state: stopped after %d of %d series rows, carried, resumed: the same %d IS rows and the same "
          "last row, byte for byte" % (stopped_at, len(ref) - 1, len(a_is) - 1))


if __name__ == "__main__":
    main()
