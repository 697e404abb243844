r"""Building a joint: spec → frames → layout → loft → check.

:func:`build_joint` runs the geometric stages and the check and returns a :class:`Joint`;
writing is left to :meth:`Joint.export`, so a library user decides where bytes go. Besides
:func:`tubejoin.checks.check`, the joint's volume is compared with its centreline estimate
(:meth:`~.layout.JointLayout.volume`, :func:`tubejoin.checks.volume.check_volume`).
:func:`tubejoin.build` (:mod:`.build`) dispatches a joint's spec here.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..checks import CheckReport, as_stored, check
from ..checks.volume import check_volume, require_finite
from ..limits import MAX_VERTICES
from ..spec import Spec
from ..typed import FloatArray, IntArray
from .deviation import Deviation
from .hints import failure_hints
from .layout import JointLayout, joint_layout
from .output import BuiltMesh
from .resolution import resolve
from .rings import JointFrame, joint_frame
from .volume import accepted_band

__all__ = [
    "Joint",
    "build_joint",
    "build_mesh",
    "direction_hints",
    "joint_layout",
]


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
        made by :func:`build_joint`).
    double : bool
        Write the vertices as float64 where the format can (PLY); set by
        :func:`tubejoin.bridge` for a double-precision input.
    deviation : Deviation or None
        The measured distance to the smooth surface, when a tolerance chose the counts
        (:func:`~.resolution.resolve`).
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
    deviation: Deviation | None = None

    @functools.cached_property
    def texture(self) -> Any:
        """Where each vertex lies round its ring and along the centre curve, for texture
        coordinates (a :class:`~tubejoin.exchange.texture.TextureLayout`, computed on first
        use; ``None`` without a layout)."""
        return None if self.layout is None else self.layout.tube.texture()


def build_mesh(
    spec: Spec, *, max_vertices: int = MAX_VERTICES
) -> tuple[JointFrame, JointLayout, Deviation | None, FloatArray, IntArray, IntArray]:
    """Frames, layout, measured deviation, vertices, faces and smoothing groups of a joint,
    unchecked.

    Solid: one surface with flat caps (genus 0). Hollow: the outer and the inner surface joined
    by rims (genus 1). See :func:`~.layout.joint_layout`; the counts are resolved first
    (:func:`~.resolution.resolve`: the spec's, or from its ``tolerance``, which also measures
    the deviation; ``None`` without one).

    Raises
    ------
    SpecError
        When the mesh would have more than ``max_vertices`` vertices (checked before it is
        allocated).
    """
    frame = joint_frame(spec)
    layout, measured = resolve(spec, frame, max_vertices=max_vertices)
    return (frame, layout, measured, *layout.mesh())


def build_joint(
    spec: Spec,
    *,
    check_mesh: bool = True,
    max_vertices: int = MAX_VERTICES,
    self_check: bool = True,
    volume_band: tuple[float, float] | str | None = None,
) -> Joint:
    """Build a joint; parameters as :func:`tubejoin.build` (``volume_band`` ``None``: the
    spec's).

    Raises
    ------
    SpecError
        For too many vertices, or values so large that the geometry is not finite.
    """
    started = time.perf_counter()
    with np.errstate(over="ignore", invalid="ignore"):
        frame, layout, measured, vertices, faces, groups = build_mesh(
            spec, max_vertices=max_vertices
        )
    require_finite(vertices, "joint", spec.source)
    report = None
    if check_mesh:
        report = check(
            as_stored(vertices),
            faces,
            expected_genus=1 if spec.hollow else 0,
            self_check=self_check,
            locate=lambda which: layout.locate(which, groups),
            structure=layout.tube.structure(),
        )
        band = accepted_band(spec.volume_band if volume_band is None else volume_band)
        report = check_volume(report, layout.volume(frame), band)
        if not report.passed:
            hints = [*failure_hints(spec, frame), *direction_hints(spec)]
            report = replace(report, failures=[*report.failures, *hints])
    seconds = time.perf_counter() - started
    return Joint(spec, frame, vertices, faces, groups, report, seconds, layout, deviation=measured)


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
