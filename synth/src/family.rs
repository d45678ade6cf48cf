//! The airframe family `synth design` is meant to work on at its defaults (docs/synth.md,
//! "Other airframes"), and a seeded sampler of it for the property test and the benchmark.
//!
//! Mass 0.5–10 kg, arm 0.2–1.0 m, I_xx = I_yy = c m l² with c in [0.1, 0.3], I_zz = k I_xx with
//! k in [1.5, 2.5], Ω_max in [600, 1000] rad/s with hover at a fraction h in [0.4, 0.75] of it
//! (b = m g / (8 (h Ω_max)²)), d = 0.03 b, J_r and g at SPEC §2, every geometry. Each quantity is
//! drawn uniformly (mass and arm on a log scale, so that small and large frames are equally
//! represented).

use octorotor::splitmix::SplitMix64;
use octorotor::{Geometry, PlantParams};

/// The ranges of the family.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Family {
    pub mass: (f64, f64),
    pub arm: (f64, f64),
    /// I_xx = I_yy = c m l².
    pub roll_inertia_factor: (f64, f64),
    /// I_zz / I_xx.
    pub yaw_ratio: (f64, f64),
    pub omega_max: (f64, f64),
    /// Hover speed / Ω_max.
    pub hover_fraction: (f64, f64),
    /// d / b.
    pub drag_ratio: f64,
}

impl Default for Family {
    fn default() -> Self {
        Self {
            mass: (0.5, 10.0),
            arm: (0.2, 1.0),
            roll_inertia_factor: (0.1, 0.3),
            yaw_ratio: (1.5, 2.5),
            omega_max: (600.0, 1000.0),
            hover_fraction: (0.4, 0.75),
            drag_ratio: 0.03,
        }
    }
}

/// Uniform in [lo, hi).
fn uniform(rng: &mut SplitMix64, (lo, hi): (f64, f64)) -> f64 {
    lo + (hi - lo) * rng.unit()
}

/// Log-uniform in [lo, hi).
fn log_uniform(rng: &mut SplitMix64, (lo, hi): (f64, f64)) -> f64 {
    (lo.ln() + (hi.ln() - lo.ln()) * rng.unit()).exp()
}

impl Family {
    /// Airframe `index` of the sample seeded by `seed`; the geometry cycles through
    /// [`Geometry::ALL`] with the index, so any run of consecutive indices covers all of them.
    pub fn sample(&self, seed: u64, index: u64) -> PlantParams {
        let mut rng = SplitMix64(seed ^ index.wrapping_mul(0xd134_2543_de82_ef95));
        let m = log_uniform(&mut rng, self.mass);
        let l = log_uniform(&mut rng, self.arm);
        let ixx = uniform(&mut rng, self.roll_inertia_factor) * m * l * l;
        let izz = uniform(&mut rng, self.yaw_ratio) * ixx;
        let omega_max = uniform(&mut rng, self.omega_max);
        let hover = uniform(&mut rng, self.hover_fraction) * omega_max;
        let defaults = PlantParams::default();
        let b = m * defaults.g / (8.0 * hover * hover);
        let all = Geometry::ALL;
        PlantParams {
            m,
            ixx,
            iyy: ixx,
            izz,
            b,
            d: self.drag_ratio * b,
            l,
            omega_max,
            geometry: all[(index % all.len() as u64) as usize],
            ..defaults
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_are_valid_repeatable_and_inside_the_family() {
        let f = Family::default();
        for i in 0..200 {
            let p = f.sample(7, i);
            assert_eq!(p, f.sample(7, i));
            p.validate().unwrap();
            assert!((0.5..=10.0).contains(&p.m) && (0.2..=1.0).contains(&p.l));
            let c = p.ixx / (p.m * p.l * p.l);
            assert!((0.1..=0.3).contains(&c) && p.iyy == p.ixx);
            assert!((1.5..=2.5).contains(&(p.izz / p.ixx)));
            let h = p.hover_speed() / p.omega_max;
            assert!((0.4 - 1e-12..=0.75 + 1e-12).contains(&h), "{h}");
        }
        assert_ne!(f.sample(7, 0), f.sample(8, 0));
    }
}
