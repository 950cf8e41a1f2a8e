"""Ctrl-C during `diarc.run` in the main thread raises `KeyboardInterrupt` promptly, although the
run holds no GIL: the run checks Python's signals every 50 ms of wall time."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

import diarc


def test_ctrl_c_interrupts_a_long_run_promptly():
    assert threading.current_thread() is threading.main_thread()
    # The whole run would take about 12 s (10 s simulated take about 0.2 s); logged sparsely so
    # the record stays small.
    settings = {"duration": 600.0, "logging__decimation": 1000}
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        result = diarc.run(**settings)
    except KeyboardInterrupt:
        pass
    else:
        # Say how the run ended, so that a miss can be told apart: a run that ended before the
        # signal, or a signal lost while the run went on.
        pytest.fail(
            f"not interrupted: diarc.run returned after {time.monotonic() - start:.2f} s with "
            f"{result.message!r}, {len(result.t)} samples to t = {result.t[-1]:.1f} s"
        )
    finally:
        timer.cancel()
    elapsed = time.monotonic() - start
    assert 0.5 <= elapsed < 3.0, f"interrupted after {elapsed:.2f} s"
    # The module still works after the interrupt.
    assert diarc.run(duration=0.05).outcome == "completed"

