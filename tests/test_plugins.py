"""Plug-ins: controllers and trajectories registered from outside cablesim.

A controller of one's own is named in a scenario once it is registered (in code, by
``--plugin FILE.py`` or by an installed package's entry point); its config model validates its
table like the built-ins'; ``run_scenario`` takes controller objects; a plug-in with a numba
kernel runs in the compiled loop with no edit inside cablesim, one without runs in the Python
loop and says why. The worked example is ``examples/sliding_mode.py`` (``docs/extending.md``).
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap
from collections.abc import Iterator
from pathlib import Path
from typing import Any, Literal

import numba
import numpy as np
import pytest
from pydantic import BaseModel, ConfigDict, Field

from cablesim.control import Controller, ControlOutput
from cablesim.exceptions import CablesimError
from cablesim.plugins import (
    ControllerUnavailable,
    PluginError,
    controllers,
    load_plugin,
    register_controller,
    register_trajectory,
    trajectories,
)
from cablesim.recording import read_mcap
from cablesim.runner import prepare_run, run_scenario
from cablesim.scenario import ScenarioError, load_scenario, parse_scenario

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "sliding_mode.py"
EXAMPLE_SCENARIO = REPO / "examples" / "sliding_mode.toml"
CABLESIM = [sys.executable, "-m", "cablesim.cli"]
#: a subprocess imports MuJoCo, numpy and numba (and may compile the kernels on first use)
CLI_TIMEOUT = 300.0  # [s]
#: the compiled and the Python loop run the same kernel function (compiled, and as Python): the
#: same IEEE operations in the same order, so the logs agree to round-off carried through the
#: closed loop (test_compiled_runner.py's KINEMATIC_TOL, the bound asked of every built-in)
KINEMATIC_TOL = 1e-8  # [m, rad]
#: the tension solve against numpy's SVD pseudo-inverse: both are exact up to the conditioning
#: of W Wᵀ (~1e2 on the KNTU frame) times the rounding of ~100 N tensions (1e-14 N)
TENSION_TOL = 1e-9  # [N]


#: a plug-in file with a Python-only controller (no kernel: the Python loop), ``hold_tension``:
#: every cable at ``tension`` [N]
HOLD_TENSION_PLUGIN = textwrap.dedent(
    """\
    from typing import Literal
    import numpy as np
    from pydantic import BaseModel, ConfigDict
    from cablesim import register_controller
    from cablesim.control import Controller, ControlOutput

    class Config(BaseModel):
        model_config = ConfigDict(strict=True, extra="forbid")
        type: Literal["hold_tension"] = "hold_tension"
        tension: float

    class HoldTension(Controller):
        input_kind = "cable_tension"
        def __init__(self, config, robot):
            self.tension, self.m = config["tension"], robot.n_cables
        def compute(self, t, state, reference):
            c = np.full(self.m, self.tension)
            return ControlOutput(c, c.copy(), "open_loop")

    register_controller(
        "hold_tension", config=Config, factory=HoldTension, input_kind="cable_tension"
    )
    """
)


def _scenario_text(*controller: str) -> str:
    """A KNTU scenario whose ``[controller]`` table holds the lines ``controller`` (from line
    9 on)."""
    lines = [
        "duration = 0.01",
        "[robot]",
        'name = "kntu_cdrpm"',
        "[physics]",
        "timestep = 0.001",
        "[initial]",
        'keyframe = "home"',
        "[controller]",
        *controller,
    ]
    return "\n".join(lines) + "\n"


_EIGHT = "command = [100.0, 100.0, 100.0, 100.0, 100.0, 100.0, 100.0, 100.0]"


# ------------------------------------------------------------------ a Python-only plug-in
class ConstantTensionConfig(BaseModel):
    model_config = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False, frozen=True)

    type: Literal["constant_tension"] = "constant_tension"
    tension: float = Field(gt=0)
    """[N]"""


class ConstantTension(Controller):
    """Every cable at ``tension`` [N] (no kernel: runs in the Python loop)."""

    input_kind = "cable_tension"

    def __init__(self, tension: float, n_cables: int) -> None:
        self.tension = tension
        self.n_cables = n_cables

    @classmethod
    def from_config(cls, config: dict[str, Any], robot: Any) -> ConstantTension:
        return cls(config["tension"], robot.n_cables)

    def compute(self, t: float, state: Any, reference: Any) -> ControlOutput:
        command = np.full(self.n_cables, self.tension)
        return ControlOutput(command, command.copy(), "open_loop")


class TorqueController(ConstantTension):
    input_kind = "motor_torque"


@pytest.fixture
def constant_tension() -> Iterator[None]:
    register_controller(
        "constant_tension",
        config=ConstantTensionConfig,
        factory=ConstantTension,
        drives=("force",),
        input_kind="cable_tension",
    )
    yield
    controllers.remove("constant_tension")


def _issues(text: str) -> list[str]:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, display="s.toml")
    return [str(i) for i in info.value.issues]


def test_registered_controller_is_named_and_validated_by_its_model(constant_tension: None) -> None:
    good = parse_scenario(_scenario_text('type = "constant_tension"', "tension = 80.0"))
    assert good.controller.type == "constant_tension"
    assert good.controller_config == {"tension": 80.0}
    # its own fields, in the same FILE:LINE: path: reason form as the built-ins'
    found = _issues(_scenario_text('type = "constant_tension"', 'tension = "80"'))
    assert found == ["s.toml:10: controller.tension: Input should be a valid number, got '80'"]
    found = _issues(_scenario_text('type = "constant_tension"', "tension = true"))
    assert found == ["s.toml:10: controller.tension: Input should be a valid number, got True"]
    found = _issues(_scenario_text('type = "constant_tension"', "tension = 1.0", "kp = 2.0"))
    assert found == ["s.toml:11: controller.kp: unknown field; expected one of: tension"]


def test_drives_in_the_entry_are_checked(constant_tension: None) -> None:
    text = _scenario_text('type = "constant_tension"', "tension = 1.0").replace(
        "kntu_cdrpm", "cddr_scara"
    )
    found = _issues(text.replace('keyframe = "home"', ""))
    assert len(found) == 1 and "controller.type: constant_tension drives force robots" in found[0]


def test_unknown_controller_lists_the_registered_ones() -> None:
    found = _issues(_scenario_text('type = "sliding_mode_x"'))
    assert len(found) == 1
    assert found[0].startswith("s.toml:9: controller.type: unknown controller 'sliding_mode_x'")
    for name in ("open_loop", "cable_space_pd", "computed_torque", "decentralized_pd"):
        assert name in found[0]
    assert "--plugin" in found[0]


def test_a_config_model_must_name_its_type(constant_tension: None) -> None:
    with pytest.raises(PluginError, match="type field takes \\['constant_tension'\\]"):
        register_controller("other_name", config=ConstantTensionConfig, factory=ConstantTension)


def test_a_taken_name_needs_replace(constant_tension: None) -> None:
    with pytest.raises(PluginError, match="registered already"):
        register_controller(
            "constant_tension", config=ConstantTensionConfig, factory=TorqueController
        )
    with pytest.raises(PluginError, match="identifier"):
        register_controller("not a name", config=ConstantTensionConfig, factory=ConstantTension)
    with pytest.raises(PluginError, match="input_kind"):
        register_controller(
            "x_kind", config=ConstantTensionConfig, factory=ConstantTension, input_kind="volts"
        )


def test_controller_without_kernel_runs_in_the_python_loop(
    constant_tension: None, tmp_path: Path
) -> None:
    scenario = parse_scenario(_scenario_text('type = "constant_tension"', "tension = 100.0"))
    result = run_scenario(scenario, tmp_path, quiet=True)
    assert result.status == "completed"
    engine = result.summary["engine"]
    assert engine.startswith("python (") and "no compiled kernel for the controller" in engine
    log = read_mcap(result.path)
    assert log.metadata["controller"] == "constant_tension"
    np.testing.assert_array_equal(log.fields["tension_command"][0], np.full(8, 100.0))


def test_run_scenario_takes_a_controller_object(tmp_path: Path) -> None:
    scenario = load_scenario(REPO / "scenarios" / "kntu_static100.toml").with_duration(0.01)
    result = run_scenario(scenario, tmp_path, quiet=True, controller=ConstantTension(70.0, 8))
    assert result.status == "completed"
    log = read_mcap(result.path)
    assert log.metadata["controller"] == "ConstantTension"
    np.testing.assert_array_equal(log.fields["tension_command"][-1], np.full(8, 70.0))
    # the command kind is checked against the drive as for a scenario's own controller
    with pytest.raises(CablesimError, match="commands motor_torque"):
        run_scenario(scenario, tmp_path, quiet=True, controller=TorqueController(1.0, 8))
    # a registered name: the scenario's own table when the file names it
    result = run_scenario(scenario, tmp_path, quiet=True, controller="open_loop")
    assert result.status == "completed"
    with pytest.raises(ControllerUnavailable, match="unknown controller 'nope'"):
        run_scenario(scenario, tmp_path, quiet=True, controller="nope")


class _Sine:
    """A Python-only trajectory: x = 0.01·sin(2π t) [m] about the centre, spatial."""

    def __init__(self, amplitude: float) -> None:
        self.amplitude = amplitude
        self.t0, self.duration, self.dim = 0.0, 1.0, 3

    def evaluate(self, t: float) -> Any:
        from cablesim.trajectories import TrajectoryPoint

        w = 2 * np.pi
        z3 = np.zeros(3)
        p = np.array([self.amplitude * np.sin(w * t), 0.0, 0.0])
        v = np.array([self.amplitude * w * np.cos(w * t), 0.0, 0.0])
        a = np.array([-self.amplitude * w * w * np.sin(w * t), 0.0, 0.0])
        return TrajectoryPoint(t, p, v, a, np.array([1.0, 0, 0, 0]), z3, z3, 0.0)


class SineConfig(BaseModel):
    """``[trajectory]`` of the sine plug-ins."""

    model_config = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False, frozen=True)

    type: Literal["sine_x"] = "sine_x"
    amplitude: float = Field(gt=0, le=0.1)
    """[m]"""


@pytest.fixture
def sine() -> Iterator[None]:
    register_trajectory("sine_x", config=SineConfig, factory=_Sine)
    yield
    trajectories.remove("sine_x")


def test_registered_trajectory_is_validated_and_runs(sine: None, tmp_path: Path) -> None:
    base = _scenario_text('type = "open_loop"', _EIGHT)
    found = _issues(base + '[trajectory]\ntype = "sine_x"\namplitude = 0.5\n')
    assert found == [
        "s.toml:13: trajectory.amplitude: Input should be less than or equal to 0.1, got 0.5"
    ]
    scenario = parse_scenario(base + '[trajectory]\ntype = "sine_x"\namplitude = 0.01\n')
    result = run_scenario(scenario, tmp_path, quiet=True)
    assert "no compiled kernel for the trajectory _Sine" in result.summary["engine"]
    log = read_mcap(result.path)
    t = log.fields["t"]
    np.testing.assert_allclose(
        log.fields["reference_position"][:, 0], 0.01 * np.sin(2 * np.pi * t), rtol=0, atol=1e-15
    )


def test_unknown_trajectory_lists_the_registered_ones() -> None:
    found = _issues(
        _scenario_text('type = "open_loop"', _EIGHT) + '[trajectory]\ntype = "spiral"\n'
    )
    where = [f for f in found if "trajectory.type" in f]
    assert len(where) == 1 and "unknown trajectory 'spiral'" in where[0]
    assert "quintic_circle" in where[0] and "--plugin" in where[0]


def test_load_plugin_errors_are_plain(tmp_path: Path) -> None:
    with pytest.raises(PluginError, match="no such file"):
        load_plugin(tmp_path / "missing.py")
    with pytest.raises(PluginError, match="no such file or module"):
        load_plugin("no_such_module_for_cablesim")
    bad = tmp_path / "bad_plugin.py"
    bad.write_text("raise RuntimeError('broken on purpose')\n")
    with pytest.raises(PluginError, match="RuntimeError: broken on purpose"):
        load_plugin(bad)


# --------------------------------------------------------------------- the worked example
@pytest.fixture(scope="module")
def example() -> Any:
    return load_plugin(EXAMPLE)


def test_example_kernel_against_numpy(example: Any) -> None:
    """One period of the sliding-mode law at a pose off the reference, against the law written
    with numpy: the wrench from the formula and the tensions from np.linalg.pinv."""
    scenario = load_scenario(EXAMPLE_SCENARIO)
    robot, state, trajectory, controller = prepare_run(scenario)
    robot.set_task_state([0.01, -0.005, 0.004])
    state = robot.state()
    t = 0.8
    ref = trajectory.evaluate(t)
    out = controller.compute(t, state, ref)

    lam, k, phi, t_ref = 20.0, 2.0, 0.05, 100.0  # the example scenario's values
    m = float(robot.model.body("platform").mass[0])
    inertia = np.concatenate(([m] * 3, robot.model.body("platform").inertia))
    q, qr = state.orientation, np.asarray(ref.orientation)
    w0, v = q[0], -q[1:]  # q⁻¹
    err = qr[0] * v + w0 * qr[1:] + np.cross(qr[1:], v)
    err = 2.0 * np.sign(qr[0] * w0 - qr[1:] @ v) * err
    e = np.concatenate((np.asarray(ref.position) - state.position, err))
    de = np.concatenate(
        (
            np.asarray(ref.velocity) - state.linear_velocity,
            np.asarray(ref.angular_velocity) - state.angular_velocity,
        )
    )
    acc = np.concatenate((ref.acceleration, ref.angular_acceleration))
    s = de + lam * e
    wrench = inertia * (acc + lam * de + k * np.clip(s / phi, -1.0, 1.0))
    wrench[:3] -= m * robot.model.opt.gravity
    structure = state.structure_matrix
    ones = np.ones(robot.n_cables)
    expected = t_ref * ones + np.linalg.pinv(structure) @ (wrench - structure @ (t_ref * ones))

    assert out.solver_status == "pseudo_inverse" and out.feasible
    np.testing.assert_allclose(out.command, expected, rtol=0, atol=TENSION_TOL)
    np.testing.assert_allclose(structure @ out.command, wrench, rtol=0, atol=TENSION_TOL * 10)


def _cli(*args: str, cwd: Path, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    full = {**os.environ, "PYTHONPATH": str(REPO), **(env or {})}
    return subprocess.run(
        [*CABLESIM, *args], capture_output=True, text=True, timeout=CLI_TIMEOUT, cwd=cwd, env=full
    )


@pytest.mark.slow  # a command line that compiles the plug-in's loop, and the Python loop
def test_docs_extending_example_through_the_command_line(example: Any, tmp_path: Path) -> None:
    """What docs/extending.md shows: the example runs with --plugin, in the compiled loop, and
    logs what the Python loop logs (the loop of a plug-in is compiled in memory in each process:
    one compile here); without --plugin its name is unknown (exit 2, FILE:LINE, no traceback)."""
    assert (
        "cablesim run examples/sliding_mode.toml --plugin examples/sliding_mode.py"
        in (REPO / "docs" / "extending.md").read_text()
    )
    proc = _cli(
        "run",
        str(EXAMPLE_SCENARIO),
        "--plugin",
        str(EXAMPLE),
        "--duration",
        "1.0",
        "--quiet",
        "--out",
        str(tmp_path),
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    compiled = read_mcap(tmp_path / "sliding_mode.mcap")
    assert compiled.metadata["control_loop"] == "compiled"
    scenario = load_scenario(EXAMPLE_SCENARIO).with_duration(1.0)
    python = run_scenario(scenario, tmp_path / "p", quiet=True, engine="python")
    assert python.summary["engine"].startswith("python")
    a, b = compiled.fields, read_mcap(python.path).fields
    assert a["t"].shape == b["t"].shape
    for name in ("position", "orientation", "linear_velocity", "cable_length"):
        np.testing.assert_allclose(a[name], b[name], rtol=0, atol=KINEMATIC_TOL, err_msg=name)
    assert list(a["solver_status"]) == list(b["solver_status"])
    # and it tracks: the move is well inside the wrench-feasible workspace (the Python loop's
    # summary; the compiled loop's positions are the same to KINEMATIC_TOL)
    assert python.summary["max_position_error_m"] < 1e-4
    assert python.summary["infeasible_tension_steps"] == 0
    proc = _cli("run", str(EXAMPLE_SCENARIO), "--out", str(tmp_path), cwd=tmp_path)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    line = next(
        i
        for i, text in enumerate(EXAMPLE_SCENARIO.read_text().splitlines(), 1)
        if text.startswith('type = "sliding_mode"')
    )
    assert proc.stderr.startswith(
        f"{EXAMPLE_SCENARIO}:{line}: controller.type: unknown controller 'sliding_mode'"
    ), proc.stderr
    proc = _cli("run", str(EXAMPLE_SCENARIO), "--plugin", "no_such.py", cwd=tmp_path)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "--plugin no_such.py: no such file" in proc.stderr


def test_entry_point_of_an_installed_package(tmp_path: Path) -> None:
    """A package that declares ``[project.entry-points."cablesim.controllers"]`` adds its
    controller without --plugin (a real distribution on sys.path, found by importlib.metadata)."""
    site = tmp_path / "site"
    (site / "cable_extras-0.1.dist-info").mkdir(parents=True)
    (site / "cable_extras-0.1.dist-info" / "METADATA").write_text(
        "Metadata-Version: 2.1\nName: cable-extras\nVersion: 0.1\n"
    )
    (site / "cable_extras-0.1.dist-info" / "entry_points.txt").write_text(
        "[cablesim.controllers]\nhold_tension = cable_extras\n"
    )
    (site / "cable_extras.py").write_text(HOLD_TENSION_PLUGIN)
    path = tmp_path / "s.toml"
    path.write_text(_scenario_text('type = "hold_tension"', "tension = 90.0"))
    env = {"PYTHONPATH": os.pathsep.join([str(REPO), str(site)])}
    proc = _cli("run", str(path), "--quiet", "--out", str(tmp_path), cwd=tmp_path, env=env)
    assert proc.returncode == 0, proc.stderr
    log = read_mcap(tmp_path / "s.mcap")
    assert log.metadata["controller"] == "hold_tension"
    assert log.metadata["control_loop"].startswith("python (no compiled kernel")
    np.testing.assert_array_equal(log.fields["tension_command"][0], np.full(8, 90.0))


@pytest.mark.slow  # worker processes (full suite, 2 workers)
def test_sweep_workers_load_the_plugin(tmp_path: Path) -> None:
    """``cablesim sweep --plugin``: the cases name the plug-in's controller, and the worker
    processes (spawned, so they start with empty registries) load it before their case. The
    plug-in is Python-only, so that the workers run at once; a worker that loads a plug-in with a
    kernel and compiles its loop is test_dask_workers_load_the_plugin's."""
    plugin = tmp_path / "hold_tension.py"
    plugin.write_text(HOLD_TENSION_PLUGIN)
    base = tmp_path / "s.toml"
    base.write_text(_scenario_text('type = "hold_tension"', "tension = 90.0"))
    sweep = tmp_path / "tensions.toml"
    sweep.write_text(
        f'base = "{base}"\n[grid]\n"controller.tension" = [80.0, 90.0]\n[run]\nduration = 0.05\n'
    )
    out = tmp_path / "out"
    args = ["sweep", str(sweep), "--out", str(out), "--workers", "1", "--quiet"]
    proc = _cli(*args, "--plugin", str(plugin), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    import csv

    with (out / "results.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert sorted(r["controller.tension"] for r in rows) == ["80.0", "90.0"]
    assert {r["status"] for r in rows} == {"completed"}
    cases = sorted((out / "cases").glob("*.mcap"))
    assert len(cases) == 2
    for case in cases:
        log = read_mcap(case)
        assert log.metadata["controller"] == "hold_tension"
        want = float(np.unique(log.fields["tension_command"])[0])
        assert want in (80.0, 90.0)
        np.testing.assert_array_equal(log.fields["tension_command"][0], np.full(8, want))
    # without it the cases are refused before anything runs
    proc = _cli(*args, "--force", cwd=tmp_path)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "unknown controller 'hold_tension'" in proc.stderr


@numba.njit(cache=True)
def _sine_kernel(t, params, ref):
    amplitude, w = params[0][0], params[0][1]
    ref.t[0] = t
    s, c = math.sin(w * t), math.cos(w * t)
    for i in range(3):
        ref.position[i] = 0.0
        ref.velocity[i] = 0.0
        ref.acceleration[i] = 0.0
        ref.angular_velocity[i] = 0.0
        ref.angular_acceleration[i] = 0.0
    ref.position[0] = amplitude * s
    ref.velocity[0] = amplitude * w * c
    ref.acceleration[0] = -amplitude * w * w * s
    ref.orientation[0] = 1.0
    ref.orientation[1] = 0.0
    ref.orientation[2] = 0.0
    ref.orientation[3] = 0.0
    ref.yaw[0] = 0.0


class SineKConfig(SineConfig):
    type: Literal["sine_k"] = "sine_k"  # type: ignore[assignment]


def _compile_sine(trajectory: _Sine) -> Any:
    from cablesim.compiled.buffers import CompiledTrajectory

    return CompiledTrajectory(_sine_kernel, (np.array([trajectory.amplitude, 2 * np.pi]),))


@pytest.mark.slow  # a loop compiled in memory around the plug-in's trajectory kernel (~20 s in CI)
def test_trajectory_kernel_of_a_plugin_runs_in_the_compiled_loop(tmp_path: Path) -> None:
    """A trajectory plug-in with its own kernel: the compiled loop calls it in place of the
    built-in trajectory kernel, and logs what the Python loop logs from ``evaluate``."""
    register_trajectory("sine_k", config=SineKConfig, factory=_Sine, kernel=_compile_sine)
    try:
        text = _scenario_text('type = "open_loop"', _EIGHT).replace("0.01", "0.2", 1)
        scenario = parse_scenario(text + '[trajectory]\ntype = "sine_k"\namplitude = 0.01\n')
        compiled = run_scenario(scenario, tmp_path / "c", quiet=True, engine="compiled")
        python = run_scenario(scenario, tmp_path / "p", quiet=True, engine="python")
    finally:
        trajectories.remove("sine_k")
    assert compiled.summary["engine"] == "compiled"
    a, b = read_mcap(compiled.path).fields, read_mcap(python.path).fields
    # the kernel's sin against Python's: ≤ 1 ulp of the 0.01 m amplitude
    np.testing.assert_allclose(a["reference_position"], b["reference_position"], rtol=0, atol=1e-17)
    np.testing.assert_allclose(a["position"], b["position"], rtol=0, atol=KINEMATIC_TOL)


def test_broken_entry_point_is_a_plain_error(tmp_path: Path) -> None:
    site = tmp_path / "site"
    info = site / "broken_extras-0.1.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: broken-extras\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[cablesim.controllers]\nbroken = broken_extras\n")
    (site / "broken_extras.py").write_text("raise ImportError('needs a missing library')\n")
    env = {"PYTHONPATH": os.pathsep.join([str(REPO), str(site)])}
    proc = _cli("run", str(EXAMPLE_SCENARIO), cwd=tmp_path, env=env)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert "entry point broken = broken_extras (cablesim.controllers) failed to load" in proc.stderr
    assert "needs a missing library" in proc.stderr


def test_a_worker_without_the_file_loads_the_carried_source(tmp_path: Path) -> None:
    """A Dask worker on another machine has no copy of the plug-in file: the task carries the
    source text, which the worker writes to a file of its own and loads."""
    from cablesim.sweep.worker import load_task_plugins, task_plugins

    plugin = tmp_path / "carried_plugin.py"
    plugin.write_text(
        textwrap.dedent(
            """\
            from typing import Literal
            from pydantic import BaseModel
            from cablesim import register_controller

            class Config(BaseModel):
                type: Literal["carried_ctrl"] = "carried_ctrl"

            register_controller("carried_ctrl", config=Config, factory=lambda config, robot: None)
            """
        )
    )
    (carried,) = task_plugins([str(plugin)])
    assert carried == (str(plugin), plugin.read_text())
    plugin.unlink()  # as on a machine without the file
    try:
        load_task_plugins((carried,))
        assert "carried_ctrl" in controllers
        assert controllers.get("carried_ctrl").source.endswith("carried_plugin.py")
    finally:
        controllers.remove("carried_ctrl")


@pytest.mark.slow  # 12 s: a dask cluster (full suite, 2 workers)
def test_dask_workers_load_the_plugin(tmp_path: Path) -> None:
    """Dask worker processes (fresh interpreters) load the plug-in before their case."""
    distributed = pytest.importorskip("distributed")
    from cablesim.sweep.execute import run_sweep

    load_plugin(EXAMPLE)
    sweep = tmp_path / "gains.toml"
    sweep.write_text(f'base = "{EXAMPLE_SCENARIO}"\n[grid]\n"controller.slope" = [10.0]\n')
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        result = run_sweep(
            sweep,
            out_dir=tmp_path / "out",
            scheduler=cluster.scheduler_address,
            duration=0.05,
            quiet=True,
            plugins=[str(EXAMPLE)],
        )
    assert result.exit_code == 0, result.failed
    (row,) = result.rows
    assert row["status"] == "completed"
