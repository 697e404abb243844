"""Rebuild the example catalogue of the samples, ``docs/catalogue/index.html``.

Run from anywhere: ``python docs/build_catalogue.py``. Needs ``pip install 'tubejoin[preview]'``.

It runs ``tubejoin batch samples --preview`` in a temporary folder and writes the catalogue of
its report, made small enough to keep in the repository: the pictures are shrunk 4× (256×192),
the page links no mesh files (none are kept), the larger meshes are left out
(:data:`MAX_MESH_BYTES`: those joints show their picture but no 3-D view) and the report's
timings are dropped, so the same samples give the same bytes.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from tubejoin.batch.catalogue import CATALOGUE_ASSETS, write_catalogue
from tubejoin.exchange import write_atomic
from tubejoin.preview import encode_png

ROOT = Path(__file__).resolve().parent.parent
SITE = ROOT / "docs" / "catalogue"
SHRINK = 4
"""Each side of a picture is divided by this (block means of the 1024×768 previews)."""
MAX_MESH_BYTES = 132_000
"""The samples' larger meshes (their scripts, ports and centre curves included, over this many
bytes: adapter-32-25, arc-elbow, handrail, hollow-elbow, pipe-run, square-to-round and others)
show their picture only, which keeps the example at 2.7 MB; 22 of the 33 samples open in 3-D."""


def shrunk(path: Path) -> bytes:
    """The PNG at ``path``, ``SHRINK`` times smaller on each side (mean of each block)."""
    from matplotlib.image import imread

    pixels = imread(path)
    height, width = (s // SHRINK * SHRINK for s in pixels.shape[:2])
    blocks = pixels[:height, :width].reshape(height // SHRINK, SHRINK, width // SHRINK, SHRINK, -1)
    return encode_png(np.round(blocks.mean(axis=(1, 3)) * 255).astype(np.uint8))


def main() -> None:
    with tempfile.TemporaryDirectory() as scratch:
        out = Path(scratch) / "out"
        report_path = out / "report.json"
        command = [sys.executable, "-m", "tubejoin", "batch", "samples", "-o", str(out)]
        command += ["--format", "stl", "--preview", "--report", str(report_path)]
        subprocess.run(command, cwd=ROOT, check=False)  # exit 1 when a sample fails
        report = json.loads(report_path.read_text())
        if SITE.exists():
            shutil.rmtree(SITE)
        pictures = SITE / "pictures"
        pictures.mkdir(parents=True)
        for joint in report["joints"]:
            joint.pop("seconds", None)
            kept = []
            for output in joint["outputs"]:
                source = Path(output)
                if source.suffix == ".png":
                    target = pictures / source.name
                    write_atomic(target, shrunk(source), overwrite=True)
                    kept.append(os.path.relpath(target, ROOT))
                else:
                    kept.append(output)
            joint["outputs"] = kept
        for key in ("seconds", "outdir", "jobs"):
            report["summary"].pop(key, None)
        # the report's sources (samples/…) and pictures are relative to the repository
        index = write_catalogue(
            report, SITE, report_folder=ROOT, links=False, max_mesh_bytes=MAX_MESH_BYTES
        )
    size = sum(p.stat().st_size for p in SITE.rglob("*") if p.is_file())
    meshes = len(list((SITE / CATALOGUE_ASSETS).iterdir()))
    print(
        f"{index.relative_to(ROOT)}: {len(report['joints'])} joints, {meshes} meshes, "
        f"{size / 1e6:.1f} MB"
    )


if __name__ == "__main__":
    main()
