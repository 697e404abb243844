"""The digest corpus: what tubejoin builds for every sample and for 300+ generated specs of every
form, pinned by SHA-256, so a change that should not change behaviour can show it did not.

``tests/data/corpus.json`` holds the generated specs (made once by :func:`generated_specs`,
kept as data so the corpus never depends on a random generator's stream); each
``tests/data/digests/manifold3d-<version>-numpy-<x.y>.json`` holds, for one manifold3d release
(and numpy feature release), the outcome of every case: the SHA-256 of its STL and GLB bytes
and its check's verdict, or the one-line message of the error it raises. manifold3d takes part
in every mesh (cap triangulation, the fittings' booleans), and its releases build different
fittings, so each release has its own.

Record (after a change that means to change meshes, in the commit that says why)::

    python tests/digest_corpus.py record           # digests for the installed manifold3d
    python tests/digest_corpus.py generate         # remake corpus.json (changes every case)

``tests/test_digests.py`` compares the installed manifold3d's digests with the build.
"""

from __future__ import annotations

import hashlib
import json
import math
import random
import sys
from importlib.metadata import version
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
SAMPLES = HERE.parent / "samples"
CORPUS = HERE / "data" / "corpus.json"
DIGESTS = HERE / "data" / "digests"


def digests_file() -> Path:
    """The digests of the installed manifold3d release and numpy feature release (whose
    floating-point kernels may round differently)."""
    numpy = ".".join(version("numpy").split(".")[:2])
    return DIGESTS / f"manifold3d-{version('manifold3d')}-numpy-{numpy}.json"


def _vector(rng: random.Random, scale: float = 1.0) -> list[float]:
    return [round(rng.uniform(-scale, scale), 3) for _ in range(3)]


def _direction(rng: random.Random) -> list[float]:
    while True:
        v = _vector(rng)
        if sum(c * c for c in v) > 0.05:
            return v


def _profile(rng: random.Random, size: float, *, diameter: bool = True) -> dict[str, Any]:
    kinds = ["radius", "diameter", "circle", "ellipse", "rectangle", "polygon", "points"]
    kind = rng.choice(kinds if diameter else kinds[:1] + kinds[2:])
    if kind == "radius":
        return {"radius": size}
    if kind == "diameter":
        return {"diameter": 2 * size}
    if kind == "circle":
        return {"profile": {"shape": "circle", "radius": size}}
    if kind == "ellipse":
        return {"profile": {"shape": "ellipse", "width": 2 * size, "height": round(size, 3)}}
    if kind == "rectangle":
        corner = rng.choice([0, round(0.2 * size, 3)])
        shape = {"shape": "rectangle", "width": 2 * size, "height": round(1.5 * size, 3)}
        return {"profile": {**shape, "corner": corner}}
    if kind == "polygon":
        return {"profile": {"shape": "polygon", "sides": rng.randint(3, 8), "radius": size}}
    notch = round(rng.uniform(0.2, 0.6) * size, 3)
    points = [[size, -size], [size, size], [0, notch], [-size, size], [-size, -size]]
    return {"profile": {"shape": "points", "points": points}}


def _bias(rng: random.Random) -> dict[str, Any]:
    kind = rng.choice(["linear", "exponential", "catmull-rom", "constant", "arc"])
    bias: dict[str, Any] = {"kind": kind}
    if kind == "constant":
        bias["length"] = round(rng.uniform(10, 60), 2)
    if kind == "exponential" and rng.random() < 0.5:
        bias.update(power=round(rng.uniform(1, 3), 2), mix=round(rng.random(), 2))
    if rng.random() < 0.3:
        bias["scale"] = round(rng.uniform(0.5, 1.5), 2)
    return bias


def _joint(rng: random.Random) -> dict[str, Any]:
    size = round(rng.uniform(3, 15), 2)
    start = {"center": [0, 0, 0], "direction": [0, 0, 1], **_profile(rng, size)}
    shape = rng.choice(["straight", "elbow", "skew", "u-turn", "offset"])
    reach = round(rng.uniform(3, 8) * size, 2)
    if shape == "straight":
        center, direction = [0, 0, reach], [0, 0, -1]
    elif shape == "elbow":
        center, direction = [reach, 0, reach], [-1, 0, 0]
    elif shape == "u-turn":
        center, direction = [3 * size, 0, 0], [0, 0, 1]
    elif shape == "offset":
        center, direction = [round(reach / 2, 2), 0, reach], [0, 0, -1]
    else:
        center, direction = [round(c * reach, 2) for c in _vector(rng)], _direction(rng)
        center[2] = abs(center[2]) + reach
    end = {
        "center": center,
        "direction": direction,
        **_profile(rng, round(size * rng.uniform(0.5, 1.5), 2)),
    }
    data: dict[str, Any] = {"start": start, "end": end}
    data["segments"] = rng.choice([8, 12, 16, 24, 32])
    data["samples"] = rng.choice([2, 4, 8, 12])
    if rng.random() < 0.5:
        data["bias"] = _bias(rng)
    if rng.random() < 0.3:
        data["wall"] = round(0.15 * size, 2)
    if rng.random() < 0.2:
        start["extend"] = round(size, 2)
    if rng.random() < 0.2:
        data["twist"] = rng.choice([15, 45, -30])
    if rng.random() < 0.1:
        data["seam"] = [1, 0, 0]
    if rng.random() < 0.3:
        data["pairing"] = rng.choice(["arclength", "normal", "distance"])
    if rng.random() < 0.08:
        data.pop("segments"), data.pop("samples")
        data["tolerance"] = rng.choice([0.5, 0.2])
    return data


def _path(rng: random.Random) -> dict[str, Any]:
    size = round(rng.uniform(3, 10), 2)
    count = rng.randint(2, 4)
    closed = count >= 3 and rng.random() < 0.4
    ports = []
    for k in range(count):
        angle = k * (360 / count if closed else 60)
        ports.append(
            {
                "center": [round(10 * size * k, 2), round(3 * size * (k % 2), 2), 0],
                "tangent": [1, round(0.3 * (k % 2) - 0.15, 2), round(0.01 * angle, 2)],
                **_profile(rng, size, diameter=False),
            }
        )
        if rng.random() < 0.3:
            ports[-1]["bias"] = rng.choice(["arc", "linear", "exponential"])
    if closed:
        ports = [
            {"center": [0, 0, 0], "tangent": [1, 0, 0], "radius": size},
            {"center": [12 * size, 0, 0], "tangent": [1, 0, 0], "radius": size, "bias": "arc"},
            {"center": [12 * size, 6 * size, 0], "tangent": [-1, 0, 0], "radius": size},
            {"center": [0, 6 * size, 0], "tangent": [-1, 0, 0], "radius": size, "bias": "arc"},
        ]
    data: dict[str, Any] = {"path": ports, "segments": rng.choice([8, 12, 16, 24])}
    data["samples"] = rng.choice([2, 4, 8])
    if closed:
        data["closed"] = True
    elif rng.random() < 0.3:
        data["wall"] = round(0.2 * size, 2)
    return data


def _steps(rng: random.Random) -> dict[str, Any]:
    size = round(rng.uniform(3, 10), 2)
    steps: list[dict[str, Any]] = []
    for _ in range(rng.randint(1, 5)):
        kind = rng.choice(["straight", "bend", "bend", "reduce"])
        if kind == "straight":
            steps.append({"straight": round(rng.uniform(2, 8) * size, 2)})
        elif kind == "bend":
            bend: dict[str, Any] = {
                "angle": rng.choice([30, 45, 90, 135, 180]),
                "radius": round(rng.uniform(1.5, 4) * size, 2),
            }
            if any("bend" in step for step in steps) and rng.random() < 0.5:
                bend["roll"] = rng.choice([90, -90, 45])
            else:
                bend["toward"] = [round(rng.uniform(-1, 1), 2), 1, 0]
            steps.append({"bend": bend})
        else:
            size = round(size * rng.uniform(0.6, 0.9), 2)
            steps.append({"reduce": {"length": round(3 * size, 2), "radius": size}})
    data: dict[str, Any] = {
        "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": size},
        "steps": steps,
        "segments": rng.choice([8, 12, 16, 24]),
        "samples": rng.choice([2, 4, 8]),
    }
    if rng.random() < 0.3:
        data["wall"] = round(0.15 * size, 2)
    return data


def _parts(rng: random.Random) -> dict[str, Any]:
    size = round(rng.uniform(4, 10), 2)
    half = round(6 * size, 2)
    main = {
        "name": "main",
        "path": [
            {"center": [-half, 0, 0], "tangent": [1, 0, 0], "radius": size},
            {"center": [half, 0, 0], "tangent": [1, 0, 0], "radius": size},
        ],
    }
    branch_radius = round(size * rng.choice([1.0, 0.7, 0.5]), 2)
    angle = rng.choice([90, 60, 45])
    direction = [
        round(math.cos(math.radians(angle)), 4),
        round(math.sin(math.radians(angle)), 4),
        0,
    ]
    parts: list[dict[str, Any]] = [
        main,
        {
            "name": "branch",
            "start": {"center": [0, 0, 0], "direction": direction, "radius": branch_radius},
            "steps": [{"straight": round(4 * size, 2)}],
        },
    ]
    if rng.random() < 0.35:
        parts.append(
            {
                "name": "other",
                "start": {"center": [0, 0, 0], "direction": [0, 0, -1], "radius": branch_radius},
                "steps": [{"straight": round(3 * size, 2)}],
            }
        )
    data: dict[str, Any] = {
        "parts": parts,
        "segments": rng.choice([12, 16, 24, 32]),
        "samples": rng.choice([2, 4, 8]),
    }
    if rng.random() < 0.4:
        data["wall"] = round(0.2 * branch_radius, 2)
    return data


FORMS = (("joint", _joint, 150), ("path", _path, 60), ("steps", _steps, 50), ("parts", _parts, 45))


def generated_specs(seed: int = 23) -> dict[str, dict[str, Any]]:
    """The generated cases by name, e.g. ``joint-017``: every form, most options."""
    rng = random.Random(seed)
    return {f"{form}-{k:03d}": make(rng) for form, make, count in FORMS for k in range(count)}


_ELBOW = {
    "start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 10},
    "end": {"center": [40, 0, 40], "direction": [-1, 0, 0], "radius": 10},
    "bias": {"kind": "arc"},
}
_BEND = {"start": {"center": [0, 0, 0], "direction": [0, 0, 1], "radius": 5}}
WRITTEN: dict[str, dict[str, Any]] = {
    # issue 18: tolerance against the exact torus, in joints, runs and fittings
    "tolerance:arc-elbow": {"name": "arc-elbow", **_ELBOW, "tolerance": 0.01},
    "tolerance:hollow-u-turn": {
        "name": "u-turn",
        **_ELBOW,
        "end": {"center": [60, 0, 0], "direction": [0, 0, 1], "radius": 10},
        "wall": 2,
        "tolerance": 0.05,
    },
    "tolerance:bend-350": {
        "name": "bend",
        **_BEND,
        "bend": {"angle": 350, "radius": 15, "toward": [1, 0, 0]},
        "tolerance": 0.05,
    },
    "tolerance:steps": {
        "name": "steps",
        **_BEND,
        "steps": [
            {"straight": 20},
            {"bend": {"angle": 120, "radius": 15, "toward": [1, 0, 0]}, "tolerance": 0.05},
            {"reduce": {"length": 10, "radius": 4}},
            {"bend": {"angle": 60, "radius": 12, "roll": 90}},
        ],
        "wall": 1,
        "tolerance": 0.1,
    },
    "tolerance:path": {
        "name": "path",
        "path": [
            {"center": [0, 0, 0], "radius": 5, "tangent": [0, 0, 1]},
            {"center": [20, 0, 20], "radius": 5, "tolerance": 0.02},
            {"center": [40, 10, 20], "radius": 5},
        ],
        "tolerance": 0.1,
    },
    "tolerance:fitting": {
        "name": "tee",
        "tolerance": 0.05,
        "wall": 1.5,
        "parts": [
            {
                "name": "main",
                "start": {"center": [-30, 0, 0], "direction": [1, 0, 0], "radius": 8},
                "steps": [{"straight": 60}],
            },
            {
                "name": "branch",
                "start": {"center": [0, 0, 0], "direction": [0, 1, 0], "radius": 8},
                "steps": [
                    {"straight": 10},
                    {"bend": {"angle": 90, "radius": 16, "toward": [0, 0, 1]}},
                ],
            },
        ],
    },
}
"""Cases written by hand (kept apart from the generated ones, which ``generate`` remakes)."""


def cases() -> dict[str, dict[str, Any] | str]:
    """Every case by name: the samples' files (``sample:<name>``, as paths), the corpus and
    the cases written by hand (:data:`WRITTEN`)."""
    listed: dict[str, dict[str, Any] | str] = {
        f"sample:{path.stem}": str(path)
        for path in sorted(SAMPLES.glob("*.yaml"))
        if path.stem != "batch"
    }
    listed.update(json.loads(CORPUS.read_text()))
    listed.update(WRITTEN)
    return listed


def outcome(case: dict[str, Any] | str) -> dict[str, Any]:
    """What tubejoin makes of one case: digests and verdict, or the error's message."""
    import tubejoin
    from tubejoin.errors import TubejoinError

    try:
        spec = tubejoin.load_spec(case) if isinstance(case, str) else tubejoin.parse_spec(case)
        built = tubejoin.build(spec)
        failures = list(built.report.failures)
        if failures:
            built = tubejoin.build(spec, check_mesh=False)
        return {
            "stl": hashlib.sha256(built.encode("stl")).hexdigest(),
            "glb": hashlib.sha256(built.encode("glb")).hexdigest(),
            "failures": failures,
        }
    except TubejoinError as error:
        return {"error": f"{type(error).__name__}: {error}"}


def record() -> Path:
    """Write the installed manifold3d's digests file; returns its path."""
    path = digests_file()
    path.parent.mkdir(parents=True, exist_ok=True)
    results = {name: outcome(case) for name, case in cases().items()}
    path.write_text(json.dumps(results, indent=1, sort_keys=True) + "\n")
    return path


if __name__ == "__main__":
    sys.path.insert(0, str(HERE))
    command = sys.argv[1] if len(sys.argv) > 1 else ""
    if command == "generate":
        CORPUS.write_text(json.dumps(generated_specs(), indent=1) + "\n")
        print(f"wrote {CORPUS}")
    elif command == "record":
        print(f"wrote {record()}")
    else:
        raise SystemExit("usage: python tests/digest_corpus.py generate|record")
