"""The construction drawn over a preview: slice splines, end rings, centre curves and tangent
arrows of a joint, a run, a fitting's parts or a bridge, in world coordinates.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..typed import FloatArray

if TYPE_CHECKING:
    from ..mesh.bridge import Bridged, Tube
    from ..mesh.joint import Joint
    from ..mesh.parts import Assembly
    from ..mesh.rings import JointFrame
    from ..mesh.run import Run

MAX_SPLINES = 24
"""At most this many slice splines are drawn by :func:`construction_overlay`."""


@dataclass(frozen=True)
class Overlay:
    """Construction drawn over the shaded mesh, in world coordinates.

    Attributes
    ----------
    curves : sequence of (p, 3) float
        Open polylines coloured by ``curve_values`` (the slice splines).
    curve_values : (len(curves),) float
    loops : sequence of (q, 3) float
        Closed polylines drawn dark (the end rings).
    dashed : sequence of (r, 3) float
        Open polylines drawn dark and dashed (the centre curve).
    arrow_tails, arrow_vectors : (a, 3) float
        Arrows from ``tail`` to ``tail + vector``, coloured by ``arrow_values``.
    arrow_values : (a,) float
    label : str
        The colour bar's label.
    """

    curves: Sequence[FloatArray] = ()
    curve_values: FloatArray = field(default_factory=lambda: np.zeros(0))
    loops: Sequence[FloatArray] = ()
    dashed: Sequence[FloatArray] = ()
    arrow_tails: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    arrow_vectors: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    arrow_values: FloatArray = field(default_factory=lambda: np.zeros(0))
    label: str = ""

    def points(self) -> FloatArray:
        """Every point the overlay draws, ``(k, 3)``, for framing."""
        parts = [*self.curves, *self.loops, *self.dashed]
        parts += [self.arrow_tails, self.arrow_tails + self.arrow_vectors]
        return np.concatenate([np.reshape(p, (-1, 3)) for p in parts])

    def value_range(self) -> tuple[float, float]:
        """Smallest and largest value coloured, ``(0, 1)`` when there is none."""
        values = np.concatenate([self.curve_values, self.arrow_values])
        if values.size == 0:
            return 0.0, 1.0
        low, high = float(values.min()), float(values.max())
        spread = max(high - low, 1e-6 * max(abs(high), 1.0))
        return (low, high) if high > low else (low - spread, high + spread)


def construction_overlay(joint: Joint, *, max_splines: int = MAX_SPLINES) -> Overlay:
    """The construction of ``joint``'s outer surface, from its frame and bias rule.

    Parameters
    ----------
    joint : Joint
    max_splines : int
        At most this many slice splines are drawn, evenly round (:func:`_evenly`: every
        ``k``-th, ``k`` the smallest divisor of the number of slices with ``slices / k <=
        max_splines``, unless that leaves too few).

    Returns
    -------
    Overlay
        The slice splines (coloured by their mean bias :math:`(\\lVert m_0 \\rVert +
        \\lVert m_1 \\rVert)/2`), both end rings, the centre curve (dashed) and, for each drawn
        slice, its end tangents as arrows from :math:`A_k` to :math:`A_k + m_{0,k}/3` and from
        :math:`B_k - m_{1,k}/3` to :math:`B_k` (the Bézier handles of the hermite), coloured by
        their length :math:`\\lVert m \\rVert`.
    """
    spec, frame = joint.spec, joint.frame
    if joint.layout is None:
        from ..mesh.joint import joint_layout

        outer = joint_layout(spec, frame).outer
    else:
        outer = joint.layout.outer
    start, end = outer.ends
    drawn = _evenly(outer.slices, max_splines)
    return slices_overlay(
        start[drawn],
        end[drawn],
        frame,
        rings=[outer.start.vertices, outer.end.vertices],
        samples=max(outer.samples, 48),
        units=spec.units,
    )


def slices_overlay(
    start: FloatArray,
    end: FloatArray,
    frame: JointFrame,
    *,
    rings: Sequence[FloatArray],
    samples: int = 48,
    units: str = "mm",
) -> Overlay:
    """The slice splines from ``start[k]`` to ``end[k]`` under ``frame``'s bias rule, their
    end tangents, the centre curve and ``rings``, as :func:`construction_overlay` describes.

    Parameters
    ----------
    start, end : (k, 3) float
        The drawn slices' end points.
    frame : JointFrame
    rings : sequence of (q, 3) float
        Closed polylines drawn dark.
    samples : int
        Points per drawn spline.
    units : str
        For the colour bar's label.

    Returns
    -------
    Overlay
    """
    from ..mesh.slices import slice_grid

    grid = slice_grid(start, end, frame.start_tangent, frame.end_tangent, frame.bias, samples)
    m0, m1 = frame.bias.tangents(start, end, frame.start_tangent, frame.end_tangent)
    length0, length1 = np.linalg.norm(m0, axis=1), np.linalg.norm(m1, axis=1)
    center, _ = frame.center_curve(96)
    return Overlay(
        curves=list(np.swapaxes(grid, 0, 1)),
        curve_values=(length0 + length1) / 2.0,
        loops=list(rings),
        dashed=[center],
        arrow_tails=np.vstack([start, end - m1 / 3.0]),
        arrow_vectors=np.vstack([m0, m1]) / 3.0,
        arrow_values=np.concatenate([length0, length1]),
        label=f"bias |m| ({units})",
    )


def path_overlay(run: Run) -> Overlay:
    """The construction of a run: each segment's centre curve (dashed), every ring, and each
    ring's travel tangent as an arrow one radius long, coloured by the ring's radius.

    Parameters
    ----------
    run : Run
        A built run.
    """
    from ..mesh.chain_layout import chain_sections

    chain = run.chain
    sections = chain_sections(chain, run.frames, run.spec.segments)
    return Overlay(
        loops=[section.vertices for section in sections],
        dashed=[frame.center_curve(96)[0] for frame in run.frames.segments],
        arrow_tails=chain.centers,
        arrow_vectors=chain.tangents * chain.radii[:, None],
        arrow_values=chain.radii,
        label=f"radius ({run.spec.units})",
    )


def built_overlay(built: Joint | Run | Assembly | Bridged) -> Overlay:
    """:func:`construction_overlay` of a joint, :func:`path_overlay` of a run,
    :func:`parts_overlay` of a fitting's parts and :func:`bridge_overlay` of a bridged mesh (its
    original vertices come first), by the built type (:func:`_overlay_table`).

    Parameters
    ----------
    built : Joint, Run, Assembly or Bridged
        What :func:`tubejoin.build` or :func:`tubejoin.bridge` returned.
    """
    table = _overlay_table()
    for kind in type(built).__mro__:
        if kind in table:
            return table[kind](built)
    raise TypeError(f"no construction overlay for a {type(built).__name__}")


@functools.cache
def _overlay_table() -> dict[type, Callable[[Any], Overlay]]:
    """Built type → its overlay (imported when first drawn: the mesh builders are heavy)."""
    from ..mesh.bridge import Bridged
    from ..mesh.joint import Joint
    from ..mesh.parts import Assembly
    from ..mesh.run import Run

    return {
        Joint: construction_overlay,
        Run: path_overlay,
        Assembly: parts_overlay,
        Bridged: lambda bridged: bridge_overlay(bridged.vertices, bridged.tubes),
    }


def parts_overlay(assembly: Assembly) -> Overlay:
    """Every part's overlay of a fitting laid together, and its fillets' slices
    (:func:`fillet_overlay`)."""
    parts = [built_overlay(part) for part in assembly.parts]
    closed = assembly.fillets_closed or (True,) * len(assembly.fillets)
    fillets = [fillet_overlay(f, closed=c) for f, c in zip(assembly.fillets, closed, strict=True)]
    return combine_overlays([*parts, *fillets])


def fillet_overlay(
    slices: FloatArray, *, max_splines: int = 2 * MAX_SPLINES, closed: bool = True
) -> Overlay:
    r"""A blend's fillet: every ``k``-th of its hermite slices (``slices``, ``(c, q, 3)``, see
    :attr:`~tubejoin.mesh.parts.Assembly.fillets`), evenly round the crease, with the two
    contact curves drawn as loops (a piece's, not ``closed``, out and back along itself).
    Each slice is coloured by the radius of the circle through
    its two ends and its middle point, :math:`\lvert ab\rvert \lvert bc\rvert \lvert
    ca\rvert / (2 \lvert ab \times ac\rvert)`: the ball's radius, to the cubic's arc error."""
    slices = np.asarray(slices, dtype=np.float64)
    chosen = slices[_evenly(len(slices), max_splines)]
    a, b, c = chosen[:, 0], chosen[:, chosen.shape[1] // 2], chosen[:, -1]
    sides = [np.linalg.norm(q - p, axis=1) for p, q in ((a, b), (b, c), (c, a))]
    twice_area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    radii = sides[0] * sides[1] * sides[2] / np.maximum(2.0 * twice_area, 1e-300)
    contacts = [slices[:, 0], slices[:, -1]]
    if not closed:
        contacts = [np.concatenate([curve, curve[::-1]]) for curve in contacts]
    return Overlay(curves=list(chosen), curve_values=radii, loops=contacts)


def combine_overlays(overlays: Sequence[Overlay]) -> Overlay:
    """One overlay drawing everything of ``overlays`` (the first one's label).

    Parameters
    ----------
    overlays : sequence of Overlay
        At least one.
    """
    return Overlay(
        curves=[curve for overlay in overlays for curve in overlay.curves],
        curve_values=np.concatenate([overlay.curve_values for overlay in overlays]),
        loops=[loop for overlay in overlays for loop in overlay.loops],
        dashed=[line for overlay in overlays for line in overlay.dashed],
        arrow_tails=np.concatenate([overlay.arrow_tails for overlay in overlays]),
        arrow_vectors=np.concatenate([overlay.arrow_vectors for overlay in overlays]),
        arrow_values=np.concatenate([overlay.arrow_values for overlay in overlays]),
        label=overlays[0].label if overlays else "",
    )


def bridge_overlay(
    vertices: FloatArray, tubes: Sequence[Tube], *, max_splines: int = MAX_SPLINES
) -> Overlay:
    """The construction of a bridge (:func:`tubejoin.mesh.bridge.plan`) over its mesh.

    Parameters
    ----------
    vertices : (n, 3) float
        The original mesh's vertices.
    tubes : sequence of Tube
    max_splines : int
        At most this many slices of each tube are drawn, evenly spaced along its staircase.

    Returns
    -------
    Overlay
        Per tube: the drawn slices (as :func:`construction_overlay`), both loops and the centre
        curve.
    """
    overlays = []
    for tube in tubes:
        count = len(tube.pairs)
        drawn = np.unique(
            np.linspace(0, count, min(count, max_splines), endpoint=False).astype(int)
        )
        pairs = tube.pairs[drawn]
        overlays.append(
            slices_overlay(
                vertices[tube.start.ring[pairs[:, 0]]],
                vertices[tube.end.ring[pairs[:, 1]]],
                tube.frame,
                rings=[vertices[tube.start.ring], vertices[tube.end.ring]],
                samples=max(tube.spec.samples, 48),
                units=tube.spec.units,
            )
        )
    return combine_overlays(overlays)


def _evenly(count: int, most: int) -> np.ndarray:
    r"""Indices of at most ``most`` of ``count`` items, evenly round: every ``k``-th, ``k`` the
    smallest divisor of ``count`` with ``count / k <= most``, unless that leaves fewer than
    half of ``most`` (a prime count), then :math:`\lfloor i\,\text{count}/\text{most}\rfloor`."""
    step = max(1, -(-count // most))
    while count % step:
        step += 1
    if 2 * (count // step) >= min(most, count):
        return np.arange(0, count, step)
    return np.unique((np.arange(most) * count) // most)
