"""The MuJoCo plant against the Pinocchio plant: free swing, energy, contact, stiffness map."""

from __future__ import annotations

import builtins

import numpy as np
import pinocchio as pin
import pytest
import yaml
from conftest import PAPER_URDF, run_nominal

from afsmc_pin.cli import main
from afsmc_pin.commands.run import EXIT_TASK_MISSED
from afsmc_pin.contacts import Cylinder, HuntCrossley, KelvinVoigt, LinearSpring, Plane, Sphere
from afsmc_pin.exceptions import ConfigError, RobotLoadError
from afsmc_pin.experiments import load_config, run_experiment
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.robot import RobotModel
from afsmc_pin.simulation import LOG_FIELDS, MujocoOptions, PinocchioPlant, load_log
from afsmc_pin.simulation.mujoco_model import native_solref

mujoco = pytest.importorskip("mujoco")
from afsmc_pin.simulation import MujocoPlant  # noqa: E402

FAR_WALL = Plane(np.array([5.0, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0]))
WALL = Plane(np.array([0.61, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0]))
Q_WALL = np.array([-0.78694, 1.57387])
STEP = 2e-4
ARMS = PROJECT_ROOT / "configs" / "arms"


def plants(contact_model, **options):
    robot = RobotModel.from_urdf(PAPER_URDF)
    frame = robot.frame_id("tool")
    mujoco_plant = MujocoPlant(robot, frame, contact_model, MujocoOptions(**options), STEP)
    return robot, PinocchioPlant(robot, frame, contact_model), mujoco_plant


def test_free_swing_of_both_plants_agrees_within_1e_6_rad_over_half_a_second():
    _, pinocchio_plant, mujoco_plant = plants(LinearSpring(FAR_WALL, 1e4))
    q_pin = q_mj = np.array([0.3, 0.5])
    v_pin = v_mj = np.array([0.0, -1.0])
    worst = 0.0
    for _ in range(int(round(0.5 / STEP))):
        q_pin, v_pin = pinocchio_plant.step(q_pin, v_pin, np.zeros(2), STEP)
        q_mj, v_mj = mujoco_plant.step(q_mj, v_mj, np.zeros(2), STEP)
        worst = max(worst, float(np.max(np.abs(q_pin - q_mj))))
    assert worst < 1e-6
    assert np.max(np.abs(q_pin - np.array([0.3, 0.5]))) > 0.5  # it did swing


def test_contact_frame_kinematics_of_both_plants_agree():
    _, pinocchio_plant, mujoco_plant = plants(LinearSpring(WALL, 1e4))
    q, v = np.array([-0.7, 1.5]), np.array([0.2, -0.3])
    a, b = pinocchio_plant.contact_state(q, v), mujoco_plant.contact_state(q, v)
    np.testing.assert_allclose(b.position_world, a.position_world, atol=1e-12)
    np.testing.assert_allclose(b.jacobian_linear, a.jacobian_linear, atol=1e-12)
    np.testing.assert_allclose(b.rotation_world, a.rotation_world, atol=1e-12)
    np.testing.assert_allclose(
        b.contact.force_on_environment, a.contact.force_on_environment, atol=1e-9
    )


@pytest.mark.parametrize("plant_name", ["pinocchio", "mujoco"])
def test_free_pendulum_conserves_energy(plant_name):
    robot, pinocchio_plant, mujoco_plant = plants(LinearSpring(FAR_WALL, 1e4))
    plant = pinocchio_plant if plant_name == "pinocchio" else mujoco_plant
    data = robot.model.createData()

    def energy(q, v):
        if plant_name == "mujoco":  # MuJoCo's own energy, from its own model
            plant.data.qpos[:], plant.data.qvel[:] = q, v
            mujoco.mj_forward(plant.model, plant.data)
            mujoco.mj_energyPos(plant.model, plant.data)
            mujoco.mj_energyVel(plant.model, plant.data)
            return float(np.sum(plant.data.energy))
        kinetic = pin.computeKineticEnergy(robot.model, data, q, v)
        return kinetic + pin.computePotentialEnergy(robot.model, data, q)

    q, v = np.array([0.3, 0.5]), np.zeros(2)
    start = energy(q, v)
    for _ in range(int(round(0.5 / STEP))):
        q, v = plant.step(q, v, np.zeros(2), STEP)
    kinetic_scale = 27 * 9.81 * 0.864  # m g L: the energy the swing exchanges [J]
    assert abs(energy(q, v) - start) < 1e-6 * kinetic_scale
    assert np.max(np.abs(v)) > 1.0


def test_nominal_force_trajectories_of_both_plants_agree_within_1_percent_of_F_d():
    runs = {
        plant: run_nominal([f"simulation.plant={plant}", "simulation.duration=0.3"])
        for plant in ("pinocchio", "mujoco")
    }
    a, b = runs["pinocchio"].arrays, runs["mujoco"].arrays
    assert runs["mujoco"].status == "completed"
    assert set(a) == set(b)
    assert np.max(np.abs(a["F"] - b["F"])) < 0.01 * 20.0
    assert b["in_contact"][10:].all() and b["F"][-1, 0] > 5.0


def test_native_contact_static_force_per_penetration_matches_k_within_5_percent():
    stiffness, damping, push = 1e4, 500.0, 20.0
    robot, _, plant = plants(KelvinVoigt(WALL, stiffness, damping), contact="native")
    data = robot.model.createData()
    q, v = Q_WALL.copy(), np.zeros(2)
    for _ in range(2000):  # 0.4 s: the contact mode (ζ ≈ 0.9) settles
        state = plant.contact_state(q, v)
        # Gravity compensation plus a known push of 20 N along the wall's inward normal.
        tau = pin.computeGeneralizedGravity(robot.model, data, q)
        tau = tau + state.jacobian_linear.T @ np.array([push, 0.0, 0.0])
        q, v = plant.step(q, v, tau, STEP, state)
    state = plant.contact_state(q, v)
    force = state.contact.force_on_environment
    # mj_contactForce in the log's convention: force on the environment, world frame.
    np.testing.assert_allclose(force, [push, 0.0, 0.0], atol=0.01 * push)
    penetration = state.contact.penetration
    assert state.contact.in_contact and penetration > 0
    assert abs(force[0] / penetration / stiffness - 1.0) < 0.05


def _settle_pushing(robot, plant, q, seconds, push=20.0):
    """Gravity compensation plus a 20 N push into the wall for ``seconds``; the last state."""
    data = robot.model.createData()
    v = np.zeros(2)
    for _ in range(int(round(seconds / STEP))):
        state = plant.contact_state(q, v)
        tau = pin.computeGeneralizedGravity(robot.model, data, q)
        tau = tau + state.jacobian_linear.T @ np.array([push, 0.0, 0.0])
        q, v = plant.step(q, v, tau, STEP, state)
    return q, plant.contact_state(q, v)


@pytest.mark.parametrize(
    ("event", "stiffness", "wall_x"),
    [
        ({"type": "environment", "at": 0.0, "scale": {"stiffness": 5.0}}, 5e4, 0.61),
        ({"type": "environment", "at": 0.0, "set": {"point": [0.605, 0.0, 0.0]}}, 1e4, 0.605),
        ({"type": "gap", "at": 0.0, "duration": 1.0, "depth": 0.003}, 1e4, 0.613),
    ],
)  # fmt: skip
def test_native_contact_follows_the_scheduled_environment(event, stiffness, wall_x):
    """Issue 23: an event on the true environment reaches MuJoCo's own contact."""
    from afsmc_pin.simulation.event_schedule import build_event_schedule

    section = {"type": "kelvin_voigt", "stiffness": 1e4, "damping": 500.0}
    surface = {"type": "plane", "point": [0.61, 0.0, 0.0], "normal": [-1.0, 0.0, 0.0]}
    robot, _, plant = plants(KelvinVoigt(WALL, 1e4, 500.0), contact="native")
    schedule = build_event_schedule([event], 2.0, section, surface, robot, "tool", 0)
    plant.contact_model = schedule.update(0.5)  # what the simulator does at the event
    q, state = _settle_pushing(robot, plant, Q_WALL.copy(), 0.4)
    force = state.contact.force_on_environment[0]
    # The static force is 20 N at a depth 20 N / k behind the wall where the event put it.
    assert force == pytest.approx(20.0, rel=0.01)
    depth = state.position_world[0] - wall_x
    assert depth == pytest.approx(20.0 / stiffness, rel=0.05)
    assert state.contact.penetration == pytest.approx(depth, rel=1e-6, abs=1e-9)


def test_native_solref_is_the_regulariser_scaled_stiffness():
    parameters = native_solref(1e4, 20.0, inverse_mass=0.5, impedance=0.01)
    np.testing.assert_allclose(parameters.solref, (-1e4 * 0.99 * 0.5, -20.0 * 0.99 * 0.5))
    assert parameters.solimp[:2] == (0.01, 0.01)


def test_native_contact_needs_a_linear_law():
    wall_law = HuntCrossley(WALL, 2e5, 0.0, 1.5)
    with pytest.raises(ConfigError, match=r"^simulation.mujoco.contact: 'native' needs"):
        plants(wall_law, contact="native")


def test_a_urdf_mujoco_rejects_is_one_line_naming_the_part(tmp_path, capsys):
    # A mass of 1e-20 kg is physical (> 0) for our checks, below MuJoCo's mjMINVAL for it.
    xml = PAPER_URDF.read_text()
    start = xml.index("<mass", xml.index('<link name="link2">'))
    end = xml.index("/>", start)
    urdf = tmp_path / "tiny_mass.urdf"
    urdf.write_text(xml[:start] + '<mass value="1e-20"' + xml[end:])
    robot = RobotModel.from_urdf(urdf)
    with pytest.raises(RobotLoadError, match="link2"):
        MujocoPlant(robot, robot.frame_id("tool"), LinearSpring(WALL, 1e4))
    code = main(["run", "--set", f"robot.urdf={urdf}", "--set", "simulation.plant=mujoco",
                 "--quiet", "--no-plots", "--out", str(tmp_path / "run")])  # fmt: skip
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1
    assert "MuJoCo cannot compile the URDF" in err and "link2" in err


def test_unknown_plant_lists_the_known_ones(capsys):
    assert main(["run", "--set", "simulation.plant=bullet", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "simulation.plant: unknown plant 'bullet' (known: mujoco, pinocchio" in err


def test_missing_mujoco_extra_is_a_one_line_error(monkeypatch, capsys):
    real_import = builtins.__import__

    def no_mujoco(name, *args, **kwargs):
        if name == "mujoco":
            raise ImportError("No module named 'mujoco'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_mujoco)
    assert main(["run", "--set", "simulation.plant=mujoco", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "pip install -e '.[mujoco]'" in err


ARM_CONFIGS = {  # config → (normal task axis, contact modes run)
    "planar3_wall": (0, ("model", "native")),
    "ur5_wall": (0, ("model", "native")),
    "ur5_ball_circle": (2, ("model",)),  # Hunt-Crossley: no linear law for native
    "panda_table_circle": (2, ("model", "native")),
}


@pytest.mark.parametrize(
    ("name", "contact"),
    [(name, contact) for name, (_, modes) in ARM_CONFIGS.items() for contact in modes],
)
def test_arm_configs_on_mujoco_stay_in_contact(name, contact):
    config, base_dir = load_config(
        ARMS / f"{name}.yaml",
        ["simulation.plant=mujoco", f"simulation.mujoco.contact={contact}",
         "simulation.duration=0.2"],
    )  # fmt: skip
    result = run_experiment(config, base_dir, None, plots=False)
    arrays = result.arrays
    assert result.status == "completed"
    assert arrays["in_contact"][len(arrays["t"]) // 2 :].all()
    assert 0.0 < np.max(arrays["F"]) < 3.0 * np.max(arrays["F_d"])
    tangential = np.abs(arrays["x"] - arrays["x_d"])
    tangential[:, ARM_CONFIGS[name][0]] = 0.0
    assert np.max(tangential) < 0.01


@pytest.mark.parametrize("shape", ["plane", "sphere", "cylinder"])
def test_native_surface_geom_gives_the_projects_penetration(shape):
    robot = RobotModel.from_urdf(PAPER_URDF)
    frame = robot.frame_id("tool")
    tool = (
        PinocchioPlant(robot, frame, LinearSpring(WALL, 1e4))
        .contact_state(Q_WALL, np.zeros(2))
        .position_world
    )
    depth, radius, outward = 2e-3, 0.3, np.array([-1.0, 0.0, 0.0])
    centre = tool - (radius - depth) * outward  # the tool point 2 mm inside the material
    surface = {
        "plane": Plane(tool + depth * outward, outward),
        "sphere": Sphere(centre, radius),
        "cylinder": Cylinder(centre, np.array([0.0, 1.0, 0.0]), radius),
    }[shape]
    plant = MujocoPlant(robot, frame, KelvinVoigt(surface, 1e4, 0.0),
                        MujocoOptions(contact="native", tool_radius=0.02), STEP)  # fmt: skip
    state = plant.contact_state(Q_WALL, np.zeros(2))
    np.testing.assert_allclose(state.contact.penetration, depth, rtol=1e-9)
    assert plant.data.ncon == 1
    np.testing.assert_allclose(-plant.data.contact[0].dist, depth, rtol=1e-6)
    assert state.contact.in_contact and state.contact.force_on_environment @ outward < 0


def test_a_continuous_joint_is_one_angle_on_both_plants(tmp_path):
    xml = PAPER_URDF.read_text()
    start = xml.index('<joint name="joint2" type="revolute">')
    limit = xml.index("<limit", start)
    xml = (
        xml[:start]
        + xml[start:limit].replace("revolute", "continuous")
        + ('<limit effort="2000" velocity="10"/>' + xml[xml.index("/>", limit) + 2 :])
    )
    urdf = tmp_path / "continuous.urdf"
    urdf.write_text(xml)
    try:
        robot = RobotModel.from_urdf(urdf)
    except RobotLoadError as error:
        pytest.skip(f"RobotModel does not load continuous joints on this branch: {error}")
    frame = robot.frame_id("tool")
    far = LinearSpring(FAR_WALL, 1e4)
    mujoco_plant = MujocoPlant(robot, frame, far, MujocoOptions(), STEP)
    assert mujoco_plant.model.nq == 2 and not mujoco_plant.model.jnt_limited[1]
    pinocchio_plant = PinocchioPlant(robot, frame, far)
    q_pin = q_mj = np.array([0.3, 0.5])
    v_pin = v_mj = np.zeros(2)
    for _ in range(int(round(0.2 / STEP))):
        q_pin, v_pin = pinocchio_plant.step(q_pin, v_pin, np.zeros(2), STEP)
        q_mj, v_mj = mujoco_plant.step(q_mj, v_mj, np.zeros(2), STEP)
    np.testing.assert_allclose(q_mj, q_pin, atol=1e-6)


def test_a_mujoco_run_from_the_cli_is_logged_like_any_run(tmp_path, capsys):
    run_dir = tmp_path / "run"
    code = main(["run", "--set", "simulation.plant=mujoco", "--set",
                 "simulation.mujoco.contact=native", "--set", "simulation.duration=0.05",
                 "--quiet", "--no-plots", "--out", str(run_dir)])  # fmt: skip
    out = capsys.readouterr().out
    assert code == EXIT_TASK_MISSED  # 0.05 s of a 20 N task: completed, force still rising
    assert "plant mujoco (contact native, RK4)" in out.splitlines()[0]
    arrays, meta = load_log(run_dir / "log.npz")
    assert set(LOG_FIELDS) <= set(arrays) and meta["status"] == "completed"
    resolved = yaml.safe_load((run_dir / "config.yaml").read_text())
    assert resolved["simulation"]["plant"] == "mujoco"
    assert resolved["simulation"]["mujoco"]["contact"] == "native"


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("simulation.mujoco.typo=1", "simulation.mujoco.typo: unknown key (allowed in"),
        ("simulation.mujoco.contact=soft", "simulation.mujoco.contact: Input should be 'model'"),
        ("simulation.mujoco.impedance=0", "simulation.mujoco.impedance: Input should be greater"),
        ("environment.contact.unilateral=false",
         "simulation.mujoco.contact: 'native' needs a unilateral linear contact law"),
    ],
)  # fmt: skip
def test_bad_mujoco_input_exits_2_with_one_line(override, message, capsys):
    args = ["run", "--set", "simulation.plant=mujoco", "--set", "simulation.mujoco.contact=native",
            "--set", override, "--quiet"]  # fmt: skip
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err
