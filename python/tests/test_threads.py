"""The GIL is released during solves: a thread pool solves in parallel."""

import concurrent.futures
import os
import time

import elastocap
from conftest import without_timing

SCENES = [elastocap.Scene().replace(volume=v, elements=16000) for v in (0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09)]


def solve_all(pool_size):
    t0 = time.perf_counter()
    if pool_size == 1:
        out = [elastocap.solve(s) for s in SCENES]
    else:
        with concurrent.futures.ThreadPoolExecutor(pool_size) as pool:
            out = list(pool.map(elastocap.solve, SCENES))
    return out, time.perf_counter() - t0


def test_a_pool_of_4_threads_equals_the_serial_solves():
    serial, t1 = solve_all(1)
    pooled, t4 = solve_all(4)
    assert [without_timing(r.to_dict()) for r in pooled] == [without_timing(r.to_dict()) for r in serial]
    # measured, not asserted (the speed-up depends on the machine's cores)
    print(f"\n4-thread pool: {t1:.2f} s serial, {t4:.2f} s pooled, speed-up {t1 / t4:.2f} "
          f"on {os.cpu_count()} cores")


def test_one_solver_shared_by_threads_is_safe():
    solver = elastocap.Solver()
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        out = list(pool.map(solver.solve, SCENES[:4]))
    assert all(r.converged for r in out)
    assert [r.volume for r in out] == [s.volume for s in SCENES[:4]]
