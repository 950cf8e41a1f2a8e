use super::*;
use crate::{N_PARAMS, ParamMatrix, ParamVector};
use proptest::prelude::*;

fn unit_box() -> ParamBox {
    ParamBox::new(
        ParamVector::new(0.0, -2.0, -2.0, -2.0),
        ParamVector::new(2.5, 2.0, 2.0, 2.0),
    )
    .unwrap()
}

/// A random SPD matrix `L L^T + d I` with condition numbers up to about 1e4.
fn spd() -> impl Strategy<Value = ParamMatrix> {
    (
        prop::array::uniform16(-1.0..1.0f64),
        1e-4..1.0f64,
        0.01..100.0f64,
    )
        .prop_map(|(l, d, s)| {
            let l = ParamMatrix::from_column_slice(&l);
            (l * l.transpose() + ParamMatrix::identity() * d) * s
        })
}

fn vec4(r: f64) -> impl Strategy<Value = ParamVector> {
    prop::array::uniform4(-r..r).prop_map(ParamVector::from)
}

/// An estimate with each component at the lower bound, at the upper bound or inside.
fn estimate_on_faces() -> impl Strategy<Value = ParamVector> {
    (
        prop::array::uniform4(0u8..3),
        prop::array::uniform4(0.01..0.99f64),
    )
        .prop_map(|(which, f)| {
            let b = unit_box();
            ParamVector::from_fn(|i, _| match which[i] {
                0 => b.min[i],
                1 => b.max[i],
                _ => b.min[i] + f[i] * (b.max[i] - b.min[i]),
            })
        })
}

fn inward_on_faces(b: &ParamBox, theta: &ParamVector, rate: &ParamVector) -> bool {
    (0..N_PARAMS).all(|i| outward(b, theta, i) * rate[i] <= 1e-12)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn interior_is_identity(g in spd(), xi in vec4(10.0), f in prop::array::uniform4(0.01..0.99f64)) {
        let b = unit_box();
        let theta = ParamVector::from_fn(|i, _| b.min[i] + f[i] * (b.max[i] - b.min[i]));
        let p = project(&b, &theta, &xi, &g);
        prop_assert_eq!(p.rate, xi);
        prop_assert!(!p.active);
    }

    #[test]
    fn projected_rate_points_inward_on_every_face_at_a_bound(g in spd(), xi in vec4(10.0), theta in estimate_on_faces()) {
        let b = unit_box();
        let p = project(&b, &theta, &xi, &g);
        prop_assert!(inward_on_faces(&b, &theta, &p.rate), "rate {:?} at {:?}", p.rate, theta);
        prop_assert_eq!(p.active, p.rate != xi);
    }

    #[test]
    fn property_p2_holds_for_every_theta_in_the_box(
        g in spd(), xi in vec4(10.0), theta_hat in estimate_on_faces(), f in prop::array::uniform4(0.0..=1.0f64),
    ) {
        let b = unit_box();
        let theta = ParamVector::from_fn(|i, _| b.min[i] + f[i] * (b.max[i] - b.min[i]));
        let p = project(&b, &theta_hat, &xi, &g);
        let g_inv = g.cholesky().unwrap().inverse();
        let theta_err = theta_hat - theta;
        let value = theta_err.dot(&(g_inv * (p.rate - xi)));
        let scale = theta_err.norm() * g_inv.norm() * xi.norm();
        prop_assert!(value <= 1e-9 * scale, "P2 violated: {value:e} (scale {scale:e})");
    }

    #[test]
    fn projection_is_idempotent(g in spd(), xi in vec4(10.0), theta in estimate_on_faces()) {
        let b = unit_box();
        let once = project(&b, &theta, &xi, &g).rate;
        let twice = project(&b, &theta, &once, &g);
        prop_assert!((twice.rate - once).amax() <= 1e-12 * (1.0 + xi.amax()), "{:?} vs {:?}", twice.rate, once);
    }

    #[test]
    fn projection_is_the_nearest_admissible_rate_in_the_gamma_inverse_metric(
        g in spd(), xi in vec4(10.0), theta in estimate_on_faces(), others in prop::collection::vec(vec4(10.0), 16),
    ) {
        let b = unit_box();
        let p = project(&b, &theta, &xi, &g).rate;
        let g_inv = g.cholesky().unwrap().inverse();
        let dist = |v: &ParamVector| (v - xi).dot(&(g_inv * (v - xi)));
        for v in others {
            // Make the candidate admissible: drop outward components on faces at a bound.
            let v = ParamVector::from_fn(|i, _| if outward(&b, &theta, i) * v[i] > 0.0 { 0.0 } else { v[i] });
            prop_assert!(dist(&p) <= dist(&v) * (1.0 + 1e-9) + 1e-12, "{} > {}", dist(&p), dist(&v));
        }
    }

    #[test]
    fn euler_integration_with_the_projected_rate_stays_in_the_box(
        g in spd(), taus in prop::collection::vec(vec4(5.0), 50), start in prop::array::uniform4(0.0..=1.0f64),
    ) {
        let b = unit_box();
        let mut theta = ParamVector::from_fn(|i, _| b.min[i] + start[i] * (b.max[i] - b.min[i]));
        let dt = 0.05;
        for tau in &taus {
            for _ in 0..20 {
                let p = project(&b, &theta, &(g * tau), &g);
                prop_assert!(inward_on_faces(&b, &theta, &p.rate));
                let next = theta + p.rate * dt;
                theta = b.clamp(&next); // safeguard for the step that crosses a face
                prop_assert!(b.contains(&theta));
            }
        }
    }
}

#[test]
fn diagonal_gamma_zeroes_the_outward_components() {
    let b = unit_box();
    let theta = ParamVector::new(0.0, 2.0, 0.5, -2.0);
    let g = ParamMatrix::from_diagonal(&ParamVector::new(1.0, 2.0, 3.0, 4.0));
    let p = project(&b, &theta, &ParamVector::new(-1.0, 1.0, 1.0, 1.0), &g);
    assert_eq!(p.rate, ParamVector::new(0.0, 0.0, 1.0, 1.0));
    assert!(p.active);
}

#[test]
fn full_gamma_can_make_a_second_face_active_at_a_corner() {
    // At the corner (min, max): the single-face projection of xi on face 0 would push parameter 1
    // outward through the coupling, so both faces end up active and the rate vanishes there.
    let b = unit_box();
    let theta = ParamVector::new(0.0, 2.0, 0.0, 0.0);
    let mut g = ParamMatrix::identity();
    g[(0, 1)] = 0.8;
    g[(1, 0)] = 0.8;
    let xi = ParamVector::new(-1.0, 0.0, 0.3, 0.0);
    let single = xi - g.column(0) * (xi[0] / g[(0, 0)]);
    assert!(
        single[1] > 0.0,
        "the one-face projection would leave through face 1"
    );
    let p = project(&b, &theta, &xi, &g);
    assert_eq!(p.rate.fixed_rows::<2>(0), nalgebra::Vector2::zeros());
    assert!(p.active);
}

#[test]
fn a_rate_pointing_inward_releases_the_estimate_from_its_face() {
    let b = unit_box();
    let theta = ParamVector::new(2.5, 0.0, 0.0, 0.0);
    let g = ParamMatrix::identity() * 3.0;
    let xi = ParamVector::new(-0.5, 1.0, 0.0, 0.0);
    let p = project(&b, &theta, &xi, &g);
    assert_eq!(p.rate, xi);
    assert!(!p.active);
}

#[test]
fn bad_boxes_are_rejected_with_the_field() {
    let e = ParamBox::new(ParamVector::zeros(), ParamVector::new(1.0, 1.0, 0.0, 1.0)).unwrap_err();
    assert!(e.to_string().contains("bounds.max[2]"), "{e}");
    let e = ParamBox::new(
        ParamVector::new(f64::NAN, 0.0, 0.0, 0.0),
        ParamVector::repeat(1.0),
    )
    .unwrap_err();
    assert!(e.to_string().contains("bounds.min[0]"), "{e}");
    let b = unit_box();
    assert!(
        b.contains(&b.min)
            && b.contains(&b.max)
            && !b.contains(&ParamVector::new(3.0, 0.0, 0.0, 0.0))
    );
    assert_eq!(
        b.clamp(&ParamVector::new(3.0, -5.0, 0.5, 9.0)),
        ParamVector::new(2.5, -2.0, 0.5, 2.0)
    );
}

/// The properties for `P = N + 1` parameters of an arm of `N` joints, on the box
/// `[0, 2.5] x [-2, 2]^N` (normalised units).
mod any_joint_count {
    use super::super::*;
    use nalgebra::{SMatrix, SVector};
    use proptest::prelude::*;

    fn unit_box<const P: usize>() -> ParamBox<P> {
        let bound =
            |mass: f64, torque: f64| SVector::from_fn(|i, _| if i == 0 { mass } else { torque });
        ParamBox::new(bound(0.0, -2.0), bound(2.5, 2.0)).unwrap()
    }

    /// A random SPD `L L^T + d I`, scaled by `s`, from `P * P` entries of `L`.
    fn spd<const P: usize>(l: &[f64], d: f64, s: f64) -> SMatrix<f64, P, P> {
        let l = SMatrix::<f64, P, P>::from_column_slice(l);
        (l * l.transpose() + SMatrix::identity() * d) * s
    }

    /// An estimate with component `i` at the lower bound (`which[i] = 0`), at the upper one (1)
    /// or inside at the fraction `f[i]` of the box.
    fn on_faces<const P: usize>(which: &[u8], f: &[f64]) -> SVector<f64, P> {
        let b = unit_box::<P>();
        SVector::from_fn(|i, _| match which[i] {
            0 => b.min[i],
            1 => b.max[i],
            _ => b.min[i] + f[i] * (b.max[i] - b.min[i]),
        })
    }

    /// One random case: `Gamma`, two rates `xi`, an estimate on faces and a `theta` anywhere
    /// in the box.
    type Case = (
        Vec<f64>,
        f64,
        f64,
        [Vec<f64>; 2],
        Vec<u8>,
        Vec<f64>,
        Vec<f64>,
    );

    fn case(p: usize) -> impl Strategy<Value = Case> {
        (
            prop::collection::vec(-1.0..1.0f64, p * p),
            1e-4..1.0f64,
            0.01..100.0f64,
            [
                prop::collection::vec(-10.0..10.0f64, p),
                prop::collection::vec(-10.0..10.0f64, p),
            ],
            prop::collection::vec(0u8..3, p),
            prop::collection::vec(0.01..0.99f64, p),
            prop::collection::vec(0.0..=1.0f64, p),
        )
    }

    /// P2 of (11), `theta~^T Gamma^-1 (Proj(xi) - xi) <= 0` for `theta` in the box; `Proj` is
    /// non-expanding in the `Gamma^-1` metric (`|Proj(xi) - Proj(xi2)| <= |xi - xi2|`, and so
    /// `|Proj(xi)| <= |xi|`); the rate points inward on every face at a bound; an Euler step
    /// with it, clamped, stays in the box.
    fn check<const P: usize>(c: &Case) -> Result<(), TestCaseError> {
        let (l, d, s, [xi, xi2], which, f, at) = c;
        let b = unit_box::<P>();
        let g = spd::<P>(l, *d, *s);
        let xi = SVector::<f64, P>::from_column_slice(xi);
        let xi2 = SVector::<f64, P>::from_column_slice(xi2);
        let theta_hat = on_faces::<P>(which, f);
        let theta = SVector::<f64, P>::from_fn(|i, _| b.min[i] + at[i] * (b.max[i] - b.min[i]));
        let p = project(&b, &theta_hat, &xi, &g);
        let g_inv = g.cholesky().unwrap().inverse();
        let err = theta_hat - theta;
        let p2 = err.dot(&(g_inv * (p.rate - xi)));
        let scale = err.norm() * g_inv.norm() * xi.norm();
        prop_assert!(p2 <= 1e-9 * scale, "P2: {p2:e} (scale {scale:e})");
        let metric = |v: &SVector<f64, P>| v.dot(&(g_inv * v));
        let tol = 1e-9 * g_inv.norm() * (xi.norm_squared() + xi2.norm_squared());
        prop_assert!(metric(&p.rate) <= metric(&xi) + tol);
        let p_2 = project(&b, &theta_hat, &xi2, &g);
        let (gap, before) = (metric(&(p.rate - p_2.rate)), metric(&(xi - xi2)));
        prop_assert!(gap <= before + tol, "expands: {gap:e} > {before:e}");
        for i in 0..P {
            prop_assert!(
                outward(&b, &theta_hat, i) * p.rate[i] <= 0.0,
                "face {i}: {:?}",
                p.rate
            );
        }
        prop_assert!(b.contains(&b.clamp(&(theta_hat + p.rate * 0.05))));
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn two_joints(c in case(3)) { check::<3>(&c)?; }

        #[test]
        fn three_joints(c in case(4)) { check::<4>(&c)?; }

        #[test]
        fn four_joints(c in case(5)) { check::<5>(&c)?; }

        #[test]
        fn five_joints(c in case(6)) { check::<6>(&c)?; }

        #[test]
        fn six_joints(c in case(7)) { check::<7>(&c)?; }
    }
}
