"""A regression corpus of malformed inputs: each one is exit 2 with one line, no traceback.

Every case is a row of a table: the command line (``run``, ``viz`` or ``sweep``) built from a
small recipe, and a piece of text the one-line error must hold (the key, the link, the file).
The ``run`` cases keep a 10 ms duration first, so a case that slipped through validation
would cost little; none of them reaches the simulation.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import yaml

from afsmc_pin.cli import main
from afsmc_pin.commands.run import EXIT_TASK_MISSED
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.simulation.log import load_log, save_log

NOMINAL = PROJECT_ROOT / "configs" / "paper" / "nominal.yaml"
TWO_LINK = PROJECT_ROOT / "urdf" / "two_link_planar.urdf"
PLANAR3 = PROJECT_ROOT / "urdf" / "planar3.urdf"
SHORT = "simulation.duration=0.01"

#: ``run`` with one ``--set`` override (after SHORT) → text the error line must hold.
SET_CASES: list[tuple[str, str]] = [
    ("seed=-1", "seed"),
    ("seed=1.5", "seed"),
    ("simulation.duration=.inf", "simulation.duration: Input should be a finite number"),
    ("simulation.duration=.nan", "simulation.duration"),
    ("simulation.duration=-1", "simulation.duration"),
    ("simulation.duration=1e9", "at most 1e+07 are allowed"),
    ("simulation.duration=1e-4", "simulation.duration: 0.0001 s is shorter than one control"),
    ("simulation.step=1e-12", "simulation.step"),
    ("simulation.step=0", "simulation.step"),
    ("simulation.step=.inf", "simulation.step"),
    ("controller.period=.inf", "controller.period"),
    ("controller.period=3e-4", "whole multiple"),
    ("controller.K_P0=.inf", "controller.K_P0"),
    (
        "controller={type: hybrid_pid, position_stiffness: [[1, 2], [3, 4]]}",
        "controller.position_stiffness: position_stiffness must be a symmetric matrix",
    ),
    (
        "controller={type: hybrid_pid, position_damping: [[1, 0, 0], [0, 1, 0]]}",
        "must be a number, 2 numbers or a 2x2 matrix",
    ),
    (
        "controller={type: impedance, stiffness: [[1, 2], [2, 1]]}",
        "controller.stiffness: stiffness must be positive semi-definite",
    ),
    ("controller={type: impedance, damping: [[1, .nan], [0, 1]]}", "controller.damping"),
    ("controller.lambda=.nan", "controller.lambda"),
    ("controller.membership=[]", "controller.membership: has 0 membership function(s)"),
    (
        "controller.membership=[{type: gaussian, center: 0, sigma: 1}]",
        "controller.membership: has 1 membership function(s)",
    ),
    ("environment.contact.stiffness=.inf", "environment.contact.stiffness"),
    ("environment.contact.stiffness=.nan", "environment.contact.stiffness"),
    ("environment.contact.stiffness=-5", "environment.contact.stiffness"),
    ("estimates.stiffness=.inf", "estimates.stiffness"),
    ("estimates.stiffness_scale=.nan", "estimates.stiffness_scale"),
    ("estimates.stiffness_scale=0", "estimates.stiffness_scale"),
    ("estimates.robot.mass_scale=.inf", "estimates.robot.mass_scale"),
    ("estimates.robot.link_length_scale=.nan", "estimates.robot.link_length_scale"),
    ("sensing.force_noise_std=.inf", "sensing.force_noise_std"),
    ("sensing.force_noise_std=-1", "sensing.force_noise_std"),
    ("environment.surface.point=[.inf, 0, 0]", "environment.surface.point"),
    ("environment.surface.normal=[.nan, 0, 0]", "environment.surface.normal"),
    ("robot.gravity=[0, 0, .inf]", "robot.gravity"),
    ("references.force={type: sine, amplitude: 1, frequency: .inf}", "references.force"),
    ("references.force.value=.inf", "references.force"),
    ("references.force.value=-5", "the tool cannot pull"),
    ("initial.q=[.nan, 0]", "initial.q"),
    ("initial.q=[10, 0]", "initial.q: joint 'joint1' at 10 is outside its URDF limits"),
    ("initial.q=[1]", "initial.q"),
    ("initial.v=[.inf, 0]", "initial.v"),
    ("initial.task_position=[.inf, 0]", "initial.task_position"),
    ("simulation.guards.max_torque=.inf", "simulation.guards.max_torque"),
    ("simulation.contact_loss_debounce=.nan", "simulation.contact_loss_debounce"),
    ("simulation.durration=1", "unknown key"),
    ("simulation.integrator=euler", "simulation.integrator"),
    ("task.window=.inf", "task.window"),
    ("task.force_tolerance=-1", "task.force_tolerance"),
    ("name=../../x", "cannot name a results directory"),
    ("name=/tmp/x", "cannot name a results directory"),
    ("name=''", "cannot name a results directory"),
    ("name=.", "cannot name a results directory"),
    ("name=..", "cannot name a results directory"),
    ("controller.type=.foo:Bar", "is not a plugin path"),
    ("environment.contact.type='foo bar:Baz'", "is not a plugin path"),
    ("environment.surface.type=a..b:C", "is not a plugin path"),
    ("environment.surface.type=afsmc_pin.nowhere:Plane", "unknown surface"),
]


def _urdf_variant(tmp: Path, old: str, new: str, count: int = 1) -> Path:
    path = tmp / "variant.urdf"
    text = TWO_LINK.read_text()
    assert old in text
    path.write_text(text.replace(old, new, count))
    return path


def _run_with(*overrides: str) -> list[str]:
    return ["run", *(item for o in (SHORT, *overrides) for item in ("--set", o))]


def _robot_urdf(old: str, new: str, *overrides: str) -> Callable[[Path], list[str]]:
    return lambda tmp: _run_with(f"robot.urdf={_urdf_variant(tmp, old, new)}", *overrides)


def _config_file(content: bytes) -> Callable[[Path], list[str]]:
    def build(tmp: Path) -> list[str]:
        path = tmp / "config.yaml"
        path.write_bytes(content)
        return ["run", str(path)]

    return build


MASS1 = '<mass value="15.61"/>'
MASS2 = '<mass value="11.36"/>'
TRIANGLE = '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3"/>'
NEGATIVE = '<inertia ixx="-1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>'
POINT = '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>'

#: Ten levels of ten aliases: 10^10 nodes if it were expanded.
BOMB = b"l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n" + b"".join(
    f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 10)}]\n".encode() for i in range(1, 10)
)
BOMB_FLOW = (
    "[&a0 [x, x, x, x, x, x, x, x, x, x]"
    + "".join(f", &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 10))
    + "]"
)


def _study(tmp: Path) -> Path:
    path = tmp / "study.yaml"
    path.write_text(
        yaml.safe_dump(
            {
                "base": str(NOMINAL),
                "samples": 1,
                "overrides": {"simulation.duration": 0.01},
                "parameters": {"seed": {"distribution": "choice", "values": [1, 2]}},
            }
        )
    )
    return path


#: Commands built from files (a URDF, a config, an output path) → text of the error line.
FILE_CASES: dict[str, tuple[Callable[[Path], list[str]], str]] = {
    "urdf zero mass": (_robot_urdf('<mass value="11.36"/>', '<mass value="0"/>'), "joint2"),
    "urdf negative mass": (_robot_urdf('<mass value="11.36"/>', '<mass value="-1"/>'), "link2"),
    "urdf nan mass": (_robot_urdf('<mass value="15.61"/>', '<mass value="nan"/>'), "link1"),
    "urdf mass text": (_robot_urdf('<mass value="15.61"/>', '<mass value="heavy"/>'), "link1"),
    # Not rigid, but simulable: a warning by default (tests/test_inertial_check.py), refused
    # by robot.inertial_check: strict.
    "urdf triangle inequality": (
        _robot_urdf(POINT, TRIANGLE, "robot.inertial_check=strict"),
        "triangle inequality",
    ),
    "urdf negative inertia": (
        _robot_urdf(POINT, NEGATIVE, "robot.inertial_check=strict"),
        "negative principal moment",
    ),
    "urdf inertial check": (
        _robot_urdf(POINT, POINT, "robot.inertial_check=lenient"),
        "robot.inertial_check: Input should be 'strict', 'warn' or 'repair'",
    ),
    "urdf inf inertia": (_robot_urdf(POINT, POINT.replace('izz="0"', 'izz="inf"')), "link1"),
    "urdf not xml": (_robot_urdf("</robot>", "</robo"), "variant.urdf': the URDF is not valid XML"),
    "estimated urdf joints": (
        lambda tmp: _run_with(f"estimates.robot.urdf={PLANAR3}"),
        "has 3 joints (joint1, joint2, joint3), the plant's robot has 2",
    ),
    "estimated urdf zero mass": (
        lambda tmp: _run_with(
            "estimates.robot.urdf=" + str(_urdf_variant(tmp, MASS2, '<mass value="0"/>'))
        ),
        "the links this joint moves have a total mass of 0.0 kg",
    ),
    "config not utf-8": (_config_file(b"name: \xff\xfe\x00x\n"), "not UTF-8"),
    "config duplicate key": (
        _config_file(NOMINAL.read_bytes() + b"seed: 3\n"),
        "duplicate key 'seed'",
    ),
    "config duplicate nested key": (
        _config_file(b"simulation:\n  duration: 1\n  duration: 2\n"),
        "duplicate key 'duration'",
    ),
    "config a list": (_config_file(b"- 1\n- 2\n"), "must hold a mapping"),
    "config python object": (_config_file(b"name: !!python/object/apply:os.system [ls]\n"), "YAML"),
    "config missing": (lambda tmp: ["run", str(tmp / "nowhere.yaml")], "does not exist"),
    "out nul byte": (lambda tmp: _run_with() + ["--out", "runs/a\0b"], "NUL byte"),
    "out is a file": (
        lambda tmp: _run_with() + ["--out", str(_touch(tmp / "file"))],
        "is a file, not a directory",
    ),
    "override not key=value": (lambda tmp: ["run", "--set", "seed"], "--set"),
    "override bad yaml": (lambda tmp: ["run", "--set", "seed=[1"], "not valid YAML"),
    "override duplicate key": (
        lambda tmp: ["run", "--set", "simulation={duration: 1, duration: 2}"],
        "not valid YAML",
    ),
    "sweep case inf": (
        lambda tmp: _sweep(tmp, {"grid": {"simulation.duration": [0.01, ".inf"]}}),
        "simulation.duration",
    ),
    "sweep duplicate key": (
        lambda tmp: _sweep(tmp, {}, extra=b"name: again\n"),
        "duplicate key 'name'",
    ),
    "sweep name climbs out of runs": (
        lambda tmp: _sweep(tmp, {"name": "../../escaped"}),
        "sweep.name: Value error, '../../escaped' cannot name a results directory",
    ),
    "sweep name absolute": (lambda tmp: _sweep(tmp, {"name": "/tmp/x"}), "sweep.name"),
    "sweep grid too large": (
        lambda tmp: _sweep(
            tmp, {"grid": {"seed": list(range(400)), "sensing.force_noise_std": [0.0] * 300}}
        ),
        "has 120000 cases (cases × grid points): at most 100000 run",
    ),
    "config alias bomb": (_config_file(BOMB + b"description: *l9\n"), "alias bomb"),
    "config alias loop": (_config_file(b"a: &a [*a]\n"), "refers to the node that contains it"),
    "config nested too deep": (
        _config_file(b"a: " + b"[" * 100 + b"]" * 100),
        "nests more than 64",
    ),
    "config too large": (_config_file(b"#" * (1 << 20) + b"\n"), "is larger than 1048576 bytes"),
    "override alias bomb": (
        lambda tmp: _run_with("description=" + BOMB_FLOW),
        "description: value refused: its aliases expand it to more than 1000000 nodes",
    ),
    "override nested too deep": (
        lambda tmp: _run_with("description=" + "[" * 70 + "]" * 70),
        "description: value refused: it nests more than 64 levels",
    ),
    "out empty": (lambda tmp: _run_with() + ["--out", ""], "argument --out: is empty"),
    "keep-logs empty": (
        lambda tmp: ["montecarlo", str(_study(tmp)), "--keep-logs", ""],
        "argument --keep-logs: is empty",
    ),
    "html empty": (lambda tmp: ["viz", str(tmp), "--html", ""], "argument --html: is empty"),
    "viz host empty": (lambda tmp: ["viz", str(tmp), "--host", ""], "argument --host: is empty"),
    "viz host not an address": (
        lambda tmp: ["viz", str(tmp), "--host", "999.1.1.1"],
        "argument --host: cannot listen on '999.1.1.1'",
    ),
    "run viz-host not an address": (
        lambda tmp: _run_with() + ["--viz", "--viz-host", "999.1.1.1"],
        "argument --viz-host: cannot listen on '999.1.1.1'",
    ),
    "scheduler not a port": (
        lambda tmp: ["sweep", _sweep(tmp, {})[1], "--scheduler", "tcp://host:notaport"],
        "argument --scheduler: 'tcp://host:notaport': the port is not a number 1-65535",
    ),
    "scheduler unknown scheme": (
        lambda tmp: ["sweep", _sweep(tmp, {})[1], "--scheduler", "foo://host:1"],
        "unknown scheme 'foo'",
    ),
    "workers too many": (
        lambda tmp: _sweep(tmp, {}) + ["--workers", "1000000000"],
        "--workers: must be at least 1 and at most",
    ),
    "samples too many": (
        lambda tmp: ["montecarlo", str(_study(tmp)), "--samples", "3000000"],
        "--samples: must be between 1 and 10000 (got 3000000)",
    ),
    "compare-plants overridden plant": (
        lambda tmp: ["compare-plants", "--plants", "pinocchio", "--set", "simulation.plant=bullet"],
        "'simulation.plant=bullet' sets simulation.plant, which --plants chooses",
    ),
    "compare-plants overridden section": (
        lambda tmp: ["compare-plants", "--set", "simulation={plant: mujoco, duration: 1}"],
        "sets simulation.plant, which --plants chooses",
    ),
}


def _touch(path: Path) -> Path:
    path.write_text("")
    return path


def _sweep(tmp: Path, spec: dict, extra: bytes = b"") -> list[str]:
    data = {"name": "s", "base": str(NOMINAL), **spec}
    text = yaml.safe_dump(data).replace("'.inf'", ".inf").encode() + extra
    path = tmp / "sweep.yaml"
    path.write_bytes(text)
    return ["sweep", str(path), "--quiet", "--out", str(tmp / "sweep_out")]


# ------------------------------------------------------------------------------ viz cases
@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 20 ms run of the paper's nominal experiment (its task is missed: too short)."""
    out = tmp_path_factory.mktemp("corpus") / "run"
    args = ["run", "--set", "simulation.duration=0.02", "--quiet", "--no-plots", "--out", str(out)]
    assert main(args) == EXIT_TASK_MISSED
    return out


def _corrupt_member(path: Path) -> None:
    """Flip bytes inside the compressed data of the log's ``q`` member (bad CRC / zlib)."""
    with zipfile.ZipFile(path) as archive:
        info = archive.getinfo("q.npy")
    data = bytearray(path.read_bytes())
    start = info.header_offset + 30 + len(info.filename) + len(info.extra) + 8
    for index in range(start, start + 16):
        data[index] ^= 0xFF
    path.write_bytes(bytes(data))


def _string_field(path: Path) -> None:
    arrays, meta = load_log(path)
    arrays["t"] = np.array([b"a", b"b"])
    save_log(path, arrays, meta)


def _config_edit(edit: Callable[[dict], None]) -> Callable[[Path], None]:
    def apply(run: Path) -> None:
        data = yaml.safe_load((run / "config.yaml").read_text())
        edit(data)
        (run / "config.yaml").write_text(yaml.safe_dump(data))

    return apply


def _evil_mesh(run: Path) -> None:
    """A URDF whose visual mesh climbs out of its package with ``package://pkg/../..``."""
    urdf = run / "evil.urdf"
    mesh = '<mesh filename="package://pkg/../../etc/passwd"/>'
    urdf.write_text(
        TWO_LINK.read_text().replace('<cylinder radius="0.02" length="0.432"/>', mesh, 1)
    )
    _config_edit(lambda data: data["robot"].update(urdf=str(urdf), package_dirs=[str(run)]))(run)


def _linked_mesh(run: Path) -> None:
    """A mesh inside its package that is a symbolic link to a file outside it."""
    secret = run / "secret.stl"
    secret.write_text("solid secret\nendsolid secret\n")
    (run / "pkg" / "meshes").mkdir(parents=True)
    (run / "pkg" / "meshes" / "link.stl").symlink_to(secret)
    urdf = run / "linked.urdf"
    mesh = '<mesh filename="package://pkg/meshes/link.stl"/>'
    urdf.write_text(
        TWO_LINK.read_text().replace('<cylinder radius="0.02" length="0.432"/>', mesh, 1)
    )
    _config_edit(lambda data: data["robot"].update(urdf=str(urdf), package_dirs=[str(run)]))(run)


def _replace_member(path: Path, member: str, content: bytes) -> None:
    """Rewrite the archive with ``member`` holding ``content`` (a valid zip, not an .npy)."""
    with zipfile.ZipFile(path) as archive:
        members = {name: archive.read(name) for name in archive.namelist()}
    members[member] = content
    with zipfile.ZipFile(path, "w") as archive:
        for name, data in members.items():
            archive.writestr(name, data)


def _set_surface_type(name: str) -> Callable[[Path], None]:
    return _config_edit(lambda data: data["environment"]["surface"].update(type=name))


#: Damage done to a copy of a good run directory before ``viz --html`` → text of the error.
VIZ_CASES: dict[str, tuple[Callable[[Path], None], str]] = {
    "log corrupt member": (lambda run: _corrupt_member(run / "log.npz"), "not a readable log"),
    "log truncated": (
        lambda run: (run / "log.npz").write_bytes((run / "log.npz").read_bytes()[:300]),
        "not a readable log",
    ),
    "log is text": (lambda run: (run / "log.npz").write_text("hello"), "not an .npz archive"),
    "log empty file": (lambda run: (run / "log.npz").write_bytes(b""), "not an .npz archive"),
    "log string field": (lambda run: _string_field(run / "log.npz"), "field 't' holds"),
    "log meta not json": (
        lambda run: np.savez(run / "log.npz", meta=np.array("{oops"), t=np.zeros(3)),
        "not a readable log",
    ),
    "log meta a list": (
        lambda run: np.savez(run / "log.npz", meta=np.array("[1, 2]"), t=np.zeros(3)),
        "meta is not a mapping",
    ),
    "log missing": (lambda run: (run / "log.npz").unlink(), "no log at"),
    "metrics corrupt": (
        lambda run: (run / "metrics.json").write_text('{"task": '),
        "not a readable metrics file",
    ),
    "metrics a list": (lambda run: (run / "metrics.json").write_text("[1]"), "holds a list"),
    "metrics binary": (
        lambda run: (run / "metrics.json").write_bytes(b"\xff\xfe"),
        "not a readable metrics file",
    ),
    "config duplicate key": (
        lambda run: (run / "config.yaml").write_text(
            (run / "config.yaml").read_text() + "seed: 4\n"
        ),
        "duplicate key 'seed'",
    ),
    "config not utf-8": (lambda run: (run / "config.yaml").write_bytes(b"\xff"), "not UTF-8"),
    "config missing": (lambda run: (run / "config.yaml").unlink(), "no config at"),
    "config plugin not trusted": (
        _set_surface_type("json.decoder:JSONDecoder"),
        "--trust-plugins",
    ),
    "config plugin relative": (_set_surface_type(".plane:Plane"), "is not a plugin path"),
    "config nan": (
        _config_edit(lambda data: data["simulation"].update(duration=float("nan"))),
        "simulation.duration",
    ),
    "mesh outside its package": (_evil_mesh, "leaves its package directory"),
    "mesh a link out of its package": (_linked_mesh, "is a link to a file outside its package"),
    "log member not an array": (
        lambda run: _replace_member(run / "log.npz", "q.npy", b"not an array"),
        "member 'q' is not an array (corrupt)",
    ),
}

ALL_CASES = (
    [pytest.param("set", override, text, id=f"set {override}") for override, text in SET_CASES]
    + [pytest.param("file", name, text, id=name) for name, (_, text) in FILE_CASES.items()]
    + [pytest.param("viz", name, text, id=f"viz {name}") for name, (_, text) in VIZ_CASES.items()]
)


def test_the_corpus_has_at_least_110_cases():
    assert len(ALL_CASES) >= 110


def _argv(kind: str, name: str, tmp_path: Path, request: pytest.FixtureRequest) -> list[str]:
    if kind == "set":
        return _run_with(name) + ["--quiet", "--no-plots", "--out", str(tmp_path / "out")]
    if kind == "file":
        argv = FILE_CASES[name][0](tmp_path)
        return argv + (["--quiet", "--no-plots"] if argv[0] == "run" else [])
    run = tmp_path / "run"
    shutil.copytree(request.getfixturevalue("run_dir"), run)
    VIZ_CASES[name][0](run)
    return ["viz", str(run), "--html", str(tmp_path / "replay.html")]


@pytest.mark.parametrize(("kind", "name", "text"), ALL_CASES)
def test_malformed_input_is_one_line_and_exit_2(kind, name, text, tmp_path, capsys, request):
    argv = _argv(kind, name, tmp_path, request)
    capsys.readouterr()
    try:
        code = main(argv)
    except SystemExit as exit_info:  # argparse's usage errors
        code = exit_info.code
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert err.startswith("afsmc-pin"), err
    assert text in err, err
    assert "Traceback" not in err
    assert not (tmp_path / "replay.html").exists()


@pytest.mark.parametrize(
    ("argv", "text"),
    [
        (["run", "--set", "seed=-1"], "seed"),
        (["run", "--out", "a\0b"], "NUL"),
        (["run", "--set", "controller.type=.foo:Bar"], "plugin path"),
    ],
    ids=["seed", "nul", "relative plugin"],
)
def test_a_separate_process_prints_one_line_and_no_traceback(argv, text, tmp_path):
    if "\0" in "".join(argv):
        # A NUL byte cannot be passed in argv: it comes in through a config-free --out file.
        argv = ["run", "--set", SHORT, "--out", "@NUL@"]
        script = (
            "import sys; from afsmc_pin.cli import main; "
            "sys.exit(main([a.replace('@NUL@', 'a\\0b') for a in sys.argv[1:]]))"
        )
        command = [sys.executable, "-c", script, *argv]
    else:
        command = [sys.executable, "-m", "afsmc_pin.cli", *argv, "--quiet"]
    process = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert process.returncode == 2, process.stderr
    assert process.stderr.count("\n") == 1 and text in process.stderr
    assert "Traceback" not in process.stderr


def test_a_corrupt_log_in_a_separate_viz_process_is_one_line(run_dir, tmp_path):
    run = tmp_path / "run"
    shutil.copytree(run_dir, run)
    _corrupt_member(run / "log.npz")
    command = [sys.executable, "-m", "afsmc_pin.cli", "viz", str(run), "--html", "x.html"]
    process = subprocess.run(command, capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert process.returncode == 2
    assert re.fullmatch(r"afsmc-pin: error: .*not a readable log.*\n", process.stderr)
    assert json.loads((run / "metrics.json").read_text())["task"] == "missed"


def test_the_urdf_parsers_own_lines_stay_off_stderr(tmp_path, capfd):
    """urdfdom prints on file descriptor 2 itself: only the project's one line reaches it."""
    urdf = _urdf_variant(tmp_path, MASS1, '<mass value="nan"/>')
    argv = _run_with(f"robot.urdf={urdf}") + ["--quiet", "--no-plots", "--out", str(tmp_path / "o")]
    capfd.readouterr()
    assert main(argv) == 2
    err = capfd.readouterr().err
    assert err.count("\n") == 1 and "link 'link1': mass nan kg" in err, err
    assert "link.cpp" not in err


@pytest.mark.parametrize(
    "content",
    [b"root:$6$s3cr3tHash:19000:0:99999:7:::\n", b"password: s3cr3tHash\n", b"- s3cr3tHash\n"],
    ids=["shadow line", "a mapping", "a list"],
)
def test_an_error_never_quotes_a_file_given_by_mistake(content, tmp_path, capsys):
    secret = tmp_path / "shadow"
    secret.write_bytes(content)
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(f"base: {secret}\n")
    for argv in (["run", str(secret), "--quiet"], ["sweep", str(sweep), "--quiet"]):
        capsys.readouterr()
        assert main([*argv, "--out", str(tmp_path / "out")]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "s3cr3t" not in err, err
