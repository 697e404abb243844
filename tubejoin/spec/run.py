r"""Runs and parts: the value objects of the spec forms beyond one joint (parsed from plain data
by :mod:`.parse`).

``path``
    A run through two or more :class:`Port`\ s; each consecutive pair is a joint, the shared ring
    one ring of vertices. ``closed: true`` joins the last port back to the first.
``start`` + ``steps`` (or a single ``bend``)
    A run drawn as a 3-D turtle: :class:`Straight`, :class:`Bend` and :class:`Reduce` steps from a
    start ring.
``parts``
    A branch fitting: the union of runs and joints (:class:`PartsSpec`).

A port's ``tangent`` is the *direction of travel* along the path; a two-port path is the
``start``/``end`` joint with ``end.direction`` negated. The steps are in :mod:`.steps` (their
names are re-exported here).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from ..errors import SpecError
from ..geometry.bias import RULES
from . import fields
from .model import (
    DEFAULT_SAMPLES,
    DEFAULT_SEGMENTS,
    UNITS,
    Bias,
    Spec,
    TubeEnd,
)
from .section import Profile, check_section, section_profile
from .steps import STEP_KINDS, Bend, Reduce, Step, Straight

__all__ = [
    "STEP_KINDS",
    "AnySpec",
    "Bend",
    "PartsSpec",
    "Port",
    "Reduce",
    "RunSpec",
    "Step",
    "Straight",
]

Vector = tuple[float, float, float]


def _run_bias(value: Any, path: str = "bias") -> Bias:
    """A :class:`Bias` (or a rule name) fit for a run."""
    if isinstance(value, str):
        with fields.within(path):
            value = Bias(value)
    if not isinstance(value, Bias):
        raise SpecError(path, f"must be a Bias or a rule name, got {fields.kind(value)}")
    if not RULES[value.kind].along_axes:
        *others, last = [name for name, rule in RULES.items() if rule.along_axes]
        usable = f"{', '.join(others)} or {last}"
        raise SpecError(
            path,
            f"{value.kind} tangents are off the tube axes, so a run would kink at its ports; "
            f"use {usable}",
        )
    return value


@dataclass(frozen=True)
class Port:
    """One ring of a ``path``.

    Attributes
    ----------
    center : (3,) float
    radius : float or None
        A circle's radius; or give ``profile`` (any closed profile, as for ``start``/``end``).
    tangent : (3,) float, unit, or None
        Direction of travel through the ring; ``None`` for the centripetal Catmull–Rom direction
        (interior ports) or the chord to the neighbour (end ports).
    bias, samples, tolerance : optional
        Of the segment leaving this port; ``None`` for the run's.
    profile : Profile or None
    """

    center: Vector
    radius: float | None = None
    tangent: Vector | None = None
    bias: Bias | None = None
    samples: int | None = None
    profile: Profile | None = None
    tolerance: float | None = None

    def __post_init__(self) -> None:
        profile = section_profile(self.radius, self.profile)
        fields.store(
            self,
            center=fields.vector(self.center, "center"),
            radius=fields.optional_number(self.radius, "radius", exclusive_minimum=0.0),
            tangent=fields.optional_vector(self.tangent, "tangent", unit=True),
            bias=None if self.bias is None else _run_bias(self.bias),
            samples=fields.optional_integer(self.samples, "samples", minimum=2),
            profile=profile,
            tolerance=fields.optional_number(self.tolerance, "tolerance", exclusive_minimum=0.0),
        )

    circle = TubeEnd.circle
    outline = TubeEnd.outline
    size = TubeEnd.size


@dataclass(frozen=True)
class RunSpec:
    """A validated run: a ``path`` of ports, or a ``start`` ring and turtle ``steps``.

    Exactly one of ``ports`` and ``start`` is given. ``start.direction`` is the travel direction.
    With a ``tolerance`` (here or on a port or step) the counts not given (``fixed_segments``,
    ``fixed_samples``, a port's or step's ``samples``) are chosen to meet it
    (:mod:`tubejoin.mesh.run_resolution`). Checked on construction: at least two ports (three for a
    closed loop), consecutive centres distinct, every bend radius larger than the tube radius
    there, a first bend with ``toward``, a wall thinner than every tube and no wall on a closed
    loop.

    Raises
    ------
    SpecError
        Naming the field (``path[2].center``, ``steps[1].bend.radius``, ``wall``).
    """

    name: str
    ports: tuple[Port, ...] = ()
    start: TubeEnd | None = None
    steps: tuple[Step, ...] = ()
    closed: bool = False
    units: str = "mm"
    segments: int = DEFAULT_SEGMENTS
    samples: int = DEFAULT_SAMPLES
    seam: Vector | None = None
    bias: Bias = field(default_factory=Bias)
    wall: float | None = None
    source: str | None = None
    tolerance: float | None = None
    fixed_segments: bool = False
    fixed_samples: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.closed, bool):
            raise SpecError("closed", f"must be true or false, got {fields.kind(self.closed)}")
        fields.store(
            self,
            name=fields.name(self.name),
            units=fields.choice(self.units, "units", UNITS),
            segments=fields.integer(self.segments, "segments", minimum=3),
            samples=fields.integer(self.samples, "samples", minimum=2),
            seam=fields.optional_vector(self.seam, "seam", unit=True),
            bias=_run_bias(self.bias),
            wall=fields.optional_number(self.wall, "wall", exclusive_minimum=0.0),
            tolerance=fields.optional_number(self.tolerance, "tolerance", exclusive_minimum=0.0),
            fixed_segments=bool(self.fixed_segments),
            fixed_samples=bool(self.fixed_samples),
            ports=tuple(self.ports),
            steps=tuple(self.steps),
        )
        if self.start is None:
            self._check_path()
        else:
            self._check_steps()
        self._check_wall()
        for section, where in self.sections:
            check_section(section, self.segments, f"{where}.profile", wall=self.wall)

    def _check_path(self) -> None:
        ports = self.ports
        least = 3 if self.closed else 2
        if len(ports) < least:
            loop = " for a closed loop" if self.closed else ""
            raise SpecError("path", f"needs at least {least} ports{loop}, got {len(ports)}")
        for index, port in enumerate(ports):
            if not isinstance(port, Port):
                raise SpecError(f"path[{index}]", f"must be a Port, got {fields.kind(port)}")
        count = len(ports) if self.closed else len(ports) - 1
        for index in range(count):
            here, there = ports[index], ports[(index + 1) % len(ports)]
            if math.dist(here.center, there.center) <= 1e-9 * max(here.size, there.size):
                raise SpecError(
                    f"path[{(index + 1) % len(ports)}].center",
                    f"coincides with path[{index}].center {list(here.center)}",
                )

    def _check_steps(self) -> None:
        if not isinstance(self.start, TubeEnd):
            raise SpecError("start", f"must be a TubeEnd, got {fields.kind(self.start)}")
        if self.closed:
            raise SpecError("closed", "a closed loop is drawn as a path, not as steps")
        if not self.steps:
            raise SpecError("steps", "must hold at least one step")
        radius, bent = self.start.radius, False
        for index, step in enumerate(self.steps):
            here = f"steps[{index}]"
            if not isinstance(step, Straight | Bend | Reduce):
                raise SpecError(
                    here, f"must be a Straight, Bend or Reduce, got {fields.kind(step)}"
                )
            if isinstance(step, Reduce):
                radius = step.size
            if not isinstance(step, Bend):
                continue
            if step.radius <= radius:
                relation = "equals" if step.radius == radius else "is smaller than"
                raise SpecError(
                    f"{here}.bend.radius",
                    f"bend radius {fields.fmt(step.radius)} {relation} the tube radius "
                    f"{fields.fmt(radius)}",
                )
            if step.toward is None and not bent:
                raise SpecError(
                    f"{here}.bend.toward",
                    "is required for the first bend (roll turns a previous bend's plane)",
                )
            bent = True
        from ..geometry.turtle import TurtleError, walk

        try:
            walk(self.start.center, self.start.direction, self.start.radius, self.steps)
        except TurtleError as error:
            raise SpecError(
                f"steps[{error.step}].{error.kind}.{error.field}", error.message
            ) from None

    def _check_wall(self) -> None:
        if self.closed and any(port.profile != self.ports[0].profile for port in self.ports):
            raise SpecError(
                "path", "a closed loop's ports share one section (all circles, or one profile)"
            )
        if self.wall is None:
            return
        if self.closed:
            raise SpecError("wall", "a closed loop has no open end to be hollow; leave out wall")
        circles = [port.radius for port in self.ports if port.radius is not None]
        smallest = min(circles) if self.start is None and circles else min(self.radii)
        if (circles or self.start is not None) and self.wall >= smallest:
            raise SpecError(
                "wall",
                f"must be smaller than every radius (smallest {fields.fmt(smallest)}), "
                f"got {fields.fmt(self.wall)}",
            )

    @property
    def hollow(self) -> bool:
        return self.wall is not None

    def tolerances(self) -> tuple[float | None, ...]:
        """The tolerance of each port's leaving segment (a ``path``) or of each step: its own,
        else the run's; ``None`` where neither is given."""
        given = self.ports if self.start is None else self.steps
        return tuple(
            self.tolerance if item.tolerance is None else item.tolerance for item in given
        )

    @property
    def sections(self) -> tuple[tuple[Port | TubeEnd | Reduce, str], ...]:
        """Every section the run is given, with its field: ``path[i]``, or ``start`` and each
        ``steps[i].reduce``."""
        if self.start is None:
            return tuple((port, f"path[{index}]") for index, port in enumerate(self.ports))
        return (
            (self.start, "start"),
            *(
                (step, f"steps[{index}].reduce")
                for index, step in enumerate(self.steps)
                if isinstance(step, Reduce)
            ),
        )

    @property
    def port_count(self) -> int:
        """Ports as written: the path's, or the start ring plus one per step."""
        return len(self.ports) if self.start is None else 1 + len(self.steps)

    @property
    def radii(self) -> tuple[float, ...]:
        """Every tube radius of the run."""
        if self.start is None:
            return tuple(port.size for port in self.ports)
        return (self.start.radius, *(s.size for s in self.steps if isinstance(s, Reduce)))


@dataclass(frozen=True)
class PartsSpec:
    """A branch fitting: the union of ``parts`` (joints and runs), hollow where they have a wall.

    Attributes
    ----------
    parts : tuple of Spec or RunSpec
        Each already carries the top-level ``segments``, ``samples``, ``bias`` and ``wall`` unless
        it overrides them; names distinct (case-insensitively).
    blend : float
        Radius of the rolling-ball fillet where parts meet (``docs/blends.md``); 0, the
        default, is the plain union. The bores' creases are blended with ``blend + wall``.
    part_blends : tuple of (float or None)
        Per part (or shorter: the rest ``None``), a radius overriding ``blend`` for the creases
        that part makes with the others.
    """

    name: str
    parts: tuple[Spec | RunSpec, ...]
    units: str = "mm"
    source: str | None = None
    blend: float = 0.0
    part_blends: tuple[float | None, ...] = ()

    def __post_init__(self) -> None:
        fields.store(
            self,
            name=fields.name(self.name),
            units=fields.choice(self.units, "units", UNITS),
            parts=tuple(self.parts),
        )
        if not self.parts:
            raise SpecError("parts", "must hold at least one run or joint")
        seen: set[str] = set()
        for index, part in enumerate(self.parts):
            if not isinstance(part, Spec | RunSpec):
                raise SpecError(
                    f"parts[{index}]", f"must be a Spec or a RunSpec, got {fields.kind(part)}"
                )
            if part.name.lower() in seen:
                raise SpecError(f"parts[{index}].name", f"repeats the name {part.name!r}")
            seen.add(part.name.lower())
        fields.store(
            self,
            blend=fields.number(self.blend, "blend", minimum=0.0),
            part_blends=tuple(
                fields.optional_number(value, f"parts[{index}].blend", minimum=0.0)
                for index, value in enumerate(self.part_blends)
            ),
        )
        if len(self.part_blends) > len(self.parts):
            raise SpecError("parts", "has fewer parts than part_blends")

    @property
    def hollow(self) -> bool:
        return any(part.hollow for part in self.parts)

    @property
    def blended(self) -> bool:
        """Whether any crease is blended (a radius above 0 anywhere)."""
        return self.blend > 0 or any(value for value in self.part_blends)


AnySpec = Spec | RunSpec | PartsSpec
