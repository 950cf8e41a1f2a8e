"""diarc.sweep: the local pool, a Dask LocalCluster of 2 worker processes and the CLI's CSV give
the same rows bit for bit, and each row equals diarc.run of its point."""

import math
import os
import socket
import subprocess
from pathlib import Path

import pandas as pd
import pytest

import diarc

# 40 runs of 0.5 s: 2 controllers x 20 Latin-hypercube samples of payload (kg) and bulk-modulus factor.
SPEC = """
base = "paper-constant"
[sampling]
method = "latin_hypercube"
samples = 20
seed = 11
[[vary]]
key = "controller.kind"
values = ["diarc", "pid"]
[[vary]]
key = "truth.payload_mass"
distribution = { kind = "uniform", low = 0.0, high = 50.0 }
[[vary]]
key = "duration"
values = [0.5]
"""

ROOT = Path(__file__).resolve().parents[2]


def same(a, b):
    """Equal cell for cell, floats by their bits (NaN and None both missing)."""
    assert list(a.columns) == list(b.columns)
    assert len(a) == len(b)
    for col in a.columns:
        for x, y in zip(a[col], b[col]):
            if isinstance(x, float) and isinstance(y, float):
                assert (math.isnan(x) and math.isnan(y)) or x.hex() == y.hex(), (col, x, y)
            else:
                assert (pd.isna(x) and pd.isna(y)) or x == y, (col, x, y)


@pytest.fixture(scope="module")
def local():
    return diarc.sweep(SPEC, jobs=2)


def test_local_pool_has_one_row_per_point_and_equals_diarc_run(local):
    assert len(local) == 40
    assert list(local["point"]) == list(range(40))
    row = local.iloc[27]
    result = diarc.run(
        "paper-constant",
        overrides={"controller.kind": row["controller.kind"], "truth.payload_mass": row["truth.payload_mass"], "duration": 0.5},
    )
    summary = result.summary
    for k, joint in enumerate(summary["joint_names"]):
        for metric in ("max_abs_z1", "rms_z1", "max_abs_u", "saturated_fraction"):
            assert summary[metric][k].hex() == row[f"{metric}.{joint}"].hex(), (metric, joint)
    assert summary["theta_hat_final"][0].hex() == row["theta_hat_final.mL"].hex()
    assert row["outcome"] == result.outcome


def test_one_thread_equals_two(local):
    same(diarc.sweep(SPEC, jobs=1), local)


@pytest.fixture(scope="module")
def cluster():
    """A Dask LocalCluster of 2 worker processes (dask[distributed] is a required test
    dependency: a missing install fails here, it does not skip)."""
    from dask import distributed

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as c:
        yield c


def test_dask_local_cluster_equals_the_local_pool(local, cluster):
    from dask import distributed

    with distributed.Client(cluster) as client:
        assert len(client.nthreads()) == 2
        same(diarc.sweep(SPEC, client=client, batch_size=7), local)
    # By the scheduler's address (the client is diarc's, closed after the sweep).
    same(diarc.sweep(SPEC, client=cluster.scheduler_address), local)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_an_unreachable_scheduler_is_one_line_cluster_error():
    address = f"tcp://127.0.0.1:{free_port()}"
    with pytest.raises(diarc.ClusterError, match=f"dask scheduler {address}: unreachable within 1.0 s") as e:
        diarc.sweep(SPEC, client=address, timeout=1.0)
    assert isinstance(e.value, diarc.DiarcError)
    assert "\n" not in str(e.value)
    # A bad sweep is refused before any connection is tried.
    with pytest.raises(diarc.ScenarioError):
        diarc.sweep(SPEC.replace("payload_mass", "payload_mas"), client=address, timeout=1.0)


def test_a_closed_client_is_cluster_error(cluster):
    from dask import distributed

    client = distributed.Client(cluster)
    client.close()
    with pytest.raises(diarc.ClusterError, match="dask client: status `closed`"):
        diarc.sweep(SPEC, client=client)


def test_cli_csv_equals_the_local_pool(local, tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text(SPEC)
    # The debug binary `cargo test` built, in cargo's target directory (CARGO_TARGET_DIR if set).
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    binary = os.environ.get("DIARC_BIN", str(target / "debug" / "diarc"))
    subprocess.run([binary, "sweep", str(spec), "--jobs", "2", "--out", str(tmp_path / "r.csv"), "-q"], check=True)
    # The CSV's text, parsed by Python's correctly rounded float(), whatever pandas' parser does.
    csv = pd.read_csv(tmp_path / "r.csv", dtype=str, keep_default_na=False)
    csv = csv.sort_values("point", key=lambda p: p.astype(int)).reset_index(drop=True)
    local = local.astype(object).where(local.notna(), None)
    for col in local.columns:
        for x, y in zip(local[col], csv[col]):
            if x is None:
                assert y == "", (col, y)
            elif isinstance(x, bool):
                assert str(x).lower() == y, (col, x, y)
            elif isinstance(x, float):
                assert float(y).hex() == x.hex(), (col, x, y)
            else:
                assert str(x) == y, (col, x, y)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (("payload_mass", "payload_mas"), "`truth.payload_mas` is not a scenario key"),
        (("seed = 11", "seed = 11\nseeds = 2"), "unknown field `seeds`"),
        (("high = 50.0", "high = 0.0"), "empty range low = 0, high = 0"),
        (("values = [0.5]", "values = []"), "values = \\[\\]: give at least one value"),
        (('kind = "uniform", low = 0.0', 'kind = "log_uniform", low = 0.0'), "log_uniform low = 0: must be > 0"),
        (('kind = "uniform", low = 0.0, high = 50.0', 'kind = "normal", mean = 1.0, std_dev = 0.0, low = 0.0, high = 2.0'), "std_dev = 0: must be finite and > 0"),
    ],
)
def test_bad_sweeps_raise_one_line_scenario_error(change, message):
    with pytest.raises(diarc.ScenarioError, match=message) as e:
        diarc.sweep(SPEC.replace(*change))
    assert "\n" not in str(e.value)


def test_an_invalid_point_is_refused_before_any_run():
    with pytest.raises(diarc.ScenarioError, match="point 0 .*duration = -0.5"):
        diarc.sweep(SPEC.replace("values = [0.5]", "values = [-0.5]"))


@pytest.mark.parametrize("argument", ["metric", "x", "y", "where"])
def test_plot_sweep_names_a_column_that_is_not_there(local, argument):
    df = local
    metric = next(c for c in df.columns if c.startswith("max_abs_z1"))
    good = {"metric": metric, "x": "truth.payload_mass"}
    kwargs = dict(good)
    extra = {}
    if argument == "where":
        extra = {"no.such.key": 1}
    else:
        kwargs[argument] = "no.such.column"
    with pytest.raises(ValueError, match=f"plot_sweep: {argument}.*no.such"):
        diarc.plot_sweep(df, **kwargs, **extra)
