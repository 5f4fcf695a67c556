"""solve(): the CLI's JSON to the last digit, typed outcomes, the profile."""

import math

import numpy as np
import pytest

import elastocap
from conftest import HARD, SCENES, SHIPPED, without_timing

FLOAT_FIELDS = [
    "volume", "pretension", "theta_d_deg", "theta_wm_deg", "theta_dm_deg", "t_wm", "t_dm",
    "t_m", "contact_radius", "contact_reference", "apex_height", "apex_curvature", "pressure",
    "energy", "stretch_s_wet", "stretch_s_dry", "stretch_jump", "force_balance_residual",
    "tm_variation", "pretension_residual", "kkt_residual", "solve_ms",
]


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_scenes_equal_the_cli_json(path, cli):
    r = elastocap.solve(path)
    code, out, _ = cli("solve", path, "--json")
    assert code == 0
    # exact equality of every number but the timing
    assert without_timing(r.to_dict()) == without_timing(out)
    d = r.to_dict()
    for f in FLOAT_FIELDS:
        assert getattr(r, f) == d[f], f
    for f in ["method", "status", "kind", "newton_iterations", "stable",
              "kkt_negative_eigenvalues", "elements", "effects", "extrapolated", "continuation"]:
        assert getattr(r, f) == d[f], f
    assert r.errors.to_dict() == d["errors"]
    assert r.errors["theta_d_deg"] == d["errors"]["theta_d_deg"] == r.error_of("theta_d_deg")
    assert r.converged and r.status == "converged" and r.stable and r.reason is None


def test_overrides_are_the_clis(cli):
    path = SHIPPED[0]
    r = elastocap.solve(path, elements=200)
    code, out, _ = cli("solve", path, "--json", "--elements", "200")
    assert code == 0 and r.elements == 200
    assert without_timing(r.to_dict()) == without_timing(out)
    with pytest.raises(elastocap.SceneError) as e:
        elastocap.solve(path, elements=-5)
    assert e.value.field == "mesh.elements" and e.value.value == -5
    with pytest.raises(elastocap.SceneError) as e:
        elastocap.solve(path, tolerance=1.0)
    assert e.value.field == "mesh.tolerance"


def test_a_fold_raises_no_equilibrium_with_v_max(cli):
    path = HARD / "pendent-too-large.toml"
    with pytest.raises(elastocap.NoEquilibrium) as e:
        elastocap.solve(path)
    x = e.value
    assert x.reason == "fold" and x.parameter == "drop.volume" and x.mechanism == "detaches"
    assert x.requested == 0.3 and 0.1 < x.limit < 0.2 and x.method == "fe"
    assert "V_max" in str(x)
    # the report of the attempt is the CLI's, reason included
    code, out, stderr = cli("solve", path, "--json")
    assert code == 1
    assert without_timing(x.result.to_dict()) == without_timing(out)
    assert x.details == out["reason"] and x.limit == out["reason"]["limit"]
    assert stderr.strip() == f"error: {x}"
    assert x.result.status == "no equilibrium" and not x.result.converged
    with pytest.raises(elastocap.NoEquilibrium):
        x.result.profile()


def test_the_clamp_and_neumann_reasons():
    clamp = {"kind": "sessile", "drop": {"volume": 0.2}, "membrane": {"pretension": 5.0},
             "surface": {"gamma_sv": 1.0, "young_angle_deg": 10}}
    with pytest.raises(elastocap.NoEquilibrium) as e:
        elastocap.solve(clamp)
    assert e.value.reason == "reaches_clamp"
    assert e.value.parameter == "drop.volume" and e.value.requested == 0.2
    assert e.value.contact_radius > 0.99 and e.value.reached < 0.2
    with pytest.raises(elastocap.NoEquilibrium) as e:
        elastocap.solve(HARD / "neumann-edge-open.toml")
    # the total tensions of the state the FE reached: T^m = T0^m times the
    # membrane's current / pre-stretched area (ERRATA 6), equal without
    # surface energies and below the 1/2 that Neumann's triangle needs
    assert e.value.reason == "neumann_open" and e.value.t_wm == e.value.t_dm
    assert 0.45 <= e.value.t_wm < 0.5


def test_check_false_returns_the_attempt():
    r = elastocap.solve(HARD / "neumann-edge-open.toml", check=False)
    assert r.status == "no equilibrium" and r.reason["reason"] == "neumann_open"


def test_a_spent_budget_raises_not_converged():
    s = elastocap.Scene(SHIPPED[0]).replace(max_iterations=1)
    with pytest.raises(elastocap.NotConverged) as e:
        elastocap.solve(s)
    assert e.value.status == "maximum iterations reached"
    assert e.value.result.status == "maximum iterations reached"


def test_settings_are_validated():
    with pytest.raises(elastocap.SettingsError) as e:
        elastocap.Settings(tolerance=1.0)
    assert e.value.field == "tolerance" and e.value.value == 1.0
    s = elastocap.Settings(error_estimate=False)
    r = elastocap.solve(settings=s)
    assert r.errors is None and r.converged


def test_profile_arrays_shapes_and_units():
    r = elastocap.solve(SHIPPED[0])
    p = r.profile()
    keys = ["part", "s", "r", "z", "R", "lambda_s", "lambda_phi", "t_s", "t_phi",
            "lambda_s_total", "lambda_phi_total"]
    assert list(p) == keys
    n = len(p["r"])
    assert all(p[k].shape == (n,) for k in keys)
    assert all(p[k].dtype == np.float64 for k in keys[1:])
    part = p["part"]
    drop, wet, dry = (part == "drop"), (part == "wet"), (part == "dry")
    assert drop.sum() + wet.sum() + dry.sum() == n
    # drop from the apex, wet from the centre, dry from the triple point to the clamp
    order = np.concatenate([np.where(drop)[0], np.where(wet)[0], np.where(dry)[0]])
    assert (order == np.arange(n)).all()
    rd, zd = p["r"][drop], p["z"][drop]
    assert rd[0] == 0.0 and math.isclose(zd[0], r.apex_height, rel_tol=1e-12)
    assert math.isclose(rd[-1], r.contact_radius, rel_tol=1e-9)
    assert p["r"][wet][0] == 0.0 and math.isclose(p["r"][wet][-1], r.contact_radius, rel_tol=1e-9)
    assert math.isclose(p["r"][dry][0], r.contact_radius, rel_tol=1e-9)
    # lengths by the clamp radius: the dry membrane ends at the clamp (r = R = 1, z = 0)
    assert math.isclose(p["r"][dry][-1], 1.0, abs_tol=1e-12) and abs(p["z"][dry][-1]) < 1e-12
    assert math.isclose(p["R"][dry][-1], 1.0, abs_tol=1e-12)
    assert math.isclose(p["R"][dry][0], r.contact_reference, rel_tol=1e-9)
    for k in ["R", "lambda_s", "lambda_phi", "t_s", "t_phi"]:
        assert np.isnan(p[k][drop]).all() and np.isfinite(p[k][~drop]).all()
    for c in (drop, wet, dry):
        assert p["s"][c][0] == 0.0 and (np.diff(p["s"][c]) > 0).all()
    # stretches from the pre-stretched state, tensions by the liquid's: T^m near t_m
    assert ((p["lambda_s"][~drop] > 0.5) & (p["lambda_s"][~drop] < 2)).all()
    assert abs(np.median(p["t_s"][~drop]) / r.t_m - 1) < 0.05
    # the CSV of --profile holds the same numbers
    csv = r.profile_csv().splitlines()
    assert csv[0] == ("part,r,z,R,lambda_s,lambda_phi,s,t_s,t_phi,lambda_s_total,"
                      "lambda_phi_total") and len(csv) == n + 1


def test_shooting_has_no_profile():
    r = elastocap.shoot()
    with pytest.raises(elastocap.ElastocapError):
        r.profile()


def test_general_membrane_and_rigid_substrate():
    mr = SCENES / "mooney-rivlin.toml"
    sc, r = elastocap.Scene(mr), elastocap.solve(mr)
    assert sc.material == "mooney-rivlin" and sc.c1 is not None and not sc.rigid
    p = r.profile()
    m = p["part"] != "drop"
    # stretches from the unstretched state: lambda_0 times those from the pre-stretched one (2.9)
    np.testing.assert_allclose(p["lambda_s_total"][m], sc.pre_stretch * p["lambda_s"][m], rtol=1e-12)
    np.testing.assert_allclose(p["lambda_phi_total"][m], sc.pre_stretch * p["lambda_phi"][m], rtol=1e-12)
    rigid = SCENES / "rigid.toml"
    sc, r = elastocap.Scene(rigid), elastocap.solve(rigid)
    assert sc.rigid and sc.material is None and sc.wet_alpha0_ratio is None
    # no membrane: its quantities are absent (None, null in the JSON), the drop's are there
    assert r.pretension is None and r.t_wm is None and r.theta_wm_deg is None
    assert r.converged and 0 < r.contact_radius < 1 and r.theta_d_deg > 0
    assert (r.profile()["part"] == "drop").all()
