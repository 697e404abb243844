r"""Broad phase: every pair of overlapping axis-aligned boxes, for any set of boxes.

A bounding-volume hierarchy over the boxes sorted by the Morton code of their centres (a *linear*
BVH: node :math:`j` of level :math:`L` holds the sorted boxes
:math:`[j\,2^L, (j + 1)\,2^L)`, its box the union of its two children's). The tree is traversed
level by level in numpy, all node pairs of a level at once: a pair of nodes whose boxes overlap
is replaced by the pairs of their children that overlap (a node paired with itself by its three
child pairs), down to buckets of :data:`BUCKET` boxes, whose box pairs are tested directly.
Long, slender boxes (a cylinder's wall triangles, a cap's fan) only make their nodes' boxes
larger; nothing is refused and no grid is sized. Pending node pairs are kept on a stack in pieces
of at most ``chunk`` pairs, and overlapping box pairs are handed out in pieces of about
``chunk``, so memory stays bounded by ``chunk`` times the tree's depth, whatever the overlap.

Boxes that touch overlap (``lower <= upper`` on every axis): the self-intersection test counts
touching as intersecting. The tree keeps its boxes as float32 rounded outward (half the memory
traffic of the gathers, which dominate); that can only add pairs, never lose one.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from ..typed import BoolArray, FloatArray, IntArray

CHUNK_PAIRS = 1 << 20
"""Box pairs handed out (and node pairs expanded) at a time: about a million."""

BUCKET = 2
"""Boxes per leaf of the tree (a power of two; 2 measured fastest, 4 and 1 about 1.3× and
1.1× slower)."""

MORTON_BITS = 21
"""Bits per axis of the Morton code of box centres."""

_MASKS = (
    (32, 0x1F00000000FFFF),
    (16, 0x1F0000FF0000FF),
    (8, 0x100F00F00F00F00F),
    (4, 0x10C30C30C30C30C3),
    (2, 0x1249249249249249),
)


def morton_codes(points: FloatArray) -> np.ndarray:
    """Morton (Z-order) codes of points quantised to :data:`MORTON_BITS` per axis.

    Parameters
    ----------
    points : (m, 3) float

    Returns
    -------
    (m,) uint64
    """
    low = points.min(axis=0)
    span = points.max(axis=0) - low
    scale = (2**MORTON_BITS - 1) / np.where(span > 0, span, 1.0)
    cells = np.clip((points - low) * scale, 0, 2**MORTON_BITS - 1).astype(np.uint64)
    code = np.zeros(len(points), dtype=np.uint64)
    for axis in range(3):
        x = cells[:, axis]
        for shift, mask in _MASKS:
            x = (x | (x << np.uint64(shift))) & np.uint64(mask)
        code |= x << np.uint64(axis)
    return code


def box_pairs(
    lower: FloatArray,
    upper: FloatArray,
    *,
    active: BoolArray | None = None,
    chunk: int = CHUNK_PAIRS,
) -> Iterator[IntArray]:
    """Every pair of overlapping boxes, in pieces.

    Parameters
    ----------
    lower, upper : (m, 3) float
        Box corners.
    active : (m,) bool, optional
        When given, only pairs with at least one active box are returned.
    chunk : int
        About how many pairs each piece holds (and the most node pairs expanded at once).

    Yields
    ------
    (k, 2) int
        Box indices ``i < j``; every overlapping pair exactly once over all pieces.
    """
    count = len(lower)
    if count < 2:
        return
    order = np.argsort(morton_codes((lower + upper) * 0.5), kind="stable")
    boxes_lower, boxes_upper = _outward(lower[order], upper[order])
    boxes_active = np.ones(count, dtype=bool) if active is None else active[order]
    # leaves: buckets of BUCKET sorted boxes; level 0 of the tree is the buckets
    tree = [_reduce(boxes_lower, boxes_upper, boxes_active, BUCKET)]
    boxes = (
        [np.ascontiguousarray(boxes_lower[:, axis]) for axis in range(3)],
        [np.ascontiguousarray(boxes_upper[:, axis]) for axis in range(3)],
        boxes_active,
    )
    while len(tree[-1][2]) > 1:
        tree.append(_reduce(*tree[-1], 2))
    if not tree[-1][2][0]:
        return
    stack = [(len(tree) - 1, np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64))]
    found: list[IntArray] = []
    held = 0
    while stack:
        level, first, second = stack.pop()
        if level == 0:
            pairs = _bucket_pairs(first, second, *boxes)
            if len(pairs):
                found.append(order[pairs])
                held += len(pairs)
            if held >= chunk:
                yield _ordered(found)
                found, held = [], 0
            continue
        first, second = _children(first, second, *tree[level - 1])
        for start in range(0, len(first), chunk):
            stack.append((level - 1, first[start : start + chunk], second[start : start + chunk]))
    if found:
        yield _ordered(found)


def _outward(lower: FloatArray, upper: FloatArray) -> tuple[np.ndarray, np.ndarray]:
    """float32 boxes containing the float64 ones."""
    low, high = lower.astype(np.float32), upper.astype(np.float32)
    down, up = low > lower, high < upper
    low[down] = np.nextafter(low[down], np.float32(-np.inf))
    high[up] = np.nextafter(high[up], np.float32(np.inf))
    return low, high


Level = tuple[list[np.ndarray], list[np.ndarray], BoolArray]
"""One level of the tree: per-axis lower and upper coordinates of its nodes, and their flags."""


def _reduce(lower: np.ndarray, upper: np.ndarray, active: BoolArray, size: int) -> Level:
    """Boxes (and flags) of consecutive groups of ``size``: the next level of the tree."""
    if isinstance(lower, list):
        lower, upper = np.stack(lower, axis=1), np.stack(upper, axis=1)
    starts = np.arange(0, len(lower), size)
    low = np.minimum.reduceat(lower, starts, axis=0)
    high = np.maximum.reduceat(upper, starts, axis=0)
    return (
        [np.ascontiguousarray(low[:, axis]) for axis in range(3)],
        [np.ascontiguousarray(high[:, axis]) for axis in range(3)],
        np.logical_or.reduceat(active, starts),
    )


_CHILD_FIRST = np.array([0, 0, 1, 1])
_CHILD_SECOND = np.array([0, 1, 0, 1])


def _children(
    first: IntArray, second: IntArray, lower: list, upper: list, active: BoolArray
) -> tuple[IntArray, IntArray]:
    """The overlapping child pairs of node pairs ``first <= second`` (indices one level down)."""
    a = (2 * first[:, None] + _CHILD_FIRST).ravel()
    b = (2 * second[:, None] + _CHILD_SECOND).ravel()
    count = len(active)
    keep = (a < count) & (b < count) & (a <= b)
    a, b = a[keep], b[keep]
    keep = _overlap(lower, upper, a, b) & (active[a] | active[b])
    return a[keep], b[keep]


def _overlap(lower: list, upper: list, a: IntArray, b: IntArray) -> BoolArray:
    keep = np.ones(len(a), dtype=bool)
    for low, high in zip(lower, upper, strict=False):
        keep &= np.take(low, a) <= np.take(high, b)
        keep &= np.take(low, b) <= np.take(high, a)
    return keep


_PAIR_I, _PAIR_J = (
    x.ravel() for x in np.meshgrid(np.arange(BUCKET), np.arange(BUCKET), indexing="ij")
)


def _bucket_pairs(
    first: IntArray, second: IntArray, lower: list, upper: list, active: BoolArray
) -> IntArray:
    """Overlapping box pairs (sorted positions ``i < j``) between buckets ``first <= second``."""
    a = (BUCKET * first[:, None] + _PAIR_I).ravel()
    b = (BUCKET * second[:, None] + _PAIR_J).ravel()
    keep = (b < len(active)) & (a < b)
    a, b = a[keep], b[keep]
    keep = _overlap(lower, upper, a, b) & (active[a] | active[b])
    return np.stack([a[keep], b[keep]], axis=1)


def _ordered(found: list[IntArray]) -> IntArray:
    pairs = np.concatenate(found)
    pairs.sort(axis=1)
    return pairs
