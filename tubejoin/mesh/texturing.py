r"""The joint's texture layout: where each vertex lies round its ring and along the centre curve.

This is the mesh stage's half of texture coordinates (the exporters' half is
:mod:`tubejoin.exchange.texture`, which states what a layout must provide). For the grid layout
of :mod:`tubejoin.mesh.loft` — rows of ``segments`` vertices, the hermite rows at
:math:`t_i = i / (S - 1)` with optional stub rows before and after, then the cap centres (solid)
or the inner grid (hollow):

* ``around`` of ring vertex :math:`k` is :math:`k / N` on the outer wall and :math:`(-k / N)
  \bmod 1` on the inner wall (which faces the other way);
* ``along`` of row :math:`i` is the centre curve's arc length
  :math:`s(t_i) = \int_0^{t_i} \lVert c'(t) \rVert\,dt` (:func:`centre_arc_length`), plus the
  start stub's length :math:`e_s`, so that the first row is at 0; stub rows are at 0 and
  :math:`e_s + s(1) + e_e`;
* each wall's tile length is its mean circumference :math:`2\pi \bar r` (:math:`\bar r` the mean
  of its two radii); caps and rims use the outer wall's, projected onto their plane with the
  ring's seam as the first axis.
"""

from __future__ import annotations

import numpy as np

from ..exchange.texture import TextureLayout
from ..spec import Spec
from ..typed import FloatArray
from .rings import JointFrame

ARC_LENGTH_INTERVALS = 4096
"""Trapezoid intervals (at least) over the centre curve for :func:`centre_arc_length`; the rule's
error is :math:`O(h^2)`, about 1e-8 relative on the bundled samples."""


def centre_arc_length(frame: JointFrame, rows: int) -> FloatArray:
    r"""Arc length of the centre curve at :math:`t_i = i / (\text{rows} - 1)`.

    :math:`s(t_i) = \int_0^{t_i} \lVert c'(t) \rVert\,dt` by the trapezoid rule on a uniform grid
    that contains every :math:`t_i` (at least :data:`ARC_LENGTH_INTERVALS` intervals).

    Parameters
    ----------
    frame : JointFrame
    rows : int
        :math:`\ge 2`.

    Returns
    -------
    (rows,) float
        Starts at 0, non-decreasing.
    """
    per_row = -(-ARC_LENGTH_INTERVALS // (rows - 1))
    _, derivatives = frame.centre_curve((rows - 1) * per_row + 1)
    speed = np.linalg.norm(derivatives, axis=1)
    steps = (speed[1:] + speed[:-1]) / (2.0 * (rows - 1) * per_row)
    return np.concatenate([[0.0], np.cumsum(steps)])[::per_row]


def joint_texture(spec: Spec, frame: JointFrame) -> TextureLayout:
    """The :class:`~tubejoin.exchange.texture.TextureLayout` of a joint built by
    :func:`tubejoin.mesh.joint.build_mesh` (see the module docstring).

    Parameters
    ----------
    spec : Spec
    frame : JointFrame

    Returns
    -------
    TextureLayout
    """
    segments = spec.segments
    start_extend, end_extend = spec.start.extend, spec.end.extend
    along_rows = start_extend + centre_arc_length(frame, spec.samples)
    total = along_rows[-1] + end_extend
    along_rows = np.concatenate([[0.0] if start_extend > 0 else [], along_rows])
    along_rows = np.concatenate([along_rows, [total] if end_extend > 0 else []])
    along = np.repeat(along_rows, segments)
    around = np.tile(np.arange(segments) / segments, len(along_rows))
    outer_tile = np.pi * (spec.start.radius + spec.end.radius)
    start_origin = frame.start_center - frame.start_tangent * start_extend
    end_origin = frame.end_center + frame.end_tangent * end_extend
    start_plane = np.stack(
        [start_origin, frame.start_seam, np.cross(-frame.start_tangent, frame.start_seam)]
    )
    end_plane = np.stack([end_origin, frame.end_seam, np.cross(frame.end_tangent, frame.end_seam)])
    if spec.wall is None:  # groups: wall, start cap, end cap
        return TextureLayout(
            around=np.concatenate([around, [0.0, 0.0]]),
            along=np.concatenate([along, [0.0, total]]),
            tile=np.full(3, outer_tile),
            planes={1: start_plane, 2: end_plane},
        )
    inner_tile = outer_tile - 2.0 * np.pi * spec.wall  # groups: outer, inner, start rim, end rim
    return TextureLayout(
        around=np.concatenate([around, (-around) % 1.0]),
        along=np.concatenate([along, along]),
        tile=np.array([outer_tile, inner_tile, outer_tile, outer_tile]),
        planes={2: start_plane, 3: end_plane},
    )
