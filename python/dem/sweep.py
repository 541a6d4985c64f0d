"""Parameter sweeps: one process per case, a manifest from parameters to directories.

    results = dem.sweep("scenes/tumbler_wet.toml", {"tumbler.rpm": [10, 20], "capillary.surface_tension": [0.02, 0.07]},
                        out_dir="runs/sweep", workers=2)

Each case is a `--set` of the grid's Cartesian product, run by `python -m dem._case` in its own
process (a crash, a guard or a bad value ends that case only), `threads` threads each. The manifest
(out_dir/manifest.json) lists every case: its parameters, directory, status ("ok", "failed"), wall
seconds, and for a failure the return code and the end of its stderr. It is rewritten after each
case, so a killed sweep leaves a manifest of the cases that ended.
"""
import concurrent.futures
import itertools
import json
import os
import subprocess
import sys
import time

__all__ = ["sweep"]


def _case_dir(i, params):
    parts = ["%s=%s" % (k.split(".")[-1], v) for k, v in params.items()]
    safe = "".join(c if c.isalnum() or c in "=._-" else "_" for c in "_".join(parts))
    return "case_%03d_%s" % (i, safe[:80])


def sweep(scene, grid, out_dir, workers=2, threads=1, backend=None, timeout=None):
    """Run every combination of `grid` ({dotted.key: [values]}) on `scene` (a dem.Scene, a path or
    a dict). Returns the manifest (a list of dicts, in grid order)."""
    from . import Scene, _as_scene, _override_strings  # noqa: F401
    base = _as_scene(scene)
    if not isinstance(grid, dict) or not grid:
        raise ValueError("grid: a dict {dotted.key: [values, ...]} with at least one key")
    keys = list(grid)
    for k in keys:
        if isinstance(grid[k], (str, bytes)) or not hasattr(grid[k], "__iter__"):
            raise ValueError("grid[%r]: a list of values, got %r" % (k, grid[k]))
    combos = [dict(zip(keys, vals)) for vals in itertools.product(*(list(grid[k]) for k in keys))]
    # Every case is validated here, before any runs: a bad key or value fails the sweep at once.
    scenes = [base.set(c) for c in combos]
    os.makedirs(out_dir, exist_ok=True)
    manifest = []
    for i, (c, s) in enumerate(zip(combos, scenes)):
        d = os.path.join(out_dir, _case_dir(i, c))
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "scene.toml"), "w") as f:
            f.write(s.to_toml())
        manifest.append({"case": i, "parameters": c, "dir": os.path.relpath(d, out_dir), "status": "pending"})
    mpath = os.path.join(out_dir, "manifest.json")

    def write_manifest():
        tmp = mpath + ".tmp"
        with open(tmp, "w") as f:
            json.dump({"scene": base.source, "grid": {k: list(grid[k]) for k in keys}, "cases": manifest}, f,
                      indent=1, default=str)
        os.replace(tmp, mpath)

    write_manifest()

    def run_one(entry):
        d = os.path.join(out_dir, entry["dir"])
        cmd = [sys.executable, "-m", "dem._case", os.path.join(d, "scene.toml"), os.path.join(d, "run"),
               "--threads", str(threads)] + (["--backend", backend] if backend else [])
        t0 = time.time()
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
            rc, err = r.returncode, r.stderr
        except subprocess.TimeoutExpired as e:
            rc, err = "timeout", (e.stderr or b"").decode() if isinstance(e.stderr, bytes) else (e.stderr or "")
        entry["wall_seconds"] = round(time.time() - t0, 3)
        entry["run_dir"] = os.path.join(entry["dir"], "run")
        if rc == 0:
            entry["status"] = "ok"
        else:
            entry["status"] = "failed"
            entry["returncode"] = rc
            entry["stderr_tail"] = err[-2000:]
        return entry

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, int(workers))) as pool:
        for _ in concurrent.futures.as_completed([pool.submit(run_one, e) for e in manifest]):
            write_manifest()
    return manifest
