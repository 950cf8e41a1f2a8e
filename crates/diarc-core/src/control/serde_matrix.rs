//! Serde adapters for fixed-size nalgebra matrices (the workspace builds nalgebra without its
//! `serde-serialize` feature). Use with `#[serde(with = "...")]`:
//!
//! * [`vector`]: an `SVector<f64, D>` as a flat array `[x0, x1, ...]`;
//! * [`matrix`]: an `SMatrix<f64, R, C>` as an array of rows `[[m00, m01, ...], ...]`.

use nalgebra::{SMatrix, SVector};
use serde::de::{Error as _, SeqAccess, Visitor};
use serde::ser::SerializeTuple;
use serde::{Deserializer, Serializer};
use std::fmt;

/// Read exactly `N` elements from a sequence, failing on a shorter or longer one.
fn read_exact<'de, A, T, const N: usize>(mut seq: A, out: &mut [T; N]) -> Result<(), A::Error>
where
    A: SeqAccess<'de>,
    T: serde::Deserialize<'de>,
{
    for (i, slot) in out.iter_mut().enumerate() {
        *slot = seq
            .next_element()?
            .ok_or_else(|| A::Error::invalid_length(i, &format!("{N} elements").as_str()))?;
    }
    if seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
        return Err(A::Error::invalid_length(
            N + 1,
            &format!("{N} elements").as_str(),
        ));
    }
    Ok(())
}

struct ArrayVisitor<const N: usize>;

impl<'de, const N: usize> Visitor<'de> for ArrayVisitor<N> {
    type Value = [f64; N];
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "an array of {N} numbers")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
        let mut out = [0.0; N];
        read_exact(seq, &mut out)?;
        Ok(out)
    }
}

/// `SVector<f64, D>` as a flat array of `D` numbers.
pub mod vector {
    use super::*;

    /// Serialize as `[x0, x1, ...]`.
    pub fn serialize<S: Serializer, const D: usize>(
        v: &SVector<f64, D>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(D)?;
        for x in v.iter() {
            t.serialize_element(x)?;
        }
        t.end()
    }

    /// Deserialize from an array of exactly `D` numbers.
    pub fn deserialize<'de, De: Deserializer<'de>, const D: usize>(
        d: De,
    ) -> Result<SVector<f64, D>, De::Error> {
        let a = d.deserialize_tuple(D, ArrayVisitor::<D>)?;
        Ok(SVector::from(a))
    }
}

/// `SMatrix<f64, R, C>` as an array of `R` rows of `C` numbers.
pub mod matrix {
    use super::*;

    struct Row<const C: usize>([f64; C]);

    impl<'de, const C: usize> serde::Deserialize<'de> for Row<C> {
        fn deserialize<De: Deserializer<'de>>(d: De) -> Result<Self, De::Error> {
            d.deserialize_tuple(C, ArrayVisitor::<C>).map(Row)
        }
    }

    struct RowsVisitor<const R: usize, const C: usize>;

    impl<'de, const R: usize, const C: usize> Visitor<'de> for RowsVisitor<R, C> {
        type Value = SMatrix<f64, R, C>;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            write!(f, "an array of {R} rows of {C} numbers")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
            let mut rows: [Row<C>; R] = std::array::from_fn(|_| Row([0.0; C]));
            read_exact(seq, &mut rows)?;
            Ok(SMatrix::from_fn(|i, j| rows[i].0[j]))
        }
    }

    /// Serialize as `[[m00, m01, ...], [m10, ...], ...]` (row-major, as written on paper).
    pub fn serialize<S: Serializer, const R: usize, const C: usize>(
        m: &SMatrix<f64, R, C>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(R)?;
        for i in 0..R {
            let row: [f64; C] = std::array::from_fn(|j| m[(i, j)]);
            t.serialize_element(&row.as_slice())?;
        }
        t.end()
    }

    /// Deserialize from `R` rows of exactly `C` numbers.
    pub fn deserialize<'de, De: Deserializer<'de>, const R: usize, const C: usize>(
        d: De,
    ) -> Result<SMatrix<f64, R, C>, De::Error> {
        d.deserialize_tuple(R, RowsVisitor::<R, C>)
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix3, Vector4};
    use serde::{Deserialize, Serialize};

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Holder {
        #[serde(with = "super::vector")]
        v: Vector4<f64>,
        #[serde(with = "super::matrix")]
        m: Matrix3<f64>,
    }

    #[test]
    fn vectors_and_matrices_round_trip_through_toml_row_major() {
        let h = Holder {
            v: Vector4::new(1.0, -2.5, 3.0, 4.0),
            m: Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0),
        };
        let text = toml::to_string(&h).unwrap();
        assert!(text.contains("[1.0, 2.0, 3.0]"), "{text}");
        let back: Holder = toml::from_str(&text).unwrap();
        assert_eq!(back, h);
    }

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Sized<const D: usize> {
        #[serde(with = "super::vector")]
        v: nalgebra::SVector<f64, D>,
        #[serde(with = "super::matrix")]
        m: nalgebra::SMatrix<f64, D, D>,
    }

    /// Round trip at size `D`, and arrays one shorter or longer refused naming `D`.
    fn check_size<const D: usize>() {
        let h = Sized::<D> {
            v: nalgebra::SVector::from_fn(|i, _| i as f64 - 0.5),
            m: nalgebra::SMatrix::from_fn(|i, j| (10 * i + j) as f64),
        };
        let text = toml::to_string(&h).unwrap();
        assert_eq!(toml::from_str::<Sized<D>>(&text).unwrap(), h);
        let numbers = |n: usize| format!("[{}]", vec!["1.0"; n].join(", "));
        let rows = |r: usize, c: usize| format!("[{}]", vec![numbers(c); r].join(", "));
        for (v, m) in [
            (numbers(D - 1), rows(D, D)),
            (numbers(D + 1), rows(D, D)),
            (numbers(D), rows(D - 1, D)),
            (numbers(D), rows(D, D + 1)),
        ] {
            let e = toml::from_str::<Sized<D>>(&format!("v = {v}\nm = {m}\n"))
                .unwrap_err()
                .to_string();
            assert!(e.contains(&format!("expected {D} elements")), "{e}");
        }
        assert!(
            toml::from_str::<Sized<D>>(&format!("v = {}\nm = {}\n", numbers(D), rows(D, D)))
                .is_ok()
        );
    }

    #[test]
    fn every_size_round_trips_and_names_the_length_expected() {
        check_size::<2>();
        check_size::<5>();
        check_size::<7>();
    }

    #[test]
    fn wrong_lengths_are_rejected() {
        assert!(
            toml::from_str::<Holder>(
                "v = [1.0, 2.0, 3.0]\nm = [[1.0,0.0,0.0],[0.0,1.0,0.0],[0.0,0.0,1.0]]"
            )
            .is_err()
        );
        assert!(
            toml::from_str::<Holder>(
                "v = [1.0, 2.0, 3.0, 4.0, 5.0]\nm = [[1.0,0.0,0.0],[0.0,1.0,0.0],[0.0,0.0,1.0]]"
            )
            .is_err()
        );
        assert!(
            toml::from_str::<Holder>(
                "v = [1.0, 2.0, 3.0, 4.0]\nm = [[1.0,0.0],[0.0,1.0,0.0],[0.0,0.0,1.0]]"
            )
            .is_err()
        );
    }
}
