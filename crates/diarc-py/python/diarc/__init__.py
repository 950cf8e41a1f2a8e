"""diarc: integrated direct/indirect adaptive robust control (DIARC) of a 3-DOF hydraulic arm.

Mohanty & Yao, "Integrated direct/indirect adaptive robust control of multi-DOF hydraulic
robotic arms" (IMECE2007-41891). The numerics live in Rust (``diarc._diarc``); this package
re-exports them.

Arm dynamics, model first (Pinocchio style), SI units, joint order (swing, boom, stick)::

    import diarc
    model = diarc.Model.default()
    M = diarc.mass_matrix(model, [0.0, 0.3, -1.5], payload_mass=20.0)   # (3, 3) [kg m^2]

Errors: every diarc error derives from :class:`DiarcError`; an invalid model raises
:class:`ModelError` (also a ``ValueError``). Bad argument shapes raise ``ValueError``, bad
argument types ``TypeError``.
"""

from diarc._diarc import (
    DiarcError,
    Model,
    ModelError,
    __version__,
    adjugate_coefficients,
    coriolis_matrix,
    determinant_coefficients,
    forward_dynamics,
    gravity_torque,
    inverse_dynamics,
    mass_matrix,
    nonlinear_effects,
    payload_split,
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
