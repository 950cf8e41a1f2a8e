//! JSON written straight into the log's reused message buffer, without serde's serializer
//! machinery: the messages' writers ([`super::messages`], [`super::view_messages`]) call these
//! for every key and value. Numbers go through serde_json's own formatter
//! ([`CompactFormatter`]: shortest round-trip `f64`, decimal integers), so the bytes are the ones
//! `serde_json::to_writer` writes for the same values; a non-finite number is written as `null`,
//! as serde_json does (the data messages leave such fields out before they get here).

use std::io;

use serde_json::ser::{CompactFormatter, Formatter};

use super::messages::Time;

/// `"name":`. `name` is a field name of the log's messages: a plain identifier, written as is
/// (no character of it needs escaping in JSON).
pub fn key(out: &mut Vec<u8>, name: &str) {
    debug_assert!(
        name.bytes()
            .all(|b| b.is_ascii_graphic() && b != b'"' && b != b'\\'),
        "field name {name:?} needs escaping"
    );
    out.push(b'"');
    out.extend_from_slice(name.as_bytes());
    out.extend_from_slice(b"\":");
}

/// `,"name":`: a field after the first one of its object.
pub fn next_key(out: &mut Vec<u8>, name: &str) {
    out.push(b',');
    key(out, name);
}

/// A number (any unit): its shortest round-trip decimal form, or `null` if it is not finite.
pub fn number(out: &mut Vec<u8>, x: f64) -> io::Result<()> {
    if x.is_finite() {
        CompactFormatter.write_f64(out, x)
    } else {
        CompactFormatter.write_null(out)
    }
}

/// An array of numbers (see [`number`]).
pub fn numbers(out: &mut Vec<u8>, xs: &[f64]) -> io::Result<()> {
    out.push(b'[');
    for (i, &x) in xs.iter().enumerate() {
        if i > 0 {
            out.push(b',');
        }
        number(out, x)?;
    }
    out.push(b']');
    Ok(())
}

/// A non-negative integer.
pub fn count(out: &mut Vec<u8>, n: u64) -> io::Result<()> {
    CompactFormatter.write_u64(out, n)
}

/// `true` or `false`.
pub fn flag(out: &mut Vec<u8>, b: bool) -> io::Result<()> {
    CompactFormatter.write_bool(out, b)
}

/// A string, escaped as JSON (for names read from a URDF, which may hold any character).
pub fn string(out: &mut Vec<u8>, s: &str) -> io::Result<()> {
    serde_json::to_writer(out, s).map_err(io::Error::from)
}

/// A Foxglove time: `{"sec":...,"nsec":...}`.
pub fn time(out: &mut Vec<u8>, t: Time) -> io::Result<()> {
    out.push(b'{');
    key(out, "sec");
    count(out, t.sec)?;
    next_key(out, "nsec");
    count(out, u64::from(t.nsec))?;
    out.push(b'}');
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// What serde_json writes for `value`: the oracle of these writers.
    fn serde<T: serde::Serialize + ?Sized>(value: &T) -> Vec<u8> {
        serde_json::to_vec(value).unwrap()
    }

    #[test]
    fn non_finite_numbers_are_null_as_in_serde_json() {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut out = Vec::new();
            number(&mut out, x).unwrap();
            assert_eq!(out, serde(&x));
        }
    }

    #[test]
    fn a_time_and_a_name_are_written_as_serde_json_writes_them() {
        let t = Time::from_nanos(12_345_678_901);
        let mut out = Vec::new();
        time(&mut out, t).unwrap();
        assert_eq!(out, serde(&t));
        let name = "joint \"1\"\\\n\u{7f}é";
        out.clear();
        string(&mut out, name).unwrap();
        assert_eq!(out, serde(name));
    }

    proptest! {
        #[test]
        fn numbers_are_the_bytes_serde_json_writes(
            bits in proptest::collection::vec(any::<u64>(), 0..5),
            n in any::<u64>(),
            b in any::<bool>(),
        ) {
            let xs: Vec<f64> = bits.into_iter().map(f64::from_bits).collect();
            let mut out = Vec::new();
            numbers(&mut out, &xs).unwrap();
            prop_assert_eq!(&out, &serde(&xs));
            out.clear();
            count(&mut out, n).unwrap();
            prop_assert_eq!(&out, &serde(&n));
            out.clear();
            flag(&mut out, b).unwrap();
            prop_assert_eq!(&out, &serde(&b));
        }
    }
}
