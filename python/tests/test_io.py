"""dem.io reads CLI and Python runs alike."""
import numpy as np
import pytest

import dem
from conftest import scene_path


def test_reads_a_cli_run(cli, tmp_path):
    cli("run", scene_path("tumbler.toml"), "--set", "tumbler.revolutions=0.002", "--set", "run.snapshot_interval=0.002",
        "--out", tmp_path / "r", "--force", "--threads", "1", "--quiet")
    run = dem.io.open(tmp_path / "r")
    assert len(run) >= 3
    assert np.all(np.diff(run.times) > 0) and run.times[0] == 0.0
    last = run[-1]
    assert last["position"].shape == (len(last["id"]), 3)
    assert last["time"] == run.times[-1] and last["step"] == run.steps[-1]
    assert dem.Scene.from_text(run.scene).kind == "tumbler"
    s = run.summary
    assert "final_intensity_of_segregation" in s
    series = run.series
    assert series["time"][0] == 0.0 and len(series["time"]) == len(series["intensity_of_segregation"])
    with pytest.raises(IndexError):
        run[len(run)]
    with pytest.raises(FileNotFoundError, match="no particles.h5"):
        dem.io.open(tmp_path)


def test_the_last_snapshot_is_the_final_state_of_a_python_run(tmp_path):
    scene = dem.Scene.from_toml(scene_path("tumbler.toml")).set("tumbler.revolutions", 0.002)
    with dem.Simulation(scene, out_dir=tmp_path / "p", force=True, threads=1) as sim:
        sim.run()
        p = sim.particles()
    last = dem.io.open(tmp_path / "p")[-1]
    order = np.argsort(last["id"])
    assert np.array_equal(last["id"][order], p["id"])
    assert np.array_equal(last["position"][order], p["position"])
    assert np.array_equal(last["velocity"][order], p["velocity"])
