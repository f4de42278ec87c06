"""Binary STL meshes rewritten so that meshcat's viewer shades them.

meshcat's viewer loads an STL file with three.js's STLLoader, which takes each facet's normal
from the file as it is. Some exporters write zero normals (rtb-data's ABB IRB140 meshes,
"Exported from Blender-2.69": every one of their facets): the faces then reflect no light and
the robot is drawn black. :func:`with_face_normals` writes each facet's normal from its
vertices (counter-clockwise seen from outside, the STL convention).
"""

from __future__ import annotations

import numpy as np

#: An 80-byte header, the facet count (uint32), then 50 bytes per facet.
HEADER_SIZE = 84
FACET = np.dtype([("normal", "<f4", 3), ("vertices", "<f4", (3, 3)), ("attribute", "<u2")])


def with_face_normals(data: bytes) -> bytes | None:
    """The binary STL ``data`` with every zero facet normal computed from its vertices.

    None if it needs no rewrite: an ASCII file, a file whose size does not match its facet
    count (left to the viewer as it is), or one whose normals are all set.
    """
    if len(data) < HEADER_SIZE:
        return None
    count = int(np.frombuffer(data, dtype="<u4", count=1, offset=80)[0])
    if len(data) != HEADER_SIZE + count * FACET.itemsize:
        return None  # ASCII ("solid ..."), or truncated: not ours to repair
    facets = np.frombuffer(data, dtype=FACET, offset=HEADER_SIZE).copy()
    zero = ~np.any(facets["normal"] != 0.0, axis=1)
    if not zero.any():
        return None
    corners = facets["vertices"][zero].astype(float)
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    lengths = np.linalg.norm(normals, axis=1, keepdims=True)
    facets["normal"][zero] = np.divide(
        normals, lengths, out=np.zeros_like(normals), where=lengths > 0
    )
    return data[:HEADER_SIZE] + facets.tobytes()
