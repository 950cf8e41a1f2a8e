//! Step 2 in the overparametrised coordinates `beta` (23), and its regressor `phi3` (31): what
//! direct ARC needs to estimate `beta` from the Lyapunov function
//! `V = V3 + 1/2 beta~^T Gamma^-1 beta~`, `V3 = V2 + 1/2 I z3^T z3` (25).
//!
//! With `M = Mc + mL ML`, the polynomial coefficients (3)-(4) at `(q, q')`:
//! `I = Ic + sum_k Is_k theta1^k` (k = 1..3), `adjM = A0 + A1 theta1 + A2 theta1^2`, and
//! `Ct q' + Gt = adjM (C q' + G) = sum_k h_k theta1^k` (k = 0..3) with `C q' + G = nc + nL theta1`,
//! `h_k = A_k nc + A_(k-1) nL` (`A_3 = A_-1 = 0`); `dn = adjM theta2 = sum_m A_m theta1^m theta2` (22).
//! Each is linear in `beta`. The controller evaluates them at `beta^`:
//! `I^ q''^ = adjM^ J^T PL - (Ct^ q' + Gt^) + dn^` is the acceleration direction of the
//! `(I PLd')c` pass (27), `I^` and `I^' = Ic' + sum Is_k' beta^_k` enter (29).
//!
//! Derivation of `phi3` (x~ = x^ - x). With `Pq, Pv, Ptheta, Pt` the partials of `PLd` in
//! `q, q', theta^, t` (24) and `I q'' = adjM J^T PL - Ct q' - Gt + dn` (21) (`d~ = 0`):
//! `I PLd' = (I PLd')c - (Pq q' + Ptheta theta^' + Pt) sum_k Is_k beta~_k
//!          - Pv [sum_(k<=2) A_k J^T PL beta~_k - sum_k h_k beta~_k + sum_m A_m beta~_(theta1^m theta2)]`,
//! `I PL' = I be (QLda - (A1^2/V1 + A2^2/V2) J q') + I be QLds` (24) with
//! `I be (QLda - ...) = [-J z2 + (I PLd')c - 1/2 I^' z3 - Ic K3 z3] - sum_k Is_k beta~_k w`,
//! `w = be (QLda - (A1^2/V1 + A2^2/V2) J q')` (N/s), and `1/2 (I' - I^') z3 = -1/2 sum_k Is_k' beta~_k z3`.
//! In (25) the `(I PLd')c` and `J z2` terms cancel, leaving (30):
//! `V3' = V2'|z3=0 + z3^T (I be QLds - phi3 beta~) - z3^T Ic K3 z3` with the columns (31)
//! `phi3_k = Is_k (w - Pq q' - Ptheta theta^' - Pt) + Pv (h_k - A_k J^T PL) + 1/2 Is_k' z3` (k = 1..3),
//! `phi3_(theta1^m theta2) = -Pv A_m` (m = 0, 1, 2; a 3 x 3 block each).
//! (The paper books `Ptheta theta^'` outside `phi3`; `theta^'` is known, so it is inside here.)

use nalgebra::{Matrix3, Matrix3x4, SMatrix, Vector3};
use num_dual::Dual64;

use super::beta::{BetaVector, N_BETA, embed_theta};
use super::desired_force::pld_velocity_jacobian;
use super::gains::DiarcGains;
use crate::arm::{PayloadSplit, adjugate_coefficients, determinant_coefficients};

/// `phi3` (31): 3 x 12, units N/s per unit of each `beta` entry times the determinant's units.
pub(crate) type Phi3 = SMatrix<f64, 3, N_BETA>;

/// What the direct-ARC adaptation function needs from one step of the law.
pub(crate) struct DirectArcSignals<'a> {
    /// The model at `(q, q')` (real parts).
    pub split: &'a PayloadSplit<f64>,
    /// `theta1^ = beta^_1` (kg).
    pub theta1: f64,
    /// `C^(q, qr')` at `theta1^` (kg m^2/s).
    pub c_qr: &'a Matrix3<f64>,
    /// The guarded moment arms `J` (m/rad).
    pub moment_arm: Vector3<f64>,
    /// `qr'` (rad/s), `qr''` (rad/s^2) (13).
    pub qr_dot: Vector3<f64>,
    pub qr_ddot: Vector3<f64>,
    /// The acceleration direction `q''^` of step 1's pass (rad/s^2) and the pass's `PLd'` (N/s).
    pub q_ddot_hat: Vector3<f64>,
    pub pld_rate: Vector3<f64>,
    /// `w = be (QLda - (A1^2/V1 + A2^2/V2) J q')` (N/s) from step 2.
    pub pl_rate_adaptive: Vector3<f64>,
    /// `J^T PL` (N m).
    pub joint_torque: Vector3<f64>,
    pub z2: Vector3<f64>,
    pub z3: Vector3<f64>,
}

/// The coefficients of `I`, `adjM` and `Ct q' + Gt` in `theta1` at one `(q, q')`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BetaModel {
    /// `[Ic, Is1, Is2, Is3]` (kg^3 m^6 / kg^k) and their rates along `q'` (per second).
    det: [f64; 4],
    det_rate: [f64; 4],
    /// `[A0, A1, A2]` (kg^2 m^4 / kg^m).
    adj: [Matrix3<f64>; 3],
    /// `h_k`, k = 0..3 (N m kg^2 m^4 / kg^k).
    h: [Vector3<f64>; 4],
}

impl BetaModel {
    /// From the model split at `(q, q')` whose derivative parts are the rates along `q'`
    /// (the controller's dual pass), and the joint rates `q'` (rad/s).
    pub fn new(split: &PayloadSplit<Dual64>, q_dot: &Vector3<f64>) -> Self {
        let d = determinant_coefficients(&split.mc, &split.ml);
        let re = |m: &Matrix3<Dual64>| m.map(|x| x.re);
        let a = adjugate_coefficients(&re(&split.mc), &re(&split.ml));
        let nc = re(&split.cc) * q_dot + split.gc.map(|x| x.re);
        let nl = re(&split.cl) * q_dot + split.gl.map(|x| x.re);
        Self {
            det: [d.ic.re, d.is1.re, d.is2.re, d.is3.re],
            det_rate: [d.ic.eps, d.is1.eps, d.is2.eps, d.is3.eps],
            adj: [a.adj_mc, a.adj_m1, a.adj_m2],
            h: [
                a.adj_mc * nc,
                a.adj_m1 * nc + a.adj_mc * nl,
                a.adj_m2 * nc + a.adj_m1 * nl,
                a.adj_m2 * nl,
            ],
        }
    }

    /// `Ic = |Mc|`.
    pub fn det_links(&self) -> f64 {
        self.det[0]
    }

    /// `I^ = Ic + sum Is_k beta^_k`, floored at `Ic` (the true `I >= Ic` for `mL >= 0`).
    pub fn det(&self, beta: &BetaVector) -> f64 {
        let i = self.det[0] + self.det[1] * beta[0] + self.det[2] * beta[1] + self.det[3] * beta[2];
        i.max(self.det[0])
    }

    /// `I^' = Ic' + sum Is_k' beta^_k` at fixed `beta^` (per second).
    pub fn det_rate(&self, beta: &BetaVector) -> f64 {
        let r = &self.det_rate;
        r[0] + r[1] * beta[0] + r[2] * beta[1] + r[3] * beta[2]
    }

    /// `I^ q''^ = adjM^ J^T PL - (Ct^ q' + Gt^) + dn^` (21) at `beta^`, `joint_torque = J^T PL`
    /// (N m).
    pub fn det_times_acceleration(
        &self,
        beta: &BetaVector,
        joint_torque: &Vector3<f64>,
    ) -> Vector3<f64> {
        let [a0, a1, a2] = &self.adj;
        let adj = a0 + a1 * beta[0] + a2 * beta[1];
        let n = self.h[0] + self.h[1] * beta[0] + self.h[2] * beta[1] + self.h[3] * beta[2];
        let dn = a0 * beta.fixed_rows::<3>(3)
            + a1 * beta.fixed_rows::<3>(6)
            + a2 * beta.fixed_rows::<3>(9);
        adj * joint_torque - n + dn
    }

    /// `phi3` (31). `w = be (QLda - (A1^2/V1 + A2^2/V2) J q')` (N/s); `pld_rate_known` =
    /// `Pq q' + Ptheta theta^' + Pt` (N/s); `pv = dPLd/dq'` (N s/rad); `joint_torque = J^T PL`.
    pub fn phi3(
        &self,
        w: &Vector3<f64>,
        pld_rate_known: &Vector3<f64>,
        pv: &Matrix3<f64>,
        joint_torque: &Vector3<f64>,
        z3: &Vector3<f64>,
    ) -> Phi3 {
        let mut phi = Phi3::zeros();
        let s = w - pld_rate_known;
        for k in 1..4 {
            let a_tau = if k < 3 {
                self.adj[k] * joint_torque
            } else {
                Vector3::zeros()
            };
            let col = s * self.det[k] + pv * (self.h[k] - a_tau) + z3 * (0.5 * self.det_rate[k]);
            phi.set_column(k - 1, &col);
        }
        for (m, a) in self.adj.iter().enumerate() {
            phi.fixed_view_mut::<3, 3>(0, 3 + 3 * m)
                .copy_from(&-(pv * a));
        }
        phi
    }

    /// The adaptation function of direct ARC in `beta` coordinates, as its two shares:
    /// step 1's `E phi2^T z2` with `phi2 = [-(ML qr'' + CL qr' + GL), I3]` (17), and step 2's
    /// `phi3^T z3` (31), with `Pv` in closed form and `Pq q' + Ptheta theta^' + Pt` the pass's
    /// `PLd'` minus its `q''^` share.
    #[inline(always)]
    pub fn adaptation_function(
        &self,
        gains: &DiarcGains,
        s: &DirectArcSignals,
    ) -> (BetaVector, BetaVector) {
        let mut phi2 = Matrix3x4::zeros();
        let sp = s.split;
        phi2.set_column(0, &-(sp.ml * s.qr_ddot + sp.cl * s.qr_dot + sp.gl));
        phi2.fixed_view_mut::<3, 3>(0, 1).fill_with_identity();
        let pv = pld_velocity_jacobian(gains, &sp.mass_matrix(s.theta1), s.c_qr, &s.moment_arm);
        let pld_rate_known = s.pld_rate - pv * s.q_ddot_hat;
        let phi3 = self.phi3(
            &s.pl_rate_adaptive,
            &pld_rate_known,
            &pv,
            &s.joint_torque,
            &s.z3,
        );
        (
            embed_theta(&(phi2.transpose() * s.z2)),
            phi3.transpose() * s.z3,
        )
    }
}
