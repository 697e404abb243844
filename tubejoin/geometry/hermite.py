r"""Cubic hermite segments and tangent constructions.

A cubic hermite segment from :math:`p_0` to :math:`p_1` with end tangents :math:`m_0, m_1` is

.. math::

    p(t) = (2t^3 - 3t^2 + 1)\,p_0 + (t^3 - 2t^2 + t)\,m_0
         + (-2t^3 + 3t^2)\,p_1 + (t^3 - t^2)\,m_1, \qquad t \in [0, 1].

Catmull–Rom and the "automatically biased" tangents of S. Williams (2007) are two ways of
choosing :math:`m`; both are expressed here through :func:`biased_tangent`, which keeps the
tangent's *direction* and its *length* (the bias) apart: :math:`m = \hat d \, \beta`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..typed import FloatArray

_BASIS = np.array(
    [
        # t^3, t^2, t, 1
        [2.0, -3.0, 0.0, 1.0],  # h00, weight of p0
        [1.0, -2.0, 1.0, 0.0],  # h10, weight of m0
        [-2.0, 3.0, 0.0, 0.0],  # h01, weight of p1
        [1.0, -1.0, 0.0, 0.0],  # h11, weight of m1
    ]
)
_BASIS.flags.writeable = False


def hermite_basis(t: ArrayLike) -> FloatArray:
    r"""The four cubic hermite basis functions at parameters ``t``.

    Parameters
    ----------
    t : (s,) float
        Curve parameters, normally in ``[0, 1]``.

    Returns
    -------
    (s, 4) float
        Columns :math:`h_{00}, h_{10}, h_{01}, h_{11}`, the weights of :math:`p_0, m_0, p_1,
        m_1`: :math:`h_{00} = 2t^3 - 3t^2 + 1`, :math:`h_{10} = t^3 - 2t^2 + t`,
        :math:`h_{01} = -2t^3 + 3t^2`, :math:`h_{11} = t^3 - t^2`.
    """
    t = np.asarray(t, dtype=np.float64)
    powers = np.stack([t**3, t**2, t, np.ones_like(t)], axis=-1)
    return powers @ _BASIS.T


def hermite_basis_derivative(t: ArrayLike) -> FloatArray:
    r"""Derivatives :math:`dh/dt` of the four basis functions at ``t``.

    Parameters
    ----------
    t : (s,) float

    Returns
    -------
    (s, 4) float
        :math:`6t^2 - 6t`, :math:`3t^2 - 4t + 1`, :math:`-6t^2 + 6t`, :math:`3t^2 - 2t`.
    """
    t = np.asarray(t, dtype=np.float64)
    powers = np.stack([3 * t**2, 2 * t, np.ones_like(t), np.zeros_like(t)], axis=-1)
    return powers @ _BASIS.T


def hermite_points(
    p0: ArrayLike, m0: ArrayLike, p1: ArrayLike, m1: ArrayLike, t: ArrayLike
) -> FloatArray:
    """Evaluate many hermite segments at the same parameters.

    Parameters
    ----------
    p0, m0, p1, m1 : (k, 3) float
        Start points, start tangents, end points and end tangents of ``k`` segments
        (a single ``(3,)`` segment is accepted too).
    t : (s,) float
        Parameters at which every segment is sampled.

    Returns
    -------
    (s, k, 3) float
        ``out[i, k]`` is segment ``k`` at ``t[i]`` (``(s, 3)`` for a single segment).
    """
    controls = np.stack(np.broadcast_arrays(p0, m0, p1, m1), axis=-2).astype(np.float64)
    basis = hermite_basis(t)
    return np.einsum("sj,...jc->s...c", basis, controls)


def hermite_derivatives(
    p0: ArrayLike, m0: ArrayLike, p1: ArrayLike, m1: ArrayLike, t: ArrayLike
) -> FloatArray:
    """Derivatives ``dp/dt`` of many hermite segments; shapes as :func:`hermite_points`."""
    controls = np.stack(np.broadcast_arrays(p0, m0, p1, m1), axis=-2).astype(np.float64)
    basis = hermite_basis_derivative(t)
    return np.einsum("sj,...jc->s...c", basis, controls)


def normalize(vectors: ArrayLike) -> FloatArray:
    """Unit vectors along ``vectors``.

    Parameters
    ----------
    vectors : (..., 3) float

    Returns
    -------
    (..., 3) float
        ``vectors / ‖vectors‖``; a zero vector stays zero (no division by zero).
    """
    vectors = np.asarray(vectors, dtype=np.float64)
    norms = np.linalg.norm(vectors, axis=-1, keepdims=True)
    return np.divide(vectors, norms, out=np.zeros_like(vectors), where=norms > 0)


def biased_tangent(direction: ArrayLike, bias: ArrayLike) -> FloatArray:
    r"""A tangent whose direction and length are chosen separately.

    .. math:: m = \frac{d}{\lVert d \rVert}\,\beta

    Parameters
    ----------
    direction : (..., 3) float
        Any vector along the wanted tangent (it is normalised here).
    bias : (...,) float
        The tangent length :math:`\beta`.

    Returns
    -------
    (..., 3) float
    """
    return normalize(direction) * np.asarray(bias, dtype=np.float64)[..., None]
