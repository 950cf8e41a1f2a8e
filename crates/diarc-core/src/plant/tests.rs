//! Plant checks: static equilibrium, and the default arm against the sanity figures of
//! `docs/model.md`, "Cylinders and valves" (holding forces, pressures, hydraulic natural
//! frequencies).

use super::*;
use crate::JointVector;
use crate::arm::mass_matrix;
use crate::hydraulics::{chamber_volumes, moment_arms};

const Q0: [f64; 3] = [0.0, 0.35, -1.4];

#[test]
fn equilibrium_with_closed_valves_has_zero_derivative() {
    let plant = Plant::default_arm();
    let t_dist = JointVector::new(30.0, 30.0, 30.0);
    for q0 in [
        JointVector::from(Q0),
        JointVector::new(0.5, 0.9, -2.4),
        JointVector::new(-0.7, -0.3, -0.8),
    ] {
        let x = plant.equilibrium_state(&q0, &t_dist, 1e6).unwrap();
        let f = plant.derivative(0.0, &x.to_vector(), &JointVector::zeros(), &t_dist);
        let d = PlantState::from_vector(&f);
        assert_eq!(d.q, JointVector::zeros());
        assert!(d.q_dot.norm() < 1e-9, "q'' = {} at equilibrium", d.q_dot);
        assert_eq!(d.p_cap, JointVector::zeros());
        assert_eq!(d.p_rod, JointVector::zeros());
        // One chamber sits at the requested low pressure, the other above it.
        for i in 0..3 {
            assert!((x.p_cap[i].min(x.p_rod[i]) - 1e6).abs() < 1e-6);
        }
    }
}

#[test]
fn holding_the_default_arm_fits_the_pump_as_documented() {
    // docs/model.md: with mL = 20 kg, holding needs 17-27 % of the push force A1 Ps and at
    // most 40 % of the pull force A2 Ps; chamber pressures 1-3 MPa; hydraulic natural
    // frequencies 19-87 rad/s. Checked over the paper's trajectory envelope.
    let plant = Plant::default_arm();
    let h = &plant.hydraulics;
    let mut w_min = f64::INFINITY;
    let mut w_max: f64 = 0.0;
    let n = 20;
    for a in 0..=n {
        for b in 0..=n {
            let q = JointVector::new(
                -0.2 + 0.4 * a as f64 / n as f64,
                0.35 + 0.15 * b as f64 / n as f64,
                -1.4 + 0.2 * (a + b) as f64 / (2 * n) as f64,
            );
            let x = plant
                .equilibrium_state(&q, &JointVector::repeat(30.0), 1e6)
                .unwrap();
            for i in 0..3 {
                assert!(
                    x.p_cap[i] < 3.2e6 && x.p_rod[i] < 3.2e6,
                    "pressures {} {}",
                    x.p_cap,
                    x.p_rod
                );
            }
            let m = mass_matrix(&plant.arm, &q, plant.payload_mass);
            let j = moment_arms(&h.geometry(), &q);
            for i in 0..3 {
                let c = &h.cylinders[i];
                let xl = c.geometry.extension(q[i]);
                let (v1, v2) = chamber_volumes(c, xl, h.numerics.min_chamber_volume);
                let k = h.bulk_modulus
                    * (c.area_cap.powi(2) / v1 + c.area_rod.powi(2) / v2)
                    * j[i]
                    * j[i];
                let w = (k / m[(i, i)]).sqrt();
                w_min = w_min.min(w);
                w_max = w_max.max(w);
            }
        }
    }
    assert!(
        w_min > 15.0 && w_max < 110.0,
        "hydraulic natural frequencies {w_min:.1} .. {w_max:.1} rad/s"
    );
    // Holding force shares at the initial posture, against the pump's push and pull.
    let q0 = JointVector::from(Q0);
    let g =
        crate::arm::gravity_torque(&plant.arm, &q0, plant.payload_mass) - JointVector::repeat(30.0);
    let j = moment_arms(&h.geometry(), &q0);
    let c = &h.cylinders[1];
    let boom_share = (g[1] / j[1]) / (c.area_cap * h.supply_pressure);
    assert!(
        (0.15..0.30).contains(&boom_share),
        "boom holding force is {:.0} % of A1 Ps",
        100.0 * boom_share
    );
    let stick_force = g[2] / j[2];
    let pull_share = (-stick_force).max(0.0) / (c.area_rod * h.supply_pressure);
    assert!(
        pull_share <= 0.40,
        "stick holding pull is {:.0} % of A2 Ps",
        100.0 * pull_share
    );
}

#[test]
fn equilibrium_rejects_postures_outside_the_joint_range() {
    let plant = Plant::default_arm();
    let e = plant
        .equilibrium_state(
            &JointVector::new(0.0, 2.0, -1.4),
            &JointVector::zeros(),
            1e6,
        )
        .unwrap_err();
    assert!(e.to_string().contains("initial.q[boom]"), "{e}");
}

#[test]
fn opening_the_boom_valve_raises_the_boom() {
    let plant = Plant::default_arm();
    let t_dist = JointVector::repeat(30.0);
    let x = plant
        .equilibrium_state(&JointVector::from(Q0), &t_dist, 1e6)
        .unwrap();
    let u = JointVector::new(0.0, 1.0, 0.0);
    let d = PlantState::from_vector(&plant.derivative(0.0, &x.to_vector(), &u, &t_dist));
    assert!(
        d.p_cap[1] > 0.0 && d.p_rod[1] < 0.0,
        "positive command fills the cap side"
    );
    assert_eq!(d.p_cap[0], 0.0);
}

#[test]
fn payload_mass_is_validated() {
    let e = Plant::new(
        ArmModel::default_arm(),
        HydraulicParams::default_arm(),
        PlantOptions::default(),
        -1.0,
    )
    .unwrap_err();
    assert!(e.to_string().contains("plant.payload_mass"), "{e}");
}
