r"""Runs and parts: the spec forms beyond one joint.

``path``
    A run through two or more :class:`Port`\ s; each consecutive pair is a joint, the shared ring
    one ring of vertices. ``closed: true`` joins the last port back to the first.
``start`` + ``steps`` (or a single ``bend``)
    A run drawn as a 3-D turtle: :class:`Straight`, :class:`Bend` and :class:`Reduce` steps from a
    start ring.
``parts``
    A branch fitting: the union of runs and joints (:class:`PartsSpec`).

A port's ``tangent`` is the *direction of travel* along the path; a two-port path is the
``start``/``end`` joint with ``end.direction`` negated.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from ..errors import SpecError
from .model import DEFAULT_SAMPLES, DEFAULT_SEGMENTS, UNITS, Bias, Spec, TubeEnd

Vector = tuple[float, float, float]


@dataclass(frozen=True)
class Port:
    """One ring of a ``path``.

    Attributes
    ----------
    center : (3,) float
    radius : float
    tangent : (3,) float, unit, or None
        Direction of travel through the ring; ``None`` for the centripetal Catmull–Rom direction
        (interior ports) or the chord to the neighbour (end ports).
    bias, samples : optional
        Of the segment leaving this port; ``None`` for the run's.
    """

    center: Vector
    radius: float
    tangent: Vector | None = None
    bias: Bias | None = None
    samples: int | None = None


@dataclass(frozen=True)
class Straight:
    """A straight sleeve of ``length`` along the travel direction."""

    length: float


@dataclass(frozen=True)
class Bend:
    """A circular bend of the centre line.

    Attributes
    ----------
    angle : float
        Degrees turned, ``0 < angle < 360``.
    radius : float
        Bend radius of the centre line, larger than the tube radius.
    toward : (3,) float or None
        Direction from the current centre toward the bend's centre of curvature (projected
        perpendicular to the travel direction).
    roll : float or None
        Instead of ``toward``: degrees the previous bend's plane is turned counter-clockwise about
        the travel direction.
    """

    angle: float
    radius: float
    toward: Vector | None = None
    roll: float | None = None


@dataclass(frozen=True)
class Reduce:
    """A straight joint of ``length`` to a new ``radius`` (the run's bias rule)."""

    length: float
    radius: float


Step = Straight | Bend | Reduce


@dataclass(frozen=True)
class RunSpec:
    """A validated run: a ``path`` of ports, or a ``start`` ring and turtle ``steps``.

    Exactly one of ``ports`` and ``start`` is set. ``start.direction`` is the travel direction.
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

    @property
    def hollow(self) -> bool:
        return self.wall is not None

    @property
    def port_count(self) -> int:
        """Ports as written: the path's, or the start ring plus one per step."""
        return len(self.ports) if self.start is None else 1 + len(self.steps)

    @property
    def radii(self) -> tuple[float, ...]:
        """Every tube radius of the run."""
        if self.start is None:
            return tuple(port.radius for port in self.ports)
        return (self.start.radius, *(s.radius for s in self.steps if isinstance(s, Reduce)))


@dataclass(frozen=True)
class PartsSpec:
    """A branch fitting: the union of ``parts`` (joints and runs), hollow where they have a wall.

    Attributes
    ----------
    parts : tuple of Spec or RunSpec
        Each already carries the top-level ``segments``, ``samples``, ``bias`` and ``wall`` unless
        it overrides them.
    """

    name: str
    parts: tuple[Spec | RunSpec, ...]
    units: str = "mm"
    source: str | None = None

    @property
    def hollow(self) -> bool:
        return any(part.wall is not None for part in self.parts)


AnySpec = Spec | RunSpec | PartsSpec

# --- parsing --------------------------------------------------------------------------------

RUN_FORMS = ("path", "steps", "bend", "parts")
"""Top-level keys that make a spec a run or a fitting rather than one joint."""

_SHARED_KEYS = ("name", "units", "segments", "samples", "seam", "bias", "wall")
_PATH_KEYS = (*_SHARED_KEYS, "path", "closed")
_STEPS_KEYS = (*_SHARED_KEYS, "start", "steps", "bend")
_PARTS_KEYS = ("name", "units", "parts", "segments", "samples", "bias", "wall")
_PORT_KEYS = ("center", "tangent", "radius", "bias", "samples")
_START_KEYS = ("center", "direction", "radius")
_STEP_KINDS = ("straight", "bend", "reduce")
_BEND_KEYS = ("angle", "radius", "toward", "roll")
_REDUCE_KEYS = ("length", "radius")


def is_run_form(data: Any) -> bool:
    """Whether plain spec data is a ``path``, ``steps``/``bend`` or ``parts`` spec."""
    return isinstance(data, Mapping) and any(key in data for key in RUN_FORMS)


def parse_run_form(data: Mapping[str, Any], default_name: str | None) -> RunSpec | PartsSpec:
    """Validate a ``path``, ``steps``/``bend`` or ``parts`` spec (see the module docstring)."""
    from . import parse

    if "parts" in data:
        return _parts(data, default_name)
    return _run(data, "", parse._name(data, default_name))


def _run(data: Mapping[str, Any], path: str, name: str) -> RunSpec:
    """A run at ``path`` (``""`` at the top, ``parts[i]`` inside a fitting)."""
    from ..geometry.bias import RULES
    from . import parse

    join = parse._join
    if "path" in data:
        parse._mapping(data, path, _PATH_KEYS)
    else:
        parse._mapping(data, path, _STEPS_KEYS)
    units = parse._choice(data, "units", join(path, "units"), UNITS, default="mm")
    segments = parse._integer(
        data,
        "segments",
        join(path, "segments"),
        minimum=3,
        default=DEFAULT_SEGMENTS,
    )
    samples = parse._integer(
        data,
        "samples",
        join(path, "samples"),
        minimum=2,
        default=DEFAULT_SAMPLES,
    )
    seam = parse._vector(data, "seam", join(path, "seam"), default=None, unit=True)
    bias = _bias_at(data.get("bias"), join(path, "bias"), RULES) or Bias()
    wall = parse._number(data, "wall", join(path, "wall"), default=None, exclusive_minimum=0.0)
    _refuse_catmull_rom(bias, join(path, "bias"))
    spec = RunSpec(
        name=name,
        units=units,
        segments=segments,
        samples=samples,
        seam=seam,
        bias=bias,
        wall=wall,
    )
    form = _path_form(data, path, spec, RULES) if "path" in data else None
    spec = form or _steps_form(data, path, spec)
    _check_wall(spec, path)
    return spec


def _refuse_catmull_rom(bias: Bias | None, path: str) -> None:
    if bias is not None and bias.kind == "catmull-rom":
        raise SpecError(
            path,
            "catmull-rom tangents are off the tube axes, so a run would kink at its ports; "
            "use linear, exponential, constant or arc",
        )


def _bias_at(data: Any, path: str, rules: Mapping[str, Any]) -> Bias | None:
    """:func:`parse._bias` for a bias at ``path``; ``None`` when absent."""
    from . import parse

    if data is None:
        return None
    try:
        return parse._bias(data, rules)
    except SpecError as error:
        raise SpecError(error.field.replace("bias", path, 1), error.message) from None


def _path_form(
    data: Mapping[str, Any], path: str, spec: RunSpec, rules: Mapping[str, Any]
) -> RunSpec:
    from . import parse

    where = parse._join(path, "path")
    items = data["path"]
    if not isinstance(items, list):
        raise SpecError(where, f"must be a list of ports, got {parse._kind(items)}")
    closed = data.get("closed", False)
    if closed is None:
        closed = False
    if not isinstance(closed, bool):
        raise SpecError(parse._join(path, "closed"), f"must be true or false, got {closed!r}")
    least = 3 if closed else 2
    if len(items) < least:
        raise SpecError(
            where,
            f"needs at least {least} ports{' for a closed loop' if closed else ''}, "
            f"got {len(items)}",
        )
    ports = []
    for index, item in enumerate(items):
        here = f"{where}[{index}]"
        port = parse._mapping(item, here, _PORT_KEYS)
        bias = _bias_at(port.get("bias"), f"{here}.bias", rules)
        _refuse_catmull_rom(bias, f"{here}.bias")
        ports.append(
            Port(
                center=parse._vector(port, "center", f"{here}.center"),
                radius=parse._number(port, "radius", f"{here}.radius", exclusive_minimum=0.0),
                tangent=parse._vector(port, "tangent", f"{here}.tangent", default=None, unit=True),
                bias=bias,
                samples=(
                    None
                    if port.get("samples") is None
                    else parse._integer(
                        port, "samples", f"{here}.samples", minimum=2, default=spec.samples
                    )
                ),
            )
        )
    pairs = list(zip(ports, ports[1:] + ports[:1] if closed else ports[1:], strict=False))
    for index, (here, there) in enumerate(pairs):
        if math.dist(here.center, there.center) <= 1e-9 * max(here.radius, there.radius):
            following = (index + 1) % len(ports)
            raise SpecError(
                f"{where}[{following}].center",
                f"coincides with {where}[{index}].center {list(here.center)}",
            )
    return replace(spec, ports=tuple(ports), closed=closed)


def _steps_form(data: Mapping[str, Any], path: str, spec: RunSpec) -> RunSpec:
    from . import parse

    join = parse._join
    if "start" not in data:
        raise SpecError(join(path, "start"), "is required with steps or bend")
    start_data = parse._mapping(data["start"], join(path, "start"), _START_KEYS)
    start = TubeEnd(
        center=parse._vector(start_data, "center", join(path, "start.center")),
        direction=parse._vector(start_data, "direction", join(path, "start.direction"), unit=True),
        radius=parse._number(
            start_data, "radius", join(path, "start.radius"), exclusive_minimum=0.0
        ),
    )
    if "steps" in data and "bend" in data:
        raise SpecError(join(path, "bend"), "is the short form of steps: give one, not both")
    if "bend" in data:
        items, where = [{"bend": data["bend"]}], join(path, "bend")
    else:
        items, where = data["steps"], join(path, "steps")
        if not isinstance(items, list) or not items:
            raise SpecError(where, f"must be a non-empty list of steps, got {parse._kind(items)}")
    steps: list[Step] = []
    radius, bent = start.radius, False
    for index, item in enumerate(items):
        here = where if "bend" in data else f"{where}[{index}]"
        step = _step(item, here, radius, bent, short="bend" in data)
        if isinstance(step, Reduce):
            radius = step.radius
        bent = bent or isinstance(step, Bend)
        steps.append(step)
    return replace(spec, start=start, steps=tuple(steps))


def _step(item: Any, here: str, radius: float, bent: bool, *, short: bool) -> Step:
    """One turtle step; ``radius`` is the tube radius at that point, ``bent`` whether a bend came
    before (so ``roll`` has a plane to turn)."""
    from . import parse

    if not isinstance(item, Mapping) or len(item) != 1:
        raise SpecError(
            here,
            f"must be a mapping with one of {', '.join(_STEP_KINDS)}, got {parse._kind(item)}",
        )
    ((kind, value),) = item.items()
    if kind not in _STEP_KINDS:
        raise SpecError(
            f"{here}.{kind}", f"unknown step; expected one of: {', '.join(_STEP_KINDS)}"
        )
    inner = here if short else f"{here}.{kind}"
    if kind == "straight":
        return Straight(parse._number(item, kind, inner, exclusive_minimum=0.0))
    if kind == "reduce":
        body = parse._mapping(value, inner, _REDUCE_KEYS)
        return Reduce(
            length=parse._number(body, "length", f"{inner}.length", exclusive_minimum=0.0),
            radius=parse._number(body, "radius", f"{inner}.radius", exclusive_minimum=0.0),
        )
    body = parse._mapping(value, inner, _BEND_KEYS)
    angle = parse._number(body, "angle", f"{inner}.angle", exclusive_minimum=0.0)
    if angle >= 360.0:
        raise SpecError(f"{inner}.angle", f"must be < 360 degrees, got {parse._fmt(angle)}")
    bend_radius = parse._number(body, "radius", f"{inner}.radius", exclusive_minimum=0.0)
    if bend_radius <= radius:
        relation = "equals" if bend_radius == radius else "is smaller than"
        raise SpecError(
            f"{inner}.radius",
            f"bend radius {parse._fmt(bend_radius)} {relation} the tube radius "
            f"{parse._fmt(radius)}",
        )
    toward = parse._vector(body, "toward", f"{inner}.toward", default=None, unit=True)
    roll = parse._number(body, "roll", f"{inner}.roll", default=None)
    if toward is not None and roll is not None:
        raise SpecError(f"{inner}.roll", "give toward or roll, not both")
    if toward is None and not bent:
        raise SpecError(
            f"{inner}.toward",
            "is required for the first bend (roll turns a previous bend's plane)",
        )
    if toward is None and roll is None:
        roll = 0.0
    return Bend(angle=angle, radius=bend_radius, toward=toward, roll=roll)


def _check_wall(spec: RunSpec, path: str) -> None:
    from . import parse

    if spec.wall is None:
        return
    where = parse._join(path, "wall")
    if spec.closed:
        raise SpecError(where, "a closed loop has no open end to be hollow; leave out wall")
    smallest = min(spec.radii)
    if spec.wall >= smallest:
        raise SpecError(
            where,
            f"must be smaller than every radius (smallest {parse._fmt(smallest)}), "
            f"got {parse._fmt(spec.wall)}",
        )


def _parts(data: Mapping[str, Any], default_name: str | None) -> PartsSpec:
    from ..geometry.bias import RULES
    from . import parse

    top = parse._mapping(data, "", _PARTS_KEYS)
    name = parse._name(top, default_name)
    units = parse._choice(top, "units", "units", UNITS, default="mm")
    items = top["parts"]
    if not isinstance(items, list) or not items:
        raise SpecError(
            "parts", f"must be a non-empty list of runs and joints, got {parse._kind(items)}"
        )
    shared: dict[str, Any] = {
        key: top[key]
        for key in ("segments", "samples", "bias", "wall")
        if top.get(key) is not None
    }
    parse._integer(top, "segments", "segments", minimum=3, default=DEFAULT_SEGMENTS)
    parse._integer(top, "samples", "samples", minimum=2, default=DEFAULT_SAMPLES)
    parse._number(top, "wall", "wall", default=None, exclusive_minimum=0.0)
    _bias_at(top.get("bias"), "bias", RULES)
    parts: list[Spec | RunSpec] = []
    names: set[str] = set()
    for index, item in enumerate(items):
        here = f"parts[{index}]"
        if not isinstance(item, Mapping):
            raise SpecError(here, f"must be a mapping (a run or a joint), got {parse._kind(item)}")
        part_name = (
            parse._name(item, f"part-{index + 1}") if "name" in item else f"part-{index + 1}"
        )
        if part_name.lower() in names:
            raise SpecError(f"{here}.name", f"repeats the name {part_name!r}")
        names.add(part_name.lower())
        body = {key: value for key, value in item.items() if key != "name"}
        merged = {**shared, **body}
        if "units" in body:
            raise SpecError(f"{here}.units", "is set once for the whole fitting")
        merged["units"] = units
        if "parts" in body:
            raise SpecError(f"{here}.parts", "parts do not nest")
        try:
            if is_run_form(merged):
                part: Spec | RunSpec = _run(merged, here, part_name)
            else:
                part = replace(parse._parse({**merged, "name": part_name}, part_name))
        except SpecError as error:
            field_path = error.field
            if is_run_form(merged) or field_path.startswith(here):
                raise
            raise SpecError(parse._join(here, field_path), error.message) from None
        parts.append(part)
    return PartsSpec(name=name, parts=tuple(parts), units=units)
