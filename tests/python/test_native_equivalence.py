"""`diarc.run` gives the same numbers as native Rust for the same scenario, bit for bit.

The native side is `crates/diarc-py/examples/run_native.rs` (older than `diarc run --summary`,
kept as the minimal native caller), which makes the library calls `diarc run` makes (built-in
scenario -> `Simulation::new` -> `run_scenario` -> summary JSON). serde_json writes the shortest round-trip form of each float, so
comparing the parsed documents compares the bits. Wall-clock fields are left out."""

from __future__ import annotations

import json
import os
import pathlib
import shutil
import subprocess

import pytest

import diarc

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLOCK = ("wall_time", "real_time_factor")


def native_summary(scenario: str) -> dict:
    if shutil.which("cargo") is None:
        pytest.fail("cargo is required for the native comparison", pytrace=False)
    cmd = ["cargo", "run", "--release", "-q", "-p", "diarc-py", "--example", "run_native"]
    proc = subprocess.run(
        [*cmd, "--", scenario, "1"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=1800,
        env=os.environ.copy(),
    )
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)["summary"]


@pytest.mark.parametrize("scenario", ["paper-constant", "paper-gaussian"])
def test_python_summary_equals_native_summary_bit_for_bit(scenario):
    ours = diarc.run(scenario).summary
    theirs = native_summary(scenario)
    for key in CLOCK:
        ours.pop(key), theirs.pop(key)
    assert ours == theirs
