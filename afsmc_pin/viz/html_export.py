"""Self-contained HTML export of a replay: meshcat's static page with the animation in it.

The page embeds meshcat's viewer script (about 0.85 MB), every drawing command (meshes
included) and the animation as base64 msgpack, so it plays offline in any browser.
"""

from __future__ import annotations

import base64
import re
from pathlib import Path
from typing import Any, NamedTuple

import umsgpack

from afsmc_pin.output_files import atomic_write_text, output_errors
from afsmc_pin.viz.frames import DEFAULT_FPS
from afsmc_pin.viz.meshcat_server import meshcat_viewer
from afsmc_pin.viz.replay import Replay, show_run
from afsmc_pin.viz.run_data import RunData

_COMMAND = re.compile(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)")


class HtmlExport(NamedTuple):
    """A written export.

    Attributes
    ----------
    path : the HTML file.
    size_bytes : its size [bytes].
    replay : what was drawn (frames, speed, scene).
    """

    path: Path
    size_bytes: int
    replay: Replay


class AnimationClip(NamedTuple):
    """One animated node of an exported page, as the browser will read it.

    Attributes
    ----------
    path : meshcat node path.
    fps : the clip's frame rate (frames per second of playback).
    frame_count : keyframes of each track.
    tracks : animated properties (``.position``, ``.quaternion``, ``.scale``).
    duration : playback length [s].
    """

    path: str
    fps: float
    frame_count: int
    tracks: tuple[str, ...]
    duration: float


def export_html(
    run: RunData,
    path: str | Path,
    fps: float = DEFAULT_FPS,
    speed: float = 1.0,
    meshes: bool = True,
) -> HtmlExport:
    """Write the replay of ``run`` as one self-contained HTML file.

    Parameters
    ----------
    run : the loaded run.
    path : output file (parent directories are created).
    fps : frames per simulated second [1/s].
    speed : playback speed, simulated seconds per second of playback.
    meshes : draw the URDF's visual meshes (False: joints and links as spheres and rods).
    """
    path = Path(path)
    with meshcat_viewer() as viewer:
        replay = show_run(viewer, run, fps, speed, meshes=meshes)
        html = viewer.static_html()
    with output_errors(path):
        path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, html)
    return HtmlExport(path, path.stat().st_size, replay)


def page_commands(html: str) -> list[dict[str, Any]]:
    """The meshcat commands embedded in an exported page, decoded, in page order."""
    return [umsgpack.unpackb(base64.b64decode(data)) for data in _COMMAND.findall(html)]


def exported_animation(html: str) -> list[AnimationClip]:
    """The animation clips of an exported page (empty if it has none)."""
    clips = []
    for command in page_commands(html):
        if command.get("type") != "set_animation":
            continue
        for animation in command["animations"]:
            clip = animation["clip"]
            tracks = clip["tracks"]
            counts = {len(track["keys"]) for track in tracks}
            last = max((track["keys"][-1]["time"] for track in tracks if track["keys"]), default=0)
            clips.append(
                AnimationClip(
                    path=animation["path"],
                    fps=float(clip["fps"]),
                    frame_count=max(counts, default=0),
                    tracks=tuple(track["name"] for track in tracks),
                    duration=float(last) / float(clip["fps"]),
                )
            )
    return clips
