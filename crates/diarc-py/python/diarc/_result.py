"""The result of :func:`diarc.run`: time-major NumPy arrays, the summary metrics and the outcome.

The arrays are built once by the native module (no copies on access) and are read-only, so a
result can be shared freely. pandas and matplotlib are optional: :meth:`Result.to_pandas` and
:meth:`Result.plot` import them when called.
"""

from __future__ import annotations

import os
import warnings
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import numpy.typing as npt

from diarc import _diarc
from diarc._diarc import SimulationError, _RunData

if TYPE_CHECKING:
    from diarc._diarc import DivergenceCause

_F = npt.NDArray[np.float64]

#: The recorded signals, from the native table: ``(name, shape, unit, dtype, topic,
#: description)`` with ``shape`` the per-sample size (``()``, ``("N",)`` joints or ``("P",)``
#: parameters of ``theta``). Each is a :class:`Result` array of shape ``(T, *shape)``.
SIGNALS = _diarc.SIGNALS
#: Names of the (T, N) joint signals, in table order.
JOINT_SIGNALS = tuple(s[0] for s in SIGNALS if s[1] == ("N",))
#: Names of the (T, P) parameter signals.
PARAM_SIGNALS = tuple(s[0] for s in SIGNALS if s[1] == ("P",))
#: Names of the (T,) signals (``t`` first).
SCALAR_SIGNALS = tuple(s[0] for s in SIGNALS if s[1] == ())
#: Old attribute names, still readable with a ``DeprecationWarning`` through 0.1.x (removed in
#: 0.2.0): old name -> the table's name.
DEPRECATED_NAMES = {"u_unsaturated": "command_unsaturated"}


def _param_names(joints: int) -> tuple[str, ...]:
    """The parameters of ``theta = [mL, Tn1, ..., TnN]`` for ``joints`` joints, in order."""
    return ("mL",) + tuple(f"Tn{i}" for i in range(1, joints + 1))


#: The parameters of ``theta`` for the default 3-joint arm, in order (any arm's:
#: :attr:`Result.param_names`).
PARAM_NAMES = _param_names(3)


class Result:
    """The record, metrics and outcome of one closed-loop run (returned by :func:`diarc.run`).

    Every array is time-major (row ``k`` is the k-th logged control sample), read-only and
    built once, one per signal of :data:`diarc.SIGNALS` under its name (the name of its field in
    the MCAP log too), sized from the run's arm: ``N`` is the number of joints (3 for the
    paper's arm, 4 for the excavator, any of 1..6 for a URDF), in the order of
    ``joint_names`` (the URDF's movable joints, base outwards: swing, boom, stick for the
    paper's arm); ``P = N + 1`` the parameters of ``theta``, in the order of ``param_names``;
    SI units.

    Attributes
    ----------
    t : ndarray, shape (T,) [s]
        Sample times ``k Ts`` (every ``logging.decimation``-th control sample, and the last).
    q, q_dot : ndarray, shape (T, N) [rad], [rad/s]
        True joint angles and rates.
    qd : ndarray, shape (T, N) [rad]
        Desired joint angles.
    z1 : ndarray, shape (T, N) [rad]
        True tracking error ``q - qd``.
    z2 : ndarray, shape (T, N) [rad/s]
        ``q' - qr'`` as the controller computed it (13).
    z3 : ndarray, shape (T, N) [N]
        Pressure-force error ``PL - PLd``.
    u : ndarray, shape (T, N) [V]
        Valve command applied over the next period (saturated).
    command_unsaturated : ndarray, shape (T, N) [V]
        The command before saturation (formerly ``u_unsaturated``: that name still reads,
        with a ``DeprecationWarning``, until 0.2.0).
    p_cap, p_rod : ndarray, shape (T, N) [Pa]
        True cap- and rod-chamber pressures.
    pld, pld_robust : ndarray, shape (T, N) [N]
        Desired load force ``PLd`` (14) and its robust part.
    qld, qld_robust : ndarray, shape (T, N) [m^2/s]
        Desired load flow ``QLd`` (29) and its robust part.
    disturbance : ndarray, shape (T, N) [N m]
        Disturbance torque applied over the next period.
    theta_hat, theta_true : ndarray, shape (T, P) [kg, N m, ...]
        Estimate and truth of ``theta = [mL, Tn1, ..., TnN]``.
    theta_hat_rate : ndarray, shape (T, P) [kg/s, N m/s]
        Rate of the estimate.
    viscous_hat : ndarray, shape (T, N) [N s/m]
        Estimated viscous rod friction per cylinder (zeros without friction in the
        controller's design model, ``controller.friction``).
    coulomb_hat : ndarray, shape (T, N) [N]
        Estimated Coulomb rod friction per cylinder (zeros likewise).
    gamma_min_eigenvalue, gamma_max_eigenvalue : ndarray, shape (T,)
        Extreme eigenvalues of the adaptation gain / covariance (normalised units).
    resets : ndarray of uint64, shape (T,)
        Covariance resets so far.
    change_detections : ndarray of uint64, shape (T,)
        Abrupt parameter changes detected so far (the estimator's change detector).
    change_size : ndarray, shape (T,) [kg]
        Estimated size of the last detected payload change.
    saturated, projection_active, rate_limited, non_finite_input : ndarray of bool, shape (T,)
        Health flags of each control step.
    summary : dict
        The run's metrics, the same document as the CLI's summary JSON: per-joint lists in
        the order of its ``joint_names`` (the URDF's), per-parameter lists of ``N + 1``
        (``max_abs_z1``,
        ``rms_z1``, ``theta_hat_final``, ``theta_within_5pct_since``, ``theorem_1a``,
        ``plant_step`` (the RK4 step, its sub-steps, and for ``"auto"`` the fastest eigenvalue,
        stability limit and margin, and the error estimate against its tolerance), ...).
    outcome : str
        ``"completed"``, ``"diverged"`` or ``"aborted"``.
    outcome_details : dict
        The outcome with its fields (``time``, ``quantity``, ``value`` and ``cause`` when
        diverged: ``cause`` is ``{"joint", "quantity", "value", "bound"}``, e.g.
        ``{"joint": "swing", "quantity": "p_cap", "value": -1.2e5, "bound": {"kind": "floor",
        "limit": -1e5}}``).
    message : str
        The outcome in words (``"completed"``, ``"diverged at t = ... s: p_cap[boom] = ..."``).
    scenario : dict
        The complete scenario that ran.
    """

    t: _F
    q: _F
    q_dot: _F
    qd: _F
    z1: _F
    z2: _F
    z3: _F
    u: _F
    command_unsaturated: _F
    p_cap: _F
    p_rod: _F
    pld: _F
    pld_robust: _F
    qld: _F
    qld_robust: _F
    disturbance: _F
    theta_hat: _F
    theta_hat_rate: _F
    viscous_hat: _F
    coulomb_hat: _F
    theta_true: _F
    gamma_min_eigenvalue: _F
    gamma_max_eigenvalue: _F
    resets: npt.NDArray[np.uint64]
    change_detections: npt.NDArray[np.uint64]
    change_size: _F
    saturated: npt.NDArray[np.bool_]
    projection_active: npt.NDArray[np.bool_]
    rate_limited: npt.NDArray[np.bool_]
    non_finite_input: npt.NDArray[np.bool_]
    summary: dict[str, Any]
    outcome: str
    outcome_details: dict[str, Any]
    message: str
    scenario: dict[str, Any]
    _run_data: _RunData

    def __init__(
        self,
        arrays: dict[str, np.ndarray],
        summary: dict[str, Any],
        outcome: dict[str, Any],
        message: str,
        scenario: dict[str, Any],
        run_data: _RunData,
    ) -> None:
        # Built by the native module; not meant to be constructed by users. ``run_data`` holds
        # the native record (scenario, samples, outcome, metrics) that write_mcap logs.
        for name, value in arrays.items():
            object.__setattr__(self, name, value)
        object.__setattr__(self, "summary", summary)
        object.__setattr__(self, "outcome", outcome["status"])
        object.__setattr__(self, "outcome_details", outcome)
        object.__setattr__(self, "message", message)
        object.__setattr__(self, "scenario", scenario)
        object.__setattr__(self, "_run_data", run_data)

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"Result is read-only (cannot set {name!r})")

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"Result is read-only (cannot delete {name!r})")

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names, base outwards (the column order of the (T, N) arrays)."""
        return tuple(self.summary["joint_names"])

    @property
    def param_names(self) -> tuple[str, ...]:
        """The parameters of ``theta`` (the column order of the (T, P) arrays)."""
        return _param_names(len(self.joint_names))

    @property
    def u_unsaturated(self) -> _F:
        """Deprecated name of :attr:`command_unsaturated` (removed in 0.2.0)."""
        return self._deprecated("u_unsaturated")

    def _deprecated(self, old: str) -> _F:
        new = DEPRECATED_NAMES[old]
        warnings.warn(
            f"Result.{old} is deprecated and will be removed in 0.2.0: use Result.{new}",
            DeprecationWarning,
            stacklevel=3,
        )
        return cast("_F", getattr(self, new))

    @property
    def completed(self) -> bool:
        """Whether the run reached its duration."""
        return self.outcome == "completed"

    def __len__(self) -> int:
        """Number of samples ``T``."""
        return int(self.t.shape[0])

    def __repr__(self) -> str:
        return (
            f"Result(scenario={self.summary['scenario']!r}, samples={len(self)}, "
            f"outcome={self.message!r})"
        )

    def raise_for_outcome(self) -> Result:
        """Raise :class:`diarc.SimulationError` unless the run completed; else return ``self``.

        The error carries ``time`` [s], ``quantity`` (in words), ``value``, ``cause`` (a dict:
        ``joint``, ``quantity``, ``value``, ``bound``; ``None`` for a stopped run) and this
        result as ``result``
        (recorded up to the divergence), so ``diarc.run(...).raise_for_outcome()`` is the
        strict form of a run.

        Raises
        ------
        SimulationError
            If ``outcome`` is ``"diverged"`` or ``"aborted"``.
        """
        if self.completed:
            return self
        d = self.outcome_details
        err = SimulationError(self.message)
        err.time = float(d.get("time", float("nan")))
        err.quantity = str(d.get("quantity", d.get("reason", "")))
        value = d.get("value")
        err.value = float("nan") if value is None else float(value)
        cause = d.get("cause")
        # JSON writes a non-finite value as null.
        err.cause = (
            None if cause is None else cast("DivergenceCause", {**cause, "value": err.value})
        )
        err.result = self
        raise err

    def write_mcap(self, path: str | os.PathLike[str]) -> None:
        """Write this run as an MCAP log at ``path``, the same file as ``diarc run --out``.

        The recorded samples are written (the run is not repeated): the channels
        ``/arm/state``, ``/controller/internals``, ``/estimator``, ``/joint_states`` and ``/tf``,
        the scenario and software metadata, the URDF attachment and the outcome and metrics.
        :func:`diarc.read_mcap` reads it back into an equal :class:`Result`.

        Raises
        ------
        OSError
            If the file cannot be written.
        DiarcError
            If this result was read from a log whose metrics could not be parsed.
        """
        self._run_data.write_mcap(path)

    def to_pandas(self) -> Any:
        """The time series as a ``pandas.DataFrame`` indexed by ``t`` [s].

        Columns are ``"<signal>[<joint>]"`` for the (T, N) signals (e.g. ``"z1[boom]"``),
        ``"<signal>[<param>]"`` for the (T, P) ones (``"theta_hat[mL]"``) and the signal
        name for the (T,) ones, in the order of :data:`diarc.SIGNALS`.

        Raises
        ------
        ImportError
            If pandas is not installed (``pip install pandas``).
        """
        try:
            import pandas as pd  # type: ignore[import-untyped,unused-ignore]
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError(
                "Result.to_pandas() needs pandas, an optional dependency: pip install pandas"
            ) from e
        columns: dict[str, np.ndarray] = {}
        for name in JOINT_SIGNALS:
            values = getattr(self, name)
            for j, joint in enumerate(self.joint_names):
                columns[f"{name}[{joint}]"] = values[:, j]
        for name in PARAM_SIGNALS:
            values = getattr(self, name)
            for j, param in enumerate(self.param_names):
                columns[f"{name}[{param}]"] = values[:, j]
        for name in SCALAR_SIGNALS[1:]:
            columns[name] = getattr(self, name)
        return pd.DataFrame(columns, index=pd.Index(self.t, name="t"))

    def plot(self, fig: Any = None) -> Any:
        """Draw the paper's figures and return the ``matplotlib.figure.Figure``.

        Row 1: tracking error ``z1`` per joint [rad]; row 2: valve input ``u`` per joint [V];
        row 3: each estimate of ``theta = [mL, Tn1, ..., TnN]`` against its truth (one column
        per joint, one per parameter, for an arm of any joint count ``N``).

        Parameters
        ----------
        fig : matplotlib.figure.Figure, optional
            Figure to draw into (a new figure, 12 x 9 inches for 3 joints, wider for more).

        Raises
        ------
        ImportError
            If matplotlib is not installed (``pip install matplotlib``).
        """
        try:
            import matplotlib.pyplot as plt
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError(
                "Result.plot() needs matplotlib, an optional dependency: pip install matplotlib"
            ) from e
        joints, params = self.joint_names, self.param_names
        if fig is None:
            fig = plt.figure(figsize=(3 * len(params), 9), layout="constrained")
        # Nested grids (N columns over 2 rows, then N + 1 columns): constrained layout
        # collapses one flat grid whose axes span different numbers of columns.
        outer = fig.add_gridspec(3, 1)
        joint_grid = outer[0:2].subgridspec(2, len(joints))
        param_grid = outer[2].subgridspec(1, len(params))
        t = self.t
        for j, joint in enumerate(joints):
            ax = fig.add_subplot(joint_grid[0, j])
            ax.plot(t, self.z1[:, j])
            ax.set_title(f"tracking error z1 [{joint}]")
            ax.set_ylabel("rad")
            ax = fig.add_subplot(joint_grid[1, j])
            ax.plot(t, self.u[:, j])
            ax.set_title(f"valve input u [{joint}]")
            ax.set_ylabel("V")
        for k, param in enumerate(params):
            ax = fig.add_subplot(param_grid[0, k])
            ax.plot(t, self.theta_hat[:, k], label="estimate")
            ax.plot(t, self.theta_true[:, k], "--", label="truth")
            ax.set_title(f"{param}")
            ax.set_xlabel("t [s]")
            ax.set_ylabel("kg" if k == 0 else "N m")
            if k == 0:
                ax.legend()
        fig.suptitle(f"{self.summary['scenario']}: {self.message}")
        return fig
