r"""A tube end's ``fit``: the pipe or hose it must fit, instead of a ring's radius.

``fit: {socket: D, clearance, depth, stop, chamfer, taper, barbs: {count, height, length}}``
(or ``spigot: D``) describes a sleeve behind the ring, where ``extend`` would lie; its wall
profile is :mod:`tubejoin.geometry.sleeve`'s. The end's ring — where the transition starts — is
the sleeve's inner end, so a fitted :class:`~.model.TubeEnd` is *resolved* into a circle end:
``radius`` the ring's outer radius and ``wall`` the ring's wall (a socket's wall plus its stop),
with the sleeve's own wall kept on :attr:`Fit.wall`. An end with its own ``wall`` is resolved
when it is made, one relying on the top-level ``wall`` by its :class:`~.model.Spec`
(:func:`resolve_spec_ends`).

Adding a key: a field of :class:`Fit` (validated in ``__post_init__``), a key of
:data:`FIT_KEYS`, a line of :func:`fit_schema`, and its use in :meth:`Fit.profile`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import SpecError
from ..geometry.sleeve import KINDS, SleeveProfile, socket_profile, spigot_profile
from . import fields

FIT_KEYS = (*KINDS, "clearance", "depth", "stop", "chamfer", "taper", "barbs")
BARB_KEYS = ("count", "height", "length")
CLEARANCE = {"socket": 0.2, "spigot": 0.0}
"""Default clearance per fit, in millimetres: a pipe slides into a socket; a hose is pushed over
a spigot."""
MM_PER_UNIT = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}
"""Millimetres in one spec unit, for the defaults given in millimetres."""
DEPTH = 1.5
"""Default depth, in pipe diameters."""


MAX_BARB_SLOPE = 1.0
"""Largest ``height / length`` of a barb: its rising side at most 45° from the spigot's axis. A
steeper side is an overhang past 45° where it faces down (a spigot at the top of a part standing
on its start face), which printers do not lay without support, and too steep a ramp to push a
hose over."""


@dataclass(frozen=True)
class Barbs:
    """``count`` sawtooth ridges of ``height`` rising over ``length`` toward the joint, the
    height at most :data:`MAX_BARB_SLOPE` times the length."""

    count: int
    height: float
    length: float

    def __post_init__(self) -> None:
        fields.store(
            self,
            count=fields.integer(self.count, "count", minimum=1),
            height=fields.number(self.height, "height", exclusive_minimum=0.0),
            length=fields.number(self.length, "length", exclusive_minimum=0.0),
        )
        if self.height > MAX_BARB_SLOPE * self.length:
            raise SpecError(
                "height",
                f"{fields.fmt(self.height)} is more than the length {fields.fmt(self.length)}: "
                "a ridge rising steeper than 45° can be neither printed nor pushed into a hose",
            )


@dataclass(frozen=True)
class Fit:
    """A socket or spigot for a pipe of ``diameter`` (see the module docstring).

    Attributes
    ----------
    kind : str
        ``socket`` or ``spigot``.
    diameter : float
        The pipe's outside diameter (socket) or the hose's inside diameter (spigot).
    clearance : float or None
        ``None``: :data:`CLEARANCE` of the kind, in millimetres (set when resolved).
    depth : float
        ``None`` given: :data:`DEPTH` × ``diameter``.
    stop, chamfer, taper : float
        A socket's shoulder, the mouth's 45° lead-in, the half-angle in degrees.
    barbs : Barbs or None
        A spigot's barbs.
    wall : float or None
        The sleeve's wall, once the end is resolved.
    """

    kind: str
    diameter: float
    clearance: float | None = None
    depth: float | None = None
    stop: float = 0.0
    chamfer: float = 0.0
    taper: float = 0.0
    barbs: Barbs | None = None
    wall: float | None = None

    def __post_init__(self) -> None:
        kind = fields.choice(self.kind, "kind", KINDS)
        diameter = fields.number(self.diameter, kind, exclusive_minimum=0.0)
        depth = DEPTH * diameter if self.depth is None else self.depth
        barbs = self.barbs
        if isinstance(barbs, Mapping):
            with fields.within("barbs"):
                given = fields.mapping(barbs, "", BARB_KEYS)
                barbs = Barbs(*(fields.lookup(given, key, key) for key in BARB_KEYS))
        elif barbs is not None and not isinstance(barbs, Barbs):
            raise SpecError("barbs", f"must be a mapping, got {fields.kind(barbs)}")
        fields.store(
            self,
            kind=kind,
            diameter=diameter,
            clearance=fields.optional_number(self.clearance, "clearance"),
            depth=fields.number(depth, "depth", minimum=0.0),
            stop=fields.number(self.stop, "stop", minimum=0.0),
            chamfer=fields.number(self.chamfer, "chamfer", minimum=0.0),
            taper=fields.number(self.taper, "taper", minimum=0.0, maximum=30.0),
            barbs=barbs,
            wall=fields.optional_number(self.wall, "wall", exclusive_minimum=0.0),
        )
        self._check_alone()

    def _check_alone(self) -> None:
        if self.kind == "spigot" and self.stop > 0:
            raise SpecError("stop", "is for a socket (a shoulder the pipe seats against)")
        if self.kind == "socket" and self.barbs is not None:
            raise SpecError("barbs", "are for a spigot (ridges a hose is pushed over)")
        if self.chamfer > 0 and self.chamfer >= self.depth:
            raise SpecError(
                "chamfer",
                f"{fields.fmt(self.chamfer)} is not shorter than the sleeve's depth "
                f"{fields.fmt(self.depth)}",
            )
        if self.stop > 0 and self.depth == 0:
            raise SpecError("stop", "needs a sleeve: depth must be > 0")
        if self.barbs is not None:
            room = self.depth - self.chamfer
            if self.barbs.count * self.barbs.length > room:
                raise SpecError(
                    "barbs",
                    f"{self.barbs.count} × length {fields.fmt(self.barbs.length)} do not fit in "
                    f"the sleeve's {fields.fmt(room)} (depth less chamfer)",
                )
        clearance = self.clearance or 0.0
        if self.kind == "socket" and clearance <= -self.diameter:
            raise SpecError("clearance", f"leaves no bore, got {fields.fmt(clearance)}")
        if self.kind == "spigot" and clearance >= self.diameter:
            raise SpecError("clearance", f"leaves no spigot, got {fields.fmt(clearance)}")
        mouth = 0.5 * (self.diameter + (1 if self.kind == "socket" else -1) * clearance)
        if self.kind == "socket" and self.depth * math.tan(math.radians(self.taper)) >= mouth:
            raise SpecError("taper", f"{fields.fmt(self.taper)}° closes the bore within depth")

    def profile(self, wall: float) -> SleeveProfile:
        """The sleeve's wall profile with this wall (:mod:`tubejoin.geometry.sleeve`)."""
        assert self.clearance is not None and self.depth is not None
        common = {
            "clearance": self.clearance,
            "depth": self.depth,
            "wall": wall,
            "chamfer": self.chamfer,
            "taper": self.taper,
        }
        if self.kind == "socket":
            return socket_profile(self.diameter, stop=self.stop, **common)
        barbs = (0, 0.0, 0.0)
        if self.barbs is not None:
            barbs = (self.barbs.count, self.barbs.height, self.barbs.length)
        return spigot_profile(self.diameter, barbs=barbs, **common)

    @property
    def sleeve(self) -> SleeveProfile:
        """The resolved sleeve's wall profile."""
        assert self.wall is not None, "an unresolved fit has no sleeve yet"
        return self.profile(self.wall)


def parse_fit(value: Any) -> Fit:
    """A :class:`Fit`, or its mapping ``{socket: D, …}``, validated (fields named
    ``fit.…``)."""
    if isinstance(value, Fit):
        return value
    data = fields.mapping(value, "fit", FIT_KEYS)
    kinds = [kind for kind in KINDS if data.get(kind) is not None]
    if len(kinds) != 1:
        raise SpecError("fit", "needs exactly one of socket: D (a pipe goes in) or spigot: D")
    kind = kinds[0]
    values = {key: data.get(key) for key in FIT_KEYS if key not in KINDS}
    defaults = {"stop": 0.0, "chamfer": 0.0, "taper": 0.0}
    values = {key: defaults.get(key) if v is None else v for key, v in values.items()}
    with fields.within("fit"):
        return Fit(kind, data[kind], **values)


def resolve_fit(
    fit: Fit, wall: float, units: str, *, prefix: str, wall_field: str
) -> dict[str, Any]:
    """The ``radius``, ``wall`` and ``fit`` of an end fitted with ``wall``.

    Parameters
    ----------
    fit : Fit
    wall : float
        The sleeve's wall.
    units : str
        The spec's units, which scale the default clearance.
    prefix : str
        The fit's field path (``fit`` or ``start.fit``), for messages.
    wall_field : str
        Where the wall was given.

    Raises
    ------
    SpecError
        A wall that leaves no bore, a stop wider than the wall, a chamfer through the wall.
    """
    if fit.clearance is None:
        fit = dataclasses.replace(fit, clearance=CLEARANCE[fit.kind] / MM_PER_UNIT[units])
    assert fit.clearance is not None
    if fit.kind == "spigot" and wall >= 0.5 * (fit.diameter - fit.clearance):
        raise SpecError(
            wall_field,
            f"{fields.fmt(wall)} leaves no bore in the spigot of diameter "
            f"{fields.fmt(fit.diameter - fit.clearance)}",
        )
    if fit.stop > wall:
        raise SpecError(
            fields.join(prefix, "stop"),
            f"{fields.fmt(fit.stop)} is wider than the wall {fields.fmt(wall)}",
        )
    if fit.chamfer >= wall:
        raise SpecError(
            fields.join(prefix, "chamfer"),
            f"{fields.fmt(fit.chamfer)} cuts through the wall {fields.fmt(wall)}",
        )
    sleeve = fit.profile(wall)
    outer, inner = sleeve.ring
    if inner <= 0:
        raise SpecError(fields.join(prefix, "stop"), "leaves no bore at the sleeve's bottom")
    return {"radius": outer, "wall": outer - inner, "fit": dataclasses.replace(fit, wall=wall)}


def fitted_end(tube_end: Any) -> Fit | None:
    """The validated ``fit`` of a :class:`~.model.TubeEnd` under construction (``None``
    without one); its :class:`~.model.Spec` resolves it (:func:`resolve_spec_ends`).

    Raises
    ------
    SpecError
        ``fit`` together with ``radius``/``diameter``/``profile`` or ``extend``, or a bad value.
    """
    if tube_end.fit is None:
        return None
    fit = parse_fit(tube_end.fit)
    if fit.wall is not None and tube_end.radius is not None:
        return fit  # resolved already (a copy of a resolved end)
    if tube_end.radius is not None or tube_end.profile is not None:
        # a diameter is a radius by now: the section names what is exclusive with the fit
        raise SpecError("fit", "give fit or radius/diameter/profile, not both")
    if tube_end.extend:
        raise SpecError("fit", "give fit or extend, not both (the fitted sleeve lies there)")
    return fit


def resolve_spec_ends(spec: Any) -> dict[str, Any]:
    """The spec's fitted ends resolved into circle ends with their wall (own or top-level).

    Raises
    ------
    SpecError
        A fitted end with no wall, or a wall its fit cannot have.
    """
    resolved = {}
    for key in ("start", "end"):
        tube_end = getattr(spec, key)
        if tube_end.fit is None or tube_end.radius is not None:
            continue
        wall = tube_end.wall if tube_end.wall is not None else spec.wall
        if wall is None:
            raise SpecError(f"{key}.fit", f"needs a wall: give {key}.wall or the top-level wall")
        wall_field = f"{key}.wall" if tube_end.wall is not None else "wall"
        values = resolve_fit(
            tube_end.fit, wall, spec.units, prefix=f"{key}.fit", wall_field=wall_field
        )
        resolved[key] = dataclasses.replace(tube_end, **values)
    return resolved


def sleeve_of(tube_end: Any) -> SleeveProfile | None:
    """The fitted sleeve's wall profile of a resolved end, ``None`` without a fit."""
    return None if tube_end.fit is None else tube_end.fit.sleeve


def sleeve_length(tube_end: Any) -> float:
    """How far the end's open face lies behind its ring: its ``extend`` or its fit's depth."""
    sleeve = sleeve_of(tube_end)
    return tube_end.extend if sleeve is None else sleeve.depth


def sleeve_rows(tube_end: Any, hollow: bool) -> int:
    """Rows the fitted sleeve adds to the mesh, short of the ring: the outer polyline's and,
    when hollow, the inner's."""
    sleeve = sleeve_of(tube_end)
    if sleeve is None:
        return 0
    return len(sleeve.outer) - 1 + (len(sleeve.inner) - 1 if hollow else 0)


def fit_schema() -> dict[str, Any]:
    """The JSON schema of ``fit``."""
    length = {"type": "number", "minimum": 0}
    return {
        "type": "object",
        "description": "The pipe this end must fit, instead of radius/diameter/profile; a "
        "sleeve behind the ring (needs a wall).",
        "additionalProperties": False,
        "oneOf": [{"required": ["socket"]}, {"required": ["spigot"]}],
        "properties": {
            "socket": {
                "type": "number",
                "exclusiveMinimum": 0,
                "description": "Outside diameter of a pipe that goes into this end.",
            },
            "spigot": {
                "type": "number",
                "exclusiveMinimum": 0,
                "description": "Inside diameter of a hose or pipe this end goes into.",
            },
            "clearance": {
                "type": "number",
                "description": "Diametral play: default 0.2 for a socket, 0 for a spigot.",
            },
            "depth": {**length, "description": "Sleeve length; default 1.5 × the diameter."},
            "stop": {**length, "default": 0, "description": "A socket's shoulder at its bottom."},
            "chamfer": {**length, "default": 0, "description": "45° lead-in at the mouth."},
            "taper": {
                "type": "number",
                "minimum": 0,
                "maximum": 30,
                "default": 0,
                "description": "Half-angle in degrees narrowing the fit inward (press fit).",
            },
            "barbs": {
                "type": "object",
                "additionalProperties": False,
                "required": list(BARB_KEYS),
                "description": "A spigot's sawtooth ridges.",
                "properties": {
                    "count": {"type": "integer", "minimum": 1},
                    "height": {
                        "type": "number",
                        "exclusiveMinimum": 0,
                        "description": "Rise of each ridge; at most its length (45°).",
                    },
                    "length": {"type": "number", "exclusiveMinimum": 0},
                },
            },
        },
    }
