"""Adapters from placed sections to :mod:`tubejoin.geometry.pairing`: the staircases every
builder lofts through.

:func:`pair_sections` pairs the rings of one segment's two sections (the slices); a hollow
tube's rims pair each outer end ring with the inner ring of its end (:func:`rim_staircase`).
Joints, runs and the pieces of a split ``arc`` all take their staircases from here.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..errors import SpecError
from ..geometry.pairing import pair
from ..geometry.staircase import IDENTITY, Staircase, identity_pairs
from ..typed import IntArray
from .sections import Section
from .segment import is_identity


def pair_sections(
    start: Section, end: Section, rule: str = "arclength", keys: Sequence[Sequence[int]] = ()
) -> IntArray:
    """The slices' pairs from ``start`` to ``end`` (:func:`tubejoin.geometry.pairing.pair`).

    Equal rings under ``arclength`` (equal counts, equal fractions, no keys) pair one to one;
    that identity is taken directly.

    Raises
    ------
    SpecError
        Naming ``keys`` (or ``keys[k]``) when they are outside the rings or cannot lie on one
        staircase; any other error (a ring too coarse for its profile, which the spec's
        validation refuses first) is not the keys' and passes through as it is.
    """
    if (
        rule == "arclength"
        and not keys
        and start.count == end.count
        and ((start.circle and end.circle) or np.array_equal(start.fractions, end.fractions))
    ):
        return identity_pairs(start.count)
    profiles, vertices = (start.profile, end.profile), (start.vertices, end.vertices)
    try:
        return pair(
            rule,
            *profiles,
            *vertices,
            keys=np.asarray(keys, dtype=np.int64).reshape(-1, 2) if keys else None,
        )
    except ValueError as error:
        field, _, message = str(error).partition(": ")
        if not (keys and field.startswith("keys")):
            raise
        raise SpecError(field, message) from None


def rim_staircase(outer: Section, inner: Section) -> Staircase:
    """The staircase of a planar rim from an outer ring to the inner ring of its end: the
    ``distance`` pairing, the shortest rim edges (:data:`~tubejoin.geometry.staircase.IDENTITY`
    for two circles).

    ``arclength`` would do for convex profiles, but at a reflex corner of a ``points`` profile
    the inner ring's fractions run ahead of the outer ring's and its rim triangles crossed the
    inner sleeve (found by the self-intersection check); the shortest edges do not."""
    if outer.circle and inner.circle:
        return IDENTITY
    pairs = pair_sections(outer, inner, "distance")
    return IDENTITY if is_identity(pairs, outer.count, inner.count) else Staircase(pairs)
