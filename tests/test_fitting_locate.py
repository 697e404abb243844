"""A fitting's union says where its faces are in the spec's terms: the part, and whether on its
outside or its bore, read from the face ids the parts carry through the boolean."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import sample_data

import tubejoin
from tubejoin.mesh import parts as parts_module
from tubejoin.mesh.parts import locate_union_faces
from tubejoin.spec import parse_spec


@pytest.fixture(scope="module")
def tee_union():
    """The equal tee's union (vertices, faces, face ids), as build_parts makes it."""
    seen = {}
    original = parts_module.union_mesh

    def keep(solids, bores):
        seen["union"] = union = original(solids, bores)
        return union

    parts_module.union_mesh = keep
    try:
        fitting = tubejoin.build(parse_spec(sample_data("tee")))
    finally:
        parts_module.union_mesh = original
    assert fitting.report.passed
    union = seen["union"]
    return union.vertices, union.faces, union.ids


@pytest.mark.parametrize(
    ("axis", "radius", "expected"),
    [
        (0, 10.0, "part main, outside"),
        (0, 8.0, "part main, bore"),
        (1, 10.0, "part branch, outside"),
        (1, 8.0, "part branch, bore"),
    ],
)
def test_faces_on_each_surface_are_named_by_part_and_side(tee_union, axis, radius, expected):
    vertices, faces, ids = tee_union
    others = [a for a in range(3) if a != axis]
    corners = vertices[faces]
    radial = np.linalg.norm(corners[..., others], axis=2)
    far = np.abs(corners[..., axis]).mean(axis=1) > 15.0  # centroids away from the junction
    which = np.flatnonzero(np.all(np.abs(radial - radius) < 1e-6, axis=1) & far)
    assert len(which) > 10
    text = locate_union_faces(["main", "branch"], ids, which)
    assert text.startswith(expected + ": faces ")
    assert ";" not in text  # every one of them on that surface alone
    listed = text.split(": faces ")[1].rstrip(" …").split(", ")
    assert [int(i) for i in listed] == sorted(which.tolist())[:5]


def test_faces_of_two_parts_are_listed_part_by_part(tee_union):
    ids = tee_union[2]
    main_outside = np.flatnonzero(ids == 0)[:2]
    branch_bore = np.flatnonzero(ids == 16 + 8)[:1]
    text = locate_union_faces(["main", "branch"], ids, np.concatenate([branch_bore, main_outside]))
    assert text == (
        f"part main, outside: faces {main_outside[0]}, {main_outside[1]}; "
        f"part branch, bore: faces {branch_bore[0]}"
    )
