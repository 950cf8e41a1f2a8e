use std::collections::BTreeSet;

use diarc_core::control::ControlDiagnostics;

use super::*;

/// The address and byte size of every field of `s` by name, from an exhaustive destructuring:
/// a field added to [`Sample`] or [`ControlDiagnostics`] does not compile here until it is
/// listed (and then needs its row in [`SIGNALS`]). `diagnostics.z1` is the one field not
/// logged (see [`Sample`]).
fn fields(s: &mut Sample) -> Vec<(&'static str, *const u8, usize)> {
    fn at<T>(x: &mut T) -> (*const u8, usize) {
        (x as *mut T as *const u8, std::mem::size_of::<T>())
    }
    let Sample {
        t,
        q,
        q_dot,
        qd,
        z1,
        p_cap,
        p_rod,
        u,
        disturbance,
        theta_true,
        diagnostics,
    } = s;
    let ControlDiagnostics {
        z1: _,
        z2,
        z3,
        pld,
        pld_robust,
        qld,
        qld_robust,
        command_unsaturated,
        theta_hat,
        theta_hat_rate,
        viscous_hat,
        coulomb_hat,
        gamma_min_eigenvalue,
        gamma_max_eigenvalue,
        resets,
        change_detections,
        change_size,
        saturated,
        projection_active,
        rate_limited,
        non_finite_input,
    } = diagnostics;
    let named = [
        ("t", at(t)),
        ("q", at(q)),
        ("q_dot", at(q_dot)),
        ("qd", at(qd)),
        ("z1", at(z1)),
        ("p_cap", at(p_cap)),
        ("p_rod", at(p_rod)),
        ("u", at(u)),
        ("disturbance", at(disturbance)),
        ("theta_true", at(theta_true)),
        ("z2", at(z2)),
        ("z3", at(z3)),
        ("pld", at(pld)),
        ("pld_robust", at(pld_robust)),
        ("qld", at(qld)),
        ("qld_robust", at(qld_robust)),
        ("command_unsaturated", at(command_unsaturated)),
        ("theta_hat", at(theta_hat)),
        ("theta_hat_rate", at(theta_hat_rate)),
        ("viscous_hat", at(viscous_hat)),
        ("coulomb_hat", at(coulomb_hat)),
        ("gamma_min_eigenvalue", at(gamma_min_eigenvalue)),
        ("gamma_max_eigenvalue", at(gamma_max_eigenvalue)),
        ("resets", at(resets)),
        ("change_detections", at(change_detections)),
        ("change_size", at(change_size)),
        ("saturated", at(saturated)),
        ("projection_active", at(projection_active)),
        ("rate_limited", at(rate_limited)),
        ("non_finite_input", at(non_finite_input)),
    ];
    named.map(|(n, (p, size))| (n, p, size)).to_vec()
}

/// Where `signal`'s accessors point in `s` (both must agree) and how many bytes they cover.
fn accessed(signal: &Signal, s: &mut Sample) -> (*const u8, usize) {
    let (read, write, size) = match signal.access {
        Access::Numbers { get, get_mut } => {
            let v = get(s);
            let read = (v.as_ptr() as *const u8, size_of_val(v));
            (read.0, get_mut(s).as_ptr() as *const u8, read.1)
        }
        Access::Flag { get: _, get_mut } => {
            let p = get_mut(s) as *mut bool as *const u8;
            (p, p, 1)
        }
        Access::Count { get: _, get_mut } => {
            let p = get_mut(s) as *mut u64 as *const u8;
            (p, p, 8)
        }
    };
    assert_eq!(read, write, "{}: get and get_mut disagree", signal.name);
    (read, size)
}

#[test]
fn every_sample_field_is_one_signal_whose_accessor_reads_that_field() {
    let mut s = Sample::<3>::default();
    let fields = fields(&mut s);
    let names: BTreeSet<&str> = SIGNALS.iter().map(|x| x.name).collect();
    assert_eq!(names.len(), SIGNALS.len(), "signal names are unique");
    assert_eq!(
        names,
        fields.iter().map(|f| f.0).collect::<BTreeSet<_>>(),
        "the table names exactly the sample's fields"
    );
    for (name, at, size) in fields {
        let signal = signal(name).unwrap();
        assert_eq!(accessed(signal, &mut s), (at, size), "{name}");
        let sizes = s.sizes();
        if signal.is_number() {
            assert_eq!(size, signal.len(sizes) * 8, "{name}: shape");
        }
    }
}

#[test]
fn flags_and_counts_are_scalars_and_get_and_set_agree() {
    let mut s = Sample::<3>::default();
    for (k, signal) in SIGNALS.iter().enumerate() {
        if !signal.is_number() {
            assert_eq!(signal.shape, Shape::Scalar, "{}", signal.name);
        }
        match signal.access {
            Access::Numbers { get, get_mut } => {
                get_mut(&mut s).iter_mut().for_each(|x| *x = k as f64 + 0.5);
                assert!(get(&s).iter().all(|&x| x == k as f64 + 0.5));
            }
            Access::Flag { get, get_mut } => {
                *get_mut(&mut s) = true;
                assert!(get(&s));
            }
            Access::Count { get, get_mut } => {
                *get_mut(&mut s) = k as u64;
                assert_eq!(get(&s), k as u64);
            }
        }
    }
    // No two signals share storage: each still holds what was written to it last.
    for (k, signal) in SIGNALS.iter().enumerate() {
        if let Value::Numbers(v) = signal.value(&s) {
            assert!(v.iter().all(|&x| x == k as f64 + 0.5), "{}", signal.name);
        }
    }
}

#[test]
fn every_unit_is_in_its_description_and_every_channel_has_signals() {
    for s in SIGNALS.iter().filter(|s| s.is_number() && s.unit != "1") {
        for part in s.unit.split(", ") {
            assert!(
                s.description.contains(&format!("{part})"))
                    || s.description.contains(&format!("{part},")),
                "{}: unit {part} not in {:?}",
                s.name,
                s.description
            );
        }
    }
    for channel in DataChannel::ALL {
        assert!(channel.signals().count() > 0, "{}", channel.topic());
    }
    // Channel order: the table lists each channel's signals together, in channel order.
    let order: Vec<usize> = SIGNALS.iter().map(|s| s.channel.index()).collect();
    assert!(order.is_sorted());
}

#[test]
fn shapes_scale_with_the_model_sizes() {
    for joints in 1..=6 {
        let sizes = Sizes::for_joints(joints);
        assert_eq!(Shape::PerJoint.len(sizes), joints);
        assert_eq!(Shape::PerParameter.len(sizes), joints + 1);
        assert_eq!(Shape::Scalar.len(sizes), 1);
    }
    let s = Sample::<3>::default();
    assert_eq!(s.sizes(), Sizes::for_joints(s.q.len()));
}
