//! Step 2 in the overparametrised coordinates `beta` (23), and its regressor `phi3` (31): what
//! direct ARC needs to estimate `beta` from the Lyapunov function
//! `V = V3 + 1/2 beta~^T Gamma^-1 beta~`, `V3 = V2 + 1/2 I z3^T z3` (25).
//!
//! With `M = Mc + mL ML`, the polynomial coefficients (3)-(4) at `(q, q')` for `N` joints
//! (degrees `dI = min(N, 3)`, `dA = min(N - 1, 3)`, module `beta`):
//! `I = Ic + sum_k Is_k theta1^k` (k = 1..dI), `adjM = sum_m A_m theta1^m` (m = 0..dA), and
//! `Ct q' + Gt = adjM (C q' + G) = sum_k h_k theta1^k` (k = 0..dI) with `C q' + G = nc + nL theta1`,
//! `h_k = A_k nc + A_(k-1) nL` (`A_(dA+1) = A_-1 = 0`; for N >= 4 the `theta1^4` term `A3 nL`
//! vanishes, module `beta`); `dn = adjM theta2 = sum_m A_m theta1^m theta2` (22).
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
//! `phi3_(theta1^m theta2) = -Pv A_m` (m = 0..dA; an N x N block each), with `A_k = 0` for
//! `k > dA` (so for the paper's arm, N = 3, the `theta1^3` column has no `A_3 J^T PL`).
//! (The paper books `Ptheta theta^'` outside `phi3`; `theta^'` is known, so it is inside here.)

use nalgebra::{SMatrix, SVector};
use num_dual::Dual64;

use super::beta::{BetaVector, MAX_BETA, adj_degree, block_start, det_degree, embed_theta};
use super::desired_force::pld_velocity_jacobian;
use super::gains::DiarcGains;
use crate::arm::{PayloadSplit, adjugate_coefficients, determinant_coefficients};

/// `phi3` (31): N x [`MAX_BETA`] (zero past `beta`'s length), units N/s per unit of each
/// `beta` entry times the determinant's units.
pub(crate) type Phi3<const N: usize> = SMatrix<f64, N, MAX_BETA>;

/// What the direct-ARC adaptation function needs from one step of the law.
pub(crate) struct DirectArcSignals<'a, const N: usize = 3> {
    /// The model at `(q, q')` (real parts).
    pub split: &'a PayloadSplit<f64, N>,
    /// `theta1^ = beta^_1` (kg).
    pub theta1: f64,
    /// `C^(q, qr')` at `theta1^` (kg m^2/s).
    pub c_qr: &'a SMatrix<f64, N, N>,
    /// The guarded moment arms `J` (m/rad).
    pub moment_arm: SVector<f64, N>,
    /// `qr'` (rad/s), `qr''` (rad/s^2) (13).
    pub qr_dot: SVector<f64, N>,
    pub qr_ddot: SVector<f64, N>,
    /// The acceleration direction `q''^` of step 1's pass (rad/s^2) and the pass's `PLd'` (N/s).
    pub q_ddot_hat: SVector<f64, N>,
    pub pld_rate: SVector<f64, N>,
    /// `w = be (QLda - (A1^2/V1 + A2^2/V2) J q')` (N/s) from step 2.
    pub pl_rate_adaptive: SVector<f64, N>,
    /// `J^T PL` (N m).
    pub joint_torque: SVector<f64, N>,
    pub z2: SVector<f64, N>,
    pub z3: SVector<f64, N>,
}

/// The coefficients of `I`, `adjM` and `Ct q' + Gt` in `theta1` at one `(q, q')`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BetaModel<const N: usize = 3> {
    /// `[Ic, Is1, Is2, Is3]` (kg^N m^2N / kg^k, zero above `dI`) and their rates along `q'`
    /// (per second).
    det: [f64; 4],
    det_rate: [f64; 4],
    /// `[A0, A1, A2, A3]` (kg^(N-1) m^(2N-2) / kg^m, zero above `dA`).
    adj: [SMatrix<f64, N, N>; 4],
    /// `h_k`, k = 0..3 (N m times the adjugate's units, per kg^k; zero above `dI`).
    h: [SVector<f64, N>; 4],
}

impl<const N: usize> BetaModel<N> {
    /// From the model split at `(q, q')` whose derivative parts are the rates along `q'`
    /// (the controller's dual pass), and the joint rates `q'` (rad/s).
    pub fn new(split: &PayloadSplit<Dual64, N>, q_dot: &SVector<f64, N>) -> Self {
        let d = determinant_coefficients(&split.mc, &split.ml);
        let re = |m: &SMatrix<Dual64, N, N>| m.map(|x| x.re);
        let a = adjugate_coefficients(&re(&split.mc), &re(&split.ml));
        let nc = re(&split.cc) * q_dot + split.gc.map(|x| x.re);
        let nl = re(&split.cl) * q_dot + split.gl.map(|x| x.re);
        let adj = [a.adj_mc, a.adj_m1, a.adj_m2, a.adj_m3];
        let da = adj_degree(N);
        let h = std::array::from_fn(|k| {
            if k == 0 {
                adj[0] * nc
            } else if k <= da {
                adj[k] * nc + adj[k - 1] * nl
            } else if k == da + 1 {
                adj[k - 1] * nl
            } else {
                SVector::zeros()
            }
        });
        Self {
            det: [d.ic.re, d.is1.re, d.is2.re, d.is3.re],
            det_rate: [d.ic.eps, d.is1.eps, d.is2.eps, d.is3.eps],
            adj,
            h,
        }
    }

    /// `Ic = |Mc|`.
    pub fn det_links(&self) -> f64 {
        self.det[0]
    }

    /// `I^ = Ic + sum Is_k beta^_k`, floored at `Ic` (the true `I >= Ic` for `mL >= 0`).
    pub fn det(&self, beta: &BetaVector) -> f64 {
        let mut i = self.det[0];
        for k in 1..=det_degree(N) {
            i += self.det[k] * beta[k - 1];
        }
        i.max(self.det[0])
    }

    /// `I^' = Ic' + sum Is_k' beta^_k` at fixed `beta^` (per second).
    pub fn det_rate(&self, beta: &BetaVector) -> f64 {
        let r = &self.det_rate;
        let mut rate = r[0];
        for k in 1..=det_degree(N) {
            rate += r[k] * beta[k - 1];
        }
        rate
    }

    /// `I^ q''^ = adjM^ J^T PL - (Ct^ q' + Gt^) + dn^` (21) at `beta^`, `joint_torque = J^T PL`
    /// (N m).
    pub fn det_times_acceleration(
        &self,
        beta: &BetaVector,
        joint_torque: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        let a = &self.adj;
        let mut adj = a[0];
        for k in 1..=adj_degree(N) {
            adj += a[k] * beta[k - 1];
        }
        let mut n = self.h[0];
        for k in 1..=det_degree(N) {
            n += self.h[k] * beta[k - 1];
        }
        let block = |m: usize| beta.fixed_rows::<N>(block_start(N, m));
        let mut dn = a[0] * block(0);
        for m in 1..=adj_degree(N) {
            dn += a[m] * block(m);
        }
        adj * joint_torque - n + dn
    }

    /// `phi3` (31). `w = be (QLda - (A1^2/V1 + A2^2/V2) J q')` (N/s); `pld_rate_known` =
    /// `Pq q' + Ptheta theta^' + Pt` (N/s); `pv = dPLd/dq'` (N s/rad); `joint_torque = J^T PL`.
    pub fn phi3(
        &self,
        w: &SVector<f64, N>,
        pld_rate_known: &SVector<f64, N>,
        pv: &SMatrix<f64, N, N>,
        joint_torque: &SVector<f64, N>,
        z3: &SVector<f64, N>,
    ) -> Phi3<N> {
        let mut phi = Phi3::<N>::zeros();
        let s = w - pld_rate_known;
        for k in 1..=det_degree(N) {
            let a_tau = if k <= adj_degree(N) {
                self.adj[k] * joint_torque
            } else {
                SVector::zeros()
            };
            let col = s * self.det[k] + pv * (self.h[k] - a_tau) + z3 * (0.5 * self.det_rate[k]);
            phi.set_column(k - 1, &col);
        }
        for m in 0..=adj_degree(N) {
            phi.fixed_view_mut::<N, N>(0, block_start(N, m))
                .copy_from(&-(pv * self.adj[m]));
        }
        phi
    }

    /// The adaptation function of direct ARC in `beta` coordinates, as its two shares:
    /// step 1's `E phi2^T z2` with `phi2 = [-(ML qr'' + CL qr' + GL), I_N]` (17), and step 2's
    /// `phi3^T z3` (31), with `Pv` in closed form and `Pq q' + Ptheta theta^' + Pt` the pass's
    /// `PLd'` minus its `q''^` share. `P = N + 1` is the parameter count.
    #[inline(always)]
    pub fn adaptation_function<const P: usize>(
        &self,
        gains: &DiarcGains<N>,
        s: &DirectArcSignals<N>,
    ) -> (BetaVector, BetaVector) {
        let mut phi2 = SMatrix::<f64, N, P>::zeros();
        let sp = s.split;
        phi2.set_column(0, &-(sp.ml * s.qr_ddot + sp.cl * s.qr_dot + sp.gl));
        phi2.fixed_view_mut::<N, N>(0, 1).fill_with_identity();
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
