r"""How a joint's mesh is made: its sections, segments, tubes, caps and rims.

A solid joint is one segment (:mod:`.segment`) from the start section to the end section,
optional sleeves, and two flat caps. A hollow joint adds the inner segment between the two
inner sections (each end's profile offset inward by that end's wall, same vertex count) and two
planar rims joining each outer ring to the inner ring of its end. :func:`joint_layout` places
and pairs these pieces (:func:`end_section`, :mod:`.pairing`) and :class:`JointLayout` keeps
them, for the deviation measure and the volume estimate; the mesh, its structure, texture
coordinates, the check's locator and a fitting's bore come from the one tube layout every form
is lofted as (:attr:`JointLayout.tube`, :mod:`.tube`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..errors import SpecError
from ..geometry.profiles import ProfileError, make_profile, offset
from ..geometry.staircase import IDENTITY, Staircase
from ..spec import Spec
from ..typed import FloatArray, IntArray
from .chain_layout import split_joint_segments
from .fitted import Sleeves, fitted_sleeves
from .pairing import pair_sections, rim_staircase
from .rings import JointFrame
from .sections import Section, matched_sections, place_section
from .segment import Segment
from .tube import TubeLayout
from .volume import swept_volume


@dataclass(frozen=True, eq=False)
class JointLayout:
    """The pieces of one joint's mesh: its description, and the :class:`~.tube.TubeLayout`
    it is lofted as (:attr:`tube`).

    Attributes
    ----------
    outer : Segment
    inner : Segment or None
        The inner surface of a hollow joint.
    start_extend, end_extend : float
        Sleeve lengths (0: none).
    start_rim, end_rim : Staircase
        Rim staircases (outer vertex, inner vertex).
    fitted : Sleeves or None
        Fitted sleeves (:mod:`.fitted`), when an end has a ``fit``.
    outer_pieces, inner_pieces : tuple of Segment
        When not empty, the consecutive segments the surface is actually lofted from (an
        ``arc`` joint past 90° split, :func:`~.chain_layout.split_joint_segments`), sharing
        ``outer``'s end sections and its ``samples`` rings; ``outer``/``inner`` still describe
        the joint.
    """

    outer: Segment
    inner: Segment | None = None
    start_extend: float = 0.0
    end_extend: float = 0.0
    start_rim: Staircase = IDENTITY
    end_rim: Staircase = IDENTITY
    outer_pieces: tuple[Segment, ...] = ()
    inner_pieces: tuple[Segment, ...] = ()
    fitted: Sleeves | None = None

    @property
    def hollow(self) -> bool:
        return self.inner is not None

    @property
    def start_segments(self) -> int:
        """The start ring's own vertex count (:attr:`~.sections.Section.segments`)."""
        return self.outer.start.segments

    @property
    def end_segments(self) -> int:
        """The end ring's own vertex count (:attr:`~.sections.Section.segments`)."""
        return self.outer.end.segments

    @property
    def samples(self) -> int:
        return self.outer.samples

    @property
    def sleeves(self) -> tuple[bool, bool]:
        return self.start_extend > 0, self.end_extend > 0

    @cached_property
    def tube(self) -> TubeLayout:
        """The tube the joint is lofted as: its pieces (or its one segment per surface), the
        sleeves and the rims; it gives the mesh, structure, texture, locator and bore."""
        inner = None
        if self.inner is not None:
            inner = self.inner_pieces or (self.inner,)
        return TubeLayout(
            self.outer_pieces or (self.outer,),
            inner,
            start_extend=self.start_extend,
            end_extend=self.end_extend,
            start_rim=self.start_rim,
            end_rim=self.end_rim,
            fitted=self.fitted,
        )

    def volume(self, frame: JointFrame, samples: int | None = None) -> float:
        r"""The volume the joint should have: its cross-section swept along the centre curve.

        .. math::

            V_c = \int_0^1 \mathcal A\big(h_{00}(t), h_{01}(t)\big)\,c'(t) \cdot n(t)\,dt
                  + \mathcal A_s\,e_s + \mathcal A_e\,e_e,

        with :math:`c` the centre curve (:meth:`~.rings.JointFrame.center_curve`), :math:`n(t)`
        the unit normal of the rings at :math:`t` (:func:`~.volume.swept_volume`),
        :math:`\mathcal A(a, b)` the area of the paired ring polygons blended by the hermite
        weights of the slices' end points (:meth:`~.segment.Segment.blend_areas`; for two
        circles the regular polygon of radius :math:`h_{00} r_s + h_{01} r_e`),
        :math:`\mathcal A_s, \mathcal A_e` the end ring polygons' areas and :math:`e_s, e_e`
        the sleeve lengths; for a hollow joint the inner surface's areas are subtracted. Fitted
        sleeves add their exact volume (:meth:`~.fitted.Sleeves.volume`). The
        integral is taken over the unsplit segment on the mesh's rows, or on ``samples`` rows.

        Parameters
        ----------
        frame : JointFrame
        samples : int, optional

        Returns
        -------
        float
        """
        ends = np.array([[1.0, 0.0], [0.0, 1.0]])
        surfaces = [(self.outer, 1.0)]
        if self.inner is not None:
            surfaces.append((self.inner, -1.0))
        end_areas = sum(sign * segment.blend_areas(ends) for segment, sign in surfaces)
        body = swept_volume(surfaces, frame, samples)
        if self.fitted is not None:
            sides = (self.start_segments, self.end_segments)
            body += self.fitted.volume(sides, self.hollow)
        return (
            body + float(end_areas[0]) * self.start_extend + float(end_areas[1]) * self.end_extend
        )

    def mesh(self) -> tuple[FloatArray, IntArray, IntArray]:
        """Vertices ``(n, 3)``, faces ``(m, 3)`` and smoothing groups ``(m,)``
        (:meth:`~.tube.TubeLayout.mesh`)."""
        return self.tube.mesh()

    def locate(self, which: np.ndarray, groups: IntArray) -> str:
        """Where faces are, by surface, slice and sample (:meth:`~.tube.TubeLayout.locate`):
        e.g. ``"outer wall slices 10–14, samples 20–25; start cap"``."""
        return self.tube.locate(which, groups)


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
    (:func:`~.chain_layout.split_joint_segments`).
    """
    counts = {
        "start": spec.segments_at("start") if start_segments is None else start_segments,
        "end": spec.segments_at("end") if end_segments is None else end_segments,
    }
    samples = spec.samples if samples is None else samples

    def segment(inner: bool) -> Segment:
        start, end = (end_section(spec, frame, key, counts[key], inner=inner) for key in counts)
        if spec.pairing == "arclength" and not spec.keys and sleeves is None:
            start, end = matched_sections([start, end])
        pairs = pair_sections(start, end, spec.pairing, spec.keys)
        return Segment(start, end, pairs, frame.bias, samples)

    def pieces(whole: Segment) -> tuple[Segment, ...]:
        if whole.start.count != whole.end.count:
            return ()
        split = split_joint_segments(frame, whole.start, whole.end, samples, spec.tolerance)
        return () if split is None else tuple(split)

    sleeves = fitted_sleeves(spec)  # revolved about circle rings of their own counts
    outer = segment(inner=False)
    if not spec.hollow:
        return JointLayout(
            outer,
            start_extend=spec.start.extend,
            end_extend=spec.end.extend,
            outer_pieces=pieces(outer),
            fitted=sleeves,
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
        fitted=sleeves,
    )
