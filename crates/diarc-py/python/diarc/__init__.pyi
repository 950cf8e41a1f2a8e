"""diarc: DIARC control of a 3-DOF hydraulic arm. See :mod:`diarc._diarc` for the API docs."""

from diarc._diarc import (
    DiarcError as DiarcError,
    Model as Model,
    ModelError as ModelError,
    PayloadSplit as PayloadSplit,
    __version__ as __version__,
    adjugate_coefficients as adjugate_coefficients,
    coriolis_matrix as coriolis_matrix,
    determinant_coefficients as determinant_coefficients,
    forward_dynamics as forward_dynamics,
    gravity_torque as gravity_torque,
    inverse_dynamics as inverse_dynamics,
    mass_matrix as mass_matrix,
    nonlinear_effects as nonlinear_effects,
    payload_split as payload_split,
)

__all__ = [
    "DiarcError",
    "Model",
    "ModelError",
    "__version__",
    "adjugate_coefficients",
    "coriolis_matrix",
    "determinant_coefficients",
    "forward_dynamics",
    "gravity_torque",
    "inverse_dynamics",
    "mass_matrix",
    "nonlinear_effects",
    "payload_split",
]
