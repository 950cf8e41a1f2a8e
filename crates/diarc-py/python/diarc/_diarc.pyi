"""Native module of diarc (Rust, pyo3). Import from :mod:`diarc` instead.

Conventions for every function below:

* Joint order is the URDF's, base outwards ((swing, boom, stick) for the default arm); units
  are SI (rad, rad/s, rad/s^2, N m, kg).
* A :class:`Model` has ``N = model.joint_count`` joints (1 to 6). The model functions
  (:func:`mass_matrix` ... :func:`adjugate_coefficients`) take joint vectors of shape (N,) and
  return (N,) vectors and (N, N) matrices; the plant, controller and run functions support
  three joints for now.
* Joint-vector arguments accept any array-like of shape (N,) that NumPy can convert to float64
  (lists, tuples, int or float32 arrays, strided views). Another shape raises ``ValueError``
  naming the argument and the shape expected, e.g. ``"q must have shape (3,), got (4,)"``; an
  unconvertible object raises ``TypeError``.
* Results are new, writeable, C-contiguous float64 arrays.
* ``payload_mass`` is the point payload ``mL`` [kg] at the model's payload frame, entering the
  dynamics linearly (equation (2)): ``M = Mc + mL ML``, ``C = Cc + mL CL``, ``G = Gc + mL GL``.
  It must be finite (NaN or inf raise ``ModelError`` with ``field == "payload_mass"``) but is
  not range-checked (an adaptive estimate may be transiently negative). Joint vectors are not
  checked for finiteness: NaN in gives NaN out.
"""

import os
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar, Final, TypedDict, Union, final

import numpy as np
import numpy.typing as npt

__version__: Final[str]
#: The names of ``controller.kind``, in order: ``("diarc", "direct_arc", "robust", "pid")``.
CONTROLLER_KINDS: Final[tuple[str, ...]]
#: The recorded signals, each once, in table order: ``(name, shape, unit, dtype, topic,
#: description)``. ``name`` is the :class:`Result` attribute and the field of the MCAP message
#: on ``topic``; ``shape`` the size of one sample (``()``, ``("N",)`` per joint or ``("P",)``
#: per parameter of ``theta``, ``P = N + 1``); ``unit`` SI (for ``("P",)`` the unit of ``mL``,
#: then of the ``Tn``; ``1`` dimensionless, ``-`` a flag or count); ``dtype`` ``float64``,
#: ``bool`` or ``uint64``. The table of docs/logs.md.
SIGNALS: Final[tuple[tuple[str, tuple[str, ...], str, str, str, str], ...]]

_Vec3 = npt.ArrayLike
_Array = npt.NDArray[np.float64]
#: A scenario argument: ``None`` (``"paper-constant"``), a built-in name, a path to a TOML or
#: JSON file, or a dict of the scenario schema (partial dicts are merged over the defaults).
_Scenario = Union[None, str, os.PathLike[str], Mapping[str, Any]]

class DivergenceCause(TypedDict):
    """Why a run diverged (:attr:`SimulationError.cause`, ``Result.outcome_details["cause"]``)."""

    joint: str | None
    quantity: str
    value: float
    bound: dict[str, Any]

class DiarcError(Exception):
    """Base class of every error raised by diarc."""

class ModelError(DiarcError, ValueError):
    """An invalid model or parameter set (a broken URDF, a value out of range).

    Attributes
    ----------
    field : str or None
        The offending field as a dotted path (e.g. ``"joint[boom].limit"``), or ``None`` when
        the error concerns the whole document (malformed XML).
    """

    field: str | None

class ScenarioError(DiarcError, ValueError):
    """A scenario that cannot be used: an unknown built-in name, malformed TOML or JSON, an
    unknown key, a value of the wrong type or out of range, a bad override.

    Attributes
    ----------
    field : str or None
        The offending key as a dotted path (e.g. ``"controller.gains.k2"``), or ``None`` when
        the error concerns the whole document (an unknown name, malformed text).
    """

    field: str | None

class SimulationError(DiarcError):
    """A run that did not complete, raised by :meth:`Result.raise_for_outcome`.

    Attributes
    ----------
    time : float [s]
        Simulated time at which the divergence was detected.
    quantity : str
        What left its bounds (``"p_cap[boom] (at the pressure floor ...)"``, ``"q_dot[stick]"``,
        ``"controller input ..."``).
    value : float
        Its value (NaN if not finite).
    cause : DivergenceCause or None
        The divergence as data: ``joint`` (a name, or ``None`` for the controller input),
        ``quantity`` (one of ``"q"``, ``"q_dot"``, ``"p_cap"``, ``"p_rod"``, ``"spool"``,
        ``"stroke"``, ``"saturated_time"``, ``"controller_input"``), ``value`` and ``bound``
        (``{"kind": "finite"}``, ``{"kind": "floor" | "ceiling" | "at_most", "limit": ...}`` or
        ``{"kind": "range", "min": ..., "max": ...}``). ``None`` for a stopped run.
    result : Result or None
        The partial result, recorded up to ``time``.
    """

    time: float
    quantity: str
    value: float
    cause: DivergenceCause | None
    result: Any

@final
class Model:
    """A validated arm of 1 to 6 revolute joints with a payload frame, loaded from URDF
    (three for the default arm: swing, boom, stick).

    Immutable and safe to share between threads; equal to another model with the same data
    (unhashable). Build it with :meth:`default`, :meth:`from_urdf` or :meth:`from_urdf_file`.
    """

    @staticmethod
    def default() -> Model:
        """The default arm of the paper (a scaled-down backhoe), payload frame ``stick_tip``."""

    @staticmethod
    def from_urdf(text: str, payload_frame: str = "stick_tip") -> Model:
        """Build a model from URDF text.

        Parameters
        ----------
        text : str
            URDF XML: a serial chain of 1 to 6 revolute joints from the root link (the model's
            joint count is the URDF's), each with a ``<limit>``, each moving link with a
            positive mass and a positive-definite inertia. Fixed joints and their links are
            merged into their parents.
        payload_frame : str, default "stick_tip"
            Name of the link (frame) where the point payload sits.

        Raises
        ------
        ModelError
            If the XML is malformed, has no or more than 6 movable joints, or the model is
            invalid; the message and ``field`` name the offending element and value.
        """

    @staticmethod
    def from_urdf_file(
        path: str | os.PathLike[str], payload_frame: str = "stick_tip"
    ) -> Model:
        """Build a model from a URDF file; see :meth:`from_urdf`.

        Raises
        ------
        OSError
            If the file cannot be read.
        ModelError
            If its contents are not a valid arm.
        """

    @staticmethod
    def default_urdf() -> str:
        """The URDF text of the default arm."""

    @staticmethod
    def excavator() -> Model:
        """The built-in 4-joint excavator (swing bracket, boom, stick, bucket), payload frame
        ``bucket_load`` (the centroid of the soil in the bucket)."""

    @staticmethod
    def excavator_urdf() -> str:
        """The URDF text of the built-in excavator."""

    @property
    def name(self) -> str:
        """The URDF robot name."""

    @property
    def joint_count(self) -> int:
        """The number of joints N (1 to 6; 3 for the default arm)."""

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names, base outwards (N of them): ``("swing", "boom", "stick")`` for the
        default arm."""

    @property
    def payload_frame(self) -> str:
        """The link (frame) carrying the payload."""

    @property
    def lower_limits(self) -> _Array:
        """Lower joint limits, shape (N,) [rad] (a new array on each access)."""

    @property
    def upper_limits(self) -> _Array:
        """Upper joint limits, shape (N,) [rad] (a new array on each access)."""

    @property
    def gravity(self) -> _Array:
        """Gravity acceleration in the base frame, shape (3,) [m/s^2]; ``[0, 0, -9.81]``."""

    @property
    def link_mass(self) -> float:
        """Total mass of the moving links, payload excluded [kg]."""

    def __eq__(self, other: object, /) -> bool: ...

def mass_matrix(model: Model, q: _Vec3, payload_mass: float = 0.0) -> _Array:
    """Joint-space mass (inertia) matrix ``M(q) = Mc(q) + mL ML(q)``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (N,) [rad]
        Joint positions.
    payload_mass : float, default 0.0 [kg]
        Payload mass ``mL``.

    Returns
    -------
    ndarray, shape (N, N) [kg m^2]
        Symmetric positive definite. Equals ``pinocchio.crba`` for the same arm with the
        payload as a fixed point mass.
    """

def coriolis_matrix(
    model: Model, q: _Vec3, q_dot: _Vec3, payload_mass: float = 0.0
) -> _Array:
    """Coriolis/centrifugal matrix ``C(q, q')``, Christoffel-consistent (``M' - 2C`` skew).

    Parameters
    ----------
    model : Model
    q : array_like, shape (N,) [rad]
    q_dot : array_like, shape (N,) [rad/s]
    payload_mass : float, default 0.0 [kg]

    Returns
    -------
    ndarray, shape (N, N) [kg m^2/s]
        Same factorisation as ``pinocchio.computeCoriolisMatrix``.
    """

def gravity_torque(model: Model, q: _Vec3, payload_mass: float = 0.0) -> _Array:
    """Gravity torque ``G(q)``: the joint torque that holds the arm still at ``q``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (N,) [rad]
    payload_mass : float, default 0.0 [kg]

    Returns
    -------
    ndarray, shape (N,) [N m]
        Same sign as ``pinocchio.computeGeneralizedGravity``.
    """

def nonlinear_effects(
    model: Model, q: _Vec3, q_dot: _Vec3, payload_mass: float = 0.0
) -> _Array:
    """Bias torque ``C(q, q') q' + G(q)``, computed without forming ``C``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (N,) [rad]
    q_dot : array_like, shape (N,) [rad/s]
    payload_mass : float, default 0.0 [kg]

    Returns
    -------
    ndarray, shape (N,) [N m]
    """

def forward_dynamics(
    model: Model, q: _Vec3, q_dot: _Vec3, tau: _Vec3, payload_mass: float = 0.0
) -> _Array:
    """Joint accelerations ``q'' = M^-1 (tau - C q' - G)``, with ``M^-1 = adj(M) / |M|``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (N,) [rad]
    q_dot : array_like, shape (N,) [rad/s]
    tau : array_like, shape (N,) [N m]
        Joint torques.
    payload_mass : float, default 0.0 [kg]

    Returns
    -------
    ndarray, shape (N,) [rad/s^2]
    """

def inverse_dynamics(
    model: Model, q: _Vec3, q_dot: _Vec3, q_ddot: _Vec3, payload_mass: float = 0.0
) -> _Array:
    """Joint torques ``tau = M q'' + C q' + G`` for accelerations ``q_ddot``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (N,) [rad]
    q_dot : array_like, shape (N,) [rad/s]
    q_ddot : array_like, shape (N,) [rad/s^2]
    payload_mass : float, default 0.0 [kg]

    Returns
    -------
    ndarray, shape (N,) [N m]
    """

class PayloadSplit(TypedDict):
    """The terms of :func:`payload_split` (exists only in the stubs; at run time a ``dict``)."""

    mc: _Array
    ml: _Array
    cc: _Array
    cl: _Array
    gc: _Array
    gl: _Array

def payload_split(model: Model, q: _Vec3, q_dot: _Vec3) -> PayloadSplit:
    """The payload split of equation (2), in one kinematics pass.

    ``M = mc + mL ml``, ``C = cc + mL cl``, ``G = gc + mL gl``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (N,) [rad]
    q_dot : array_like, shape (N,) [rad/s]

    Returns
    -------
    dict of ndarray
        ``mc`` (N, N) [kg m^2], ``ml = Jp^T Jp`` (N, N) [m^2], ``cc`` (N, N) [kg m^2/s],
        ``cl = Jp^T Jp'`` (N, N) [m^2/s], ``gc`` (N,) [N m], ``gl = -Jp^T g`` (N,) [N m/kg];
        ``Jp`` is the payload point's translational Jacobian.
    """

def determinant_coefficients(model: Model, q: _Vec3) -> _Array:
    """Coefficients of ``|M|`` as a polynomial in the payload mass (equations (3)-(4)).

    ``|Mc + mL ML| = Ic + Is1 mL + Is2 mL^2 + Is3 mL^3``, of degree at most ``min(N, 3)``
    (``ML = Jp^T Jp`` has rank at most 3): cubic for three joints and more.

    Parameters
    ----------
    model : Model
    q : array_like, shape (N,) [rad]

    Returns
    -------
    ndarray, shape (min(N, 3) + 1,)
        ``[Ic, Is1, ...]``, (4,) for three joints, the k-th in kg^(N-k) m^(2N).
        ``np.polynomial.polynomial.polyval(mL, c)`` gives ``|M|``.
    """

def adjugate_coefficients(model: Model, q: _Vec3) -> _Array:
    """Coefficients of ``adj(M)`` as a polynomial in the payload mass (equation (4)).

    ``adj(Mc + mL ML) = adj(Mc) + adjM1 mL + adjM2 mL^2 + adjM3 mL^3``, of degree at most
    ``min(N - 1, 3)``: quadratic for three joints, cubic from four.

    Parameters
    ----------
    model : Model
    q : array_like, shape (N,) [rad]

    Returns
    -------
    ndarray, shape (min(N - 1, 3) + 1, N, N)
        ``out[k]`` is the coefficient of ``mL^k``: ``out[0] = adj(Mc)``; (3, 3, 3) for three
        joints, where ``out[2] = adj(ML)``.
    """

# --- scenarios --------------------------------------------------------------------------------

def scenarios() -> list[str]:
    """Names of the built-in scenarios of every arm, the default (``"paper-constant"``) first:
    the paper's 3-joint arm and the 4-joint excavator (``"excavator-constant"``,
    ``"excavator-gaussian"``)."""

def default_scenario() -> dict[str, Any]:
    """The complete default scenario (``"paper-constant"``) as a dict (the TOML schema).

    Edit it and pass it to :func:`run`; a partial dict works too (missing keys take their
    defaults, table by table).
    """

def load_scenario(
    scenario: _Scenario, *, overrides: Mapping[str, Any] | None = None, **settings: Any
) -> dict[str, Any]:
    """Read a scenario of any arm (a file path, a built-in name or a dict), complete it with
    its arm's defaults, apply the overrides and validate it.

    Parameters
    ----------
    scenario : str, os.PathLike or dict
        A ``.toml`` or ``.json`` file (relative ``arm.urdf`` paths are taken relative to it),
        a built-in name, or a (partial) dict, read over the defaults of the arm its
        ``arm.urdf`` names (the paper's arm if none).
    overrides : mapping of str to value, optional
        Dotted paths to values, e.g. ``{"controller.kind": "pid", "disturbance.torque.1": 5.0}``.
    **settings
        Keyword overrides with ``__`` for the dot: ``duration=2.0``, ``controller__kind="pid"``.

    Returns
    -------
    dict
        The complete scenario.

    Raises
    ------
    FileNotFoundError
        If a path is given and does not exist.
    ScenarioError
        If it is not a valid scenario; ``field`` names the offending key.
    """

# --- runs -------------------------------------------------------------------------------------

def run(
    scenario: _Scenario = None, *, overrides: Mapping[str, Any] | None = None, **settings: Any
) -> Result:
    """Run a scenario of an arm of any joint count ``N`` to its end (the plant by RK4, the
    controller sampled with zero-order hold).

    The plant step is the scenario's ``numerics.plant_step``: ``"auto"`` by default (chosen
    before the run, as by the CLI: the largest ``controller.sample_time / n`` that keeps RK4
    stable for the plant's fastest modes with margin 2 and meets the step-doubling error
    tolerance), or a fixed step in seconds, e.g. ``numerics__plant_step=1e-4``. The choice and
    why are in ``Result.summary["plant_step"]``.

    The GIL is released for the whole run, so runs in several Python threads proceed in
    parallel; each gives the same result as run alone (bit for bit). Ctrl-C in the main thread
    still stops a run: it checks Python's signals every 50 ms of wall time and raises the
    ``KeyboardInterrupt`` (the partial run is discarded).

    Parameters
    ----------
    scenario : None, str, os.PathLike or dict, default None
        ``None`` for ``"paper-constant"``, a built-in name (:func:`scenarios`, the excavator's
        included), a path to a TOML/JSON scenario file, or a dict of the scenario schema
        (partial: merged over the defaults of the arm its ``arm.urdf`` names, the paper's if
        none; see :func:`default_scenario`). An arm without built-in defaults (a URDF file)
        must give its ``trajectory``, ``disturbance``, ``controller`` and one
        ``hydraulics.cylinder.<joint>`` table per joint.
    overrides : mapping of str to value, optional
        Dotted paths to values, applied after the scenario is read (the CLI's ``--set``):
        ``{"controller.kind": "pid", "truth.payload_mass": 35.0}``. Switching a tagged
        section's ``kind`` (``trajectory``, ``disturbance``) drops the old kind's fields.
    **settings
        More overrides as keywords, ``__`` standing for the dot: ``duration=2.0``,
        ``controller__kind="pid"``, ``controller__gains__k2=[1, 2, 3]``.

    Returns
    -------
    Result
        Time-major arrays sized from the arm (``(T,)``, ``(T, N)``, ``(T, N + 1)`` as
        :data:`SIGNALS` gives each signal's size symbols), ``summary`` metrics (per-joint lists
        in the order of ``summary["joint_names"]``, the URDF's) and the ``outcome``. A run that diverges is not
        an exception: it returns its partial result with ``outcome == "diverged"``; call
        :meth:`Result.raise_for_outcome` for the strict form.

    Raises
    ------
    FileNotFoundError
        If a path is given and does not exist.
    ScenarioError
        If the scenario or an override is invalid (``field`` names the key), or its initial
        state does not exist (e.g. a holding pressure beyond the supply), or
        ``numerics.plant_step`` is neither ``"auto"`` nor a positive divisor of the control
        period, or ``"auto"`` finds no stable step (a plant too stiff for the control period).
    """

def read_mcap(path: str | os.PathLike[str], *, partial: bool = False) -> Result:
    """Read an MCAP log written by ``diarc run --out`` or :meth:`Result.write_mcap`, of an arm
    of any joint count: the embedded scenario decides ``N`` and the arrays' sizes.

    The samples come from the ``/arm/state``, ``/controller/internals`` and ``/estimator``
    channels (chunk CRCs validated), the scenario from the ``scenario`` metadata (TOML), the
    outcome and ``summary`` from the ``outcome`` metadata. Every field of :class:`Result` is in
    the log; a value logged as JSON ``null`` (NaN or infinity) reads back as NaN. The log holds
    no wall-clock figure (so a scenario and seed always write the same bytes): the summary's
    ``wall_time`` and ``real_time_factor`` read back as 0.

    Parameters
    ----------
    path
        The log.
    partial
        Also read an unfinished log (a process killed hard: no footer, no outcome): the samples
        of its complete chunks, everything up to the last flush (at most 0.5 s of simulated time
        plus 256 queued samples are lost). The result's ``outcome`` is then ``"aborted"`` at the
        last recovered sample (s), its ``summary`` holds no metrics (they were never written),
        only ``scenario``, ``joint_names``, ``truncated`` (True), ``ignored_bytes`` (bytes after
        the last complete record) and ``samples``; it cannot be :meth:`Result.write_mcap`-ed.
        A finished log reads the same either way.

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist.
    DiarcError
        If the file is not a valid diarc log (bad CRC, missing metadata; a message whose arrays
        are sized for another arm than its scenario's, naming the sample, channel, field and
        both sizes), or is unfinished and ``partial`` is False.
    """

# --- sweeps (natives of diarc.sweep) -----------------------------------------------------------

def sweep_plan(spec: str, base_dir: str) -> tuple[int, list[str]]:
    """Check a sweep (TOML text, ``base`` resolved against ``base_dir``) and every point of it.

    Returns ``(number of points, column names)``. Raises :class:`ScenarioError` naming the
    field, or the invalid point and key. Use :func:`diarc.sweep`.
    """

def sweep_run(spec: str, base_dir: str, points: Sequence[int], jobs: int) -> list[list[Any]]:
    """Run ``points`` of a sweep on ``jobs`` threads (GIL released); one list of cells per point,
    in the order of ``points`` (the columns of :func:`sweep_plan`). Use :func:`diarc.sweep`.
    """

@final
class _RunData:
    """The native record behind a :class:`Result` (what :meth:`Result.write_mcap` writes)."""

    def write_mcap(self, path: str | os.PathLike[str]) -> None: ...

from diarc._result import Result as Result

# --- the plant --------------------------------------------------------------------------------

@final
class Plant:
    """The true plant: an arm (1) of ``N`` joints driven by one valve-controlled cylinder per
    joint (5)-(8), with its hydraulics, optional effects and true payload.

    ``x' = f(t, x, u, T)`` for your own integrators. The state is
    ``x = [q (rad), q' (rad/s), P1 (Pa), P2 (Pa), xv (V)]``, shape (5N,): joint angles, rates,
    cap- and rod-chamber pressures and valve spool positions (a state only with valve lag);
    commands and torques have shape (N,). Immutable and shareable between threads.

    ``Plant(scenario)`` is the plant of a scenario of the paper's arm (N = 3);
    :meth:`from_model` builds one for a :class:`Model` of any joint count, :meth:`excavator`
    the built-in excavator's (N = 4). An array of the wrong size raises ``ValueError`` naming
    the argument, the shape given and the shape expected.

    Parameters
    ----------
    scenario : None, str, os.PathLike or dict, default None
        As for :func:`run`.
    overrides, **settings
        As for :func:`run`.

    Raises
    ------
    ScenarioError
        If the scenario is invalid or its initial state does not exist, or is of another arm
        than the paper's 3-joint one (``field`` ``"arm.urdf"``; use :meth:`from_model`).
    """

    STATE_DIM: ClassVar[int]
    """Length of the paper's arm's state vector: 15 (see :attr:`state_dim` for any plant)."""

    def __new__(
        cls,
        scenario: _Scenario = None,
        *,
        overrides: Mapping[str, Any] | None = None,
        **settings: Any,
    ) -> Plant: ...
    @staticmethod
    def from_model(
        model: Model,
        hydraulics: str | Mapping[str, Any] | None = None,
        *,
        payload_mass: float = 0.0,
        options: Mapping[str, Any] | None = None,
        q0: _Vec3 | None = None,
        low_pressure: float = 1.0e6,
    ) -> Plant:
        """The plant of ``model``, an arm of any joint count ``N``.

        Parameters
        ----------
        model : Model
        hydraulics : str or dict, optional
            Supply, fluid, valves and one cylinder per joint, as TOML text in the format of
            ``data/default_hydraulics.toml`` (or the same tables as a dict), the cylinder
            tables keyed by joint name (``[cylinder.boom]``); see :meth:`hydraulics_toml`.
            ``None``: the built-in hydraulics of a built-in arm (:meth:`Model.default`,
            :meth:`Model.excavator`); other arms must give theirs.
        payload_mass : float, default 0.0 [kg]
            True payload mass ``mL`` (0 ..= 1000).
        options : dict, optional
            Optional effects over their defaults (off), the keys of a scenario's
            ``[plant_options]`` table (``valve_time_constant``, ``internal_leakage``, ...).
        q0 : array_like, shape (N,) [rad], optional
            Where :attr:`initial_state` is at rest; the middle of each joint's range by
            default.
        low_pressure : float, default 1e6 [Pa]
            The lower chamber pressure of :attr:`initial_state`.

        Raises
        ------
        ModelError
            If the hydraulics are missing or invalid (naming the field, e.g. a cylinder
            table for no joint), or the initial state does not exist.
        ScenarioError
            If ``options`` has an unknown key (``field`` is ``"options"``).
        """

    @staticmethod
    def excavator() -> Plant:
        """The built-in excavator's plant (swing, boom, stick, bucket; N = 4): its arm
        (:meth:`Model.excavator`) and hydraulics, no optional effects, a 360 kg payload;
        :attr:`initial_state` at rest in the middle of each joint's range."""

    @property
    def joint_count(self) -> int:
        """The number of joints ``N``."""

    @property
    def state_dim(self) -> int:
        """Length of the state vector, ``5 N``."""

    def derivative(self, x: _Vec3, u: _Vec3, torque: _Vec3, t: float = 0.0) -> _Array:
        """The state derivative ``x' = f(t, x, u, T)``.

        Parameters
        ----------
        x : array_like, shape (5N,)
            State ``[q, q', P1, P2, xv]`` (rad, rad/s, Pa, Pa, V).
        u : array_like, shape (N,) [V]
            Valve command (saturated inside).
        torque : array_like, shape (N,) [N m]
            Disturbance torque ``T`` added to (1).
        t : float, default 0.0 [s]
            Time (the plant is time-invariant; kept for integrator signatures).

        Returns
        -------
        ndarray, shape (5N,)
            ``[q', q'', P1', P2', xv']``. Never raises for finite shapes; a non-finite input
            gives a non-finite derivative.
        """

    def jacobian(self, x: _Vec3, u: _Vec3, torque: _Vec3) -> _Array:
        """The Jacobian ``df/dx`` of :meth:`derivative` at ``(x, u, T)``, ``u`` and ``T``
        held, shape (5N, 5N): exact to rounding (forward-mode dual numbers, no step size).
        Its eigenvalues [1/s] are the plant's local modes."""

    def equilibrium_state(
        self, q0: _Vec3, torque: _Vec3 | None = None, low_pressure: float = 1.0e6
    ) -> _Array:
        """The state at rest at ``q0`` with the valves closed, holding the arm against
        gravity and ``torque``; the lower chamber of each cylinder at ``low_pressure``.

        Parameters
        ----------
        q0 : array_like, shape (N,) [rad]
        torque : array_like, shape (N,) [N m], optional
            Disturbance torque to hold (zero by default).
        low_pressure : float, default 1e6 [Pa]

        Returns
        -------
        ndarray, shape (5N,)

        Raises
        ------
        ModelError
            If ``q0`` is outside the joint limits or a holding pressure is outside
            ``[return, supply]``.
        """

    @property
    def initial_state(self) -> _Array:
        """The initial state, shape (5N,): a scenario's (what :func:`run` starts from), or
        for :meth:`from_model` the equilibrium at its ``q0``."""

    def cylinder_kinematics(self, q: _Vec3) -> CylinderKinematics:
        """Cylinder extension, moment arm and its derivative at ``q`` (N,); see
        :func:`cylinder_kinematics`."""

    def hydraulics_toml(self) -> str:
        """The hydraulics as TOML text, one ``[cylinder.<joint>]`` table per joint (what
        ``hydraulics`` of :meth:`from_model` takes)."""

    def with_payload_mass(self, payload_mass: float) -> Plant:
        """The same plant with another true payload mass [kg] (0 ..= 1000)."""

    @property
    def payload_mass(self) -> float:
        """True payload mass ``mL`` [kg]."""

    @property
    def model(self) -> Model:
        """The arm."""

    @property
    def has_valve_lag(self) -> bool:
        """Whether the spool is a state (first-order valve lag on)."""

    @property
    def input_saturation(self) -> float:
        """Valve command saturation [V]."""

class CylinderKinematics(TypedDict):
    """The result of :func:`cylinder_kinematics` (stubs only; at run time a ``dict``)."""

    extension: _Array
    moment_arm: _Array
    moment_arm_derivative: _Array

def cylinder_kinematics(plant_or_scenario: Plant | _Scenario, q: _Vec3) -> CylinderKinematics:
    """Cylinder kinematics (5): the extension ``xL(q)``, moment arm ``J = dxL/dq`` and its
    derivative ``dJ/dq`` of each cylinder.

    Parameters
    ----------
    plant_or_scenario : Plant, or a scenario argument as for :func:`run`
        Where the cylinder geometry comes from (``None``: the default hydraulics).
    q : array_like, shape (N,) [rad]
        ``N`` the plant's joint count (3 for a scenario).

    Returns
    -------
    dict of ndarray
        ``extension`` (N,) [m] (0 at full retraction), ``moment_arm`` (N,) [m/rad] (the rod
        force ``F`` gives the joint torque ``J F``), ``moment_arm_derivative`` (N,) [m/rad^2].
    """

def plant_derivative(
    x: _Vec3, u: _Vec3, disturbance: _Vec3, scenario: Plant | _Scenario = None, t: float = 0.0
) -> _Array:
    """``x' = f(t, x, u, T)`` of a scenario's plant; see :meth:`Plant.derivative`.

    Builds the plant on each call: in a loop, build a :class:`Plant` once and call its
    ``derivative``.

    Parameters
    ----------
    x : array_like, shape (5N,)
    u : array_like, shape (N,) [V]
    disturbance : array_like, shape (N,) [N m]
    scenario : Plant or a scenario argument, default None
        ``N`` is the plant's joint count (3 for a scenario).
    t : float, default 0.0 [s]

    Returns
    -------
    ndarray, shape (5N,)
    """

# --- the controller ---------------------------------------------------------------------------

@final
class Controller:
    """A controller on its own (hardware in the loop, another simulator), for an arm of
    ``N`` joints: measurements and commands of shape (N,), estimates of shape (N + 1,).

    ``Controller(scenario)`` is built on a scenario's model of the plant (its arm and the
    controller's hydraulics, ``controller_model``; the paper's arm, N = 3), with the
    scenario's sample time, gains and trajectory; :meth:`from_model` builds one for a
    :class:`Model` or :class:`Plant` of any joint count. Keeps its state (estimate,
    covariance, filters, integrators) between steps; call :meth:`step` every
    ``sample_time`` seconds.

    Parameters
    ----------
    scenario : None, str, os.PathLike or dict, default None
        As for :func:`run`.
    kind : str, optional
        Overrides ``controller.kind``: one of :data:`CONTROLLER_KINDS`.
    overrides, **settings
        As for :func:`run`.

    Raises
    ------
    ScenarioError
        If the scenario or ``kind`` is invalid, or the scenario is of another arm than the
        paper's 3-joint one (``field`` ``"arm.urdf"``; use :meth:`from_model`).
    """

    def __new__(
        cls,
        scenario: _Scenario = None,
        kind: str | None = None,
        *,
        overrides: Mapping[str, Any] | None = None,
        **settings: Any,
    ) -> Controller: ...
    @staticmethod
    def from_model(
        model: Model | Plant,
        settings: Mapping[str, Any] | None = None,
        *,
        hydraulics: str | Mapping[str, Any] | None = None,
        kind: str | None = None,
        trajectory: Mapping[str, Any] | None = None,
    ) -> Controller:
        """A controller of an arm of any joint count ``N``, on ``model`` as its model of the
        plant.

        Parameters
        ----------
        model : Model or Plant
            The arm, and for a :class:`Plant` its hydraulics too.
        settings : dict, optional
            The keys of a scenario's ``[controller]`` table (``kind``, ``sample_time``,
            ``gains``, ``estimator``, ...), merged table by table over the defaults for
            ``N`` joints (DIARC at 1 kHz; the paper's gains for N = 3). Vectors have N
            entries, parameter vectors (``estimator.theta0``, ...) N + 1.
        hydraulics : str or dict, optional
            For a :class:`Model`, as for :meth:`Plant.from_model` (``None``: the built-in
            arms' own). Must be ``None`` for a :class:`Plant`.
        kind : str, optional
            Overrides ``settings["kind"]``: one of :data:`CONTROLLER_KINDS`.
        trajectory : dict, optional
            A scenario's ``[trajectory]`` table (with its ``kind``), joint vectors of N
            entries. Without one, every :meth:`step` needs its ``reference``.

        Raises
        ------
        ScenarioError
            If a setting, the kind or the trajectory is invalid (``field`` names it).
        ModelError
            If the hydraulics are missing or invalid.
        """

    @property
    def joint_count(self) -> int:
        """The number of joints ``N``."""

    def step(
        self,
        q: _Vec3,
        q_dot: _Vec3,
        p_cap: _Vec3,
        p_rod: _Vec3,
        t: float,
        reference: Sequence[_Vec3] | None = None,
    ) -> ControlStep:
        """One control step.

        Parameters
        ----------
        q : array_like, shape (N,) [rad]
            Measured joint angles.
        q_dot : array_like, shape (N,) [rad/s]
            Measured joint rates.
        p_cap, p_rod : array_like, shape (N,) [Pa]
            Measured cap- and rod-chamber pressures.
        t : float [s]
            Time of the sample.
        reference : sequence of 4 array_like of shape (N,), optional
            ``(qd, qd_dot, qd_ddot, qd_dddot)`` [rad, rad/s, rad/s^2, rad/s^3]; by default the
            trajectory at ``t`` (required for a controller without one).

        Returns
        -------
        ControlStep
            ``command`` (N,) [V] and the diagnostics. A non-finite input gives a zero command
            with ``non_finite_input`` set and leaves the state untouched; a step never raises
            for inputs of the right shape.

        Raises
        ------
        ValueError
            If an argument has the wrong shape (the message names it, the shape given and
            the shape expected), or no reference is given to a controller without a
            trajectory.
        TypeError
            If an argument is not numeric.
        """

    def reference(self, t: float) -> tuple[_Array, _Array, _Array, _Array]:
        """The trajectory's reference ``(qd, qd_dot, qd_ddot, qd_dddot)`` at ``t`` [s], each
        (N,). Raises ``ValueError`` for a controller without a trajectory."""

    def reset(self) -> None:
        """Return to the initial state (estimates, covariance, filters, integrators)."""

    def copy(self) -> Controller:
        """An independent copy with the same state (to fork a run)."""

    def __copy__(self) -> Controller: ...
    def __deepcopy__(self, memo: Any) -> Controller: ...
    @property
    def kind(self) -> str:
        """One of :data:`CONTROLLER_KINDS` (``"diarc"``, ...)."""

    @property
    def sample_time(self) -> float:
        """The sample period ``Ts`` [s] the controller was designed for."""

    @property
    def steps(self) -> int:
        """Steps taken since construction or the last :meth:`reset`."""

    @property
    def scenario(self) -> dict[str, Any] | None:
        """The complete scenario the controller was built from (``None`` for
        :meth:`from_model`)."""

@final
class ControlStep:
    """The result of :meth:`Controller.step` (frozen). Each array attribute is a new array."""

    @property
    def t(self) -> float:
        """Time of the step [s]."""

    @property
    def qd(self) -> _Array:
        """Desired joint angles used, shape (N,) [rad]."""

    @property
    def command(self) -> _Array:
        """Valve command ``u``, saturated, shape (N,) [V]."""

    @property
    def command_unsaturated(self) -> _Array:
        """Valve command before saturation, shape (N,) [V]."""

    @property
    def z1(self) -> _Array:
        """Tracking error ``z1 = q - qd``, shape (N,) [rad]."""

    @property
    def z2(self) -> _Array:
        """``z2 = q' - qr'`` (13), shape (N,) [rad/s]."""

    @property
    def z3(self) -> _Array:
        """``z3 = PL - PLd``, shape (N,) [N]."""

    @property
    def pld(self) -> _Array:
        """Desired load force ``PLd`` (14), shape (N,) [N]."""

    @property
    def pld_robust(self) -> _Array:
        """Robust part of ``PLd``, shape (N,) [N]."""

    @property
    def qld(self) -> _Array:
        """Desired load flow ``QLd`` (29), shape (N,) [m^2/s]."""

    @property
    def qld_robust(self) -> _Array:
        """Robust part of ``QLd``, shape (N,) [m^2/s]."""

    @property
    def theta_hat(self) -> _Array:
        """Parameter estimate ``[mL (kg), Tn_1..Tn_N (N m)]`` in use, shape (N + 1,)."""

    @property
    def theta_hat_rate(self) -> _Array:
        """Its rate, shape (N + 1,) [kg/s, N m/s]."""

    @property
    def viscous_hat(self) -> _Array:
        """Estimated viscous rod friction per cylinder, shape (N,) [N s/m] (zeros without
        friction in the design model)."""

    @property
    def coulomb_hat(self) -> _Array:
        """Estimated Coulomb rod friction per cylinder, shape (N,) [N] (zeros likewise)."""

    @property
    def gamma_min_eigenvalue(self) -> float:
        """Smallest eigenvalue of the adaptation gain / covariance."""

    @property
    def gamma_max_eigenvalue(self) -> float:
        """Largest eigenvalue of the adaptation gain / covariance."""

    @property
    def resets(self) -> int:
        """Covariance resets so far."""

    @property
    def saturated(self) -> bool:
        """Whether a valve command hit the saturation."""

    @property
    def projection_active(self) -> bool:
        """Whether the parameter projection (11) acted."""

    @property
    def rate_limited(self) -> bool:
        """Whether the rate limit (12) acted."""

    @property
    def non_finite_input(self) -> bool:
        """Whether the input had a NaN or infinity (the command is then 0)."""

    def to_dict(self) -> dict[str, Any]:
        """Every attribute above as a dict."""
