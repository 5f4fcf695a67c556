"""Shared fixtures: the repository's paths and the CLI binary."""

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
SCENES = REPO / "data" / "scenes"
HARD = SCENES / "hard"
SHIPPED = sorted(SCENES.glob("*.toml"))


def _binary():
    env = os.environ.get("ELASTOCAP_BIN")
    if env:
        return pathlib.Path(env)
    found = [REPO / "target" / p / "elastocap" for p in ("release", "debug")]
    found = [p for p in found if p.exists()]
    return max(found, key=lambda p: p.stat().st_mtime) if found else None


@pytest.fixture(scope="session")
def cli():
    """Run the CLI: cli("solve", path, "--json") -> (exit code, parsed JSON or None, stderr)."""
    exe = _binary()
    if exe is None or not exe.exists():
        if os.environ.get("ELASTOCAP_BIN"):
            pytest.fail(f"ELASTOCAP_BIN={exe} does not exist")
        pytest.fail("no elastocap binary: run scripts/test, or cargo build and set ELASTOCAP_BIN")

    def run(*args):
        p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, timeout=300)
        out = json.loads(p.stdout) if p.stdout.strip().startswith(("{", "[")) else None
        return p.returncode, out, p.stderr

    return run


def without_timing(d):
    """A report dict without its timing fields (the only run-dependent ones)."""
    if isinstance(d, dict):
        return {k: without_timing(v) for k, v in d.items() if k != "solve_ms"}
    if isinstance(d, list):
        return [without_timing(x) for x in d]
    return d
