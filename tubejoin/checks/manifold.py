r"""Stage 5: check a triangle mesh with manifold3d before anything is written.

The report looks at everything manifold3d's status alone does not: an inside-out mesh passes the
status check with a negative volume, and two bodies show as genus −1. A mesh passes when

* manifold3d's status is ``NoError`` (closed, oriented 2-manifold, finite vertices),
* its volume is positive (outward winding),
* it is exactly one body (or the number of bodies asked for), and
* its genus is the one expected (0 for a solid joint, 1 for a hollow one), when one is given, and
* no two faces meet beyond the vertices they share (:mod:`~tubejoin.checks.intersect`):
  manifold3d's status accepts a closed mesh that passes through itself.

The checks stop at the first stage that fails: a mesh that is not a manifold, is inside out, has
the wrong number of bodies or the wrong genus is not tested for self-intersection (the costly
stage); and that test stops once it has found the pairs a report lists (:data:`MAX_LISTED`),
reporting their count as "at least". The genus is a property of one body: a mesh of several
reports each body's (manifold3d's genus of the whole, :math:`1 - \chi/2` with the Euler
characteristic of all bodies together, is −1 for two spheres).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ..text import quantity
from ..typed import FloatArray

if TYPE_CHECKING:
    from .structured import MeshStructure


@dataclass(frozen=True)
class CheckReport:
    """What the check found.

    Attributes
    ----------
    status : str
        manifold3d's status name, ``"NoError"`` when the mesh is a valid manifold.
    volume, area : float
        Enclosed volume (negative when inside out) and surface area; 0 when not a manifold.
    bodies : int
        Connected components.
    genus : int or None
        manifold3d's genus of the mesh when it is one body; ``None`` (not defined) otherwise.
    expected_genus : int or None
    triangles : int
    failures : list of str
        One message per failed check; empty when the mesh passed.
    intersections : int or None
        Pairs of faces meeting beyond the vertices they share; ``None`` when not checked (not
        asked for, or an earlier stage failed).
    intersecting_faces : (k, 2) list of int
        The first (at most :data:`MAX_LISTED`) intersecting pairs, by face index.
    expected_volume : float or None
        An independent estimate of the volume, when the caller has one (a joint's centreline
        estimate, see :meth:`tubejoin.mesh.layout.JointLayout.volume`).
    body_genus : list of int
        Each body's genus, in manifold3d's ``decompose`` order.
    intersections_at_least : bool
        True when the test stopped early: ``intersections`` is a lower bound.
    """

    status: str
    volume: float
    area: float
    bodies: int
    genus: int | None
    expected_genus: int | None
    triangles: int
    failures: list[str] = field(default_factory=list)
    intersections: int | None = None
    intersecting_faces: list[list[int]] = field(default_factory=list)
    expected_volume: float | None = None
    body_genus: list[int] = field(default_factory=list)
    intersections_at_least: bool = False

    @property
    def passed(self) -> bool:
        """True when every check passed."""
        return not self.failures

    def to_dict(self) -> dict[str, Any]:
        """The report as JSON-ready data, with ``passed``."""
        return {**asdict(self), "passed": self.passed}


def as_stored(vertices: ArrayLike) -> FloatArray:
    """Vertices rounded to float32, as STL, glTF, OBJ and PLY store them, back in float64.

    The check looks at these rather than the computed values: a wall thinner than float32 can
    resolve passes in float64 and intersects once written.

    Parameters
    ----------
    vertices : (n, 3) float

    Returns
    -------
    (n, 3) float64
    """
    return np.asarray(vertices).astype(np.float32).astype(np.float64)


def manifold_and_status(
    vertices: ArrayLike, faces: ArrayLike, face_ids: ArrayLike | None = None
) -> tuple[Any | None, str]:
    """A ``manifold3d.Manifold`` and manifold3d's status name for double-precision input.

    manifold3d 3.x returns a Manifold whose ``status()`` names what is wrong; 4.x raises
    ``ManifoldError`` (its ``code`` the same status) for a mesh that is not an oriented
    2-manifold. Both come back here the same way.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    face_ids : (m,) int, optional
        Carried through booleans (a fitting's parts keep their faces' origin).

    Returns
    -------
    solid : manifold3d.Manifold or None
        ``None`` unless the status is ``"NoError"``.
    status : str
        e.g. ``"NoError"``, ``"NotManifold"``.
    """
    import manifold3d

    mesh = manifold3d.Mesh64(
        vert_properties=np.ascontiguousarray(vertices, dtype=np.float64),
        tri_verts=np.ascontiguousarray(faces, dtype=np.uint64),
        face_id=None if face_ids is None else np.ascontiguousarray(face_ids, dtype=np.uint64),
    )
    refused: type[Exception] | tuple[()] = getattr(manifold3d, "ManifoldError", ())
    try:
        solid = manifold3d.Manifold(mesh)
        status = solid.status().name
    except refused as error:
        return None, error.code.name  # type: ignore[attr-defined]
    return (solid if status == "NoError" else None), status


def to_manifold(vertices: ArrayLike, faces: ArrayLike, face_ids: ArrayLike | None = None) -> Any:
    """A ``manifold3d.Manifold`` of a mesh that is known to be valid (it passed :func:`check`).

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    face_ids : (m,) int, optional

    Raises
    ------
    ValueError
        When manifold3d does not take the mesh as an oriented 2-manifold: a caller's bug.
    """
    solid, status = manifold_and_status(vertices, faces, face_ids)
    if solid is None:
        raise ValueError(f"not a valid manifold: manifold3d status {status}")
    return solid


MAX_LISTED = 20
"""Intersecting face pairs kept in a report."""

Locator = Callable[[np.ndarray], str]
"""Describes where faces ``(k,) int`` are, e.g. ``"slices 10–14, samples 20–25"``."""


def describe_faces(vertices: ArrayLike, faces: ArrayLike, which: ArrayLike) -> str:
    """Where faces are in an arbitrary mesh: a few indices and their bounding box.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    which : (k,) int
        Face indices.

    Returns
    -------
    str
        e.g. ``"faces 3, 17, 18 …, within [0, 0, 0]–[1, 2, 1]"``.
    """
    which = np.unique(np.asarray(which, dtype=np.int64))
    corners = np.asarray(vertices, dtype=np.float64)[np.asarray(faces)[which]].reshape(-1, 3)
    listed = ", ".join(str(int(i)) for i in which[:5]) + (" …" if len(which) > 5 else "")
    low, high = (", ".join(f"{c:.6g}" for c in end) for end in (corners.min(0), corners.max(0)))
    return f"faces {listed}, within [{low}]–[{high}]"


def check(
    vertices: ArrayLike,
    faces: ArrayLike,
    *,
    expected_genus: int | None = None,
    expected_bodies: int | None = 1,
    self_check: bool = True,
    locate: Locator | None = None,
    structure: MeshStructure | None = None,
) -> CheckReport:
    """Check a mesh: manifold3d status, volume sign, body count, genus and self-intersection.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
        Indices into ``vertices``; the mesh must share vertices between faces (an STL read
        without merging is open everywhere).
    expected_genus : int, optional
        0 for a solid joint, 1 for a hollow one; not checked when ``None``.
    expected_bodies : int, optional
        Connected components the mesh must have (default 1); not checked when ``None`` (a
        print plate of several parts).
    self_check : bool
        Look for intersecting faces (:func:`~.intersect.self_intersections`); skipping it
        is faster but lets a mesh that passes through itself pass.
    locate : callable, optional
        ``locate(face_indices) -> str`` describing where intersecting faces are, for the
        failure message; default :func:`describe_faces`.
    structure : MeshStructure, optional
        The grids the mesh is made of, as its builder declares them
        (:mod:`~tubejoin.checks.structured`): the self-intersection test then proves most of
        the mesh apart without testing pairs. The answer is the same with or without it.

    Returns
    -------
    CheckReport
    """
    faces = np.asarray(faces)
    triangles = len(faces)
    if triangles == 0:
        return CheckReport("Empty", 0.0, 0.0, 0, 0, expected_genus, 0, ["mesh has no triangles"])
    solid, status = manifold_and_status(vertices, faces)
    failures: list[str] = []
    if solid is None:
        failures.append(f"manifold3d status {status} (not a closed, oriented 2-manifold)")
        return CheckReport(status, 0.0, 0.0, 0, 0, expected_genus, triangles, failures)
    volume = float(solid.volume())
    area = float(solid.surface_area())
    pieces = solid.decompose()
    bodies = len(pieces)
    body_genus = [int(piece.genus()) for piece in pieces] if bodies > 1 else [int(solid.genus())]
    genus = int(solid.genus()) if bodies == 1 else None
    if not volume > 0:
        failures.append(f"volume {quantity(volume)} is not positive (the mesh is inside out)")
    if expected_bodies is not None and bodies != expected_bodies:
        failures.append(f"{bodies} separate bodies, expected {expected_bodies}")
    elif expected_genus is not None and genus is not None and genus != expected_genus:
        failures.append(f"genus {genus}, expected {expected_genus}")
    intersections, listed, at_least = None, [], False
    if self_check and not failures:
        from .intersect import self_intersections

        pairs = self_intersections(vertices, faces, structure=structure, limit=MAX_LISTED)
        intersections, listed = len(pairs), pairs[:MAX_LISTED].tolist()
        at_least = len(pairs) >= MAX_LISTED
        if len(pairs):
            where = (
                locate(pairs.ravel())
                if locate is not None
                else describe_faces(vertices, faces, pairs.ravel())
            )
            count = f"at least {len(pairs):,}" if at_least else f"{len(pairs):,}"
            failures.append(f"self-intersection: {count} triangle pairs, {where}")
    return CheckReport(
        status,
        volume,
        area,
        bodies,
        genus,
        expected_genus,
        triangles,
        failures,
        intersections,
        listed,
        body_genus=body_genus,
        intersections_at_least=at_least,
    )
