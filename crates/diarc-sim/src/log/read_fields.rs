//! The fields of a data message read into a [`Sample`], one signal at a time: JSON numbers in
//! shortest round-trip form parse back exactly; a number field left out for a non-finite value
//! is read from the message's `non_finite` list, bit for bit; an older log's `null` reads as
//! NaN. An array must have the signal's size on the sample's arm (`N` or `P = N + 1`), else
//! [`LogReadError::WrongSize`] names the channel, the field and both sizes.

use serde_json::Value;

use super::read_error::LogReadError;
use crate::record::Sample;
use crate::signals::{Access, Shape, Signal};

/// Read `signal` from its message `v` into `s`.
pub(super) fn read_field<const N: usize, const P: usize>(
    signal: &Signal<N, P>,
    v: &Value,
    s: &mut Sample<N, P>,
) -> Result<(), LogReadError> {
    let key = signal.name;
    match signal.access {
        Access::Numbers { get_mut, .. } if signal.shape == Shape::Scalar => {
            get_mut(s)[0] = number_field(v, key)?;
        }
        Access::Numbers { get_mut, .. } => {
            let out = get_mut(s);
            let wrong_size = |found: usize| LogReadError::WrongSize {
                channel: signal.channel.topic(),
                sample: 0,
                field: key,
                found,
                expected: out.len(),
                joints: N,
            };
            match v.get(key) {
                Some(x) => {
                    let a = x
                        .as_array()
                        .ok_or_else(|| format!("`{key}` is not an array of numbers"))?;
                    if a.len() != out.len() {
                        return Err(wrong_size(a.len()));
                    }
                    for (o, x) in out.iter_mut().zip(a) {
                        *o = json_number(x)
                            .ok_or_else(|| format!("`{key}` is not an array of numbers"))?;
                    }
                }
                None => {
                    let values = non_finite(v, key)?.ok_or_else(|| format!("no `{key}`"))?;
                    if values.len() != out.len() {
                        return Err(wrong_size(values.len()));
                    }
                    out.copy_from_slice(&values);
                }
            }
        }
        Access::Flag { get_mut, .. } => {
            *get_mut(s) = v
                .get(key)
                .and_then(Value::as_bool)
                .ok_or_else(|| format!("`{key}` is not a boolean"))?;
        }
        Access::Count { get_mut, .. } => {
            *get_mut(s) = v
                .get(key)
                .and_then(Value::as_u64)
                .ok_or_else(|| format!("`{key}` is not an unsigned integer"))?;
        }
    }
    Ok(())
}

/// A JSON number, or NaN for `null` (what logs before the `non_finite` field wrote for NaN or
/// infinity).
fn json_number(x: &Value) -> Option<f64> {
    match x {
        Value::Null => Some(f64::NAN),
        x => x.as_f64(),
    }
}

/// The number field `key` of the JSON object `v` (from `non_finite` if `v` left it out).
pub fn number_field(v: &Value, key: &str) -> Result<f64, String> {
    match v.get(key) {
        Some(x) => json_number(x).ok_or_else(|| format!("`{key}` is not a number")),
        None => match non_finite(v, key)?.as_deref() {
            Some(&[x]) => Ok(x),
            Some(_) => Err(format!(
                "`non_finite` entry of `{key}` is not 1 number as text"
            )),
            None => Err(format!("no `{key}`")),
        },
    }
}

/// The values of the number field `key` that its message left out (a NaN or infinity in it)
/// and listed as text in `non_finite`, if it did.
pub fn non_finite(v: &Value, key: &str) -> Result<Option<Vec<f64>>, String> {
    let Some(entry) = v
        .get("non_finite")
        .and_then(Value::as_array)
        .and_then(|list| {
            list.iter()
                .find(|e| e.get("field") == Some(&Value::from(key)))
        })
    else {
        return Ok(None);
    };
    let bad = || format!("`non_finite` entry of `{key}` is not a list of numbers as text");
    let texts = entry
        .get("values")
        .and_then(Value::as_array)
        .ok_or_else(bad)?;
    texts
        .iter()
        .map(|t| t.as_str().and_then(|t| t.parse().ok()).ok_or_else(bad))
        .collect::<Result<Vec<f64>, String>>()
        .map(Some)
}
