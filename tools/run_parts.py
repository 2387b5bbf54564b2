"""Where a whole ``run_scenario`` process spends its CPU time per physics step, by thread and by
phase: what grows with the simulated duration, the start-up cancelled.

    python tools/run_parts.py [SCENARIO ...] [--off | --every K] [--encoding E] [--periods N1 N2]
                              [--repeats R] [--json]

Each scenario (a name from ``scenarios/`` or a path to a ``.toml`` file; default: five seed
scenarios, ``SCENARIOS``) runs as ``tools/bench.py`` runs it (the
file's recording, its analytic comparison off) for N1 and N2 control periods, R times in turn,
after one run that loads the kernels. Every part is timed by the CPU time of the thread it runs
on (``time.thread_time``), the whole process by ``time.process_time``; a part's cost per
physics step is (best at N2 − best at N1) / ((N2 − N1) · steps per period):

* ``process``: every thread of the process, as ``tools/bench.py`` counts it;
* ``loop kernel``: the compiled block kernel (``CompiledRun.run_block``), main thread;
* ``pre-flight``: the reference check before the run (:mod:`cablesim.checks.preflight`);
* ``block glue``: the main thread's copy and queueing of each block's record rows;
* ``main, rest``: the main thread's remainder (set-up, summary, post-run metadata);
* ``block thread``: the records' payloads, the scene messages and the run diagnostics
  (``payloads``, ``scene``, ``diagnostics``, and their merge into one message block);
* ``MCAP writer``: the MCAP writer thread (records, zstd chunks, CRCs, writes);

beside the floor: ``mj_step(m, d, nstep=N)`` on the scenario's own model, MuJoCo's stage timers
off as a run steps (``tools/bench.py``'s CPU floor). ``--off`` records only the first and the
final period (the loop and the check alone); ``--every K`` records every K-th control period
(``--every 1``: every period, as ``tools/bench.py --writer`` measures the writer); ``--encoding``
(``json`` or ``protobuf``) replaces the file's message encoding.
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import sys
import tempfile
import threading
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tools"))

import bench  # noqa: E402  (tools/bench.py: the scenario set-up and the floor)

from cablesim.runner import run_scenario  # noqa: E402
from cablesim.scenario import load_scenario  # noqa: E402

SCENARIOS = (
    "kntu_lspb_qp",
    "khosravi2011_setpoint",
    "trevisani2006_circle",
    "trevisani2006_circle_slack",
    "kntu_oscillation100",
)
#: the parts in print order: (label, what is timed), a dotted attribute of a module
PARTS = (
    ("loop kernel", "cablesim.compiled.program:CompiledRun.run_block"),
    ("pre-flight", "cablesim.runner.run:_preflight"),
    ("block glue", "cablesim.compiled.program:CompiledRun.take"),
    ("block glue", "cablesim.runner.compiled_loop:_BlockWriter.put"),
    ("block thread", "cablesim.runner.compiled_loop:_BlockWriter._run"),
    ("  payloads", "cablesim.compiled.program:RecordRows.packed"),
    ("  scene", "cablesim.recording.foxglove.topic:SceneTopic.poll_block"),
    ("  merge", "cablesim.recording.packed:MessageBlock.merge"),
    ("  merge", "cablesim.recording.packed:MessageBlock.interleaved"),
    ("  recorder", "cablesim.recording.recorder:Recorder.record_packed"),
    ("  diagnostics", "cablesim.diagnostics:RunDiagnostics.add_compiled_rows"),
)
MAIN_PARTS = ("loop kernel", "pre-flight", "block glue")


class Parts:
    """CPU seconds of each part in the runs since :meth:`clear`, by the threads' own clocks."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = {}
        self._depth = threading.local()
        for label, where in PARTS:
            self._wrap(label, where)
        run = threading.Thread.run
        parts = self

        def timed_run(thread: threading.Thread) -> None:
            try:
                run(thread)
            finally:  # a writer thread's whole life, its own clock
                if thread.name.startswith("mcap"):
                    parts.add("MCAP writer", time.thread_time())

        threading.Thread.run = timed_run  # type: ignore[method-assign]

    def clear(self) -> None:
        self.seconds.clear()

    def add(self, label: str, seconds: float) -> None:
        self.seconds[label] = self.seconds.get(label, 0.0) + seconds

    def _wrap(self, label: str, where: str) -> None:
        import importlib

        module_name, _, attribute = where.partition(":")
        owner: Any = importlib.import_module(module_name)
        *path, name = attribute.split(".")
        for part in path:
            owner = getattr(owner, part)
        inner = getattr(owner, name)

        @functools.wraps(inner)
        def timed(*args: Any, **kwargs: Any) -> Any:
            c0 = time.thread_time()
            try:
                return inner(*args, **kwargs)
            finally:
                self.add(label, time.thread_time() - c0)

        setattr(owner, name, timed)


def _scenario(name: str) -> Any:
    path = Path(name) if name.endswith(".toml") else REPO / "scenarios" / f"{name}.toml"
    return bench._without_compare(load_scenario(path))


def account(
    name: str,
    periods: tuple[int, int],
    repeats: int,
    off: bool,
    parts: Parts,
    every: int | None = None,
    encoding: str | None = None,
) -> dict:
    """µs of CPU per physics step of each part (see the module's docstring)."""
    scenario = _scenario(name)
    n1, n2 = periods
    floor = bench._floor_cpu_us(scenario, bench.FULL)
    if encoding is not None:
        scenario = bench._with_recording(scenario, encoding=encoding)
    if off:
        scenario = replace(scenario, record_every=n2 + 1)
    elif every is not None:
        scenario = replace(scenario, record_every=every)
    best: dict[tuple[int, str], float] = {}
    with tempfile.TemporaryDirectory() as folder:
        run_scenario(scenario, folder, quiet=True, duration=n1 * scenario.period)  # kernels
        for _ in range(repeats):
            for n in (n1, n2):
                parts.clear()
                c0 = time.process_time()
                run_scenario(scenario, folder, quiet=True, duration=n * scenario.period)
                seen = dict(parts.seconds, process=time.process_time() - c0)
                threads = sum(seen.get(k, 0.0) for k in ("block thread", "MCAP writer"))
                main = sum(seen.get(k, 0.0) for k in MAIN_PARTS)
                seen["main, rest"] = seen["process"] - threads - main
                for key, value in seen.items():
                    best[n, key] = min(best.get((n, key), float("inf")), value)
    steps = (n2 - n1) * scenario.steps_per_period
    row: dict[str, Any] = {"scenario": name, "off": off, "floor_cpu_us": floor}
    row["record_every"] = scenario.record_every
    row["encoding"] = scenario.file.recording.encoding
    for (n, key), value in best.items():
        if n == n2:
            row[key.strip()] = 1e6 * (value - best.get((n1, key), 0.0)) / steps
    row["ratio"] = row["process"] / floor
    row["load"] = os.getloadavg()[0]
    return row


def _print(row: dict[str, Any]) -> None:
    if row["off"]:
        mode = "recording off"
    else:
        every = row["record_every"]
        mode = "every period" if every == 1 else f"every {every}th period"
        mode += f", {row['encoding']}"
    print(
        f"{row['scenario']} ({mode}; load {row['load']:.1f}): floor {row['floor_cpu_us']:.2f} "
        f"µs/step, process {row['process']:.2f} ({row['ratio']:.2f}×)"
    )
    labels = ["loop kernel", "pre-flight", "block glue", "main, rest", "block thread"]
    labels += [label for label, _ in PARTS if label.startswith("  ")] + ["MCAP writer"]
    for label in dict.fromkeys(labels):
        if label.strip() in row:
            print(f"  {label:16s} {row[label.strip()]:7.2f}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenarios", nargs="*", default=list(SCENARIOS))
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--off", action="store_true", help="record the first and final period")
    mode.add_argument("--every", type=int, metavar="K", help="record every K-th period")
    parser.add_argument("--encoding", choices=("json", "protobuf"), help="the message encoding")
    parser.add_argument("--periods", nargs=2, type=int, default=(500, 5500), metavar="N")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", action="store_true", help="one JSON object a line")
    args = parser.parse_args(argv)
    parts = Parts()
    for name in args.scenarios:
        row = account(
            name, tuple(args.periods), args.repeats, args.off, parts, args.every, args.encoding
        )
        print(json.dumps(row)) if args.json else _print(row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
