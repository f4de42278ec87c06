"""Mesh files a viewer may read: inside their package, and of a bounded size.

A run directory or URDF may come from someone else, and ``viz --html`` embeds every mesh it
reads in the exported page: a ``package://pkg/../../x`` URI must not reach a file outside
the package directory, nor may a file inside it that is a symbolic link to one outside
(paths are compared after resolving links), and a huge file must not be read whole.
"""

from __future__ import annotations

import posixpath
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

from afsmc_pin.exceptions import RobotLoadError

#: Largest mesh file a viewer reads [bytes] (the panda's largest is about 2.3 MB).
MAX_MESH_BYTES = 64 * 2**20


def check_package_uris(urdf_xml: str, package_dirs: Sequence[str | Path] = ()) -> None:
    """Raise :class:`RobotLoadError` if a ``package://`` mesh URI leaves its package.

    ``package://pkg/a/b.dae`` must name a file under ``pkg``: after normalisation its path
    still starts with ``pkg/`` (``package://pkg/../../x`` does not), and in every directory
    of ``package_dirs`` where ``pkg/a/b.dae`` exists, it resolves (symbolic links followed)
    to a file inside that directory's resolved ``pkg``.
    """
    try:
        root = ET.fromstring(urdf_xml)
    except ET.ParseError as error:
        raise RobotLoadError(f"the URDF is not valid XML: {error}") from None
    for mesh in root.iter("mesh"):
        uri = mesh.get("filename", "")
        if not uri.startswith("package://"):
            continue
        rest = uri.removeprefix("package://")
        package = rest.split("/", 1)[0]
        normalised = posixpath.normpath(rest)
        if not package or package == ".." or not normalised.startswith(f"{package}/"):
            raise RobotLoadError(
                f"mesh '{uri}' leaves its package directory '{package}' (a package:// URI "
                "must name a file inside its package)"
            )
        for directory in package_dirs:
            candidate = Path(directory) / normalised
            if not (candidate.exists() or candidate.is_symlink()):
                continue
            package_root = (Path(directory) / package).resolve()
            if not candidate.resolve().is_relative_to(package_root):
                raise RobotLoadError(
                    f"mesh '{uri}' is a link to a file outside its package directory "
                    f"'{package_root}' (found in '{directory}'): a package:// mesh must stay "
                    "inside its package"
                )


def check_mesh_size(path: str | Path) -> None:
    """Raise :class:`RobotLoadError` if the mesh file ``path`` is over :data:`MAX_MESH_BYTES`.

    A path that is not a file (Pinocchio names primitives ``BOX``, ``SPHERE``...) passes.
    """
    if not Path(path).is_file():
        return
    size = Path(path).stat().st_size
    if size > MAX_MESH_BYTES:
        raise RobotLoadError(
            f"mesh '{path}' is {size / 2**20:.1f} MiB; a viewer reads meshes of at most "
            f"{MAX_MESH_BYTES / 2**20:.0f} MiB"
        )
