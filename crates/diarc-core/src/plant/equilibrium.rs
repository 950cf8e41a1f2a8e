//! Static-equilibrium initial state (docs/model.md, "The default scenarios"): the arm at rest at `q0`
//! with the valves closed, the lower-pressure chamber of each cylinder at a given pressure (the
//! cap chamber is the higher one when the holding force exceeds `(A1 - A2) p_low`) and
//! the other solving `J^T PL = G(q0) - T`, i.e. `PL_i = (G_i - T_i) / J_i`.

use nalgebra::SVector;

use super::{Plant, PlantState};
use crate::arm::gravity_torque;
use crate::error::{ModelError, check_range};
use crate::hydraulics::moment_arms;
use crate::sizes::{Joints, StateSize};

impl<const N: usize, const S: usize> Plant<N, S>
where
    Joints<N>: StateSize<S>,
{
    /// The equilibrium state at joint angles `q0` (rad) under disturbance torque `disturbance`
    /// (N m), with the lower chamber of each cylinder at `low_pressure` (Pa, typically 1 MPa).
    ///
    /// Fails if a joint is outside its limits or the holding force needs a pressure outside
    /// `[return pressure, supply pressure]`.
    pub fn equilibrium_state(
        &self,
        q0: &SVector<f64, N>,
        disturbance: &SVector<f64, N>,
        low_pressure: f64,
    ) -> Result<PlantState<f64, N>, ModelError> {
        let h = &self.hydraulics;
        check_range(
            "initial.low_pressure",
            low_pressure,
            h.return_pressure,
            h.supply_pressure,
        )?;
        for (i, joint) in self.arm.joints.iter().enumerate() {
            check_range(
                &format!("initial.q[{}]", joint.name),
                q0[i],
                joint.lower,
                joint.upper,
            )?;
        }
        let g = gravity_torque(&self.arm, q0, self.payload_mass);
        let j = moment_arms(&h.geometry(), q0);
        let mut p_cap = SVector::<f64, N>::zeros();
        let mut p_rod = SVector::<f64, N>::zeros();
        for i in 0..N {
            let c = &h.cylinders[i];
            let force = (g[i] - disturbance[i]) / j[i];
            // With both chambers at p_low the force is (A1 - A2) p_low; above it the cap side is the
            // higher one.
            let (p1, p2) = if force >= (c.area_cap - c.area_rod) * low_pressure {
                (
                    (force + c.area_rod * low_pressure) / c.area_cap,
                    low_pressure,
                )
            } else {
                (
                    low_pressure,
                    (c.area_cap * low_pressure - force) / c.area_rod,
                )
            };
            let name = &self.arm.joints[i].name;
            check_range(
                &format!("initial.p_cap[{name}] (holding force {force:.1} N)"),
                p1,
                h.return_pressure,
                h.supply_pressure,
            )?;
            check_range(
                &format!("initial.p_rod[{name}] (holding force {force:.1} N)"),
                p2,
                h.return_pressure,
                h.supply_pressure,
            )?;
            p_cap[i] = p1;
            p_rod[i] = p2;
        }
        Ok(PlantState {
            q: *q0,
            q_dot: SVector::zeros(),
            p_cap,
            p_rod,
            spool: SVector::zeros(),
        })
    }
}
