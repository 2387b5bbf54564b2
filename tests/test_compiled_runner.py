"""The compiled control loop against the Python loop: every seed scenario, run by both, gives the
same log to round-off; the compiled loop is what ``cablesim run`` picks, and it falls back (or
refuses, when asked for explicitly) where a part has no kernel.

The Python loop is the reference: it is the one the analytic-model regressions check. The
kernels compute the same quantities in another order (scalar loops instead of numpy's BLAS
calls) and solve the tension distribution exactly where DAQP stops at its tolerances, so the
two logs differ by round-off that the closed loops carry along, and where the distribution is
solved differently, by DAQP's tolerance.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from conftest import assert_same_logs

from cablesim.recording import read_mcap
from cablesim.runner import EngineUnavailable, run_scenario
from cablesim.scenario import CompareSection, Scenario, load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
SEEDS = sorted(p.stem for p in SCENARIOS.glob("*.toml"))
#: simulated time per run [s]: the whole scenario, or this much of the long ones (the
#: deviation grows with time only through the closed loop, which is stable in every seed)
MAX_DURATION = 4.0

#: position, length and velocity fields [m, m/s, rad]: the kernels' round-off (~1e-15 relative
#: per operation) through ≤ 4000 periods of a stable closed loop; the largest seen is 1.1e-10 m
#: (trevisani2006_line, where the LP's vertex is exact in the kernel and DAQP leaves cables at
#: bounds by ~1e-11 N). 1e-8 leaves two orders of margin and still catches a wrong term (an
#: error of one physics step shows as ~1e-4).
KINEMATIC_TOL = 1e-8
#: tensions and torques [N, N·m]: the distribution's own difference, DAQP's primal tolerance
#: BOUND_TOL = 1e-6 N, amplified by the pulleys' dynamics on the slack-capable SCARA (seen
#: 4.9e-6 N on trevisani2006_circle_slack, whose cables go through zero tension)
FORCE_TOL = 1e-4
_FORCE_FIELDS = ("tension", "tension_command", "motor_torque")
#: winch angles and rates [rad, rad/s]: the spools of the slack-capable SCARA integrate the
#: tension difference above through their own inertia (seen 5.0e-8 rad/s there)
MOTOR_TOL = 1e-6
_MOTOR_FIELDS = ("motor_angle", "motor_velocity")
#: the tolerance of each field that is not kinematic
FIELD_TOLERANCES = {f: FORCE_TOL for f in _FORCE_FIELDS} | {f: MOTOR_TOL for f in _MOTOR_FIELDS}


def _mujoco_only(scenario: Scenario) -> Scenario:
    # the analytic comparison runs the Python loop; the kernels are compared on MuJoCo alone
    return replace(scenario, file=scenario.file.model_copy(update={"compare": CompareSection()}))


def _scenario(name: str) -> Scenario:
    scenario = _mujoco_only(load_scenario(SCENARIOS / f"{name}.toml"))
    duration = scenario.n_periods * scenario.period
    if duration > MAX_DURATION:
        scenario = scenario.with_duration(MAX_DURATION)
    return scenario


#: seeds whose comparison took over 8 s in the full suite (2 workers on 2 shared cores): marked
#: slow, so that the quick loop (``-m "not slow"``) keeps the others
SLOW_SEEDS = {
    "khosravi2011_setpoint",
    "kntu_lspb_pinv",
    "kntu_tilt_beyond_workspace",
    "trevisani2006_circle",
}


@pytest.mark.parametrize(
    "name", [pytest.param(s, marks=pytest.mark.slow) if s in SLOW_SEEDS else s for s in SEEDS]
)
def test_compiled_loop_logs_what_the_python_loop_logs(name: str, tmp_path: Path) -> None:
    scenario = _scenario(name)
    fast = run_scenario(scenario, tmp_path / "compiled", quiet=True, engine="compiled")
    slow = run_scenario(scenario, tmp_path / "python", quiet=True, engine="python")
    assert fast.summary["engine"] == "compiled"
    assert slow.summary["engine"].startswith("python")
    assert fast.status == slow.status == "completed"
    a, b = read_mcap(fast.path), read_mcap(slow.path)
    assert len(a) == slow.summary["records"]
    assert_same_logs(a, b, FIELD_TOLERANCES, KINEMATIC_TOL)
    for key in ("control_steps", "physics_steps", "infeasible_tension_steps", "records"):
        assert fast.summary[key] == slow.summary[key], key
    for key in ("max_position_error_m", "max_orientation_error_rad"):
        assert math.isclose(fast.summary[key], slow.summary[key], abs_tol=KINEMATIC_TOL), key
    for key in ("min_tension_n", "max_tension_n"):
        assert math.isclose(fast.summary[key], slow.summary[key], abs_tol=FORCE_TOL), key


def test_the_default_loop_is_compiled_and_deterministic(tmp_path: Path) -> None:
    scenario = _scenario("trevisani2006_circle").with_duration(0.5)
    payloads = []
    for run in ("a", "b"):
        result = run_scenario(scenario, tmp_path / run, quiet=True)
        assert result.summary["engine"] == "compiled"
        payloads.append(read_mcap(result.path)["position"].tobytes())
    assert payloads[0] == payloads[1]


def test_a_part_without_kernel_runs_in_python_or_is_refused(tmp_path: Path) -> None:
    scenario = _scenario("trevisani2006_step").with_duration(0.05)
    text = scenario.text.replace('method = "lp"', 'method = "lp"\nsolver = "clarabel"')
    path = tmp_path / "clarabel.toml"
    path.write_text(text)
    other = load_scenario(path).with_duration(0.05)
    result = run_scenario(other, tmp_path / "auto", quiet=True)
    assert result.status == "completed"
    assert result.summary["engine"].startswith("python (")
    assert "configuration has no compiled kernel" in result.summary["engine"]
    with pytest.raises(EngineUnavailable, match="no compiled loop"):
        run_scenario(other, tmp_path / "compiled", quiet=True, engine="compiled")
    assert not (tmp_path / "compiled" / "clarabel.mcap").exists()


def test_a_comparison_without_plant_kernels_is_not_compiled(tmp_path: Path) -> None:
    # every paper's plant and the generic plant of every drive have kernels
    # (tests/test_compiled_plants.py); an analytic plant of another class (here a user's
    # subclass of the generic plant) has none: the loop is not compiled, and the reason says so
    from cablesim.analytic.generic import GenericPlatformModel, params_from_robot
    from cablesim.control.registry import build_controller
    from cablesim.runner import compile_loop, prepare_run
    from cablesim.runner.setup import _make_controller

    class MyPlant(GenericPlatformModel):
        pass

    scenario = load_scenario(SCENARIOS / "khosravi2011_setpoint.toml").with_duration(0.05)
    robot, state, trajectory, controller = prepare_run(scenario)
    plant = MyPlant(params_from_robot(robot))
    plant_controller = _make_controller(build_controller, scenario, robot)
    program, comparison, why = compile_loop(
        scenario, robot, state, trajectory, controller, plant, plant_controller
    )
    assert program is None and comparison is None
    assert "the analytic comparison runs beside the loop" in why
    assert "no compiled kernel for the analytic plant MyPlant" in why


def test_a_compiler_failure_falls_back_to_python(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import cablesim.compiled.program as program

    def broken(*args: object, **kwargs: object) -> None:
        raise RuntimeError("no machine code today")

    monkeypatch.setattr(program, "compile_run", broken)
    scenario = _scenario("kntu_freefall").with_duration(0.01)
    result = run_scenario(scenario, tmp_path, quiet=True)
    assert result.status == "completed"
    assert (
        "compiling the loop failed: RuntimeError: no machine code today"
        in (result.summary["engine"])
    )


def _edited(tmp_path: Path, name: str, old: str, new: str, duration: float) -> Scenario:
    text = (SCENARIOS / f"{name}.toml").read_text()
    assert old in text
    path = tmp_path / f"{name}_edited.toml"
    path.write_text(text.replace(old, new, 1))
    return load_scenario(path).with_duration(duration)


def _both(scenario: Scenario, tmp_path: Path) -> tuple[object, object]:
    fast = run_scenario(scenario, tmp_path / "compiled", quiet=True, engine="compiled")
    slow = run_scenario(scenario, tmp_path / "python", quiet=True, engine="python")
    return fast, slow


def test_an_unreachable_wrench_under_raise_fails_both_loops_at_the_same_step(
    tmp_path: Path,
) -> None:
    # 60 N cannot hold the 4 kg platform's weight spread over the cables' angles: the first
    # distribution is out of reach and the policy is to raise
    scenario = _edited(
        tmp_path,
        "khosravi2011_setpoint",
        "t_max = 1000.0",
        't_max = 60.0\nfallback = "raise"',
        0.05,
    )
    fast, slow = _both(scenario, tmp_path)
    for result in (fast, slow):
        assert result.status == "failed"  # type: ignore[attr-defined]
        assert result.exit_code == 1  # type: ignore[attr-defined]
        assert result.message.startswith("step 0 (t = 0 s): ")  # type: ignore[attr-defined]
        assert "InfeasibleTensions" in result.message  # type: ignore[attr-defined]
    # the log holds what ran before the failure in both: here nothing
    assert fast.summary["records"] == slow.summary["records"] == 0  # type: ignore[attr-defined]


def test_a_mujoco_warning_stops_both_loops_at_the_same_step(tmp_path: Path) -> None:
    # from t = 10 ms a tension command above MuJoCo's 1e10 limit on ctrl (the actuators' range
    # opened to allow it): MuJoCo zeroes it and warns
    scenario = _edited(
        tmp_path,
        "kntu_freefall",
        "command = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
        "schedule = [{t = 0.0, command = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]},\n"
        "  {t = 0.01, command = [1e300, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}]",
        0.05,
    )
    text = scenario.text.replace(
        "cable_weight = false", "cable_weight = false\ntension_max = 1e300"
    )
    path = tmp_path / "kntu_freefall_edited.toml"
    path.write_text(text)
    scenario = load_scenario(path).with_duration(0.05)
    fast, slow = _both(scenario, tmp_path)
    for result in (fast, slow):
        assert result.status == "diverged"  # type: ignore[attr-defined]
    assert fast.message == slow.message  # type: ignore[attr-defined]
    assert "badctrl" in fast.message and "step 10" in fast.message  # type: ignore[attr-defined]
    assert fast.summary["records"] == slow.summary["records"]  # type: ignore[attr-defined]


def test_a_reference_out_of_all_reach_fails_both_loops_at_the_same_step(tmp_path: Path) -> None:
    # a target 1e300 m away: the decentralized PD's wrench overflows to a non-finite one
    scenario = _edited(
        tmp_path, "kntu_lspb_qp", "end = [0.3, 0.3, 0.3]", "end = [1e300, 0.3, 0.3]", 0.05
    )
    scenario = _mujoco_only(scenario)
    with np.errstate(all="ignore"):
        fast, slow = _both(scenario, tmp_path)
    for result in (fast, slow):
        assert result.status == "failed"  # type: ignore[attr-defined]
        assert result.exit_code == 1  # type: ignore[attr-defined]
        assert result.message.startswith("step 1 (t = 0.001 s): ")  # type: ignore[attr-defined]
    assert "not finite" in fast.message  # type: ignore[attr-defined]
    assert fast.summary["records"] == slow.summary["records"]  # type: ignore[attr-defined]


def test_a_step_hook_without_kernel_keeps_the_python_loop(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the cable-inertia hook cannot be compiled on some model: the run must not lose it
    import cablesim.compiled.cable_inertia as cable_inertia

    monkeypatch.setattr(cable_inertia, "compile_cable_inertia", lambda *args: None)
    scenario = _scenario("kntu_freefall").with_duration(0.01)
    result = run_scenario(scenario, tmp_path, quiet=True)
    assert result.status == "completed"
    assert "the step hook CableInertia has no compiled kernel" in result.summary["engine"]


@pytest.mark.parametrize(
    "name", ["khosravi2011_setpoint", "trevisani2006_circle_slack", "kntu_lspb_qp"]
)
def test_block_payloads_are_the_bytes_of_one_record_at_a_time(name: str) -> None:
    # the column-wise payloads against orjson on each record's fields, as Recorder.record
    # writes them (sorted keys, numpy arrays): byte for byte
    import orjson

    from cablesim.compiled.program import compile_run
    from cablesim.runner import prepare_run

    scenario = _scenario(name)
    robot, state, trajectory, controller = prepare_run(scenario)
    controller.reset(state)
    run, why = compile_run(
        robot,
        state,
        trajectory,
        controller,
        n_periods=scenario.n_periods,
        steps_per_period=scenario.steps_per_period,
        record_every=1,
        period=scenario.period,
        z0=float(state.position[2]),
        bad_warnings=[],
    )
    assert run is not None, why
    _, _, rows, _ = run.run_block(0)
    assert rows > 100
    options = orjson.OPT_SERIALIZE_NUMPY | orjson.OPT_SORT_KEYS
    expected = [(t, orjson.dumps({"t": t, **f}, option=options)) for t, f in run.records_of(rows)]
    assert run.payloads(run.take(rows)) == expected
