//! Run metrics: tracking error per joint (max |z1|, max |z1| over the last second, RMS z1),
//! valve input (max |u|, fraction of time saturated), parameter estimates against the truth
//! (final values, the time each enters and stays within 5 %), the Theorem 1A check, and cost
//! (steps, wall time, real-time factor). All over every control sample, from the true state,
//! logged or not; pressure-bound contact ([`crate::pressure_bound`]) over every plant step.

use crate::pressure_bound::{PressureBoundAccumulator, PressureBoundContact};
use crate::saturation::SaturationStretches;
use crate::step_choice::PlantStepChoice;
pub use crate::theorem_report::Theorem1a;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::friction_metrics::FrictionEstimates;

/// Relative band around the truth an estimate must enter and stay in (5 %).
pub const CONVERGENCE_BAND: f64 = 0.05;

/// How many detected changes the metrics list (more are counted in `change_detections`).
pub const LISTED_CHANGES: usize = 16;

/// One abrupt change found by the estimator's change detector
/// (`controller.estimator.change_detection`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct DetectedChange {
    /// When the alarm was raised (s).
    pub time: f64,
    /// The estimated size of the payload change (kg): the least-squares mass jump that
    /// explains the prediction error over the detector's hold-off.
    pub size: f64,
}

pub use crate::relative_error::error_divisor;

/// The metrics of one run (serialised as the CLI's summary JSON). Units: rad, V, kg, N m, s.
/// The truth `theta` is the one in force at each sample: the payload after its changes, the
/// constant part of the active disturbance ([`crate::disturbance::DisturbanceSpec::nominal_at`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Scenario name.
    pub scenario: String,
    /// Joint names (order of the per-joint arrays, `N` of them; the per-parameter arrays have
    /// `N + 1` entries: the payload mass, then one torque per joint).
    pub joint_names: Vec<String>,
    /// Max |z1| over the run, per joint (rad).
    pub max_abs_z1: Vec<f64>,
    /// Max |z1| over the last second of the scenario's duration, per joint (rad).
    pub max_abs_z1_last_second: Vec<f64>,
    /// RMS of z1 over the run, per joint (rad).
    pub rms_z1: Vec<f64>,
    /// Max |u| applied, per joint (V).
    pub max_abs_u: Vec<f64>,
    /// Fraction of control samples with the valve command at the saturation, per joint.
    pub saturated_fraction: Vec<f64>,
    /// Fraction of control samples with any joint saturated (or the controller flagging it).
    pub saturated_fraction_any: f64,
    /// Per joint, the longest stretch of consecutive saturated commands (s; 0 if never).
    #[serde(default)]
    pub longest_saturation: Vec<f64>,
    /// When each joint's longest saturated stretch began (s; `None` if never saturated).
    #[serde(default)]
    pub longest_saturation_start: Vec<Option<f64>>,
    /// Final estimate `theta^ = [mL, Tn_1, ..., Tn_N]` (kg, N m).
    pub theta_hat_final: Vec<f64>,
    /// Final true parameters (kg, N m).
    pub theta_true_final: Vec<f64>,
    /// `(theta^ - theta) / |theta|` at the end; where the truth is 0, `(theta^ - 0) / D` with
    /// `D` the parameter scale (see [`error_divisor`] and `theta_error_divisor`).
    pub theta_error_relative_final: Vec<f64>,
    /// What each relative error is relative to at the end: `|theta|`, or `D` where the truth is
    /// 0 (kg, N m).
    #[serde(default)]
    pub theta_error_divisor: Vec<f64>,
    /// Time (s) from which each estimate stays within 5 % of the truth to the end (5 % of `D`
    /// while the truth is 0); `None` if it is outside at the end (or never inside).
    pub theta_within_5pct_since: Vec<Option<f64>>,
    /// The Theorem 1A bound check, on every control sample (the analysis
    /// [`crate::theorem`]). `None` for the PID (no backstepping errors), for a run of fewer
    /// than two control samples, and for a run without that analysis.
    pub theorem_1a: Option<Theorem1a>,
    /// Per joint and chamber, time at the cavitation floor / relief ceiling and first contact
    /// (see [`crate::pressure_bound`]); only nonzero with `numerics.stop_at_pressure_bound =
    /// false`, or at the step that stops the run.
    #[serde(default)]
    pub pressure_bound: PressureBoundContact,
    /// Control samples taken (controller steps).
    pub control_steps: u64,
    /// RK4 steps of the plant.
    pub plant_steps: u64,
    /// The plant step (`numerics.plant_step`, fixed or chosen automatically) and why.
    pub plant_step: PlantStepChoice,
    /// Simulated time reached (s).
    pub simulated_time: f64,
    /// Wall-clock time of the loop (s).
    pub wall_time: f64,
    /// Simulated over wall-clock time.
    pub real_time_factor: f64,
    /// Whether the run diverged (or was stopped by an observer).
    pub diverged: bool,
    /// Abrupt changes the estimator's change detector raised an alarm on (0 when it is off).
    #[serde(default)]
    pub change_detections: u64,
    /// The first [`LISTED_CHANGES`] of them, with their time and size.
    #[serde(default)]
    pub detected_changes: Vec<DetectedChange>,
    /// The rod friction estimates at the end, when the controller's design model has rod
    /// friction (`controller.friction`); absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<FrictionEstimates>,
}

impl Metrics {
    /// Zero metrics of an arm of `joints` joints: every per-joint array of that length, every
    /// per-parameter array of `joints + 1` (a template of the fields, e.g. for table columns).
    pub fn zeros(joints: usize) -> Self {
        let params = joints + 1;
        Self {
            joint_names: vec![String::new(); joints],
            max_abs_z1: vec![0.0; joints],
            max_abs_z1_last_second: vec![0.0; joints],
            rms_z1: vec![0.0; joints],
            max_abs_u: vec![0.0; joints],
            saturated_fraction: vec![0.0; joints],
            longest_saturation: vec![0.0; joints],
            longest_saturation_start: vec![None; joints],
            theta_hat_final: vec![0.0; params],
            theta_true_final: vec![0.0; params],
            theta_error_relative_final: vec![0.0; params],
            theta_error_divisor: vec![0.0; params],
            theta_within_5pct_since: vec![None; params],
            pressure_bound: PressureBoundContact::none(joints),
            ..Self::default()
        }
    }

    /// The pressure-bound contact as one line for a table (`none`, or per chamber that touched
    /// a bound: its time there and its first contact, e.g. `swing cap floor 0.0120 s from
    /// 1.5700 s`).
    pub fn pressure_bound_summary(&self) -> String {
        self.pressure_bound.describe(&self.joint_names)
    }
}

/// Streaming accumulator of [`Metrics`]; `update` is allocation-free.
#[derive(Debug, Clone)]
pub(crate) struct MetricsAccumulator<const N: usize = 3, const P: usize = 4> {
    last_second_from: f64,
    u_max: f64,
    n: u64,
    max_abs_z1: SVector<f64, N>,
    max_abs_z1_last: SVector<f64, N>,
    sum_sq_z1: SVector<f64, N>,
    max_abs_u: SVector<f64, N>,
    saturated: [u64; N],
    saturated_any: u64,
    /// Saturation stretches (the simulator also reads the current one).
    pub stretches: SaturationStretches<N>,
    /// Pressure-bound contact, updated by the simulator after every plant step.
    pub pressure: PressureBoundAccumulator<N>,
    theta_hat: SVector<f64, P>,
    theta_true: SVector<f64, P>,
    /// The parameter scale `D` the error of a zero truth is measured against (kg, N m).
    scale: SVector<f64, P>,
    inside_since: [Option<f64>; P],
    /// Detected changes: the count, and the first [`LISTED_CHANGES`].
    change_detections: u64,
    changes: [DetectedChange; LISTED_CHANGES],
}

impl<const N: usize, const P: usize> MetricsAccumulator<N, P> {
    /// For a run of `duration` s with valve limit `u_max` (V) and control period `period` (s).
    pub fn new(duration: f64, u_max: f64, period: f64) -> Self {
        Self {
            last_second_from: duration - 1.0 - 1e-9,
            u_max,
            n: 0,
            max_abs_z1: SVector::zeros(),
            max_abs_z1_last: SVector::zeros(),
            sum_sq_z1: SVector::zeros(),
            max_abs_u: SVector::zeros(),
            saturated: [0; N],
            saturated_any: 0,
            stretches: SaturationStretches::new(period),
            pressure: PressureBoundAccumulator::new(f64::NEG_INFINITY, f64::INFINITY),
            theta_hat: SVector::zeros(),
            theta_true: SVector::zeros(),
            scale: SVector::repeat(1.0),
            inside_since: [None; P],
            change_detections: 0,
            changes: [DetectedChange::default(); LISTED_CHANGES],
        }
    }

    /// Follow the controller's change detector at time `t` (s): `detections` alarms so far
    /// and the size (kg) of the last one, which is refined over its hold-off.
    pub fn update_changes(&mut self, t: f64, detections: u64, size: f64) {
        if detections > self.change_detections {
            self.change_detections = detections;
            if let Some(c) = self.changes.get_mut(detections as usize - 1) {
                c.time = t;
            }
        }
        if let Some(c) = (self.change_detections as usize)
            .checked_sub(1)
            .and_then(|k| self.changes.get_mut(k))
        {
            c.size = size;
        }
    }

    /// Measure the error of a zero truth against the parameter scale `D` (kg, N m, each > 0;
    /// without it, 1 in each unit).
    pub fn with_parameter_scale(mut self, scale: SVector<f64, P>) -> Self {
        self.scale = scale;
        self
    }

    /// Count pressure-bound contact against the plant's `floor` / `ceiling` (Pa), sampled
    /// at the end of every plant step (without it, no contact is counted).
    pub fn with_pressure_bounds(mut self, floor: f64, ceiling: f64) -> Self {
        self.pressure = PressureBoundAccumulator::new(floor, ceiling);
        self
    }

    /// Add one control sample.
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        t: f64,
        z1: &SVector<f64, N>,
        u: &SVector<f64, N>,
        saturated_flag: bool,
        theta_hat: &SVector<f64, P>,
        theta_true: &SVector<f64, P>,
    ) {
        self.n += 1;
        let mut any = saturated_flag;
        let mut per_joint = [false; N];
        for i in 0..N {
            let e = z1[i].abs();
            self.max_abs_z1[i] = self.max_abs_z1[i].max(e);
            if t >= self.last_second_from {
                self.max_abs_z1_last[i] = self.max_abs_z1_last[i].max(e);
            }
            self.sum_sq_z1[i] += z1[i] * z1[i];
            self.max_abs_u[i] = self.max_abs_u[i].max(u[i].abs());
            if u[i].abs() >= self.u_max {
                self.saturated[i] += 1;
                per_joint[i] = true;
                any = true;
            }
        }
        self.stretches.update(t, per_joint);
        self.saturated_any += u64::from(any);
        for j in 0..P {
            let band = CONVERGENCE_BAND * error_divisor(theta_true[j], self.scale[j]);
            if (theta_hat[j] - theta_true[j]).abs() <= band {
                self.inside_since[j].get_or_insert(t);
            } else {
                self.inside_since[j] = None;
            }
        }
        self.theta_hat = *theta_hat;
        self.theta_true = *theta_true;
    }

    /// The metrics, given the cost figures, the plant step and whether the run diverged.
    pub fn finish(
        &self,
        scenario: &str,
        joint_names: &[String],
        cost: (u64, f64, f64),
        plant_step: &PlantStepChoice,
        diverged: bool,
    ) -> Metrics {
        let (plant_steps, simulated_time, wall_time) = cost;
        let n = self.n.max(1) as f64;
        let divisor =
            SVector::<f64, P>::from_fn(|j, _| error_divisor(self.theta_true[j], self.scale[j]));
        let rel = (self.theta_hat - self.theta_true).component_div(&divisor);
        Metrics {
            scenario: scenario.to_string(),
            joint_names: joint_names.to_vec(),
            max_abs_z1: self.max_abs_z1.as_slice().to_vec(),
            max_abs_z1_last_second: self.max_abs_z1_last.as_slice().to_vec(),
            rms_z1: self.sum_sq_z1.iter().map(|s| (s / n).sqrt()).collect(),
            max_abs_u: self.max_abs_u.as_slice().to_vec(),
            saturated_fraction: self.saturated.iter().map(|&c| c as f64 / n).collect(),
            saturated_fraction_any: self.saturated_any as f64 / n,
            longest_saturation: self.stretches.longest().to_vec(),
            longest_saturation_start: self.stretches.longest_start().to_vec(),
            theta_hat_final: self.theta_hat.as_slice().to_vec(),
            theta_true_final: self.theta_true.as_slice().to_vec(),
            theta_error_relative_final: rel.as_slice().to_vec(),
            theta_error_divisor: divisor.as_slice().to_vec(),
            theta_within_5pct_since: self.inside_since.to_vec(),
            // Filled in by the analysis that computes it (crate::theorem).
            theorem_1a: None,
            pressure_bound: self.pressure.finish(),
            control_steps: self.n,
            plant_steps,
            plant_step: plant_step.clone(),
            simulated_time,
            wall_time,
            real_time_factor: if wall_time > 0.0 {
                simulated_time / wall_time
            } else {
                f64::INFINITY
            },
            diverged,
            change_detections: self.change_detections,
            detected_changes: self.changes[..(self.change_detections as usize).min(LISTED_CHANGES)]
                .to_vec(),
            // Filled in by the simulator, which knows the controller's friction model.
            friction: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use diarc_core::{JointVector, ParamVector};

    #[test]
    fn convergence_time_is_when_the_estimate_enters_and_stays_in_the_band() {
        let mut m = MetricsAccumulator::new(3.0, 10.0, 1e-3);
        let truth = ParamVector::new(20.0, 30.0, 30.0, 0.0);
        let z = JointVector::zeros();
        // mass: outside, inside at 1, out at 2, back in at 2.5; torque 1 always inside;
        // torque 2 leaves at the end; torque 3 (truth 0, scale 1 N m) is exact.
        for (t, m_hat, t2) in [
            (0.0, 10.0, 30.0),
            (1.0, 19.5, 30.0),
            (2.0, 25.0, 30.0),
            (2.5, 20.5, 30.0),
            (3.0, 20.2, 40.0),
        ] {
            let hat = ParamVector::new(m_hat, 31.0, t2, 0.0);
            m.update(
                t,
                &z,
                &JointVector::new(10.0, 0.0, -3.0),
                false,
                &hat,
                &truth,
            );
        }
        let out = m.finish(
            "x",
            &["a".into(), "b".into(), "c".into()],
            (10, 3.0, 0.1),
            &PlantStepChoice::fixed(1e-4, 10),
            false,
        );
        assert_eq!(
            out.theta_within_5pct_since,
            [Some(2.5), Some(0.0), None, Some(0.0)]
        );
        assert_eq!(out.saturated_fraction, [1.0, 0.0, 0.0]);
        assert_eq!(out.max_abs_u, [10.0, 0.0, 3.0]);
        assert!((out.theta_error_relative_final[0] - 0.01).abs() < 1e-12);
        assert!((out.real_time_factor - 30.0).abs() < 1e-9);
    }

    #[test]
    fn a_zero_truth_is_measured_against_the_parameter_scale() {
        let scale = ParamVector::new(20.0, 30.0, 30.0, 30.0);
        let mut m = MetricsAccumulator::new(2.0, 10.0, 1e-3).with_parameter_scale(scale);
        let truth = ParamVector::new(0.0, 0.0, 30.0, -0.0);
        let z = JointVector::zeros();
        // mL^ = 0.5 kg is 2.5 % of D = 20 kg (inside 5 %); Tn1^ = 2 N m is 6.7 % of 30 (outside)
        // until it falls to 1 N m (3.3 %) at t = 1; Tn3^ = -1.6 N m (5.3 %) never inside.
        for (t, tn1) in [(0.0, 2.0), (1.0, 1.0), (2.0, 1.0)] {
            let hat = ParamVector::new(0.5, tn1, 30.0, -1.6);
            m.update(t, &z, &z, false, &hat, &truth);
        }
        let out = m.finish(
            "x",
            &["a".into(), "b".into(), "c".into()],
            (0, 2.0, 1.0),
            &PlantStepChoice::fixed(1e-4, 10),
            false,
        );
        assert_eq!(out.theta_error_divisor, [20.0, 30.0, 30.0, 30.0]);
        assert_eq!(
            out.theta_error_relative_final,
            [0.5 / 20.0, 1.0 / 30.0, 0.0, -1.6 / 30.0]
        );
        assert_eq!(
            out.theta_within_5pct_since,
            [Some(0.0), Some(1.0), Some(0.0), None]
        );
        assert_eq!(error_divisor(-4.0, 20.0), 4.0);
    }

    #[test]
    fn error_statistics_cover_the_run_and_the_last_second() {
        let mut m = MetricsAccumulator::new(2.0, 10.0, 1e-3);
        let p = ParamVector::zeros();
        for k in 0..=20 {
            let t = k as f64 * 0.1;
            let e = if t < 1.0 { 0.2 } else { 0.1 };
            m.update(
                t,
                &JointVector::new(e, -e, 0.0),
                &JointVector::zeros(),
                false,
                &p,
                &p,
            );
        }
        let out = m.finish(
            "x",
            &["a".into(), "b".into(), "c".into()],
            (0, 2.0, 1.0),
            &PlantStepChoice::fixed(1e-4, 10),
            false,
        );
        assert_eq!(out.max_abs_z1, [0.2, 0.2, 0.0]);
        assert_eq!(out.max_abs_z1_last_second, [0.1, 0.1, 0.0]);
        let rms = ((10.0 * 0.04 + 11.0 * 0.01) / 21.0_f64).sqrt();
        assert!((out.rms_z1[0] - rms).abs() < 1e-12);
        assert_eq!(out.control_steps, 21);
    }
}
