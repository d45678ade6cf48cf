//! The rotor map of (49), the residual rotor speed Ω_d of (45), and control allocation.

use nalgebra::{SMatrix, SVector};
#[cfg(not(feature = "std"))]
use num_traits::Float as _;
use serde::{Deserialize, Serialize};

use crate::ROTORS;
use crate::params::PlantParams;

/// Wrench `[τz, τφ, τθ, τψ]` (N, N m, N m, N m).
pub type Wrench = SVector<f64, 4>;
/// One value per rotor.
pub type PerRotor = SVector<f64, ROTORS>;

/// Which rotor map the plant uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Geometry {
    /// B_Ω exactly as printed in (49): rotor pairs on the ±x and ±y arms.
    #[default]
    Printed,
    /// The true 45° star of the paper's Fig. 2: rotor i at arm angle (i − 1)·45°.
    Star45,
    /// Coaxial X8: four arms at 45°, 135°, 225°, 315°, an upper rotor (odd number) and a lower
    /// rotor (even number) of opposite spin on each; rotors 2k−1 and 2k sit on arm k
    /// (docs/deviations.md).
    Coaxial,
}

impl Geometry {
    /// Every geometry, in code order.
    pub const ALL: [Geometry; 3] = [Geometry::Printed, Geometry::Star45, Geometry::Coaxial];

    /// The name used in files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Geometry::Printed => "printed",
            Geometry::Star45 => "star45",
            Geometry::Coaxial => "coaxial",
        }
    }

    /// The integer code of the FMU parameter `geometry`.
    pub const fn code(self) -> i32 {
        match self {
            Geometry::Printed => 0,
            Geometry::Star45 => 1,
            Geometry::Coaxial => 2,
        }
    }

    /// What a `geometry` value may be, for error messages.
    pub const EXPECTED: &'static str = "a geometry code 0 (printed), 1 (star45) or 2 (coaxial), or one of the names printed, star45, coaxial";

    /// Inverse of [`Geometry::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|g| g.name() == name)
    }

    /// Inverse of [`Geometry::code`].
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            0 => Some(Geometry::Printed),
            1 => Some(Geometry::Star45),
            2 => Some(Geometry::Coaxial),
            _ => None,
        }
    }
}

/// A geometry is written by its name and read from its name or its FMU code. A visitor rather
/// than an untagged enum, which would buffer the value on the heap (the `no_std` build
/// allocates nothing); anything else than a known code or name gets the same message.
impl<'de> Deserialize<'de> for Geometry {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct CodeOrName;
        fn expected<E: serde::de::Error>() -> E {
            E::custom(format_args!("expected {}", Geometry::EXPECTED))
        }
        impl serde::de::Visitor<'_> for CodeOrName {
            type Value = Geometry;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str(Geometry::EXPECTED)
            }
            fn visit_i64<E: serde::de::Error>(self, code: i64) -> Result<Geometry, E> {
                i32::try_from(code)
                    .ok()
                    .and_then(Geometry::from_code)
                    .ok_or_else(expected)
            }
            fn visit_u64<E: serde::de::Error>(self, code: u64) -> Result<Geometry, E> {
                i32::try_from(code)
                    .ok()
                    .and_then(Geometry::from_code)
                    .ok_or_else(expected)
            }
            fn visit_str<E: serde::de::Error>(self, name: &str) -> Result<Geometry, E> {
                Geometry::from_name(name).ok_or_else(expected)
            }
            fn visit_f64<E: serde::de::Error>(self, _: f64) -> Result<Geometry, E> {
                Err(expected())
            }
            fn visit_bool<E: serde::de::Error>(self, _: bool) -> Result<Geometry, E> {
                Err(expected())
            }
        }
        deserializer.deserialize_any(CodeOrName)
    }
}

/// Spin direction of each rotor: the sign pattern shared by the τψ row of (49) and by (45).
pub const SPIN: [f64; ROTORS] = [-1.0, -1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0];

/// The coaxial X8's spins: upper and lower rotor of each arm turn opposite ways, and the upper
/// rotors alternate from arm to arm (as a quadrotor X's do), so that every arm can make yaw
/// torque of either sign.
pub const COAXIAL_SPIN: [f64; ROTORS] = [-1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0, -1.0];

impl Geometry {
    /// Spin direction of each rotor (the τψ row of B_Ω and Ω_d of (45)).
    pub fn spin(self) -> [f64; ROTORS] {
        match self {
            Geometry::Printed | Geometry::Star45 => SPIN,
            Geometry::Coaxial => COAXIAL_SPIN,
        }
    }
}

/// B_Ω, its pseudo-inverse and the speed limit: everything needed to go between rotor speeds and the
/// wrench.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorMap {
    /// B_Ω: wrench = B_Ω · [Ω1², …, Ω8²].
    pub b_omega: SMatrix<f64, 4, ROTORS>,
    /// B_Ω⁺ = B_Ωᵀ (B_Ω B_Ωᵀ)⁻¹ (B_Ω has full row rank for both geometries).
    pub pseudo_inverse: SMatrix<f64, ROTORS, 4>,
    /// Ω_max (rad/s).
    pub omega_max: f64,
    /// Spin direction of each rotor ([`Geometry::spin`]).
    pub spin: [f64; ROTORS],
}

impl RotorMap {
    /// The map of `params`, or `None` when B_Ω B_Ωᵀ cannot be inverted in floating point or the
    /// pseudo-inverse is not finite (extreme b, d, l: [`PlantParams::validate`] refuses them).
    pub fn try_new(params: &PlantParams) -> Option<Self> {
        let (b, d, l) = (params.b, params.d, params.l);
        let bl = b * l;
        let spin = params.geometry.spin();
        let mut b_omega = SMatrix::<f64, 4, ROTORS>::zeros();
        for i in 0..ROTORS {
            b_omega[(0, i)] = b;
            b_omega[(3, i)] = d * spin[i];
        }
        match params.geometry {
            Geometry::Printed => {
                let roll = [0.0, 0.0, -bl, -bl, 0.0, 0.0, bl, bl];
                let pitch = [bl, bl, 0.0, 0.0, -bl, -bl, 0.0, 0.0];
                for i in 0..ROTORS {
                    b_omega[(1, i)] = roll[i];
                    b_omega[(2, i)] = pitch[i];
                }
            }
            Geometry::Star45 => {
                // Signs chosen so that the star reduces to the printed matrix's sign pattern on the
                // arms the two share: rotor 1 (0°) pitches up, rotor 7 (270°) rolls positive.
                for i in 0..ROTORS {
                    let angle = (i as f64) * core::f64::consts::FRAC_PI_4;
                    b_omega[(1, i)] = -bl * angle.sin();
                    b_omega[(2, i)] = bl * angle.cos();
                }
            }
            Geometry::Coaxial => {
                // The star's sign convention, with rotors 2k−1 and 2k on the arm at 45° + (k−1)·90°;
                // both rotors of an arm act at the same point (no wake interference: the lower
                // rotor's thrust coefficient is b as well, docs/deviations.md).
                for i in 0..ROTORS {
                    let arm = (i / 2) as f64;
                    let angle = core::f64::consts::FRAC_PI_4 * (1.0 + 2.0 * arm);
                    b_omega[(1, i)] = -bl * angle.sin();
                    b_omega[(2, i)] = bl * angle.cos();
                }
            }
        }
        let gram = b_omega * b_omega.transpose();
        let pseudo_inverse = b_omega.transpose() * gram.try_inverse()?;
        if !(b_omega.iter().all(|x| x.is_finite()) && pseudo_inverse.iter().all(|x| x.is_finite()))
        {
            return None;
        }
        Some(Self {
            b_omega,
            pseudo_inverse,
            omega_max: params.omega_max,
            spin,
        })
    }

    /// The map of validated parameters.
    ///
    /// # Panics
    /// When `params` fail [`PlantParams::validate`] in a way that makes the map singular.
    pub fn new(params: &PlantParams) -> Self {
        Self::try_new(params)
            .expect("B_Ω B_Ωᵀ is invertible for parameters that pass PlantParams::validate")
    }

    /// Wrench produced by squared rotor speeds.
    pub fn wrench(&self, omega_squared: &PerRotor) -> Wrench {
        self.b_omega * omega_squared
    }

    /// Rotor speeds realising a wrench in the least-squares sense, each Ω² clamped to [0, Ω_max²]
    /// (SPEC §3, correction 1).
    pub fn allocate(&self, wrench: &Wrench) -> PerRotor {
        let limit = self.omega_max * self.omega_max;
        (self.pseudo_inverse * wrench).map(|w2| crate::float::clamp(w2, 0.0, limit).sqrt())
    }

    /// Clamps received rotor commands to [0, Ω_max] (a NaN command becomes 0: a rotor cannot spin
    /// at an undefined speed, and the plant must keep integrating).
    pub fn clamp(&self, omega: &PerRotor) -> PerRotor {
        omega.map(|w| {
            if w.is_nan() {
                0.0
            } else {
                crate::float::clamp(w, 0.0, self.omega_max)
            }
        })
    }
}

impl RotorMap {
    /// Residual rotor speed of (45): Ω_d = Σ spin_i Ω_i.
    pub fn residual_speed(&self, omega: &PerRotor) -> f64 {
        omega.iter().zip(self.spin).map(|(w, s)| s * w).sum()
    }
}

/// The wrench `[m (u_z + g), τφ, τθ, τψ]` that realises the inner-loop input u_p = [u_z, τφ, τθ, τψ].
pub fn wrench_from_inner_input(u_p: &SVector<f64, 4>, params: &PlantParams) -> Wrench {
    Wrench::new(params.m * (u_p[0] + params.g), u_p[1], u_p[2], u_p[3])
}

/// The inner-loop input u_p = [τz/m − g, τφ, τθ, τψ] of a wrench (paper §V, u_z = τz/m − g).
pub fn inner_input_from_wrench(wrench: &Wrench, params: &PlantParams) -> SVector<f64, 4> {
    SVector::<f64, 4>::new(
        wrench[0] / params.m - params.g,
        wrench[1],
        wrench[2],
        wrench[3],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn maps() -> [RotorMap; 3] {
        Geometry::ALL.map(|geometry| {
            RotorMap::new(&PlantParams {
                geometry,
                ..Default::default()
            })
        })
    }

    #[test]
    fn pseudo_inverse_is_a_right_inverse_on_the_range() {
        for map in maps() {
            let identity = map.b_omega * map.pseudo_inverse;
            assert!((identity - SMatrix::<f64, 4, 4>::identity()).abs().max() < 1e-9);
        }
    }

    #[test]
    fn printed_map_matches_equation_49() {
        let p = PlantParams::default();
        let map = RotorMap::new(&p);
        let bl = p.b * p.l;
        assert_eq!(
            map.b_omega.row(0).iter().copied().collect::<Vec<_>>(),
            vec![p.b; 8]
        );
        assert_eq!(map.b_omega[(1, 2)], -bl);
        assert_eq!(map.b_omega[(1, 7)], bl);
        assert_eq!(map.b_omega[(2, 0)], bl);
        assert_eq!(map.b_omega[(2, 5)], -bl);
        assert_eq!(map.b_omega[(3, 0)], -p.d);
        assert_eq!(map.b_omega[(3, 3)], p.d);
    }

    #[test]
    fn star_rotor_arms_are_45_degrees_apart() {
        let p = PlantParams {
            geometry: Geometry::Star45,
            ..Default::default()
        };
        let map = RotorMap::new(&p);
        for i in 0..ROTORS {
            let arm = (map.b_omega[(1, i)].powi(2) + map.b_omega[(2, i)].powi(2)).sqrt();
            assert!((arm - p.b * p.l).abs() < 1e-15);
            let angle = (-map.b_omega[(1, i)]).atan2(map.b_omega[(2, i)]);
            let expected = i as f64 * std::f64::consts::FRAC_PI_4;
            let wrapped = (angle - expected).rem_euclid(std::f64::consts::TAU);
            assert!(wrapped < 1e-12 || (std::f64::consts::TAU - wrapped) < 1e-12);
        }
    }

    #[test]
    fn hover_allocation_gives_equal_hover_speeds() {
        let p = PlantParams::default();
        for map in maps() {
            let omega = map.allocate(&Wrench::new(p.m * p.g, 0.0, 0.0, 0.0));
            for w in omega.iter() {
                assert!((w - p.hover_speed()).abs() < 1e-9, "{w}");
            }
        }
    }

    #[test]
    fn allocation_clamps_to_the_speed_range() {
        let map = RotorMap::new(&PlantParams::default());
        let huge = map.allocate(&Wrench::new(1e6, 0.0, 0.0, 0.0));
        assert!(huge.iter().all(|&w| w == map.omega_max));
        let negative = map.allocate(&Wrench::new(-10.0, 0.0, 0.0, 0.0));
        assert!(negative.iter().all(|&w| w == 0.0));
        let commands =
            PerRotor::from_column_slice(&[-5.0, 900.0, f64::NAN, 1.0, 2.0, 3.0, 4.0, 5.0]);
        let clamped = map.clamp(&commands);
        assert_eq!(clamped[0], 0.0);
        assert_eq!(clamped[1], 800.0);
        assert_eq!(clamped[2], 0.0);
    }

    #[test]
    fn residual_speed_follows_equation_45() {
        let omega = PerRotor::from_column_slice(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
        assert_eq!(
            RotorMap::new(&PlantParams::default()).residual_speed(&omega),
            -1.0 - 2.0 + 3.0 + 4.0 - 5.0 - 6.0 + 7.0 + 8.0
        );
        let coaxial = RotorMap::new(&PlantParams {
            geometry: Geometry::Coaxial,
            ..Default::default()
        });
        assert_eq!(
            coaxial.residual_speed(&omega),
            -1.0 + 2.0 + 3.0 - 4.0 - 5.0 + 6.0 + 7.0 - 8.0
        );
    }

    #[test]
    fn coaxial_rotor_pairs_share_an_arm_and_spin_opposite_ways() {
        let p = PlantParams {
            geometry: Geometry::Coaxial,
            ..Default::default()
        };
        let map = RotorMap::new(&p);
        for arm in 0..4 {
            let (upper, lower) = (map.b_omega.column(2 * arm), map.b_omega.column(2 * arm + 1));
            assert_eq!(upper.fixed_rows::<3>(0), lower.fixed_rows::<3>(0));
            assert_eq!(upper[3], -lower[3]);
            assert!((upper[1].hypot(upper[2]) - p.b * p.l).abs() < 1e-15);
            // arms at 45°, 135°, 225°, 315°
            let angle = (-upper[1])
                .atan2(upper[2])
                .rem_euclid(std::f64::consts::TAU);
            let expected = std::f64::consts::FRAC_PI_4 * (1 + 2 * arm) as f64;
            assert!((angle - expected).abs() < 1e-12, "arm {arm}: {angle}");
        }
        // The upper rotors alternate spin, so that each spin direction has one rotor on every arm.
        assert_eq!(COAXIAL_SPIN.iter().sum::<f64>(), 0.0);
    }

    #[test]
    fn allocation_round_trips_every_wrench_inside_the_limits() {
        let p = PlantParams::default();
        let hover = p.m * p.g;
        for map in maps() {
            for wrench in [
                Wrench::new(hover, 0.0, 0.0, 0.0),
                Wrench::new(hover * 1.1, 0.3, -0.2, 0.05),
                Wrench::new(hover * 0.9, -0.4, 0.4, -0.04),
            ] {
                let omega = map.allocate(&wrench);
                assert!(omega.iter().all(|&w| w > 0.0 && w < map.omega_max));
                let back = map.wrench(&omega.map(|w| w * w));
                assert!((back - wrench).abs().max() < 1e-9, "{back} vs {wrench}");
            }
        }
    }
}
