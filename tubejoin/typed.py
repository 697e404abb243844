"""Shared array type aliases (shapes are given in each docstring)."""

from __future__ import annotations

from typing import TypeAlias

import numpy as np
from numpy.typing import NDArray

FloatArray: TypeAlias = NDArray[np.float64]
"""A float64 array; its shape is stated where it is used, e.g. ``(n, 3)``."""

IntArray: TypeAlias = NDArray[np.int64]
"""An int64 array, used for face indices ``(m, 3)``."""

BoolArray: TypeAlias = NDArray[np.bool_]
"""A boolean mask, e.g. ``(m,)`` faces."""
