"""A scenario cannot destroy files: its log stays inside the output folder and replaces only an
earlier cablesim log.

The inputs are the ones that did damage: ``recording.path = "../victim.txt"`` replaced a text
file next to the output folder with an MCAP (exit 0), ``"../../x.mcap"`` wrote two levels up.
The real command line runs as a subprocess; the files around are checked byte for byte after.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from cablesim.runner import MCAP_MAGIC, is_cablesim_log

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
CABLESIM = [sys.executable, "-m", "cablesim.cli"]
EXIT_BAD_INPUT = 2
PRECIOUS = b"notes that must survive\n"
#: the shortest run of kntu_static100 (one recorded period of 10 ms): every run here is a second
DURATION = "0.02"


def cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*CABLESIM, *args], capture_output=True, text=True, timeout=300, cwd=cwd, check=False
    )


def scenario_with_path(folder: Path, path: str) -> tuple[Path, int]:
    """kntu_static100 with ``recording.path = path``; (file, line of the path)."""
    text = (SCENARIOS / "kntu_static100.toml").read_text()
    assert "\n[recording]\n" in text
    text = text.replace("\n[recording]\n", f'\n[recording]\npath = "{path}"\n', 1)
    scenario = folder / "scenario.toml"
    scenario.write_text(text)
    line = 1 + text.splitlines().index(f'path = "{path}"')
    return scenario, line


@pytest.mark.parametrize(
    "path", ["../victim.txt", "../../x.mcap", "logs/../../victim.txt", "/tmp/x.mcap", "~/x.mcap"]
)
def test_recording_path_outside_the_output_folder_is_refused(tmp_path: Path, path: str) -> None:
    work = tmp_path / "a" / "b"
    (work / "out").mkdir(parents=True)
    victim = work / "victim.txt"
    victim.write_bytes(PRECIOUS)
    scenario, line = scenario_with_path(work, path)
    before = sorted(p for p in tmp_path.rglob("*"))
    proc = cli("run", str(scenario), "--out", "out", "--duration", DURATION, cwd=work)
    assert proc.returncode == EXIT_BAD_INPUT, (proc.stdout, proc.stderr)
    assert f"{scenario}:{line}: recording.path: " in proc.stderr, proc.stderr
    assert "output folder" in proc.stderr and "Traceback" not in proc.stderr
    assert victim.read_bytes() == PRECIOUS
    assert sorted(p for p in tmp_path.rglob("*")) == before  # nothing written anywhere


def test_existing_file_that_is_not_a_log_is_never_overwritten(tmp_path: Path) -> None:
    (tmp_path / "out").mkdir()
    victim = tmp_path / "out" / "victim.txt"
    victim.write_bytes(PRECIOUS)
    scenario, _ = scenario_with_path(tmp_path, "victim.txt")
    proc = cli("run", str(scenario), "--out", "out", "--duration", DURATION, cwd=tmp_path)
    assert proc.returncode == EXIT_BAD_INPUT, (proc.stdout, proc.stderr)
    assert proc.stderr.startswith(f"{scenario}: refusing to overwrite out/victim.txt")
    assert "not a cablesim log" in proc.stderr and "Traceback" not in proc.stderr
    assert victim.read_bytes() == PRECIOUS
    # an MCAP file that another program wrote is not replaced either (its header's library)
    plain = tmp_path / "plain.toml"
    plain.write_text((SCENARIOS / "kntu_static100.toml").read_text())
    foreign = tmp_path / "out" / "plain.mcap"
    foreign.write_bytes(MCAP_MAGIC + b"\x01" + bytes(8) + bytes(4) + b"\x05\x00\x00\x00other")
    assert not is_cablesim_log(foreign)
    before = foreign.read_bytes()
    proc = cli("run", str(plain), "--out", "out", "--duration", DURATION, cwd=tmp_path)
    assert proc.returncode == EXIT_BAD_INPUT and "refusing to overwrite" in proc.stderr
    assert foreign.read_bytes() == before


def test_replacing_an_earlier_log_is_allowed_and_said(tmp_path: Path) -> None:
    scenario, _ = scenario_with_path(tmp_path, "logs/run.mcap")
    first = cli("run", str(scenario), "--out", "out", "--duration", DURATION, cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    log = tmp_path / "out" / "logs" / "run.mcap"
    assert is_cablesim_log(log) and "replaced" not in first.stdout
    second = cli("run", str(scenario), "--out", "out", "--duration", DURATION, cwd=tmp_path)
    assert second.returncode == 0, second.stderr
    assert "the log of an earlier run" in second.stdout

    from cablesim.runner import run_scenario

    result = run_scenario(scenario, tmp_path / "out", quiet=True, duration=0.02)
    assert result.summary["replaced_log"] is True and result.path == log
    fresh = run_scenario(scenario, tmp_path / "other", quiet=True, duration=0.02)
    assert fresh.summary["replaced_log"] is False


def test_sweep_does_not_overwrite_a_results_file_it_did_not_write(tmp_path: Path) -> None:
    """A sweep's ``[run] out`` names a folder; a results.csv there that is not a sweep's table
    (someone's spreadsheet) is left alone."""
    out = tmp_path / "out"
    out.mkdir()
    table = out / "results.csv"
    table.write_bytes(b"name,amount\nrent,1200\n")
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(
        f'base = "{SCENARIOS / "kntu_static100.toml"}"\n\n[grid]\n'
        '"robot.overrides.payload_mass" = [5.0]\n\n'
        '[run]\nduration = 0.02\nout = "out"\nworkers = 1\n'
    )
    proc = cli("sweep", str(sweep), "--quiet", cwd=tmp_path)
    assert proc.returncode == EXIT_BAD_INPUT, (proc.stdout, proc.stderr)
    assert "refusing to overwrite" in proc.stderr and "Traceback" not in proc.stderr
    assert table.read_bytes() == b"name,amount\nrent,1200\n"


def test_a_video_never_replaces_a_file_that_is_not_a_video(tmp_path: Path) -> None:
    """The live video takes the log's name with .mp4 and ``render -o`` any name: neither may
    destroy a file that is not an MP4."""
    (tmp_path / "out").mkdir()
    notes = tmp_path / "out" / "plain.mp4"
    notes.write_bytes(PRECIOUS)
    plain = tmp_path / "plain.toml"
    plain.write_text((SCENARIOS / "kntu_static100.toml").read_text())
    proc = cli("run", str(plain), "--out", "out", "--duration", DURATION, "--video", cwd=tmp_path)
    assert proc.returncode == EXIT_BAD_INPUT, (proc.stdout, proc.stderr)
    assert (
        "out/plain.mp4: refusing to overwrite it" in proc.stderr and "Traceback" not in proc.stderr
    )
    assert notes.read_bytes() == PRECIOUS
    assert not (tmp_path / "out" / "plain.mcap").exists()  # refused before anything ran
    # a log to render, then -o naming the notes
    ok = cli("run", str(plain), "--out", "logs", "--duration", DURATION, "--quiet", cwd=tmp_path)
    assert ok.returncode == 0, ok.stderr
    target = tmp_path / "notes.txt"
    target.write_bytes(PRECIOUS)
    proc = cli(
        "render",
        "logs/plain.mcap",
        "-o",
        str(target),
        "--width",
        "64",
        "--height",
        "48",
        cwd=tmp_path,
    )
    assert proc.returncode == EXIT_BAD_INPUT, (proc.stdout, proc.stderr)
    assert proc.stderr.startswith(f"{target}: refusing to overwrite it")
    assert target.read_bytes() == PRECIOUS
    # an earlier video is replaced
    video = tmp_path / "v.mp4"
    for _ in range(2):
        proc = cli(
            "render",
            "logs/plain.mcap",
            "-o",
            str(video),
            "--width",
            "64",
            "--height",
            "48",
            cwd=tmp_path,
        )
        assert proc.returncode == 0, proc.stderr
