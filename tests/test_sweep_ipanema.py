"""The shipped sweep on an imported robot, ``sweeps/ipanema1_gains.toml`` (CASPR's IPAnema 1 under
the decentralised PD: three gains × two payloads), run through the command line with a shorter
duration: every case completes, runs what its row says, its metrics are those of its own log,
and the gain and the payload reach the physics the way the sweep file's header says."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
from test_sweep import attachment, read_csv, state_payloads

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

REPO = Path(__file__).resolve().parents[1]
SWEEP = REPO / "sweeps" / "ipanema1_gains.toml"
#: simulated time per case [s]: the lift's first blend (0.2 s) and part of its cruise
DURATION = 0.5
#: the metrics of a case are its own log's numbers, written by the same code path: exact
EXACT = 0.0


@pytest.fixture(scope="module")
def rows(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[dict[str, str]]]:
    out = tmp_path_factory.mktemp("ipanema1_gains")
    command = [sys.executable, "-m", "cablesim.cli", "sweep", str(SWEEP), "--out", str(out)]
    done = subprocess.run(
        [*command, "--duration", str(DURATION), "--workers", "1", "--quiet"],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
        cwd=REPO,
    )
    assert done.returncode == 0, done.stderr
    return out, read_csv(out / "results.csv")


def test_every_case_runs_what_its_row_says(rows: tuple[Path, list[dict[str, str]]]) -> None:
    out, table = rows
    spec = tomllib.loads(SWEEP.read_text())
    gains, payloads = spec["grid"]["controller.kp"], spec["grid"]["robot.overrides.payload_mass"]
    assert [
        (float(r["controller.kp"]), float(r["robot.overrides.payload_mass"])) for r in table
    ] == [(kp, m) for kp in gains for m in payloads]
    for row in table:
        assert row["status"] == "completed" and row["exit_code"] == "0", row
        log = out / row["mcap"]
        scenario = tomllib.loads(attachment(log, "scenario.toml").decode())
        assert scenario["robot"]["name"] == "caspr_ipanema_1"
        assert scenario["controller"]["kp"] == float(row["controller.kp"])
        assert scenario["robot"]["overrides"]["payload_mass"] == float(
            row["robot.overrides.payload_mass"]
        )
        records = [json.loads(p) for p in state_payloads(log)]
        periods = records[:-1]  # the final state's record is not a control period
        error = max(math.dist(r["position"], r["reference_position"]) for r in periods)
        tensions = [t for r in periods for t in r["tension"]]
        assert abs(float(row["max_position_error_m"]) - error) <= EXACT
        assert abs(float(row["max_tension_n"]) - max(tensions)) <= EXACT


def test_gain_and_payload_reach_the_physics(rows: tuple[Path, list[dict[str, str]]]) -> None:
    _, table = rows
    by = {(float(r["controller.kp"]), float(r["robot.overrides.payload_mass"])): r for r in table}
    gains = sorted({kp for kp, _ in by})
    payloads = sorted({m for _, m in by})
    for m in payloads:
        # the stiffer loop follows the reference more closely
        errors = [float(by[kp, m]["max_position_error_m"]) for kp in gains]
        assert errors == sorted(errors, reverse=True) and len(set(errors)) == len(errors), errors
    for kp in gains:
        # the heavier platform needs more tension: at least the extra weight shared by the four
        # upper cables, which hold it (at most the whole extra weight on one cable)
        light, heavy = (float(by[kp, m]["max_tension_n"]) for m in payloads)
        extra = (payloads[1] - payloads[0]) * 9.81
        assert extra / 4 < heavy - light < extra, (light, heavy)
