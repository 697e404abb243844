r"""Likely causes of a joint that failed its check, when they can be read off the spec.

A failure names the check and where the mesh is wrong; these say why, in the terms of the spec:

* **A bend tighter than the tube.** The centre curve :math:`c(t)` bends with radius
  :math:`R(t) = \lVert c' \rVert^3 / \lVert c' \times c'' \rVert`; where it is smaller than the
  tube radius :math:`r(t) = h_{00}(t)\,r_s + h_{01}(t)\,r_e` the inner wall folds through
  itself.
* **Overlapping tubes.** End rings whose centres are closer than the sum of their radii.
* **Tangents much longer than the chord.** A hermite segment whose end tangents are more than
  three times its chord :math:`d = \lVert c_e - c_s \rVert` loops (for collinear tangents it
  turns back exactly beyond :math:`3d`), so its slices loop too.
"""

from __future__ import annotations

import numpy as np

from ..geometry.hermite import hermite_basis, hermite_derivatives
from ..spec import Spec
from ..text import quantity
from ..typed import FloatArray
from .rings import FRAME_SAMPLES, JointFrame

LOOPING_RATIO = 3.0
"""Tangent length over chord beyond which a hermite segment loops."""


def hermite_second_derivatives(
    p0: FloatArray, m0: FloatArray, p1: FloatArray, m1: FloatArray, t: FloatArray
) -> FloatArray:
    r""":math:`c''(t) = (12t - 6)\,p_0 + (6t - 4)\,m_0 + (6 - 12t)\,p_1 + (6t - 2)\,m_1`.

    Parameters
    ----------
    p0, m0, p1, m1 : (3,) float
    t : (s,) float

    Returns
    -------
    (s, 3) float
    """
    t = np.asarray(t, dtype=np.float64)[:, None]
    return (12 * t - 6) * p0 + (6 * t - 4) * m0 + (6 - 12 * t) * p1 + (6 * t - 2) * m1


def failure_hints(spec: Spec, frame: JointFrame, samples: int = FRAME_SAMPLES) -> list[str]:
    """``hint: …`` lines for the causes of a failed check that the spec shows (see above)."""
    start, end = frame.start_center, frame.end_center
    m0, m1 = frame.bias.tangents(start, end, frame.start_tangent, frame.end_tangent)
    hints = []
    t = np.linspace(0.0, 1.0, samples)
    first = hermite_derivatives(start, m0, end, m1, t)
    second = hermite_second_derivatives(start, m0, end, m1, t)
    speed = np.linalg.norm(first, axis=1)
    bending = np.linalg.norm(np.cross(first, second), axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        bend_radius = np.where(bending > 0, speed**3 / bending, np.inf)
    weights = hermite_basis(t)
    tube_radius = weights[:, 0] * spec.start.size + weights[:, 2] * spec.end.size
    worst = int(np.argmin(bend_radius / tube_radius))
    if bend_radius[worst] < tube_radius[worst]:
        hints.append(
            f"hint: the centre line bends with radius {quantity(bend_radius[worst], 2)} at "
            f"t = {t[worst]:.2f}, smaller than the tube radius "
            f"{quantity(tube_radius[worst], 3)}: the inner wall folds"
        )
    chord = float(np.linalg.norm(end - start))
    radii = spec.start.size + spec.end.size
    if chord < radii:
        hints.append(
            f"hint: the ring centres are {quantity(chord, 3)} apart, less than the two radii "
            f"together ({quantity(spec.start.size, 3)} + {quantity(spec.end.size, 3)}): the "
            "tubes overlap"
        )
    longest = max(float(np.linalg.norm(m0)), float(np.linalg.norm(m1)))
    if chord > 0 and longest > LOOPING_RATIO * chord:
        hints.append(
            f"hint: tangents {longest / chord:.0f}× the chord: the slices loop (a smaller bias "
            "length or scale)"
        )
    return hints
