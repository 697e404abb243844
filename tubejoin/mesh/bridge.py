r"""Bridging: join open ends of an existing mesh with tubes, keeping its vertices exactly.

The stages, one direction of data flow:

1. **Loops.** :func:`~tubejoin.mesh.boundary.boundary_loops` finds the mesh's boundary loops
   from its boundary half-edges, so each loop's order and orientation come from the mesh.
2. **Pairs.** :func:`choose_pairs` decides which loop joins which: the two loops of a mesh with
   two, outer to outer and bore to bore for two annular openings, or the pairs asked for.
3. **Ports.** Each loop of a pair becomes a port (:func:`make_port`), the tube end a spec would
   give:

   * centre :math:`c = \sum_e \ell_e m_e / \sum_e \ell_e`, the length-weighted mean of the edge
     midpoints :math:`m_e`;
   * radius :math:`\sqrt{A / \pi}`, the equal-area radius of the Newell area :math:`A`;
   * direction :math:`d`: the unit Newell normal of the *reversed* loop — the outward normal of
     the cap that would close the hole — where the faces around the loop face away from its axis
     (the outside of a stub, or a hole in a sheet); its opposite where they face the axis (the
     bore of a hollow stub), where the cap normal points back into the wall and the tube would
     fold. So the **mesh's own orientation decides** which way each tube leaves; like a spec's
     ``direction``, :math:`d` points out of its own tube toward the joint, and the tube arrives
     at the end port travelling along :math:`-d`.
   * ring: the loop's own vertices, ordered counter-clockwise about the travel tangent (for a
     start port :math:`d`, for an end port :math:`-d`); the start ring begins at the loop's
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

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..checks import as_stored, check
from ..errors import MeshError, SpecError
from ..geometry.bias import slice_tangents
from ..geometry.hermite import normalize
from ..geometry.pairing import RULES as PAIRING_RULES
from ..geometry.pairing import pair
from ..geometry.profiles import ProfileSamples
from ..geometry.tolerance import slice_samples
from ..limits import MAX_VERTICES
from ..spec import Spec, parse_spec
from ..text import counted
from ..typed import FloatArray, IntArray
from .boundary import (
    LoopShape,
    boundary_half_edges,
    euler_characteristic,
    loop_shape,
    trace_loops,
)
from .joint import Joint
from .rings import JointFrame, joint_frame
from .segment import loft_rings

BORE_FACING = -0.5
"""A loop whose :attr:`~tubejoin.mesh.boundary.LoopShape.facing` is below this is a bore (its
faces face the loop's axis); above it, the outside of a tube or a hole in a sheet."""


@dataclass(frozen=True)
class Loop:
    """A boundary loop of the input mesh.

    Attributes
    ----------
    index : int
        Its number in :func:`find_loops`'s list (what ``--loops`` names).
    vertices : (n,) int
        Vertex indices in the boundary half-edges' direction, from the smallest index.
    shape : LoopShape
    """

    index: int
    vertices: IntArray
    shape: LoopShape

    @property
    def bore(self) -> bool:
        """Whether the faces around the loop face its axis (the inside of a hollow stub)."""
        return self.shape.facing < BORE_FACING

    def describe(self) -> str:
        """One line: index, vertex count, centre, normal, radius, circularity, planarity."""
        shape = self.shape
        # rounding noise far below the loop's size is shown as 0
        noise = 1e-12 * (shape.radius + float(np.abs(shape.centre).max()))
        centre = ", ".join(
            f"{x:.6g}" for x in np.where(np.abs(shape.centre) < noise, 0.0, shape.centre)
        )
        normal = ", ".join(f"{x:.4f}" for x in shape.normal + 0.0)
        return (
            f"loop {self.index}: {len(self.vertices)} vertices, centre [{centre}], normal "
            f"[{normal}], radius {shape.radius:.6g}, circularity {shape.circularity:.4f}, "
            f"planarity {shape.planarity:.3g}" + (", bore" if self.bore else "")
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready data."""
        return {
            "index": self.index,
            "vertices": len(self.vertices),
            "bore": self.bore,
            **self.shape.to_dict(),
        }


def find_loops(vertices: ArrayLike, faces: ArrayLike) -> list[Loop]:
    """Every boundary loop of a mesh with its shape.

    Parameters
    ----------
    vertices : (n, 3) float
    faces : (m, 3) int
        Exactly equal vertices already merged.

    Returns
    -------
    list of Loop

    Raises
    ------
    MeshError
        See :func:`~tubejoin.mesh.boundary.boundary_half_edges` and
        :func:`~tubejoin.mesh.boundary.trace_loops`.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    edges, owners = boundary_half_edges(faces)
    loops = trace_loops(edges)
    return [
        Loop(
            number,
            loop,
            loop_shape(vertices, loop, faces[owners[np.searchsorted(edges[:, 0], loop)]]),
        )
        for number, loop in enumerate(loops)
    ]


def _listing(loops: Sequence[Loop]) -> str:
    return "; ".join(loop.describe() for loop in loops) if loops else "none"


def choose_pairs(
    loops: Sequence[Loop], requested: Sequence[int] | Sequence[Sequence[int]] | None = None
) -> list[tuple[int, int]]:
    """Which loop joins which.

    Parameters
    ----------
    loops : sequence of Loop
    requested : sequence of int, or of pairs, optional
        Loop indices, taken two by two (``[0, 1]``, ``[0, 2, 1, 3]`` or ``[[0, 2], [1, 3]]``).
        Without it, a mesh with two loops bridges them, and a mesh with four loops forming two
        annular openings (each bore inside one outer loop) bridges outer to outer and bore to
        bore.

    Returns
    -------
    list of (start, end)
        Loop indices.

    Raises
    ------
    MeshError
        For any other count of loops, an index out of range or repeated, or loops that would
        stay open; the message lists the loops.
    """
    if not loops:
        raise MeshError("the mesh is closed (no boundary loops): nothing to bridge")
    if requested is None:
        if len(loops) == 2:
            return [(0, 1)]
        annuli = _annular_pairs(loops) if len(loops) == 4 else None
        if annuli is not None:
            return annuli
        raise MeshError(
            f"the mesh has {counted(len(loops), 'boundary loop')}; bridging needs 2 (or two "
            f"annular openings of 2 each); name them with --loops I,J: {_listing(loops)}"
        )
    flat = [int(i) for i in np.asarray(requested, dtype=np.int64).ravel()]
    if not flat or len(flat) % 2:
        raise MeshError(f"--loops needs an even number of loop indices, got {flat}")
    unknown = [i for i in flat if not 0 <= i < len(loops)]
    if unknown:
        raise MeshError(
            f"--loops: no loop {unknown[0]}; the mesh has {len(loops)}: {_listing(loops)}"
        )
    if len(set(flat)) != len(flat):
        raise MeshError(f"--loops names a loop twice: {flat}")
    left = [loop for loop in loops if loop.index not in flat]
    if left:
        raise MeshError(
            f"bridging loops {', '.join(map(str, flat))} leaves "
            f"{'loop' if len(left) == 1 else 'loops'} {', '.join(str(x.index) for x in left)} "
            f"open, so the result would not be closed: {_listing(loops)}"
        )
    return [(flat[i], flat[i + 1]) for i in range(0, len(flat), 2)]


def _annular_pairs(loops: Sequence[Loop]) -> list[tuple[int, int]] | None:
    """Outer-to-outer and bore-to-bore pairs of two annular openings, or ``None`` if the four
    loops are not unambiguously two annuli (two outer loops, each with one bore whose centre is
    within its radius)."""
    outer = [loop for loop in loops if not loop.bore]
    bores = [loop for loop in loops if loop.bore]
    if len(outer) != 2 or len(bores) != 2:
        return None
    owners = []
    for bore in bores:
        inside = [
            o
            for o in outer
            if np.linalg.norm(bore.shape.centre - o.shape.centre) < o.shape.radius
            and bore.shape.radius < o.shape.radius
        ]
        if len(inside) != 1:
            return None
        owners.append(inside[0].index)
    if owners[0] == owners[1]:
        return None
    first = bores[0] if owners[0] == outer[0].index else bores[1]
    second = bores[1] if first is bores[0] else bores[0]
    return [(outer[0].index, outer[1].index), (first.index, second.index)]


@dataclass(frozen=True)
class Port:
    """One end of a bridging tube, from a loop.

    Attributes
    ----------
    loop : int
        The loop's index.
    ring : (n,) int
        The loop's vertex indices ordered counter-clockwise about the travel tangent, from the
        seam vertex.
    centre : (3,) float
    direction : (3,) float
        Unit, out of its own tube toward the joint (a spec's ``direction``).
    radius : float
    """

    loop: int
    ring: IntArray
    centre: FloatArray
    direction: FloatArray
    radius: float

    @property
    def seam(self) -> int:
        """The ring's vertex 0 (a vertex index)."""
        return int(self.ring[0])


def make_port(loop: Loop, *, at_start: bool) -> Port:
    """The port of ``loop`` at the start or the end of a tube (see the module docstring).

    Parameters
    ----------
    loop : Loop
    at_start : bool
        The start ring runs counter-clockwise about :math:`d`, the end ring about :math:`-d`.

    Returns
    -------
    Port
        The end ring still starts at the loop's vertex 0; :func:`plan_tube` turns it to the
        carried seam.
    """
    direction = -loop.shape.normal if loop.bore else loop.shape.normal
    # the loop in its own order runs counter-clockwise about -normal
    reverse = at_start != loop.bore
    ring = np.roll(loop.vertices[::-1], 1) if reverse else loop.vertices
    return Port(loop.index, ring, loop.shape.centre, direction, loop.shape.radius)


@dataclass(frozen=True)
class Tube:
    """One bridging tube, planned.

    Attributes
    ----------
    start, end : Port
    inward : bool
        Wound toward its axis (between bores) rather than outward.
    spec : Spec
        The joint a spec would describe: the ports' centres, directions and radii, the start
        seam, ``segments`` the start ring's size and ``samples`` rows.
    frame : JointFrame
    pairs : (K, 2) int
        The slices: start-ring vertex ``i`` to end-ring vertex ``j``, a staircase from
        ``(0, 0)``.
    pairing : str
        The rule that chose them.
    """

    start: Port
    end: Port
    inward: bool
    spec: Spec
    frame: JointFrame
    pairs: IntArray
    pairing: str = "arclength"

    @property
    def slices(self) -> int:
        """Slice splines of the tube."""
        return len(self.pairs)

    @property
    def new_vertices(self) -> int:
        """Vertices the tube adds (its interior rows)."""
        return (self.spec.samples - 2) * self.slices

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready data."""
        return {
            "loops": [self.start.loop, self.end.loop],
            "inward": self.inward,
            "vertices": [len(self.start.ring), len(self.end.ring)],
            "pairing": self.pairing,
            "slices": self.slices,
            "samples": self.spec.samples,
            "seams": [self.start.seam, self.end.seam],
            "bias": {"kind": self.spec.bias.kind, **self.spec.bias.params},
        }


def _vertex_spacing(vertices: FloatArray, port: Port) -> float:
    points = vertices[port.ring]
    return float(np.linalg.norm(np.roll(points, -1, axis=0) - points, axis=1).mean())


def plan_tube(
    vertices: ArrayLike,
    first: Loop,
    second: Loop,
    *,
    bias: str | Mapping[str, Any] | None = None,
    samples: int | None = None,
    tolerance: float | None = None,
    pairing: str = "arclength",
    name: str = "bridge",
    units: str = "mm",
) -> Tube:
    """Ports, frame and resolution of the tube from loop ``first`` to loop ``second``.

    Parameters
    ----------
    vertices : (n, 3) float
    first, second : Loop
    bias : str or mapping, optional
        A bias rule name or a spec's ``bias`` mapping (default ``linear``).
    samples : int, optional
        Rows of the tube, both loops included (as a spec's ``samples``). Default: rows spaced
        like the loops' vertices, :math:`S = \\max(2, \\operatorname{round}(\\ell / h) + 1)` with
        :math:`\\ell` the centre curve's length and :math:`h` the mean edge length of both loops.
    tolerance : float, optional
        Instead of ``samples``: the rows that keep every slice's polyline within ``tolerance``
        of its hermite (Wang's bound, :func:`tubejoin.geometry.tolerance.slice_samples`). Around
        the tube the resolution is the loops' own.
    pairing : str
        A rule of :data:`tubejoin.geometry.pairing.RULES` (see :func:`ring_pairs`).
    name, units : str

    Returns
    -------
    Tube

    Raises
    ------
    MeshError
        For loops that cannot be bridged: one a bore and the other not (one part of the mesh
        wound inside out, or an outer loop paired with a bore).
    SpecError
        For a bad ``bias`` or ``samples``, naming the field.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    if first.bore != second.bore:
        bore, other = (first, second) if first.bore else (second, first)
        raise MeshError(
            f"loops {first.index} and {second.index} cannot be bridged: the faces around loop "
            f"{bore.index} face its axis and those around loop {other.index} face away from "
            f"it (a part of the mesh is wound inside out, or a bore is paired with an outer "
            f"loop)"
        )
    if pairing not in PAIRING_RULES:
        raise SpecError(
            "pairing",
            f"unknown pairing rule {pairing!r}; expected one of: {', '.join(PAIRING_RULES)}",
        )
    start, end = make_port(first, at_start=True), make_port(second, at_start=False)
    data = {
        "name": name,
        "units": units,
        "start": _end_data(start),
        "end": _end_data(end),
        "segments": len(start.ring),
        "samples": 2 if samples is None else samples,
        "seam": (vertices[start.seam] - start.centre).tolist(),
        "bias": bias,
    }
    spec = parse_spec(data)
    frame = joint_frame(spec)
    end = replace(end, ring=_turn_to_seam(vertices, end, frame))
    pairs = ring_pairs(pairing, vertices[start.ring], vertices[end.ring], frame)
    if tolerance is not None:
        if samples is not None:
            raise SpecError("tolerance", "give samples or tolerance, not both")
        if not tolerance > 0:
            raise SpecError("tolerance", f"must be > 0, got {tolerance!r}")
        a, b = vertices[start.ring[pairs[:, 0]]], vertices[end.ring[pairs[:, 1]]]
        m0, m1 = slice_tangents(
            frame.bias_kind, a, b, frame.start_tangent, frame.end_tangent, frame.bias_params
        )
        spec = replace(spec, samples=slice_samples(a, m0, b, m1, tolerance))
    elif samples is None:
        points, _ = frame.centre_curve()
        length = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())
        spacing = (_vertex_spacing(vertices, start) + _vertex_spacing(vertices, end)) / 2.0
        spec = replace(spec, samples=max(2, round(length / spacing) + 1))
    return Tube(start, end, first.bore, spec, frame, pairs, pairing)


def ring_samples(
    points: ArrayLike, centre: ArrayLike, tangent: ArrayLike, seam: ArrayLike
) -> ProfileSamples:
    r"""What the pairing rules need of a ring of given 3-D vertices.

    The ring is projected into its frame: :math:`x_k = ((p_k - c) \cdot u, (p_k - c) \cdot v)`
    with :math:`u` the seam and :math:`v = t \times u`. ``fractions`` are the arc length from
    vertex 0 over the perimeter, ``normals`` the unit bisectors of the two edges' outward normals
    :math:`(\Delta y, -\Delta x)` at each vertex. A loop's vertices sample a smooth curve, so no
    vertex is a sharp corner (``normal_spread`` 0).

    Parameters
    ----------
    points : (n, 3) float
        Counter-clockwise about ``tangent``.
    centre, tangent, seam : (3,) float
        ``tangent`` and ``seam`` unit and perpendicular.

    Returns
    -------
    ProfileSamples
    """
    offsets = np.asarray(points, dtype=np.float64) - centre
    u = np.asarray(seam, dtype=np.float64)
    flat = np.stack([offsets @ u, offsets @ np.cross(tangent, u)], axis=1)
    edges = np.roll(flat, -1, axis=0) - flat
    lengths = np.linalg.norm(edges, axis=1)
    outward = normalize(np.stack([edges[:, 1], -edges[:, 0], np.zeros(len(edges))], axis=1))
    normals = normalize(outward + np.roll(outward, 1, axis=0))[:, :2]
    fractions = np.concatenate([[0.0], np.cumsum(lengths)[:-1]]) / lengths.sum()
    return ProfileSamples(flat, normals, np.zeros(len(flat)), fractions, np.zeros(len(flat), bool))


def ring_pairs(
    rule: str, start_points: ArrayLike, end_points: ArrayLike, frame: JointFrame
) -> IntArray:
    r"""The staircase of pairing ``rule`` between a tube's two rings of given vertices.

    Parameters
    ----------
    rule : str
        ``arclength`` (default: equal loops pair one to one), ``normal`` or ``distance``
        (:mod:`tubejoin.geometry.pairing`).
    start_points : (n0, 3) float
    end_points : (n1, 3) float
        The rings, vertex 0 first, counter-clockwise about the frame's tangents.
    frame : JointFrame
        The tube's frame; the rings are seen in ``(start_seam, start_tangent × start_seam)``
        and ``(end_seam, end_tangent × end_seam)``.

    Returns
    -------
    (K, 2) int
        From ``(0, 0)``; :math:`\max(n_0, n_1) \le K \le n_0 + n_1`.
    """
    start = ring_samples(start_points, frame.start_center, frame.start_tangent, frame.start_seam)
    end = ring_samples(end_points, frame.end_center, frame.end_tangent, frame.end_seam)
    return pair(rule, start, end, start_points, end_points)


def _end_data(port: Port) -> dict[str, Any]:
    return {
        "center": port.centre.tolist(),
        "direction": port.direction.tolist(),
        "radius": port.radius,
    }


def _turn_to_seam(vertices: FloatArray, port: Port, frame: JointFrame) -> IntArray:
    """The end ring rolled to start at the vertex whose direction from the centre, within the
    end plane, is nearest in angle to the carried seam :math:`u_e`."""
    offsets = vertices[port.ring] - port.centre
    tangent = frame.end_tangent
    radial = normalize(offsets - np.outer(offsets @ tangent, tangent))
    return np.roll(port.ring, -int(np.argmax(radial @ frame.end_seam)))


def tube_mesh(vertices: ArrayLike, tube: Tube, first_new: int) -> tuple[FloatArray, IntArray]:
    """The tube's new vertices and its faces, indexing the original vertices at both ends.

    The tube is :func:`tubejoin.mesh.segment.loft_rings` between the two ports' rings; its
    ring vertices are replaced by the loops' own vertex indices.

    Parameters
    ----------
    vertices : (n, 3) float
        The original mesh's vertices (the rings' coordinates come from here).
    tube : Tube
    first_new : int
        Index the tube's first new vertex will have.

    Returns
    -------
    new_vertices : ((S - 2) K, 3) float
        The interior rows of the tube, row-major (``K`` slices).
    faces : (F, 3) int
        Into the original vertices followed by the new ones; outward for a tube between outer
        loops, inward between bores.
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    frame, start, end = tube.frame, tube.start.ring, tube.end.ring
    lofted, faces = loft_rings(
        vertices[start],
        vertices[end],
        frame.start_tangent,
        frame.end_tangent,
        tube.pairs,
        samples=tube.spec.samples,
        bias_kind=frame.bias_kind,
        bias_params=frame.bias_params,
    )
    interior = len(lofted) - len(start) - len(end)
    index = np.concatenate([start, first_new + np.arange(interior), end])
    faces = index[faces]
    return lofted[len(start) : len(start) + interior], faces[:, ::-1] if tube.inward else faces


def expected_genus(faces: ArrayLike) -> int:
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
    **joint_options: Any,
) -> Joint:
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
        so (STL, glTF and single-precision PLY store float32). ``float64`` makes the joint's
        PLY double-precision (:attr:`Joint.double`).
    max_vertices : int
        Refuse a result with more vertices than this, before building it.
    **joint_options
        ``bias`` (rule name or mapping, default ``linear``), ``samples`` or ``tolerance``,
        ``pairing``
        (default ``arclength``), ``name``, ``units``.

    Returns
    -------
    Joint
        ``vertices`` are the input's, unchanged and in order, followed by the tubes' new ones;
        ``faces`` the input's followed by the tubes'; ``groups`` 0 for the input's faces and
        ``1 + t`` for tube ``t``; ``spec`` and ``frame`` those of the first tube.

    Raises
    ------
    MeshError
        When the mesh cannot be bridged as asked (the message lists its loops).
    SpecError
        For a bad bias rule or sample count.
    """
    vertices, faces = _mesh_arrays(vertices, faces)
    _, tubes = plan(vertices, faces, loops, **joint_options)
    return stitch(
        vertices,
        faces,
        tubes,
        check_mesh=check_mesh,
        self_check=self_check,
        precision=precision,
        max_vertices=max_vertices,
    )


def _mesh_arrays(vertices: ArrayLike, faces: ArrayLike) -> tuple[FloatArray, IntArray]:
    vertices = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    if faces.ndim != 2 or faces.shape[1:] != (3,) or not len(faces):
        raise MeshError("the mesh holds no triangles")
    if vertices.ndim != 2 or vertices.shape[1:] != (3,) or faces.min() < 0:
        raise MeshError("vertices must be (n, 3) and faces (m, 3) indices into them")
    if faces.max() >= len(vertices):
        raise MeshError(f"a face uses vertex {faces.max()}, but there are {len(vertices)}")
    return vertices, faces


def stitch(
    vertices: ArrayLike,
    faces: ArrayLike,
    tubes: Sequence[Tube],
    *,
    check_mesh: bool = True,
    self_check: bool = True,
    precision: str = "float32",
    max_vertices: int = MAX_VERTICES,
) -> Joint:
    """The input mesh plus planned tubes, stitched by vertex index and checked.

    Parameters and result as :func:`bridge`, with the tubes from :func:`plan`.
    """
    started = time.perf_counter()
    if precision not in ("float32", "float64"):
        raise ValueError(f"precision: must be 'float32' or 'float64', got {precision!r}")
    vertices, faces = _mesh_arrays(vertices, faces)
    genus = expected_genus(faces)
    total = len(vertices) + sum(tube.new_vertices for tube in tubes)
    if total > max_vertices:
        raise SpecError(
            "samples",
            f"the bridged mesh would have {total:,} vertices, more than the cap of "
            f"{max_vertices:,} (raise it with max_vertices=)",
        )
    parts, face_parts = [vertices], [faces]
    for tube in tubes:
        new, tube_faces_ = tube_mesh(vertices, tube, sum(len(p) for p in parts))
        parts.append(new)
        face_parts.append(tube_faces_)
    all_vertices = np.concatenate(parts)
    all_faces = np.concatenate(face_parts)
    groups = np.repeat(np.arange(len(face_parts)), [len(f) for f in face_parts])
    if not np.isfinite(all_vertices).all():
        raise MeshError("the bridge's geometry is not finite")
    report = None
    if check_mesh:
        stored = all_vertices if precision == "float64" else as_stored(all_vertices)
        firsts = np.cumsum([len(part) for part in parts])[:-1]

        def locate(which: IntArray) -> str:
            return locate_bridge_faces(all_faces, groups, tubes, firsts, which)

        report = check(
            stored, all_faces, expected_genus=genus, self_check=self_check, locate=locate
        )
    return Joint(
        tubes[0].spec,
        tubes[0].frame,
        all_vertices,
        all_faces,
        groups.astype(np.int64),
        report,
        time.perf_counter() - started,
        double=precision == "float64",
    )


def locate_bridge_faces(
    faces: IntArray,
    groups: IntArray,
    tubes: Sequence[Tube],
    first_new: ArrayLike,
    which: ArrayLike,
) -> str:
    """Where faces of a bridged mesh are: original faces by index, tube faces by row.

    Parameters
    ----------
    faces : (m, 3) int
    groups : (m,) int
        0 for the original faces, ``1 + t`` for tube ``t``.
    tubes : sequence of Tube
    first_new : (len(tubes),) int
        Index of each tube's first new vertex.
    which : (k,) int
        Face indices.

    Returns
    -------
    str
        e.g. ``"tube 0 (loops 0–1) rows 3–7; original faces 12, 13"``; row 0 is the start loop,
        a face's row the lowest of its vertices' rows.
    """
    which = np.unique(np.asarray(which, dtype=np.int64))
    parts = []
    for number, tube in enumerate(tubes):
        mine = which[groups[which] == number + 1]
        if not len(mine):
            continue
        corners = faces[mine] - int(np.asarray(first_new)[number])
        inside = (corners >= 0) & (corners < tube.new_vertices)
        rows = np.where(inside, 1 + corners // max(tube.slices, 1), tube.spec.samples - 1)
        rows = np.where(np.isin(faces[mine], tube.start.ring), 0, rows).min(axis=1)
        parts.append(
            f"tube {number} (loops {tube.start.loop}–{tube.end.loop}) rows "
            f"{rows.min()}–{rows.max() + 1}"
        )
    original = which[groups[which] == 0]
    if len(original):
        listed = ", ".join(str(int(i)) for i in original[:5]) + (" …" if len(original) > 5 else "")
        parts.append(f"original faces {listed}")
    return "; ".join(parts)
