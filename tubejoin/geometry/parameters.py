"""One parameter of a registry entry — a bias rule (:data:`~.bias.RULES`) or a profile shape
(:data:`~.profiles.SHAPES`) — described once for the validators, the JSON Schema and the docs.

The module imports nothing, so the spec reader and the schema can use the tables' metadata
without numpy.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

__all__ = ["Parameter"]


@dataclass(frozen=True)
class Parameter:
    """One parameter: what it means, its kind, whether it must be given, its default and bounds.

    Attributes
    ----------
    description : str
    kind : {"number", "integer", "points"}
        ``"points"`` is a list of ``[u, v]`` pairs.
    required : bool
        Whether it must be given. ``default`` of ``None`` with ``required=False`` means the
        entry derives it (see the rule or shape).
    default : float or None
    minimum, exclusive_minimum, maximum : float or None
        Bounds of a number.
    diameter : str or None
        An alternative spelling giving twice the value (``radius`` ↔ ``diameter``); giving both
        is an error for the spec reader to report.
    """

    description: str
    kind: Literal["number", "integer", "points"] = "number"
    required: bool = False
    default: float | None = None
    minimum: float | None = None
    exclusive_minimum: float | None = None
    maximum: float | None = None
    diameter: str | None = None
