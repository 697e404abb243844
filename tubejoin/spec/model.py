"""The spec's value objects: what the user asked for, validated on construction.

Each object checks its own fields in ``__post_init__`` with the validators of :mod:`.fields`
(the same ones, with the same messages, that :func:`~tubejoin.spec.parse_spec` applies to a
file) and stores them in canonical form: floats, tuples, unit directions. So
``TubeEnd((0, 0, 30), (0, 0, -1), -5)`` raises ``SpecError: radius: must be > 0, got -5``, and
inside a :class:`Spec` read from a file the same error reads ``end.radius: …``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import SpecError
from . import fields

UNITS = ("mm", "cm", "m", "in")
"""Accepted ``units``; recorded in glTF metadata and used in summaries."""

DEFAULT_SEGMENTS = 64
DEFAULT_SAMPLES = 32


def _store(instance: object, **values: Any) -> None:
    """Set canonical values on a frozen dataclass from its ``__post_init__``."""
    for key, value in values.items():
        object.__setattr__(instance, key, value)


@dataclass(frozen=True)
class TubeEnd:
    """One tube end ring.

    ``direction`` points *out of its own tube toward the joint*; any non-zero length is accepted
    and stored normalised.

    Raises
    ------
    SpecError
        For a field breaking the rules of the spec reference (``radius: must be > 0, got -5``).
    """

    center: tuple[float, float, float]
    direction: tuple[float, float, float]
    radius: float
    extend: float = 0.0

    def __post_init__(self) -> None:
        _store(
            self,
            center=fields.vector(self.center, "center"),
            direction=fields.vector(self.direction, "direction", unit=True),
            radius=fields.number(self.radius, "radius", exclusive_minimum=0.0),
            extend=fields.number(self.extend, "extend", minimum=0.0),
        )


@dataclass(frozen=True)
class Bias:
    """A bias rule and the parameters the spec gave it (defaults are resolved at build time).

    ``kind`` is a rule of :data:`tubejoin.geometry.bias.RULES`; ``params`` holds only that rule's
    parameters, each within its bounds, and every required one.
    """

    kind: str = "linear"
    params: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        from ..geometry.bias import RULES

        if not isinstance(self.kind, str) or self.kind not in RULES:
            close = fields.unknown_key(self.kind, tuple(RULES)).removeprefix("unknown key; ")
            raise SpecError("kind", f"unknown bias rule {fields.fmt(self.kind)}; {close}")
        rule = RULES[self.kind]
        given = fields.mapping(self.params, "", tuple(rule.parameters))
        params: dict[str, float] = {}
        for name, parameter in rule.parameters.items():
            value = given.get(name)
            if value is None:
                if parameter.required:
                    raise SpecError(name, "is required")
                continue
            params[name] = fields.number(
                value,
                name,
                minimum=parameter.minimum,
                exclusive_minimum=parameter.exclusive_minimum,
                maximum=parameter.maximum,
            )
        _store(self, params=params)


@dataclass(frozen=True)
class Spec:
    """A validated joint spec. Build it with :func:`tubejoin.build`.

    Every field obeys the rules of the README's spec reference, checked on construction:
    ``bias`` may also be given as a rule name (``"arc"``).

    Raises
    ------
    SpecError
        Naming the field by its dotted path (``end.radius``, ``bias.length``, ``wall``).
    """

    name: str
    start: TubeEnd
    end: TubeEnd
    units: str = "mm"
    segments: int = DEFAULT_SEGMENTS
    samples: int = DEFAULT_SAMPLES
    seam: tuple[float, float, float] | None = None
    twist: float = 0.0
    bias: Bias = field(default_factory=Bias)
    wall: float | None = None
    source: str | None = None

    def __post_init__(self) -> None:
        for key in ("start", "end"):
            if not isinstance(getattr(self, key), TubeEnd):
                got = fields.kind(getattr(self, key))
                raise SpecError(key, f"must be a TubeEnd, got {got}")
        bias = self.bias
        if isinstance(bias, str):
            with fields.within("bias"):
                bias = Bias(bias)
        elif not isinstance(bias, Bias):
            raise SpecError("bias", f"must be a Bias or a rule name, got {fields.kind(bias)}")
        _store(
            self,
            name=fields.name(self.name),
            units=fields.choice(self.units, "units", UNITS),
            segments=fields.integer(self.segments, "segments", minimum=3),
            samples=fields.integer(self.samples, "samples", minimum=2),
            seam=fields.optional_vector(self.seam, "seam", unit=True),
            twist=fields.number(self.twist, "twist"),
            bias=bias,
            wall=fields.optional_number(self.wall, "wall", exclusive_minimum=0.0),
        )
        self._check_together()

    def _check_together(self) -> None:
        """Rules between fields: seam not along the start axis, wall thinner than both tubes,
        distinct ring centres."""
        start, end = self.start, self.end
        if self.seam is not None:
            along = sum(a * b for a, b in zip(self.seam, start.direction, strict=True))
            if 1.0 - abs(along) < 1e-9:
                raise SpecError(
                    "seam", f"must not be parallel to start.direction, got {list(self.seam)}"
                )
        if self.wall is not None and self.wall >= min(start.radius, end.radius):
            raise SpecError(
                "wall",
                f"must be smaller than both radii ({fields.fmt(start.radius)}, "
                f"{fields.fmt(end.radius)}), got {fields.fmt(self.wall)}",
            )
        gap = math.dist(start.center, end.center)
        if gap <= 1e-9 * max(start.radius, end.radius):
            raise SpecError("end.center", f"coincides with start.center {list(start.center)}")

    @property
    def hollow(self) -> bool:
        """Whether the joint has a wall (genus 1) rather than being solid (genus 0)."""
        return self.wall is not None

    @property
    def vertex_count(self) -> int:
        """Vertices the mesh will have, known before anything is allocated."""
        rows = self.samples + (self.start.extend > 0) + (self.end.extend > 0)
        surfaces = 2 if self.hollow else 1
        return surfaces * rows * self.segments + (0 if self.hollow else 2)
