//! Classical fixed-step fourth-order Runge-Kutta (RK4) on a statically sized state vector.

use nalgebra::SVector;

/// Advance `x` (at time `t`, s) by one RK4 step of `dt` (s) for `x' = f(t, x)`.
///
/// The input is held constant over the step by the caller (zero-order hold), so `f` is smooth
/// inside the step and RK4 keeps its fourth order.
#[inline]
pub fn rk4_step<const N: usize>(
    mut f: impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    x: &SVector<f64, N>,
    dt: f64,
) -> SVector<f64, N> {
    let half = 0.5 * dt;
    let k1 = f(t, x);
    let k2 = f(t + half, &(x + k1 * half));
    let k3 = f(t + half, &(x + k2 * half));
    let k4 = f(t + dt, &(x + k3 * dt));
    x + (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// Harmonic oscillator x'' = -w^2 x: the global error after a fixed time must fall 16x when
    /// the step is halved (fourth order), against the closed form cos(w t).
    #[test]
    fn rk4_is_fourth_order_on_the_harmonic_oscillator() {
        let w = 3.0;
        let f = |_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -w * w * x[0]);
        let error = |dt: f64| {
            let n = (2.0 / dt).round() as usize;
            let mut x = Vector2::new(1.0, 0.0);
            for k in 0..n {
                x = rk4_step(f, k as f64 * dt, &x, dt);
            }
            (x[0] - (w * 2.0_f64).cos()).abs()
        };
        let ratio = error(0.02) / error(0.01);
        assert!(
            (13.0..19.0).contains(&ratio),
            "error ratio {ratio}, expected about 16 (third order gives 8, fifth 32)"
        );
    }

    #[test]
    fn rk4_integrates_time_dependent_input_exactly_for_cubics() {
        // x' = 3 t^2 has the exact solution t^3; RK4 (Simpson in t) is exact for it.
        let f = |t: f64, _x: &SVector<f64, 1>| SVector::<f64, 1>::new(3.0 * t * t);
        let mut x = SVector::<f64, 1>::new(0.0);
        let dt = 0.25;
        for k in 0..8 {
            x = rk4_step(f, k as f64 * dt, &x, dt);
        }
        assert!((x[0] - 8.0).abs() < 1e-12);
    }
}
