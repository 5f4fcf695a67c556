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

import os
from typing import Any, Dict, Mapping, Optional, Sequence, Union

import numpy as _np

from ._errors import (
    ElastocapError,
    ImageError,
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

# the float columns of a sweep: the report's, the KKT residual, the timing and
# the error estimates (the Rust `Quantity`'s names)
_SWEEP_FLOATS = tuple(_native._SWEEP_FLOATS)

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
    floats = names + list(_SWEEP_FLOATS)
    return Sweep(rows, results, folds, lines, names, floats)


class FitImageResult(dict):
    """One frame's fit: the CLI's ``fit-image --json`` object (a dict:
    ``status``, ``surface_tension_mn_m``, ``volume_ul``, ...), and
    ``outline()``, the fitted profile in frame px."""

    def __init__(self, row, outline):
        super().__init__(row)
        self._outline = outline

    def outline(self):
        """The fitted profile as an (n, 2) array of (x, y) frame px (y down,
        pixel centres at whole numbers), from one contact (or the needle
        tip) over the apex to the other, every px of arclength; None when
        the frame has no fit."""
        return None if self._outline is None else self._outline.copy()

    def __reduce__(self):
        return (FitImageResult, (dict(self), self._outline))


def _grey(a, name):
    """An image array as 2-D float32 grey levels in [0, 1] (colour reduced
    to luma with the Rec. 709 weights, as files are; alpha ignored)."""
    a = _np.asarray(a)
    colour = a.ndim == 3 and a.shape[2] in (3, 4)
    if a.ndim != 2 and not colour:
        raise ImageError(
            f"{name}: an image array must be 2-D (grey) or (h, w, 3|4) (colour); got shape {a.shape}",
            image=name,
        )
    f32 = _np.float32
    # as files are decoded (f32 arithmetic in the same order), so that an
    # integer array gives the same bits as the same image read from a file
    if a.dtype == _np.uint8:
        scale = f32(1.0) / f32(255.0)
    elif a.dtype == _np.uint16:
        scale = f32(1.0) / f32(65535.0)
    elif a.dtype == _np.bool_:
        scale = f32(1.0)
    elif a.dtype.kind == "f":
        scale = None
        if not _np.isfinite(a).all():
            raise ImageError(f"{name}: the array holds NaN or infinite values", image=name)
        if a.size and (a.min() < 0.0 or a.max() > 1.0):
            raise ImageError(
                f"{name}: a float image must hold grey levels in [0, 1] (got {a.min():g} to "
                f"{a.max():g}); scale it, or give uint8 / uint16",
                image=name,
            )
    else:
        raise ImageError(
            f"{name}: image arrays of dtype {a.dtype} are not supported; give uint8, uint16 "
            "or float grey levels in [0, 1]",
            image=name,
        )
    v = a.astype(f32)
    if colour:
        v = f32(0.2126) * v[..., 0] + f32(0.7152) * v[..., 1] + f32(0.0722) * v[..., 2]
    g = v if scale is None else v * scale
    return _np.ascontiguousarray(g, dtype=_np.float32)


def _is_frame(x):
    return isinstance(x, (str, os.PathLike)) or (
        isinstance(x, _np.ndarray) and (x.ndim == 2 or (x.ndim == 3 and x.shape[2] in (3, 4)))
    )


def fit_image(
    images,
    *,
    needle_diameter_mm: Optional[float] = None,
    px_per_mm: Optional[float] = None,
    density: Optional[float] = None,
    outer_density: float = 1.2,
    gravity: float = 9.80665,
    roi: Optional[Union[str, Sequence[int]]] = None,
    interval_s: Optional[float] = None,
    scene=None,
    measured=None,
    threads: Optional[int] = None,
):
    """Fit side-view photographs of drops as ``elastocap fit-image`` does:
    a pendant drop from a needle (surface tension, volume, area, Bond and
    Worthington numbers) or a sessile drop on a plane (contact angle,
    contact radius, volume, and the surface tension where gravity shapes
    it), every estimate with its standard error.

    The membrane form (``scene`` and ``measured``, paths, with
    ``px_per_mm``; the CLI's ``--scene``/``--measured``): a drop on or
    under a clamped membrane, the measured file's ``[free]`` parameters of
    the scene (with ``[units]``) fitted to the photograph; the row's
    ``parameters`` hold each with its SI value and standard error, and
    ``outline()`` is the drop's fitted outline.

    ``images``: a path, a numpy array (2-D grey, or (h, w, 3|4) colour;
    uint8, uint16, or float grey levels in [0, 1]), or a list of them
    (fitted in order, each frame warm-started from the last and polished,
    so every row equals that frame's cold fit; a folder is not expanded
    here: pass its files). Densities in kg/m^3, gravity in m/s^2; the
    scale from the needle's walls (``needle_diameter_mm``, its outer
    diameter) or ``px_per_mm``; ``roi`` "x,y,w,h" or (x, y, w, h).
    ``threads``: frames fitted at once without the GIL (default: the
    cores; the rows are the same for any count).

    Returns a ``FitImageResult`` (a dict equal to the CLI's ``--json``
    object, plus ``outline()``) for one image, a list of them for a list.
    A single image that cannot be read raises ``ImageError``; in a list it
    is a row with ``status`` "failed". A drop the image cannot measure is
    ``status`` "refused" with the reason in ``message``. Bad settings
    raise ``SettingsError``."""
    single = _is_frame(images)
    if single:
        items = [images]
    elif isinstance(images, _np.ndarray) and images.ndim == 3:
        items = list(images)
    else:
        try:
            items = list(images)
        except TypeError:
            raise TypeError(
                "images must be a path, a numpy array or a list of them"
            ) from None
    frames = []
    for k, x in enumerate(items):
        if isinstance(x, (str, os.PathLike)):
            frames.append(os.fspath(x))
        elif isinstance(x, _np.ndarray) or hasattr(x, "__array__"):
            name = f"array[{k}]" if not single else "array"
            frames.append((name, _grey(x, name)))
        else:
            raise TypeError(f"images[{k}]: a path or a numpy array, not {type(x).__name__}")
    if roi is not None and not isinstance(roi, str):
        roi = ",".join(str(int(v)) for v in roi)
    rows = _native._fit_image(
        frames,
        needle_diameter_mm=needle_diameter_mm,
        px_per_mm=px_per_mm,
        density=density,
        outer_density=outer_density,
        gravity=gravity,
        roi=roi,
        interval_s=interval_s,
        scene=None if scene is None else os.fspath(scene),
        measured=None if measured is None else os.fspath(measured),
        threads=threads,
    )
    out = [FitImageResult(r, o) for r, o in rows]
    if single:
        r = out[0]
        if r["status"] == "failed" and "the profile fit failed" not in (r["message"] or ""):
            raise ImageError(r["message"], image=r["image"])
        return r
    return out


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
    "FitImageResult",
    "ImageError",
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
    "fit_image",
    "infer",
    "shoot",
    "solve",
    "sweep",
    "verify",
]
