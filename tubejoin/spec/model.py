"""The spec's value objects: what the user asked for, validated on construction.

A tube end's section (a circle or a :class:`~.section.Profile`) is described in
:mod:`.section`; its names are re-exported here.

Each object checks its own fields in ``__post_init__`` with the validators of :mod:`.fields`
(the same ones, with the same messages, that :func:`~tubejoin.spec.parse_spec` applies to a
file) and stores them in canonical form: floats, tuples, unit directions. So
``TubeEnd((0, 0, 30), (0, 0, -1), -5)`` raises ``SpecError: radius: must be > 0, got -5``, and
inside a :class:`Spec` read from a file the same error reads ``end.radius: …``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import SpecError
from . import fields
from .fit import fitted_end, resolve_spec_ends, sleeve_rows
from .section import Profile, check_section, radius_or_diameter, section_outlines, section_profile

__all__ = [
    "DEFAULT_SAMPLES",
    "DEFAULT_SEGMENTS",
    "DEFAULT_VOLUME_BAND",
    "PAIRINGS",
    "UNITS",
    "Bias",
    "Profile",
    "Spec",
    "TubeEnd",
    "check_section",
    "radius_or_diameter",
    "section_profile",
]

UNITS = ("mm", "cm", "m", "in")
"""Accepted ``units``; recorded in glTF metadata and used in summaries."""

DEFAULT_SEGMENTS = 64
DEFAULT_VOLUME_BAND = (0.5, 1.5)
"""Accepted range of a joint's volume over its centreline estimate, unless the spec's
``volume_band`` says otherwise. The sample joints lie within 0.65 (``u-turn``, whose rings
flatten at the apex) and 1.17 (``paper-exponential``); a joint folded into a bow-tie or turned
inside out falls outside."""
DEFAULT_SAMPLES = 32


PAIRINGS = ("arclength", "normal", "distance")
"""Pairing rules (:data:`tubejoin.geometry.pairing.RULES`), the default first."""


@dataclass(frozen=True)
class TubeEnd:
    """One tube end: its ring's centre and axis, and its section.

    ``direction`` points *out of its own tube toward the joint*; any non-zero length is accepted
    and stored normalised. The section is a circle of ``radius`` (the historical ring) or a
    ``profile``, exactly one of the two. ``segments`` (vertices around this end's ring) and
    ``wall`` (this end's wall thickness) override the spec's top-level values when given. A
    ``fit`` (:mod:`.fit`) describes the pipe the end fits instead of its section.

    Raises
    ------
    SpecError
        For a field breaking the rules of the spec reference (``radius: must be > 0, got -5``).
    """

    center: tuple[float, float, float]
    direction: tuple[float, float, float]
    radius: float | None = None
    extend: float = 0.0
    profile: Profile | None = None
    segments: int | None = None
    wall: float | None = None
    fit: Any = None

    def __post_init__(self) -> None:
        fit = fitted_end(self)
        unresolved = fit is not None and self.radius is None  # its Spec resolves it (.fit)
        profile = None if unresolved else section_profile(self.radius, self.profile)
        fields.store(
            self,
            center=fields.vector(self.center, "center"),
            direction=fields.vector(self.direction, "direction", unit=True),
            radius=fields.optional_number(self.radius, "radius", exclusive_minimum=0.0),
            extend=fields.number(self.extend, "extend", minimum=0.0),
            profile=profile,
            segments=None
            if self.segments is None
            else fields.integer(self.segments, "segments", minimum=3),
            wall=fields.optional_number(self.wall, "wall", exclusive_minimum=0.0),
            fit=fit,
        )
        if not unresolved:
            check_section(self, self.segments, "profile")

    @property
    def circle(self) -> bool:
        """Whether this end is the historical circle of ``radius``."""
        return self.profile is None

    @property
    def outline(self) -> Any:
        """The section's profile object (:mod:`tubejoin.geometry.profiles`)."""
        if self.profile is None:
            from ..geometry.profiles import make_profile

            return make_profile("circle", {"radius": self.radius})
        return self.profile.outline

    @property
    def size(self) -> float:
        r"""A length of the section: the radius, or :math:`P / 2\pi` of a profile's perimeter."""
        if self.radius is not None:
            return self.radius
        return self.outline.perimeter() / (2.0 * math.pi)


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
        fields.store(self, params=params)


@dataclass(frozen=True)
class Spec:
    """A validated joint spec. Build it with :func:`tubejoin.build`.

    Every field obeys the rules of docs/spec-reference.md, checked on construction:
    ``bias`` may also be given as a rule name (``"arc"``).

    ``min_wall`` is the thinnest printable wall (:mod:`tubejoin.checks.printability`; ``None``:
    0.8 mm in the spec's units).

    ``volume_band`` is the accepted range of the joint's volume over its centreline estimate
    (``(low, high)``, or ``"off"`` to skip that check; ``None`` means the default).

    ``segments`` is each end's vertex count unless the end gives its own; ``pairing`` the rule
    of the slices' staircase (:data:`PAIRINGS`) and ``keys`` pairs ``(i, j)`` it must pass
    through. With a ``tolerance`` the counts are chosen to meet it
    (:mod:`tubejoin.mesh.resolution`) except where given: an end's own ``segments``, the
    top-level ``segments`` when ``fixed_segments`` and ``samples`` when ``fixed_samples`` (the
    reader sets both flags for counts written in the file).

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
    pairing: str = "arclength"
    keys: tuple[tuple[int, int], ...] = ()
    tolerance: float | None = None
    fixed_segments: bool = False
    fixed_samples: bool = False
    volume_band: tuple[float, float] | str = DEFAULT_VOLUME_BAND
    min_wall: float | None = None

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
        fields.store(
            self,
            name=fields.name(self.name),
            units=fields.choice(self.units, "units", UNITS),
            segments=fields.integer(self.segments, "segments", minimum=3),
            samples=fields.integer(self.samples, "samples", minimum=2),
            seam=fields.optional_vector(self.seam, "seam", unit=True),
            twist=fields.number(self.twist, "twist"),
            bias=bias,
            wall=fields.optional_number(self.wall, "wall", exclusive_minimum=0.0),
            pairing=fields.choice(self.pairing, "pairing", PAIRINGS),
            keys=_keys(self.keys),
            tolerance=fields.optional_number(self.tolerance, "tolerance", exclusive_minimum=0.0),
            fixed_segments=bool(self.fixed_segments),
            fixed_samples=bool(self.fixed_samples),
            volume_band=(
                DEFAULT_VOLUME_BAND
                if self.volume_band is None
                else fields.band(self.volume_band, "volume_band")
            ),
            min_wall=fields.optional_number(self.min_wall, "min_wall", exclusive_minimum=0.0),
        )
        fields.store(self, **resolve_spec_ends(self))
        self._check_together()

    def _check_together(self) -> None:
        """Rules between fields: seam not along the start axis, walls thinner than their tubes,
        counts holding every sharp corner, keys on the rings, distinct ring centres."""
        start, end = self.start, self.end
        if self.seam is not None:
            along = sum(a * b for a, b in zip(self.seam, start.direction, strict=True))
            if 1.0 - abs(along) < 1e-9:
                raise SpecError(
                    "seam", f"must not be parallel to start.direction, got {list(self.seam)}"
                )
        self._check_walls()
        self._check_segments()
        gap = math.dist(start.center, end.center)
        if gap <= 1e-9 * max(start.size, end.size):
            raise SpecError("end.center", f"coincides with start.center {list(start.center)}")

    def _check_walls(self) -> None:
        start, end = self.start, self.end
        walls = {"start": self.wall_at("start"), "end": self.wall_at("end")}
        if all(w is None for w in walls.values()):
            return
        for key, other in (("start", "end"), ("end", "start")):
            if walls[key] is None:
                raise SpecError(
                    f"{key}.wall",
                    f"is needed too: {other}.wall makes the joint hollow "
                    "(or give the top-level wall for both ends)",
                )
        if start.circle and end.circle and start.wall is None and end.wall is None:
            if self.wall is not None and self.wall >= min(start.radius, end.radius):
                raise SpecError(
                    "wall",
                    f"must be smaller than both radii ({fields.fmt(start.radius)}, "
                    f"{fields.fmt(end.radius)}), got {fields.fmt(self.wall)}",
                )
            return
        for key, tube_end in (("start", start), ("end", end)):
            wall = walls[key]
            if tube_end.circle and wall >= tube_end.radius:
                raise SpecError(
                    f"{key}.wall" if tube_end.wall is not None else "wall",
                    f"must be smaller than the {key} radius {fields.fmt(tube_end.radius)}, "
                    f"got {fields.fmt(wall)}",
                )

    def _check_segments(self) -> None:
        free = self.tolerance is not None and not self.fixed_segments
        known = {  # None: the tolerance chooses it, holding profile and keys (fewest_segments)
            key: None if free and getattr(self, key).segments is None else self.segments_at(key)
            for key in ("start", "end")
        }
        for key, count in known.items():
            tube_end: TubeEnd = getattr(self, key)
            check_section(
                tube_end,
                count,
                f"{key}.profile",
                wall=self.wall_at(key),
                wall_field=f"{key}.wall" if tube_end.wall is not None else "wall",
            )
        for index, pair in enumerate(self.keys):
            if any(n is not None and at >= n for at, n in zip(pair, known.values(), strict=True)):
                rings = " and ".join(f"{n} {key}" for key, n in known.items() if n is not None)
                raise SpecError(
                    f"keys[{index}]", f"{list(pair)} is outside the rings ({rings} vertices)"
                )

    def fewest_segments(self, key: str) -> int:
        """The fewest vertices end ``key``'s ring can have: every pinned point of its profile
        and, when hollow, of its bore (:func:`~.section.section_outlines`; 3 for a circle), and a
        vertex for every index of ``keys`` on that ring. A tolerance chooses no fewer.

        Parameters
        ----------
        key : {"start", "end"}
            The end.

        Returns
        -------
        int
        """
        from ..geometry.profiles import minimum_segments

        tube_end = getattr(self, key)
        outlines = section_outlines(tube_end, f"{key}.profile", wall=self.wall_at(key))
        side = 0 if key == "start" else 1
        return max(
            [
                3,
                *(minimum_segments(outline) for outline, _ in outlines),
                *(pair[side] + 1 for pair in self.keys),
            ]
        )

    def wall_at(self, key: str) -> float | None:
        """The wall thickness at end ``key``: its own, else the top-level ``wall``; ``None`` for
        a solid joint.

        Parameters
        ----------
        key : {"start", "end"}
            The end.

        Returns
        -------
        float or None
        """
        own = getattr(self, key).wall
        return self.wall if own is None else own

    def segments_at(self, key: str) -> int:
        """The vertex count of end ``key``'s ring when it is given: the end's own
        ``segments``, else the top-level ``segments`` (a tolerance may decide it instead, see
        :func:`tubejoin.mesh.resolution.resolve`).

        Parameters
        ----------
        key : {"start", "end"}
            The end.

        Returns
        -------
        int
        """
        own = getattr(self, key).segments
        return self.segments if own is None else own

    @property
    def hollow(self) -> bool:
        """Whether the joint has a wall (genus 1) rather than being solid (genus 0)."""
        return self.wall is not None or self.start.wall is not None or self.end.wall is not None

    @property
    def vertex_count(self) -> int:
        """Vertices the mesh will have with the given counts, known before anything is
        allocated (:meth:`vertex_bound`)."""
        return self.vertex_bound(self.segments_at("start"), self.segments_at("end"), self.samples)

    def identity_pairing(self, start_segments: int, end_segments: int) -> bool:
        """Whether the slices pair ring vertex ``k`` with ring vertex ``k``: two circles of one
        count under the ``arclength`` rule, without keys.

        Parameters
        ----------
        start_segments, end_segments : int
            The vertex counts of the start and end rings.

        Returns
        -------
        bool
        """
        return (
            self.start.circle
            and self.end.circle
            and start_segments == end_segments
            and self.pairing == "arclength"
            and not self.keys
        )

    def vertex_bound(self, start_segments: int, end_segments: int, samples: int) -> int:
        """The most vertices a joint with these counts can have: exact for the identity
        pairing (:meth:`identity_pairing`); under ``arclength`` without keys every row of
        :math:`n_0 + n_1` vertices, the most two rings sampled at the union of their fractions
        have (:func:`tubejoin.mesh.sections.matched_sections`); otherwise with every interior
        row holding :math:`n_0 + n_1` slices, the most a staircase has.

        Parameters
        ----------
        start_segments, end_segments : int
            :math:`n_0, n_1`, the vertex counts of the start and end rings.
        samples : int
            Rings along the joint, both end rings included.

        Returns
        -------
        int
        """
        surfaces = 2 if self.hollow else 1
        fans = 0 if self.hollow else 2
        n0, n1 = start_segments, end_segments
        sleeves = (self.start.extend > 0, self.end.extend > 0)
        hollow = self.hollow
        fitted = n0 * sleeve_rows(self.start, hollow) + n1 * sleeve_rows(self.end, hollow)
        if self.identity_pairing(n0, n1):
            return surfaces * (samples + sum(sleeves)) * n0 + fans + fitted
        if self.pairing == "arclength" and not self.keys:
            rows = sleeve_rows(self.start, hollow) + sleeve_rows(self.end, hollow)
            return (surfaces * (samples + sum(sleeves)) + rows) * (n0 + n1) + fans
        interior = max(samples - 2, 0) * (n0 + n1)
        rings = n0 * (1 + sleeves[0]) + n1 * (1 + sleeves[1])
        return surfaces * (interior + rings) + fans + fitted


def _keys(value: Any) -> tuple[tuple[int, int], ...]:
    """``keys``: a list of ``[i, j]`` pairs of non-negative integers that one monotone staircase
    can pass through (sorted by ``i``, ``j`` never decreasing)."""
    if value is None:
        return ()
    if not isinstance(value, list | tuple):
        raise SpecError("keys", f"must be a list of [i, j] pairs, got {fields.kind(value)}")
    keys = []
    for index, item in enumerate(value):
        where = f"keys[{index}]"
        if not isinstance(item, list | tuple) or len(item) != 2:
            raise SpecError(where, f"must be a pair [i, j], got {fields.kind(item)}")
        keys.append(
            (
                fields.integer(item[0], f"{where}[0]", minimum=0),
                fields.integer(item[1], f"{where}[1]", minimum=0),
            )
        )
    ordered = sorted(set(keys))
    for first, second in itertools.pairwise(ordered):
        if second[1] < first[1]:
            raise SpecError(
                "keys",
                f"{list(first)} and {list(second)} cross: one monotone staircase cannot pass "
                "through both",
            )
    return tuple(ordered)
