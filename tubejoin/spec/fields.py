"""One validator per kind of spec field, shared by the YAML path and the value objects.

Each validator takes the value as given and the field's dotted path, returns the value in its
canonical form (floats, tuples, unit vectors) and raises :class:`~tubejoin.errors.SpecError`
naming the path otherwise. :mod:`.parse` applies them to plain data read from a file and the
value objects of :mod:`.model` to their own attributes in ``__post_init__``, so a spec built in
Python obeys the same rules, with the same messages, as one read from YAML.

A value object validates its fields under their short names (``radius``); whoever builds it
inside a larger spec wraps the construction in :func:`within` (``within("end")``), which
prefixes the path of any error (``end.radius: must be > 0, got -5``).

Adding a field: pick (or add) the validator of its kind here, call it in the value object's
``__post_init__``, name the key in the parser's key table; the JSON Schema lives in
:mod:`.schema`.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from typing import Any

from ..errors import SpecError

__all__ = [
    "KEY_HINTS",
    "NAME_PATTERN",
    "OFF",
    "as_float",
    "band",
    "choice",
    "fmt",
    "integer",
    "is_number",
    "join",
    "kind",
    "lookup",
    "mapping",
    "name",
    "number",
    "optional_integer",
    "optional_number",
    "optional_vector",
    "store",
    "unknown_key",
    "vector",
    "within",
]


def store(instance: object, **values: Any) -> None:
    """Set canonical values on a frozen dataclass from its ``__post_init__``."""
    for key, value in values.items():
        object.__setattr__(instance, key, value)


KEY_HINTS: dict[str, str] = {}
"""Advice for unknown keys a user is likely to try, by key. A hint is given only while its key
is unknown at that place, so a key that becomes a real field needs no change here."""


def fmt(value: Any) -> str:
    """A number as a user wrote it: ``10`` rather than ``10.0``; strings quoted."""
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return repr(value) if isinstance(value, str) else str(value)


def kind(value: Any) -> str:
    """What a value is, for messages: ``string 'yes'``, ``a mapping``, ``2 numbers``."""
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"boolean {value}"
    if isinstance(value, str):
        return f"string {value!r}"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, list | tuple):
        if value and all(is_number(item) for item in value):
            return f"{len(value)} number" + ("" if len(value) == 1 else "s")
        return f"a list of {len(value)} item" + ("" if len(value) == 1 else "s")
    return f"{type(value).__name__} {value!r}"


def is_number(value: Any) -> bool:
    """A real number (``int`` or ``float``, numpy scalars included), not a ``bool``."""
    if isinstance(value, bool):
        return False
    if isinstance(value, int | float):
        return True
    return (
        type(value).__module__ == "numpy" and hasattr(value, "dtype") and value.dtype.kind in "iuf"
    )


def join(path: str, key: str) -> str:
    """``path.key``, or ``key`` at the top."""
    return f"{path}.{key}" if path else key


@contextmanager
def within(path: str) -> Iterator[None]:
    """Prefix the field of any :class:`SpecError` raised inside with ``path``."""
    try:
        yield
    except SpecError as error:
        field = f"{path}{error.field}" if error.field.startswith("[") else join(path, error.field)
        raise SpecError(field, error.message, error.source) from None


def mapping(data: Any, path: str, allowed: Sequence[str]) -> Mapping[str, Any]:
    """``data`` when it is a mapping whose keys are all in ``allowed``.

    An unknown key is named with the closest allowed one (``did you mean 'segments'?``, by
    :func:`difflib.get_close_matches`) or the advice of :data:`KEY_HINTS`.
    """
    if not isinstance(data, Mapping):
        raise SpecError(path, f"{path or 'the spec'} must be a mapping, got {kind(data)}")
    for key in data:
        if not isinstance(key, str) or key not in allowed:
            raise SpecError(join(path, str(key)), unknown_key(key, allowed))
    return data


def unknown_key(key: Any, allowed: Sequence[str]) -> str:
    """The message for ``key`` not being one of ``allowed``."""
    expected = f"expected one of: {', '.join(allowed)}"
    if isinstance(key, str) and key in KEY_HINTS:
        return f"unknown key; {KEY_HINTS[key]}"
    close = difflib.get_close_matches(str(key), allowed, n=1, cutoff=0.7)
    if close:
        return f"unknown key; did you mean {close[0]!r}? ({expected})"
    return f"unknown key; {expected}"


def lookup(data: Mapping[str, Any], key: str, path: str, default: Any = ...) -> Any:
    """The value of ``key``, or ``default`` when it is absent or null; ``default=...`` makes
    the field required (a null is then passed on, for the validator to name)."""
    if key in data and (data[key] is not None or default is ...):
        return data[key]
    if default is ...:
        raise SpecError(path, "is required")
    return default


def number(
    value: Any,
    path: str,
    *,
    minimum: float | None = None,
    exclusive_minimum: float | None = None,
    maximum: float | None = None,
) -> float:
    """A finite float within the given bounds."""
    if not is_number(value):
        raise SpecError(path, f"must be a number, got {kind(value)}")
    value = as_float(value, path)
    if exclusive_minimum is not None and not value > exclusive_minimum:
        raise SpecError(path, f"must be > {fmt(exclusive_minimum)}, got {fmt(value)}")
    if minimum is not None and value < minimum:
        raise SpecError(path, f"must be >= {fmt(minimum)}, got {fmt(value)}")
    if maximum is not None and value > maximum:
        raise SpecError(path, f"must be <= {fmt(maximum)}, got {fmt(value)}")
    return value


def as_float(value: int | float, path: str) -> float:
    """``value`` as a finite float; an integer too large for a float is an error too."""
    try:
        number = float(value)
    except OverflowError:
        raise SpecError(
            path, f"is too large for a number, got an integer of {len(str(abs(value)))} digits"
        ) from None
    if not math.isfinite(number):
        raise SpecError(path, f"must be finite, got {number}")
    return number


def optional_number(value: Any, path: str, **bounds: float | None) -> float | None:
    """``None``, or a :func:`number`."""
    return None if value is None else number(value, path, **bounds)


def integer(value: Any, path: str, *, minimum: int) -> int:
    """An integer ``>= minimum``; a float is accepted when it is whole (``64.0``)."""
    if not is_number(value):
        raise SpecError(path, f"must be an integer, got {kind(value)}")
    if isinstance(value, float) and not (math.isfinite(value) and value.is_integer()):
        raise SpecError(path, f"must be an integer, got {value}")
    if value < minimum:
        raise SpecError(path, f"must be >= {minimum}, got {fmt(value)}")
    return int(value)


def optional_integer(value: Any, path: str, *, minimum: int) -> int | None:
    """``None``, or an :func:`integer`."""
    return None if value is None else integer(value, path, minimum=minimum)


def vector(value: Any, path: str, *, unit: bool = False) -> tuple[float, float, float]:
    """Three finite floats; with ``unit``, not all zero and normalised to length 1."""
    if isinstance(value, list | tuple):
        items = list(value)
    elif type(value).__module__ == "numpy" and getattr(value, "ndim", None) == 1:
        items = value.tolist()
    else:
        raise SpecError(path, f"must be a list of 3 numbers, got {kind(value)}")
    if len(items) != 3:
        raise SpecError(path, f"must be a list of 3 numbers, got {kind(items)}")
    for index, item in enumerate(items):
        number(item, f"{path}[{index}]")
    x, y, z = (float(item) for item in items)
    if not unit:
        return x, y, z
    length = math.hypot(x, y, z)
    if not math.isfinite(length):
        raise SpecError(path, f"is too long to normalise, got {items}")
    if length == 0.0:
        raise SpecError(path, f"must not be a zero-length vector, got {items}")
    if length == 1.0:
        return x, y, z
    return x / length, y / length, z / length


def optional_vector(value: Any, path: str, *, unit: bool = False) -> tuple[float, ...] | None:
    """``None``, or a :func:`vector`."""
    return None if value is None else vector(value, path, unit=unit)


OFF = "off"
"""The value that turns an optional check off (``volume_band: off``)."""


def band(value: Any, path: str) -> tuple[float, float] | str:
    """``[low, high]`` with ``0 <= low < high``, as a tuple, or ``"off"``."""
    if value == OFF:
        return OFF
    if not isinstance(value, list | tuple) or len(value) != 2:
        raise SpecError(path, f"must be [low, high] or {OFF}, got {kind(value)}")
    low = number(value[0], f"{path}[0]", minimum=0.0)
    high = number(value[1], f"{path}[1]")
    if not high > low:
        raise SpecError(path, f"must have low < high, got [{fmt(low)}, {fmt(high)}]")
    return low, high


def choice(value: Any, path: str, choices: Sequence[str]) -> str:
    """One of ``choices``."""
    if not isinstance(value, str) or value not in choices:
        hint = ""
        if isinstance(value, str):
            close = difflib.get_close_matches(value, choices, n=1, cutoff=0.7)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise SpecError(path, f"must be one of {', '.join(choices)}; got {kind(value)}{hint}")
    return value


NAME_PATTERN = re.compile(r"^(?!\.+$)[A-Za-z0-9._-]+$")
"""A joint name: ``[A-Za-z0-9._-]+`` and not only dots (so it names a file inside a folder)."""


def name(value: Any, path: str = "name") -> str:
    """A joint name matching :data:`NAME_PATTERN`."""
    if not isinstance(value, str):
        raise SpecError(path, f"must be a string (quote it), got {kind(value)}")
    if not NAME_PATTERN.match(value):
        raise SpecError(path, f"must match [A-Za-z0-9._-]+ and not be only dots, got {value!r}")
    return value
