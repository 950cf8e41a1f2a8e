"""Argument conversion at the Python boundary: what joint-vector arguments accept, what the
results look like, and the errors for wrong shapes and types."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import diarc

Q = np.array([0.1, 0.3, -1.5])
Q_DOT = np.array([0.5, -0.2, 0.8])
TAU = np.array([10.0, 400.0, 150.0])

# (function, arguments after the model); every argument is a joint vector.
CALLS = {
    "mass_matrix": (diarc.mass_matrix, ("q",)),
    "coriolis_matrix": (diarc.coriolis_matrix, ("q", "q_dot")),
    "gravity_torque": (diarc.gravity_torque, ("q",)),
    "nonlinear_effects": (diarc.nonlinear_effects, ("q", "q_dot")),
    "forward_dynamics": (diarc.forward_dynamics, ("q", "q_dot", "tau")),
    "inverse_dynamics": (diarc.inverse_dynamics, ("q", "q_dot", "q_ddot")),
    "payload_split": (diarc.payload_split, ("q", "q_dot")),
    "determinant_coefficients": (diarc.determinant_coefficients, ("q",)),
    "adjugate_coefficients": (diarc.adjugate_coefficients, ("q",)),
}
VALUES = {"q": Q, "q_dot": Q_DOT, "tau": TAU, "q_ddot": Q_DOT}


def call(name, model, **overrides):
    fn, params = CALLS[name]
    return fn(model, *(overrides.get(p, VALUES[p]) for p in params))


def as_arrays(result):
    return list(result.values()) if isinstance(result, dict) else [result]


@pytest.mark.parametrize(
    "convert",
    [
        pytest.param(list, id="list"),
        pytest.param(tuple, id="tuple"),
        pytest.param(lambda a: [float(x) for x in a], id="list-of-floats"),
        pytest.param(lambda a: np.asarray(a, dtype=np.float32), id="float32"),
        pytest.param(lambda a: np.repeat(a, 2)[::2], id="strided-view"),
        pytest.param(lambda a: np.asarray(a).reshape(3, 1)[:, 0], id="column-slice"),
        pytest.param(lambda a: np.asarray(a, dtype=">f8"), id="big-endian"),
    ],
)
@pytest.mark.parametrize("name", sorted(CALLS))
def test_array_likes_give_the_same_result_as_float64_arrays(model, name, convert):
    # Integer-valued inputs so that float32 and the other conversions are exact.
    ints = {k: np.round(v * 4.0) / 4.0 for k, v in VALUES.items()}
    expected = call(name, model, **ints)
    got = call(name, model, **{k: convert(v) for k, v in ints.items()})
    for e, g in zip(as_arrays(expected), as_arrays(got)):
        np.testing.assert_array_equal(g, e)


@pytest.mark.parametrize("dtype", [np.int64, np.int32, np.uint8, np.bool_])
def test_integer_arrays_are_accepted(model, dtype):
    q = np.array([0, 1, 1], dtype=dtype)
    np.testing.assert_array_equal(
        diarc.mass_matrix(model, q), diarc.mass_matrix(model, [0.0, 1.0, 1.0])
    )


def test_numpy_scalars_in_lists_are_accepted(model):
    items = [np.float64(0.0), np.int64(1), np.float32(-1.0)]
    np.testing.assert_array_equal(
        diarc.gravity_torque(model, items), diarc.gravity_torque(model, [0.0, 1.0, -1.0])
    )


def test_python_ints_are_accepted(model):
    np.testing.assert_array_equal(
        diarc.gravity_torque(model, [0, 1, -1], payload_mass=20),
        diarc.gravity_torque(model, [0.0, 1.0, -1.0], payload_mass=20.0),
    )


@pytest.mark.parametrize("name", sorted(CALLS))
def test_results_are_fresh_c_contiguous_float64_arrays(model, name):
    shapes = {
        "mass_matrix": [(3, 3)],
        "coriolis_matrix": [(3, 3)],
        "gravity_torque": [(3,)],
        "nonlinear_effects": [(3,)],
        "forward_dynamics": [(3,)],
        "inverse_dynamics": [(3,)],
        "payload_split": [(3, 3)] * 4 + [(3,)] * 2,
        "determinant_coefficients": [(4,)],
        "adjugate_coefficients": [(3, 3, 3)],
    }[name]
    first = as_arrays(call(name, model))
    assert [a.shape for a in first] == shapes
    for a in first:
        assert a.dtype == np.float64
        assert a.flags.c_contiguous and a.flags.writeable and a.flags.owndata
        assert np.all(np.isfinite(a))
    for a, b in zip(first, as_arrays(call(name, model))):
        assert not np.shares_memory(a, b)


def test_payload_split_has_the_documented_keys(model):
    assert list(diarc.payload_split(model, Q, Q_DOT)) == ["mc", "ml", "cc", "cl", "gc", "gl"]


def test_matrices_are_row_major(model):
    m = diarc.coriolis_matrix(model, Q, Q_DOT)
    assert not np.allclose(m, m.T)  # C is not symmetric, so a transposed copy would show
    split = diarc.payload_split(model, Q, Q_DOT)
    np.testing.assert_allclose(m, split["cc"], rtol=0, atol=0)
    # C q' + G = nonlinear effects fixes the orientation of C.
    np.testing.assert_allclose(
        m @ Q_DOT + diarc.gravity_torque(model, Q),
        diarc.nonlinear_effects(model, Q, Q_DOT),
        rtol=1e-12,
        atol=1e-9,
    )


@pytest.mark.parametrize(
    ("bad", "shape"),
    [
        (np.zeros(4), "(4,)"),
        ([1.0, 2.0], "(2,)"),
        ([[1.0, 2.0, 3.0]], "(1, 3)"),
        (np.zeros((3, 1)), "(3, 1)"),
        (np.zeros((3, 3)), "(3, 3)"),
        (1.0, "()"),
        ([], "(0,)"),
        ([np.array([1.0]), np.array([2.0]), np.array([3.0])], "(3, 1)"),
    ],
)
@pytest.mark.parametrize("name", sorted(CALLS))
def test_wrong_shapes_raise_value_error_naming_the_argument(model, name, bad, shape):
    for param in CALLS[name][1]:
        with pytest.raises(ValueError) as info:
            call(name, model, **{param: bad})
        assert str(info.value) == f"{param} must have shape (3,), got {shape}"
        assert not isinstance(info.value, diarc.DiarcError)


@pytest.mark.parametrize(
    "bad",
    [
        None,
        "abc",
        object(),
        {"a": 1},
        [1.0, "x", 3.0],
        [1.0, None, 3.0],  # NumPy would read None as NaN
        np.array([1j, 2.0, 3.0]),  # a float cast would drop the imaginary part
        [1.0, [2.0, 3.0], 4.0],  # ragged
    ],
)
def test_unconvertible_arguments_raise_type_error_naming_the_argument(model, bad):
    with pytest.raises(TypeError, match="^q_dot must be an array-like of 3 numbers"):
        diarc.coriolis_matrix(model, Q, bad)


def test_keyword_arguments_and_defaults(model):
    np.testing.assert_array_equal(
        diarc.forward_dynamics(model, q=Q, q_dot=Q_DOT, tau=TAU, payload_mass=0.0),
        diarc.forward_dynamics(model, Q, Q_DOT, TAU),
    )
    with pytest.raises(TypeError):
        diarc.mass_matrix(model, Q, payload_mass="heavy")
    with pytest.raises(TypeError):
        diarc.mass_matrix("not a model", Q)


def test_inputs_are_not_modified(model):
    q = Q.copy()
    diarc.forward_dynamics(model, q, q, q, payload_mass=5.0)
    np.testing.assert_array_equal(q, Q)


@settings(max_examples=200, deadline=None)
@given(
    q=st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
    q_dot=st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3),
    tau=st.lists(st.floats(-2000.0, 2000.0), min_size=3, max_size=3),
    payload_mass=st.floats(0.0, 100.0),
)
def test_forward_dynamics_inverts_inverse_dynamics(model, q, q_dot, tau, payload_mass):
    q_ddot = diarc.forward_dynamics(model, q, q_dot, tau, payload_mass)
    back = diarc.inverse_dynamics(model, q, q_dot, q_ddot, payload_mass)
    np.testing.assert_allclose(back, tau, rtol=1e-9, atol=1e-9 * (1.0 + np.linalg.norm(tau)))
