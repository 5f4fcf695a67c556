"""The libraries' log records reach Python's logging (logger "elastocap")."""

import logging

import elastocap


def test_verbose_progress_lands_in_caplog(caplog):
    with caplog.at_level(logging.INFO, logger="elastocap"):
        r = elastocap.solve(tolerance=1e-4, settings=elastocap.Settings(verbose=True))
    assert r.converged
    ours = [rec for rec in caplog.records if rec.name == "elastocap"]
    assert ours, "no record from the solver's verbose progress"
    assert all(rec.levelno == logging.INFO for rec in ours)
    assert any(rec.getMessage().startswith("refine: ") for rec in ours), [
        rec.getMessage() for rec in ours
    ]


def test_quiet_by_default(caplog):
    with caplog.at_level(logging.DEBUG, logger="elastocap"):
        elastocap.solve()
    assert not [rec for rec in caplog.records if rec.name == "elastocap"]
