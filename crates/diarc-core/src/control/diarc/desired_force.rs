//! Step 1 of the backstepping design, (13)-(18): the desired load force `PLd`, written once over
//! a generic scalar so its total time derivative comes exactly from one dual-number pass.
//!
//! `z1 = q - qd`, `qr' = qd' - k1 z1`, `z2 = q' - qr'`, `qr'' = qd'' - k1 (q' - qd')`;
//! `J^T PLd = M^ qr'' + C^ qr' + G^ - theta2^ - dc - K2 z2 - Ks2 z2` with `M^ = Mc + ML theta1^`
//! (15) and `J = dxL/dq` diagonal, so `PLd_i = (...)_i / J_i`; for an arm of `N` joints
//! (`theta` of `P = N + 1` entries). With rod friction in the model the estimated friction
//! force is added at the rod, `PLd_i += F^_i(xL'_i)` ([`crate::control::friction`]).

use nalgebra::{SMatrix, SVector};

use super::gains::DiarcGains;
use num_dual::Dual64;

#[cfg(test)]
use crate::arm::payload_split;
use crate::arm::{ArmKinematics, ArmModel, PayloadSplit, coriolis_product};
#[cfg(test)]
use crate::hydraulics::{CylinderGeometry, moment_arms};
use crate::scalar::Scalar;

/// The arguments `PLd` depends on (each may carry a derivative part).
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepOneInputs<T: Scalar, const N: usize = 3, const P: usize = 4> {
    /// Joint angles (rad).
    pub q: SVector<T, N>,
    /// Joint rates (rad/s).
    pub q_dot: SVector<T, N>,
    /// Parameter estimate `[mL (kg), Tn (N m)]`.
    pub theta: SVector<T, P>,
    /// Fast compensation torque (N m).
    pub dc: SVector<T, N>,
    /// The estimated rod friction force `F^(xL')` (N) at the measured rod velocity, added to
    /// `PLd` ([`crate::control::friction`]); `None` without friction in the model.
    pub rod_friction: Option<SVector<T, N>>,
    /// `qd`, `qd'`, `qd''` (rad, rad/s, rad/s^2).
    pub qd: SVector<T, N>,
    pub qd_dot: SVector<T, N>,
    pub qd_ddot: SVector<T, N>,
}

/// What step 1 computes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepOne<T: Scalar, const N: usize = 3> {
    pub z1: SVector<T, N>,
    pub z2: SVector<T, N>,
    /// `PLd` (N).
    pub pld: SVector<T, N>,
    /// Its robust part `PLds = -Ks2 z2 / J` (N).
    pub pld_robust: SVector<T, N>,
}

/// Smallest moment arm magnitude the inversion divides by (m/rad): far below the default
/// arm's 0.115 m, it only keeps a wild measurement from dividing by zero.
const MIN_MOMENT_ARM: f64 = 1e-3;

/// The moment arms `J` (m/rad) at `q`, kept at least [`MIN_MOMENT_ARM`] in magnitude.
#[cfg(test)]
pub(crate) fn guarded_moment_arms<T: Scalar, const N: usize>(
    geometry: &[CylinderGeometry; N],
    q: &SVector<T, N>,
) -> SVector<T, N> {
    guard_moment_arms(moment_arms(geometry, q))
}

/// Moment arms `j` (m/rad) kept at least [`MIN_MOMENT_ARM`] in magnitude.
#[inline(always)]
pub(crate) fn guard_moment_arms<T: Scalar, const N: usize>(j: SVector<T, N>) -> SVector<T, N> {
    j.map(|v| {
        let floor = T::c(MIN_MOMENT_ARM);
        if v.abs() < floor {
            if v < T::zero() { -floor } else { floor }
        } else {
            v
        }
    })
}

/// `Pv = dPLd/dq'` (N s/rad), closed form: `q'` enters (14) through `z2 = q' - qr'`,
/// `qr'' = qd'' - k1 (q' - qd')` and `C(q, q') qr'`, so
/// `J Pv = -M^ diag(k1) + C(q, qr') - diag(K2 + Ks2)`, using `C(q, a) b = C(q, b) a`
/// (`C` is built from the Christoffel symbols, symmetric in their two velocity indices).
/// `m_hat = M^` (kg m^2) and `c_qr = C^(q, qr')` (kg m^2/s) at `theta1^`, `j` the guarded moment
/// arms ([`guard_moment_arms`], m/rad).
pub(crate) fn pld_velocity_jacobian<const N: usize>(
    gains: &DiarcGains<N>,
    m_hat: &SMatrix<f64, N, N>,
    c_qr: &SMatrix<f64, N, N>,
    j: &SVector<f64, N>,
) -> SMatrix<f64, N, N> {
    let mut jpv = c_qr - m_hat * SMatrix::from_diagonal(&SVector::<f64, N>::from(gains.k1));
    for i in 0..N {
        jpv[(i, i)] -= gains.k2[i] + gains.ks2[i];
    }
    SMatrix::from_fn(|r, c| jpv[(r, c)] / j[r])
}

/// Evaluate step 1, (13)-(15) with the robust term of (18), the model at `(q, q')` included
/// in the pass (the reference the controller's [`step_one_split_seed`] is tested against).
#[cfg(test)]
pub(crate) fn step_one<T: Scalar, const N: usize, const P: usize>(
    arm: &ArmModel<N>,
    geometry: &[CylinderGeometry; N],
    gains: &DiarcGains<N>,
    x: &StepOneInputs<T, N, P>,
) -> StepOne<T, N> {
    let split = payload_split(arm, &x.q, &x.q_dot);
    let j = guarded_moment_arms(geometry, &x.q);
    step_one_with_split(gains, x, &split, &j, |qr_dot| {
        (split.cc * qr_dot, split.cl * qr_dot)
    })
}

/// Step 1 in one dual pass from the controller's model: `split` with the rates of `Mc`, `ML`,
/// `Gc`, `GL` along `q'` as derivative parts, and `C(q, q') qr'` with its whole rate (along `q'`,
/// `q''^` and `qr''`) from one O(n) [`coriolis_product`] over the dual kinematics `kin_rate`
/// (the real kinematics at `q` with their rates along `q'`) at `a = q' + q''^ eps`, so `C`'s
/// own derivative parts are not used. `x.q` must carry `q'` as its derivative part, as
/// `kin_rate` does, and `moment_arm` (m/rad) is [`guard_moment_arms`] of `J(q)` with its rate
/// along `q'`. Exactly [`step_one`]'s result along the same seeds (property-tested).
pub(crate) fn step_one_split_seed<const N: usize, const P: usize>(
    arm: &ArmModel<N>,
    gains: &DiarcGains<N>,
    x: &StepOneInputs<Dual64, N, P>,
    split: &PayloadSplit<Dual64, N>,
    kin_rate: &ArmKinematics<Dual64, N>,
    moment_arm: &SVector<Dual64, N>,
) -> StepOne<Dual64, N> {
    step_one_with_split(gains, x, split, moment_arm, |qr_dot| {
        coriolis_product(arm, kin_rate, &x.q_dot, qr_dot)
    })
}

/// Step 1 from the model `split` at `(q, q')` (its `M` and `G`), the guarded moment arms `j`
/// (m/rad) and `coriolis`, which maps `qr'` (rad/s) to `(Cc(q, q') qr', CL(q, q') qr')`
/// (N m, N m/kg).
#[inline(always)]
fn step_one_with_split<T: Scalar, const N: usize, const P: usize>(
    gains: &DiarcGains<N>,
    x: &StepOneInputs<T, N, P>,
    split: &PayloadSplit<T, N>,
    j: &SVector<T, N>,
    coriolis: impl Fn(&SVector<T, N>) -> (SVector<T, N>, SVector<T, N>),
) -> StepOne<T, N> {
    let k1 = SVector::from(gains.k1).map(T::c);
    let z1 = x.q - x.qd;
    let qr_dot = x.qd_dot - k1.component_mul(&z1);
    let qr_ddot = x.qd_ddot - k1.component_mul(&(x.q_dot - x.qd_dot));
    let z2 = x.q_dot - qr_dot;
    let m = split.mass_matrix(x.theta[0]);
    let (cc_qr, cl_qr) = coriolis(&qr_dot);
    let g = split.gravity(x.theta[0]);
    let tn = SVector::<T, N>::from_fn(|i, _| x.theta[1 + i]);
    let k2 = SVector::from(gains.k2).map(T::c);
    let ks2 = SVector::from(gains.ks2).map(T::c);
    let model_torque =
        m * qr_ddot + cc_qr + cl_qr * x.theta[0] + g - tn - x.dc - k2.component_mul(&z2);
    let robust_torque = -ks2.component_mul(&z2);
    let pld_robust = robust_torque.component_div(j);
    let mut pld = (model_torque + robust_torque).component_div(j);
    if let Some(friction) = x.rod_friction {
        pld += friction;
    }
    StepOne {
        z1,
        z2,
        pld,
        pld_robust,
    }
}

/// The real parts of a model split evaluated in dual numbers.
#[inline(always)]
pub(crate) fn real_split<const N: usize>(d: &PayloadSplit<Dual64, N>) -> PayloadSplit<f64, N> {
    let re = |m: &SMatrix<Dual64, N, N>| m.map(|x| x.re);
    PayloadSplit {
        mc: re(&d.mc),
        ml: re(&d.ml),
        cc: re(&d.cc),
        cl: re(&d.cl),
        gc: d.gc.map(|x| x.re),
        gl: d.gl.map(|x| x.re),
    }
}
