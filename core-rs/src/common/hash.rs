//! FNV-1a, 64-bit: a tiny running hash of simulation bits.
//!
//! The labs feed it the IEEE-754 bit patterns of their state after every step, so two runs
//! (native and WASM, or two native runs) agree on [`Fnv64::value`] only if every intermediate
//! state agreed bit for bit. It is not a cryptographic hash.

/// FNV-1a 64-bit offset basis.
pub const FNV64_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
/// FNV-1a 64-bit prime.
pub const FNV64_PRIME: u64 = 0x0000_0100_0000_01b3;

/// Running FNV-1a 64-bit hash.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fnv64 {
    state: u64,
}

impl Default for Fnv64 {
    fn default() -> Self {
        Self::new()
    }
}

impl Fnv64 {
    /// A hash of the empty input (the offset basis).
    pub const fn new() -> Self {
        Self {
            state: FNV64_OFFSET,
        }
    }

    /// Feeds bytes: for each byte, h ← (h xor byte) · prime (mod 2⁶⁴).
    pub fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.state ^= u64::from(b);
            self.state = self.state.wrapping_mul(FNV64_PRIME);
        }
    }

    /// Feeds the 8 little-endian bytes of a `u64`.
    pub fn write_u64(&mut self, x: u64) {
        self.write(&x.to_le_bytes());
    }

    /// Feeds the bit pattern of an `f64` (`f64::to_bits`, little-endian), so −0.0 ≠ +0.0
    /// and every NaN payload counts.
    pub fn write_f64(&mut self, x: f64) {
        self.write_u64(x.to_bits());
    }

    /// The hash of everything fed so far.
    pub const fn value(&self) -> u64 {
        self.state
    }

    /// The value as 16 lowercase hexadecimal digits (how the CLI and the WASM façade print it).
    pub fn hex(&self) -> String {
        format!("{:016x}", self.state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_vectors() {
        // Reference values of FNV-1a 64 (from the algorithm's definition).
        assert_eq!(Fnv64::new().value(), 0xcbf29ce484222325);
        let mut h = Fnv64::new();
        h.write(b"a");
        assert_eq!(h.value(), 0xaf63dc4c8601ec8c);
        let mut h = Fnv64::new();
        h.write(b"foobar");
        assert_eq!(h.value(), 0x85944171f73967e8);
        assert_eq!(h.hex(), "85944171f73967e8");
    }
}
