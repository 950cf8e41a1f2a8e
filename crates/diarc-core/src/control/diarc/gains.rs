//! Gains of the DIARC law and its robust terms, as scenario data.

use serde::{Deserialize, Serialize};

use crate::error::{ModelError, check_positive, check_range};

/// Feedback gains of the backstepping law (13)-(33) and the robust terms (18), (32), for an arm
/// of `N` joints (one entry per joint in each per-joint gain).
///
/// Defaults: the paper's `k1`, `K2`, `K3`; robust gains from `docs/controller.md` (the paper gives
/// only `eps2 = 1e4`, `eps3 = 1e5`). For `N != 3` joint `i` takes the paper's gains of its
/// joint `min(i, 2)` (swing, boom, then stick for every further joint): a starting point for a
/// scenario to tune, not a design for that arm. Robust terms used: `J^T PLds = -Ks2 z2` satisfies (18) when
/// `Ks2 >= h2^2 / (4 eps2)`; `I^ be QLds = -ks3 I^ z3` satisfies (32)(ii) for any `ks3 >= 0`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default, bound(deserialize = ""))]
pub struct DiarcGains<const N: usize = 3> {
    /// `k1` (1/s): `z2 = z1' + k1 z1`.
    #[serde(with = "crate::control::serde_array")]
    pub k1: [f64; N],
    /// `K2` (N m s/rad): the `-K2 z2` term of (14).
    #[serde(with = "crate::control::serde_array")]
    pub k2: [f64; N],
    /// `K3` (1/s): the `-Ic K3 z3` term of (29).
    #[serde(with = "crate::control::serde_array")]
    pub k3: [f64; N],
    /// `Ks2` (N m s/rad): the linear robust term of step 1, `J^T PLds = -Ks2 z2`.
    #[serde(with = "crate::control::serde_array")]
    pub ks2: [f64; N],
    /// `ks3` (1/s): the robust term of step 2, `QLds = -ks3 z3 / be`.
    pub ks3: f64,
    /// Fast dynamic compensation of Yao's DIARC (the "direct" part): `dc' = gamma z2` clipped to
    /// `|dc| <= dc_max`, entering (14) as an extra torque estimate. `gamma` in N m s/rad... per
    /// second (N m/(rad)); 0 turns it off (the default).
    pub fast_compensation_gain: f64,
    /// Bound on the fast compensation torque (N m).
    pub fast_compensation_max: f64,
    /// `eps2` of condition (18)(i) (W): the design's step-1 robustness budget (the paper's 1e4).
    /// Not used by the law itself; `Ks2` is derived from it, and the Theorem 1A check uses it.
    pub eps2: f64,
    /// `eps3` of condition (32)(i) (the paper's 1e5); as `eps2`, for the Theorem 1A check.
    pub eps3: f64,
}

/// The paper's per-joint gains for `N` joints: joint `i` takes entry `min(i, 2)` of `paper`.
fn per_joint<const N: usize>(paper: [f64; 3]) -> [f64; N] {
    std::array::from_fn(|i| paper[i.min(2)])
}

impl<const N: usize> Default for DiarcGains<N> {
    fn default() -> Self {
        Self {
            k1: per_joint([350.0, 400.0, 350.0]),
            k2: per_joint([250.0, 450.0, 320.0]),
            k3: per_joint([350.0, 400.0, 220.0]),
            ks2: per_joint([2.7, 53.7, 13.2]),
            ks3: 10.0,
            fast_compensation_gain: 0.0,
            fast_compensation_max: 20.0,
            eps2: 1e4,
            eps3: 1e5,
        }
    }
}

/// Largest feedback gain accepted (in each gain's own unit): 1e9, six decades above the
/// paper's (k1 = 350 1/s at a 1 ms sample time); every gain of the law is bounded by it.
pub const MAX_GAIN: f64 = 1e9;

impl<const N: usize> DiarcGains<N> {
    /// Check every gain; errors name `path.field[i]`.
    pub fn validate(&self, path: &str) -> Result<(), ModelError> {
        for (name, v) in [("k1", &self.k1), ("k2", &self.k2), ("k3", &self.k3)] {
            for (i, x) in v.iter().enumerate() {
                check_positive(&format!("{path}.{name}[{i}]"), *x)?;
                check_range(&format!("{path}.{name}[{i}]"), *x, 0.0, MAX_GAIN)?;
            }
        }
        for (i, x) in self.ks2.iter().enumerate() {
            check_range(&format!("{path}.ks2[{i}]"), *x, 0.0, MAX_GAIN)?;
        }
        check_range(&format!("{path}.ks3"), self.ks3, 0.0, MAX_GAIN)?;
        check_range(
            &format!("{path}.fast_compensation_gain"),
            self.fast_compensation_gain,
            0.0,
            MAX_GAIN,
        )?;
        check_range(
            &format!("{path}.fast_compensation_max"),
            self.fast_compensation_max,
            0.0,
            1e6,
        )?;
        check_positive(&format!("{path}.eps2"), self.eps2)?;
        check_positive(&format!("{path}.eps3"), self.eps3)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_gain_is_positive_and_at_most_the_largest_gain() {
        let d = DiarcGains::<3>::default();
        d.validate("controller.gains").unwrap();
        let mut at_bound = d.clone();
        at_bound.k1 = [MAX_GAIN; 3];
        at_bound.k3[2] = MAX_GAIN;
        at_bound.validate("controller.gains").unwrap();
        let mut huge = d.clone();
        huge.k1[1] = f64::MAX;
        assert_eq!(
            huge.validate("controller.gains").unwrap_err().to_string(),
            "controller.gains.k1[1] = 1.7976931348623157e308 is out of range: allowed 0 ..= 1e9"
        );
        let mut zero = d;
        zero.k2[0] = 0.0;
        let text = zero.validate("controller.gains").unwrap_err().to_string();
        assert!(text.starts_with("controller.gains.k2[0] = 0"), "{text}");
    }

    /// For other joint counts the defaults repeat the paper's stick gains past the third joint,
    /// and a scenario's gains with one entry too few are a parse error naming the count.
    #[test]
    fn defaults_and_files_are_sized_by_the_joint_count() {
        let paper = DiarcGains::<3>::default();
        let five = DiarcGains::<5>::default();
        assert_eq!(five.k1[..3], paper.k1);
        assert_eq!([five.k3[3], five.k3[4]], [paper.k3[2]; 2]);
        assert_eq!(DiarcGains::<1>::default().k2, [paper.k2[0]]);
        five.validate("controller.gains").unwrap();
        let text = toml::to_string(&five).unwrap();
        assert_eq!(toml::from_str::<DiarcGains<5>>(&text).unwrap(), five);
        let err = toml::from_str::<DiarcGains<4>>("k1 = [1.0, 2.0, 3.0]")
            .unwrap_err()
            .to_string();
        assert!(err.contains("expected 4 numbers"), "{err}");
    }
}
