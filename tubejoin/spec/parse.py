"""From plain data (parsed YAML) to validated spec values, with errors that name the field.

This module owns parsing: a joint (``start``/``end``: :class:`~.model.Spec`), a run (``path``,
``steps`` or ``bend``: :class:`~.run.RunSpec`) and a fitting (``parts``: :class:`~.run.PartsSpec`).
Each key table here names the keys its mapping may hold; the value objects of :mod:`.model` and
:mod:`.run` validate the values, and import nothing from this module.
"""

from __future__ import annotations

import os
import re
import unicodedata
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import SpecError
from ..limits import MAX_FILE_BYTES
from . import fields
from .model import DEFAULT_SAMPLES, DEFAULT_SEGMENTS, Bias, Spec, TubeEnd
from .reading import STDIN, STDIN_LABEL, read_yaml_documents
from .run import AnySpec, PartsSpec, Port, RunSpec
from .section import radius_or_diameter
from .steps import STEP_KINDS, Step, Straight

__all__ = [
    "RUN_FORMS",
    "default_name",
    "is_run_form",
    "load_spec",
    "parse_bias",
    "parse_run_form",
    "parse_spec",
]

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
    "pairing",
    "keys",
    "tolerance",
    "volume_band",
    "min_wall",
)
_END_KEYS = (
    "center",
    "direction",
    "radius",
    "diameter",
    "profile",
    "segments",
    "extend",
    "wall",
    "fit",
)


def load_spec(path: str | os.PathLike[str], *, max_bytes: int = MAX_FILE_BYTES) -> AnySpec:
    """Read and validate a single-joint spec file.

    The joint's ``name`` defaults to the file's stem, made a valid name (:func:`default_name`).
    ``path = "-"`` reads standard input; the name then defaults to ``joint``.

    Parameters
    ----------
    path : str or os.PathLike
        The spec file; ``"-"`` reads standard input.
    max_bytes : int
        Files larger than this are refused before they are parsed (default 1 MiB).

    Raises
    ------
    SpecError
        ``"<file>: <field>: <problem>"`` for anything wrong, e.g.
        ``elbow.yaml: end.radius: must be > 0, got -1``.
    """
    source = os.fspath(path)
    documents = read_yaml_documents(source, max_bytes=max_bytes)
    label = STDIN_LABEL if source == STDIN else source
    if not documents:
        raise SpecError("", "holds no YAML documents (it is empty, or only comments)", label)
    if len(documents) != 1:
        raise SpecError(
            "",
            f"holds {len(documents)} YAML documents; a spec holds exactly one "
            "(pick one with --joint NAME, or build them all with tubejoin batch)",
            label,
        )
    if isinstance(documents[0], Mapping) and "joints" in documents[0]:
        raise SpecError(
            "",
            "is a fittings file of several joints; pick one with --joint NAME, or build them "
            "all with tubejoin batch",
            label,
        )
    name = "joint" if source == STDIN else default_name(source)
    return parse_spec(documents[0], source=label, default_name=name)


def default_name(path: str | os.PathLike[str]) -> str:
    """A joint name from a file's stem, in ``[A-Za-z0-9._-]``.

    Accented letters lose their accents (Unicode NFKD, combining marks dropped: ``mön elbow`` →
    ``mon-elbow``, ``ﬁtting`` → ``fitting``); every run of other characters becomes one ``-``,
    and ``-`` at either end is dropped. A stem with nothing left (``弯头``) gives ``joint``.

    Parameters
    ----------
    path : str or os.PathLike
        The spec file (only its stem is used).
    """
    decomposed = unicodedata.normalize("NFKD", Path(path).stem)
    letters = "".join(c for c in decomposed if not unicodedata.combining(c))
    name = re.sub(r"[^A-Za-z0-9._-]+", "-", letters).strip("-")
    return name if fields.NAME_PATTERN.match(name) else "joint"


# --- validation -----------------------------------------------------------------------------


def parse_spec(
    data: Any, *, source: str | None = None, default_name: str | None = None
) -> AnySpec:
    """Validate a spec given as plain data (the parsed YAML mapping, or a ``dict`` built in
    Python): a joint (:class:`Spec`), a run (``path``, ``steps`` or ``bend``:
    :class:`~.run.RunSpec`) or a fitting (``parts``: :class:`~.run.PartsSpec`).

    Parameters
    ----------
    data : mapping
        The fields of the spec reference, e.g. ``{"start": {"center": [0, 0, 0], "direction":
        [0, 0, 1], "radius": 10}, "end": {...}}``.
    source : str, optional
        The file it came from, used in error messages.
    default_name : str, optional
        Used when ``data`` has no ``name``; without one the joint is named ``joint``.

    Raises
    ------
    SpecError
        ``"<source>: <field>: <problem>"``, e.g. ``end.radius: must be > 0, got -1``.
    """
    parser = parse_run_form if is_run_form(data) else _parse
    try:
        return parser(data, default_name or "joint", source)
    except SpecError as error:
        if source is not None and error.source is None:
            raise error.with_source(source) from None
        raise


def _parse(data: Any, default_name: str, source: str | None) -> Spec:
    top = fields.mapping(data, "", _TOP_KEYS)
    segments = fields.lookup(top, "segments", "segments", DEFAULT_SEGMENTS)
    start = _tube_end(top, "start")
    end = _tube_end(top, "end")
    return Spec(
        name=fields.lookup(top, "name", "name", default_name),
        units=fields.lookup(top, "units", "units", "mm"),
        start=start,
        end=end,
        segments=segments,
        samples=fields.lookup(top, "samples", "samples", DEFAULT_SAMPLES),
        seam=fields.lookup(top, "seam", "seam", None),
        twist=fields.lookup(top, "twist", "twist", 0.0),
        bias=parse_bias(top.get("bias")),
        wall=fields.lookup(top, "wall", "wall", None),
        source=source,
        pairing=fields.lookup(top, "pairing", "pairing", "arclength"),
        keys=fields.lookup(top, "keys", "keys", ()),
        tolerance=fields.lookup(top, "tolerance", "tolerance", None),
        fixed_segments=top.get("segments") is not None,
        fixed_samples=top.get("samples") is not None,
        volume_band=fields.lookup(top, "volume_band", "volume_band", None),
        min_wall=fields.lookup(top, "min_wall", "min_wall", None),
    )


def _tube_end(data: Mapping[str, Any], key: str) -> TubeEnd:
    end = fields.mapping(fields.lookup(data, key, key), key, _END_KEYS)
    profile = fields.lookup(end, "profile", "profile", None)
    if profile is not None:
        fields.mapping(profile, f"{key}.profile", _profile_keys(profile))
    with fields.within(key):
        return TubeEnd(
            center=fields.lookup(end, "center", "center"),
            direction=fields.lookup(end, "direction", "direction"),
            radius=radius_or_diameter(end, ""),
            extend=fields.lookup(end, "extend", "extend", 0.0),
            profile=profile,
            segments=fields.lookup(end, "segments", "segments", None),
            wall=fields.lookup(end, "wall", "wall", None),
            fit=fields.lookup(end, "fit", "fit", None),
        )


def _profile_keys(profile: Any) -> tuple[str, ...]:
    """The keys a profile mapping may hold: ``shape`` and, for a known shape, its parameters
    (with their ``diameter`` spellings)."""
    from ..geometry.profiles import SHAPES

    shape = profile.get("shape") if isinstance(profile, Mapping) else None
    entry = SHAPES.get(shape) if isinstance(shape, str) else None
    if entry is None:
        return ("shape",) if shape is None else (*profile,)
    aliases = (p.diameter for p in entry.parameters.values() if p.diameter)
    return ("shape", *entry.parameters, *aliases)


def parse_bias(data: Any) -> Bias:
    from ..geometry.bias import RULES

    if data is None:
        return Bias()
    if isinstance(data, str):
        data = {"kind": data}
    if not isinstance(data, Mapping):
        raise SpecError("bias", f"must be a mapping or a rule name, got {fields.kind(data)}")
    kind = data.get("kind", "linear")
    rule = RULES.get(kind) if isinstance(kind, str) else None
    if rule is not None:
        fields.mapping(data, "bias", ("kind", *rule.parameters))
    with fields.within("bias"):
        return Bias(kind, {key: value for key, value in data.items() if key != "kind"})


# --- runs and fittings ---------------------------------------------------------------------

RUN_FORMS = ("path", "steps", "bend", "parts")
"""Top-level keys that make a spec a run or a fitting rather than one joint."""

_SHARED_KEYS = ("name", "units", "segments", "samples", "seam", "bias", "wall", "tolerance")
_PATH_KEYS = (*_SHARED_KEYS, "path", "closed")
_STEPS_KEYS = (*_SHARED_KEYS, "start", "steps", "bend")
_PARTS_KEYS = (
    "name",
    "units",
    "parts",
    "segments",
    "samples",
    "bias",
    "wall",
    "tolerance",
    "min_wall",
    "blend",
)
_INHERITED = ("segments", "samples", "bias", "wall", "tolerance")
_PORT_KEYS = ("center", "tangent", "radius", "diameter", "profile", "bias", "samples", "tolerance")
_START_KEYS = ("center", "direction", "radius", "diameter")
_STEP_KEYS = {
    "bend": ("angle", "radius", "toward", "roll"),
    "reduce": ("length", "radius", "diameter", "profile"),
}
_STEP_OPTIONS = ("samples", "tolerance")
"""Keys a step may hold beside its kind (``{straight: 30, samples: 2}``)."""
_STEP_REQUIRED = {"bend": ("angle", "radius"), "reduce": ("length",)}


def is_run_form(data: Any) -> bool:
    """Whether plain spec data is a ``path``, ``steps``/``bend`` or ``parts`` spec."""
    return isinstance(data, Mapping) and any(key in data for key in RUN_FORMS)


def parse_run_form(
    data: Mapping[str, Any], default_name: str, source: str | None = None
) -> RunSpec | PartsSpec:
    """Validate a ``path``, ``steps``/``bend`` or ``parts`` spec given as plain data."""
    if "parts" in data:
        top = fields.mapping(data, "", _PARTS_KEYS)
        return PartsSpec(
            name=fields.lookup(top, "name", "name", default_name),
            units=fields.lookup(top, "units", "units", "mm"),
            parts=_parts(top),
            source=source,
            blend=fields.lookup(top, "blend", "blend", 0.0),
            part_blends=tuple(
                item.get("blend") if isinstance(item, Mapping) else None for item in top["parts"]
            ),
        )
    return _run(data, default_name, source)


def _run(data: Mapping[str, Any], default_name: str, source: str | None) -> RunSpec:
    is_path = "path" in data
    top = fields.mapping(data, "", _PATH_KEYS if is_path else _STEPS_KEYS)
    bias = parse_bias(top.get("bias"))
    common = dict(
        name=fields.lookup(top, "name", "name", default_name),
        units=fields.lookup(top, "units", "units", "mm"),
        segments=fields.lookup(top, "segments", "segments", DEFAULT_SEGMENTS),
        samples=fields.lookup(top, "samples", "samples", DEFAULT_SAMPLES),
        seam=fields.lookup(top, "seam", "seam", None),
        bias=bias,
        wall=fields.lookup(top, "wall", "wall", None),
        tolerance=fields.lookup(top, "tolerance", "tolerance", None),
        fixed_segments=top.get("segments") is not None,
        fixed_samples=top.get("samples") is not None,
        source=source,
    )
    if is_path:
        return RunSpec(
            ports=_ports(top["path"]),
            closed=fields.lookup(top, "closed", "closed", False),
            **common,
        )
    start = fields.mapping(fields.lookup(top, "start", "start"), "start", _START_KEYS)
    with fields.within("start"):
        start_end = TubeEnd(
            center=fields.lookup(start, "center", "center"),
            direction=fields.lookup(start, "direction", "direction"),
            radius=_required_radius(start),
        )
    if "steps" in top and "bend" in top:
        raise SpecError("bend", "is the short form of steps: give one, not both")
    if "bend" in top:
        try:
            return RunSpec(start=start_end, steps=(_step({"bend": top["bend"]}, ""),), **common)
        except SpecError as error:
            field_path = error.field.replace("steps[0].bend", "bend", 1)
            raise SpecError(field_path, error.message) from None
    items = fields.lookup(top, "steps", "steps")
    if not isinstance(items, list) or not items:
        raise SpecError("steps", f"must be a non-empty list of steps, got {fields.kind(items)}")
    steps = tuple(_step(item, f"steps[{index}]") for index, item in enumerate(items))
    return RunSpec(start=start_end, steps=steps, **common)


def _ports(items: Any) -> tuple[Port, ...]:
    if not isinstance(items, list):
        raise SpecError("path", f"must be a list of ports, got {fields.kind(items)}")
    ports = []
    for index, item in enumerate(items):
        here = f"path[{index}]"
        port = fields.mapping(item, here, _PORT_KEYS)
        with fields.within(here):
            bias = port.get("bias")
            ports.append(
                Port(
                    center=fields.lookup(port, "center", "center"),
                    radius=radius_or_diameter(port, ""),
                    profile=fields.lookup(port, "profile", "profile", None),
                    tangent=fields.lookup(port, "tangent", "tangent", None),
                    bias=None if bias is None else parse_bias(bias),
                    samples=fields.lookup(port, "samples", "samples", None),
                    tolerance=fields.lookup(port, "tolerance", "tolerance", None),
                )
            )
    return tuple(ports)


def _step(item: Any, here: str) -> Step:
    """One turtle step: a mapping with one of ``straight``, ``bend`` or ``reduce``, and
    optionally its own ``samples``."""
    kinds = tuple(STEP_KINDS)
    if not isinstance(item, Mapping):
        raise SpecError(
            here, f"must be a mapping with one of {', '.join(kinds)}, got {fields.kind(item)}"
        )
    fields.mapping(item, here, (*kinds, *_STEP_OPTIONS))
    given = [key for key in item if key in STEP_KINDS]
    if len(given) != 1:
        raise SpecError(here, f"must hold exactly one of {', '.join(kinds)}, got {len(given)}")
    (key,) = given
    value, where = item[key], fields.join(here, key)
    with fields.within(here):
        samples = fields.optional_integer(item.get("samples"), "samples", minimum=2)
        tolerance = fields.optional_number(
            item.get("tolerance"), "tolerance", exclusive_minimum=0.0
        )
    if key == "straight":
        return Straight(fields.number(value, where, exclusive_minimum=0.0), samples, tolerance)
    with fields.within(where):
        body = fields.mapping(value, "", _STEP_KEYS[key])
        for name in _STEP_REQUIRED[key]:
            fields.lookup(body, name, name)
        values = {name: body.get(name) for name in _STEP_KEYS[key] if name != "diameter"}
        if "diameter" in _STEP_KEYS[key]:
            values["radius"] = radius_or_diameter(body, "")
        return STEP_KINDS[key](**values, samples=samples, tolerance=tolerance)


def _required_radius(data: Mapping[str, Any]) -> float:
    """The ``radius`` (or ``diameter``) of a ring that can only be a circle."""
    radius = radius_or_diameter(data, "")
    if radius is None:
        raise SpecError("radius", "is required (or give diameter)")
    return radius


def _parts(top: Mapping[str, Any]) -> tuple[Spec | RunSpec, ...]:
    items = top["parts"]
    if not isinstance(items, list) or not items:
        raise SpecError(
            "parts", f"must be a non-empty list of runs and joints, got {fields.kind(items)}"
        )
    shared = {key: top[key] for key in _INHERITED if top.get(key) is not None}
    units = fields.lookup(top, "units", "units", "mm")
    parts: list[Spec | RunSpec] = []
    for index, item in enumerate(items):
        here = f"parts[{index}]"
        if not isinstance(item, Mapping):
            raise SpecError(here, f"must be a mapping (a run or a joint), got {fields.kind(item)}")
        for key in ("units", "parts"):
            if key in item:
                raise SpecError(f"{here}.{key}", f"is set once for the whole fitting ({key})")
        own = {key: value for key, value in item.items() if key != "blend"}
        merged = {**shared, **own, "units": units}
        if not is_run_form(merged) and top.get("min_wall") is not None:
            merged.setdefault("min_wall", top["min_wall"])  # a joint part's printability
        with fields.within(here):
            if is_run_form(merged):
                parts.append(_run(merged, f"part-{index + 1}", None))
            else:
                parts.append(_parse(merged, f"part-{index + 1}", None))
    return tuple(parts)
