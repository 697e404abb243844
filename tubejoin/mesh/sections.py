r"""A *section*: a closed profile placed in 3D at one end of a segment.

A profile is a closed curve in its ring frame :math:`(u, v)`, sampled counter-clockwise into
``n`` vertices :math:`(x_k, y_k)` (:mod:`tubejoin.geometry.profiles`). Placing it at ``center``
:math:`c` with travel tangent :math:`t` and seam :math:`u \perp t` gives the ring vertices

.. math:: P_k = c + x_k\,u + y_k\,v, \qquad v = t \times u,

counter-clockwise about :math:`t`, vertex 0 in the direction of the seam. A circle keeps the
historical placement exactly (:func:`tubejoin.geometry.frames.ring_points`), so circle joints
build byte-identically.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from ..geometry.frames import ring_points
from ..typed import FloatArray

if TYPE_CHECKING:
    from ..geometry.profiles import ProfileSamples


@dataclass(frozen=True, eq=False)
class Section:
    r"""A closed profile sampled into a ring and placed in 3D.

    Attributes
    ----------
    outline : profile object
        The exact curve the ring samples (:mod:`tubejoin.geometry.profiles`).
    count : int
        Vertices of the ring.
    center : (3,) float
    tangent : (3,) float
        Unit travel direction :math:`t`.
    seam : (3,) float
        Unit :math:`u \perp t`.
    radius : float or None
        Set for a circle: its vertices are placed as :func:`ring_points` places them and its
        cap is a centre fan.
    samples : ProfileSamples or None
        The ring given vertex by vertex (:func:`matched_sections`), instead of the profile's own
        placement of ``count`` vertices.
    own_count : int or None
        With ``samples``: the vertex count of the section's own placement, which the ring
        keeps (:attr:`segments`).
    given : (n, 3) float or None
        The ring's vertices as another mesh has them (a bridged loop's, :func:`given_section`),
        kept exactly; the section has no profile then.

    The sampling (:attr:`profile`) is made when first asked for: a circle's ring, cap and
    area need none of it.
    """

    outline: Any
    count: int
    center: FloatArray
    tangent: FloatArray
    seam: FloatArray
    radius: float | None = None
    samples: ProfileSamples | None = None
    own_count: int | None = None
    given: FloatArray | None = None

    @property
    def segments(self) -> int:
        """The vertex count the spec (or its tolerance) gave this ring; :attr:`count` is larger
        when the ring also carries another ring's fractions (:func:`matched_sections`)."""
        return self.count if self.own_count is None else self.own_count

    @cached_property
    def profile(self) -> ProfileSamples:
        """The ring's vertices in the ring frame :math:`(u, v)` — counter-clockwise, vertex 0 on
        the seam ray — with their outward normals, corner spreads and arc-length fractions
        (:func:`tubejoin.geometry.profiles.sampling`, or :attr:`samples`)."""
        if self.samples is not None:
            return self.samples
        from ..geometry.profiles import sampling

        return sampling(self.outline, self.count)

    @property
    def points(self) -> FloatArray:
        """``(n, 2)`` vertices in the ring frame."""
        return self.profile.points

    @property
    def fractions(self) -> FloatArray:
        """``(n,)`` arc-length fractions from vertex 0."""
        return self.profile.fractions

    @property
    def circle(self) -> bool:
        return self.radius is not None

    @cached_property
    def area(self) -> float:
        """Area enclosed by the *sampled* polygon (what the mesh encloses)."""
        if self.radius is not None:
            return 0.5 * self.count * np.sin(2.0 * np.pi / self.count) * self.radius**2
        return polygon_area(self.points)

    @cached_property
    def vertices(self) -> FloatArray:
        """``(n, 3)`` ring vertices (see the module docstring)."""
        if self.given is not None:
            return self.given
        if self.radius is not None:
            return ring_points(self.center, self.tangent, self.seam, self.radius, self.count)
        from ..geometry.profiles import to_ring

        return to_ring(self.points, self.center, self.tangent, self.seam)


def polygon_area(points: ArrayLike) -> float:
    r"""Signed area of a closed polygon by the shoelace formula,
    :math:`\tfrac12 \sum_k x_k y_{k+1} - x_{k+1} y_k`. ``points``: (n, 2) float."""
    points = np.asarray(points, dtype=np.float64)
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def given_section(ring: ArrayLike, tangent: ArrayLike) -> Section:
    """A ring another mesh already has, ``(n, 3)``, vertex 0 its seam, travelled along the unit
    ``tangent`` (a bridged loop's): its vertices are kept exactly."""
    ring = np.asarray(ring, dtype=np.float64)
    tangent = np.asarray(tangent, dtype=np.float64)
    center = ring.mean(axis=0)
    seam = ring[0] - center
    seam = seam - (seam @ tangent) * tangent
    return Section(None, len(ring), center, tangent, seam / np.linalg.norm(seam), given=ring)


def place_section(
    outline: Any, segments: int, center: ArrayLike, tangent: ArrayLike, seam: ArrayLike
) -> Section:
    """A profile (:mod:`tubejoin.geometry.profiles`) to be sampled into ``segments`` vertices by
    its placement rule, placed at ``center``; a circle keeps the historical ring."""
    from ..geometry.profiles import Circle

    return Section(
        outline=outline,
        count=int(segments),
        center=np.asarray(center, dtype=np.float64),
        tangent=np.asarray(tangent, dtype=np.float64),
        seam=np.asarray(seam, dtype=np.float64),
        radius=float(outline.radius) if isinstance(outline, Circle) else None,
    )


def matched_sections(sections: Sequence[Section]) -> list[Section]:
    r"""The sections resampled at one shared set of arc-length fractions, so that slices of the
    ``arclength`` pairing are one to one and follow its continuous correspondence
    (:func:`tubejoin.geometry.profiles.matched_samplings`): ring vertex :math:`k` of every
    section is its point at fraction :math:`F_k`, :math:`F` the union of the sections' own
    fractions (a fraction it lacks on its own polygon's side, so its polygon is unchanged).

    Sections that already share their fractions (equal circles, equal profiles with equal
    counts) are returned as they are; so is a section whose own ring is the shared one (a
    circle keeps its historical ring). A resampled section has ``N = len(F)`` vertices and is
    no longer a ``circle`` (its cap is the triangulated polygon).
    """
    sections = list(sections)
    if len(sections) < 2:
        return sections
    first = sections[0]
    if all(
        section.count == first.count
        and (
            (section.circle and first.circle) or np.array_equal(section.fractions, first.fractions)
        )
        for section in sections[1:]
    ):
        return sections
    from ..geometry.profiles import matched_samplings

    rings = matched_samplings([section.profile for section in sections])
    matched = []
    for section, ring in zip(sections, rings, strict=True):
        if len(ring.fractions) == section.count and np.array_equal(ring.points, section.points):
            matched.append(section)
        else:
            matched.append(
                replace(
                    section,
                    count=len(ring.fractions),
                    radius=None,
                    samples=ring,
                    own_count=section.segments,
                )
            )
    return matched
