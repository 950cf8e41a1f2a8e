//! The closed loop: the plant integrated by fixed-step RK4 with `m = Ts / h` sub-steps per
//! control period (`h` fixed or chosen before the run, [`crate::step_choice`]), the controller sampled at `t_k = k Ts` with a zero-order hold on `u`, the
//! disturbance sampled once per period and held, the payload changed at its time, sensor noise
//! on what the controller sees. The truth `theta` of each sample is the payload and the nominal
//! disturbance in force then (`DisturbanceSpec::nominal_at`). After each RK4 step the pressures are clamped to the plant's
//! bounds and the state is checked ([`crate::divergence`]); a divergence ends the run but keeps
//! everything recorded up to it.
//!
//! Samples `k = 0 ..= N` (`N = round(duration / Ts)`): at each, measure, step the controller,
//! record, then (except at `N`) integrate one period. Allocation-free inside the loop apart from
//! the preallocated record, what the run's analyses ([`crate::analysis`], e.g. the Theorem 1A
//! check) preallocated, and the observer. Metrics are taken on every control sample,
//! pressure-bound contact after every plant step ([`crate::pressure_bound`]).

use std::time::Instant;

use diarc_core::control::{AnyController, Controller, Measurement};
use diarc_core::plant::{Plant, PlantState};
use diarc_core::sizes::{Joints, ParamSize, StateSize};
use nalgebra::SVector;

use crate::analysis::{AttachAnalysis, ControlSample, RunAnalysis};
use crate::disturbance::DisturbanceSource;
use crate::divergence::clamp_and_check;
use crate::divergence_cause::DivergenceCause;
use crate::error::SimError;
use crate::friction_metrics::FrictionEstimates;
use crate::integrator::rk4_step;
use crate::metrics::MetricsAccumulator;
use crate::noise::NoisySensor;
use crate::observer::{PROGRESS_EVERY, RunObserver};
use crate::outcome::{Outcome, RunResult};
use crate::period_steps::{SpoolKinks, period_steps};
use crate::record::{Record, Sample};
use crate::scenario::Scenario;
use crate::step_choice::{PlantStepChoice, choose_plant_step};

/// A validated scenario with its plant and initial state, ready to run any controller: an arm
/// of `N` joints, plant state of `S = 5 N` entries, `P = N + 1` parameters.
#[derive(Debug, Clone)]
pub struct Simulation<const N: usize = 3, const S: usize = 15, const P: usize = 4>
where
    Joints<N>: StateSize<S> + ParamSize<P>,
{
    scenario: Scenario<N, P>,
    plant: Plant<N, S>,
    initial: PlantState<f64, N>,
    step: PlantStepChoice,
    joint_names: Vec<String>,
    analyses: Vec<AttachAnalysis<N, S, P>>,
}

impl<const N: usize, const S: usize, const P: usize> Simulation<N, S, P>
where
    Joints<N>: StateSize<S> + ParamSize<P>,
{
    /// Validate the scenario, load the arm, build the plant and its initial equilibrium state,
    /// and fix the plant step (`numerics.plant_step`, chosen here when it is `"auto"`).
    ///
    /// ```
    /// use diarc_core::JointVector;
    /// use diarc_sim::{Scenario, Simulation};
    ///
    /// let simulation = Simulation::new(Scenario::default())?;
    /// // The plant step is chosen automatically (`numerics.plant_step = "auto"`): RK4 sub-steps
    /// // that divide the 1 ms control period, fine enough for the step-doubling tolerance.
    /// let step = simulation.plant_step();
    /// assert_eq!(step.mode, "auto");
    /// assert_eq!(step.step * f64::from(simulation.substeps()), 1e-3);
    /// assert!(step.error_estimate.unwrap() <= step.error_tolerance.unwrap());
    /// // The run starts at rest on the reference qd(0) = q0 = [0, 0.35, -1.4] rad.
    /// let x0 = simulation.initial_state();
    /// assert_eq!((x0.q, x0.q_dot), (JointVector::new(0.0, 0.35, -1.4), JointVector::zeros()));
    /// assert_eq!(simulation.joint_names(), &["swing", "boom", "stick"]);
    /// # Ok::<(), diarc_sim::SimError>(())
    /// ```
    pub fn new(scenario: Scenario<N, P>) -> Result<Self, SimError> {
        scenario.validate()?;
        let plant = scenario.plant()?;
        scenario.check_reach(&plant.arm)?;
        let initial = plant.equilibrium_state(
            &scenario.initial_q(),
            &scenario.disturbance.nominal(),
            scenario.initial.low_pressure,
        )?;
        let step = choose_plant_step(&scenario, &plant, &initial)?;
        let joint_names = plant.arm.joint_names().map(str::to_string).to_vec();
        Ok(Self {
            scenario,
            plant,
            initial,
            step,
            joint_names,
            analyses: crate::standard_analyses(),
        })
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario<N, P> {
        &self.scenario
    }

    /// The true plant at the start (initial payload).
    pub fn plant(&self) -> &Plant<N, S> {
        &self.plant
    }

    /// The initial state (rest, valves closed, static equilibrium).
    pub fn initial_state(&self) -> &PlantState<f64, N> {
        &self.initial
    }

    /// Replace the initial state (e.g. to start off equilibrium in a test); the plant step
    /// stays the one chosen for the scenario's own initial state.
    pub fn with_initial_state(mut self, initial: PlantState<f64, N>) -> Self {
        self.initial = initial;
        self
    }

    /// Carry `analysis` on every run too (besides [`crate::STANDARD_ANALYSES`]).
    pub fn with_analysis(mut self, analysis: AttachAnalysis<N, S, P>) -> Self {
        self.analyses.push(analysis);
        self
    }

    /// Carry only `analyses` on every run (none: `&[]`).
    pub fn with_analyses(mut self, analyses: &[AttachAnalysis<N, S, P>]) -> Self {
        self.analyses = analyses.to_vec();
        self
    }

    /// RK4 sub-steps per control period.
    pub fn substeps(&self) -> u32 {
        self.step.substeps
    }

    /// The plant step and why it was chosen.
    pub fn plant_step(&self) -> &PlantStepChoice {
        &self.step
    }

    /// Joint names, base outwards.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// The scenario's controller (`[controller]`), built on its model of the plant.
    pub fn controller(&self) -> Result<AnyController<N, P>, SimError> {
        self.scenario.build_controller(&self.plant.arm)
    }

    /// Run the scenario's own controller, streaming logged samples to `observer`.
    pub fn run_scenario(
        &self,
        observer: &mut dyn RunObserver<N, P>,
    ) -> Result<RunResult<N, P>, SimError> {
        let mut controller = self.controller()?;
        Ok(self.run_observed(&mut controller, observer))
    }

    /// Run `controller` (already built with the scenario's sample time) from its current state.
    ///
    /// Any [`Controller`] runs, your own included:
    ///
    /// ```
    /// use diarc_core::JointVector;
    /// use diarc_core::control::{ControlOutput, Controller, Measurement, Reference};
    /// use diarc_sim::{Outcome, Scenario, Simulation};
    ///
    /// /// Keeps every valve closed.
    /// struct ClosedValves;
    /// impl Controller for ClosedValves {
    ///     fn step(&mut self, _: &Measurement, _: &Reference, _: f64) -> ControlOutput {
    ///         ControlOutput::default()
    ///     }
    ///     fn reset(&mut self) {}
    /// }
    ///
    /// // A reference that stays at q0: the arm starts in static equilibrium (valves closed,
    /// // J^T PL = G(q0) - T), so with the valves kept closed it does not move.
    /// let mut scenario = Scenario::default();
    /// scenario.apply_overrides([("duration", "0.2"), ("trajectory.amplitude", "[0.0, 0.0, 0.0]")])?;
    /// let result = Simulation::new(scenario)?.run(&mut ClosedValves);
    /// assert_eq!(result.outcome, Outcome::Completed);
    /// assert!(result.metrics.max_abs_z1.iter().all(|z| *z < 1e-9), "{:?}", result.metrics.max_abs_z1);
    /// assert_eq!(result.metrics.max_abs_u, [0.0; 3]);
    /// # Ok::<(), diarc_sim::SimError>(())
    /// ```
    pub fn run<C: Controller<N, P> + ?Sized>(&self, controller: &mut C) -> RunResult<N, P> {
        self.run_observed(controller, &mut ())
    }

    /// Run, streaming every logged sample to `observer`.
    pub fn run_observed<C: Controller<N, P> + ?Sized>(
        &self,
        controller: &mut C,
        observer: &mut dyn RunObserver<N, P>,
    ) -> RunResult<N, P> {
        let s = &self.scenario;
        let (ts, m) = (s.control_period(), self.step.substeps);
        let n = s.control_steps();
        let decimation = u64::from(s.logging.decimation);
        let mut record = if s.logging.enabled {
            Record::with_capacity((n / decimation + 1) as usize)
        } else {
            Record::default()
        };
        let mut plant = self.plant.clone();
        let changes = &s.truth.payload_changes;
        let mut next_change = 0;
        let mut disturbance = DisturbanceSource::new(s.disturbance.clone());
        let mut sensor = NoisySensor::new(s.sensor_noise);
        let bounds = &plant.hydraulics.numerics;
        let mut metrics =
            MetricsAccumulator::new(s.duration, plant.hydraulics.input_saturation, ts)
                .with_parameter_scale(s.controller.estimator.scale)
                .with_pressure_bounds(bounds.pressure_floor, bounds.pressure_ceiling);
        let mut analyses: Vec<Box<dyn RunAnalysis<N, S, P>>> = self
            .analyses
            .iter()
            .filter_map(|attach| attach(s, &plant, n as usize + 1))
            .collect();
        let max_saturated = s.numerics.max_saturated_time;
        let stop_at_bound = s.numerics.stop_at_pressure_bound;
        let mut x: SVector<f64, S> = self.initial.to_vector();
        let mut plant_steps = 0u64;
        let mut outcome = Outcome::Completed;
        // The rod friction estimates of the last control step (N s/m, N).
        let mut last_friction = (SVector::<f64, N>::zeros(), SVector::<f64, N>::zeros());
        let mut t_reached = 0.0;

        observer.on_start(s);
        let started = Instant::now();
        'run: for k in 0..=n {
            let t = k as f64 * ts;
            t_reached = t;
            while let Some(c) = changes.get(next_change)
                && t >= c.time
            {
                plant.payload_mass = c.mass;
                next_change += 1;
            }
            let state = PlantState::from_vector(&x);
            let reference = s.trajectory.reference(t);
            let measurement = sensor.measure(&state);
            let out = controller.step(&measurement, &reference, t);
            last_friction = (out.diagnostics.viscous_hat, out.diagnostics.coulomb_hat);
            let u = out.command;
            let d = disturbance.sample(t);
            let tn = s.disturbance.nominal_at(t);
            let theta_true = SVector::<f64, P>::from_fn(|i, _| {
                if i == 0 {
                    plant.payload_mass
                } else {
                    tn[i - 1]
                }
            });
            let z1 = state.q - reference.qd;
            metrics.update(
                t,
                &z1,
                &u,
                out.diagnostics.saturated,
                &out.diagnostics.theta_hat,
                &theta_true,
            );
            metrics.update_changes(
                t,
                out.diagnostics.change_detections,
                out.diagnostics.change_size,
            );
            let sample = ControlSample {
                t,
                q: &state.q,
                q_dot: &state.q_dot,
                reference: &reference,
                diagnostics: &out.diagnostics,
                theta_true: &theta_true,
                disturbance: &d,
            };
            for analysis in &mut analyses {
                analysis.on_control_sample(&plant, &sample);
            }
            if s.logging.enabled && (k % decimation == 0 || k == n) {
                let sample = Sample {
                    t,
                    q: state.q,
                    q_dot: state.q_dot,
                    qd: reference.qd,
                    z1,
                    p_cap: state.p_cap,
                    p_rod: state.p_rod,
                    u,
                    disturbance: d,
                    theta_true,
                    diagnostics: out.diagnostics,
                };
                record.push(sample);
                if let Err(e) = observer.on_sample(&sample) {
                    outcome = Outcome::Aborted {
                        time: t,
                        reason: e.to_string(),
                    };
                    break 'run;
                }
            }
            if k % PROGRESS_EVERY == 0
                && let Err(e) = observer.on_progress(t)
            {
                outcome = Outcome::Aborted {
                    time: t,
                    reason: e.to_string(),
                };
                break 'run;
            }
            if out.diagnostics.non_finite_input || !u.iter().all(|v| v.is_finite()) {
                outcome = Outcome::Diverged {
                    time: t,
                    cause: DivergenceCause::controller_input(first_non_finite(&measurement, &u)),
                };
                break 'run;
            }
            if max_saturated > 0.0
                && let Some((joint, stretch)) = metrics.stretches.current()
                && stretch >= max_saturated - 1e-12
            {
                outcome = Outcome::Diverged {
                    time: t,
                    cause: DivergenceCause::saturated_valve(
                        &self.joint_names[joint],
                        stretch,
                        max_saturated,
                    ),
                };
                break 'run;
            }
            if k == n {
                break;
            }
            let spool = PlantState::from_vector(&x).spool;
            let kinks = SpoolKinks::within(
                &plant.options,
                plant.hydraulics.input_saturation,
                &spool,
                &u,
                ts,
            );
            for (tj, h) in period_steps(t, ts, m, &kinks) {
                while let Some(c) = changes.get(next_change)
                    && tj >= c.time
                {
                    plant.payload_mass = c.mass;
                    next_change += 1;
                }
                x = rk4_step(|tt, xx| plant.derivative(tt, xx, &u, &d), tj, &x, h);
                plant_steps += 1;
                let violation = clamp_and_check(&mut x, &plant, stop_at_bound);
                let after = PlantState::from_vector(&x);
                metrics
                    .pressure
                    .update(tj + h, h, &after.p_cap.into(), &after.p_rod.into());
                if let Some(v) = violation {
                    t_reached = tj + h;
                    outcome = Outcome::Diverged {
                        time: t_reached,
                        cause: v.describe(&x, &plant),
                    };
                    break 'run;
                }
            }
        }
        let wall = started.elapsed().as_secs_f64();
        let mut metrics = metrics.finish(
            &s.name,
            &self.joint_names,
            (plant_steps, t_reached, wall),
            &self.step,
            !outcome.is_completed(),
        );
        for analysis in &analyses {
            analysis.finish(&mut metrics);
        }
        if s.controller.kind.has_friction_model() {
            metrics.friction = FrictionEstimates::at_end(
                &s.controller.friction,
                &s.plant_options,
                &last_friction.0,
                &last_friction.1,
            );
        }
        observer.on_finish(&outcome, &metrics);
        RunResult {
            record,
            metrics,
            outcome,
        }
    }
}

/// The first non-finite measured value or command entry (NaN if none is found: then the
/// reference was the non-finite input).
fn first_non_finite<const N: usize>(m: &Measurement<N>, u: &SVector<f64, N>) -> f64 {
    [m.q, m.q_dot, m.p_cap, m.p_rod, *u]
        .iter()
        .flat_map(|v| v.iter().copied())
        .find(|v| !v.is_finite())
        .unwrap_or(f64::NAN)
}
