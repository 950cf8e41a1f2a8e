//! The Theorem 1A check of a run (see [`Theorem1a`]): with the true `M`, `I = |M|` and `theta`,
//! known in simulation, compute `V3(t) = 1/2 z2^T M z2 + 1/2 I z3^T z3` along the logged samples
//! and compare it with the bound (40); also the worst value of the robust condition (18)(i).

use diarc_core::JointVector;
use diarc_core::arm::{determinant, payload_split};
use diarc_core::control::ControllerKind;
use diarc_core::hydraulics::moment_arms;
use diarc_core::plant::Plant;
use nalgebra::Matrix3x4;

use crate::metrics::Theorem1a;
use crate::record::Sample;
use crate::scenario::Scenario;

/// The check over `samples` (true plant quantities and the controller's z2, z3), or `None`
/// for the PID (no backstepping errors) or fewer than two samples.
pub fn theorem_1a(scenario: &Scenario, plant: &Plant, samples: &[Sample]) -> Option<Theorem1a> {
    let c = &scenario.controller;
    if c.kind == ControllerKind::Pid || samples.len() < 2 {
        return None;
    }
    let g = &c.gains;
    let geometry = plant.hydraulics.geometry();
    // Pass 1: V3 and the condition residual at each sample; the model bounds over the run.
    let (mut k_m, mut i_m, mut ic_min) = (0.0_f64, 0.0_f64, f64::INFINITY);
    let mut v3 = Vec::with_capacity(samples.len());
    let mut condition_18_max = f64::NEG_INFINITY;
    for s in samples {
        let split = payload_split(&plant.arm, &s.q, &s.q_dot);
        let ml_true = s.theta_true[0];
        let m = split.mass_matrix(ml_true);
        let det = determinant(&m);
        k_m = k_m.max(m.symmetric_eigenvalues().max());
        i_m = i_m.max(det);
        ic_min = ic_min.min(determinant(&split.mc));
        let d = &s.diagnostics;
        v3.push(0.5 * d.z2.dot(&(m * d.z2)) + 0.5 * det * d.z3.dot(&d.z3));
        // (18)(i): z2^T [J^T PLds - phi2 theta~ + T~], phi2 = [-(ML qr'' + CL qr' + GL), I3].
        let r = scenario.trajectory.reference(s.t);
        let k1 = JointVector::from(g.k1);
        let qr_dot = r.qd_dot - k1.component_mul(&(s.q - r.qd));
        let qr_ddot = r.qd_ddot - k1.component_mul(&(s.q_dot - r.qd_dot));
        let mut phi2 = Matrix3x4::zeros();
        phi2.set_column(0, &-(split.ml * qr_ddot + split.cl * qr_dot + split.gl));
        phi2.fixed_view_mut::<3, 3>(0, 1).fill_with_identity();
        let theta_err = d.theta_hat - s.theta_true;
        let t_err =
            s.disturbance - JointVector::new(s.theta_true[1], s.theta_true[2], s.theta_true[3]);
        let j = moment_arms(&geometry, &s.q);
        let robust = j.component_mul(&d.pld_robust);
        condition_18_max = condition_18_max.max(d.z2.dot(&(robust - phi2 * theta_err + t_err)));
    }
    let k2_min = g.k2.iter().copied().fold(f64::INFINITY, f64::min);
    let k3_min = g.k3.iter().copied().fold(f64::INFINITY, f64::min);
    let lambda_v = 2.0 * (k2_min / k_m).min(k3_min * ic_min / i_m);
    let eps_v = g.eps2 + g.eps3;
    // Pass 2: the bound from the first sample on.
    let t0 = samples[0].t;
    let (mut max_ratio, mut worst_time) = (0.0_f64, t0);
    let (mut within, mut final_ratio) = (0usize, 0.0);
    for (s, v) in samples.iter().zip(&v3) {
        let decay = (-lambda_v * (s.t - t0)).exp();
        let bound = decay * v3[0] + eps_v / lambda_v * (1.0 - decay);
        let ratio = if bound > 0.0 {
            v / bound
        } else if *v > 0.0 {
            f64::INFINITY
        } else {
            0.0
        };
        within += usize::from(ratio <= 1.0);
        final_ratio = ratio;
        if ratio > max_ratio {
            max_ratio = ratio;
            worst_time = s.t;
        }
    }
    Some(Theorem1a {
        lambda_v,
        eps_v,
        v3_initial: v3[0],
        v3_max: v3.iter().copied().fold(0.0, f64::max),
        max_ratio,
        worst_time,
        final_ratio,
        fraction_within: within as f64 / samples.len() as f64,
        condition_18_max,
        eps2: g.eps2,
        holds: max_ratio <= 1.0,
    })
}
