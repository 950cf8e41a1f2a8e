//! Divergence checks after each plant step: non-finite state, a chamber pressure at or beyond
//! the plant's floor/ceiling (`hydraulics.numerics`), a rod outside `[-1 mm, stroke + 1 mm]`.
//! The check is allocation-free; the quantity is named (a `String`) only on failure.

use diarc_core::plant::{Plant, PlantVector};

/// How far a rod may overrun its stroke before the run counts as diverged (m).
pub const STROKE_MARGIN: f64 = 1.0e-3;

/// State-part names of the flat plant vector, in order.
const PARTS: [&str; 5] = ["q", "q_dot", "p_cap", "p_rod", "spool"];

/// What left its bounds (cheap to produce; named on demand).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Violation {
    /// State entry `index` of the flat vector is not finite.
    NonFinite(usize),
    /// Pressure entry `index` (6..12) reached a bound.
    Pressure(usize, f64),
    /// Rod extension of joint `i` is outside the stroke (m).
    Stroke(usize, f64),
}

impl Violation {
    /// `(quantity, value)`, e.g. `("p_cap[boom] (floor -100000 Pa)", -1.2e5)`.
    pub fn describe(&self, x: &PlantVector, plant: &Plant) -> (String, f64) {
        let name = |i: usize| plant.arm.joints[i].name.clone();
        let n = &plant.hydraulics.numerics;
        match *self {
            Self::NonFinite(k) => (format!("{}[{}]", PARTS[k / 3], name(k % 3)), x[k]),
            Self::Pressure(k, p) => {
                let (which, bound) = if p <= n.pressure_floor {
                    ("floor", n.pressure_floor)
                } else {
                    ("ceiling", n.pressure_ceiling)
                };
                (
                    format!(
                        "{}[{}] (at the pressure {which} {bound} Pa)",
                        PARTS[k / 3],
                        name(k % 3)
                    ),
                    p,
                )
            }
            Self::Stroke(i, e) => (
                format!(
                    "stroke[{}] (extension outside -{STROKE_MARGIN} ..= {} m)",
                    name(i),
                    plant.hydraulics.cylinders[i].geometry.stroke + STROKE_MARGIN
                ),
                e,
            ),
        }
    }
}

/// Clamp the chamber pressures of `x` into `[floor, ceiling]` and check it. With `stop_at_bound`
/// a pressure at or beyond a bound is a violation (reported with its unclamped value).
#[inline]
pub(crate) fn clamp_and_check(
    x: &mut PlantVector,
    plant: &Plant,
    stop_at_bound: bool,
) -> Option<Violation> {
    if let Some(k) = x.iter().position(|v| !v.is_finite()) {
        return Some(Violation::NonFinite(k));
    }
    let n = &plant.hydraulics.numerics;
    let mut hit = None;
    for k in 6..12 {
        let p = x[k];
        if p <= n.pressure_floor || p >= n.pressure_ceiling {
            x[k] = p.clamp(n.pressure_floor, n.pressure_ceiling);
            if stop_at_bound && hit.is_none() {
                hit = Some(Violation::Pressure(k, p));
            }
        }
    }
    if hit.is_some() {
        return hit;
    }
    for (i, c) in plant.hydraulics.cylinders.iter().enumerate() {
        let e = c.geometry.extension(x[i]);
        if !(-STROKE_MARGIN..=c.geometry.stroke + STROKE_MARGIN).contains(&e) {
            return Some(Violation::Stroke(i, e));
        }
    }
    None
}
