//! Classical RK4 on slices with caller-owned stages (no allocation per step), and the substep
//! rule of SPEC §2: n = ceil(h / 1 ms) substeps of h / n, never by accumulating time.
// Clippy: the stage updates index five parallel slices by one index.
#![allow(clippy::needless_range_loop)]

/// Largest internal step (s).
pub const DT_MAX: f64 = 1e-3;
/// Longest communication step accepted (s): at most this many substeps.
pub const MAX_SUBSTEPS: usize = 1_000_000;

/// Substeps for a communication step h, or `None` if h is not finite and > 0 or needs more than
/// [`MAX_SUBSTEPS`].
pub fn substeps(h: f64, dt_max: f64) -> Option<usize> {
    if !(h.is_finite() && h > 0.0) {
        return None;
    }
    let n = (h / dt_max).ceil();
    // h a hair above a multiple of dt_max (accumulated time) must not add a substep.
    let n = if n > 1.0 && (h / (n - 1.0)) <= dt_max * (1.0 + 1e-9) {
        n - 1.0
    } else {
        n
    };
    (n >= 1.0 && n <= MAX_SUBSTEPS as f64).then_some(n as usize)
}

/// The four stages and the scratch state of one RK4 step of dimension `len`.
#[derive(Debug, Clone, PartialEq)]
pub struct Stages {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

impl Stages {
    pub fn new(len: usize) -> Self {
        Self {
            k1: vec![0.0; len],
            k2: vec![0.0; len],
            k3: vec![0.0; len],
            k4: vec![0.0; len],
            tmp: vec![0.0; len],
        }
    }

    /// x ← x + dt/6 (k1 + 2 k2 + 2 k3 + k4), with `rhs(t, x, dx)` writing ẋ into dx.
    pub fn step<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        mut rhs: F,
        t: f64,
        x: &mut [f64],
        dt: f64,
    ) {
        let n = x.len();
        rhs(t, x, &mut self.k1);
        for i in 0..n {
            self.tmp[i] = x[i] + 0.5 * dt * self.k1[i];
        }
        rhs(t + 0.5 * dt, &self.tmp, &mut self.k2);
        for i in 0..n {
            self.tmp[i] = x[i] + 0.5 * dt * self.k2[i];
        }
        rhs(t + 0.5 * dt, &self.tmp, &mut self.k3);
        for i in 0..n {
            self.tmp[i] = x[i] + dt * self.k3[i];
        }
        rhs(t + dt, &self.tmp, &mut self.k4);
        for i in 0..n {
            x[i] += dt / 6.0 * (self.k1[i] + 2.0 * self.k2[i] + 2.0 * self.k3[i] + self.k4[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn substeps_follow_the_rule() {
        assert_eq!(substeps(1e-3, DT_MAX), Some(1));
        assert_eq!(substeps(1e-3 + 1e-15, DT_MAX), Some(1));
        assert_eq!(substeps(2.5e-3, DT_MAX), Some(3));
        assert_eq!(substeps(0.0, DT_MAX), None);
        assert_eq!(substeps(f64::NAN, DT_MAX), None);
        assert_eq!(substeps(1e6, DT_MAX), None);
    }

    #[test]
    fn rk4_is_fourth_order_on_exponential_decay() {
        let mut s = Stages::new(1);
        let mut err = |dt: f64| {
            let mut x = [1.0];
            let steps = (1.0 / dt).round() as usize;
            for k in 0..steps {
                s.step(|_, x, dx| dx[0] = -x[0], k as f64 * dt, &mut x, dt);
            }
            (x[0] - (-1.0f64).exp()).abs()
        };
        let coarse = err(0.1);
        let fine = err(0.05);
        let ratio = coarse / fine;
        assert!((ratio - 16.0).abs() < 2.0, "{ratio}");
    }
}
