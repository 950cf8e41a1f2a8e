"""`diarc.run` gives the same numbers as the native `diarc` CLI for the same scenario, bit for bit,
over the whole 10 s of both paper scenarios.

The native side is `diarc run --summary` from the test build of the CLI (the `diarc_bin`
fixture): another build profile than the release extension module, so agreement also shows the
arithmetic does not depend on the optimisation level (Rust does not reassociate or contract
floating-point operations). serde_json writes the shortest round-trip form of each float, so
comparing the parsed documents compares the bits. Wall-clock fields are left out."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

import diarc

CLOCK = ("wall_time", "real_time_factor")


def native_summary(diarc_bin: Path, tmp: Path, scenario: str) -> dict:
    summary = tmp / f"{scenario}.json"
    subprocess.run(
        [str(diarc_bin), "run", "-q", "--scenario", scenario, "--out", str(tmp / "run.mcap"),
         "--summary", str(summary)],
        check=True, capture_output=True, timeout=1800,
    )
    return json.loads(summary.read_text())["metrics"]


@pytest.mark.parametrize("scenario", ["paper-constant", "paper-gaussian"])
def test_python_summary_equals_native_summary_bit_for_bit(diarc_bin, tmp_path, scenario):
    ours = diarc.run(scenario).summary
    theirs = native_summary(diarc_bin, tmp_path, scenario)
    for key in CLOCK:
        ours.pop(key), theirs.pop(key)
    assert ours == theirs
