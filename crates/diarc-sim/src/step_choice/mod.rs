//! The plant step: fixed by `numerics.plant_step = h`, or chosen before the run when it is
//! `"auto"` (the default). The automatic step is `h = T / n` (`T` the control period) for the
//! smallest sub-step count `n` such that
//! 1. RK4 is stable with [`STABILITY_MARGIN`] for every mode of the plant: at
//!    `STABILITY_MARGIN h lambda` the stability polynomial `|R(z)| <= 1` for every eigenvalue
//!    `lambda` of the plant Jacobian (exact by dual numbers) at the initial state and along the
//!    reference ([`stability`]); and
//! 2. the step-doubling local error estimate over the first control periods is at most
//!    [`ERROR_TOLERANCE`] ([`error_estimate`]).
//!
//! A plant too stiff for any `n <= MAX_SUBSTEPS` is refused before the run, naming the mode
//! and the step it needs. The choice and its reasons are reported in the run's metrics.
//!
//! On both arms it is the estimate that decides, set by a joint velocity: the paper's stick
//! (3 sub-steps) and the excavator's bucket (15; `step_doubling_errors` names the component).
//! The excavator's metrics would meet the 1e-8 agreement of `tests/plant_step_auto.rs` from 7
//! sub-steps, but no criterion over the first periods tells it from the paper's arm at 2, which
//! misses it (its final estimates' error grows 23 times over the run, the excavator's shrinks):
//! docs/speed.md, "The excavator's step".

pub mod error_estimate;
pub mod stability;

pub use error_estimate::{
    ERROR_TOLERANCE, ESTIMATE_PERIODS, ESTIMATE_TIME, estimate_periods, step_doubling_error,
    step_doubling_errors,
};
pub use stability::{Mode, STABILITY_MARGIN, largest_stable_step, plant_modes, rk4_stable};

use diarc_core::error::ModelError;
use diarc_core::plant::{Plant, PlantState};
use diarc_core::sizes::{Joints, ParamSize, StateSize};
use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::scenario::{PlantStep, Scenario};

/// Most RK4 sub-steps per control period the automatic choice may take (1 us at 1 kHz).
pub const MAX_SUBSTEPS: u32 = 1000;

/// The plant step of a run and why (in the metrics, the summary JSON, the CLI table, the MCAP
/// log's metrics and Python's `Result.summary`). The default (empty mode, zero step) stands for
/// no step chosen: the metrics of a run that never started.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PlantStepChoice {
    /// `"auto"` or `"fixed"` (as `numerics.plant_step` asked).
    pub mode: String,
    /// The RK4 step (s).
    pub step: f64,
    /// RK4 sub-steps per control period.
    pub substeps: u32,
    /// Auto: the mode that limits the step, `[re, im]` (1/s): the eigenvalue with the smallest
    /// stable step.
    pub fastest_eigenvalue: Option<[f64; 2]>,
    /// Auto: the time along the run (s) of the state that mode belongs to.
    pub fastest_eigenvalue_time: Option<f64>,
    /// Auto: the largest step (s) RK4 keeps stable for that mode, before the margin.
    pub stability_limit: Option<f64>,
    /// Auto: the stability margin (the step is at most the limit over it).
    pub stability_margin: Option<f64>,
    /// Auto: the step-doubling local error estimate at the chosen step (dimensionless, see
    /// [`error_estimate`]).
    pub error_estimate: Option<f64>,
    /// Auto: the tolerance the estimate had to meet.
    pub error_tolerance: Option<f64>,
}

impl PlantStepChoice {
    /// A fixed step of `step` s, `substeps` per period.
    pub fn fixed(step: f64, substeps: u32) -> Self {
        Self {
            mode: "fixed".to_string(),
            step,
            substeps,
            fastest_eigenvalue: None,
            fastest_eigenvalue_time: None,
            stability_limit: None,
            stability_margin: None,
            error_estimate: None,
            error_tolerance: None,
        }
    }

    /// One line for a table: `auto: 0.25 ms (4 sub-steps); fastest mode -1.2e2 +- 3.4e3i 1/s
    /// at t = 0 s, stable to 0.83 ms, margin 2; error estimate 3e-11 (tolerance 1e-10)`.
    pub fn describe(&self) -> String {
        let head = format!(
            "{}: {} ms ({} sub-steps per control period)",
            self.mode,
            self.step * 1e3,
            self.substeps
        );
        match (
            self.fastest_eigenvalue,
            self.fastest_eigenvalue_time,
            self.stability_limit,
            self.error_estimate,
        ) {
            (Some([re, im]), Some(t), Some(limit), Some(e)) => format!(
                "{head}; fastest mode {re:.4e} +- {:.4e}i 1/s (t = {t} s), RK4-stable to {:.4} ms, \
                 margin {}; error estimate {e:.2e} (tolerance {:e})",
                im.abs(),
                limit * 1e3,
                STABILITY_MARGIN,
                ERROR_TOLERANCE
            ),
            _ => head,
        }
    }
}

/// The plant step of `scenario` for `plant` starting at `initial`: the fixed step checked, or
/// the automatic one (module doc).
pub fn choose_plant_step<const N: usize, const S: usize, const P: usize>(
    scenario: &Scenario<N, P>,
    plant: &Plant<N, S>,
    initial: &PlantState<f64, N>,
) -> Result<PlantStepChoice, SimError>
where
    Joints<N>: StateSize<S> + ParamSize<P>,
{
    let ts = scenario.control_period();
    if let PlantStep::Fixed(h) = scenario.numerics.plant_step {
        let n = crate::scenario::substeps(h, ts)?;
        return Ok(PlantStepChoice::fixed(ts / f64::from(n), n));
    }
    let modes = plant_modes(scenario, plant, initial);
    let (limit, mode) = modes
        .iter()
        .map(|m| (largest_stable_step(m.lambda), *m))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("the initial state always gives 5 N modes");
    let n = stable_substeps(&modes, ts, limit);
    if n > MAX_SUBSTEPS {
        return Err(too_stiff(&mode, limit, ts).into());
    }
    let estimate = |n: u32| -> Result<f64, SimError> {
        let mut controller = scenario.build_controller(&plant.arm)?;
        Ok(step_doubling_error(
            scenario,
            plant,
            initial,
            &mut controller,
            n,
        ))
    };
    let mut tried = vec![(n, estimate(n)?)];
    let (n, error) = loop {
        let (n, error) = tried[tried.len() - 1];
        if error <= ERROR_TOLERANCE {
            break (n, error);
        }
        // RK4: the error falls as n^-4; predict the count, at least one more.
        let predicted = f64::from(n) * (error / ERROR_TOLERANCE).powf(0.25);
        let next = if predicted.is_finite() {
            (predicted.floor() as u32).max(n + 1)
        } else {
            2 * n
        };
        if next > MAX_SUBSTEPS {
            break levelled_off(&tried).ok_or_else(|| inaccurate(error, n, ts))?;
        }
        tried.push((next, estimate(next)?));
    };
    Ok(PlantStepChoice {
        mode: "auto".to_string(),
        step: ts / f64::from(n),
        substeps: n,
        fastest_eigenvalue: Some([mode.lambda.re, mode.lambda.im]),
        fastest_eigenvalue_time: Some(mode.time),
        stability_limit: Some(limit),
        stability_margin: Some(STABILITY_MARGIN),
        error_estimate: Some(error),
        error_tolerance: Some(ERROR_TOLERANCE),
    })
}

/// When refining stops paying: the last two counts tried gained less than second order
/// (`e1 / e2 < (n2 / n1)^2`), so the error left is set by non-smooth events inside a period (a
/// pressure at its bound, a saturating valve), not by the step. Then the cheapest count tried
/// whose estimate is within [`LEVEL_FACTOR`] of the smallest one; `None` while the error still
/// falls like a smooth plant's.
fn levelled_off(tried: &[(u32, f64)]) -> Option<(u32, f64)> {
    let [.., (n1, e1), (n2, e2)] = tried else {
        return None;
    };
    let order = (e1 / e2).ln() / (f64::from(*n2) / f64::from(*n1)).ln();
    if order.is_nan() || order >= 2.0 || !e2.is_finite() {
        return None;
    }
    let floor = tried.iter().map(|t| t.1).fold(f64::INFINITY, f64::min);
    tried
        .iter()
        .filter(|t| t.1 <= LEVEL_FACTOR * floor)
        .min_by_key(|t| t.0)
        .copied()
}

/// How close to the smallest estimate a levelled-off choice must be: when refining stops
/// gaining second order, the cheapest count within this factor of the smallest estimate is taken.
pub const LEVEL_FACTOR: f64 = 2.0;

/// The smallest `n` whose step `T / n` keeps every mode stable with the margin: starting from
/// the limit of the fastest mode, then checked on the polynomial for every mode. `u32::MAX`
/// when more than [`MAX_SUBSTEPS`] would be needed.
fn stable_substeps(modes: &[Mode], ts: f64, limit: f64) -> u32 {
    let first = (ts * STABILITY_MARGIN / limit).ceil().max(1.0);
    if first > f64::from(MAX_SUBSTEPS) {
        return u32::MAX;
    }
    (first as u32..=MAX_SUBSTEPS)
        .find(|&n| {
            let h = ts / f64::from(n);
            modes.iter().all(|m| m.stable_with_margin(h))
        })
        .unwrap_or(u32::MAX)
}

fn too_stiff(mode: &Mode, limit: f64, ts: f64) -> ModelError {
    ModelError::invalid(
        "numerics.plant_step",
        "\"auto\"",
        format!(
            "a plant RK4 can step at {MAX_SUBSTEPS} or fewer sub-steps per control period \
             {ts} s: its mode lambda = {:.4e} {:+.4e}i 1/s (t = {} s) needs a step of at most \
             {:.4e} s (stability limit {:.4e} s over the margin {STABILITY_MARGIN}); a softer \
             plant (e.g. hydraulics.bulk_modulus) or a shorter controller.sample_time",
            mode.lambda.re,
            mode.lambda.im,
            mode.time,
            limit / STABILITY_MARGIN,
            limit
        ),
    )
}

fn inaccurate(error: f64, n: u32, ts: f64) -> ModelError {
    ModelError::invalid(
        "numerics.plant_step",
        "\"auto\"",
        format!(
            "a plant whose step-doubling error estimate meets {ERROR_TOLERANCE:e} within \
             {MAX_SUBSTEPS} sub-steps per control period {ts} s (still {error:.3e} at {n}); a \
             fixed numerics.plant_step"
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fixed_step_is_reported_as_given() {
        let mut s = Scenario::default();
        s.numerics.plant_step = PlantStep::Fixed(2.5e-4);
        let plant = s.plant().unwrap();
        let x0 = plant
            .equilibrium_state(&s.initial_q(), &s.disturbance.nominal(), 1e6)
            .unwrap();
        let c = choose_plant_step(&s, &plant, &x0).unwrap();
        assert_eq!((c.mode.as_str(), c.substeps), ("fixed", 4));
        assert!(c.error_estimate.is_none() && c.describe().contains("0.25 ms"));
    }

    #[test]
    fn a_mode_beyond_the_substep_limit_is_refused_naming_it_and_the_step_it_needs() {
        // A real mode at -1e7 1/s: RK4's real-axis limit is |h lambda| = 2.785, so it needs
        // h <= 2.785e-7 s / margin, far more than 1000 sub-steps of a 1 ms period.
        let mode = Mode {
            lambda: nalgebra::Complex::new(-1e7, 0.0),
            time: 0.25,
        };
        let limit = largest_stable_step(mode.lambda);
        assert!((limit * 1e7 / 2.785 - 1.0).abs() < 1e-3, "{limit}");
        assert_eq!(stable_substeps(&[mode], 1e-3, limit), u32::MAX);
        let text = too_stiff(&mode, limit, 1e-3).to_string();
        assert!(!text.contains('\n'), "{text}");
        for wanted in [
            "numerics.plant_step = \"auto\"",
            "lambda = -1.0000e7",
            "(t = 0.25 s)",
            "needs a step of at most",
            "1000 or fewer sub-steps",
        ] {
            assert!(text.contains(wanted), "`{wanted}` not in: {text}");
        }
        // A mode RK4 can step within the limit is not refused: the count is the first that is
        // stable with the margin.
        let slow = Mode {
            lambda: nalgebra::Complex::new(-1e3, 0.0),
            time: 0.0,
        };
        let n = stable_substeps(&[slow], 1e-3, largest_stable_step(slow.lambda));
        assert!(slow.stable_with_margin(1e-3 / f64::from(n)));
        assert!(n == 1 || !slow.stable_with_margin(1e-3 / f64::from(n - 1)));
    }

    #[test]
    fn a_levelled_off_estimate_takes_the_cheapest_count_near_its_floor() {
        // Falling as n^-4 (smooth): keep refining.
        assert_eq!(levelled_off(&[(1, 1e-6), (10, 1e-10)]), None);
        // Second order exactly is still refining.
        assert_eq!(levelled_off(&[(10, 4e-8), (20, 1e-8)]), None);
        // Levelled off at about 3e-8: the cheapest count within 2x of the floor.
        let tried = [
            (1, 1e-6),
            (3, 5e-8),
            (17, 3.5e-8),
            (90, 3.0e-8),
            (865, 2.95e-8),
        ];
        assert_eq!(levelled_off(&tried), Some((3, 5e-8)));
        // A non-finite estimate never counts as levelled off.
        assert_eq!(levelled_off(&[(3, 1e-3), (6, f64::INFINITY)]), None);
    }
}
