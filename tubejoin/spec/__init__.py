"""What the user asked for: strict YAML reading, validation, and the spec's value objects.

``reading`` (YAML → plain data, hardened) → ``parse`` (plain data → validated values, errors naming
the field) → ``model`` (the frozen value objects, which validate themselves with the one-per-kind
validators of ``fields``). ``schema`` is the JSON Schema built from the
same tables; ``starter`` the commented starter spec.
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

__all__ = [
    "DEFAULT_SAMPLES",
    "DEFAULT_SEGMENTS",
    "DEFAULT_VOLUME_BAND",
    "NAME_PATTERN",
    "PAIRINGS",
    "UNITS",
    "Bias",
    "Profile",
    "Spec",
    "TubeEnd",
    "default_name",
    "load_spec",
    "parse_spec",
    "read_yaml_documents",
]
