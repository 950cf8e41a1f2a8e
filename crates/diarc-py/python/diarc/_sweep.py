"""Studies of many runs: ``diarc.sweep`` (a sweep file to a pandas DataFrame, on a local thread
pool or a Dask cluster) and ``diarc.plot_sweep``.

The rows are those of ``diarc sweep`` (one per run: ``point``, ``scenario_hash``, the varied
values, ``seed``, ``outcome``, ``outcome_detail`` and every summary metric, per joint with the
joint names in the column names), sorted by ``point``. The runs are computed by the same Rust
code whichever engine runs them, so the frames are equal bit for bit.
"""

from __future__ import annotations

import os
from pathlib import Path

from diarc import _diarc
from diarc._diarc import DiarcError


class ClusterError(DiarcError):
    """A Dask cluster that cannot run the sweep: its scheduler is unreachable (an address that
    does not answer within ``timeout`` seconds), the client is closed, or the cluster was lost
    mid-sweep (a dropped connection, a killed worker, workers without ``diarc``). Raised
    instead of a partial frame: :func:`sweep` returns every row or none."""

    __module__ = "diarc"


def _one_line(e):
    return " ".join(f"{type(e).__name__}: {e}".split())


def _spec_text(spec):
    """The sweep's TOML text and the folder its relative ``base`` file is resolved against."""
    if isinstance(spec, os.PathLike) or (isinstance(spec, str) and "\n" not in spec and spec.endswith(".toml")):
        path = Path(spec)
        return path.read_text(), str(path.parent.resolve())
    if isinstance(spec, str):
        return spec, os.getcwd()
    raise TypeError(f"spec: expected a sweep file path or TOML text, got {type(spec).__name__}")


def _run_batch(text, base_dir, points):
    """Run a batch of points on one worker (one thread: Dask runs one task per worker thread)."""
    from diarc import _diarc as native

    return native.sweep_run(text, base_dir, points, 1)


def _batches(points, size):
    return [points[k : k + size] for k in range(0, len(points), size)]


def _connect(client, timeout):
    """``(client, owned)``: a ``Client`` connected to the scheduler at the address ``client``
    (owned: closed after the sweep), or the caller's client if it is running."""
    if isinstance(client, str):
        from dask.distributed import Client

        try:
            return Client(client, timeout=timeout, set_as_default=False), True
        except (OSError, TimeoutError) as e:
            raise ClusterError(f"dask scheduler {client}: unreachable within {timeout} s ({_one_line(e)})") from None
    status = getattr(client, "status", None)
    if status != "running":
        raise ClusterError(f"dask client: status `{status}`; a running dask.distributed.Client is needed")
    return client, False


def _run_on_cluster(client, text, base_dir, n, batch_size):
    """Every point's row, from batches of points run as tasks of the cluster."""
    from distributed import KilledWorker

    threads = max(1, sum(client.nthreads().values()))
    size = batch_size or max(1, -(-n // (4 * threads)))
    batches = _batches(list(range(n)), size)
    futures = client.map(_run_batch, [text] * len(batches), [base_dir] * len(batches), batches, pure=False)
    try:
        return [row for batch in client.gather(futures) for row in batch]
    except (OSError, TimeoutError, KilledWorker, ImportError) as e:
        client.cancel(futures)
        raise ClusterError(f"dask cluster at {client.scheduler.address}: sweep lost ({_one_line(e)})") from None


def sweep(spec, client=None, jobs=None, batch_size=None, timeout=10.0):
    """Run every point of a sweep file and return a ``pandas.DataFrame``, one row per run.

    ``spec`` is a sweep file path or its TOML text. Without ``client`` the runs go to a local
    pool of ``jobs`` threads (default: all cores; the runs release the GIL). With ``client`` (a
    ``dask.distributed.Client``, or a scheduler address such as ``"tcp://host:8786"``, connected
    within ``timeout`` seconds) they go to its cluster in batches of ``batch_size`` points
    (default: about four batches per worker thread); the workers need ``diarc`` installed.
    Sweeps run on the paper's 3-joint arm: a ``base`` scenario of another arm (the excavator's)
    raises ``diarc.ScenarioError`` naming ``arm.urdf`` and its joint count.
    Raises ``diarc.ScenarioError`` for a bad sweep or an invalid point (before any run), and
    ``diarc.ClusterError`` for a scheduler that cannot be reached or a cluster lost mid-sweep
    (no partial frame).
    """
    import pandas as pd  # type: ignore[import-untyped,unused-ignore]

    text, base_dir = _spec_text(spec)
    n, columns = _diarc.sweep_plan(text, base_dir)
    if client is None:
        rows = _diarc.sweep_run(text, base_dir, list(range(n)), jobs or os.cpu_count() or 1)
    else:
        client, owned = _connect(client, timeout)
        try:
            rows = _run_on_cluster(client, text, base_dir, n, batch_size)
        finally:
            if owned:
                client.close()
    frame = pd.DataFrame(rows, columns=columns)
    return frame.sort_values("point", kind="stable").reset_index(drop=True)


def plot_sweep(df, metric, x, y=None, target=None, ax=None, **where):
    """Draw ``metric`` against one varied key (a curve per other value) or two (a heat map with
    the ``target`` contour). ``where`` selects rows (``controller.kind="diarc"``, passed as
    ``**{"controller.kind": "diarc"}``). Returns the matplotlib axes.
    """
    import matplotlib.pyplot as plt

    columns = set(getattr(df, "columns", ()))
    named = {"metric": metric, "x": x, "y": y, **{f"where[{k!r}]": k for k in where}}
    for argument, column in named.items():
        if column is not None and column not in columns:
            raise ValueError(f"plot_sweep: {argument} = {column!r} is not a column of the sweep")
    for key, value in where.items():
        df = df[df[key] == value]
    if ax is None:
        _, ax = plt.subplots()
    if y is None:
        curve = df.groupby(x)[metric].mean()
        ax.plot(curve.index, curve.values, marker="o")
        if target is not None:
            ax.axhline(target, linestyle="--", color="k")
        ax.set_xlabel(x)
        ax.set_ylabel(metric)
        return ax
    grid = df.pivot_table(index=y, columns=x, values=metric, aggfunc="mean")
    xs, ys = grid.columns.to_numpy(dtype=float), grid.index.to_numpy(dtype=float)
    mesh = ax.pcolormesh(xs, ys, grid.to_numpy(), shading="nearest")
    ax.figure.colorbar(mesh, ax=ax, label=metric)
    if target is not None and len(xs) > 1 and len(ys) > 1:
        ax.contour(xs, ys, grid.to_numpy(), levels=[target], colors="w")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    return ax
