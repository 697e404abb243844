r"""A chain of segments through placed rings: splitting arcs, carrying the frame, the grid.

A :class:`Chain` is the resolved form of a run (or of one joint that has to be split): ring
centres, unit travel tangents and radii at every port, and per segment the bias rule with its
resolved parameters and the number of rings. Its stages:

1. :func:`split_arcs` — an ``arc`` segment (its rule
   :attr:`~tubejoin.geometry.bias.BiasRule.splits_past_quarter_turn`) turning
   :math:`\theta > 90°` becomes :math:`k = \lceil\theta / 90°\rceil` segments (at most
   ``samples − 1``) by inserting rings on the exact circle when the two rings form a planar
   circular bend
   (:func:`~tubejoin.geometry.path.circular_bend`), otherwise at the centre curve's points
   :math:`c(j/k)` with its unit tangents there. An inserted ring's radius is
   :math:`h_{00}(j/k)\,r_0 + h_{01}(j/k)\,r_1`, the radius the unsplit joint has there; the
   segment's rings are shared out so the total stays the same.
2. :func:`chain_frames` — one rotation-minimizing frame is carried across the whole chain: each
   segment's end seam (:func:`~.rings.segment_frame`) starts the next. When the last ring's seam is
   prescribed (the start seam of a closed loop, a joint's end frame), the mismatch angle
   :math:`\varphi` between the carried and the prescribed seam, taken modulo the ring's rotational
   symmetry :math:`2\pi/N` for a loop, is spread linearly over arc length: the ring at arc length
   :math:`s` of the chain's :math:`L` turns by :math:`\varphi s / L` about its tangent.
3. :func:`chain_sections`, :func:`chain_segments` — a circle section at every ring and one
   :class:`~.segment.Segment` (one biased hermite per slice) between consecutive ones; the
   shared section is one row of the tube (:func:`~.segment.tube_rows`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from ..geometry.bias import RULES, ResolvedBias, tangent_angle
from ..geometry.frames import rotate_about
from ..geometry.hermite import hermite_basis, normalize
from ..geometry.path import bend_points, circular_bend, split_count
from ..geometry.profiles import Circle
from ..typed import FloatArray
from .pairing import pair_sections
from .rings import JointFrame, segment_frame
from .sections import Section, place_section
from .segment import Segment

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


def split_arcs(chain: Chain) -> Chain:
    """Split every ``arc`` segment turning more than 90° (see the module docstring).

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
        pieces = _pieces(chain, index)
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


def _pieces(chain: Chain, index: int) -> int:
    """Pieces of segment ``index``: 1 unless an ``arc`` past 90° between equal sections."""
    if not chain.biases[index].splits_past_quarter_turn:
        return 1
    first, last = chain.ends(index)
    if chain.outlines is not None and chain.outlines[first] != chain.outlines[last]:
        return 1
    theta = tangent_angle(chain.tangents[first], chain.tangents[last])
    return min(split_count(theta), chain.samples[index] - 1)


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


@dataclass(frozen=True)
class ChainFrames:
    """The frame carried across a chain.

    Attributes
    ----------
    segments : list of JointFrame
        One per segment; segment ``i``'s end seam is segment ``i + 1``'s start seam.
    seams : (n + closed, 3) float
        The seam of every ring; for a closed chain the last row is the arrival ring's.
    mismatch : float
        The angle :math:`\\varphi` (radians, after the modulo) spread over the chain; 0 when no
        end seam was prescribed.
    shift : int
        For a closed chain, :math:`j` with arrival vertex :math:`k` = start vertex
        :math:`k - j \\bmod N` (the mismatch taken off was :math:`\\varphi + 2\\pi j / N`).
    lengths : (segments,) float
        Arc length of each segment's centre curve.
    """

    segments: list[JointFrame]
    seams: FloatArray
    mismatch: float
    shift: int
    lengths: FloatArray


def chain_frames(
    chain: Chain,
    start_seam: FloatArray,
    *,
    end_seam: FloatArray | None = None,
    symmetry: int = 1,
) -> ChainFrames:
    """Carry ``start_seam`` across the chain (see the module docstring).

    Parameters
    ----------
    chain : Chain
    start_seam : (3,) float, unit, perpendicular to the first tangent
    end_seam : (3,) float, optional
        The seam the last ring must have (for a closed chain: ``start_seam``).
    symmetry : int
        Rotational symmetry order of the ring (``N`` for an ``N``-gon); the mismatch is taken
        modulo :math:`2\\pi / \\text{symmetry}`.

    Returns
    -------
    ChainFrames
    """
    frames: list[JointFrame] = []
    seam = np.asarray(start_seam, dtype=np.float64)
    lengths = np.empty(chain.segment_count)
    for index in range(chain.segment_count):
        first, last = chain.ends(index)
        frame = segment_frame(
            chain.centers[first],
            chain.centers[last],
            chain.tangents[first],
            chain.tangents[last],
            seam,
            chain.biases[index],
        )
        _, derivatives = frame.center_curve()
        speed = np.linalg.norm(derivatives, axis=1)
        lengths[index] = ((speed[1:] + speed[:-1]) / 2.0).sum() / (len(speed) - 1)
        frames.append(frame)
        seam = frame.end_seam
    seams = np.array([frames[0].start_seam, *(frame.end_seam for frame in frames)])
    if end_seam is None:
        return ChainFrames(frames, seams, 0.0, 0, lengths)
    arrival_tangent = chain.tangents[chain.ends(chain.segment_count - 1)[1]]
    carried = seams[-1]
    angle = float(
        np.arctan2(np.dot(arrival_tangent, np.cross(carried, end_seam)), np.dot(carried, end_seam))
    )
    step = 2.0 * np.pi / symmetry
    shift = int(np.round(angle / step)) % symmetry if symmetry > 1 else 0
    mismatch = angle - step * np.round(angle / step) if symmetry > 1 else angle
    along = np.concatenate([[0.0], np.cumsum(lengths)]) / lengths.sum()
    ring_tangents = chain.tangents[_ring_order(chain)]
    turned = np.array(
        [rotate_about(seams[i], ring_tangents[i], mismatch * along[i]) for i in range(len(seams))]
    )
    segments = [
        replace(frame, start_seam=turned[i], end_seam=turned[i + 1])
        for i, frame in enumerate(frames)
    ]
    return ChainFrames(segments, turned, mismatch, shift, lengths)


def _ring_order(chain: Chain) -> list[int]:
    """Ring index of every row of seams: a closed chain ends at its first ring again."""
    count = len(chain.centers)
    return [*range(count), 0] if chain.closed else list(range(count))


def chain_sections(
    chain: Chain, frames: ChainFrames, segments: int, *, inset: float = 0.0
) -> list[Section]:
    """The section of every ring, a closed chain's arrival ring last.

    Parameters
    ----------
    chain : Chain
    frames : ChainFrames
    segments : int
        Vertices per ring, :math:`N`.
    inset : float
        The inward offset of every section (a hollow chain's inner surface: the wall); a circle's
        radius :math:`r - w`, a profile's :func:`~tubejoin.geometry.profiles.offset`.

    Raises
    ------
    ProfileError
        When a profile's offset vanishes or splits.
    """
    from ..geometry.profiles import offset

    def outline(i: int) -> Any:
        given = None if chain.outlines is None else chain.outlines[i]
        if given is None:
            return Circle(float(chain.radii[i] - inset))
        return offset(given, inset) if inset else given

    return [
        place_section(outline(i), segments, chain.centers[i], chain.tangents[i], frames.seams[row])
        for row, i in enumerate(_ring_order(chain))
    ]


def chain_segments(
    chain: Chain,
    frames: ChainFrames,
    sections: Sequence[Section],
) -> list[Segment]:
    """One :class:`~.segment.Segment` per segment of the chain, between consecutive
    ``sections`` (:func:`chain_sections`), paired by arc length (the identity between equal
    sections, :func:`~.pairing.pair_sections`)."""
    return [
        Segment(
            sections[index],
            sections[index + 1],
            pair_sections(sections[index], sections[index + 1]),
            frame.bias,
            chain.samples[index],
        )
        for index, frame in enumerate(frames.segments)
    ]


def loop_faces(faces: np.ndarray, rows: int, segments: int, shift: int) -> np.ndarray:
    """Faces of a ``rows × segments`` tube whose last row is its first, re-indexed.

    Vertex ``(rows − 1, k)`` becomes ``(0, k − shift mod N)``, so the mesh's vertices are the
    grid without its last row.

    Parameters
    ----------
    faces : (m, 3) int
        Over the full ``rows × segments`` grid (:func:`~.loft.tube_faces`).
    rows, segments, shift : int

    Returns
    -------
    (m, 3) int
    """
    last = (rows - 1) * segments
    return np.where(faces >= last, (faces - last - shift) % segments, faces)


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
) -> Chain:
    """A :class:`Chain` with every segment's bias (a spec's rule and given parameters)
    resolved (the exponential ``L`` from the mean radius of the segment's two rings), arcs past
    90° split (``origins``: see :attr:`Chain.origins`)."""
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
    return split_arcs(chain)


def split_joint_segments(
    frame: JointFrame, start: Section, end: Section, samples: int
) -> list[Segment] | None:
    """The pieces of one ``arc`` joint turning more than 90° between two circle sections.

    The joint's own end sections are kept exactly; between them the frame is carried across the
    pieces and the mismatch with the joint's end seam (its ``twist``, and for a non-planar joint
    the difference between the split and the unsplit centre curve) is spread over arc length.
    The pieces share the joint's ``samples`` rings.

    Returns
    -------
    list of Segment or None
        ``None`` when the joint needs no split (not ``arc``, turning at most 90°, too few
        samples, or not two circles).
    """
    if not frame.bias.splits_past_quarter_turn or start.radius is None or end.radius is None:
        return None
    chain = split_arcs(
        Chain(
            np.stack([frame.start_center, frame.end_center]),
            np.stack([frame.start_tangent, frame.end_tangent]),
            np.array([start.radius, end.radius], dtype=np.float64),
            (frame.bias,),
            (samples,),
        )
    )
    if chain.segment_count == 1:
        return None
    frames = chain_frames(chain, frame.start_seam, end_seam=frame.end_seam)
    sections = chain_sections(chain, frames, start.count)
    sections[0], sections[-1] = start, end
    return chain_segments(chain, frames, sections)
