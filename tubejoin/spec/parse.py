"""From plain data (parsed YAML) to validated :class:`~tubejoin.spec.model.Spec` values, with
errors that name the field."""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import SpecError
from ..limits import MAX_FILE_BYTES
from .model import DEFAULT_SAMPLES, DEFAULT_SEGMENTS, NAME_PATTERN, UNITS, Bias, Spec, TubeEnd
from .reading import read_yaml_documents

if TYPE_CHECKING:
    from .run import AnySpec

_TOP_KEYS = (
    "name",
    "units",
    "start",
    "end",
    "segments",
    "samples",
    "seam",
    "twist",
    "bias",
    "wall",
)
_END_KEYS = ("center", "direction", "radius", "extend")


def load_spec(path: str | os.PathLike[str], *, max_bytes: int = MAX_FILE_BYTES) -> AnySpec:
    """Read and validate a single-joint spec file.

    The joint's ``name`` defaults to the file's stem (characters outside ``[A-Za-z0-9._-]``
    become ``-``).

    Raises
    ------
    SpecError
        ``"<file>: <field>: <problem>"`` for anything wrong, e.g.
        ``elbow.yaml: end.radius: must be > 0, got -1``.
    """
    source = os.fspath(path)
    documents = read_yaml_documents(source, max_bytes=max_bytes)
    if len(documents) != 1:
        raise SpecError(
            "",
            f"holds {len(documents)} YAML documents; a spec holds exactly one "
            "(build a file of several joints with tubejoin batch)",
            source,
        )
    if isinstance(documents[0], Mapping) and "joints" in documents[0]:
        raise SpecError(
            "", "is a fittings file of several joints; build it with tubejoin batch", source
        )
    return parse_spec(documents[0], source=source, default_name=default_name(source))


def default_name(path: str | os.PathLike[str]) -> str:
    """A joint name from a file's stem: characters outside ``[A-Za-z0-9._-]`` become ``-``."""
    return re.sub(r"[^A-Za-z0-9._-]", "-", Path(path).stem) or "joint"


# --- validation -----------------------------------------------------------------------------


def parse_spec(
    data: Any, *, source: str | None = None, default_name: str | None = None
) -> AnySpec:
    """Validate a spec given as plain data (the parsed YAML mapping): a joint (:class:`Spec`),
    a run (``path``, ``steps`` or ``bend``: :class:`~.run.RunSpec`) or a fitting (``parts``:
    :class:`~.run.PartsSpec`).

    Parameters
    ----------
    data : mapping
    source : str, optional
        The file it came from, used in error messages.
    default_name : str, optional
        Used when ``data`` has no ``name``.

    Raises
    ------
    SpecError
    """
    from .run import is_run_form, parse_run_form

    try:
        parsed = (
            parse_run_form(data, default_name) if is_run_form(data) else _parse(data, default_name)
        )
        return replace(parsed, source=source)
    except SpecError as error:
        if source is not None and error.source is None:
            raise error.with_source(source) from None
        raise


def _parse(data: Any, default_name: str | None) -> Spec:
    from ..geometry.bias import RULES

    top = _mapping(data, "", _TOP_KEYS)
    name = _name(top, default_name)
    units = _choice(top, "units", "units", UNITS, default="mm")
    start = _tube_end(top, "start")
    end = _tube_end(top, "end")
    segments = _integer(top, "segments", "segments", minimum=3, default=DEFAULT_SEGMENTS)
    samples = _integer(top, "samples", "samples", minimum=2, default=DEFAULT_SAMPLES)
    seam = _vector(top, "seam", "seam", default=None, unit=True)
    twist = _number(top, "twist", "twist", default=0.0)
    bias = _bias(top.get("bias"), RULES)
    wall = _number(top, "wall", "wall", default=None, exclusive_minimum=0.0)

    if seam is not None:
        along = sum(a * b for a, b in zip(seam, start.direction, strict=True))
        if 1.0 - abs(along) < 1e-9:
            raise SpecError("seam", f"must not be parallel to start.direction, got {list(seam)}")
    if wall is not None and wall >= min(start.radius, end.radius):
        raise SpecError(
            "wall",
            f"must be smaller than both radii ({_fmt(start.radius)}, {_fmt(end.radius)}), "
            f"got {_fmt(wall)}",
        )
    gap = math.dist(start.center, end.center)
    if gap <= 1e-9 * max(start.radius, end.radius):
        raise SpecError("end.center", f"coincides with start.center {list(start.center)}")
    return Spec(
        name=name,
        units=units,
        start=start,
        end=end,
        segments=segments,
        samples=samples,
        seam=seam,
        twist=twist,
        bias=bias,
        wall=wall,
    )


def _fmt(value: Any) -> str:
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return repr(value) if isinstance(value, str) else str(value)


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _mapping(data: Any, path: str, allowed: tuple[str, ...]) -> Mapping[str, Any]:
    if not isinstance(data, Mapping):
        what = path or "the spec"
        raise SpecError(path, f"{what} must be a mapping, got {_kind(data)}")
    for key in data:
        if not isinstance(key, str) or key not in allowed:
            raise SpecError(
                _join(path, str(key)), f"unknown key; expected one of: {', '.join(allowed)}"
            )
    return data


def _kind(value: Any) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"boolean {value}"
    if isinstance(value, str):
        return f"string {value!r}"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return f"{type(value).__name__} {value!r}"


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _number(
    data: Mapping[str, Any],
    key: str,
    path: str,
    *,
    default: Any = ...,
    minimum: float | None = None,
    exclusive_minimum: float | None = None,
    maximum: float | None = None,
) -> Any:
    given, value = _lookup(data, key, path, default)
    if not given:
        return value
    if not _is_number(value):
        raise SpecError(path, f"must be a number, got {_kind(value)}")
    value = float(value)
    if not math.isfinite(value):
        raise SpecError(path, f"must be finite, got {value}")
    if exclusive_minimum is not None and not value > exclusive_minimum:
        raise SpecError(path, f"must be > {_fmt(exclusive_minimum)}, got {_fmt(value)}")
    if minimum is not None and value < minimum:
        raise SpecError(path, f"must be >= {_fmt(minimum)}, got {_fmt(value)}")
    if maximum is not None and value > maximum:
        raise SpecError(path, f"must be <= {_fmt(maximum)}, got {_fmt(value)}")
    return value


def _lookup(data: Mapping[str, Any], key: str, path: str, default: Any) -> tuple[bool, Any]:
    """``(True, value)`` for a given value, ``(False, default)`` for an absent one (or a null
    one where there is a default); ``default=...`` makes the field required."""
    if key in data and (data[key] is not None or default is ...):
        return True, data[key]
    if default is ...:
        raise SpecError(path, "is required")
    return False, default


def _integer(data: Mapping[str, Any], key: str, path: str, *, minimum: int, default: int) -> int:
    given, value = _lookup(data, key, path, default)
    if not given:
        return int(value)
    if not _is_number(value):
        raise SpecError(path, f"must be an integer, got {_kind(value)}")
    if isinstance(value, float) and not (math.isfinite(value) and value.is_integer()):
        raise SpecError(path, f"must be an integer, got {value}")
    if value < minimum:
        raise SpecError(path, f"must be >= {minimum}, got {_fmt(value)}")
    return int(value)


def _vector(
    data: Mapping[str, Any], key: str, path: str, *, default: Any = ..., unit: bool = False
) -> Any:
    given, value = _lookup(data, key, path, default)
    if not given:
        return value
    if not isinstance(value, list) or len(value) != 3:
        raise SpecError(path, f"must be a list of 3 numbers, got {_kind(value)}")
    for index, item in enumerate(value):
        if not _is_number(item):
            raise SpecError(f"{path}[{index}]", f"must be a number, got {_kind(item)}")
        if not math.isfinite(float(item)):
            raise SpecError(f"{path}[{index}]", f"must be finite, got {float(item)}")
    vector = tuple(float(item) for item in value)
    if unit:
        length = math.hypot(*vector)
        if not math.isfinite(length):
            raise SpecError(path, f"is too long to normalise, got {list(value)}")
        if length == 0.0:
            raise SpecError(path, f"must not be a zero-length vector, got {list(value)}")
        vector = tuple(c / length for c in vector)
    return vector


def _choice(
    data: Mapping[str, Any], key: str, path: str, choices: tuple[str, ...], *, default: str
) -> str:
    given, value = _lookup(data, key, path, default)
    if not given:
        return str(value)
    if not isinstance(value, str) or value not in choices:
        raise SpecError(path, f"must be one of {', '.join(choices)}; got {_kind(value)}")
    return value


def _name(data: Mapping[str, Any], default: str | None) -> str:
    if data.get("name") is None:
        if default is None:
            raise SpecError("name", "is required here (no file name to default to)")
        return default
    value = data["name"]
    if not isinstance(value, str):
        raise SpecError("name", f"must be a string (quote it), got {_kind(value)}")
    if not NAME_PATTERN.match(value):
        raise SpecError("name", f"must match [A-Za-z0-9._-]+ and not be only dots, got {value!r}")
    return value


def _tube_end(data: Mapping[str, Any], key: str) -> TubeEnd:
    if key not in data:
        raise SpecError(key, "is required")
    end = _mapping(data[key], key, _END_KEYS)
    return TubeEnd(
        center=_vector(end, "center", f"{key}.center"),
        direction=_vector(end, "direction", f"{key}.direction", unit=True),
        radius=_number(end, "radius", f"{key}.radius", exclusive_minimum=0.0),
        extend=_number(end, "extend", f"{key}.extend", default=0.0, minimum=0.0),
    )


def _bias(data: Any, rules: Mapping[str, Any]) -> Bias:
    if data is None:
        return Bias()
    if isinstance(data, str):
        data = {"kind": data}
    if not isinstance(data, Mapping):
        raise SpecError("bias", f"must be a mapping or a rule name, got {_kind(data)}")
    kind = data.get("kind", "linear")
    if not isinstance(kind, str) or kind not in rules:
        raise SpecError(
            "bias.kind", f"unknown bias rule {_fmt(kind)}; expected one of: {', '.join(rules)}"
        )
    rule = rules[kind]
    _mapping(data, "bias", ("kind", *rule.parameters))
    params: dict[str, float] = {}
    for name, parameter in rule.parameters.items():
        value = _number(
            data,
            name,
            f"bias.{name}",
            default=... if parameter.required else None,
            minimum=parameter.minimum,
            exclusive_minimum=parameter.exclusive_minimum,
            maximum=parameter.maximum,
        )
        if value is not None:
            params[name] = value
    return Bias(kind=kind, params=params)
