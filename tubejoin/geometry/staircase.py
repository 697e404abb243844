r"""The staircase between two rows of vertices, as a value.

A strip between a lower row of :math:`n_0` vertices and an upper row of :math:`n_1` is lofted
along a cyclic staircase of pairs :math:`(i_k, j_k)`, :math:`k = 0 \dots K - 1`
(:mod:`~.pairing` finds them). Most strips of a tube join two rows of one size by the identity
:math:`(k, k)`; :data:`IDENTITY` stands for it whatever the size, so the staircase of a strip is
known without its row sizes and costs nothing to store.

A :class:`Staircase` is immutable and compares and hashes by its pairs, so the shapes that hold
one (:class:`tubejoin.mesh.loft.TubeShape`, the rims of a hollow tube) key the face and
structure caches by content.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..typed import IntArray

__all__ = ["IDENTITY", "Staircase", "identity_pairs"]


def identity_pairs(count: int) -> IntArray:
    """The staircase ``(k, k)`` of two rows of ``count`` vertices: ``(count, 2)`` int."""
    k = np.arange(count, dtype=np.int64)
    return np.stack([k, k], axis=1)


class Staircase:
    """A cyclic staircase of pairs, or the identity (see the module docstring).

    Parameters
    ----------
    pairs : (K, 2) int, optional
        The pairs from ``(0, 0)``, copied; ``None`` is the identity. Given pairs are kept as
        they are, even when they happen to be ``(k, k)``.
    """

    __slots__ = ("_key", "_pairs")

    _pairs: IntArray | None
    _key: bytes

    def __init__(self, pairs: ArrayLike | None = None) -> None:
        if pairs is None:
            object.__setattr__(self, "_pairs", None)
            object.__setattr__(self, "_key", b"")
            return
        array = np.array(pairs, dtype=np.int64).reshape(-1, 2)
        array.flags.writeable = False
        object.__setattr__(self, "_pairs", array)
        object.__setattr__(self, "_key", array.tobytes())

    @classmethod
    def of(cls, value: Staircase | ArrayLike | None) -> Staircase:
        """``value`` itself when it is a staircase, else ``Staircase(value)``."""
        if isinstance(value, Staircase):
            return value
        return IDENTITY if value is None else cls(value)

    @property
    def is_identity(self) -> bool:
        """Whether this is :data:`IDENTITY` (given as such, not as explicit pairs)."""
        return self._pairs is None

    def pairs(self, size: int) -> IntArray:
        """The ``(K, 2)`` int pairs, read-only; the identity's for rows of ``size`` vertices."""
        if self._pairs is None:
            return identity_pairs(size)
        return self._pairs

    def __reduce__(self) -> tuple[type[Staircase], tuple[IntArray | None]]:
        return Staircase, (self._pairs,)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Staircase is immutable (cannot set {name!r})")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Staircase):
            return NotImplemented
        return self._key == other._key

    def __hash__(self) -> int:
        return hash(self._key)

    def __repr__(self) -> str:
        if self._pairs is None:
            return "Staircase()"
        return f"Staircase(<{len(self._pairs)} pairs>)"


IDENTITY = Staircase()
"""The identity staircase ``(k, k)`` of two rows of equal size."""
