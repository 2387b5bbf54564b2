"""The benchmark runs and writes its report (its figures are not checked here: speed is measured
by the tool, and a shared machine makes timed assertions meaningless)."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def test_bench_quick_writes_its_report(tmp_path: Path) -> None:
    out = tmp_path / "bench.json"
    done = subprocess.run(
        [
            sys.executable,
            str(REPO / "tools" / "bench.py"),
            "--quick",
            "--no-extras",
            "--scenario",
            "kntu_static100",
            "--json",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(REPO)},
    )
    assert done.returncode == 0, done.stderr
    assert "kntu_static100" in done.stdout and "goal ≤ 2×" in done.stdout
    report = json.loads(out.read_text())
    (row,) = report["scenarios"]
    assert row["scenario"] == "kntu_static100"
    assert row["run_mujoco_only"]["engine"] == "compiled"
    assert row["run_python_loop"]["engine"].startswith("python")
    for key in ("mj_step_nstep_us", "ratio_mujoco_only", "ratio_python_loop"):
        assert math.isfinite(row[key]) and row[key] > 0.0, key


def test_bench_pairs_the_plugin_example_with_a_builtin_controller() -> None:
    """The plug-in example's built-in baseline is the same scenario (robot, trajectory, timing,
    recording) under paper 002's PD with the pseudo-inverse distribution."""
    import importlib.util

    from cablesim.control.decentralized_pd import DecentralizedPD
    from cablesim.plugins import load_plugin
    from cablesim.runner import prepare_run
    from cablesim.scenario import load_scenario

    spec = importlib.util.spec_from_file_location("cablesim_bench", REPO / "tools" / "bench.py")
    assert spec is not None and spec.loader is not None
    bench = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = bench  # its dataclasses look their module up
    spec.loader.exec_module(bench)
    load_plugin(REPO / "examples" / "sliding_mode.py")
    example = load_scenario(REPO / "examples" / "sliding_mode.toml")
    benched = bench._benched([str(REPO / "examples" / "sliding_mode.toml")])
    assert [s.name for s in benched] == ["sliding_mode", "sliding_mode_decentralized_pd"]
    paired = benched[1]
    assert paired.controller.type == "decentralized_pd"
    for field in ("timestep", "period", "n_periods", "record_every", "integrator"):
        assert getattr(paired, field) == getattr(example, field), field
    assert paired.file.trajectory == example.file.trajectory
    assert paired.file.robot == example.file.robot
    _, _, _, controller = prepare_run(paired)
    assert type(controller) is DecentralizedPD and controller.tension.method == "pinv"


@pytest.mark.slow  # the tool compiles a loop of its own around each stage (~50 s in CI)
def test_profile_compiled_times_every_stage(tmp_path: Path) -> None:
    tool = REPO / "tools" / "profile_compiled.py"
    command = [sys.executable, str(tool), "kntu_lspb_qp", "--repeats", "1"]
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    done = subprocess.run(
        command, capture_output=True, text=True, timeout=900, cwd=tmp_path, env=env
    )
    assert done.returncode == 0, done.stderr
    for stage in ("mj_step", "step_period", "read_state", "controller", "plant advance"):
        line = next(x for x in done.stdout.splitlines() if x.strip().startswith(stage))
        assert math.isfinite(float(line.split()[-1])) and float(line.split()[-1]) > 0.0
