"""diarc: integrated direct/indirect adaptive robust control (DIARC) of hydraulic arms.

Mohanty & Yao, "Integrated direct/indirect adaptive robust control of multi-DOF hydraulic
robotic arms" (IMECE2007-41891). The numerics live in Rust (``diarc._diarc``); this package
re-exports them and adds the pure-Python :class:`Result`.

Runs (the GIL is released for the whole run)::

    import diarc
    result = diarc.run("paper-constant", duration=2.0)            # built-in name, path or dict
    result = diarc.run(overrides={"controller.kind": "pid"}, duration=2.0)
    result.z1              # (T, N) tracking error [rad]: N = 3 joints here
    exc = diarc.run("excavator-constant", duration=1.0)           # any arm: (T, 4) arrays
    result.summary         # the CLI's summary metrics
    result.write_mcap("run.mcap")                                  # the CLI's MCAP log
    df = diarc.sweep("study.toml", jobs=2)      # a sweep file to a DataFrame (or client=Dask)
    result = diarc.read_mcap("run.mcap")                           # back (also CLI logs)

Overrides: keyword arguments name top-level keys, ``__`` standing for a dot
(``controller__kind="pid"``); ``overrides={"dotted.path": value}`` takes dotted paths. Both
apply after the scenario is read, like the CLI's ``--set``.

The controller on its own, for hardware in the loop or another simulator::

    ctrl = diarc.Controller("paper-constant", kind="diarc")
    out = ctrl.step(q, q_dot, p_cap, p_rod, t)                     # out.command: (3,) [V]

Arm dynamics, model first (Pinocchio style), SI units, joint order (swing, boom, stick)::

    model = diarc.Model.default()
    M = diarc.mass_matrix(model, [0.0, 0.3, -1.5], payload_mass=20.0)   # (3, 3) [kg m^2]

Errors: every diarc error derives from :class:`DiarcError`: :class:`ModelError` (an invalid
model), :class:`ScenarioError` (an unusable scenario; both also ``ValueError``) and
:class:`SimulationError` (a run that diverged, from :meth:`Result.raise_for_outcome`),
:class:`ClusterError` (a Dask scheduler that :func:`sweep` cannot reach or loses). Bad
argument shapes raise ``ValueError``, bad argument types ``TypeError``.
"""

from diarc._diarc import (
    CONTROLLER_KINDS,
    SIGNALS,
    ControlStep,
    Controller,
    DiarcError,
    Model,
    ModelError,
    Plant,
    ScenarioError,
    SimulationError,
    __version__,
    adjugate_coefficients,
    coriolis_matrix,
    cylinder_kinematics,
    default_scenario,
    determinant_coefficients,
    forward_dynamics,
    gravity_torque,
    inverse_dynamics,
    load_scenario,
    mass_matrix,
    nonlinear_effects,
    payload_split,
    plant_derivative,
    read_mcap,
    run,
    scenarios,
)
from diarc._result import Result
from diarc._sweep import ClusterError, plot_sweep, sweep

__all__ = [
    "CONTROLLER_KINDS",
    "SIGNALS",
    "ClusterError",
    "ControlStep",
    "Controller",
    "DiarcError",
    "Model",
    "ModelError",
    "Plant",
    "Result",
    "ScenarioError",
    "SimulationError",
    "__version__",
    "adjugate_coefficients",
    "coriolis_matrix",
    "cylinder_kinematics",
    "default_scenario",
    "determinant_coefficients",
    "forward_dynamics",
    "gravity_torque",
    "inverse_dynamics",
    "load_scenario",
    "mass_matrix",
    "nonlinear_effects",
    "payload_split",
    "plot_sweep",
    "plant_derivative",
    "read_mcap",
    "run",
    "scenarios",
    "sweep",
]
