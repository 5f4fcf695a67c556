"""Thread speed-up of independent solves (the GIL is released in Rust).

    target/venv/bin/python python/benches/threads.py [elements] [solves]

Solves `solves` sessile scenes (V from 0.02 to 0.09) serially, then with
thread pools of 2 and 4, checks the pooled results equal the serial ones
(every number but the timing) and prints wall times and speed-ups. The
speed-up is bounded by the free cores of the machine (os.cpu_count()).
"""

import concurrent.futures
import os
import sys
import time

import elastocap


def without_timing(d):
    return {k: v for k, v in d.items() if k != "solve_ms"}


def main():
    elements = int(sys.argv[1]) if len(sys.argv) > 1 else 16000
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 16
    volumes = [0.02 + 0.07 * i / max(1, count - 1) for i in range(count)]
    scenes = [elastocap.Scene().replace(volume=v, elements=elements) for v in volumes]
    elastocap.solve(scenes[0])  # warm-up: page in the library

    t0 = time.perf_counter()
    serial = [elastocap.solve(s) for s in scenes]
    t1 = time.perf_counter() - t0
    print(f"{count} solves of {elements} elements on {os.cpu_count()} cores")
    print(f"serial:   {t1:7.2f} s")
    for n in (2, 4):
        t0 = time.perf_counter()
        with concurrent.futures.ThreadPoolExecutor(n) as pool:
            pooled = list(pool.map(elastocap.solve, scenes))
        tn = time.perf_counter() - t0
        same = all(without_timing(a.to_dict()) == without_timing(b.to_dict())
                   for a, b in zip(pooled, serial))
        print(f"{n} threads: {tn:7.2f} s, speed-up {t1 / tn:4.2f}, equal to serial: {same}")
        if not same:
            raise SystemExit("pooled results differ from the serial ones")


if __name__ == "__main__":
    main()
