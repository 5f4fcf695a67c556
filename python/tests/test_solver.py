"""Solver: warm-started re-solves on one mesh layout equal cold solves."""

import pytest

import elastocap
from conftest import without_timing

QUANTITIES = ["theta_d_deg", "theta_wm_deg", "theta_dm_deg", "t_wm", "t_dm", "t_m",
              "contact_radius", "contact_reference", "apex_height", "apex_curvature",
              "pressure", "energy", "stretch_s_wet", "stretch_s_dry"]


def close(a, b, rel=1e-7):
    """Two results agree to the Newton tolerance (KKT residual 1e-10, scaled)."""
    for q in QUANTITIES:
        x, y = getattr(a, q), getattr(b, q)
        assert abs(x - y) <= rel * max(1.0, abs(y)), (q, x, y)


def test_warm_updates_equal_cold_solves_with_one_symbolic_analysis():
    base = elastocap.Scene()
    solver = elastocap.Solver()
    first = solver.solve(base)
    assert solver.symbolic_analyses == 1
    for v in (0.052, 0.055, 0.06):
        s = base.replace(volume=v)
        warm = solver.update(s)
        cold = elastocap.solve(s)
        assert warm.converged and warm.volume == v
        close(warm, cold)
    assert solver.symbolic_analyses == 1
    assert solver.last.volume == 0.06
    assert first.volume == 0.05


def test_a_cold_solver_solve_is_the_module_solve():
    r = elastocap.Solver().solve()
    assert without_timing(r.to_dict()) == without_timing(elastocap.solve().to_dict())


def test_start_and_frozen_contact_reference():
    solver = elastocap.Solver()
    a = solver.solve()
    b = solver.solve(elastocap.Scene().replace(volume=0.051), start=a)
    close(b, elastocap.solve(elastocap.Scene().replace(volume=0.051)))
    m = solver.solve(frozen_contact_reference=0.3)
    assert m.converged and abs(m.contact_reference - 0.3) < 1e-12
    with pytest.raises(elastocap.SettingsError) as e:
        solver.solve(frozen_contact_reference=1.5)
    assert e.value.field == "frozen_contact_reference"
    with pytest.raises(elastocap.SettingsError):
        solver.solve(start=elastocap.shoot())


def test_solver_settings():
    s = elastocap.Settings(max_newton_iterations=50)
    solver = elastocap.Solver(s)
    assert solver.settings == s and solver.settings.max_newton_iterations == 50
    assert solver.last is None
