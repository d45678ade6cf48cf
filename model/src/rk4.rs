//! Fixed-step classical Runge–Kutta, and the substep rule of SPEC §2.

use nalgebra::SVector;
#[cfg(not(feature = "std"))]
use num_traits::Float as _;

/// Largest internal step (s) used by the plant and the controller, whatever the communication step.
pub const DT_MAX: f64 = 1e-3;

/// Most substeps one communication step may take: with substeps of at most [`DT_MAX`], a
/// communication step is at most [`MAX_STEP`] = 100 s. Without a bound a master's step of 1e6 s
/// ran 1e9 substeps (minutes) and one of 1e300 s never ended (docs/reliability.md, F1).
pub const MAX_SUBSTEPS: usize = 100_000;

/// The longest communication step the plant and the controller accept (s).
pub const MAX_STEP: f64 = MAX_SUBSTEPS as f64 * DT_MAX;

/// Number of equal substeps covering a communication step `h` with substeps no longer than
/// `dt_max`: `ceil(h / dt_max)`, computed from `h` (never by accumulating time). A relative slack of
/// 1e-9 keeps round-off from adding a substep (7 ms / 1 ms is 7.000000000000001 in floating point).
/// `None` when that is more than [`MAX_SUBSTEPS`] (or `h / dt_max` is not finite).
pub fn substeps(h: f64, dt_max: f64) -> Option<usize> {
    let ratio = h / dt_max;
    let n = (ratio - 1e-9 * ratio.max(1.0)).ceil();
    // NaN: h / dt_max = inf, and inf − inf.
    if n.is_nan() || n > MAX_SUBSTEPS as f64 {
        return None;
    }
    Some((n as usize).max(1))
}

/// One RK4 step of `ẋ = f(t, x)` from `(t, x)` over `dt`.
pub fn step<const N: usize>(
    mut f: impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    x: &SVector<f64, N>,
    dt: f64,
) -> SVector<f64, N> {
    let half = 0.5 * dt;
    let k1 = f(t, x);
    let k2 = f(t + half, &(x + k1 * half));
    let k3 = f(t + half, &(x + k2 * half));
    let k4 = f(t + dt, &(x + k3 * dt));
    x + (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn substep_count_is_the_ceiling_without_round_off_surprises() {
        assert_eq!(substeps(1e-3, DT_MAX), Some(1));
        assert_eq!(substeps(7e-3, DT_MAX), Some(7));
        assert_eq!(substeps(3e-3, DT_MAX), Some(3));
        assert_eq!(substeps(2.5e-3, DT_MAX), Some(3));
        assert_eq!(substeps(1e-4, DT_MAX), Some(1));
        assert_eq!(substeps(0.1, DT_MAX), Some(100));
        assert_eq!(substeps(5e-324, DT_MAX), Some(1));
    }

    #[test]
    fn substep_count_is_bounded() {
        assert_eq!(substeps(MAX_STEP, DT_MAX), Some(MAX_SUBSTEPS));
        assert_eq!(substeps(MAX_STEP * (1.0 + 1e-6), DT_MAX), None);
        // 1e300 s used to give usize::MAX substeps (a step that never ends), f64::MAX one NaN
        // substep (h / dt_max overflows to inf).
        for h in [1e6, 1e300, f64::MAX, f64::INFINITY, f64::NAN] {
            assert_eq!(substeps(h, DT_MAX), None, "{h}");
        }
    }

    fn oscillator_error(steps: usize) -> f64 {
        // ẍ = −x with x(0) = 1, ẋ(0) = 0: x(t) = cos t.
        let t_end = 2.0;
        let dt = t_end / steps as f64;
        let mut x = Vector2::new(1.0, 0.0);
        for k in 0..steps {
            x = step(|_, x| Vector2::new(x[1], -x[0]), k as f64 * dt, &x, dt);
        }
        (x[0] - t_end.cos()).abs()
    }

    #[test]
    fn rk4_error_falls_16x_when_the_step_halves() {
        let ratio = oscillator_error(20) / oscillator_error(40);
        assert!((ratio - 16.0).abs() < 1.0, "error ratio {ratio}");
        let ratio = oscillator_error(40) / oscillator_error(80);
        assert!((ratio - 16.0).abs() < 0.5, "error ratio {ratio}");
    }
}
