"""sweep(..., client=): a grid's lines on a real Dask LocalCluster of two
worker processes, merged into the serial call's result point for point."""

import math

import numpy as np
import pytest

import elastocap
from conftest import HARD, without_timing
from elastocap import _cluster

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def same_rows(a, b):
    strip = lambda rows: [{k: v for k, v in r.items() if k != "message"} for r in rows]  # noqa: E731
    return without_timing(strip(a)) == without_timing(strip(b))


def test_spec_values_are_the_clis():
    assert _cluster.spec_values("1.5:10:5") == [1.5, 3.625, 5.75, 7.875, 10.0]
    v = _cluster.spec_values("0.01:0.1:7:log")
    assert v[0] == 0.01 and v[-1] == 0.1 and len(v) == 7
    assert all(b > a for a, b in zip(v, v[1:]))
    assert math.isclose(v[3], math.sqrt(0.001), rel_tol=1e-14)
    with pytest.raises(ValueError):
        _cluster.spec_values("1:2")


def test_a_grid_on_two_workers_is_the_serial_grid(client):
    vary = {"drop.volume": "0.02:0.06:4", "membrane.pretension": "1.5:4:5"}
    serial = elastocap.sweep(elastocap.Scene(), vary=vary)
    rows, _, _, _, ran_on = _cluster.sweep_on_client(
        client, elastocap.Scene(), list(vary.items()), False, False, 4)
    # the workers did the work: four shards over both worker processes
    assert len(set(ran_on)) == 2 and all(w in client.scheduler_info()["workers"] for w in ran_on)
    spread = elastocap.sweep(elastocap.Scene(), vary=vary, client=client, shards=4)
    assert len(spread) == len(serial) == 20
    assert same_rows(spread.rows, serial.rows) and same_rows(rows, serial.rows)
    assert (spread["line"] == serial["line"]).all() and (spread["point"] == serial["point"]).all()
    for q in ("theta_d_deg", "contact_radius", "err_theta_d_deg"):
        assert np.array_equal(spread[q], serial[q], equal_nan=True), q
    assert [r.theta_d_deg for r in spread.results] == [r.theta_d_deg for r in serial.results]
    assert [s["line"] for s in spread.lines] == [s["line"] for s in serial.lines]
    assert [s["points"] for s in spread.lines] == [s["points"] for s in serial.lines]


def test_folds_and_failures_keep_their_lines(client):
    path = HARD / "pendent-too-large.toml"
    vary = {"drop.volume": "0.1:0.2:4", "gravity.omega2": "8:10:3"}
    serial = elastocap.sweep(path, vary=vary)
    spread = elastocap.sweep(path, vary=vary, client=client)  # default: two shards a worker
    assert same_rows(spread.rows, serial.rows)
    assert spread.folds == serial.folds and len(serial.folds) >= 2
    assert list(spread["status"]) == list(serial["status"])


def test_a_path_is_not_split(client):
    with pytest.raises(ValueError, match="not split"):
        elastocap.sweep(elastocap.Scene(), vary={"drop.volume": "0.02:0.06:4"}, client=client)
    with pytest.raises(ValueError, match="needs a client"):
        elastocap.sweep(elastocap.Scene(), vary={"drop.volume": "0.02:0.06:4"}, shards=2)
