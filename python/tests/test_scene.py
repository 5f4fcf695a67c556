"""Scenes: every way in validates like the CLI, errors name the field."""

import math
import pathlib

import pytest

import elastocap
from conftest import HARD, SCENES

BASE = {
    "kind": "sessile",
    "drop": {"volume": 0.05},
    "membrane": {"pretension": 1.5},
    "surface": {"gamma_sv": 0.5, "young_angle_deg": 75},
    "gravity": {"omega2": 10.0},
}


def with_(path, value):
    """BASE with the dotted field `path` set to `value`."""
    d = {k: dict(v) if isinstance(v, dict) else v for k, v in BASE.items()}
    *tables, key = path.split(".")
    t = d
    for name in tables:
        t = t.setdefault(name, {})
    t[key] = value
    return d


def test_the_ways_in_give_the_same_scene():
    path = SCENES / "default.toml"
    a = elastocap.Scene(path)
    assert a == elastocap.Scene(str(path)) == elastocap.Scene.from_file(path)
    assert a == elastocap.Scene(path.read_text()) == elastocap.Scene.from_toml(path.read_text())
    assert a == elastocap.Scene() == elastocap.Scene.default()
    # default.toml gives its element count; a scene that gives none is
    # another scene (a plain solve of it refines until it is resolved)
    given = {**BASE, "mesh": {"elements": 400}}
    assert a == elastocap.Scene(given) == elastocap.Scene.from_dict(given)
    assert elastocap.Scene(BASE) == elastocap.Scene.from_dict(BASE) != a
    assert a == elastocap.Scene(a.to_dict()) == elastocap.Scene.from_toml(a.to_toml())
    assert (a.kind, a.volume, a.pretension, a.gamma_sv, a.young_angle_deg, a.omega2) == (
        "sessile", 0.05, 1.5, 0.5, 75.0, 10.0)
    assert math.isclose(a.gamma_sl, 0.5 - math.cos(math.radians(75)), rel_tol=1e-15)
    assert a.elements == 400 and a.tolerance is None and a.material == "i2"
    assert a.parameter("gravity.omega2") == 10.0
    assert "gravity" in a.effects
    # alpha0 is a parameter: absent on this I2 scene, given on a Mooney-Rivlin one
    assert a.parameter("membrane.alpha0") is None
    mr = elastocap.Scene(SCENES / "mooney-rivlin.toml")
    assert mr.parameter("membrane.alpha0") == 0.5 == mr.alpha0


def test_replace_validates_once_and_keeps_the_other_fields():
    s = elastocap.Scene()
    t = s.replace(volume=0.02, **{"membrane.pretension": 3.0})
    assert (t.volume, t.pretension, t.omega2, t.young_angle_deg) == (0.02, 3.0, 10.0, 75.0)
    # both at once: gamma_sv = 1 alone would put T0 = 1.5 in compression
    u = s.replace(gamma_sv=1.0, pretension=3.0)
    assert (u.gamma_sv, u.pretension) == (1.0, 3.0)
    assert s.replace(omega2=None).omega2 is None
    assert s.replace(gamma_sl=0.2).young_angle_deg is None
    assert s.replace(elements=100).elements == 100
    with pytest.raises(elastocap.SceneError) as e:
        s.replace(volum=1.0)
    assert e.value.field == "volum"


@pytest.mark.parametrize(
    "scene, field, kind",
    [
        (with_("drop.volume", -1.0), "drop.volume", "out_of_range"),
        (with_("drop.volume", float("nan")), "drop.volume", "not_finite"),
        (with_("drop.volume", "big"), "drop.volume", "wrong_type"),
        (with_("drop.volume", True), "drop.volume", "wrong_type"),
        (with_("drop.colour", "red"), "drop.colour", "unknown_field"),
        (with_("kind", "sideways"), "kind", "unknown_value"),
        (with_("membrane.material", "rubber"), "membrane.material", "unknown_value"),
        (with_("surface.gamma_sl", 0.2), "surface.gamma_sl", "exclusive"),
        (with_("mesh.elements", 3), "mesh.elements", "out_of_range"),
        (with_("solver.time_limit_s", 0), "solver.time_limit_s", "out_of_range"),
        (with_("gravity.omega2", {"x": 1}), "gravity.omega2", "wrong_type"),
        ({"kind": "sessile", "membrane": {"pretension": 1.5}}, "drop", "missing"),
    ],
)
def test_bad_scenes_raise_scene_error_naming_the_field(scene, field, kind):
    with pytest.raises(elastocap.SceneError) as e:
        elastocap.Scene(scene)
    assert isinstance(e.value, ValueError)
    assert e.value.field == field and e.value.kind == kind
    message = str(e.value)
    assert "\n" not in message and field in message and "allowed" in message


def test_the_value_is_an_attribute():
    with pytest.raises(elastocap.SceneError) as e:
        elastocap.Scene(with_("drop.volume", -2.5))
    assert e.value.value == -2.5 and "1e-12" in e.value.allowed


def test_the_message_is_the_clis(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text((SCENES / "default.toml").read_text().replace("volume = 0.05", "volume = 0"))
    code, _, stderr = cli("solve", bad, "--json")
    assert code == 2
    with pytest.raises(elastocap.SceneError) as e:
        elastocap.Scene(bad)
    assert stderr.strip() == f"error: {e.value}"


def test_files_and_syntax():
    with pytest.raises(elastocap.SceneError) as e:
        elastocap.Scene(pathlib.Path("/no/such/scene.toml"))
    assert e.value.kind == "io" and "cannot read" in str(e.value)
    with pytest.raises(elastocap.SceneError) as e:
        elastocap.Scene("kind = = 1\n")
    assert e.value.kind == "parse"
    with pytest.raises(elastocap.SceneError):
        elastocap.Scene(42)


@pytest.mark.parametrize(
    "name, reason, field",
    [("compression", "compression", "membrane.pretension"),
     ("complete-wetting", "complete_wetting", "surface.gamma_sv")],
)
def test_physical_refusals_are_scene_errors_and_no_equilibrium(name, reason, field):
    with pytest.raises(elastocap.UnphysicalScene) as e:
        elastocap.Scene(HARD / f"{name}.toml")
    assert isinstance(e.value, elastocap.SceneError) and isinstance(e.value, elastocap.NoEquilibrium)
    assert e.value.reason == reason and e.value.field == field
    assert e.value.details["reason"] == reason
    if reason == "compression":
        assert (e.value.pretension, e.value.gamma_sv) == (0.9, 0.5)
    else:
        assert (e.value.gamma_sv, e.value.gamma_sl) == (1.5, 0.2)
