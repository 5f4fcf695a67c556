"""Needle and pinned scenes (issue 20): `solve` gives the shooting's result,
said so (`solver == "shooting"`), as the CLI does; the FE-only functions
refuse them, naming `elastocap.shoot`."""

import pytest

import elastocap
from conftest import SCENES, without_timing

PINNED = SCENES / "pinned"


def test_solve_of_a_needle_drop_is_the_shooting_said_so(cli):
    path = PINNED / "needle.toml"
    r = elastocap.solve(path)
    code, out, _ = cli("solve", path, "--json")
    assert code == 0 and out["solver"] == "shooting"
    assert without_timing(r.to_dict()) == without_timing(out)
    assert r.solver == "shooting" and r.method == "shooting (needle)"
    assert r.contact_state == "pinned" and 295.0 < r.max_volume < 296.0
    assert r.apex_height < 0.0 and r.errors["apex_curvature"] < 1e-9
    # shoot gives the same numbers without the dispatch note
    s = elastocap.shoot(path)
    assert s.apex_curvature == r.apex_curvature and "solver" not in s.to_dict()


def test_a_pinned_membrane_reports_its_force():
    r = elastocap.solve(PINNED / "membrane.toml")
    assert r.contact_state == "pinned" and abs(r.contact_reference - 0.3) < 1e-12
    assert 0.18 < r.pinning_force < 0.19 and r.stretch_jump_signed > 0.0


def test_a_pinned_plane_slides_at_its_advancing_angle():
    r = elastocap.solve(PINNED / "plane.toml")
    assert r.contact_state == "advancing" and abs(r.theta_d_deg - 60.0) < 1e-7


def test_elements_are_refused_for_a_shooting_solve():
    with pytest.raises(elastocap.SettingsError) as e:
        elastocap.solve(PINNED / "needle.toml", elements=400)
    assert "shooting" in str(e.value)


def test_the_fe_only_functions_refuse_naming_shoot():
    for f in (elastocap.verify, lambda s: elastocap.Solver().solve(s)):
        with pytest.raises(elastocap.SceneError) as e:
            f(PINNED / "needle.toml")
        assert e.value.kind == "fe_unsupported" and "elastocap.shoot(scene)" in str(e.value)
