"""Determinism across the CLI and Python: the same scenario and seed give the same MCAP log
byte for byte (``diarc run --out`` against ``Result.write_mcap``) and the same summary
(bar the wall-clock entries, which a log does not hold), and another seed gives another log."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import diarc

WALL_CLOCK = ("wall_time", "real_time_factor")


def cli_run(diarc_bin: Path, tmp: Path, seed: int, name: str) -> tuple[bytes, dict]:
    log, summary = tmp / f"{name}.mcap", tmp / f"{name}.json"
    subprocess.run(
        [str(diarc_bin), "run", "-q", "--scenario", "paper-gaussian",
         "--set", "duration=1.0", "--set", f"disturbance.seed={seed}",
         "--out", str(log), "--summary", str(summary)],
        check=True, capture_output=True,
    )
    return log.read_bytes(), json.loads(summary.read_text())


def test_cli_and_python_write_the_same_log_and_summary(diarc_bin, tmp_path):
    cli_log, cli_summary = cli_run(diarc_bin, tmp_path, 2, "cli")
    r = diarc.run("paper-gaussian", duration=1.0, disturbance__seed=2)
    r.write_mcap(tmp_path / "py.mcap")
    py_log = (tmp_path / "py.mcap").read_bytes()
    assert len(py_log) > 100_000
    assert py_log == cli_log
    metrics = {k: v for k, v in r.summary.items() if k not in WALL_CLOCK}
    for key, value in metrics.items():
        assert cli_summary["metrics"][key] == value, key
    # The log's own copy of the metrics: the wall-clock entries are written as 0.
    assert diarc.read_mcap(tmp_path / "py.mcap").summary["wall_time"] == 0.0


def test_another_seed_writes_another_log(diarc_bin, tmp_path):
    a, _ = cli_run(diarc_bin, tmp_path, 2, "a")
    b, _ = cli_run(diarc_bin, tmp_path, 3, "b")
    assert a != b
