r"""Volume estimates: a built mesh's cross-sections swept along its centre curves.

What a joint should enclose is :meth:`tubejoin.mesh.layout.JointLayout.volume`, what a run
should is :meth:`tubejoin.mesh.tube.TubeLayout.volume`: sums of :func:`swept_volume` over
segments.
:func:`tubejoin.checks.volume.check_volume` compares the mesh's volume with them, in the band
:func:`accepted_band` validates.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..geometry.hermite import hermite_basis
from ..spec.fields import band
from .rings import JointFrame
from .segment import Segment


def accepted_band(value: Any) -> tuple[float, float] | None:
    """A ``volume_band`` (``[low, high]`` or ``"off"``) validated as the spec's field is, for
    :func:`tubejoin.checks.volume.check_volume`: ``None`` for ``"off"``.

    Raises
    ------
    SpecError
        Naming ``volume_band``.
    """
    checked = band(value, "volume_band")
    return None if isinstance(checked, str) else checked


def swept_volume(
    surfaces: Sequence[tuple[Segment, float]], frame: JointFrame, samples: int | None = None
) -> float:
    r"""The volume of one segment's blended cross-sections swept along its centre curve,
    :math:`\int_0^1 \sum_s \sigma_s \mathcal A_s(h_{00}(t), h_{01}(t))\,c'(t) \cdot n(t)\,dt`
    (see :meth:`~.layout.JointLayout.volume`): each section's area times the centre curve's advance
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
    centers, _ = frame.center_curve(samples)
    weights = hermite_basis(np.linspace(0.0, 1.0, samples))[:, [0, 2]]
    area = sum(sign * segment.blend_areas(weights) for segment, sign in surfaces)
    chords = np.diff(centers, axis=0)
    normals = surfaces[0][0].ring_normals(samples)
    lengths = np.linalg.norm(chords, axis=1, keepdims=True)
    along = chords / np.where(lengths > 0, lengths, 1.0)
    degenerate = ~np.any(normals != 0.0, axis=1)
    normals = np.where(degenerate[:, None], np.concatenate([along, along[-1:]]), normals)
    vectors = area[:, None] * normals
    return float(np.sum((vectors[1:] + vectors[:-1]) / 2.0 * chords))
