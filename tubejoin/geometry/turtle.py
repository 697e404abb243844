r"""A 3-D turtle: straight lengths, bends and reducers to port centres and tangents.

The turtle has a position :math:`p`, a unit travel direction :math:`t`, a unit *bend normal*
:math:`n \perp t` (toward the centre of curvature of the last bend) and a tube radius :math:`r`.

``straight`` :math:`\ell`
    :math:`p \leftarrow p + \ell\, t`.
``bend`` :math:`\theta, R` (``toward`` :math:`w` or ``roll`` :math:`\psi`)
    :math:`n` is :math:`w` projected perpendicular to :math:`t`, or the previous :math:`n` turned
    by :math:`\psi` counter-clockwise about :math:`t`. The centre line follows the circle of
    radius :math:`R` about :math:`p + R\,n`
    (:func:`~tubejoin.geometry.path.bend_points`), in :math:`\lceil \theta / 90° \rceil` equal
    pieces so each is one ``arc`` segment; afterwards :math:`t \leftarrow \cos\theta\, t +
    \sin\theta\, n` and :math:`n \leftarrow \cos\theta\, n - \sin\theta\, t`.
``reduce`` :math:`\ell, r'` (or a profile)
    :math:`p \leftarrow p + \ell\, t`, :math:`r \leftarrow r'` (a profile's size
    :math:`P / 2\pi`).

The steps are few; the turtle walks them in order (each step starts where the previous one
ended), vectorised within a bend. A step is a plain :class:`TurtleStep` record, or anything that
gives one (:class:`Steppable`: the spec's step value objects do), so this module knows nothing of
specs; a step it cannot take raises :class:`TurtleError`, which the spec names as a field.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike

from ..typed import FloatArray
from .frames import project_to_plane, rotate_about
from .hermite import normalize
from .path import bend_points, split_count


@dataclass(frozen=True)
class TurtlePath:
    """Ports laid out by the turtle.

    Attributes
    ----------
    centers, tangents : (n, 3) float
        Port centres and unit travel directions, the start ring first.
    radii : (n,) float
    kinds : tuple of str
        Per segment (``n − 1``): ``"straight"``, ``"bend"`` or ``"reduce"``.
    steps : tuple of int
        Per segment, the index of the step it comes from (a bend past 90° gives several).
    outlines : tuple
        Per ring, the profile a ``reduce`` changed to (``None`` while the section is the start
        circle or a ``reduce`` circle of ``radii``).
    """

    centers: FloatArray
    tangents: FloatArray
    radii: FloatArray
    kinds: tuple[str, ...]
    steps: tuple[int, ...]
    outlines: tuple[object, ...] = ()


class TurtleError(ValueError):
    """A step the turtle cannot take.

    Attributes
    ----------
    step : int
        Index of the step in the sequence walked.
    kind : str
        Its :attr:`TurtleStep.kind`.
    field : str
        The step's attribute at fault, e.g. ``"toward"``.
    message : str
        One line: what is wrong, with the value found.
    """

    def __init__(self, step: int, kind: str, field: str, message: str) -> None:
        self.step, self.kind, self.field, self.message = step, kind, field, message
        super().__init__(f"step {step} ({kind}) {field}: {message}")


@dataclass(frozen=True)
class TurtleStep:
    r"""One step of the turtle, as plain values.

    Attributes
    ----------
    kind : str
        ``"straight"``, ``"bend"`` or ``"reduce"``.
    length : float
        Of a ``straight`` or a ``reduce``.
    angle : float
        Degrees a ``bend`` turns, ``0 < angle < 360``.
    bend_radius : float
        Of a ``bend``'s centre line.
    toward : (3,) float or None
        A ``bend``'s direction toward its centre of curvature; ``None`` to turn the previous
        bend's plane by ``roll``.
    roll : float or None
        Degrees counter-clockwise about the travel direction (``None``: 0).
    size : float
        The tube radius after a ``reduce`` (a profile's :math:`P / 2\pi`).
    outline : object
        The profile after a ``reduce``; ``None`` for a circle of ``size``.
    """

    kind: str
    length: float = 0.0
    angle: float = 0.0
    bend_radius: float = 0.0
    toward: tuple[float, ...] | None = None
    roll: float | None = None
    size: float = 0.0
    outline: object = None

    def turtle_step(self) -> TurtleStep:
        """The record itself (a record is :class:`Steppable`)."""
        return self


class Steppable(Protocol):
    """Anything that gives the :class:`TurtleStep` it stands for."""

    def turtle_step(self) -> TurtleStep: ...


def walk(
    start_center: ArrayLike,
    start_direction: ArrayLike,
    start_radius: float,
    steps: Sequence[Steppable],
) -> TurtlePath:
    """Walk the turtle through ``steps``.

    Parameters
    ----------
    start_center, start_direction : (3,) float
    start_radius : float
    steps : sequence of Steppable
        :class:`TurtleStep` records, or values that give them.

    Returns
    -------
    TurtlePath

    Raises
    ------
    TurtleError
        For a bend's ``toward`` parallel to the travel direction, or a first bend without one.
    """
    position = np.asarray(start_center, dtype=np.float64)
    travel = normalize(start_direction)
    normal: FloatArray | None = None
    radius = float(start_radius)
    outline: object = None
    centers, tangents, radii = [position], [travel], [radius]
    outlines: list[object] = [None]
    kinds: list[str] = []
    origins: list[int] = []
    for index, given in enumerate(steps):
        step = given.turtle_step()
        if step.kind != "bend":
            position = position + step.length * travel
            if step.kind == "reduce":
                radius, outline = step.size, step.outline
            centers.append(position)
            tangents.append(travel)
            radii.append(radius)
            outlines.append(outline)
            kinds.append(step.kind)
            origins.append(index)
            continue
        if step.toward is not None:
            normal = project_to_plane(step.toward, travel)
            if np.linalg.norm(normal) < 1e-9:
                raise TurtleError(
                    index,
                    step.kind,
                    "toward",
                    f"is parallel to the travel direction {np.round(travel, 9).tolist()}; "
                    "it must point toward the bend's centre",
                )
        elif normal is None:
            raise TurtleError(
                index,
                step.kind,
                "toward",
                "is required for the first bend (roll turns a previous bend's plane)",
            )
        else:
            normal = rotate_about(normal, travel, math.radians(step.roll or 0.0))
        theta = math.radians(step.angle)
        pieces = split_count(theta)
        angles = theta * np.arange(1, pieces + 1) / pieces
        points, directions = bend_points(position, travel, normal, step.bend_radius, angles)
        centers.extend(points)
        tangents.extend(directions)
        radii.extend([radius] * pieces)
        outlines.extend([outline] * pieces)
        kinds.extend(["bend"] * pieces)
        origins.extend([index] * pieces)
        position = points[-1]
        travel, normal = (
            normalize(directions[-1]),
            normalize(math.cos(theta) * normal - math.sin(theta) * travel),
        )
    return TurtlePath(
        np.array(centers),
        normalize(np.array(tangents)),
        np.array(radii),
        tuple(kinds),
        tuple(origins),
        tuple(outlines),
    )
