//! The integrated direct/indirect adaptive robust controller (DIARC) of Mohanty & Yao,
//! equations (13)-(37): backstepping through the desired load force `PLd` (step 1) and the
//! desired load flow `QLd` (step 2), inverted through the valve flow map (33), with `theta^` from
//! the filtered-regression least-squares estimator (35)-(37).
//!
//! The total derivative `PLd'` is split as in (27): its calculable part is one forward-mode
//! dual-number pass through the generic `PLd(q, q', theta^, dc, t)` along
//! `(q', q''^, theta^', dc', 1)`, with `q''^ = M^^-1 (J^T PL - C^ q' - G^ + theta2^ + dc)`; scaled by
//! `I^ = |M^|` this is exactly `(I PLd')c` of (27), since `adjM^ = I^ M^^-1`.
//!
//! The same law with other adaptations gives the baselines: `Adaptation::Fixed` is the
//! deterministic robust controller, `Adaptation::Gradient` the direct ARC, which estimates the
//! overparametrised `beta` (23) on its own: step 1 uses its `theta` entries, step 2 the whole
//! `beta^` (`I^`, `I^'`, `q''^` of (27) from the coefficients of (3)-(4), module `phi3`), and
//! `tau = E phi2^T z2 + phi3^T z3` from `V3 + 1/2 beta~^T Gamma^-1 beta~`.
//!
//! Generic over the joint count `N` (1..=6), the parameter count `P = N + 1` and the length `A`
//! of the estimate: `P`, or `2 N + 1` / `3 N + 1` with rod friction coefficients after `theta`
//! ([`crate::control::friction`]); the paper's arm is `N = 3`, the default, without friction.

mod adaptation;
mod beta;
mod desired_force;
mod flow_command;
mod gains;
mod phi3;

pub use adaptation::GradientSettings;
pub use gains::DiarcGains;

pub(crate) use adaptation::Adaptation;

use nalgebra::SVector;
use num_dual::Dual64;

use self::adaptation::AdaptationReport;
use self::desired_force::{StepOneInputs, guard_moment_arms, real_split, step_one_split_seed};
use self::flow_command::{StepTwoInputs, step_two};
use self::phi3::{BetaModel, DirectArcSignals};
use super::interface::{
    ControlDiagnostics, ControlOutput, Controller, Measurement, non_finite_output,
    reference_is_finite,
};
use super::least_squares::LeastSquaresSettings;
use super::regression::RegressionInputs;
use super::static_start::{EstimateStart, at_rest, static_estimate};
use super::trajectory::Reference;
use crate::arm::{ArmModel, JointTrig, adjugate, coriolis_split, determinant, payload_split_rate};
use crate::control::friction::rod_friction;
use crate::hydraulics::{CylinderGeometry, HydraulicParams, OffsetTrig};
use crate::sizes::{EstimateSize, Joints, ParamSize, friction_terms};

/// The DIARC law (and, by its adaptation, the robust and direct-ARC baselines) for an arm of
/// `N` joints with `P = N + 1` parameters and an estimate of `A` entries (`A = P` without rod
/// friction in the model).
#[derive(Debug, Clone)]
pub struct DiarcController<const N: usize = 3, const P: usize = 4, const A: usize = 4> {
    arm: ArmModel<N>,
    hydraulics: HydraulicParams<N>,
    geometry: [CylinderGeometry; N],
    /// `(sin, cos)` of the cylinders' triangle offsets, for the shared `sin_cos(q)`.
    offset_trig: OffsetTrig<N>,
    gains: DiarcGains<N>,
    sample_time: f64,
    adaptation: Adaptation<N, A>,
    initial_adaptation: Adaptation<N, A>,
    /// The estimator settings when `theta^` starts from the holding pressures (else `None`).
    holding_start: Option<LeastSquaresSettings<A>>,
    /// Smoothing velocity `v_s` of the Coulomb term of the rod friction model (m/s; used when
    /// `A > P`).
    friction_smoothing: f64,
    /// Whether the first sample has been taken (since construction or [`Controller::reset`]).
    started: bool,
    /// Fast dynamic compensation torque `dc` (N m) and its last rate (N m/s).
    dc: SVector<f64, N>,
    dc_rate: SVector<f64, N>,
    /// Test knob: the share of `phi3^T z3` in direct ARC's `tau` (1).
    #[cfg(test)]
    phi3_share: f64,
    /// `P` is a parameter of the type only through `A` and the output.
    _theta: std::marker::PhantomData<[f64; P]>,
}

/// On the first sample: start `theta^` from the holding pressures if so configured (`settings`)
/// and the arm is at rest ([`crate::control::static_start`]).
fn start_estimate<const N: usize, const A: usize>(
    settings: Option<&LeastSquaresSettings<A>>,
    adaptation: &mut Adaptation<N, A>,
    at_start: &RegressionInputs<N>,
) where
    Joints<N>: EstimateSize<A>,
{
    if let Some(settings) = settings
        && at_rest(&at_start.q_dot)
    {
        let theta = static_estimate(settings, &at_start.gc, &at_start.gl, &at_start.joint_torque);
        adaptation.start_at(&theta);
    }
}

/// The dual vector `x + dx eps`.
fn dual<const D: usize>(x: &SVector<f64, D>, dx: &SVector<f64, D>) -> SVector<Dual64, D> {
    SVector::from_fn(|i, _| Dual64::new(x[i], dx[i]))
}

impl<const N: usize, const P: usize, const A: usize> DiarcController<N, P, A>
where
    Joints<N>: ParamSize<P> + EstimateSize<A>,
{
    /// Build the law on the controller's model of the arm and hydraulics (which may differ from
    /// the true plant's), sampled every `sample_time` (s).
    pub(crate) fn new(
        arm: ArmModel<N>,
        hydraulics: HydraulicParams<N>,
        gains: DiarcGains<N>,
        adaptation: Adaptation<N, A>,
        estimator: &LeastSquaresSettings<A>,
        sample_time: f64,
    ) -> Self {
        let geometry = hydraulics.geometry();
        let holding_start =
            (estimator.start == EstimateStart::HoldingPressures).then_some(*estimator);
        Self {
            arm,
            hydraulics,
            offset_trig: OffsetTrig::new(&geometry),
            geometry,
            gains,
            sample_time,
            initial_adaptation: adaptation.clone(),
            adaptation,
            holding_start,
            started: false,
            friction_smoothing: 1e-3,
            dc: SVector::zeros(),
            dc_rate: SVector::zeros(),
            #[cfg(test)]
            phi3_share: 1.0,
            _theta: std::marker::PhantomData,
        }
    }

    /// The same law with the rod friction model's smoothing velocity `v_s` (m/s).
    pub(crate) fn with_friction(mut self, smoothing_velocity: f64) -> Self {
        self.friction_smoothing = smoothing_velocity;
        self
    }

    /// The current parameter estimate `[mL (kg), Tn (N m)]`.
    pub fn theta_hat(&self) -> SVector<f64, P> {
        self.adaptation.estimate().0.fixed_rows::<P>(0).into_owned()
    }

    /// The whole estimate: `theta^` and, with rod friction in the model, the viscous
    /// coefficients (N s/m) and Coulomb levels (N) after it.
    pub fn estimate(&self) -> SVector<f64, A> {
        self.adaptation.estimate().0
    }

    /// The controller's gains.
    pub fn gains(&self) -> &DiarcGains<N> {
        &self.gains
    }

    fn control(&mut self, m: &Measurement<N>, r: &Reference<N>) -> ControlOutput<N, P> {
        let h = &self.hydraulics;
        let dt = self.sample_time;
        let pl = SVector::<f64, N>::from_fn(|i, _| {
            h.cylinders[i].area_cap * m.p_cap[i] - h.cylinders[i].area_rod * m.p_rod[i]
        });

        // The model at the measurement with its rate along q' (at q'' = 0), the payload-linear
        // split (2) once for value and rate, and the kinematics with their rates for step 1's
        // C(q, q') qr' (whose q''^ direction enters there); the real parts serve the estimator
        // and q''^.
        // One sin_cos(q) per joint serves the chain and the cylinders, whose extensions and
        // moment arms J (5), (1) come with their rates along q' (dual sines and cosines).
        let q_dual = dual(&m.q, &m.q_dot);
        let trig = JointTrig::new(&m.q);
        let (split_dual, kin, kin_rate) = payload_split_rate(&self.arm, &trig, &m.q_dot);
        let split = real_split(&split_dual);
        let cylinders: [_; N] = std::array::from_fn(|i| {
            let (s, c, w) = (trig.sin[i], trig.cos[i], m.q_dot[i]);
            let g = &self.geometry[i];
            let offset = self.offset_trig.get(i, g);
            g.kinematics_from_joint_trig(Dual64::new(s, c * w), Dual64::new(c, -s * w), offset)
        });
        let j_dual = SVector::<Dual64, N>::from_fn(|i, _| cylinders[i].moment_arm);
        let j = j_dual.map(|d| d.re);
        let joint_torque = j.component_mul(&pl);
        let regression = RegressionInputs {
            mc: split.mc,
            ml: split.ml,
            mc_dot: split.cc + split.cc.transpose(),
            ml_dot: split.cl + split.cl.transpose(),
            cc_qdot: split.cc * m.q_dot,
            cl_qdot: split.cl * m.q_dot,
            gc: split.gc,
            gl: split.gl,
            joint_torque,
            moment_arm: j,
            q_dot: m.q_dot,
            reference_q_dot: r.qd_dot,
        };
        if !std::mem::replace(&mut self.started, true) {
            start_estimate(
                self.holding_start.as_ref(),
                &mut self.adaptation,
                &regression,
            );
        }
        let mut report: AdaptationReport = self.adaptation.update_indirect(&regression, dt);
        let (estimate, estimate_rate) = self.adaptation.estimate();
        let theta = estimate.fixed_rows::<P>(0).into_owned();
        let theta_rate = estimate_rate.fixed_rows::<P>(0).into_owned();
        let tn = SVector::<f64, N>::from_fn(|i, _| theta[1 + i]);
        // The rod friction torque J F^(J q') of the model (N m), if it has friction.
        let has_friction = friction_terms(N, A) > 0;
        let friction_torque = if has_friction {
            let v = j.component_mul(&m.q_dot);
            j.component_mul(&rod_friction(&estimate, &v, self.friction_smoothing))
        } else {
            SVector::zeros()
        };
        let k1 = SVector::from(self.gains.k1);
        let qr_dot = r.qd_dot - k1.component_mul(&(m.q - r.qd));

        // q''^ from the estimated model (no acceleration measurement), I^ = |M^| and
        // I^' = dI/dq q' at fixed theta^: from theta^ (DIARC, robust) with adj(M^) = I^ M^^-1
        // (4) and Jacobi's formula I^' = tr(adj(M^) M^'); or, for direct ARC, in the
        // overparametrised beta^ (23), `I^ q''^` of (21) (see `phi3`).
        let m_hat = split.mass_matrix(theta[0]);
        let direct = self.adaptation.beta().map(|(beta, _)| {
            let bm = BetaModel::new(&split_dual, &m.q_dot);
            // C^(q, qr'), for dPLd/dq' (the Christoffel symmetry C(q, a) b = C(q, b) a).
            let (cc, cl) = coriolis_split(&self.arm, &kin, &qr_dot);
            (bm, *beta, cc + cl * theta[0])
        });
        let (q_ddot_hat, det, det_rate, det_links) = if let Some((bm, beta, _)) = &direct {
            let det = bm.det(beta);
            let q_ddot = bm.det_times_acceleration(beta, &(joint_torque + self.dc)) / det;
            (q_ddot, det, bm.det_rate(beta), bm.det_links())
        } else {
            let mut accel_torque =
                joint_torque - split.coriolis_matrix(theta[0]) * m.q_dot - split.gravity(theta[0])
                    + tn
                    + self.dc;
            if has_friction {
                accel_torque -= friction_torque;
            }
            let adj = adjugate(&m_hat);
            let det = (0..N).map(|k| m_hat[(0, k)] * adj[(k, 0)]).sum::<f64>();
            let m_rate = split_dual.mc.map(|d| d.eps) + split_dual.ml.map(|d| d.eps) * theta[0];
            let q_ddot = if det > 0.0 {
                adj * accel_torque / det
            } else {
                SVector::zeros()
            };
            (q_ddot, det, (adj * m_rate).trace(), determinant(&split.mc))
        };

        // Step 1 and its total derivative in one dual pass; the friction force at the rod
        // velocity J q' along (J' q' + J q''^) and the coefficients' rates.
        let q_dot_dual = dual(&m.q_dot, &q_ddot_hat);
        let rod_friction_force = has_friction.then(|| {
            let v = j_dual.component_mul(&q_dot_dual);
            rod_friction(
                &dual(&estimate, &estimate_rate),
                &v,
                self.friction_smoothing,
            )
        });
        let x = StepOneInputs {
            q: q_dual,
            q_dot: q_dot_dual,
            theta: dual(&theta, &theta_rate),
            dc: dual(&self.dc, &self.dc_rate),
            rod_friction: rod_friction_force,
            qd: dual(&r.qd, &r.qd_dot),
            qd_dot: dual(&r.qd_dot, &r.qd_ddot),
            qd_ddot: dual(&r.qd_ddot, &r.qd_dddot),
        };
        let s1 = step_one_split_seed(
            &self.arm,
            &self.gains,
            &x,
            &split_dual,
            &kin_rate,
            &guard_moment_arms(j_dual),
        );
        let pld = s1.pld.map(|d| d.re);
        let z2 = s1.z2.map(|d| d.re);
        let z3 = pl - pld;
        let pld_rate = s1.pld.map(|d| d.eps);
        let s2 = step_two(
            h,
            &self.gains,
            &StepTwoInputs {
                q_dot: m.q_dot,
                p_cap: m.p_cap,
                p_rod: m.p_rod,
                extension: SVector::from_fn(|i, _| cylinders[i].extension.re),
                moment_arm: j,
                z2,
                z3,
                ipld_dot_calc: pld_rate * det,
                det,
                det_rate,
                det_links,
            },
        );

        // Direct parts: phi2 = [-(ML qr'' + CL qr' + GL), I3] (17); the gradient law's
        // tau = E phi2^T z2 + phi3^T z3 (31), and the fast dynamic compensation dc' = gamma z2.
        if let Some((bm, beta, c_qr)) = &direct {
            let (step_one_share, phi3_share) = bm.adaptation_function::<P>(
                &self.gains,
                &DirectArcSignals {
                    split: &split,
                    theta1: beta[0],
                    c_qr,
                    moment_arm: guard_moment_arms(j),
                    qr_dot,
                    qr_ddot: r.qd_ddot - k1.component_mul(&(m.q_dot - r.qd_dot)),
                    q_ddot_hat,
                    pld_rate,
                    pl_rate_adaptive: s2.pl_rate_adaptive,
                    joint_torque,
                    z2,
                    z3,
                },
            );
            #[cfg(test)]
            let phi3_share = phi3_share * self.phi3_share;
            self.adaptation
                .update_direct(&(step_one_share + phi3_share), dt, &mut report);
        }
        if self.gains.fast_compensation_gain > 0.0 {
            let bound = self.gains.fast_compensation_max;
            let next = (self.dc + z2 * (self.gains.fast_compensation_gain * dt))
                .map(|v| v.clamp(-bound, bound));
            self.dc_rate = (next - self.dc) / dt;
            self.dc = next;
        }

        ControlOutput {
            command: s2.command,
            diagnostics: ControlDiagnostics {
                z1: s1.z1.map(|d| d.re),
                z2,
                z3,
                pld,
                pld_robust: s1.pld_robust.map(|d| d.re),
                qld: s2.qld,
                qld_robust: s2.qld_robust,
                command_unsaturated: s2.command_unsaturated,
                theta_hat: theta,
                theta_hat_rate: theta_rate,
                viscous_hat: friction_part(&estimate, 1),
                coulomb_hat: friction_part(&estimate, 2),
                gamma_min_eigenvalue: report.gamma_min_eigenvalue,
                gamma_max_eigenvalue: report.gamma_max_eigenvalue,
                resets: report.resets,
                change_detections: report.change_detections,
                change_size: report.change_size,
                saturated: s2.saturated,
                projection_active: report.projection_active,
                rate_limited: report.rate_limited,
                // An overflowed estimator update counts as a non-finite input: `step` then
                // closes the valves, and the estimate was held.
                non_finite_input: report.non_finite_update,
            },
        }
    }
}

/// The rod friction coefficients of term `k` (1 viscous, N s/m; 2 Coulomb, N) in an estimate
/// of `A` entries; zeros if it has no such term.
fn friction_part<const N: usize, const A: usize>(
    estimate: &SVector<f64, A>,
    k: usize,
) -> SVector<f64, N> {
    if friction_terms(N, A) >= k {
        SVector::from_fn(|i, _| estimate[1 + k * N + i])
    } else {
        SVector::zeros()
    }
}

impl<const N: usize, const P: usize, const A: usize> Controller<N, P> for DiarcController<N, P, A>
where
    Joints<N>: ParamSize<P> + EstimateSize<A>,
{
    fn step(
        &mut self,
        measurement: &Measurement<N>,
        reference: &Reference<N>,
        _t: f64,
    ) -> ControlOutput<N, P> {
        if !measurement.is_finite() || !reference_is_finite(reference) {
            return non_finite_output();
        }
        let out = self.control(measurement, reference);
        if !out.diagnostics.non_finite_input && out.command.iter().all(|u| u.is_finite()) {
            out
        } else {
            // A finite but extreme measurement can still overflow the law: close the valves.
            let mut safe = out;
            safe.command = SVector::zeros();
            safe.diagnostics.non_finite_input = true;
            safe
        }
    }

    fn reset(&mut self) {
        self.adaptation = self.initial_adaptation.clone();
        self.started = false;
        self.dc = SVector::zeros();
        self.dc_rate = SVector::zeros();
    }
}

#[cfg(test)]
mod lyapunov_tests;
#[cfg(test)]
mod phi3_tests;
#[cfg(test)]
mod tests;
