"""Needle and pinned scenes (issue 20): `solve` gives the FE's result, as
the CLI does (a pinned line held or sliding; a needle's drop by the plate
pinned at its rim, with the largest volume it holds and the fold past
it); the FE-only functions not yet taught pinning refuse them, naming
`elastocap.shoot`."""

import pytest

import elastocap
from conftest import SCENES, without_timing

PINNED = SCENES / "pinned"


def test_solve_of_a_needle_drop_is_the_fe_s(cli):
    path = PINNED / "needle.toml"
    r = elastocap.solve(path)
    code, out, _ = cli("solve", path, "--json")
    assert code == 0 and out["method"] == "fe (needle)"
    assert without_timing(r.to_dict()) == without_timing(out)
    assert r.method == "fe (needle)" and r.contact_state == "pinned"
    assert r.apex_height < 0.0 and r.errors["apex_curvature"] < 1e-7
    # the shooting's numbers within the FE's estimates
    s = elastocap.shoot(path)
    for q in ("apex_curvature", "apex_height", "theta_d_deg", "max_volume"):
        assert abs(getattr(r, q) - getattr(s, q)) <= 3.0 * r.errors[q], q
    assert 295.0 < r.max_volume < 296.0
    # its profile in the needle's units, as `solve --profile`: apex to rim
    p = r.profile()
    # (the report extrapolated over the levels, the profile the mesh's)
    assert p["r"][0] == 0.0 and abs(p["z"][0] - r.apex_height) < 1e-4 * abs(r.apex_height)
    assert abs(p["r"][-1] - 1.0) < 1e-12 and abs(p["z"][-1]) < 1e-12
    assert set(p["part"]) == {"drop"}


def test_a_needle_drop_past_its_largest_volume_is_a_fold():
    scene = elastocap.Scene.from_toml(
        'kind = "pendent"\n[drop]\nvolume = 400\n[substrate]\nneedle = true\n'
        "[gravity]\nomega2 = 0.0175\n"
    )
    r = elastocap.solve(scene, check=False)
    assert r.status == "no equilibrium"
    reason = r.to_dict()["reason"]
    assert reason["reason"] == "fold" and abs(reason["limit"] - 295.5917) < 1e-3


def test_a_pinned_membrane_reports_its_force():
    r = elastocap.solve(PINNED / "membrane.toml")
    assert r.contact_state == "pinned" and abs(r.contact_reference - 0.3) < 1e-12
    assert 0.18 < r.pinning_force < 0.19 and r.stretch_jump_signed > 0.0


def test_a_pinned_plane_slides_at_its_advancing_angle():
    r = elastocap.solve(PINNED / "plane.toml")
    # at the advancing angle within the FE's own estimate of its angle error
    assert r.contact_state == "advancing"
    assert abs(r.theta_d_deg - 60.0) <= r.error_of("theta_d_deg")


def test_a_needle_drop_takes_an_element_count():
    r = elastocap.solve(PINNED / "needle.toml", elements=200)
    assert r.converged and r.elements == 200


def test_the_fe_only_functions_refuse_naming_shoot():
    for f in (elastocap.verify, lambda s: elastocap.Solver().solve(s)):
        with pytest.raises(elastocap.SceneError) as e:
            f(PINNED / "needle.toml")
        assert e.value.kind == "fe_unsupported" and "elastocap.shoot(scene)" in str(e.value)
        assert "elastocap.solve(scene)" in str(e.value)
