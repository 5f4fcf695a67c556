"""The exceptions of elastocap. The native module raises them with their
attributes set; every one pickles (message in ``args``, attributes in
``__dict__``)."""

from typing import Any, Optional


class ElastocapError(Exception):
    """Base class of every elastocap error."""

    def __init__(self, message: str, **attributes: Any) -> None:
        super().__init__(message)
        for name, value in attributes.items():
            setattr(self, name, value)


class SceneError(ElastocapError, ValueError):
    """A scene refused by validation: the CLI's one-line message (exit 2).

    ``field`` is the dotted field ("drop.volume"), ``value`` the value
    given, ``allowed`` what is allowed, ``kind`` the refusal's type
    ("out_of_range", "unknown_field", ...)."""

    field: Optional[str] = None
    value: Any = None
    allowed: Optional[str] = None
    kind: Optional[str] = None


class SettingsError(ElastocapError, ValueError):
    """A solver setting or a solve argument out of its range."""

    field: Optional[str] = None
    value: Any = None
    allowed: Optional[str] = None


class NoEquilibrium(ElastocapError):
    """No equilibrium exists; ``reason`` names the physical reason.

    ``reason`` is one of "fold", "reaches_clamp", "neumann_open",
    "compression", "complete_wetting"; ``details`` is the typed reason as
    the CLI's JSON writes it, and each of its fields is also an attribute:
    fold: ``parameter``, ``limit`` (V_max for the volume), ``requested``,
    ``mechanism``; reaches_clamp: ``parameter``, ``reached``,
    ``requested``, ``contact_radius``; neumann_open: ``t_wm``, ``t_dm``;
    compression: ``pretension``, ``gamma_sv``; complete_wetting:
    ``gamma_sv``, ``gamma_sl``. ``method`` is "fe" or "shooting";
    ``result`` the FE report of the attempt (None for shooting and for a
    refused scene)."""

    reason: Optional[str] = None
    details: Optional[dict] = None
    method: Optional[str] = None
    result: Any = None
    parameter: Optional[str] = None
    limit: Optional[float] = None
    requested: Optional[float] = None
    mechanism: Optional[str] = None
    reached: Optional[float] = None
    contact_radius: Optional[float] = None
    t_wm: Optional[float] = None
    t_dm: Optional[float] = None
    pretension: Optional[float] = None
    gamma_sv: Optional[float] = None
    gamma_sl: Optional[float] = None


class UnphysicalScene(SceneError, NoEquilibrium):
    """A scene refused for physics, not a typo (compression, complete
    wetting): a ``SceneError`` like the CLI's, and a ``NoEquilibrium``
    with the reason."""


class NotConverged(ElastocapError, RuntimeError):
    """A solve that ended without an equilibrium and without a physical
    reason: a spent budget ("maximum iterations reached", "wall-clock
    limit reached"), "line search failed", "continuation stalled", or
    "acceptance checks failed" (then ``checks_failed`` lists them).
    ``result`` is the report of the attempt (None for shooting)."""

    status: Optional[str] = None
    result: Any = None
    checks_failed: Optional[list] = None


class SolveError(ElastocapError, RuntimeError):
    """A solve that could not start or ended in a state that cannot be
    reported (linear algebra, non-finite values, an internal error)."""

    status: Optional[str] = None


class InferError(ElastocapError, ValueError):
    """An inverse fit that cannot start: a bad measured file (``path``),
    free parameters that do not fit the scene, or an experiment whose
    overrides make an invalid scene. A fit that runs but does not converge
    (or finds the data unidentifiable) is not an error: its report's
    ``status`` and ``message`` say why."""

    path: Optional[str] = None


class ImageError(ElastocapError, ValueError):
    """A photograph that cannot be fitted as given: a missing, unreadable,
    corrupt or empty file, an array of the wrong shape or values, a frame
    with no drop or no needle in it. ``image`` names it. (In a list of
    frames a bad frame is a row with ``status`` "failed" and its reason,
    as in the CLI's batch; a drop too small or too round to determine the
    surface tension is a row with ``status`` "refused".)"""

    image: Optional[str] = None
