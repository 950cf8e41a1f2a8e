//! The plant Jacobian `A = df/dx` (`S x S`, `S = 5 N`; 15 x 15 for the paper's arm; units of `x'` over `x`, e.g. Pa/s per rad) at a
//! state, valve command and disturbance held, exact by forward-mode dual numbers: the generic
//! [`Plant::derivative`] is evaluated once per state component with that component seeded.
//! Its eigenvalues (1/s) are the plant's local modes, which bound a stable explicit step.

use nalgebra::{SMatrix, SVector};
use num_dual::Dual64;

use super::{PLANT_STATE_DIM, Plant};
use crate::sizes::{Joints, StateSize};

/// The square Jacobian of the 3-joint plant's derivative with respect to the state
/// (`SMatrix<f64, S, S>` for `N` joints).
pub type PlantJacobian = SMatrix<f64, PLANT_STATE_DIM, PLANT_STATE_DIM>;

impl<const N: usize, const S: usize> Plant<N, S>
where
    Joints<N>: StateSize<S>,
{
    /// `df/dx` at state `x` with valve command `u` (V) and disturbance torque (N m) held
    /// constant: column `j` is the dual part of `f(x + eps e_j)`. Exact to rounding (no step
    /// size), one dual evaluation of the derivative per column.
    pub fn jacobian(
        &self,
        x: &SVector<f64, S>,
        command: &SVector<f64, N>,
        disturbance: &SVector<f64, N>,
    ) -> SMatrix<f64, S, S> {
        let mut a = SMatrix::<f64, S, S>::zeros();
        for j in 0..S {
            let mut xd = x.map(Dual64::from_re);
            xd[j].eps = 1.0;
            let f = self.derivative(0.0, &xd, command, disturbance);
            for i in 0..S {
                a[(i, j)] = f[i].eps;
            }
        }
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::JointVector;
    use crate::hydraulics::PlantOptions;
    use crate::plant::{PlantState, PlantVector};

    /// A state with motion, open valves and every optional effect on, so each term of the
    /// derivative contributes to the Jacobian.
    fn busy_plant_and_state() -> (Plant, PlantVector, JointVector) {
        let mut plant = Plant::default_arm();
        plant.options = PlantOptions {
            valve_time_constant: 0.01,
            internal_leakage: 1e-12,
            viscous_friction: 500.0,
            coulomb_friction: 200.0,
            ..plant.options
        };
        let mut s = plant
            .equilibrium_state(
                &JointVector::new(0.1, 0.35, -1.4),
                &JointVector::zeros(),
                1e6,
            )
            .unwrap();
        s.q_dot = JointVector::new(0.05, -0.1, 0.2);
        s.spool = JointVector::new(1.0, -2.0, 0.5);
        (plant, s.to_vector(), JointVector::new(2.0, -3.0, 1.5))
    }

    /// Central finite differences (step 1e-6 of each component's scale) agree with the dual
    /// Jacobian to 1e-5 of the column's size: an independent oracle for every entry.
    #[test]
    fn dual_jacobian_matches_central_differences() {
        let (plant, x, u) = busy_plant_and_state();
        let d = JointVector::new(10.0, 20.0, 5.0);
        let a = plant.jacobian(&x, &u, &d);
        let scale = |j: usize| if (6..12).contains(&j) { 1e6 } else { 1.0 };
        for j in 0..PLANT_STATE_DIM {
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
                "column {j}: dual {col:?} vs finite differences {fd:?}"
            );
        }
    }

    /// The first three rows are `dq/dt = q'`: the identity block, exactly.
    #[test]
    fn kinematic_rows_are_the_identity_block() {
        let (plant, x, u) = busy_plant_and_state();
        let a = plant.jacobian(&x, &u, &JointVector::zeros());
        for i in 0..3 {
            for j in 0..PLANT_STATE_DIM {
                assert_eq!(a[(i, j)], f64::from(u8::from(j == i + 3)), "({i}, {j})");
            }
        }
        let s = PlantState::from_vector(&plant.derivative(0.0, &x, &u, &JointVector::zeros()));
        assert_eq!(s.q, PlantState::from_vector(&x).q_dot);
    }
}
