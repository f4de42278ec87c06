"""A MuJoCo model of the true robot and environment, built from the robot's URDF.

The URDF goes through MuJoCo's own URDF importer (not through Pinocchio), so the MuJoCo
plant is an independent reading of the robot: bodies, inertias, joint axes and limits are
what MuJoCo makes of the URDF text. Joint friction and armature are the robot's
(:mod:`~afsmc_pin.robot.joint_friction`: the URDF's ``<dynamics>`` or the config's), set on
MuJoCo's joints by :func:`set_joint_dynamics`. The robot's visual and
collision geometry is dropped before the import: every link's dynamics comes from its
``<inertial>`` (as in Pinocchio, which ignores geometry too), so meshes MuJoCo cannot read
(``.dae``) never matter, and a link without ``<inertial>`` is massless in both plants
instead of getting a mass from its meshes. Only a small sphere at the task frame (the tool)
and the surface can collide, and only with ``contact: native``.

``mujoco`` is an optional extra, imported here only when a MuJoCo plant is built.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ElementTree
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import pinocchio as pin

from afsmc_pin.contacts.contact_model import ContactModel
from afsmc_pin.exceptions import ConfigError, RobotLoadError
from afsmc_pin.geometry.cylinder import Cylinder
from afsmc_pin.geometry.plane import Plane
from afsmc_pin.geometry.sphere import Sphere
from afsmc_pin.geometry.surface import Surface
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.simulation.options import MujocoOptions

if TYPE_CHECKING:
    import mujoco

KEY = "simulation.mujoco"
#: lower bound on each body's principal inertia [kg·m²]: MuJoCo rejects the point masses of
#: the paper's arm (zero inertia about the centre of mass); 1e-9 is 3e-10 of its link inertia.
BOUND_INERTIA = 1e-9
#: half-length of the MuJoCo cylinder standing for an (infinite) cylindrical surface [m]
CYLINDER_HALF_LENGTH = 50.0
#: ``solimpfriction`` of the joints: impedance 0.9999, MuJoCo's largest. The friction-loss
#: constraint is soft: a joint pushed at 95 % of its friction loss creeps, 5.2 mrad in 1 s
#: with MuJoCo's default (0.9, 0.95) on a 0.19 kg·m² joint at 0.2 ms, 5·10⁻⁶ rad with this
#: (``tests/test_joint_friction.py`` compares both plants at 95 % and 105 %).
FRICTION_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)


class NativeContactParameters(NamedTuple):
    """MuJoCo contact parameters that give a spring-damper of stiffness k and damping c.

    Attributes
    ----------
    solref : (−k (1−d) Â, −c (1−d) Â) in MuJoCo's direct (negative) form.
    solimp : (d, d, width, 0.5, 2): a constant impedance d.
    inverse_mass : Â, MuJoCo's estimate of the inverse effective mass along the contact
        normal [1/kg] (``body_invweight0`` of the tool body, which MuJoCo's regulariser uses).
    """

    solref: tuple[float, float]
    solimp: tuple[float, float, float, float, float]
    inverse_mass: float


def import_mujoco() -> Any:
    """Import ``mujoco``; a missing extra is one clear line (exit code 2 at the CLI)."""
    try:
        import mujoco
    except ImportError:
        raise ConfigError(
            "simulation.plant",
            "'mujoco' needs the optional extra: pip install -e '.[mujoco]'",
        ) from None
    return mujoco


def native_solref(
    stiffness: float, damping: float, inverse_mass: float, impedance: float
) -> NativeContactParameters:
    """``solref``/``solimp`` such that MuJoCo's contact force is F = k δ + c δ̇ (+ a small mass).

    MuJoCo's soft contact along the normal (Computation chapter, "Soft constraints"): with
    ``solref = (−K, −B)`` and impedance d = const, the reference acceleration is
    a_ref = −(B/d) v − (K/d²) d r (r = −δ the signed distance, v = ṙ), the regulariser is
    R = (1 − d)/d · Â, and the solver's force satisfies f = (a_ref − a₁)/R, a₁ being the
    constrained normal acceleration. Hence

        f = K/((1−d) Â) · δ + B/((1−d) Â) · δ̇ + d/((1−d) Â) · δ̈,

    a spring k = K/((1−d) Â) and damper c = B/((1−d) Â) in series with the contact point, and
    an added mass d/((1−d) Â) (≈ d times the effective mass 1/Â). Static
    penetration under a force F is exactly F/k, whatever the true effective mass, because R
    uses MuJoCo's own Â.

    Parameters
    ----------
    stiffness : k [N/m].
    damping : c [N·s/m].
    inverse_mass : Â [1/kg].
    impedance : d [-], in [1e-4, 1) (MuJoCo clamps d at 1e-4).
    """
    scale = (1.0 - impedance) * inverse_mass
    solref = (-stiffness * scale, -damping * scale)
    solimp = (impedance, impedance, 0.001, 0.5, 2.0)
    return NativeContactParameters(solref, solimp, inverse_mass)


def mujoco_urdf(robot: RobotModel) -> str:
    """The robot's URDF without geometry, with the compiler options of this plant.

    ``fusestatic="false"`` keeps links attached by fixed joints (the task frame's link) as
    bodies; ``discardvisual`` drops what is left of the visuals; ``boundinertia`` lets the
    paper's point masses compile (see :data:`BOUND_INERTIA`).
    """
    root = ElementTree.fromstring(robot.urdf_xml)
    for link in root.iter("link"):
        for child in [c for c in link if c.tag in ("visual", "collision")]:
            link.remove(child)
    for child in [c for c in root if c.tag in ("mujoco", "gazebo", "transmission")]:
        root.remove(child)
    extension = ElementTree.SubElement(root, "mujoco")
    ElementTree.SubElement(
        extension,
        "compiler",
        fusestatic="false",
        discardvisual="true",
        boundinertia=repr(BOUND_INERTIA),
        angle="radian",
    )
    return ElementTree.tostring(root, encoding="unicode")


def set_joint_dynamics(spec: Any, robot: RobotModel) -> None:
    """The robot's joint friction and armature on MuJoCo's joints (replacing the importer's).

    Viscous b → ``damping``, Coulomb F_c → ``frictionloss`` (with :data:`FRICTION_SOLIMP`),
    armature → ``armature``. MuJoCo's friction loss has one level, so the breakaway torque
    F_s must equal F_c.

    Raises
    ------
    ConfigError
        If some joint has F_s > F_c (stiction), which MuJoCo cannot represent.
    """
    friction = robot.joint_friction
    stiction = np.flatnonzero(friction.static != friction.coulomb)
    if stiction.size:
        j = int(stiction[0])
        raise ConfigError(
            "robot.friction.static",
            f"joint '{robot.joint_names[j]}' breaks away at {friction.static[j]:g} above its "
            f"Coulomb friction {friction.coulomb[j]:g}; MuJoCo's frictionloss has one level "
            "(no stiction): give static = coulomb on simulation.plant: mujoco, or use the "
            "pinocchio plant",
        )
    armature = robot.armature
    for j, name in enumerate(robot.joint_names):
        joint = spec.joint(name)
        damping = np.array(joint.damping, dtype=float)
        damping[0] = friction.viscous[j]
        joint.damping = damping
        joint.frictionloss = float(friction.coulomb[j])
        joint.armature = float(armature[j])
        joint.solimp_friction = FRICTION_SOLIMP


def _compile_error(error: Exception) -> str:
    """MuJoCo's multi-line compiler message on one line."""
    text = re.sub(r"\s+", " ", str(error)).strip()
    return text.removeprefix("Error: ")


def _quaternion_z_to(direction: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) rotating the z axis onto ``direction``."""
    rotation = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), direction)
    return np.array([rotation.w, rotation.x, rotation.y, rotation.z])


def _add_surface_geom(spec: Any, mujoco: Any, surface: Surface, radius: float) -> Any:
    """The surface as a geom, moved inwards by the tool radius.

    The sphere then touches the geom when the task frame itself reaches the surface, so
    MuJoCo's penetration is the project's δ.
    """
    world = spec.worldbody
    if isinstance(surface, Plane):
        return world.add_geom(
            type=mujoco.mjtGeom.mjGEOM_PLANE,
            size=[0.0, 0.0, 1.0],
            pos=surface.point - radius * surface.normal,
            quat=_quaternion_z_to(surface.normal),
        )
    inside = getattr(surface, "inside", False)
    if isinstance(surface, (Sphere, Cylinder)) and not inside and surface.radius > radius:
        if isinstance(surface, Sphere):
            return world.add_geom(
                type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[surface.radius - radius, 0.0, 0.0],
                pos=surface.center,
            )
        return world.add_geom(
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[surface.radius - radius, CYLINDER_HALF_LENGTH, 0.0],
            pos=surface.point,
            quat=_quaternion_z_to(surface.axis),
        )
    raise ConfigError(
        f"{KEY}.contact",
        f"'native' supports a plane and the outside of a sphere or cylinder of radius > "
        f"tool_radius = {radius} m; got {surface.registered_name or type(surface).__name__}"
        f"{' (inside: true)' if inside else ''}",
    )


def _tool_body_and_placement(robot: RobotModel, frame_id: int) -> tuple[str, pin.SE3]:
    """The URDF link carrying the task frame, and the frame's placement in that link."""
    model = robot.model
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    ancestor = frame_id
    while ancestor > 0 and model.frames[ancestor].type != pin.FrameType.BODY:
        ancestor = model.frames[ancestor].parentFrame
    name = "world" if ancestor == 0 else str(model.frames[ancestor].name)
    return name, data.oMf[ancestor].inverse() * data.oMf[frame_id]


class MujocoModel(NamedTuple):
    """A compiled MuJoCo model of the robot and its environment.

    Attributes
    ----------
    model : ``mujoco.MjModel``.
    site_id : site at the task frame.
    qpos_index, dof_index : MuJoCo qpos / dof address of each joint of
        :attr:`RobotModel.joint_names` (robot order → MuJoCo order).
    tool_geom_id, surface_geom_id : the colliding geoms (−1 with ``contact: model``).
    native : contact parameters with ``contact: native``, else None.
    """

    model: mujoco.MjModel
    site_id: int
    qpos_index: np.ndarray
    dof_index: np.ndarray
    tool_geom_id: int
    surface_geom_id: int
    native: NativeContactParameters | None


def _linear_law(contact_model: ContactModel) -> tuple[float, float]:
    """Stiffness [N/m] and damping [N·s/m] of a linear, unilateral contact law."""
    stiffness = getattr(contact_model, "stiffness", None)
    if stiffness is None or not getattr(contact_model, "unilateral", True):
        raise ConfigError(
            f"{KEY}.contact",
            f"'native' needs a unilateral linear contact law (linear_spring, kelvin_voigt); "
            f"'{contact_model.registered_name}' is not one (use contact: model)",
        )
    return float(stiffness), float(getattr(contact_model, "damping", 0.0))


def build_mujoco_model(
    robot: RobotModel,
    frame_id: int,
    contact_model: ContactModel,
    options: MujocoOptions,
    step: float,
) -> MujocoModel:
    """Import the robot's URDF into MuJoCo and add the task-frame site and the environment.

    Parameters
    ----------
    robot : the true robot (its ``urdf_xml``, locked joints already fixed).
    frame_id : Pinocchio index of the task frame.
    contact_model : the true environment (surface; stiffness and damping for ``native``).
    options : the ``simulation.mujoco`` section.
    step : MuJoCo timestep [s] (``simulation.step``).

    Raises
    ------
    RobotLoadError
        If MuJoCo rejects the URDF; the message names the part it rejects.
    """
    mujoco = import_mujoco()
    try:
        spec = mujoco.MjSpec.from_string(mujoco_urdf(robot))
        spec.compile()
    except ValueError as error:
        raise RobotLoadError(f"MuJoCo cannot compile the URDF: {_compile_error(error)}") from None
    set_joint_dynamics(spec, robot)
    spec.option.gravity = np.array(robot.model.gravity.linear)
    spec.option.timestep = step
    spec.option.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{options.integrator.upper()}")
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    body_name, placement = _tool_body_and_placement(robot, frame_id)
    body = spec.worldbody if body_name == "world" else spec.body(body_name)
    rotation = pin.Quaternion(placement.rotation)
    body.add_site(
        name="afsmc_task_frame",
        pos=placement.translation,
        quat=[rotation.w, rotation.x, rotation.y, rotation.z],
    )
    native = None
    if options.contact == "native":
        stiffness, damping = _linear_law(contact_model)
        coulomb = float(getattr(getattr(contact_model, "friction", None), "coulomb", 0.0))
        body.add_geom(
            name="afsmc_tool",
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[options.tool_radius, 0.0, 0.0],
            pos=placement.translation,
            mass=0.0,
        )
        surface_geom = _add_surface_geom(spec, mujoco, contact_model.surface, options.tool_radius)
        surface_geom.name = "afsmc_surface"
        model = spec.compile()
        tool_body = model.geom("afsmc_tool").bodyid[0]
        native = native_solref(stiffness, damping, float(model.body_invweight0[tool_body, 0]),
                               options.impedance)  # fmt: skip
        # Contact parameters are the mix of both geoms': set both to the same values.
        for geom in (spec.geom("afsmc_tool"), surface_geom):
            geom.solref = native.solref
            geom.solimp = native.solimp
            geom.friction = [coulomb, 0.0, 0.0]
            geom.condim = 3 if coulomb > 0 else 1
    else:
        spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    model = spec.compile()
    qpos_index, dof_index = [], []
    for name in robot.joint_names:
        joint = model.joint(name)
        qpos_index.append(int(joint.qposadr[0]))
        dof_index.append(int(joint.dofadr[0]))
    if model.nv != len(robot.joint_names):
        raise RobotLoadError(
            f"MuJoCo's model of the URDF has {model.nv} degrees of freedom, Pinocchio's "
            f"{len(robot.joint_names)} joints"
        )
    tool = model.geom("afsmc_tool").id if native else -1
    surface = model.geom("afsmc_surface").id if native else -1
    return MujocoModel(
        model, model.site("afsmc_task_frame").id, np.array(qpos_index), np.array(dof_index),
        tool, surface, native,
    )  # fmt: skip
