"""The shape table: each profile shape's parameters and constructor, the validation of given
parameters, and the error a wrong one raises.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..parameters import Parameter
from ..polygon2d import first_crossing, signed_area
from .shapes import Circle, Ellipse, Points, Polygon, Profile, Rectangle


class ProfileError(ValueError):
    """A profile parameter is wrong.

    Attributes
    ----------
    field : str
        The parameter's path inside the profile, e.g. ``"corner"`` or ``"points[3]"``
        (``""`` for the profile as a whole).
    message : str
        One line: what is wrong, with the value found.
    """

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}" if field else message)


@dataclass(frozen=True)
class Shape:
    """A named shape: its parameters (for validators and the JSON Schema) and its constructor."""

    name: str
    summary: str
    parameters: Mapping[str, Parameter]
    make: Callable[[Mapping[str, Any]], Profile] = field(repr=False)


def _positive(params: Mapping[str, Any], name: str) -> float:
    value = params[name]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ProfileError(name, f"must be a finite number, got {value!r}")
    if value <= 0:
        raise ProfileError(name, f"must be > 0, got {value:g}")
    return float(value)


def _make_circle(params: Mapping[str, Any]) -> Circle:
    return Circle(_positive(params, "radius"))


def _make_ellipse(params: Mapping[str, Any]) -> Ellipse:
    return Ellipse(_positive(params, "width"), _positive(params, "height"))


def _make_rectangle(params: Mapping[str, Any]) -> Rectangle:
    width, height = _positive(params, "width"), _positive(params, "height")
    corner = params.get("corner", 0.0)
    if isinstance(corner, bool) or not isinstance(corner, (int, float)):
        raise ProfileError("corner", f"must be a number, got {corner!r}")
    if not 0 <= corner <= min(width, height) / 2:
        raise ProfileError(
            "corner",
            f"must be between 0 and half the smaller side ({min(width, height) / 2:g}), "
            f"got {corner:g}",
        )
    return Rectangle(width, height, float(corner))


def _make_polygon(params: Mapping[str, Any]) -> Polygon:
    sides = params["sides"]
    if isinstance(sides, bool) or not isinstance(sides, int) or sides < 3:
        raise ProfileError("sides", f"must be an integer ≥ 3, got {sides!r}")
    return Polygon(sides, _positive(params, "radius"))


def _make_points(params: Mapping[str, Any]) -> Points:
    raw = params["points"]
    if not isinstance(raw, Sequence) or isinstance(raw, str):
        raise ProfileError("points", f"must be a list of [u, v] pairs, got {raw!r}")
    for k, point in enumerate(raw):
        if (
            not isinstance(point, Sequence)
            or isinstance(point, str)
            or len(point) != 2
            or not all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
                for x in point
            )
        ):
            raise ProfileError(f"points[{k}]", f"must be a pair of finite numbers, got {point!r}")
    vertices = np.array(raw, dtype=np.float64).reshape(-1, 2)
    if len(vertices) > 3 and np.array_equal(vertices[0], vertices[-1]):
        vertices = vertices[:-1]  # an explicitly closed list
    if len(vertices) < 3:
        raise ProfileError("points", f"needs at least 3 distinct points, got {len(vertices)}")
    step = np.linalg.norm(np.roll(vertices, -1, axis=0) - vertices, axis=1)
    if np.any(step == 0):
        k = int(np.argmax(step == 0))
        raise ProfileError(
            f"points[{(k + 1) % len(vertices)}]", f"repeats points[{k}] {vertices[k].tolist()}"
        )
    crossing = first_crossing(vertices)
    if crossing is not None:
        a, b = crossing
        raise ProfileError(
            "points",
            f"the polygon intersects itself: edge points[{a}]–points[{(a + 1) % len(vertices)}] "
            f"meets edge points[{b}]–points[{(b + 1) % len(vertices)}]",
        )
    area = signed_area(vertices)
    scale = float(np.ptp(vertices, axis=0).max())
    if abs(area) <= 1e-12 * scale * scale:
        raise ProfileError("points", "the polygon has zero area")
    if area < 0:  # clockwise: reverse, keeping the first point first
        vertices = np.concatenate([vertices[:1], vertices[:0:-1]])
    return Points(tuple((float(x), float(y)) for x, y in vertices))


_RADIUS = Parameter("radius", required=True, exclusive_minimum=0.0, diameter="diameter")

SHAPES: dict[str, Shape] = {
    "circle": Shape("circle", "a circle", {"radius": _RADIUS}, _make_circle),
    "ellipse": Shape(
        "ellipse",
        "an ellipse, width along u",
        {
            "width": Parameter("full extent along u", required=True, exclusive_minimum=0.0),
            "height": Parameter("full extent along v", required=True, exclusive_minimum=0.0),
        },
        _make_ellipse,
    ),
    "rectangle": Shape(
        "rectangle",
        "a rectangle, width along u, optional rounded corners",
        {
            "width": Parameter("full extent along u", required=True, exclusive_minimum=0.0),
            "height": Parameter("full extent along v", required=True, exclusive_minimum=0.0),
            "corner": Parameter(
                "corner radius, at most half the smaller side; 0 = sharp",
                default=0.0,
                minimum=0.0,
            ),
        },
        _make_rectangle,
    ),
    "polygon": Shape(
        "polygon",
        "a regular polygon with a vertex on u",
        {
            "sides": Parameter("number of sides", kind="integer", required=True, minimum=3),
            "radius": Parameter(
                "circumradius (centre to vertex)",
                required=True,
                exclusive_minimum=0.0,
                diameter="diameter",
            ),
        },
        _make_polygon,
    ),
    "points": Shape(
        "points",
        "a closed simple polygon through [u, v] points, either orientation",
        {
            "points": Parameter(
                "the polygon's vertices [[u, v], ...], ≥ 3", kind="points", required=True
            )
        },
        _make_points,
    ),
}
"""The profile shapes by name. Adding a shape touches only this table and its class."""


def make_profile(shape: str, params: Mapping[str, Any]) -> Profile:
    """Validate ``params`` for ``shape`` and build the profile.

    Parameters
    ----------
    shape : str
        A key of :data:`SHAPES`.
    params : mapping
        The shape's parameters (``diameter`` spellings already turned into ``radius``); missing
        optional ones take their defaults.

    Raises
    ------
    ProfileError
        ``field`` ``"shape"`` for an unknown shape, else the offending parameter's path.
    """
    if shape not in SHAPES:
        raise ProfileError("shape", f"must be one of {', '.join(SHAPES)}, got {shape!r}")
    entry = SHAPES[shape]
    unknown = sorted(set(params) - set(entry.parameters))
    if unknown:
        raise ProfileError(unknown[0], f"is not a parameter of a {shape}")
    for name, parameter in entry.parameters.items():
        if parameter.required and params.get(name) is None:
            raise ProfileError(name, f"is required for a {shape}")
    filled = {
        name: params[name] if params.get(name) is not None else parameter.default
        for name, parameter in entry.parameters.items()
    }
    return entry.make(filled)
