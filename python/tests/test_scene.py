"""Scenes from Python: the engine's parser and messages, round trips, overrides."""
import pytest

import dem
from conftest import scene_path


def test_from_toml_reads_the_file_and_knows_its_kind():
    s = dem.Scene.from_toml(scene_path("tumbler.toml"))
    assert s.kind == "tumbler"
    d = s.to_dict()
    assert d["kind"] == "tumbler"
    assert d["species"][0]["radius"] == pytest.approx(1.2e-3, rel=0)
    assert [sp["name"] for sp in d["species"]] == ["large", "small"]


def test_dict_and_toml_round_trips_give_the_same_scene():
    s = dem.Scene.from_toml(scene_path("tumbler.toml"))
    again = dem.Scene.from_dict(s.to_dict())
    assert again.to_dict() == s.to_dict()
    assert dem.Scene.from_text(s.to_toml()).to_toml() == s.to_toml()


def test_overrides_use_the_dotted_keys_of_dash_dash_set():
    s = dem.Scene.from_toml(scene_path("tumbler.toml"))
    a = s.set("tumbler.rpm", 12.5)
    b = s.set({"tumbler.rpm": 12.5})
    c = dem.Scene.from_toml(scene_path("tumbler.toml"), overrides=["tumbler.rpm=12.5"])
    assert a.to_dict()["tumbler"]["rpm"] == 12.5
    assert a.to_toml() == b.to_toml() == c.to_toml()
    assert s.to_dict()["tumbler"]["rpm"] != 12.5  # set() returns a copy
    strings = s.set("run.gravity", [0.0, -1.0, 0.0]).to_dict()["run"]["gravity"]
    assert strings == [0.0, -1.0, 0.0]


def test_a_bad_key_raises_the_cli_message(cli):
    with pytest.raises(dem.SceneError) as e:
        dem.Scene.from_toml(scene_path("tumbler.toml"), overrides={"tumbler.rmp": 20})
    r = cli("run", scene_path("tumbler.toml"), "--set", "tumbler.rmp=20", "--out", "/nonexistent/x", check=False)
    assert r.returncode == 2
    assert r.stderr.strip() == "dem: error: " + str(e.value)
    assert "nearest allowed keys" in str(e.value) and "rpm" in str(e.value)


def test_a_bad_value_names_the_key_and_what_is_allowed(cli):
    with pytest.raises(dem.SceneError) as e:
        dem.Scene.from_toml(scene_path("tumbler.toml")).set("tumbler.rpm", -3)
    r = cli("run", scene_path("tumbler.toml"), "--set", "tumbler.rpm=-3", "--out", "/nonexistent/x", check=False)
    assert r.stderr.strip() == "dem: error: " + str(e.value)
    assert "rpm" in str(e.value)


def test_a_missing_file_and_a_python_value_without_toml_form_raise():
    with pytest.raises(dem.SceneError, match="cannot open scene file"):
        dem.Scene.from_toml("/nonexistent/scene.toml")
    with pytest.raises(dem.SceneError, match="no TOML form"):
        dem.Scene.from_toml(scene_path("tumbler.toml")).set("tumbler.rpm", object())
    with pytest.raises(dem.SceneError):
        dem.Scene.from_dict({"kind": "tumbler"})  # the required tables are missing


def test_phase_is_the_cli_analysis(cli):
    import json
    rep = dem.phase(scene_path("tumbler_wet.toml"))
    r = cli("phase", scene_path("tumbler_wet.toml"), "--json")
    assert rep == json.loads(r.stdout)
    assert rep[0]["predicted_phase"] in ("M", "E")
    with pytest.raises(dem.SceneError):
        dem.phase(scene_path("tumbler.toml"))  # dry: no Bond number
