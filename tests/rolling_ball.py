"""An independent rolling-ball construction for two straight cylinders (imports nothing from
tubejoin).

The ball centres are the intersection of the two cylinders offset by ``R``: round cylinder B,
``c(t, s) = o_B + s a_B + (r_B + R) w(t)``, and ``|c - o_A|`` perpendicular to ``a_A`` equals
``r_A + R`` — a quadratic in ``s``, solved in closed form for dense ``t``. The ball envelope's
distance from a point is then its distance from the nearest centre, less ``R``.
"""

from __future__ import annotations

import numpy as np


def _unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _perpendicular(v, axis):
    return v - (v @ axis)[..., None] * axis


def ball_centres(
    a_origin, a_axis, a_radius, b_origin, b_axis, b_radius, ball, *, s_range, count=20000
):
    """``(k, 3)`` ball centres on the crease of cylinders A and B (infinite, straight), the roots
    ``s`` of the quadratic kept within ``s_range`` along B."""
    a_axis, b_axis = _unit(a_axis), _unit(b_axis)
    e1 = _unit(np.cross(b_axis, [0.3, 0.5, 0.7]))
    e2 = np.cross(b_axis, e1)
    t = np.linspace(0, 2 * np.pi, count, endpoint=False)
    w = np.cos(t)[:, None] * e1 + np.sin(t)[:, None] * e2
    p0 = np.asarray(b_origin, float) - np.asarray(a_origin, float) + (b_radius + ball) * w
    q0, q1 = _perpendicular(p0, a_axis), _perpendicular(b_axis, a_axis)
    a = q1 @ q1
    b = 2 * q0 @ q1
    c = np.einsum("kc,kc->k", q0, q0) - (a_radius + ball) ** 2
    root = np.sqrt(np.maximum(b * b - 4 * a * c, 0))
    centres = []
    for s in ((-b - root) / (2 * a), (-b + root) / (2 * a)):
        keep = (s >= s_range[0]) & (s <= s_range[1]) & (b * b - 4 * a * c >= 0)
        points = np.asarray(b_origin, float) + s[:, None] * b_axis + (b_radius + ball) * w
        centres.append(points[keep])
    return np.vstack(centres)


def envelope_distance(points, centres, ball, chunk=512):
    """``(n,)`` distance of points from the envelope: nearest centre's distance less ``R``."""
    out = np.empty(len(points))
    for start in range(0, len(points), chunk):
        block = points[start : start + chunk]
        distance = np.linalg.norm(block[:, None] - centres[None], axis=2).min(axis=1)
        out[start : start + chunk] = distance - ball
    return out


def cylinder_distance(points, origin, axis, radius):
    """``(n,)`` signed distance of points from an infinite cylinder's surface."""
    axis = _unit(axis)
    offsets = _perpendicular(points - np.asarray(origin, float), axis)
    return np.linalg.norm(offsets, axis=1) - radius


def curve_length(centres):
    """Length of the crease's ball-centre curve (nearest-neighbour chain of its samples)."""
    steps = np.linalg.norm(np.diff(centres, axis=0), axis=1)
    return float(steps[steps < 10 * np.median(steps)].sum())


def arc_angles(centres, a_axis, b_origin, b_axis):
    """``(k,)`` angle between the two tubes' normals at the contacts of each ball centre (both
    cylinders through the origin of A's axis direction ``a_axis``; B's axis from ``b_origin``)."""
    a_axis, b_axis = _unit(a_axis), _unit(b_axis)
    n_a = _unit(_perpendicular(centres, a_axis))
    n_b = _unit(_perpendicular(centres - np.asarray(b_origin, float), b_axis))
    return np.arccos(np.clip(np.einsum("kc,kc->k", n_a, n_b), -1, 1))


def cubic_arc_error(angle, samples=4001):
    """Largest radial error over the radius of the cubic with end tangents of length
    ``4 tan(angle/4)`` along the unit circle's tangents (the standard cubic arc)."""
    t = np.linspace(0, 1, samples)[:, None]
    p0, p1 = np.array([1.0, 0]), np.array([np.cos(angle), np.sin(angle)])
    length = 4 * np.tan(angle / 4)
    m0, m1 = length * np.array([0, 1.0]), length * np.array([-np.sin(angle), np.cos(angle)])
    points = (
        (2 * t**3 - 3 * t**2 + 1) * p0
        + (t**3 - 2 * t**2 + t) * m0
        + (-2 * t**3 + 3 * t**2) * p1
        + (t**3 - t**2) * m1
    )
    return float(np.abs(np.linalg.norm(points, axis=1) - 1).max())
