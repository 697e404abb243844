"""The inward offset of a profile: the inner profile of a hollow wall."""

from __future__ import annotations

import math

import numpy as np

from ...typed import FloatArray
from ..polygon2d import first_crossing, signed_area
from .registry import ProfileError
from .shapes import Circle, Ellipse, Points, Polygon, Profile, Rectangle


def offset(profile: Profile, wall: float) -> Profile:
    r"""The profile moved inward by ``wall`` along its normals (the inner profile of a wall).

    ``circle``: :math:`r - w`. ``rectangle``: :math:`w - 2\,\text{wall}`,
    :math:`h - 2\,\text{wall}`, corner :math:`\max(c - \text{wall}, 0)` (a corner arc smaller than
    the wall becomes a sharp mitre). ``polygon``: circumradius :math:`R - \text{wall}/\cos(\pi/n)`
    (the apothem shrinks by the wall). ``ellipse``: the exact parallel curve
    :math:`p(\tau) - \text{wall}\,n(\tau)` (not an ellipse), its swallowtails cut off at two
    corners when the wall exceeds the smallest curvature radius (see :class:`Ellipse`): the
    points at distance :math:`\ge` ``wall`` from the outside. ``points``: every edge moved
    inward by ``wall``, joined with mitres, vertex :math:`k` at

    .. math:: q_k = p_k - \text{wall}\,\frac{n_{k-1} + n_k}{1 + n_{k-1} \cdot n_k}

    for the outward unit normals :math:`n` of the edges before and after it — so vertex 0 (the
    seam) and every given point keep their index, except that an edge between two convex corners
    which the wall uses up is dropped and its neighbours meet (convex corners are then exactly
    the points at distance :math:`\ge` ``wall``; a reflex corner's mitre lies a little farther
    in than the rounded set). The seam stays on the same ray for the centred shapes; for
    ``points``, vertex 0 is the offset of the first point (or of the corner it merged into).

    Raises
    ------
    ProfileError
        Field ``"wall"`` if ``wall`` is not > 0, or the offset vanishes (a side, the radius, the
        apothem or the ellipse's smaller semi-axis used up) or splits / turns inside out (an
        edge reverses, or the offset polygon intersects itself).
    """
    if not (isinstance(wall, (int, float)) and math.isfinite(wall) and wall > 0):
        raise ProfileError("wall", f"must be > 0, got {wall!r}")

    def vanishes(what: str, size: float) -> ProfileError:
        return ProfileError(
            "wall", f"{wall:g} leaves no inside: the {profile.shape}'s {what} is {size:g}"
        )

    if isinstance(profile, Circle):
        if wall >= profile.radius:
            raise vanishes("radius", profile.radius)
        return Circle(profile.radius - wall)
    if isinstance(profile, Rectangle):
        if 2 * wall >= min(profile.width, profile.height):
            raise vanishes("smaller side", min(profile.width, profile.height))
        return Rectangle(
            profile.width - 2 * wall, profile.height - 2 * wall, max(profile.corner - wall, 0.0)
        )
    if isinstance(profile, Polygon):
        apothem = profile.radius * math.cos(math.pi / profile.sides)
        if wall >= apothem:
            raise vanishes("apothem (centre to side)", apothem)
        return Polygon(profile.sides, profile.radius - wall / math.cos(math.pi / profile.sides))
    if isinstance(profile, Ellipse):
        smallest = min(profile.width, profile.height) / 2.0 - profile.inset
        if wall >= smallest:
            raise vanishes("smaller semi-axis", smallest)
        return Ellipse(profile.width, profile.height, profile.inset + wall)
    return _offset_points(profile, wall)


def _mitres(p: FloatArray, wall: float) -> tuple[FloatArray, FloatArray]:
    """Mitred offset vertices of polygon ``p`` by ``wall``, and each edge's signed length along
    its own direction after the offset (``(n, 2)``, ``(n,)``; edge ``k`` starts at vertex
    ``k``)."""
    edge = np.roll(p, -1, axis=0) - p
    length = np.linalg.norm(edge, axis=1)
    normal = np.stack([edge[:, 1], -edge[:, 0]], axis=1) / length[:, None]
    before = np.roll(normal, 1, axis=0)
    q = p - wall * (before + normal) / (1.0 + np.sum(before * normal, axis=1))[:, None]
    moved = np.roll(q, -1, axis=0) - q
    return q, np.sum(moved * edge, axis=1) / length


def _offset_points(profile: Points, wall: float) -> Points:
    """Mitred inward offset of a ``points`` polygon (see :func:`offset`).

    An edge between two convex corners that the wall uses up is dropped and its neighbours
    meet (the edge event of the straight skeleton): its two vertices are replaced by the point
    where the neighbours' lines cross, whose offset is the inner polygon's corner. One event is
    taken at a time, the edge used up at the smallest wall first (a loop over the dropped
    edges, at most a few). An edge used up next to a reflex corner, or an offset that crosses
    itself, is a split; nothing left (three edges, or parallel neighbours) vanishes.
    """
    p = profile.vertices()
    names = np.arange(len(p))  # the given point each vertex came from, for messages
    while True:
        q, remaining = _mitres(p, wall)
        if (remaining > 0).all():
            break
        edge = np.roll(p, -1, axis=0) - p
        length = np.linalg.norm(edge, axis=1)
        rate = length - _mitres(p, 1.0)[1]  # how fast each edge shortens per unit wall
        used_up = np.where(remaining <= 0, length / np.maximum(rate, 1e-300), np.inf)
        k = int(np.argmin(used_up))
        n = len(p)
        prior = np.roll(edge, 1, axis=0)
        convex = prior[:, 0] * edge[:, 1] - prior[:, 1] * edge[:, 0] >= 0  # turns left
        a, b = names[k], names[(k + 1) % n]
        if n == 3 or not (convex[k] and convex[(k + 1) % n]):
            raise ProfileError(
                "wall",
                f"{wall:g} is too thick for the points profile: the inward offset of edge "
                f"points[{a}]–points[{b}] vanishes",
            )
        before, after = edge[k - 1], edge[(k + 1) % n]
        cross = before[0] * after[1] - before[1] * after[0]
        gap = p[(k + 1) % n] - p[k - 1]
        reach = (gap[0] * after[1] - gap[1] * after[0]) / cross if cross > 0 else np.inf
        meet = p[k - 1] + before * min(reach, 1e300)
        outward = np.array([edge[k, 1], -edge[k, 0]])
        if cross <= 1e-12 * float(length.max()) ** 2 or np.dot(meet - p[k], outward) < 0:
            # the neighbours are parallel or part behind the edge: nothing left between them
            raise ProfileError(
                "wall", f"{wall:g} leaves no inside: the points profile is thinner than that"
            )
        keep = np.ones(n, dtype=bool)
        keep[(k + 1) % n] = False
        p = p.copy()
        p[k] = meet
        if (k + 1) % n == 0:  # the seam's vertex merged: the meeting point comes first
            p, names = np.roll(p[keep], 1, axis=0), np.roll(names[keep], 1)
        else:
            p, names = p[keep], names[keep]
    crossing = first_crossing(q)
    if crossing is not None or signed_area(q) <= 0:
        raise ProfileError(
            "wall", f"{wall:g} is too thick for the points profile: its inward offset splits"
        )
    return Points(tuple((float(x), float(y)) for x, y in q))
