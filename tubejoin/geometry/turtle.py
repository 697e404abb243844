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
ended), vectorised within a bend.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..errors import SpecError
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


def walk(
    start_center: ArrayLike,
    start_direction: ArrayLike,
    start_radius: float,
    steps: Sequence[object],
    *,
    where: str = "steps",
) -> TurtlePath:
    """Walk the turtle through ``steps`` (:class:`~tubejoin.spec.run.Straight`, ``Bend``,
    ``Reduce``).

    Parameters
    ----------
    start_center, start_direction : (3,) float
    start_radius : float
    steps : sequence of step value objects
    where : str
        Field path of the steps, for errors.

    Returns
    -------
    TurtlePath

    Raises
    ------
    SpecError
        For a ``toward`` parallel to the travel direction.
    """
    from ..spec.run import Bend, Reduce, Straight

    position = np.asarray(start_center, dtype=np.float64)
    travel = normalize(start_direction)
    normal: FloatArray | None = None
    radius = float(start_radius)
    outline: object = None
    centers, tangents, radii = [position], [travel], [radius]
    outlines: list[object] = [None]
    kinds: list[str] = []
    origins: list[int] = []
    for index, step in enumerate(steps):
        if isinstance(step, Straight | Reduce):
            position = position + step.length * travel
            if isinstance(step, Reduce):
                radius, outline = step.size, None if step.circle else step.outline
            centers.append(position)
            tangents.append(travel)
            radii.append(radius)
            outlines.append(outline)
            kinds.append("straight" if isinstance(step, Straight) else "reduce")
            origins.append(index)
            continue
        assert isinstance(step, Bend)
        if step.toward is not None:
            normal = project_to_plane(step.toward, travel)
            if np.linalg.norm(normal) < 1e-9:
                raise SpecError(
                    f"{where}[{index}].bend.toward",
                    f"is parallel to the travel direction {np.round(travel, 9).tolist()}; "
                    "it must point toward the bend's centre",
                )
        else:
            assert normal is not None  # the spec refuses a first bend without toward
            normal = rotate_about(normal, travel, math.radians(step.roll or 0.0))
        theta = math.radians(step.angle)
        pieces = split_count(theta)
        angles = theta * np.arange(1, pieces + 1) / pieces
        points, directions = bend_points(position, travel, normal, step.radius, angles)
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
