//! SplitMix64 (Steele, Lea & Flood 2014, the generator Java's `SplittableRandom` and the
//! seeding of the xoshiro family use): the one seeded stream of the workspace. Seeded sweeps,
//! airframe families, fuzz programs and test traces are reproducible results, so every one of
//! them draws from this exact algorithm, on every machine and whatever a dependency update
//! does; it is a dozen lines, written once here.

/// The stream's increment (2⁶⁴ / φ).
const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// SplitMix64's output function applied to `x + GOLDEN`: a bijective 64-bit mixer, and the
/// value a stream whose state is `x` returns next.
pub fn mix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(GOLDEN);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A SplitMix64 stream; the state is the seed.
#[derive(Debug, Clone)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    pub fn next_u64(&mut self) -> u64 {
        let out = mix64(self.0);
        self.0 = self.0.wrapping_add(GOLDEN);
        out
    }

    /// Uniform in [0, 1), with 53 random bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference outputs for seed 1234567 (Vigna's `splitmix64.c`, as quoted by the
    /// xoshiro authors and reproduced by every port).
    #[test]
    fn the_stream_is_splitmix64() {
        let mut s = SplitMix64(1234567);
        let first: Vec<u64> = (0..5).map(|_| s.next_u64()).collect();
        assert_eq!(
            first,
            [
                6457827717110365317,
                3203168211198807973,
                9817491932198370423,
                4593380528125082431,
                16408922859458223821
            ]
        );
    }

    #[test]
    fn unit_is_in_the_half_open_interval() {
        let mut s = SplitMix64(0);
        assert!(
            (0..10_000)
                .map(|_| s.unit())
                .all(|u| (0.0..1.0).contains(&u))
        );
    }
}
