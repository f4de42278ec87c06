"""Wavefront OBJ meshes rewritten so that meshcat's viewer draws every object of them.

meshcat's viewer loads an OBJ file with three.js's OBJLoader (one geometry per ``o``/``g``
object) and merges the geometries into one (``mergeBufferGeometries``). The merge fails, and
the whole file is dropped, when some objects have texture coordinates and others do not:
pybullet_data's Panda ``link6.obj`` (17 objects) then draws nothing, with only a line in the
browser console (``mergeBufferGeometries() failed ... "uv" attribute``). The viewer colours
meshes by material, never by texture, so :func:`without_texture_coordinates` drops every
texture coordinate: all objects then have the same attributes and merge.
"""

from __future__ import annotations

import re

#: An object or group line of an OBJ file.
_OBJECT = re.compile(r"^[og]\s", re.MULTILINE)
#: A texture coordinate line.
_TEXTURE = re.compile(r"^vt\s.*(?:\n|$)", re.MULTILINE)
#: A face line (its vertices are ``v``, ``v/vt``, ``v/vt/vn`` or ``v//vn``).
_FACE = re.compile(r"^f\s.*$", re.MULTILINE)


def _vertex_without_texture(vertex: str) -> str:
    parts = vertex.split("/")
    if len(parts) == 1:
        return vertex
    if len(parts) == 2:
        return parts[0]
    return f"{parts[0]}//{parts[2]}" if parts[2] else parts[0]


def without_texture_coordinates(text: str) -> str | None:
    """The OBJ document ``text`` without texture coordinates, or None if nothing needs it.

    Nothing needs it when the file has at most one object, or no texture coordinates.
    """
    if len(_OBJECT.findall(text)) < 2 or not _TEXTURE.search(text):
        return None
    text = _TEXTURE.sub("", text)

    def face(match: re.Match[str]) -> str:
        vertices = match.group(0).split()[1:]
        return "f " + " ".join(_vertex_without_texture(vertex) for vertex in vertices)

    return _FACE.sub(face, text)
