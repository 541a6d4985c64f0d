"""dem.sweep: one process per case, a manifest, a failing case isolated."""
import json
import os

import pytest

import dem
from conftest import scene_path


def test_a_grid_runs_every_case_and_records_it(tmp_path):
    grid = {"tumbler.rpm": [20.0, 40.0], "tumbler.revolutions": [0.001, 1.0]}
    # The 1-revolution cases cannot end in 10 s (~75 s of stepping): they time out (killed) while the
    # others (~2 s each) finish.
    m = dem.sweep(scene_path("tumbler.toml"), grid, out_dir=tmp_path / "s", workers=2, timeout=10)
    assert [c["parameters"] for c in m] == [{"tumbler.rpm": 20.0, "tumbler.revolutions": 0.001},
                                            {"tumbler.rpm": 20.0, "tumbler.revolutions": 1.0},
                                            {"tumbler.rpm": 40.0, "tumbler.revolutions": 0.001},
                                            {"tumbler.rpm": 40.0, "tumbler.revolutions": 1.0}]
    assert [c["status"] for c in m] == ["ok", "failed", "ok", "failed"]
    assert m[1]["returncode"] == "timeout"
    with open(tmp_path / "s" / "manifest.json") as f:
        disk = json.load(f)
    assert [c["status"] for c in disk["cases"]] == ["ok", "failed", "ok", "failed"]
    for c in (m[0], m[2]):
        run = dem.io.open(os.path.join(tmp_path, "s", c["run_dir"]))
        assert 'rpm = %s' % ("20.0" if c is m[0] else "40.0") in run.scene
        assert run.summary["revolutions"] == pytest.approx(0.001, rel=1e-2)


def test_a_case_that_fails_in_its_process_is_recorded(tmp_path):
    # run.dt = 1e-3 s parses, but the run's set-up refuses it (beyond the Rayleigh step): that case's
    # process exits 2 with the CLI's message; the other case finishes.
    m = dem.sweep(scene_path("box_bed_example.toml"), {"run.dt": [2e-6, 1e-3]}, out_dir=tmp_path / "f", workers=2)
    assert [c["status"] for c in m] == ["ok", "failed"]
    assert m[1]["returncode"] == 2
    assert "key 'run.dt': value 0.001 s is not allowed" in m[1]["stderr_tail"]
    assert dem.io.open(os.path.join(tmp_path, "f", m[0]["run_dir"])).summary["timing"]["steps"] == 200


def test_a_bad_grid_fails_before_any_case_runs(tmp_path):
    with pytest.raises(dem.SceneError, match="rpm"):
        dem.sweep(scene_path("tumbler.toml"), {"tumbler.rpm": [20.0, -1.0]}, out_dir=tmp_path / "b")
    assert not os.path.exists(tmp_path / "b" / "manifest.json")
    with pytest.raises(ValueError, match="list of values"):
        dem.sweep(scene_path("tumbler.toml"), {"tumbler.rpm": 20.0}, out_dir=tmp_path / "b")
