#!/usr/bin/env python3
"""Which Surface Evolver refinement schedule is fastest for the rigid drop
(scripts/peers/rigid_drop.fe) at each accuracy: tries start phases and
per-level steps, prints per level the apex height's relative error and the
Evolver's clock (CPU seconds since start). The schedule side_by_side.py uses
(`start`, `up`, `finish` in rigid_drop.fe: S3 / "r h, last r h h") is the
winner of this search; rerun it after changing the .fe:

    python3 scripts/peers/se_schedules.py [--levels 5] [--reference H]

A schedule counts at a level only if its apex is the converged one of that
mesh (within 2 % of its error of the same start's variant with three Hessian
steps a level): a schedule that stops early is not faster, it is less
converged. (Different starts make different meshes, whose errors differ by
up to 2x at a level.)
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
FE = os.path.join(HERE, "rigid_drop.fe")
# elastocap shoot --json scripts/peers/scenes/rigid.toml (estimated error 4e-13)
REFERENCE = 0.2264107597783025

STARTS = {
    "S1 g20 r u V g20 M2 h h": "g 20; r; u; V; g 20; M 2; hessian; hessian;",
    "S2 g5 r u V g5 M2 h h": "g 5; r; u; V; g 5; M 2; hessian; hessian;",
    "S3 g20 r u V g20 M2 g5 h": "g 20; r; u; V; g 20; M 2; g 5; hessian;",
    "S4 g20 r g20 M2 h h": "g 20; r; g 20; M 2; hessian; hessian;",
}
# a level's steps; "r h, last r h h": one Hessian step a level and a second
# one only on the last level (run once for each last level)
UPS = {
    "r h": "r; hessian;",
    "r h h": "r; hessian; hessian;",
    "r u h h": "r; u; hessian; hessian;",
    "r h h h": "r; hessian; hessian; hessian;",
    "r h, last r h h": None,
}
REPORT = 'printf "apex %.15g facets %d clock %.6f\\n", max(vertex, z), facet_count, clock;'


def run(evolver, start, up, levels):
    if up is None:
        rows = run(evolver, start + "hessian;", "", 1)
        for k in range(2, levels + 1):
            rows.append(run(evolver, start + "r; hessian;" * (k - 1) + "hessian;", "", 1)[0])
        return rows
    cmd = start + REPORT + (up + REPORT) * (levels - 1) + "\nq\n"
    with tempfile.NamedTemporaryFile("w", suffix=".cmd", delete=False) as f:
        f.write(cmd)
    try:
        out = subprocess.run(
            [evolver, "-x", "-f", f.name, FE], capture_output=True, text=True, check=True
        ).stdout
    finally:
        os.unlink(f.name)
    rows = re.findall(r"^apex (\S+) facets (\d+) clock (\S+)", out, re.M)
    return [(float(a), int(n), float(c)) for a, n, c in rows]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--levels", type=int, default=5)
    ap.add_argument("--reference", type=float, default=REFERENCE)
    ap.add_argument("--evolver", default="evolver")
    args = ap.parse_args()
    results = {}
    for sname, start in STARTS.items():
        for uname, up in UPS.items():
            results[(sname, uname)] = run(args.evolver, start, up, args.levels)
    print("| schedule (start / a level) | " + " | ".join(f"level {k + 1}" for k in range(args.levels)) + " |")
    print("| --- |" + " --- |" * args.levels)
    for (sname, uname), rows in results.items():
        best = results[(sname, "r h h h")]
        cells = []
        for k, (apex, n, clock) in enumerate(rows):
            err = abs(apex / args.reference - 1)
            conv = abs(apex - best[k][0]) <= 0.02 * abs(best[k][0] - args.reference)
            cells.append(f"{n} facets: {err:.2e} in {clock:.3f} s{'' if conv else ' (not converged)'}")
        print(f"| {sname} / {uname} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    sys.exit(main())
