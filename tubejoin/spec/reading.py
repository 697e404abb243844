"""Reading YAML safely: the strict loader every spec file goes through.

Reading is strict on purpose. Scalars are resolved by the YAML 1.2 core schema rather than PyYAML's
YAML 1.1 default, so ``yes``/``no``/``on``/``off`` are strings (and so rejected where a number
belongs), ``1e-3`` is the number 0.001, ``010`` is ten and ``1:30`` is not ninety. Duplicate keys,
aliases, custom tags, deep nesting and oversized files are refused. Every error is a
:class:`~tubejoin.errors.SpecError` naming the file, the field and the value.
"""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Iterator
from typing import Any, ClassVar

import yaml

from ..errors import SpecError
from ..limits import MAX_DEPTH, MAX_FILE_BYTES

__all__ = [
    "STDIN",
    "STDIN_LABEL",
    "read_yaml_documents",
]

_BOOL = "tag:yaml.org,2002:bool"
_INT = "tag:yaml.org,2002:int"
_FLOAT = "tag:yaml.org,2002:float"
_NULL = "tag:yaml.org,2002:null"
_CORE_TAGS = frozenset(
    f"tag:yaml.org,2002:{name}" for name in ("null", "bool", "int", "float", "str", "map", "seq")
)
"""The YAML 1.2 core schema's tags; any other (``!!python/object``, ``!!timestamp``, ``!foo``)
is refused."""


STDIN = "-"
"""The path that means standard input."""

STDIN_LABEL = "<stdin>"
"""How standard input is named in error messages."""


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
        ``"-"`` (:data:`STDIN`) reads standard input, named ``<stdin>`` in errors.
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
        if source == STDIN:
            data = sys.stdin.buffer.read(max_bytes + 1)
            source = STDIN_LABEL
        else:
            size = os.path.getsize(source)
            if size > max_bytes:
                raise SpecError(
                    "", f"file is {size:,} bytes, more than the {max_bytes:,}-byte limit"
                )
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
