//! The gains file (SPEC §5): one TOML file serves every controller code.
//!
//! It carries the plant parameters it was made for and their hash, the state feedback F, FTC-II's
//! K∞, the gains of both observer designs, FTC-I's constants, the Lipschitz constants with the
//! envelope they hold on, and a report per LMI. Since format version 2 it also carries the design
//! choices the LMIs were solved with (`[design]`) and the Lyapunov certificates (`[certificate]`:
//! P₁ per observer design, Q per state feedback, and the scalars), so that `synth verify` can
//! re-assemble every LMI from the stored matrices without solving anything. Matrices are stored as
//! arrays of rows. The file is written atomically (temporary file in the same directory, then rename), so a reader never sees a
//! partial file.

#[cfg(feature = "std")]
use std::path::{Path, PathBuf};

#[cfg(feature = "std")]
use nalgebra::{DMatrix, SMatrix};
#[cfg(feature = "std")]
use octorotor::PlantParams;
use serde::{Deserialize, Serialize};

/// Version of the file layout this build reads and writes.
///
/// - 1: gains and LMI reports only (the interim pole-placement file).
/// - 2: adds `[design]` (the choices the LMIs depend on) and `[certificate]` (the Lyapunov
///   matrices and scalars that make the LMIs re-checkable).
pub const FORMAT_VERSION: u32 = 2;

/// The observer designs of SPEC §4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObserverDesign {
    /// Design A: the paper's augmented observer on (rates, ω).
    Augmented,
    /// Design B (default): dead-reckoned positions, observer on the (rates, ω) subsystem.
    Partitioned,
}

impl ObserverDesign {
    pub fn name(self) -> &'static str {
        match self {
            ObserverDesign::Augmented => "augmented",
            ObserverDesign::Partitioned => "partitioned",
        }
    }

    /// Number of observer states the gain L acts on (rows of L).
    pub fn observer_states(self) -> usize {
        match self {
            ObserverDesign::Augmented => 12,
            ObserverDesign::Partitioned => 8,
        }
    }
}

/// The flight envelope over which the Lipschitz constants are bounded (SPEC §5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Envelope {
    /// Largest |φ| and |θ| (rad).
    pub angle_max: f64,
    /// Largest |p|, |q|, |r| (rad/s).
    pub rate_max: f64,
    /// Range of τz / (m g).
    pub thrust_ratio_min: f64,
    pub thrust_ratio_max: f64,
    /// Factor applied to the sampled Jacobian bound.
    pub safety_factor: f64,
}

impl Default for Envelope {
    fn default() -> Self {
        Self {
            angle_max: 0.2,
            rate_max: 1.0,
            thrust_ratio_min: 0.5,
            thrust_ratio_max: 1.5,
            safety_factor: 1.05,
        }
    }
}

#[cfg(feature = "std")]
/// Gains of one observer design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserverGains {
    /// Filter pole a_f (A_f = a_f I4) the gains were designed for.
    pub a_f: f64,
    /// Observer gain L (8×8 for design B, 12×8 for design A), acting on e_y = [rates; ω] errors.
    #[serde(rename = "L")]
    pub l: Vec<Vec<f64>>,
    /// Fault-law gain R (8×8): f̂̇ = Γ (R e_y − Σ f̂).
    #[serde(rename = "R")]
    pub r: Vec<Vec<f64>>,
    /// Diagonal of Γ (8).
    pub gamma: Vec<f64>,
    /// Diagonal of Σ (8).
    pub sigma: Vec<f64>,
}

/// FTC-I constants (SPEC §7), per channel (z, φ, θ, ψ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ftc1Gains {
    pub lambda: [f64; 4],
    pub k_c: [f64; 4],
    pub phi: [f64; 4],
    pub kappa: f64,
    /// Bounds of the adaptive effectiveness inverse γ̂.
    pub gamma_min: f64,
    pub gamma_max: f64,
}

impl Default for Ftc1Gains {
    fn default() -> Self {
        Self {
            lambda: [3.0, 6.0, 6.0, 3.0],
            k_c: [3.0, 20.0, 20.0, 3.0],
            phi: [0.3, 1.0, 1.0, 0.3],
            kappa: 2.0,
            gamma_min: 1.0,
            gamma_max: 10.0,
        }
    }
}

#[cfg(feature = "std")]
/// What one LMI solve (or design step) reported.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LmiReport {
    pub name: String,
    pub status: String,
    pub iterations: u32,
    pub objective: f64,
    /// Verified margin: the largest eigenvalue of the assembled LMI, negated.
    pub margin: f64,
    #[serde(default)]
    pub solve_time_s: f64,
}

#[cfg(feature = "std")]
/// The solver (or method) that produced the gains.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverInfo {
    pub name: String,
    pub version: String,
    /// Clarabel's absolute and relative duality-gap tolerances and its feasibility tolerance.
    pub gap_abs: f64,
    pub gap_rel: f64,
    pub feas_tol: f64,
}

/// The design choices of SPEC §4–§5 that the certificate depends on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignChoices {
    /// ε_m: strict LMIs are imposed as ⪯ −ε_m I.
    pub margin: f64,
    /// Observer decay rate α and disk radius r.
    pub observer_alpha: f64,
    pub observer_radius: f64,
    /// Upper bound on P₁ (I ⪯ P₁ ⪯ p_max I).
    pub p_max: f64,
    /// g₁ of the fault-error block −(Σ − g₁ I).
    pub g1: f64,
    /// Γ_i = γ₀ / ‖E_i‖².
    pub gamma0: f64,
    /// Σ_i = σ₀ ‖E_i‖² for design B.
    pub sigma0: f64,
    /// Σ_i = σ₀ ‖E_i‖² for design A: `augmented_sigma_factor` × the smallest σ₀ found feasible.
    pub augmented_sigma0: f64,
    /// The smallest σ₀ the design-A LMI was verified feasible at (bisection on log σ₀).
    pub augmented_sigma0_threshold: f64,
    pub augmented_sigma_factor: f64,
    /// Weight of ε² in design A's objective η + w ε².
    pub augmented_eps_weight: f64,
    /// Decay rate α and disk radius r of A_p − B_p F (and of A_p − B_p K∞).
    pub control_alpha: f64,
    pub control_radius: f64,
    /// Controller integration step h (s) for the max |λ| h check against RK4.
    pub step: f64,
    /// How the controller LMIs (F and K∞) bound the matched nonlinearity (docs/synth.md).
    #[serde(default)]
    pub lipschitz_form: LipschitzForm,
}

/// The Young's-inequality form of the Lipschitz term in the controller LMIs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LipschitzForm {
    /// SPEC §5: λ B_p B_pᵀ with γ_φ = sup ‖B_τ⁻¹ ∂φ/∂x_p‖ (the nonlinearity measured at the
    /// input). Cheapest when B_τ is small (heavy frames).
    #[default]
    Input,
    /// λ H Hᵀ with γ_p = sup ‖∂φ/∂x_p‖ (measured as an acceleration). `synth design` falls back
    /// to it when the input form is infeasible: with a large B_τ (light frames) the input form
    /// lets the whole bound γ_φ, set by the thrust-tilt row, act through the roll gain B_τ.
    Acceleration,
}

impl LipschitzForm {
    pub fn name(self) -> &'static str {
        match self {
            LipschitzForm::Input => "input",
            LipschitzForm::Acceleration => "acceleration",
        }
    }
}

impl Default for DesignChoices {
    /// SPEC §4–§5 defaults; `augmented_sigma0` and its threshold are placeholders until the
    /// bisection has run.
    fn default() -> Self {
        Self {
            margin: 1e-6,
            observer_alpha: 2.0,
            observer_radius: 150.0,
            p_max: 1e3,
            g1: 1e-5,
            gamma0: 2000.0,
            sigma0: 1e-4,
            augmented_sigma0: 1e-4,
            augmented_sigma0_threshold: 1e-4,
            augmented_sigma_factor: 1.5,
            augmented_eps_weight: 1e-3,
            control_alpha: 1.0,
            control_radius: 100.0,
            step: 1e-3,
            lipschitz_form: LipschitzForm::Input,
        }
    }
}

#[cfg(feature = "std")]
/// The Lyapunov certificate of one observer design: P₁ (Y₁ = P₁ L is recovered from L).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserverCertificate {
    #[serde(rename = "P")]
    pub p: Vec<Vec<f64>>,
    /// ε² (H∞ attenuation of ζ).
    pub eps2: f64,
    /// η of (23) (design A only).
    #[serde(default)]
    pub eta: Option<f64>,
}

#[cfg(feature = "std")]
/// The certificate of one state feedback: Q = P₂⁻¹ (W = K Q is recovered from the gain).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeedbackCertificate {
    #[serde(rename = "Q")]
    pub q: Vec<Vec<f64>>,
    /// λ of the matched Lipschitz term.
    pub lambda: f64,
    /// The minimised bound: k of W Wᵀ ⪯ k I for F, γ∞ for K∞.
    pub bound: f64,
}

#[cfg(feature = "std")]
/// Every certificate the file's LMIs need.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Certificates {
    pub partitioned: ObserverCertificate,
    pub augmented: ObserverCertificate,
    #[serde(rename = "F")]
    pub f: FeedbackCertificate,
    pub k_inf: FeedbackCertificate,
}

#[cfg(feature = "std")]
/// The two observer designs' gains.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserverSet {
    pub partitioned: ObserverGains,
    pub augmented: ObserverGains,
}

#[cfg(feature = "std")]
/// FTC-II's H∞ state feedback.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ftc2Gains {
    /// K∞ (4×8).
    pub k_inf: Vec<Vec<f64>>,
    /// Achieved H∞ bound γ∞ (absent when not computed by an LMI).
    #[serde(default)]
    pub gamma_inf: Option<f64>,
}

#[cfg(feature = "std")]
/// The whole gains file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    pub format_version: u32,
    /// Program that wrote the file, with its version.
    pub generated_by: String,
    /// How the gains were computed (`synth design` writes "lmi").
    pub method: String,
    /// Observer design used by controller code 0 ("proposed").
    pub default_observer: ObserverDesign,
    /// `PlantParams::design_hash` of `plant`.
    pub plant_hash: String,
    pub plant: PlantParams,
    pub envelope: Envelope,
    /// Lipschitz constant of f_p over the envelope (observer LMI), when computed.
    #[serde(default)]
    pub gamma_p: Option<f64>,
    /// Lipschitz constant of B_τ⁻¹ φ over the envelope (controller LMI), when computed.
    #[serde(default)]
    pub gamma_phi: Option<f64>,
    /// State feedback F (4×8) of the proposed law and of the nominal controller.
    #[serde(rename = "F")]
    pub f: Vec<Vec<f64>>,
    pub ftc2: Ftc2Gains,
    pub observer: ObserverSet,
    pub ftc1: Ftc1Gains,
    #[serde(default)]
    pub lmi: Vec<LmiReport>,
    pub solver: SolverInfo,
    /// The design choices the LMIs were solved with.
    pub design: DesignChoices,
    /// The Lyapunov matrices and scalars that certify the gains.
    pub certificate: Certificates,
}

#[cfg(feature = "std")]
/// Why a gains file was rejected. Every variant names the file field concerned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GainsError {
    #[error("gains file {path}: {message}")]
    File { path: String, message: String },
    #[error("gains file format version {found}; this build reads version {FORMAT_VERSION}")]
    Version { found: u32 },
    #[error("gains field `{field}` must be {expected}, found {found}")]
    Shape {
        field: String,
        expected: String,
        found: String,
    },
    #[error("gains field `{field}` is invalid: {reason}")]
    Invalid { field: String, reason: String },
    #[error(
        "gains file was made for plant {file_hash}, but the plant parameters hash to {plant_hash} \
         (differing: {differing}); redesign with `synth design`, or set allow_gains_mismatch"
    )]
    PlantMismatch {
        file_hash: String,
        plant_hash: String,
        differing: String,
    },
}

#[cfg(feature = "std")]
/// Converts a row-major nested vector to a fixed-size matrix, naming the field on a wrong shape.
pub fn fixed_matrix<const R: usize, const C: usize>(
    field: &str,
    rows: &[Vec<f64>],
) -> Result<SMatrix<f64, R, C>, GainsError> {
    let shape = |rows: &[Vec<f64>]| {
        let cols: Vec<usize> = rows.iter().map(Vec::len).collect();
        format!("{} rows of lengths {:?}", rows.len(), cols)
    };
    if rows.len() != R || rows.iter().any(|row| row.len() != C) {
        return Err(GainsError::Shape {
            field: field.into(),
            expected: format!("{R}×{C}"),
            found: shape(rows),
        });
    }
    finite(field, rows.iter().flatten().copied())?;
    Ok(SMatrix::from_fn(|i, j| rows[i][j]))
}

#[cfg(feature = "std")]
/// Converts a row-major nested vector to a dynamic matrix with the expected shape.
pub fn dynamic_matrix(
    field: &str,
    rows: &[Vec<f64>],
    expected_rows: usize,
    expected_cols: usize,
) -> Result<DMatrix<f64>, GainsError> {
    if rows.len() != expected_rows || rows.iter().any(|row| row.len() != expected_cols) {
        return Err(GainsError::Shape {
            field: field.into(),
            expected: format!("{expected_rows}×{expected_cols}"),
            found: format!("{} rows", rows.len()),
        });
    }
    finite(field, rows.iter().flatten().copied())?;
    Ok(DMatrix::from_fn(expected_rows, expected_cols, |i, j| {
        rows[i][j]
    }))
}

#[cfg(feature = "std")]
/// Row-major nested vector of a matrix (for writing).
pub fn rows_of<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

#[cfg(feature = "std")]
fn finite(field: &str, values: impl IntoIterator<Item = f64>) -> Result<(), GainsError> {
    if values.into_iter().all(f64::is_finite) {
        Ok(())
    } else {
        Err(GainsError::Invalid {
            field: field.into(),
            reason: "contains a non-finite value".into(),
        })
    }
}

#[cfg(feature = "std")]
fn positive(field: &str, values: &[f64]) -> Result<(), GainsError> {
    match values.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        None => Ok(()),
        Some(i) => Err(GainsError::Invalid {
            field: format!("{field}[{}]", i + 1),
            reason: format!("must be finite and > 0, found {}", values[i]),
        }),
    }
}

#[cfg(feature = "std")]
impl ObserverGains {
    /// Checks shapes and signs; `section` is e.g. "observer.partitioned".
    pub fn validate(&self, section: &str, design: ObserverDesign) -> Result<(), GainsError> {
        positive(&format!("{section}.a_f"), &[self.a_f])?;
        dynamic_matrix(
            &format!("{section}.L"),
            &self.l,
            design.observer_states(),
            8,
        )?;
        dynamic_matrix(&format!("{section}.R"), &self.r, 8, 8)?;
        for (name, values) in [("gamma", &self.gamma), ("sigma", &self.sigma)] {
            if values.len() != 8 {
                return Err(GainsError::Shape {
                    field: format!("{section}.{name}"),
                    expected: "8 entries".into(),
                    found: format!("{} entries", values.len()),
                });
            }
            positive(&format!("{section}.{name}"), values)?;
        }
        Ok(())
    }
}

#[cfg(feature = "std")]
impl GainsError {
    /// The error of parsing text read from `path` ([`Gains::from_toml_str`] names no file).
    pub fn in_file(self, path: &Path) -> Self {
        match self {
            GainsError::File { message, .. } => GainsError::File {
                path: path.display().to_string(),
                message,
            },
            other => other,
        }
    }
}

#[cfg(feature = "std")]
/// The largest gains file read (bytes): the committed one is 26 kB.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

#[cfg(feature = "std")]
/// The text of a gains file: a regular file of at most [`MAX_FILE_BYTES`], in UTF-8. The path
/// comes from an FMU parameter, i.e. from whatever master loads the FMU: `/dev/zero` used to be
/// read until the host ran out of memory, and a FIFO would block the read forever
/// (docs/reliability.md, F6). Checking the kind first means a FIFO is never opened.
pub fn read_file(path: &Path) -> Result<String, GainsError> {
    safe_files::read_bounded(path, MAX_FILE_BYTES).map_err(|e| GainsError::File {
        path: path.display().to_string(),
        message: match e {
            safe_files::ReadError::TooLarge(_) => format!("{e}: not a gains file"),
            e => e.to_string(),
        },
    })
}

#[cfg(feature = "std")]
impl Gains {
    /// Reads ([`read_file`]), parses and validates a gains file.
    pub fn from_file(path: &Path) -> Result<Self, GainsError> {
        let text = read_file(path)?;
        Self::from_toml_str(&text).map_err(|e| e.in_file(path))
    }

    /// Parses and validates TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self, GainsError> {
        match toml::from_str::<Gains>(text) {
            // `validate` looks at the version first.
            Ok(gains) => {
                gains.validate()?;
                Ok(gains)
            }
            Err(e) => {
                // An old or new file gets a version message rather than a confusing
                // missing-field one. Only on failure: a second parse of the whole document
                // for the version alone was half of an FMU's initialization (callgrind).
                #[derive(Deserialize)]
                struct VersionOnly {
                    format_version: Option<u32>,
                }
                if let Ok(VersionOnly {
                    format_version: Some(found),
                }) = toml::from_str::<VersionOnly>(text)
                    && found != FORMAT_VERSION
                {
                    return Err(GainsError::Version { found });
                }
                Err(GainsError::File {
                    path: "<string>".into(),
                    message: e.to_string(),
                })
            }
        }
    }

    /// Checks every field's shape and domain.
    pub fn validate(&self) -> Result<(), GainsError> {
        if self.format_version != FORMAT_VERSION {
            return Err(GainsError::Version {
                found: self.format_version,
            });
        }
        self.plant.validate().map_err(|e| GainsError::Invalid {
            field: "plant".into(),
            reason: e.to_string(),
        })?;
        fixed_matrix::<4, 8>("F", &self.f)?;
        fixed_matrix::<4, 8>("ftc2.k_inf", &self.ftc2.k_inf)?;
        self.observer
            .partitioned
            .validate("observer.partitioned", ObserverDesign::Partitioned)?;
        self.observer
            .augmented
            .validate("observer.augmented", ObserverDesign::Augmented)?;
        let cert = &self.certificate;
        for (section, c, design) in [
            (
                "certificate.partitioned",
                &cert.partitioned,
                ObserverDesign::Partitioned,
            ),
            (
                "certificate.augmented",
                &cert.augmented,
                ObserverDesign::Augmented,
            ),
        ] {
            let n = design.observer_states();
            dynamic_matrix(&format!("{section}.P"), &c.p, n, n)?;
            finite(&format!("{section}.eps2"), [c.eps2])?;
        }
        for (section, c) in [
            ("certificate.F", &cert.f),
            ("certificate.k_inf", &cert.k_inf),
        ] {
            fixed_matrix::<8, 8>(&format!("{section}.Q"), &c.q)?;
            positive(&format!("{section}.lambda"), &[c.lambda])?;
            positive(&format!("{section}.bound"), &[c.bound])?;
        }
        let d = &self.design;
        for (field, v) in [
            ("design.margin", d.margin),
            ("design.observer_alpha", d.observer_alpha),
            ("design.observer_radius", d.observer_radius),
            ("design.p_max", d.p_max),
            ("design.g1", d.g1),
            ("design.gamma0", d.gamma0),
            ("design.sigma0", d.sigma0),
            ("design.augmented_sigma0", d.augmented_sigma0),
            ("design.control_alpha", d.control_alpha),
            ("design.control_radius", d.control_radius),
            ("design.step", d.step),
        ] {
            positive(field, &[v])?;
        }
        let f1 = &self.ftc1;
        positive("ftc1.lambda", &f1.lambda)?;
        positive("ftc1.k_c", &f1.k_c)?;
        positive("ftc1.phi", &f1.phi)?;
        positive("ftc1.kappa", &[f1.kappa])?;
        positive("ftc1.gamma_min", &[f1.gamma_min])?;
        if !(f1.gamma_max.is_finite() && f1.gamma_max >= f1.gamma_min) {
            return Err(GainsError::Invalid {
                field: "ftc1.gamma_max".into(),
                reason: "must be finite and >= gamma_min".into(),
            });
        }
        let recomputed = self.plant.design_hash();
        if recomputed != self.plant_hash {
            return Err(GainsError::Invalid {
                field: "plant_hash".into(),
                reason: format!("does not match the file's own [plant] section ({recomputed})"),
            });
        }
        Ok(())
    }

    /// Refuses gains made for other plant parameters unless `allow_mismatch` is set.
    pub fn check_plant(
        &self,
        params: &PlantParams,
        allow_mismatch: bool,
    ) -> Result<(), GainsError> {
        let plant_hash = params.design_hash();
        if plant_hash == self.plant_hash || allow_mismatch {
            return Ok(());
        }
        let theirs = self.plant.design_fields();
        let differing: Vec<String> = params
            .design_fields()
            .iter()
            .zip(theirs.iter())
            .filter(|(a, b)| a.1.to_bits() != b.1.to_bits())
            .map(|(a, b)| format!("{} = {} (file: {})", a.0, a.1, b.1))
            .chain((params.geometry != self.plant.geometry).then(|| {
                format!(
                    "geometry = {} (file: {})",
                    params.geometry.name(),
                    self.plant.geometry.name()
                )
            }))
            .collect();
        Err(GainsError::PlantMismatch {
            file_hash: self.plant_hash.clone(),
            plant_hash,
            differing: differing.join(", "),
        })
    }

    /// The gains of one observer design.
    pub fn observer(&self, design: ObserverDesign) -> &ObserverGains {
        match design {
            ObserverDesign::Augmented => &self.observer.augmented,
            ObserverDesign::Partitioned => &self.observer.partitioned,
        }
    }

    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("gains serialise to TOML")
    }

    /// Writes the file atomically: a temporary file in the target's directory, flushed, then
    /// renamed over the target. On error the target is untouched.
    pub fn write_atomic(&self, path: &Path) -> std::io::Result<()> {
        write_atomic(path, self.to_toml_string().as_bytes())
    }
}

#[cfg(feature = "std")]
/// Writes `bytes` to `path` atomically (temporary sibling + fsync + rename; `safe_files`).
pub use safe_files::write_atomic;

#[cfg(feature = "std")]
/// Path of the committed default gains file, relative to the workspace root.
pub const DEFAULT_GAINS_PATH: &str = "ftc/gains/default.toml";

#[cfg(feature = "std")]
/// The committed default gains file's text, compiled in.
pub const DEFAULT_GAINS_TOML: &str = include_str!("../gains/default.toml");

#[cfg(feature = "std")]
impl Gains {
    /// The committed default gains (the controller FMU bundles the same file in `resources/`).
    pub fn bundled() -> Self {
        Self::from_toml_str(DEFAULT_GAINS_TOML).expect("the committed default gains file is valid")
    }
}

/// The name of the gains file inside a controller FMU's `resources/` (the packaged copy of
/// [`DEFAULT_GAINS_PATH`]).
pub const RESOURCE_NAME: &str = "gains.toml";

#[cfg(feature = "std")]
/// Where a controller's gains came from.
#[derive(Debug, Clone, PartialEq)]
pub enum GainsSource {
    /// The file a user named (the FMU's `gains_file`, the runner's `--gains`).
    Given(PathBuf),
    /// `resources/gains.toml` of the controller FMU.
    Resources(PathBuf),
    /// The gains compiled into the binary ([`DEFAULT_GAINS_TOML`]), and why.
    Compiled(Fallback),
}

#[cfg(feature = "std")]
/// Why the compiled-in gains were used.
#[derive(Debug, Clone, PartialEq)]
pub enum Fallback {
    /// No resources directory was known.
    NoResources,
    /// `resources/gains.toml` could not be read (absent, not a regular file, too large).
    Unreadable { path: PathBuf, error: GainsError },
}

/// The gains a controller runs with, and where they came from — the one rule, for the
/// controller FMU and for a master that needs what the FMU runs with (the runner's metrics
/// take the gains' envelope): the file `given` if there is one; else `<resource_dir>/gains.toml`
/// (the FMU's bundled file); else the gains compiled into the binary, the same file. A given or
/// bundled file that reads but does not parse is an error, not a silent fallback; the error
/// comes with the source it is of (boxed: errors are rare, the result is large). `parse` is the parser (the FMU passes its per-process cache
/// of [`Gains::from_toml_str`]).
#[cfg(feature = "std")]
pub fn locate(
    given: Option<&Path>,
    resource_dir: Option<&Path>,
    parse: impl Fn(&str) -> Result<Gains, GainsError>,
) -> Result<(Gains, GainsSource), Box<(GainsSource, GainsError)>> {
    if let Some(path) = given {
        let source = GainsSource::Given(path.to_owned());
        return match read_file(path).and_then(|text| parse(&text).map_err(|e| e.in_file(path))) {
            Ok(gains) => Ok((gains, source)),
            Err(e) => Err(Box::new((source, e))),
        };
    }
    let compiled = |why| {
        let gains = parse(DEFAULT_GAINS_TOML).unwrap_or_else(|_| Gains::bundled());
        Ok((gains, GainsSource::Compiled(why)))
    };
    let Some(dir) = resource_dir else {
        return compiled(Fallback::NoResources);
    };
    let path = dir.join(RESOURCE_NAME);
    match read_file(&path) {
        Ok(text) => match parse(&text) {
            Ok(gains) => Ok((gains, GainsSource::Resources(path))),
            Err(e) => Err(Box::new((GainsSource::Resources(path), e))),
        },
        Err(error) => compiled(Fallback::Unreadable { path, error }),
    }
}
