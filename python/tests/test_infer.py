"""elastocap.infer: the CLI's inverse fit, so the CLI's JSON report."""

import pytest

import elastocap
from conftest import REPO, SCENES

MEASURED = REPO / "data" / "measured"


def without_time(d):
    """A report without its run-dependent timing."""
    if isinstance(d, dict):
        return {k: without_time(v) for k, v in d.items() if k not in ("time_s", "solve_ms")}
    if isinstance(d, list):
        return [without_time(x) for x in d]
    return d


def test_infer_equals_the_cli(cli):
    scene, measured = SCENES / "default.toml", MEASURED / "two-pretensions.toml"
    r = elastocap.infer(scene, measured)
    code, out, _ = cli("infer", scene, "--measured", measured, "--json")
    assert code == 0 and r["status"] == "converged" and r["message"] is None
    assert without_time(r) == without_time(out)
    # the README example's truth: gamma_sv = 0.45, gamma_sl = 0.2, within 3 std errors
    for name, truth in [("surface.gamma_sv", 0.45), ("surface.gamma_sl", 0.2)]:
        e = r["estimates"][name]
        assert abs(e["value"] - truth) < 3 * e["std_error"], (name, e)


def test_infer_si_scene_reports_si_values(cli):
    scene = SCENES / "si" / "water-pdms.toml"
    measured = MEASURED / "water-pdms-si.toml"
    r = elastocap.infer(str(scene), measured)
    code, out, _ = cli("infer", scene, "--measured", measured, "--json")
    assert code == 0 and without_time(r) == without_time(out)
    # the [units] of the scene file reach the report: SI values beside the nondimensional
    assert all(e["si"] is not None for e in r["estimates"].values()), r["estimates"]


def test_bad_measured_file_is_an_infer_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[experiment]]\ntheta_d_deg = [70.0, -1.0]\n[free]\n"surface.gamma_sv" = []\n')
    with pytest.raises(elastocap.InferError) as e:
        elastocap.infer(SCENES / "default.toml", bad)
    assert str(e.value) and "\n" not in str(e.value)
    with pytest.raises(elastocap.InferError):
        elastocap.infer(SCENES / "default.toml", tmp_path / "missing.toml")


def test_alpha0_of_an_i2_membrane_is_refused_with_the_reason(tmp_path):
    m = tmp_path / "alpha0.toml"
    m.write_text('[[experiment]]\ntheta_d_deg = [70.0, 0.1]\n[free]\n"membrane.alpha0" = []\n')
    with pytest.raises(elastocap.InferError) as e:
        elastocap.infer(SCENES / "default.toml", m)
    assert "cannot be identified" in str(e.value) and "I2 membrane" in str(e.value)


def test_si_bounds_by_si_names(tmp_path):
    scene = SCENES / "si" / "water-pdms.toml"
    bare = tmp_path / "bare.toml"
    bare.write_text('[[experiment]]\ntheta_d_deg = [100.0, 0.1]\n[free]\n"surface.gamma_sv" = [0.0, 0.05]\n')
    with pytest.raises(elastocap.InferError) as e:
        elastocap.infer(str(scene), bare)
    assert '"surface.gamma_sv_n_m" = [min, max] in N/m' in str(e.value)
