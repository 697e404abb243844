r"""The pipeline: spec → rings/frames → slice splines → loft → check → export.

:func:`build` runs the geometric stages and the check and returns a :class:`Joint`; writing is
left to :meth:`Joint.export`, so a library user decides where bytes go.

Besides :func:`tubejoin.checks.check`, a built joint's volume :math:`V` is compared with its
centreline estimate :math:`V_c` (:func:`centreline_volume`); a loft that folds into a bow-tie or
turns inside out can be a valid manifold at a fraction of the right volume, so a ratio
:math:`V / V_c` outside :data:`VOLUME_BAND` fails the check.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from ..checks import CheckReport, check
from ..errors import SpecError
from ..geometry.hermite import hermite_basis
from ..limits import MAX_VERTICES
from ..spec import Spec
from ..spec.run import PartsSpec, RunSpec
from ..typed import FloatArray, IntArray
from .chain import split_joint_segments
from .layout import JointLayout
from .loft import identity_pairs
from .output import BuiltMesh
from .rings import FRAME_SAMPLES, JointFrame, joint_frame
from .sections import Section, circle_section
from .segment import Segment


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
    """

    spec: Spec
    frame: JointFrame
    vertices: FloatArray
    faces: IntArray
    groups: IntArray
    report: CheckReport | None
    seconds: float
    layout: JointLayout | None = None


def end_sections(
    spec: Spec, frame: JointFrame, start_segments: int, end_segments: int, *, inner: bool = False
) -> tuple[Section, Section]:
    """The start and end sections of the joint's outer (or, for a hollow joint, inner) surface.

    A circle end is the historical ring (:func:`~.sections.circle_section`); the inner circle
    has radius :math:`r - w`.
    """
    wall = spec.wall if inner and spec.wall is not None else 0.0
    return (
        circle_section(
            spec.start.radius - wall,
            start_segments,
            frame.start_center,
            frame.start_tangent,
            frame.start_seam,
        ),
        circle_section(
            spec.end.radius - wall,
            end_segments,
            frame.end_center,
            frame.end_tangent,
            frame.end_seam,
        ),
    )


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
    also the inner segment between the inner sections, built with the same frames and the same
    resolved bias parameters (so the exponential ``L`` is the outer one's), and rims joining
    each outer ring to the inner ring of its end. An ``arc`` joint turning more than 90° is
    lofted from its pieces (:func:`~.chain.split_joint_segments`).
    """
    start_segments = spec.segments if start_segments is None else start_segments
    end_segments = spec.segments if end_segments is None else end_segments
    samples = spec.samples if samples is None else samples

    def segment(start: Section, end: Section) -> Segment:
        pairs = staircase(start, end)
        return Segment(start, end, pairs, frame.bias_kind, frame.bias_params, samples)

    def pieces(whole: Segment) -> tuple[Segment, ...]:
        split = split_joint_segments(frame, whole.start, whole.end, samples)
        return () if split is None or start_segments != end_segments else tuple(split)

    outer = segment(*end_sections(spec, frame, start_segments, end_segments))
    inner = None
    if spec.wall is not None:
        inner = segment(*end_sections(spec, frame, start_segments, end_segments, inner=True))
    return JointLayout(
        outer,
        inner,
        start_extend=spec.start.extend,
        end_extend=spec.end.extend,
        outer_pieces=pieces(outer),
        inner_pieces=() if inner is None else pieces(inner),
    )


def staircase(start: Section, end: Section) -> IntArray:
    """The slices' pairs from ``start`` to ``end``: the identity for equal vertex counts."""
    if start.count == end.count:
        return identity_pairs(start.count)
    raise NotImplementedError("different vertex counts")


def build_mesh(spec: Spec) -> tuple[JointFrame, JointLayout, FloatArray, IntArray, IntArray]:
    """Frames, layout, vertices, faces and smoothing groups of a joint, unchecked.

    Solid: one surface with flat caps (genus 0). Hollow: the outer and the inner surface joined
    by rims (genus 1). See :func:`joint_layout`.
    """
    frame = joint_frame(spec)
    layout = joint_layout(spec, frame)
    return (frame, layout, *layout.mesh())


def check_size(spec: Spec, max_vertices: int = MAX_VERTICES) -> None:
    """Refuse a spec whose mesh would exceed ``max_vertices``, before allocating it.

    Raises
    ------
    SpecError
        Naming ``segments`` and the cap.
    """
    count = spec.vertex_count
    if count > max_vertices:
        raise SpecError(
            "segments",
            f"{spec.segments} segments × {spec.samples} samples make {count:,} vertices, more "
            f"than the cap of {max_vertices:,} (raise it with --max-vertices)",
            spec.source,
        )


VOLUME_BAND = (0.5, 1.5)
"""Accepted range of a joint's volume over its centreline estimate (:func:`centreline_volume`).

The sample joints lie within 0.65 (``u-turn``, whose rings flatten at the apex) and 1.17
(``paper-exponential``); a joint folded into a bow-tie or turned inside out falls outside."""


def swept_volume(
    surfaces: Sequence[tuple[Segment, float]], frame: JointFrame, samples: int = FRAME_SAMPLES
) -> float:
    r"""The volume of one segment's blended cross-sections swept along its centre curve,
    :math:`\int_0^1 \sum_s \sigma_s \mathcal A_s(h_{00}(t), h_{01}(t))\,\lVert c'(t) \rVert\,dt`
    by the trapezoid rule (see :func:`centreline_volume`).

    Parameters
    ----------
    surfaces : sequence of (Segment, float)
        Each surface's segment and sign :math:`\sigma_s` (``+1`` outer, ``−1`` inner).
    frame : JointFrame
        Whose centre curve the cross-sections follow.
    samples : int
    """
    _, derivatives = frame.centre_curve(samples)
    weights = hermite_basis(np.linspace(0.0, 1.0, samples))[:, [0, 2]]
    area = sum(sign * segment.blend_areas(weights) for segment, sign in surfaces)
    swept = area * np.linalg.norm(derivatives, axis=1)
    return float(((swept[1:] + swept[:-1]) / 2.0).sum() / (samples - 1))


def centreline_volume(
    layout: JointLayout, frame: JointFrame, samples: int = FRAME_SAMPLES
) -> float:
    r"""The volume a joint should have: its cross-section swept along the centre curve.

    .. math::

        V_c = \int_0^1 \mathcal A\big(h_{00}(t), h_{01}(t)\big)\,\lVert c'(t) \rVert\,dt
              + \mathcal A_s\,e_s + \mathcal A_e\,e_e,

    with :math:`c` the centre curve (:meth:`JointFrame.centre_curve`), :math:`\mathcal A(a,
    b)` the area of the paired ring polygons blended by the hermite weights of the slices' end
    points (:meth:`~.segment.Segment.blend_areas`; for two circles the regular polygon of
    radius :math:`h_{00} r_s + h_{01} r_e`), :math:`\mathcal A_s, \mathcal A_e` the end ring
    polygons' areas and :math:`e_s, e_e` the sleeve lengths; for a hollow joint the inner
    surface's areas are subtracted. The integral is the trapezoid rule over ``samples`` points.

    Parameters
    ----------
    layout : JointLayout
    frame : JointFrame
    samples : int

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


def build(
    spec: Spec | RunSpec | PartsSpec,
    *,
    check_mesh: bool = True,
    max_vertices: int = MAX_VERTICES,
    self_check: bool = True,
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
            spec, check_mesh=check_mesh, max_vertices=max_vertices, self_check=self_check
        )
    check_size(spec, max_vertices)
    started = time.perf_counter()
    with np.errstate(over="ignore", invalid="ignore"):
        frame, layout, vertices, faces, groups = build_mesh(spec)
    if not np.isfinite(vertices).all():
        raise SpecError(
            "",
            "the joint's geometry overflows (non-finite vertices); use smaller values",
            spec.source,
        )
    report = None
    if check_mesh:
        # check the coordinates as the formats store them (float32), not as computed: a wall
        # thinner than float32 can resolve passes in float64 and intersects once written
        report = check(
            vertices.astype(np.float32).astype(np.float64),
            faces,
            expected_genus=1 if spec.hollow else 0,
            self_check=self_check,
            locate=lambda which: layout.locate(which, groups),
        )
        report = check_volume(report, centreline_volume(layout, frame))
        if not report.passed:
            report = replace(report, failures=[*report.failures, *direction_hints(spec)])
    return Joint(
        spec, frame, vertices, faces, groups, report, time.perf_counter() - started, layout
    )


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


def check_volume(report: CheckReport, expected: float) -> CheckReport:
    """``report`` with ``expected_volume`` set and a failure when outside :data:`VOLUME_BAND`.

    Parameters
    ----------
    report : CheckReport
    expected : float
        The centreline estimate :math:`V_c`.

    Returns
    -------
    CheckReport
    """
    report = replace(report, expected_volume=expected)
    if report.status != "NoError" or not expected > 0:
        return report
    ratio = report.volume / expected
    low, high = VOLUME_BAND
    if not low <= ratio <= high:
        message = (
            f"volume {report.volume:.6g} is {ratio:.2f} × its centreline estimate "
            f"{expected:.6g}, outside {low}–{high} (folded or inside-out loft)"
        )
        report = replace(report, failures=[*report.failures, message])
    return report
