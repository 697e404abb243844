"""Chord error of a profile's ring polygon, and the ring resolution a tolerance needs."""

from __future__ import annotations

import math

import numpy as np

from ...typed import FloatArray
from .placement import check_segments, minimum_segments, outline_of, vertex_measures
from .registry import ProfileError
from .shapes import Circle, Profile

CHORD_PROBES = 32
"""Points per interval at which :func:`chord_error` measures the curve's distance from the
polygon's edge (the largest sagitta of an arc interval is found to about 0.1 %)."""


def chord_error(profile: Profile, count: int) -> float:
    r"""The largest distance of the profile from the ``count``-vertex polygon :func:`sample` gives.

    Measured: :data:`CHORD_PROBES` points of the exact curve inside every interval, each one's
    distance to that interval's chord. A circle's is :math:`r(1 - \cos(\pi/N))`.
    """
    if isinstance(profile, Circle):
        return profile.radius * (1.0 - math.cos(math.pi / count))
    check_segments(profile, count)
    outline = outline_of(profile)
    measure, _ = vertex_measures(outline, count)
    end = np.append(measure[1:], outline.total)
    fraction = (np.arange(CHORD_PROBES) + 0.5) / CHORD_PROBES
    probes = measure[:, None] + (end - measure)[:, None] * fraction[None, :]
    curve = outline.evaluate(probes.ravel())[0].reshape(count, CHORD_PROBES, 2)
    a = outline.evaluate(measure)[0]
    b = np.roll(a, -1, axis=0)
    return float(_segment_distance(curve, a[:, None, :], b[:, None, :]).max())


def _segment_distance(points: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Distance of ``points`` from the segments ``a``–``b`` (broadcast, last axis 2)."""
    edge = b - a
    length2 = np.maximum(np.sum(edge * edge, axis=-1), 1e-300)
    t = np.clip(np.sum((points - a) * edge, axis=-1) / length2, 0.0, 1.0)
    return np.linalg.norm(points - a - t[..., None] * edge, axis=-1)


def segments_for_tolerance(profile: Profile, tolerance: float) -> int:
    r"""The fewest ring vertices whose polygon is within ``tolerance`` of the profile.

    Each curved stretch of curvature radius :math:`\rho` and turning :math:`\theta` needs
    :math:`q = \lceil \theta / (2\arccos(1 - \mathrm{tol}/\rho)) \rceil` intervals (equal chords of
    sagitta :math:`\mathrm{tol}`); flat stretches need only their corners. A circle's count is
    that formula, :math:`\lceil \pi / \arccos(1 - \mathrm{tol}/r) \rceil` (at least 3). For other
    shapes the placement rule spreads vertices by length and turning, so the starting estimate
    is the count giving every curved stretch its :math:`q` at that rule's spacing,
    :math:`\max_s q_s\,\mu_{\text{total}} / \mu_s`; it is raised until the measured
    :func:`chord_error` is within ``tolerance`` and then lowered by bisection to the least count
    that still is.

    Parameters
    ----------
    profile : Profile
    tolerance : float
        > 0, in the profile's units.

    Returns
    -------
    int
        At least :func:`minimum_segments`.
    """
    if not (isinstance(tolerance, (int, float)) and math.isfinite(tolerance) and tolerance > 0):
        raise ProfileError("tolerance", f"must be > 0, got {tolerance!r}")
    base = minimum_segments(profile)
    if isinstance(profile, Circle):
        cosine = 1.0 - tolerance / profile.radius
        if cosine <= -1.0:
            return base
        return max(base, math.ceil(math.pi / math.acos(cosine) - 1e-9))
    outline = outline_of(profile)
    if len(outline.curved) == 0:
        return base
    share, turning, radius = outline.curved.T
    half_angle = np.arccos(np.clip(1.0 - tolerance / radius, -1.0, 1.0))
    needed = np.ceil(turning / (2.0 * half_angle) - 1e-9)
    high = max(base, math.ceil(float(np.max(needed * outline.total / share))))
    while (error := chord_error(profile, high)) > tolerance:  # a few passes: error ∝ 1/N²
        high = max(high + 1, math.ceil(high * math.sqrt(error / tolerance)))
    # the equal-chord count of all curved stretches together bounds the count from below
    low = min(max(base, math.floor(float(np.sum(turning / (2.0 * half_angle))))) - 1, high - 1)
    while high - low > 1:  # bisection on the measured error
        middle = (low + high) // 2
        if chord_error(profile, middle) <= tolerance:
            high = middle
        else:
            low = middle
    return high
