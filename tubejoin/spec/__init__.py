"""What the user asked for: strict YAML reading, validation, and the spec's value objects.

``reading`` (YAML → plain data, hardened) → ``parse`` (plain data → validated values, errors naming
the field) → ``model`` and ``run`` (the frozen value objects of joints, and of runs and fittings,
which validate themselves with the one-per-kind validators of ``fields``). ``schema`` is the JSON
Schema built from the same tables; ``starter`` the commented starter spec.
"""

from .fields import NAME_PATTERN
from .model import (
    DEFAULT_SAMPLES,
    DEFAULT_SEGMENTS,
    DEFAULT_VOLUME_BAND,
    PAIRINGS,
    UNITS,
    Bias,
    Profile,
    Spec,
    TubeEnd,
)
from .parse import default_name, load_spec, parse_spec
from .reading import read_yaml_documents
from .run import AnySpec, PartsSpec, Port, RunSpec
from .steps import Bend, Reduce, Straight

__all__ = [
    "DEFAULT_SAMPLES",
    "DEFAULT_SEGMENTS",
    "DEFAULT_VOLUME_BAND",
    "NAME_PATTERN",
    "PAIRINGS",
    "UNITS",
    "AnySpec",
    "Bend",
    "Bias",
    "PartsSpec",
    "Port",
    "Profile",
    "Reduce",
    "RunSpec",
    "Spec",
    "Straight",
    "TubeEnd",
    "default_name",
    "load_spec",
    "parse_spec",
    "read_yaml_documents",
]
