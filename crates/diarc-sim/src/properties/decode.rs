//! Turning fuzzer bytes into numbers: raw IEEE-754 bit patterns (every NaN, infinity,
//! subnormal and extreme), the special values, and small perturbations of a nominal value, so
//! both the edges and the plausible middle are reached.

/// Reads values from a byte slice; past its end every read gives the nominal value.
#[derive(Debug, Clone)]
pub struct ByteSource<'a> {
    bytes: &'a [u8],
}

impl<'a> ByteSource<'a> {
    /// Read from `bytes`.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes }
    }

    /// Whether every byte has been used.
    pub fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }

    /// The next byte (0 past the end).
    pub fn byte(&mut self) -> u8 {
        match self.bytes.split_first() {
            Some((b, rest)) => {
                self.bytes = rest;
                *b
            }
            None => 0,
        }
    }

    fn array<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0u8; N];
        for b in &mut out {
            *b = self.byte();
        }
        out
    }

    /// A value around `nominal` with perturbations of size `scale` (same unit): a tag byte
    /// picks raw bits, NaN, +-inf, 0, +-f64::MAX, or `nominal + k scale` for a 16-bit `k`.
    pub fn value(&mut self, nominal: f64, scale: f64) -> f64 {
        if self.is_empty() {
            return nominal;
        }
        match self.byte() % 10 {
            0 => f64::from_le_bytes(self.array()),
            1 => f64::NAN,
            2 => f64::INFINITY,
            3 => f64::NEG_INFINITY,
            4 => 0.0,
            5 => f64::MAX,
            6 => -f64::MAX,
            _ => nominal + f64::from(i16::from_le_bytes(self.array())) * scale,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_input_gives_the_nominal_and_tags_give_the_specials() {
        let mut s = ByteSource::new(&[]);
        assert_eq!(s.value(3.0, 1.0), 3.0);
        let mut s = ByteSource::new(&[1, 2, 3, 4, 7, 2, 0]);
        assert!(s.value(3.0, 1.0).is_nan());
        assert_eq!(s.value(3.0, 1.0), f64::INFINITY);
        assert_eq!(s.value(3.0, 1.0), f64::NEG_INFINITY);
        assert_eq!(s.value(3.0, 1.0), 0.0);
        assert_eq!(s.value(3.0, 0.5), 4.0);
        assert!(s.is_empty());
        let bits = 1.5f64.to_le_bytes();
        let mut raw = vec![0u8];
        raw.extend_from_slice(&bits);
        assert_eq!(ByteSource::new(&raw).value(0.0, 1.0), 1.5);
    }
}
