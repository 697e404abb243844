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
    bias = dict(data.get("bias", {"kind": "linear"}))
    kind = bias.pop("kind", "linear")
    mean_r = (start["radius"] + end["radius"]) / 2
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
    solid = manifold3d.Manifold.cylinder(
        float(np.linalg.norm(b - a)), radius, circular_segments=segments
    )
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
