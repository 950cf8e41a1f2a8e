//! Test support: the estimator's signals on a random serial chain of `N` joints
//! ([`crate::plant::random_plant::random_arm`]), from the arm's payload split (2) along a smooth
//! motion.

use nalgebra::{SMatrix, SVector};

use super::regression::{RegressionInputs, Regressor};
use crate::arm::random_chain::SplitMix;
use crate::arm::{ArmModel, payload_split};
use crate::plant::random_plant::uniform;
use crate::sizes::{Joints, ParamSize};

/// A true `theta = [mL, Tn_1..Tn_N]` strictly inside the default box (`mL` in `[1, 45]` kg,
/// each `Tn_i` in `[-50, 50]` N m).
pub(crate) fn random_theta<const P: usize>(rng: &mut SplitMix) -> SVector<f64, P> {
    SVector::from_fn(|i, _| {
        if i == 0 {
            rng.uniform(1.0, 45.0)
        } else {
            rng.uniform(-50.0, 50.0)
        }
    })
}

/// `q(t) = q0 + a sin(w t + p)` per joint (rad, rad, rad/s, rad).
pub(crate) struct Motion<const N: usize> {
    q0: SVector<f64, N>,
    a: SVector<f64, N>,
    w: SVector<f64, N>,
    p: SVector<f64, N>,
}

impl<const N: usize> Motion<N> {
    /// Random centres in `[-1, 1]` rad, amplitudes in `[0.2, 0.6]` rad, frequencies in
    /// `[0.7, 3]` rad/s and phases in `[0, 6]` rad.
    pub(crate) fn random(rng: &mut SplitMix) -> Self {
        Self {
            q0: uniform(rng, -1.0, 1.0),
            a: uniform(rng, 0.2, 0.6),
            w: uniform(rng, 0.7, 3.0),
            p: uniform(rng, 0.0, 6.0),
        }
    }

    /// `(q, q', q'')` at `t` (s), in closed form.
    pub(crate) fn at(&self, t: f64) -> [SVector<f64, N>; 3] {
        let arg = self.w * t + self.p;
        let (s, c) = (arg.map(f64::sin), arg.map(f64::cos));
        let aw = self.a.component_mul(&self.w);
        [
            self.q0 + self.a.component_mul(&s),
            aw.component_mul(&c),
            -aw.component_mul(&self.w).component_mul(&s),
        ]
    }
}

/// The exact (unfiltered) regressor of (34) at `(q, q', q'')`: `y = Psi^T theta` with
/// `Psi^T = [-(ML q'' + CL q' + GL), I_N]` and `y = Mc q'' + Cc q' + Gc - J^T PL`.
pub(crate) fn exact_regressor<const N: usize, const P: usize>(
    arm: &ArmModel<N>,
    [q, q_dot, q_ddot]: &[SVector<f64, N>; 3],
) -> Regressor<N, P>
where
    Joints<N>: ParamSize<P>,
{
    let s = payload_split(arm, q, q_dot);
    let row0 = -(s.ml * q_ddot + s.cl * q_dot + s.gl);
    Regressor::<N, P>::from_fn(|r, c| match r {
        0 => row0[c],
        _ if r == c + 1 => 1.0,
        _ => 0.0,
    })
}

/// The regression inputs of the arm at `(q, q', q'')` under `theta`, with the joint torque
/// `J^T PL = M q'' + C q' + B q' + G - Tn` of the design model (34) and `M' = C + C^T`.
pub(crate) fn design_inputs<const N: usize, const P: usize>(
    arm: &ArmModel<N>,
    [q, q_dot, q_ddot]: &[SVector<f64, N>; 3],
    theta: &SVector<f64, P>,
    b: &SMatrix<f64, N, N>,
) -> RegressionInputs<N>
where
    Joints<N>: ParamSize<P>,
{
    let s = payload_split(arm, q, q_dot);
    let m_l = theta[0];
    let tn = SVector::<f64, N>::from_fn(|i, _| theta[i + 1]);
    let (cc_qdot, cl_qdot) = (s.cc * q_dot, s.cl * q_dot);
    let joint_torque =
        s.mass_matrix(m_l) * q_ddot + cc_qdot + cl_qdot * m_l + b * q_dot + s.gravity(m_l) - tn;
    RegressionInputs {
        mc: s.mc,
        ml: s.ml,
        mc_dot: s.cc + s.cc.transpose(),
        ml_dot: s.cl + s.cl.transpose(),
        cc_qdot,
        cl_qdot,
        gc: s.gc,
        gl: s.gl,
        joint_torque,
        // No rod friction rows here: the moment arms are not used.
        moment_arm: SVector::zeros(),
        q_dot: *q_dot,
        reference_q_dot: *q_dot,
    }
}
