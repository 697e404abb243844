r"""Runs: one watertight tube through many rings.

A run's ports become a :class:`~.chain.Chain` — from a ``path`` (missing tangents by the
centripetal Catmull–Rom rule, :func:`~tubejoin.geometry.path.centripetal_tangents`) or from turtle
``steps`` (:func:`~tubejoin.geometry.turtle.walk`; a ``straight`` is a ``linear`` sleeve, a
``bend`` an ``arc`` joint on the exact circle, a ``reduce`` a joint under the run's bias). Every
consecutive pair of rings is a joint exactly as :func:`tubejoin.build` makes one (one biased
hermite per slice); the shared ring is one ring of vertices, so the run is one mesh, G1 at every
port because each slice leaves and enters a ring along that ring's tangent. One
rotation-minimizing frame is carried across the whole run
(:func:`~.chain_layout.chain_frames`); a closed loop spreads the seam mismatch over its arc
length modulo the ring's symmetry, so it has no seam twist and is genus 1.

Faces: the open run is lofted like a joint (:func:`~.loft.loft_solid`, :func:`~.loft.loft_hollow`);
a closed loop is one tube whose last row is its first (:func:`~.chain_layout.loop_faces`). Both
come from the run's one :class:`~.tube.TubeLayout` (:func:`run_layout`), which also gives the
structure declared to the check, the texture, the volume estimate and the failure locator.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..checks import CheckReport, as_stored, check
from ..checks.volume import check_volume, require_finite
from ..errors import SpecError
from ..geometry.frames import default_seam, project_to_plane
from ..geometry.path import centripetal_tangents
from ..geometry.turtle import walk
from ..limits import MAX_VERTICES
from ..spec.model import DEFAULT_VOLUME_BAND, Bias
from ..spec.run import RunSpec
from ..typed import FloatArray, IntArray
from .chain import Chain, resolved_chain
from .chain_layout import ChainFrames, chain_frames, chain_sections, chain_segments
from .deviation import Deviation
from .output import BuiltMesh
from .pairing import rim_staircase
from .run_resolution import resolve_run
from .segment import Segment
from .tube import TubeLayout
from .volume import accepted_band

STEP_BIAS = {"straight": Bias("linear"), "bend": Bias("arc")}
"""The bias rule of a turtle step's segment; ``reduce`` takes the run's."""


@dataclass(frozen=True)
class Run(BuiltMesh):
    """A built run.

    Attributes
    ----------
    spec : RunSpec
    chain : Chain
        The placed rings, arcs past 90° split.
    frames : ChainFrames
    vertices : (n, 3) float
    faces : (m, 3) int
    groups : (m,) int
        Smoothing groups: walls, caps, rims (as :mod:`~.loft`).
    report : CheckReport or None
    seconds : float
    tube : TubeLayout
        The segments, rims and loop shift the mesh was lofted from (:func:`run_layout`).
    deviation : Deviation or None
        The measured distance to the intended surface, when a tolerance chose the counts
        (:func:`~.run_resolution.resolve_run`; ``spec`` then holds the chosen ``segments``).
    """

    spec: RunSpec
    chain: Chain
    frames: ChainFrames
    vertices: FloatArray
    faces: IntArray
    groups: IntArray
    report: CheckReport | None
    seconds: float
    tube: TubeLayout
    deviation: Deviation | None = None

    @property
    def port_count(self) -> int:
        """Ports as the spec gives them (a closed loop has no open end, but its ports count)."""
        return self.spec.port_count

    @property
    def segment_count(self) -> int:
        """Segments (joints) of the mesh, arcs past 90° counted once per piece."""
        return self.chain.segment_count

    @functools.cached_property
    def texture(self) -> Any:
        """Texture layout of the run (:meth:`~.tube.TubeLayout.texture`)."""
        return self.tube.texture()


def run_chain(
    spec: RunSpec,
    samples_by_origin: Sequence[int] | None = None,
    *,
    tolerances: Sequence[float | None] | None = None,
) -> Chain:
    """The placed rings of a run (see the module docstring).

    ``samples_by_origin`` replaces the rings of the segment leaving each port (a ``path``) or
    of each step (``steps``: each piece of a bend), and ``tolerances``, by the same index,
    splits circular bends into the exact pieces they need (:mod:`.run_resolution`)."""
    outlines = None
    if spec.start is None:
        centers = np.array([port.center for port in spec.ports], dtype=np.float64)
        given = np.array(
            [port.tangent if port.tangent is not None else (np.nan,) * 3 for port in spec.ports]
        )
        tangents = centripetal_tangents(centers, given, closed=spec.closed)
        radii = np.array([port.size for port in spec.ports])
        count = len(spec.ports) if spec.closed else len(spec.ports) - 1
        biases = [spec.ports[i].bias or spec.bias for i in range(count)]
        origins = list(range(count))
        samples = [spec.ports[i].samples or spec.samples for i in range(count)]
        if not all(port.circle for port in spec.ports):
            outlines = [None if port.circle else port.outline for port in spec.ports]
    else:
        path = walk(spec.start.center, spec.start.direction, spec.start.radius, spec.steps)
        centers, tangents, radii = path.centers, path.tangents, path.radii
        biases = [STEP_BIAS.get(kind, spec.bias) for kind in path.kinds]
        origins = list(path.steps)
        samples = [spec.steps[step].samples or spec.samples for step in path.steps]
        if any(outline is not None for outline in path.outlines):
            outlines = list(path.outlines)
    if samples_by_origin is not None:
        samples = [samples_by_origin[origin] for origin in origins]
    return resolved_chain(
        centers,
        tangents,
        radii,
        biases,
        samples,
        closed=spec.closed,
        outlines=outlines,
        origins=None if spec.start is None else path.steps,
        tolerance=None if tolerances is None else [tolerances[origin] for origin in origins],
    )


def run_frames(spec: RunSpec, chain: Chain) -> ChainFrames:
    """The frame carried across ``chain``, from ``spec.seam`` (or the default seam) at the start
    ring; a closed loop's seam mismatch spread modulo the ``segments``-gon's symmetry."""
    first = chain.tangents[0]
    seam = default_seam(first) if spec.seam is None else project_to_plane(spec.seam, first)
    if not chain.closed:
        return chain_frames(chain, seam)
    symmetry = spec.segments if chain.outlines is None else 1
    return chain_frames(chain, seam, end_seam=seam, symmetry=symmetry)


def run_vertex_count(spec: RunSpec, chain: Chain) -> int:
    """Vertices of the run's mesh, before it is built (for profile sections an upper bound:
    a staircase row has at most twice the ring's vertices, and an open chain's rings, sampled
    at the union of every ring's fractions, at most ``segments`` per distinct profile)."""
    if chain.outlines is not None:
        profiles = {outline for outline in chain.outlines if outline is not None}
        shapes = len(profiles) + any(outline is None for outline in chain.outlines)
        per_row = spec.segments * max(2, shapes)
        return (2 if spec.hollow else 1) * chain.rows * per_row + 2
    if chain.closed:
        return chain.rows * spec.segments
    return (2 if spec.hollow else 1) * chain.rows * spec.segments + (0 if spec.hollow else 2)


def run_surface(
    spec: RunSpec, chain: Chain, frames: ChainFrames, *, inset: float = 0.0
) -> tuple[Segment, ...]:
    """The segments of one surface of a run (sections offset inward by ``inset``).

    Raises
    ------
    SpecError
        Naming ``wall`` when a profile's offset vanishes or splits.
    """
    from ..geometry.profiles import ProfileError

    try:
        sections = chain_sections(chain, frames, spec.segments, inset=inset)
    except ProfileError as error:
        raise SpecError("wall", error.message, spec.source) from None
    return tuple(chain_segments(chain, frames, sections))


def segment_names(spec: RunSpec, chain: Chain) -> tuple[str, ...]:
    """What a failure message calls each segment of the run: ``"segment 2 between ports 2
    and 3"`` for a ``path`` (a closed loop's last between its last port and port 0), ``"segment
    2 (steps[1])"`` for turtle ``steps``; counted as :attr:`Run.segment_count` counts, arcs past
    90° once per piece."""
    origins = chain.origins or tuple(range(chain.segment_count))
    if spec.start is not None:
        return tuple(f"segment {k} (steps[{step}])" for k, step in enumerate(origins))
    count = len(spec.ports)
    return tuple(
        f"segment {k} between ports {i} and {(i + 1) % count}" for k, i in enumerate(origins)
    )


def run_layout(spec: RunSpec, chain: Chain, frames: ChainFrames) -> TubeLayout:
    """The run's :class:`~.tube.TubeLayout`, built once: its outer segments, for a wall the
    inner ones and the rims joining them at the open ends, and a closed loop's frame shift."""
    outer = run_surface(spec, chain, frames)
    names = segment_names(spec, chain)
    if chain.closed:
        return TubeLayout(outer, closed_shift=frames.shift, names=names)
    if spec.wall is None:
        return TubeLayout(outer, names=names)
    inner = run_surface(spec, chain, frames, inset=spec.wall)
    return TubeLayout(
        outer,
        inner,
        start_rim=rim_staircase(outer[0].start, inner[0].start),
        end_rim=rim_staircase(outer[-1].end, inner[-1].end),
        names=names,
    )


def run_genus(spec: RunSpec) -> int:
    """0 for an open solid run, 1 for a hollow one or a closed loop."""
    return 1 if spec.closed or spec.hollow else 0


def check_run_size(spec: RunSpec, chain: Chain, max_vertices: int) -> None:
    """Refuse a run whose mesh would exceed ``max_vertices`` (:class:`SpecError`)."""
    count = run_vertex_count(spec, chain)
    if count > max_vertices:
        raise SpecError(
            "segments",
            f"{spec.segments} segments × {chain.rows} rings along the run make {count:,} "
            f"vertices, more than the cap of {max_vertices:,} (raise it with --max-vertices)",
            spec.source,
        )


def place_run(
    spec: RunSpec,
    samples_by_origin: Sequence[int] | None = None,
    tolerances: Sequence[float | None] | None = None,
    *,
    max_vertices: int | None = None,
) -> tuple[Chain, ChainFrames, TubeLayout]:
    """The run's chain (:func:`run_chain`, its size checked against ``max_vertices`` when
    given), frames and tube layout."""
    chain = run_chain(spec, samples_by_origin, tolerances=tolerances)
    if max_vertices is not None:
        check_run_size(spec, chain, max_vertices)
    frames = run_frames(spec, chain)
    return chain, frames, run_layout(spec, chain, frames)


def build_run(
    spec: RunSpec,
    *,
    check_mesh: bool = True,
    max_vertices: int = MAX_VERTICES,
    self_check: bool = True,
    volume_band: tuple[float, float] | str | None = None,
) -> Run:
    """Build a run; parameters as :func:`tubejoin.build` (``volume_band`` ``None``: the
    default band).

    Raises
    ------
    SpecError
        For too many vertices, a bad ``toward``, or values so large the geometry overflows.
    """
    started = time.perf_counter()
    try:
        with np.errstate(over="ignore", invalid="ignore"):
            spec, chain, frames, tube, measured = resolve_run(
                spec, place_run, max_vertices=max_vertices
            )
            vertices, faces, groups = tube.mesh()
    except SpecError as error:
        if spec.source and not error.source:
            raise error.with_source(spec.source) from None
        raise
    require_finite(vertices, "run", spec.source)
    report = None
    if check_mesh:
        report = check(
            as_stored(vertices),
            faces,
            expected_genus=run_genus(spec),
            self_check=self_check,
            locate=lambda which: tube.locate(which, groups),
            structure=tube.structure(),
        )
        band = accepted_band(DEFAULT_VOLUME_BAND if volume_band is None else volume_band)
        report = check_volume(report, tube.volume(frames.segments), band)
    seconds = time.perf_counter() - started
    return Run(spec, chain, frames, vertices, faces, groups, report, seconds, tube, measured)
