//! Faults and disturbances of SPEC §2, each with its own onset time.
//!
//! Field names are the plant FMU's parameter names (`loe[1..4]` is `loe[0..4]` here). Every fault is
//! off by default (magnitude zero).

use nalgebra::{SVector, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

#[cfg(not(feature = "std"))]
use num_traits::Float as _;

use crate::geometry::PerRotor;
use crate::time::at_or_after;
use crate::{ROTORS, STATES};

/// Measured-channel vector (same order as the state).
pub type Channels = SVector<f64, STATES>;

/// Every fault and disturbance the plant can inject.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FaultConfig {
    /// Virtual-channel loss of effectiveness w on (u_z, τφ, τθ, τψ), in [0, 1]:
    /// u_p,eff = (1 − w) ⊙ u_p, so the true actuator fault is f_a = −w ⊙ u_p (SPEC §2).
    pub loe: [f64; 4],
    /// Onset of each virtual-channel LOE (s).
    pub loe_t0: [f64; 4],
    /// Per-rotor loss of effectiveness λ in [0, 1]: Ω_i² ← (1 − λ_i) Ω_i²; λ = 1 is a dead rotor.
    pub rotor_loe: [f64; ROTORS],
    /// Onset of each rotor's LOE (s).
    pub rotor_loe_t0: [f64; ROTORS],
    /// Constant bias per measured channel (channel unit).
    pub sensor_bias: [f64; STATES],
    /// Amplitude a of the sine fault a·sin(2π f t) per channel, as in (55) (channel unit).
    pub sensor_sine_amp: [f64; STATES],
    /// Frequency f of the sine fault (Hz).
    pub sensor_sine_freq: [f64; STATES],
    /// Drift rate per channel (channel unit per second), counted from the onset.
    pub sensor_drift: [f64; STATES],
    /// Onset of each channel's sensor fault (s).
    pub sensor_t0: [f64; STATES],
    /// Standard deviation of white measurement noise per channel (channel unit).
    pub noise_std: [f64; STATES],
    /// Seed of the measurement noise and of the gusts.
    pub noise_seed: u64,
    /// Constant wind force, world frame (N).
    pub wind: [f64; 3],
    /// Standard deviation of the first-order (Dryden-like) gust force per axis (N).
    pub gust_std: [f64; 3],
    /// Correlation time of the gusts (s).
    pub gust_tau: f64,
}

impl Default for FaultConfig {
    fn default() -> Self {
        Self {
            loe: [0.0; 4],
            loe_t0: [0.0; 4],
            rotor_loe: [0.0; ROTORS],
            rotor_loe_t0: [0.0; ROTORS],
            sensor_bias: [0.0; STATES],
            sensor_sine_amp: [0.0; STATES],
            sensor_sine_freq: [0.0; STATES],
            sensor_drift: [0.0; STATES],
            sensor_t0: [0.0; STATES],
            noise_std: [0.0; STATES],
            noise_seed: 1,
            wind: [0.0; 3],
            gust_std: [0.0; 3],
            gust_tau: 1.0,
        }
    }
}

/// A fault parameter outside its domain; `field` is the FMU name with its 1-based index.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("fault parameter `{field}` = {value} is invalid: {reason}")]
pub struct FaultError {
    pub field: FaultField,
    pub value: f64,
    pub reason: &'static str,
}

/// A fault parameter's FMU name: an element of an array (`loe[2]`, 1-based) or a scalar
/// (`gust_tau`). Not a `String`, so that validation allocates nothing (the `no_std` build).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FaultField {
    pub name: &'static str,
    /// The 1-based element, for arrays.
    pub index: Option<usize>,
}

impl core::fmt::Display for FaultField {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.index {
            Some(i) => write!(f, "{}[{i}]", self.name),
            None => f.write_str(self.name),
        }
    }
}

/// Keys of the two independent random streams derived from `noise_seed`.
const NOISE_KEY: u64 = 0x6e6f_6973_655f_6b65; // "noise_ke"
const GUST_KEY: u64 = 0x6775_7374_5f6b_6579; // "gust_key"

impl FaultConfig {
    /// Checks every field; the error names the first bad one (`loe[2]`, `gust_tau`, …).
    pub fn validate(&self) -> Result<(), FaultError> {
        fn check(
            name: &'static str,
            values: &[f64],
            ok: impl Fn(f64) -> bool,
            reason: &'static str,
        ) -> Result<(), FaultError> {
            match values.iter().position(|&v| !ok(v)) {
                None => Ok(()),
                Some(i) => Err(FaultError {
                    field: FaultField {
                        name,
                        index: Some(i + 1),
                    },
                    value: values[i],
                    reason,
                }),
            }
        }
        let unit = |v: f64| (0.0..=1.0).contains(&v);
        let finite = |v: f64| v.is_finite();
        let non_negative = |v: f64| v.is_finite() && v >= 0.0;
        check("loe", &self.loe, unit, "must be in [0, 1]")?;
        check("loe_t0", &self.loe_t0, finite, "must be finite")?;
        check("rotor_loe", &self.rotor_loe, unit, "must be in [0, 1]")?;
        check("rotor_loe_t0", &self.rotor_loe_t0, finite, "must be finite")?;
        check("sensor_bias", &self.sensor_bias, finite, "must be finite")?;
        check(
            "sensor_sine_amp",
            &self.sensor_sine_amp,
            finite,
            "must be finite",
        )?;
        check(
            "sensor_sine_freq",
            &self.sensor_sine_freq,
            non_negative,
            "must be finite and >= 0",
        )?;
        check("sensor_drift", &self.sensor_drift, finite, "must be finite")?;
        check("sensor_t0", &self.sensor_t0, finite, "must be finite")?;
        check(
            "noise_std",
            &self.noise_std,
            non_negative,
            "must be finite and >= 0",
        )?;
        check("wind", &self.wind, finite, "must be finite")?;
        check(
            "gust_std",
            &self.gust_std,
            non_negative,
            "must be finite and >= 0",
        )?;
        if !(self.gust_tau.is_finite() && self.gust_tau > 0.0) {
            return Err(FaultError {
                field: FaultField {
                    name: "gust_tau",
                    index: None,
                },
                value: self.gust_tau,
                reason: "must be finite and > 0",
            });
        }
        Ok(())
    }

    /// Virtual-channel LOE factors w active at time t.
    pub fn virtual_loe(&self, t: f64) -> SVector<f64, 4> {
        SVector::from_fn(|i, _| {
            if at_or_after(t, self.loe_t0[i]) {
                self.loe[i]
            } else {
                0.0
            }
        })
    }

    /// Per-rotor LOE factors λ active at time t.
    pub fn rotor_loss(&self, t: f64) -> PerRotor {
        PerRotor::from_fn(|i, _| {
            if at_or_after(t, self.rotor_loe_t0[i]) {
                self.rotor_loe[i]
            } else {
                0.0
            }
        })
    }

    /// True sensor fault f_s(t) on every measured channel (bias + sine + drift after the onset). The
    /// sine uses absolute time, as (55) does.
    pub fn sensor_fault(&self, t: f64) -> Channels {
        Channels::from_fn(|i, _| {
            let t0 = self.sensor_t0[i];
            if !at_or_after(t, t0) {
                return 0.0;
            }
            let sine = if self.sensor_sine_amp[i] != 0.0 {
                self.sensor_sine_amp[i]
                    * (core::f64::consts::TAU * self.sensor_sine_freq[i] * t).sin()
            } else {
                0.0
            };
            self.sensor_bias[i] + sine + self.sensor_drift[i] * (t - t0)
        })
    }

    /// `true` when any channel has measurement noise.
    pub fn has_noise(&self) -> bool {
        self.noise_std.iter().any(|&s| s > 0.0)
    }

    /// `true` when any axis has gusts.
    pub fn has_gusts(&self) -> bool {
        self.gust_std.iter().any(|&s| s > 0.0)
    }

    /// Measurement noise of output sample number `sample`: a pure function of (seed, sample), so the
    /// same sample is reproduced after a state restore and in any process. Each sample draws from its
    /// own ChaCha stream.
    pub fn noise(&self, sample: u64) -> Channels {
        if !self.has_noise() {
            return Channels::zeros();
        }
        let mut rng = ChaCha8Rng::seed_from_u64(self.noise_seed ^ NOISE_KEY);
        rng.set_stream(sample);
        Channels::from_fn(|i, _| {
            let n: f64 = StandardNormal.sample(&mut rng);
            self.noise_std[i] * n
        })
    }

    /// Advances the gust force over one internal step `dt` (exact discretisation of the
    /// Ornstein–Uhlenbeck process ġ = −g/τ + σ √(2/τ) w): a pure function of (seed, substep).
    pub fn advance_gust(&self, gust: &Vector3<f64>, substep: u64, dt: f64) -> Vector3<f64> {
        if !self.has_gusts() {
            return Vector3::zeros();
        }
        let decay = (-dt / self.gust_tau).exp();
        let spread = (1.0 - decay * decay).sqrt();
        let mut rng = ChaCha8Rng::seed_from_u64(self.noise_seed ^ GUST_KEY);
        rng.set_stream(substep);
        Vector3::from_fn(|i, _| {
            let n: f64 = StandardNormal.sample(&mut rng);
            gust[i] * decay + self.gust_std[i] * spread * n
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_fault_turns_on_exactly_at_its_onset() {
        let mut f = FaultConfig::default();
        f.loe[1] = 0.8;
        f.loe_t0[1] = 5.0;
        f.rotor_loe[4] = 1.0;
        f.rotor_loe_t0[4] = 3.0;
        f.sensor_bias[3] = 0.25;
        f.sensor_t0[3] = 5.0;
        f.sensor_sine_amp[2] = 0.5;
        f.sensor_sine_freq[2] = 0.5;
        f.sensor_t0[2] = 4.5; // sin(2π·0.5·4.5) = 1, so the onset jump is visible
        f.sensor_drift[8] = 0.01;
        f.sensor_t0[8] = 7.0;
        let before = 1e-6;
        assert_eq!(f.virtual_loe(5.0 - before)[1], 0.0);
        assert_eq!(f.virtual_loe(5.0)[1], 0.8);
        assert_eq!(f.virtual_loe(5.0)[0], 0.0);
        assert_eq!(f.rotor_loss(3.0 - before)[4], 0.0);
        assert_eq!(f.rotor_loss(3.0)[4], 1.0);
        assert_eq!(f.sensor_fault(5.0 - before)[3], 0.0);
        assert_eq!(f.sensor_fault(5.0)[3], 0.25);
        assert_eq!(f.sensor_fault(4.5 - before)[2], 0.0);
        assert!((f.sensor_fault(4.5)[2] - 0.5).abs() < 1e-12);
        assert_eq!(f.sensor_fault(7.0 - before)[8], 0.0);
        assert_eq!(f.sensor_fault(7.0)[8], 0.0);
        assert!((f.sensor_fault(9.0)[8] - 0.02).abs() < 1e-15);
        // Channels without a fault stay clean.
        assert_eq!(f.sensor_fault(9.0)[0], 0.0);
    }

    #[test]
    fn invalid_fault_is_named_with_its_fmu_index() {
        let mut f = FaultConfig::default();
        f.loe[2] = 1.5;
        assert!(f.validate().unwrap_err().to_string().contains("`loe[3]`"));
        let mut f = FaultConfig::default();
        f.noise_std[11] = -0.1;
        assert!(
            f.validate()
                .unwrap_err()
                .to_string()
                .contains("`noise_std[12]`")
        );
        let f = FaultConfig {
            gust_tau: 0.0,
            ..Default::default()
        };
        assert!(f.validate().unwrap_err().to_string().contains("gust_tau"));
    }

    #[test]
    fn noise_is_seeded_reproducible_and_has_the_stated_spread() {
        let mut f = FaultConfig::default();
        f.noise_std[0] = 0.01;
        assert_eq!(f.noise(17), f.noise(17));
        assert_ne!(f.noise(17), f.noise(18));
        let n = 20_000;
        let var: f64 = (0..n).map(|k| f.noise(k)[0].powi(2)).sum::<f64>() / n as f64;
        assert!((var.sqrt() - 0.01).abs() < 0.0003, "std {}", var.sqrt());
        assert_eq!(f.noise(3)[1], 0.0);
        let other_seed = FaultConfig { noise_seed: 2, ..f };
        assert_ne!(f.noise(17), other_seed.noise(17));
    }

    #[test]
    fn gusts_have_the_stated_stationary_spread() {
        let f = FaultConfig {
            gust_std: [0.5, 0.0, 0.0],
            gust_tau: 0.5,
            ..Default::default()
        };
        let mut g = Vector3::zeros();
        let (mut sum_sq, mut count) = (0.0, 0);
        for k in 0..200_000u64 {
            g = f.advance_gust(&g, k, 1e-3);
            if k > 5000 {
                sum_sq += g[0] * g[0];
                count += 1;
            }
        }
        let std = (sum_sq / count as f64).sqrt();
        assert!((std - 0.5).abs() < 0.05, "gust std {std}");
        assert_eq!(g[1], 0.0);
    }
}
