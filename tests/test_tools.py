"""The benchmark runs and writes its report (its figures are not checked here: speed is measured
by the tool, and a shared machine makes timed assertions meaningless)."""

from __future__ import annotations

import importlib.util
import json
import math
import os
import subprocess
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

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


@pytest.mark.slow  # builds kntu_lspb_qp's loop twice (from the kernel cache once compiled)
def test_profile_compiled_no_compare_builds_the_loop_a_run_without_it_steps() -> None:
    # kntu_lspb_qp's file enables [compare]: the tool builds the analytic comparison beside
    # the loop unless told not to, as `cablesim run` builds the loop with the comparison off
    spec = importlib.util.spec_from_file_location(
        "cablesim_profile_compiled", REPO / "tools" / "profile_compiled.py"
    )
    assert spec is not None and spec.loader is not None
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    robot, _, comparison = tool._build("kntu_lspb_qp")
    assert comparison is not None and robot.name == "kntu_cdrpm"
    _, _, comparison = tool._build("kntu_lspb_qp", compare=False)
    assert comparison is None


@pytest.mark.slow
def test_run_parts_accounts_every_part_of_a_run(tmp_path: Path) -> None:
    # every part tools/run_parts.py times is a function that still exists (it wraps them by
    # name) and is reached by a run: the loop kernel and the writer's parts are timed. Only
    # signs are checked: a difference of two short runs' CPU times is noise on a shared machine
    tool = REPO / "tools" / "run_parts.py"
    command = [sys.executable, str(tool), "trevisani2006_circle", "--periods", "200", "2200"]
    command += ["--repeats", "1", "--every", "1", "--encoding", "protobuf", "--json"]
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    done = subprocess.run(
        command, capture_output=True, text=True, timeout=900, cwd=tmp_path, env=env
    )
    assert done.returncode == 0, done.stderr
    row = json.loads(done.stdout.splitlines()[-1])
    assert row["scenario"] == "trevisani2006_circle" and row["floor_cpu_us"] > 0.0
    assert row["record_every"] == 1 and row["encoding"] == "protobuf"  # as asked, not the file's
    for part in ("process", "loop kernel", "block thread", "MCAP writer", "payloads"):
        assert math.isfinite(row[part]), part
    assert row["loop kernel"] > 0.0 and row["payloads"] > 0.0 and row["MCAP writer"] > 0.0


# ---------------------------------------------------------------- the README's tables as Markdown
# The Markdown writers of tools/bench.py run here on small made-up result dicts (no benchmark is
# run): each table's heading row must be the one the README's Performance section shows, and each
# cell must come from its own key, formatted as the README prints it.


@pytest.fixture(scope="module")
def bench_tool() -> ModuleType:
    spec = importlib.util.spec_from_file_location("cablesim_bench_md", REPO / "tools" / "bench.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def _readme_performance() -> list[str]:
    text = (REPO / "README.md").read_text()
    return text[text.index("\n## Performance\n") : text.index("\n## Development\n")].splitlines()


def _step_row(name: str, compare: bool) -> dict[str, Any]:
    return {
        "scenario": name,
        "robot": "kntu_cdrpm",
        "integrator": "rk4",
        "timestep_s": 0.001,
        "steps_per_period": 2,
        "mj_step_nstep_us": 9.46,
        "mj_step_python_us": 9.81,
        "run_mujoco_only": {"us_per_physics_step": 21.6},
        "ratio_mujoco_only": 2.284,
        "run_python_loop": {"us_per_physics_step": 535.2},
        "ratio_python_loop": 56.43,
        "compare": compare,
        "run_as_file": {"us_per_physics_step": 28.4},
        "ratio_as_file": 3.002,
    }


def test_step_table_is_the_readmes(bench_tool: ModuleType) -> None:
    lines = bench_tool._scenario_table([_step_row("a", True), _step_row("b", False)])
    assert lines[0] in _readme_performance()
    assert lines[2] == (
        "| a | kntu_cdrpm | rk4, 1 ms ×2 | 9.5 | 9.8 | 22 | 2.3× | 535 | 56.4× | 28 | 3.0× |"
    )
    assert lines[3].endswith("| 535 | 56.4× | (same) |  |")


def _writer_row(name: str, scale: float, side: dict[str, float] | None) -> dict[str, Any]:
    # every case and ratio a value of its own, so that a cell read from the wrong key shows
    cases = ("every step", "every 10th", "off", "every step protobuf", "every 10th protobuf")
    row: dict[str, Any] = {
        label: {"wall_ratio": scale * (1.0 + i), "cpu_ratio": scale * (1.5 + i)}
        for i, label in enumerate(cases)
    }
    row.update(scenario=name, floor_us=6.75, floor_cpu_us=6.53, floor_timed_us=10.26, zstd={})
    if side is not None:
        row["writer_side_us"] = side
    return row


def test_writer_table_is_the_readmes(bench_tool: ModuleType) -> None:
    rows = [
        _writer_row("a", 1.0, {"json": 5.88, "protobuf": 5.44}),
        _writer_row("b", 0.1, {"json": 9.9, "protobuf": 1.807}),
    ]
    text = bench_tool.writer_markdown(rows, (0.3, 0.4, 0.5), (0.6, 0.7, 0.8))
    lines = text.splitlines()
    head = next(x for x in lines if x.startswith("| scenario | floor [µs/step]: CPU"))
    assert head in _readme_performance()
    # CPU: every step protobuf (4.5), every step JSON (1.5), off (3.5); wall: protobuf (4.0)
    assert "| a | 6.5 / 10.3 | 4.50× | 1.50× | 3.50× | 4.00× |" in lines
    assert "| b | 6.5 / 10.3 | 0.45× | 0.15× | 0.35× | 0.40× |" in lines
    side = "The writer side alone, per recorded period: JSON 5.9–9.9 µs, protobuf 1.8–5.4 µs"
    assert side + " of CPU." in lines
    assert "load average (1, 5, 15 min) 0.3 0.4 0.5 at the start, 0.6 0.7 0.8 at the end" in text
    # every measured column follows, as the console prints it
    assert "\n".join(bench_tool._writer_table(rows)) in text
    without = bench_tool.writer_markdown([_writer_row("c", 1.0, None)], (0.0,) * 3, (0.0,) * 3)
    assert "writer side alone, per recorded period" not in without
    one = bench_tool._writer_side_line([_writer_row("d", 1.0, {"json": 5.81, "protobuf": 3.7})])
    assert one.endswith(": JSON 5.8 µs, protobuf 3.7 µs of CPU.")


def _scaling_row(cables: int) -> dict[str, Any]:
    # every key a value of its own (a tenth apart), so that a cell read from the wrong key shows
    keys = ("floor_us", "run_us", "ratio", "floor_cpu_us", "run_cpu_us", "cpu_ratio")
    row: dict[str, Any] = {k: cables + 0.1 * (i + 1) for i, k in enumerate(keys)}
    row.update(cables=cables, robot="3T point", run_cpu_sparse_us=cables + 0.7)
    row["cpu_ratio_sparse"] = cables + 0.8
    return row


def test_scaling_table_is_the_readmes(bench_tool: ModuleType) -> None:
    lines = bench_tool._scaling_summary_table([_scaling_row(4), _scaling_row(16)])
    assert lines[0] in _readme_performance()
    assert lines[1] == "|---:|---|---:|---:|---:|---:|---:|"
    # floor CPU, the loop at 10 records/s and its ratio, every period and its ratio
    assert lines[2:] == [
        "| 4 | 3T point | 4.4 | 4.7 | 4.8× | 4.5 | 4.6× |",
        "| 16 | 3T point | 16.4 | 16.7 | 16.8× | 16.5 | 16.6× |",
    ]


def test_first_run_table_is_the_readmes(bench_tool: ModuleType) -> None:
    result = {
        "warmup_s": 198.98,
        "warm_cache_given": False,
        "load": [7.70, 6.09, 4.95, 4.83],
        "rows": [
            {
                "scenario": "long",
                "cold_wall_s": None,
                "cold_cpu_s": None,
                "cold_engine": "compiles first",
                "after_warmup_wall_s": 7.12,
                "after_warmup_cpu_s": 2.76,
                "after_warmup_engine": "compiled",
            },
            {
                "scenario": "short",
                "cold_wall_s": 9.447,
                "cold_cpu_s": 4.425,
                "cold_engine": "python (the compiled loop is not compiled yet)",
                "after_warmup_wall_s": 4.29,
                "after_warmup_cpu_s": 1.9503,
                "after_warmup_engine": "compiled",
            },
        ],
    }
    lines = bench_tool._quickstart_table(result)
    assert lines[0].startswith("`cablesim warmup` of these files on an empty cache: 199 s")
    assert "load average 4.8–7.7" in lines[0]
    assert lines[2] in _readme_performance()
    assert lines[4:] == [
        "| long | – | compiles first | 7.1 (2.8) | compiled |",
        "| short | 9.4 (4.4) | python | 4.3 (2.0) | compiled |",
    ]


def test_markdown_report_holds_each_table_with_its_conditions(bench_tool: ModuleType) -> None:
    report = {
        "machine": {"processor": "x86_64", "python": "3.11.7", "mujoco": "4.2.0"},
        "scenarios": [_step_row("a", False)],
        "scaling": [_scaling_row(6)],
        "load": {"start": [0.3, 0.5, 1.0], "end": [1.3, 1.0, 1.0]},
    }
    report["machine"].update(numpy="2.4.6", numba="0.68.0")
    text = bench_tool.markdown(report)
    assert "x86_64, Python 3.11.7, MuJoCo 4.2.0, numpy 2.4.6, numba 0.68.0; load average" in text
    assert "0.3 0.5 1.0 at the start, 1.3 1.0 1.0 at the end" in text
    for table in (
        bench_tool._scenario_table(report["scenarios"]),
        bench_tool._scaling_summary_table(report["scaling"]),
        bench_tool._scaling_table(report["scaling"]),
    ):
        assert "\n".join(table) in text
