r"""Resolution of a run by tolerance: its ring count and every segment's samples, measured.

A run's ``tolerance`` (top level, or a port's or step's own for the segment it makes) bounds the
distance of every mesh point from the surface the spec means: for ``bend`` steps and ``arc``
segments on a circle, the exact torus (:mod:`tubejoin.geometry.arcs`); elsewhere each segment's
biased hermite between its exact sections (:func:`~tubejoin.geometry.tolerance.staircase_surface`),
measured segment by segment with the joints' one measuring path
(:func:`~.deviation.segment_deviation`). With :math:`\varepsilon_i` the tolerance of origin
:math:`i` (a port's leaving segment, or a step) and :math:`\varepsilon = \min_i \varepsilon_i`:

- the ring count, one for the whole run unless ``segments`` is given, is the largest
  :func:`~tubejoin.geometry.profiles.segments_for_tolerance` at :math:`\varepsilon/2` over the
  run's sections;
- each origin's samples, unless given, are the largest estimate at :math:`\varepsilon_i/2` over
  its segments (:func:`~.resolution.estimated_samples`: equal-angle steps on a bend's outermost
  slice, Wang's bound elsewhere), and circular bends are split into the exact pieces
  :math:`\varepsilon_i` needs (:func:`~.chain.split_arcs`).

The run is then built and measured; while an origin's largest deviation is over its
tolerance, its samples are raised where its along-slice error is over :math:`\varepsilon_i/2`
and the ring count where a ring's error is over :math:`\varepsilon/2` (or, when neither is,
both), by :math:`1.05\sqrt{\text{error}/\text{target}}`, at most :data:`.resolution.MAX_ROUNDS`
builds.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from typing import Protocol

from ..errors import SpecError
from ..geometry.profiles import Circle, segments_for_tolerance
from ..spec.run import RunSpec
from .chain import Chain
from .chain_layout import ChainFrames
from .deviation import Deviation, joined, segment_deviation, widest
from .resolution import MAX_ROUNDS, estimated_samples
from .tube import TubeLayout


class Place(Protocol):
    """Places a run (:func:`~.run.place_run`): its chain, frames and tube layout for the given
    samples of each origin and tolerances, refusing more than ``max_vertices``."""

    def __call__(
        self,
        spec: RunSpec,
        samples_by_origin: Sequence[int] | None = None,
        tolerances: Sequence[float | None] | None = None,
        *,
        max_vertices: int | None = None,
    ) -> tuple[Chain, ChainFrames, TubeLayout]: ...


def resolve_run(
    spec: RunSpec, place: Place, *, max_vertices: int
) -> tuple[RunSpec, Chain, ChainFrames, TubeLayout, Deviation | None]:
    """The run's counts, resolved from its tolerances when it has any (see the module
    docstring), its chain, frames and tube layout (``place``), and the measured deviation.

    Returns
    -------
    spec : RunSpec
        ``spec`` with the chosen ``segments``.
    chain, frames, tube
        As :func:`~.run.build_run` builds them.
    deviation : Deviation or None
        ``None`` without a tolerance.

    Raises
    ------
    SpecError
        When the mesh would exceed ``max_vertices``, or the tolerance is not met after
        :data:`~.resolution.MAX_ROUNDS` builds.
    """
    tolerances = spec.tolerances()
    if all(tolerance is None for tolerance in tolerances):
        return spec, *place(spec, max_vertices=max_vertices), None
    smallest = min(t for t in tolerances if t is not None)
    given = spec.ports if spec.start is None else spec.steps
    free = [item.samples is None and not spec.fixed_samples for item in given]
    if not spec.fixed_segments:
        spec = replace(spec, segments=ring_count(spec, smallest / 2.0))
    chain, _, tube = place(spec, [2] * len(given))
    samples = estimated_run_samples(spec, chain, tube, tolerances, free)
    for _ in range(MAX_ROUNDS):
        chain, frames, tube = place(spec, samples, tolerances, max_vertices=max_vertices)
        measured, by_origin = origin_errors(tube, chain, len(given))
        ring = max(max(d.start_ring, d.end_ring) for found in by_origin for d in found)
        raised, ring_factor = list(samples), 1.0
        for origin, found in enumerate(by_origin):
            tolerance = tolerances[origin]
            worst = max((d.maximum for d in found), default=0.0)  # an open path's last port: none
            if tolerance is None or worst <= tolerance:
                continue
            along = max(d.along for d in found)
            over_along, over_ring = along > tolerance / 2.0, ring > smallest / 2.0
            if not (over_along or over_ring):  # each within its share, their sum not: both
                over_along = over_ring = True
                along, ring = worst / 2.0, max(ring, worst / 2.0)
            if over_along and free[origin]:
                raised[origin] = _raise(samples[origin] - 1, along, tolerance / 2.0) + 1
            if (over_ring or not free[origin]) and not spec.fixed_segments:
                ring_factor = max(ring_factor, ring / (smallest / 2.0))
        if raised == samples and ring_factor == 1.0:
            return spec, chain, frames, tube, measured
        samples = raised
        if ring_factor > 1.0:
            spec = replace(spec, segments=_raise(spec.segments, ring_factor, 1.0))
    raise SpecError(
        "tolerance",
        f"{smallest:g} not met after {MAX_ROUNDS} refinements (deviation "
        f"{measured.maximum:.4g}); give larger counts or a larger tolerance",
        spec.source,
    )


def _raise(count: int, error: float, target: float) -> int:
    """``count`` intervals raised by :math:`1.05\\sqrt{\\text{error}/\\text{target}}` (at most
    4 times, at least one more)."""
    factor = min(math.sqrt(error / target) * 1.05, 4.0)
    return max(math.ceil(count * factor), count + 1)


def ring_count(spec: RunSpec, tolerance: float) -> int:
    """The fewest ring vertices keeping every section of the run within ``tolerance``
    (:func:`~tubejoin.geometry.profiles.segments_for_tolerance`)."""
    outlines = [
        Circle(float(section.size)) if section.circle else section.outline
        for section, _ in spec.sections
    ]
    return max(segments_for_tolerance(outline, tolerance) for outline in outlines)


def estimated_run_samples(
    spec: RunSpec,
    chain: Chain,
    tube: TubeLayout,
    tolerances: tuple[float | None, ...],
    free: list[bool],
) -> list[int]:
    """Each origin's samples: given, or estimated at half its tolerance over its segments in
    ``tube`` (placed with 2 samples each; :func:`~.resolution.estimated_samples`), the
    origin's own ``samples`` or the run's where it has no tolerance."""
    origins = len(tolerances)
    surfaces = [tube.outer] + ([tube.inner] if tube.inner is not None else [])
    given = spec.ports if spec.start is None else spec.steps
    samples = [item.samples or spec.samples for item in given]
    estimates = [2] * origins
    found = chain.origins or tuple(range(chain.segment_count))
    for surface in surfaces:
        for origin, segment in zip(found, surface, strict=True):
            tolerance = tolerances[origin]
            if tolerance is not None and free[origin]:
                estimate = estimated_samples(segment, tolerance / 2.0)
                estimates[origin] = max(estimates[origin], estimate)
    return [
        estimates[i] if tolerances[i] is not None and free[i] else samples[i]
        for i in range(origins)
    ]


def origin_errors(
    tube: TubeLayout, chain: Chain, origins: int
) -> tuple[Deviation, list[list[Deviation]]]:
    """The tube's measured :class:`~.deviation.Deviation` (as
    :func:`~.deviation.tube_deviation`), and every segment's (both surfaces) grouped by the
    port or step that made it, each segment measured once."""
    found: list[list[Deviation]] = [[] for _ in range(origins)]
    index = chain.origins or tuple(range(chain.segment_count))
    surfaces = [tube.outer] + ([tube.inner] if tube.inner is not None else [])
    whole = []
    for surface in surfaces:
        parts = [segment_deviation(segment) for segment in surface]
        for origin, part in zip(index, parts, strict=True):
            found[origin].append(part)
        whole.append(joined(parts))
    return widest(whole), found
