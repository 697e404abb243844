r"""Inside or outside a closed mesh: the generalized winding number.

For a point :math:`x` and a closed, outward-wound triangle mesh, the winding number is the sum of
the signed solid angles its triangles subtend, over :math:`4\pi`:

.. math:: w(x) = \frac{1}{4\pi} \sum_f \Omega_f(x), \qquad
          \tan\frac{\Omega_f}{2} = \frac{a \cdot (b \times c)}
          {\lvert a\rvert\lvert b\rvert\lvert c\rvert + (a \cdot b)\lvert c\rvert
          + (b \cdot c)\lvert a\rvert + (c \cdot a)\lvert b\rvert}

with :math:`a, b, c` the triangle's corners relative to :math:`x` (Van Oosterom & Strackee 1983).
:math:`w = 1` inside, :math:`0` outside. trimesh's ``contains`` answers the same question by ray
casting, which needs an optional ray backend; this is one vectorised sum per point (the points
are a fitting's few tube ends).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..typed import FloatArray


def winding_numbers(points: ArrayLike, vertices: ArrayLike, faces: ArrayLike) -> FloatArray:
    """Winding number of each point with respect to a closed mesh.

    Parameters
    ----------
    points : (p, 3) float
    vertices : (n, 3) float
    faces : (m, 3) int
        Outward wound.

    Returns
    -------
    (p,) float
        About 1 for points inside, 0 outside.
    """
    corners = np.asarray(vertices, dtype=np.float64)[np.asarray(faces)]  # (m, 3, 3)
    return np.array([_winding(corners - point) for point in np.asarray(points, dtype=np.float64)])


def _winding(relative: FloatArray) -> float:
    """Winding number of the origin; ``relative`` (m, 3, 3): each face's corners."""
    a, b, c = relative[:, 0], relative[:, 1], relative[:, 2]
    la, lb, lc = (np.linalg.norm(v, axis=1) for v in (a, b, c))
    numerator = np.einsum("ij,ij->i", a, np.cross(b, c))
    denominator = (
        la * lb * lc
        + np.einsum("ij,ij->i", a, b) * lc
        + np.einsum("ij,ij->i", b, c) * la
        + np.einsum("ij,ij->i", c, a) * lb
    )
    return float(2.0 * np.arctan2(numerator, denominator).sum() / (4.0 * np.pi))
