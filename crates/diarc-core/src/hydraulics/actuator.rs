//! The actuators of the `N` joints together: valve opening, flows (6)-(8), chamber pressure rates (5) and the
//! net rod force `F = PL - Ff + Fstop` with `PL = A1 P1 - A2 P2` (1), evaluated allocation-free
//! for the plant derivative. The joint torque is `J F` (N m), `J = dxL/dq` diagonal. Generic over
//! the scalar (`f64`, or dual numbers for the plant Jacobian).

use super::chamber::{ChamberInputs, leakage_flow, pressure_rates};
use super::cylinder::CylinderKinematics;
use super::options::PlantOptions;
use super::orifice::valve_flows;
use super::params::{HydraulicNumerics, HydraulicParams};
use nalgebra::SVector;

use crate::scalar::Scalar;

/// Clip a valve command `u` (V) to `[-u_max, u_max]` (V).
#[inline]
pub fn saturate_command<T: Scalar>(command: T, u_max: f64) -> T {
    command.clamp(T::c(-u_max), T::c(u_max))
}

/// Effective valve opening (V) of the spool position `xv` (V): saturated to `u_max`, then the
/// deadband `d` removed, `sign(xv) max(|xv| - d, 0)`; continuous and monotone.
#[inline]
pub fn valve_opening<T: Scalar>(spool: T, deadband: f64, u_max: f64) -> T {
    let x = saturate_command(spool, u_max);
    x.signum() * (x.abs() - T::c(deadband)).max(T::zero())
}

/// Spool rate `xv' = (sat(u) - xv) / tau` (V/s) of the first-order valve lag for the command
/// `u` (V); zero if the lag is off (`tau = 0`: the plant then uses `xv = sat(u)` directly).
#[inline]
pub fn spool_rate<T: Scalar>(options: &PlantOptions, u_max: f64, command: f64, spool: T) -> T {
    if options.valve_time_constant > 0.0 {
        (T::c(saturate_command(command, u_max)) - spool) / T::c(options.valve_time_constant)
    } else {
        T::zero()
    }
}

/// Rod friction force (N), acting against the rod velocity `xL'` (m/s): viscous
/// `b xL'` plus smoothed Coulomb `Fc tanh(xL'/v)`, whose level has the Stribeck excess
/// `(Fs - Fc) exp(-(xL'/v_st)^2)` when one is set. Subtract it from the rod force.
#[inline]
pub fn friction_force<T: Scalar>(options: &PlantOptions, velocity: T) -> T {
    let viscous = velocity.times(options.viscous_friction);
    if options.coulomb_friction == 0.0 && options.stribeck_friction == 0.0 {
        // No Coulomb term (the paper's plant): skip the tanh, `0 * tanh(..)` adds nothing.
        return viscous;
    }
    let sign = (velocity / T::c(options.coulomb_smoothing_velocity)).tanh();
    if options.stribeck_friction == 0.0 {
        return viscous + sign.times(options.coulomb_friction);
    }
    let r = velocity / T::c(options.stribeck_velocity);
    let level = (-(r * r)).exp().times(options.stribeck_friction) + T::c(options.coulomb_friction);
    viscous + sign * level
}

/// End-of-stroke force (N, positive extends) at extension `xL` (m) and rate `xL'` (m/s): a
/// spring-damper `k pen + c pen'` while the rod is beyond `[0, stroke]`, never pulling (it only
/// pushes the rod back inside), zero within the stroke.
#[inline]
pub fn end_stop_force<T: Scalar>(
    numerics: &HydraulicNumerics,
    stroke: f64,
    extension: T,
    rate: T,
) -> T {
    let (k, c) = (numerics.end_stop_stiffness, numerics.end_stop_damping);
    if extension < T::zero() {
        (extension.times(-k) - rate.times(c)).max(T::zero())
    } else if extension > T::c(stroke) {
        ((extension - T::c(stroke)).times(-k) - rate.times(c)).min(T::zero())
    } else {
        T::zero()
    }
}

/// Measured/integrated state the actuators of `N` joints need, in joint order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorInputs<T: Scalar = f64, const N: usize = 3> {
    /// Joint angles `q`, rad.
    pub q: SVector<T, N>,
    /// Joint rates `q'`, rad/s.
    pub q_dot: SVector<T, N>,
    /// Cap-chamber pressures `P1`, Pa.
    pub p_cap: SVector<T, N>,
    /// Rod-chamber pressures `P2`, Pa.
    pub p_rod: SVector<T, N>,
    /// Spool positions `xv`, V (the command itself if there is no valve lag).
    pub spool: SVector<T, N>,
}

/// Everything the plant needs (and a logger may want) from the actuators, in joint order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorOutputs<T: Scalar = f64, const N: usize = 3> {
    /// Extensions `xL`, m.
    pub extension: SVector<T, N>,
    /// Extension rates `xL' = J q'`, m/s.
    pub extension_rate: SVector<T, N>,
    /// Moment arms `J = dxL/dq`, m/rad.
    pub moment_arm: SVector<T, N>,
    /// Effective valve openings (saturation and deadband applied), V.
    pub opening: SVector<T, N>,
    /// Valve flows `Q1` into the cap chambers, m^3/s.
    pub flow_cap: SVector<T, N>,
    /// Valve flows `Q2` out of the rod chambers, m^3/s.
    pub flow_rod: SVector<T, N>,
    /// Internal leakage from cap to rod chamber, m^3/s.
    pub leakage: SVector<T, N>,
    /// Pressure forces `PL = A1 P1 - A2 P2`, N.
    pub pressure_force: SVector<T, N>,
    /// Net rod forces `PL - Ff + Fstop`, N (positive extends).
    pub rod_force: SVector<T, N>,
    /// Joint torques `J F`, N m (the `J^T (A1 P1 - A2 P2)` term of (1), plus friction and stops).
    pub joint_torque: SVector<T, N>,
    /// Cap-pressure rates `P1'`, Pa/s (5).
    pub p_cap_rate: SVector<T, N>,
    /// Rod-pressure rates `P2'`, Pa/s (5).
    pub p_rod_rate: SVector<T, N>,
}

impl<T: Scalar, const N: usize> Default for ActuatorOutputs<T, N> {
    fn default() -> Self {
        Self::zeros()
    }
}

impl<T: Scalar, const N: usize> ActuatorOutputs<T, N> {
    /// Every output zero.
    fn zeros() -> Self {
        let z = SVector::zeros();
        Self {
            extension: z,
            extension_rate: z,
            moment_arm: z,
            opening: z,
            flow_cap: z,
            flow_rod: z,
            leakage: z,
            pressure_force: z,
            rod_force: z,
            joint_torque: z,
            p_cap_rate: z,
            p_rod_rate: z,
        }
    }
}

/// Evaluate the actuators at `inputs`: forces (1), flows (6)-(8), pressure rates (5).
/// Allocation-free; never fails (non-finite inputs propagate as NaN).
pub fn evaluate_actuators<const N: usize>(
    params: &HydraulicParams<N>,
    options: &PlantOptions,
    inputs: &ActuatorInputs<f64, N>,
) -> ActuatorOutputs<f64, N> {
    let cylinders: [CylinderKinematics<f64>; N] =
        std::array::from_fn(|i| params.cylinders[i].geometry.kinematics(inputs.q[i]));
    evaluate_actuators_at(params, options, inputs, &cylinders)
}

/// [`evaluate_actuators`] with the cylinder kinematics at `inputs.q` already computed (the
/// plant derives them from the `sin_cos(q)` it shares with the arm kinematics).
#[inline(always)]
pub fn evaluate_actuators_at<T: Scalar, const N: usize>(
    params: &HydraulicParams<N>,
    options: &PlantOptions,
    inputs: &ActuatorInputs<T, N>,
    cylinders: &[CylinderKinematics<T>; N],
) -> ActuatorOutputs<T, N> {
    let mut out = ActuatorOutputs::zeros();
    for (i, kin) in cylinders.iter().enumerate() {
        let cyl = &params.cylinders[i];
        let (x, j) = (kin.extension, kin.moment_arm);
        let xd = j * inputs.q_dot[i];
        let (p1, p2) = (inputs.p_cap[i], inputs.p_rod[i]);
        let opening = valve_opening(
            inputs.spool[i],
            options.valve_deadband,
            params.input_saturation,
        );
        let (q1, q2) = valve_flows(params, cyl, p1, p2, opening);
        let leak = leakage_flow(options.internal_leakage, p1, p2);
        let chamber = ChamberInputs {
            extension: x,
            extension_rate: xd,
            p_cap: p1,
            p_rod: p2,
            flow_cap: q1,
            flow_rod: q2,
            leakage: leak,
        };
        let (r1, r2) = pressure_rates(cyl, params.bulk_modulus, &params.numerics, &chamber);
        let pl = p1.times(cyl.area_cap) - p2.times(cyl.area_rod);
        let force = pl - friction_force(options, xd)
            + end_stop_force(&params.numerics, cyl.geometry.stroke, x, xd);
        out.extension[i] = x;
        out.extension_rate[i] = xd;
        out.moment_arm[i] = j;
        out.opening[i] = opening;
        out.flow_cap[i] = q1;
        out.flow_rod[i] = q2;
        out.leakage[i] = leak;
        out.pressure_force[i] = pl;
        out.rod_force[i] = force;
        out.joint_torque[i] = j * force;
        out.p_cap_rate[i] = r1;
        out.p_rod_rate[i] = r2;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::JointVector;

    fn inputs() -> ActuatorInputs {
        ActuatorInputs {
            q: JointVector::new(0.0, 0.35, -1.4),
            q_dot: JointVector::zeros(),
            p_cap: JointVector::new(2e6, 2.5e6, 1e6),
            p_rod: JointVector::new(1e6, 1e6, 2e6),
            spool: JointVector::zeros(),
        }
    }

    #[test]
    fn closed_valve_at_rest_is_static() {
        let p = HydraulicParams::default_arm();
        let out = evaluate_actuators(&p, &PlantOptions::default(), &inputs());
        assert_eq!(out.p_cap_rate, JointVector::zeros());
        assert_eq!(out.p_rod_rate, JointVector::zeros());
        for i in 0..3 {
            let c = &p.cylinders[i];
            let pl = c.area_cap * inputs().p_cap[i] - c.area_rod * inputs().p_rod[i];
            assert_eq!(out.pressure_force[i], pl);
            assert_eq!(out.rod_force[i], pl);
            assert_eq!(out.joint_torque[i], out.moment_arm[i] * pl);
            assert!(out.extension[i] > 0.0 && out.extension[i] < c.geometry.stroke);
        }
    }

    #[test]
    fn opening_saturates_and_removes_deadband() {
        assert_eq!(valve_opening(12.0, 0.0, 10.0), 10.0);
        assert_eq!(valve_opening(-12.0, 0.5, 10.0), -9.5);
        assert_eq!(valve_opening(0.3, 0.5, 10.0), 0.0);
        assert_eq!(valve_opening(-0.3, 0.5, 10.0), 0.0);
        assert_eq!(valve_opening(2.0, 0.5, 10.0), 1.5);
        let o = PlantOptions {
            valve_time_constant: 0.01,
            ..PlantOptions::default()
        };
        assert_eq!(spool_rate(&o, 10.0, 20.0, 5.0), 500.0);
        assert_eq!(spool_rate(&PlantOptions::default(), 10.0, 20.0, 5.0), 0.0);
    }

    #[test]
    fn friction_opposes_motion() {
        let o = PlantOptions {
            viscous_friction: 1e3,
            coulomb_friction: 200.0,
            ..PlantOptions::default()
        };
        assert_eq!(friction_force(&o, 0.0), 0.0);
        let f = friction_force(&o, 0.1);
        assert!((f - (100.0 + 200.0 * 100f64.tanh())).abs() < 1e-9);
        assert_eq!(friction_force(&o, -0.1), -f);
        let mut inp = inputs();
        inp.q_dot = JointVector::new(0.1, 0.1, 0.1);
        let out = evaluate_actuators(&HydraulicParams::default_arm(), &o, &inp);
        for i in 0..3 {
            let loss = out.pressure_force[i] - out.rod_force[i];
            assert!(loss * out.extension_rate[i] > 0.0);
        }
    }

    /// The Stribeck excess adds `(Fs - Fc) exp(-(v/v_st)^2)` to the Coulomb level (closed
    /// form at three speeds): the full breakaway force just off zero, 1/e of the excess at
    /// `v_st`, nothing left at 10 `v_st`; odd in the velocity.
    #[test]
    fn stribeck_excess_falls_with_speed() {
        let o = PlantOptions {
            coulomb_friction: 150.0,
            stribeck_friction: 250.0,
            stribeck_velocity: 0.02,
            coulomb_smoothing_velocity: 1e-4,
            ..PlantOptions::default()
        };
        let tanh = |v: f64| (v / 1e-4).tanh();
        let near_zero = friction_force(&o, 2e-3);
        assert!((near_zero - (150.0 + 250.0 * (-0.01f64).exp()) * tanh(2e-3)).abs() < 1e-9);
        let at_vst = friction_force(&o, 0.02);
        assert!((at_vst - (150.0 + 250.0 / std::f64::consts::E)).abs() < 1e-9);
        let fast = friction_force(&o, 0.2);
        assert!((fast - 150.0).abs() < 1e-9 * 150.0);
        assert_eq!(friction_force(&o, -0.02), -at_vst);
        let bad = PlantOptions {
            stribeck_velocity: 0.0,
            ..o
        };
        let e = bad.validate(10.0).unwrap_err().to_string();
        assert!(e.contains("plant_options.stribeck_velocity"), "{e}");
    }

    #[test]
    fn end_stops_push_back_inside_only() {
        let n = HydraulicParams::default_arm().numerics;
        assert_eq!(end_stop_force(&n, 0.3, 0.1, 1.0), 0.0);
        assert_eq!(
            end_stop_force(&n, 0.3, -1e-3, 0.0),
            n.end_stop_stiffness * 1e-3
        );
        let f = end_stop_force(&n, 0.3, 0.301, 0.0);
        assert!((f + n.end_stop_stiffness * 1e-3).abs() < 1e-6, "{f}");
        // Leaving the stop fast: the damper would pull, the force is clipped to zero.
        assert_eq!(end_stop_force(&n, 0.3, -1e-4, 10.0), 0.0);
        assert_eq!(end_stop_force(&n, 0.3, 0.3001, -10.0), 0.0);
    }

    #[test]
    fn opening_valve_extends_cylinder() {
        let p = HydraulicParams::default_arm();
        let mut inp = inputs();
        inp.spool = JointVector::new(2.0, 2.0, 2.0);
        let out = evaluate_actuators(&p, &PlantOptions::default(), &inp);
        for i in 0..3 {
            assert!(out.flow_cap[i] > 0.0 && out.flow_rod[i] > 0.0);
            assert!(out.p_cap_rate[i] > 0.0 && out.p_rod_rate[i] < 0.0);
        }
    }
}
