"""Rod friction in the controller's design model from Python: `diarc.run("robust-friction")`
(the plant's 2000 N s/m and 200 N on every rod) returns the friction estimates per cylinder as
(T, N) arrays and in the summary, which the arrays' last row equals; a `Controller` built on
that scenario steps with the same law as the run, bit for bit; and the arrays are zeros with
the friction model off."""

from __future__ import annotations

import numpy as np
import pytest

import diarc

#: Simulated time (s): the whole scenario (the Coulomb levels settle over its pulses).
DURATION = 10.0


@pytest.fixture(scope="module")
def friction_run() -> diarc.Result:
    return diarc.run("robust-friction", duration=DURATION)


def test_friction_estimates_are_arrays_per_cylinder_and_in_the_summary(friction_run):
    r = friction_run
    samples = len(r.t)
    assert r.viscous_hat.shape == (samples, 3) and r.coulomb_hat.shape == (samples, 3)
    f = r.summary["friction"]
    assert f["model"] == "viscous_coulomb"
    assert np.array_equal(r.viscous_hat[-1], f["viscous_hat"])
    assert np.array_equal(r.coulomb_hat[-1], f["coulomb_hat"])
    assert f["viscous_true"] == 2000.0 and f["coulomb_true"] == 200.0
    # Started at 0 (the default initial estimate), the estimates end within 10 % of the truth.
    assert np.all(r.viscous_hat[0] == 0.0)
    assert np.all(np.abs(r.viscous_hat[-1] - 2000.0) < 0.1 * 2000.0), r.viscous_hat[-1]
    assert np.all(np.abs(r.coulomb_hat[-1] - 200.0) < 0.1 * 200.0), r.coulomb_hat[-1]
    expected = (np.array(f["viscous_hat"]) - 2000.0) / 2000.0
    assert np.allclose(f["viscous_error_relative"], expected, rtol=0, atol=1e-15)


def test_a_controller_on_the_scenario_steps_as_the_run(friction_run):
    """The run's first 50 ms again, from a `Controller` and `Plant` of the same scenario."""
    plant = diarc.Plant("robust-friction")
    ctrl = diarc.Controller("robust-friction")
    step = friction_run.summary["plant_step"]
    h, m = step["step"], step["substeps"]
    torque = np.array(diarc.default_scenario()["disturbance"]["torque"])
    x = plant.initial_state
    for k in range(51):
        out = ctrl.step(x[0:3], x[3:6], x[6:9], x[9:12], k * ctrl.sample_time)
        assert out.viscous_hat.shape == (3,)
        assert np.array_equal(out.viscous_hat, friction_run.viscous_hat[k]), k
        assert np.array_equal(out.coulomb_hat, friction_run.coulomb_hat[k]), k
        for _ in range(m):
            k1 = plant.derivative(x, out.command, torque)
            k2 = plant.derivative(x + k1 * (0.5 * h), out.command, torque)
            k3 = plant.derivative(x + k2 * (0.5 * h), out.command, torque)
            k4 = plant.derivative(x + k3 * h, out.command, torque)
            x = x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)


def test_without_the_friction_model_the_arrays_are_zero():
    r = diarc.run("robust-friction", duration=0.1, controller__friction__model="none")
    assert not r.viscous_hat.any() and not r.coulomb_hat.any()
    assert "friction" not in r.summary
