"""The third and fourth stages of bridging: each loop of a pair becomes a tube end
(:func:`bridge_end`), and the tube between them is planned (:func:`plan_tube`): its spec, frame,
staircase (:func:`ring_pairs`) and rows."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ...errors import MeshError, SpecError
from ...geometry.hermite import normalize
from ...geometry.pairing import RULES as PAIRING_RULES
from ...geometry.pairing import pair
from ...geometry.profiles import ProfileSamples
from ...geometry.tolerance import slice_samples
from ...spec import Bias, Spec, TubeEnd, fields
from ...spec.parse import parse_bias
from ...typed import FloatArray, IntArray
from ..rings import JointFrame, joint_frame
from ..sections import given_section
from ..segment import Segment
from ..tube import TubeLayout
from .loops import Loop


@dataclass(frozen=True)
class BridgeEnd:
    """One end of a bridging tube, from a loop.

    Attributes
    ----------
    loop : int
        The loop's index.
    ring : (n,) int
        The loop's vertex indices ordered counter-clockwise about the travel tangent, from the
        seam vertex.
    center : (3,) float
    direction : (3,) float
        Unit, out of its own tube toward the joint (a spec's ``direction``).
    radius : float
    """

    loop: int
    ring: IntArray
    center: FloatArray
    direction: FloatArray
    radius: float

    @property
    def seam(self) -> int:
        """The ring's vertex 0 (a vertex index)."""
        return int(self.ring[0])


def bridge_end(loop: Loop, *, at_start: bool) -> BridgeEnd:
    """The end of ``loop``'s tube at its start or its end (see the module docstring).

    Parameters
    ----------
    loop : Loop
    at_start : bool
        The start ring runs counter-clockwise about :math:`d`, the end ring about :math:`-d`.

    Returns
    -------
    BridgeEnd
        The end ring still starts at the loop's vertex 0; :func:`plan_tube` turns it to the
        carried seam.
    """
    direction = -loop.shape.normal if loop.bore else loop.shape.normal
    # the loop in its own order runs counter-clockwise about -normal
    reverse = at_start != loop.bore
    ring = np.roll(loop.vertices[::-1], 1) if reverse else loop.vertices
    return BridgeEnd(loop.index, ring, loop.shape.center, direction, loop.shape.radius)


@dataclass(frozen=True)
class Tube:
    """One bridging tube, planned.

    Attributes
    ----------
    start, end : BridgeEnd
    inward : bool
        Wound toward its axis (between bores) rather than outward.
    spec : Spec
        The joint a spec would describe: the ends' centres, directions and radii, the start
        seam, ``segments`` the start ring's size and ``samples`` rows.
    frame : JointFrame
    pairs : (K, 2) int
        The slices: start-ring vertex ``i`` to end-ring vertex ``j``, a staircase from
        ``(0, 0)``.
    pairing : str
        The rule that chose them.
    """

    start: BridgeEnd
    end: BridgeEnd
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


def tube_layout(vertices: ArrayLike, tube: Tube) -> TubeLayout:
    """The tube's :class:`~tubejoin.mesh.tube.TubeLayout`: one segment between its two loops'
    rings as the input has them (:func:`~tubejoin.mesh.sections.given_section`), through its
    staircase, open at both ends, wound inward between bores. It gives the tube's rows, faces,
    grids and texture as every other form's layout does."""
    vertices = np.asarray(vertices, dtype=np.float64)
    frame = tube.frame
    segment = Segment(
        given_section(vertices[tube.start.ring], frame.start_tangent),
        given_section(vertices[tube.end.ring], frame.end_tangent),
        tube.pairs,
        frame.bias,
        tube.spec.samples,
    )
    return TubeLayout((segment,), open_ends=True, inward=tube.inward)


def _vertex_spacing(vertices: FloatArray, end: BridgeEnd) -> float:
    points = vertices[end.ring]
    return float(np.linalg.norm(np.roll(points, -1, axis=0) - points, axis=1).mean())


def plan_tube(
    vertices: ArrayLike,
    first: Loop,
    second: Loop,
    *,
    bias: str | Mapping[str, Any] | Bias | None = None,
    samples: int | None = None,
    tolerance: float | None = None,
    pairing: str = "arclength",
    name: str | None = "bridge",
    units: str | None = "mm",
) -> Tube:
    """Ends, frame and resolution of the tube from loop ``first`` to loop ``second``.

    Parameters
    ----------
    vertices : (n, 3) float
    first, second : Loop
    bias : str, mapping or Bias, optional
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
    name, units : str, optional
        ``None`` gives a spec's defaults (``joint``, ``mm``).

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
    start, end = bridge_end(first, at_start=True), bridge_end(second, at_start=False)
    seam = vertices[start.seam] - start.center
    spec = tube_spec(start, end, seam, bias=bias, samples=samples, name=name, units=units)
    frame = joint_frame(spec)
    end = replace(end, ring=_turn_to_seam(vertices, end, frame))
    pairs = ring_pairs(pairing, vertices[start.ring], vertices[end.ring], frame)
    if tolerance is not None:
        if samples is not None:
            raise SpecError("tolerance", "give samples or tolerance, not both")
        if not tolerance > 0:
            raise SpecError("tolerance", f"must be > 0, got {tolerance!r}")
        a, b = vertices[start.ring[pairs[:, 0]]], vertices[end.ring[pairs[:, 1]]]
        m0, m1 = frame.bias.tangents(a, b, frame.start_tangent, frame.end_tangent)
        spec = replace(spec, samples=slice_samples(a, m0, b, m1, tolerance))
    elif samples is None:
        points, _ = frame.center_curve()
        length = float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())
        spacing = (_vertex_spacing(vertices, start) + _vertex_spacing(vertices, end)) / 2.0
        spec = replace(spec, samples=max(2, round(length / spacing) + 1))
    return Tube(start, end, first.bore, spec, frame, pairs, pairing)


def ring_samples(
    points: ArrayLike, center: ArrayLike, tangent: ArrayLike, seam: ArrayLike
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
    offsets = np.asarray(points, dtype=np.float64) - center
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


def tube_spec(
    start: BridgeEnd,
    end: BridgeEnd,
    seam: ArrayLike,
    *,
    bias: str | Mapping[str, Any] | Bias | None = None,
    samples: int | None = None,
    name: str | None = "bridge",
    units: str | None = "mm",
) -> Spec:
    """The joint a spec would describe between two tube ends, validated as a spec's fields are.

    Parameters
    ----------
    start, end : BridgeEnd
        Their centres, directions and radii are the spec's ``start`` and ``end``.
    seam : (3,) float
        From the start centre toward the start ring's vertex 0 (stored unit).
    bias : str, mapping or Bias, optional
        A rule name or a spec's ``bias`` mapping, read as a spec file's ``bias`` is; default
        ``linear``.
    samples : int, optional
        Rows; default 2 (:func:`plan_tube` chooses them afterwards).
    name, units : str, optional
        ``None`` gives a spec's defaults (``joint``, ``mm``).

    Returns
    -------
    Spec
        ``segments`` the start ring's size; both counts marked as given.

    Raises
    ------
    SpecError
        Naming the field as :func:`tubejoin.spec.parse_spec` would (``bias.length: is
        required``, ``samples: must be >= 2, got 1``).
    """
    ends = []
    for key, given in (("start", start), ("end", end)):
        with fields.within(key):
            ends.append(TubeEnd(given.center.tolist(), given.direction.tolist(), given.radius))
    return Spec(
        name="joint" if name is None else name,
        units="mm" if units is None else units,
        start=ends[0],
        end=ends[1],
        segments=len(start.ring),
        samples=2 if samples is None else samples,
        seam=np.asarray(seam, dtype=np.float64).tolist(),
        bias=bias if isinstance(bias, Bias) else parse_bias(bias),
        fixed_segments=True,
        fixed_samples=True,
    )


def _turn_to_seam(vertices: FloatArray, end: BridgeEnd, frame: JointFrame) -> IntArray:
    """The end ring rolled to start at the vertex whose direction from the centre, within the
    end plane, is nearest in angle to the carried seam :math:`u_e`."""
    offsets = vertices[end.ring] - end.center
    tangent = frame.end_tangent
    radial = normalize(offsets - np.outer(offsets @ tangent, tangent))
    return np.roll(end.ring, -int(np.argmax(radial @ frame.end_seam)))
