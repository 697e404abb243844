"""The outline: the closed curve, as a function of the placement measure, that every profile
shape reduces to (:mod:`.placement` places ring vertices on it).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ...typed import FloatArray

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Outline:
    """A closed counter-clockwise curve as a function of the placement measure.

    ``pinned`` are the measures of the seam (0) and of every sharp corner, increasing, in
    ``[0, total)``; ``pinned_turn`` the signed turning of the tangent there (0 at a smooth seam).
    ``evaluate(m)`` gives points, outward unit normals and arc length from the seam at measures
    ``m`` (``(k,)`` → ``(k, 2)``, ``(k, 2)``, ``(k,)``), the normal at a pinned corner being that
    of the piece that starts there. ``curved`` lists the curved stretches as rows
    ``[measure, turning θ, curvature radius ρ]`` (``(S, 3)``; an ellipse's in short pieces).
    ``arc_nodes`` / ``measure_nodes`` are matching increasing tables (arc length is piecewise
    linear in the measure between them), used to find the measure of an arc length.
    """

    total: float
    perimeter: float
    pinned: FloatArray
    pinned_turn: FloatArray
    evaluate: Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]
    curved: FloatArray
    arc_nodes: FloatArray
    measure_nodes: FloatArray


def pieces_outline(
    starts: FloatArray,
    ends: FloatArray,
    centers: FloatArray,
    sweeps: FloatArray,
    *,
    pin_all: bool = False,
) -> Outline:
    """Outline of a chain of straight pieces (``sweep == 0``) and counter-clockwise arcs.

    Piece ``p`` runs from ``starts[p]`` to ``ends[p]``; an arc turns by ``sweeps[p] > 0`` about
    ``centres[p]``. Piece 0 starts at the seam. A corner is pinned where the tangent jumps (and
    every piece's start with ``pin_all``).
    """
    is_arc = sweeps > 0
    chord = ends - starts
    radius = np.where(is_arc, np.linalg.norm(starts - centers, axis=1), 0.0)
    length = np.where(is_arc, radius * sweeps, np.linalg.norm(chord, axis=1))
    angle0 = np.arctan2(starts[:, 1] - centers[:, 1], starts[:, 0] - centers[:, 0])
    # tangent directions at each piece's start and end
    line_dir = np.arctan2(chord[:, 1], chord[:, 0])
    dir_start = np.where(is_arc, angle0 + np.pi / 2, line_dir)
    dir_end = np.where(is_arc, angle0 + sweeps + np.pi / 2, line_dir)
    turn = wrap_angle(dir_start - np.roll(dir_end, 1))  # at the start of each piece
    sharp = np.abs(turn) > 1e-12
    sharp[0] = True  # the seam is always pinned
    sharp |= pin_all
    perimeter = float(length.sum())
    measure = length / perimeter + sweeps / TWO_PI
    cumulative = np.concatenate([[0.0], np.cumsum(measure)])
    arc_before = np.concatenate([[0.0], np.cumsum(length)])
    total = float(cumulative[-1])

    def evaluate(m: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        p = np.clip(np.searchsorted(cumulative, m, side="right") - 1, 0, len(measure) - 1)
        t = (m - cumulative[p]) / measure[p]
        angle = angle0[p] + t * sweeps[p]
        radial = np.stack([np.cos(angle), np.sin(angle)], axis=1)
        on_line = starts[p] + t[:, None] * chord[p]
        on_arc = centers[p] + radius[p, None] * radial
        line_normal = np.stack([np.sin(line_dir[p]), -np.cos(line_dir[p])], axis=1)
        arc = is_arc[p, None]
        points = np.where(arc, on_arc, on_line)
        normals = np.where(arc, radial, line_normal)
        return points, normals, arc_before[p] + t * length[p]

    curved = np.stack([measure, sweeps, radius], axis=1)[is_arc]
    return Outline(
        total,
        perimeter,
        cumulative[:-1][sharp],
        turn[sharp],
        evaluate,
        curved,
        arc_before,
        cumulative,
    )


def polygon_outline(vertices: FloatArray) -> Outline:
    """Outline of a counter-clockwise polygon, every vertex pinned (vertex 0 is the seam)."""
    vertices = np.asarray(vertices, dtype=np.float64)
    ends = np.roll(vertices, -1, axis=0)
    return pieces_outline(vertices, ends, vertices, np.zeros(len(vertices)), pin_all=True)


def wrap_angle(angle: FloatArray) -> FloatArray:
    """Angles wrapped into :math:`(-\\pi, \\pi]`."""
    return np.pi - np.mod(np.pi - angle, TWO_PI)
