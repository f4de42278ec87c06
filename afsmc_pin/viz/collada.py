"""COLLADA (.dae) meshes rewritten so that meshcat's viewer draws them whole.

meshcat's viewer merges the meshes of a COLLADA file's nodes into one geometry with one
group per node (``merge_geometries`` in its ``index.js``); a node whose mesh holds several
``<triangles>`` groups (one per material) then loses some of them: example-robot-data's UR5
loses the grey bodies of its shoulder, upper arm and wrists. :func:`split_material_groups`
rewrites such a file so that every group is a geometry of its own, instanced where the
original was, with the same material binding. The viewer also ignores the file's
``<unit meter="...">`` (the merge reads the nodes' matrices, not the scale the loader puts
on the scene): ROS-Industrial's KUKA KR210 meshes are in inches and were drawn 39 times too
large. :func:`unit_scale` reads it, and the scene multiplies the mesh's scale by it.
"""

from __future__ import annotations

import copy
import hashlib
import os
import re
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

from afsmc_pin.exceptions import RobotLoadError
from afsmc_pin.output_files import atomic_open, atomic_write_text
from afsmc_pin.viz.obj_mesh import without_texture_coordinates
from afsmc_pin.viz.stl_mesh import with_face_normals

NAMESPACE = "http://www.collada.org/2005/11/COLLADASchema"
#: Primitive elements of a COLLADA <mesh>, each bound to one material.
PRIMITIVES = {f"{{{NAMESPACE}}}{name}" for name in ("triangles", "polylist", "polygons")}
#: Where rewritten files are kept (one per source file content): one directory per user,
#: private to them (see :func:`cache_dir`).
CACHE_DIR = Path(tempfile.gettempdir()) / f"afsmc_pin_collada-{os.getuid()}"
#: The ``<unit>`` element of a COLLADA ``<asset>`` (near the top of the file).
_UNIT = re.compile(r"<unit\b[^>]*\bmeter\s*=\s*[\"']([^\"']+)[\"']")
#: How far into a file its ``<asset>`` is looked for [bytes].
ASSET_BYTES = 65536


def _tag(name: str) -> str:
    return f"{{{NAMESPACE}}}{name}"


def split_material_groups(text: str) -> str | None:
    """The COLLADA document ``text`` with one primitive group per geometry.

    None if it already has that, or if it uses textures (their relative paths would break in
    a rewritten copy).
    """
    ET.register_namespace("", NAMESPACE)
    root = ET.fromstring(text)
    if root.find(f".//{_tag('library_images')}/{_tag('image')}") is not None:
        return None
    library = root.find(_tag("library_geometries"))
    if library is None:
        return None
    parts: dict[str, list[str]] = {}
    for geometry in list(library):
        mesh = geometry.find(_tag("mesh"))
        groups = [] if mesh is None else [child for child in mesh if child.tag in PRIMITIVES]
        if len(groups) < 2:
            continue
        position = list(library).index(geometry)
        library.remove(geometry)
        identifier = geometry.get("id", "")
        parts[identifier] = []
        for index in range(len(groups)):
            part = copy.deepcopy(geometry)
            part_id = f"{identifier}-part{index}"
            part.set("id", part_id)
            for part_mesh in part.iter(_tag("mesh")):
                for other, group in enumerate([c for c in part_mesh if c.tag in PRIMITIVES]):
                    if other != index:
                        part_mesh.remove(group)
            library.insert(position + index, part)
            parts[identifier].append(part_id)
    if not parts:
        return None
    parents = {child: parent for parent in root.iter() for child in parent}
    for instance in list(root.iter(_tag("instance_geometry"))):
        split = parts.get(instance.get("url", "").lstrip("#"))
        if split is None:
            continue
        parent = parents[instance]
        position = list(parent).index(instance)
        parent.remove(instance)
        for index, part_id in enumerate(split):
            part = copy.deepcopy(instance)
            part.set("url", f"#{part_id}")
            parent.insert(position + index, part)
    return ET.tostring(root, encoding="unicode", xml_declaration=True)


def unit_scale(path: str | Path) -> float:
    """Metres per unit of a COLLADA file's coordinates (its ``<unit meter>``; 1 without it).

    1 for any other file, and for a unit that is not a positive finite number.
    """
    path = Path(path)
    if path.suffix.lower() != ".dae":
        return 1.0
    with open(path, "rb") as file:
        head = file.read(ASSET_BYTES).decode("utf-8", errors="replace")
    asset = head.split("</asset>", 1)[0] if "</asset>" in head else ""
    match = _UNIT.search(asset)
    try:
        meters = float(match.group(1)) if match else 1.0
    except ValueError:
        return 1.0
    return meters if 0.0 < meters < float("inf") else 1.0


def cache_dir() -> Path:
    """:data:`CACHE_DIR`, created private (mode 0700); refused if another user owns it.

    The shared temporary directory is writable by everyone: a cache directory someone else
    created there could hold files they wrote, which an export would embed.
    """
    CACHE_DIR.mkdir(mode=0o700, parents=True, exist_ok=True)
    status = CACHE_DIR.lstat()
    if CACHE_DIR.is_symlink() or status.st_uid != os.getuid() or status.st_mode & 0o077:
        raise RobotLoadError(
            f"the mesh cache '{CACHE_DIR}' is not a private directory of this user (owner uid "
            f"{status.st_uid}, mode {oct(status.st_mode & 0o777)}): remove it"
        )
    return CACHE_DIR


def drawable_mesh_path(path: str | Path) -> Path:
    """``path``, or a rewritten copy of it if meshcat would draw it in part.

    COLLADA files with several material groups in a node (:func:`split_material_groups`),
    OBJ files whose objects differ in texture coordinates
    (:func:`~afsmc_pin.viz.obj_mesh.without_texture_coordinates`), binary STL files with
    zero facet normals (:func:`~afsmc_pin.viz.stl_mesh.with_face_normals`).
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".stl":
        return _cached_stl(path)
    if suffix not in (".dae", ".obj"):
        return path
    text = path.read_text(encoding="utf-8", errors="replace")
    if suffix == ".dae":
        rewritten = split_material_groups(text)
    else:
        rewritten = without_texture_coordinates(text)
    if rewritten is None:
        return path
    digest = hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]
    target = cache_dir() / f"{path.stem}-{digest}{suffix}"
    if not target.is_file():
        # A unique temporary name: concurrent exports of the same mesh do not collide, and
        # the rename makes the cached file appear whole.
        atomic_write_text(target, rewritten)
    return target


def _cached_stl(path: Path) -> Path:
    if not path.is_file():
        return path
    data = path.read_bytes()
    rewritten = with_face_normals(data)
    if rewritten is None:
        return path
    target = cache_dir() / f"{path.stem}-{hashlib.sha256(data).hexdigest()[:16]}{path.suffix}"
    if not target.is_file():
        with atomic_open(target) as file:
            file.write(rewritten)
    return target
