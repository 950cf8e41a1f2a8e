//! The payload split of equation (2): every dynamics term as a link part plus the payload mass
//! `mL` (kg) times a per-kilogram part, computed in one kinematics pass.

use nalgebra::{SMatrix, SVector};
use num_dual::Dual64;

use super::dynamics::{
    link_coriolis, link_gravity, link_mass_matrix, payload_coriolis, payload_gravity,
    payload_mass_matrix,
};
use super::kinematics::{
    ArmKinematics, JointTrig, angular_velocities, forward_kinematics, forward_kinematics_from_trig,
    origin_rates, velocity_kinematics, velocity_kinematics_from_rates,
};
use super::kinematics_rate::kinematics_with_rates_from;
use super::model::ArmModel;
use crate::scalar::Scalar;

/// `M = mc + mL ml`, `C = cc + mL cl`, `G = gc + mL gl` at one `(q, q')`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PayloadSplit<T: Scalar = f64, const N: usize = 3> {
    /// `Mc`: link mass matrix (kg m^2).
    pub mc: SMatrix<T, N, N>,
    /// `ML = Jp^T Jp` (m^2).
    pub ml: SMatrix<T, N, N>,
    /// `Cc`: link Coriolis matrix (kg m^2/s).
    pub cc: SMatrix<T, N, N>,
    /// `CL = Jp^T Jp'` (m^2/s).
    pub cl: SMatrix<T, N, N>,
    /// `Gc`: link gravity torque (N m).
    pub gc: SVector<T, N>,
    /// `GL = -Jp^T g` (N m/kg).
    pub gl: SVector<T, N>,
}

impl<T: Scalar, const N: usize> PayloadSplit<T, N> {
    /// `M` at payload mass `mL` (kg).
    pub fn mass_matrix(&self, payload_mass: T) -> SMatrix<T, N, N> {
        self.mc + self.ml * payload_mass
    }
    /// `C` at payload mass `mL` (kg).
    pub fn coriolis_matrix(&self, payload_mass: T) -> SMatrix<T, N, N> {
        self.cc + self.cl * payload_mass
    }
    /// `G` at payload mass `mL` (kg).
    pub fn gravity(&self, payload_mass: T) -> SVector<T, N> {
        self.gc + self.gl * payload_mass
    }
}

/// Compute the payload split at `q` (rad), `qd` (rad/s).
pub fn payload_split<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> PayloadSplit<T, N> {
    payload_split_with_kinematics(model, q, qd).0
}

/// `(Cc, CL)` at the kinematics `kin` and joint rates `qd` (rad/s): both linear in `qd`.
pub(crate) fn coriolis_split<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    kin: &ArmKinematics<T, N>,
    qd: &SVector<T, N>,
) -> (SMatrix<T, N, N>, SMatrix<T, N, N>) {
    let vk = velocity_kinematics(model, kin, qd);
    (link_coriolis(model, kin, &vk), payload_coriolis(&vk))
}

/// [`payload_split`] and the forward kinematics it was computed from.
pub(crate) fn payload_split_with_kinematics<T: Scalar, const N: usize>(
    model: &ArmModel<N>,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> (PayloadSplit<T, N>, ArmKinematics<T, N>) {
    let kin = forward_kinematics(model, q);
    let vk = velocity_kinematics(model, &kin, qd);
    let split = PayloadSplit {
        mc: link_mass_matrix(model, &kin, &vk.jv),
        ml: payload_mass_matrix(&vk.jp),
        cc: link_coriolis(model, &kin, &vk),
        cl: payload_coriolis(&vk),
        gc: link_gravity(model, &kin),
        gl: payload_gravity(model, &vk.jp),
    };
    (split, kin)
}

/// The split at `(q, q')` (rad, rad/s) with the rates along `q'` at `q'' = 0` of the terms the
/// controller differentiates as derivative parts: `Mc`, `ML`, `Gc`, `GL`, what
/// [`payload_split_with_kinematics`] gives on the dual numbers `q + q' eps`, `q' + 0 eps`,
/// from one real velocity pass. `M' = C + C^T` (the Christoffel-consistent `C`, so `M' - 2C`
/// is skew), `GL' = -Jp'^T g` and `Gc'` over the closed-form kinematic rates
/// ([`kinematics_with_rates_from`], returned with the real kinematics at `q`). `Cc` and `CL` carry
/// zero derivative parts: step 1 needs only `C(q, q') qr'`, whose rate is one O(n) pass of
/// [`super::coriolis_product`] over those kinematic rates, not a dual-number matrix. `trig`
/// holds the sines and cosines of `q`, shared with the caller's cylinder kinematics.
pub(crate) fn payload_split_rate<const N: usize>(
    model: &ArmModel<N>,
    trig: &JointTrig<f64, N>,
    q_dot: &SVector<f64, N>,
) -> (
    PayloadSplit<Dual64, N>,
    ArmKinematics<f64, N>,
    ArmKinematics<Dual64, N>,
) {
    let kin = forward_kinematics_from_trig(model, trig);
    // One velocity pass for the real Jacobians and the kinematic rates alike.
    let omega = angular_velocities(&kin, q_dot);
    let origin_rate = origin_rates(&kin, &omega);
    let vk = velocity_kinematics_from_rates(model, &kin, &omega, &origin_rate);
    let kin_rate = kinematics_with_rates_from(model, &kin, &omega, &origin_rate, &vk.axis_rate);
    let cc = link_coriolis(model, &kin, &vk);
    let cl = payload_coriolis(&vk);
    // A mass matrix with its rate `C + C^T` as the derivative part.
    let with_rate = |m: SMatrix<f64, N, N>, c: &SMatrix<f64, N, N>| {
        SMatrix::from_fn(|r, k| Dual64::new(m[(r, k)], c[(r, k)] + c[(k, r)]))
    };
    let jp = SMatrix::<Dual64, 3, N>::from_fn(|r, k| Dual64::new(vk.jp[(r, k)], vk.jp_dot[(r, k)]));
    let split = PayloadSplit {
        mc: with_rate(link_mass_matrix(model, &kin, &vk.jv), &cc),
        ml: with_rate(payload_mass_matrix(&vk.jp), &cl),
        cc: cc.map(Dual64::from_re),
        cl: cl.map(Dual64::from_re),
        gc: link_gravity(model, &kin_rate),
        gl: payload_gravity(model, &jp),
    };
    (split, kin, kin_rate)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;
    use proptest::prelude::*;

    /// Largest entry of `a - b` against the largest entry of `b` (the split's entries differ
    /// by orders of magnitude and some vanish, so the scale is the whole matrix's).
    fn relative_gap<const R: usize>(
        a: &nalgebra::SMatrix<Dual64, R, 3>,
        b: &nalgebra::SMatrix<Dual64, R, 3>,
    ) -> (f64, f64) {
        let gap = |part: fn(&Dual64) -> f64| {
            let scale = b.iter().map(|x| part(x).abs()).fold(0.0, f64::max);
            let diff = a
                .iter()
                .zip(b.iter())
                .map(|(x, y)| (part(x) - part(y)).abs());
            diff.fold(0.0, f64::max) / scale.max(f64::MIN_POSITIVE)
        };
        (gap(|x| x.re), gap(|x| x.eps))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The closed-form rates equal the straightforward dual-number pass seeded
        /// `q + q' eps` (the oracle: every term differentiated by dual arithmetic), to 1e-12
        /// of each term's largest entry, value and rate; the kinematics are the real ones.
        #[test]
        fn split_rate_matches_the_dual_number_pass(
            q in (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64),
            w in (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64),
        ) {
            let model = ArmModel::default_arm();
            let (q, w) = (Vector3::new(q.0, q.1, q.2), Vector3::new(w.0, w.1, w.2));
            let (fast, kin, kin_rate) = payload_split_rate(&model, &JointTrig::new(&q), &w);
            let seeded = Vector3::from_fn(|i, _| Dual64::new(q[i], w[i]));
            let (oracle, kin_dual) =
                payload_split_with_kinematics(&model, &seeded, &w.map(Dual64::from_re));
            prop_assert_eq!(kin.payload, kin_dual.payload.map(|d| d.re));
            let (re, eps) = relative_gap(&kin_rate.payload.transpose(), &kin_dual.payload.transpose());
            prop_assert!(re == 0.0 && eps <= 1e-12, "payload point: value {:e}, rate {:e}", re, eps);
            for (name, a, b) in [("Mc", fast.mc, oracle.mc), ("ML", fast.ml, oracle.ml)] {
                let (re, eps) = relative_gap(&a, &b);
                prop_assert!(re <= 1e-12 && eps <= 1e-12, "{}: value {:e}, rate {:e}", name, re, eps);
            }
            // The Coriolis matrices' values; their rates are `coriolis_product`'s (tested there).
            for (name, a, b) in [("Cc", fast.cc, oracle.cc), ("CL", fast.cl, oracle.cl)] {
                let (re, eps) = relative_gap(&a, &b.map(|d| Dual64::from_re(d.re)));
                prop_assert!(re <= 1e-12 && eps == 0.0, "{}: value {:e}, rate {:e}", name, re, eps);
            }
            for (name, a, b) in [("Gc", fast.gc, oracle.gc), ("GL", fast.gl, oracle.gl)] {
                let (re, eps) = relative_gap(&a.transpose(), &b.transpose());
                prop_assert!(re <= 1e-12 && eps <= 1e-12, "{}: value {:e}, rate {:e}", name, re, eps);
            }
        }
    }
}
