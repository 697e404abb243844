r"""Blends: a rolling-ball fillet where two parts of a fitting meet, added to the union as collars.

For every pair of parts with a blend radius :math:`R > 0` whose tubes meet, each crease loop
becomes a closed *collar* solid carrying the fillet (:mod:`.collar`, which describes its
construction). This module takes a fitting's parts to those collars: each part's rings as an
:class:`~tubejoin.geometry.fillet.Axis` (:func:`part_axis`, a bore's :func:`layout_axis`), the
radius of each pair (:func:`pair_radius`), its tolerance (:func:`part_tolerance`), which tube the
ball rolls round, and the refusal.

The fitting is the union of the parts and the collars (one manifold3d boolean, as for the parts);
a hollow fitting's bores get collars of their own, with a ball of radius :math:`R + w`
(:func:`crease_collars`), subtracted with the bores.
What is left of a collar is its fillet band and the thin strips of its skirts between the contact
curves and the tubes' facets: the fillet meets each tube at an angle of at most the skirt's slope
:math:`d/e \approx 0.75` of the ring's angular step plus the facets' own
:math:`\pi/N`.
A pair whose ball cannot roll — a column crossing the crease more than once,
nearly tangent tubes, a closure outside the tubes (a crease tighter than the ball), slices
that fold, a collar reaching a part's end or another collar — is refused with the largest radius
that would fit (:func:`largest_fitting`, bisection on
:func:`~.collar.collar_problem`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from ..errors import SpecError
from ..geometry.fillet import Axis, axis_of_rings, crease_loops, fine_axis
from ..spec import Spec
from ..spec.run import PartsSpec, RunSpec
from .collar import Collar, collars_apart, pair_collars
from .joint import Joint
from .run import Run, run_layout
from .tube import TubeLayout

ROUND = 1e-3
"""How far a blended part's ring vertices may be from one radius, relative to it: a bend's
hermite rows are circles to a few parts in a million, a square's corners 40 % off."""

BISECTION_STEPS = 24
"""Steps of the bisection for the largest radius that fits (:math:`2^{-24}` of the asked one)."""


def _layout(part: Joint | Run) -> TubeLayout:
    if isinstance(part, Joint):
        assert part.layout is not None
        return part.layout.tube
    return run_layout(replace(part.spec, wall=None), part.chain, part.frames)


def part_axis(part: Joint | Run) -> Axis:
    """The rings of a part's solid as an :class:`~tubejoin.geometry.fillet.Axis`."""
    return layout_axis(_layout(part))


def layout_axis(layout: TubeLayout) -> Axis:
    """The rings of a layout's outer surface (a bore's: its inner wall, lengthened)."""
    rows = layout.outer_tube[0]
    if layout.closed:
        return axis_of_rings(rows[:-1], closed=True)
    return axis_of_rings(rows)


def unlengthened(bore: TubeLayout) -> TubeLayout:
    """A fitting's bore without the margin it is lengthened by past its part's ends
    (:meth:`~.tube.TubeLayout.bore`): the inner wall a bore's blend rolls on (its ends are
    measured from the ports, not from past them)."""
    start, end = (bore.bore_margin * lengthened for lengthened in bore.bore_ends)
    return replace(
        bore,
        start_extend=bore.start_extend - start,
        end_extend=bore.end_extend - end,
        bore_margin=0.0,
    )


Surfaces = tuple[Axis, Axis, Axis | None, Axis | None, float]
"""One crease's two tubes ``A, B``, their bores (``None`` unless both parts are hollow), and the
wall: the bores' crease is blended with :math:`R + w`."""


def crease_collars(
    surfaces: Surfaces, radius: float, names: tuple[str, str], tolerance: float | None = None
) -> tuple[list[Collar], list[Collar]] | str:
    r"""The collars of one crease, outside and in the bore, or why the ball cannot roll.

    The bore's ball has radius :math:`R + w`: its centres are those of the outer ball
    (:math:`(r - w) + (R + w) = r + R`), so the bore's fillet is the outer one offset inward by
    :math:`w`, and the wall stays :math:`w` thick through the junction (for parts of one wall;
    with two walls, :math:`w` is the thinner).
    """
    a, b, bore_a, bore_b, wall = surfaces
    outer = pair_collars(a, b, radius, names, tolerance)
    if isinstance(outer, str):
        return outer
    if bore_a is None or bore_b is None:
        return outer, []
    inner = pair_collars(bore_a, bore_b, radius + wall, names, tolerance)
    if isinstance(inner, str):
        return f"in the bore, with a ball of radius {radius + wall:g}: {inner}"
    return outer, inner


def largest_fitting(
    surfaces: Surfaces, radius: float, names: tuple[str, str], tolerance: float | None = None
) -> float:
    """The largest radius below ``radius`` for which :func:`crease_collars` succeeds
    (bisection; 0 when none is found)."""
    low, high = 0.0, radius
    for _ in range(BISECTION_STEPS):
        middle = 0.5 * (low + high)
        if isinstance(crease_collars(surfaces, middle, names, tolerance), str):
            high = middle
        else:
            low = middle
    return low


def pair_radius(spec: PartsSpec, first: int, second: int) -> tuple[float, str]:
    """The blend radius of the crease between parts ``first`` and ``second``, and the field
    that sets it: a part's own ``blend`` (the smaller of the two when both give one), else the
    fitting's."""
    own = [
        (spec.part_blends[index], f"parts[{index}].blend")
        for index in (first, second)
        if index < len(spec.part_blends) and spec.part_blends[index] is not None
    ]
    if own:
        value, field = min(own)
        return float(value), field
    return float(spec.blend), "blend"


def part_tolerance(spec: Spec | RunSpec) -> float | None:
    """The smallest tolerance a part's spec asks for anywhere (a run's steps or ports may give
    their own), or ``None``."""
    given = spec.tolerances() if isinstance(spec, RunSpec) else (spec.tolerance,)
    asked = [value for value in given if value is not None]
    return min(asked) if asked else None


def _unround(part: Joint | Run, axis: Axis) -> str | None:
    """Why a part cannot be blended (not a circle of one radius all along), or ``None``."""
    points = np.stack(_layout(part).outer_tube[0])
    spread = np.ptp(np.linalg.norm(points - points.mean(axis=1, keepdims=True), axis=2))
    if spread > ROUND * axis.radii.max():
        return f"part {part.name!r} is not a tube of one circular section"
    return None


def fitting_collars(
    spec: PartsSpec,
    parts: tuple[Joint | Run, ...],
    bores: Sequence[TubeLayout | None] = (),
    walls: Sequence[float | None] = (),
) -> tuple[list[Collar], list[Collar]]:
    """Every collar of a blended fitting: outside, and in the bores of hollow parts.

    Parameters
    ----------
    spec : PartsSpec
    parts : tuple of Joint or Run
        The parts' solids.
    bores, walls : sequence, optional
        Per part, its bore's layout and its wall (``None`` for a solid part).

    Raises
    ------
    SpecError
        For a pair whose ball cannot roll, naming the parts and the largest radius that fits.
    """
    axes = [part_axis(part) for part in parts]
    bore_axes = [None if bore is None else layout_axis(unlengthened(bore)) for bore in bores]
    bore_axes += [None] * (len(parts) - len(bore_axes))
    outside: list[Collar] = []
    inside: list[Collar] = []
    for first in range(len(parts)):
        for second in range(first + 1, len(parts)):
            radius, field = pair_radius(spec, first, second)
            if radius <= 0:
                continue
            names = (parts[first].name, parts[second].name)
            for index in (first, second):
                if (problem := _unround(parts[index], axes[index])) is not None:
                    raise SpecError(field, f"can only blend round tubes: {problem}", spec.source)
            given = [walls[k] for k in (first, second) if walls and walls[k]]
            wall = float(min(given)) if len(given) == 2 else 0.0
            asked = [t for k in (first, second) if (t := part_tolerance(spec.parts[k]))]
            tolerance = min(asked) if asked else None

            def surfaces(outer: int, inner: int, wall: float = wall) -> Surfaces:
                return (axes[outer], axes[inner], bore_axes[outer], bore_axes[inner], wall)

            order = sorted((first, second), key=lambda k: -float(axes[k].radii.mean()))
            reasons = []
            for outer, inner in [(order[0], order[1]), (order[1], order[0])]:
                if axes[inner].closed:
                    continue
                pair = (parts[outer].name, parts[inner].name)
                found = crease_collars(surfaces(outer, inner), radius, pair, tolerance)
                if not isinstance(found, str):
                    break
                reasons.append(found)
            else:
                found = reasons[0] if reasons else "the ball rolls round no open part"
            if not isinstance(found, str):
                outside.extend(found[0])
                inside.extend(found[1])
                continue
            outer, inner = order
            if not crease_loops(axes[outer], fine_axis(axes[inner], 0.0), 1e-9 * radius):
                continue  # the parts do not meet: no crease
            best = largest_fitting(surfaces(outer, inner), radius, names, tolerance)
            fits = f"the largest blend that fits is {best:.4g}" if best > 0 else "no blend fits"
            raise SpecError(
                field,
                f"parts {names[0]!r} and {names[1]!r}: a ball of radius {radius:g} cannot roll "
                f"along their crease ({found}); {fits}",
                spec.source,
            )
    if not (collars_apart(outside) and collars_apart(inside)):
        raise SpecError("blend", "two blends would overlap; make them smaller", spec.source)
    return outside, inside
