r"""Profile shapes: closed 2-D curves in a ring's frame, and how ring vertices are placed on them.

A profile lives in the ring frame :math:`(u, v)`: :math:`u` is the ring's seam and
:math:`v = t \times u`, so counter-clockwise in :math:`(u, v)` is counter-clockwise about the
travel direction :math:`t`. Every shape is centred on the origin (the ring's centre); ``points``
are taken as given. The shapes:

``circle {radius}``
    :math:`(r\cos\varphi, r\sin\varphi)`.
``ellipse {width, height}``
    :math:`(a\cos\tau, b\sin\tau)`, :math:`a = \text{width}/2` along :math:`u`,
    :math:`b = \text{height}/2`.
``rectangle {width, height, corner}``
    Axis-aligned, ``corner`` :math:`c` the radius of the four corner arcs,
    :math:`0 \le c \le \min(w, h)/2` (:math:`c = 0`: four sharp corners).
``polygon {sides, radius}``
    Regular, circumradius :math:`R`, vertex :math:`k` at :math:`R(\cos 2\pi k/n, \sin 2\pi k/n)`
    (a vertex on :math:`+u`).
``points {points}``
    A closed simple polygon through the given :math:`(u, v)` points, either orientation
    (normalised to counter-clockwise, keeping the first point first), at least 3 distinct points;
    a repeated closing point (last = first) is dropped.

The package, by topic: :mod:`.shapes` (the shape classes), :mod:`.registry` (the table
:data:`SHAPES`, parameter validation, :class:`ProfileError`), :mod:`.outline` (the curve every
shape reduces to), :mod:`.placement` (ring vertices on a profile), :mod:`.chord` (chord error
and resolution by tolerance) and :mod:`.inset` (the inward offset of a hollow wall's inside).

**Errors.** Invalid parameters raise :class:`ProfileError` (a :class:`ValueError`) whose ``field``
is the parameter's path inside the profile (``"corner"``, ``"points[3]"``, ``"segments"``) and
whose ``message`` is one line; a spec reader prefixes its own path (``end.profile.corner``).
"""

from ..parameters import Parameter
from .chord import CHORD_PROBES, chord_error, segments_for_tolerance
from .inset import offset
from .outline import TWO_PI
from .placement import (
    ProfileSamples,
    check_segments,
    corner_count,
    matched_samplings,
    minimum_segments,
    points_at,
    sample,
    sampling,
    to_ring,
)
from .registry import SHAPES, ProfileError, Shape, make_profile
from .shapes import SHARP_CORNER, Circle, Ellipse, Points, Polygon, Profile, Rectangle

__all__ = [
    "CHORD_PROBES",
    "SHAPES",
    "SHARP_CORNER",
    "TWO_PI",
    "Circle",
    "Ellipse",
    "Parameter",
    "Points",
    "Polygon",
    "Profile",
    "ProfileError",
    "ProfileSamples",
    "Rectangle",
    "Shape",
    "check_segments",
    "chord_error",
    "corner_count",
    "make_profile",
    "matched_samplings",
    "minimum_segments",
    "offset",
    "points_at",
    "sample",
    "sampling",
    "segments_for_tolerance",
    "to_ring",
]
