"""Physical validity of a URDF's inertial parameters, checked before a model is used.

URDFs from the wild carry small defects that Pinocchio, PyBullet and MuJoCo simulate
without complaint: principal moments that break the triangle inequality by a hair
(pybullet_data's xArm6), a massless flange with a placeholder inertia (its Panda). What
cannot be simulated is refused in every mode: a NaN or infinite value, a negative mass on a
moving link, a joint that moves no mass, or a mass matrix M(q) that is not positive definite
(left in, they show up much later as a "divergence"). The rest depends on
``robot.inertial_check`` (:data:`INERTIAL_CHECKS`):

- ``warn`` (default): one warning that lists every problem of the file and its fix;
- ``strict``: every problem is an error (all listed in one message);
- ``repair``: each problem gets the smallest fix (:func:`repaired_inertia`), and one
  warning says what changed.
"""

from __future__ import annotations

import math
import warnings
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Literal

import numpy as np
import pinocchio as pin

from afsmc_pin.exceptions import AfsmcWarning, RobotLoadError

#: Relative tolerance of the semi-definiteness and triangle-inequality checks.
INERTIA_TOLERANCE = 1e-9
#: The values of ``robot.inertial_check``.
INERTIAL_CHECKS = ("strict", "warn", "repair")
InertialCheck = Literal["strict", "warn", "repair"]
_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
#: Configurations (beside the neutral one) where M(q) must be positive definite.
_MASS_MATRIX_SAMPLES = 8


class InertialParameterError(RobotLoadError):
    """A link's mass or inertia is not physical, or the model cannot be simulated.

    Parameters
    ----------
    link : URDF link name (or the moving body's joint) of the first problem.
    message : what is wrong and what is allowed (every problem of the file).
    """

    def __init__(self, link: str, message: str) -> None:
        self.link = link
        super().__init__(message)


class InertialWarning(AfsmcWarning):
    """A URDF's inertial parameters are not physical, but can be simulated (or were repaired)."""


@dataclass(frozen=True)
class InertialProblem:
    """One problem of one link.

    Attributes
    ----------
    link : URDF link name.
    message : what is wrong.
    fix : the smallest fix, in words (what ``repair`` does), or "" if none exists.
    fatal : the model cannot be simulated with it (refused in every mode).
    repaired : the repaired (mass [kg], inertia about the COM [kg·m²]), or None.
    """

    link: str
    message: str
    fix: str = ""
    fatal: bool = False
    repaired: tuple[float, np.ndarray] | None = None

    def describe(self) -> str:
        """``link 'x': message (fix: ...)``."""
        fix = f"; fix: {self.fix}" if self.fix else ""
        return f"link '{self.link}': {self.message}{fix}"


def repaired_inertia(moments: np.ndarray) -> np.ndarray:
    """The principal moments nearest to ``moments`` (sorted) that a rigid body can have.

    Negative moments are raised to 0; then, if I1 + I2 < I3, the point (I1, I2, I3) moves
    along the normal (1, 1, −1) of the plane I1 + I2 = I3 onto it: I1 and I2 up and I3 down
    by δ/3 each, δ = I3 − I1 − I2 (the smallest change in the Euclidean norm).
    """
    fixed = np.maximum(np.asarray(moments, dtype=float), 0.0)
    deficit = fixed[2] - fixed[0] - fixed[1]
    if deficit > 0:
        fixed = fixed + deficit / 3.0 * np.array([1.0, 1.0, -1.0])
    return fixed


def link_problems(link: str, mass: float, inertia: np.ndarray) -> list[InertialProblem]:
    """Every problem of one link's ``mass`` [kg] and rotational ``inertia`` about its COM.

    Physical: a finite mass ≥ 0 (0 only with zero inertia: a massless marker), and a finite
    symmetric inertia, positive semi-definite (a point mass has zero inertia), whose
    principal moments satisfy the triangle inequality I1 + I2 ≥ I3.
    """
    if not math.isfinite(mass) or not np.all(np.isfinite(inertia)):
        values = f"mass {mass} kg, inertia {inertia.tolist()} kg·m²"
        return [InertialProblem(link, f"{values}: not finite", fatal=True)]
    if mass < 0:
        return [InertialProblem(link, f"mass {mass} kg: must be ≥ 0", fatal=True)]
    moments, axes = np.linalg.eigh(inertia)
    scale = max(float(np.max(np.abs(moments))), 1e-300)
    if mass == 0:
        if scale <= 1e-300:
            return []
        return [
            InertialProblem(
                link,
                f"mass 0 kg with a non-zero inertia (principal moments "
                f"{_format(moments)} kg·m²): not physical, and Pinocchio keeps that inertia",
                "inertia set to 0 (a massless link)",
                repaired=(0.0, np.zeros((3, 3))),
            )
        ]
    problems = []
    fixed = repaired_inertia(moments)
    fixed_inertia = axes @ np.diag(fixed) @ axes.T
    if moments[0] < -INERTIA_TOLERANCE * scale:
        problems.append(
            InertialProblem(
                link,
                f"negative principal moment {moments[0]:.6g} kg·m² (principal moments "
                f"{_format(moments)}): must be positive semi-definite",
                f"principal moments {_format(fixed)} kg·m²",
                repaired=(mass, fixed_inertia),
            )
        )
    elif moments[0] + moments[1] < moments[2] - INERTIA_TOLERANCE * scale:
        deficit = (moments[2] - moments[0] - moments[1]) / moments[2]
        problems.append(
            InertialProblem(
                link,
                f"principal moments {_format(moments)} kg·m² break the triangle inequality "
                f"I1 + I2 ≥ I3 by {100 * deficit:.2g} % of I3 (no rigid body has them)",
                f"principal moments {_format(fixed)} kg·m² (same axes)",
                repaired=(mass, fixed_inertia),
            )
        )
    return problems


def check_link_inertial(link: str, mass: float, inertia: np.ndarray) -> None:
    """Raise :class:`InertialParameterError` listing every problem of one link (strict)."""
    problems = link_problems(link, mass, inertia)
    if problems:
        raise InertialParameterError(link, "; ".join(p.describe() for p in problems))


def _format(values: np.ndarray) -> str:
    return "[" + ", ".join(f"{value:.6g}" for value in values) + "]"


def _number(element: ET.Element, name: str, link: str) -> float:
    text = element.get(name, "0")
    try:
        return float(text)
    except ValueError:
        raise InertialParameterError(
            link, f"URDF link '{link}': {element.tag} {name}='{text}' is not a number"
        ) from None


def check_urdf_xml(urdf_xml: str) -> ET.Element:
    """The parsed URDF document; :class:`RobotLoadError` (one line) if it is not XML.

    Checked before Pinocchio parses it: Pinocchio's parser prints its own errors on stderr.
    """
    try:
        return ET.fromstring(urdf_xml)
    except ET.ParseError as error:
        raise RobotLoadError(f"the URDF is not valid XML: {error}") from None


def _link_inertial(link: ET.Element, name: str) -> tuple[float, np.ndarray, ET.Element | None]:
    inertial = link.find("inertial")
    if inertial is None:
        return 0.0, np.zeros((3, 3)), None
    mass_element = inertial.find("mass")
    mass = 0.0 if mass_element is None else _number(mass_element, "value", name)
    inertia_element = inertial.find("inertia")
    values = (
        [0.0] * 6
        if inertia_element is None
        else [_number(inertia_element, key, name) for key in _INERTIA_KEYS]
    )
    ixx, ixy, ixz, iyy, iyz, izz = values
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    return mass, inertia, inertia_element


def check_inertial_parameters(urdf_xml: str, model: pin.Model, mode: InertialCheck = "warn") -> str:
    """Check every link a joint moves, every joint's moved mass and M(q); act by ``mode``.

    Links fixed to the world (a base, an antenna on it) never enter M(q): they are not
    checked (example-robot-data's TIAGo has a base link with a slightly indefinite inertia).

    Parameters
    ----------
    urdf_xml : the URDF document (links are named in the messages).
    model : the Pinocchio model built from it.
    mode : ``strict``, ``warn`` or ``repair`` (module docstring).

    Returns
    -------
    The URDF to build the model from: ``urdf_xml`` itself, or (``repair``, something to
    fix) the repaired document.

    Raises
    ------
    InertialParameterError
        Listing every problem that ``mode`` refuses, at once.
    """
    if mode not in INERTIAL_CHECKS:
        raise ValueError(f"inertial check '{mode}': give one of {', '.join(INERTIAL_CHECKS)}")
    root = check_urdf_xml(urdf_xml)
    moved = {
        frame.name
        for frame in model.frames
        if frame.type == pin.FrameType.BODY and frame.parentJoint != 0
    }
    if moved and not any(
        link.find("inertial") is not None and link.get("name") in moved
        for link in root.iter("link")
    ):
        raise InertialParameterError(
            "every moving link",
            f"no link that a joint moves has an <inertial> ({', '.join(sorted(moved))}): a "
            "kinematic-only URDF, which cannot be simulated or controlled by its dynamics; "
            "give each a mass and inertia (e.g. from its mesh's volume and a density)",
        )
    problems: list[InertialProblem] = []
    elements: dict[str, ET.Element] = {}
    for link in root.iter("link"):
        name = link.get("name", "?")
        if link.find("inertial") is None or name not in moved:
            continue
        mass, inertia, inertia_element = _link_inertial(link, name)
        found = link_problems(name, mass, inertia)
        problems += found
        if found and inertia_element is not None:
            elements[name] = inertia_element
    repairs = [p for p in problems if p.repaired is not None and p.link in elements]
    result = urdf_xml
    if mode == "repair" and repairs:
        for problem in repairs:
            inertia = problem.repaired[1]  # type: ignore[index]
            for key, (i, j) in zip(
                _INERTIA_KEYS, ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)), strict=True
            ):
                elements[problem.link].set(key, repr(float(inertia[i, j])))
        result = ET.tostring(root, encoding="unicode")
        model = pin.buildModelFromXML(result)  # M(q) is judged as it will run
    problems += _model_problems(model)
    fatal = [p for p in problems if p.fatal]
    refused = problems if mode == "strict" else fatal
    if refused:
        listed = "; ".join(p.describe() for p in refused)
        hint = (
            " (robot.inertial_check: warn simulates the non-fatal ones, repair fixes them)"
            if mode == "strict" and len(fatal) < len(refused)
            else ""
        )
        raise InertialParameterError(
            refused[0].link, f"{len(refused)} inertial problem(s): {listed}{hint}"
        )
    if not problems:
        return urdf_xml
    listed = "; ".join(p.describe() for p in problems)
    if mode == "warn":
        warnings.warn(
            f"URDF '{model.name}': {len(problems)} inertial problem(s), simulated as given: "
            f"{listed} (robot.inertial_check: repair applies the fixes, strict refuses)",
            InertialWarning,
            stacklevel=3,
        )
    else:
        warnings.warn(
            f"URDF '{model.name}': repaired {len(problems)} inertial problem(s): {listed}",
            InertialWarning,
            stacklevel=3,
        )
    return result


def _model_problems(model: pin.Model) -> list[InertialProblem]:
    """Joints that move no mass, and an indefinite M(q) (fatal both).

    M(q) is checked at the neutral configuration and a few seeded ones within the limits;
    singular (point masses in a line) is allowed, a negative eigenvalue is not.
    """
    problems = []
    for joint_id in range(1, model.njoints):
        mass = sum(float(model.inertias[child].mass) for child in model.subtrees[joint_id])
        if not mass > 0:
            problems.append(
                InertialProblem(
                    f"moved by joint {model.names[joint_id]}",
                    f"the links this joint moves have a total mass of {mass} kg: must be > 0 "
                    "(else M(q) is singular; a massless gripper finger can be locked with "
                    "robot.locked_joints)",
                    fatal=True,
                )
            )
    if problems or model.nv == 0:
        return problems
    data = model.createData()
    for q in _sample_configurations(model):
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        eigenvalues = np.linalg.eigvalsh(M)
        # Singular (a point-mass arm stretched out) is physical; negative is not.
        if eigenvalues[0] < -INERTIA_TOLERANCE * max(float(eigenvalues[-1]), 1e-300):
            problems.append(
                InertialProblem(
                    "the whole arm",
                    f"the mass matrix M(q) is not positive definite at q = {_format(q)} "
                    f"(eigenvalue {eigenvalues[0]:.4g}): the inertias cannot be simulated",
                    fatal=True,
                )
            )
            break
    return problems


def _sample_configurations(model: pin.Model) -> list[np.ndarray]:
    """The neutral configuration and a few seeded ones inside the (finite) joint limits."""
    samples = [pin.neutral(model)]
    if model.nq != model.nv:
        return samples
    lower = np.clip(model.lowerPositionLimit, -np.pi, np.pi)
    upper = np.clip(model.upperPositionLimit, -np.pi, np.pi)
    upper = np.where(upper > lower, upper, lower)
    rng = np.random.default_rng(0)
    samples += [lower + rng.random(model.nq) * (upper - lower) for _ in range(_MASS_MATRIX_SAMPLES)]
    return samples
