//! The one source of pseudo-random numbers: small deterministic generators, so that every
//! "random" sample, graph and maze is the same on every run and every machine.
//!
//! Two generators, both kept because pinned answers were drawn from them: SplitMix64 (the
//! rotation checks' random angles) and xorshift64 (the search chapter's random grids).
//! Swapping one for the other would change those answers for no gain.

/// SplitMix64 (Steele, Lea and Flood, 2014): the rotation checks' random angles.
#[derive(Debug, Clone)]
pub struct SplitMix(pub u64);

impl SplitMix {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    /// Three angles uniform in [−π, π).
    pub fn angles(&mut self) -> [f64; 3] {
        let pi = std::f64::consts::PI;
        [self.uniform(-pi, pi), self.uniform(-pi, pi), self.uniform(-pi, pi)]
    }
}

/// Marsaglia's xorshift64 (shifts 13, 7, 17): the search chapter's random grids. The state
/// must not be 0 (it would stay 0); [`XorShift::new`] makes it odd.
#[derive(Debug, Clone)]
pub struct XorShift(u64);

impl XorShift {
    /// A generator from `state`, made odd so that it is never 0.
    pub fn new(state: u64) -> Self {
        Self(state | 1)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}
