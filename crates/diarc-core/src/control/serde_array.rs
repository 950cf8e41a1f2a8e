//! Serde adapter for a per-joint (or per-parameter) array `[f64; N]` of any length `N`, as a
//! flat array `[x0, x1, ...]` (serde's own array impls stop at fixed lengths and give no
//! const-generic one). Use with `#[serde(with = "crate::control::serde_array")]`. A file with
//! the wrong number of entries is an error naming the expected count.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serializer};

/// Serialize as `[x0, x1, ...]`.
pub fn serialize<S: Serializer, const N: usize>(v: &[f64; N], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter())
}

/// Deserialize from an array of exactly `N` numbers.
pub fn deserialize<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    let len = v.len();
    <[f64; N]>::try_from(v)
        .map_err(|_| D::Error::invalid_length(len, &format!("{N} numbers").as_str()))
}

#[cfg(test)]
mod tests {
    use serde::{Deserialize, Serialize};

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Gains<const N: usize> {
        #[serde(with = "super")]
        k: [f64; N],
    }

    #[test]
    fn arrays_round_trip_and_a_wrong_length_names_the_count() {
        let g = Gains {
            k: [1.5, -2.0, 3.0, 4.25],
        };
        let text = toml::to_string(&g).unwrap();
        assert_eq!(toml::from_str::<Gains<4>>(&text).unwrap(), g);
        let err = toml::from_str::<Gains<3>>(&text).unwrap_err().to_string();
        assert!(
            err.contains("invalid length 4, expected 3 numbers"),
            "{err}"
        );
        let one: Gains<1> = toml::from_str("k = [7.0]").unwrap();
        assert_eq!(one.k, [7.0]);
    }
}
