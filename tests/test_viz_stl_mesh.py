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


def test_a_ros_package_layout_finds_its_meshes_and_each_folder_is_searched_once(tmp_path):
    """<share>/<package>/urdf/arm.urdf naming package://<package>/meshes/...: found without
    robot.package_dirs (ROS-Industrial's layout); the URDF's folder is not listed twice."""
    from afsmc_pin.robot import RobotModel
    from afsmc_pin.viz.scene import load_visual_model, mesh_package_dirs

    package = tmp_path / "share" / "my_arm_support"
    (package / "meshes").mkdir(parents=True)
    (package / "meshes" / "link.stl").write_bytes(binary_stl([[0, 0, 1], [0, 0, 1]]))
    (package / "urdf").mkdir()
    urdf = package / "urdf" / "arm.urdf"
    inertial = '<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>'
    urdf.write_text(
        f"""<robot name="arm"><link name="base"/>
        <link name="link">{inertial}<visual><geometry>
          <mesh filename="package://my_arm_support/meshes/link.stl"/></geometry></visual></link>
        <joint name="j1" type="revolute"><parent link="base"/><child link="link"/>
          <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
        </robot>"""
    )  # fmt: skip
    robot = RobotModel.from_urdf(urdf)
    dirs = mesh_package_dirs(robot)
    assert dirs == [str(package / "urdf"), str(tmp_path / "share")]
    meshes = [g.meshPath for g in load_visual_model(robot).geometryObjects if g.meshPath]
    assert meshes == [str(package / "meshes" / "link.stl")]
