"""Binary STL meshes with zero facet normals get them computed, so that meshcat shades them."""

from __future__ import annotations

import numpy as np

from afsmc_pin.viz.collada import drawable_mesh_path
from afsmc_pin.viz.stl_mesh import FACET, HEADER_SIZE, with_face_normals


def binary_stl(normals: list[list[float]]) -> bytes:
    facets = np.zeros(len(normals), dtype=FACET)
    facets["vertices"] = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]  # counter-clockwise seen from +z
    facets["vertices"][1:, :, 2] += 1.0
    facets["normal"] = normals
    header = b"Exported from Blender-2.69 (sub 0)".ljust(80, b"\0")
    return header + np.uint32(len(normals)).tobytes() + facets.tobytes()


def test_zero_normals_are_computed_from_the_vertices_and_the_others_kept():
    rewritten = with_face_normals(binary_stl([[0, 0, 0], [0, 0, 0], [0.5, 0.0, 0.75]]))
    assert rewritten is not None
    facets = np.frombuffer(rewritten, dtype=FACET, offset=HEADER_SIZE)
    np.testing.assert_array_equal(facets["normal"], [[0, 0, 1], [0, 0, 1], [0.5, 0.0, 0.75]])
    np.testing.assert_array_equal(facets["vertices"][0], [[0, 0, 0], [1, 0, 0], [0, 1, 0]])


def test_files_that_need_no_rewrite_are_kept(tmp_path):
    assert with_face_normals(binary_stl([[0, 0, 1]])) is None
    assert with_face_normals(b"solid part\nfacet normal 0 0 0\nendsolid part\n") is None
    assert with_face_normals(binary_stl([[0, 0, 0]])[:-10]) is None  # truncated
    degenerate = binary_stl([[0, 0, 0]])
    facets = np.frombuffer(with_face_normals(degenerate) or b"", dtype=FACET, offset=HEADER_SIZE)
    assert np.isfinite(facets["normal"]).all()
    shaded = tmp_path / "shaded.stl"
    shaded.write_bytes(binary_stl([[0, 0, 1]]))
    assert drawable_mesh_path(shaded) == shaded


def test_the_viewer_is_given_a_copy_with_normals(tmp_path):
    black = tmp_path / "link_1.stl"
    black.write_bytes(binary_stl([[0, 0, 0]]))
    path = drawable_mesh_path(black)
    assert path != black and path.suffix == ".stl"
    facets = np.frombuffer(path.read_bytes(), dtype=FACET, offset=HEADER_SIZE)
    np.testing.assert_array_equal(facets["normal"], [[0, 0, 1]])
    assert drawable_mesh_path(black) == path  # cached by content
