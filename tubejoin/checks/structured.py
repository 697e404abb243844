r"""A structured certificate: most of a lofted mesh proved free of self-intersection, untested.

A mesh builder that knows its layout declares it as a :class:`MeshStructure`: quad grids of vertex
indices (:class:`Grid`) and, per quad, the ids of the faces that tile it. :func:`certify` proves
most face pairs of the grids apart without testing them; :func:`~.intersect.self_intersections`
sends everything else to the exact test, so the answer is always the full exact test's. A layout
that declares nothing, or declares it wrongly, is only slower — never wrong.

**What a layout must declare to get the fast path** is the contract of
:mod:`~tubejoin.checks.structure` (:class:`Grid`, :class:`MeshStructure`, :func:`verify`):
quad grids of vertex and face ids, checked once per grid object.

**The argument.** Each grid is cut into patches (blocks of quads:
:data:`~.patches.PATCH_COLUMNS` patch columns, rows about as long as the columns are wide, cut at
``bands``). Any two faces either lie in patches at grid distance :math:`\le 1` — then in one
*window* of 2 × 2 patches — or farther apart.

1. A window is a topological disk. It cannot intersect itself if some direction :math:`v` has
   :math:`n \cdot v > 0` for every triangle and the window's boundary projected along :math:`v` is
   a simple closed curve: the projection is then one-to-one (at a point inside, its degree is the
   number of triangles over the point, each counted +1, and equals the boundary's winding number,
   1; two faces touching beyond the vertices they share would make a point covered twice or a
   boundary point visited twice). :math:`n \cdot v > 0` follows from per-patch normal cones
   (axis :math:`a`, half-angle :math:`\theta` widened by each normal's rounding bound) with
   :math:`\angle(a, v) + \theta < 90°`; simplicity from a star test: seen from the boundary's mean
   point every boundary edge turns strictly counter-clockwise, and the boundary winds once.
   Sectors far apart around a collapsed row's vertex (a cap's centre) share it and lie in no
   common window: each fan is proved one-to-one by its own exact sweep test
   (:func:`~.windows.unproven_fans`), or its faces are left uncleared.
2. Farther patch pairs (and pairs of patches of different grids) are apart if their axis-aligned
   boxes are (:func:`~.broad.box_pairs`), or else their oriented boxes (axes: cone axis, along the
   rows, their cross product; 15-axis separating-axis test), or else their vertices projected on
   either cone axis (:func:`~.far.apart_along_axes`: across a hollow tube's wall). The face pairs
   of the rest are tested exactly.

The faces of every window that fails (1) become *uncleared*: they are tested exactly with every
face whose box they touch. Margins (cone :data:`~.windows.CONE_MARGIN`, star
:data:`~.windows.STAR_MARGIN` relative, boxes grown by :data:`BOX_PAD` of the coordinate scale)
are far above float64 rounding of the quantities they bound, so an uncertain case costs time,
never correctness.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from ..typed import BoolArray, FloatArray, IntArray
from .broad import box_pairs
from .far import (
    ALL_PAIRS_PATCHES,
    apart_along_axes,
    are_far,
    far_candidates,
    oriented_boxes,
    refine,
    separated,
)
from .patches import Patches, cones_and_boxes, cut_patches, patch_coordinates, patch_quads
from .structure import Grid, MeshStructure, verify
from .windows import failed_windows, unproven_fans

__all__ = ["Certificate", "Grid", "MeshStructure", "certify", "verify"]

BOX_PAD = 1e-9
"""Boxes grow by this fraction of the largest coordinate (covers rounding of projections)."""


@dataclass
class Certificate:
    """What :func:`certify` could not clear.

    Attributes
    ----------
    uncleared : (m,) bool
        Faces to test exactly against every face whose box they touch.
    extra : bool
        Whether :func:`certify` used its ``extra`` proofs.
    """

    uncleared: BoolArray
    _pairs: list[IntArray] = field(default_factory=list)
    extra: bool = True

    def far_pairs(self, chunk: int) -> Iterator[IntArray]:
        """Face pairs of far blocks that no box separates, in pieces of at most ``chunk``."""
        for pairs in self._pairs:
            for start in range(0, len(pairs), chunk):
                yield pairs[start : start + chunk]


def certify(
    vertices: FloatArray, faces: IntArray, structure: MeshStructure, *, extra: bool = True
) -> Certificate:
    """Prove what can be proved of ``structure``'s grids; the rest is left for the exact test.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    structure : MeshStructure
    extra : bool
        Also the proofs that clear more (the star test about a window's middle vertex, far
        pairs parted on a cone axis). Off, the candidates left, and their order, are those
        of the certificate before them, on which the counts of a search with a ``limit``
        (:func:`~.intersect.self_intersections`: "at least N pairs") were published.

    Returns
    -------
    Certificate
        Every intersecting pair of faces has a face marked ``uncleared`` or is among
        :meth:`Certificate.far_pairs`.
    """
    uncleared = np.ones(len(faces), dtype=bool)
    scale = float(np.abs(vertices).max()) + 1.0 if len(vertices) else 1.0
    pad = BOX_PAD * scale
    cut: list[Patches] = []
    parts: list[tuple[FloatArray, ...]] = []
    for grid in structure.grids:
        if not verify(grid, faces):
            continue
        patches = cut_patches(vertices, grid)
        if patches is None:
            continue
        declared = grid.faces[grid.faces >= 0]
        uncleared[declared] = False
        uncleared[unproven_fans(vertices, grid)] = True
        axis, cos_theta, lower, upper = cones_and_boxes(patches)
        failed = failed_windows(vertices, patches, axis, cos_theta, middle=extra)
        if failed.any():
            rp, cp = patches.shape
            quads = np.repeat(
                np.repeat(failed.reshape(rp, cp), np.diff(patches.row_bounds), axis=0),
                np.diff(patches.column_bounds),
                axis=1,
            )
            sent = grid.faces[quads]
            uncleared[sent[sent >= 0]] = True
        cut.append(patches)
        parts.append((axis, lower - pad, upper + pad, failed, *patch_coordinates(patches)))
    certificate = Certificate(uncleared, extra=extra)
    if not cut:
        return certificate
    axis, lower, upper, failed, row, column, rows, columns, apex = (
        np.concatenate(x) for x in zip(*parts, strict=True)
    )
    owner = np.repeat(np.arange(len(cut)), [len(part[0]) for part in parts])
    first_patch = np.concatenate([[0], np.cumsum([len(part[0]) for part in parts])])
    found_first, found_second = [], []
    if len(owner) <= ALL_PAIRS_PATCHES:
        i, j = far_candidates(tuple(cut), len(owner))
        keep = ~failed[i] & ~failed[j]
        keep &= ((lower[i] <= upper[j]) & (lower[j] <= upper[i])).all(axis=1)
        found_first.append(i[keep])
        found_second.append(j[keep])
        candidates = []
    else:
        candidates = box_pairs(lower, upper, active=~failed)
    for pairs in candidates:
        i, j = pairs[:, 0], pairs[:, 1]
        keep = (
            ~failed[i] & ~failed[j] & are_far(i, j, owner, row, column, rows, columns, apex, cut)
        )
        found_first.append(i[keep])
        found_second.append(j[keep])
    if not found_first:
        return certificate
    i, j = np.concatenate(found_first), np.concatenate(found_second)
    if not len(i):
        return certificate
    nodes = np.stack(
        [owner, *(patch_quads(cut, first_patch, owner, np.arange(len(owner))))], axis=1
    )
    need = np.zeros(len(owner), dtype=bool)
    need[i] = need[j] = True
    frame, center, half = oriented_boxes(cut, nodes, axis, need, pad)
    apart = separated(frame[i], half[i], center[i], frame[j], half[j], center[j])
    i, j = i[~apart], j[~apart]
    if extra and len(i):
        apart = apart_along_axes(cut, nodes, axis, i, j, pad)
        i, j = i[~apart], j[~apart]
    if len(i):
        refine(certificate._pairs, certificate.uncleared, cut, nodes[i], nodes[j], pad)
    return certificate
