"""Mesh files a viewer reads: inside their package, under a size limit."""

from __future__ import annotations

import pytest

from afsmc_pin.exceptions import RobotLoadError
from afsmc_pin.viz import mesh_files
from afsmc_pin.viz.mesh_files import check_mesh_size, check_package_uris


def _urdf(uri: str) -> str:
    return (
        '<robot name="r"><link name="a"><visual><geometry>'
        f'<mesh filename="{uri}"/></geometry></visual></link></robot>'
    )


@pytest.mark.parametrize(
    "uri", ["package://pkg/meshes/a.dae", "package://pkg/meshes/../b.stl", "meshes/a.stl"]
)
def test_uris_inside_their_package_pass(uri):
    check_package_uris(_urdf(uri))


@pytest.mark.parametrize(
    "uri",
    ["package://pkg/../../etc/passwd", "package://pkg/../other/x.stl", "package://../x.stl",
     "package://pkg/.."],
)  # fmt: skip
def test_uris_that_leave_their_package_are_refused(uri):
    with pytest.raises(RobotLoadError, match="leaves its package directory"):
        check_package_uris(_urdf(uri))


def test_a_mesh_over_the_size_limit_is_refused(tmp_path, monkeypatch):
    mesh = tmp_path / "big.stl"
    mesh.write_bytes(b"\0" * 2048)
    check_mesh_size(mesh)
    monkeypatch.setattr(mesh_files, "MAX_MESH_BYTES", 1024)
    with pytest.raises(RobotLoadError, match="big.stl' is 0.0 MiB; a viewer reads meshes of"):
        check_mesh_size(mesh)
    check_mesh_size("BOX")  # Pinocchio's name of a primitive: not a file


def test_a_mesh_that_links_out_of_its_package_is_refused(tmp_path):
    outside = tmp_path / "secret.stl"
    outside.write_text("solid s\nendsolid s\n")
    meshes = tmp_path / "share" / "pkg" / "meshes"
    meshes.mkdir(parents=True)
    (meshes / "inside.stl").write_text("solid i\nendsolid i\n")
    (meshes / "link.stl").symlink_to(outside)
    (meshes / "sibling.stl").symlink_to(meshes / "inside.stl")  # a link that stays inside
    share = [tmp_path / "share"]
    check_package_uris(_urdf("package://pkg/meshes/inside.stl"), share)
    check_package_uris(_urdf("package://pkg/meshes/sibling.stl"), share)
    with pytest.raises(RobotLoadError, match="is a link to a file outside its package directory"):
        check_package_uris(_urdf("package://pkg/meshes/link.stl"), share)
