"""The compiled loop's block writer takes several blocks of record rows as one: the log's
messages, their order and its chunks are those of writing each block alone."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest
from mcap.reader import make_reader

from cablesim.runner import compiled_loop, run_scenario
from cablesim.scenario import load_scenario

REPO = Path(__file__).resolve().parents[1]
#: 1.3 s at 1 kHz: 1301 record rows, five blocks and a part, not a whole number of joined groups
DURATION = 1.3
#: groups of blocks besides the writer's own: one full group of 4 and a part
GROUPS = (4,)


def _log(path: Path) -> tuple[list[tuple[str, int, int, int, bytes]], list[tuple[int, ...]]]:
    """(topic, sequence, log time, publish time, data) of every message in file order, and
    (start time, end time, uncompressed size, compression) of every chunk."""
    with path.open("rb") as f:
        reader = make_reader(f)
        messages = [
            (channel.topic, m.sequence, m.log_time, m.publish_time, bytes(m.data))
            for _, channel, m in reader.iter_messages(log_time_order=False)
        ]
        summary = reader.get_summary()
    assert summary is not None
    chunks = [
        (c.message_start_time, c.message_end_time, c.uncompressed_size, c.compression)
        for c in summary.chunk_indexes
    ]
    return messages, chunks


@pytest.mark.parametrize("encoding", ["json", "protobuf"])
def test_joined_blocks_log_what_single_blocks_log(
    encoding: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    scenario = load_scenario(REPO / "scenarios" / "trevisani2006_circle.toml")
    recording = scenario.file.recording.model_copy(update={"scene": True, "encoding": encoding})
    scenario = replace(scenario, file=scenario.file.model_copy(update={"recording": recording}))
    logs = {}
    for joined in (1, *GROUPS, compiled_loop._BlockWriter._JOINED_BLOCKS):
        monkeypatch.setattr(compiled_loop._BlockWriter, "_JOINED_BLOCKS", joined)
        result = run_scenario(
            scenario, tmp_path / str(joined), quiet=True, duration=DURATION, engine="compiled"
        )
        assert result.status == "completed"
        logs[joined] = (_log(result.path), result.summary["diagnostics"])
    (single, single_diagnostics), *others = logs.values()
    assert compiled_loop._BlockWriter._JOINED_BLOCKS > 1  # else the test compares nothing
    messages, chunks = single
    assert len(messages) > 1300 and len(chunks) > 1  # every record, the scene, several chunks
    assert {topic for topic, *_ in messages} >= {"/cablesim/state", "/cablesim/scene"}
    single_diagnostics.pop("cpu_time_s")
    for joined, joined_diagnostics in others:
        assert joined == single
        # the run's diagnostics see every row, in the same order (their own CPU time aside)
        joined_diagnostics.pop("cpu_time_s")
        assert joined_diagnostics == single_diagnostics
