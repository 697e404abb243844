r"""Bridging: join open ends of an existing mesh with tubes, keeping its vertices exactly.

The stages, one direction of data flow, in three modules: :mod:`.loops` (1, 2), :mod:`.tubes`
(3, 4) and :mod:`.stitch` (5, 6); :func:`plan` runs the first four and :func:`bridge` all six.

1. **Loops.** :func:`~tubejoin.mesh.boundary.boundary_loops` finds the mesh's boundary loops
   from its boundary half-edges, so each loop's order and orientation come from the mesh.
2. **Pairs.** :func:`choose_pairs` decides which loop joins which: the two loops of a mesh with
   two, outer to outer and bore to bore for two annular openings, or the pairs asked for.
3. **Ends.** Each loop of a pair becomes an end of its tube (:func:`bridge_end`, a
   :class:`BridgeEnd`), the tube end a spec would give:

   * centre :math:`c = \sum_e \ell_e m_e / \sum_e \ell_e`, the length-weighted mean of the edge
     midpoints :math:`m_e`;
   * radius :math:`\sqrt{A / \pi}`, the equal-area radius of the Newell area :math:`A`;
   * direction :math:`d`: the unit Newell normal of the *reversed* loop — the outward normal of
     the cap that would close the hole — where the faces around the loop face away from its axis
     (the outside of a stub, or a hole in a sheet); its opposite where they face the axis (the
     bore of a hollow stub), where the cap normal points back into the wall and the tube would
     fold. So the **mesh's own orientation decides** which way each tube leaves; like a spec's
     ``direction``, :math:`d` points out of its own tube toward the joint, and the tube arrives
     at the end travelling along :math:`-d`.
   * ring: the loop's own vertices, ordered counter-clockwise about the travel tangent (for a
     start ring :math:`d`, for an end ring :math:`-d`); the start ring begins at the loop's
     vertex 0 (its smallest vertex index), the end ring at the vertex nearest, in angle, to that
     seam carried along the centre curve by the rotation-minimizing frame (as ``build`` carries
     its end seam), so the tube is not twisted.
4. **Tube.** Slice :math:`k` is the biased hermite from start-ring vertex :math:`A_k` to end-ring
   vertex :math:`B_k` (:mod:`tubejoin.mesh.slices`); only the interior rows are new vertices.
5. **Stitch.** The tube's first and last rows *are* the loops' vertices: its faces index the
   original vertex array directly (no boolean, no resampling). A tube between outer loops is
   wound outward, one between bores inward, each edge shared with the loop's one face in the
   opposite direction.
6. **Check.** The original mesh plus the tubes is checked like every build: manifold3d status,
   one body, volume > 0, genus :math:`g = 1 - \chi / 2` from the input's Euler characteristic
   :math:`\chi` (a tube is an annulus glued along two circles, :math:`\chi = 0`, so bridging
   leaves :math:`\chi` unchanged), no self-intersection.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from numpy.typing import ArrayLike

from ...limits import MAX_VERTICES
from .loops import BORE_FACING, Loop, choose_pairs, find_loops, mesh_arrays
from .stitch import Bridged, bridged_genus, locate_bridge_faces, stitch, tube_mesh
from .tubes import BridgeEnd, Tube, bridge_end, plan_tube, ring_pairs, ring_samples

__all__ = [
    "BORE_FACING",
    "BridgeEnd",
    "Bridged",
    "Loop",
    "Tube",
    "bridge",
    "bridge_end",
    "bridged_genus",
    "choose_pairs",
    "find_loops",
    "locate_bridge_faces",
    "plan",
    "plan_tube",
    "ring_pairs",
    "ring_samples",
    "stitch",
    "tube_mesh",
]


def __dir__() -> list[str]:
    """The documented names (:data:`__all__`), for ``dir()`` and completion: not the typing
    and ``__future__`` names this module imports."""
    return sorted(__all__)


def plan(
    vertices: ArrayLike,
    faces: ArrayLike,
    loops: Sequence[int] | Sequence[Sequence[int]] | None = None,
    **tube_options: Any,
) -> tuple[list[Loop], list[Tube]]:
    """Find the loops, choose the pairs and plan one tube per pair.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
    loops : optional
        See :func:`choose_pairs`.
    **tube_options
        ``bias``, ``samples``, ``tolerance``, ``pairing``, ``name``, ``units`` (see
        :func:`plan_tube`). Without ``samples``, every tube gets the largest of their row
        counts.

    Returns
    -------
    loops : list of Loop
        Every loop of the mesh.
    tubes : list of Tube
    """
    found = find_loops(vertices, faces)
    pairs = choose_pairs(found, loops)
    tubes = [plan_tube(vertices, found[a], found[b], **tube_options) for a, b in pairs]
    if len(tubes) > 1 and tube_options.get("samples") is None:
        # one row count for all, so the outer and the bore of a hollow bridge stay row by row
        samples = max(tube.spec.samples for tube in tubes)
        tubes = [replace(tube, spec=replace(tube.spec, samples=samples)) for tube in tubes]
    return found, tubes


def bridge(
    vertices: ArrayLike,
    faces: ArrayLike,
    loops: Sequence[int] | Sequence[Sequence[int]] | None = None,
    *,
    check_mesh: bool = True,
    self_check: bool = True,
    precision: str = "float32",
    max_vertices: int = MAX_VERTICES,
    **tube_options: Any,
) -> Bridged:
    """Join open ends of a mesh with tubes whose end rings are the loops' own vertices.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
        An oriented surface with boundary; exactly equal vertices merged
        (:func:`tubejoin.exchange.load.merge_vertices`).
    loops : optional
        Which loops to join (see :func:`choose_pairs`); default: the only two, or two annuli.
    check_mesh, self_check : bool
        As for :func:`tubejoin.build`.
    precision : {"float32", "float64"}
        The precision the result will be written at: it is checked with its vertices rounded
        so (STL, glTF and single-precision PLY store float32). ``float64`` makes the result's
        PLY double-precision (:attr:`Bridged.double`).
    max_vertices : int
        Refuse a result with more vertices than this, before building it.
    **tube_options
        ``bias`` (rule name, mapping or :class:`~tubejoin.spec.Bias`, default ``linear``),
        ``samples`` or ``tolerance``, ``pairing`` (default ``arclength``), ``name``, ``units``.

    Returns
    -------
    Bridged
        ``vertices`` are the input's, unchanged and in order, followed by the tubes' new ones;
        ``faces`` the input's followed by the tubes'; ``groups`` 0 for the input's faces and
        ``1 + t`` for tube ``t``; ``tubes`` the planned tubes, ``spec`` the first one's.

    Raises
    ------
    MeshError
        When the mesh cannot be bridged as asked (the message lists its loops).
    SpecError
        For a bad bias rule or sample count.
    """
    vertices, faces = mesh_arrays(vertices, faces)
    _, tubes = plan(vertices, faces, loops, **tube_options)
    return stitch(
        vertices,
        faces,
        tubes,
        check_mesh=check_mesh,
        self_check=self_check,
        precision=precision,
        max_vertices=max_vertices,
    )
