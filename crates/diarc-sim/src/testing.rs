//! Minimal controllers for testing the simulator itself (not for controlling the arm well):
//! a closed valve and a decoupled PD on the valve command; and the bare closed loop of the
//! benches and the allocation tests.

use diarc_core::JointVector;
use diarc_core::control::{ControlDiagnostics, ControlOutput, Controller, Measurement, Reference};
use diarc_core::hydraulics::moment_arms;
use diarc_core::plant::Plant;

/// Always `u = 0` (valves closed).
#[derive(Debug, Clone, Copy, Default)]
pub struct ClosedValve;

impl Controller for ClosedValve {
    fn step(&mut self, m: &Measurement, r: &Reference, _t: f64) -> ControlOutput {
        ControlOutput {
            command: JointVector::zeros(),
            diagnostics: ControlDiagnostics {
                z1: m.q - r.qd,
                non_finite_input: !m.is_finite(),
                ..Default::default()
            },
        }
    }
    fn reset(&mut self) {}
}

/// `u_i = s_i (kp e_i + kd e_i') + kf s_i qd_i'`, saturated at `u_max`, with `e = qd - q` and
/// `s_i` the sign of the cylinder's moment arm (a positive command extends the rod).
/// Closes a valve-to-velocity loop of bandwidth about `kp` times the valve's velocity gain.
#[derive(Debug, Clone, Copy)]
pub struct ValvePd {
    /// Proportional gain (V/rad).
    pub kp: f64,
    /// Derivative gain (V s/rad).
    pub kd: f64,
    /// Velocity feedforward (V s/rad).
    pub kf: f64,
    /// Sign of each cylinder's moment arm.
    pub direction: JointVector,
    /// Valve limit (V).
    pub u_max: f64,
}

impl ValvePd {
    /// For `plant` around `q0` (rad): moment-arm signs taken there.
    pub fn for_plant(plant: &Plant, q0: &JointVector, kp: f64, kd: f64, kf: f64) -> Self {
        let j = moment_arms(&plant.hydraulics.geometry(), q0);
        Self {
            kp,
            kd,
            kf,
            direction: j.map(f64::signum),
            u_max: plant.hydraulics.input_saturation,
        }
    }
}

impl Controller for ValvePd {
    fn step(&mut self, m: &Measurement, r: &Reference, _t: f64) -> ControlOutput {
        if !m.is_finite() {
            return ControlOutput {
                command: JointVector::zeros(),
                diagnostics: ControlDiagnostics {
                    non_finite_input: true,
                    ..Default::default()
                },
            };
        }
        let e = r.qd - m.q;
        let raw = (e * self.kp + (r.qd_dot - m.q_dot) * self.kd + r.qd_dot * self.kf)
            .component_mul(&self.direction);
        let command = raw.map(|v| v.clamp(-self.u_max, self.u_max));
        ControlOutput {
            command,
            diagnostics: ControlDiagnostics {
                z1: -e,
                command_unsaturated: raw,
                saturated: raw.iter().any(|v| v.abs() > self.u_max),
                ..Default::default()
            },
        }
    }
    fn reset(&mut self) {}
}

/// The paper's closed loop stripped to its core (no record, no metrics, no noise): the default
/// plant under the constant 30 N m disturbance, a controller of the given kind with default
/// settings, the paper's trajectory, 1 ms control periods of 10 RK4 sub-steps of 0.1 ms.
/// For benches and allocation counting: [`BareLoop::step`] allocates nothing.
#[derive(Debug, Clone)]
pub struct BareLoop {
    /// The true plant.
    pub plant: Plant,
    /// The controller.
    pub controller: diarc_core::control::AnyController,
    /// The reference trajectory.
    pub trajectory: diarc_core::control::Trajectory,
    /// The disturbance torque (N m).
    pub disturbance: JointVector,
    /// The plant state.
    pub state: diarc_core::plant::PlantVector,
    /// Control periods taken.
    pub steps: u64,
}

impl BareLoop {
    /// Start at the static equilibrium at `qd(0)`.
    pub fn new(kind: diarc_core::control::ControllerKind) -> Self {
        let settings = diarc_core::control::ControllerSettings {
            kind,
            ..Default::default()
        };
        Self::with(Plant::default_arm(), settings)
    }

    /// DIARC with rod friction (viscous and Coulomb) in its design model, on the plant with
    /// `robust-friction`'s rod friction: 2000 N s/m and 200 N, smoothed over 1 mm/s.
    pub fn with_rod_friction() -> Self {
        let mut plant = Plant::default_arm();
        plant.options.viscous_friction = 2000.0;
        plant.options.coulomb_friction = 200.0;
        let mut settings = diarc_core::control::ControllerSettings::default();
        settings.friction.model = diarc_core::control::friction::FrictionModel::ViscousCoulomb;
        Self::with(plant, settings)
    }

    fn with(plant: Plant, settings: diarc_core::control::ControllerSettings) -> Self {
        let controller = settings
            .build(&plant.arm, &plant.hydraulics)
            .expect("default settings build");
        let trajectory = diarc_core::control::Trajectory::default();
        let disturbance = JointVector::repeat(30.0);
        let state = plant
            .equilibrium_state(&trajectory.reference(0.0).qd, &disturbance, 1e6)
            .expect("the paper's start is an equilibrium")
            .to_vector();
        Self {
            plant,
            controller,
            trajectory,
            disturbance,
            state,
            steps: 0,
        }
    }

    /// Time (s) of the next control sample.
    pub fn time(&self) -> f64 {
        self.steps as f64 * 1e-3
    }

    /// The measurement the controller sees now (the true state).
    pub fn measurement(&self) -> Measurement {
        let s = diarc_core::plant::PlantState::from_vector(&self.state);
        Measurement {
            q: s.q,
            q_dot: s.q_dot,
            p_cap: s.p_cap,
            p_rod: s.p_rod,
        }
    }

    /// One control period: a controller step, then 10 RK4 sub-steps with the command held.
    pub fn step(&mut self) {
        let t = self.time();
        let out = self
            .controller
            .step(&self.measurement(), &self.trajectory.reference(t), t);
        for j in 0..10 {
            let (plant, d) = (&self.plant, &self.disturbance);
            self.state = crate::integrator::rk4_step(
                |tt, xx| plant.derivative(tt, xx, &out.command, d),
                t + f64::from(j) * 1e-4,
                &self.state,
                1e-4,
            );
        }
        self.steps += 1;
    }
}

/// A sweep file of four 1.2 s runs for the sweep tests: DIARC and a diverging PID (the base
/// `base.toml` beside it sets the PID gains to 1e4), each at payloads 0 and 30 kg.
pub const FOUR_RUN_SWEEP: &str = r#"
base = "base.toml"
[[vary]]
key = "controller.kind"
values = ["diarc", "pid"]
[[vary]]
key = "truth.payload_mass"
values = [0.0, 30.0]
"#;
