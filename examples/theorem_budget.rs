//! Theorem 1A's budget along runs: for each line of a plan file (a scenario, built-in name or
//! file, then `path=value` overrides; `#` comments), run it and print the Theorem 1A figures
//! (`Metrics::theorem_1a`), the targets of docs/excavator.md, and where the budget goes:
//! per joint the measured `max |d_i|` of `d = -phi2 theta~ + T~` (18)(i), the box bound `h2_i`
//! (`sum_j |phi2_ij| (max_j - min_j)` along the reference plus `max |T~_i|`), the worst
//! (18)(i) term per joint, `V3`'s z2 and z3 parts at the end, and the step-2 residual of
//! `V3' = -z2^T K2 z2 - Ic z3^T K3 z3 + (18)(i) + (32)(i)` (finite difference of `V3`).
//!
//! `cargo run --release --example theorem_budget -- PLAN [CSV]` (the CSV: a trace of the
//! first line: t, V3 parts, bound, the (18)(i) terms per joint). A plan line, e.g.
//! `excavator-constant controller.gains.ks3=10.0 controller.gains.eps3=1e5` (the figures of
//! docs/excavator.md, "Theorem 1A", came from such lines).

// Per-joint formulas over several arrays read clearer by index (as in diarc-core).
#![allow(clippy::needless_range_loop)]

use std::io::Write;

use diarc::core::arm::{determinant, payload_split};
use diarc::core::hydraulics::moment_arms;
use diarc::core::sizes::{Joints, ParamSize, StateSize};
use diarc::sim::disturbance::DisturbanceSpec;
use diarc::sim::{AnyScenario, RunResult, Scenario, Simulation};
use nalgebra::{SMatrix, SVector};

type Error = Box<dyn std::error::Error>;

fn main() -> Result<(), Error> {
    let args: Vec<String> = std::env::args().collect();
    let plan = std::fs::read_to_string(args.get(1).ok_or("usage: theorem_budget PLAN [CSV]")?)?;
    let mut csv = args.get(2).cloned();
    for line in plan.lines().map(str::trim) {
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut words = line.split_whitespace();
        let spec = words.next().ok_or("empty line")?;
        let overrides: Vec<(&str, &str)> = words
            .map(|w| w.split_once('=').ok_or("override without ="))
            .collect::<Result<_, _>>()?;
        println!("\n## {line}");
        match AnyScenario::builtin_or_file(spec)? {
            AnyScenario::J2(s) => analyse::<2, 10, 3>(s, &overrides, csv.take())?,
            AnyScenario::J3(s) => analyse::<3, 15, 4>(s, &overrides, csv.take())?,
            AnyScenario::J4(s) => analyse::<4, 20, 5>(s, &overrides, csv.take())?,
            _ => return Err("2, 3 or 4 joints".into()),
        }
    }
    Ok(())
}

fn analyse<const N: usize, const S: usize, const P: usize>(
    mut s: Scenario<N, P>,
    overrides: &[(&str, &str)],
    csv: Option<String>,
) -> Result<(), Error>
where
    Joints<N>: StateSize<S> + ParamSize<P>,
{
    s.apply_overrides(overrides.iter().copied())?;
    let plant = s.plant::<S>()?;
    let r: RunResult<N, P> = Simulation::new(s.clone())?.run_scenario(&mut ())?;
    let m = &r.metrics;
    let t = m.theorem_1a.ok_or("no Theorem 1A check")?;
    println!(
        "outcome {:?}; theorem: max ratio {:.4} at {:.3} s, within {:.2} %, final {:.4}; \
         (18)(i) max {:.4e} / eps2 {:.3e}; lV {:.4} 1/s, epsV {:.3e}, V3(0) {:.3e}, V3 max {:.3e}",
        r.outcome,
        t.max_ratio,
        t.worst_time,
        100.0 * t.fraction_within,
        t.final_ratio,
        t.condition_18_max,
        t.eps2,
        t.lambda_v,
        t.eps_v,
        t.v3_initial,
        t.v3_max
    );
    targets(&r);
    budget(&s, &plant, &r, t, csv)
}

fn targets<const N: usize, const P: usize>(r: &RunResult<N, P>) {
    let m = &r.metrics;
    let end = m.simulated_time;
    let mut late = [0.0_f64; N];
    let mut saturated = 0;
    for s in r.record.samples() {
        if s.t >= end - 2.0 - 1e-9 {
            for (w, z) in late.iter_mut().zip(s.z1.iter()) {
                *w = w.max(z.abs());
            }
        }
        saturated += usize::from(s.t > 0.01 && s.u.amax() >= 10.0);
    }
    let mrad = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{:.3}", x * 1e3))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    let errors: Vec<String> = m
        .theta_error_relative_final
        .iter()
        .map(|e| format!("{:+.2}", e * 100.0))
        .collect();
    println!(
        "targets: max |z1| {} mrad; last 2 s {} mrad; saturated after 10 ms {saturated}; \
         final errors {} %",
        mrad(m.max_abs_z1.as_slice()),
        mrad(&late),
        errors.join(" / ")
    );
}

/// Per-sample quantities of the check.
struct Point<const N: usize> {
    t: f64,
    v3_z2: f64,
    v3_z3: f64,
    /// The (18)(i) terms `z2_i (J_i PLds_i + d_i)`.
    c18: [f64; N],
    /// `z2^T K2 z2 + Ic z3^T K3 z3` (the dissipation the bound counts on).
    dissipation: f64,
    /// `z3` (N).
    z3: [f64; N],
}

fn budget<const N: usize, const S: usize, const P: usize>(
    s: &Scenario<N, P>,
    plant: &diarc::core::plant::Plant<N, S>,
    r: &RunResult<N, P>,
    t: diarc::sim::Theorem1a,
    csv: Option<String>,
) -> Result<(), Error>
where
    Joints<N>: StateSize<S> + ParamSize<P>,
{
    let g = &s.controller.gains;
    let k1 = SVector::<f64, N>::from(g.k1);
    let geometry = plant.hydraulics.geometry();
    let bounds = &s.controller.estimator.bounds;
    let width: [f64; P] = std::array::from_fn(|j| bounds.max[j] - bounds.min[j]);
    let mut h2_box = [0.0_f64; N];
    let mut d_max = [0.0_f64; N];
    let mut t_err_max = [0.0_f64; N];
    let mut points = Vec::with_capacity(r.record.samples().len());
    let w3: [f64; N] = match &s.disturbance {
        DisturbanceSpec::Gaussian {
            sigma, clip_sigmas, ..
        } => sigma.map(|x| x * clip_sigmas),
        _ => [0.0; N],
    };
    let mut white_budget = (0.0_f64, 0.0_f64);
    for sm in r.record.samples() {
        let d = &sm.diagnostics;
        let split = payload_split(&plant.arm, &sm.q, &sm.q_dot);
        let mass = split.mass_matrix(sm.theta_true[0]);
        let reference = s.trajectory.reference(sm.t);
        let qr_dot = reference.qd_dot - k1.component_mul(&(sm.q - reference.qd));
        let qr_ddot = reference.qd_ddot - k1.component_mul(&(sm.q_dot - reference.qd_dot));
        let mut phi2 = SMatrix::<f64, N, P>::zeros();
        phi2.set_column(0, &-(split.ml * qr_ddot + split.cl * qr_dot + split.gl));
        phi2.fixed_view_mut::<N, N>(0, 1).fill_with_identity();
        let tn = sm.theta_true.fixed_rows::<N>(1).into_owned();
        let t_err = sm.disturbance - tn;
        let dist = -phi2 * (d.theta_hat - sm.theta_true) + t_err;
        let robust = moment_arms(&geometry, &sm.q).component_mul(&d.pld_robust);
        // The box bound along the reference (qr = qd): phi2 at (qd, qd').
        let split_d = payload_split(&plant.arm, &reference.qd, &reference.qd_dot);
        let phi_l = -(split_d.ml * reference.qd_ddot + split_d.cl * reference.qd_dot + split_d.gl);
        let mut c18 = [0.0; N];
        for i in 0..N {
            t_err_max[i] = t_err_max[i].max(t_err[i].abs());
            d_max[i] = d_max[i].max(dist[i].abs());
            h2_box[i] = h2_box[i].max(phi_l[i].abs() * width[0] + width[1 + i]);
            c18[i] = d.z2[i] * (robust[i] + dist[i]);
        }
        // The white part w of T~ enters (32)(i) through (I PLd')u = I Pv (q'' - q''^), with
        // J Pv = -M diag(k1) + C(q, qr') - diag(K2 + Ks2) (desired_force.rs) and
        // q'' - q''^ = M^-1 w: budget sum_i I (|Pv M^-1| w3)_i^2 / (4 ks3), w3 = clip sigma.
        let c_r = payload_split(&plant.arm, &sm.q, &qr_dot).coriolis_matrix(sm.theta_true[0]);
        let mut jpv = -mass * SMatrix::<f64, N, N>::from_diagonal(&k1) + c_r;
        for i in 0..N {
            jpv[(i, i)] -= g.k2[i] + g.ks2[i];
        }
        let j = moment_arms(&geometry, &sm.q);
        let pv_minv = SMatrix::<f64, N, N>::from_fn(|a, b| jpv[(a, b)] / j[a])
            * mass.try_inverse().expect("M is positive definite");
        let h3 = pv_minv.abs() * SVector::<f64, N>::from(w3);
        let det_m = determinant(&mass);
        let w_budget = det_m * h3.norm_squared() / (4.0 * g.ks3);
        if w_budget > white_budget.0 {
            white_budget = (w_budget, sm.t);
        }
        let ic = determinant(&split.mc);
        let dissipation = (0..N)
            .map(|i| g.k2[i] * d.z2[i].powi(2) + ic * g.k3[i] * d.z3[i].powi(2))
            .sum();
        points.push(Point {
            t: sm.t,
            v3_z2: 0.5 * d.z2.dot(&(mass * d.z2)),
            v3_z3: 0.5 * determinant(&mass) * d.z3.dot(&d.z3),
            c18,
            dissipation,
            z3: d.z3.into(),
        });
    }
    for i in 0..N {
        h2_box[i] += t_err_max[i];
    }
    // The arm's scales at qd(0): I = |M| with the true payload, M's diagonal, the cylinder
    // force Ps A1 and the torque capacity Ps A1 |J|.
    let r0 = s.trajectory.reference(0.0);
    let split0 = payload_split(&plant.arm, &r0.qd, &r0.qd_dot);
    let m0 = split0.mass_matrix(s.truth.payload_mass);
    let j0 = moment_arms(&geometry, &r0.qd);
    let ps = s.hydraulics.supply_pressure;
    let force: [f64; N] = std::array::from_fn(|i| ps * s.hydraulics.cylinders[i].area_cap);
    let capacity: [f64; N] = std::array::from_fn(|i| force[i] * j0[i].abs());
    println!(
        "scales at qd(0): I {:.4e}, Ic {:.4e}, M diag {}, Ps A1 {} N, Ps A1 |J| {} N m",
        determinant(&m0),
        determinant(&split0.mc),
        (0..N)
            .map(|i| format!("{:.1}", m0[(i, i)]))
            .collect::<Vec<_>>()
            .join(" / "),
        force.map(|x| format!("{x:.0}")).join(" / "),
        capacity.map(|x| format!("{x:.0}")).join(" / ")
    );
    let strict: f64 = (0..N).map(|i| h2_box[i].powi(2) / (4.0 * g.ks2[i])).sum();
    let measured: f64 = (0..N).map(|i| d_max[i].powi(2) / (4.0 * g.ks2[i])).sum();
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.4e}"))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    println!(
        "(18): max |d_i| {} N m; box h2_i {} N m; max |T~_i| {} N m; \
         sum h2_i^2/(4 Ks2_i): box {strict:.4e} W, measured d {measured:.4e} W",
        list(&d_max),
        list(&h2_box),
        list(&t_err_max)
    );
    println!(
        "(32)(i) budget of the white disturbance (3 sigma) with ks3 = {}: {:.4e} at {:.3} s",
        g.ks3, white_budget.0, white_budget.1
    );
    report_points(&points, t, g.eps2, g.eps3);
    if let Some(path) = csv {
        write_csv(&path, &points, t)?;
    }
    Ok(())
}

fn bound(t: diarc::sim::Theorem1a, t0: f64, time: f64) -> f64 {
    let decay = (-t.lambda_v * (time - t0)).exp();
    decay * t.v3_initial + t.eps_v / t.lambda_v * (1.0 - decay)
}

fn report_points<const N: usize>(p: &[Point<N>], t: diarc::sim::Theorem1a, eps2: f64, eps3: f64) {
    let t0 = p[0].t;
    let sum18 = |q: &Point<N>| q.c18.iter().sum::<f64>();
    let worst18 = p
        .iter()
        .max_by(|a, b| sum18(a).total_cmp(&sum18(b)))
        .expect("samples");
    let above: usize = p.iter().filter(|q| sum18(q) > eps2).count();
    let mut per_joint_max = [f64::NEG_INFINITY; N];
    for q in p {
        for i in 0..N {
            per_joint_max[i] = per_joint_max[i].max(q.c18[i]);
        }
    }
    println!(
        "(18)(i): worst {:.4e} W at {:.3} s, terms there {:?}; per-joint max {:?}; \
         {above} samples above eps2",
        sum18(worst18),
        worst18.t,
        worst18.c18.map(|x| (x * 10.0).round() / 10.0),
        per_joint_max.map(|x| (x * 10.0).round() / 10.0)
    );
    // Step-2 residual: (32)(i) = V3' + dissipation - (18)(i), by a backward difference.
    let (mut r32_max, mut r32_time, mut above3) = (f64::NEG_INFINITY, 0.0, 0usize);
    for w in p.windows(2) {
        let dv = (w[1].v3_z2 + w[1].v3_z3 - w[0].v3_z2 - w[0].v3_z3) / (w[1].t - w[0].t);
        let r32 = dv + w[0].dissipation - sum18(&w[0]);
        above3 += usize::from(r32 > eps3);
        if r32 > r32_max {
            (r32_max, r32_time) = (r32, w[0].t);
        }
    }
    let last = p.last().expect("samples");
    let worst_ratio = p
        .iter()
        .max_by(|a, b| {
            let ra = (a.v3_z2 + a.v3_z3) / bound(t, t0, a.t);
            let rb = (b.v3_z2 + b.v3_z3) / bound(t, t0, b.t);
            ra.total_cmp(&rb)
        })
        .expect("samples");
    let first_out = p
        .iter()
        .find(|q| q.v3_z2 + q.v3_z3 > bound(t, t0, q.t))
        .map_or(f64::NAN, |q| q.t);
    println!(
        "(32)(i) residual: max {r32_max:.4e} at {r32_time:.3} s; {above3} samples above eps3 \
         {eps3:.3e}; V3 parts z2 / z3: at the worst ratio ({:.3} s) {:.4e} / {:.4e}, bound \
         {:.4e}; at the end {:.4e} / {:.4e}, bound {:.4e}; ultimate epsV/lV {:.4e}; first \
         out of the bound at {first_out:.3} s",
        worst_ratio.t,
        worst_ratio.v3_z2,
        worst_ratio.v3_z3,
        bound(t, t0, worst_ratio.t),
        last.v3_z2,
        last.v3_z3,
        bound(t, t0, last.t),
        t.eps_v / t.lambda_v
    );
    println!(
        "z3 (N) at the worst ratio {:?}, at the end {:?}",
        worst_ratio.z3.map(|x| (x * 100.0).round() / 100.0),
        last.z3.map(|x| (x * 100.0).round() / 100.0)
    );
    // Where the ratio is above 1: per second of the run, the share of samples out.
    let mut out = vec![(0usize, 0usize); last.t.ceil() as usize + 1];
    for q in p {
        let k = q.t as usize;
        out[k].1 += 1;
        out[k].0 += usize::from(q.v3_z2 + q.v3_z3 > bound(t, t0, q.t));
    }
    let shares: Vec<String> = out
        .iter()
        .filter(|o| o.1 > 0)
        .map(|o| format!("{:.0}", 100.0 * o.0 as f64 / o.1 as f64))
        .collect();
    println!("out of the bound per second (%): {}", shares.join(" "));
}

fn write_csv<const N: usize>(
    path: &str,
    p: &[Point<N>],
    t: diarc::sim::Theorem1a,
) -> Result<(), Error> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    let t0 = p[0].t;
    write!(f, "t,v3_z2,v3_z3,bound")?;
    for i in 0..N {
        write!(f, ",c18_{i}")?;
    }
    writeln!(f)?;
    for q in p {
        write!(
            f,
            "{},{:e},{:e},{:e}",
            q.t,
            q.v3_z2,
            q.v3_z3,
            bound(t, t0, q.t)
        )?;
        for c in q.c18 {
            write!(f, ",{c:e}")?;
        }
        writeln!(f)?;
    }
    Ok(())
}
