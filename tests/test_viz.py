"""The meshcat viewer without a browser: frames, scene, HTML export, live view, ``afsmc-pin viz``."""

from __future__ import annotations

import re
import shutil
import signal
import subprocess
import sys
import urllib.request

import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
import pytest
from viz_runs import SHORT_DURATION, SHORT_FRAMES, stretched_run

from afsmc_pin.cli import main
from afsmc_pin.commands.run import EXIT_TASK_MISSED
from afsmc_pin.contacts import Cylinder, Plane, Sphere
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import load_config
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.runs.run import simulate_experiment
from afsmc_pin.simulation.log import load_log, save_log
from afsmc_pin.viz import LiveView, export_html, load_run
from afsmc_pin.viz.camera import SceneExtent
from afsmc_pin.viz.frames import select_frames
from afsmc_pin.viz.html_export import exported_animation, page_commands
from afsmc_pin.viz.meshcat_server import meshcat_viewer
from afsmc_pin.viz.replay import check_speed
from afsmc_pin.viz.run_data import desired_world_positions
from afsmc_pin.viz.shapes import tube_mesh
from afsmc_pin.viz.surface_drawing import surface_patch

ROBOT_NODES = "/meshcat/afsmc_pin/robot/visuals/"


# --- frames -------------------------------------------------------------------------------


def test_frames_are_the_rows_nearest_each_frame_time():
    t = np.arange(5001) * 2e-4  # 1 s at the paper's control period
    frames = select_frames(t, fps=30.0)
    assert len(frames.indices) == 31 and frames.fps == 30.0
    np.testing.assert_allclose(frames.times, np.arange(31) / 30.0, atol=1e-4)
    assert frames.indices[-1] == 5000
    uneven = np.array([0.0, 0.01, 0.05, 0.09, 0.1])
    np.testing.assert_array_equal(select_frames(uneven, fps=20.0).indices, [0, 2, 4])


def test_long_runs_get_a_lower_frame_rate_and_at_most_max_frames():
    t = np.arange(0, 1000.0 + 1e-9, 0.01)
    frames = select_frames(t, fps=30.0, max_frames=3001)
    assert len(frames.indices) == 3001
    assert frames.fps == pytest.approx(3.0)


@pytest.mark.parametrize("bad", [0.0, -1.0, np.nan, np.inf])
def test_bad_frame_rate_and_speed_are_config_errors(bad):
    with pytest.raises(ConfigError, match="--fps"):
        select_frames(np.linspace(0, 1, 11), fps=bad)
    with pytest.raises(ConfigError, match="--speed"):
        check_speed(bad)


def test_desired_path_takes_task_axes_from_x_d_and_the_rest_from_the_actual_path():
    actual = np.array([[0.6, 0.1, 0.0], [0.61, 0.1, 0.2]])
    x_d = np.array([[0.61, 0.0], [0.61, 0.25]])
    desired = desired_world_positions(x_d, ["x", "z"], actual)
    np.testing.assert_allclose(desired, [[0.61, 0.1, 0.0], [0.61, 0.1, 0.25]])


# --- geometry -----------------------------------------------------------------------------


def test_tube_surrounds_its_polyline_at_its_radius():
    points = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
    mesh = tube_mesh(points, radius=0.01, sides=8)
    assert mesh is not None
    rings = mesh.vertices.reshape(3, 8, 3)
    distances = np.linalg.norm(rings - points[:, None, :], axis=2)
    np.testing.assert_allclose(distances, 0.01, rtol=1e-9)
    assert mesh.faces.shape == (2 * 2 * 8, 3) and mesh.faces.max() == 23
    assert tube_mesh(np.zeros((5, 3)), radius=0.01) is None  # no length: nothing to draw


def test_plane_sphere_and_cylinder_are_drawn_where_they_are():
    extent = SceneExtent(np.array([0.3, 0.0, 0.2]), 0.5)
    plane = surface_patch(Plane([0.61, 0, 0], [-1, 0, 0]), extent)
    assert isinstance(plane.geometry, mg.Box)
    np.testing.assert_allclose(plane.pose[:3, 1], [-1, 0, 0], atol=1e-12)  # slab thickness along n
    assert plane.pose[0, 3] > 0.61  # on the material side, face on the plane
    assert plane.pose[0, 3] - 0.5 * plane.geometry.lengths[1] == pytest.approx(0.61)

    sphere = surface_patch(Sphere([0.5, 0, 0.3], 0.2), extent)
    assert isinstance(sphere.geometry, mg.Sphere) and sphere.geometry.radius == 0.2
    np.testing.assert_allclose(sphere.pose[:3, 3], [0.5, 0, 0.3])

    cylinder = surface_patch(Cylinder([0.8, 0, 0], [0, 1, 0], 0.15), extent)
    assert isinstance(cylinder.geometry, mg.Cylinder) and cylinder.geometry.radiusTop == 0.15
    np.testing.assert_allclose(cylinder.pose[:3, 1], [0, 1, 0], atol=1e-12)  # along the axis
    np.testing.assert_allclose(cylinder.pose[:3, 3], [0.8, 0, 0], atol=1e-12)  # nearest extent


# --- HTML export --------------------------------------------------------------------------


def test_export_animates_robot_force_and_target_in_step_with_the_log(two_link_run, tmp_path):
    run = load_run(two_link_run)
    export = export_html(run, tmp_path / "replay.html", speed=2.0)
    html = export.path.read_text(encoding="utf-8")
    # Self-contained: nothing is fetched from anywhere.
    assert re.search(r"""(src|href)\s*=\s*["']?(https?:|//)""", html) is None
    clips = {clip.path: clip for clip in exported_animation(html)}
    robot = [path for path in clips if path.startswith(ROBOT_NODES)]
    assert len(robot) == 5  # base box, two link cylinders, two masses
    assert {"/meshcat/afsmc_pin/force", "/meshcat/afsmc_pin/target"} <= set(clips)
    for clip in clips.values():
        assert clip.frame_count == SHORT_FRAMES
        assert clip.duration == pytest.approx(SHORT_DURATION / 2.0)  # played at twice real time
    assert ".scale" in clips["/meshcat/afsmc_pin/force"].tracks

    animation = next(c for c in page_commands(html) if c["type"] == "set_animation")
    tracks = {
        (entry["path"], track["name"]): track["keys"]
        for entry in animation["animations"]
        for track in entry["clip"]["tracks"]
    }
    rows = export.replay.frames.indices
    # The tip mass sits at the task frame: its keyframes are the logged positions.
    tip = np.array([key["value"] for key in tracks[(ROBOT_NODES + "link2_1", ".position")]])
    np.testing.assert_allclose(tip, run.position_world[rows], atol=1e-9)
    # Keyframe k is at simulated time t_k (clip frames at fps x speed).
    times = np.array([key["time"] for key in tracks[(ROBOT_NODES + "link2_1", ".position")]])
    np.testing.assert_allclose(times / 30.0, run.t[rows] - run.t[0], atol=1e-9)
    # The arrow's length is |F| times one scale.
    length = np.array([key["value"][1] for key in tracks[("/meshcat/afsmc_pin/force", ".scale")]])
    magnitude = np.linalg.norm(run.wrench[rows], axis=1)
    pushing = magnitude > 1.0
    assert pushing.sum() >= 10
    np.testing.assert_allclose(
        length[pushing] / magnitude[pushing], export.replay.scene.force_scale, rtol=1e-9
    )
    drawn = {c["path"] for c in page_commands(html) if c["type"] == "set_object"}
    assert {"/meshcat/afsmc_pin/paths/desired", "/meshcat/afsmc_pin/paths/actual"} <= drawn
    assert "/meshcat/afsmc_pin/surface" in drawn


def test_panda_export_embeds_its_meshes_and_a_10s_run_stays_under_30MB(panda_run, tmp_path):
    ten_seconds = stretched_run(panda_run, tmp_path / "panda_10s", duration=10.0, period=1e-3)
    export = export_html(load_run(ten_seconds), tmp_path / "panda.html")
    assert len(export.replay.frames.indices) == 301
    assert export.size_bytes < 30e6
    commands = page_commands(export.path.read_text(encoding="utf-8"))
    meshes = [
        c["object"]["object"]
        for c in commands
        if c["type"] == "set_object" and c["path"].startswith(ROBOT_NODES)
    ]
    assert len(meshes) == 11  # links 0-7, hand, two fingers
    assert all(m["type"] == "_meshfile_object" and len(m["data"]) > 10_000 for m in meshes)


# --- live view ----------------------------------------------------------------------------


class FakeClock:
    """A wall clock that only advances when the view sleeps."""

    def __init__(self) -> None:
        self.now = 0.0
        self.slept = 0.0

    def __call__(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.now += seconds
        self.slept += seconds


@pytest.mark.parametrize("speed", [1.0, 4.0, None])
def test_live_view_paces_the_run_and_shows_where_the_robot_is(speed):
    config, base_dir = load_config(None, ["simulation.duration=0.2"])
    experiment = build_experiment(config, base_dir)
    clock = FakeClock()
    with meshcat_viewer() as viewer:
        view = LiveView(viewer, experiment, speed, fps=30.0, clock=clock, sleep=clock.sleep)
        result = simulate_experiment(experiment, None, plots=False, on_step=view)
        view.finish()
        commands = page_commands(viewer.static_html())
    if speed is None:
        assert clock.slept == 0.0
        assert view.frames_sent == 2  # the clock never moved: the first row, then the last
    else:
        wall = 0.2 / speed
        assert clock.slept == pytest.approx(wall, rel=1e-9)  # simulated time / speed
        # A frame at most every 1/30 s of wall time (each at the first row after the interval,
        # so they drift by up to one control period), and the last row.
        assert view.frames_sent - 1 in (np.floor(wall * 30.0), np.floor(wall * 30.0) + 1)
    # The server holds the last row's placement of every robot visual.
    q_last = result.arrays["q"][-1]
    scene = view.scene
    data, geometry_data = scene.robot.model.createData(), scene.visual_model.createData()
    pin.forwardKinematics(scene.robot.model, data, q_last)
    pin.updateGeometryPlacements(scene.robot.model, data, scene.visual_model, geometry_data)
    transforms = {c["path"]: c["matrix"] for c in commands if c["type"] == "set_transform"}
    for index, node in enumerate(scene.robot_nodes):
        matrix = np.reshape(transforms["/meshcat/" + node], (4, 4)).T  # column-major
        np.testing.assert_allclose(matrix[:3, 3], geometry_data.oMg[index].translation, atol=1e-9)


# --- afsmc-pin viz ------------------------------------------------------------------------


def test_cli_viz_html_writes_the_export_and_says_how_big(two_link_run, tmp_path, capsys):
    out = tmp_path / "sub" / "replay.html"
    assert main(["viz", str(two_link_run), "--html", str(out), "--fps", "10"]) == 0
    printed = capsys.readouterr().out
    clips = exported_animation(out.read_text(encoding="utf-8"))
    assert {clip.frame_count for clip in clips} == {6}  # 0.5 s at 10 frames per second
    assert f"wrote {out}" in printed and "6 frames at 10 per simulated second" in printed


def test_cli_viz_serves_the_replay_and_prints_its_url(two_link_run, capsys):
    assert main(["viz", str(two_link_run), "--hold", "0.2", "--speed", "0.5"]) == 0
    printed = capsys.readouterr().out
    assert re.search(r"at http://127\.0\.0\.1:\d+/static/", printed)
    assert f"{SHORT_FRAMES} frames, 1 s of playback" in printed


def _broken_copy(run_dir, tmp_path, change):
    broken = tmp_path / "broken"
    shutil.copytree(run_dir, broken)
    arrays, meta = load_log(broken / "log.npz")
    change(arrays)
    save_log(broken / "log.npz", arrays, meta)
    return broken


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda a: a.pop("wrench"), "lacks the fields the viewer needs: wrench"),
        (lambda a: [a.pop("position_world"), a.pop("x_d")], "needs: x_d, position_world"),
        (lambda a: a.update(q=a["q"][:, :1]), "field 'q' has shape"),
        (lambda a: a["q"].__setitem__((3, 0), np.nan), "field 'q' holds non-finite values"),
    ],
)
def test_cli_viz_rejects_a_log_without_what_it_needs(
    two_link_run, tmp_path, capsys, change, message
):
    broken = _broken_copy(two_link_run, tmp_path, change)
    assert main(["viz", str(broken), "--html", str(tmp_path / "x.html")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and "Traceback" not in err
    assert not (tmp_path / "x.html").exists()


def test_cli_viz_rejects_a_directory_without_log_or_config(two_link_run, tmp_path, capsys):
    assert main(["viz", str(tmp_path / "nowhere")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["viz", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert f"no log at '{tmp_path / 'log.npz'}'" in err and err.count("\n") == 1
    (tmp_path / "log.npz").write_bytes((two_link_run / "log.npz").read_bytes())
    assert main(["viz", str(tmp_path)]) == 2
    assert "no config at" in capsys.readouterr().err
    (tmp_path / "config.yaml").write_bytes((two_link_run / "config.yaml").read_bytes())
    (tmp_path / "log.npz").write_text("not a log")
    assert main(["viz", str(tmp_path)]) == 2
    assert "is not a readable log: not an .npz archive" in capsys.readouterr().err


def test_cli_viz_rejects_hold_with_html(two_link_run, tmp_path, capsys):
    assert main(["viz", str(two_link_run), "--html", str(tmp_path / "x.html"), "--hold", "1"]) == 2
    assert "--hold: only applies when serving" in capsys.readouterr().err


def test_cli_viz_stops_its_server_when_terminated(two_link_run):
    process = subprocess.Popen(
        [sys.executable, "-m", "afsmc_pin.cli", "viz", str(two_link_run)],
        stdout=subprocess.PIPE,
        text=True,
    )
    assert process.stdout is not None
    url = re.search(r"(http://127\.0\.0\.1:\d+)/static/", process.stdout.readline())
    assert url, "no URL printed"
    assert urllib.request.urlopen(url.group(1) + "/static/", timeout=10).status == 200
    process.terminate()
    assert process.wait(timeout=20) == 128 + signal.SIGTERM
    with pytest.raises(OSError):  # the meshcat server went with it
        urllib.request.urlopen(url.group(1) + "/static/", timeout=5)


@pytest.mark.parametrize("bad", ["0", "-2", "fast", "nan"])
def test_cli_viz_rejects_a_bad_speed(two_link_run, capsys, bad):
    with pytest.raises(SystemExit) as exit_info:
        main(["viz", str(two_link_run), "--speed", bad])
    assert exit_info.value.code == 2
    assert f"invalid value '{bad}'" in capsys.readouterr().err


def test_cli_run_viz_prints_the_url_and_runs_as_fast_as_asked(tmp_path, capsys):
    args = ["run", "--viz", "--viz-speed", "max", "--quiet", "--no-plots"]
    code = main([*args, "--set", "simulation.duration=0.1", "--out", str(tmp_path)])
    assert code == EXIT_TASK_MISSED  # 0.1 s: the force is still rising
    printed = capsys.readouterr().out
    assert re.search(
        r"live view at http://127\.0\.0\.1:\d+/static/ \(as fast as possible\)", printed
    )
    assert "press Enter" not in printed  # not started from a terminal: no waiting
    assert load_log(tmp_path / "log.npz")[0]["t"][-1] == pytest.approx(0.1)


@pytest.mark.parametrize("bad", ["0", "slow", "-1"])
def test_cli_run_rejects_a_bad_viz_speed(capsys, bad):
    with pytest.raises(SystemExit) as exit_info:
        main(["run", "--viz", "--viz-speed", bad])
    assert exit_info.value.code == 2
    assert (
        f"invalid value '{bad}': give a number > 0 (1 = real time) or 'max'"
        in capsys.readouterr().err
    )


def test_cli_run_rejects_a_viz_speed_without_viz(tmp_path, capsys):
    # --viz-speed paces the live view only: given alone it would be silently ignored.
    assert main(["run", "--viz-speed", "2", "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "--viz-speed: only applies with --viz" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_cli_viz_html_into_a_directory_is_a_one_line_error(two_link_run, tmp_path, capsys):
    assert main(["viz", str(two_link_run), "--html", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert f"afsmc-pin: error: --html: '{tmp_path}' is a directory" in err
    assert len(err.strip().splitlines()) == 1
