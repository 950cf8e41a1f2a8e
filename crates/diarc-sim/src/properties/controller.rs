//! The controller-step property: any measurements and references, every controller kind.

use std::sync::OnceLock;

use diarc_core::JointVector;
use diarc_core::arm::ArmModel;
use diarc_core::control::friction::FrictionModel;
use diarc_core::control::least_squares::{ChangeDetectionSettings, ChangeResponse};
use diarc_core::control::{
    AnyController, ControlOutput, Controller, ControllerKind, ControllerSettings, Measurement,
    Reference,
};
use diarc_core::hydraulics::HydraulicParams;

use super::decode::ByteSource;

/// One controller kind and the inputs of consecutive steps.
#[derive(Debug, Clone)]
pub struct ControllerCase {
    /// Which controller (default settings, the default arm and hydraulics).
    pub kind: ControllerKind,
    /// Measurement, reference and time (s) of each step, in order.
    pub steps: Vec<(Measurement, Reference)>,
    /// The least squares' change detector (`None`: the default, off).
    pub detection: Option<ChangeDetectionSettings>,
    /// Rod friction in the design model (the first byte's top two bits; diarc and robust).
    pub friction: FrictionModel,
}

/// The rod friction model the first byte's top two bits ask for.
fn friction_of(byte: u8) -> FrictionModel {
    [
        FrictionModel::None,
        FrictionModel::Viscous,
        FrictionModel::ViscousCoulomb,
    ][usize::from(byte >> 6) % 3]
}

/// The detector the first byte's high bits ask for (bit 2 on, bit 3 the threshold, bits 4-5
/// the response), armed from the first sample with a short hold-off so that alarms, and the
/// responses, happen within a case's 64 steps.
fn detection_of(byte: u8) -> Option<ChangeDetectionSettings> {
    let bits = byte >> 2;
    let responses = [
        ChangeResponse::PayloadReset,
        ChangeResponse::FullReset,
        ChangeResponse::ForgettingBoost,
    ];
    (bits & 1 == 1).then(|| ChangeDetectionSettings {
        enabled: true,
        threshold: if bits & 2 == 0 { 1e-3 } else { 100.0 },
        drift: 0.0,
        warm_up: 0.0,
        hold_off: 0.005,
        noise_floor: 1e-3,
        boost_duration: 0.003,
        response: responses[usize::from(bits >> 2) % responses.len()],
        ..ChangeDetectionSettings::default()
    })
}

impl ControllerCase {
    /// Decode a case: the first byte picks the kind (and, by its high bits, the change detector
    /// and the rod friction model),
    /// then each step reads 24 values (q, q', P1, P2; qd and its three derivatives) around
    /// the paper's operating point. At most 64 steps.
    pub fn from_bytes(bytes: &[u8]) -> Self {
        let mut src = ByteSource::new(bytes);
        let kinds = ControllerKind::ALL;
        let first = src.byte();
        let kind = kinds[usize::from(first) % kinds.len()];
        let detection = detection_of(first);
        let friction = friction_of(first);
        let q0 = [0.0, 0.35, -1.4];
        let mut steps = Vec::new();
        while !src.is_empty() && steps.len() < 64 {
            let mut v = |nominal: [f64; 3], scale: f64| {
                JointVector::from_fn(|i, _| src.value(nominal[i], scale))
            };
            let m = Measurement {
                q: v(q0, 1e-4),
                q_dot: v([0.0; 3], 1e-3),
                p_cap: v([3e6; 3], 1e3),
                p_rod: v([3e6; 3], 1e3),
            };
            let r = Reference {
                qd: v(q0, 1e-4),
                qd_dot: v([0.0; 3], 1e-3),
                qd_ddot: v([0.0; 3], 1e-2),
                qd_dddot: v([0.0; 3], 1e-1),
            };
            steps.push((m, r));
        }
        Self {
            kind,
            steps,
            detection,
            friction,
        }
    }

    /// The controller of this kind with the default settings (and this case's change
    /// detector), arm and hydraulics.
    pub fn controller(&self) -> AnyController {
        let mut settings = ControllerSettings {
            kind: self.kind,
            ..ControllerSettings::default()
        };
        if let Some(d) = self.detection {
            settings.estimator.change_detection = d;
        }
        settings.friction.model = self.friction;
        settings
            .build(&ArmModel::default_arm(), &HydraulicParams::default_arm())
            .expect("the default controller builds")
    }
}

fn is_finite_input(m: &Measurement, r: &Reference) -> bool {
    m.is_finite()
        && [r.qd, r.qd_dot, r.qd_ddot, r.qd_dddot]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()))
}

fn bits(out: &ControlOutput) -> [u64; 13] {
    let d = &out.diagnostics;
    let (u, th, b, fc) = (out.command, d.theta_hat, d.viscous_hat, d.coulomb_hat);
    [
        u[0], u[1], u[2], th[0], th[1], th[2], th[3], b[0], b[1], b[2], fc[0], fc[1], fc[2],
    ]
    .map(f64::to_bits)
}

/// Step `controller` through `steps` (sample `k` at `t = k Ts`) and panic on a broken
/// property: a non-finite or over-saturated command; a non-finite input without the flag and a
/// closed valve; a non-finite estimate; or a non-finite input that changed the state (a shadow
/// controller that skips those steps must give bit-identical outputs on every other step).
pub fn check_controller_steps(
    controller: &mut AnyController,
    saturation: f64,
    sample_time: f64,
    steps: &[(Measurement, Reference)],
) {
    let mut shadow = controller.clone();
    for (k, (m, r)) in steps.iter().enumerate() {
        let t = k as f64 * sample_time;
        let out = controller.step(m, r, t);
        let d = &out.diagnostics;
        assert!(
            out.command
                .iter()
                .all(|u| u.is_finite() && u.abs() <= saturation),
            "step {k}: command {:?} not finite within +-{saturation} V for {m:?} {r:?}",
            out.command
        );
        assert!(
            d.theta_hat
                .iter()
                .chain(&d.viscous_hat)
                .chain(&d.coulomb_hat)
                .all(|x| x.is_finite()),
            "step {k}: estimate {:?} (friction {:?}, {:?}) not finite for {m:?} {r:?}",
            d.theta_hat,
            d.viscous_hat,
            d.coulomb_hat
        );
        if is_finite_input(m, r) {
            let s = shadow.step(m, r, t);
            assert_eq!(
                bits(&out),
                bits(&s),
                "step {k}: a skipped non-finite input changed the state"
            );
        } else {
            assert!(
                d.non_finite_input && out.command == JointVector::zeros(),
                "step {k}: non-finite input without the flag and u = 0: {out:?}"
            );
        }
    }
}

/// The fuzz entry point: decode `bytes` ([`ControllerCase::from_bytes`]) and check the steps.
/// The four controllers are built once and cloned for each input (built anew with a change
/// detector or a friction model).
pub fn fuzz_controller(bytes: &[u8]) {
    static BUILT: OnceLock<Vec<AnyController>> = OnceLock::new();
    let case = ControllerCase::from_bytes(bytes);
    let built = BUILT.get_or_init(|| {
        ControllerKind::ALL
            .map(|kind| {
                ControllerCase {
                    kind,
                    steps: vec![],
                    detection: None,
                    friction: FrictionModel::None,
                }
                .controller()
            })
            .to_vec()
    });
    let mut c = if case.detection.is_some() || case.friction != FrictionModel::None {
        case.controller()
    } else {
        built
            .iter()
            .find(|c| c.kind() == case.kind)
            .expect("every kind is built")
            .clone()
    };
    let h = HydraulicParams::default_arm();
    check_controller_steps(
        &mut c,
        h.input_saturation,
        ControllerSettings::default().sample_time,
        &case.steps,
    );
}
