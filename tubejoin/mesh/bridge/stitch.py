"""The last stages of bridging: each planned tube's faces stitched to the input by vertex
index (:func:`tube_mesh`), the whole checked against the genus bridging gives
(:func:`bridged_genus`), and failures located by tube and row (:func:`locate_bridge_faces`).
The result is a :class:`Bridged` mesh."""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ...checks import CheckReport, as_stored, check
from ...errors import MeshError, SpecError
from ...exchange.texture import CornerTexture
from ...limits import MAX_VERTICES
from ...spec import Spec
from ...typed import FloatArray, IntArray
from ..boundary import euler_characteristic
from ..output import BuiltMesh
from ..tube import TubeLayout
from .loops import mesh_arrays
from .texture import bridged_grids, bridged_texture
from .tubes import Tube, tube_layout


@dataclass(frozen=True)
class Bridged(BuiltMesh):
    """A bridged mesh: the input's vertices and faces, unchanged and first, then the tubes'.

    Attributes
    ----------
    tubes : tuple of Tube
        The tubes stitched in, in the order of their face groups.
    vertices : (n, 3) float
        The input's vertices, in order, followed by each tube's new ones.
    faces : (m, 3) int
        The input's faces followed by each tube's.
    groups : (m,) int
        0 for the input's faces, ``1 + t`` for tube ``t``'s.
    report : CheckReport or None
        ``None`` only when stitched with ``check_mesh=False``.
    seconds : float
        Time spent stitching and checking.
    double : bool
        Write the vertices as float64 where the format can (PLY, OBJ): a double-precision
        input's.
    indices : tuple of (n_t,) int
        Each tube's vertices in its own order: start ring, interior rows, end ring.
    layouts : tuple of TubeLayout
        Each tube's layout (:func:`~.tubes.tube_layout`): its rows, faces, grids, texture and
        the rows and slices its faces are located by.
    """

    tubes: tuple[Tube, ...]
    vertices: FloatArray
    faces: IntArray
    groups: IntArray
    report: CheckReport | None
    seconds: float
    double: bool = False
    indices: tuple[IntArray, ...] = ()
    layouts: tuple[TubeLayout, ...] = ()

    @property
    def texture(self) -> CornerTexture:
        """Per-corner texture coordinates: each tube's wall as a joint's, the input's faces
        projected (:func:`~.texture.bridged_texture`)."""
        return bridged_texture(self.vertices, self.faces, self.groups, self.layouts, self.indices)

    @property
    def spec(self) -> Spec:
        """The first tube's spec: the ``name`` and ``units`` the mesh is written with."""
        return self.tubes[0].spec


def tube_mesh(
    vertices: ArrayLike, tube: Tube, first_new: int, layout: TubeLayout | None = None
) -> tuple[FloatArray, IntArray, IntArray]:
    """The tube's new vertices and its faces, indexing the original vertices at both ends.

    The tube is its layout's wall (:func:`~.tubes.tube_layout`) between the two ends' rings;
    its ring vertices are replaced by the loops' own vertex indices.

    Parameters
    ----------
    vertices : (n, 3) float
        The original mesh's vertices (the rings' coordinates come from here).
    tube : Tube
    first_new : int
        Index the tube's first new vertex will have.
    layout : TubeLayout, optional
        The tube's layout, if already made (:func:`~.tubes.tube_layout`).

    Returns
    -------
    new_vertices : ((S - 2) K, 3) float
        The interior rows of the tube, row-major (``K`` slices).
    faces : (F, 3) int
        Into the original vertices followed by the new ones; outward for a tube between outer
        loops, inward between bores.
    index : (n0 + (S - 2) K + n1,) int
        The mesh's vertex for each of the tube's own (start ring, interior rows, end ring).
    """
    lofted, faces, _ = (layout or tube_layout(vertices, tube)).mesh()
    start, end = tube.start.ring, tube.end.ring
    interior = len(lofted) - len(start) - len(end)
    index = np.concatenate([start, first_new + np.arange(interior), end])
    return lofted[len(start) : len(start) + interior], index[faces], index


def bridged_genus(faces: ArrayLike) -> int:
    """Genus of the closed, connected result of bridging every loop of ``faces``:
    :math:`1 - \\chi / 2` (see :func:`~tubejoin.mesh.boundary.euler_characteristic`).

    Raises
    ------
    MeshError
        For an odd :math:`\\chi` (not an orientable surface).
    """
    chi = euler_characteristic(faces)
    if chi % 2:
        raise MeshError(f"the mesh's Euler characteristic {chi} is odd (not orientable)")
    return 1 - chi // 2


def stitch(
    vertices: ArrayLike,
    faces: ArrayLike,
    tubes: Sequence[Tube],
    *,
    check_mesh: bool = True,
    self_check: bool = True,
    precision: str = "float32",
    max_vertices: int = MAX_VERTICES,
) -> Bridged:
    """The input mesh plus planned tubes, stitched by vertex index and checked.

    Parameters and result as :func:`bridge`, with the tubes from :func:`plan`.
    """
    started = time.perf_counter()
    if precision not in ("float32", "float64"):
        raise ValueError(f"precision: must be 'float32' or 'float64', got {precision!r}")
    vertices, faces = mesh_arrays(vertices, faces)
    genus = bridged_genus(faces)
    total = len(vertices) + sum(tube.new_vertices for tube in tubes)
    if total > max_vertices:
        raise SpecError(
            "samples",
            f"the bridged mesh would have {total:,} vertices, more than the cap of "
            f"{max_vertices:,} (raise it with max_vertices=)",
        )
    parts, face_parts, indices = [vertices], [faces], []
    layouts = tuple(tube_layout(vertices, tube) for tube in tubes)
    for tube, layout in zip(tubes, layouts, strict=True):
        new, tube_faces_, index = tube_mesh(vertices, tube, sum(len(p) for p in parts), layout)
        parts.append(new)
        face_parts.append(tube_faces_)
        indices.append(index)
    all_vertices = np.concatenate(parts)
    all_faces = np.concatenate(face_parts)
    groups = np.repeat(np.arange(len(face_parts)), [len(f) for f in face_parts])
    if not np.isfinite(all_vertices).all():
        raise MeshError("the bridge's geometry is not finite")
    report = None
    if check_mesh:
        stored = all_vertices if precision == "float64" else as_stored(all_vertices)

        def locate(which: IntArray) -> str:
            return locate_bridge_faces(groups, tubes, which, layouts)

        offsets = np.cumsum([len(f) for f in face_parts])[:-1]
        report = check(
            stored,
            all_faces,
            expected_genus=genus,
            self_check=self_check,
            locate=locate,
            structure=bridged_grids(layouts, indices, offsets.tolist()),
        )
    return Bridged(
        tuple(tubes),
        all_vertices,
        all_faces,
        groups.astype(np.int64),
        report,
        time.perf_counter() - started,
        double=precision == "float64",
        indices=tuple(indices),
        layouts=layouts,
    )


def tube_cells(layout: TubeLayout) -> tuple[IntArray, IntArray]:
    """The row and the slice of each of a tube's faces, in :func:`tube_mesh`'s order.

    Parameters
    ----------
    layout : TubeLayout
        The tube's (:func:`~.tubes.tube_layout`).

    Returns
    -------
    rows : (F,) int
        The strip of each face, by its lower row: row 0 is the start loop, row ``S - 1`` the
        end loop.
    slices : (F,) int
        The slice (staircase pair) each face follows: every strip of a tube runs along its
        ``K`` slices (:func:`~tubejoin.mesh.segment.segment_staircases`).
    """
    _, rows, steps = layout.wall_faces()[0]
    return rows, steps


def locate_bridge_faces(
    groups: IntArray, tubes: Sequence[Tube], which: ArrayLike, layouts: Sequence[TubeLayout]
) -> str:
    """Where faces of a bridged mesh are: original faces by index, tube faces by row and slice.

    Parameters
    ----------
    groups : (m,) int
        0 for the original faces, ``1 + t`` for tube ``t`` (each tube's faces one block, in
        order, as :func:`stitch` makes them).
    tubes : sequence of Tube
    which : (k,) int
        Face indices.
    layouts : sequence of TubeLayout
        The tubes' layouts (:attr:`Bridged.layouts`), whose faces' rows and slices are read.

    Returns
    -------
    str
        e.g. ``"tube 0 (loops 0–1) rows 3–7, slices 10–14; original faces 12, 13"``. Rows count
        the tube's rings from 0 at its start loop (``rows a–b``: the strips between rings ``a``
        and ``b``); slices are its staircase's pairs from the start loop's seam vertex, as
        :func:`plan` gives them (``Tube.pairs``).
    """
    which = np.unique(np.asarray(which, dtype=np.int64))
    parts = []
    for number, (tube, layout) in enumerate(zip(tubes, layouts, strict=True)):
        mine = which[groups[which] == number + 1]
        if not len(mine):
            continue
        rows, slices = (
            cells[mine - np.searchsorted(groups, number + 1)] for cells in tube_cells(layout)
        )
        parts.append(
            f"tube {number} (loops {tube.start.loop}–{tube.end.loop}) rows "
            f"{rows.min()}–{rows.max() + 1}, slices {slices.min()}–{slices.max()}"
        )
    original = which[groups[which] == 0]
    if len(original):
        listed = ", ".join(str(int(i)) for i in original[:5]) + (" …" if len(original) > 5 else "")
        parts.append(f"original faces {listed}")
    return "; ".join(parts)
