"""Strict configs: every bad input is a one-line ConfigError naming the key."""

from __future__ import annotations

import pytest

from afsmc_pin.exceptions import ConfigError, UnknownPluginError
from afsmc_pin.experiments import build_experiment, load_config
from afsmc_pin.experiments.config import (
    DEFAULT_CONFIG,
    PROJECT_ROOT,
    apply_overrides,
    dump_config,
)


def build(*overrides):
    config, base_dir = load_config(DEFAULT_CONFIG, list(overrides))
    return build_experiment(config, base_dir)


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["bogus=1"], r"^bogus: unknown key \(allowed in 'top level': name, description, robot, initial"),
        (["environment.contact.stifness=1e4"], r"^environment.contact.stifness: unknown key"),
        (["controller.lamda=2"], r"^controller.lamda: unknown key \(allowed in 'controller': period, bandwidth, "
         r"friction_compensation, friction_velocity, lambda"),
        (["simulation.duration=abc"], r"^simulation.duration: Input should be a valid number"),
        (["simulation.duration=-1"], r"^simulation.duration: Input should be greater than 0"),
        (["simulation.integrator=euler"], r"^simulation.integrator: Input should be 'rk4' or"),
        (["robot.urdf=missing.urdf"], r"^robot.urdf: file 'missing.urdf' does not exist"),
        (["robot.example_robot_data=ur5"], r"^robot: .*exactly one of 'urdf'"),
        (["robot.frame=hand"], r"^robot.frame: frame 'hand' is not in the model \(frames: .*tool"),
        (["robot.task_axes=[x, w]"], r"^robot.task_axes: 'w' is not a task axis"),
        (["initial.q=[0, 0, 0]"], r"^initial.q: q has 3 entries, 2 needed"),
        (["references.position.final=[1, 2, 3]"], r"^references.position.final: value has 3"),
        (["environment.contact.type=spring"], r"unknown contact model 'spring' \(known: .*linear_spring"),
        (["controller.type=pid"], r"^controller.type: unknown controller 'pid' \(known: .*afsmc"),
        (["environment.surface.normal=[0, 0, 0]"], r"environment.surface.normal: normal .* zero length"),
        (["estimates.surface={type: plane, point: [0, 0, 0], normal: [0, 1, 0]}"],
         r"^estimates.surface: the surface normal .* no component along the task axes"),
        (["controller.period=3e-4"], r"^controller.period: 0.0003 s must be a whole multiple"),
        (["controller.membership=steep"], r"^controller.membership: unknown preset 'steep'"),
        (["controller.gamma=[1, 0, 1]"], r"^controller.gamma: Value error, every adaptation gain"),
    ],
)  # fmt: skip
def test_bad_input_is_a_config_error_naming_the_key(overrides, message):
    with pytest.raises(ConfigError, match=message) as info:
        build(*overrides)
    assert "\n" not in str(info.value)


def test_unknown_plugin_error_lists_the_known_ones():
    with pytest.raises(UnknownPluginError) as info:
        build("controller.type=pid")
    assert "afsmc" in info.value.known


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(ConfigError, match="config: file .* does not exist"):
        load_config(tmp_path / "none.yaml")
    broken = tmp_path / "broken.yaml"
    broken.write_text("robot: [unclosed\n")
    with pytest.raises(ConfigError, match="is not valid YAML at line"):
        load_config(broken)
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="must hold a mapping"):
        load_config(tmp_path / "list.yaml")


def test_overrides_parse_yaml_values_and_reject_malformed_ones():
    data = apply_overrides({"a": {"b": 1}}, ["a.b=[1, 2]", "a.c.d=true", "e=0.5"])
    assert data == {"a": {"b": [1, 2], "c": {"d": True}}, "e": 0.5}
    with pytest.raises(ConfigError, match="--set: 'novalue' is not of the form"):
        apply_overrides({}, ["novalue"])
    with pytest.raises(ConfigError, match="a.b: is 1, not a mapping"):
        apply_overrides({"a": {"b": 1}}, ["a.b.c=2"])


def test_user_contact_model_by_import_path_from_yaml():
    experiment = build(
        "environment.contact={type: 'test_linear_spring:ConstantPush', force: 2.0}",
        "estimates.stiffness=1e4",
    )
    assert type(experiment.contact_model).__name__ == "ConstantPush"


def test_estimated_stiffness_is_true_k_times_scale():
    experiment = build("estimates.stiffness_scale=1.5")
    assert experiment.environment_estimate.stiffness == pytest.approx(1.5e4)
    assert experiment.contact_model.stiffness == pytest.approx(1e4)


def test_controller_gets_its_own_robot_model():
    experiment = build("estimates.robot.link_length_scale=1.1")
    assert experiment.estimated_robot is not experiment.robot
    assert experiment.controller.robot is experiment.estimated_robot
    assert experiment.plant.robot is experiment.robot


def test_resolved_config_round_trips():
    config, _ = load_config(DEFAULT_CONFIG)
    text = dump_config(config)
    assert "lambda: 1.0" in text
    assert "duration: 10.0" in text


def test_a_short_fixed_length_vector_says_how_many_entries_it_needs():
    with pytest.raises(ConfigError) as error:
        build_experiment(*load_config(None, ["environment.surface.normal=[-1.0, 0.0]"]))
    assert str(error.value) == "environment.surface.normal: has 2 entries, 3 needed"


def test_configs_lists_each_shipped_description_whole():
    """A description folded over two lines in its YAML is listed whole, as YAML reads it."""
    from afsmc_pin.experiments.safe_yaml import read_yaml
    from afsmc_pin.shipped import shipped_configs

    configs = shipped_configs()
    assert any("\n  " in c.path.read_text().split("description:", 1)[-1][:200] for c in configs)
    for config in configs:
        assert config.description == read_yaml(config.path).get("description", ""), config.name


def test_a_negative_desired_force_names_its_most_negative_value(capsys):
    from afsmc_pin.cli import main

    panda = PROJECT_ROOT / "configs" / "arms" / "example_robot_data" / "panda.yaml"
    assert main(["run", str(panda), "--set", "references.force.final=-5"]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith("afsmc-pin: error: references.force: desires -5 N at t = 0.504 s")
    assert "(below 0 from t = 0.006 s)" in error and "\n" not in error
