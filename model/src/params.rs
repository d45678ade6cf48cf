//! Physical parameters of the octorotor (SPEC §2).
//!
//! The paper's Table 2 is empty in the published text; the defaults are the star-shaped octorotor of
//! Adîr & Stoica (INCAS Bulletin, 2012), used in related octorotor work, as SPEC §2 prescribes. Field
//! names in files are the FMU parameter names (`m`, `Ixx`, `Omega_max`, …), so a plant file, a gains
//! file and an FMU parameter set all speak the same language.

#[cfg(not(feature = "std"))]
use num_traits::Float as _;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
#[cfg(feature = "std")]
use std::path::Path;

use crate::geometry::{Geometry, RotorMap};
#[cfg(feature = "std")]
use crate::snapshot::Writer;
use crate::snapshot::{Reader, SnapshotError};

/// The fastest motor lag the plant integrates: half of the largest RK4 substep, so that
/// dt / τ ≤ 2, inside RK4's stability interval (−2.78, 0] where its step factor is positive
/// (no overshoot).
pub const MIN_TAU_MOTOR: f64 = 0.5 * crate::rk4::DT_MAX;

/// Physical parameters of the plant. Every one is a parameter of the plant FMU.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantParams {
    /// Mass (kg).
    pub m: f64,
    /// Gravitational acceleration (m/s²).
    pub g: f64,
    /// Roll inertia (kg m²).
    #[serde(rename = "Ixx")]
    pub ixx: f64,
    /// Pitch inertia (kg m²).
    #[serde(rename = "Iyy")]
    pub iyy: f64,
    /// Yaw inertia (kg m²).
    #[serde(rename = "Izz")]
    pub izz: f64,
    /// Rotor inertia (kg m²); 0 switches the gyroscopic term off.
    #[serde(rename = "Jr")]
    pub jr: f64,
    /// Thrust coefficient (N s²).
    pub b: f64,
    /// Drag coefficient (N m s²).
    pub d: f64,
    /// Arm length (m).
    pub l: f64,
    /// Largest rotor speed (rad/s).
    #[serde(rename = "Omega_max")]
    pub omega_max: f64,
    /// Motor time constant (s); 0 is the paper's ideal motor.
    #[serde(default)]
    pub tau_motor: f64,
    /// Rotor map: the paper's printed B_Ω (default) or the true 45° star.
    #[serde(default)]
    pub geometry: Geometry,
}

impl Default for PlantParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A parameter that fails validation, or a plant file that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A field has a value outside its domain.
    #[error("plant parameter `{field}` = {value} is invalid: {reason}")]
    Invalid {
        field: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// b, d and l are each valid but give a rotor map that floating point cannot invert.
    #[error(
        "plant parameters b = {b}, d = {d}, l = {l} give a rotor map B_Ω that is singular in floating point (B_Ω B_Ωᵀ cannot be inverted, or its inverse is not finite)"
    )]
    RotorMap { b: f64, d: f64, l: f64 },
    /// A name that is not a plant parameter.
    #[cfg(feature = "std")]
    #[error("unknown plant parameter `{name}`{}", nearest.map(|n| format!(" (did you mean `{n}`?)")).unwrap_or_default())]
    Unknown {
        name: String,
        nearest: Option<&'static str>,
    },
    /// A value of the wrong kind for its field.
    #[cfg(feature = "std")]
    #[error("plant parameter `{field}`: expected {expected}, found {found}")]
    WrongType {
        field: &'static str,
        expected: &'static str,
        found: String,
    },
    /// The file could not be read or parsed, or one of its fields is wrong.
    #[cfg(feature = "std")]
    #[error("plant file {path}: {message}")]
    File { path: String, message: String },
}

/// A value given for a plant parameter: a number, or (for `geometry` only) a name.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FieldValue<'a> {
    Number(f64),
    Name(&'a str),
}

/// The plant parameters by their file/FMU names: what a plant file, `--set` and the FMUs accept.
pub const FIELDS: [&str; 12] = [
    "m",
    "g",
    "Ixx",
    "Iyy",
    "Izz",
    "Jr",
    "b",
    "d",
    "l",
    "Omega_max",
    "tau_motor",
    "geometry",
];

/// `name` as one of [`FIELDS`], or the error naming the nearest one.
#[cfg(feature = "std")]
fn field_name(name: &str) -> Result<&'static str, ParamError> {
    FIELDS
        .iter()
        .find(|f| **f == name)
        .copied()
        .ok_or_else(|| ParamError::Unknown {
            name: name.to_string(),
            nearest: crate::names::nearest(name, &FIELDS),
        })
}

/// The coefficients c1…c8 of (44).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertiaCoefficients {
    pub c1: f64,
    pub c2: f64,
    pub c3: f64,
    pub c4: f64,
    pub c5: f64,
    pub c6: f64,
    pub c7: f64,
    pub c8: f64,
}

impl PlantParams {
    /// SPEC §2's airframe: the one place the defaults are written (the FMUs' start values are
    /// read from it).
    pub const DEFAULT: PlantParams = PlantParams {
        m: 1.64,
        g: 9.81,
        ixx: 0.044,
        iyy: 0.044,
        izz: 0.088,
        jr: 9e-5,
        b: 1e-5,
        d: 3e-7,
        l: 0.4,
        omega_max: 800.0,
        tau_motor: 0.0,
        geometry: Geometry::Printed,
    };

    /// Checks every field; the error names the first field that is out of its domain.
    pub fn validate(&self) -> Result<(), ParamError> {
        let positive: [(&'static str, f64); 9] = [
            ("m", self.m),
            ("g", self.g),
            ("Ixx", self.ixx),
            ("Iyy", self.iyy),
            ("Izz", self.izz),
            ("b", self.b),
            ("d", self.d),
            ("l", self.l),
            ("Omega_max", self.omega_max),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ParamError::Invalid {
                    field,
                    value,
                    reason: "must be finite and > 0",
                });
            }
        }
        for (field, value) in [("Jr", self.jr), ("tau_motor", self.tau_motor)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ParamError::Invalid {
                    field,
                    value,
                    reason: "must be finite and >= 0",
                });
            }
        }
        // The motor lag is integrated with the body in RK4 substeps of up to 1 ms: a lag faster
        // than half a substep leaves RK4's stability region (tau_motor = 0.35 ms commanded
        // Omega_actual = -1.7e7 rad/s, 0.1 ms overflowed: docs/reliability.md, F9).
        if self.tau_motor > 0.0 && self.tau_motor < MIN_TAU_MOTOR {
            return Err(ParamError::Invalid {
                field: "tau_motor",
                value: self.tau_motor,
                reason: "must be 0 (an ideal motor) or >= 0.0005 s: RK4 substeps of up to 1 ms are unstable for a faster lag",
            });
        }
        if self.omega_max <= self.hover_speed() {
            return Err(ParamError::Invalid {
                field: "Omega_max",
                value: self.omega_max,
                reason: "must exceed the hover speed sqrt(m g / (8 b))",
            });
        }
        // (49) has full row rank for any b, d, l > 0, but its Gram matrix holds b², (b l)², d²,
        // which underflow or overflow for extreme values (l = 1e-300 made RotorMap::new panic:
        // docs/reliability.md, F2).
        if RotorMap::try_new(self).is_none() {
            return Err(ParamError::RotorMap {
                b: self.b,
                d: self.d,
                l: self.l,
            });
        }
        Ok(())
    }

    /// Reads and validates a TOML plant file: any subset of [`FIELDS`], the rest SPEC §2's
    /// defaults; an unknown name is refused with the nearest valid one.
    #[cfg(feature = "std")]
    pub fn from_toml_file(path: &Path) -> Result<Self, ParamError> {
        let file_error = |message: String| ParamError::File {
            path: path.display().to_string(),
            message,
        };
        let text = std::fs::read_to_string(path).map_err(|e| file_error(e.to_string()))?;
        Self::from_toml_str(&text).map_err(|e| match e {
            ParamError::File { message, .. } => file_error(message),
            other => file_error(other.to_string()),
        })
    }

    /// Parses and validates the TOML text of a plant file (see [`PlantParams::from_toml_file`]).
    #[cfg(feature = "std")]
    pub fn from_toml_str(text: &str) -> Result<Self, ParamError> {
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| ParamError::File {
                path: "<string>".into(),
                message: e.message().to_string(),
            })?;
        let mut params = Self::default();
        for (name, value) in &table {
            let value = match value {
                toml::Value::Float(v) => FieldValue::Number(*v),
                toml::Value::Integer(v) => FieldValue::Number(*v as f64),
                toml::Value::String(v) => FieldValue::Name(v),
                other => {
                    return Err(ParamError::WrongType {
                        field: field_name(name)?,
                        expected: "a number (or, for `geometry`, a name)",
                        found: format!("a {}", other.type_str()),
                    });
                }
            };
            params.set(name, value)?;
        }
        params.validate()?;
        Ok(params)
    }

    /// Sets the parameter `name` (a name of [`FIELDS`]); `geometry` takes the FMU's integer
    /// code or its name. Does not validate the result (see [`PlantParams::validate`]).
    #[cfg(feature = "std")]
    pub fn set(&mut self, name: &str, value: FieldValue<'_>) -> Result<(), ParamError> {
        let field = field_name(name)?;
        if field == "geometry" {
            self.geometry = match value {
                FieldValue::Name(n) => Geometry::from_name(n),
                FieldValue::Number(v) if v.fract() == 0.0 && v.abs() < 1e9 => {
                    Geometry::from_code(v as i32)
                }
                FieldValue::Number(_) => None,
            }
            .ok_or_else(|| ParamError::WrongType {
                field,
                expected: Geometry::EXPECTED,
                found: match value {
                    FieldValue::Name(n) => format!("`{n}`"),
                    FieldValue::Number(v) => v.to_string(),
                },
            })?;
            return Ok(());
        }
        let FieldValue::Number(v) = value else {
            return Err(ParamError::WrongType {
                field,
                expected: "a number",
                found: "a string".into(),
            });
        };
        *self
            .number_mut(field)
            .expect("every name of FIELDS but geometry is a number") = v;
        Ok(())
    }

    /// The numeric field `name` (a name of [`FIELDS`] but `geometry`), by its file/FMU name.
    pub fn number(&self, name: &str) -> Option<f64> {
        let mut copy = *self;
        copy.number_mut(name).map(|v| *v)
    }

    /// The numeric fields by their file/FMU names: the one list that [`PlantParams::set`],
    /// [`PlantParams::number`] and the snapshot ([`PlantParams::save`]) go through.
    fn number_mut(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "m" => &mut self.m,
            "g" => &mut self.g,
            "Ixx" => &mut self.ixx,
            "Iyy" => &mut self.iyy,
            "Izz" => &mut self.izz,
            "Jr" => &mut self.jr,
            "b" => &mut self.b,
            "d" => &mut self.d,
            "l" => &mut self.l,
            "Omega_max" => &mut self.omega_max,
            "tau_motor" => &mut self.tau_motor,
            _ => return None,
        })
    }

    /// Appends every field to a snapshot (`crate::snapshot`): the numbers in [`FIELDS`] order,
    /// then the geometry's code — what the plant's and the controller's snapshots carry.
    #[cfg(feature = "std")]
    pub fn save(&self, w: &mut Writer) {
        let mut numbers = [0.0; FIELDS.len() - 1];
        for (out, name) in numbers
            .iter_mut()
            .zip(FIELDS.iter().filter(|f| **f != "geometry"))
        {
            *out = self
                .number(name)
                .expect("every name of FIELDS but geometry is a number");
        }
        w.f64s(&numbers);
        w.u32(self.geometry.code() as u32);
    }

    /// Reads what [`PlantParams::save`] wrote (not validated: the caller builds its plant or
    /// controller from it, which validates).
    pub fn restore(r: &mut Reader<'_>) -> Result<Self, SnapshotError> {
        let mut params = Self::DEFAULT;
        let mut numbers = [0.0; FIELDS.len() - 1];
        r.f64s(&mut numbers)?;
        for (name, value) in FIELDS.iter().filter(|f| **f != "geometry").zip(numbers) {
            *params
                .number_mut(name)
                .expect("every name of FIELDS but geometry is a number") = value;
        }
        params.geometry = Geometry::from_code(r.u32()? as i32)
            .ok_or(SnapshotError::Invalid("unknown geometry code"))?;
        Ok(params)
    }

    /// The TOML plant file of these parameters (every field; [`PlantParams::from_toml_str`]
    /// reads it back to the same bits).
    #[cfg(feature = "std")]
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("plant parameters serialise to TOML")
    }

    /// Rotor speed at which eight equal rotors carry the weight: √(m g / (8 b)).
    pub fn hover_speed(&self) -> f64 {
        (self.m * self.g / (8.0 * self.b)).sqrt()
    }

    /// The coefficients of (44).
    pub fn coefficients(&self) -> InertiaCoefficients {
        InertiaCoefficients {
            c1: (self.iyy - self.izz) / self.ixx,
            c2: self.jr / self.ixx,
            c3: 1.0 / self.ixx,
            c4: (self.izz - self.ixx) / self.iyy,
            c5: self.jr / self.iyy,
            c6: 1.0 / self.iyy,
            c7: (self.ixx - self.iyy) / self.izz,
            c8: 1.0 / self.izz,
        }
    }

    /// Hash of the parameters a controller design depends on, `sha256:<hex>`.
    ///
    /// The motor time constant is left out on purpose: the design model of SPEC §3 has an ideal motor,
    /// so a gains file stays valid when only the plant's motor lag changes. Values are hashed by their
    /// exact bit patterns, so any change, however small, changes the hash.
    #[cfg(feature = "std")]
    pub fn design_hash(&self) -> String {
        let digest = self.design_digest();
        let hex: String = digest.iter().map(|byte| format!("{byte:02x}")).collect();
        format!("sha256:{hex}")
    }

    /// The SHA-256 digest that [`PlantParams::design_hash`] writes in hex (no allocation: what
    /// a flight controller compares a gains blob's airframe with).
    pub fn design_digest(&self) -> [u8; 32] {
        let mut hasher = Sha256::new();
        for (name, value) in self.design_fields() {
            hasher.update(name.as_bytes());
            hasher.update(b"=");
            hasher.update(value.to_bits().to_le_bytes());
            hasher.update(b";");
        }
        hasher.update(b"geometry=");
        hasher.update(self.geometry.name().as_bytes());
        hasher.finalize().into()
    }

    /// The numeric fields the design depends on, by their file/FMU names.
    pub fn design_fields(&self) -> [(&'static str, f64); 10] {
        [
            ("m", self.m),
            ("g", self.g),
            ("Ixx", self.ixx),
            ("Iyy", self.iyy),
            ("Izz", self.izz),
            ("Jr", self.jr),
            ("b", self.b),
            ("d", self.d),
            ("l", self.l),
            ("Omega_max", self.omega_max),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_motor_lag_faster_than_half_a_substep_is_refused() {
        let with = |tau_motor| PlantParams {
            tau_motor,
            ..Default::default()
        };
        for tau in [1e-300, 1e-6, 3.5e-4, MIN_TAU_MOTOR * (1.0 - 1e-12)] {
            let e = with(tau).validate().unwrap_err().to_string();
            assert!(
                e.contains("tau_motor") && e.contains("0.0005 s"),
                "{tau}: {e}"
            );
        }
        for tau in [0.0, MIN_TAU_MOTOR, 0.02] {
            assert_eq!(with(tau).validate(), Ok(()), "{tau}");
        }
    }

    #[test]
    fn extreme_rotor_coefficients_are_refused_instead_of_a_singular_rotor_map() {
        for (b, d, l) in [
            (1e-5, 3e-7, 1e-300),
            (1e-5, 1e-300, 0.4),
            (1e-5, 1e200, 0.4),
        ] {
            let p = PlantParams {
                b,
                d,
                l,
                ..Default::default()
            };
            assert_eq!(p.validate(), Err(ParamError::RotorMap { b, d, l }));
            assert!(RotorMap::try_new(&p).is_none());
        }
    }

    #[test]
    fn defaults_are_valid_and_hover_is_448_rad_s() {
        let p = PlantParams::default();
        p.validate().unwrap();
        assert!(
            (p.hover_speed() - 448.45).abs() < 0.01,
            "{}",
            p.hover_speed()
        );
    }

    #[test]
    fn negative_mass_is_rejected_by_name() {
        let p = PlantParams {
            m: -1.0,
            ..Default::default()
        };
        let err = p.validate().unwrap_err();
        assert!(err.to_string().contains("`m`"), "{err}");
    }

    #[test]
    fn omega_max_below_hover_is_rejected() {
        let p = PlantParams {
            omega_max: 400.0,
            ..Default::default()
        };
        let err = p.validate().unwrap_err().to_string();
        assert!(err.contains("Omega_max") && err.contains("hover"), "{err}");
    }

    #[test]
    fn unknown_field_in_file_is_rejected_by_name() {
        let mut text = toml::to_string(&PlantParams::default()).unwrap();
        text.push_str("mass = 2.0\n");
        let err = PlantParams::from_toml_str(&text).unwrap_err().to_string();
        assert!(err.contains("mass"), "{err}");
    }

    #[test]
    fn a_partial_file_takes_spec_defaults_for_the_rest() {
        let p =
            PlantParams::from_toml_str("m = 2.5\nl = 0.5\nIxx = 0.08\nIyy = 0.08\nIzz = 0.15\n")
                .unwrap();
        let expected = PlantParams {
            m: 2.5,
            l: 0.5,
            ixx: 0.08,
            iyy: 0.08,
            izz: 0.15,
            ..Default::default()
        };
        assert_eq!(p, expected);
        assert_eq!(
            PlantParams::from_toml_str("").unwrap(),
            PlantParams::default()
        );
    }

    #[test]
    fn an_unknown_name_is_refused_with_the_nearest_valid_one() {
        let err = PlantParams::from_toml_str("m = 2.0\nomega_mx = 900\n")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("`omega_mx`") && err.contains("did you mean `Omega_max`"),
            "{err}"
        );
        let err = PlantParams::default()
            .set("ixx", FieldValue::Number(1.0))
            .unwrap_err()
            .to_string();
        assert!(err.contains("did you mean `Ixx`"), "{err}");
    }

    #[test]
    fn a_value_of_the_wrong_type_is_refused_naming_the_field() {
        for (text, field) in [
            ("m = \"heavy\"\n", "`m`"),
            ("Ixx = [0.1]\n", "`Ixx`"),
            ("geometry = \"hexagon\"\n", "`geometry`"),
            ("geometry = 7\n", "`geometry`"),
            ("geometry = 0.5\n", "`geometry`"),
        ] {
            let err = PlantParams::from_toml_str(text).unwrap_err().to_string();
            assert!(err.contains(field), "{text}: {err}");
        }
    }

    #[test]
    fn geometry_takes_the_fmu_code_or_the_name() {
        for g in Geometry::ALL {
            let by_code =
                PlantParams::from_toml_str(&format!("geometry = {}\n", g.code())).unwrap();
            let by_name =
                PlantParams::from_toml_str(&format!("geometry = \"{}\"\n", g.name())).unwrap();
            assert_eq!(by_code.geometry, g);
            assert_eq!(by_name.geometry, g);
        }
    }

    #[test]
    fn a_written_plant_file_reads_back_to_the_same_bits() {
        let p = PlantParams {
            m: 2.0 / 3.0,
            geometry: Geometry::Star45,
            tau_motor: 0.02,
            ..Default::default()
        };
        assert_eq!(PlantParams::from_toml_str(&p.to_toml_string()).unwrap(), p);
    }

    #[test]
    fn a_file_with_a_negative_mass_is_refused_by_name() {
        let dir = std::env::temp_dir().join(format!("octorotor-params-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("plant.toml");
        std::fs::write(&path, "m = -1.0\n").unwrap();
        let err = PlantParams::from_toml_file(&path).unwrap_err().to_string();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(err.contains("plant.toml") && err.contains("`m`"), "{err}");
    }

    #[test]
    fn file_with_negative_inertia_is_rejected_by_name() {
        let text = toml::to_string(&PlantParams::default())
            .unwrap()
            .replace("Iyy = 0.044", "Iyy = -0.044");
        let err = PlantParams::from_toml_str(&text).unwrap_err().to_string();
        assert!(err.contains("`Iyy`"), "{err}");
    }

    #[test]
    fn the_snapshot_of_the_parameters_is_the_eleven_numbers_then_the_geometry_code() {
        let p = PlantParams {
            m: 2.0,
            tau_motor: 0.02,
            geometry: Geometry::Coaxial,
            ..Default::default()
        };
        let mut w = Writer::new(*b"TEST", 1);
        p.save(&mut w);
        let mut expected = Writer::new(*b"TEST", 1);
        expected.f64s(&[
            p.m,
            p.g,
            p.ixx,
            p.iyy,
            p.izz,
            p.jr,
            p.b,
            p.d,
            p.l,
            p.omega_max,
            p.tau_motor,
        ]);
        expected.u32(2);
        let bytes = w.finish();
        assert_eq!(
            bytes,
            expected.finish(),
            "the layout the snapshots had before"
        );
        let mut r = Reader::new(&bytes, *b"TEST", 1).unwrap();
        assert_eq!(PlantParams::restore(&mut r).unwrap(), p);
        for name in FIELDS {
            let mut q = PlantParams::DEFAULT;
            if name != "geometry" {
                q.set(name, FieldValue::Number(0.125)).unwrap();
                assert_eq!(q.number(name), Some(0.125), "{name}");
            }
        }
        assert_eq!(PlantParams::DEFAULT.number("geometry"), None);
        assert_eq!(PlantParams::DEFAULT.number("mass"), None);
    }

    #[test]
    fn hash_changes_with_any_design_parameter_but_not_motor_lag() {
        let base = PlantParams::default();
        let h = base.design_hash();
        assert_eq!(h, PlantParams::default().design_hash());
        let heavier = PlantParams {
            m: 1.64 + 1e-12,
            ..base
        };
        assert_ne!(h, heavier.design_hash());
        let star = PlantParams {
            geometry: Geometry::Star45,
            ..base
        };
        assert_ne!(h, star.design_hash());
        let lagged = PlantParams {
            tau_motor: 0.02,
            ..base
        };
        assert_eq!(h, lagged.design_hash());
    }
}
