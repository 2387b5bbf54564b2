"""The cable drives (cablesim.drives): the registry, and each built-in drive's tension law
against MuJoCo's own forces on the same state (actuator force, passive spring force, the
tendon-limit constraint force, the pulley equation with MuJoCo's accelerations)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import ASSETS, spool_cable_force

import cablesim
from cablesim import ModelError, Robot
from cablesim.drives import (
    Drive,
    UnknownDrive,
    drive_built_from,
    drive_names,
    get_drive,
    register_drive,
)
from cablesim.plugins import PluginError

#: relative to 1 + |T| [N]: the same force from the same MuJoCo arrays by another route (a dense
#: Jacobian row times qacc against the point Jacobians of the rate code; a force divided by a
#: Jacobian entry of magnitude ~1): ~1e-15 per operation over a few tens of operations
FORCE_RTOL = 1e-10


def _close(got: np.ndarray, want: np.ndarray) -> None:
    err = np.abs(got - want) / (1.0 + np.abs(want))
    assert err.max() <= FORCE_RTOL, (got, want)


def test_builtin_drives_are_registered_by_name() -> None:
    assert drive_names()[:4] == ("elastic_winch", "rigid_pulley", "slack_pulley", "force")
    for name in drive_names():
        drive = get_drive(name)
        assert isinstance(drive, Drive) and drive == name and drive.name == name
    assert cablesim.register_drive is register_drive
    assert get_drive("force").input_kind == "cable_tension"
    assert get_drive("rigid_pulley").input_kind == "motor_torque"
    assert not get_drive("rigid_pulley").can_go_slack  # a rigid cable that must push, pushes
    assert drive_built_from("winch", "slack") == "slack_pulley"


def test_unknown_drive_lists_the_registered_ones() -> None:
    with pytest.raises(UnknownDrive, match="unknown drive 'capstan'; registered: elastic_winch"):
        get_drive("capstan")


def test_register_drive_refuses_what_is_no_drive() -> None:
    with pytest.raises(PluginError, match="takes a Drive"):
        register_drive("force")  # type: ignore[arg-type]

    class Other(Drive):
        name = "force"
        input_kind = "cable_tension"
        can_go_slack = True

    with pytest.raises(PluginError, match="registered already"):
        register_drive(Other)


def test_robot_with_an_unregistered_drive_is_refused() -> None:
    spec = mujoco.MjSpec.from_file(str(ASSETS / "kntu_cdrpm" / "scene.xml"))
    for text in spec.texts:
        if text.name == "cablesim_drive":
            text.data = "capstan"
    with pytest.raises(ModelError, match=r"'cablesim_drive'> must be one of .*got 'capstan'"):
        Robot(spec, name="kntu")


def test_force_tension_is_the_actuator_force() -> None:
    robot = Robot.load("kntu_cdrpm", {"cable_inertia": False})
    hi = robot.model.actuator_ctrlrange[robot._actuator_ids, 1]
    command = np.linspace(-5.0, 1.5, robot.n_cables) * hi  # below, inside and above the range
    robot.set_command(command)
    robot.forward()
    # MuJoCo's actuator force (gain 1 on ctrl clipped to ctrlrange), which gear −1 applies
    # along the tendon as a pull
    want = np.array([robot.data.actuator(f"cable_{i}").force[0] for i in range(1, 9)])
    _close(robot.cable_tensions(), want)
    assert want.min() == 0.0 and np.isclose(want.max(), hi.max())


#: tendon damping of the damped elastic cables below [N·s/m]: at the spool rates set there the
#: damper D = c·L̇ is of the order of the spring S (~400 N), where MuJoCo's cable law is far
#: from S + D
CABLE_DAMPING = 200.0


def test_elastic_winch_tension_is_the_spring_force_on_the_spool() -> None:
    robot = Robot.load("planar_elastic")
    rest = robot.cable_rest_lengths() - np.array([0.01, 0.002, 0.0, 0.0])  # stretched further
    rest[2] = robot.cable_lengths()[2] + 0.01  # [m]: cable 3 paid out into slack
    robot.set_rest_lengths(rest)
    want = spool_cable_force(robot)  # (no tendon damping: the spring's alone)
    _close(robot.cable_tensions(), want)
    assert want[0] > 0.0 and want[2] == 0.0  # stretched further; paid out into slack


def test_elastic_winch_tension_is_mujocos_damped_cable_force() -> None:
    """With tendon damping the tension is MuJoCo's pull-only cable tension (spring and damper
    combined), in the Python robot and in the compiled kernel, at states where the damper pulls,
    pushes and meets a slack cable."""
    from cablesim.compiled.robot_kernels import robot_params, update_tensions

    robot = Robot.load("planar_elastic")
    model, data = robot.model, robot.data
    ids = [model.tendon(name).id for name in robot.cable_names]
    model.tendon_damping[ids] = CABLE_DAMPING
    rest = robot.cable_rest_lengths() - np.array([0.01, 0.002, 0.03, 0.0])  # [m]: stretched
    rest[3] = robot.cable_lengths()[3] + 0.01  # [m]: cable 4 paid out into slack
    robot.set_rest_lengths(rest)
    rp = robot_params(robot)
    # spool rates [m/s] (L̇_t = L̇ − ṡ): reeling in (the damper pulls), paying out (it pushes,
    # a lot and a little), and the slack cable's
    spools = [model.joint(f"winch_{i}").dofadr[0] for i in range(1, 5)]
    for platform_rate in (np.zeros(3), np.array([0.05, -0.02, 0.1])):
        data.qvel[:3] = platform_rate
        data.qvel[spools] = [-2.0, 2.5, 0.001, -0.2]
        robot.forward()
        want = spool_cable_force(robot)
        spring = model.tendon_stiffness[ids] * np.maximum(
            data.ten_length[ids] - model.tendon_lengthspring[ids, 1], 0.0
        )
        # the damper matters on cables 1, 2 (|D| ~ S): MuJoCo's force is neither S nor S + D
        damper = CABLE_DAMPING * data.ten_velocity[ids]
        assert np.all(np.abs(want[:2] - spring[:2]) > 100.0), (want, spring)
        assert np.all(np.abs(want[:2] - spring[:2] - damper[:2]) > 10.0), (want, spring, damper)
        assert want[3] == 0.0 and data.ten_velocity[ids[3]] != 0.0  # slack: no damping either
        _close(robot.cable_tensions(), want)
        update_tensions(rp, int(rp.drive))  # the drive kind code robot_params chose
        _close(rp.tension_now, want)


def test_slack_pulley_tension_is_the_tendon_limit_force() -> None:
    robot = Robot.load(ASSETS / "cddr_scara" / "scene_slack.xml")
    command = np.array([5.0, 3.0, 4.0, 2.0])  # [N·m], every cable pulled
    robot.step(command, 50)  # until the spools have taken up the slack
    tension = robot.cable_tensions()
    model, data = robot.model, robot.data
    want = np.zeros(robot.n_cables)
    for row in range(int(data.nefc)):
        if data.efc_type[row] == mujoco.mjtConstraint.mjCNSTR_LIMIT_TENDON:
            tendon = model.tendon(int(data.efc_id[row])).name
            want[robot.cable_names.index(tendon)] = data.efc_force[row]
    _close(tension, want)
    assert (want > 0).all()


def test_rigid_pulley_tension_is_the_pulley_equation_at_rest() -> None:
    robot = Robot.load("cddr_scara")
    command = np.array([5.0, 3.0, 4.0, 2.0])  # [N·m]
    robot.set_command(command)
    tension = robot.cable_tensions()
    model, data = robot.model, robot.data
    dense = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(
        dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
    )
    r = robot.winch_radius
    assert r is not None and not np.any(data.qvel)
    # at rest L̇ = 0 and L̈ = J_tendon · q̈ (MuJoCo's acceleration): T = τ/r + (J/r²) L̈
    ids = [model.tendon(n).id for n in robot.cable_names]
    want = command / r + model.tendon_armature[ids] * (dense[ids] @ data.qacc)
    _close(tension, want)
