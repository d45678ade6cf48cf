//! `f64` helpers that link no panic path (the flight-controller build, ftc-fc, must link none).

/// `x.clamp(lo, hi)` without its assertion: `f64::clamp` panics (with a formatted message)
/// when `lo > hi` or either is NaN, so a clamp to run-time bounds links a panic path even
/// where the bounds are validated long before. Same comparisons in the same order as
/// `f64::clamp`, so the same result, NaN included, for `lo <= hi`; for `lo > hi` it returns
/// `hi` instead of panicking.
#[inline]
pub fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    let mut x = x;
    if x < lo {
        x = lo;
    }
    if x > hi {
        x = hi;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn it_is_f64_clamp_bit_for_bit() {
        let values = [
            -2.0,
            -1.0,
            -0.0,
            0.0,
            0.3,
            1.0,
            7.5,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
        ];
        for (lo, hi) in [(-1.0, 1.0), (0.0, 640_000.0), (0.0, 0.0), (-0.0, 0.0)] {
            for x in values {
                assert_eq!(
                    clamp(x, lo, hi).to_bits(),
                    x.clamp(lo, hi).to_bits(),
                    "{x} in [{lo}, {hi}]"
                );
            }
        }
        assert_eq!(clamp(5.0, 2.0, 1.0), 1.0);
    }
}
