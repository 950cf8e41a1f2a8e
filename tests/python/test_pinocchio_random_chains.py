"""diarc's arm dynamics against Pinocchio on random serial chains of 1 to 6 revolute joints:
random link masses, inertias (principal moments of a random box-like mass distribution, so the
triangle inequality holds, turned by a random rotation), joint origins with random offsets and
rpy, random unit axes, and fixed joints in between (some carrying mass, which both sides merge
into the moving link). The payload is a point mass on the fixed `tip` link for Pinocchio and the
payload frame for diarc. 200 seeded random states per chain: M, C, C q', G, forward and inverse
dynamics, to 1e-9 relative (the tolerance of test_pinocchio_oracle.py).
"""

from __future__ import annotations

import numpy as np
import pytest

import diarc
from conftest import N_SAMPLES

RTOL = 1e-9
PAYLOAD_MASS = 12.5  # kg


def xyz(v) -> str:
    return " ".join(repr(float(c)) for c in v)


def inertial(rng: np.random.Generator) -> str:
    mass = float(rng.uniform(0.5, 20.0))
    x, y, z = (float(c) for c in rng.uniform(0.05, 0.5, size=3))
    ixx, iyy, izz = (mass * (y * y + z * z) / 3, mass * (x * x + z * z) / 3, mass * (x * x + y * y) / 3)
    return (
        f'<inertial><origin xyz="{xyz(rng.uniform(-0.4, 0.4, 3))}" rpy="{xyz(rng.uniform(-3, 3, 3))}"/>'
        f'<mass value="{mass!r}"/><inertia ixx="{ixx!r}" ixy="0" ixz="0" iyy="{iyy!r}" iyz="0" '
        f'izz="{izz!r}"/></inertial>'
    )


def fixed_joint(rng, name: str, parent: str, child: str) -> str:
    return (
        f'<joint name="{name}" type="fixed"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{xyz(rng.uniform(-0.5, 0.5, 3))}" rpy="{xyz(rng.uniform(-3, 3, 3))}"/></joint>'
    )


def random_chain(n: int, rng: np.random.Generator, payload_mass: float) -> str:
    """URDF text of a random chain `j1..jn`; the `tip` link holds `payload_mass` kg if > 0."""
    parts = ['<robot name="random_chain"><link name="base"/>']
    parent = "base"
    for i in range(1, n + 1):
        if rng.uniform() < 0.5:
            mount = f"mount{i}"
            parts.append(fixed_joint(rng, f"fix{i}", parent, mount))
            mass = inertial(rng) if rng.uniform() < 0.5 else ""
            parts.append(f'<link name="{mount}">{mass}</link>')
            parent = mount
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        parts.append(
            f'<joint name="j{i}" type="revolute"><parent link="{parent}"/><child link="link{i}"/>'
            f'<origin xyz="{xyz(rng.uniform(-0.6, 0.6, 3))}" rpy="{xyz(rng.uniform(-3, 3, 3))}"/>'
            f'<axis xyz="{xyz(axis)}"/><limit lower="-3" upper="3" effort="1000" velocity="2"/>'
            f'</joint><link name="link{i}">{inertial(rng)}</link>'
        )
        parent = f"link{i}"
    parts.append(fixed_joint(rng, "tip_joint", parent, "tip"))
    if payload_mass > 0:
        parts.append(
            f'<link name="tip"><inertial><mass value="{payload_mass!r}"/>'
            '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>'
        )
    else:
        parts.append('<link name="tip"/>')
    return "".join(parts) + "</robot>"


def assert_close(ours, theirs, error_log, name: str, scale: float = 0.0) -> None:
    """Elementwise to RTOL, plus RTOL times `scale` (the quantity's natural size, in its units)
    or the norm of Pinocchio's result, whichever is larger, for entries that vanish (a single
    joint has no Coriolis term: both sides give round-off there)."""
    theirs = np.asarray(theirs, dtype=float)
    if np.any(theirs):  # a relative error of an exact zero says nothing
        error_log.record(name, ours, theirs, floor=scale)
    atol = RTOL * max(float(np.linalg.norm(theirs)), scale, 1e-300)
    np.testing.assert_allclose(ours, theirs, rtol=RTOL, atol=atol, err_msg=name)


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5, 6])
@pytest.mark.parametrize("seed", [11, 29])
def test_random_chain_matches_pinocchio(pin, error_log, n: int, seed: int) -> None:
    rng = np.random.default_rng([n, seed])
    state = rng.bit_generator.state
    ours_xml = random_chain(n, rng, 0.0)
    rng.bit_generator.state = state
    theirs_xml = random_chain(n, rng, PAYLOAD_MASS)
    model = diarc.Model.from_urdf(ours_xml, payload_frame="tip")
    assert model.joint_count == n
    assert model.joint_names == tuple(f"j{i}" for i in range(1, n + 1))
    compare_with_pinocchio(pin, error_log, model, theirs_xml, rng, PAYLOAD_MASS)


def test_excavator_matches_pinocchio(pin, error_log) -> None:
    """The built-in 4-joint excavator, with its 360 kg payload as a point mass on `bucket_load`
    for Pinocchio."""
    model = diarc.Model.excavator()
    assert model.joint_count == 4
    assert model.joint_names == ("swing", "boom", "stick", "bucket")
    xml = diarc.Model.excavator_urdf()
    point_mass = (
        '<link name="bucket_load"><inertial><mass value="360.0"/>'
        '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>'
    )
    assert xml.count('<link name="bucket_load"/>') == 1
    theirs_xml = xml.replace('<link name="bucket_load"/>', point_mass)
    compare_with_pinocchio(pin, error_log, model, theirs_xml, np.random.default_rng(4), 360.0)


def compare_with_pinocchio(pin, error_log, model, theirs_xml: str, rng, payload_mass: float) -> None:
    """M, C, C q', G, aba and rnea at N_SAMPLES random states, against Pinocchio on
    `theirs_xml` (the same chain with the payload as a URDF point mass)."""
    n = model.joint_count
    pm = pin.buildModelFromXML(theirs_xml)
    data = pm.createData()
    assert pm.nq == n and tuple(pm.names)[1:] == model.joint_names
    for _ in range(N_SAMPLES):
        q = rng.uniform(-3.0, 3.0, n)
        v = rng.uniform(-2.0, 2.0, n)
        a = rng.uniform(-5.0, 5.0, n)
        tau = rng.uniform(-500.0, 500.0, n)
        m = pin.crba(pm, data, q).copy()
        m = np.triu(m) + np.triu(m, 1).T
        assert_close(diarc.mass_matrix(model, q, payload_mass), m, error_log, f"M (crba), N={n}")
        # Natural sizes: |M| |q'| (kg m^2/s) for C, |M| |q'|^2 (N m) for C q'.
        m_size, v_size = float(np.linalg.norm(m)), float(np.linalg.norm(v))
        c = pin.computeCoriolisMatrix(pm, data, q, v).copy()
        ours_c = diarc.coriolis_matrix(model, q, v, payload_mass)
        c_name = f"C (computeCoriolisMatrix), N={n}"
        assert_close(ours_c, c, error_log, c_name, m_size * v_size)
        assert_close(ours_c @ v, c @ v, error_log, f"C q_dot, N={n}", m_size * v_size**2)
        g = pin.computeGeneralizedGravity(pm, data, q).copy()
        assert_close(diarc.gravity_torque(model, q, payload_mass), g, error_log, f"G, N={n}")
        qdd = pin.aba(pm, data, q, v, tau).copy()
        ours_qdd = diarc.forward_dynamics(model, q, v, tau, payload_mass)
        assert_close(ours_qdd, qdd, error_log, f"q_ddot (aba), N={n}")
        t = pin.rnea(pm, data, q, v, a).copy()
        ours_t = diarc.inverse_dynamics(model, q, v, a, payload_mass)
        assert_close(ours_t, t, error_log, f"tau (rnea), N={n}")


@pytest.mark.parametrize("n", [1, 2, 4, 5, 6])
def test_wrong_shapes_name_the_expected_shape(n: int) -> None:
    model = diarc.Model.from_urdf(random_chain(n, np.random.default_rng(n), 0.0), payload_frame="tip")
    wrong = np.zeros(n + 1)
    with pytest.raises(ValueError, match=rf"q must have shape \({n},\), got \({n + 1},\)"):
        diarc.mass_matrix(model, wrong)
    with pytest.raises(ValueError, match=rf"q_dot must have shape \({n},\)"):
        diarc.coriolis_matrix(model, np.zeros(n), wrong)


def test_seven_joints_are_refused_naming_the_count() -> None:
    xml = random_chain(7, np.random.default_rng(7), 0.0)
    with pytest.raises(diarc.ModelError, match=r"= 7.*1\.\.=6"):
        diarc.Model.from_urdf(xml, payload_frame="tip")
