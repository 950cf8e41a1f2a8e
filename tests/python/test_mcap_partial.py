"""A `diarc run` killed hard (SIGKILL) leaves an unfinished log: `diarc.read_mcap` refuses it,
`diarc.read_mcap(path, partial=True)` reads its complete chunks, and those samples are exactly
the first samples of the same (deterministic) run done in full. The Python `mcap` package has
no tolerant mode, but its `StreamReader` yields records in file order before it fails at the
unfinished chunk; the records it yields must be the ones diarc recovered.

The binary is `$DIARC_BIN` if set, else the one `cargo build --bin diarc` produces."""

from __future__ import annotations

import json
import signal
import struct
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

import diarc
from diarc._result import JOINT_SIGNALS, PARAM_SIGNALS, SCALAR_SIGNALS

#: Long enough for the run to be going when the log reaches `KILL_AT_BYTES`.
DURATION = 60.0
#: Log size (bytes) at which the run is killed: several complete chunks.
KILL_AT_BYTES = 1_500_000


@pytest.fixture(scope="module")
def killed_log(diarc_bin, tmp_path_factory) -> Path:
    log = tmp_path_factory.mktemp("killed") / "killed.mcap"
    proc = subprocess.Popen(
        [str(diarc_bin), "run", "-q", "--out", str(log), "--set", f"duration={DURATION}"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
    )
    started = time.monotonic()
    while not log.exists() or log.stat().st_size < KILL_AT_BYTES:
        assert proc.poll() is None, "the run ended before the kill"
        assert time.monotonic() - started < 120, "the log does not grow"
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    assert proc.wait() == -signal.SIGKILL
    return log


def test_an_unfinished_log_is_refused_without_partial(killed_log):
    with pytest.raises(diarc.DiarcError, match="partial=True"):
        diarc.read_mcap(killed_log)


def test_partial_reads_a_prefix_of_the_complete_run(killed_log):
    r = diarc.read_mcap(killed_log, partial=True)
    assert 0 < len(r)
    assert r.outcome == "aborted"
    assert r.outcome_details["time"] == r.t[-1]
    assert r.summary["truncated"] is True
    assert r.summary["samples"] == len(r)
    # The kill can land inside the chunk being written or right at a record boundary (the new
    # chunk still in the writer's buffers): 0 or more bytes after the last complete record.
    assert 0 <= r.summary["ignored_bytes"] < killed_log.stat().st_size
    assert r.scenario["duration"] == DURATION
    full = diarc.run(duration=DURATION)
    assert len(r) < len(full)
    for name in JOINT_SIGNALS + PARAM_SIGNALS + SCALAR_SIGNALS:
        np.testing.assert_array_equal(getattr(r, name), getattr(full, name)[: len(r)], err_msg=name)
    # Whole chunks: a chunk closes at most 0.5 s of simulated time after the previous one, so
    # what was read ends at a flush; the run was killed after it, at or beyond r.t[-1].
    print(f"partial: {len(r)} of {len(full)} samples, t <= {r.t[-1]:.3f} s, "
          f"{r.summary['ignored_bytes']} bytes ignored")
    with pytest.raises(diarc.DiarcError):
        r.write_mcap(killed_log.with_name("again.mcap"))


def test_the_python_mcap_reader_yields_the_same_records(killed_log):
    stream_reader = pytest.importorskip("mcap.stream_reader")
    exceptions = pytest.importorskip("mcap.exceptions")
    records = stream_reader.StreamReader(str(killed_log), validate_crcs=True).records
    channels, times = {}, []
    # The unfinished chunk's placeholder length exceeds the record size limit (an McapError); a
    # file cut inside a record's 9-byte opening ends in a short read instead, and a file that
    # ends right at a record boundary (killed between chunks) just ends.
    try:
        for record in records:
            name = type(record).__name__
            if name == "Channel":
                channels[record.id] = record.topic
            elif name == "Message" and channels.get(record.channel_id) == "/arm/state":
                times.append(json.loads(record.data)["t"])
    except (exceptions.McapError, struct.error):
        pass
    r = diarc.read_mcap(killed_log, partial=True)
    assert len(times) == len(r)
    np.testing.assert_array_equal(np.array(times), r.t)


def test_a_finished_log_reads_the_same_with_partial(tmp_path):
    path = tmp_path / "run.mcap"
    r = diarc.run(duration=0.3)
    r.write_mcap(path)
    p = diarc.read_mcap(path, partial=True)
    assert p.summary == diarc.read_mcap(path).summary and p.outcome == r.outcome
    wall = ("wall_time", "real_time_factor")  # a log writes them as 0 (reproducible bytes)
    assert {k: v for k, v in p.summary.items() if k not in wall} == {
        k: v for k, v in r.summary.items() if k not in wall
    }
    np.testing.assert_array_equal(p.z1, r.z1)
