r"""One tube layout for every lofted form: a joint, an open run, a closed loop, a fitting's part
and bore, and a bridged tube.

A :class:`TubeLayout` is the outer surface's consecutive segments (:mod:`.segment`), optionally
the inner surface's (a hollow tube), the sleeves, the rim staircases and, for a closed loop, the
frame shift that maps its last ring onto its first (:func:`~.chain_layout.loop_faces`). It is built
once per build, and everything later stages ask of the mesh comes from it:

- :meth:`~TubeLayout.mesh` — vertices, faces and smoothing groups (:mod:`.loft`);
- :meth:`~TubeLayout.structure` — the quad grids declared to the structured certificate
  (:mod:`tubejoin.checks.structured`), which only speed up the exact self-intersection test;
- :meth:`~TubeLayout.texture` — where each vertex lies round its ring and along the tube
  (:mod:`.texturing`);
- :meth:`~TubeLayout.volume` — the segments' cross-sections swept along their centre curves
  (:func:`~.volume.swept_volume`);
- :meth:`~TubeLayout.locate` — where faces are, in the spec's own terms;
- :meth:`~TubeLayout.bore` — the inner surface as a solid, lengthened past both ends (a
  fitting's part).

Face blocks, in order: solid — wall, start cap, end cap; hollow — outer wall, inner wall,
start rim, end rim (the smoothing groups ``0, 1, 2 [, 3]``); a closed loop, or a bridged tube
(open at both ends onto another mesh's loops) — its wall alone.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from ..geometry.staircase import IDENTITY, Staircase
from ..typed import FloatArray, IntArray
from .chain_layout import loop_faces
from .fitted import Sleeves, fitted_tube_rows
from .loft import FAN, Cap, TubeShape, loft_hollow, loft_solid, tube_faces
from .rings import JointFrame
from .sections import Section
from .segment import Segment, tube_rows
from .structure import hollow_structure, loop_structure, open_structure, solid_structure
from .texturing import bore_texture, given_texture, loop_texture, surface_texture
from .volume import swept_volume


def cap_of(section: Section) -> Cap:
    """A centre fan for a circle, the profile's triangulation otherwise."""
    return FAN if section.circle else Cap(section.points)


def _span(values: np.ndarray, last_offset: int = 0) -> str:
    return f"{values.min()}–{values.max() + last_offset}"


@dataclass(frozen=True, eq=False)
class TubeLayout:
    """The pieces of one tube's mesh (see the module docstring).

    Attributes
    ----------
    outer : tuple of Segment
        The outer surface's consecutive segments (each one's end section the next one's start).
    inner : tuple of Segment or None
        The inner surface's, one per outer segment (a hollow tube).
    start_extend, end_extend : float
        Sleeve lengths (0: none).
    start_rim, end_rim : Staircase
        Rim staircases (outer vertex, inner vertex).
    closed_shift : int or None
        For a closed loop, the frame shift :math:`j` (arrival vertex :math:`k` is start vertex
        :math:`k - j \\bmod N`); ``None`` for an open tube.
    fitted : Sleeves or None
        Fitted sleeves at the ends (:mod:`.fitted`), instead of ``extend``'s.
    names : tuple of str or None
        What :meth:`locate` calls each segment (a run's ``"segment 2 between ports 2 and 3"``);
        ``None`` describes the tube as one joint, its rows as ``samples`` from the start ring.
    bore_margin : float
        For a bore (:meth:`bore`), how far its sleeves reach past the tube's: its
        :meth:`texture` is the inner wall's, seen from inside the fitting.
    bore_ends : (bool, bool)
        For a bore, whether its start and its end reach past the tube's by ``bore_margin``.
    open_ends : bool
        A bridged tube (:mod:`.bridge`): its wall alone, its end rings another mesh's loops
        (:func:`~.sections.given_section`), so no caps.
    inward : bool
        An open-ended tube wound toward its axis (between bores): its faces reversed.
    """

    outer: tuple[Segment, ...]
    inner: tuple[Segment, ...] | None = None
    start_extend: float = 0.0
    end_extend: float = 0.0
    start_rim: Staircase = IDENTITY
    end_rim: Staircase = IDENTITY
    closed_shift: int | None = None
    names: tuple[str, ...] | None = None
    fitted: Sleeves | None = None
    bore_margin: float = 0.0
    bore_ends: tuple[bool, bool] = (True, True)
    open_ends: bool = False
    inward: bool = False

    @property
    def hollow(self) -> bool:
        return self.inner is not None

    @property
    def closed(self) -> bool:
        return self.closed_shift is not None

    @cached_property
    def outer_tube(self) -> tuple[list[FloatArray], TubeShape]:
        """Rows and shape of the outer surface (:func:`~.segment.tube_rows`)."""
        if self.fitted is not None:
            profiles = self.fitted.profiles("outer")
            return fitted_tube_rows(
                self.outer,
                *profiles,
                margin=self.bore_margin,
                start_extend=self.start_extend,
                end_extend=self.end_extend,
            )
        return tube_rows(self.outer, start_extend=self.start_extend, end_extend=self.end_extend)

    @cached_property
    def inner_tube(self) -> tuple[list[FloatArray], TubeShape] | None:
        """Rows and shape of the inner surface, ``None`` for a solid tube."""
        if self.inner is None:
            return None
        if self.fitted is not None:
            return fitted_tube_rows(
                self.inner,
                *self.fitted.profiles("inner"),
                start_extend=self.start_extend,
                end_extend=self.end_extend,
            )
        return tube_rows(self.inner, start_extend=self.start_extend, end_extend=self.end_extend)

    def mesh(self) -> tuple[FloatArray, IntArray, IntArray]:
        """Vertices ``(n, 3)``, faces ``(m, 3)`` and smoothing groups ``(m,)``.

        A closed loop's vertices are its rows short of the last, which is the first turned by
        :attr:`closed_shift`.
        """
        rows, shape = self.outer_tube
        if self.open_ends:
            faces = np.array(tube_faces(shape)[0])
            faces = faces[:, ::-1] if self.inward else faces
            return np.concatenate(rows), faces, np.zeros(len(faces), dtype=np.int64)
        if self.closed_shift is not None:
            count = self.outer[0].start.count
            faces = loop_faces(tube_faces(shape)[0], len(rows), count, self.closed_shift)
            return np.concatenate(rows[:-1]), faces, np.zeros(len(faces), dtype=np.int64)
        if self.inner_tube is None:
            return loft_solid(rows, shape, cap_of(self.outer[0].start), cap_of(self.outer[-1].end))
        inner_rows, inner_shape = self.inner_tube
        return loft_hollow(rows, shape, inner_rows, inner_shape, self.start_rim, self.end_rim)

    def structure(self) -> Any:
        """The quad grids the loft made (:mod:`.structure`): they only speed up the
        self-intersection test, which verifies them against the faces."""
        shape = self.outer_tube[1]
        if self.open_ends:
            return open_structure(shape, self.inward)
        if self.closed_shift is not None:
            return loop_structure(shape)
        if self.inner_tube is None:
            return solid_structure(shape, self.outer[0].start.circle, self.outer[-1].end.circle)
        return hollow_structure(shape, self.inner_tube[1], self.start_rim, self.end_rim)

    def texture(self) -> Any:
        """The :class:`~tubejoin.exchange.texture.TextureLayout` of :meth:`mesh`
        (:func:`~.texturing.surface_texture`; a closed loop's, whose last ring is its first
        turned by the frame shift, :func:`~.texturing.loop_texture`)."""
        if self.open_ends:
            return given_texture(self.outer[0], self.outer_tube[0], self.inward)
        if self.closed_shift is not None:
            return loop_texture(list(self.outer), self.closed_shift)
        if self.bore_margin:
            margin, extends = self.bore_margin, (self.start_extend, self.end_extend)
            sleeves = None
            if self.fitted is not None:  # rows as fitted_tube_rows lays them out
                sleeves = self.fitted.lengthened(margin)
                fits = self.fitted.profiles("outer")
                extends = tuple(
                    0.0 if fit is not None else extend
                    for fit, extend in zip(fits, extends, strict=True)
                )
            solid = surface_texture(
                list(self.outer), start_extend=extends[0], end_extend=extends[1], sleeves=sleeves
            )
            return bore_texture(solid, margin * self.bore_ends[0])
        return surface_texture(
            list(self.outer),
            None if self.inner is None else list(self.inner),
            start_extend=self.start_extend,
            end_extend=self.end_extend,
            sleeves=self.fitted,
        )

    def volume(self, frames: Sequence[JointFrame]) -> float:
        """The tube's centreline estimate: :func:`~.volume.swept_volume` of every segment under
        its frame (one per segment), the inner surface's subtracted. (A joint's is taken over
        its unsplit segment, with its sleeves: :meth:`~.layout.JointLayout.volume`.)"""
        total = 0.0
        for index, frame in enumerate(frames):
            surfaces = [(self.outer[index], 1.0)]
            if self.inner is not None:
                surfaces.append((self.inner[index], -1.0))
            total += swept_volume(surfaces, frame)
        return total

    def bore(self, margin: float, ends: tuple[bool, bool] = (True, True)) -> TubeLayout:
        """The inner surface as a capped solid tube, its sleeves lengthened by ``margin`` past
        its ends (a fitting's bore; ``ends``: which of start and end, both for fitted
        sleeves): its :meth:`mesh` is the solid, its :meth:`texture` the coordinates of the
        fitting's inner wall."""
        assert self.inner is not None, "a solid tube has no bore"
        if self.fitted is not None:
            ends = (True, True)
        return TubeLayout(
            self.inner,
            start_extend=self.start_extend + margin * ends[0],
            end_extend=self.end_extend + margin * ends[1],
            fitted=None if self.fitted is None else self.fitted.of_bore(),
            bore_margin=margin,
            bore_ends=ends,
        )

    def wall_faces(self) -> list[tuple[str, IntArray, IntArray]]:
        """Each wall's name, strip and step per face (see :func:`~.loft.tube_faces`)."""
        walls = [("outer wall" if self.hollow else "wall", self.outer_tube[1])]
        if self.inner_tube is not None:
            walls.append(("inner wall", self.inner_tube[1]))
        return [(name, *tube_faces(shape)[1:]) for name, shape in walls]

    def _first_rows(self, name: str) -> int:
        """Rows of ``name``'s wall before the start ring (its start sleeve)."""
        if self.fitted is None:
            return int(self.start_extend > 0)
        return self.fitted.rows("inner" if name == "inner wall" else "outer")[0]

    def _rows_text(self, name: str, row: np.ndarray, column: np.ndarray) -> list[str]:
        """``row`` (strips from the first ring, sleeves negative or past the end) and
        ``column`` (slices) of one wall's faces, in the tube's terms."""
        samples = sum(segment.samples - 1 for segment in self.outer) + 1
        inside = (row >= 0) & (row < samples - 1)
        parts = []
        if self.names is None:
            text = f"{name} slices {_span(column)}"
            if inside.any():
                text += f", samples {_span(row[inside], 1)}"
            parts.append(text)
        else:
            bounds = np.cumsum([0] + [segment.samples - 1 for segment in self.outer])
            number = np.searchsorted(bounds, row, side="right") - 1
            for k in np.unique(number[inside]).tolist():
                mine = inside & (number == k)
                rows = row[mine] - bounds[k]
                parts.append(
                    f"{name} {self.names[k]}, slices {_span(column[mine])}, rows {_span(rows, 1)}"
                )
        parts = parts or [name]
        if (row < 0).any():
            parts[0] += ", start sleeve"
        if (row >= samples - 1).any():
            parts[-1] += ", end sleeve"
        return parts

    def locate(self, which: np.ndarray, groups: IntArray) -> str:
        """Where faces are, by surface, segment, slice and row.

        Parameters
        ----------
        which : (k,) int
            Face indices.
        groups : (m,) int
            The mesh's smoothing groups (from :meth:`mesh`), which tell caps and rims apart.

        Returns
        -------
        str
            A joint's ``"outer wall slices 10–14, samples 20–25; start cap"`` (samples count the
            joint's rings from 0 at the start ring; sleeve rows are called sleeves), a run's
            ``"wall segment 2 between ports 2 and 3, slices 0–3, rows 4–6"`` (rows counted in
            that segment from 0 at its first ring).
        """
        which = np.unique(np.asarray(which, dtype=np.int64))
        parts = []
        offset = 0
        for name, strips, steps in self.wall_faces():
            inside = which[(which >= offset) & (which < offset + len(strips))] - offset
            offset += len(strips)
            if len(inside):
                first = self._first_rows(name)
                parts.extend(self._rows_text(name, strips[inside] - first, steps[inside]))
        if self.closed:
            return "; ".join(parts)
        ends = ("start rim", "end rim") if self.hollow else ("start cap", "end cap")
        present = set(np.unique(groups[which[which >= offset]]).tolist())
        first_end = len(self.wall_faces())
        parts.extend(name for number, name in enumerate(ends) if first_end + number in present)
        return "; ".join(parts)
