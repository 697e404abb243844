"""The joint spec: reading YAML safely, validating every field, and the :class:`Spec` value.

Reading is strict on purpose. Scalars are resolved by the YAML 1.2 core schema rather than PyYAML's
YAML 1.1 default, so ``yes``/``no``/``on``/``off`` are strings (and so rejected where a number
belongs), ``1e-3`` is the number 0.001, ``010`` is ten and ``1:30`` is not ninety. Duplicate keys,
aliases, custom tags, deep nesting and oversized files are refused. Every error is a
:class:`~tubejoin.errors.SpecError` naming the file, the field and the value.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, ClassVar

import yaml

from .errors import SpecError
from .limits import MAX_DEPTH, MAX_FILE_BYTES

UNITS = ("mm", "cm", "m", "in")
"""Accepted ``units``; recorded in glTF metadata and used in summaries."""

DEFAULT_SEGMENTS = 64
DEFAULT_SAMPLES = 32

NAME_PATTERN = re.compile(r"^(?!\.+$)[A-Za-z0-9._-]+$")
"""A joint name: ``[A-Za-z0-9._-]+`` and not only dots (so it names a file inside a folder)."""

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


@dataclass(frozen=True)
class TubeEnd:
    """One tube end ring.

    ``direction`` is unit and points *out of its own tube toward the joint*.
    """

    center: tuple[float, float, float]
    direction: tuple[float, float, float]
    radius: float
    extend: float = 0.0


@dataclass(frozen=True)
class Bias:
    """A bias rule and the parameters the spec gave it (defaults are resolved at build time)."""

    kind: str = "linear"
    params: Mapping[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class Spec:
    """A validated joint spec. Build it with :func:`tubejoin.build`."""

    name: str
    start: TubeEnd
    end: TubeEnd
    units: str = "mm"
    segments: int = DEFAULT_SEGMENTS
    samples: int = DEFAULT_SAMPLES
    seam: tuple[float, float, float] | None = None
    twist: float = 0.0
    bias: Bias = field(default_factory=Bias)
    wall: float | None = None
    source: str | None = None

    @property
    def hollow(self) -> bool:
        """Whether the joint has a wall (genus 1) rather than being solid (genus 0)."""
        return self.wall is not None

    @property
    def vertex_count(self) -> int:
        """Vertices the mesh will have, known before anything is allocated."""
        rows = self.samples + (self.start.extend > 0) + (self.end.extend > 0)
        surfaces = 2 if self.hollow else 1
        return surfaces * rows * self.segments + (0 if self.hollow else 2)


# --- YAML reading ---------------------------------------------------------------------------

_BOOL = "tag:yaml.org,2002:bool"
_INT = "tag:yaml.org,2002:int"
_FLOAT = "tag:yaml.org,2002:float"
_NULL = "tag:yaml.org,2002:null"
_CORE_TAGS = frozenset(
    f"tag:yaml.org,2002:{name}" for name in ("null", "bool", "int", "float", "str", "map", "seq")
)
"""The YAML 1.2 core schema's tags; any other (``!!python/object``, ``!!timestamp``, ``!foo``)
is refused."""


class _SpecConstructor(yaml.constructor.SafeConstructor):
    """SafeConstructor refusing duplicate and non-scalar keys, with YAML 1.2 integers."""

    def construct_mapping(self, node: Any, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if isinstance(key, list | dict):
                raise SpecError("", f"line {key_node.start_mark.line + 1}: keys must be scalars")
            if key in seen:
                raise SpecError("", f"line {key_node.start_mark.line + 1}: duplicate key {key!r}")
            seen.add(key)
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node: Any) -> int:
        text = str(self.construct_scalar(node))
        sign, digits = (-1, text[1:]) if text[0] == "-" else (1, text.lstrip("+"))
        if digits[:2] == "0o":
            return sign * int(digits[2:], 8)
        if digits[:2] == "0x":
            return sign * int(digits[2:], 16)
        return sign * int(digits, 10)


_SpecConstructor.add_constructor(_INT, _SpecConstructor.construct_yaml_int)


class _SpecResolver(yaml.resolver.Resolver):
    """YAML 1.2 core schema scalars.

    Of PyYAML's implicit resolvers only ``null`` is kept; bool, int and float are replaced by the
    core schema's below, and timestamps, ``<<`` merge keys and ``=`` values are plain strings.
    """

    yaml_implicit_resolvers: ClassVar[dict[Any, Any]] = {
        first: [(tag, rx) for tag, rx in resolvers if tag == _NULL]
        for first, resolvers in yaml.resolver.Resolver.yaml_implicit_resolvers.items()
    }


_SpecResolver.add_implicit_resolver(
    _BOOL, re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF")
)
_SpecResolver.add_implicit_resolver(
    _INT, re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$"), list("-+0123456789")
)
_SpecResolver.add_implicit_resolver(
    _FLOAT,
    re.compile(
        r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
        r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"
    ),
    list("-+.0123456789"),
)

if getattr(yaml, "__with_libyaml__", False):

    class _SpecLoader(yaml.cyaml.CParser, _SpecConstructor, _SpecResolver):  # type: ignore[misc]
        """The strict loader on libyaml's parser (eight times faster than PyYAML's own)."""

        def __init__(self, stream: Any) -> None:
            yaml.cyaml.CParser.__init__(self, stream)
            _SpecConstructor.__init__(self)
            _SpecResolver.__init__(self)

else:  # pragma: no cover - PyYAML built without libyaml

    class _SpecLoader(  # type: ignore[no-redef]
        yaml.reader.Reader,
        yaml.scanner.Scanner,
        yaml.parser.Parser,
        yaml.composer.Composer,
        _SpecConstructor,
        _SpecResolver,
    ):
        """The strict loader on PyYAML's pure-Python parser."""

        def __init__(self, stream: Any) -> None:
            yaml.reader.Reader.__init__(self, stream)
            yaml.scanner.Scanner.__init__(self)
            yaml.parser.Parser.__init__(self)
            yaml.composer.Composer.__init__(self)
            _SpecConstructor.__init__(self)
            _SpecResolver.__init__(self)


def _refuse_unsafe_events(text: str) -> None:
    """Refuse aliases, tags outside the core schema and deep nesting, before composing.

    Walking the parser's events (no document is built yet) keeps an alias bomb from expanding
    and deep nesting from recursing.

    Raises
    ------
    SpecError
    """
    depth = 0
    for event in yaml.parse(text, Loader=_SpecLoader):
        line = event.start_mark.line + 1
        if isinstance(event, yaml.AliasEvent):
            raise SpecError(
                "",
                f"line {line}: YAML aliases (*{event.anchor}) are not accepted; use a fittings "
                "file's 'defaults:' to share values",
            )
        tag = getattr(event, "tag", None)
        if tag not in (None, "!") and tag not in _CORE_TAGS:
            raise SpecError(
                "",
                f"line {line}: YAML tag {tag!r} is not accepted "
                "(only plain mappings, lists, strings, numbers, booleans and null)",
            )
        if isinstance(event, yaml.CollectionStartEvent):
            depth += 1
            if depth > MAX_DEPTH:
                raise SpecError("", f"line {line}: nested deeper than {MAX_DEPTH} levels")
        elif isinstance(event, yaml.CollectionEndEvent):
            depth -= 1


def read_yaml_documents(
    path: str | os.PathLike[str], *, max_bytes: int = MAX_FILE_BYTES
) -> list[Any]:
    """Read every YAML document of a file with the strict spec loader.

    Parameters
    ----------
    path : path-like
    max_bytes : int
        Files larger than this are refused before they are parsed.

    Returns
    -------
    list
        One Python object per document (``---`` separates documents).

    Raises
    ------
    SpecError
        Naming the file, for an unreadable, oversized or malformed file.
    """
    source = os.fspath(path)
    try:
        size = os.path.getsize(source)
        if size > max_bytes:
            raise SpecError("", f"file is {size:,} bytes, more than the {max_bytes:,}-byte limit")
        with open(source, "rb") as stream:
            data = stream.read(max_bytes + 1)
        if len(data) > max_bytes:
            raise SpecError("", f"file is more than the {max_bytes:,}-byte limit")
        text = data.decode("utf-8")
        return [doc for doc in _load_all(text) if doc is not None]
    except SpecError as error:
        raise error.with_source(source) from None
    except OSError as error:
        raise SpecError("", f"cannot read: {error.strerror or error}", source) from None
    except UnicodeDecodeError:
        raise SpecError("", "is not UTF-8 text", source) from None


def _load_all(text: str) -> Iterator[Any]:
    try:
        _refuse_unsafe_events(text)
        yield from yaml.load_all(text, Loader=_SpecLoader)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        where = f"line {mark.line + 1}: " if mark else ""
        problem = error.problem or error.context or "malformed YAML"
        if error.context and error.context_mark and error.problem:
            problem += f" ({error.context} started on line {error.context_mark.line + 1})"
        raise SpecError("", f"{where}{problem}") from None
    except yaml.YAMLError as error:
        raise SpecError("", f"malformed YAML: {error}") from None
    except RecursionError:
        raise SpecError("", "nested too deeply") from None
    except SpecError:
        raise
    except (ValueError, TypeError, KeyError, IndexError, AttributeError, OverflowError) as error:
        # a constructor given a value its tag cannot hold, e.g. ``!!int abc``
        raise SpecError("", f"malformed value: {type(error).__name__}: {error}") from None


def load_spec(path: str | os.PathLike[str], *, max_bytes: int = MAX_FILE_BYTES) -> Spec:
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


def parse_spec(data: Any, *, source: str | None = None, default_name: str | None = None) -> Spec:
    """Validate a spec given as plain data (the parsed YAML mapping).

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
    try:
        return replace(_parse(data, default_name), source=source)
    except SpecError as error:
        if source is not None and error.source is None:
            raise error.with_source(source) from None
        raise


def _parse(data: Any, default_name: str | None) -> Spec:
    from .bias import RULES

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
