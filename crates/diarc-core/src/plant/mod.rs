//! The plant: the rigid arm (1) of `N` joints (3 in the paper) driven by one valve-controlled
//! single-rod cylinder per joint (5)-(8).
//!
//! State `x = (q, q', P1, P2, xv)`, `S = 5 N` components ([`crate::sizes`]): joint angles
//! (rad), rates (rad/s), cap and rod chamber
//! pressures (Pa) and valve spool positions (V; used only when the optional valve lag is on,
//! otherwise the spool follows the saturated command instantly, as in the paper).
//! [`Plant::derivative`] is `x' = f(t, x, u, T)`, allocation-free, for any integrator.

mod equilibrium;
mod jacobian;
#[cfg(any(test, feature = "testing"))]
pub mod random_plant;
mod state;

pub use jacobian::PlantJacobian;
pub use state::{PLANT_STATE_DIM, PlantState, PlantVector};

use crate::arm::{ArmModel, JointTrig, forward_dynamics_at, forward_kinematics_from_trig};
use crate::error::{ModelError, check_range};
use crate::hydraulics::{
    ActuatorInputs, ActuatorOutputs, CylinderKinematics, HydraulicParams, OffsetTrig, PlantOptions,
    evaluate_actuators_at,
};
use crate::scalar::Scalar;
use crate::sizes::{Joints, StateSize};
use nalgebra::SVector;

/// The true plant of a simulation: arm, hydraulics, optional effects and the true payload, for
/// an arm of `N` joints (3 by default) with a state of `S = 5 N` components (bound by
/// [`StateSize`]; write `Plant<4, 20>`, or `Plant::<4, _>` where `S` can be inferred).
#[derive(Debug, Clone, PartialEq)]
pub struct Plant<const N: usize = 3, const S: usize = 15>
where
    Joints<N>: StateSize<S>,
{
    /// The arm (links, joints, payload frame).
    pub arm: ArmModel<N>,
    /// Supply, fluid, cylinders and valves (one cylinder per joint, in joint order).
    pub hydraulics: HydraulicParams<N>,
    /// Optional effects beyond the paper's model (valve lag, leakage, friction, deadband).
    pub options: PlantOptions,
    /// True payload mass `mL` (kg).
    pub payload_mass: f64,
    /// `sin_cos` of the cylinder offsets, so one `sin_cos(q)` per joint serves both the chain
    /// and the cylinder kinematics (self-checking: stale entries are recomputed).
    offset_trig: OffsetTrig<N>,
}

impl<const N: usize, const S: usize> Plant<N, S>
where
    Joints<N>: StateSize<S>,
{
    /// Build a plant, validating the hydraulic data (cylinders named by the arm's joints, a
    /// four-bar linkage clear of its dead points over its joint's range), the options and the
    /// payload mass (0 ..= 1000 kg).
    pub fn new(
        arm: ArmModel<N>,
        hydraulics: HydraulicParams<N>,
        options: PlantOptions,
        payload_mass: f64,
    ) -> Result<Self, ModelError> {
        let joints = arm
            .joints
            .each_ref()
            .map(|j| (j.name.as_str(), j.lower, j.upper));
        hydraulics.validate_named(&joints.map(|(name, _, _)| name))?;
        hydraulics.check_joint_ranges("hydraulics", &joints)?;
        options.validate(hydraulics.input_saturation)?;
        check_range("plant.payload_mass", payload_mass, 0.0, 1000.0)?;
        let offset_trig = OffsetTrig::new(&hydraulics.geometry());
        Ok(Self {
            arm,
            hydraulics,
            options,
            payload_mass,
            offset_trig,
        })
    }

    /// Whether the spool is a state (first-order valve lag on).
    pub fn has_valve_lag(&self) -> bool {
        self.options.valve_time_constant > 0.0
    }

    /// Evaluate the actuators at state `x` with valve command `u` (V).
    pub fn actuators(
        &self,
        x: &PlantState<f64, N>,
        command: &SVector<f64, N>,
    ) -> ActuatorOutputs<f64, N> {
        self.actuators_at(x, command, &JointTrig::new(&x.q))
    }

    /// The cylinder kinematics (extension, moment arm) at the joint angles with sines and
    /// cosines `trig`.
    #[inline]
    fn cylinder_kinematics<T: Scalar>(&self, trig: &JointTrig<T, N>) -> [CylinderKinematics<T>; N] {
        std::array::from_fn(|i| {
            let g = &self.hydraulics.cylinders[i].geometry;
            g.kinematics_from_joint_trig(trig.sin[i], trig.cos[i], self.offset_trig.get(i, g))
        })
    }

    /// [`Self::actuators`] with the joint angles' sines and cosines `trig` already computed.
    #[inline]
    fn actuators_at<T: Scalar>(
        &self,
        x: &PlantState<T, N>,
        command: &SVector<f64, N>,
        trig: &JointTrig<T, N>,
    ) -> ActuatorOutputs<T, N> {
        let spool = if self.has_valve_lag() {
            x.spool
        } else {
            command.map(T::c)
        };
        let inputs = ActuatorInputs {
            q: x.q,
            q_dot: x.q_dot,
            p_cap: x.p_cap,
            p_rod: x.p_rod,
            spool,
        };
        evaluate_actuators_at(
            &self.hydraulics,
            &self.options,
            &inputs,
            &self.cylinder_kinematics(trig),
        )
    }

    /// The state derivative `x' = f(t, x, u, T)` for valve command `u` (V, saturated inside)
    /// and disturbance torque `T` (N m) added to (1). Allocation-free; never fails (a
    /// non-finite input yields a non-finite derivative, which the simulator detects). Generic
    /// over the scalar: on dual numbers it gives the exact Jacobian ([`Self::jacobian`]).
    ///
    /// ```
    /// use diarc_core::JointVector;
    /// use diarc_core::plant::{Plant, PlantState};
    ///
    /// // The paper's plant held at rest against a 30 N m disturbance per joint: valves closed,
    /// // the lower chamber of each cylinder at 1 MPa, the other holding J^T PL = G(q0) - T.
    /// let plant = Plant::default_arm();
    /// let (q0, torque) = (JointVector::new(0.0, 0.35, -1.4), JointVector::repeat(30.0));
    /// let x0 = plant.equilibrium_state(&q0, &torque, 1.0e6)?;
    ///
    /// // With the valves closed (u = 0 V) nothing moves: q'' and the pressure rates vanish
    /// // to rounding (against g = 9.81 m/s^2 and the 6.9 MPa supply).
    /// let closed = JointVector::zeros();
    /// let rate = PlantState::from_vector(&plant.derivative(0.0, &x0.to_vector(), &closed, &torque));
    /// assert_eq!(rate.q, JointVector::zeros());
    /// assert!(rate.q_dot.amax() < 1e-9, "q'' = {}", rate.q_dot);
    /// assert!(rate.p_cap.amax() < 1e-3 && rate.p_rod.amax() < 1e-3);
    ///
    /// // Opening the boom valve by 1 V raises the boom: cap pressure up, rod pressure down.
    /// let open = JointVector::new(0.0, 1.0, 0.0);
    /// let rate = PlantState::from_vector(&plant.derivative(0.0, &x0.to_vector(), &open, &torque));
    /// assert!(rate.p_cap[1] > 0.0 && rate.p_rod[1] < 0.0);
    /// # Ok::<(), diarc_core::ModelError>(())
    /// ```
    pub fn derivative<T: Scalar>(
        &self,
        _t: f64,
        x: &SVector<T, S>,
        command: &SVector<f64, N>,
        disturbance: &SVector<f64, N>,
    ) -> SVector<T, S> {
        let s = PlantState::from_vector(x);
        let trig = JointTrig::new(&s.q);
        let act = self.actuators_at(&s, command, &trig);
        let tau = act.joint_torque + disturbance.map(T::c);
        let kin = forward_kinematics_from_trig(&self.arm, &trig);
        let q_ddot = forward_dynamics_at(&self.arm, &kin, &s.q_dot, &tau, T::c(self.payload_mass));
        let spool_rate = if self.has_valve_lag() {
            SVector::<T, N>::from_fn(|i, _| {
                crate::hydraulics::spool_rate(
                    &self.options,
                    self.hydraulics.input_saturation,
                    command[i],
                    s.spool[i],
                )
            })
        } else {
            SVector::<T, N>::zeros()
        };
        PlantState::<T, N> {
            q: s.q_dot,
            q_dot: q_ddot,
            p_cap: act.p_cap_rate,
            p_rod: act.p_rod_rate,
            spool: spool_rate,
        }
        .to_vector()
    }
}

impl Plant {
    /// The paper's plant: default arm and hydraulics, no optional effects, 20 kg payload.
    pub fn default_arm() -> Self {
        Self::new(
            ArmModel::default_arm(),
            HydraulicParams::default_arm(),
            PlantOptions::default(),
            20.0,
        )
        .expect("the embedded defaults are valid (tested)")
    }
}

impl Plant<4, 20> {
    /// The built-in excavator's plant (swing, boom, stick, bucket; `docs/model.md`, "The
    /// excavator"): its arm and hydraulics, no optional effects, the 360 kg payload of a heaped
    /// 0.2 m^3 bucket of moist earth.
    pub fn excavator() -> Self {
        Self::new(
            ArmModel::excavator(),
            HydraulicParams::excavator(),
            PlantOptions::default(),
            360.0,
        )
        .expect("the embedded excavator is valid (tested)")
    }
}

#[cfg(test)]
mod n_joint_tests;
#[cfg(test)]
mod tests;
