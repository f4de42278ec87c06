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
