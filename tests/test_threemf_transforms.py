"""Reading a 3MF's build-item transform: 3MF's row-vector convention, from a hand-written file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from handmade_3mf import write_3mf

from tubejoin.exchange.load import load_mesh
from tubejoin.exchange.threemf import load_3mf

TETRAHEDRON = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]])
FACES = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])

# 90° about z then a translation, as 3MF writes it: rows m0., m1., m2. are the images of the
# x, y and z axes, row m3. the translation (p' = [x y z 1] M). Not symmetric: read transposed,
# it would turn the other way.
TURN_AND_SHIFT = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [10.0, 20.0, 30.0]])
# the same points placed by hand: (x, y, z) ↦ (−y + 10, x + 20, z + 30)
EXPECTED = np.array(
    [[10.0, 20.0, 30.0], [10.0, 21.0, 30.0], [8.0, 20.0, 30.0], [10.0, 20.0, 33.0]]
)


def test_a_build_item_transform_is_applied_to_row_vectors(tmp_path: Path) -> None:
    path = tmp_path / "placed.3mf"
    write_3mf(path, TETRAHEDRON, FACES, unit="inch", transform=TURN_AND_SHIFT)
    vertices, faces, units = load_3mf(path)
    assert units == "in"
    assert np.array_equal(vertices, EXPECTED)
    assert np.array_equal(faces, FACES)
    merged, _ = load_mesh(path, keep_order=True)  # what check and bridge read
    assert np.array_equal(merged, EXPECTED)


def test_a_scaling_transform_is_not_read_as_a_shear(tmp_path: Path) -> None:
    """Scale x by 2 and shear y into x (m10 = 0.5): p' = (2x + 0.5y, y, z)."""
    path = tmp_path / "sheared.3mf"
    matrix = np.array([[2.0, 0.0, 0.0], [0.5, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    write_3mf(path, TETRAHEDRON, FACES, transform=matrix)
    vertices, _, _ = load_3mf(path)
    assert np.array_equal(vertices, [[0, 0, 0], [2, 0, 0], [1, 2, 0], [0, 0, 3]])
