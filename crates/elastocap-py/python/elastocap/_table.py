"""Tables of rows (sweeps, families) as numpy columns, with ``to_pandas()``
when pandas is installed (it is not required)."""

from typing import Any, Dict, Iterable, List, Sequence

import numpy as np


def _column(values: Sequence[Any], floats: bool) -> np.ndarray:
    if floats:
        return np.array([np.nan if v is None else float(v) for v in values], dtype=np.float64)
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return np.array([bool(v) for v in values], dtype=bool)
    if present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        if len(present) == len(values) and all(isinstance(v, int) for v in values):
            return np.array(values, dtype=np.int64)
        return np.array([np.nan if v is None else float(v) for v in values], dtype=np.float64)
    out = np.empty(len(values), dtype=object)
    out[:] = list(values)
    return out


class Table:
    """Rows as numpy columns: ``t["theta_d_deg"]`` is a float64 array.

    Numbers are float64 (NaN where a row has no value), whole numbers that
    every row has are int64, flags bool (False where a row has none),
    words object arrays (None where a row has none). ``rows`` keeps the
    rows as dicts, ``to_pandas()`` makes a DataFrame."""

    def __init__(self, rows: List[Dict[str, Any]], floats: Iterable[str] = ()) -> None:
        self.rows = rows
        names: List[str] = []
        for r in rows:
            for k in r:
                if k not in names:
                    names.append(k)
        floats = set(floats)
        self.columns: Dict[str, np.ndarray] = {
            k: _column([r.get(k) for r in rows], k in floats) for k in names
        }

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def __contains__(self, name: object) -> bool:
        return name in self.columns

    def __len__(self) -> int:
        return len(self.rows)

    def __iter__(self):
        return iter(self.columns)

    def keys(self) -> List[str]:
        return list(self.columns)

    def to_dict(self) -> List[Dict[str, Any]]:
        """The rows as plain dicts (for a family: the CLI's JSON)."""
        return [dict(r) for r in self.rows]

    def to_pandas(self) -> Any:
        """A pandas DataFrame of the columns (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame(self.columns)

    def __repr__(self) -> str:
        return f"<{type(self).__name__}: {len(self)} rows, columns {', '.join(self.columns)}>"


class Sweep(Table):
    """A sweep: one row per point, lines in order, each line in path order
    (the rows of ``elastocap sweep --json``, plus ``message``).

    ``results[i]`` is the ``Result`` of row i (None unless it converged);
    ``folds`` lists the folds met (line, outer_value, value, stability
    either side); ``lines`` one summary per line (points, converged,
    symbolic_analyses: 1 when the line kept one mesh layout, follows,
    wall_ms, notes); ``parameters`` the varied fields (the path's first);
    ``notes`` what the lines had to do differently (a path solved point by
    point)."""

    def __init__(
        self,
        rows: List[Dict[str, Any]],
        results: List[Any],
        folds: List[Dict[str, Any]],
        lines: List[Dict[str, Any]],
        parameters: List[str],
        floats: Iterable[str],
    ) -> None:
        super().__init__(rows, floats)
        self.results = results
        self.folds = folds
        self.lines = lines
        self.notes = [n for line in lines for n in line["notes"]]
        self.parameters = parameters

    @property
    def converged(self) -> np.ndarray:
        """Rows that are equilibria."""
        if not self.rows:
            return np.zeros(0, dtype=bool)
        return self.columns["status"] == "converged"


__all__ = ["Table", "Sweep"]
