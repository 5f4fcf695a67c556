"""Scenes, settings, results and errors pickle: a process pool can spread a grid."""

import concurrent.futures
import math
import multiprocessing
import pickle

import numpy as np
import pytest

import elastocap
from conftest import HARD, without_timing


def roundtrip(x):
    return pickle.loads(pickle.dumps(x))


def test_scenes_and_settings_round_trip():
    for s in [elastocap.Scene(), elastocap.Scene(HARD / "obtuse-150.toml"),
              elastocap.Scene().replace(omega2=None, gamma_sl=0.1, max_iterations=50, tolerance=1e-6)]:
        t = roundtrip(s)
        assert t == s and t.to_toml() == s.to_toml()
    st = elastocap.Settings(tolerance=1e-9, verbose=False, max_reguides=3)
    assert roundtrip(st) == st and roundtrip(st).max_reguides == 3


def test_results_round_trip_with_their_profile():
    r = elastocap.solve()
    t = roundtrip(r)
    assert t.to_dict() == r.to_dict()
    assert t.theta_d_deg == r.theta_d_deg and t.errors.to_dict() == r.errors.to_dict()
    p, q = r.profile(), t.profile()
    assert (p["part"] == q["part"]).all()
    assert all(np.array_equal(p[k], q[k], equal_nan=True) for k in p if k != "part")
    s = roundtrip(elastocap.shoot())
    assert s.method == "shooting" and s.kkt_negative_eigenvalues is None


def test_errors_round_trip_with_their_attributes():
    with pytest.raises(elastocap.SceneError) as e:
        elastocap.Scene({"kind": "sessile", "drop": {"volume": -1}, "membrane": {"pretension": 1}})
    x = roundtrip(e.value)
    assert type(x) is elastocap.SceneError and x.field == "drop.volume" and str(x) == str(e.value)
    with pytest.raises(elastocap.NoEquilibrium) as e:
        elastocap.solve(HARD / "neumann-edge-open.toml")
    x = roundtrip(e.value)
    assert x.reason == "neumann_open" and x.result.status == "no equilibrium"


def _theta(scene):
    return elastocap.solve(scene)


def test_a_process_pool_spreads_scenes():
    scenes = [elastocap.Scene().replace(volume=v) for v in (0.03, 0.04)]
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=ctx) as pool:
        out = list(pool.map(_theta, scenes))
    for r, s in zip(out, scenes):
        local = elastocap.solve(s)
        assert without_timing(r.to_dict()) == without_timing(local.to_dict())
        assert math.isfinite(r.profile()["z"][0])
