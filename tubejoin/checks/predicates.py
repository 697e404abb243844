r"""Exact orientation signs of points given as float64 coordinates (float32 values included).

Every decision of the self-intersection test is the sign of a determinant:

.. math::

    \operatorname{orient3d}(a, b, c, d) = \det\,[\,b - a,\; c - a,\; d - a\,], \qquad
    \operatorname{orient2d}(a, b, c) = \det\,[\,b - a,\; c - a\,],

positive when ``d`` lies on the side of the plane ``abc`` that the normal
:math:`(b - a) \times (c - a)` points to (``c`` to the left of ``a → b`` in 2-D).

**Filter.** Each determinant is first evaluated in float64. With unit roundoff
:math:`\varepsilon = 2^{-53}`, every product term of the 3 × 3 determinant passes through at most
8 rounded operations (three coordinate differences, two products, one subtraction, two additions),
so the computed value :math:`\tilde D` of the exact determinant :math:`D` of the *exact*
differences obeys

.. math:: |\tilde D - D| \le \gamma_8 \, P, \qquad \gamma_8 = \frac{8\varepsilon}{1 - 8\varepsilon}
          < 8.9 \cdot 10^{-16},

with :math:`P` the permanent (the same sum with every term's absolute value). The sign of
:math:`\tilde D` is the sign of :math:`D` whenever :math:`|\tilde D| >` :data:`ORIENT3D_BOUND`
:math:`\cdot \tilde P` (:math:`10^{-15}`, which also covers the rounding of :math:`\tilde P`
itself). The 2-D determinant has 3 rounded operations per term: :data:`ORIENT2D_BOUND`
(:math:`4.5 \cdot 10^{-16} > \gamma_3`). This is the bound of J. R. Shewchuk (1997), "Adaptive
precision floating-point arithmetic and fast robust geometric predicates", *Discrete &
Computational Geometry* 18, for this evaluation order. Coordinates stored as float32 cannot make
the products underflow (their smallest nonzero difference is :math:`2^{-149}`); a permanent
below :data:`TINY` or not finite is treated as uncertain, and a zero permanent (an exact zero,
e.g. two points sharing a coordinate plane) is trusted only when no nonzero difference is below
:data:`SMALLEST`.

**Exact fallback.** The rare rows inside the bound are evaluated exactly: every coordinate
:math:`x = m\,2^{e}` (:func:`numpy.frexp`, :math:`m 2^{53}` an integer) becomes the Python integer
:math:`x / 2^{e_{\min}}` for the smallest exponent of the batch, and the determinant is computed
in integers (numpy object arrays, vectorised over the rows). The result is the sign of the
determinant of the coordinates exactly as given: no tolerance.
"""

from __future__ import annotations

import numpy as np

from ..typed import FloatArray

ORIENT3D_BOUND = 1.0e-15
"""Relative error bound of the float64 3-D orientation determinant (see the module docstring)."""

ORIENT2D_BOUND = 4.5e-16
"""Relative error bound of the float64 2-D orientation determinant."""

TINY = 1e-280
"""Permanents below this are treated as uncertain (products could have underflowed)."""

SMALLEST = 1e-90
"""A zero permanent is trusted (every term has an exact zero factor) only when no nonzero
difference is smaller than this: products of three larger ones cannot underflow to zero."""

Signs = np.ndarray
"""(k,) int8 array of -1, 0, +1."""


def exact_integers(values: FloatArray) -> np.ndarray:
    """Finite float64 ``values`` as Python integers ``values / 2**e_min`` (object array).

    All values share one power-of-two scale, so any polynomial with integer coefficients of
    them has the sign of the same polynomial of the original values (for homogeneous ones).

    Parameters
    ----------
    values : (...) float

    Returns
    -------
    (...) object
        Python ``int`` values, exact.
    """
    values = np.asarray(values, dtype=np.float64)
    mantissa, exponent = np.frexp(values)
    whole = (mantissa * 2.0**53).astype(np.int64)  # exact: |m| < 1, 53 significant bits
    exponent = exponent.astype(np.int64) - 53
    nonzero = whole != 0
    lowest = int(exponent[nonzero].min()) if nonzero.any() else 0
    shift = np.where(nonzero, exponent - lowest, 0)
    return whole.astype(object) * np.power(np.full(shift.shape, 2, dtype=object), shift)


def _sign_of(values: np.ndarray) -> Signs:
    return ((values > 0).astype(np.int8) - (values < 0).astype(np.int8)).astype(np.int8)


def _unsure(
    value: np.ndarray, permanent: np.ndarray, bound: float, *magnitudes: np.ndarray
) -> np.ndarray:
    """Rows whose float sign is not proven: inside the bound, or a zero that may be underflow."""
    unsure = ~(np.abs(value) > bound * permanent) & ~(permanent == 0)
    unsure |= (permanent > 0) & ~(permanent > TINY)
    zero = permanent == 0
    if zero.any():
        for magnitude in magnitudes:
            small = (magnitude > 0) & (magnitude < SMALLEST)
            unsure |= zero & small.reshape(*zero.shape, -1).any(axis=-1)
    return unsure


def _det3(u: np.ndarray, v: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The 3 × 3 determinant of rows ``u, v, w`` (float or object arrays alike)."""
    return (
        (u[..., 1] * v[..., 2] - u[..., 2] * v[..., 1]) * w[..., 0]
        + (u[..., 2] * v[..., 0] - u[..., 0] * v[..., 2]) * w[..., 1]
        + (u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]) * w[..., 2]
    )


def orient3d(a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray) -> Signs:
    r"""Exact sign of :math:`\det[b - a, c - a, d - a]` for each row.

    Parameters
    ----------
    a, b, c, d : (k, 3) float

    Returns
    -------
    (k,) int8
        +1, 0 or -1.
    """
    u, v, w = b - a, c - a, d - a
    value = _det3(u, v, w)
    au, av, aw = np.abs(u), np.abs(v), np.abs(w)
    permanent = (
        (au[:, 1] * av[:, 2] + au[:, 2] * av[:, 1]) * aw[:, 0]
        + (au[:, 2] * av[:, 0] + au[:, 0] * av[:, 2]) * aw[:, 1]
        + (au[:, 0] * av[:, 1] + au[:, 1] * av[:, 0]) * aw[:, 2]
    )
    signs = _sign_of(value)
    unsure = _unsure(value, permanent, ORIENT3D_BOUND, au, av, aw)
    if unsure.any():
        signs[unsure] = orient3d_exact(a[unsure], b[unsure], c[unsure], d[unsure])
    return signs


def orient3d_exact(a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray) -> Signs:
    """:func:`orient3d` in integer arithmetic only (the fallback; also a test reference)."""
    exact = exact_integers(np.stack([a, b, c, d]))
    ea, eb, ec, ed = exact
    return _sign_of(_det3(eb - ea, ec - ea, ed - ea))


def plane_sides(
    normal: FloatArray,
    minors: FloatArray,
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    points: FloatArray,
) -> Signs:
    r"""Exact signs of :math:`\operatorname{orient3d}(a, b, c, p)` for several points per row.

    The plane's normal :math:`n = (b - a) \times (c - a)` and its absolute minors
    :math:`m_x = |u_y v_z| + |u_z v_y|` (etc.) are computed once per triangle by
    :func:`normals_and_minors`; the determinant is then :math:`n \cdot (p - a)` and its
    permanent :math:`m \cdot |p - a|` (the same evaluation order as :func:`orient3d`).

    Parameters
    ----------
    normal, minors : (k, 3) float
    a, b, c : (k, 3) float
        The plane's triangle.
    points : (k, j, 3) float

    Returns
    -------
    (k, j) int8
    """
    w = points - a[:, None, :]
    value = np.einsum("ki,kji->kj", normal, w)
    permanent = np.einsum("ki,kji->kj", minors, np.abs(w))
    signs = _sign_of(value)
    # the edges too: minors that underflowed to zero would otherwise pass as an exact zero
    edges = [np.broadcast_to(np.abs(e)[:, None, :], w.shape) for e in (b - a, c - a)]
    unsure = _unsure(
        value,
        permanent,
        ORIENT3D_BOUND,
        np.abs(w),
        np.broadcast_to(minors[:, None, :], w.shape),
        *edges,
    )
    if unsure.any():
        row, column = np.nonzero(unsure)
        signs[row, column] = orient3d_exact(a[row], b[row], c[row], points[row, column])
    return signs


def plane_sides_proven(
    normal: FloatArray, minors: FloatArray, a: FloatArray, points: FloatArray
) -> Signs:
    r"""The signs of :func:`plane_sides` that the float filter alone proves; 0 for the rest.

    The same evaluation as :func:`plane_sides` (:math:`n \cdot (p - a)` and its permanent
    :math:`m \cdot |p - a|`). A row's sign is returned where :math:`|\tilde D| >`
    :data:`ORIENT3D_BOUND` :math:`\cdot \tilde P` and :math:`\tilde P >` :data:`TINY`: a
    subset of the rows whose float sign :func:`plane_sides` trusts (it also trusts some exact
    zeros), so each nonzero sign here is the exact one. A 0 means *not proven*, never an exact
    zero; no row falls back to integers, so this is cheap enough to clear many pairs at once.

    Parameters
    ----------
    normal, minors : (k, 3) float
        From :func:`normals_and_minors` of the plane's triangle.
    a : (k, 3) float
        The triangle's first corner.
    points : (k, j, 3) float

    Returns
    -------
    (k, j) int8
        +1 or -1 where proven, 0 where not.
    """
    w = points - a[:, None, :]
    value = np.einsum("ki,kji->kj", normal, w)
    permanent = np.einsum("ki,kji->kj", minors, np.abs(w))
    proven = (np.abs(value) > ORIENT3D_BOUND * permanent) & (permanent > TINY)
    return _sign_of(np.where(proven, value, 0.0))


def normals_and_minors(triangles: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Float normals :math:`(b - a) \\times (c - a)` and absolute minors of each triangle.

    Parameters
    ----------
    triangles : (m, 3, 3) float

    Returns
    -------
    normal, minors : (m, 3) float
    """
    u = triangles[:, 1] - triangles[:, 0]
    v = triangles[:, 2] - triangles[:, 0]
    normal = np.cross(u, v)
    au, av = np.abs(u), np.abs(v)
    minors = np.stack(
        [
            au[:, 1] * av[:, 2] + au[:, 2] * av[:, 1],
            au[:, 2] * av[:, 0] + au[:, 0] * av[:, 2],
            au[:, 0] * av[:, 1] + au[:, 1] * av[:, 0],
        ],
        axis=1,
    )
    return normal, minors


def orient2d(a: FloatArray, b: FloatArray, c: FloatArray) -> Signs:
    r"""Exact sign of :math:`\det[b - a, c - a]` for each row.

    Parameters
    ----------
    a, b, c : (k, 2) float

    Returns
    -------
    (k,) int8
    """
    u, v = b - a, c - a
    left, right = u[:, 0] * v[:, 1], u[:, 1] * v[:, 0]
    value = left - right
    permanent = np.abs(left) + np.abs(right)
    signs = _sign_of(value)
    unsure = _unsure(value, permanent, ORIENT2D_BOUND, np.abs(u), np.abs(v))
    if unsure.any():
        signs[unsure] = orient2d_exact(a[unsure], b[unsure], c[unsure])
    return signs


def orient2d_exact(a: FloatArray, b: FloatArray, c: FloatArray) -> Signs:
    """:func:`orient2d` in integer arithmetic only."""
    ea, eb, ec = exact_integers(np.stack([a, b, c]))
    u, v = eb - ea, ec - ea
    return _sign_of(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
