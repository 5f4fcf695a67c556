"""docs/python.md's code blocks run as written (in a scratch folder)."""

import re

from conftest import REPO

DOC = REPO / "docs" / "python.md"


def blocks():
    return re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)


def test_the_worked_example_runs(tmp_path, monkeypatch, capsys):
    code = blocks()
    assert code, "docs/python.md has no python block"
    monkeypatch.chdir(tmp_path)
    namespace = {}
    for block in code:
        exec(compile(block, str(DOC), "exec"), namespace)
    out = capsys.readouterr().out
    assert "theta_d" in out
    # the sweep of the example converged at every volume
    assert namespace["sw"].converged.all()
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return
    assert (tmp_path / "volume_sweep.png").stat().st_size > 0
