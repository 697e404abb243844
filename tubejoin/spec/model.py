"""The spec's value objects: what the user asked for, validated."""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field

UNITS = ("mm", "cm", "m", "in")
"""Accepted ``units``; recorded in glTF metadata and used in summaries."""

DEFAULT_SEGMENTS = 64
DEFAULT_SAMPLES = 32

NAME_PATTERN = re.compile(r"^(?!\.+$)[A-Za-z0-9._-]+$")
"""A joint name: ``[A-Za-z0-9._-]+`` and not only dots (so it names a file inside a folder)."""


@dataclass(frozen=True)
class TubeEnd:
    """One tube end ring.

    ``direction`` is unit and points *out of its own tube toward the joint*.
    """

    center: tuple[float, float, float]
    direction: tuple[float, float, float]
    radius: float
    extend: float = 0.0


@dataclass(frozen=True)
class Bias:
    """A bias rule and the parameters the spec gave it (defaults are resolved at build time)."""

    kind: str = "linear"
    params: Mapping[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class Spec:
    """A validated joint spec. Build it with :func:`tubejoin.build`."""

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
