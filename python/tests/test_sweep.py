"""sweep(): warm-started paths equal cold solves; columns as numpy arrays."""

import numpy as np
import pytest

import elastocap
from conftest import HARD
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
    assert list(sw["start"]) == ["cold"] + ["path"] * 6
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


def test_past_a_fold_the_rows_say_no_equilibrium():
    scene = elastocap.Scene(HARD / "pendent-too-large.toml")
    sw = elastocap.sweep(scene, vary={"drop.volume": [0.1, 0.13, 0.16, 0.2]})
    assert list(sw["status"][:2]) == ["converged", "converged"]
    assert list(sw["status"][2:]) == ["no equilibrium"] * 2
    assert list(sw["reason"][2:]) == ["fold", "fold"]
    assert len(sw.folds) == 1 and 0.13 < sw.folds[0]["value"] < 0.16
    assert np.isnan(sw["theta_d_deg"][2:]).all() and sw.results[2] is None
    assert sw.rows[2]["reason_details"]["limit"] == sw.folds[0]["value"]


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
