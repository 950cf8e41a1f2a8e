//! Arms and hydraulics of `N` joints for the control law's tests: random serial chains
//! ([`crate::arm::random_chain`]) with the default arm's cylinders (joint `i` gets cylinder
//! `min(i, 2)`: swing, boom, then stick), and the built-in 4-joint excavator.

use nalgebra::SVector;

use crate::arm::ArmModel;
use crate::arm::random_chain::{SplitMix, random_chain_urdf};
use crate::hydraulics::HydraulicParams;

/// The random chain of `N` joints for `seed`, loaded (payload at `tip`).
pub(crate) fn chain<const N: usize>(seed: u64) -> ArmModel<N> {
    let xml = random_chain_urdf(N, &mut SplitMix::new(seed));
    ArmModel::<N>::from_urdf_str(&xml, "tip").unwrap_or_else(|e| panic!("{e}\n{xml}"))
}

/// Hydraulics for `arm`: the default supply, fluid and valves, and the default arm's cylinders,
/// validated against the arm's joint names.
pub(crate) fn hydraulics_for<const N: usize>(arm: &ArmModel<N>) -> HydraulicParams<N> {
    let d = HydraulicParams::default_arm();
    let h = HydraulicParams {
        supply_pressure: d.supply_pressure,
        return_pressure: d.return_pressure,
        bulk_modulus: d.bulk_modulus,
        input_saturation: d.input_saturation,
        cylinders: std::array::from_fn(|i| d.cylinders[i.min(2)]),
        numerics: d.numerics,
    };
    h.validate_named(&arm.joint_names()).unwrap();
    h
}

/// A vector of uniform entries in `[lo, hi)`.
pub(crate) fn uniform<const D: usize>(rng: &mut SplitMix, lo: f64, hi: f64) -> SVector<f64, D> {
    SVector::from_fn(|_, _| rng.uniform(lo, hi))
}

/// Joint angles (rad) inside the default cylinders' strokes for `N` joints: the default arm's
/// mid-range pose `[0, 0.35, -1.4]` for the swing, boom and stick cylinders (the stick's for
/// every further joint), moved by up to `spread` (rad).
pub(crate) fn pose<const N: usize>(rng: &mut SplitMix, spread: f64) -> SVector<f64, N> {
    let mid = [0.0, 0.35, -1.4];
    SVector::from_fn(|i, _| mid[i.min(2)] + rng.uniform(-spread, spread))
}
