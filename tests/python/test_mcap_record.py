"""A CLI log read with the official Python `mcap` reader (chunk CRCs validated) against the
in-memory record of the same run from `diarc.run`: every message count, log time and value of
the three data channels equals the record's sample for sample (the run is deterministic, and
JSON floats round-trip exactly)."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import diarc

#: Message field -> Result attribute, per data channel.
FIELDS = {
    "/arm/state": {
        "t": "t", "q": "q", "q_dot": "q_dot", "qd": "qd", "z1": "z1", "p_cap": "p_cap",
        "p_rod": "p_rod", "u": "u", "disturbance": "disturbance",
    },
    "/controller/internals": {
        "z2": "z2", "z3": "z3", "pld": "pld", "pld_robust": "pld_robust", "qld": "qld",
        "qld_robust": "qld_robust",
        "command_unsaturated": "u_unsaturated", "saturated": "saturated",
        "projection_active": "projection_active", "rate_limited": "rate_limited",
        "non_finite_input": "non_finite_input",
    },
    "/estimator": {
        "theta_hat": "theta_hat", "theta_true": "theta_true", "theta_hat_rate": "theta_hat_rate",
        "gamma_min_eigenvalue": "gamma_min_eigenvalue",
        "gamma_max_eigenvalue": "gamma_max_eigenvalue", "resets": "resets",
    },
}


def nan_for_null(v):
    if isinstance(v, list):
        return [np.nan if x is None else x for x in v]
    return np.nan if v is None else v


@pytest.mark.parametrize("overrides", [
    {"duration": 1.5},
    {"duration": 1.0, "logging.decimation": 7},
])
def test_the_cli_log_equals_the_in_memory_record(diarc_bin, tmp_path, overrides):
    mcap_reader = pytest.importorskip("mcap.reader")
    log = tmp_path / "run.mcap"
    args = [str(diarc_bin), "run", "-q", "--scenario", "paper-gaussian", "--out", str(log)]
    for k, v in overrides.items():
        args += ["--set", f"{k}={v}"]
    subprocess.run(args, check=True, capture_output=True)
    r = diarc.run("paper-gaussian", overrides=overrides)
    messages: dict[str, list] = {topic: [] for topic in FIELDS}
    with log.open("rb") as f:
        reader = mcap_reader.make_reader(f, validate_crcs=True)
        for _, channel, message in reader.iter_messages(topics=list(FIELDS)):
            messages[channel.topic].append((message.log_time, json.loads(message.data)))
    n = len(r)
    assert n > 100
    for topic, fields in FIELDS.items():
        got = messages[topic]
        assert len(got) == n, topic
        # Log times are the samples' simulated times in integer nanoseconds.
        times = np.array([lt for lt, _ in got], dtype=np.int64)
        np.testing.assert_array_equal(times, np.round(r.t * 1e9).astype(np.int64), err_msg=topic)
        for field, attr in fields.items():
            logged = np.array([nan_for_null(m[field]) for _, m in got], dtype=float)
            expected = np.asarray(getattr(r, attr), dtype=float)
            np.testing.assert_array_equal(logged, expected, err_msg=f"{topic}.{field}")
