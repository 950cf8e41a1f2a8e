"""`Result.write_mcap` and `diarc.read_mcap`: a run written and read back is the same result
(every array bit for bit, summary bar the wall-clock entries, which a log writes as 0 so that
it is reproducible byte for byte, outcome, scenario); a log of `diarc run` reads back as the
`diarc.run` of the same scenario; a missing or damaged file is an error.

The binary is `$DIARC_BIN` if set, else the one `cargo build --bin diarc` produces."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import diarc
from diarc._result import JOINT_SIGNALS, PARAM_SIGNALS, SCALAR_SIGNALS

ROOT = Path(__file__).resolve().parents[2]
SIGNALS = JOINT_SIGNALS + PARAM_SIGNALS + SCALAR_SIGNALS
#: Summary entries that measure the wall clock, so differ between two runs of one scenario.
WALL_CLOCK = ("wall_time", "real_time_factor")
DIVERGING = {"controller.kind": "pid", "controller.pid.kp": [1e4, 1e4, 1e4]}



def without_wall_clock(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k not in WALL_CLOCK}


def assert_same(a: diarc.Result, b: diarc.Result, *, same_run: bool = True) -> None:
    """`a` and `b` agree exactly (the wall-clock metrics too if they are the same run)."""
    assert len(a) == len(b)
    for name in SIGNALS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype, name
        assert x.shape == y.shape, name
        np.testing.assert_array_equal(x, y, err_msg=name)
    if same_run:
        assert a.summary == b.summary
    else:
        assert without_wall_clock(a.summary) == without_wall_clock(b.summary)
    assert a.outcome_details == b.outcome_details
    assert a.message == b.message
    assert a.scenario == b.scenario


def test_write_then_read_is_the_same_result(tmp_path):
    r = diarc.run(duration=1.0)
    path = tmp_path / "run.mcap"
    assert r.write_mcap(path) is None
    r2 = diarc.read_mcap(path)
    assert isinstance(r2, diarc.Result)
    assert_same(r, r2, same_run=False)
    assert r2.summary["wall_time"] == 0.0 and r.summary["wall_time"] > 0.0
    assert not r2.t.flags.writeable
    # A read result can be written again, to an identical result and an identical file.
    r2.write_mcap(str(tmp_path / "again.mcap"))
    assert_same(r2, diarc.read_mcap(str(tmp_path / "again.mcap")))
    assert (tmp_path / "again.mcap").read_bytes() == path.read_bytes()


def test_a_diverged_run_round_trips(tmp_path):
    r = diarc.run(overrides=DIVERGING, duration=1.0)
    assert r.outcome == "diverged"
    r.write_mcap(tmp_path / "d.mcap")
    r2 = diarc.read_mcap(tmp_path / "d.mcap")
    assert_same(r, r2, same_run=False)
    with pytest.raises(diarc.SimulationError):
        r2.raise_for_outcome()


def test_a_cli_log_reads_as_the_same_run(diarc_bin, tmp_path):
    log = tmp_path / "cli.mcap"
    proc = subprocess.run(
        [str(diarc_bin), "run", "-q", "--out", str(log), "--set", "duration=1.0"],
        capture_output=True, text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert_same(diarc.run(duration=1.0), diarc.read_mcap(log), same_run=False)


def test_the_python_log_matches_the_cli_log(diarc_bin, tmp_path):
    """The same messages and metadata as `diarc run --out` (only the chunking may differ)."""
    mcap_reader = pytest.importorskip("mcap.reader")
    cli, py = tmp_path / "cli.mcap", tmp_path / "py.mcap"
    subprocess.run(
        [str(diarc_bin), "run", "-q", "--out", str(cli), "--set", "duration=1.0"],
        check=True, capture_output=True,
    )
    diarc.run(duration=1.0).write_mcap(py)

    def contents(path: Path):
        with path.open("rb") as f:
            reader = mcap_reader.make_reader(f, validate_crcs=True)
            messages = [(c.topic, m.log_time, m.data) for _, c, m in reader.iter_messages()]
            metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        metrics = json.loads(metadata["outcome"].pop("metrics"))
        return messages, metadata, without_wall_clock(metrics)

    assert contents(py) == contents(cli)


def test_a_missing_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError):
        diarc.read_mcap(tmp_path / "nope.mcap")


def test_a_damaged_or_truncated_file_is_a_diarc_error(tmp_path):
    path = tmp_path / "run.mcap"
    diarc.run(duration=0.5).write_mcap(path)
    data = bytearray(path.read_bytes())
    (tmp_path / "truncated.mcap").write_bytes(data[: len(data) // 2])
    with pytest.raises(diarc.DiarcError, match="not a valid diarc MCAP log"):
        diarc.read_mcap(tmp_path / "truncated.mcap")
    middle = len(data) // 2
    data[middle : middle + 8] = bytes(b ^ 0xFF for b in data[middle : middle + 8])
    (tmp_path / "corrupt.mcap").write_bytes(data)
    with pytest.raises(diarc.DiarcError):
        diarc.read_mcap(tmp_path / "corrupt.mcap")
    (tmp_path / "text.mcap").write_text("not an mcap file")
    with pytest.raises(diarc.DiarcError):
        diarc.read_mcap(tmp_path / "text.mcap")


def test_write_to_a_missing_directory_is_an_os_error(tmp_path):
    with pytest.raises(OSError):
        diarc.run(duration=0.1).write_mcap(tmp_path / "no" / "such" / "dir.mcap")
