"""Shared fixtures: the diarc default model, its Pinocchio twin (the independent oracle),
seeded samples of the joint space, and the `diarc` CLI executable. Pinocchio is a required test dependency (installed by
scripts/python-env.sh): if it is missing the oracle tests fail, they never skip."""

from __future__ import annotations

import importlib
import json
import os
import subprocess
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

import diarc

#: The paper's payload (kg).
PAYLOAD_MASS = 20.0
#: Number of random configurations the oracle compares at.
N_SAMPLES = 200
#: Velocity range of the samples (rad/s): the URDF velocity limit.
MAX_SPEED = 2.0
#: Torque range of the samples (N m): a few times the arm's largest gravity torque.
MAX_TORQUE = 2000.0


@pytest.fixture(scope="session")
def pin() -> ModuleType:
    """The `pinocchio` module; a missing install is a failure, not a skip."""
    try:
        return importlib.import_module("pinocchio")
    except ImportError as e:  # pragma: no cover - environment problem
        pytest.fail(
            f"Pinocchio (PyPI package `pin`) is required by the oracle tests: {e}. "
            "Run scripts/python-env.sh.",
            pytrace=False,
        )


@pytest.fixture(scope="session")
def model() -> diarc.Model:
    return diarc.Model.default()


def urdf_with_payload(urdf: str, mass: float, frame: str = "stick_tip") -> str:
    """The URDF text with the payload as a point mass on the (massless) `frame` link."""
    empty = f'<link name="{frame}"/>'
    assert urdf.count(empty) == 1, f"expected one empty {empty} in the URDF"
    if mass == 0.0:
        return urdf
    point_mass = (
        f'<link name="{frame}"><inertial><origin xyz="0 0 0" rpy="0 0 0"/>'
        f'<mass value="{mass!r}"/>'
        '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>'
        "</inertial></link>"
    )
    return urdf.replace(empty, point_mass)


@dataclass
class PinArm:
    """A Pinocchio model of the default arm with a given payload, and its data."""

    model: object
    data: object
    payload_mass: float


@pytest.fixture(scope="session")
def pin_arm(pin: ModuleType):
    """`pin_arm(mass)`: the default arm in Pinocchio with a `mass` kg point payload."""
    cache: dict[float, PinArm] = {}

    def build(mass: float = PAYLOAD_MASS) -> PinArm:
        if mass not in cache:
            xml = urdf_with_payload(diarc.Model.default_urdf(), mass)
            pm = pin.buildModelFromXML(xml)  # fixed base
            cache[mass] = PinArm(pm, pm.createData(), mass)
        return cache[mass]

    return build


@dataclass
class Samples:
    """Seeded random states: q within the joint ranges, q_dot and tau uniform."""

    q: np.ndarray  # (N, 3) rad
    q_dot: np.ndarray  # (N, 3) rad/s
    q_ddot: np.ndarray  # (N, 3) rad/s^2
    tau: np.ndarray  # (N, 3) N m


@pytest.fixture(scope="session")
def samples(model: diarc.Model) -> Samples:
    rng = np.random.default_rng(20071107)
    n = N_SAMPLES
    return Samples(
        q=rng.uniform(model.lower_limits, model.upper_limits, size=(n, 3)),
        q_dot=rng.uniform(-MAX_SPEED, MAX_SPEED, size=(n, 3)),
        q_ddot=rng.uniform(-5.0, 5.0, size=(n, 3)),
        tau=rng.uniform(-MAX_TORQUE, MAX_TORQUE, size=(n, 3)),
    )


class ErrorLog:
    """Largest relative error seen per quantity, printed at the end of the run."""

    def __init__(self) -> None:
        self.worst: dict[str, float] = {}

    def record(self, name: str, ours: np.ndarray, theirs: np.ndarray, floor: float = 0.0) -> None:
        """Relative to the norm of `theirs`, or to `floor` (the quantity's natural size, in its
        units) where that is larger: round-off against an oracle value that should be zero."""
        scale = max(float(np.linalg.norm(theirs)), floor, np.finfo(float).tiny)
        err = float(np.linalg.norm(np.asarray(ours) - theirs)) / scale
        self.worst[name] = max(self.worst.get(name, 0.0), err)


ERRORS = ErrorLog()


@pytest.fixture(scope="session")
def error_log() -> ErrorLog:
    return ERRORS


def pytest_terminal_summary(terminalreporter, exitstatus, config) -> None:
    if ERRORS.worst:
        terminalreporter.section("diarc vs Pinocchio: max relative error (norm-wise)")
        for name, err in sorted(ERRORS.worst.items()):
            terminalreporter.write_line(f"{name:<34} {err:.2e}")


#: The repository root.
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def diarc_bin() -> Path:
    """Path of the `diarc` executable (built with cargo if `DIARC_BIN` is not set)."""
    if "DIARC_BIN" in os.environ:
        return Path(os.environ["DIARC_BIN"])
    out = subprocess.run(
        ["cargo", "build", "--locked", "--bin", "diarc", "--message-format=json-render-diagnostics"],
        cwd=ROOT, check=True, capture_output=True, text=True,
    ).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") and msg["target"]["name"] == "diarc":
            return Path(msg["executable"])
    raise RuntimeError("cargo did not report the diarc executable")
