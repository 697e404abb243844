r"""Fitted sleeves in the mesh: the wall profile revolved on the ring's own vertices.

A fitted end's sleeve (:mod:`tubejoin.spec.fit`, :mod:`tubejoin.geometry.sleeve`) lies behind
its ring, where ``extend`` lies. Its surfaces are rows of the ring's vertex count: profile point
:math:`(s_j, r_j)` of a ring of centre :math:`c`, travel tangent :math:`t` and radius :math:`r`
gives the row

.. math:: R_j = c \mp s_j\,t + \frac{r_j}{r}\,(V - c),

(:math:`-` behind the start ring, :math:`+` past the end ring), :math:`V` the ring's vertices;
consecutive rows are joined by identity strips, so the sleeve is one quad grid with the
transition's rows, and every profile corner is an exact row (a radial step, such as a barb's
back or a stop, is a flat annulus between two rows at one :math:`s`). The ring itself is the
profile's last point and is the transition's first (or last) row, shared.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..geometry.sleeve import SleeveProfile, revolved_volume
from ..geometry.staircase import IDENTITY
from ..spec.fit import sleeve_of
from ..typed import FloatArray
from .loft import TubeShape
from .sections import Section
from .segment import Segment, tube_rows


@dataclass(frozen=True, eq=False)
class Sleeves:
    """The fitted sleeves of a tube's two ends (``None``: that end has none)."""

    start: SleeveProfile | None = None
    end: SleeveProfile | None = None

    def profiles(self, surface: str) -> tuple[FloatArray | None, FloatArray | None]:
        """The ``"outer"`` or ``"inner"`` polylines of both ends."""
        start, end = (None if s is None else getattr(s, surface) for s in (self.start, self.end))
        return start, end

    def of_bore(self) -> Sleeves:
        """The sleeves of a fitting's bore: the inner polylines as its (outer) surface."""
        start, end = (None if s is None else SleeveProfile(s.inner, s.inner) for s in self.ends)
        return Sleeves(start, end)

    def lengthened(self, margin: float) -> Sleeves:
        """Each polyline with a first point ``margin`` past its mouth, at the mouth's radius (the
        rows :func:`fitted_tube_rows` adds for a bore)."""

        def longer(line: FloatArray) -> FloatArray:
            return np.concatenate([[line[0] + [margin, 0.0]], line])

        start, end = (
            None if s is None else SleeveProfile(longer(s.outer), longer(s.inner))
            for s in self.ends
        )
        return Sleeves(start, end)

    @property
    def ends(self) -> tuple[SleeveProfile | None, SleeveProfile | None]:
        return self.start, self.end

    def rows(self, surface: str) -> tuple[int, int]:
        """Rows each end's sleeve adds to ``surface``, short of the ring."""
        start, end = (0 if p is None else len(p) - 1 for p in self.profiles(surface))
        return start, end

    def volume(self, sides: tuple[int, int], hollow: bool) -> float:
        """The sleeves' volume with rings of ``sides`` vertices (regular polygons, exact:
        :func:`~tubejoin.geometry.sleeve.revolved_volume`)."""
        total = 0.0
        for sleeve, count in zip((self.start, self.end), sides, strict=True):
            if sleeve is not None:
                total += revolved_volume(sleeve.outer, count)
                if hollow:
                    total -= revolved_volume(sleeve.inner, count)
        return total


def fitted_sleeves(spec: Any) -> Sleeves | None:
    """The fitted sleeves of a joint's spec, ``None`` when neither end has a ``fit``."""
    start, end = sleeve_of(spec.start), sleeve_of(spec.end)
    return None if start is None and end is None else Sleeves(start, end)


def sleeve_rows(section: Section, profile: FloatArray, *, at_start: bool) -> list[FloatArray]:
    """The rows of one sleeve surface, in the tube's travel order, short of the ring.

    Parameters
    ----------
    section : Section
        The ring (a circle of ``section.radius``).
    profile : (m, 2) float
        Points :math:`(s, r)` from the mouth to the ring (whose point is left out).
    at_start : bool
        Behind the start ring (rows mouth first) or past the end ring (rows mouth last).

    Returns
    -------
    list of (n, 3) float
        ``m − 1`` rows.
    """
    assert section.radius is not None, "a fitted sleeve needs a circle ring"
    center = section.center
    spokes = (section.vertices - center) / section.radius  # (n, 3)
    s, r = profile[:-1, 0], profile[:-1, 1]
    sign = -1.0 if at_start else 1.0
    rows = center + (sign * s)[:, None, None] * section.tangent + r[:, None, None] * spokes
    rows = list(rows)
    return rows if at_start else rows[::-1]


def fitted_tube_rows(
    segments: Sequence[Segment],
    start: FloatArray | None,
    end: FloatArray | None,
    *,
    margin: float = 0.0,
    start_extend: float = 0.0,
    end_extend: float = 0.0,
) -> tuple[list[FloatArray], TubeShape]:
    """Rows and shape of a tube through ``segments`` with fitted sleeves at its ends.

    Parameters
    ----------
    segments : sequence of Segment
    start, end : (m, 2) float or None
        The sleeve polylines (mouth to ring) of this surface at each end.
    margin : float
        A last row this far past each mouth, of the mouth's radius (a fitting's bore).
    start_extend, end_extend : float
        At an end without a sleeve, its ring repeated this far along the tube (its ``extend``,
        as :func:`~.segment.tube_rows` lays it out; a bore's includes its margin).

    Returns
    -------
    rows : list of (n_r, 3) float
    shape : TubeShape
    """
    rows, shape = tube_rows(segments)
    before: list[FloatArray] = []
    after: list[FloatArray] = []
    first, last = segments[0].start, segments[-1].end
    if start is not None:
        if margin > 0:
            start = np.concatenate([[start[0] + [margin, 0.0]], start])
        before = sleeve_rows(first, start, at_start=True)
    elif start_extend > 0:
        before = [rows[0] - first.tangent * start_extend]
    if end is not None:
        if margin > 0:
            end = np.concatenate([[end[0] + [margin, 0.0]], end])
        after = sleeve_rows(last, end, at_start=False)
    elif end_extend > 0:
        after = [rows[-1] + last.tangent * end_extend]
    sizes = [len(row) for row in before] + list(shape.sizes) + [len(row) for row in after]
    staircases = (IDENTITY,) * len(before) + shape.staircases + (IDENTITY,) * len(after)
    return [*before, *rows, *after], TubeShape(tuple(sizes), staircases)
