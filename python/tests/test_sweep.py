"""sweep(): the CLI's rows, warm-started paths equal cold solves; columns as numpy arrays."""

import numpy as np
import pytest

import elastocap
from conftest import HARD, without_timing
from test_solver import QUANTITIES

# a converged sweep point equals the cold solve of its scene to this
# relative tolerance: both are Newton solutions with a scaled KKT residual
# <= 1e-10 on the same mesh (measured differences are ~1e-12)
WARM_EQUALS_COLD = 1e-8


def test_a_volume_path_equals_cold_solves():
    volumes = np.linspace(0.02, 0.08, 7)
    sw = elastocap.sweep(elastocap.Scene(), vary={"drop.volume": volumes})
    assert len(sw) == 7 and sw.parameters == ["drop.volume"]
    assert (sw["drop.volume"] == volumes).all() and sw["drop.volume"].dtype == np.float64
    assert sw.converged.all() and (sw["status"] == "converged").all()
    assert sw.lines[0]["symbolic_analyses"] == 1 and sw.lines[0]["follows"] == 1
    assert sw["stable"].dtype == bool and sw["stable"].all()
    assert sw["line"].dtype == np.int64 and (sw["point"] == np.arange(7)).all()
    for i, v in enumerate(volumes):
        cold = elastocap.solve(elastocap.Scene().replace(volume=float(v)))
        warm = sw.results[i]
        for q in QUANTITIES:
            x, y = sw[q][i], getattr(cold, q)
            assert x == getattr(warm, q)
            assert abs(x - y) <= WARM_EQUALS_COLD * max(1.0, abs(y)), (v, q, x, y)
        assert sw["err_theta_d_deg"][i] == warm.errors["theta_d_deg"]


def cli_rows(cli, *args):
    code, out, _ = cli("sweep", *args, "--json")
    return code, out


def test_a_path_is_the_clis_sweep(cli):
    code, out = cli_rows(cli, "--vary", "drop.volume=0.02:0.08:7")
    sw = elastocap.sweep(elastocap.Scene(), vary={"drop.volume": "0.02:0.08:7"})
    assert code == 0 and len(sw) == 7
    # every cell but the timing, to the last digit
    rows = [{k: v for k, v in r.items() if k != "message"} for r in sw.rows]
    assert without_timing(rows) == without_timing(out["points"])
    assert sw.folds == out["folds"] == []


def test_a_grid_through_a_fold_is_the_clis_sweep(cli):
    path = HARD / "pendent-too-large.toml"
    args = ["--vary", "drop.volume=0.1:0.2:4", "--vary", "gravity.omega2=8:10:2"]
    code, out = cli_rows(cli, path, *args)
    sw = elastocap.sweep(path, vary={"drop.volume": "0.1:0.2:4", "gravity.omega2": "8:10:2"})
    assert code == 1  # points past the fold have no equilibrium
    rows = [{k: v for k, v in r.items() if k != "message"} for r in sw.rows]
    assert without_timing(rows) == without_timing(out["points"])
    assert sw.folds == out["folds"] and len(sw.folds) == 2
    assert [f["message"] for f in out["failures"]] == [
        m for m, st in zip(sw["message"], sw["status"]) if st != "converged"]


def test_past_a_fold_the_rows_say_no_equilibrium():
    scene = elastocap.Scene(HARD / "pendent-too-large.toml")
    sw = elastocap.sweep(scene, vary={"drop.volume": [0.1, 0.13, 0.16, 0.2]})
    assert list(sw["status"][:2]) == ["converged", "converged"]
    assert list(sw["status"][2:]) == ["no equilibrium"] * 2
    assert list(sw["reason"][2:]) == ["fold", "fold"]
    assert len(sw.folds) == 1 and 0.13 < sw.folds[0]["value"] < 0.16
    assert np.isnan(sw["theta_d_deg"][2:]).all() and sw.results[2] is None
    assert "V_max" in sw["message"][2] and sw["message"][0] is None
    # the converged rows carry their equilibrium's profile
    assert sw.results[1].profile()["z"][0] == sw.results[1].apex_height


def test_a_grid_on_threads_equals_the_serial_grid():
    vary = {"drop.volume": [0.03, 0.05], "membrane.pretension": [1.5, 3.0, 0.9]}
    par = elastocap.sweep(elastocap.Scene(), vary=vary, threads=3)
    ser = elastocap.sweep(elastocap.Scene(), vary=vary, threads=1)
    assert par.parameters == ["drop.volume", "membrane.pretension"] and len(par) == 6
    assert list(par["membrane.pretension"]) == [1.5, 1.5, 3.0, 3.0, 0.9, 0.9]
    for q in QUANTITIES:
        assert np.array_equal(par[q], ser[q], equal_nan=True)
    # T0 = 0.9 <= 2 gamma_sv: compression, a physical refusal per point
    assert list(par["reason"][4:]) == ["compression"] * 2
    assert list(par["status"][4:]) == ["no equilibrium"] * 2


def test_bad_sweeps_are_refused():
    s = elastocap.Scene()
    with pytest.raises(elastocap.SceneError) as e:
        elastocap.sweep(s, vary={"drop.volum": [0.1]})
    assert e.value.kind == "unknown_parameter"
    with pytest.raises(elastocap.SceneError) as e:
        elastocap.sweep(s, vary={"drop.volume": [0.1, -1.0]})
    assert e.value.field == "drop.volume" and e.value.value == -1.0
    with pytest.raises(elastocap.SettingsError):
        elastocap.sweep(s, vary={})
    with pytest.raises(elastocap.SettingsError) as e:
        elastocap.sweep(s, vary={"drop.volume": "0.1:0.2"})
    assert "START:END:COUNT" in str(e.value)
    with pytest.raises(elastocap.SettingsError):
        elastocap.sweep(s, vary={"drop.volume": [0.1, float("nan")]})
    with pytest.raises(elastocap.SettingsError):
        elastocap.sweep(s, vary={"drop.volume": [0.1], "membrane.pretension": [2.0]}, threads=0)
    with pytest.raises(elastocap.SettingsError):
        elastocap.sweep(s, vary={"drop.volume": [0.1], "membrane.pretension": [2], "gravity.omega2": [1]})
    with pytest.raises(elastocap.SceneError) as e:
        elastocap.sweep(s.replace(tolerance=1e-5), vary={"drop.volume": [0.1]})
    assert e.value.field == "mesh.tolerance"


def test_to_pandas():
    sw = elastocap.sweep(elastocap.Scene(), vary={"drop.volume": [0.03, 0.04]})
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pip install pandas"):
            sw.to_pandas()
        return
    df = sw.to_pandas()
    assert len(df) == 2 and (df["theta_d_deg"].to_numpy() == sw["theta_d_deg"]).all()
