//! The plant state `(q, q', P1, P2, xv)` as named fields and as one flat vector for integrators.

use nalgebra::SVector;

use crate::N_JOINTS;
use crate::scalar::Scalar;
use crate::sizes::{Joints, StateSize, state_size};

/// Length of the flat plant state vector of the paper's 3-joint arm: 5 joint vectors (an arm
/// of `N` joints has `S = 5 N`, bound by [`StateSize`]).
pub const PLANT_STATE_DIM: usize = state_size(N_JOINTS);

/// The flat plant state `[q, q', P1, P2, xv]` of the 3-joint arm an integrator advances
/// (`SVector<f64, S>` for `N` joints).
pub type PlantVector = SVector<f64, PLANT_STATE_DIM>;

/// The plant state of an arm of `N` joints (3 by default) with named parts, over `f64` or a
/// dual number (for the plant Jacobian).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState<T: Scalar = f64, const N: usize = 3> {
    /// Joint angles `q` (rad).
    pub q: SVector<T, N>,
    /// Joint rates `q'` (rad/s).
    pub q_dot: SVector<T, N>,
    /// Cap-chamber pressures `P1` (Pa, gauge).
    pub p_cap: SVector<T, N>,
    /// Rod-chamber pressures `P2` (Pa, gauge).
    pub p_rod: SVector<T, N>,
    /// Valve spool positions `xv` (V); follows the command when there is no valve lag.
    pub spool: SVector<T, N>,
}

impl<T: Scalar, const N: usize> PlantState<T, N> {
    /// Split a flat state vector of length `S = 5 N` into its parts.
    #[inline]
    pub fn from_vector<const S: usize>(x: &SVector<T, S>) -> Self
    where
        Joints<N>: StateSize<S>,
    {
        let part = |k: usize| SVector::<T, N>::from_fn(|i, _| x[N * k + i]);
        Self {
            q: part(0),
            q_dot: part(1),
            p_cap: part(2),
            p_rod: part(3),
            spool: part(4),
        }
    }

    /// Join the parts into a flat state vector of length `S = 5 N`.
    #[inline]
    pub fn to_vector<const S: usize>(&self) -> SVector<T, S>
    where
        Joints<N>: StateSize<S>,
    {
        let mut x = SVector::<T, S>::zeros();
        for (k, part) in [self.q, self.q_dot, self.p_cap, self.p_rod, self.spool]
            .iter()
            .enumerate()
        {
            x.fixed_rows_mut::<N>(N * k).copy_from(part);
        }
        x
    }
}

impl<const N: usize> PlantState<f64, N> {
    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        [self.q, self.q_dot, self.p_cap, self.p_rod, self.spool]
            .iter()
            .all(|part| part.iter().all(|v| v.is_finite()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::JointVector;

    #[test]
    fn vector_round_trip_keeps_every_part_in_place() {
        let x = PlantVector::from_fn(|i, _| i as f64);
        let s = PlantState::from_vector(&x);
        assert_eq!(s.p_cap, JointVector::new(6.0, 7.0, 8.0));
        assert_eq!(s.spool, JointVector::new(12.0, 13.0, 14.0));
        assert_eq!(s.to_vector(), x);
    }

    /// Part `k`, joint `i` sits at `N k + i` for every joint count, and the round trip is exact.
    fn round_trip<const N: usize, const S: usize>()
    where
        Joints<N>: StateSize<S>,
    {
        let x = SVector::<f64, S>::from_fn(|i, _| i as f64);
        let s = PlantState::<f64, N>::from_vector(&x);
        let parts = [s.q, s.q_dot, s.p_cap, s.p_rod, s.spool];
        for (k, part) in parts.iter().enumerate() {
            for i in 0..N {
                assert_eq!(part[i], (N * k + i) as f64, "N = {N}, part {k}, joint {i}");
            }
        }
        assert_eq!(s.to_vector(), x);
        assert!(s.is_finite());
        let mut bad = s;
        bad.spool[N - 1] = f64::NAN;
        assert!(!bad.is_finite());
    }

    #[test]
    fn vector_round_trip_for_every_joint_count() {
        round_trip::<1, _>();
        round_trip::<2, _>();
        round_trip::<3, _>();
        round_trip::<4, _>();
        round_trip::<5, _>();
        round_trip::<6, _>();
    }
}
