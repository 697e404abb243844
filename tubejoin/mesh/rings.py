r"""Stage 2: the two end rings of a joint and their frames.

The start frame is :math:`(t_s, u_s)` with :math:`t_s` = ``start.direction`` and :math:`u_s` the
spec's ``seam`` projected into the start ring's plane (default:
:func:`~tubejoin.geometry.frames.default_seam`).
The end frame is :math:`(t_e, u_e)` with :math:`t_e = -` ``end.direction`` (the travel direction:
see :mod:`~..geometry.bias`) and :math:`u_e` the start seam carried along the *centre curve* — the
hermite from ``start.center`` to ``end.center`` under the joint's own bias rule — by a
rotation-minimizing frame, then turned by ``twist`` degrees counter-clockwise about :math:`t_e`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ..geometry.bias import RULES, ResolvedBias
from ..geometry.frames import (
    default_seam,
    minimal_rotation,
    project_to_plane,
    rotate_about,
    rotation_minimizing_frames,
)
from ..geometry.hermite import hermite_derivatives, hermite_points, normalize
from ..typed import FloatArray

if TYPE_CHECKING:
    from ..spec import Spec

FRAME_SAMPLES = 257
"""Samples of the centre curve used to transport the frame; independent of ``spec.samples`` so
that the end ring does not move when the mesh resolution changes. Double reflection is fourth-order
accurate: on the skewed sample the end seam moves by 1e-11 between 257 and 1025 samples."""


@dataclass(frozen=True)
class JointFrame:
    """Everything about a joint's two ends that the slices need.

    Attributes
    ----------
    start_center, end_center : (3,) float
    start_tangent, end_tangent : (3,) float
        :math:`t_s` and :math:`t_e`, unit travel directions.
    start_seam, end_seam : (3,) float
        :math:`u_s \\perp t_s` and :math:`u_e \\perp t_e`, unit: the direction of vertex 0.
    bias : ResolvedBias
        The rule with every default resolved (e.g. the exponential ``L``).
    """

    start_center: FloatArray
    end_center: FloatArray
    start_tangent: FloatArray
    end_tangent: FloatArray
    start_seam: FloatArray
    end_seam: FloatArray
    bias: ResolvedBias

    def center_curve(self, samples: int = FRAME_SAMPLES) -> tuple[FloatArray, FloatArray]:
        """Points and derivatives of the centre hermite at ``t = i / (samples - 1)``.

        Returns
        -------
        points, derivatives : (samples, 3) float
        """
        m0, m1 = self.bias.tangents(
            self.start_center, self.end_center, self.start_tangent, self.end_tangent
        )
        t = np.linspace(0.0, 1.0, samples)
        ends = (self.start_center, m0, self.end_center, m1)
        return hermite_points(*ends, t), hermite_derivatives(*ends, t)


def transported_seam(
    points: FloatArray,
    derivatives: FloatArray,
    start_seam: FloatArray,
    start_tangent: FloatArray,
    end_tangent: FloatArray,
) -> FloatArray:
    """Carry ``start_seam`` from the start ring's plane along a sampled curve into the end ring's.

    The curve's own tangents drive a rotation-minimizing frame. Where the curve does not leave
    along ``start_tangent`` or arrive along ``end_tangent`` (the ``catmull-rom`` rule's tangents
    are off the tube axes), the frame is turned between the two by the minimal rotation at that
    end.

    Parameters
    ----------
    points, derivatives : (n, 3) float
    start_seam : (3,) float, unit, perpendicular to ``start_tangent``
    start_tangent, end_tangent : (3,) float, unit

    Returns
    -------
    (3,) float
        Unit, perpendicular to ``end_tangent``.
    """
    tangents = normalize(derivatives)
    seam = minimal_rotation(start_tangent, tangents[0]) @ start_seam
    carried = rotation_minimizing_frames(points, tangents, seam)[-1]
    carried = minimal_rotation(tangents[-1], end_tangent) @ carried
    return project_to_plane(carried, end_tangent)


def segment_frame(
    start_center: FloatArray,
    end_center: FloatArray,
    start_tangent: FloatArray,
    end_tangent: FloatArray,
    start_seam: FloatArray,
    bias: ResolvedBias,
) -> JointFrame:
    """The frame of one segment between two placed rings: ``start_seam`` carried to the end
    ring along the segment's centre curve (:func:`transported_seam`), no twist.

    Parameters
    ----------
    start_center, end_center : (3,) float
    start_tangent, end_tangent : (3,) float, unit travel directions
    start_seam : (3,) float, unit, perpendicular to ``start_tangent``
    bias : ResolvedBias
    """
    provisional = JointFrame(  # the centre curve needs no end seam; it is filled in below
        start_center=np.asarray(start_center, dtype=np.float64),
        end_center=np.asarray(end_center, dtype=np.float64),
        start_tangent=start_tangent,
        end_tangent=end_tangent,
        start_seam=start_seam,
        end_seam=start_seam,
        bias=bias,
    )
    points, derivatives = provisional.center_curve()
    end_seam = transported_seam(points, derivatives, start_seam, start_tangent, end_tangent)
    return replace(provisional, end_seam=end_seam)


def joint_frame(spec: Spec) -> JointFrame:
    """The frame of both ends of ``spec``'s joint (see the module docstring)."""
    start_tangent = normalize(spec.start.direction)
    end_tangent = -normalize(spec.end.direction)
    start_seam = (
        default_seam(start_tangent)
        if spec.seam is None
        else project_to_plane(spec.seam, start_tangent)
    )
    bias = RULES[spec.bias.kind].resolve(
        spec.bias.params, mean_radius=(spec.start.size + spec.end.size) / 2.0
    )
    frame = segment_frame(
        np.asarray(spec.start.center, dtype=np.float64),
        np.asarray(spec.end.center, dtype=np.float64),
        start_tangent,
        end_tangent,
        start_seam,
        bias,
    )
    return replace(
        frame, end_seam=rotate_about(frame.end_seam, end_tangent, np.radians(spec.twist))
    )
