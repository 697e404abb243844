r"""Stage 4: loft rows of vertices into a closed triangle mesh.

A *tube* is a sequence of rows — closed rings of vertices, each counter-clockwise about the
travel direction — and, between consecutive rows :math:`R` and :math:`R'`, a *strip*: a cyclic
staircase of pairs :math:`(p_k, q_k)`, :math:`k = 0 \dots K - 1`, joining vertex :math:`p_k`
of :math:`R` to vertex :math:`q_k` of :math:`R'` (see :mod:`tubejoin.geometry.pairing`). Each
step :math:`k \to k{+}1` (cyclically) advances :math:`p`, :math:`q` or both by one and spans the
quad

.. math:: a = R_{p_k},\; b = R_{p_{k+1}},\; c = R'_{q_{k+1}},\; d = R'_{q_k},

split into the triangles :math:`(a, b, c)` and :math:`(a, c, d)`, whose normals point away from
the tube axis. Where the step keeps :math:`p` (:math:`a = b`) the first triangle has no area and
is left out, where it keeps :math:`q` (:math:`c = d`) the second one: the strip gets a triangle,
not a zero-area quad. Rows of equal size joined by the identity staircase :math:`(k, k)` give the
plain ``rows × segments`` quad grid. Face index arrays depend only on the tube's shape (row sizes
and staircases); they are built once per shape (cached, read-only) and reused.

Solid joints are closed by flat caps facing :math:`-t_s` and :math:`+t_e`: a fan around a
centre vertex for a circle, the profile polygon's triangulation otherwise. Hollow joints join
the outer tube and the inner one (wound inward) with planar rims — strips between each outer end
row and the inner row of the same end.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike

from ..geometry.staircase import IDENTITY, Staircase, identity_pairs
from ..typed import FloatArray, IntArray


def read_only(array: IntArray) -> IntArray:
    array.flags.writeable = False
    return array


def strip_faces(lower_start: int, upper_start: int, pairs: ArrayLike) -> tuple[IntArray, IntArray]:
    """The triangles of one strip between two rows (see the module docstring).

    Parameters
    ----------
    lower_start, upper_start : int
        Index of vertex 0 of the lower and of the upper row; each row's vertices are consecutive.
    pairs : (K, 2) int
        The cyclic staircase :math:`(p_k, q_k)`; consecutive pairs (and the last and the first)
        differ by 0 or 1 in each index, modulo the row sizes, and never by 0 in both.

    Returns
    -------
    faces : (F, 3) int
        :math:`K \\le F \\le 2K` triangles, step by step, the :math:`(a, b, c)` triangle first.
    steps : (F,) int
        The step :math:`k` of each face.
    """
    pairs = np.asarray(pairs, dtype=np.int64)
    p, q = pairs[:, 0], pairs[:, 1]
    p_next, q_next = np.roll(p, -1), np.roll(q, -1)
    a, b = lower_start + p, lower_start + p_next
    c, d = upper_start + q_next, upper_start + q
    faces = np.stack([a, b, c, a, c, d], axis=-1).reshape(-1, 3)
    keep = np.stack([p != p_next, q != q_next], axis=-1).reshape(-1)
    steps = np.repeat(np.arange(len(pairs), dtype=np.int64), 2)
    if keep.all():
        return faces, steps
    return faces[keep], steps[keep]


@dataclass(frozen=True)
class TubeShape:
    """The shape of a tube: row sizes and the staircase of every strip.

    Attributes
    ----------
    sizes : tuple of int
        Vertices in each row; row ``r`` starts at ``sum(sizes[:r])``.
    staircases : tuple of Staircase
        For strip ``r`` (rows ``r`` and ``r + 1``), its staircase; :data:`IDENTITY` for the
        identity of two rows of equal size. Staircases hash by content, so face arrays are
        cached per shape.
    """

    sizes: tuple[int, ...]
    staircases: tuple[Staircase, ...]

    @classmethod
    def of(
        cls, sizes: Sequence[int], staircases: Sequence[Staircase | IntArray | None]
    ) -> TubeShape:
        """From row sizes and one staircase per strip (pairs, or ``None`` for the identity,
        are made :class:`~tubejoin.geometry.staircase.Staircase` values)."""
        if len(staircases) != len(sizes) - 1:
            raise ValueError(f"{len(sizes)} rows need {len(sizes) - 1} strips")
        return cls(tuple(map(int, sizes)), tuple(map(Staircase.of, staircases)))

    @property
    def starts(self) -> IntArray:
        """``(rows + 1,)`` int: index of each row's vertex 0, then the vertex count."""
        return np.concatenate([[0], np.cumsum(self.sizes)]).astype(np.int64)

    def pairs(self, strip: int) -> IntArray:
        """The ``(K, 2)`` staircase of ``strip``."""
        return self.staircases[strip].pairs(self.sizes[strip])

    @property
    def vertex_count(self) -> int:
        return int(sum(self.sizes))


@lru_cache(maxsize=64)
def tube_faces(shape: TubeShape) -> tuple[IntArray, IntArray, IntArray]:
    """Outward-wound triangles of every strip of a tube, strip after strip.

    Returns
    -------
    faces : (F, 3) int, read-only
    strips : (F,) int, read-only
        The strip (lower row) of each face.
    steps : (F,) int, read-only
        The staircase step of each face within its strip (the slice, for a joint's strips).
    """
    starts = shape.starts
    if all(s.is_identity for s in shape.staircases) and len(set(shape.sizes)) == 1:
        faces, steps = strip_faces(0, shape.sizes[0], identity_pairs(shape.sizes[0]))
        rows = len(shape.sizes) - 1
        offsets = (np.arange(rows, dtype=np.int64) * shape.sizes[0])[:, None, None]
        all_faces = (faces[None] + offsets).reshape(-1, 3)
        strips = np.repeat(np.arange(rows, dtype=np.int64), len(faces))
        all_steps = np.tile(steps, rows)
    else:
        parts = [
            strip_faces(int(starts[r]), int(starts[r + 1]), shape.pairs(r))
            for r in range(len(shape.sizes) - 1)
        ]
        all_faces = np.concatenate([f for f, _ in parts])
        all_steps = np.concatenate([s for _, s in parts])
        strips = np.repeat(np.arange(len(parts), dtype=np.int64), [len(f) for f, _ in parts])
    return read_only(all_faces), read_only(strips), read_only(all_steps)


def fan_faces(ring_start: int, center: int, segments: int, *, facing_travel: bool) -> IntArray:
    """A fan closing one ring around a centre vertex.

    Parameters
    ----------
    ring_start : int
        Index of the ring's vertex 0; the ring's vertices are consecutive.
    center : int
        Index of the centre vertex.
    segments : int
    facing_travel : bool
        Whether the fan faces along the travel direction (end cap) or against it (start cap).

    Returns
    -------
    (segments, 3) int
    """
    k = np.arange(segments)
    here, after = ring_start + k, ring_start + (k + 1) % segments
    centers = np.full(segments, center)
    order = (centers, here, after) if facing_travel else (centers, after, here)
    return np.stack(order, axis=-1).astype(np.int64)


FLAT_EAR = 1e-9
"""A cap triangle whose doubled signed area is at most this times its longest edge squared is
flat: three ring vertices on one straight side, or within the triangulator's own tolerance of
it."""


def flip_flat_ears(points: FloatArray, triangles: IntArray) -> IntArray:
    """A triangulation of the same polygon without flat triangles, by edge flips.

    A flat triangle :math:`(a, b, m)` has :math:`m` on its longest edge :math:`ab`, a diagonal
    shared with a triangle :math:`(b, a, c)` whose :math:`c` lies off the line; flipping that
    diagonal gives :math:`(b, m, c)` and :math:`(m, a, c)`, both of positive area, and leaves
    the polygon's boundary edges as they were. A flat triangle would otherwise touch the wall
    face that meets the ring at :math:`m` (a T-junction the exact self-intersection test finds).

    Parameters
    ----------
    points : (n, 2) float
        The polygon, counter-clockwise.
    triangles : (n - 2, 3) int
        A counter-clockwise triangulation of it.

    Returns
    -------
    (n - 2, 3) int
    """
    triangles = triangles.copy()
    for _ in range(len(triangles)):  # a flip per flat triangle, and there are few
        corners = points[triangles]
        sides = np.roll(corners, -1, axis=1) - corners  # side k runs from corner k to k + 1
        ab, ac = sides[:, 0], corners[:, 2] - corners[:, 0]
        doubled_area = ab[:, 0] * ac[:, 1] - ab[:, 1] * ac[:, 0]
        longest = np.einsum("fki,fki->fk", sides, sides)
        flat = np.flatnonzero(doubled_area <= FLAT_EAR * longest.max(axis=1))
        if not len(flat):
            break
        face = int(flat[0])
        k = int(np.argmax(longest[face]))
        a, b, m = np.roll(triangles[face], -k)
        shared = (triangles == b) & (np.roll(triangles, -1, axis=1) == a)
        neighbour = np.flatnonzero(shared.any(axis=1))
        if not len(neighbour):
            break  # the long side is the polygon's own: a degenerate polygon, left as it is
        other = int(neighbour[0])
        c = triangles[other][np.roll(shared[other], 2)][0]
        triangles[face], triangles[other] = (b, m, c), (m, a, c)
    return triangles


def polygon_cap_faces(profile: ArrayLike, ring_start: int, *, facing_travel: bool) -> IntArray:
    """A flat cap: the triangulation of a ring's profile polygon, no vertex added.

    The polygon is triangulated by manifold3d (``triangulate``, ear clipping that handles
    non-convex polygons). The cap is a disc whose boundary is exactly the ring, so all its
    triangles are wound one way, from the ring's orientation, never each by its own sign: an ear
    at a vertex on a straight side has zero area and no sign of its own (manifold3d 4 returns
    such ears; :func:`flip_flat_ears` then replaces them). With the triangles' total signed area

    .. math:: A = \\tfrac12 \\sum_f (b_f - a_f) \\times (c_f - a_f),

    which is the polygon's area :math:`> 0` for the counter-clockwise profile, the triangulator's
    winding is kept when :math:`A > 0` and reversed otherwise; then the cap faces :math:`+t`
    (``facing_travel``, end cap) or :math:`-t` (start cap) in the ring frame where the profile is
    counter-clockwise about :math:`t`.

    Parameters
    ----------
    profile : (n, 2) float
        The ring's vertices in its frame :math:`(u, v)`, counter-clockwise.
    ring_start : int
        Index of the ring's vertex 0 in the mesh.
    facing_travel : bool

    Returns
    -------
    (n - 2, 3) int
    """
    import manifold3d

    points = np.ascontiguousarray(profile, dtype=np.float64)
    triangles = np.asarray(manifold3d.triangulate([points]), dtype=np.int64).reshape(-1, 3)
    corners = points[triangles]
    ab, ac = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
    if float(np.sum(ab[:, 0] * ac[:, 1] - ab[:, 1] * ac[:, 0])) < 0:
        triangles = triangles[:, ::-1]
    triangles = flip_flat_ears(points, triangles)
    if not facing_travel:
        triangles = triangles[:, ::-1]
    return ring_start + triangles


def rim_faces(
    outer_start: int, inner_start: int, pairs: ArrayLike, *, facing_travel: bool
) -> IntArray:
    """A planar annulus between an outer ring and the inner ring of the same end.

    Parameters
    ----------
    outer_start, inner_start : int
        Index of vertex 0 of each ring.
    pairs : (K, 2) int
        Staircase from outer vertex :math:`p_k` to inner vertex :math:`q_k`.
    facing_travel : bool
        End rim (faces :math:`+t_e`) or start rim (faces :math:`-t_s`).

    Returns
    -------
    (F, 3) int
    """
    faces, _ = strip_faces(outer_start, inner_start, pairs)
    if facing_travel:
        return faces
    return faces[:, [0, 2, 1]]


def _stack(parts: list[IntArray]) -> tuple[IntArray, IntArray]:
    """Concatenate face blocks; block ``j``'s faces get smoothing group ``j``."""
    faces = np.concatenate(parts)
    groups = np.repeat(np.arange(len(parts)), [len(part) for part in parts])
    return read_only(faces), read_only(groups.astype(np.int64))


@dataclass(frozen=True)
class Cap:
    """How one end of a solid is closed.

    Attributes
    ----------
    profile : (n, 2) float or None
        The end row's profile polygon in its ring frame (triangulated); ``None`` for a centre
        fan (a circle), whose centre vertex is the mean of the end row.
    """

    profile: FloatArray | None = None

    @property
    def fan(self) -> bool:
        return self.profile is None


FAN = Cap()
"""A centre-fan cap (circles)."""


def solid_faces(shape: TubeShape, start: Cap, end: Cap) -> tuple[IntArray, IntArray]:
    """Faces of a capped solid over a tube, plus a centre vertex for each fan cap.

    Vertex layout: the rows one after the other, then the start centre (if the start cap is a
    fan) and the end centre (if the end cap is).

    Returns
    -------
    faces : (F, 3) int, read-only
    groups : (F,) int, read-only
        Smoothing groups: 0 wall, 1 start cap, 2 end cap.
    """
    if start.fan and end.fan:
        return _fan_solid_faces(shape)
    count = shape.vertex_count
    last = int(shape.starts[-2])
    center = count
    caps = []
    for cap, ring_start, size, facing in (
        (start, 0, shape.sizes[0], False),
        (end, last, shape.sizes[-1], True),
    ):
        if cap.fan:
            caps.append(fan_faces(ring_start, center, size, facing_travel=facing))
            center += 1
        else:
            caps.append(polygon_cap_faces(cap.profile, ring_start, facing_travel=facing))
    return _stack([tube_faces(shape)[0], *caps])


@lru_cache(maxsize=32)
def _fan_solid_faces(shape: TubeShape) -> tuple[IntArray, IntArray]:
    count = shape.vertex_count
    last = int(shape.starts[-2])
    return _stack(
        [
            tube_faces(shape)[0],
            fan_faces(0, count, shape.sizes[0], facing_travel=False),
            fan_faces(last, count + 1, shape.sizes[-1], facing_travel=True),
        ]
    )


@lru_cache(maxsize=32)
def hollow_faces(
    outer: TubeShape,
    inner: TubeShape,
    start_rim: Staircase = IDENTITY,
    end_rim: Staircase = IDENTITY,
) -> tuple[IntArray, IntArray]:
    """Faces of a hollow joint over an outer then an inner tube.

    Parameters
    ----------
    outer, inner : TubeShape
        The inner tube's first and last rows have the outer tube's first and last row sizes.
    start_rim, end_rim : Staircase
        The rims' staircases (outer vertex, inner vertex).

    Returns
    -------
    faces : (F, 3) int, read-only
    groups : (F,) int, read-only
        Smoothing groups: 0 outer wall, 1 inner wall, 2 start rim, 3 end rim.
    """
    offset = outer.vertex_count
    outer_last, inner_last = int(outer.starts[-2]), int(inner.starts[-2])

    return _stack(
        [
            tube_faces(outer)[0],
            tube_faces(inner)[0][:, ::-1] + offset,
            rim_faces(0, offset, start_rim.pairs(outer.sizes[0]), facing_travel=False),
            rim_faces(
                outer_last,
                offset + inner_last,
                end_rim.pairs(outer.sizes[-1]),
                facing_travel=True,
            ),
        ]
    )


def loft_solid(
    rows: Sequence[FloatArray],
    shape: TubeShape,
    start: Cap = FAN,
    end: Cap = FAN,
) -> tuple[FloatArray, IntArray, IntArray]:
    """A closed, outward-wound solid from a tube's rows, with flat end caps.

    Parameters
    ----------
    rows : sequence of (n_r, 3) float
        The tube's rows, sizes as in ``shape``.
    shape : TubeShape
    start, end : Cap

    Returns
    -------
    vertices : (Σ n_r + fans, 3) float
    faces : (F, 3) int
    groups : (F,) int
        Smoothing groups (see :func:`solid_faces`).
    """
    centers = [
        row.mean(axis=0)[None] for row, cap in ((rows[0], start), (rows[-1], end)) if cap.fan
    ]
    vertices = np.concatenate([*rows, *centers])
    return (vertices, *solid_faces(shape, start, end))


def loft_hollow(
    outer: Sequence[FloatArray],
    outer_shape: TubeShape,
    inner: Sequence[FloatArray],
    inner_shape: TubeShape,
    start_rim: Staircase | IntArray | None = IDENTITY,
    end_rim: Staircase | IntArray | None = IDENTITY,
) -> tuple[FloatArray, IntArray, IntArray]:
    """A closed hollow joint from an outer and an inner tube joined by rims.

    Parameters
    ----------
    outer, inner : sequence of (n_r, 3) float
        Rows of the two tubes.
    outer_shape, inner_shape : TubeShape
    start_rim, end_rim : Staircase, optional
        Staircases (outer vertex, inner vertex) of the rims (default: the identity; ``(K, 2)``
        pairs or ``None`` are accepted too).

    Returns
    -------
    vertices : (Σ outer + Σ inner, 3) float
    faces : (F, 3) int
    groups : (F,) int
        Smoothing groups (see :func:`hollow_faces`).
    """
    vertices = np.concatenate([*outer, *inner])
    rims = (Staircase.of(start_rim), Staircase.of(end_rim))
    return (vertices, *hollow_faces(outer_shape, inner_shape, *rims))
