//! The general gains file: what `synth design --system FILE` writes and what the controller of
//! any system loads. It names the system file and its hash (a file made for another system is
//! refused), carries the observer's gains (design A's or design B's structure), the state
//! feedback, the ISMC constants, the Lipschitz constant with its method, the certificate
//! (Lyapunov matrices and scalars, so that `synth verify --system` re-assembles every LMI
//! without solving), the sampled-data loop's check (γ₀ and its halvings), and one report per
//! LMI. Read with [`SystemGains::from_file`] (validated, every error naming the
//! field), written with [`SystemGains::write_atomic`] (temporary file + rename).

use std::path::Path;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::system::System;

/// `format` of the file.
pub const FORMAT: &str = "lipsys-gains";
/// Version of the layout this build reads and writes.
pub const FORMAT_VERSION: u32 = 1;
/// The largest gains file read (bytes).
pub const MAX_FILE_BYTES: u64 = 8 << 20;

/// The Lipschitz constant and how it was obtained.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LipschitzSection {
    /// γ of the observer LMI (and of the acceleration form of the controller LMI).
    pub gamma: f64,
    /// γ of the input form (only when f is matched).
    #[serde(default)]
    pub gamma_input: Option<f64>,
    /// `interval` (an upper bound), `given-sampled` (given, checked at samples), `linear`.
    pub method: String,
    /// The rows of f that are not identically zero (1-based state numbers), H's columns.
    pub rows: Vec<usize>,
    /// The states the bound is measured against (1-based), S's rows.
    pub columns: Vec<usize>,
    /// Largest ‖∂φ/∂x‖₂ at the sampled points (a lower estimate), and how many.
    #[serde(default)]
    pub sampled_max: Option<f64>,
    #[serde(default)]
    pub samples: usize,
}

/// The observer (SPEC §4, design A's or design B's structure).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserverSection {
    /// `augmented` (design A's structure: every state estimated, the clean sensors and ω
    /// measured) or `partitioned` (design B's: the `dead_reckoned` states integrated from the
    /// clean sensors, the observer on the rest and ω, measured by `clean_used` and ω;
    /// [`crate::partition`]).
    pub structure: String,
    /// The dead-reckoned states x₁ (empty for `augmented`).
    pub dead_reckoned: Vec<String>,
    /// The clean sensors in the innovation e_y (every clean sensor for `augmented`).
    pub clean_used: Vec<String>,
    /// Filter pole a_f (A_f = a_f I on the faulty sensors).
    pub a_f: f64,
    /// L: (observer states) × (measured signals) — (n + p_f) × (p_c + p_f) for `augmented`,
    /// (n − |x₁| + p_f) × (|clean_used| + p_f) for `partitioned` — acting on
    /// e_y = [y_c − C_c x̂ (the sensors used); ω − ω̂].
    #[serde(rename = "L")]
    pub l: Vec<Vec<f64>>,
    /// R: q × (measured signals) of f̂̇ = Γ (R e_y − Σ f̂), q = actuator channels + faulty
    /// sensors.
    #[serde(rename = "R")]
    pub r: Vec<Vec<f64>>,
    /// Diagonals of Γ and Σ (q each).
    pub gamma: Vec<f64>,
    pub sigma: Vec<f64>,
    /// `exact` (Eᵀ P₁ = R₁ C imposed) or `relaxed` ((23)'s η, with the σ₀ bisection).
    pub matching: String,
    /// Σ_i = sigma0 ‖E_i‖², Γ_i = gamma0 / ‖E_i‖² (E the observer's fault input).
    pub sigma0: f64,
    pub gamma0: f64,
}

/// Observer structures, as the gains file names them.
pub const AUGMENTED: &str = "augmented";
pub const PARTITIONED: &str = "partitioned";

/// The control law of SPEC §6.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSection {
    /// F: m × n of u = u_ff − F (x̂ − x_r) + …
    #[serde(rename = "F")]
    pub f: Vec<Vec<f64>>,
    /// `input` (λ B Bᵀ with γ_input) or `acceleration` (λ H Hᵀ with γ).
    pub lipschitz_form: String,
    /// Whether E_p lies in the range of B (fault compensation u_c = −B⁺ E_p f̂_a applies).
    pub matched: bool,
}

/// The adaptive integral sliding-mode constants of SPEC §6.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IsmcSection {
    pub eta_s: f64,
    pub rho_p: f64,
    pub k_rho: f64,
    pub rho_bar_max: f64,
}

/// The design choices the LMIs were solved with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSection {
    pub margin: f64,
    pub observer_alpha: f64,
    pub observer_radius: f64,
    pub p_max: f64,
    pub g1: f64,
    pub augmented_eps_weight: f64,
    /// The smallest σ₀ verified (relaxed matching only) and the factor used on it.
    #[serde(default)]
    pub sigma0_threshold: Option<f64>,
    pub sigma_factor: f64,
    pub control_alpha: f64,
    pub control_radius: f64,
    pub step: f64,
}

/// The sampled-data loop's check (`synth::sampled`): the linear loop of plant and controller
/// in SPEC §9's order with the holds and RK4 substeps, one transition matrix T per control law
/// and communication step; the design scales Γ down (γ₀ halved) until every loop decays at
/// `required_decay` or faster.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampledSection {
    /// The γ₀ the design started from (the system file's `design.gamma0`, SPEC §4's 2000) and
    /// how many times it was halved to pass (observer.gamma0 = it / 2^halvings).
    pub gamma0_requested: f64,
    pub gamma0_halvings: u32,
    /// Every loop must have ln ρ(T) / h ≤ −required_decay (1/s).
    pub required_decay: f64,
    #[serde(rename = "loop")]
    pub loops: Vec<SampledLoop>,
}

/// One checked loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampledLoop {
    /// `proposed`, `proposed-nosmc` or `linear`.
    pub variant: String,
    /// Communication step h (s).
    pub step: f64,
    /// ρ(T) and ln ρ(T) / h.
    pub spectral_radius: f64,
    pub decay_rate: f64,
}

/// The Lyapunov certificate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CertificateSection {
    /// P₁ of the observer ((n + p_f) square).
    #[serde(rename = "P")]
    pub p: Vec<Vec<f64>>,
    /// ε² (absent without M) and η (relaxed matching only).
    #[serde(default)]
    pub eps2: Option<f64>,
    #[serde(default)]
    pub eta: Option<f64>,
    /// Q = P₂⁻¹ of the state feedback (n square), λ and the bound k of W Wᵀ ⪯ k I.
    #[serde(rename = "Q")]
    pub q: Vec<Vec<f64>>,
    pub lambda: f64,
    pub k: f64,
}

/// One LMI solve's report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LmiReport {
    pub name: String,
    pub status: String,
    pub iterations: u32,
    pub objective: f64,
    pub margin: f64,
    #[serde(default)]
    pub solve_time_s: f64,
}

/// The solver.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSection {
    pub name: String,
    pub version: String,
    pub gap_abs: f64,
    pub gap_rel: f64,
    pub feas_tol: f64,
}

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemGains {
    pub format: String,
    pub format_version: u32,
    pub generated_by: String,
    /// The system's `name`, the file it was read from (as given), and its hash.
    pub system: String,
    pub system_file: String,
    pub system_hash: String,
    /// Dimensions, for the reader's first check: n, m, clean and faulty sensors, actuator
    /// fault channels.
    pub states: usize,
    pub inputs: usize,
    pub clean_sensors: usize,
    pub faulty_sensors: usize,
    pub actuator_channels: usize,
    pub lipschitz: LipschitzSection,
    pub observer: ObserverSection,
    pub control: ControlSection,
    pub ismc: IsmcSection,
    pub design: DesignSection,
    pub certificate: CertificateSection,
    pub sampled: SampledSection,
    #[serde(default)]
    pub lmi: Vec<LmiReport>,
    pub solver: SolverSection,
    /// Warnings of the analysis the design went ahead with (faults not estimable in steady
    /// state, the η-relaxation).
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// Why a gains file was refused. Each names the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GainsError {
    #[error("gains file {path}: {message}")]
    File { path: String, message: String },
    #[error("gains field `{field}` is invalid: {reason}")]
    Invalid { field: String, reason: String },
    #[error(
        "gains file was made for system `{file_system}` ({file_hash}), but the system file hashes to {system_hash}: redesign with `synth design --system`"
    )]
    SystemMismatch {
        file_system: String,
        file_hash: String,
        system_hash: String,
    },
}

fn invalid(field: impl Into<String>, reason: impl Into<String>) -> GainsError {
    GainsError::Invalid {
        field: field.into(),
        reason: reason.into(),
    }
}

/// A row-major nested vector as a matrix of the expected shape, every entry finite.
pub fn matrix(
    field: &str,
    rows: &[Vec<f64>],
    expected_rows: usize,
    expected_cols: usize,
) -> Result<DMatrix<f64>, GainsError> {
    if rows.len() != expected_rows {
        return Err(invalid(
            field,
            format!("has {} rows, expected {expected_rows}", rows.len()),
        ));
    }
    for (i, row) in rows.iter().enumerate() {
        if row.len() != expected_cols {
            return Err(invalid(
                format!("{field}[{}]", i + 1),
                format!("has {} entries, expected {expected_cols}", row.len()),
            ));
        }
        if let Some(j) = row.iter().position(|v| !v.is_finite()) {
            return Err(invalid(
                format!("{field}[{}][{}]", i + 1, j + 1),
                format!("{} is not finite", row[j]),
            ));
        }
    }
    Ok(DMatrix::from_fn(expected_rows, expected_cols, |i, j| {
        rows[i][j]
    }))
}

/// Row-major nested vector of a matrix.
pub fn rows_of(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn positive(field: &str, v: f64) -> Result<(), GainsError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("{v} must be finite and > 0")))
    }
}

fn non_negative(field: &str, v: f64) -> Result<(), GainsError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("{v} must be finite and >= 0")))
    }
}

fn positive_list(field: &str, v: &[f64], len: usize) -> Result<(), GainsError> {
    if v.len() != len {
        return Err(invalid(
            field,
            format!("has {} entries, expected {len}", v.len()),
        ));
    }
    for (i, x) in v.iter().enumerate() {
        positive(&format!("{field}[{}]", i + 1), *x)?;
    }
    Ok(())
}

/// The gains' matrices resolved to their dimensions.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    pub l: DMatrix<f64>,
    pub r: DMatrix<f64>,
    pub f: DMatrix<f64>,
    pub p: DMatrix<f64>,
    pub q: DMatrix<f64>,
}

impl SystemGains {
    /// Observer states, measured signals and fault channels q: n + p_f, p_c + p_f for
    /// `augmented`; n − |x₁| + p_f, |clean_used| + p_f for `partitioned`.
    pub fn dims(&self) -> (usize, usize, usize) {
        let o = &self.observer;
        (
            self.states.saturating_sub(o.dead_reckoned.len()) + self.faulty_sensors,
            o.clean_used.len() + self.faulty_sensors,
            self.actuator_channels + self.faulty_sensors,
        )
    }

    pub fn is_partitioned(&self) -> bool {
        self.observer.structure == PARTITIONED
    }

    /// Every field's shape and domain (not the system: [`SystemGains::check_system`]).
    pub fn validate(&self) -> Result<Resolved, GainsError> {
        if self.format != FORMAT {
            return Err(invalid(
                "format",
                format!("\"{}\": not a {FORMAT} file", self.format),
            ));
        }
        if self.format_version != FORMAT_VERSION {
            return Err(invalid(
                "format_version",
                format!(
                    "{}: this build reads version {FORMAT_VERSION}",
                    self.format_version
                ),
            ));
        }
        if !self.system_hash.starts_with("sha256:") || self.system_hash.len() != 71 {
            return Err(invalid(
                "system_hash",
                format!("\"{}\" is not a sha256: hash", self.system_hash),
            ));
        }
        if self.states == 0 {
            return Err(invalid("states", "must be at least 1"));
        }
        let o = &self.observer;
        match o.structure.as_str() {
            AUGMENTED => {
                if !o.dead_reckoned.is_empty() {
                    return Err(invalid(
                        "observer.dead_reckoned",
                        "must be empty for the augmented structure",
                    ));
                }
                if o.clean_used.len() != self.clean_sensors {
                    return Err(invalid(
                        "observer.clean_used",
                        format!(
                            "has {} sensors; the augmented structure uses every clean sensor ({})",
                            o.clean_used.len(),
                            self.clean_sensors
                        ),
                    ));
                }
            }
            PARTITIONED => {
                if o.dead_reckoned.len() != self.faulty_sensors
                    || o.dead_reckoned.len() > self.states
                {
                    return Err(invalid(
                        "observer.dead_reckoned",
                        format!(
                            "has {} states; the partitioned structure dead-reckons one per faulty \
                             sensor ({})",
                            o.dead_reckoned.len(),
                            self.faulty_sensors
                        ),
                    ));
                }
                if o.clean_used.len() > self.clean_sensors {
                    return Err(invalid(
                        "observer.clean_used",
                        format!(
                            "has {} sensors, more than the {} clean ones",
                            o.clean_used.len(),
                            self.clean_sensors
                        ),
                    ));
                }
            }
            other => {
                return Err(invalid(
                    "observer.structure",
                    format!("\"{other}\": expected \"{AUGMENTED}\" or \"{PARTITIONED}\""),
                ));
            }
        }
        let (na, p, q) = self.dims();
        if p == 0 {
            return Err(invalid("clean_sensors", "no sensors at all"));
        }
        let (n, m) = (self.states, self.inputs);
        let l = matrix("observer.L", &self.observer.l, na, p)?;
        let r = matrix("observer.R", &self.observer.r, q, p)?;
        positive_list("observer.gamma", &self.observer.gamma, q)?;
        positive_list("observer.sigma", &self.observer.sigma, q)?;
        positive("observer.a_f", self.observer.a_f)?;
        positive("observer.sigma0", self.observer.sigma0)?;
        positive("observer.gamma0", self.observer.gamma0)?;
        if !matches!(self.observer.matching.as_str(), "exact" | "relaxed") {
            return Err(invalid(
                "observer.matching",
                format!(
                    "\"{}\": expected \"exact\" or \"relaxed\"",
                    self.observer.matching
                ),
            ));
        }
        let f = matrix("control.F", &self.control.f, m, n)?;
        if !matches!(
            self.control.lipschitz_form.as_str(),
            "input" | "acceleration"
        ) {
            return Err(invalid(
                "control.lipschitz_form",
                format!(
                    "\"{}\": expected \"input\" or \"acceleration\"",
                    self.control.lipschitz_form
                ),
            ));
        }
        non_negative("lipschitz.gamma", self.lipschitz.gamma)?;
        if let Some(g) = self.lipschitz.gamma_input {
            non_negative("lipschitz.gamma_input", g)?;
        }
        if crate::lipschitz::Method::from_code(&self.lipschitz.method).is_none() {
            return Err(invalid(
                "lipschitz.method",
                format!(
                    "\"{}\": expected interval, given-sampled or linear",
                    self.lipschitz.method
                ),
            ));
        }
        for (field, list) in [
            ("lipschitz.rows", &self.lipschitz.rows),
            ("lipschitz.columns", &self.lipschitz.columns),
        ] {
            if let Some(bad) = list.iter().find(|&&r| r == 0 || r > n) {
                return Err(invalid(
                    field,
                    format!("{bad} is not a state number in 1..={n}"),
                ));
            }
        }
        let i = &self.ismc;
        non_negative("ismc.eta_s", i.eta_s)?;
        positive("ismc.rho_p", i.rho_p)?;
        non_negative("ismc.k_rho", i.k_rho)?;
        non_negative("ismc.rho_bar_max", i.rho_bar_max)?;
        let d = &self.design;
        for (field, v) in [
            ("design.margin", d.margin),
            ("design.observer_alpha", d.observer_alpha),
            ("design.observer_radius", d.observer_radius),
            ("design.p_max", d.p_max),
            ("design.g1", d.g1),
            ("design.sigma_factor", d.sigma_factor),
            ("design.control_alpha", d.control_alpha),
            ("design.control_radius", d.control_radius),
            ("design.step", d.step),
        ] {
            positive(field, v)?;
        }
        let sd = &self.sampled;
        positive("sampled.gamma0_requested", sd.gamma0_requested)?;
        non_negative("sampled.required_decay", sd.required_decay)?;
        let expected = sd.gamma0_requested / 2f64.powi(sd.gamma0_halvings as i32);
        if (self.observer.gamma0 - expected).abs() > 1e-12 * expected {
            return Err(invalid(
                "observer.gamma0",
                format!(
                    "{}, but sampled.gamma0_requested / 2^gamma0_halvings = {expected}",
                    self.observer.gamma0
                ),
            ));
        }
        for (k, l) in sd.loops.iter().enumerate() {
            positive(&format!("sampled.loop[{}].step", k + 1), l.step)?;
            non_negative(
                &format!("sampled.loop[{}].spectral_radius", k + 1),
                l.spectral_radius,
            )?;
        }
        let c = &self.certificate;
        let p_cert = matrix("certificate.P", &c.p, na, na)?;
        let q_cert = matrix("certificate.Q", &c.q, n, n)?;
        positive("certificate.lambda", c.lambda)?;
        positive("certificate.k", c.k)?;
        Ok(Resolved {
            l,
            r,
            f,
            p: p_cert,
            q: q_cert,
        })
    }

    /// Refuses gains made for another system (or another version of it).
    pub fn check_system(&self, sys: &System) -> Result<(), GainsError> {
        if self.system_hash != sys.hash {
            return Err(GainsError::SystemMismatch {
                file_system: self.system.clone(),
                file_hash: self.system_hash.clone(),
                system_hash: sys.hash.clone(),
            });
        }
        let dims = [
            ("states", self.states, sys.n()),
            ("inputs", self.inputs, sys.m()),
            ("clean_sensors", self.clean_sensors, sys.clean.names.len()),
            (
                "faulty_sensors",
                self.faulty_sensors,
                sys.faulty.names.len(),
            ),
            (
                "actuator_channels",
                self.actuator_channels,
                sys.actuator_channels.len(),
            ),
        ];
        for (field, file, system) in dims {
            if file != system {
                return Err(invalid(
                    field,
                    format!("{file}, but the system has {system}"),
                ));
            }
        }
        let (dead, used): (Vec<&str>, Vec<&str>) = if self.is_partitioned() {
            let part = crate::partition::Partition::find(sys).map_err(|e| {
                invalid(
                    "observer.structure",
                    format!("\"{PARTITIONED}\", but the system does not allow it: {e}"),
                )
            })?;
            (
                part.dead_reckoned
                    .iter()
                    .map(|&i| sys.states[i].as_str())
                    .collect(),
                part.clean_used
                    .iter()
                    .map(|&i| sys.clean.names[i].as_str())
                    .collect(),
            )
        } else {
            (
                Vec::new(),
                sys.clean.names.iter().map(String::as_str).collect(),
            )
        };
        for (field, file, system) in [
            ("observer.dead_reckoned", &self.observer.dead_reckoned, dead),
            ("observer.clean_used", &self.observer.clean_used, used),
        ] {
            if file.iter().map(String::as_str).ne(system.iter().copied()) {
                return Err(invalid(
                    field,
                    format!(
                        "[{}], but the system gives [{}]",
                        file.join(", "),
                        system.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }

    pub fn from_toml_str(text: &str) -> Result<Self, GainsError> {
        let g: SystemGains = toml::from_str(text).map_err(|e| GainsError::File {
            path: "<string>".into(),
            message: e.to_string(),
        })?;
        g.validate()?;
        Ok(g)
    }

    /// Reads (a regular file of at most [`MAX_FILE_BYTES`]), parses and validates.
    pub fn from_file(path: &Path) -> Result<Self, GainsError> {
        let fail = |message: String| GainsError::File {
            path: path.display().to_string(),
            message,
        };
        let text = crate::files::read_bounded(path, MAX_FILE_BYTES).map_err(fail)?;
        Self::from_toml_str(&text).map_err(|e| match e {
            GainsError::File { message, .. } => fail(message),
            other => other,
        })
    }

    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("gains serialise to TOML")
    }

    /// Writes the file atomically: a temporary sibling, flushed and synced, then renamed over
    /// the target; on error the target is untouched and the temporary file removed.
    pub fn write_atomic(&self, path: &Path) -> std::io::Result<()> {
        crate::files::write_atomic(path, self.to_toml_string().as_bytes())
    }
}
