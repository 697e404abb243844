"""Printability of a built mesh (:mod:`tubejoin.checks.printability`) in its spec's terms: which
way it stands, which builds report it and the thinnest wall they accept.

A mesh stands on its start face: a joint's (or a fitting's first joint's) start ring with
``direction`` upward, a run's first port with its tangent upward. Builds report printability
when their spec has a ``fit`` or a ``min_wall``, or when asked for a ``min_wall``.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from ..checks import CheckReport, as_stored
from ..checks.printability import Printability, printability
from ..spec import Spec
from ..spec.fit import MM_PER_UNIT

MIN_WALL_MM = 0.8
"""Default thinnest printable wall, in millimetres: two lines of a 0.4 mm nozzle."""


def _joints(spec: Any) -> list[Spec]:
    parts = getattr(spec, "parts", None)
    if parts is None:
        return [spec] if isinstance(spec, Spec) else []
    return [part for part in parts if isinstance(part, Spec)]


def standing(spec: Any) -> tuple[np.ndarray, np.ndarray]:
    """``(3,)`` the centre of the start face's ring and ``(3,)`` the upward direction of a mesh
    standing on its start face."""
    parts = getattr(spec, "parts", None)
    first = spec if parts is None else parts[0]
    start = getattr(first, "start", None)
    if start is not None:
        return np.asarray(start.center, float), np.asarray(start.direction, float)
    port = first.ports[0]  # a run given by a path
    return np.asarray(port.center, float), np.asarray(port.tangent, float)


def standing_up(spec: Any) -> np.ndarray:
    """``(3,)`` the upward direction of a mesh standing on its start face."""
    return standing(spec)[1]


def fitted(spec: Any) -> bool:
    """Whether any end of the spec's joints has a ``fit``."""
    return any(end.fit is not None for joint in _joints(spec) for end in (joint.start, joint.end))


def min_wall(spec: Any, given: float | None = None) -> float | None:
    """The thinnest wall accepted: ``given`` (``--min-wall``), else the spec's ``min_wall`` (a
    fitting's largest), else :data:`MIN_WALL_MM` in the spec's units when the spec is fitted;
    ``None``: printability is not reported."""
    if given is not None:
        return given
    walls = [joint.min_wall for joint in _joints(spec) if joint.min_wall is not None]
    if walls:
        return max(walls)
    if fitted(spec):
        return MIN_WALL_MM / MM_PER_UNIT[spec.units]
    return None


def measure(built: Any) -> Printability:
    """The printability of a built mesh as stored (float32), standing on its start face."""
    return printability(as_stored(built.vertices), built.faces, standing_up(built.spec))


def judged(
    built: Any, report: CheckReport, given: float | None = None, *, strict: bool = False
) -> tuple[dict[str, Any], CheckReport, str | None]:
    """A built mesh's printability against the thinnest wall accepted (:func:`min_wall`), as
    ``build`` and each joint of a batch report it.

    Parameters
    ----------
    built : Joint, Run or Assembly
        The built mesh; its ``spec`` gives the stance, units and ``min_wall``.
    report : CheckReport
        Its check; a failed one is passed through unmeasured.
    given : float or None
        ``--min-wall``, in spec units.
    strict : bool
        A wall thinner than accepted fails the check instead of being a warning.

    Returns
    -------
    counts : dict
        ``{"printability": {thinnest_wall, wall_at, overhang, overhang_at, min_wall}}``; empty
        when printability is not reported or the check failed.
    report : CheckReport
        ``report``, with the thin wall among its failures when ``strict``.
    warning : str or None
        ``thinnest wall … is under min_wall …`` when the wall is thinner than accepted and not
        ``strict``; else ``None``.
    """
    spec = built.spec
    floor = min_wall(spec, given)
    if floor is None or not report.passed:
        return {}, report, None
    measured = measure(built)
    counts = {"printability": {**measured.to_dict(), "min_wall": floor}}
    wall = measured.thinnest_wall
    if wall is None or wall >= floor:
        return counts, report, None
    where = ", ".join(f"{x:.4g}" for x in measured.wall_at)
    message = (
        f"thinnest wall {wall:.3g} {spec.units} at [{where}] is under min_wall "
        f"{floor:g} {spec.units}"
    )
    if strict:
        return counts, replace(report, failures=[*report.failures, message]), None
    return counts, report, message
