"""OBJ meshes meshcat can merge, and a robot drawn without meshes."""

from __future__ import annotations

import warnings

import numpy as np

from afsmc_pin.cli import main
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.viz.collada import drawable_mesh_path
from afsmc_pin.viz.meshcat_page import drawn_objects
from afsmc_pin.viz.obj_mesh import without_texture_coordinates
from afsmc_pin.viz.scene import load_visual_model, skeleton_model

TWO_OBJECTS = """\
o textured
v 0 0 0
v 1 0 0
v 0 1 0
vt 0 0
vt 1 0
vt 0 1
vn 0 0 1
f 1/1/1 2/2/1 3/3/1
o plain
v 0 0 1
v 1 0 1
v 0 1 1
f 4 5 6
g group
f 4/1 5/2 6/3
"""


def test_texture_coordinates_are_dropped_from_a_multi_object_obj():
    rewritten = without_texture_coordinates(TWO_OBJECTS)
    assert rewritten is not None
    assert "vt " not in rewritten
    faces = [line for line in rewritten.splitlines() if line.startswith("f ")]
    assert faces == ["f 1//1 2//1 3//1", "f 4 5 6", "f 4 5 6"]
    vertices = [line for line in rewritten.splitlines() if line.startswith(("v ", "vn "))]
    assert len(vertices) == 7  # positions and normals kept
    single = "o one\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n"
    assert without_texture_coordinates(single) is None  # one object: nothing to merge


def test_the_viewer_is_given_the_rewritten_obj(tmp_path):
    (tmp_path / "two.obj").write_text(TWO_OBJECTS)
    path = drawable_mesh_path(tmp_path / "two.obj")
    assert path != tmp_path / "two.obj" and "vt " not in path.read_text()
    urdf = tmp_path / "one.urdf"
    urdf.write_text(
        '<robot name="one"><link name="base"/><link name="body"><inertial><mass value="1"/>'
        '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
        '<visual><geometry><mesh filename="two.obj"/></geometry></visual></link>'
        '<joint name="hinge" type="revolute"><parent link="base"/><child link="body"/>'
        '<axis xyz="0 0 1"/><limit effort="1" velocity="1" lower="-1" upper="1"/></joint></robot>'
    )
    (geometry,) = load_visual_model(RobotModel.from_urdf(urdf)).geometryObjects
    assert geometry.meshPath == str(path)


def test_without_meshes_every_joint_and_link_is_drawn():
    robot = RobotModel.from_urdf(PROJECT_ROOT / "urdf" / "planar3.urdf")
    skeleton = skeleton_model(robot)
    names = [geometry.name for geometry in skeleton.geometryObjects]
    joints = robot.joint_names
    assert [f"{name}_joint" for name in joints] == [n for n in names if n.endswith("_joint")]
    assert all(not geometry.meshPath for geometry in skeleton.geometryObjects)
    # Each rod spans the parent joint to its child: its centre is half the offset.
    rod = skeleton.geometryObjects[names.index(f"{joints[1]}_link")]
    offset = robot.model.jointPlacements[2].translation
    np.testing.assert_allclose(rod.placement.translation, offset / 2, atol=1e-12)


def test_viz_draws_a_robot_whose_meshes_are_missing_with_no_meshes(tmp_path, capsys):
    panda = PROJECT_ROOT / "tests" / "data" / "wild" / "franka_panda_press.yaml"
    run_dir = tmp_path / "run"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code = main(["run", str(panda), "--quiet", "--no-plots", "--out", str(run_dir),
                     "--set", "simulation.duration=0.05"])  # fmt: skip
    assert code in (0, 3)
    capsys.readouterr()
    # The vendored URDF comes without its meshes: viz says so and how to draw without them.
    assert main(["viz", str(run_dir), "--html", str(tmp_path / "page.html")]) == 2
    assert "--no-meshes draws it without meshes" in capsys.readouterr().err
    page = tmp_path / "bare.html"
    assert main(["viz", str(run_dir), "--html", str(page), "--no-meshes"]) == 0
    # 7 joints: a sphere each and a rod to each child joint, the surface, arrow (2), target.
    assert drawn_objects(page.read_text()) >= 7 + 6 + 4
