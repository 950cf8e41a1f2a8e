//! Step 2 of the backstepping design, (19)-(33): the desired load flow `QLd` and its inversion
//! through the valve flow map to the valve command.
//!
//! `QLda = (A1^2/V1 + A2^2/V2) J q' + [ -J z2 + (I PLd')c - 1/2 I^' z3 - Ic K3 z3 ] / (I^ be)` (29),
//! `QLds = -ks3 z3 / be` (so `I^ be QLds = -ks3 I^ z3` meets (32)(ii)),
//! `u_i = QLd_i / (A1 kq1 g3/V1 + A2 kq2 g4/V2)` with `sign(u) = sign(QLd)` (33), saturated;
//! joint by joint for an arm of `N` joints.

use nalgebra::SVector;

use super::gains::DiarcGains;
use crate::hydraulics::{HydraulicParams, chamber_volumes, load_flow_gain};

/// Inputs of step 2 (all f64: the derivatives are already in `ipld_dot_calc`).
pub(crate) struct StepTwoInputs<const N: usize = 3> {
    pub q_dot: SVector<f64, N>,
    pub p_cap: SVector<f64, N>,
    pub p_rod: SVector<f64, N>,
    /// Extensions `xL` (m).
    pub extension: SVector<f64, N>,
    /// Moment arms `J` (m/rad).
    pub moment_arm: SVector<f64, N>,
    pub z2: SVector<f64, N>,
    pub z3: SVector<f64, N>,
    /// `(I PLd')c` of (27) (N times the determinant's units, kg^N m^2N, per second).
    pub ipld_dot_calc: SVector<f64, N>,
    /// `I^ = |M^|` and its rate `I^'` at fixed `theta^`.
    pub det: f64,
    pub det_rate: f64,
    /// `Ic = |Mc|`.
    pub det_links: f64,
}

/// What step 2 computes.
pub(crate) struct StepTwo<const N: usize = 3> {
    /// `be (QLda - (A1^2/V1 + A2^2/V2) J q')` (N/s): the `PL'` the adaptive part commands,
    /// `[-J z2 + (I PLd')c - 1/2 I^' z3 - Ic K3 z3] / I^` (29).
    pub pl_rate_adaptive: SVector<f64, N>,
    /// `QLd`, `QLds` (m^2/s) and the command before and after saturation (V).
    pub qld: SVector<f64, N>,
    pub qld_robust: SVector<f64, N>,
    pub command_unsaturated: SVector<f64, N>,
    pub command: SVector<f64, N>,
    pub saturated: bool,
}

pub(crate) fn step_two<const N: usize>(
    h: &HydraulicParams<N>,
    gains: &DiarcGains<N>,
    x: &StepTwoInputs<N>,
) -> StepTwo<N> {
    let be = h.bulk_modulus;
    let mut out = StepTwo {
        pl_rate_adaptive: SVector::zeros(),
        qld: SVector::zeros(),
        qld_robust: SVector::zeros(),
        command_unsaturated: SVector::zeros(),
        command: SVector::zeros(),
        saturated: false,
    };
    for i in 0..N {
        let c = &h.cylinders[i];
        let (v1, v2) = chamber_volumes(c, x.extension[i], h.numerics.min_chamber_volume);
        let compressibility = c.area_cap * c.area_cap / v1 + c.area_rod * c.area_rod / v2;
        let bracket = -x.moment_arm[i] * x.z2[i] + x.ipld_dot_calc[i]
            - 0.5 * x.det_rate * x.z3[i]
            - x.det_links * gains.k3[i] * x.z3[i];
        let qlda = compressibility * x.moment_arm[i] * x.q_dot[i] + bracket / (x.det * be);
        out.pl_rate_adaptive[i] = bracket / x.det;
        let qlds = -gains.ks3 * x.z3[i] / be;
        let qld = qlda + qlds;
        let sign = if qld >= 0.0 { 1.0 } else { -1.0 };
        let gain = load_flow_gain(h, c, x.extension[i], x.p_cap[i], x.p_rod[i], sign);
        let u = qld / gain;
        let u_max = h.input_saturation;
        out.qld[i] = qld;
        out.qld_robust[i] = qlds;
        out.command_unsaturated[i] = u;
        out.command[i] = u.clamp(-u_max, u_max);
        out.saturated |= u.abs() >= u_max;
    }
    out
}
