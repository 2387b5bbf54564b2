"""Robots with swivel pulleys in the compiled loop: the swivel hook's kernel against
``SwivelHook.apply``, and whole runs of two imported swivel robots (force-controlled CAROCA under
the decentralised PD, WireX's IPAnema on slack-capable winches in open loop) whose compiled logs
equal the Python loop's."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import assert_same_logs

from cablesim.compiled.swivel import compile_swivel
from cablesim.recording import read_mcap
from cablesim.robot import Robot
from cablesim.robots.swivel import SwivelHook
from cablesim.runner import run_scenario
from cablesim.scenario import load_scenario
from cablesim.warmup import warmup_scenario

#: the kernel and ``apply`` do the same float64 operations on unit-sized rotations (the kernel
#: writes R_P R_z(γ) out where ``apply`` multiplies matrices): a few ulps of a quaternion
QUAT_TOL = 1e-14
#: position, length and velocity fields [m, m/s, rad], as tests/test_compiled_runner.py: round-off
#: through 500 periods of a stable loop (seen ~1e-15 m here); a swivel left unturned for one
#: step changes the wrapped lengths by O(r_p Δγ²) and the tensions' directions by O(Δγ), far more
KINEMATIC_TOL = 1e-8
#: tensions and commands [N, N·m]: DAQP's tolerance in the decentralised PD's QP, as there;
#: winch angles and rates [rad, rad/s]: the spools integrate those tensions, as there
FIELD_TOLERANCES = {
    "tension": 1e-4,
    "tension_command": 1e-4,
    "motor_torque": 1e-4,
    "motor_angle": 1e-6,
    "motor_velocity": 1e-6,
}

_CAROCA = """
duration = 0.5                      # [s]
[robot]
name = "caspr_caroca_pulleys"
[initial]
keyframe = "home"
[trajectory]
type = "lspb"                       # 0.1 m across, 0.1 m up, 2 deg about z
start = [0.0, 0.0, 1.0]
end = [0.1, -0.05, 1.1]
duration = 0.5
blend_time = 0.15
start_orientation = [1.0, 0.0, 0.0, 0.0]
end_orientation = [0.9998476951563913, 0.0, 0.0, 0.01745240643728351]
[controller]
type = "decentralized_pd"
kp = 15000.0
kd = 2000.0
feedforward = true
[controller.tension]
method = "qp"
t_min = 10.0
t_max = 1000.0
t_ref = 300.0
fallback = "least_violation"
[recording]
rate = "every_step"
"""


def _ipanema_open_loop() -> str:
    # the home keyframe's holding torques, then 3 % more on the upper four cables: the platform
    # rises and the swivels turn after it
    home = Robot.load("wirex_ipanema").motor_commands()
    lifted = home.copy()
    lifted[:4] *= 1.03
    fmt = ", ".join
    return f"""
duration = 0.4
[robot]
name = "wirex_ipanema"
[initial]
keyframe = "home"
[trajectory]
type = "hold"
position = [0.0, 0.0, 1.0]
[controller]
type = "open_loop"
schedule = [
    {{ t = 0.0, command = [{fmt(repr(float(c)) for c in home)}] }},
    {{ t = 0.1, command = [{fmt(repr(float(c)) for c in lifted)}] }},
]
[recording]
rate = "every_step"
"""


def test_the_kernel_turns_the_swivels_as_the_hook_does() -> None:
    robot = Robot.load("wirex_ipanema")
    hook = next(h for h in robot.hooks if isinstance(h, SwivelHook))
    compiled = compile_swivel(hook, robot.model, robot.data)
    rng = np.random.default_rng(7)
    data = robot.data
    for _ in range(20):
        robot.reset("home")
        data.qpos[:3] += rng.uniform(-0.3, 0.3, 3)
        turn = np.array([1.0, *rng.uniform(-0.1, 0.1, 3)])
        data.qpos[3:7] = turn / np.linalg.norm(turn)
        hook.apply(robot.model, data)
        expected = data.mocap_quat.copy()
        data.mocap_quat[:] = [1.0, 0.0, 0.0, 0.0]
        compiled.kernel(compiled.params)
        np.testing.assert_allclose(data.mocap_quat, expected, rtol=0.0, atol=QUAT_TOL)


@pytest.mark.parametrize("which", ["caroca", "ipanema"])
def test_a_swivel_robot_runs_compiled_and_logs_what_the_python_loop_logs(
    which: str, tmp_path: Path
) -> None:
    path = tmp_path / f"{which}_swivel.toml"
    path.write_text(_CAROCA if which == "caroca" else _ipanema_open_loop())
    scenario = load_scenario(path)
    # `cablesim warmup FILE` compiles this loop (it is not left to the Python loop)
    assert warmup_scenario(path).status in ("compiled", "cached")
    fast = run_scenario(scenario, tmp_path / "compiled", quiet=True, engine="compiled")
    slow = run_scenario(scenario, tmp_path / "python", quiet=True, engine="python")
    assert fast.summary["engine"] == "compiled"  # the summary's "control loop" row
    assert fast.status == slow.status == "completed"
    a, b = read_mcap(fast.path), read_mcap(slow.path)
    assert len(a) == slow.summary["records"]
    assert_same_logs(a, b, FIELD_TOLERANCES, KINEMATIC_TOL)
    # the platform moved, so the swivels turned during the run
    position = np.asarray(a["position"])
    assert np.linalg.norm(position[-1] - position[0]) > 1e-3
    # the recorded lengths are the wrapped ones, r_p β + l_f, as Robot.cable_lengths() gives them
    robot = Robot.load(scenario.file.robot.name)
    robot.set_task_state(position[-1], orientation=np.asarray(a["orientation"])[-1])
    np.testing.assert_allclose(
        np.asarray(a["cable_length"])[-1], robot.cable_lengths(), rtol=0.0, atol=KINEMATIC_TOL
    )
