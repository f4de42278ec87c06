"""The exported replay and the live view in a real browser: headless Chromium, software WebGL.

Each page is shot as it is, then once with each node looked at hidden (the robot, the surface,
an arrow...): the pixels that change when a node is hidden are where the browser drew it. Chromium comes from Debian's
``chromium`` package (``.ci/run`` installs it); without it these tests skip and say why.
"""

from __future__ import annotations

import os
import pty
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from viz_runs import SHORT_DURATION, SHORT_FRAMES, stretched_run

from afsmc_pin.commands.run import EXIT_TASK_MISSED
from afsmc_pin.contacts import Plane
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.simulation.log import load_log
from afsmc_pin.viz import export_html, load_run
from afsmc_pin.viz.browser import CHROMIUM_NAMES, BrowserError, HeadlessChromium, find_chromium
from afsmc_pin.viz.collada import NAMESPACE as COLLADA_NS
from afsmc_pin.viz.frames import select_frames
from afsmc_pin.viz.meshcat_page import _OBJECT_COUNT_JS, MeshcatPage, drawn_objects
from afsmc_pin.viz.meshcat_server import meshcat_viewer
from afsmc_pin.viz.pose_sink import LiveSink
from afsmc_pin.viz.scene import Scene, SceneState

pytestmark = pytest.mark.browser

ROBOT = ["meshcat", "afsmc_pin", "robot"]
SURFACE = ["meshcat", "afsmc_pin", "surface"]
FORCE = ["meshcat", "afsmc_pin", "force"]
DESIRED_FORCE = ["meshcat", "afsmc_pin", "desired_force"]
TOOL_FRAME = ["meshcat", "afsmc_pin", "tool_frame"]
DESIRED_PATH = ["meshcat", "afsmc_pin", "paths", "desired"]
#: A pixel belongs to a drawing if hiding it changes R + G + B by more than this.
CHANGED = 30
WINDOW = (1200, 900)


@pytest.fixture(scope="module")
def browser():
    if find_chromium() is None:
        pytest.skip(
            f"no Chromium on PATH (looked for {', '.join(CHROMIUM_NAMES)}); .ci/run installs "
            "Debian's chromium package"
        )
    try:
        with HeadlessChromium(window=WINDOW) as chromium:
            yield chromium
    except BrowserError as error:
        pytest.skip(f"headless Chromium cannot run here: {error}")


def image(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"), dtype=int)


def drawn_where(
    page: MeshcatPage, path: list[str], shots: Path, name: str, full: np.ndarray | None = None
) -> np.ndarray:
    """Pixels that change when node ``path`` is hidden, (H, W) bool.

    ``full``: the page as it is (node shown), if already shot in this very state: the
    software renderer draws a state to the same pixels each time, so several nodes of one
    view are compared with one shot of it.
    """
    if full is None:
        full = image(page.screenshot(shots / f"{name}_full.png"))
    page.set_visible(path, False)
    hidden = image(page.screenshot(shots / f"{name}_without.png"))
    page.set_visible(path, True)
    return np.abs(full - hidden).sum(axis=2) > CHANGED


def near(mask: np.ndarray, pixel: tuple[float, float], radius: int = 3) -> bool:
    x, y = int(round(pixel[0])), int(round(pixel[1]))
    return bool(
        mask[max(y - radius, 0) : y + radius + 1, max(x - radius, 0) : x + radius + 1].any()
    )


def open_export(browser, html: Path) -> MeshcatPage:
    return MeshcatPage(browser, html.resolve().as_uri(), drawn_objects(html.read_text("utf-8")))


def test_two_link_replay_draws_robot_and_wall_and_plays_every_frame(
    browser, two_link_run, tmp_path
):
    export = export_html(load_run(two_link_run), tmp_path / "two_link.html")
    page = open_export(browser, export.path)
    animation = page.animation()
    # 5 robot visuals, the tool frame, two force arrows, the target
    assert animation.frame_counts == [SHORT_FRAMES] * 9
    assert animation.duration == pytest.approx(SHORT_DURATION)

    nodes = [ROBOT + ["visuals", name] for name in ("base_0", "link1_0", "link1_1", "link2_0")]
    tip = ROBOT + ["visuals", "link2_1"]
    page.show_time(0.0)
    tip_at_start = page.pixel_of(tip)
    page.show_time(animation.duration)
    tip_at_end = page.pixel_of(tip)
    # The tool climbs the wall by x2_d(0.5 s) = 0.5 (1 - e^-0.5) = 0.197 m: the browser moves it.
    assert tip_at_end[1] < tip_at_start[1] - 20

    full = image(page.screenshot(tmp_path / "full.png"))
    robot = drawn_where(page, ROBOT, tmp_path, "robot", full)
    wall = drawn_where(page, SURFACE, tmp_path, "wall", full)
    assert robot.sum() > 5_000 and wall.sum() > 0.1 * wall.size
    for node in [*nodes, tip]:  # every link, joint mass and the base is drawn where FK puts it
        assert near(robot, page.pixel_of(node)), node
    contact = page.pixel_of(FORCE, (0.0, 1.0, 0.0))  # the arrow's tip: the contact point
    x, y = int(contact[0]), int(contact[1])
    around = np.s_[y - 20 : y + 21, x - 20 : x + 21]
    # The tool frame and the force arrows sit on the contact point too, in front of the wall.
    overlays = robot.copy()
    for node, name in ((TOOL_FRAME, "triad"), (FORCE, "force"), (DESIRED_FORCE, "desired")):
        overlays |= drawn_where(page, node, tmp_path, name, full)
    free = ~overlays[around]
    assert wall[around][free].mean() > 0.5  # around the contact point the wall is drawn
    corner = np.s_[:40, :40]
    assert not robot[corner].any() and not wall[corner].any()  # background stays background


def test_panda_replay_draws_its_meshes(browser, panda_run, tmp_path):
    export = export_html(load_run(panda_run), tmp_path / "panda.html")
    assert export.size_bytes > 10e6  # the meshes are in the file
    page = open_export(browser, export.path)
    # 11 links, the tool frame, two force arrows, the target
    assert page.animation().frame_counts == [SHORT_FRAMES] * 15
    page.show_time(SHORT_DURATION)
    full = image(page.screenshot(tmp_path / "full.png"))
    robot = drawn_where(page, ROBOT, tmp_path, "panda", full)
    table = drawn_where(page, SURFACE, tmp_path, "table", full)
    assert robot.sum() > 0.05 * robot.size and table.sum() > 0.1 * table.size
    # Link frames inside their meshes (the DH frame of panda_link3 lies off it, at the elbow).
    for link in ("panda_link0_0", "panda_link4_0", "panda_link5_0", "panda_hand_0"):
        assert near(robot, page.pixel_of(ROBOT + ["visuals", link])), link


def test_the_export_plays_on_its_own_and_stops_on_its_last_frame(browser, two_link_run, tmp_path):
    html = export_html(load_run(two_link_run), tmp_path / "replay.html").path
    page = open_export(browser, html)
    # Nothing drives the page: it plays its animation on its own, and meshcat pauses a clip
    # that has run to its end. Wait for that state of the page itself. (Headless Chromium's
    # --screenshot --virtual-time-budget=8000 shot the first or a middle frame 11 of 12 times
    # at load 11-18: virtual time ran out while the loaded machine had rendered few frames.)
    animator = "viewer.animator"
    browser.wait_for(
        f"{animator}.duration > 0 && !{animator}.playing"
        f" && {animator}.mixer.time >= {animator}.duration",
        timeout=60,
    )
    played = image(browser.screenshot(tmp_path / "played.png"))
    page.show_time(0.0)
    start = image(page.screenshot(tmp_path / "start.png"))
    page.show_time(SHORT_DURATION)
    end = image(page.screenshot(tmp_path / "end.png"))
    assert (np.abs(played - end).sum(axis=2) > CHANGED).sum() < 50
    assert (np.abs(played - start).sum(axis=2) > CHANGED).sum() > 500


def test_run_viz_shows_the_run_live(browser, two_link_run, tmp_path):
    # two_link_run (the same experiment, in this process) leaves its kernels in the disk
    # cache: the run below loads them instead of compiling for a minute on a cold cache
    # (which, on a busy machine, ran past the 60 s this test gave the run: a flaky test).
    out = tmp_path / "live"
    terminal, terminal_side = pty.openpty()  # from a terminal the run waits for Enter
    process = subprocess.Popen(
        [sys.executable, "-m", "afsmc_pin.cli", "run", "--viz", "--quiet", "--no-plots",
         "--set", "simulation.duration=0.3", "--out", str(out)],
        stdin=terminal_side, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    os.close(terminal_side)
    try:
        assert process.stdout is not None
        # Read up to the prompt line: communicate() below reads the pipe itself and would
        # miss what readline() has buffered.
        lines = [process.stdout.readline() for _ in range(3)]
        assert "press Enter to start the run" in lines[2], lines
        url = re.search(
            r"live view at (http://127\.0\.0\.1:\d+/static/) \(at 1 x real time\)", lines[1]
        )
        assert url, lines
        # 5 visuals, wall, two arrows (2 each), the triad (3), target, the desired path
        page = MeshcatPage(browser, url.group(1), objects=15)
        os.write(terminal, b"\n")
        stdout, stderr = process.communicate(timeout=300)
    finally:
        os.close(terminal)
        if process.poll() is None:
            process.kill()
    assert process.returncode == EXIT_TASK_MISSED, stderr  # a short run: force still rising
    assert "results in" in stdout
    # The viewer stopped only once the browser had read every frame (a ping it answered):
    # killed 1 s after the last frame instead, it left the browser megabytes behind at load
    # 10, and the page did not show the last state within 30 s (2 of 10 runs).
    assert "had not received the last frames" not in stderr, stderr
    # The page shows the run's last logged state, and the two paths. The process has ended,
    # and the browser has read everything, but a busy one may still be handling it: wait for
    # it (up to 30 s) rather than read the page at once.
    arrays, _ = load_log(out / "log.npz")
    tip = f"viewer.scene_tree.find({ROBOT + ['visuals', 'link2_1']!r}).object.matrix.elements"
    expected = [float(x) for x in arrays["position_world"][-1]]
    browser.wait_for(
        f"(() => {{ const m = {tip}; const e = {expected!r};"
        " return [12, 13, 14].every((i, k) => Math.abs(m[i] - e[k]) < 1e-6); })()",
        timeout=30,
    )
    browser.wait_for(f"{_OBJECT_COUNT_JS} == 16", timeout=30)
    matrix = browser.evaluate(tip)
    np.testing.assert_allclose(matrix[12:15], arrays["position_world"][-1], atol=1e-6)
    assert page.object_count() == 16  # and the actual path
    robot = drawn_where(page, ROBOT, tmp_path, "live")
    assert robot.sum() > 5_000


def test_ten_second_export_loads_with_all_its_frames(browser, two_link_run, tmp_path):
    ten_seconds = stretched_run(two_link_run, tmp_path / "ten", duration=10.0, period=2e-4)
    export = export_html(load_run(ten_seconds), tmp_path / "ten.html")
    page = open_export(browser, export.path)
    animation = page.animation()
    assert animation.frame_counts == [301] * 9 and animation.duration == pytest.approx(10.0)


def cubes_collada(geometries: list[list[tuple[float, float, float]]], size: float) -> str:
    """COLLADA document: one geometry (and node) per list, one material group per cube in it."""
    corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]) - 0.5
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    triangles = [(a, b, c) for a, b, c, d in quads] + [(a, c, d) for a, b, c, d in quads]
    meshes, nodes = [], []
    for g, centers in enumerate(geometries):
        positions = np.vstack([np.asarray(center) + size * corners for center in centers])
        values = " ".join(f"{value:g}" for value in positions.ravel())
        groups = "".join(
            f'<triangles material="m{g}{k}" count="{len(triangles)}"><input semantic="VERTEX" '
            f'source="#v{g}" offset="0"/><p>{" ".join(str(8 * k + i) for t in triangles for i in t)}'
            "</p></triangles>"
            for k in range(len(centers))
        )
        meshes.append(
            f'<geometry id="g{g}"><mesh><source id="p{g}"><float_array id="a{g}" '
            f'count="{positions.size}">{values}</float_array><technique_common><accessor '
            f'source="#a{g}" count="{len(positions)}" stride="3"><param name="X" type="float"/>'
            '<param name="Y" type="float"/><param name="Z" type="float"/></accessor>'
            f'</technique_common></source><vertices id="v{g}"><input semantic="POSITION" '
            f'source="#p{g}"/></vertices>{groups}</mesh></geometry>'
        )
        nodes.append(f'<node id="n{g}"><instance_geometry url="#g{g}"/></node>')
    return (
        f'<?xml version="1.0" encoding="utf-8"?><COLLADA xmlns="{COLLADA_NS}" version="1.4.1">'
        '<asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>'
        f"<library_geometries>{''.join(meshes)}</library_geometries>"
        f'<library_visual_scenes><visual_scene id="s">{"".join(nodes)}</visual_scene>'
        '</library_visual_scenes><scene><instance_visual_scene url="#s"/></scene></COLLADA>'
    )


def assert_mesh_drawn_at(browser, directory: Path, mesh: str, centers: list) -> None:
    """A one-link robot whose visual is ``directory/mesh``: the browser draws every center."""
    urdf = directory / "cubes.urdf"
    urdf.write_text(
        '<robot name="cubes"><link name="base"/><link name="body"><inertial><mass value="1"/>'
        '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
        f'<visual><geometry><mesh filename="{mesh}"/></geometry></visual></link>'
        '<joint name="hinge" type="revolute"><parent link="base"/><child link="body"/>'
        '<axis xyz="0 0 1"/><limit effort="1" velocity="1" lower="-1" upper="1"/></joint></robot>',
        encoding="utf-8",
    )
    robot = RobotModel.from_urdf(urdf)
    q = np.zeros(1)
    with meshcat_viewer() as viewer:
        scene = Scene.framing(
            viewer, robot, Plane([0, 0, -0.5], [0, 0, 1]), q[None], np.array(centers), 0.0
        )
        scene.place(LiveSink(viewer), SceneState(q, np.zeros(3), np.zeros(3), np.zeros(3)))
        html = directory / "cubes.html"
        html.write_text(viewer.static_html(), encoding="utf-8")
    page = open_export(browser, html)
    robot_pixels = drawn_where(page, ROBOT, directory, Path(mesh).suffix[1:])
    node = ["meshcat", *scene.robot_nodes[0].split("/")]
    for center in centers:
        assert near(robot_pixels, page.pixel_of(node, center)), center


def test_the_tool_frame_both_forces_and_the_desired_path_on_the_ball_are_drawn(
    browser, ball_run, tmp_path
):
    """Issue 23: the triad, the desired and measured force, the desired path on the surface."""
    run = load_run(ball_run)
    page = open_export(browser, export_html(run, tmp_path / "ball.html").path)
    # The last frame but one (seeking to the clip's very end rewinds a finished clip).
    frames = select_frames(run.t)
    row = int(frames.indices[-2])
    page.show_time(float(frames.times[-2] - frames.times[0]))
    # The triad sits on the task frame and its z axis is along the ball's inward normal (the
    # reference turned the tool with the surface; the log's tool0 is where FK puts it).
    world_matrix = (
        f"(() => {{ const node = viewer.scene_tree.find({TOOL_FRAME!r}).object;"
        " node.updateMatrix(); return node.matrix.elements; })()"
    )
    matrix = np.array(browser.evaluate(world_matrix)).reshape(4, 4).T
    np.testing.assert_allclose(matrix[:3, 3], run.position_world[row], atol=1e-6)
    inward = -run.surface.normal_at(run.position_world[row])
    assert np.degrees(np.arccos(matrix[:3, 2] @ inward)) < 1.0
    assert np.degrees(np.arccos(inward @ [0.0, 0.0, -1.0])) > 5.0  # it did turn
    full = image(page.screenshot(tmp_path / "full.png"))
    for name in "xyz":
        axis = TOOL_FRAME + [name]
        drawn = drawn_where(page, axis, tmp_path, f"triad_{name}", full)
        assert drawn.sum() > 30, name
        # The rod is drawn where it is: near its outer half (the inner one may be in the wrist).
        length = browser.evaluate(
            f"viewer.scene_tree.find({axis!r}).object.children[0].geometry.parameters.height"
        )
        outer = [page.pixel_of(axis, (0.0, f * length, 0.0)) for f in (0.1, 0.25, 0.4)]
        assert any(near(drawn, pixel) for pixel in outer), name
    # Both arrows end at the contact point, pointing into the ball along the tool, so the
    # wrist hides them: they are looked at with the robot hidden. The desired one
    # (F_d = 10 N) is wider and translucent, the measured one seen through it.
    # The desired path is looked at with the robot hidden too.
    page.set_visible(ROBOT, False)
    no_robot = image(page.screenshot(tmp_path / "no_robot.png"))
    measured = drawn_where(page, FORCE, tmp_path, "force", no_robot)
    desired = drawn_where(page, DESIRED_FORCE, tmp_path, "desired_force", no_robot)
    path = drawn_where(page, DESIRED_PATH, tmp_path, "desired_path", no_robot)
    page.set_visible(ROBOT, True)
    assert measured.sum() > 50 and desired.sum() > 50
    for arrow, mask in ((FORCE, measured), (DESIRED_FORCE, desired)):
        assert near(mask, page.pixel_of(arrow, (0.0, 0.9, 0.0)), radius=4), arrow
    # The desired path: drawn, and on the ball (its points are the log's x_d, on the sphere).
    assert path.sum() > 30
    along = [
        run.desired_world[i] for i in np.linspace(len(run.t) // 2, len(run.t) - 1, 5, dtype=int)
    ]
    # Seen edge-on at the top of the ball: most of these points show the tube.
    assert sum(near(path, page.pixel_of(DESIRED_PATH, point)) for point in along) >= 3
    np.testing.assert_allclose(
        np.linalg.norm(run.desired_world - run.surface.center, axis=1), 0.3, atol=1e-6
    )


def test_every_material_group_of_a_collada_mesh_is_drawn(browser, tmp_path):
    # Two nodes, the first with two material groups: meshcat's viewer merges the nodes' meshes
    # and, given the file as it is, loses the first node's cubes (afsmc_pin/viz/collada.py).
    geometries = [[(0.0, 0.0, 0.0), (0.3, 0.0, 0.0)], [(0.0, 0.0, 0.3)]]
    centers = [center for cubes in geometries for center in cubes]
    (tmp_path / "cubes.dae").write_text(cubes_collada(geometries, 0.1), encoding="utf-8")
    assert_mesh_drawn_at(browser, tmp_path, "cubes.dae", centers)


def cubes_obj(centers: list[tuple[float, float, float]], size: float, textured: list[bool]) -> str:
    """OBJ document: one object per cube; the ``textured`` ones have texture coordinates."""
    corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]) - 0.5
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    lines, texture = [], 0
    for k, (center, with_uv) in enumerate(zip(centers, textured, strict=True)):
        lines.append(f"o cube{k}")
        lines += [f"v {x:g} {y:g} {z:g}" for x, y, z in np.asarray(center) + size * corners]
        if with_uv:
            lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1"]
        for quad in quads:
            vertices = [8 * k + i + 1 for i in quad]
            if with_uv:
                lines.append(
                    "f " + " ".join(f"{v}/{texture + j + 1}" for j, v in enumerate(vertices))
                )
            else:
                lines.append("f " + " ".join(str(v) for v in vertices))
        texture += 4 if with_uv else 0
    return "\n".join(lines) + "\n"


def test_every_object_of_an_obj_mesh_is_drawn(browser, tmp_path):
    # Objects with and without texture coordinates: meshcat's viewer cannot merge them and,
    # given the file as it is, draws none (pybullet_data's Panda link6.obj: afsmc_pin/viz/obj_mesh.py).
    centers = [(0.0, 0.0, 0.0), (0.3, 0.0, 0.0), (0.0, 0.0, 0.3)]
    (tmp_path / "cubes.obj").write_text(cubes_obj(centers, 0.1, [True, False, True]))
    assert_mesh_drawn_at(browser, tmp_path, "cubes.obj", centers)
