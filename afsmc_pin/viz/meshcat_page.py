"""A meshcat page in headless Chromium: wait until drawn, seek the replay, hide nodes, shoot.

Used to check exports in a real browser and to render the screenshots in the README and docs/img.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

from afsmc_pin.viz.browser import HeadlessChromium
from afsmc_pin.viz.html_export import page_commands

#: Number of meshcat objects drawn under ``/meshcat`` (one per set_object command handled).
_OBJECT_COUNT_JS = """(() => {
  if (typeof viewer === 'undefined' || document.querySelector('canvas') === null) return -1;
  const count = (node) => Object.entries(node.children).reduce(
      (n, [name, child]) => n + (name === '<object>' ? 1 : 0) + count(child), 0);
  const root = viewer.scene_tree.children['meshcat'];
  return root === undefined ? 0 : count(root);
})()"""


class PageAnimation(NamedTuple):
    """The replay animation as the browser loaded it.

    Attributes
    ----------
    frame_counts : keyframes of the first track of each animated node.
    duration : playback length [s].
    """

    frame_counts: list[int]
    duration: float


class MeshcatPage:
    """A meshcat page (an exported file or a live server's URL) open in headless Chromium.

    Parameters
    ----------
    browser : the browser.
    url : ``file://`` URL of an export, or a meshcat server's ``http://127.0.0.1:.../static/``.
    objects : number of objects the page draws; the page counts as loaded once it shows
        them all and a WebGL canvas exists.
    timeout : longest wait for loading [s].
    """

    def __init__(
        self, browser: HeadlessChromium, url: str, objects: int, timeout: float = 60.0
    ) -> None:
        self.browser = browser
        browser.open(url)
        browser.wait_for(f"{_OBJECT_COUNT_JS} >= {int(objects)}", timeout)

    def object_count(self) -> int:
        """Objects drawn under ``/meshcat`` so far."""
        return int(self.browser.evaluate(_OBJECT_COUNT_JS))

    def animation(self) -> PageAnimation:
        """The loaded animation (no frames if the page has none)."""
        value = self.browser.evaluate(
            "[viewer.animator.actions.map(a => a.getClip().tracks[0].times.length),"
            " viewer.animator.duration]"
        )
        return PageAnimation([int(n) for n in value[0]], float(value[1]))

    def show_time(self, clip_time: float) -> None:
        """Pause the animation at ``clip_time`` [s of playback] (the nodes move at once).

        meshcat's seek applies the clip's poses to the nodes and marks the view for drawing:
        the page's own frame loop draws it, or :meth:`screenshot` does.
        """
        self.browser.evaluate(f"viewer.animator.pause(); viewer.animator.seek({float(clip_time)})")

    def set_visible(self, path: Sequence[str], visible: bool) -> None:
        """Show or hide a node, e.g. ``['meshcat', 'afsmc_pin', 'robot']``.

        The view is marked for drawing (drawn by the page's frame loop or :meth:`screenshot`),
        not drawn here: in software WebGL a draw of a meshed robot costs 0.5-1.5 s.
        """
        self.browser.evaluate(
            f"viewer.set_property({json.dumps(list(path))}, 'visible', {json.dumps(visible)});"
            " viewer.set_dirty()"
        )

    def pixel_of(
        self, path: Sequence[str], local_point: Sequence[float] = (0.0, 0.0, 0.0)
    ) -> tuple[float, float]:
        """Where a point of node ``path``'s frame is drawn in the page [px], (right, down).

        Parameters
        ----------
        path : node path, e.g. ``['meshcat', 'afsmc_pin', 'force']``.
        local_point : the point in the node's frame (its scale included).
        """
        x, y, z = (float(value) for value in local_point)
        # What viewer.render() updates before it draws (the camera's controls and projection,
        # every node's world matrix), without drawing.
        value = self.browser.evaluate(
            f"""(() => {{
  viewer.controls.update();
  viewer.camera.updateProjectionMatrix();
  viewer.scene.updateMatrixWorld(true);
  const node = viewer.scene_tree.find({json.dumps(list(path))}).object;
  node.updateMatrixWorld(true);
  const point = node.localToWorld(new node.position.constructor({x}, {y}, {z}));
  point.project(viewer.camera);
  const canvas = viewer.renderer.domElement;
  return [(point.x + 1) / 2 * canvas.clientWidth, (1 - point.y) / 2 * canvas.clientHeight];
}})()"""
        )
        return float(value[0]), float(value[1])

    def screenshot(self, path: str | Path) -> Path:
        """Write what the page shows as a PNG file (drawn first if anything changed)."""
        self.browser.evaluate("if (viewer.needs_render) viewer.render()")
        return self.browser.screenshot(path)


def drawn_objects(html: str) -> int:
    """Number of objects an exported page draws (its set_object commands)."""
    return sum(1 for command in page_commands(html) if command.get("type") == "set_object")


def screenshot_export(
    html: str | Path,
    png: str | Path,
    clip_time: float | None = None,
    window: tuple[int, int] = (1200, 900),
) -> PageAnimation:
    """Render an exported replay at ``clip_time`` (default: its end) to a PNG file.

    Parameters
    ----------
    html : the exported page.
    png : output image.
    clip_time : playback time to show [s]; the end of the animation if None.
    window : image size [px].
    """
    with HeadlessChromium(window=window) as browser:
        objects = drawn_objects(Path(html).read_text(encoding="utf-8"))
        page = MeshcatPage(browser, Path(html).resolve().as_uri(), objects)
        animation = page.animation()
        page.show_time(animation.duration if clip_time is None else clip_time)
        page.screenshot(png)
    return animation
