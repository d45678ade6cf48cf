//! The gains resolved to fixed-size matrices: what [`crate::ControllerCore`] runs on.
//!
//! A gains file (SPEC §5) holds matrices as nested vectors, LMI reports and certificates; the
//! controller needs only the matrices, checked for shape once. [`FixedGains`] is that subset in
//! fixed-size values, so it needs no allocation: the host makes it from a gains file
//! ([`Gains::fixed`](crate::Gains::fixed), `std`), a flight controller from a binary blob
//! (`ftc-fc`, written by `synth export`), and both give the controller the same bits.

use nalgebra::{SMatrix, SVector};
use octorotor::PlantParams;

use crate::gains::{Ftc1Gains, ObserverDesign};

/// One observer design's gains (SPEC §4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedObserverGains {
    /// Filter pole a_f the gains were designed for.
    pub a_f: f64,
    /// L with rows in the augmented order [position (4), velocity (4), ω̂ (4)]: design B's 8×8
    /// gain acts on [v̂; ω̂] only and sits in rows 4..12, its position rows zero.
    pub l: SMatrix<f64, 12, 8>,
    /// Fault-law gain R of f̂̇ = Γ (R e_y − Σ f̂).
    pub r: SMatrix<f64, 8, 8>,
    /// Diagonals of Γ and Σ.
    pub gamma: SVector<f64, 8>,
    pub sigma: SVector<f64, 8>,
}

/// Every gain any controller code uses, for the airframe `plant`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedGains {
    /// The airframe the gains were designed for, and its `PlantParams::design_digest`.
    pub plant: PlantParams,
    pub plant_digest: [u8; 32],
    /// State feedback F (proposed law, nominal) and its largest singular value ‖F‖ of (34).
    pub f: SMatrix<f64, 4, 8>,
    pub f_norm: f64,
    /// FTC-II's K∞ and ‖K∞‖.
    pub k_inf: SMatrix<f64, 4, 8>,
    pub k_inf_norm: f64,
    pub partitioned: FixedObserverGains,
    pub augmented: FixedObserverGains,
    pub ftc1: Ftc1Gains,
}

/// The first field of [`FixedGains`] outside its domain, by its gains-file name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("gains field `{field}` is invalid: {reason}")]
pub struct FixedGainsError {
    pub field: &'static str,
    pub reason: &'static str,
}

impl FixedGains {
    /// Checks what [`Gains::validate`](crate::Gains::validate) checks of the fields the
    /// controller uses (a gains file passes it by construction; a blob read on a flight
    /// controller may not): the airframe valid and its digest its own, every matrix finite,
    /// a_f, Γ, Σ and FTC-I's constants > 0, γ_max ≥ γ_min, the norms finite and ≥ 0.
    pub fn validate(&self) -> Result<(), FixedGainsError> {
        let fail = |field, reason| Err(FixedGainsError { field, reason });
        if self.plant.validate().is_err() {
            return fail("plant", "fails the plant's own validation");
        }
        if self.plant.design_digest() != self.plant_digest {
            return fail(
                "plant_hash",
                "does not match the gains' own plant parameters",
            );
        }
        let finite = |xs: &[f64]| xs.iter().all(|x| x.is_finite());
        let positive = |xs: &[f64]| xs.iter().all(|x| x.is_finite() && *x > 0.0);
        for (field, m, norm) in [
            ("F", &self.f, self.f_norm),
            ("ftc2.k_inf", &self.k_inf, self.k_inf_norm),
        ] {
            if !finite(m.as_slice()) {
                return fail(field, "contains a non-finite value");
            }
            if !(norm.is_finite() && norm >= 0.0) {
                return fail(field, "its norm is not finite and >= 0");
            }
        }
        for (o, names) in [
            (&self.partitioned, PARTITIONED_FIELDS),
            (&self.augmented, AUGMENTED_FIELDS),
        ] {
            let checks = [
                (positive(&[o.a_f]), "must be finite and > 0"),
                (finite(o.l.as_slice()), "contains a non-finite value"),
                (finite(o.r.as_slice()), "contains a non-finite value"),
                (positive(o.gamma.as_slice()), "must be finite and > 0"),
                (positive(o.sigma.as_slice()), "must be finite and > 0"),
            ];
            if let Some(i) = checks.iter().position(|c| !c.0) {
                return fail(names[i], checks[i].1);
            }
        }
        if self
            .partitioned
            .l
            .fixed_rows::<4>(0)
            .iter()
            .any(|x| *x != 0.0)
        {
            return fail(
                "observer.partitioned.L",
                "design B has no position rows (rows 1-4 of the 12-row form must be 0)",
            );
        }
        let f1 = &self.ftc1;
        for (field, values) in [
            ("ftc1.lambda", &f1.lambda[..]),
            ("ftc1.k_c", &f1.k_c),
            ("ftc1.phi", &f1.phi),
            ("ftc1.kappa", &[f1.kappa]),
            ("ftc1.gamma_min", &[f1.gamma_min]),
        ] {
            if !positive(values) {
                return fail(field, "must be finite and > 0");
            }
        }
        if !(f1.gamma_max.is_finite() && f1.gamma_max >= f1.gamma_min) {
            return fail("ftc1.gamma_max", "must be finite and >= gamma_min");
        }
        Ok(())
    }

    /// The gains of one observer design.
    pub fn observer(&self, design: ObserverDesign) -> &FixedObserverGains {
        match design {
            ObserverDesign::Augmented => &self.augmented,
            ObserverDesign::Partitioned => &self.partitioned,
        }
    }
}

/// The gains-file names of [`FixedObserverGains`]' fields, in the order `validate` checks them.
const PARTITIONED_FIELDS: [&str; 5] = [
    "observer.partitioned.a_f",
    "observer.partitioned.L",
    "observer.partitioned.R",
    "observer.partitioned.gamma",
    "observer.partitioned.sigma",
];
const AUGMENTED_FIELDS: [&str; 5] = [
    "observer.augmented.a_f",
    "observer.augmented.L",
    "observer.augmented.R",
    "observer.augmented.gamma",
    "observer.augmented.sigma",
];

#[cfg(feature = "std")]
mod from_file {
    use super::*;
    use crate::gains::{Gains, GainsError, ObserverGains, fixed_matrix};

    impl ObserverGains {
        /// The gains of `design` in fixed-size form; a wrong shape or a non-finite entry is
        /// named by its field (`observer.partitioned.L`).
        pub fn fixed(&self, design: ObserverDesign) -> Result<FixedObserverGains, GainsError> {
            let section = format!("observer.{}", design.name());
            let mut l = SMatrix::<f64, 12, 8>::zeros();
            match design {
                ObserverDesign::Partitioned => {
                    let l8 = fixed_matrix::<8, 8>(&format!("{section}.L"), &self.l)?;
                    l.fixed_view_mut::<8, 8>(4, 0).copy_from(&l8);
                }
                ObserverDesign::Augmented => {
                    l = fixed_matrix::<12, 8>(&format!("{section}.L"), &self.l)?
                }
            }
            let r = fixed_matrix::<8, 8>(&format!("{section}.R"), &self.r)?;
            let diagonal = |name: &str, values: &[f64]| -> Result<SVector<f64, 8>, GainsError> {
                let row = vec![values.to_vec()];
                Ok(fixed_matrix::<1, 8>(&format!("{section}.{name}"), &row)?.transpose())
            };
            Ok(FixedObserverGains {
                a_f: self.a_f,
                l,
                r,
                gamma: diagonal("gamma", &self.gamma)?,
                sigma: diagonal("sigma", &self.sigma)?,
            })
        }
    }

    impl Gains {
        /// The matrices the controllers run on, shape-checked (the file should have passed
        /// [`Gains::validate`]; this checks shapes again, so it never indexes out of range).
        pub fn fixed(&self) -> Result<FixedGains, GainsError> {
            let f = fixed_matrix::<4, 8>("F", &self.f)?;
            let k_inf = fixed_matrix::<4, 8>("ftc2.k_inf", &self.ftc2.k_inf)?;
            Ok(FixedGains {
                plant: self.plant,
                plant_digest: self.plant.design_digest(),
                f_norm: crate::controller::spectral_norm(&f),
                f,
                k_inf_norm: crate::controller::spectral_norm(&k_inf),
                k_inf,
                partitioned: self
                    .observer
                    .partitioned
                    .fixed(ObserverDesign::Partitioned)?,
                augmented: self.observer.augmented.fixed(ObserverDesign::Augmented)?,
                ftc1: self.ftc1,
            })
        }
    }
}
