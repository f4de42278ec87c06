"""``afsmc-pin inspect``: what a config will run, printed before anything runs."""

from __future__ import annotations

from afsmc_pin.cli import main
from afsmc_pin.experiments.config import PROJECT_ROOT

Z1 = str(PROJECT_ROOT / "configs" / "arms" / "example_robot_data" / "z1.yaml")


def test_inspect_prints_the_start_the_model_and_the_derived_gains(capsys):
    assert main(["inspect", Z1, "--set", "robot.friction.coulomb=0"]) == 0
    out = capsys.readouterr().out
    for line in ("n = 6 joints", "sigma(J) at q0", "inertia along the force m_F",
                 "contact frequency w_c", "K_P0", "K_I0", "theta0", "no warnings"):  # fmt: skip
        assert line in out, line
    assert "None" not in out  # every gain is filled in


def test_inspect_warns_of_joint_friction_that_holds_the_force(capsys):
    """The Z1's URDF declares 1-2 N·m of joint friction: ±4.64 N of F_d = 10 N held stuck."""
    assert main(["inspect", Z1]) == 0
    out = capsys.readouterr().out
    assert "joint friction F_s, F_c [N m] [1, 2, 1, 1, 1, 1], [1, 2, 1, 1, 1, 1]" in out
    assert "warning: joint friction is a large part of the torque the force needs" in out
    assert "joint2 284 %" in out and "within +-4.64 N of F_d" in out
    assert "(the controller compensates its model's friction)" in out  # the config's choice
    assert main(["inspect", Z1, "--set", "controller.friction_compensation=false"]) == 0
    assert "(set controller.friction_compensation)" in capsys.readouterr().out  # URDF's model
    unknown = ["--set", "estimates.robot.friction.coulomb=0"]
    assert main(["inspect", Z1, *unknown]) == 0
    assert "(state it in estimates.robot.friction and set" in capsys.readouterr().out
    assert main(["inspect", Z1, "--set", "robot.friction.coulomb=0.1"]) == 0
    assert "joint friction is a large part" not in capsys.readouterr().out


def test_inspect_warns_of_a_tool_inside_the_surface(capsys):
    assert main(["inspect", Z1, "--set", "environment.surface.point=[0.18, 0.055, 0.07]"]) == 0
    out = capsys.readouterr().out
    assert "warning: the tool starts 7.22 mm inside the surface" in out


def test_a_wrong_number_of_joints_names_the_joints(capsys):
    assert main(["inspect", Z1, "--set", "initial.q=[0, 0]"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        "afsmc-pin: error: initial.q: q has 2 entries, 6 needed (got [0.0, 0.0]); the joints, "
        "in order: joint1, joint2, joint3, joint4, joint5, joint6"
    )


def test_inspect_warns_of_a_slow_coupled_mode(capsys):
    """The xArm 7 with joint 2 at 0.04 rad: joints 1 and 3 nearly aligned, a mode at 2.5 1/s.

    Per-joint gains (``coordinates: joints``) leave it; the derived inertia coordinates
    put every mode at κ, and nothing is to warn of.
    """
    xarm7 = str(PROJECT_ROOT / "configs" / "arms" / "example_robot_data" / "xarm7.yaml")
    aligned = "initial.q=[0.644043, 0.044134, -0.114073, 0.761906, -0.641414, 0.767571, 1.880985]"
    assert main(["inspect", xarm7]) == 0
    assert "slowest mode" not in capsys.readouterr().out
    assert main(["inspect", xarm7, "--set", aligned, "--set", "controller.coordinates=joints"]) == 0
    out = capsys.readouterr().out
    assert "warning: the slowest mode of the velocity loop is 2.5" in out
    assert main(["inspect", xarm7, "--set", aligned]) == 0
    out = capsys.readouterr().out
    assert "slowest mode" not in out and "coordinates                   inertia" in out
    # The model-based laws derive K_D in the same coordinates.
    smc = ["--set", "controller.type=smc1"]
    assert main(["inspect", xarm7, "--set", aligned, *smc]) == 0
    out = capsys.readouterr().out
    assert "slowest mode" not in out and "coordinates                   inertia" in out
    assert (
        main(["inspect", xarm7, "--set", aligned, *smc, "--set", "controller.coordinates=joints"])
        == 0
    )
    assert "warning: the slowest mode of the velocity loop is 2.5" in capsys.readouterr().out


def test_inspect_prints_the_tool_orientation_in_the_world_and_the_distance_to_the_surface(capsys):
    ur5 = str(PROJECT_ROOT / "configs" / "arms" / "ur5_wall.yaml")
    assert main(["inspect", ur5]) == 0
    out = capsys.readouterr().out
    # ur5_wall: the tool's z axis along world +x, into the wall (normal -x), touching it.
    assert "tool axis z in world          [1, " in out
    assert "(angle to -normal 0" in out
    assert "from the surface" not in out
    assert main(["inspect", ur5, "--set", "environment.surface.point=[0.66, 0, 0]"]) == 0
    out = capsys.readouterr().out
    assert "tool to surface along normal  160 mm" in out
    assert "warning: the tool starts 160 mm from the surface" in out


def test_inspect_warns_of_zero_effort_limits(capsys, tmp_path):
    wild = PROJECT_ROOT / "tests" / "data" / "wild"
    config = tmp_path / "kr16.yaml"
    config.write_text(
        (wild / "xarm6_press.yaml").read_text()
        .replace("pybullet_data/xarm/xarm6_robot.urdf", str(wild / "rtb_data/kuka_kr16/kr16_2.urdf"))
        .replace("frame: link6", "frame: tool0")
        .replace("q: [0.0, -0.3, -0.9, 0.0, 1.2, 0.0]", "q: [0.0, -1.2, 1.9, 0.0, 0.9, 0.0]")
        .replace("torque_limits: urdf", "torque_limits: none")
    )  # fmt: skip
    assert main(["inspect", str(config)]) == 0
    out = capsys.readouterr().out
    assert "effort limits [N m]           [0, 0, 0, 0, 0, 0]" in out
    assert "warning: effort limits are 0 (none given in the URDF) for joint_a1, joint_a2" in out
    assert main(["run", str(config), "--set", "simulation.torque_limits=urdf"]) == 2
    assert "simulation.torque_limits: 'urdf' needs an effort limit > 0" in capsys.readouterr().err


def test_inspect_prints_task_space_gain_matrices_row_by_row_and_the_free_modes(capsys):
    """Z1 (m = 6): the derived K_P = ω_p² S_x Λ̂ S_x, one row per axis; every free mode at 30."""
    assert main(["inspect", Z1, "--set", "controller.type=hybrid_pid"]) == 0
    lines = capsys.readouterr().out.splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("  position_stiffness"))
    assert lines[first].split()[1] == "x"
    assert [line.split()[0] for line in lines[first + 1 : first + 6]] == [
        "y",
        "z",
        "rx",
        "ry",
        "rz",
    ]
    modes = next(line for line in lines if "free-direction modes [rad/s]" in line)
    assert "[30, 30, 30, 30, 30]" in modes
