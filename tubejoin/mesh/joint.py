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
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..checks import CheckReport, check
from ..errors import SpecError
from ..geometry.hermite import hermite_basis
from ..limits import MAX_VERTICES
from ..spec import Spec
from ..spec.run import PartsSpec, RunSpec
from ..typed import FloatArray, IntArray
from .chain import split_joint_grid
from .loft import loft_hollow, loft_solid
from .output import BuiltMesh
from .rings import FRAME_SAMPLES, JointFrame, joint_frame
from .slices import add_stubs, slice_grid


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
    """

    spec: Spec
    frame: JointFrame
    vertices: FloatArray
    faces: IntArray
    groups: IntArray
    report: CheckReport | None
    seconds: float


def surface_grid(
    spec: Spec, frame: JointFrame, start_radius: float, end_radius: float
) -> FloatArray:
    """The ``(rows, segments, 3)`` grid of one surface of the joint, stubs included; an ``arc``
    joint turning more than 90° is split (:func:`~.chain.split_joint_grid`)."""
    start_ring, end_ring = frame.rings(start_radius, end_radius, spec.segments)
    grid = split_joint_grid(frame, start_ring, end_ring, start_radius, end_radius, spec.samples)
    if grid is None:
        grid = slice_grid(
            start_ring,
            end_ring,
            frame.start_tangent,
            frame.end_tangent,
            frame.bias_kind,
            frame.bias_params,
            spec.samples,
        )
    return add_stubs(
        grid, frame.start_tangent, frame.end_tangent, spec.start.extend, spec.end.extend
    )


def build_mesh(spec: Spec) -> tuple[JointFrame, FloatArray, IntArray, IntArray]:
    """Frames, vertices, faces and smoothing groups of a joint, unchecked.

    Solid: one surface of radii ``start.radius → end.radius`` with flat caps (genus 0). Hollow:
    that outer surface and an inner one of radii ``r − wall`` built with the same frames and the
    same resolved bias parameters (so the exponential ``L`` is the outer one's), joined by rims
    (genus 1).
    """
    frame = joint_frame(spec)
    outer = surface_grid(spec, frame, spec.start.radius, spec.end.radius)
    if spec.wall is None:
        vertices, faces, groups = loft_solid(outer)
    else:
        inner = surface_grid(
            spec, frame, spec.start.radius - spec.wall, spec.end.radius - spec.wall
        )
        vertices, faces, groups = loft_hollow(outer, inner)
    return frame, vertices, faces, groups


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


def polygon_area(radius: np.ndarray, segments: int) -> np.ndarray:
    r"""Area of the regular ``segments``-gon of circumradius ``radius``:
    :math:`\tfrac{N}{2} \sin(2\pi / N)\, r^2`."""
    return 0.5 * segments * np.sin(2.0 * np.pi / segments) * np.asarray(radius) ** 2


def swept_volume(
    frame: JointFrame,
    start_radius: float,
    end_radius: float,
    segments: int,
    wall: float | None = None,
    samples: int = FRAME_SAMPLES,
) -> float:
    r"""The volume of a ``segments``-gon of radius :math:`r(t)` swept along a frame's centre curve.

    .. math::

        V = \int_0^1 A(r(t))\,\lVert c'(t) \rVert\,dt,
        \qquad r(t) = h_{00}(t)\,r_s + h_{01}(t)\,r_e,

    with :math:`c` the centre curve (:meth:`JointFrame.centre_curve`), :math:`r` interpolated by
    the same hermite weights as the slices' end points and :math:`A` the area of the lofted
    ``segments``-gon (:func:`polygon_area`), with a ``wall`` :math:`A(r) - A(r - w)`. The integral
    is the trapezoid rule over ``samples`` points.
    """
    _, derivatives = frame.centre_curve(samples)
    weights = hermite_basis(np.linspace(0.0, 1.0, samples))
    radius = weights[:, 0] * start_radius + weights[:, 2] * end_radius
    swept = ring_area(radius, segments, wall) * np.linalg.norm(derivatives, axis=1)
    return float(((swept[1:] + swept[:-1]) / 2.0).sum() / (samples - 1))


def ring_area(radius: Any, segments: int, wall: float | None = None) -> Any:
    """:func:`polygon_area`, less the inner polygon's of radius ``radius − wall`` when hollow."""
    inner = 0.0 if wall is None else polygon_area(np.asarray(radius) - wall, segments)
    return polygon_area(radius, segments) - inner


def centreline_volume(spec: Spec, frame: JointFrame, samples: int = FRAME_SAMPLES) -> float:
    r"""The volume a joint should have: its cross-section swept along the centre curve.

    .. math:: V_c = V_{swept} + A(r_s)\,e_s + A(r_e)\,e_e,

    with :math:`V_{swept}` from :func:`swept_volume` and :math:`e_s, e_e` the stub lengths.

    Parameters
    ----------
    spec : Spec
    frame : JointFrame
    samples : int

    Returns
    -------
    float
    """
    area = lambda r: float(ring_area(r, spec.segments, spec.wall))  # noqa: E731
    return (
        swept_volume(frame, spec.start.radius, spec.end.radius, spec.segments, spec.wall, samples)
        + area(spec.start.radius) * spec.start.extend
        + area(spec.end.radius) * spec.end.extend
    )


def locate_faces(spec: Spec, which: np.ndarray) -> str:
    """Where faces of a joint's mesh are, by surface, slice and sample.

    Parameters
    ----------
    spec : Spec
        The joint's spec (the grid layout follows from it, see :mod:`tubejoin.mesh.loft`).
    which : (k,) int
        Face indices.

    Returns
    -------
    str
        e.g. ``"outer wall slices 10–14, samples 20–25; start cap"``. Samples count the rings of
        the joint from 0 at the start ring; stub rows are called sleeves.
    """
    which = np.unique(np.asarray(which, dtype=np.int64))
    first = int(spec.start.extend > 0)
    rows = spec.samples + first + int(spec.end.extend > 0)
    segments = spec.segments
    wall = 2 * (rows - 1) * segments
    walls = ("outer wall", "inner wall") if spec.hollow else ("wall",)
    ends = ("start rim", "end rim") if spec.hollow else ("start cap", "end cap")
    ends_size = 2 * segments if spec.hollow else segments
    parts = []
    for number, surface in enumerate(walls):
        quads = which[(which >= number * wall) & (which < (number + 1) * wall)] - number * wall
        if not len(quads):
            continue
        row, column = np.divmod(quads // 2, segments)
        sample = row - first
        text = f"{surface} slices {column.min()}–{column.max()}"
        inside = sample[(sample >= 0) & (sample < spec.samples - 1)]
        if len(inside):
            text += f", samples {inside.min()}–{inside.max() + 1}"
        if (sample < 0).any():
            text += ", start sleeve"
        if (sample >= spec.samples - 1).any():
            text += ", end sleeve"
        parts.append(text)
    offset = len(walls) * wall
    for number, name in enumerate(ends):
        low = offset + number * ends_size
        if ((which >= low) & (which < low + ends_size)).any():
            parts.append(name)
    return "; ".join(parts)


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
        frame, vertices, faces, groups = build_mesh(spec)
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
            locate=lambda which: locate_faces(spec, which),
        )
        report = check_volume(report, centreline_volume(spec, frame))
        if not report.passed:
            report = replace(report, failures=[*report.failures, *direction_hints(spec)])
    return Joint(spec, frame, vertices, faces, groups, report, time.perf_counter() - started)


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
