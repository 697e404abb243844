"""An independent re-statement of the method, for expectations in tests.

Nothing here imports tubejoin: the hermite basis, the bias rules, the ring layout and the frame
transport are written again from their published formulas (the frame by fine-step projection, a
different algorithm from tubejoin's double reflection), and volumes come from the divergence
theorem over the *continuous* surface rather than from a mesh.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def hermite(p0, m0, p1, m1, t):
    """Points of hermite segments: controls (..., 3), t (s,) -> (s, ..., 3)."""
    t = np.asarray(t, dtype=float).reshape((-1,) + (1,) * (np.ndim(p0)))
    return (
        (2 * t**3 - 3 * t**2 + 1) * p0
        + (t**3 - 2 * t**2 + t) * m0
        + (-2 * t**3 + 3 * t**2) * p1
        + (t**3 - t**2) * m1
    )


def hermite_dt(p0, m0, p1, m1, t):
    t = np.asarray(t, dtype=float).reshape((-1,) + (1,) * (np.ndim(p0)))
    return (
        (6 * t**2 - 6 * t) * p0
        + (3 * t**2 - 4 * t + 1) * m0
        + (-6 * t**2 + 6 * t) * p1
        + (3 * t**2 - 2 * t) * m1
    )


def tangents(kind: str, params: dict[str, Any], a, b, t_s, t_e, mean_radius: float):
    """End tangents (m0, m1) of segments a -> b, written from the rules' formulas."""
    d = np.linalg.norm(b - a, axis=-1, keepdims=True)
    scale = params.get("scale", 1.0)
    if kind == "catmull-rom":
        reach = params.get("reach")
        reach = d if reach is None else reach
        p0, p3 = a - t_s * reach, b + t_e * reach
        return scale * (b - p0) / 2, scale * (p3 - a) / 2
    if kind == "linear":
        beta = d
    elif kind == "exponential":
        big_l = params.get("reference_length", 3 * mean_radius)
        mix, power = params.get("mix", 0.0), params.get("power", 2.0)
        beta = mix * d + (1 - mix) * big_l * (d / big_l) ** power
    elif kind == "constant":
        beta = np.full_like(d, params["length"])
    elif kind == "arc":
        theta = math.acos(max(-1.0, min(1.0, float(np.dot(t_s, t_e)))))
        beta = d if theta < 1e-9 else d * 2 * math.tan(theta / 4) / math.sin(theta / 2)
    else:
        raise ValueError(kind)
    return t_s * beta * scale, t_e * beta * scale


def seam_start(data: dict[str, Any], t_s: np.ndarray) -> np.ndarray:
    if "seam" in data:
        s = np.asarray(data["seam"], dtype=float)
    else:
        s = np.eye(3)[int(np.argmin(np.abs(t_s)))]
    return unit(s - np.dot(s, t_s) * t_s)


def transported_seam(data: dict[str, Any], steps: int = 20000) -> np.ndarray:
    """End seam by projection transport along the centre curve (first order in 1/steps)."""
    c0, c1, t_s, t_e, kind, params, mean_r = _ends(data)
    m0, m1 = tangents(kind, params, c0, c1, t_s, t_e, mean_r)
    ts = np.linspace(0, 1, steps)
    tangent = unit(hermite_dt(c0, m0, c1, m1, ts))
    r = _turn(seam_start(data, t_s), t_s, tangent[0])
    for tan in tangent[1:]:
        r = r - np.dot(r, tan) * tan
        r = r / np.linalg.norm(r)
    # catmull-rom curves leave and arrive off the tube axes: turn by the smallest rotation
    r = _turn(r, tangent[-1], t_e)
    r = unit(r - np.dot(r, t_e) * t_e)
    twist = math.radians(data.get("twist", 0.0))
    return r * math.cos(twist) + np.cross(t_e, r) * math.sin(twist)


def _turn(r: np.ndarray, source: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Rotate r by the smallest rotation taking unit source onto unit target."""
    axis = np.cross(source, target)
    if np.linalg.norm(axis) < 1e-12:
        return r
    angle = math.atan2(np.linalg.norm(axis), np.dot(source, target))
    axis = axis / np.linalg.norm(axis)
    return (
        r * math.cos(angle)
        + np.cross(axis, r) * math.sin(angle)
        + axis * np.dot(axis, r) * (1 - math.cos(angle))
    )


def _ends(data: dict[str, Any]):
    start, end = data["start"], data["end"]
    c0 = np.asarray(start["center"], dtype=float)
    c1 = np.asarray(end["center"], dtype=float)
    t_s = unit(np.asarray(start["direction"], dtype=float))
    t_e = -unit(np.asarray(end["direction"], dtype=float))
    bias = data.get("bias", {"kind": "linear"})
    bias = {"kind": bias} if isinstance(bias, str) else dict(bias)
    kind = bias.pop("kind", "linear")
    mean_r = (
        start.get("radius", 0.0) + end.get("radius", 0.0)
    ) / 2  # profile ends: see mean_radius
    return c0, c1, t_s, t_e, kind, bias, mean_r


def solid_volume(data: dict[str, Any], shrink: float = 0.0, m: int = 1024, g: int = 64) -> float:
    """Volume of the continuous solid joint (radii reduced by ``shrink``), stubs included.

    V = 1/3 ∮ p · n dA: over the wall with n dA = (p_φ × p_t) dφ dt, plus both flat caps.
    """
    c0, c1, t_s, t_e, kind, params, mean_r = _ends(data)
    r0 = data["start"]["radius"] - shrink
    r1 = data["end"]["radius"] - shrink
    u0 = seam_start(data, t_s)
    u1 = transported_seam(data)
    v0, v1 = np.cross(t_s, u0), np.cross(t_e, u1)
    phi = 2 * np.pi * np.arange(m) / m
    cos, sin = np.cos(phi)[:, None], np.sin(phi)[:, None]
    a = c0 + r0 * (cos * u0 + sin * v0)
    b = c1 + r1 * (cos * u1 + sin * v1)
    m0, m1 = tangents(kind, params, a, b, t_s, t_e, mean_r)
    nodes, weights = np.polynomial.legendre.leggauss(g)
    ts, wt = (nodes + 1) / 2, weights / 2
    p = hermite(a, m0, b, m1, ts)  # (g, m, 3)
    p_t = hermite_dt(a, m0, b, m1, ts)
    k = np.fft.fftfreq(m, d=1.0 / m)
    p_phi = np.real(np.fft.ifft(1j * k[None, :, None] * np.fft.fft(p, axis=1), axis=1))
    integrand = np.einsum("gmc,gmc->gm", p, np.cross(p_phi, p_t))
    wall = (2 * np.pi / m) * np.sum(wt[:, None] * integrand) / 3
    caps = (np.dot(c0, -t_s) * math.pi * r0**2 + np.dot(c1, t_e) * math.pi * r1**2) / 3
    stubs = math.pi * (
        r0**2 * data["start"].get("extend", 0.0) + r1**2 * data["end"].get("extend", 0.0)
    )
    return float(wall + caps + stubs)


def joint_volume(data: dict[str, Any]) -> float:
    """Continuous volume of a spec's joint: solid, or outer minus inner for a hollow one."""
    outer = solid_volume(data)
    if "wall" not in data:
        return outer
    # the inner surface keeps the outer surface's bias parameters (the exponential L included)
    inner_data = dict(data)
    bias = dict(data.get("bias", {"kind": "linear"}))
    if bias.get("kind") == "exponential":
        bias.setdefault(
            "reference_length", 3 * (data["start"]["radius"] + data["end"]["radius"]) / 2
        )
    inner_data["bias"] = bias
    return outer - solid_volume(inner_data, shrink=data["wall"])


def polygon_factor(segments: int) -> float:
    """Area of a regular polygon inscribed in a circle, as a share of the circle's area."""
    return segments * math.sin(2 * math.pi / segments) / (2 * math.pi)


# --- sections: any closed profile at each end -------------------------------------------------

Curve = Any
"""A closed curve in a ring frame: ``curve(sigma)`` with ``sigma`` (m,) in [0, 1) → (m, 2)."""


def circle_curve(radius: float) -> Curve:
    """The circle from the seam, counter-clockwise, by angle."""
    return lambda s: radius * np.stack([np.cos(2 * np.pi * s), np.sin(2 * np.pi * s)], axis=1)


def polyline_curve(corners) -> Curve:
    """A closed polygon through ``corners`` (k, 2), from the first, by arc length."""
    corners = np.asarray(corners, dtype=float)
    closed = np.concatenate([corners, corners[:1]])
    lengths = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))])

    def curve(s):
        where = np.mod(s, 1.0) * lengths[-1]
        return np.stack([np.interp(where, lengths, closed[:, k]) for k in (0, 1)], axis=1)

    return curve


def arclength_curve(points) -> Curve:
    """Any closed curve given densely as (k, 2) points (first = the seam point), re-parametrised
    by arc length."""
    return polyline_curve(points)


def ellipse_points(width: float, height: float, count: int = 20000) -> np.ndarray:
    """Dense points of an ellipse from +u, counter-clockwise."""
    angle = 2 * np.pi * np.arange(count) / count
    return np.stack([width / 2 * np.cos(angle), height / 2 * np.sin(angle)], axis=1)


def rounded_rectangle_points(w: float, h: float, c: float, count: int = 20000) -> np.ndarray:
    """Dense points of an axis-aligned rounded rectangle from +u, counter-clockwise (c > 0)."""
    corners = [(w / 2 - c, h / 2 - c), (-w / 2 + c, h / 2 - c), (-w / 2 + c, -h / 2 + c)]
    corners.append((w / 2 - c, -h / 2 + c))
    pieces = []
    for k, (x, y) in enumerate(corners):
        angle = np.linspace(k * np.pi / 2, (k + 1) * np.pi / 2, count // 4)
        pieces.append(np.stack([x + c * np.cos(angle), y + c * np.sin(angle)], axis=1))
    points = np.concatenate(pieces)
    start = np.argmin(np.abs(points[:, 1]) + (points[:, 0] < 0))  # the +u ray
    return np.roll(points, -start, axis=0)


def square_to_circle_curves(half: float, radius: float) -> tuple[Curve, Curve]:
    """The ``normal`` correspondence of the sharp square ``[-a, a]²`` and a circle of radius r:
    the points of each side meet the one circle point facing the same way, each corner meets
    the quarter arc between its sides' normals. From the middle of the right side (the seam),
    counter-clockwise: a half side, then corner, side, corner, side, corner, side, corner and
    the other half side; each piece runs linearly in its share of the parameter."""
    a, q = half, np.pi / 2
    # (square from, square to, circle angle from, circle angle to) of each piece
    pieces = [
        ((a, 0), (a, a), 0, 0),
        ((a, a), (a, a), 0, q),
        ((a, a), (-a, a), q, q),
        ((-a, a), (-a, a), q, 2 * q),
        ((-a, a), (-a, -a), 2 * q, 2 * q),
        ((-a, -a), (-a, -a), 2 * q, 3 * q),
        ((-a, -a), (a, -a), 3 * q, 3 * q),
        ((a, -a), (a, -a), 3 * q, 4 * q),
        ((a, -a), (a, 0), 4 * q, 4 * q),
    ]
    bounds = np.array([0, 1, 3, 5, 7, 9, 11, 13, 15, 16]) / 16

    def curves(s):
        s = np.mod(s, 1.0)
        k = np.clip(np.searchsorted(bounds, s, side="right") - 1, 0, len(pieces) - 1)
        f = (s - bounds[k]) / (bounds[k + 1] - bounds[k])
        p0 = np.array([p[0] for p in pieces], dtype=float)[k]
        p1 = np.array([p[1] for p in pieces], dtype=float)[k]
        angle0 = np.array([p[2] for p in pieces], dtype=float)[k]
        angle1 = np.array([p[3] for p in pieces], dtype=float)[k]
        square = p0 + f[:, None] * (p1 - p0)
        angle = angle0 + f * (angle1 - angle0)
        return square, radius * np.stack([np.cos(angle), np.sin(angle)], axis=1)

    return (lambda s: curves(s)[0]), (lambda s: curves(s)[1])


def section_volume(
    data: dict[str, Any],
    start_curve: Curve,
    end_curve: Curve,
    *,
    m: int = 2048,
    steps: int = 256,
    mean_radius: float | None = None,
) -> float:
    """Volume of the smooth joint between two corresponding closed curves, stubs included.

    ``start_curve(σ)`` and ``end_curve(σ)`` give corresponding points in their ring frames (the
    pairing's correspondence); slice σ is the biased hermite between them placed in space by the
    rings' frames (``seam_start`` and ``transported_seam``). The volume is that of a fine closed
    polyhedron — an ``m × steps`` grid of the surface, two flat caps and the stubs — by the
    divergence theorem, Σ a·(b × c)/6 over its triangles; it converges with the square of the
    grid step.
    """
    c0, c1, t_s, t_e, kind, params, mean_r = _ends(data)
    mean_r = mean_r if mean_radius is None else mean_radius
    u0 = seam_start(data, t_s)
    u1 = transported_seam(data)
    v0, v1 = np.cross(t_s, u0), np.cross(t_e, u1)
    sigma = np.arange(m) / m
    p0, p1 = start_curve(sigma), end_curve(sigma)
    a = c0 + p0[:, :1] * u0 + p0[:, 1:] * v0
    b = c1 + p1[:, :1] * u1 + p1[:, 1:] * v1
    m0, m1 = tangents(kind, params, a, b, t_s, t_e, mean_r)
    grid = hermite(a, m0, b, m1, np.linspace(0, 1, steps))  # (steps, m, 3)
    e0, e1 = data["start"].get("extend", 0.0), data["end"].get("extend", 0.0)
    rows = [grid]
    if e0:
        rows.insert(0, grid[:1] - t_s * e0)
    if e1:
        rows.append(grid[-1:] + t_e * e1)
    grid = np.concatenate(rows)
    here, around = grid[:-1], np.roll(grid[:-1], -1, axis=1)
    up, both = grid[1:], np.roll(grid[1:], -1, axis=1)

    def tetra(x, y, z):
        return np.einsum("...j,...j->...", x, np.cross(y, z)).sum() / 6

    wall = tetra(here, around, both) + tetra(here, both, up)
    first, last = grid[0], grid[-1]
    # the caps: fans from each ring's centroid, facing -t_s and +t_e
    centre0, centre1 = first.mean(axis=0), last.mean(axis=0)
    cap0 = tetra(np.broadcast_to(centre0, first.shape), np.roll(first, -1, axis=0), first)
    cap1 = tetra(np.broadcast_to(centre1, last.shape), last, np.roll(last, -1, axis=0))
    return float(wall + cap0 + cap1)


# --- solids from manifold3d primitives, for runs and fittings (issue 10) ----------------------


def _frame_to(axis: np.ndarray, origin: np.ndarray, normal: np.ndarray | None = None):
    """A 4×3 affine matrix taking +z to ``axis`` (and +x to ``normal``) at ``origin``."""
    z = unit(np.asarray(axis, dtype=float))
    x = np.eye(3)[int(np.argmin(np.abs(z)))] if normal is None else np.asarray(normal, float)
    x = unit(x - np.dot(x, z) * z)
    y = np.cross(z, x)
    return np.column_stack([x, y, z, np.asarray(origin, dtype=float)])


def cylinder_between(a, b, radius: float, segments: int = 256):
    """manifold3d's ``Manifold.cylinder`` of ``radius`` from point ``a`` to point ``b``."""
    import manifold3d

    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    # the segment count positionally: manifold3d 3 calls it circular_segments, 4 quality
    solid = manifold3d.Manifold.cylinder(float(np.linalg.norm(b - a)), radius, -1.0, segments)
    return solid.transform(_frame_to(b - a, a))


def bend_between(start, tangent, toward, bend_radius: float, degrees: float, radius: float):
    """The torus section a tube of ``radius`` sweeps along a circular bend: manifold3d's
    ``revolve`` of a circle, placed so the centre line leaves ``start`` along ``tangent``
    turning toward ``toward``."""
    import manifold3d

    circle = manifold3d.CrossSection.circle(radius, 256).translate([bend_radius, 0.0])
    solid = manifold3d.Manifold.revolve(circle, 512, degrees)  # about z, from +x toward +y
    tangent, toward = unit(np.asarray(tangent, float)), unit(np.asarray(toward, float))
    centre = np.asarray(start, dtype=float) + bend_radius * toward
    # revolve's start point (R, 0, 0) must land on `start`, its start direction +y on `tangent`
    x, y = -toward, tangent
    return solid.transform(np.column_stack([x, y, np.cross(x, y), centre]))


# --- distances to the exact torus (issue 18) ------------------------------------------------


def torus_distance(
    points, centre, axis, toward, bend_radius: float, radius: float, degrees, *, ends=True
):
    """Distance of each point from the torus section a tube of ``radius`` sweeps along a
    circular bend of ``bend_radius`` about ``centre`` (``axis`` its unit normal), from the
    direction ``toward`` (unit, centre → centre line at the start) turning ``degrees`` about
    ``axis`` by the right-hand rule, its two flat end discs included.

    Closed form: in cylindrical coordinates about the axis, a point at height ``h``, distance
    ``ρ`` from the axis and angle ``φ`` is ``|√((ρ − R)² + h²) − r|`` from the tube when ``φ``
    lies within the bend; otherwise the nearest end disc's distance (the disc at angle 0 or
    ``degrees``), computed in that disc's plane. ``ends=False``: the wall alone (outside the
    bend, the distance to the nearest end circle), for a bend between other pieces of a run.
    """
    p = np.asarray(points, dtype=float) - np.asarray(centre, dtype=float)
    z, x = unit(np.asarray(axis, float)), unit(np.asarray(toward, float))
    y = np.cross(z, x)
    px, py, h = p @ x, p @ y, p @ z
    rho, phi = np.hypot(px, py), np.mod(np.arctan2(py, px), 2.0 * np.pi)
    span = math.radians(degrees)
    tube = np.abs(np.hypot(rho - bend_radius, h) - radius)

    def disc(angle: float) -> np.ndarray:
        e = np.array([math.cos(angle), math.sin(angle)])
        normal = np.array([-math.sin(angle), math.cos(angle)])
        along = px * e[0] + py * e[1]  # in the disc's plane, from the axis
        off = px * normal[0] + py * normal[1]  # out of the plane
        radial = np.hypot(along - bend_radius, h)
        inside = np.maximum(radial - radius, 0.0) if ends else np.abs(radial - radius)
        return np.hypot(off, inside)

    within = phi <= span + 1e-12
    nearest_end = np.minimum(disc(0.0), disc(span))
    return np.where(within, np.minimum(tube, nearest_end) if ends else tube, nearest_end)


def cylinder_distance(points, start, end, radius: float, *, ends=True) -> np.ndarray:
    """Distance of each point from the cylinder of ``radius`` from ``start`` to ``end``: its
    wall (beyond either end, the distance to that end's circle) and with ``ends`` its two
    flat discs."""
    p = np.asarray(points, dtype=float) - np.asarray(start, dtype=float)
    axis = np.asarray(end, dtype=float) - np.asarray(start, dtype=float)
    length = float(np.linalg.norm(axis))
    axis = axis / length
    s = p @ axis
    rho = np.linalg.norm(p - s[:, None] * axis, axis=1)
    excess = np.maximum(np.maximum(-s, s - length), 0.0)
    wall = np.hypot(excess, rho - radius)
    if not ends:
        return wall
    discs = np.minimum(
        np.hypot(s, np.maximum(rho - radius, 0.0)),
        np.hypot(s - length, np.maximum(rho - radius, 0.0)),
    )
    return np.minimum(wall, discs)


def mesh_sample_points(vertices, faces) -> np.ndarray:
    """Every vertex, every edge midpoint and every face centroid of a triangle mesh."""
    v = np.asarray(vertices, dtype=float)
    f = np.asarray(faces)
    edges = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    edges = np.unique(np.sort(edges, axis=1), axis=0)
    return np.concatenate([v, v[edges].mean(axis=1), v[f].mean(axis=1)])


def disc_distance(points, centre, normal, radius: float) -> np.ndarray:
    """Distance of each point from the flat disc of ``radius`` about ``centre`` (unit
    ``normal``): an open end's cap."""
    p = np.asarray(points, dtype=float) - np.asarray(centre, dtype=float)
    n = unit(np.asarray(normal, dtype=float))
    off = p @ n
    rho = np.linalg.norm(p - off[:, None] * n, axis=1)
    return np.hypot(off, np.maximum(rho - radius, 0.0))


# --- the continuous arc-length correspondence of a straight transition ------------------------


def straight_transition(start: Curve, end: Curve, length: float):
    """The intended surface of a straight joint along +z from ``start`` (at z = 0) to ``end``
    (at z = ``length``), both curves parametrised by arc-length fraction from the seam (+x):
    the point at fraction s of one profile joins the point at the same fraction of the other
    by the linear-bias hermite, m0 = m1 = z · |B(s) − A(s)|. Returns ``surface(s, t)``,
    (m,), (m,) → (m, 3)."""

    def surface(s, t):
        s, t = np.asarray(s, dtype=float), np.asarray(t, dtype=float)[:, None]
        a = np.concatenate([start(s), np.zeros((len(s), 1))], axis=1)
        b = np.concatenate([end(s), np.full((len(s), 1), float(length))], axis=1)
        m = np.zeros_like(a)
        m[:, 2] = np.linalg.norm(b - a, axis=1)
        return (
            (2 * t**3 - 3 * t**2 + 1) * a
            + (t**3 - 2 * t**2 + t) * m
            + (-2 * t**3 + 3 * t**2) * b
            + (t**3 - t**2) * m
        )

    return surface


def distance_to_surface(surface, points, s, t, iterations: int = 40) -> np.ndarray:
    """Distance from ``points`` (m, 3) to ``surface(s, t)`` (s cyclic, t in [0, 1]) by
    Gauss–Newton with central differences from the guesses ``s``, ``t`` (m,): the smallest
    distance met, an upper bound of the true one (and equal to it once converged)."""
    points = np.asarray(points, dtype=float)
    s, t = np.asarray(s, dtype=float).copy(), np.clip(np.asarray(t, dtype=float), 0, 1)
    best = np.full(len(points), np.inf)
    h = 1e-7
    for _ in range(iterations):
        here = surface(s, t)
        residual = here - points
        best = np.minimum(best, np.linalg.norm(residual, axis=1))
        d_s = (surface(s + h, t) - surface(s - h, t)) / (2 * h)
        t_lo, t_hi = np.clip(t - h, 0, 1), np.clip(t + h, 0, 1)
        d_t = (surface(s, t_hi) - surface(s, t_lo)) / (t_hi - t_lo)[:, None]
        a11 = np.einsum("ij,ij->i", d_s, d_s)
        a12 = np.einsum("ij,ij->i", d_s, d_t)
        a22 = np.einsum("ij,ij->i", d_t, d_t)
        g1 = np.einsum("ij,ij->i", d_s, residual)
        g2 = np.einsum("ij,ij->i", d_t, residual)
        det = a11 * a22 - a12**2
        det = np.where(np.abs(det) < 1e-300, 1e-300, det)
        step_s = -(a22 * g1 - a12 * g2) / det
        step_t = -(a11 * g2 - a12 * g1) / det
        s = np.mod(s + np.clip(step_s, -0.01, 0.01), 1.0)
        t = np.clip(t + np.clip(step_t, -0.1, 0.1), 0.0, 1.0)
    return np.minimum(best, np.linalg.norm(surface(s, t) - points, axis=1))


def catmull_rom_tangents(points) -> np.ndarray:
    r"""Catmull–Rom tangents of the interior points of a polyline,
    :math:`m_i = \tfrac12 (p_{i+1} - p_{i-1})`: ``(n, 3)`` -> ``(n - 2, 3)``."""
    points = np.asarray(points, dtype=np.float64)
    return (points[2:] - points[:-2]) / 2.0


def cubic_arc_error(theta) -> np.ndarray:
    r"""The ``arc`` cubic's largest radial error on the unit circle, measured on 2,001 points:
    ``(k,)`` turning angles :math:`0 \le \theta < 2\pi` -> ``(k,)``
    :math:`\max_t \bigl|\lVert b(t)\rVert - 1\bigr|` for the cubic from :math:`(1, 0)` to
    :math:`(\cos\theta, \sin\theta)`."""
    theta = np.atleast_1d(np.asarray(theta, dtype=np.float64))[:, None]
    t = np.linspace(0.0, 1.0, 2001)[None, :]
    arm = 4.0 / 3.0 * np.tan(theta / 4.0)
    c, s = np.cos(theta), np.sin(theta)
    w0, w1, w2, w3 = (1 - t) ** 3, 3 * (1 - t) ** 2 * t, 3 * (1 - t) * t**2, t**3
    x = w0 + w1 + w2 * (c + arm * s) + w3 * c
    y = w1 * arm + w2 * (s - arm * c) + w3 * s
    return np.abs(np.hypot(x, y) - 1.0).max(axis=1)
