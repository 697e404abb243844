"""How numbers read in tubejoin's messages and summaries (no imports, for the command line)."""

from __future__ import annotations

import math

SIGNIFICANT = 5
"""Significant digits of a quantity in a message: enough to compare two runs by eye."""


def counted(count: int, noun: str, plural: str | None = None) -> str:
    """``count`` and ``noun``, plural unless the count is one: ``counted(1, "loop") → "1 loop"``,
    ``counted(3, "body", "bodies") → "3 bodies"``; thousands separated."""
    return f"{count:,} {noun if count == 1 else plural or noun + 's'}"


def quantity(value: float, digits: int = SIGNIFICANT) -> str:
    """``value`` rounded to ``digits`` significant digits, with thousands separators and no
    exponent: ``2885620.4 → "2,885,600"``, ``18799.3 → "18,799"``, ``0.012345678 →
    "0.012346"``, ``-3.5 → "-3.5"``."""
    if not math.isfinite(value):
        return str(value)
    if value == 0:
        return "0"
    magnitude = math.floor(math.log10(abs(value)))
    decimals = digits - 1 - magnitude
    rounded = round(value, decimals)
    text = f"{rounded:,.{max(decimals, 0)}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return text
