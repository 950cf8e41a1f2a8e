//! The rod friction rows of the filtered regression (35)-(36), and the stick band that leaves
//! a slow joint's equation out of the estimator's update.
//!
//! Rows: `-Hf[J_i xL'_i]` (viscous `b_i`) and `-Hf[J_i tanh(xL'_i / v_s)]` (Coulomb `Fc_i`) in
//! column `i`, with `xL'_i = J_i q'_i` (m/s), discretised as every other filter of the
//! regression (the same `exp(-dt/tau)` and hold).
//!
//! **Stick band.** Below a few smoothing velocities the rod is sticking or reversing: the
//! friction force there is whatever holds the rod (anything in `[-Fc, Fc]`, plus a breakaway
//! excess on a real cylinder), not the smooth `Fc tanh(xL'/v_s)` of the model, and the joint's
//! equation would teach the estimator that misfit (at rest as a wrong disturbance torque, in
//! the slow creep of a hold as a wrong Coulomb level). While `|xL'_i|` is below `stick_band`,
//! and for three filter time constants after (until the filtered signals no longer hold the
//! stick phase), column `i` of the instrument `Zeta` is zero: joint `i`'s equation neither
//! informs `Gamma` nor corrects `theta^`; the other joints' equations still do. The prediction
//! `Psi^T theta^` is unchanged. A band of 0 turns the gate off.

use nalgebra::{SMatrix, SVector};

use crate::sizes::friction_terms;

use crate::control::regression::RegressionInputs;

/// Time left on a gate (s) below which it counts as run down: far below any sample time.
const GATE_ROUND_OFF: f64 = 1e-9;

/// The filter states of the friction rows and the stick-band gate, for `N` joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FrictionRows<const N: usize> {
    /// Smoothing velocity `v_s` of the Coulomb term (m/s).
    smoothing_velocity: f64,
    /// Rod speed below which a joint's equation is gated out (m/s; 0: never).
    stick_band: f64,
    /// `Hf` states of the viscous and Coulomb rows (m^2/s, m).
    state: [SVector<f64, N>; 2],
    /// Their inputs at the previous sample.
    previous: [SVector<f64, N>; 2],
    /// Per joint, the time (s) its equation stays gated out.
    gated_for: [f64; N],
}

impl<const N: usize> FrictionRows<N> {
    /// Rows with zero filter states.
    pub fn new(smoothing_velocity: f64, stick_band: f64) -> Self {
        Self {
            smoothing_velocity,
            stick_band,
            state: [SVector::zeros(); 2],
            previous: [SVector::zeros(); 2],
            gated_for: [0.0; N],
        }
    }

    /// The same settings, the filters back at zero.
    pub fn restarted(&self) -> Self {
        Self::new(self.smoothing_velocity, self.stick_band)
    }

    /// Whether every state is finite.
    pub fn is_finite(&self) -> bool {
        let finite = |v: &SVector<f64, N>| v.iter().all(|x| x.is_finite());
        self.state.iter().all(finite) && self.previous.iter().all(finite)
    }

    /// The unfiltered rows `-J_i xL'_i` and `-J_i tanh(xL'_i / v_s)` (m^2/s, m).
    pub fn inputs(&self, inputs: &RegressionInputs<N>) -> [SVector<f64, N>; 2] {
        let j = &inputs.moment_arm;
        let v = j.component_mul(&inputs.q_dot);
        let vs = self.smoothing_velocity;
        [
            -j.component_mul(&v),
            -j.component_mul(&v.map(|x| (x / vs).tanh())),
        ]
    }

    /// One filter step `x = e x + b0 u_prev + b1 u` (the regression's coefficients).
    pub fn advance(&mut self, e: f64, (b0, b1): (f64, f64), u: &[SVector<f64, N>; 2]) {
        for k in 0..2 {
            self.state[k] = self.state[k] * e + self.previous[k] * b0 + u[k] * b1;
        }
    }

    /// Keep this sample's inputs `u` for the next step and update the gate from its rod
    /// speeds, `dt` (s) after the previous sample, for the filter time constant `tau` (s).
    pub fn take(
        &mut self,
        u: [SVector<f64, N>; 2],
        inputs: &RegressionInputs<N>,
        dt: f64,
        tau: f64,
    ) {
        self.previous = u;
        let step = if dt > 0.0 && dt.is_finite() { dt } else { 0.0 };
        for i in 0..N {
            let speed = (inputs.moment_arm[i] * inputs.q_dot[i]).abs();
            self.gated_for[i] = if speed < self.stick_band {
                3.0 * tau
            } else {
                (self.gated_for[i] - step).max(0.0)
            };
        }
    }

    /// Zero the instrument's columns of the joints in (or just out of) the stick band.
    pub fn gate<const P: usize>(&self, zeta: &mut SMatrix<f64, P, N>) {
        for i in 0..N {
            // Up to round-off of the time left (s) after the steps that ran it down.
            if self.gated_for[i] > GATE_ROUND_OFF {
                zeta.column_mut(i).fill(0.0);
            }
        }
    }

    /// Write the filtered rows into `psi` (rows `1 + N..`, as many terms as `P` holds).
    pub fn fill_rows<const P: usize>(&self, psi: &mut SMatrix<f64, P, N>) {
        for k in 0..friction_terms(N, P) {
            for i in 0..N {
                psi[(1 + (k + 1) * N + i, i)] = self.state[k][i];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at_rate(q_dot: [f64; 2]) -> RegressionInputs<2> {
        RegressionInputs {
            mc: SMatrix::identity(),
            ml: SMatrix::identity(),
            mc_dot: SMatrix::zeros(),
            ml_dot: SMatrix::zeros(),
            cc_qdot: SVector::zeros(),
            cl_qdot: SVector::zeros(),
            gc: SVector::zeros(),
            gl: SVector::zeros(),
            joint_torque: SVector::zeros(),
            moment_arm: SVector::from([0.1, -0.2]),
            q_dot: SVector::from(q_dot),
            reference_q_dot: SVector::zeros(),
        }
    }

    /// The rows' inputs are `-J xL'` and `-J tanh(xL'/v_s)` (closed form), and the gate holds
    /// a joint's instrument column at zero while its rod is slower than the band and for three
    /// filter time constants after, the other joint's untouched.
    #[test]
    fn the_stick_band_gates_a_slow_joint_for_three_time_constants() {
        let (dt, tau) = (1e-3, 0.01);
        let mut rows = FrictionRows::<2>::new(1e-3, 5e-3);
        let slow = at_rate([0.01, 0.5]); // rod speeds 1 mm/s and 100 mm/s
        let u = rows.inputs(&slow);
        assert!((u[0][0] + 0.1 * 0.1 * 0.01).abs() < 1e-15);
        assert!((u[1][1] - 0.2 * (-0.1f64 / 1e-3).tanh()).abs() < 1e-15);
        let zeta_after = |rows: &FrictionRows<2>| {
            let mut zeta = SMatrix::<f64, 7, 2>::repeat(1.0);
            rows.gate(&mut zeta);
            (zeta.column(0).sum(), zeta.column(1).sum())
        };
        rows.take(u, &slow, dt, tau);
        assert_eq!(zeta_after(&rows), (0.0, 7.0));
        // Joint 0 moves again: gated for 3 tau = 30 samples more, then back.
        let fast = at_rate([0.5, 0.5]);
        for k in 1..=31 {
            rows.take(rows.inputs(&fast), &fast, dt, tau);
            let (c0, _) = zeta_after(&rows);
            assert_eq!(c0 == 0.0, k < 30, "sample {k}");
        }
        // A band of 0 never gates.
        let mut off = FrictionRows::<2>::new(1e-3, 0.0);
        off.take(
            off.inputs(&at_rate([0.0, 0.0])),
            &at_rate([0.0, 0.0]),
            dt,
            tau,
        );
        assert_eq!(zeta_after(&off), (7.0, 7.0));
    }
}
