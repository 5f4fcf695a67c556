"""elastocap: equilibrium shapes of liquid drops on pre-stretched, clamped,
nonlinear elastic membranes, by finite-element minimization of the free
energy (with a shooting cross-check).

    >>> import elastocap
    >>> r = elastocap.solve({"kind": "sessile", "drop": {"volume": 0.05},
    ...                      "membrane": {"pretension": 1.5}})
    >>> r.status, round(r.theta_d_deg, 3)

Every quantity is nondimensional: lengths by the clamp radius r0,
tensions and surface energies by the liquid-air tension, angles in
degrees. See docs/python.md.
"""

from typing import Any, Dict, Mapping, Optional, Sequence, Union

import numpy as _np

from ._errors import (
    ElastocapError,
    InferError,
    NoEquilibrium,
    NotConverged,
    SceneError,
    SettingsError,
    SolveError,
    UnphysicalScene,
)
from ._native import (
    Errors,
    Result,
    Scene,
    Settings,
    Solver,
    Verification,
    __version__,
    shoot,
    solve,
    verify,
    infer,
)
from . import _cluster, _native
from ._table import Sweep, Table

# the report's numeric columns of a sweep, and the quantities with error estimates
_REPORT_COLUMNS = (
    "volume", "pretension", "theta_d_deg", "theta_wm_deg", "theta_dm_deg", "t_wm", "t_dm",
    "t_m", "contact_radius", "contact_reference", "apex_height", "apex_curvature",
    "pressure", "energy", "stretch_s_wet", "stretch_s_dry", "stretch_jump",
    "force_balance_residual", "tm_variation", "pretension_residual",
)
_QUANTITIES = (
    "theta_d_deg", "theta_wm_deg", "theta_dm_deg", "t_wm", "t_dm", "t_m", "contact_radius",
    "contact_reference", "apex_height", "apex_curvature", "pressure", "energy",
    "stretch_s_wet", "stretch_s_dry",
)

SceneLike = Union[Scene, Mapping[str, Any], str, Any, None]


def sweep(
    scene: SceneLike,
    vary: Mapping[str, Union[str, Sequence[float]]],
    *,
    log: bool = False,
    through_folds: bool = False,
    elements: Optional[int] = None,
    threads: Optional[int] = None,
    client: Any = None,
    shards: Optional[int] = None,
) -> Sweep:
    """Follow ``scene`` through the values of one parameter (a path) or two
    (a grid): ``elastocap sweep``, the same rows.

    ``vary`` maps dotted fields ("drop.volume", "membrane.pretension",
    "surface.gamma_sv", "surface.gamma_sl", "surface.young_angle_deg",
    "gravity.omega2") to their values in path order: a 1-D sequence of
    numbers, or the CLI's "START:END:COUNT[:log]" (the same values as
    ``--vary``). The first entry is the path: each point is warm-started
    from the one before on one mesh layout (natural continuation, a fold
    located by pseudo-arclength; with ``through_folds`` the branch is
    followed around it, the far side unstable). A second entry makes a
    grid: one path per value of it (a "line"), the lines on ``threads``
    worker threads (default: the cores) without the GIL. ``log`` steps the
    path in ln(value). A converged point equals a cold solve of its scene
    to the Newton tolerance.

    Returns a ``Sweep``: one row per point with the columns of the CLI's
    sweep.csv (plus ``message``) as numpy arrays, ``results`` (a
    ``Result`` per converged row, with its profile), ``folds``, ``lines``
    (per-line summaries) and ``to_pandas()``.

    ``client``: a ``dask.distributed.Client`` to spread a grid's lines over
    (a LocalCluster, a SLURMCluster, ...), in ``shards`` tasks (default two
    per worker) that interleave the lines as ``sweep --shard K/N`` does,
    each line its own warm-started path: the merged result is the serial
    call's, point for point (docs/cluster.md). A 1-D sweep is not split."""
    if not isinstance(vary, Mapping):
        raise TypeError("vary must be a dict {field: values}, e.g. {'drop.volume': [0.01, 0.02]}")
    pairs = []
    for name, values in vary.items():
        if isinstance(values, str):
            pairs.append((str(name), values))
            continue
        arr = _np.asarray(values, dtype=float)
        if arr.ndim != 1:
            raise TypeError(f"vary[{name!r}] must be a 1-D sequence of numbers or 'START:END:COUNT'")
        pairs.append((str(name), arr.tolist()))
    s = Scene(scene) if not isinstance(scene, Scene) else scene
    if elements is not None:
        s = s.replace(elements=elements)
    if client is not None:
        rows, results, folds, lines, _ = _cluster.sweep_on_client(
            client, s, pairs, log, through_folds, shards)
    elif shards is not None:
        raise ValueError("shards needs a client (the shards are tasks of a Dask cluster)")
    else:
        rows, results, folds, lines = _native._sweep(s, pairs, log, through_folds, threads)
    names = [p for p, _ in pairs]
    floats = names + list(_REPORT_COLUMNS) + ["kkt_residual", "solve_ms"] + [
        f"err_{q}" for q in _QUANTITIES
    ]
    return Sweep(rows, results, folds, lines, names, floats)


def family(scene: SceneLike, start: float, end: float, count: int) -> Table:
    """The force-only family of §4 (``elastocap family``): the FE with the
    contact line's reference radius A frozen at ``count`` values from
    ``start`` to ``end`` (0.001 <= start < end <= 0.999, 2 <= count <=
    1000), each member beside the shooting member of the same A. The
    energy is lowest where the stretch jump vanishes (5.12). Rows are the
    CLI's JSON; a member that did not converge has None/NaN numbers and
    its status."""
    rows = _native._family(scene, start, end, count)
    floats = [
        "contact_reference", "volume", "theta_d_deg", "stretch_jump", "stretch_jump_signed",
        "energy", "force_balance_residual", "shooting_contact_reference",
        "shooting_theta_d_deg", "shooting_energy", "shooting_stretch_jump",
    ]
    return Table(rows, floats)


__all__ = [
    "ElastocapError",
    "Errors",
    "InferError",
    "NoEquilibrium",
    "NotConverged",
    "Result",
    "Scene",
    "SceneError",
    "Settings",
    "SettingsError",
    "SolveError",
    "Solver",
    "Sweep",
    "Table",
    "UnphysicalScene",
    "Verification",
    "__version__",
    "family",
    "infer",
    "shoot",
    "solve",
    "sweep",
    "verify",
]
