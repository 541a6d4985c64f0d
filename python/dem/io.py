"""Reading a run's outputs (CLI or Python runs alike) with h5py and the standard library.

    run = dem.io.open("runs/tumbler")
    run.summary["final_intensity_of_segregation"]; run.series["time"]; len(run)
    snap = run[-1]            # the last snapshot: dict of NumPy arrays, plus "time" and "step"
    run.scene                 # the scene's TOML text as stored in the outputs

The layout is src/output/snapshot_writer.hpp's: particles.h5 (the index: /index/time,
/index/step, /snapshots/NNNNNN external links) and snapshots/snap_NNNNNN.h5.
"""
import builtins
import csv
import json
import os

__all__ = ["open", "Run"]

_FIELDS = ("position", "velocity", "angular_velocity", "radius", "species", "id", "liquid")


class Run:
    def __init__(self, out_dir):
        self.dir = os.fspath(out_dir)
        index = os.path.join(self.dir, "particles.h5")
        if not os.path.isfile(index):
            raise FileNotFoundError("%s: no particles.h5 (not a run directory, or the run wrote no snapshot yet)" % self.dir)
        import h5py  # Debian python3-h5py
        import numpy as np
        self._h5py, self._np = h5py, np
        with h5py.File(index, "r") as f:
            self.times = np.asarray(f["index/time"][...], dtype=float)
            self.steps = np.asarray(f["index/step"][...], dtype=np.int64)
            s = f.attrs.get("scene", "")
            self.scene = s.decode() if isinstance(s, bytes) else str(s)
            self.tables = {}  # the extra tables (e.g. impact/force_overlap)
            for g in f.keys():
                if g not in ("index", "snapshots") and isinstance(f[g], h5py.Group):
                    for k, v in f[g].items():
                        if isinstance(v, h5py.Dataset):
                            self.tables[g + "/" + k] = np.asarray(v[...])

    def __len__(self):
        return len(self.times)

    def __getitem__(self, k):
        """Snapshot k (negative counts from the end): arrays as written, ordered as the file is."""
        n = len(self)
        if k < 0:
            k += n
        if not 0 <= k < n:
            raise IndexError("snapshot %d: the run has %d" % (k, n))
        path = os.path.join(self.dir, "snapshots", "snap_%06d.h5" % k)
        with self._h5py.File(path, "r") as f:
            d = {name: self._np.asarray(f[name][...]) for name in _FIELDS if name in f}
            d["time"] = float(f.attrs["time"])
            d["step"] = int(f.attrs["step"])
        return d

    @property
    def summary(self):
        """summary.json as a dict (absent until the run has ended: FileNotFoundError)."""
        with builtins.open(os.path.join(self.dir, "summary.json")) as f:
            return json.load(f)

    @property
    def series(self):
        """series.csv as {column: NumPy array}."""
        return self.csv("series.csv")

    def csv(self, name):
        """Any CSV the run wrote (series.csv, profiles.csv, radial_profile.csv, ...) as columns."""
        with builtins.open(os.path.join(self.dir, name), newline="") as f:
            rows = list(csv.reader(f))
        head, body = rows[0], rows[1:]
        return {h: self._np.array([float(r[i]) if r[i] != "" else float("nan") for r in body])
                for i, h in enumerate(head)}

    def __repr__(self):
        return "dem.io.Run(%r, %d snapshots, t = %g..%g s)" % (self.dir, len(self),
                                                                 self.times[0] if len(self) else 0,
                                                                 self.times[-1] if len(self) else 0)


def open(out_dir):  # noqa: A001
    """The outputs of a run directory (written by `dem run` or dem.Simulation)."""
    return Run(out_dir)
