r"""The pipeline: spec → rings/frames → slice splines → loft → check → export.

:func:`build` runs the geometric stages and the check and returns a :class:`Joint`; writing is
left to :meth:`Joint.export`, so a library user decides where bytes go.

Besides :func:`tubejoin.checks.check`, a built joint's volume :math:`V` is compared with its
centreline estimate :math:`V_c` (:func:`centreline_volume`); a ratio :math:`V / V_c` outside
:data:`VOLUME_BAND` fails the check. A loft that folds into a bow-tie or turns inside out
passes through itself, which the exact self-intersection test finds; the band is what still
catches it when that test is skipped (``self_check=False``), and it refuses a valid solid that
is not the joint asked for: a waist pinched to a sliver (a twist that collapses the rings) or
slices that bulge far outside the sections.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..checks import CheckReport, as_stored, check
from ..errors import SpecError
from ..geometry.hermite import hermite_basis
from ..limits import MAX_VERTICES
from ..spec import DEFAULT_VOLUME_BAND, Spec
from ..spec.run import PartsSpec, RunSpec
from ..typed import FloatArray, IntArray
from .chain import split_joint_segments
from .hints import failure_hints
from .layout import JointLayout
from .loft import hollow_structure, identity_pairs, solid_structure
from .output import BuiltMesh
from .resolution import resolve
from .rings import JointFrame, joint_frame
from .sections import Section, place_section
from .segment import Segment, is_identity


@dataclass(frozen=True)
class Joint(BuiltMesh):
    """A built joint.

    Attributes
    ----------
    spec : Spec
    frame : JointFrame
        Both end frames and the resolved bias parameters.
    vertices : (n, 3) float
    faces : (m, 3) int
        Outward-wound triangles sharing vertices.
    groups : (m,) int
        Smoothing group of each face (walls, caps, rims), used for shading normals.
    report : CheckReport or None
        ``None`` only when built with ``check=False``.
    seconds : float
        Time spent building and checking.
    layout : JointLayout or None
        The sections, segments and face blocks the mesh was made of (``None`` for a mesh not
        made by :func:`build`).
    double : bool
        Write the vertices as float64 where the format can (PLY); set by
        :func:`tubejoin.bridge` for a double-precision input.
    """

    spec: Spec
    frame: JointFrame
    vertices: FloatArray
    faces: IntArray
    groups: IntArray
    report: CheckReport | None
    seconds: float
    layout: JointLayout | None = None
    double: bool = False

    @functools.cached_property
    def texture(self) -> Any:
        """Where each vertex lies round its ring and along the centre curve, for texture
        coordinates (a :class:`~tubejoin.exchange.texture.TextureLayout`, computed on first
        use; ``None`` without a layout)."""
        from .texturing import joint_texture

        return None if self.layout is None else joint_texture(self.layout)


def end_section(spec: Spec, frame: JointFrame, key: str, segments: int, *, inner: bool) -> Section:
    """The section at end ``key`` (``"start"`` or ``"end"``) of the outer or inner surface.

    A circle end is the historical ring; the inner section is the end's profile offset inward
    by that end's wall (:func:`tubejoin.geometry.profiles.offset`; a circle's radius
    :math:`r - w`), sampled with the same vertex count.
    """
    from ..geometry.profiles import make_profile

    tube_end = getattr(spec, key)
    outline = tube_end.outline
    if inner and tube_end.circle:
        outline = make_profile("circle", {"radius": tube_end.radius - spec.wall_at(key)})
    elif inner:
        from ..geometry.profiles import ProfileError, offset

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
        pairs = staircase(start, end, spec.pairing, spec.keys)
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


def staircase(
    start: Section, end: Section, rule: str = "arclength", keys: Sequence[Sequence[int]] = ()
) -> IntArray:
    """The slices' pairs from ``start`` to ``end`` (:func:`tubejoin.geometry.pairing.pair`).

    Equal rings under ``arclength`` (equal counts, equal fractions, no keys) pair one to one;
    that identity is taken directly.

    Raises
    ------
    SpecError
        Naming ``keys`` (or ``keys[k]``) when they are outside the rings or cannot lie on one
        staircase; any other error (a ring too coarse for its profile, which the spec's
        validation refuses first) is not the keys' and passes through as it is.
    """
    from ..geometry.pairing import pair

    if (
        rule == "arclength"
        and not keys
        and start.count == end.count
        and ((start.circle and end.circle) or np.array_equal(start.fractions, end.fractions))
    ):
        return identity_pairs(start.count)
    profiles, vertices = (start.profile, end.profile), (start.vertices, end.vertices)
    try:
        return pair(
            rule,
            *profiles,
            *vertices,
            keys=np.asarray(keys, dtype=np.int64).reshape(-1, 2) if keys else None,
        )
    except ValueError as error:
        field, _, message = str(error).partition(": ")
        if not (keys and field.startswith("keys")):
            raise
        raise SpecError(field, message) from None


def rim_staircase(outer: Section, inner: Section) -> IntArray | None:
    """The staircase of a planar rim from an outer ring to the inner ring of its end: the
    ``distance`` pairing, the shortest rim edges (``None``, the identity, for two circles).

    ``arclength`` would do for convex profiles, but at a reflex corner of a ``points`` profile
    the inner ring's fractions run ahead of the outer ring's and its rim triangles crossed the
    inner sleeve (found by the self-intersection check); the shortest edges do not."""
    if outer.circle and inner.circle:
        return None
    pairs = staircase(outer, inner, "distance")
    return None if is_identity(pairs, outer.count, inner.count) else pairs


def build_mesh(
    spec: Spec, *, max_vertices: int = MAX_VERTICES
) -> tuple[JointFrame, JointLayout, FloatArray, IntArray, IntArray]:
    """Frames, layout, vertices, faces and smoothing groups of a joint, unchecked.

    Solid: one surface with flat caps (genus 0). Hollow: the outer and the inner surface joined
    by rims (genus 1). See :func:`joint_layout`; the counts are resolved first
    (:func:`~.resolution.resolve`: the spec's, or from its ``tolerance``).

    Raises
    ------
    SpecError
        When the mesh would have more than ``max_vertices`` vertices (checked before it is
        allocated).
    """
    frame = joint_frame(spec)
    layout, measured = resolve(spec, frame, joint_layout, max_vertices=max_vertices)
    if measured is not None:
        layout = replace(layout, deviation=measured)
    return (frame, layout, *layout.mesh())


VOLUME_BAND = DEFAULT_VOLUME_BAND
"""The default accepted range of a joint's volume over its centreline estimate
(:func:`centreline_volume`); a spec's ``volume_band`` or ``build(volume_band=...)`` changes it.

The sample joints lie within 0.74 (``u-turn``, whose rings flatten at the apex) and 1.17
(``paper-exponential``, whose slices bulge); a joint folded into a bow-tie or pinched to a
sliver falls outside."""


def swept_volume(
    surfaces: Sequence[tuple[Segment, float]], frame: JointFrame, samples: int | None = None
) -> float:
    r"""The volume of one segment's blended cross-sections swept along its centre curve,
    :math:`\int_0^1 \sum_s \sigma_s \mathcal A_s(h_{00}(t), h_{01}(t))\,c'(t) \cdot n(t)\,dt`
    (see :func:`centreline_volume`): each section's area times the centre curve's advance
    along the section's normal :math:`n(t)` (:meth:`~.segment.Segment.ring_normals` of the
    first surface). A section carried sideways sweeps no volume: an S-offset of two circles is
    exactly the ring polygon's area times the offset along its normal.

    Evaluated on the mesh's own rows :math:`t_r` (the centre curve as the rows approximate it:
    with ``samples: 2`` the chord between the end rings) by the trapezoid rule on the area
    vectors,

    .. math:: V \approx \sum_r \tfrac12 \bigl(\mathcal A_r n_r + \mathcal A_{r+1}
              n_{r+1}\bigr) \cdot (c_{r+1} - c_r),

    a degenerate ring's normal (a zero row of :meth:`~.segment.Segment.ring_normals`) replaced
    by the chord's direction.

    Parameters
    ----------
    surfaces : sequence of (Segment, float)
        Each surface's segment and sign :math:`\sigma_s` (``+1`` outer, ``−1`` inner).
    frame : JointFrame
        Whose centre curve the cross-sections follow.
    samples : int, optional
        Rows to evaluate on; default the segment's own :attr:`~.segment.Segment.samples`.
    """
    samples = surfaces[0][0].samples if samples is None else samples
    centres, _ = frame.centre_curve(samples)
    weights = hermite_basis(np.linspace(0.0, 1.0, samples))[:, [0, 2]]
    area = sum(sign * segment.blend_areas(weights) for segment, sign in surfaces)
    chords = np.diff(centres, axis=0)
    normals = surfaces[0][0].ring_normals(samples)
    lengths = np.linalg.norm(chords, axis=1, keepdims=True)
    along = chords / np.where(lengths > 0, lengths, 1.0)
    degenerate = ~np.any(normals != 0.0, axis=1)
    normals = np.where(degenerate[:, None], np.concatenate([along, along[-1:]]), normals)
    vectors = area[:, None] * normals
    return float(np.sum((vectors[1:] + vectors[:-1]) / 2.0 * chords))


def centreline_volume(layout: JointLayout, frame: JointFrame, samples: int | None = None) -> float:
    r"""The volume a joint should have: its cross-section swept along the centre curve.

    .. math::

        V_c = \int_0^1 \mathcal A\big(h_{00}(t), h_{01}(t)\big)\,c'(t) \cdot n(t)\,dt
              + \mathcal A_s\,e_s + \mathcal A_e\,e_e,

    with :math:`c` the centre curve (:meth:`JointFrame.centre_curve`), :math:`n(t)` the unit
    normal of the rings at :math:`t` (:func:`swept_volume`), :math:`\mathcal A(a,
    b)` the area of the paired ring polygons blended by the hermite weights of the slices' end
    points (:meth:`~.segment.Segment.blend_areas`; for two circles the regular polygon of
    radius :math:`h_{00} r_s + h_{01} r_e`), :math:`\mathcal A_s, \mathcal A_e` the end ring
    polygons' areas and :math:`e_s, e_e` the sleeve lengths; for a hollow joint the inner
    surface's areas are subtracted. The integral is taken on the mesh's rows
    (:func:`swept_volume`), or on ``samples`` rows.

    Parameters
    ----------
    layout : JointLayout
    frame : JointFrame
    samples : int, optional

    Returns
    -------
    float
    """
    ends = np.array([[1.0, 0.0], [0.0, 1.0]])
    surfaces = [(layout.outer, 1.0)]
    if layout.inner is not None:
        surfaces.append((layout.inner, -1.0))
    end_areas = sum(sign * segment.blend_areas(ends) for segment, sign in surfaces)
    body = swept_volume(surfaces, frame, samples)
    return (
        body + float(end_areas[0]) * layout.start_extend + float(end_areas[1]) * layout.end_extend
    )


def locate_faces(spec: Spec, which: np.ndarray) -> str:
    """Where faces of ``spec``'s joint are, by surface, slice and sample
    (:meth:`JointLayout.locate`)."""
    _, layout, _, _, groups = build_mesh(spec)
    return layout.locate(which, groups)


def require_finite(vertices: FloatArray, what: str, source: str | None) -> None:
    """Refuse geometry that overflowed (values so large the vertices are not finite).

    Raises
    ------
    SpecError
        ``"the <what>'s geometry overflows …"``, naming ``source``.
    """
    if not np.isfinite(vertices).all():
        raise SpecError(
            "",
            f"the {what}'s geometry overflows (non-finite vertices); use smaller values",
            source,
        )


def build(
    spec: Spec | RunSpec | PartsSpec,
    *,
    check_mesh: bool = True,
    max_vertices: int = MAX_VERTICES,
    self_check: bool = True,
    volume_band: tuple[float, float] | str | None = None,
) -> Joint:
    """Build a joint, a run or a fitting from a validated spec.

    Parameters
    ----------
    spec : Spec, RunSpec or PartsSpec
        From :func:`tubejoin.load_spec` or :func:`tubejoin.spec.parse_spec`; a run gives a
        :class:`~.run.Run`, a fitting an :class:`~.parts.Assembly`, both with the same
        ``vertices``, ``faces``, ``report``, ``encode`` and ``export`` as a :class:`Joint`.
    check_mesh : bool
        Run the check (default): manifold3d status, volume sign, bodies, genus, the volume
        against its centreline estimate and, unless ``self_check`` is false, self-intersection,
        all on the vertices rounded to float32 as STL, glTF and PLY store them.
        The report is on :attr:`Joint.report`; a joint that failed it can be inspected but not
        exported.
    max_vertices : int
        Refuse (:class:`SpecError`) a joint with more vertices than this.
    self_check : bool
        Look for intersecting faces. Skipping it is faster but unsafe: a joint that passes
        through itself is then written.
    volume_band : (low, high) or "off", optional
        Accepted range of the volume over its centreline estimate, instead of the spec's
        ``volume_band`` (default :data:`VOLUME_BAND`); ``"off"`` skips that check, for a joint
        pinched on purpose.

    Returns
    -------
    Joint

    Raises
    ------
    SpecError
        For too many vertices, or values so large that the geometry is not finite.
    """
    if not isinstance(spec, Spec):  # a run or a fitting
        from .parts import build_parts
        from .run import build_run

        builder = build_run if isinstance(spec, RunSpec) else build_parts
        return builder(  # type: ignore[return-value]
            spec,
            check_mesh=check_mesh,
            max_vertices=max_vertices,
            self_check=self_check,
            volume_band=volume_band,
        )
    started = time.perf_counter()
    with np.errstate(over="ignore", invalid="ignore"):
        frame, layout, vertices, faces, groups = build_mesh(spec, max_vertices=max_vertices)
    require_finite(vertices, "joint", spec.source)
    report = None
    if check_mesh:
        report = check(
            as_stored(vertices),
            faces,
            expected_genus=1 if spec.hollow else 0,
            self_check=self_check,
            locate=lambda which: layout.locate(which, groups),
            structure=layout_structure(layout),
        )
        band = spec.volume_band if volume_band is None else volume_band
        report = check_volume(report, centreline_volume(layout, frame), band)
        if not report.passed:
            hints = [*failure_hints(spec, frame), *direction_hints(spec)]
            report = replace(report, failures=[*report.failures, *hints])
    return Joint(
        spec, frame, vertices, faces, groups, report, time.perf_counter() - started, layout
    )


def layout_structure(layout: JointLayout) -> Any:
    """The quad grids the loft made (:mod:`tubejoin.checks.structured`): they only speed up the
    self-intersection test, which verifies them against the faces."""
    shape = layout.outer_tube[1]
    if layout.inner_tube is None:
        return solid_structure(shape, layout.outer.start.circle, layout.outer.end.circle)
    rims = (
        b"" if rim is None else np.ascontiguousarray(rim, dtype=np.int64).tobytes()
        for rim in (layout.start_rim, layout.end_rim)
    )
    return hollow_structure(shape, layout.inner_tube[1], *rims)


def direction_hints(spec: Spec) -> list[str]:
    r"""Hints for a failed joint whose tube directions point away from the joint.

    Each ``direction`` points out of its own tube toward the joint, so for a joint that is not
    folded back on itself, :math:`t_s \cdot (c_e - c_s) > 0` and :math:`t_e \cdot (c_e - c_s)
    > 0` with :math:`t_e = -` ``end.direction``. A failure with either reversed is most often a
    direction given the other way round.
    """
    gap = np.subtract(spec.end.center, spec.start.center)
    hints = []
    if np.dot(spec.start.direction, gap) < 0:
        hints.append("hint: start.direction points away from the end ring")
    if np.dot(spec.end.direction, gap) > 0:
        hints.append("hint: end.direction points away from the start ring")
    if hints:
        hints.append("each direction points out of its own tube toward the joint")
    return hints


def check_volume(
    report: CheckReport, expected: float, band: tuple[float, float] | str = VOLUME_BAND
) -> CheckReport:
    """``report`` with ``expected_volume`` set and, when the exact self-intersection test did
    not run (``report.intersections`` is ``None``: ``self_check=False``, or an earlier stage
    failed), a failure when the volume over ``expected`` lies outside ``band``.

    A loft that folds passes through itself, and the exact test finds that; a mesh it passed
    is a valid solid, which the band never refuses (a bulging or pinched joint is still the
    mesh its spec describes). Without the exact test the band is the guard against folds.

    Parameters
    ----------
    report : CheckReport
    expected : float
        The centreline estimate :math:`V_c`.
    band : (low, high) or "off"
        The accepted ratio (validated like a spec's ``volume_band``); ``"off"`` only records
        ``expected``.

    Returns
    -------
    CheckReport
    """
    from ..spec.fields import OFF
    from ..spec.fields import band as valid_band
    from ..text import quantity

    band = valid_band(band, "volume_band")
    report = replace(report, expected_volume=expected)
    if band == OFF or report.status != "NoError" or not expected > 0:
        return report
    if report.intersections is not None:
        return report
    ratio = report.volume / expected
    low, high = band
    if not low <= ratio <= high:
        # widening the band cannot pass a mesh that fails another check too (a twist of 180°
        # also self-intersects), so the advice is given only when the band is all that failed
        widen = (
            "; for a joint pinched on purpose widen the band: volume_band in the spec, "
            "--volume-band"
        )
        message = (
            f"volume {quantity(report.volume)} is {ratio:.2f} × its centreline estimate "
            f"{quantity(expected)}, outside the volume band {low:g}–{high:g} (a folded or "
            f"inside-out loft{'' if report.failures else widen})"
        )
        report = replace(report, failures=[*report.failures, message])
    return report
