"""Native module of diarc (Rust, pyo3). Import from :mod:`diarc` instead.

Conventions for every function below:

* Joint order is (swing, boom, stick); units are SI (rad, rad/s, rad/s^2, N m, kg).
* Joint-vector arguments accept any array-like of shape (3,) that NumPy can convert to float64
  (lists, tuples, int or float32 arrays, strided views). Another shape raises ``ValueError``
  naming the argument, e.g. ``"q must have shape (3,), got (4,)"``; an unconvertible object
  raises ``TypeError``.
* Results are new, writeable, C-contiguous float64 arrays.
* ``payload_mass`` is the point payload ``mL`` [kg] at the model's payload frame, entering the
  dynamics linearly (equation (2)): ``M = Mc + mL ML``, ``C = Cc + mL CL``, ``G = Gc + mL GL``.
  It is not range-checked (an adaptive estimate may be transiently negative).
"""

import os
from typing import Final, TypedDict

import numpy as np
import numpy.typing as npt

__version__: Final[str]

_Vec3 = npt.ArrayLike
_Array = npt.NDArray[np.float64]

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

class Model:
    """A validated 3-DOF arm (swing, boom, stick) with a payload frame, loaded from URDF.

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
            URDF XML: a serial chain of exactly three revolute joints from the root link, each
            with a ``<limit>``, each moving link with a positive mass and a positive-definite
            inertia. Fixed joints and their links are merged into their parents.
        payload_frame : str, default "stick_tip"
            Name of the link (frame) where the point payload sits.

        Raises
        ------
        ModelError
            If the XML is malformed or the model is invalid; the message and ``field`` name
            the offending element and value.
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

    @property
    def name(self) -> str:
        """The URDF robot name."""

    @property
    def joint_names(self) -> tuple[str, str, str]:
        """Joint names, base outwards: ``("swing", "boom", "stick")`` for the default arm."""

    @property
    def payload_frame(self) -> str:
        """The link (frame) carrying the payload."""

    @property
    def lower_limits(self) -> _Array:
        """Lower joint limits, shape (3,) [rad] (a new array on each access)."""

    @property
    def upper_limits(self) -> _Array:
        """Upper joint limits, shape (3,) [rad] (a new array on each access)."""

    @property
    def gravity(self) -> _Array:
        """Gravity acceleration in the base frame, shape (3,) [m/s^2]; ``[0, 0, -9.81]``."""

    @property
    def link_mass(self) -> float:
        """Total mass of the moving links, payload excluded [kg]."""

    def __eq__(self, other: object) -> bool: ...

def mass_matrix(model: Model, q: _Vec3, payload_mass: float = 0.0) -> _Array:
    """Joint-space mass (inertia) matrix ``M(q) = Mc(q) + mL ML(q)``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (3,) [rad]
        Joint positions.
    payload_mass : float, default 0.0 [kg]
        Payload mass ``mL``.

    Returns
    -------
    ndarray, shape (3, 3) [kg m^2]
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
    q : array_like, shape (3,) [rad]
    q_dot : array_like, shape (3,) [rad/s]
    payload_mass : float, default 0.0 [kg]

    Returns
    -------
    ndarray, shape (3, 3) [kg m^2/s]
        Same factorisation as ``pinocchio.computeCoriolisMatrix``.
    """

def gravity_torque(model: Model, q: _Vec3, payload_mass: float = 0.0) -> _Array:
    """Gravity torque ``G(q)``: the joint torque that holds the arm still at ``q``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (3,) [rad]
    payload_mass : float, default 0.0 [kg]

    Returns
    -------
    ndarray, shape (3,) [N m]
        Same sign as ``pinocchio.computeGeneralizedGravity``.
    """

def nonlinear_effects(
    model: Model, q: _Vec3, q_dot: _Vec3, payload_mass: float = 0.0
) -> _Array:
    """Bias torque ``C(q, q') q' + G(q)``, computed without forming ``C``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (3,) [rad]
    q_dot : array_like, shape (3,) [rad/s]
    payload_mass : float, default 0.0 [kg]

    Returns
    -------
    ndarray, shape (3,) [N m]
    """

def forward_dynamics(
    model: Model, q: _Vec3, q_dot: _Vec3, tau: _Vec3, payload_mass: float = 0.0
) -> _Array:
    """Joint accelerations ``q'' = M^-1 (tau - C q' - G)``, with ``M^-1 = adj(M) / |M|``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (3,) [rad]
    q_dot : array_like, shape (3,) [rad/s]
    tau : array_like, shape (3,) [N m]
        Joint torques.
    payload_mass : float, default 0.0 [kg]

    Returns
    -------
    ndarray, shape (3,) [rad/s^2]
    """

def inverse_dynamics(
    model: Model, q: _Vec3, q_dot: _Vec3, q_ddot: _Vec3, payload_mass: float = 0.0
) -> _Array:
    """Joint torques ``tau = M q'' + C q' + G`` for accelerations ``q_ddot``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (3,) [rad]
    q_dot : array_like, shape (3,) [rad/s]
    q_ddot : array_like, shape (3,) [rad/s^2]
    payload_mass : float, default 0.0 [kg]

    Returns
    -------
    ndarray, shape (3,) [N m]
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
    q : array_like, shape (3,) [rad]
    q_dot : array_like, shape (3,) [rad/s]

    Returns
    -------
    dict of ndarray
        ``mc`` (3, 3) [kg m^2], ``ml = Jp^T Jp`` (3, 3) [m^2], ``cc`` (3, 3) [kg m^2/s],
        ``cl = Jp^T Jp'`` (3, 3) [m^2/s], ``gc`` (3,) [N m], ``gl = -Jp^T g`` (3,) [N m/kg];
        ``Jp`` is the payload point's translational Jacobian.
    """

def determinant_coefficients(model: Model, q: _Vec3) -> _Array:
    """Coefficients of ``|M|`` as a cubic in the payload mass (equations (3)-(4)).

    ``|Mc + mL ML| = Ic + Is1 mL + Is2 mL^2 + Is3 mL^3``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (3,) [rad]

    Returns
    -------
    ndarray, shape (4,)
        ``[Ic, Is1, Is2, Is3]``; the k-th in kg^(3-k) m^6. ``np.polynomial.polynomial.polyval
        (mL, c)`` gives ``|M|``.
    """

def adjugate_coefficients(model: Model, q: _Vec3) -> _Array:
    """Coefficients of ``adj(M)`` as a quadratic in the payload mass (equation (4)).

    ``adj(Mc + mL ML) = adj(Mc) + adjM1 mL + adjM2 mL^2``.

    Parameters
    ----------
    model : Model
    q : array_like, shape (3,) [rad]

    Returns
    -------
    ndarray, shape (3, 3, 3)
        ``out[k]`` is the coefficient of ``mL^k``: ``out[0] = adj(Mc)``, ``out[2] = adj(ML)``.
    """
