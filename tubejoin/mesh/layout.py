r"""How a joint's mesh is made: its sections, segments, tubes, caps and rims.

A solid joint is one segment (:mod:`.segment`) from the start section to the end section,
optional sleeves, and two flat caps. A hollow joint adds the inner segment between the two
inner sections (each end's profile offset inward by that end's wall, same vertex count) and two
planar rims joining each outer ring to the inner ring of its end. :func:`joint_layout` places
and pairs these pieces (:func:`end_section`, :mod:`.pairing`) and :class:`JointLayout` keeps
them, so that later stages — the check's locator, the deviation measure, exporters' texture
coordinates — can ask which face is where.

Face blocks, in order: solid — wall, start cap, end cap; hollow — outer wall, inner wall,
start rim, end rim (the smoothing groups ``0, 1, 2 [, 3]``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..errors import SpecError
from ..geometry.profiles import ProfileError, make_profile, offset
from ..spec import Spec
from ..typed import FloatArray, IntArray
from .chain import split_joint_segments
from .loft import FAN, Cap, TubeShape, loft_hollow, loft_solid, tube_faces
from .pairing import pair_sections, rim_staircase
from .rings import JointFrame
from .sections import Section, place_section
from .segment import Segment, tube_rows


def cap_of(section: Section) -> Cap:
    """A centre fan for a circle, the profile's triangulation otherwise."""
    return FAN if section.circle else Cap(section.points)


@dataclass(frozen=True, eq=False)
class JointLayout:
    """The pieces of one joint's mesh.

    Attributes
    ----------
    outer : Segment
    inner : Segment or None
        The inner surface of a hollow joint.
    start_extend, end_extend : float
        Sleeve lengths (0: none).
    start_rim, end_rim : (K, 2) int or None
        Rim staircases (outer vertex, inner vertex); ``None`` is the identity.
    outer_pieces, inner_pieces : tuple of Segment
        When not empty, the consecutive segments the surface is actually lofted from (an
        ``arc`` joint past 90° split, :func:`~.chain.split_joint_segments`), sharing ``outer``'s
        end sections and its ``samples`` rings; ``outer``/``inner`` still describe the joint.
    """

    outer: Segment
    inner: Segment | None = None
    start_extend: float = 0.0
    end_extend: float = 0.0
    start_rim: IntArray | None = None
    end_rim: IntArray | None = None
    outer_pieces: tuple[Segment, ...] = ()
    inner_pieces: tuple[Segment, ...] = ()

    @property
    def hollow(self) -> bool:
        return self.inner is not None

    @property
    def start_segments(self) -> int:
        return self.outer.start.count

    @property
    def end_segments(self) -> int:
        return self.outer.end.count

    @property
    def samples(self) -> int:
        return self.outer.samples

    @property
    def sleeves(self) -> tuple[bool, bool]:
        return self.start_extend > 0, self.end_extend > 0

    @cached_property
    def outer_tube(self) -> tuple[list[FloatArray], TubeShape]:
        pieces = list(self.outer_pieces) or [self.outer]
        return tube_rows(pieces, start_extend=self.start_extend, end_extend=self.end_extend)

    @cached_property
    def inner_tube(self) -> tuple[list[FloatArray], TubeShape] | None:
        if self.inner is None:
            return None
        pieces = list(self.inner_pieces) or [self.inner]
        return tube_rows(pieces, start_extend=self.start_extend, end_extend=self.end_extend)

    def mesh(self) -> tuple[FloatArray, IntArray, IntArray]:
        """Vertices ``(n, 3)``, faces ``(m, 3)`` and smoothing groups ``(m,)``."""
        rows, shape = self.outer_tube
        if self.inner_tube is None:
            return loft_solid(rows, shape, cap_of(self.outer.start), cap_of(self.outer.end))
        inner_rows, inner_shape = self.inner_tube
        return loft_hollow(rows, shape, inner_rows, inner_shape, self.start_rim, self.end_rim)

    def wall_faces(self) -> list[tuple[str, IntArray, IntArray]]:
        """Each wall's name, strip and step per face (see :func:`~.loft.tube_faces`)."""
        walls = [("outer wall" if self.hollow else "wall", self.outer_tube[1])]
        if self.inner_tube is not None:
            walls.append(("inner wall", self.inner_tube[1]))
        return [(name, *tube_faces(shape)[1:]) for name, shape in walls]

    def locate(self, which: np.ndarray, groups: IntArray) -> str:
        """Where faces are, by surface, slice and sample.

        Parameters
        ----------
        which : (k,) int
            Face indices.
        groups : (m,) int
            The mesh's smoothing groups (from :meth:`mesh`), which tell caps and rims apart.

        Returns
        -------
        str
            e.g. ``"outer wall slices 10–14, samples 20–25; start cap"``. Samples count the
            rings of the joint from 0 at the start ring; sleeve rows are called sleeves.
        """
        which = np.unique(np.asarray(which, dtype=np.int64))
        first = int(self.start_extend > 0)
        samples = self.samples
        parts = []
        offset = 0
        for name, strips, steps in self.wall_faces():
            inside = which[(which >= offset) & (which < offset + len(strips))] - offset
            offset += len(strips)
            if not len(inside):
                continue
            sample, column = strips[inside] - first, steps[inside]
            text = f"{name} slices {column.min()}–{column.max()}"
            joint = sample[(sample >= 0) & (sample < samples - 1)]
            if len(joint):
                text += f", samples {joint.min()}–{joint.max() + 1}"
            if (sample < 0).any():
                text += ", start sleeve"
            if (sample >= samples - 1).any():
                text += ", end sleeve"
            parts.append(text)
        ends = ("start rim", "end rim") if self.hollow else ("start cap", "end cap")
        present = set(np.unique(groups[which[which >= offset]]).tolist())
        first_end = len(self.wall_faces())
        parts.extend(name for number, name in enumerate(ends) if first_end + number in present)
        return "; ".join(parts)


def end_section(spec: Spec, frame: JointFrame, key: str, segments: int, *, inner: bool) -> Section:
    """The section at end ``key`` (``"start"`` or ``"end"``) of the outer or inner surface.

    A circle end is the historical ring; the inner section is the end's profile offset inward
    by that end's wall (:func:`tubejoin.geometry.profiles.offset`; a circle's radius
    :math:`r - w`), sampled with the same vertex count.
    """
    tube_end = getattr(spec, key)
    outline = tube_end.outline
    if inner and tube_end.circle:
        outline = make_profile("circle", {"radius": tube_end.radius - spec.wall_at(key)})
    elif inner:
        wall = spec.wall_at(key)
        try:
            outline = offset(outline, wall)
        except ProfileError as error:
            field = f"{key}.wall" if tube_end.wall is not None else "wall"
            raise SpecError(field, error.message) from None
    center, tangent, seam = (
        (frame.start_center, frame.start_tangent, frame.start_seam)
        if key == "start"
        else (frame.end_center, frame.end_tangent, frame.end_seam)
    )
    return place_section(outline, segments, center, tangent, seam)


def joint_layout(
    spec: Spec,
    frame: JointFrame,
    *,
    start_segments: int | None = None,
    end_segments: int | None = None,
    samples: int | None = None,
) -> JointLayout:
    """The sections, staircases and segments of ``spec``'s joint (see :mod:`.layout`).

    The counts default to the spec's. Solid: one segment between the outer sections. Hollow:
    also the inner segment between the inner sections, built with the same frames, pairing
    rule and resolved bias parameters (so the exponential ``L`` is the outer one's), and rims
    joining each outer ring to the inner ring of its end. An ``arc`` joint turning more than 90°
    between two circles of equal vertex counts is lofted from its pieces
    (:func:`~.chain.split_joint_segments`).
    """
    counts = {
        "start": spec.segments_at("start") if start_segments is None else start_segments,
        "end": spec.segments_at("end") if end_segments is None else end_segments,
    }
    samples = spec.samples if samples is None else samples

    def segment(inner: bool) -> Segment:
        start, end = (end_section(spec, frame, key, counts[key], inner=inner) for key in counts)
        pairs = pair_sections(start, end, spec.pairing, spec.keys)
        return Segment(start, end, pairs, frame.bias_kind, frame.bias_params, samples)

    def pieces(whole: Segment) -> tuple[Segment, ...]:
        if whole.start.count != whole.end.count:
            return ()
        split = split_joint_segments(frame, whole.start, whole.end, samples)
        return () if split is None else tuple(split)

    outer = segment(inner=False)
    if not spec.hollow:
        return JointLayout(
            outer,
            start_extend=spec.start.extend,
            end_extend=spec.end.extend,
            outer_pieces=pieces(outer),
        )
    inner = segment(inner=True)
    return JointLayout(
        outer,
        inner,
        start_extend=spec.start.extend,
        end_extend=spec.end.extend,
        start_rim=rim_staircase(outer.start, inner.start),
        end_rim=rim_staircase(outer.end, inner.end),
        outer_pieces=pieces(outer),
        inner_pieces=pieces(inner),
    )
