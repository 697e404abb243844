"""A tube end's section, as the spec gives it: a circle of ``radius`` (or ``diameter``) or a
closed :class:`Profile`, and the checks that its ring can be built from it.

:class:`~.model.TubeEnd`, :class:`~.run.Port` and :class:`~.run.Reduce` all describe their
section with these; the geometry behind them is :mod:`tubejoin.geometry.profiles`, imported only
when a profile is checked, so ``import tubejoin.spec`` stays free of numpy.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import SpecError
from . import fields

__all__ = [
    "Profile",
    "check_section",
    "radius_or_diameter",
    "section_outlines",
    "section_profile",
]


def radius_or_diameter(data: Mapping[str, Any], path: str, radius: str = "radius") -> Any:
    """The radius given in ``data`` as ``radius`` or as ``diameter`` (halved); not both.

    Returns ``None`` when neither is given. A diameter that is not a number is passed on as
    given, for the radius validator to name.
    """
    diameter = "diameter" if radius == "radius" else f"{radius}_diameter"
    given_radius, given_diameter = data.get(radius), data.get(diameter)
    if given_radius is not None and given_diameter is not None:
        raise SpecError(
            fields.join(path, diameter),
            f"give {radius} or {diameter}, not both (got {fields.fmt(given_radius)} and "
            f"{fields.fmt(given_diameter)})",
        )
    if given_diameter is None:
        return given_radius
    with fields.within(path):
        value = fields.number(given_diameter, diameter, exclusive_minimum=0.0)
    return value / 2.0


@dataclass(frozen=True)
class Profile:
    """A closed profile of a tube end: a shape of :data:`tubejoin.geometry.profiles.SHAPES`
    and its parameters, in the ring frame :math:`(u, v)`.

    ``params`` may spell a radius as a ``diameter`` (not both); it is stored as the radius.
    Validation is the shape's own (a corner radius over half the smaller side, a
    self-intersecting or zero-area ``points`` polygon are errors naming the parameter).
    """

    shape: str
    params: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        from ..geometry.profiles import SHAPES, ProfileError, make_profile

        if not isinstance(self.shape, str) or self.shape not in SHAPES:
            close = fields.unknown_key(self.shape, tuple(SHAPES)).removeprefix("unknown key; ")
            raise SpecError("shape", f"unknown profile shape {fields.fmt(self.shape)}; {close}")
        entry = SHAPES[self.shape]
        aliases = tuple(p.diameter for p in entry.parameters.values() if p.diameter)
        given = dict(fields.mapping(self.params, "", (*entry.parameters, *aliases)))
        params: dict[str, Any] = {}
        for name, parameter in entry.parameters.items():
            value = radius_or_diameter(given, "", name) if parameter.diameter else given.get(name)
            if value is None:
                if parameter.required:
                    raise SpecError(name, f"is required for a {self.shape}")
                continue
            if parameter.kind == "integer":
                params[name] = fields.integer(value, name, minimum=int(parameter.minimum or 0))
            elif parameter.kind == "points":
                params[name] = _points(value, name)
            else:
                params[name] = fields.number(
                    value,
                    name,
                    minimum=parameter.minimum,
                    exclusive_minimum=parameter.exclusive_minimum,
                )
        try:
            make_profile(self.shape, params)
        except ProfileError as error:
            raise SpecError(error.field, error.message) from None
        fields.store(self, params=params)

    @property
    def outline(self) -> Any:
        """The geometry's profile object (:func:`tubejoin.geometry.profiles.make_profile`)."""
        from ..geometry.profiles import make_profile

        return make_profile(self.shape, self.params)


def _points(value: Any, path: str) -> tuple[tuple[float, float], ...]:
    """A list of ``[u, v]`` pairs of finite numbers."""
    if not isinstance(value, list | tuple):
        raise SpecError(path, f"must be a list of [u, v] points, got {fields.kind(value)}")
    points = []
    for index, item in enumerate(value):
        where = f"{path}[{index}]"
        if not isinstance(item, list | tuple) or len(item) != 2:
            raise SpecError(where, f"must be a point [u, v], got {fields.kind(item)}")
        points.append(
            (fields.number(item[0], f"{where}[0]"), fields.number(item[1], f"{where}[1]"))
        )
    return tuple(points)


def section_profile(radius: Any, profile: Any) -> Profile | None:
    """The :class:`Profile` of a ring given as ``radius`` (a circle: ``None``) or ``profile``
    (a :class:`Profile` or its mapping), exactly one of the two."""
    if isinstance(profile, Mapping):
        data = dict(profile)
        with fields.within("profile"):
            shape = fields.lookup(data, "shape", "shape")
            profile = Profile(shape, {k: v for k, v in data.items() if k != "shape"})
    if profile is not None and not isinstance(profile, Profile):
        raise SpecError("profile", f"must be a mapping, got {fields.kind(profile)}")
    if profile is None and radius is None:
        raise SpecError("radius", "is required (or give a profile)")
    if profile is not None and radius is not None:
        raise SpecError("profile", "give radius (a circle) or profile, not both")
    return profile


def section_outlines(
    section: Any, where: str, *, wall: float | None = None, wall_field: str = "wall"
) -> list[tuple[Any, str]]:
    """The outlines a ring of ``section`` is sampled on: its profile and, with a ``wall``, the
    profile's inward offset (:func:`~tubejoin.geometry.profiles.offset`), each with the words
    that say which it is in a message (``""``, ``"offset by the wall 1.13, "``). None for a
    circle: every count ``>= 3`` holds it, and its wall is checked against its radius by whoever
    knows which radius that is.

    Raises
    ------
    SpecError
        Naming ``wall_field`` when the offset vanishes or splits (``wall: 5 is too thick for
        path[0].profile: …``); ``where`` is the profile's field.
    """
    if section.circle:
        return []
    from ..geometry.profiles import ProfileError, offset

    outlines = [(section.outline, "")]
    if wall is not None:
        try:
            outlines.append((offset(section.outline, wall), f"offset by the wall {wall:g}, "))
        except ProfileError as error:
            raise SpecError(
                wall_field, f"{fields.fmt(wall)} is too thick for {where}: {error.message}"
            ) from None
    return outlines


def check_section(
    section: Any,
    segments: int | None,
    where: str,
    *,
    wall: float | None = None,
    wall_field: str = "wall",
) -> None:
    """Refuse a profile section that its ring cannot be built from, naming the field.

    A ring of ``segments`` vertices must hold every pinned point
    (:func:`~tubejoin.geometry.profiles.check_segments`) of each of the
    :func:`section_outlines`: the profile and, with a ``wall``, its inward offset, which must
    exist (an offset deeper than a rounded corner makes that corner sharp).

    Parameters
    ----------
    section : TubeEnd, Port or Reduce
        Anything with ``circle`` and ``outline``.
    segments : int or None
        The ring's vertex count; ``None`` when a tolerance chooses it (then only the offset is
        checked, and the tolerance chooses no fewer than :meth:`~.model.Spec.fewest_segments`).
    where : str
        The profile's field, named in the message (``end.profile``, ``path[1].profile``).
    wall, wall_field : optional
        The wall thickness at this section and the field it was given in.

    Raises
    ------
    SpecError
        Naming ``where`` (``path[1].profile: segments 4 is fewer than the 5 vertices a polygon
        with 5 sharp corners needs``), or ``wall_field`` when the offset vanishes or splits.
    """
    from ..geometry.profiles import ProfileError, check_segments

    outlines = section_outlines(section, where, wall=wall, wall_field=wall_field)
    if segments is None:
        return
    for outline, offset_by in outlines:
        try:
            check_segments(outline, segments)
        except ProfileError as error:
            raise SpecError(where, f"{offset_by}segments {error.message}") from None
