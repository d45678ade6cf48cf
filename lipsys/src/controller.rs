//! The sampled FTC controller of any system (SPEC §4 and §6 for a general plant), in the order
//! of SPEC §9: `step(t_k, h, y)` computes u from y(t_k) and its own states at t_k, sets its
//! outputs to that u, then integrates its states over [t_k, t_k + h] with RK4 in substeps of at
//! most 1 ms, y and u held.
//!
//! The observer has design A's structure (the paper's (4)–(7), (11) with σ-modification), or
//! design B's (`partitioned`: the rows of the dead-reckoned states x₁ replaced by ẋ̂₁ = K y_c,
//! their rows of L zero; [`crate::partition`]):
//!
//! ```text
//! x̂̇ = A x̂ + B u + f(x̂, u) + E f̂_a + L_x e_y
//! ω̂̇ = A_f (C_f x̂ + f̂_s − ω̂) + L_ω e_y          ω̇ = A_f (y_f − ω)
//! f̂̇ = Γ (R e_y − Σ f̂),   e_y = [y_c − C_c x̂; ω − ω̂],   f̂ = [f̂_a; f̂_s]
//! ```
//!
//! and the control law SPEC §6's:
//!
//! ```text
//! u = u_ff − F (x̂ − x_r) − B⁺ E f̂_a + u_n,   u_n = −ρ δ / (‖δ‖ + ρ_p)
//! δ = B⁺ (x̂ − x̂(0)) − ∫ B⁺ (A x̂ + B u_l + f(x̂, u)) dτ,   u_l = u_ff − F (x̂ − x_r)
//! ρ = ‖F‖ ‖x̂ − x_r‖ ρ̄ + η_s,   ρ̄̇ = k_ρ ‖F‖ ‖x̂ − x_r‖ ‖δ‖ outside ‖δ‖ ≤ 2 ρ_p, ρ̄ ≤ ρ̄_max
//! ```
//!
//! with u_ff the input that holds x_r ([`crate::equilibrium::feed_forward`]), so that
//! δ̇ = u_n + B⁺ L_x e_y when E lies in the range of B. Variants: the proposed law, without the
//! sliding term, and linear feedback only (u_ff − F (x̂ − x_r) on the estimate).
// Clippy: the kernels index several parallel slices (state blocks, matrices' rows) by one index.
#![allow(clippy::needless_range_loop)]

use nalgebra::DMatrix;

use crate::equilibrium::{self, EquilibriumError};
use crate::gains::{GainsError, SystemGains};
use crate::partition::Partition;
use crate::program::Program;
use crate::rk4::{self, DT_MAX, Stages};
use crate::sparse::Sparse;
use crate::system::System;

/// Which control law runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variant {
    /// Linear feedback, fault compensation and the adaptive integral sliding term.
    Proposed,
    /// Without the sliding term.
    NoSliding,
    /// u_ff − F (x̂ − x_r) on the observer's estimate, no compensation, no sliding term.
    Linear,
}

impl Variant {
    pub const ALL: [Variant; 3] = [Variant::Proposed, Variant::NoSliding, Variant::Linear];

    pub fn code(self) -> i32 {
        match self {
            Variant::Proposed => 0,
            Variant::NoSliding => 1,
            Variant::Linear => 2,
        }
    }

    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|v| v.code() == code)
    }

    pub fn name(self) -> &'static str {
        match self {
            Variant::Proposed => "proposed",
            Variant::NoSliding => "proposed-nosmc",
            Variant::Linear => "linear",
        }
    }
}

/// What configures a controller beyond the system and its gains.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerConfig {
    pub variant: Variant,
    /// Setpoint x_r (n): an equilibrium the inputs can hold, inside the Lipschitz box.
    pub setpoint: Vec<f64>,
    /// Multiply the file's Γ and Σ (1 = as designed; anything else is uncertified).
    pub gamma_scale: f64,
    pub sigma_scale: f64,
}

impl ControllerConfig {
    pub fn new(sys: &System, variant: Variant, setpoint: Vec<f64>) -> Self {
        let _ = sys;
        Self {
            variant,
            setpoint,
            gamma_scale: 1.0,
            sigma_scale: 1.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControllerError {
    #[error(transparent)]
    Gains(#[from] GainsError),
    #[error(transparent)]
    Setpoint(#[from] EquilibriumError),
    #[error(
        "setpoint `{name}` = {value} is outside the Lipschitz box [{lo}, {hi}] the design holds on"
    )]
    OutsideBox {
        name: String,
        value: f64,
        lo: f64,
        hi: f64,
    },
    #[error("controller parameter `{name}` = {value} must be finite and > 0")]
    Parameter { name: &'static str, value: f64 },
    #[error(
        "the {variant} controller needs B with independent columns (B⁺ B = I) for its sliding term; use the linear variant"
    )]
    RankDeficientB { variant: &'static str },
    #[error("measurement has {found} entries, expected {expected} (the sensors)")]
    Length { found: usize, expected: usize },
    #[error("input `{name}` = {value} is not finite")]
    Input { name: String, value: f64 },
    #[error(
        "communication step {0} s is not finite and > 0, or needs more than a million 1 ms substeps"
    )]
    Step(f64),
    #[error("step starts at t = {given} s, but the controller is at t = {at} s")]
    Time { given: f64, at: f64 },
    #[error("the controller state or outputs became non-finite at t = {0} s")]
    NonFinite(f64),
    #[error("the controller has no state to replace before its first step")]
    NotStarted,
}

/// The dimensions, and the offsets of the blocks of the controller state
/// [x̂ (n); ω̂ (p_f); ω (p_f); f̂ (q); ∫ of δ (m); ρ̄].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub n: usize,
    pub m: usize,
    pub pc: usize,
    pub pf: usize,
    pub qa: usize,
}

impl Layout {
    pub fn omega_hat(&self) -> usize {
        self.n
    }
    pub fn omega(&self) -> usize {
        self.n + self.pf
    }
    pub fn f_hat(&self) -> usize {
        self.n + 2 * self.pf
    }
    pub fn q(&self) -> usize {
        self.qa + self.pf
    }
    pub fn integral(&self) -> usize {
        self.f_hat() + self.q()
    }
    pub fn rho_bar(&self) -> usize {
        self.integral() + self.m
    }
    /// Entries of the controller state.
    pub fn state_len(&self) -> usize {
        self.rho_bar() + 1
    }
    pub fn p(&self) -> usize {
        self.pc + self.pf
    }
}

/// The constant part of a controller.
#[derive(Debug, Clone, PartialEq)]
struct Model {
    lay: Layout,
    a: Sparse,
    b: Sparse,
    e: Sparse,
    c_clean: Sparse,
    c_faulty: Sparse,
    f: Program,
    a_f: f64,
    l: Sparse,
    r: Sparse,
    gamma: Vec<f64>,
    sigma: Vec<f64>,
    /// Design B: the dead-reckoned states and K of their ẋ₁ = K y_c.
    dead_reckoned: Vec<usize>,
    rate_map: Sparse,
    feedback: Sparse,
    feedback_norm: f64,
    /// B⁺ (m × n) and −B⁺ E (m × q_a), the compensation.
    b_pinv: Sparse,
    compensation: Option<Sparse>,
    /// The first estimate x̂(t_0) = init_y y(t_0) + init_r x_r.
    init_y: DMatrix<f64>,
    init_r: DMatrix<f64>,
    u_ff: Vec<f64>,
    setpoint: Vec<f64>,
    variant: Variant,
    eta_s: f64,
    rho_p: f64,
    k_rho: f64,
    rho_bar_max: f64,
    sensor_names: Vec<String>,
}

/// Buffers, sized once.
#[derive(Debug, Clone, PartialEq)]
struct Scratch {
    vars: Vec<f64>,
    regs: Vec<f64>,
    fx: Vec<f64>,
    e_y: Vec<f64>,
    correction: Vec<f64>,
    error: Vec<f64>,
    tmp_n: Vec<f64>,
    tmp_m: Vec<f64>,
    delta: Vec<f64>,
}

/// Values held over a step (SPEC §9).
#[derive(Debug, Clone, PartialEq)]
struct Held {
    y: Vec<f64>,
    u: Vec<f64>,
    u_linear: Vec<f64>,
}

/// What the controller outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Outputs {
    pub u: Vec<f64>,
    pub fa_hat: Vec<f64>,
    pub fs_hat: Vec<f64>,
    pub x_hat: Vec<f64>,
    pub delta: Vec<f64>,
    pub rho_bar: f64,
}

/// What [`Controller::snapshot`] keeps.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub time: f64,
    pub initialised: bool,
    pub state: Vec<f64>,
    pub x_hat_initial: Vec<f64>,
    pub outputs: Outputs,
}

impl Snapshot {
    fn is_finite(&self) -> bool {
        let o = &self.outputs;
        self.time.is_finite()
            && o.rho_bar.is_finite()
            && [
                &self.state,
                &self.x_hat_initial,
                &o.u,
                &o.fa_hat,
                &o.fs_hat,
                &o.x_hat,
                &o.delta,
            ]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()))
    }
}

/// The controller.
#[derive(Debug, Clone, PartialEq)]
pub struct Controller {
    model: Model,
    state: Vec<f64>,
    next: Vec<f64>,
    x_hat_initial: Vec<f64>,
    initialised: bool,
    time: f64,
    outputs: Outputs,
    /// The outputs being computed (swapped with `outputs` on success).
    spare: Outputs,
    /// x̂(0) for the step in progress.
    x0_next: Vec<f64>,
    held: Held,
    scratch: Scratch,
    stages: Stages,
    warnings: Vec<String>,
}

use crate::linalg::spectral_norm;

/// What a controller runs, as dense matrices in the controller's layout, built once from the
/// system and its gains: the observer's gains expanded from the design's structure
/// (`partitioned`: zero rows of L on the dead-reckoned states, zero columns of L and R on the
/// clean sensors the innovation does not use), the first estimate, and the control law's
/// matrices. The runtime compiles these to compressed rows; `synth` linearises the sampled
/// loop from the same matrices (its sampled-data check).
#[derive(Debug, Clone, PartialEq)]
pub struct Matrices {
    pub layout: Layout,
    pub a_f: f64,
    /// (n + p_f) × (p_c + p_f), on e_y = [y_c − C_c x̂; ω − ω̂].
    pub l: DMatrix<f64>,
    /// q × (p_c + p_f).
    pub r: DMatrix<f64>,
    pub gamma: Vec<f64>,
    pub sigma: Vec<f64>,
    /// Design B's x₁ and K (|x₁| × p_c): ẋ₁ = K y_c. Empty for design A.
    pub dead_reckoned: Vec<usize>,
    pub rate_map: DMatrix<f64>,
    /// x̂(t_0) = init_y y(t_0) + init_r x_r: design A C⁺ y + (I − C⁺ C) x_r over every sensor
    /// (the unmeasured directions from the setpoint); design B x̂₁ = C_f1⁻¹ y_f (SPEC §4: from
    /// the faulty sensors' first reading) and x̂₂ from the clean sensors the same way.
    pub init_y: DMatrix<f64>,
    pub init_r: DMatrix<f64>,
    /// F (m × n).
    pub f: DMatrix<f64>,
    /// B⁺ (m × n), and −B⁺ E (m × q_a) when the actuator faults are matched.
    pub b_pinv: DMatrix<f64>,
    pub compensation: Option<DMatrix<f64>>,
}

/// C⁺ y + (I − C⁺ C) x_r as (C⁺, I − C⁺ C).
fn least_squares_start(c: &DMatrix<f64>) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = c.ncols();
    let pinv = if c.nrows() == 0 {
        DMatrix::zeros(n, 0)
    } else {
        c.clone()
            .pseudo_inverse(1e-12)
            .unwrap_or_else(|_| DMatrix::zeros(n, c.nrows()))
    };
    let unmeasured = DMatrix::<f64>::identity(n, n) - &pinv * c;
    (pinv, unmeasured)
}

impl Matrices {
    pub fn new(sys: &System, gains: &SystemGains) -> Result<Self, GainsError> {
        let resolved = gains.validate()?;
        gains.check_system(sys)?;
        let layout = Layout {
            n: sys.n(),
            m: sys.m(),
            pc: sys.clean.names.len(),
            pf: sys.faulty.names.len(),
            qa: sys.actuator_channels.len(),
        };
        let (n, pc, pf, p) = (layout.n, layout.pc, layout.pf, layout.p());
        let c_all = DMatrix::from_fn(p, n, |i, j| {
            if i < pc {
                sys.clean.c[(i, j)]
            } else {
                sys.faulty.c[(i - pc, j)]
            }
        });
        let (mut l, mut r, dead_reckoned, rate_map, init_y, init_r);
        if gains.is_partitioned() {
            let part = Partition::find(sys).map_err(|e| GainsError::Invalid {
                field: "observer.structure".into(),
                reason: e.to_string(),
            })?;
            let (nr, used) = (part.rest.len(), &part.clean_used);
            // Rows: x₂ then ω; columns: the clean sensors used, then ω.
            let row_of = |i: usize| if i < nr { part.rest[i] } else { n + i - nr };
            let col_of = |j: usize| {
                if j < used.len() {
                    used[j]
                } else {
                    pc + j - used.len()
                }
            };
            l = DMatrix::zeros(n + pf, p);
            for i in 0..resolved.l.nrows() {
                for j in 0..resolved.l.ncols() {
                    l[(row_of(i), col_of(j))] = resolved.l[(i, j)];
                }
            }
            r = DMatrix::zeros(resolved.r.nrows(), p);
            for i in 0..resolved.r.nrows() {
                for j in 0..resolved.r.ncols() {
                    r[(i, col_of(j))] = resolved.r[(i, j)];
                }
            }
            // x̂₁ = C_f1⁻¹ y_f; x̂₂ = C_c2⁺ (y_c − C_c1 x̂₁) + (I − C_c2⁺ C_c2) x_r₂.
            let c_c2 = DMatrix::from_fn(pc, nr, |i, j| sys.clean.c[(i, part.rest[j])]);
            let (pinv2, unmeasured2) = least_squares_start(&c_c2);
            let mut y1 = DMatrix::zeros(n, p);
            let mut iy = DMatrix::zeros(n, p);
            let mut ir = DMatrix::zeros(n, n);
            for (a, &i) in part.dead_reckoned.iter().enumerate() {
                for k in 0..pf {
                    y1[(i, pc + k)] = part.faulty_inverse[(a, k)];
                }
            }
            // y_c − C_c1 x̂₁ as a map of y.
            let residual_y = DMatrix::from_fn(pc, p, |i, k| {
                let c1x1: f64 = part
                    .dead_reckoned
                    .iter()
                    .map(|&s| sys.clean.c[(i, s)] * y1[(s, k)])
                    .sum();
                let identity = if k == i { 1.0 } else { 0.0 };
                identity - c1x1
            });
            let x2_y = &pinv2 * residual_y;
            for (a, &i) in part.rest.iter().enumerate() {
                for k in 0..p {
                    iy[(i, k)] = x2_y[(a, k)];
                }
                for (b, &j) in part.rest.iter().enumerate() {
                    ir[(i, j)] = unmeasured2[(a, b)];
                }
            }
            iy += y1;
            (dead_reckoned, rate_map, init_y, init_r) = (part.dead_reckoned, part.rate_map, iy, ir);
        } else {
            l = resolved.l;
            r = resolved.r;
            let (pinv, unmeasured) = least_squares_start(&c_all);
            (dead_reckoned, rate_map, init_y, init_r) =
                (Vec::new(), DMatrix::zeros(0, pc), pinv, unmeasured);
        }
        let b_pinv = if layout.m == 0 {
            DMatrix::zeros(0, n)
        } else {
            sys.b
                .clone()
                .pseudo_inverse(1e-12)
                .unwrap_or_else(|_| DMatrix::zeros(layout.m, n))
        };
        let compensation = gains.control.matched.then(|| -(&b_pinv * &sys.e));
        Ok(Self {
            layout,
            a_f: gains.observer.a_f,
            l,
            r,
            gamma: gains.observer.gamma.clone(),
            sigma: gains.observer.sigma.clone(),
            dead_reckoned,
            rate_map,
            init_y,
            init_r,
            f: resolved.f,
            b_pinv,
            compensation,
        })
    }
}

impl Controller {
    pub fn new(
        sys: &System,
        gains: &SystemGains,
        config: ControllerConfig,
    ) -> Result<Self, ControllerError> {
        for (name, value) in [
            ("gamma_scale", config.gamma_scale),
            ("sigma_scale", config.sigma_scale),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ControllerError::Parameter { name, value });
            }
        }
        let mx = Matrices::new(sys, gains)?;
        let lay = mx.layout;
        if config.variant != Variant::Linear && lay.m > 0 {
            let identity = &mx.b_pinv * &sys.b - DMatrix::<f64>::identity(lay.m, lay.m);
            if identity.amax() > 1e-9 {
                return Err(ControllerError::RankDeficientB {
                    variant: config.variant.name(),
                });
            }
        }
        let u_ff = equilibrium::feed_forward(sys, &config.setpoint)?;
        for (i, v) in config.setpoint.iter().enumerate() {
            if let Some((lo, hi)) = sys.lipschitz.bounds[i]
                && !(lo..=hi).contains(v)
            {
                return Err(ControllerError::OutsideBox {
                    name: sys.states[i].clone(),
                    value: *v,
                    lo,
                    hi,
                });
            }
        }
        let mut warnings = gains.warnings.clone();
        if config.gamma_scale != 1.0 {
            warnings.push(format!("uncertified: Γ scaled by {}", config.gamma_scale));
        }
        if config.sigma_scale != 1.0 {
            warnings.push(format!("uncertified: Σ scaled by {}", config.sigma_scale));
        }
        let model = Model {
            lay,
            a: Sparse::from_dense(&sys.a),
            b: Sparse::from_dense(&sys.b),
            e: Sparse::from_dense(&sys.e),
            c_clean: Sparse::from_dense(&sys.clean.c),
            c_faulty: Sparse::from_dense(&sys.faulty.c),
            f: sys.field.program.clone(),
            a_f: mx.a_f,
            l: Sparse::from_dense(&mx.l),
            r: Sparse::from_dense(&mx.r),
            gamma: mx.gamma.iter().map(|g| g * config.gamma_scale).collect(),
            sigma: mx.sigma.iter().map(|s| s * config.sigma_scale).collect(),
            dead_reckoned: mx.dead_reckoned.clone(),
            rate_map: Sparse::from_dense(&mx.rate_map),
            feedback_norm: spectral_norm(&mx.f),
            feedback: Sparse::from_dense(&mx.f),
            b_pinv: Sparse::from_dense(&mx.b_pinv),
            compensation: mx.compensation.as_ref().map(Sparse::from_dense),
            init_y: mx.init_y,
            init_r: mx.init_r,
            u_ff,
            setpoint: config.setpoint.clone(),
            variant: config.variant,
            eta_s: gains.ismc.eta_s,
            rho_p: gains.ismc.rho_p,
            k_rho: gains.ismc.k_rho,
            rho_bar_max: gains.ismc.rho_bar_max,
            sensor_names: sys.sensor_names().iter().map(|s| s.to_string()).collect(),
        };
        let (n, m, p) = (lay.n, lay.m, lay.p());
        let len = lay.state_len();
        let outputs = Outputs {
            u: vec![0.0; m],
            fa_hat: vec![0.0; lay.qa],
            fs_hat: vec![0.0; lay.pf],
            x_hat: vec![0.0; n],
            delta: vec![0.0; m],
            rho_bar: 0.0,
        };
        Ok(Self {
            spare: outputs.clone(),
            x0_next: vec![0.0; n],
            state: vec![0.0; len],
            next: vec![0.0; len],
            x_hat_initial: vec![0.0; n],
            initialised: false,
            time: 0.0,
            outputs,
            held: Held {
                y: vec![0.0; p],
                u: vec![0.0; m],
                u_linear: vec![0.0; m],
            },
            scratch: Scratch {
                vars: vec![0.0; n + m],
                regs: vec![0.0; model.f.registers()],
                fx: vec![0.0; n],
                e_y: vec![0.0; p],
                correction: vec![0.0; n + lay.pf],
                error: vec![0.0; n],
                tmp_n: vec![0.0; n],
                tmp_m: vec![0.0; m],
                delta: vec![0.0; m],
            },
            stages: Stages::new(len),
            warnings,
            model,
        })
    }

    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Whether the first step was taken (the outputs are the law's from then on).
    pub fn is_started(&self) -> bool {
        self.initialised
    }

    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// u_ff, the input that holds the setpoint.
    pub fn feed_forward(&self) -> &[f64] {
        &self.model.u_ff
    }

    /// The whole state vector (for snapshots and tests).
    pub fn state(&self) -> &[f64] {
        &self.state
    }

    /// Replaces the state vector of an initialised controller (a snapshot restored, or a
    /// perturbation for a numerical linearisation); x̂(0) and the time stay. On error nothing
    /// changes.
    pub fn set_state(&mut self, state: &[f64]) -> Result<(), ControllerError> {
        if state.len() != self.state.len() {
            return Err(ControllerError::Length {
                found: state.len(),
                expected: self.state.len(),
            });
        }
        if !self.initialised {
            return Err(ControllerError::NotStarted);
        }
        if let Some(i) = state.iter().position(|v| !v.is_finite()) {
            return Err(ControllerError::Input {
                name: format!("state[{i}]"),
                value: state[i],
            });
        }
        self.state.copy_from_slice(state);
        Ok(())
    }

    /// Everything a step reads of the past: the time, whether the first step was taken, the
    /// state vector, x̂(0) and the outputs (an FMU state is this plus the parameters).
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            time: self.time,
            initialised: self.initialised,
            state: self.state.clone(),
            x_hat_initial: self.x_hat_initial.clone(),
            outputs: self.outputs.clone(),
        }
    }

    /// Back to a [`snapshot`](Self::snapshot) of a controller of the same system, gains and
    /// configuration; the next step continues bit for bit. On error nothing changes.
    pub fn restore(&mut self, s: &Snapshot) -> Result<(), ControllerError> {
        let o = &self.outputs;
        let lengths = [
            (s.state.len(), self.state.len()),
            (s.x_hat_initial.len(), self.x_hat_initial.len()),
            (s.outputs.u.len(), o.u.len()),
            (s.outputs.fa_hat.len(), o.fa_hat.len()),
            (s.outputs.fs_hat.len(), o.fs_hat.len()),
            (s.outputs.x_hat.len(), o.x_hat.len()),
            (s.outputs.delta.len(), o.delta.len()),
        ];
        if let Some(&(found, expected)) = lengths.iter().find(|(a, b)| a != b) {
            return Err(ControllerError::Length { found, expected });
        }
        if !s.is_finite() {
            return Err(ControllerError::NonFinite(s.time));
        }
        self.time = s.time;
        self.initialised = s.initialised;
        self.state.clone_from(&s.state);
        self.x_hat_initial.clone_from(&s.x_hat_initial);
        self.outputs.clone_from(&s.outputs);
        Ok(())
    }

    /// One communication step (SPEC §9). On error the controller is unchanged.
    pub fn step(&mut self, t: f64, h: f64, y: &[f64]) -> Result<&Outputs, ControllerError> {
        let lay = self.model.lay;
        if y.len() != lay.p() {
            return Err(ControllerError::Length {
                found: y.len(),
                expected: lay.p(),
            });
        }
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Err(ControllerError::Input {
                name: self.model.sensor_names[i].clone(),
                value: y[i],
            });
        }
        if self.initialised && (t - self.time).abs() > 1e-9 * self.time.abs().max(1.0) {
            return Err(ControllerError::Time {
                given: t,
                at: self.time,
            });
        }
        let substeps = rk4::substeps(h, DT_MAX).ok_or(ControllerError::Step(h))?;
        self.next.copy_from_slice(&self.state);
        let first = !self.initialised;
        if first {
            initialise(&self.model, y, &mut self.next, &mut self.scratch);
            self.x0_next.copy_from_slice(&self.next[..lay.n]);
        } else {
            self.x0_next.copy_from_slice(&self.x_hat_initial);
        }
        // The control at t_k from y(t_k) and the states at t_k, into the spare outputs.
        control(
            &self.model,
            &self.next,
            &self.x0_next,
            &mut self.scratch,
            &mut self.spare,
            &mut self.held,
        );
        self.held.y.copy_from_slice(y);
        let dt = h / substeps as f64;
        let rb = lay.rho_bar();
        for j in 0..substeps {
            let start = t + j as f64 * dt;
            let (model, held, scratch, x0) =
                (&self.model, &self.held, &mut self.scratch, &self.x0_next);
            self.stages.step(
                |_, s, ds| derivative(model, held, scratch, s, ds, x0),
                start,
                &mut self.next,
                dt,
            );
            self.next[rb] = self.next[rb].min(self.model.rho_bar_max);
        }
        let finite = self.next.iter().all(|v| v.is_finite())
            && self.spare.u.iter().all(|v| v.is_finite())
            && self.spare.delta.iter().all(|v| v.is_finite());
        if !finite {
            return Err(ControllerError::NonFinite(t + h));
        }
        if first {
            self.x_hat_initial.copy_from_slice(&self.x0_next);
            self.initialised = true;
        }
        std::mem::swap(&mut self.state, &mut self.next);
        std::mem::swap(&mut self.outputs, &mut self.spare);
        self.time = t + h;
        Ok(&self.outputs)
    }
}

/// The first estimate from y(t_0) ([`Matrices::init_y`], [`Matrices::init_r`]), ω = ω̂ = y_f
/// (the filter at its input), f̂ = 0, δ's integral 0, ρ̄ = 0.
fn initialise(md: &Model, y: &[f64], s: &mut [f64], sc: &mut Scratch) {
    let lay = md.lay;
    s.fill(0.0);
    for i in 0..lay.n {
        let mut v = 0.0;
        for k in 0..lay.p() {
            v += md.init_y[(i, k)] * y[k];
        }
        for j in 0..lay.n {
            v += md.init_r[(i, j)] * md.setpoint[j];
        }
        sc.tmp_n[i] = v;
    }
    s[..lay.n].copy_from_slice(&sc.tmp_n);
    for k in 0..lay.pf {
        s[lay.omega_hat() + k] = y[lay.pc + k];
        s[lay.omega() + k] = y[lay.pc + k];
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// δ = B⁺ (x̂ − x̂(0)) − ∫ into `sc.delta`.
fn sliding_variable(md: &Model, s: &[f64], x0_hat: &[f64], sc: &mut Scratch) {
    let lay = md.lay;
    for i in 0..lay.n {
        sc.tmp_n[i] = s[i] - x0_hat[i];
    }
    md.b_pinv.mul(&sc.tmp_n, &mut sc.delta);
    for k in 0..lay.m {
        sc.delta[k] -= s[lay.integral() + k];
    }
}

/// u at t_k (SPEC §6) into `out` and the held u, u_l.
fn control(
    md: &Model,
    s: &[f64],
    x0_hat: &[f64],
    sc: &mut Scratch,
    out: &mut Outputs,
    held: &mut Held,
) {
    let lay = md.lay;
    let x_hat = &s[..lay.n];
    for i in 0..lay.n {
        sc.error[i] = x_hat[i] - md.setpoint[i];
    }
    // u_l = u_ff − F (x̂ − x_r)
    md.feedback.mul(&sc.error, &mut held.u_linear);
    for k in 0..lay.m {
        held.u_linear[k] = md.u_ff[k] - held.u_linear[k];
    }
    out.u.copy_from_slice(&held.u_linear);
    let fa_hat = &s[lay.f_hat()..lay.f_hat() + lay.qa];
    if md.variant != Variant::Linear
        && let Some(c) = &md.compensation
    {
        // u_c = −B⁺ E f̂_a
        c.mul_add(fa_hat, &mut out.u);
    }
    sliding_variable(md, s, x0_hat, sc);
    let rho_bar = s[lay.rho_bar()];
    if md.variant == Variant::Proposed {
        let rho = md.feedback_norm * norm(&sc.error) * rho_bar + md.eta_s;
        let scale = rho / (norm(&sc.delta) + md.rho_p);
        for k in 0..lay.m {
            out.u[k] -= sc.delta[k] * scale;
        }
    }
    held.u.copy_from_slice(&out.u);
    out.fa_hat.copy_from_slice(fa_hat);
    out.fs_hat
        .copy_from_slice(&s[lay.f_hat() + lay.qa..lay.f_hat() + lay.q()]);
    out.x_hat.copy_from_slice(x_hat);
    out.delta.copy_from_slice(&sc.delta);
    out.rho_bar = rho_bar;
}

/// The controller state's derivative with y, u, u_l held.
fn derivative(
    md: &Model,
    held: &Held,
    sc: &mut Scratch,
    s: &[f64],
    ds: &mut [f64],
    x0_hat: &[f64],
) {
    let lay = md.lay;
    let (n, m, pc, pf, qa) = (lay.n, lay.m, lay.pc, lay.pf, lay.qa);
    let x_hat = &s[..n];
    // e_y = [y_c − C_c x̂; ω − ω̂]
    for i in 0..pc {
        sc.e_y[i] = held.y[i] - md.c_clean.row_dot(i, x_hat);
    }
    for k in 0..pf {
        sc.e_y[pc + k] = s[lay.omega() + k] - s[lay.omega_hat() + k];
    }
    md.l.mul(&sc.e_y, &mut sc.correction);
    sc.vars[..n].copy_from_slice(x_hat);
    sc.vars[n..n + m].copy_from_slice(&held.u);
    md.f.eval(&sc.vars, &mut sc.regs, &mut sc.fx);
    let fa_hat = &s[lay.f_hat()..lay.f_hat() + qa];
    for i in 0..n {
        // A x̂ + f(x̂, u), kept for the sliding integrand.
        sc.tmp_n[i] = md.a.row_dot(i, x_hat) + sc.fx[i];
        ds[i] = sc.tmp_n[i] + md.b.row_dot(i, &held.u) + md.e.row_dot(i, fa_hat) + sc.correction[i];
    }
    // Design B: ẋ₁ = K y_c, the clean sensors held (their rows of L are zero).
    for (k, &i) in md.dead_reckoned.iter().enumerate() {
        ds[i] = md.rate_map.row_dot(k, &held.y[..pc]);
    }
    for k in 0..pf {
        let fs_hat = s[lay.f_hat() + qa + k];
        ds[lay.omega_hat() + k] = md.a_f
            * (md.c_faulty.row_dot(k, x_hat) + fs_hat - s[lay.omega_hat() + k])
            + sc.correction[n + k];
        ds[lay.omega() + k] = md.a_f * (held.y[pc + k] - s[lay.omega() + k]);
    }
    for j in 0..lay.q() {
        let f_hat = s[lay.f_hat() + j];
        ds[lay.f_hat() + j] = md.gamma[j] * (md.r.row_dot(j, &sc.e_y) - md.sigma[j] * f_hat);
    }
    // ∫̇ = B⁺ (A x̂ + f(x̂, u)) + u_l   (B⁺ B = I)
    md.b_pinv.mul(&sc.tmp_n, &mut sc.tmp_m);
    for k in 0..m {
        ds[lay.integral() + k] = sc.tmp_m[k] + held.u_linear[k];
    }
    // ρ̄̇ with its dead-zone and cap (SPEC §6).
    let rb = lay.rho_bar();
    ds[rb] = 0.0;
    if md.variant == Variant::Proposed {
        sliding_variable(md, s, x0_hat, sc);
        let delta = norm(&sc.delta);
        if delta > 2.0 * md.rho_p && s[rb] < md.rho_bar_max {
            for i in 0..n {
                sc.error[i] = s[i] - md.setpoint[i];
            }
            ds[rb] = md.k_rho * md.feedback_norm * norm(&sc.error) * delta;
        }
    }
}
