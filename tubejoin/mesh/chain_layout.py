r"""A :class:`~.chain.Chain` laid out: the frame carried across it, its sections and segments.

1. :func:`chain_frames` — one rotation-minimizing frame is carried across the whole chain: each
   segment's end seam (:func:`~.rings.segment_frame`) starts the next. When the last ring's seam is
   prescribed (the start seam of a closed loop, a joint's end frame), the mismatch angle
   :math:`\varphi` between the carried and the prescribed seam, taken modulo the ring's rotational
   symmetry :math:`2\pi/N` for a loop, is spread linearly over arc length: the ring at arc length
   :math:`s` of the chain's :math:`L` turns by :math:`\varphi s / L` about its tangent.
2. :func:`chain_sections`, :func:`chain_segments` — a circle section at every ring and one
   :class:`~.segment.Segment` (one biased hermite per slice) between consecutive ones; the
   shared section is one row of the tube (:func:`~.segment.tube_rows`).

:func:`loop_faces` closes a loop's tube on its first ring, and :func:`split_joint_segments` lays
out one ``arc`` joint past 90° as such a chain.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..geometry.frames import rotate_about
from ..geometry.profiles import Circle
from ..typed import FloatArray
from .chain import Chain, split_arcs
from .pairing import pair_sections
from .rings import JointFrame, segment_frame
from .sections import Section, matched_sections, place_section
from .segment import Segment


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
    """The section of every ring, a closed chain's arrival ring last; an open chain's
    resampled at one shared set of arc-length fractions (:func:`~.sections.matched_sections`),
    so that every segment's slices follow the continuous ``arclength`` correspondence.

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

    sections = [
        place_section(outline(i), segments, chain.centers[i], chain.tangents[i], frames.seams[row])
        for row, i in enumerate(_ring_order(chain))
    ]
    # an open chain's rings share their arc-length fractions (a closed loop's frame shift
    # turns its rings by whole vertices, which only rings of equal fractions allow)
    return sections if chain.closed else matched_sections(sections)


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


def split_joint_segments(
    frame: JointFrame, start: Section, end: Section, samples: int, tolerance: float | None = None
) -> list[Segment] | None:
    """The pieces of one ``arc`` joint turning more than 90° between two circle sections.

    The joint's own end sections are kept exactly; between them the frame is carried across the
    pieces and the mismatch with the joint's end seam (its ``twist``, and for a non-planar joint
    the difference between the split and the unsplit centre curve) is spread over arc length.
    The pieces share the joint's ``samples`` rings. With a ``tolerance``, a circular bend is
    split into as many pieces as it needs (:func:`~.chain.split_arcs`).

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
        ),
        tolerance,
    )
    if chain.segment_count == 1:
        return None
    frames = chain_frames(chain, frame.start_seam, end_seam=frame.end_seam)
    sections = chain_sections(chain, frames, start.count)
    sections[0], sections[-1] = start, end
    return chain_segments(chain, frames, sections)
