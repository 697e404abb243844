r"""A chain of segments through placed rings, and the splitting of its arcs.

A :class:`Chain` is the resolved form of a run (or of one joint that has to be split): ring
centres, unit travel tangents and radii at every port, and per segment the bias rule with its
resolved parameters and the number of rings (:func:`resolved_chain`).

:func:`split_arcs` — an ``arc`` segment (its rule
:attr:`~tubejoin.geometry.bias.BiasRule.splits_past_quarter_turn`) turning :math:`\theta > 90°`
becomes :math:`k = \lceil\theta / 90°\rceil` segments (at most ``samples − 1``) by inserting rings
on the exact circle when the two rings form a planar circular bend
(:func:`~tubejoin.geometry.path.circular_bend`), otherwise at the centre curve's points
:math:`c(j/k)` with its unit tangents there. An inserted ring's radius is
:math:`h_{00}(j/k)\,r_0 + h_{01}(j/k)\,r_1`, the radius the unsplit joint has there; the
segment's rings are shared out so the total stays the same. With a ``tolerance``, a segment whose
slices stand for circles (:func:`~tubejoin.geometry.arcs.stands_for_circles`) on a planar
circular bend is split into as many pieces as the cubic's error needs,
:func:`~tubejoin.geometry.arcs.bend_pieces` on its outermost slice for
:data:`~tubejoin.geometry.arcs.CUBIC_SHARE` of the tolerance (the smallest count up to twice
that dividing the rows, so the pieces step equally;
:func:`~tubejoin.geometry.arcs.tolerance_pieces`).

Carrying the frame across a chain and lofting its sections and segments is
:mod:`.chain_layout`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..geometry.arcs import (
    CUBIC_SHARE,
    bend_pieces,
    profile_reach,
    stands_for_circles,
    tolerance_pieces,
)
from ..geometry.bias import RULES, ResolvedBias, tangent_angle
from ..geometry.hermite import hermite_basis, normalize
from ..geometry.path import bend_points, circular_bend, split_count
from ..typed import FloatArray
from .rings import segment_frame

if TYPE_CHECKING:
    from ..spec import Bias


@dataclass(frozen=True)
class Chain:
    r"""Placed rings and the segments between them.

    Attributes
    ----------
    centers, tangents : (n, 3) float
        Ring centres and unit travel directions.
    radii : (n,) float
    biases : tuple of ResolvedBias
        The bias rule of each segment; ``n − 1`` segments, or ``n`` when ``closed`` (the last
        joins ring ``n − 1`` to ring 0).
    samples : tuple of int
        Rings of each segment, both of its end rings included.
    closed : bool
    outlines : tuple or None
        Each ring's profile (:mod:`tubejoin.geometry.profiles`) where a port gives one, else
        ``None`` (the circle of that radius); ``None`` altogether for circles only. ``radii``
        then holds each profile's size :math:`P / 2\pi`.
    origins : tuple of int or None
        Per segment, the index of the segment it was split from (:func:`split_arcs`), or of
        the step that made it (a run's ``steps``); ``None``: each segment its own.
    """

    centers: FloatArray
    tangents: FloatArray
    radii: FloatArray
    biases: tuple[ResolvedBias, ...]
    samples: tuple[int, ...]
    closed: bool = False
    outlines: tuple[Any, ...] | None = None
    origins: tuple[int, ...] | None = None

    @property
    def segment_count(self) -> int:
        return len(self.biases)

    @property
    def kinds(self) -> tuple[str, ...]:
        """The bias rule name of each segment."""
        return tuple(bias.kind for bias in self.biases)

    @property
    def rows(self) -> int:
        """Rows of the grid (:func:`chain_grid`), the closing ring of a loop counted once."""
        return sum(self.samples) - self.segment_count + (0 if self.closed else 1)

    def ends(self, index: int) -> tuple[int, int]:
        """Ring indices of segment ``index``."""
        return index, (index + 1) % len(self.centers)


def share_samples(samples: int, pieces: int) -> list[int]:
    """Rings of each of ``pieces`` consecutive segments sharing the ``samples − 1`` intervals of
    one segment as evenly as possible (earlier pieces take the remainder); ``pieces <=
    samples − 1``."""
    base, extra = divmod(samples - 1, pieces)
    return [base + 1 + (1 if j < extra else 0) for j in range(pieces)]


def split_arcs(chain: Chain, tolerance: float | Sequence[float | None] | None = None) -> Chain:
    """Split every ``arc`` segment turning more than 90°, and with a ``tolerance`` every
    circular one into as many pieces as it needs (see the module docstring); ``tolerance`` one
    for the chain or one per segment.

    Returns
    -------
    Chain
        The same chain when nothing needs splitting.
    """
    centers, tangents, radii, outlines = [], [], [], []
    biases: list[ResolvedBias] = []
    samples: list[int] = []
    origins: list[int] = []
    for index in range(len(chain.centers)):
        centers.append(chain.centers[index])
        tangents.append(chain.tangents[index])
        radii.append(chain.radii[index])
        outlines.append(None if chain.outlines is None else chain.outlines[index])
        if index >= chain.segment_count:
            continue
        given = tolerance if tolerance is None or np.isscalar(tolerance) else tolerance[index]
        pieces = _pieces(chain, index, given)
        points, directions, piece_radii = _inserted_rings(chain, index, pieces)
        centers.extend(points)
        tangents.extend(directions)
        radii.extend(piece_radii)
        outlines.extend([outlines[-1]] * (pieces - 1))
        biases.extend([chain.biases[index]] * pieces)
        samples.extend(share_samples(chain.samples[index], pieces))
        origins.extend([index if chain.origins is None else chain.origins[index]] * pieces)
    if len(biases) == chain.segment_count:
        return chain
    return Chain(
        np.array(centers),
        normalize(np.array(tangents)),
        np.array(radii),
        tuple(biases),
        tuple(samples),
        chain.closed,
        None if chain.outlines is None else tuple(outlines),
        tuple(origins),
    )


def _pieces(chain: Chain, index: int, tolerance: float | None = None) -> int:
    """Pieces of segment ``index``: 1 unless an ``arc`` past 90° between equal sections, or
    with a ``tolerance`` a circular bend
    (:func:`~tubejoin.geometry.arcs.tolerance_pieces`)."""
    if not chain.biases[index].splits_past_quarter_turn:
        return 1
    first, last = chain.ends(index)
    if chain.outlines is not None and chain.outlines[first] != chain.outlines[last]:
        return 1
    theta = tangent_angle(chain.tangents[first], chain.tangents[last])
    quarters = min(split_count(theta), chain.samples[index] - 1)
    if tolerance is None or not stands_for_circles(chain.biases[index]):
        return quarters
    bend = circular_bend(
        chain.centers[first], chain.tangents[first], chain.centers[last], chain.tangents[last]
    )
    if bend is None:
        return quarters
    outline = None if chain.outlines is None else chain.outlines[first]
    reach = float(chain.radii[first]) if outline is None else profile_reach(outline)
    return tolerance_pieces(
        bend_pieces(bend[0], bend[1] + reach, tolerance * CUBIC_SHARE), chain.samples[index] - 1
    )


def _inserted_rings(
    chain: Chain, index: int, pieces: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Centres, tangents and radii of the ``pieces − 1`` rings inserted into segment ``index``."""
    if pieces == 1:
        return np.empty((0, 3)), np.empty((0, 3)), np.empty(0)
    first, last = chain.ends(index)
    c0, c1 = chain.centers[first], chain.centers[last]
    t0, t1 = chain.tangents[first], chain.tangents[last]
    fractions = np.arange(1, pieces) / pieces
    weights = hermite_basis(fractions)
    radii = weights[:, 0] * chain.radii[first] + weights[:, 2] * chain.radii[last]
    bend = circular_bend(c0, t0, c1, t1)
    if bend is not None:
        theta, radius, toward = bend
        points, directions = bend_points(c0, t0, toward, radius, theta * fractions)
        return points, directions, radii
    frame = segment_frame(c0, c1, t0, t1, t0, chain.biases[index])
    samples = 2 * pieces + 1  # t = j / k are among t = i / (2k)
    points, derivatives = frame.center_curve(samples)
    return points[2:-1:2], normalize(derivatives[2:-1:2]), radii


def resolved_chain(
    centers: FloatArray,
    tangents: FloatArray,
    radii: FloatArray,
    biases: Sequence[Bias],
    samples: Sequence[int],
    *,
    closed: bool = False,
    outlines: Sequence[Any] | None = None,
    origins: Sequence[int] | None = None,
    tolerance: float | Sequence[float | None] | None = None,
) -> Chain:
    """A :class:`Chain` with every segment's bias (a spec's rule and given parameters)
    resolved (the exponential ``L`` from the mean radius of the segment's two rings), arcs past
    90° split, and with a ``tolerance`` circular bends into the pieces they need (``origins``:
    see :attr:`Chain.origins`)."""
    count = len(centers)
    resolved = tuple(
        RULES[bias.kind].resolve(bias.params, mean_radius=(radii[i] + radii[(i + 1) % count]) / 2)
        for i, bias in enumerate(biases)
    )
    chain = Chain(
        np.asarray(centers, dtype=np.float64),
        normalize(np.asarray(tangents, dtype=np.float64)),
        np.asarray(radii, dtype=np.float64),
        resolved,
        tuple(samples),
        closed,
        None if outlines is None else tuple(outlines),
        None if origins is None else tuple(origins),
    )
    return split_arcs(chain, tolerance)
