"""Simulations from Python: the CLI's bits, pausing, arrays, contacts, callbacks, errors."""
import filecmp
import json
import os
import signal
import threading

import numpy as np
import pytest

import dem
from conftest import backend, scene_path

REVS = "0.002"  # ~520 steps of the default tumbler: a few seconds


def tumbler():
    return dem.Scene.from_toml(scene_path("tumbler.toml")).set("tumbler.revolutions", float(REVS))


def box():
    return dem.Scene.from_toml(scene_path("box_bed_example.toml")).set("box.steps", 40)


def same_summary(a, b):
    drop = {"timing", "wall_seconds", "particle_steps_per_second", "ns_per_particle_step", "finished"}
    return {k: v for k, v in a.items() if k not in drop} == {k: v for k, v in b.items() if k not in drop}


def test_python_and_cli_give_the_same_bits(cli, tmp_path):
    cli("run", scene_path("tumbler.toml"), "--set", "tumbler.revolutions=" + REVS, "--out", tmp_path / "cli",
        "--force", "--threads", "1", "--quiet", "--backend", backend())
    with dem.Simulation(tumbler(), out_dir=tmp_path / "py", force=True, threads=1, backend=backend()) as sim:
        s = sim.run()
    assert s["finished"]
    assert filecmp.cmp(tmp_path / "cli" / "final.data", tmp_path / "py" / "final.data", shallow=False)
    assert filecmp.cmp(tmp_path / "cli" / "series.csv", tmp_path / "py" / "series.csv", shallow=False)
    with open(tmp_path / "cli" / "summary.json") as f:
        assert same_summary(json.load(f), s)


def test_pausing_does_not_change_the_result(tmp_path):
    with dem.Simulation(tumbler(), out_dir=tmp_path / "whole", force=True, threads=1) as sim:
        sim.run()
        whole = sim.particles()
    with dem.Simulation(tumbler(), out_dir=tmp_path / "parts", force=True, threads=1) as sim:
        r = sim.step(7)
        assert r == {"finished": False, "time": sim.time, "step": 7, "stopped_because": "steps"}
        r = sim.run(until=2e-3)
        assert r["stopped_because"] == "until" and abs(sim.time - 2e-3) <= 0.5 * sim.dt
        sim.particles()
        sim.contacts()
        assert sim.run()["finished"] and sim.finished
        parts = sim.particles()
        assert sim.run()["finished"]  # a finished run stays finished
    for k in whole:
        assert np.array_equal(whole[k], parts[k]), k
    assert filecmp.cmp(tmp_path / "whole" / "final.data", tmp_path / "parts" / "final.data", shallow=False)


def test_arrays_are_id_ordered_copies(tmp_path):
    with dem.Simulation(tumbler(), out_dir=tmp_path / "r", force=True, threads=1) as sim:
        sim.step(30)
        p = sim.particles()
        n = len(p["id"])
        assert n > 1000
        assert p["id"].dtype == np.int64 and np.array_equal(p["id"], np.arange(n))
        for k in ("position", "velocity", "angular_velocity", "force", "torque"):
            assert p[k].shape == (n, 3) and p[k].dtype == np.float64, k
        for k in ("radius", "mass"):
            assert p[k].shape == (n,) and p[k].dtype == np.float64, k
        assert p["species"].dtype == np.int32 and set(np.unique(p["species"])) == {0, 1}
        assert np.allclose(np.sort(np.unique(p["radius"])), [0.8e-3, 1.2e-3])
        p["position"][:] = 0.0
        p["radius"][:] = 1.0
        q = sim.particles()
        assert not np.any(q["radius"] == 1.0) and np.any(q["position"] != 0.0)
        sim.step(1)  # the engine did not see the edit: it still steps sanely
        assert np.all(np.isfinite(sim.particles()["position"]))


def test_contact_forces_sum_to_each_particles_force(tmp_path):
    # A periodic bed without gravity or walls: a particle's force is the sum of its pair forces.
    with dem.Simulation(box(), out_dir=tmp_path / "b", force=True, threads=1) as sim:
        sim.step(10)
        p, c = sim.particles(), sim.contacts()
    m = len(c["id_i"])
    assert m > 200
    assert np.all(c["id_i"] < c["id_j"])
    order = np.lexsort((c["id_j"], c["id_i"]))
    assert np.array_equal(order, np.arange(m))
    assert np.all((c["overlap"] > 0) | np.any(c["normal_force"] != 0, axis=1))
    f = c["normal_force"] + c["tangential_force"]
    total = np.zeros_like(p["force"])
    np.add.at(total, c["id_i"], f)
    np.add.at(total, c["id_j"], -f)
    scale = np.abs(f).max()
    assert np.abs(total - p["force"]).max() < 1e-9 * scale
    # The normal part lies along the centre line and pushes the pair apart (repulsive Hertz).
    d = p["position"][c["id_j"]] - p["position"][c["id_i"]]
    L = np.diag(np.full(3, 0.011538461538461537))
    d -= np.round(d / L.diagonal()) * L.diagonal()
    n = d / np.linalg.norm(d, axis=1)[:, None]
    assert np.abs(np.cross(c["normal_force"], n)).max() < 1e-9 * scale
    assert np.all(np.einsum("ij,ij->i", c["normal_force"], n) <= 0)
    assert np.abs(np.einsum("ij,ij->i", c["tangential_force"], n)).max() < 1e-9 * scale


def test_callbacks_every_n_steps_and_stop(tmp_path):
    seen = []

    def every5(s):
        seen.append(s.step_count)
        assert len(s.particles()["id"]) > 0  # the state is readable inside the callback
        return s.step_count >= 40

    with dem.Simulation(tumbler(), out_dir=tmp_path / "c", force=True, threads=1) as sim:
        r = sim.run(callback=every5, every=5)
        assert r["stopped_because"] == "callback"
        assert seen == [5, 10, 15, 20, 25, 30, 35, 40] and sim.step_count == 40
        seen.clear()
        r = sim.run(steps=12, callback=lambda s: seen.append(s.step_count), every=4)
        assert r["stopped_because"] == "steps" and seen == [44, 48] and sim.step_count == 52

        def boom(s):
            raise ValueError("from the callback")
        with pytest.raises(ValueError, match="from the callback"):
            sim.run(callback=boom, every=3)
        assert sim.state == "paused" and sim.step_count == 55
        assert sim.run(steps=1)["step"] == 56
        with pytest.raises(ValueError):
            sim.run(every=0)


def test_ctrl_c_pauses_the_run_cleanly(tmp_path):
    long = dem.Scene.from_toml(scene_path("tumbler.toml")).set("tumbler.revolutions", 1.0)
    with dem.Simulation(long, out_dir=tmp_path / "k", force=True, threads=1) as sim:
        t = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
        t.start()
        with pytest.raises(KeyboardInterrupt):
            sim.run()
        t.join()
        assert sim.state == "paused" and sim.step_count > 0
        k = sim.step_count
        assert sim.step(3)["step"] == k + 3


def test_errors_are_the_cli_messages(cli, tmp_path):
    out = tmp_path / "held"
    with dem.Simulation(box(), out_dir=out, force=True, threads=1) as sim:
        sim.run()
    with pytest.raises(RuntimeError) as e:
        dem.Simulation(box(), out_dir=out, threads=1)
    r = cli("run", scene_path("box_bed_example.toml"), "--out", out, "--quiet", check=False)
    assert r.returncode != 0 and r.stderr.strip() == "dem: error: " + str(e.value)
    with pytest.raises(dem.SceneError, match="allowed: serial, openmp, threads"):
        dem.Simulation(box(), out_dir=tmp_path / "x", backend="cuda")


def test_a_second_simulation_closes_the_first(tmp_path):
    a = dem.Simulation(tumbler(), out_dir=tmp_path / "a", force=True, threads=1)
    a.step(2)
    b = dem.Simulation(box(), out_dir=tmp_path / "b", force=True, threads=1)
    assert a.state == "closed"
    with pytest.raises(RuntimeError, match="another Simulation was opened"):
        a.run()
    assert b.run()["finished"]
    b.close()
    with pytest.raises(RuntimeError, match="closed"):
        b.particles()


def test_an_impact_runs_whole(tmp_path):
    with dem.Simulation(scene_path("impact_plane_elastic.toml"), out_dir=tmp_path / "i", force=True, threads=1) as sim:
        s = sim.run()
        assert s["finished"] and abs(s["restitution_normal"] - 1.0) < 1e-3  # elastic Hertz
        with pytest.raises(RuntimeError, match="runs whole"):
            sim.particles()
