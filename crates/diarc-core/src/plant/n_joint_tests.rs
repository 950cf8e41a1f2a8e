//! The plant at N = 1, 2, 4, 5, 6 joints on random chains ([`super::random_plant`]) and on the
//! 4-joint excavator: the dual-number Jacobian against central differences, the holding
//! pressures of [`Plant::equilibrium_state`] against the mass matrix (`M q'' = tau - G`, with
//! the arm's own `M`), the flat state vector's round trip, and the validation naming the arm's
//! joints.

use nalgebra::SVector;
use proptest::prelude::*;

use super::random_plant::random_plant;
use super::*;
use crate::arm::{mass_matrix, random_chain::SplitMix};

fn random_vector<const N: usize>(rng: &mut SplitMix, bound: f64) -> SVector<f64, N> {
    SVector::from_fn(|_, _| rng.uniform(-bound, bound))
}

/// `plant` at `posture` with motion, open valves and every optional effect on, so each term
/// of the derivative contributes to the Jacobian: the state, the command (V) and the
/// disturbance (N m).
fn busy_state<const N: usize, const S: usize>(
    plant: &mut Plant<N, S>,
    posture: &SVector<f64, N>,
    rng: &mut SplitMix,
) -> (SVector<f64, S>, SVector<f64, N>, SVector<f64, N>)
where
    Joints<N>: StateSize<S>,
{
    plant.options = PlantOptions {
        valve_time_constant: 0.01,
        internal_leakage: 1e-12,
        viscous_friction: 500.0,
        coulomb_friction: 200.0,
        ..plant.options
    };
    let zero = SVector::zeros();
    let mut s = plant.equilibrium_state(posture, &zero, 1e6).unwrap();
    s.q_dot = random_vector(rng, 0.2);
    s.spool = random_vector(rng, 3.0);
    (
        s.to_vector(),
        random_vector(rng, 3.0),
        random_vector(rng, 30.0),
    )
}

/// Central finite differences (step 1e-6 of each component's scale: 1 for angles, rates and
/// spools, 1 MPa for pressures) agree with the dual Jacobian to 1e-5 of the column's size.
fn check_jacobian<const N: usize, const S: usize>(
    mut plant: Plant<N, S>,
    posture: &SVector<f64, N>,
    seed: u64,
) where
    Joints<N>: StateSize<S>,
{
    let mut rng = SplitMix::new(seed ^ 0x1ac0b);
    let (x, u, d) = busy_state(&mut plant, posture, &mut rng);
    let a = plant.jacobian(&x, &u, &d);
    let scale = |j: usize| {
        if (2 * N..4 * N).contains(&j) {
            1e6
        } else {
            1.0
        }
    };
    for j in 0..S {
        let step = 1e-6 * scale(j);
        let (mut xp, mut xm) = (x, x);
        xp[j] += step;
        xm[j] -= step;
        let fd = (plant.derivative(0.0, &xp, &u, &d) - plant.derivative(0.0, &xm, &u, &d))
            / (2.0 * step);
        let col = a.column(j);
        let size = col.amax().max(fd.amax()).max(1e-300);
        assert!(
            (col - fd).amax() <= 1e-5 * size,
            "N = {N}, seed {seed}, column {j}: dual {col:?} vs finite differences {fd:?}"
        );
    }
    // dq/dt = q': the first N rows are the identity block next to the rates, exactly.
    for i in 0..N {
        for j in 0..S {
            assert_eq!(a[(i, j)], f64::from(u8::from(j == i + N)), "({i}, {j})");
        }
    }
}

/// At the equilibrium state (valves closed) nothing moves: `q' = 0`, the pressure rates
/// vanish, and the residual torque `M q''` (N m, with the arm's mass matrix) is rounding
/// against the gravity torque; one chamber sits at the requested 1 MPa. The state also
/// survives the flat vector's round trip.
fn check_equilibrium<const N: usize, const S: usize>(
    plant: &Plant<N, S>,
    posture: &SVector<f64, N>,
    seed: u64,
) where
    Joints<N>: StateSize<S>,
{
    let torque = random_vector::<N>(&mut SplitMix::new(seed ^ 0xe9), 30.0);
    let s = plant.equilibrium_state(posture, &torque, 1e6).unwrap();
    let x = s.to_vector();
    assert_eq!(PlantState::from_vector(&x), s);
    let closed = SVector::zeros();
    let rate = PlantState::<f64, N>::from_vector(&plant.derivative(0.0, &x, &closed, &torque));
    assert_eq!(rate.q, SVector::<f64, N>::zeros());
    assert_eq!(rate.p_cap, SVector::<f64, N>::zeros());
    assert_eq!(rate.p_rod, SVector::<f64, N>::zeros());
    assert_eq!(rate.spool, SVector::<f64, N>::zeros());
    let g = gravity_torque_at(plant, posture);
    let residual = mass_matrix(&plant.arm, posture, plant.payload_mass) * rate.q_dot;
    assert!(
        residual.amax() <= 1e-9 * (1.0 + g.amax() + torque.amax()),
        "N = {N}, seed {seed}: M q'' = {residual} against G = {g}"
    );
    for i in 0..N {
        assert!((s.p_cap[i].min(s.p_rod[i]) - 1e6).abs() < 1e-6, "joint {i}");
    }
}

fn gravity_torque_at<const N: usize, const S: usize>(
    plant: &Plant<N, S>,
    q: &SVector<f64, N>,
) -> SVector<f64, N>
where
    Joints<N>: StateSize<S>,
{
    crate::arm::gravity_torque(&plant.arm, q, plant.payload_mass)
}

fn check_random<const N: usize, const S: usize>(seed: u64)
where
    Joints<N>: StateSize<S>,
{
    let r = random_plant::<N, S>(seed);
    check_equilibrium(&r.plant, &r.posture, seed);
    check_jacobian(r.plant, &r.posture, seed);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn random_plants_of_one_joint(seed in any::<u64>()) { check_random::<1, _>(seed); }

    #[test]
    fn random_plants_of_two_joints(seed in any::<u64>()) { check_random::<2, _>(seed); }

    #[test]
    fn random_plants_of_four_joints(seed in any::<u64>()) { check_random::<4, _>(seed); }

    #[test]
    fn random_plants_of_five_joints(seed in any::<u64>()) { check_random::<5, _>(seed); }

    #[test]
    fn random_plants_of_six_joints(seed in any::<u64>()) { check_random::<6, _>(seed); }
}

/// Postures of the excavator inside its joint limits (rad): a mid-range dig, the boom raised
/// with the stick out and the bucket curled, and the boom lowered with the bucket open.
const EXCAVATOR_POSTURES: [[f64; 4]; 3] = [
    [0.0, 0.3, -1.6, -0.8],
    [0.6, 0.9, -0.9, -2.0],
    [-0.5, -0.5, -2.4, 0.3],
];

#[test]
fn the_excavator_plant_is_held_still_and_differentiated_exactly() {
    for (k, q) in EXCAVATOR_POSTURES.iter().enumerate() {
        let posture = SVector::from(*q);
        check_equilibrium(&Plant::excavator(), &posture, k as u64);
        check_jacobian(Plant::excavator(), &posture, k as u64);
    }
}

#[test]
fn the_excavator_plant_is_its_arm_and_hydraulics() {
    let plant = Plant::excavator();
    assert_eq!(plant.arm, ArmModel::excavator());
    assert_eq!(plant.hydraulics, HydraulicParams::excavator());
    assert_eq!(plant.options, PlantOptions::default());
}

/// `Plant::new` names the offending cylinder by the arm's joint name at any joint count.
#[test]
fn validation_names_the_joints_of_the_arm() {
    let r = random_plant::<5, _>(11);
    let mut hydraulics = r.plant.hydraulics.clone();
    hydraulics.cylinders[3].area_rod = hydraulics.cylinders[3].area_cap;
    let e = Plant::new(
        r.plant.arm.clone(),
        hydraulics,
        PlantOptions::default(),
        1.0,
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("hydraulics.cylinder.j4.area_rod"),
        "{e}"
    );
}

/// The excavator's bucket range widened past the four-bar's dead point is refused, naming the
/// bucket's geometry, as the dead-point check over the joint range requires.
#[test]
fn a_bucket_range_through_a_dead_point_is_refused() {
    let mut arm = ArmModel::excavator();
    let bucket = &mut arm.joints[3];
    let geometry = HydraulicParams::excavator().cylinders[3].geometry;
    let path = "hydraulics.cylinder.bucket.geometry";
    // The widest upper limit the dead-point check passes, and a step beyond it.
    assert!(
        geometry
            .check_joint_range(path, bucket.lower, bucket.upper)
            .is_ok()
    );
    bucket.upper = (1..=100)
        .map(|k| bucket.upper + 0.05 * f64::from(k))
        .find(|&upper| {
            geometry
                .check_joint_range(path, bucket.lower, upper)
                .is_err()
        })
        .expect("the four-bar has a dead point within 5 rad of the bucket's upper limit");
    let e = Plant::new(
        arm,
        HydraulicParams::excavator(),
        PlantOptions::default(),
        360.0,
    )
    .unwrap_err();
    assert!(e.to_string().contains(path), "{e}");
}
