"""From plain data (parsed YAML) to validated :class:`~tubejoin.spec.model.Spec` values, with
errors that name the field."""

from __future__ import annotations

import os
import re
import unicodedata
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import SpecError
from ..limits import MAX_FILE_BYTES
from . import fields
from .model import DEFAULT_SAMPLES, DEFAULT_SEGMENTS, Bias, Spec, TubeEnd, radius_or_diameter
from .reading import STDIN, STDIN_LABEL, read_yaml_documents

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
    "pairing",
    "keys",
    "tolerance",
    "volume_band",
)
_END_KEYS = ("center", "direction", "radius", "diameter", "profile", "segments", "extend", "wall")


def load_spec(path: str | os.PathLike[str], *, max_bytes: int = MAX_FILE_BYTES) -> AnySpec:
    """Read and validate a single-joint spec file.

    The joint's ``name`` defaults to the file's stem, made a valid name (:func:`default_name`).
    ``path = "-"`` reads standard input; the name then defaults to ``joint``.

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
    from .run import is_run_form, parse_run_form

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
        bias=_bias(top.get("bias")),
        wall=fields.lookup(top, "wall", "wall", None),
        source=source,
        pairing=fields.lookup(top, "pairing", "pairing", "arclength"),
        keys=fields.lookup(top, "keys", "keys", ()),
        tolerance=fields.lookup(top, "tolerance", "tolerance", None),
        fixed_segments=top.get("segments") is not None,
        fixed_samples=top.get("samples") is not None,
        volume_band=fields.lookup(top, "volume_band", "volume_band", None),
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


def _bias(data: Any) -> Bias:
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
