"""Regenerate the pictures of README.md and docs/ (``docs/images/``) from ``samples/``.

Run from anywhere: ``python docs/gallery.py``. Needs ``pip install 'tubejoin[preview]'``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import yaml

import tubejoin
from tubejoin.exchange import write_atomic
from tubejoin.preview import encode_png, render_joint
from tubejoin.spec import parse_spec

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"
IMAGES = ROOT / "docs" / "images"
SIZE = (800, 600)
PANEL = (320, 300)
BRIDGE_PANEL = (640, 480)

RULE_TITLES = {
    "linear": "linear: β = d",
    "exponential": "exponential: β = d²/L",
    "catmull-rom": "catmull-rom",
    "constant": "constant: β = |c₁ − c₀|",
    "arc": "arc: circular slices",
}
"""The bias rules compared on one bend, left to right, with each panel's title."""

FIGURES = {
    "elbow": "elbow: 90°, linear bias",
    "pipe-run": "pipe-run: steps, four bends and a reducer",
    "tee": "tee: hollow, genus 2",
    "hollow-elbow": "hollow-elbow: wall 2, arc bias, 10 mm stubs",
    "reducer": "reducer: radius 10 → 5, linear bias",
    "paper-linear": "paper-linear: 16 slices, β = d",
    "paper-exponential": "paper-exponential: 16 slices, β = d²/L",
    "square-to-round": "square-to-round: normal pairing, 1.5 mm sheet",
    "oval-to-round": "oval-to-round: ellipse 60 × 30 → Ø40, arclength pairing",
}
"""Single pictures: sample name → title; those in :data:`WITH_SPLINES` show the construction."""

WITH_SPLINES = {
    "pipe-run",
    "paper-linear",
    "paper-exponential",
    "square-to-round",
    "oval-to-round",
}

RUNS = {
    "tee": "tee: hollow, genus 2",
    "reducing-tee": "reducing-tee: r 10 and 6",
    "wye-45": "wye-45: 45° branch bent back",
    "cross": "cross: hollow, genus 3",
    "handrail": "handrail: closed loop, genus 1",
    "pipe-run": "pipe-run: steps, four bends",
}
"""Runs and fittings (issue 10), drawn as a 3 × 2 sheet: sample name → title."""
RUN_PANEL = (400, 300)

ADAPTERS = {
    "vacuum-35-to-32": "vacuum-35-to-32: socket, stop → tapered spigot",
    "hose-barb-19": "hose-barb-19: pipe socket → 3 barbs",
    "pvc-socket-reducer": "pvc-socket-reducer: two sockets, stops",
    "aquarium-6mm-tee": "aquarium-6mm-tee: three barbed spigots",
}
"""Printed adapters (issue 19), cut away through their axis (``preview --section``): the front
view shows the wall profile of the sockets, stops, chamfers, barbs and tapers."""
ADAPTER_PANEL = (400, 420)


def joint(name: str) -> tubejoin.Joint:
    """The joint of ``samples/<name>.yaml``."""
    return tubejoin.build(tubejoin.load_spec(SAMPLES / f"{name}.yaml"))


def with_rule(name: str, kind: str) -> tubejoin.Joint:
    """The joint of ``samples/<name>.yaml`` under bias rule ``kind`` (default parameters; the
    ``constant`` rule gets the distance between the two ring centres)."""
    data = yaml.safe_load((SAMPLES / f"{name}.yaml").read_text())
    bias: dict[str, object] = {"kind": kind}
    if kind == "constant":
        gap = np.subtract(data["end"]["center"], data["start"]["center"])
        bias["length"] = round(float(np.linalg.norm(gap)), 2)
    data["bias"] = bias
    data["name"] = f"{name}-{kind}"
    return tubejoin.build(parse_spec(data, source=f"{name}.yaml with bias {kind}"))


def save(name: str, image: np.ndarray) -> Path:
    """Write ``image`` ``(h, w, 4)`` uint8 to ``docs/images/<name>.png``."""
    path = IMAGES / f"{name}.png"
    write_atomic(path, encode_png(image), overwrite=True)
    print(
        f"{path.relative_to(ROOT)}: {image.shape[1]}×{image.shape[0]}, {path.stat().st_size:,} B"
    )
    return path


def main() -> int:
    IMAGES.mkdir(parents=True, exist_ok=True)
    panels = [
        render_joint(with_rule("elbow", kind), size=PANEL, view="iso", title=title)
        for kind, title in RULE_TITLES.items()
    ]
    save("bias-rules", np.concatenate(panels, axis=1))
    for name, title in FIGURES.items():
        image = render_joint(
            joint(name), size=SIZE, show_splines=name in WITH_SPLINES, title=title
        )
        save(name, image)
    save("bridge", bridge_before_after())
    save("runs", runs_sheet())
    save("adapters", adapters_sheet())
    save("blends", blends_sheet())
    slices = render_joint(
        joint("tee-blended"),
        size=SIZE,
        view="iso",
        show_splines=True,
        title="tee-blended with --show-splines: the fillet's hermite slices",
    )
    save("blend-slices", slices)
    return 0


def adapters_sheet() -> np.ndarray:
    """The adapters of :data:`ADAPTERS` cut away (the tee from the top), four in a row."""
    from tubejoin.preview import render
    from tubejoin.preview.section import cut_built

    panels = []
    for name, title in ADAPTERS.items():
        view = "top" if name == "aquarium-6mm-tee" else "front"
        cut = cut_built(joint(name), view)
        panels.append(render(*cut, size=ADAPTER_PANEL, view=view, title=title))
    return np.concatenate(panels, axis=1)


BLENDS = {"tee-blended": "tee", "wye-blended": "wye", "handrail-post": "handrail-post"}
"""Blended fittings (docs/blends.md), each drawn sharp (``blend: 0``) beside blended."""


def blends_sheet() -> np.ndarray:
    """Each fitting of :data:`BLENDS` as the plain union, then blended, two to a row."""
    rows = []
    for name, title in BLENDS.items():
        data = yaml.safe_load((SAMPLES / f"{name}.yaml").read_text())
        sharp = tubejoin.build(parse_spec({**data, "blend": 0}, source=f"{name}.yaml"))
        panels = [
            render_joint(sharp, size=RUN_PANEL, view="iso", title=f"{title}: blend 0 (sharp)"),
            render_joint(
                joint(name), size=RUN_PANEL, view="iso", title=f"{name}: blend {data['blend']}"
            ),
        ]
        rows.append(np.concatenate(panels, axis=1))
    return np.concatenate(rows, axis=0)


def runs_sheet() -> np.ndarray:
    """The runs and fittings of :data:`RUNS`, three to a row; ``pipe-run`` with its construction
    (centre curves, rings, tangents)."""
    panels = [
        render_joint(joint(name), size=RUN_PANEL, show_splines=name == "pipe-run", title=title)
        for name, title in RUNS.items()
    ]
    return np.concatenate(
        [np.concatenate(panels[:3], axis=1), np.concatenate(panels[3:], axis=1)], axis=0
    )


def bridge_before_after() -> np.ndarray:
    """``samples/stubs.ply`` with the bridge's construction, beside the bridged result."""
    from tubejoin.exchange.load import load_mesh
    from tubejoin.mesh.bridge import plan, stitch
    from tubejoin.preview import bridge_overlay, render

    vertices, faces = load_mesh(SAMPLES / "stubs.ply", keep_order=True)
    _, tubes = plan(vertices, faces)
    bridged = stitch(vertices, faces, tubes)
    before = render(
        vertices,
        faces,
        size=BRIDGE_PANEL,
        view="iso",
        overlay=bridge_overlay(vertices, tubes),
        title="stubs.ply: two open ends, the bridge's slices",
    )
    after = render(
        bridged.vertices,
        bridged.faces,
        size=BRIDGE_PANEL,
        view="iso",
        title="tubejoin bridge stubs.ply: closed, genus 0",
    )
    return np.concatenate([before, after], axis=1)


if __name__ == "__main__":
    sys.exit(main())
