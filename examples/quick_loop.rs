use ::diarc::core::JointVector;
use ::diarc::core::control::{
    Controller, ControllerKind, ControllerSettings, Measurement, Trajectory,
};
use ::diarc::core::plant::{Plant, PlantState};
use ::diarc::sim::integrator::rk4_step;

fn main() {
    let kind = std::env::args().nth(1).unwrap_or("diarc".into());
    let ts: f64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(1e-3);
    let plant = Plant::default_arm();
    let mut settings = ControllerSettings {
        sample_time: ts,
        ..Default::default()
    };
    settings.kind = match kind.as_str() {
        "robust" => ControllerKind::Robust,
        "pid" => ControllerKind::Pid,
        "direct_arc" => ControllerKind::DirectArc,
        _ => ControllerKind::Diarc,
    };
    if let Ok(g) = std::env::var("GAMMA") {
        let v: Vec<f64> = g.split(',').map(|x| x.parse().unwrap()).collect();
        settings.gradient.gamma = [v[0], v[1], v[2], v[3]];
    }
    if let Ok(g) = std::env::var("PID") {
        let v: Vec<f64> = g.split(',').map(|x| x.parse().unwrap()).collect();
        settings.pid.kp = [v[0]; 3];
        settings.pid.ki = [v[1]; 3];
        settings.pid.kd = [v[2]; 3];
        settings.pid.kff = [v[3]; 3];
    }
    let mut ctrl = settings.build(&plant.arm, &plant.hydraulics).unwrap();
    let traj = Trajectory::default();
    let dist = JointVector::repeat(30.0);
    let r0 = traj.reference(0.0);
    let mut x = plant
        .equilibrium_state(&r0.qd, &dist, 1e6)
        .unwrap()
        .to_vector();
    let sub = (ts / 1e-4).round() as usize;
    let h = ts / sub as f64;
    let n = (10.0 / ts).round() as usize;
    let mut maxz = JointVector::zeros();
    let mut maxz_late = JointVector::zeros();
    let mut maxu = JointVector::zeros();
    let t0 = std::time::Instant::now();
    for k in 0..n {
        let t = k as f64 * ts;
        let s = PlantState::from_vector(&x);
        let m = Measurement {
            q: s.q,
            q_dot: s.q_dot,
            p_cap: s.p_cap,
            p_rod: s.p_rod,
        };
        let r = traj.reference(t);
        let out = ctrl.step(&m, &r, t);
        let z = (s.q - r.qd).abs();
        maxz = maxz.sup(&z);
        if t > 8.0 {
            maxz_late = maxz_late.sup(&z);
        }
        maxu = maxu.sup(&out.command.abs());
        if k % 1000 == 0 || k < 5 {
            println!(
                "t={t:.3} z1={:.2e} {:.2e} {:.2e} u={:.3} {:.3} {:.3} th={:.3} {:.3} {:.3} {:.3} P1={:.2e} {:.2e} {:.2e} sat={} resets={}",
                z[0],
                z[1],
                z[2],
                out.command[0],
                out.command[1],
                out.command[2],
                out.diagnostics.theta_hat[0],
                out.diagnostics.theta_hat[1],
                out.diagnostics.theta_hat[2],
                out.diagnostics.theta_hat[3],
                s.p_cap[0],
                s.p_cap[1],
                s.p_cap[2],
                out.diagnostics.saturated,
                out.diagnostics.resets
            );
        }
        for j in 0..sub {
            x = rk4_step(
                |tt, xx| plant.derivative(tt, xx, &out.command, &dist),
                t + j as f64 * h,
                &x,
                h,
            );
        }
        if !x.iter().all(|v| v.is_finite()) {
            println!("diverged at {t}");
            break;
        }
    }
    println!("wall {:?}", t0.elapsed());
    println!(
        "max|z1| = {:.3e} {:.3e} {:.3e}; last 2 s {:.3e} {:.3e} {:.3e}; max|u| {:.3} {:.3} {:.3}",
        maxz[0],
        maxz[1],
        maxz[2],
        maxz_late[0],
        maxz_late[1],
        maxz_late[2],
        maxu[0],
        maxu[1],
        maxu[2]
    );
}
