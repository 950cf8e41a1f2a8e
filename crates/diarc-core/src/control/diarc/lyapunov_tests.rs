//! Direct ARC's Lyapunov function along a closed loop with parametric uncertainty only (the
//! controller's model is the plant's, the disturbance is exactly `theta2`):
//! `V = 1/2 z2^T M z2 + 1/2 I z3^T z3 + 1/2 beta~^T Gamma^-1 beta~` (25) with the true `M`,
//! `I = |M|` and `beta = beta(theta)`, as `diarc-sim`'s Theorem 1A check computes `V3`. With
//! `tau = E phi2^T z2 + phi3^T z3` its rate is `-z2^T (K2 + Ks2) z2 - z3^T (Ic K3 + ks3 I) z3
//! <= 0` (17), (30) in continuous time, as long as neither the rate limit (12) nor the valve
//! saturation acts. The test runs with the rate limit off and `Gamma` 1e-11 times the default
//! (small enough for the 1 ms sampled adaptation to follow the continuous one: the loop gain
//! `Gamma phi3^T phi3 / (Ic K3) Ts` is ~1 at 1e-10 times the default). Sampled at 1 ms, `V`
//! may rise only by the discretisation error; without the `phi3^T z3` share (the former
//! theta-gradient baseline) the cancellation in (30) is lost and `V` rises 70 times more.

use nalgebra::Vector4;

use super::beta::{BetaVector, beta_of_theta};
use super::*;
use crate::JointVector;
use crate::arm::payload_split;
use crate::control::settings::{AnyController, ControllerKind, ControllerSettings};
use crate::control::trajectory::Trajectory;
use crate::plant::{Plant, PlantState, PlantVector};

fn rk4(plant: &Plant, x: &PlantVector, u: &JointVector, d: &JointVector, h: f64) -> PlantVector {
    let f = |x: &PlantVector| plant.derivative(0.0, x, u, d);
    let k1 = f(x);
    let k2 = f(&(x + k1 * (0.5 * h)));
    let k3 = f(&(x + k2 * (0.5 * h)));
    let k4 = f(&(x + k3 * h));
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// `V` at every sample (period `ts`, s) over `duration` (s); `phi3_share` scales `phi3^T z3`.
fn lyapunov_along_the_loop(duration: f64, ts: f64, phi3_share: f64) -> Vec<f64> {
    let plant = Plant::default_arm();
    let mut settings = ControllerSettings {
        kind: ControllerKind::DirectArc,
        sample_time: ts,
        ..Default::default()
    };
    settings.estimator.rate_limit = 1e12;
    settings.gradient.gamma = settings.gradient.gamma.map(|g| g * 1e-11);
    let mut any = settings.build(&plant.arm, &plant.hydraulics).unwrap();
    let AnyController::DirectArc(ctrl) = &mut any else {
        unreachable!()
    };
    ctrl.phi3_share = phi3_share;
    let traj = Trajectory::default();
    let theta = Vector4::new(plant.payload_mass, 30.0, 30.0, 30.0);
    let dist = JointVector::repeat(30.0);
    let beta = beta_of_theta(&theta);
    let mut x = plant
        .equilibrium_state(&traj.reference(0.0).qd, &dist, 1e6)
        .unwrap()
        .to_vector();
    let mut v = Vec::new();
    for k in 0..(duration / ts).round() as usize {
        let t = k as f64 * ts;
        let s = PlantState::from_vector(&x);
        let Adaptation::Gradient(g) = &ctrl.adaptation else {
            unreachable!()
        };
        let beta_err: BetaVector = g.beta - beta;
        let n = g.bounds.len;
        let e = beta_err.rows(0, n);
        let v_beta = 0.5 * e.component_div(&g.gamma.rows(0, n)).dot(&e);
        let m = Measurement {
            q: s.q,
            q_dot: s.q_dot,
            p_cap: s.p_cap,
            p_rod: s.p_rod,
        };
        let out = ctrl.step(&m, &traj.reference(t), t);
        let split = payload_split(&plant.arm, &s.q, &s.q_dot);
        let mass = split.mass_matrix(theta[0]);
        let d = &out.diagnostics;
        v.push(
            0.5 * d.z2.dot(&(mass * d.z2)) + 0.5 * determinant(&mass) * d.z3.dot(&d.z3) + v_beta,
        );
        for _ in 0..10 {
            x = rk4(&plant, &x, &out.command, &dist, ts / 10.0);
        }
    }
    v
}

/// The largest rise of `V` over any stretch, relative to `V(0)`.
fn largest_rise(v: &[f64]) -> f64 {
    let mut low = f64::INFINITY;
    let mut rise = 0.0_f64;
    for x in v {
        low = low.min(*x);
        rise = rise.max(x - low);
    }
    rise / v[0]
}

#[test]
fn lyapunov_function_does_not_grow_with_parametric_uncertainty_only() {
    let v = lyapunov_along_the_loop(2.0, 1e-3, 1.0);
    let without_phi3 = lyapunov_along_the_loop(2.0, 1e-3, 0.0);
    let (rise, rise_without) = (largest_rise(&v), largest_rise(&without_phi3));
    let end = v[v.len() - 1];
    eprintln!(
        "V(0) {:e}, V(2 s) {end:e}; largest rise / V(0): {rise:e} with phi3, {rise_without:e} without",
        v[0]
    );
    assert!(end < v[0]);
    assert!(rise <= 1e-3, "V rose by {rise:e} V(0)");
    assert!(rise_without > 20.0 * rise, "{rise_without:e} vs {rise:e}");
}
