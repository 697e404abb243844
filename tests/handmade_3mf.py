"""3MF packages written by hand (zip + XML), independently of lib3mf and tubejoin."""

from __future__ import annotations

import zipfile

import numpy as np

CONTENT_TYPES = (
    '<?xml version="1.0" encoding="UTF-8"?>\n'
    '<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
    '<Default Extension="rels" '
    'ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
    '<Default Extension="model" '
    'ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>'
    "</Types>"
)
RELS = (
    '<?xml version="1.0" encoding="UTF-8"?>\n'
    '<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
    '<Relationship Target="/3D/3dmodel.model" Id="rel0" '
    'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/>'
    "</Relationships>"
)


def write_3mf(path, vertices, triangles, *, unit="millimeter", transform=None) -> None:
    """A 3MF package of one mesh object and one build item.

    ``transform`` is the build item's ``(4, 3)`` matrix in 3MF's row-vector convention
    (3MF core specification §3.3: :math:`[x', y', z'] = [x, y, z, 1] M`), written as the
    attribute ``m00 m01 m02 m10 … m32``; ``None`` writes no attribute (the identity).
    Coordinates are written with ``repr`` (exact for float64).
    """
    points = "".join(
        f'<vertex x="{x!r}" y="{y!r}" z="{z!r}"/>'
        for x, y, z in np.asarray(vertices, dtype=np.float64).tolist()
    )
    faces = "".join(
        f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in np.asarray(triangles).tolist()
    )
    placed = ""
    if transform is not None:
        placed = ' transform="' + " ".join(repr(float(v)) for v in np.ravel(transform)) + '"'
    model = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<model unit="{unit}" xml:lang="en-US" '
        'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">'
        '<resources><object id="1" type="model"><mesh>'
        f"<vertices>{points}</vertices><triangles>{faces}</triangles>"
        "</mesh></object></resources>"
        f'<build><item objectid="1"{placed}/></build></model>'
    )
    with zipfile.ZipFile(path, "w") as package:
        package.writestr("[Content_Types].xml", CONTENT_TYPES)
        package.writestr("_rels/.rels", RELS)
        package.writestr("3D/3dmodel.model", model)
