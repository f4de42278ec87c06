"""COLLADA meshes rewritten so that meshcat draws every material group."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from afsmc_pin.exceptions import RobotLoadError
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.viz import collada
from afsmc_pin.viz.collada import NAMESPACE, drawable_mesh_path, split_material_groups
from afsmc_pin.viz.scene import load_visual_model

TWO_MATERIALS = f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="{NAMESPACE}" version="1.4.1">
  <library_geometries>
    <geometry id="body-mesh">
      <mesh>
        <source id="body-positions"><float_array id="a" count="9">0 0 0 1 0 0 0 1 0</float_array></source>
        <vertices id="body-vertices"><input semantic="POSITION" source="#body-positions"/></vertices>
        <triangles material="grey-material" count="1"><p>0 1 2</p></triangles>
        <triangles material="blue-material" count="1"><p>2 1 0</p></triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene">
      <node id="Body">
        <matrix sid="transform">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
        <instance_geometry url="#body-mesh"><bind_material/></instance_geometry>
      </node>
    </visual_scene>
  </library_visual_scenes>
</COLLADA>
"""


def tag(name: str) -> str:
    return f"{{{NAMESPACE}}}{name}"


def test_each_material_group_becomes_a_geometry_instanced_where_the_original_was():
    root = ET.fromstring(split_material_groups(TWO_MATERIALS))
    geometries = root.findall(f"{tag('library_geometries')}/{tag('geometry')}")
    assert [g.get("id") for g in geometries] == ["body-mesh-part0", "body-mesh-part1"]
    materials = [[t.get("material") for t in g.iter(tag("triangles"))] for g in geometries]
    assert materials == [["grey-material"], ["blue-material"]]
    for geometry in geometries:  # each keeps the vertices its triangles index
        assert geometry.find(f".//{tag('source')}/{tag('float_array')}").text == "0 0 0 1 0 0 0 1 0"
    node = root.find(f".//{tag('node')}")
    urls = [i.get("url") for i in node.findall(tag("instance_geometry"))]
    assert urls == ["#body-mesh-part0", "#body-mesh-part1"]
    assert node.find(tag("matrix")) is not None


def test_files_that_need_no_rewrite_are_kept(tmp_path):
    one_group = TWO_MATERIALS.replace(
        '<triangles material="blue-material" count="1"><p>2 1 0</p></triangles>', ""
    )
    assert split_material_groups(one_group) is None
    textured = TWO_MATERIALS.replace(
        "<library_geometries>",
        '<library_images><image id="i"><init_from>skin.png</init_from></image></library_images>'
        "<library_geometries>",
    )
    assert split_material_groups(textured) is None
    stl = tmp_path / "part.stl"
    assert drawable_mesh_path(stl) == stl


def test_ur5_visuals_point_to_rewritten_copies_with_one_group_per_geometry():
    visual_model = load_visual_model(RobotModel.from_example_robot_data("ur5"))
    paths = {Path(g.name).stem: Path(g.meshPath) for g in visual_model.geometryObjects}
    assert paths["wrist_2_link_0"].parent != paths["forearm_link_0"].parent  # only split ones
    for path in paths.values():
        root = ET.parse(path).getroot()
        for geometry in root.iter(tag("geometry")):
            assert len(list(geometry.iter(tag("triangles")))) == 1, path


def test_the_cache_directory_is_private_to_its_user(tmp_path, monkeypatch):
    cache = tmp_path / "cache"
    monkeypatch.setattr(collada, "CACHE_DIR", cache)
    assert collada.cache_dir() == cache and cache.stat().st_mode & 0o777 == 0o700
    cache.chmod(0o777)  # as if someone else had made it writable for all
    with pytest.raises(RobotLoadError, match="is not a private directory"):
        collada.cache_dir()


INCH_ASSET = '<asset><unit meter="0.0254" name="inch"/><up_axis>Z_UP</up_axis></asset>'
#: One triangle that assimp (Pinocchio's mesh loader) reads.
TRIANGLE = f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="{NAMESPACE}" version="1.4.1">{INCH_ASSET}
  <library_geometries>
    <geometry id="tri-mesh"><mesh>
      <source id="tri-positions">
        <float_array id="tri-array" count="9">0 0 0 10 0 0 0 10 0</float_array>
        <technique_common><accessor source="#tri-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="tri-vertices"><input semantic="POSITION" source="#tri-positions"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#tri-vertices" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene"><node id="Tri"><instance_geometry url="#tri-mesh"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
"""


def one_link_urdf(mesh: str, scale: str = "1 1 1") -> str:
    return (
        '<robot name="one"><link name="base"/><link name="body"><inertial><mass value="1"/>'
        '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
        f'<visual><geometry><mesh filename="{mesh}" scale="{scale}"/></geometry></visual></link>'
        '<joint name="hinge" type="revolute"><parent link="base"/><child link="body"/>'
        '<axis xyz="0 0 1"/><limit effort="1" velocity="1" lower="-1" upper="1"/></joint></robot>'
    )


def test_the_unit_of_a_collada_file_is_read_from_its_asset(tmp_path):
    inches = tmp_path / "inches.dae"
    inches.write_text(TWO_MATERIALS.replace('version="1.4.1">', f'version="1.4.1">{INCH_ASSET}'))
    assert collada.unit_scale(inches) == 0.0254
    plain = tmp_path / "plain.dae"
    plain.write_text(TWO_MATERIALS)
    assert collada.unit_scale(plain) == 1.0
    broken = tmp_path / "broken.dae"
    broken.write_text(
        TWO_MATERIALS.replace(
            'version="1.4.1">', 'version="1.4.1"><asset><unit meter="-2"/></asset>'
        )
    )
    assert collada.unit_scale(broken) == 1.0
    assert collada.unit_scale(tmp_path / "part.stl") == 1.0


@pytest.mark.parametrize(("scale", "expected"), [("1 1 1", 0.0254), ("2 2 2", 0.0508)])
def test_a_mesh_in_inches_is_drawn_in_metres(tmp_path, scale, expected):
    # meshcat's viewer ignores <unit>: ROS-Industrial's KUKA KR210 meshes were 39 times too large
    (tmp_path / "inches.dae").write_text(TRIANGLE)
    urdf = tmp_path / "one.urdf"
    urdf.write_text(one_link_urdf("inches.dae", scale))
    (geometry,) = load_visual_model(RobotModel.from_urdf(urdf)).geometryObjects
    assert list(geometry.meshScale) == pytest.approx([expected] * 3)
