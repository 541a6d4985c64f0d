"""dem: the cohesive-granular DEM engine from Python.

    import dem
    scene = dem.Scene.from_toml("scenes/tumbler_wet.toml").set("tumbler.revolutions", 0.05)
    with dem.Simulation(scene, out_dir="runs/wet", force=True) as sim:
        summary = sim.run()
    print(summary["final_intensity_of_segregation"], dem.phase(scene)[0]["predicted_phase"])

Scenes are parsed and validated by the engine itself (the CLI's schema and messages); a bad key
raises dem.SceneError with the text `dem run` prints. See python/README.md.
"""
import atexit
import json
import math
import os

from . import _dem
from . import io  # noqa: F401  (dem.io.open)
from .sweep import sweep  # noqa: F401

SceneError = _dem.SceneError
GuardError = _dem.GuardError
atexit.register(_dem.shutdown)

__all__ = ["Scene", "Simulation", "phase", "sweep", "io", "SceneError", "GuardError", "compiled"]


def compiled():
    """The Kokkos version, backends and compiled physics (as `dem info`)."""
    return _dem.compiled()


def _override_strings(overrides):
    """Overrides as `--set` strings: a dict {dotted.key: value} or a list of "key=value" strings."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return ["%s=%s" % (k, _dem.toml_literal(v)) for k, v in overrides.items()]
    if isinstance(overrides, str):
        return [overrides]
    return list(overrides)


class Scene:
    """A validated scene. Immutable: set() returns a new Scene."""

    def __init__(self, handle):
        self._h = handle

    @classmethod
    def from_toml(cls, path, overrides=None):
        """Read a scene file; `overrides` as `dem run --set` (dict of dotted keys, or "key=value" list)."""
        return cls(_dem.load_scene(os.fspath(path), _override_strings(overrides)))

    @classmethod
    def from_text(cls, text, source="<text>", overrides=None):
        return cls(_dem.parse_scene(text, source, _override_strings(overrides)))

    @classmethod
    def from_dict(cls, d, source="<dict>", overrides=None):
        """A scene from nested dicts with the TOML file's structure ({"kind": "tumbler", "tumbler": {...}})."""
        return cls(_dem.parse_scene(_dem.dict_to_toml(d), source, _override_strings(overrides)))

    def set(self, key, value=None):
        """A copy with overrides applied: set("tumbler.rpm", 20) or set({"tumbler.rpm": 20, ...})."""
        ov = key if isinstance(key, dict) else {key: value}
        return Scene(_dem.parse_scene(self._h.text, self._h.source, _override_strings(ov)))

    def to_toml(self):
        """The scene as TOML text (after overrides; what the run stores in its outputs)."""
        return self._h.text

    def to_dict(self):
        return _dem.toml_to_dict(self._h.text)

    @property
    def kind(self):
        return self._h.kind

    @property
    def source(self):
        return self._h.source

    def __repr__(self):
        return "dem.Scene(kind=%r, source=%r)" % (self.kind, self.source)


def _as_scene(scene):
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, dict):
        return Scene.from_dict(scene)
    return Scene.from_toml(scene)


def phase(scene, shear_rate=None, lambda2=1.0):
    """The dimensionless analysis (Bond and collision numbers, R1, R2, the predicted phase) of a
    binary cohesive scene, as `dem phase --json`: a list with one dict per cohesive effect."""
    s = _as_scene(scene)
    return json.loads(_dem.phase_json(s._h, float(shear_rate or 0.0), float(lambda2)))


class Simulation:
    """One run of a scene, paused between steps.

    Simulation(scene, out_dir=None, force=False, backend="openmp", threads=None, progress=False)
    sets up the run (particles inserted, first snapshot written) and pauses before the first step.
    Outputs go to out_dir as with `dem run` (default: runs/<scene file stem>).
    One Simulation is open per process at a time: opening another closes this one.
    """

    def __init__(self, scene, out_dir=None, force=False, backend=None, threads=None, progress=False):
        self.scene = _as_scene(scene)
        if out_dir is None:
            stem = os.path.splitext(os.path.basename(self.scene.source))[0] or "scene"
            out_dir = os.path.join("runs", stem)
        self.out_dir = os.fspath(out_dir)
        if backend is None:
            backend = _dem.backends()[0]  # openmp where compiled in, as the CLI
        self._s = _dem.Session(self.scene._h, self.out_dir, bool(force), backend, int(threads or 0), not progress)
        self._s.start()
        self.stopped_because = "started"

    # -- stepping --------------------------------------------------------------------------
    def run(self, until=None, steps=None, callback=None, every=1):
        """Step until simulated time `until` [s], or `steps` more steps, or the scene's end.

        callback(sim) is called every `every` steps (the state is readable inside it); return True
        to stop. Ctrl-C pauses the run cleanly (KeyboardInterrupt is raised; run() continues it).
        Returns the run's summary.json as a dict once the scene has ended; before that a dict with
        "finished": False, "time", "step" and "stopped_because" ("until", "steps", "callback").
        """
        if every is None or int(every) < 1:
            raise ValueError("every=%r: a positive number of steps" % (every,))
        if steps is not None and int(steps) < 0:
            raise ValueError("steps=%r: zero or more" % (steps,))
        if until is not None and not math.isfinite(float(until)):
            raise ValueError("until=%r: a finite time in seconds" % (until,))
        why = self._s.run(-1 if steps is None else int(steps), math.nan if until is None else float(until),
                          callback, int(every), self)
        self.stopped_because = why
        if why == "finished":
            return self.summary()
        return {"finished": False, "time": self.time, "step": self.step_count, "stopped_because": why}

    def step(self, n=1):
        """Advance n steps (or to the scene's end); returns what run() returns."""
        return self.run(steps=n)

    def close(self):
        """Abandon the run (outputs written so far stay). The object answers nothing afterwards."""
        self._s.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    # -- state -----------------------------------------------------------------------------
    @property
    def time(self):
        return self._s.time

    @property
    def step_count(self):
        return self._s.step

    @property
    def dt(self):
        return self._s.dt

    @property
    def finished(self):
        return self._s.state == "finished"

    @property
    def state(self):
        """"paused", "finished", "failed" or "closed" (between calls)."""
        return self._s.state

    def particles(self):
        """Copies of the particle state ordered by id: id (N,), position, velocity,
        angular_velocity, force, torque (N, 3), radius, mass (N,), species (N,)."""
        return self._s.particles()

    def contacts(self):
        """The touching or interacting pairs ordered by (id_i, id_j), id_i < id_j: overlap (M,)
        [m, < 0 at a gap], normal_force and tangential_force (M, 3) [N] on id_i."""
        return self._s.contacts()

    def summary(self):
        """summary.json of the finished run as a dict; RuntimeError before the run has ended."""
        path = os.path.join(self.out_dir, "summary.json")
        if not self.finished:
            raise RuntimeError("dem: the run has not finished; summary.json is written at its end")
        with open(path) as f:
            s = json.load(f)
        s["finished"] = True
        return s

    def __repr__(self):
        return "dem.Simulation(%s, out_dir=%r, %s at step %d, t = %.6g s)" % (
            self.scene.kind, self.out_dir, self.state, self.step_count, self.time)
