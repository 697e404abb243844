r"""Parts: a branch fitting as the union of runs and joints.

Each part is first built as a solid — a joint without its wall, or a run without its wall — and
checked on its own. The fitting's solid is the union of every part's solid, one call of
manifold3d's ``Manifold.batch_boolean``. Parts with a ``wall`` also give a *bore*: the solid of
radii :math:`r - w` along the same frames, lengthened by :data:`BORE_MARGIN` :math:`\times w` past
both open ends so that no face of a bore is coplanar with an end face; the hollow fitting is the
union minus the union of the bores.

An open end of a part whose centre lies inside another part's solid (winding number,
:func:`~tubejoin.geometry.winding.winding_numbers`) is joined to it; every other open end is a
*port* of the fitting. The union is checked as any mesh — manifold3d status, positive volume, one
body, no self-intersection — with the genus the parts imply: :math:`P - 1` for a hollow fitting
with :math:`P` ports of hollow parts, plus one per closed loop; and its volume must lie between
the largest part's and the sum of all parts'. The check looks at the union as stored (float32);
when rounding makes its slivers cross their neighbours, they are collapsed
(:func:`sliver_repairs`), and the first repaired mesh that passes its check is what is stored.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import partial
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..checks import CheckReport, as_stored, check
from ..errors import SpecError
from ..geometry.winding import winding_numbers
from ..limits import MAX_VERTICES
from ..spec import Spec
from ..spec.fit import sleeve_length
from ..spec.run import PartsSpec, RunSpec
from ..typed import FloatArray, IntArray
from .joint import Joint, build_joint
from .layout import joint_layout
from .output import BuiltMesh
from .run import Run, build_run, run_layout
from .tube import TubeLayout
from .union import property_solid, sliver_repairs, textured_solid, union_mesh

BORE_MARGIN = 0.5
"""How far a bore reaches past an open end, in wall thicknesses."""

GROUP_STRIDE = 16
"""Smoothing groups of part ``p`` are numbered from ``p * GROUP_STRIDE`` through the union."""

BORE_GROUPS = 8
"""A part's bore's faces are numbered from ``p * GROUP_STRIDE + BORE_GROUPS``: the face ids tell
each face of the union the part, and the surface of it, it lies on."""


@dataclass(frozen=True)
class Assembly(BuiltMesh):
    """A built fitting.

    Attributes
    ----------
    spec : PartsSpec
    parts : tuple of Joint or Run
        Every part's solid, each with its own check report.
    vertices : (n, 3) float
    faces : (m, 3) int
    groups : (m,) int
        Smoothing groups carried through the union from the parts' walls, caps and rims.
    report : CheckReport or None
    seconds : float
    ports : int
        Open ends not inside another part (:attr:`port_count`).
    uv : (m, 3, 2) float or None
        Texture coordinates of each face's corners: the parts' own, carried through the union
        and interpolated on the faces it cuts (:mod:`.union`); ``None`` for a failed fitting.
    fillets : tuple of (c, q, 3) float
        A blended fitting's fillet slices, one array per crease loop or piece of one (outside,
        then in the bores): ``c`` columns round the crease, each the ``q`` points of its
        hermite from the contact on the thicker tube to the contact on the thinner one
        (:mod:`.blend`).
    fillets_closed : tuple of bool
        Per fillet, whether it goes all round its crease (else it is a piece ending where the
        tubes touch).
    """

    spec: PartsSpec
    parts: tuple[Joint | Run, ...]
    vertices: FloatArray
    faces: IntArray
    groups: IntArray
    report: CheckReport | None
    seconds: float
    ports: int
    uv: FloatArray | None = None
    fillets: tuple[FloatArray, ...] = ()
    fillets_closed: tuple[bool, ...] = ()

    @property
    def part_count(self) -> int:
        return len(self.parts)

    @property
    def port_count(self) -> int:
        return self.ports

    @property
    def segment_count(self) -> int:
        """Segments (joints) of every part."""
        return sum(part.segment_count for part in self.parts)

    @property
    def texture(self) -> Any:
        """The union's per-corner texture coordinates
        (:class:`~tubejoin.exchange.texture.CornerTexture`), ``None`` without a mesh."""
        from ..exchange.texture import CornerTexture

        return None if self.uv is None else CornerTexture(self.uv)

    @property
    def crease(self) -> float:
        r"""Crease angle (degrees) of the exported normals: the union's smoothing groups need
        not follow its junctions (manifold3d 4 gives the tee's walls one group), so normals
        also split where faces meet at more than
        :math:`\max(\theta_0, 1.5\,\theta_p)`, with :math:`\theta_0` =
        :data:`~tubejoin.exchange.normals.CREASE_DEGREES` and :math:`\theta_p` the largest
        angle between neighbouring faces of a part's smooth surfaces, measured on the parts'
        own meshes (whose groups are right): 5.6° round a 64-sided tube, 45° round an 8-sided
        one. Faces the union cuts keep their part's planes, so no tube is split.
        """
        from ..exchange.normals import CREASE_DEGREES, largest_smooth_angle

        turns = [largest_smooth_angle(p.vertices, p.faces, p.groups) for p in self.parts]
        return max(CREASE_DEGREES, 1.5 * max(turns, default=0.0))


def collar_solid(collar: Any, group: int) -> Any:
    """A blend collar (:mod:`.blend`) as a textured manifold, its faces numbered ``group``:
    :math:`u` round the crease, :math:`v` across the collar's section."""
    vertices, faces = collar.mesh()
    columns, count = collar.polygons.shape[:2]
    j, i = np.meshgrid(np.arange(columns + 1), np.arange(count + 1), indexing="ij")
    source = (j % columns) * count + i % count
    properties = np.column_stack(
        [vertices[source.reshape(-1)], (j / columns).reshape(-1), (i / count).reshape(-1)]
    )
    fj, fi = np.divmod(faces, count)
    step_j = (fj.max(axis=1, keepdims=True) - fj > 1) & (fj == 0)  # across the seam
    step_i = (fi.max(axis=1, keepdims=True) - fi > 1) & (fi == 0)
    copies = (fj + step_j * columns) * (count + 1) + fi + step_i * count
    ids = np.full(len(faces), group, dtype=np.int64)
    return property_solid(properties, copies, source.reshape(-1), ids)


def part_wall(spec: Spec | RunSpec) -> float | None:
    """The wall a part's bore is cut with (a joint's thinner end's), ``None`` for a solid."""
    if not spec.hollow:
        return None
    if isinstance(spec, Spec):
        return min(wall for wall in (spec.wall_at("start"), spec.wall_at("end")) if wall)
    return spec.wall


def part_solid(
    spec: Spec | RunSpec,
    *,
    check_mesh: bool,
    max_vertices: int,
    self_check: bool,
    volume_band: tuple[float, float] | str | None = None,
) -> Joint | Run:
    """A part built and checked as a solid: its walls (top-level and per end) left out."""
    options = {
        "check_mesh": check_mesh,
        "max_vertices": max_vertices,
        "self_check": self_check,
        "volume_band": volume_band,
    }
    if isinstance(spec, Spec):
        start, end = (replace(tube, wall=None) for tube in (spec.start, spec.end))
        return build_joint(replace(spec, wall=None, start=start, end=end), **options)
    return build_run(replace(spec, wall=None), **options)


def part_bore(
    spec: Spec | RunSpec, part: Joint | Run, exposed: tuple[bool, bool] = (True, True)
) -> TubeLayout | None:
    """The bore of a part with a wall: the inner surface of the same counts and pieces as the
    part's solid (an ``arc`` past 90° split alike), lengthened past its ``exposed`` ends (its
    ports: its bore then opens cleanly through the cap) and not past an end inside another
    part (a branch starting on the main tube's axis, whose bore would otherwise poke through
    a main bore of its own radius beside the two points where they touch), capped as its
    sections are (:meth:`~.tube.TubeLayout.bore`)."""
    if not spec.hollow:
        return None
    if isinstance(part, Joint):
        assert isinstance(spec, Spec) and part.layout is not None
        walls = [wall for wall in (spec.wall_at("start"), spec.wall_at("end")) if wall]
        solid = part.layout
        layout = joint_layout(
            spec,
            part.frame,
            start_segments=solid.start_segments,
            end_segments=solid.end_segments,
            samples=solid.samples,
        )
        return layout.tube.bore(BORE_MARGIN * min(walls), exposed)
    assert isinstance(spec, RunSpec) and spec.wall is not None
    resolved = replace(spec, segments=part.spec.segments)  # a tolerance may have chosen it
    return run_layout(resolved, part.chain, part.frames).bore(BORE_MARGIN * spec.wall, exposed)


def _end_pair(exposed: np.ndarray) -> tuple[bool, bool]:
    """``exposed_ends``' row for a part as (start, end) (a closed loop has none: both)."""
    return (bool(exposed[0]), bool(exposed[1])) if len(exposed) == 2 else (True, True)


def part_ends(part: Joint | Run) -> FloatArray:
    """``(k, 3)`` centres of a part's open end faces (none for a closed loop)."""
    if isinstance(part, Joint):
        spec, frame = part.spec, part.frame
        return np.stack(
            [
                frame.start_center - frame.start_tangent * sleeve_length(spec.start),
                frame.end_center + frame.end_tangent * sleeve_length(spec.end),
            ]
        )
    if part.chain.closed:
        return np.empty((0, 3))
    return part.chain.centers[[0, -1]]


def exposed_ends(parts: tuple[Joint | Run, ...]) -> list[np.ndarray]:
    """Per part, which of its open ends lie outside every other part's solid."""
    ends = [part_ends(part) for part in parts]
    exposed = []
    for index, points in enumerate(ends):
        inside = np.zeros(len(points), dtype=bool)
        for other, part in enumerate(parts):
            if other != index and len(points):
                inside |= winding_numbers(points, part.vertices, part.faces) > 0.5
        exposed.append(~inside)
    return exposed


def fitting_genus(specs: tuple[Spec | RunSpec, ...], exposed: list[np.ndarray]) -> int | None:
    """:math:`P - 1` for a hollow fitting with :math:`P` ports of hollow parts, plus one per
    closed loop; ``None`` when a hollow fitting has no port (a sealed void)."""
    loops = sum(1 for spec in specs if isinstance(spec, RunSpec) and spec.closed)
    hollow_ports = sum(
        int(ends.sum()) for spec, ends in zip(specs, exposed, strict=True) if spec.hollow
    )
    if not any(spec.hollow for spec in specs):
        return loops
    return None if hollow_ports == 0 else loops + hollow_ports - 1


def _union_structure(parts: tuple[Joint | Run, ...]) -> Any:
    """What a union declares to its check: the parts its faces come from, each checked before
    it (:mod:`~tubejoin.checks.proven`). Bores and collars are not: certifying them first costs
    more than it saves (manifold3d merges a straight bore's coplanar facets, so few of its faces
    survive unchanged)."""
    from ..checks.structure import MeshStructure

    return MeshStructure(parts=tuple((as_stored(part.vertices), part.faces) for part in parts))


def _part_failure(name: str, report: CheckReport) -> CheckReport:
    return replace(report, failures=[f"part {name}: {failure}" for failure in report.failures])


def locate_union_faces(names: Sequence[str], ids: IntArray, which: ArrayLike) -> str:
    """Where faces of a fitting's union are: the part, and the part's surface, each lies on
    (its face id, :data:`GROUP_STRIDE` and :data:`BORE_GROUPS`).

    Parameters
    ----------
    names : sequence of str
        The parts' names, in order.
    ids : (m,) int
        The union's face ids.
    which : (k,) int
        Face indices.

    Returns
    -------
    str
        e.g. ``"part main, outside: faces 12, 40; part branch, bore: faces 7"``.
    """
    which = np.unique(np.asarray(which, dtype=np.int64))
    part, surface = np.divmod(ids[which], GROUP_STRIDE)
    in_bore = surface >= BORE_GROUPS
    texts = []
    for number, bore in sorted(set(zip(part.tolist(), in_bore.tolist(), strict=True))):
        mine = which[(part == number) & (in_bore == bore)]
        listed = ", ".join(str(int(i)) for i in mine[:5]) + (" …" if len(mine) > 5 else "")
        if number >= len(names):  # a blend's collar (mesh/blend.py)
            texts.append(f"blend fillet: faces {listed}")
            continue
        texts.append(f"part {names[number]}, {'bore' if bore else 'outside'}: faces {listed}")
    return "; ".join(texts)


def _volume_failures(
    volume: float, part_volumes: list[float], hollow: bool, blends: float = 0.0
) -> list[str]:
    """The union's volume against its band: at least the largest part's (a solid fitting), at
    most the sum of the parts' and of the blends' collars (``blends``, which only add)."""
    total = sum(part_volumes) + blends
    low = 0.0 if hollow else max(part_volumes)
    if low * (1 - 1e-6) <= volume <= total * (1 + 1e-6):
        return []
    added = " and blends'" if blends else ""
    return [
        f"union volume {volume:.6g} is outside {low:.6g}–{total:.6g} (the largest part's to the "
        f"sum of all parts'{added})"
    ]


def build_parts(
    spec: PartsSpec,
    *,
    check_mesh: bool = True,
    max_vertices: int = MAX_VERTICES,
    self_check: bool = True,
    volume_band: tuple[float, float] | str | None = None,
) -> Assembly:
    """Build a fitting; parameters as :func:`tubejoin.build` (``max_vertices`` applies to each
    part and to the union).

    Raises
    ------
    SpecError
        For too many vertices or a bad part (the field named ``parts[i]…``).
    """
    started = time.perf_counter()
    parts: list[Joint | Run] = []
    for index, part_spec in enumerate(spec.parts):
        try:
            parts.append(
                part_solid(
                    part_spec,
                    check_mesh=check_mesh,
                    max_vertices=max_vertices,
                    self_check=self_check,
                    volume_band=volume_band,
                )
            )
        except SpecError as error:
            field = error.field if error.field.startswith("parts[") else f"parts[{index}]"
            raise SpecError(field, error.message, spec.source) from None
    built = tuple(parts)
    exposed = exposed_ends(built)
    ports = int(sum(ends.sum() for ends in exposed))

    fillets: tuple[FloatArray, ...] = ()
    closed: tuple[bool, ...] = ()

    def finish(
        vertices: Any, faces: Any, groups: Any, report: CheckReport | None, uv: Any = None
    ) -> Assembly:
        seconds = time.perf_counter() - started
        return Assembly(
            spec, built, vertices, faces, groups, report, seconds, ports, uv, fillets, closed
        )

    for part in built:
        if part.report is not None and not part.report.passed:
            empty = np.empty((0, 3))
            return finish(
                empty,
                empty.astype(np.int64),
                np.empty(0, np.int64),
                _part_failure(part.name, part.report),
            )
    solids = [
        textured_solid(
            part.vertices,
            part.faces,
            part.groups,
            part.texture,
            face_ids=part.groups + GROUP_STRIDE * index,
        )
        for index, part in enumerate(built)
    ]
    layouts = [
        part_bore(part_spec, part, _end_pair(ends))
        for part_spec, part, ends in zip(spec.parts, built, exposed, strict=True)
    ]
    bores = []
    for index, bore in enumerate(layouts):
        if bore is not None:
            vertices, faces, groups = bore.mesh()
            ids = groups + GROUP_STRIDE * index + BORE_GROUPS
            bores.append(textured_solid(vertices, faces, groups, bore.texture(), face_ids=ids))
    blends = 0.0
    if spec.blended:
        from .blend import fitting_collars

        walls = [part_wall(part_spec) for part_spec in spec.parts]
        outside, inside = fitting_collars(spec, built, layouts, walls)
        blends = sum(collar.volume for collar in outside)
        fillets = tuple(collar.slices for collar in (*outside, *inside))
        closed = tuple(collar.closed for collar in (*outside, *inside))
        group = GROUP_STRIDE * len(built)
        solids.extend(collar_solid(c, group + k) for k, c in enumerate(outside))
        bores.extend(collar_solid(c, group + len(outside) + k) for k, c in enumerate(inside))
    union = union_mesh(solids, bores)
    if len(union.vertices) > max_vertices:
        raise SpecError(
            "parts",
            f"the union has {len(union.vertices):,} vertices, more than the cap of "
            f"{max_vertices:,} (raise it with --max-vertices)",
            spec.source,
        )
    report = None
    if check_mesh:
        genus = fitting_genus(spec.parts, exposed)
        names = [part.name for part in built]
        report = check(
            as_stored(union.vertices),
            union.faces,
            expected_genus=genus,
            self_check=self_check,
            locate=partial(locate_union_faces, names, union.ids),
            structure=_union_structure(built),
        )
        if report.intersections:
            for repaired in sliver_repairs(union):
                again = check(
                    repaired.vertices,
                    repaired.faces,
                    expected_genus=genus,
                    self_check=self_check,
                    locate=partial(locate_union_faces, names, repaired.ids),
                )
                if again.intersections == 0:
                    union, report = repaired, again
                    break
        if report.status == "NoError":
            volumes = [part.report.volume for part in built if part.report is not None]
            extra = _volume_failures(report.volume, volumes, bool(bores), blends)
            report = replace(report, failures=[*report.failures, *extra])
    groups = np.unique(union.ids, return_inverse=True)[1].astype(np.int64)
    return finish(union.vertices, union.faces, groups, report, union.uv)
