"""The benchmark runs and writes its report (its figures are not checked here: speed is measured
by the tool, and a shared machine makes timed assertions meaningless)."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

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
