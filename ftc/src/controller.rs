//! The controller as a sampled system, in the order of SPEC §9.
//!
//! `step(t_k, h, inputs)` computes u from y(t_k) and the controller's own states at t_k, sets the
//! outputs to that u, then integrates its states over [t_k, t_k + h] with RK4 in substeps of at
//! most 1 ms, y and u held. Every controller code shares one state vector (layout in [`layout`]);
//! each code integrates the blocks it uses.
//!
//! [`ControllerCore`] is the law and its state in fixed-size values, built from
//! [`FixedGains`]: no allocation, no panic path (what a flight controller runs, `ftc-fc`).
//! [`Controller`] (`std`) is a core configured from a gains file, with the file, its warnings
//! and its snapshots.

#[cfg(not(feature = "std"))]
use num_traits::Float as _;

use nalgebra::{SMatrix, SVector, Vector2, Vector4};
use octorotor::PlantParams;
// Not `f64::clamp`, whose assertion links a panic path (octorotor::float).
use octorotor::float::clamp;
use octorotor::geometry::{self, PerRotor, RotorMap};
use octorotor::rk4::{self, DT_MAX};
#[cfg(feature = "std")]
use octorotor::snapshot::{Reader, SnapshotError, Writer};

use crate::fixed_gains::FixedGains;
use crate::gains::{Ftc1Gains, ObserverDesign};
#[cfg(feature = "std")]
use crate::gains::{Gains, GainsError};
use crate::inner::{InnerModel, InnerState};
use crate::observer::{Observer, ObserverInputs, ObserverState};
use crate::reference::paper_reference;
use crate::tunables::{ControllerKind, TunableError, Tunables};

/// Where each block lives in the controller state.
pub mod layout {
    /// Six command filters × (value, rate), in the order x, y, z, ψ, φ command, θ command.
    pub const FILTERS: usize = 0;
    /// Outer-loop integrals of the x and y errors.
    pub const PID: usize = 12;
    /// The observer's 24 states (layout in `observer`).
    pub const OBSERVER: usize = 14;
    /// ∫ G_p(A_p x̂_p + B_p u_l + f_p + M_p ζ) dτ of (32).
    pub const SLIDING_INTEGRAL: usize = 38;
    /// The adaptive gain ρ̄ of (34).
    pub const RHO_BAR: usize = 42;
    /// The low-passed compensation u_c (when its time constant is > 0).
    pub const COMPENSATION: usize = 43;
    /// FTC-I: ∫e per channel, then γ̂ per channel.
    pub const FTC1_INTEGRAL: usize = 47;
    pub const FTC1_GAMMA: usize = 51;
    pub const LEN: usize = 55;
}

type ControllerState = SVector<f64, { layout::LEN }>;

/// Filter indices in [`layout::FILTERS`].
const FILTER_X: usize = 0;
const FILTER_Y: usize = 1;
const FILTER_Z: usize = 2;
const FILTER_PSI: usize = 3;
const FILTER_PHI: usize = 4;
const FILTER_THETA: usize = 5;

/// Everything the controller outputs (the controller FMU's outputs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControllerOutputs {
    pub omega_cmd: PerRotor,
    /// Commanded u_p = [u_z, τφ, τθ, τψ].
    pub u: Vector4<f64>,
    pub fa_hat: Vector4<f64>,
    /// Estimated sensor faults on z, φ, θ, ψ.
    pub fs_hat: Vector4<f64>,
    /// x̂_p (the raw inner-loop measurements for controllers without an observer).
    pub x_hat: InnerState,
    /// Sliding variable δ of (32) (FTC-I: its per-channel sliding variables s).
    pub delta: Vector4<f64>,
    pub rho_bar: f64,
    /// Outer-loop attitude commands [φ_r, θ_r] before filtering.
    pub att_cmd: Vector2<f64>,
    /// The filtered inner-loop reference x_r the inner loop tracks.
    pub x_ref: InnerState,
}

impl ControllerOutputs {
    /// How many parts [`ControllerOutputs::parts`] has.
    pub const PARTS: usize = 9;

    /// Part `i` of [`ControllerOutputs::parts`], if there is one.
    #[inline]
    pub fn part(&self, i: usize) -> Option<&[f64]> {
        Some(match i {
            0 => self.omega_cmd.as_slice(),
            1 => self.u.as_slice(),
            2 => self.fa_hat.as_slice(),
            3 => self.fs_hat.as_slice(),
            4 => self.x_hat.as_slice(),
            5 => self.delta.as_slice(),
            6 => core::slice::from_ref(&self.rho_bar),
            7 => self.att_cmd.as_slice(),
            8 => self.x_ref.as_slice(),
            _ => return None,
        })
    }

    /// Every output, part by part (the field order) — the one order every flattening of the
    /// outputs uses: the snapshot, the FMU's output blocks, the recorded samples.
    pub fn parts(&self) -> [&[f64]; Self::PARTS] {
        [
            self.omega_cmd.as_slice(),
            self.u.as_slice(),
            self.fa_hat.as_slice(),
            self.fs_hat.as_slice(),
            self.x_hat.as_slice(),
            self.delta.as_slice(),
            core::slice::from_ref(&self.rho_bar),
            self.att_cmd.as_slice(),
            self.x_ref.as_slice(),
        ]
    }

    /// [`ControllerOutputs::parts`], writable.
    pub fn parts_mut(&mut self) -> [&mut [f64]; Self::PARTS] {
        [
            self.omega_cmd.as_mut_slice(),
            self.u.as_mut_slice(),
            self.fa_hat.as_mut_slice(),
            self.fs_hat.as_mut_slice(),
            self.x_hat.as_mut_slice(),
            self.delta.as_mut_slice(),
            core::slice::from_mut(&mut self.rho_bar),
            self.att_cmd.as_mut_slice(),
            self.x_ref.as_mut_slice(),
        ]
    }

    /// Every output is finite.
    pub fn is_finite(&self) -> bool {
        self.parts()
            .iter()
            .all(|part| part.iter().all(|v| v.is_finite()))
    }

    /// What the controller shows before its first step: hover on every rotor, zeros elsewhere
    /// (SPEC §9).
    pub fn before_first_step(params: &PlantParams) -> Self {
        Self {
            omega_cmd: PerRotor::repeat(params.hover_speed()),
            u: Vector4::zeros(),
            fa_hat: Vector4::zeros(),
            fs_hat: Vector4::zeros(),
            x_hat: InnerState::zeros(),
            delta: Vector4::zeros(),
            rho_bar: 0.0,
            att_cmd: Vector2::zeros(),
            x_ref: InnerState::zeros(),
        }
    }
}

/// Inputs at one communication point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerInputs {
    /// Measurements in the plant's order x y z φ θ ψ ẋ ẏ ż p q r.
    pub y: SVector<f64, 12>,
    /// Reference [x, y, z, ψ] (ignored with the built-in reference).
    pub reference: Vector4<f64>,
}

/// Why a controller could not be built or stepped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControllerError {
    #[cfg(feature = "std")]
    #[error(transparent)]
    Gains(#[from] GainsError),
    #[error(transparent)]
    Tunable(#[from] TunableError),
    #[error(transparent)]
    Plant(#[from] octorotor::ParamError),
    #[error("communication step {0} s is not finite and > 0")]
    Step(f64),
    #[error(
        "communication step {0} s is longer than {max} s: it would need more than {n} RK4 substeps of at most 1 ms",
        max = rk4::MAX_STEP,
        n = rk4::MAX_SUBSTEPS
    )]
    StepTooLong(f64),
    #[error("input `{name}` = {value} is not finite")]
    Input { name: InputName, value: f64 },
    #[error("the controller state or outputs became non-finite at t = {0} s")]
    NonFinite(f64),
}

/// An input's FMU name: `y[5]`, `ref[2]` (1-based). Not a `String`, so that a refused step
/// allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InputName {
    /// `y` (measurements) or `ref` (reference).
    pub signal: &'static str,
    pub index: usize,
}

impl core::fmt::Display for InputName {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{}[{}]", self.signal, self.index)
    }
}

/// Everything that configures a controller.
#[cfg(feature = "std")]
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerConfig {
    pub kind: ControllerKind,
    /// Plant parameters the controller needs (allocation, hover, clamping).
    pub params: PlantParams,
    pub gains: Gains,
    pub tunables: Tunables,
    /// Accept gains made for other plant parameters.
    pub allow_gains_mismatch: bool,
}

/// Values held over one step.
#[derive(Debug, Clone, Copy)]
struct Held {
    y: SVector<f64, 12>,
    reference: Vector4<f64>,
    att_cmd: Vector2<f64>,
    observer: ObserverInputs,
    /// u_l = u_ff − F (x̂_p − x_r), the integrand's input term of (32).
    u_linear: Vector4<f64>,
    /// FTC-I's ν per channel.
    ftc1_nu: Vector4<f64>,
}

/// The controller made from a gains file: the core, the configuration it was made from and
/// the warnings for the host's log.
#[cfg(feature = "std")]
#[derive(Debug, Clone, PartialEq)]
pub struct Controller {
    config: ControllerConfig,
    core: ControllerCore,
    warnings: Vec<String>,
}

/// The sampled controller: the law of one controller code, its gains in fixed-size form and its
/// state. Allocates nothing (the `no_std` build's controller).
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerCore {
    kind: ControllerKind,
    /// Plant parameters the controller needs (allocation, hover, clamping).
    params: PlantParams,
    tunables: Tunables,
    model: InnerModel,
    map: RotorMap,
    observer: Option<Observer>,
    /// F for the proposed law and nominal; K∞ for FTC-II.
    feedback: SMatrix<f64, 4, 8>,
    feedback_norm: f64,
    ftc1: Ftc1Gains,
    state: ControllerState,
    /// x̂_p(0), where (32) starts from (SPEC §6).
    x_hat_initial: InnerState,
    initialised: bool,
    time: f64,
    outputs: ControllerOutputs,
}

#[cfg(feature = "std")]
const SNAPSHOT_TAG: [u8; 4] = *b"OCTC";
#[cfg(feature = "std")]
const SNAPSHOT_VERSION: u32 = 1;

#[cfg(feature = "std")]
impl Controller {
    pub fn new(config: ControllerConfig) -> Result<Self, ControllerError> {
        config.params.validate()?;
        config.tunables.validate()?;
        config.gains.validate()?;
        config
            .gains
            .check_plant(&config.params, config.allow_gains_mismatch)?;
        let t = &config.tunables;
        let core = ControllerCore::new(config.kind, config.params, *t, &config.gains.fixed()?)?;
        let design = core.observer().map(Observer::design);
        let mut warnings = Vec::new();
        if config.params.design_hash() != config.gains.plant_hash {
            warnings.push(format!(
                "uncertified: gains file made for plant {}, used with plant {} (allow_gains_mismatch)",
                config.gains.plant_hash,
                config.params.design_hash()
            ));
        }
        if let Some(d) = design {
            let file_a_f = config.gains.observer(d).a_f;
            if t.a_f != file_a_f {
                warnings.push(format!(
                    "uncertified: a_f = {} overrides the gains file's a_f = {file_a_f}",
                    t.a_f
                ));
            }
            if t.gamma_scale != 1.0 {
                warnings.push(format!("uncertified: Γ scaled by {}", t.gamma_scale));
            }
            if t.sigma_scale != 1.0 {
                warnings.push(format!("uncertified: Σ scaled by {}", t.sigma_scale));
            }
        }
        Ok(Self {
            config,
            core,
            warnings,
        })
    }

    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// The law and its state.
    pub fn core(&self) -> &ControllerCore {
        &self.core
    }

    pub fn kind(&self) -> ControllerKind {
        self.config.kind
    }

    /// Messages for the host's log (certification overrides).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    pub fn outputs(&self) -> &ControllerOutputs {
        self.core.outputs()
    }

    pub fn time(&self) -> f64 {
        self.core.time()
    }

    pub fn observer(&self) -> Option<&Observer> {
        self.core.observer()
    }

    /// One communication step (SPEC §9 order). On error the controller is unchanged.
    pub fn step(
        &mut self,
        t: f64,
        h: f64,
        inputs: &ControllerInputs,
    ) -> Result<&ControllerOutputs, ControllerError> {
        self.core.step(t, h, inputs)
    }
}

impl ControllerCore {
    /// The controller `kind` for the airframe `params` on `gains`, which the caller has checked
    /// were made for this airframe ([`Gains::check_plant`](crate::Gains::check_plant), or the
    /// blob's airframe digest in `ftc-fc`). Refuses invalid parameters or tunables by name.
    pub fn new(
        kind: ControllerKind,
        params: PlantParams,
        tunables: Tunables,
        gains: &FixedGains,
    ) -> Result<Self, ControllerError> {
        params.validate()?;
        tunables.validate()?;
        let model = InnerModel::new(&params);
        let t = &tunables;
        let design = match kind {
            ControllerKind::Proposed | ControllerKind::Ftc2 => Some(ObserverDesign::Partitioned),
            ControllerKind::ProposedAugmented => Some(ObserverDesign::Augmented),
            ControllerKind::Ftc1 | ControllerKind::Nominal => None,
        };
        let observer = design.map(|d| {
            Observer::from_fixed(
                d,
                model,
                gains.observer(d),
                t.a_f,
                t.gamma_scale,
                t.sigma_scale,
            )
        });
        let (feedback, feedback_norm) = match kind {
            ControllerKind::Ftc2 => (gains.k_inf, gains.k_inf_norm),
            _ => (gains.f, gains.f_norm),
        };
        // `validate` built this map already; not `RotorMap::new`, so no panic path is linked.
        let map = RotorMap::try_new(&params).ok_or(octorotor::ParamError::RotorMap {
            b: params.b,
            d: params.d,
            l: params.l,
        })?;
        Ok(Self {
            kind,
            params,
            tunables,
            model,
            map,
            observer,
            feedback,
            feedback_norm,
            ftc1: gains.ftc1,
            state: ControllerState::zeros(),
            x_hat_initial: InnerState::zeros(),
            initialised: false,
            time: 0.0,
            outputs: ControllerOutputs::before_first_step(&params),
        })
    }

    pub fn kind(&self) -> ControllerKind {
        self.kind
    }

    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    pub fn tunables(&self) -> &Tunables {
        &self.tunables
    }

    pub fn outputs(&self) -> &ControllerOutputs {
        &self.outputs
    }

    /// The time the state has been integrated to (0 before the first step).
    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn observer(&self) -> Option<&Observer> {
        self.observer.as_ref()
    }

    /// One communication step (SPEC §9 order). On error the controller is unchanged.
    pub fn step(
        &mut self,
        t: f64,
        h: f64,
        inputs: &ControllerInputs,
    ) -> Result<&ControllerOutputs, ControllerError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ControllerError::Step(h));
        }
        let substeps = rk4::substeps(h, DT_MAX).ok_or(ControllerError::StepTooLong(h))?;
        for (i, v) in inputs.y.iter().enumerate() {
            if !v.is_finite() {
                return Err(ControllerError::Input {
                    name: InputName {
                        signal: "y",
                        index: i + 1,
                    },
                    value: *v,
                });
            }
        }
        let reference = if self.tunables.use_builtin_reference {
            paper_reference(t)
        } else {
            for (i, v) in inputs.reference.iter().enumerate() {
                if !v.is_finite() {
                    return Err(ControllerError::Input {
                        name: InputName {
                            signal: "ref",
                            index: i + 1,
                        },
                        value: *v,
                    });
                }
            }
            inputs.reference
        };
        let mut next = self.clone_state();
        if !next.initialised {
            next.initialise(&inputs.y, &reference);
        }
        let (outputs, held) = next.control(&inputs.y, &reference);
        next.integrate(t, h, substeps, &held);
        // The outputs too: finite states can still overflow u (docs/reliability.md, F4).
        if !(next.state.iter().all(|v| v.is_finite()) && outputs.is_finite()) {
            return Err(ControllerError::NonFinite(t + h));
        }
        let Dynamic {
            state,
            x_hat_initial,
            initialised,
            ..
        } = next;
        self.state = state;
        self.x_hat_initial = x_hat_initial;
        self.initialised = initialised;
        self.outputs = outputs;
        self.time = t + h;
        Ok(&self.outputs)
    }

    /// The dynamic part, so that a failed step leaves `self` untouched.
    fn clone_state(&self) -> Dynamic<'_> {
        Dynamic {
            state: self.state,
            x_hat_initial: self.x_hat_initial,
            initialised: self.initialised,
            outputs: self.outputs,
            ctx: self,
        }
    }
}

#[cfg(feature = "std")]
impl Controller {
    /// Saves the configuration and the dynamic state (pointer-free, versioned).
    pub fn save(&self) -> Vec<u8> {
        let mut w = Writer::new(SNAPSHOT_TAG, SNAPSHOT_VERSION);
        let gains = self.config.gains.to_toml_string();
        w.u64(gains.len() as u64);
        for byte in gains.as_bytes() {
            w.u32(u32::from(*byte));
        }
        self.config.params.save(&mut w);
        w.u32(self.config.kind.code() as u32);
        w.bool(self.config.allow_gains_mismatch);
        let t = &self.config.tunables;
        w.f64s(&[
            t.gamma_scale,
            t.sigma_scale,
            t.a_f,
            t.eta_s,
            t.rho_p,
            t.k_rho,
            t.rho_bar_max,
            t.kp,
            t.kd,
            t.ki,
            t.attitude_limit,
            t.uc_tau,
            t.filter.omega,
            t.filter.zeta,
        ]);
        w.bool(t.smc_enabled);
        w.bool(t.use_builtin_reference);
        let core = &self.core;
        w.f64s(core.state.as_slice());
        w.f64s(core.x_hat_initial.as_slice());
        w.bool(core.initialised);
        w.f64(core.time);
        for part in core.outputs.parts() {
            w.f64s(part);
        }
        w.finish()
    }

    /// Restores a controller saved by [`Controller::save`].
    pub fn restore(bytes: &[u8]) -> Result<Self, SnapshotError> {
        let mut r = Reader::new(bytes, SNAPSHOT_TAG, SNAPSHOT_VERSION)?;
        let len = r.u64()? as usize;
        if len > bytes.len() {
            return Err(SnapshotError::Invalid(
                "gains text longer than the snapshot",
            ));
        }
        let mut text = Vec::with_capacity(len);
        for _ in 0..len {
            let byte = u8::try_from(r.u32()?).map_err(|_| SnapshotError::Invalid("gains byte"))?;
            text.push(byte);
        }
        let text = String::from_utf8(text).map_err(|_| SnapshotError::Invalid("gains text"))?;
        let gains =
            Gains::from_toml_str(&text).map_err(|_| SnapshotError::Invalid("gains section"))?;
        // `save` writes the canonical text; any other text that parses (an edited, re-signed
        // FMUstate) would be accepted and then read back with other bytes
        // (docs/reliability.md, F11).
        if gains.to_toml_string() != text {
            return Err(SnapshotError::Invalid(
                "gains text is not in the canonical form the controller writes",
            ));
        }
        let params = PlantParams::restore(&mut r)?;
        let kind = ControllerKind::from_code(r.u32()? as i32)
            .ok_or(SnapshotError::Invalid("unknown controller code"))?;
        let allow_gains_mismatch = r.bool()?;
        let mut t = [0.0; 14];
        r.f64s(&mut t)?;
        let tunables = Tunables {
            gamma_scale: t[0],
            sigma_scale: t[1],
            a_f: t[2],
            eta_s: t[3],
            rho_p: t[4],
            k_rho: t[5],
            rho_bar_max: t[6],
            kp: t[7],
            kd: t[8],
            ki: t[9],
            attitude_limit: t[10],
            uc_tau: t[11],
            filter: crate::command_filter::CommandFilter {
                omega: t[12],
                zeta: t[13],
            },
            smc_enabled: r.bool()?,
            use_builtin_reference: r.bool()?,
        };
        let mut c = Controller::new(ControllerConfig {
            kind,
            params,
            gains,
            tunables,
            allow_gains_mismatch,
        })
        .map_err(|_| SnapshotError::Invalid("configuration fails validation"))?;
        let core = &mut c.core;
        r.f64s(core.state.as_mut_slice())?;
        r.f64s(core.x_hat_initial.as_mut_slice())?;
        core.initialised = r.bool()?;
        core.time = r.f64()?;
        for part in core.outputs.parts_mut() {
            r.f64s(part)?;
        }
        r.finish()?;
        // What `step` can produce, and nothing else: a re-signed FMUstate could otherwise set a
        // NaN state or command a negative rotor speed (docs/reliability.md, F8).
        let finite = |xs: &[f64]| xs.iter().all(|v| v.is_finite());
        let core = &c.core;
        if !(finite(core.state.as_slice())
            && finite(core.x_hat_initial.as_slice())
            && core.time.is_finite())
        {
            return Err(SnapshotError::Invalid(
                "non-finite controller state or time",
            ));
        }
        if !core.outputs.is_finite() {
            return Err(SnapshotError::Invalid("non-finite controller output"));
        }
        let omega_max = c.config.params.omega_max;
        if !core
            .outputs
            .omega_cmd
            .iter()
            .all(|w| (0.0..=omega_max).contains(w))
        {
            return Err(SnapshotError::Invalid(
                "a rotor command outside [0, Omega_max]",
            ));
        }
        Ok(c)
    }
}

/// Largest singular value (‖F‖ of (34)).
#[cfg(feature = "std")]
pub(crate) fn spectral_norm(m: &SMatrix<f64, 4, 8>) -> f64 {
    (m * m.transpose())
        .symmetric_eigenvalues()
        .iter()
        .fold(0.0f64, |a, &b| a.max(b))
        .sqrt()
}

/// The dynamic values of a step in progress, with read access to the configuration.
struct Dynamic<'a> {
    state: ControllerState,
    x_hat_initial: InnerState,
    initialised: bool,
    /// The outputs of the previous step (FTC-I reads the rotor speeds being applied).
    outputs: ControllerOutputs,
    ctx: &'a ControllerCore,
}

impl<'a> Dynamic<'a> {
    fn tunables(&self) -> &'a Tunables {
        &self.ctx.tunables
    }

    fn observer_inputs(
        &self,
        y: &SVector<f64, 12>,
        u_p: Vector4<f64>,
        omega_d: f64,
    ) -> ObserverInputs {
        let y_rate = Vector4::new(y[8], y[9], y[10], y[11]);
        ObserverInputs {
            y_pos: Vector4::new(y[2], y[3], y[4], y[5]),
            y_rate,
            u_p,
            zeta: InnerModel::zeta(&y_rate, omega_d),
        }
    }

    /// First step: filters at their inputs' first values with zero rates, observer from y.
    fn initialise(&mut self, y: &SVector<f64, 12>, reference: &Vector4<f64>) {
        let s = &mut self.state;
        s.fill(0.0);
        let set = |s: &mut ControllerState, filter: usize, value: f64| {
            s[layout::FILTERS + 2 * filter] = value;
            s[layout::FILTERS + 2 * filter + 1] = 0.0;
        };
        set(s, FILTER_X, reference[0]);
        set(s, FILTER_Y, reference[1]);
        set(s, FILTER_Z, reference[2]);
        set(s, FILTER_PSI, reference[3]);
        if let Some(observer) = &self.ctx.observer {
            let inputs = self.observer_inputs(y, Vector4::zeros(), 0.0);
            let obs = observer.initialise(&inputs);
            self.state
                .fixed_rows_mut::<{ crate::observer::STATES }>(layout::OBSERVER)
                .copy_from(&obs);
            self.x_hat_initial = observer.estimate(&obs).x_p;
        }
        for i in 0..4 {
            self.state[layout::FTC1_GAMMA + i] = 1.0;
        }
        // The attitude filters start at the outer loop's first command.
        let att = self.attitude_command(y);
        set(&mut self.state, FILTER_PHI, att[0]);
        set(&mut self.state, FILTER_THETA, att[1]);
        self.initialised = true;
    }

    fn filter(s: &ControllerState, filter: usize) -> (f64, f64) {
        (
            s[layout::FILTERS + 2 * filter],
            s[layout::FILTERS + 2 * filter + 1],
        )
    }

    /// x_r = [z, φ, θ, ψ, ż, φ̇, θ̇, ψ̇] of the filters.
    fn inner_reference(s: &ControllerState) -> InnerState {
        let mut x_r = InnerState::zeros();
        for (i, filter) in [FILTER_Z, FILTER_PHI, FILTER_THETA, FILTER_PSI]
            .into_iter()
            .enumerate()
        {
            let (value, rate) = Self::filter(s, filter);
            x_r[i] = value;
            x_r[i + 4] = rate;
        }
        x_r
    }

    fn observer_state(s: &ControllerState) -> ObserverState {
        s.fixed_rows::<{ crate::observer::STATES }>(layout::OBSERVER)
            .into_owned()
    }

    /// The yaw the outer loop rotates by: the estimate where there is an observer, else measured.
    fn yaw(&self, y: &SVector<f64, 12>) -> f64 {
        match &self.ctx.observer {
            Some(observer) => observer.estimate(&Self::observer_state(&self.state)).x_p[3],
            None => y[5],
        }
    }

    /// Outer-loop PID on x, y → [φ_r, θ_r] (SPEC §6), clamped.
    fn attitude_command(&self, y: &SVector<f64, 12>) -> Vector2<f64> {
        let t = self.tunables();
        let s = &self.state;
        let (x_f, vx_f) = Self::filter(s, FILTER_X);
        let (y_f, vy_f) = Self::filter(s, FILTER_Y);
        let a_x = t.kp * (x_f - y[0]) + t.kd * (vx_f - y[6]) + t.ki * s[layout::PID];
        let a_y = t.kp * (y_f - y[1]) + t.kd * (vy_f - y[7]) + t.ki * s[layout::PID + 1];
        let (spsi, cpsi) = self.yaw(y).sin_cos();
        let g = self.ctx.params.g;
        let limit = t.attitude_limit;
        let theta = clamp((a_x * cpsi + a_y * spsi) / g, -limit, limit);
        let phi = clamp((a_x * spsi - a_y * cpsi) / g, -limit, limit);
        Vector2::new(phi, theta)
    }

    /// δ = G_p (x̂_p − x̂_p(0)) − ∫… of (32).
    fn sliding_variable(&self, s: &ControllerState, x_hat: &InnerState) -> Vector4<f64> {
        let dv = x_hat.fixed_rows::<4>(4) - self.x_hat_initial.fixed_rows::<4>(4);
        self.ctx.model.b_tau_inverse(&dv) - s.fixed_rows::<4>(layout::SLIDING_INTEGRAL)
    }

    /// Computes u at t_k and the values held over the step.
    fn control(&self, y: &SVector<f64, 12>, reference: &Vector4<f64>) -> (ControllerOutputs, Held) {
        let ctx = self.ctx;
        let t = self.tunables();
        let s = &self.state;
        let model = &ctx.model;
        let att_cmd = self.attitude_command(y);
        let x_r = Self::inner_reference(s);
        let filter_inputs = [reference[2], att_cmd[0], att_cmd[1], reference[3]];
        let accel_r = Vector4::from_fn(|i, _| {
            let filter = [FILTER_Z, FILTER_PHI, FILTER_THETA, FILTER_PSI][i];
            let (value, rate) = Self::filter(s, filter);
            t.filter.acceleration(value, rate, filter_inputs[i])
        });
        // u_ff = B_τ⁻¹ r̈ (SPEC §3, correction 5).
        let u_ff = model.b_tau_inverse(&accel_r);
        let y_in = InnerState::from_fn(|i, _| if i < 4 { y[2 + i] } else { y[4 + i] });
        let mut out = ControllerOutputs::before_first_step(&ctx.params);
        out.att_cmd = att_cmd;
        out.x_ref = x_r;
        out.x_hat = y_in;
        let mut u_linear = Vector4::zeros();
        let mut ftc1_nu = Vector4::zeros();
        // Every code with an observer has one (`ControllerCore::new`): `(_, None)` is never
        // taken, and stands where an `expect` would link a panic path into the firmware.
        let u_p = match (ctx.kind, &ctx.observer) {
            (ControllerKind::Ftc1, _) => {
                let (u, nu, sliding) = self.ftc1_law(y, &x_r, &accel_r);
                ftc1_nu = nu;
                out.delta = sliding;
                u
            }
            (ControllerKind::Nominal, _) | (_, None) => u_ff - ctx.feedback * (y_in - x_r),
            (
                ControllerKind::Proposed | ControllerKind::ProposedAugmented | ControllerKind::Ftc2,
                Some(observer),
            ) => {
                let estimate = observer.estimate(&Self::observer_state(s));
                out.x_hat = estimate.x_p;
                out.fa_hat = estimate.fa;
                out.fs_hat = estimate.fs;
                let error = estimate.x_p - x_r;
                u_linear = u_ff - ctx.feedback * error;
                let compensation = if t.uc_tau > 0.0 {
                    s.fixed_rows::<4>(layout::COMPENSATION).into_owned()
                } else {
                    -estimate.fa // u_c = −f̂_a (SPEC §3, correction 2)
                };
                if ctx.kind == ControllerKind::Ftc2 {
                    u_linear + compensation
                } else {
                    let delta = self.sliding_variable(s, &estimate.x_p);
                    let rho_bar = s[layout::RHO_BAR];
                    out.delta = delta;
                    out.rho_bar = rho_bar;
                    let sliding = if t.smc_enabled {
                        // (34) with the tracking error, and the boundary layer (43).
                        let rho = ctx.feedback_norm * error.norm() * rho_bar + t.eta_s;
                        -delta * (rho / (delta.norm() + t.rho_p))
                    } else {
                        Vector4::zeros()
                    };
                    u_linear + compensation + sliding
                }
            }
        };
        let wrench = geometry::wrench_from_inner_input(&u_p, &ctx.params);
        let omega_cmd = ctx.map.allocate(&wrench);
        out.omega_cmd = omega_cmd;
        out.u = u_p;
        let held = Held {
            y: *y,
            reference: *reference,
            att_cmd,
            observer: self.observer_inputs(y, u_p, ctx.map.residual_speed(&omega_cmd)),
            u_linear,
            ftc1_nu,
        };
        (out, held)
    }

    /// FTC-I (SPEC §7): per channel s = ė + 2λe + λ²∫e, ν = r̈ − n − 2λė − λ²e − k_c sat(s/Φ),
    /// u = γ̂ ν / b (z: u_z = (γ̂ν + g)/b_z − g). Returns (u, ν, s).
    fn ftc1_law(
        &self,
        y: &SVector<f64, 12>,
        x_r: &InnerState,
        accel_r: &Vector4<f64>,
    ) -> (Vector4<f64>, Vector4<f64>, Vector4<f64>) {
        let ctx = self.ctx;
        let g1 = &ctx.ftc1;
        let s = &self.state;
        let c = &ctx.model.c;
        let (p, q, r) = (y[9], y[10], y[11]);
        // Ω_d of the rotor speeds being applied (the previous command).
        let omega_d = ctx.map.residual_speed(&self.outputs.omega_cmd);
        let n = [
            0.0,
            c.c1 * q * r - c.c2 * q * omega_d,
            c.c4 * p * r - c.c5 * p * omega_d,
            c.c7 * p * q,
        ];
        let mut u = Vector4::zeros();
        let mut nu = Vector4::zeros();
        let mut sliding = Vector4::zeros();
        for i in 0..4 {
            let e = y[2 + i] - x_r[i];
            let de = y[8 + i] - x_r[i + 4];
            let lambda = g1.lambda[i];
            let integral = s[layout::FTC1_INTEGRAL + i];
            let si = de + 2.0 * lambda * e + lambda * lambda * integral;
            let sat = (si / g1.phi[i]).clamp(-1.0, 1.0);
            nu[i] = accel_r[i] - n[i] - 2.0 * lambda * de - lambda * lambda * e - g1.k_c[i] * sat;
            sliding[i] = si;
            let gamma_hat = s[layout::FTC1_GAMMA + i];
            u[i] = if i == 0 {
                let g = ctx.params.g;
                let b_z = (y[3].cos() * y[4].cos()).max(0.1);
                (gamma_hat * nu[i] + g) / b_z - g
            } else {
                gamma_hat * nu[i] / ctx.model.b_tau[i]
            };
        }
        (u, nu, sliding)
    }

    /// ẋ of the whole controller state with the held values.
    fn derivative(&self, s: &ControllerState, held: &Held) -> ControllerState {
        let ctx = self.ctx;
        let t = self.tunables();
        let mut ds = ControllerState::zeros();
        let filter_inputs = [
            held.reference[0],
            held.reference[1],
            held.reference[2],
            held.reference[3],
            held.att_cmd[0],
            held.att_cmd[1],
        ];
        for (i, input) in filter_inputs.into_iter().enumerate() {
            let (value, rate) = Self::filter(s, i);
            ds[layout::FILTERS + 2 * i] = rate;
            ds[layout::FILTERS + 2 * i + 1] = t.filter.acceleration(value, rate, input);
        }
        ds[layout::PID] = Self::filter(s, FILTER_X).0 - held.y[0];
        ds[layout::PID + 1] = Self::filter(s, FILTER_Y).0 - held.y[1];
        let x_r = Self::inner_reference(s);
        // `(_, None)` is never taken: see `control`.
        match (ctx.kind, &ctx.observer) {
            (ControllerKind::Ftc1, _) => {
                let g1 = &ctx.ftc1;
                for i in 0..4 {
                    let e = held.y[2 + i] - x_r[i];
                    let de = held.y[8 + i] - x_r[i + 4];
                    let lambda = g1.lambda[i];
                    ds[layout::FTC1_INTEGRAL + i] = e;
                    let si = de + 2.0 * lambda * e + lambda * lambda * s[layout::FTC1_INTEGRAL + i];
                    let gamma_hat = s[layout::FTC1_GAMMA + i];
                    let rate = if si.abs() > g1.phi[i] {
                        -g1.kappa * si * held.ftc1_nu[i]
                    } else {
                        0.0
                    };
                    // Projection onto [γ_min, γ_max].
                    let blocked = (gamma_hat <= g1.gamma_min && rate < 0.0)
                        || (gamma_hat >= g1.gamma_max && rate > 0.0);
                    ds[layout::FTC1_GAMMA + i] = if blocked { 0.0 } else { rate };
                }
            }
            (ControllerKind::Nominal, _) | (_, None) => {}
            (
                ControllerKind::Proposed | ControllerKind::ProposedAugmented | ControllerKind::Ftc2,
                Some(observer),
            ) => {
                let obs = Self::observer_state(s);
                let dobs = observer.derivative(&obs, &held.observer);
                ds.fixed_rows_mut::<{ crate::observer::STATES }>(layout::OBSERVER)
                    .copy_from(&dobs);
                let estimate = observer.estimate(&obs);
                if t.uc_tau > 0.0 {
                    let uc = s.fixed_rows::<4>(layout::COMPENSATION);
                    ds.fixed_rows_mut::<4>(layout::COMPENSATION)
                        .copy_from(&((-estimate.fa - uc) / t.uc_tau));
                }
                if ctx.kind != ControllerKind::Ftc2 {
                    // Integrand of (32), with f_p and M_p ζ exactly as the observer evaluates them.
                    let phi = observer.nonlinearity(&obs, &held.observer);
                    let integrand = held.u_linear
                        + ctx
                            .model
                            .b_tau_inverse(&(phi + ctx.model.gyroscopic(&held.observer.zeta)));
                    ds.fixed_rows_mut::<4>(layout::SLIDING_INTEGRAL)
                        .copy_from(&integrand);
                    let delta = self.sliding_variable(s, &estimate.x_p);
                    let rho_bar = s[layout::RHO_BAR];
                    // (34) with a dead-zone and a cap (SPEC §6).
                    if t.smc_enabled && delta.norm() > t.epsilon_delta() && rho_bar < t.rho_bar_max
                    {
                        ds[layout::RHO_BAR] = t.k_rho
                            * ctx.feedback_norm
                            * (estimate.x_p - x_r).norm()
                            * delta.norm();
                    }
                }
            }
        }
        ds
    }

    /// RK4 over [t, t + h] in `n = ceil(h / 1 ms)` substeps with the held values.
    fn integrate(&mut self, t: f64, h: f64, n: usize, held: &Held) {
        let dt = h / n as f64;
        for j in 0..n {
            let start = t + j as f64 * dt;
            let next = rk4::step(|_, s| self.derivative(s, held), start, &self.state, dt);
            self.state = next;
            let t = self.tunables();
            let rho_bar = &mut self.state[layout::RHO_BAR];
            *rho_bar = rho_bar.min(t.rho_bar_max);
            let g1 = &self.ctx.ftc1;
            for i in 0..4 {
                let gamma_hat = &mut self.state[layout::FTC1_GAMMA + i];
                *gamma_hat = clamp(*gamma_hat, g1.gamma_min, g1.gamma_max);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(kind: ControllerKind) -> ControllerConfig {
        ControllerConfig {
            kind,
            params: PlantParams::default(),
            gains: Gains::bundled(),
            tunables: Tunables::default(),
            allow_gains_mismatch: false,
        }
    }

    fn hover_inputs() -> ControllerInputs {
        ControllerInputs {
            y: SVector::zeros(),
            reference: Vector4::zeros(),
        }
    }

    #[test]
    fn before_the_first_step_it_outputs_hover_and_zeros() {
        let c = Controller::new(config(ControllerKind::Proposed)).unwrap();
        let hover = PlantParams::default().hover_speed();
        assert!(c.outputs().omega_cmd.iter().all(|&w| w == hover));
        assert_eq!(c.outputs().u, Vector4::zeros());
        assert_eq!(c.outputs().x_ref, InnerState::zeros());
    }

    #[test]
    fn at_rest_on_the_reference_every_controller_commands_hover() {
        let hover = PlantParams::default().hover_speed();
        for kind in ControllerKind::ALL {
            let mut c = Controller::new(config(kind)).unwrap();
            let out = *c.step(0.0, 1e-3, &hover_inputs()).unwrap();
            for w in out.omega_cmd.iter() {
                assert!((w - hover).abs() < 1e-6, "{kind}: {w}");
            }
            assert!(out.u.abs().max() < 1e-9, "{kind}: {}", out.u);
            assert_eq!(out.delta, Vector4::zeros(), "{kind}: δ(0) must be 0");
        }
    }

    #[test]
    fn a_rejected_step_leaves_the_controller_unchanged() {
        let mut c = Controller::new(config(ControllerKind::Proposed)).unwrap();
        c.step(0.0, 1e-3, &hover_inputs()).unwrap();
        let before = c.save();
        let mut bad = hover_inputs();
        bad.y[4] = f64::NAN;
        let err = c.step(1e-3, 1e-3, &bad).unwrap_err();
        assert!(err.to_string().contains("y[5]"), "{err}");
        assert!(c.step(1e-3, 0.0, &hover_inputs()).is_err());
        assert!(c.step(1e-3, -1e-3, &hover_inputs()).is_err());
        for h in [1e3, 1e300, f64::MAX] {
            assert_eq!(
                c.step(1e-3, h, &hover_inputs()).unwrap_err(),
                ControllerError::StepTooLong(h)
            );
        }
        assert_eq!(c.save(), before);
    }

    #[test]
    fn snapshot_restores_a_bit_identical_continuation() {
        for kind in ControllerKind::ALL {
            let mut c = Controller::new(config(kind)).unwrap();
            let mut y = SVector::<f64, 12>::zeros();
            for k in 0..300 {
                let t = k as f64 * 1e-3;
                y[2] = 0.1 * t;
                y[3] = 0.01 * (10.0 * t).sin();
                y[9] = 0.1 * (10.0 * t).cos();
                c.step(
                    t,
                    1e-3,
                    &ControllerInputs {
                        y,
                        reference: Vector4::zeros(),
                    },
                )
                .unwrap();
            }
            let mut copy = Controller::restore(&c.save()).unwrap();
            assert_eq!(copy, c, "{kind}");
            for k in 300..400 {
                let t = k as f64 * 1e-3;
                let inputs = ControllerInputs {
                    y,
                    reference: Vector4::zeros(),
                };
                assert_eq!(
                    c.step(t, 1e-3, &inputs).unwrap(),
                    copy.step(t, 1e-3, &inputs).unwrap()
                );
            }
            let bytes = c.save();
            assert!(Controller::restore(&bytes[..bytes.len() - 3]).is_err());
        }
    }

    #[test]
    fn observer_error_dynamics_are_stable_and_inside_the_rk4_region() {
        // RK4's stability region reaches −2.78 on the real axis and about ±2.83i on the imaginary
        // one; staying within |λ| h < 2.5 keeps a margin on every direction in between.
        for kind in [ControllerKind::Proposed, ControllerKind::ProposedAugmented] {
            let c = Controller::new(config(kind)).unwrap();
            let mut m = c.observer().unwrap().error_dynamics();
            // Schur with an iteration limit: complex_eigenvalues() can fail to return on
            // repeated eigenvalues. Balanced first (a diagonal similarity): the LMI gains mix
            // entries from 1e-4 to 1e5, and the unbalanced iteration did not converge on design A.
            nalgebra::linalg::balancing::balance_parlett_reinsch(&mut m);
            let eigen = nalgebra::Schur::try_new(m, 1e-13, 100_000)
                .expect("Schur decomposition converges")
                .complex_eigenvalues();
            let worst = eigen.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
            let radius = eigen.iter().map(|l| l.norm()).fold(0.0, f64::max);
            assert!(worst < 0.0, "{kind}: max Re λ = {worst}");
            assert!(
                radius * DT_MAX < 2.5,
                "{kind}: |λ|max h = {}",
                radius * DT_MAX
            );
        }
    }

    #[test]
    fn gains_for_another_plant_are_refused_unless_allowed() {
        let mut cfg = config(ControllerKind::Proposed);
        cfg.params.m = 1.8;
        let err = Controller::new(cfg.clone()).unwrap_err().to_string();
        assert!(err.contains("m = 1.8"), "{err}");
        cfg.allow_gains_mismatch = true;
        let c = Controller::new(cfg).unwrap();
        assert!(c.warnings().iter().any(|w| w.starts_with("uncertified")));
    }

    #[test]
    fn overriding_a_certified_tunable_is_flagged_uncertified() {
        let mut cfg = config(ControllerKind::Proposed);
        assert!(Controller::new(cfg.clone()).unwrap().warnings().is_empty());
        cfg.tunables.a_f = 12.0;
        cfg.tunables.gamma_scale = 2.0;
        let c = Controller::new(cfg).unwrap();
        assert!(c.warnings().iter().any(|w| w.contains("a_f")));
        assert!(c.warnings().iter().any(|w| w.contains("Γ")));
    }

    #[test]
    fn ftc1_raises_its_effectiveness_estimate_when_a_channel_underperforms() {
        // z measured persistently below the reference: s < 0 and ν > 0 outside the boundary layer,
        // so γ̂̇ = −κ s ν > 0 (SPEC §7's adaptation law).
        let mut c = Controller::new(config(ControllerKind::Ftc1)).unwrap();
        let mut y = SVector::<f64, 12>::zeros();
        c.step(0.0, 1e-3, &hover_inputs()).unwrap();
        y[2] = -0.5;
        for k in 1..500 {
            c.step(
                k as f64 * 1e-3,
                1e-3,
                &ControllerInputs {
                    y,
                    reference: Vector4::zeros(),
                },
            )
            .unwrap();
        }
        let gamma_z = c.core.state[layout::FTC1_GAMMA];
        assert!(gamma_z > 1.05 && gamma_z <= 10.0, "γ̂_z = {gamma_z}");
        assert_eq!(
            c.core.state[layout::FTC1_GAMMA + 1],
            1.0,
            "φ channel was on its reference"
        );
    }
}
