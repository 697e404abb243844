"""An independent verdict on a stored mesh, for tests: it shares no code with tubejoin.checks.

A mesh is what a file holds: its vertices rounded to float32 and exactly equal ones merged (as
an STL reader does). It is valid when manifold3d, asked directly, calls it a ``NoError``
manifold of positive volume, one body and the expected genus, and when no two of its triangles
meet anywhere but where the mesh says they do:

* pairs sharing no vertex must be disjoint (closed triangles, touching counts);
* pairs sharing one vertex ``v`` must meet only at ``v``: the edge of each opposite ``v`` must
  miss the other triangle (the two planes meet in a line through ``v``, and any point the
  triangles share besides ``v`` puts an end of the overlap on one of those edges);
* pairs sharing an edge must not fold flat onto each other (coplanar, apexes on one side);
* no face may repeat another's three vertices, and none may have zero area.

Every predicate is exact: a float32 coordinate is an integer multiple of 2⁻¹⁴⁹, so ``x · 2¹⁴⁹``
is a Python integer and determinants of them have no rounding. The vectorised float64 pass
decides a sign only when the determinant exceeds a generous bound on its rounding error
(32 ε times its permanent, about three times the classic bound for inexact differences); every
other row is recomputed with the integers.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

SCALE = 2.0**149
"""Every float32 is an integer multiple of 2⁻¹⁴⁹, and multiplying by a power of two is exact."""
BOUND = 32 * 2.0**-53


@dataclass
class Verdict:
    """What the independent check found; ``problems`` is empty for a valid mesh."""

    status: str
    volume: float = 0.0
    genus: int | None = None
    bodies: int = 0
    problems: list[str] = field(default_factory=list)
    crossing: list[tuple[int, int]] = field(default_factory=list)
    """Pairs of (merged) faces that meet where they should not, sharing no vertex."""
    crossing_shared: list[tuple[int, int]] = field(default_factory=list)
    """Pairs sharing one vertex that meet elsewhere too."""

    @property
    def valid(self) -> bool:
        return not self.problems


def stored(vertices, faces) -> tuple[np.ndarray, np.ndarray]:
    """Float32-rounded vertices with exact duplicates merged, and the faces re-indexed."""
    v32 = np.asarray(vertices, dtype=np.float64).astype(np.float32) + np.float32(0)  # -0 → +0
    unique, inverse = np.unique(v32, axis=0, return_inverse=True)
    return unique.astype(np.float64), inverse.reshape(-1)[np.asarray(faces)].reshape(-1, 3)


class Exact:
    """Exact orientation signs over a mesh's float32 vertices ``(n, 3)``."""

    def __init__(self, vertices: np.ndarray) -> None:
        self.v = np.asarray(vertices, dtype=np.float64)
        self.ints = [tuple(int(x) for x in row) for row in (self.v * SCALE).tolist()]

    def _exact3(self, a: int, b: int, c: int, d: int) -> int:
        p, q, r, s = (self.ints[i] for i in (a, b, c, d))
        ax, ay, az = p[0] - s[0], p[1] - s[1], p[2] - s[2]
        bx, by, bz = q[0] - s[0], q[1] - s[1], q[2] - s[2]
        cx, cy, cz = r[0] - s[0], r[1] - s[1], r[2] - s[2]
        det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)
        return (det > 0) - (det < 0)

    def orient(self, a, b, c, d) -> np.ndarray:
        """Sign of det[a − d, b − d, c − d] for index arrays (k,): +1, 0 or −1, exact."""
        v = self.v
        ad, bd, cd = v[a] - v[d], v[b] - v[d], v[c] - v[d]
        minors = (
            (bd[:, 1] * cd[:, 2], bd[:, 2] * cd[:, 1]),
            (bd[:, 2] * cd[:, 0], bd[:, 0] * cd[:, 2]),
            (bd[:, 0] * cd[:, 1], bd[:, 1] * cd[:, 0]),
        )
        det = sum(ad[:, k] * (m[0] - m[1]) for k, m in enumerate(minors))
        permanent = sum(
            np.abs(ad[:, k]) * (np.abs(m[0]) + np.abs(m[1])) for k, m in enumerate(minors)
        )
        sign = np.sign(det).astype(np.int64)
        unsure = np.flatnonzero(np.abs(det) <= BOUND * permanent)
        for k in unsure:
            sign[k] = self._exact3(int(a[k]), int(b[k]), int(c[k]), int(d[k]))
        return sign

    def cross(self, a: int, b: int, c: int) -> tuple[int, int, int]:
        """The exact normal (b − a) × (c − a)."""
        p, q, r = (self.ints[i] for i in (a, b, c))
        u = [q[k] - p[k] for k in range(3)]
        w = [r[k] - p[k] for k in range(3)]
        return (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])

    def degenerate(self, faces: np.ndarray) -> np.ndarray:
        """Faces of zero area, exactly."""
        return np.array([self.cross(*map(int, f)) == (0, 0, 0) for f in faces], dtype=bool)

    def coplanar_segment_meets(self, a: int, b: int, tri) -> bool:
        """Closed segment ab against closed triangle ``tri`` in the same plane, exactly."""
        normal = self.cross(*tri)
        drop = max(range(3), key=lambda k: abs(normal[k]))
        keep = [k for k in range(3) if k != drop]

        def flat(i: int) -> tuple[int, int]:
            return self.ints[i][keep[0]], self.ints[i][keep[1]]

        def side(p, q, r) -> int:
            det = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
            return (det > 0) - (det < 0)

        def between(p, q, r) -> bool:  # r on the line pq: is it within the segment?
            return all(min(p[k], q[k]) <= r[k] <= max(p[k], q[k]) for k in (0, 1))

        def segments_meet(p, q, r, s) -> bool:
            d1, d2, d3, d4 = side(p, q, r), side(p, q, s), side(r, s, p), side(r, s, q)
            if d1 * d2 < 0 and d3 * d4 < 0:
                return True
            return any(
                d == 0 and between(*ends, point)
                for d, ends, point in (
                    (d1, (p, q), r), (d2, (p, q), s), (d3, (r, s), p), (d4, (r, s), q)
                )
            )  # fmt: skip

        def inside(p, t) -> bool:
            signs = {side(t[0], t[1], p), side(t[1], t[2], p), side(t[2], t[0], p)}
            return not (1 in signs and -1 in signs)

        pa, pb, t = flat(a), flat(b), [flat(i) for i in tri]
        if inside(pa, t) or inside(pb, t):
            return True
        return any(segments_meet(pa, pb, t[i], t[(i + 1) % 3]) for i in range(3))

    def segments_meet_triangles(self, a, b, t) -> np.ndarray:
        """Closed segments ``a``–``b`` (k,) against closed triangles ``t`` (k, 3), exactly."""
        if not len(a):
            return np.zeros(0, dtype=bool)
        t0, t1, t2 = t[:, 0], t[:, 1], t[:, 2]
        da, db = self.orient(t0, t1, t2, a), self.orient(t0, t1, t2, b)
        s1, s2, s3 = (
            self.orient(a, b, t0, t1),
            self.orient(a, b, t1, t2),
            self.orient(a, b, t2, t0),
        )
        through = ((s1 >= 0) & (s2 >= 0) & (s3 >= 0)) | ((s1 <= 0) & (s2 <= 0) & (s3 <= 0))
        coplanar = (da == 0) & (db == 0)
        hit = (da * db <= 0) & ~coplanar & through
        for k in np.flatnonzero(coplanar):
            hit[k] = self.coplanar_segment_meets(int(a[k]), int(b[k]), tuple(map(int, t[k])))
        return hit


def box_pairs(vertices: np.ndarray, faces: np.ndarray, batch: int = 2_000_000) -> np.ndarray:
    """Every pair (i < j) of faces whose closed bounding boxes overlap, (k, 2).

    Sweep and prune: sorted by the lower corner along the widest axis, face ``i`` can only
    overlap the faces after it whose lower corner is at most its upper corner there."""
    corners = vertices[faces]
    low, high = corners.min(axis=1), corners.max(axis=1)
    axis = int(np.argmax(high.max(axis=0) - low.min(axis=0)))
    order = np.argsort(low[:, axis], kind="stable")
    low, high = low[order], high[order]
    reach = np.searchsorted(low[:, axis], high[:, axis], side="right")
    counts = np.maximum(reach - np.arange(len(order)) - 1, 0)
    found = []
    start = 0
    while start < len(order):
        stop = start + max(1, int(np.searchsorted(np.cumsum(counts[start:]), batch)))
        first = np.repeat(np.arange(start, stop), counts[start:stop])
        offsets = np.cumsum(counts[start:stop]) - counts[start:stop]
        second = first + 1 + np.arange(len(first)) - np.repeat(offsets, counts[start:stop])
        keep = np.all((low[first] <= high[second]) & (low[second] <= high[first]), axis=1)
        found.append(np.sort(order[np.stack([first[keep], second[keep]], axis=1)], axis=1))
        start = stop
    return np.concatenate(found) if found else np.zeros((0, 2), dtype=np.int64)


def crossings(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """Face pairs meeting where the mesh does not join them: (pairs sharing no vertex (k, 2),
    pairs sharing one vertex (l, 2), edge pairs folded flat)."""
    exact = Exact(vertices)
    pairs = box_pairs(vertices, faces)
    fa, fb = faces[pairs[:, 0]], faces[pairs[:, 1]]
    same = fa[:, :, None] == fb[:, None, :]  # (k, 3, 3): vertex i of a is vertex j of b
    shared = same.any(axis=2).sum(axis=1)

    def edge_hits(first, second, rows):
        hit = np.zeros(len(rows), dtype=bool)
        for i, j in ((0, 1), (1, 2), (2, 0)):
            hit |= exact.segments_meet_triangles(first[rows, i], first[rows, j], second[rows])
        return hit

    apart = np.flatnonzero(shared == 0)
    hit = edge_hits(fa, fb, apart) | edge_hits(fb, fa, apart)

    one = np.flatnonzero(shared == 1)
    # each face's two vertices that are not the shared one, in order
    rest_a = fa[one][~same[one].any(axis=2)].reshape(-1, 2)
    rest_b = fb[one][~same[one].any(axis=1)].reshape(-1, 2)
    hit_one = exact.segments_meet_triangles(rest_a[:, 0], rest_a[:, 1], fb[one])
    hit_one |= exact.segments_meet_triangles(rest_b[:, 0], rest_b[:, 1], fa[one])

    two = np.flatnonzero(shared == 2)
    apex_a = fa[two][~same[two].any(axis=2)]
    apex_b = fb[two][~same[two].any(axis=1)]
    edge = fa[two][same[two].any(axis=2)].reshape(-1, 2)
    flat = exact.orient(edge[:, 0], edge[:, 1], apex_a, apex_b) == 0
    folds = 0
    for k in np.flatnonzero(flat):
        u, w = int(edge[k, 0]), int(edge[k, 1])
        na, nb = exact.cross(u, w, int(apex_a[k])), exact.cross(u, w, int(apex_b[k]))
        folds += sum(x * y for x, y in zip(na, nb, strict=True)) > 0
    folds += int(np.sum(shared == 3))
    return pairs[apart[hit]], pairs[one[hit_one]], folds


def manifold_verdict(vertices: np.ndarray, faces: np.ndarray) -> tuple[str, float, int, int]:
    """manifold3d's own status, volume, genus and body count of the mesh."""
    import manifold3d

    mesh = manifold3d.Mesh(
        vert_properties=np.ascontiguousarray(vertices, dtype=np.float32),
        tri_verts=np.ascontiguousarray(faces, dtype=np.uint32),
    )
    try:
        solid = manifold3d.Manifold(mesh)
    except Exception as error:  # manifold3d 4 raises for a non-manifold mesh
        return f"raised {error}", 0.0, 0, 0
    status = getattr(solid.status(), "name", str(solid.status()))
    if status != "NoError":
        return status, 0.0, 0, 0
    return status, float(solid.volume()), int(solid.genus()), len(solid.decompose())


def verdict(vertices, faces, *, genus: int | None, intersections: bool = True) -> Verdict:
    """The independent verdict on a mesh as a file would store it (without the exact
    triangle tests when ``intersections`` is false: those take seconds for 20k faces)."""
    v, f = stored(vertices, faces)
    status, volume, found_genus, bodies = manifold_verdict(v, f)
    result = Verdict(status, volume, found_genus if status == "NoError" else None, bodies)
    problems = result.problems
    collapsed = (f[:, 0] == f[:, 1]) | (f[:, 1] == f[:, 2]) | (f[:, 2] == f[:, 0])
    if collapsed.any():
        problems.append(f"{collapsed.sum()} faces collapse when rounded to float32")
        return result
    if status != "NoError":
        problems.append(f"manifold3d status {status}")
    else:
        if not volume > 0:
            problems.append(f"volume {volume} is not positive")
        if bodies != 1:
            problems.append(f"{bodies} bodies")
        if genus is not None and found_genus != genus:
            problems.append(f"genus {found_genus}, not {genus}")
    if not intersections:
        return result
    degenerate = Exact(v).degenerate(f)
    if degenerate.any():
        problems.append(f"{degenerate.sum()} faces of zero area")
    apart, one, folds = crossings(v, f)
    result.crossing = [tuple(map(int, p)) for p in apart]
    result.crossing_shared = [tuple(map(int, p)) for p in one]
    if len(apart):
        problems.append(f"{len(apart)} pairs of faces sharing no vertex meet")
    if len(one):
        problems.append(f"{len(one)} pairs of faces sharing one vertex meet elsewhere")
    if folds:
        problems.append(f"{folds} edges fold flat or faces repeat")
    return result
