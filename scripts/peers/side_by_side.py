#!/usr/bin/env python3
"""elastocap side by side with its peers, in one run (issue 23):

- Fig 5a's four sessile drops (scripts/peers/scenes/fig5a-V*.toml) to 1e-6
  rad: `elastocap solve --tolerance 1e-6`, one process a drop, against a
  straightforward scipy shooting of the same four drops (scipy_shoot.py:
  solve_ivp DOP853 at rtol 1e-11, one process for the four).
- The rigid sessile drop (scenes/rigid.toml): Surface Evolver 2.70 on its
  schedule (rigid_drop.fe) at refinement levels 1..K, each level against the
  cheapest elastocap run more accurate than it (`--tolerance 1e-6`, or
  `--elements N`).

Accuracy is against `elastocap shoot` (rtol 1e-12; its own error estimate,
printed, is ~1e-13): the drop angle theta_d (and the largest error of the
three angles) for the membrane drops, the apex height's relative error for
the rigid drop. Times are medians over --runs runs: each program's own clock
(elastocap's `solve_ms` summed over the drops, the scipy peer's in-process
time, the Evolver's `clock`, which is CPU time) and the whole process (wall
and CPU, start-up included). Ratios are peer / elastocap.

    python3 scripts/peers/side_by_side.py            # print the table
    python3 scripts/peers/side_by_side.py --write    # and put it in docs/performance.md
    python3 scripts/peers/side_by_side.py --se-levels 7   # SE to 327680 facets (~1.5 min CPU a run)
    python3 scripts/peers/side_by_side.py --json F; ... --from-json F --write   # measure, then write

Needs: the release binary (built when missing), Surface Evolver (`apt-get
install -y evolver-nox`), numpy and scipy in target/peers-venv (made from
PyPI when missing). Not part of `cargo test`.
"""

import argparse
import datetime
import json
import os
import platform
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
VENV = os.path.join(TARGET, "peers-venv")
SCENES = os.path.join(HERE, "scenes")
FIG5 = [os.path.join(SCENES, f"fig5a-V{i}.toml") for i in range(1, 5)]
RIGID = os.path.join(SCENES, "rigid.toml")
FE = os.path.join(HERE, "rigid_drop.fe")
DOC = os.path.join(ROOT, "docs", "performance.md")
TOLERANCE = "1e-6"
# elastocap runs offered for matching an Evolver level on the rigid drop
RIGID_ELEMENTS = [24, 32, 48, 64, 96, 128, 200, 400, 800, 1600]


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def timed(cmd, **kw):
    """Run cmd; (stdout, wall s, CPU s of the child)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, check=True, **kw).stdout
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return out, wall, cpu


def setup(args):
    exe = os.path.join(TARGET, "release", "elastocap")
    if not os.path.exists(exe):
        log("building the release binary")
        subprocess.run(["cargo", "build", "--release", "-p", "elastocap"], cwd=ROOT, check=True)
    py = os.path.join(VENV, "bin", "python")
    if not os.path.exists(py):
        log(f"making {VENV} with numpy and scipy")
        subprocess.run([sys.executable, "-m", "venv", VENV], check=True)
        subprocess.run([py, "-m", "pip", "install", "-q", "numpy", "scipy"], check=True)
    evolver = shutil.which(args.evolver)
    if evolver is None:
        sys.exit(f"error: no `{args.evolver}` on PATH; install Surface Evolver: apt-get install -y evolver-nox")
    return exe, py, evolver


def reference(exe, scene):
    d = json.loads(subprocess.run([exe, "shoot", scene, "--json"], capture_output=True, text=True, check=True).stdout)
    if d["status"] != "converged":
        sys.exit(f"error: the reference shooting of {scene} did not converge")
    return d


def angle_errors(drop, ref):
    """(|theta_d error|, largest error of the three angles), radians."""
    keys = ["theta_d_deg", "theta_wm_deg", "theta_dm_deg"]
    errs = [abs(drop[k] - ref[k]) * 3.141592653589793 / 180 for k in keys]
    return errs[0], max(errs)


def se_command(level):
    return "start; " + "up; " * (level - 1) + "finish; report;\nq\n"


def run_se(evolver, level):
    with tempfile.NamedTemporaryFile("w", suffix=".cmd", delete=False) as f:
        f.write(se_command(level))
    try:
        out, wall, cpu = timed([evolver, "-x", "-f", f.name, FE])
    finally:
        os.unlink(f.name)
    m = re.search(r"^apex (\S+) facets (\d+) vertices \d+ energy \S+ volume (\S+) clock (\S+)", out, re.M)
    if m is None:
        sys.exit(f"error: Surface Evolver printed no report at level {level}:\n{out[-2000:]}")
    return {"apex": float(m[1]), "facets": int(m[2]), "volume": float(m[3]), "own": float(m[4]), "wall": wall, "cpu": cpu}


def med(rows, key):
    return statistics.median(r[key] for r in rows)


def fmt_t(s):
    if s >= 1:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.3g} ms"
    return f"{s * 1e6:.3g} µs"


def measure(args):
    exe, py, evolver = setup(args)
    n = args.runs
    log("references: elastocap shoot")
    refs = {s: reference(exe, s) for s in FIG5 + [RIGID]}
    h_ref = refs[RIGID]["apex_height"]

    # --- Fig 5a's four drops -------------------------------------------------
    ec, sp = [], []
    for k in range(n):
        log(f"fig5a drops, run {k + 1}/{n}")
        own = wall = cpu = 0.0
        drops = []
        for s in FIG5:
            out, w, c = timed([exe, "solve", s, "--tolerance", TOLERANCE, "--json"])
            d = json.loads(out)
            if d["status"] != "converged":
                sys.exit(f"error: elastocap did not converge on {s}")
            own += d["solve_ms"] * 1e-3
            wall += w
            cpu += c
            drops.append(d)
        ec.append({"own": own, "wall": wall, "cpu": cpu, "drops": drops})
        out, w, c = timed([py, os.path.join(HERE, "scipy_shoot.py")] + FIG5)
        d = json.loads(out)
        sp.append({"own": d["solve_ms"] * 1e-3, "wall": w, "cpu": c, "drops": d["drops"]})

    def accuracy(run):
        e = [angle_errors(d, refs[s]) for d, s in zip(run["drops"], FIG5)]
        return max(x[0] for x in e), max(x[1] for x in e)

    fig5 = {
        "elastocap": {"runs": ec, "accuracy": accuracy(ec[0]), "elements": [d["elements"] for d in ec[0]["drops"]]},
        "scipy": {"runs": sp, "accuracy": accuracy(sp[0])},
    }
    # the same peer at the loosest rtol (by decades) as accurate as elastocap
    # in all three angles: the speed ratio at the same accuracy
    for rtol in ["1e-4", "1e-5", "1e-6", "1e-7", "1e-8", "1e-9", "1e-10"]:
        cmd = [py, os.path.join(HERE, "scipy_shoot.py"), "--rtol", rtol] + FIG5
        try:
            out, w, c = timed(cmd)
        except subprocess.CalledProcessError:
            continue
        d = json.loads(out)
        first = {"own": d["solve_ms"] * 1e-3, "wall": w, "cpu": c, "drops": d["drops"]}
        if accuracy(first)[1] <= fig5["elastocap"]["accuracy"][1]:
            log(f"fig5a drops: scipy at rtol {rtol}")
            rows = [first]
            for _ in range(n - 1):
                out, w, c = timed(cmd)
                d = json.loads(out)
                rows.append({"own": d["solve_ms"] * 1e-3, "wall": w, "cpu": c, "drops": d["drops"]})
            fig5["scipy_loose"] = {"runs": rows, "accuracy": accuracy(first), "rtol": rtol}
            break

    # --- the rigid drop ------------------------------------------------------
    candidates = [("--tolerance", TOLERANCE)] + [("--elements", str(e)) for e in RIGID_ELEMENTS]
    eruns = {}
    for flag, val in candidates:
        rows = []
        for k in range(n):
            out, w, c = timed([exe, "solve", RIGID, flag, val, "--json"])
            d = json.loads(out)
            rows.append({"own": d["solve_ms"] * 1e-3, "wall": w, "cpu": c, "d": d})
        d = rows[0]["d"]
        eruns[f"{flag} {val}"] = {
            "rows": rows,
            "error": abs(d["apex_height"] / h_ref - 1),
            "elements": d["elements"],
            "converged": d["status"] == "converged",
        }
    log("rigid drop: scipy")
    srig = []
    for k in range(n):
        out, w, c = timed([py, os.path.join(HERE, "scipy_shoot.py"), RIGID])
        d = json.loads(out)
        srig.append({"own": d["solve_ms"] * 1e-3, "wall": w, "cpu": c, "apex": d["drops"][0]["apex_height"]})
    se = {}
    for level in range(1, args.se_levels + 1):
        log(f"rigid drop: Surface Evolver level {level}")
        se[level] = [run_se(evolver, level) for _ in range(n)]
    return {
        "refs": refs,
        "fig5": fig5,
        "rigid": {"elastocap": eruns, "scipy": srig, "se": se, "h_ref": h_ref},
        "runs": n,
        "evolver": subprocess.run([evolver, "-V"], capture_output=True, text=True).stdout.splitlines()[0],
    }


def table(m):
    load = m["load"]
    lines = []
    f5 = m["fig5"]
    e, s = f5["elastocap"], f5["scipy"]
    lines.append(
        "| drops | program | accuracy | own time | process wall | process CPU | ratio: own time / process wall / process CPU |"
    )
    lines.append("| --- | --- | --- | --- | --- | --- | --- |")
    eo, ew, ecpu = med(e["runs"], "own"), med(e["runs"], "wall"), med(e["runs"], "cpu")
    so, sw, scpu = med(s["runs"], "own"), med(s["runs"], "wall"), med(s["runs"], "cpu")
    elements = "/".join(str(x) for x in e["elements"])
    lines.append(
        f"| Fig 5a's four sessile drops | elastocap `solve --tolerance {TOLERANCE}` ({elements} elements; one process a drop) "
        f"| theta_d {e['accuracy'][0]:.1e} rad (three angles {e['accuracy'][1]:.1e}) "
        f"| {fmt_t(eo)} (`solve_ms`, summed) | {fmt_t(ew)} | {fmt_t(ecpu)} | 1 |"
    )
    lines.append(
        f"| | scipy shooting (solve_ivp DOP853, rtol 1e-11; one process) "
        f"| theta_d {s['accuracy'][0]:.1e} rad (three angles {s['accuracy'][1]:.1e}) "
        f"| {fmt_t(so)} | {fmt_t(sw)} | {fmt_t(scpu)} | {ratio(so, eo, sw, ew, scpu, ecpu)} |"
    )
    if "scipy_loose" in f5:
        lo = f5["scipy_loose"]
        lo_o, lo_w, lo_c = med(lo["runs"], "own"), med(lo["runs"], "wall"), med(lo["runs"], "cpu")
        lines.append(
            f"| | the same at rtol {lo['rtol']} (the loosest decade as accurate as elastocap) "
            f"| theta_d {lo['accuracy'][0]:.1e} rad (three angles {lo['accuracy'][1]:.1e}) "
            f"| {fmt_t(lo_o)} | {fmt_t(lo_w)} | {fmt_t(lo_c)} | {ratio(lo_o, eo, lo_w, ew, lo_c, ecpu)} |"
        )
    r = m["rigid"]
    h_ref = r["h_ref"]
    tol = r["elastocap"][f"--tolerance {TOLERANCE}"]
    to, tw, tc = med(tol["rows"], "own"), med(tol["rows"], "wall"), med(tol["rows"], "cpu")
    lines.append(
        f"| rigid drop (Young 75, omega2 10, V 0.05) | elastocap `solve --tolerance {TOLERANCE}` ({tol['elements']} elements) "
        f"| apex {tol['error']:.1e} rel. | {fmt_t(to)} (`solve_ms`) | {fmt_t(tw)} | {fmt_t(tc)} | 1 |"
    )
    sr = r["scipy"]
    sro, srw, src = med(sr, "own"), med(sr, "wall"), med(sr, "cpu")
    lines.append(
        f"| | scipy shooting (as above) | apex {abs(sr[0]['apex'] / h_ref - 1):.1e} rel. "
        f"| {fmt_t(sro)} | {fmt_t(srw)} | {fmt_t(src)} | {ratio(sro, to, srw, tw, src, tc)} |"
    )
    for level, rows in r["se"].items():
        err = abs(rows[0]["apex"] / h_ref - 1)
        # the cheapest elastocap run (median own time) more accurate than this level
        better = [
            (med(v["rows"], "own"), k, v)
            for k, v in r["elastocap"].items()
            if v["converged"] and v["error"] < err
        ]
        so_, sw_, sc_ = med(rows, "own"), med(rows, "wall"), med(rows, "cpu")
        if better:
            bo, bk, bv = min(better, key=lambda x: x[0])
            bw, bc = med(bv["rows"], "wall"), med(bv["rows"], "cpu")
            vs = f"`{bk}`: {bv['error']:.1e} in {fmt_t(bo)} (process {fmt_t(bw)} wall, {fmt_t(bc)} CPU)"
            ratios = ratio(so_, bo, sw_, bw, sc_, bc)
        else:
            vs, ratios = "none of the runs tried is more accurate", "-"
        lines.append(
            f"| | Surface Evolver level {level} ({rows[0]['facets']} quadratic facets) | apex {err:.1e} rel. "
            f"| {fmt_t(so_)} (`clock`, CPU) | {fmt_t(sw_)} | {fmt_t(sc_)} | {ratios} |"
        )
        lines.append(f"| | — against elastocap {vs} | | | | | |")
    head = (
        f"Medians of {m['runs']} runs; commit `{m['commit']}`, {m['date']}, {cpu_name()}, "
        f"load average {load[0]} at the start, {load[1]} at the end; {m['evolver']}; "
        f"scipy {scipy_version()}. Accuracy against `elastocap shoot` (rtol 1e-12, its estimate "
        f"{max(ref['errors']['theta_d_deg'] for ref in m['refs'].values()) * 3.14159 / 180:.0e} rad, "
        f"{m['refs'][RIGID]['errors']['apex_height'] / m['rigid']['h_ref']:.0e} rel. apex). "
        "Each Surface Evolver level is compared with the cheapest elastocap run (by own time) "
        "that is more accurate."
    )
    return head + "\n\n" + "\n".join(lines) + "\n"


def ratio(po, eo, pw, ew, pc, ec):
    return f"{po / eo:.0f}x / {pw / ew:.0f}x / {pc / ec:.0f}x"


def git(*a):
    try:
        return subprocess.run(["git", *a], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            name = re.search(r"model name\s*:\s*(.*)", f.read())[1].strip()
    except (OSError, TypeError):
        name = platform.processor() or "?"
    return f"{name}, {os.cpu_count()} cores"


def scipy_version():
    py = os.path.join(VENV, "bin", "python")
    return subprocess.run([py, "-c", "import scipy; print(scipy.__version__)"], capture_output=True, text=True).stdout.strip()


def write_doc(text):
    with open(DOC) as f:
        doc = f.read()
    start, end = "<!-- region peers -->", "<!-- end peers -->"
    block = f"{start}\n{text}{end}"
    if start in doc:
        doc = re.sub(re.escape(start) + ".*?" + re.escape(end), lambda _: block, doc, flags=re.S)
    else:
        doc = doc.rstrip("\n") + "\n\n## Side by side with the peers\n\n" + block + "\n"
    with open(DOC, "w") as f:
        f.write(doc)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=5, help="runs of each program (medians; default 5)")
    ap.add_argument("--se-levels", type=int, default=6, help="Surface Evolver levels 1..K (default 6: 81920 facets; level k has 80 * 4^(k-1))")
    ap.add_argument("--evolver", default="evolver", help="the Surface Evolver binary (default: evolver)")
    ap.add_argument("--write", action="store_true", help="write the table into docs/performance.md")
    ap.add_argument("--json", metavar="FILE", help="also save every measurement as JSON")
    ap.add_argument("--from-json", metavar="FILE", help="no runs: the table of a saved --json")
    args = ap.parse_args()
    if args.from_json:
        with open(args.from_json) as f:
            m = json.load(f)
        m["rigid"]["se"] = {int(k): v for k, v in m["rigid"]["se"].items()}
    else:
        load0 = f"{os.getloadavg()[0]:.2f}"
        m = measure(args)
        m["load"] = (load0, f"{os.getloadavg()[0]:.2f}")
        m["commit"] = git("rev-parse", "--short", "HEAD")
        m["date"] = f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC"
    text = table(m)
    print(text)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(m, f, indent=1)
    if args.write:
        write_doc(text)
        log(f"wrote the table into {DOC}")


if __name__ == "__main__":
    main()
