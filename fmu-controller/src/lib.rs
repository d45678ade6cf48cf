//! # Controller FMU `octorotor_ftc`
//!
//! The controllers of the `ftc` crate (`ftc::Controller`: the proposed FTC with observer design
//! B or A, FTC-I, FTC-II, nominal) as an FMI 2.0 and FMI 3.0 Co-Simulation FMU (one binary
//! exports both): measurements (and, optionally, a reference) in, rotor speed commands and
//! every signal the metrics need out. This crate is a step function on the interface
//! `fmu_interface::controller` describes (its table, re-exported as [`table`]); the mathematics
//! is `ftc`'s.
//!
//! - **SPEC §9 semantics**: before its first `fmi2DoStep` the FMU outputs the hover speed
//!   √(m g / (8 b)) on every rotor and zeros elsewhere. `fmi2DoStep(t_k, h)` computes u from
//!   the y it holds (set before the step) and its own states at t_k, sets its outputs to that
//!   u, then integrates its states over the step. The outputs change only inside the step, so
//!   none depends directly on an input (`dependencies=""`): the one-step-delay pattern, which
//!   keeps a master from seeing an algebraic loop between this FMU and the plant.
//! - **Time base**: the master's communication point t_k is the step's start time
//!   (`Controller::step(t_k, h, …)`), as in the native loop.
//! - **Gains**: `gains_file` (a path or `file:` URI); empty = `resources/gains.toml` of the FMU,
//!   found from `fmuResourceLocation`; when that cannot be read, the same file compiled into the
//!   binary (`ftc::Gains::bundled()`), logged. A file made for other plant parameters is refused
//!   unless `allow_gains_mismatch`; certification overrides are logged as "uncertified".
//! - **Parameters** are fixed and validated at `fmi2ExitInitializationMode`; a bad value is
//!   `fmi2Error` with a message naming the variable, and the instance stays in initialization
//!   mode.
//! - No heap allocation in `fmi2DoStep`, `fmi2GetReal` or `fmi2SetReal` (a test counts).

mod parsed_gains;

use std::path::PathBuf;

use fmi_core::state::{Reader, Writer};
use fmi_core::store::Store;
use fmi_core::{CoSimModel, InstantiationInfo, Interface, Log, ModelError, StepOutcome};
use fmu_interface::controller::{
    ENVELOPE_FIELDS, GainsOrigin, envelope_field, output, output_block,
};
use ftc::gains::{Fallback, GainsSource};
use ftc::{
    Controller, ControllerConfig, ControllerError, ControllerInputs, ControllerKind,
    ControllerOutputs, Gains, Tunables,
};
use nalgebra::{SVector, Vector4};
use octorotor::PlantParams;

/// The FMU's variable table and value references (`fmu_interface::controller`).
pub use fmu_interface::controller as table;
pub use table::vr;

/// Name of the gains file inside the FMU's `resources/`.
pub const RESOURCE_GAINS: &str = ftc::gains::RESOURCE_NAME;

/// The controller FMU instance's model.
pub struct ControllerFmu {
    /// Every Real, Integer and Boolean parameter and input, as set.
    store: Store<{ table::LEN }>,
    gains_file: String,
    /// The FMU's `resources/` directory, from `fmuResourceLocation`.
    resource_dir: Option<PathBuf>,
    /// The controller, from `fmi2ExitInitializationMode` on.
    controller: Option<Controller>,
    /// Where the controller's gains came from (`gains_source`), with the controller.
    gains_origin: GainsOrigin,
}

/// Where the gains came from, as the log and the errors say it.
struct Source<'a>(&'a GainsSource, &'a str);

impl std::fmt::Display for Source<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            GainsSource::Given(_) => write!(f, "gains_file = \"{}\"", self.1),
            GainsSource::Resources(path) => write!(f, "the bundled gains file {}", path.display()),
            GainsSource::Compiled(_) => f.write_str("the gains compiled into the binary"),
        }
    }
}

impl ControllerFmu {
    fn boolean(&self, vr: u32) -> bool {
        self.store
            .boolean(vr)
            .unwrap_or_else(|| panic!("vr {vr} is a stored Boolean of the table"))
    }

    /// The controller code as set.
    pub fn kind(&self) -> Result<ControllerKind, ModelError> {
        table::read_kind(&self.store)
    }

    /// The plant parameters as set (the controller has no motor model: `tau_motor` = 0).
    pub fn params(&self) -> Result<PlantParams, ModelError> {
        table::read_params(&self.store)
    }

    /// The tunables as set.
    pub fn tunables(&self) -> Tunables {
        table::read_tunables(&self.store)
    }

    /// The gains: `gains_file`, else `resources/gains.toml`, else the compiled-in copy (the one
    /// rule, `ftc::gains::locate`), parsed once per process per text; the source, as messages
    /// name it.
    fn load_gains(&self, log: &mut Log) -> Result<(Gains, GainsSource), ModelError> {
        let (gains, source) = self.locate_gains()?;
        match &source {
            GainsSource::Compiled(Fallback::NoResources) => log.warning(format_args!(
                "no file: fmuResourceLocation was given; using the gains compiled into the \
                 binary (the same file as resources/{RESOURCE_GAINS})"
            )),
            GainsSource::Compiled(Fallback::Unreadable { path, error }) => {
                log.warning(format_args!(
                    "cannot read {}: {error}; using the gains compiled into the binary",
                    path.display()
                ))
            }
            _ => {}
        }
        Ok((gains, source))
    }

    /// The gains `gains_file` and the resources give as set now, and their source; no logging.
    fn locate_gains(&self) -> Result<(Gains, GainsSource), ModelError> {
        let given = match self.gains_file.as_str() {
            "" => None,
            text => Some(fmi_core::uri::path_or_file_uri(text).ok_or_else(|| {
                ModelError::invalid(format!("gains_file = \"{text}\": not a local file: URI"))
            })?),
        };
        let located = ftc::gains::locate(
            given.as_deref(),
            self.resource_dir.as_deref(),
            parsed_gains::parse,
        );
        located.map_err(|failed| {
            let (source, e) = *failed;
            ModelError::invalid(format!("{}: {e}", Source(&source, &self.gains_file)))
        })
    }

    /// Field `i` of the envelope of the gains in use (the controller's; before it is built, the
    /// gains `gains_file` names as set so far).
    fn envelope_field(&self, i: usize) -> Result<f64, ModelError> {
        let envelope = match &self.controller {
            Some(c) => c.config().gains.envelope,
            None => self.locate_gains()?.0.envelope,
        };
        Ok(envelope_field(&envelope, i).expect("i indexes ENVELOPE_FIELDS"))
    }

    fn inputs(&self) -> ControllerInputs {
        ControllerInputs {
            y: SVector::from(self.store.reals::<12>(vr::Y)),
            reference: Vector4::from(self.store.reals::<4>(vr::REF)),
        }
    }
}

impl CoSimModel for ControllerFmu {
    fn interface(_: &InstantiationInfo) -> Result<&'static Interface, ModelError> {
        Ok(Interface::compiled(&table::INFO, &table::VARIABLES)?)
    }

    fn new(info: &InstantiationInfo, _: &'static Interface) -> Result<Self, ModelError> {
        Ok(ControllerFmu {
            store: Store::new(&table::VARIABLES),
            gains_file: String::new(),
            resource_dir: info.resource_dir.clone(),
            controller: None,
            gains_origin: GainsOrigin::Compiled,
        })
    }

    #[inline]
    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        // Outputs first: they are what a master reads every step.
        if let Some(x) = self
            .controller
            .as_ref()
            .and_then(|c| output(c.outputs(), vr))
        {
            return Ok(x);
        }
        if let Some(x) = self.store.real(vr) {
            return Ok(x);
        }
        let envelope_index = vr.wrapping_sub(vr::ENVELOPE) as usize;
        if envelope_index < ENVELOPE_FIELDS.len() {
            return self.envelope_field(envelope_index);
        }
        let value = match &self.controller {
            Some(_) => None,
            // Initialization mode: what the FMU shows before its first step (SPEC §9), from
            // parameters that pass their validation (b = 0 gave a hover speed of +inf with
            // fmi2OK: docs/reliability.md, F5).
            None => {
                let params = self.params()?;
                params
                    .validate()
                    .map_err(|e| ModelError::invalid(e.to_string()))?;
                output(&ControllerOutputs::before_first_step(&params), vr)
            }
        };
        value.ok_or_else(|| ModelError::unknown_vr(vr))
    }

    fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Result<bool, ModelError> {
        let Some(c) = &self.controller else {
            return Ok(false);
        };
        let outputs = c.outputs();
        // Anything but an output (an input, a parameter or the time): the layer reads value by value.
        Ok(fmi_core::blocks::read_blocks(vrs, out, 100, |group| {
            output_block(outputs, group)
        }))
    }

    fn get_real_run(&self, first_vr: u32, out: &mut [f64]) -> Result<bool, ModelError> {
        let Some(c) = &self.controller else {
            return Ok(false);
        };
        let outputs = c.outputs();
        Ok(fmi_core::blocks::read_run(first_vr, out, 100, |group| {
            output_block(outputs, group)
        }))
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        self.store.put_real(vr, value)
    }

    fn set_real_run(&mut self, first_vr: u32, values: &[f64]) -> Result<bool, ModelError> {
        Ok(self.store.set_real_run(first_vr, values))
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        self.store.get_integer(vr)
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        self.store.put_integer(vr, value)
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        self.store.get_boolean(vr)
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError> {
        self.store.put_boolean(vr, value)
    }

    fn get_string(&self, vr: u32) -> Result<&str, ModelError> {
        match vr {
            vr::GAINS_FILE => Ok(&self.gains_file),
            vr::GAINS_SOURCE => Ok(match &self.controller {
                Some(_) => self.gains_origin.name(),
                None => GainsOrigin::of(&self.locate_gains()?.1).name(),
            }),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), ModelError> {
        match vr {
            vr::GAINS_FILE => {
                self.gains_file.clear();
                self.gains_file.push_str(value);
                Ok(())
            }
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }

    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError> {
        let kind = self.kind()?;
        let params = self.params()?;
        params
            .validate()
            .map_err(|e| ModelError::invalid(e.to_string()))?;
        let tunables = self.tunables();
        tunables
            .validate()
            .map_err(|e| ModelError::invalid(e.to_string()))?;
        let (gains, located) = self.load_gains(log)?;
        let source = Source(&located, &self.gains_file).to_string();
        let controller = Controller::new(ControllerConfig {
            kind,
            params,
            gains,
            tunables,
            allow_gains_mismatch: self.boolean(vr::ALLOW_GAINS_MISMATCH),
        })
        .map_err(|e| match e {
            ControllerError::Gains(g) => ModelError::invalid(format!("{source}: {g}")),
            other => ModelError::invalid(other.to_string()),
        })?;
        for warning in controller.warnings() {
            log.warning(format_args!("{warning}"));
        }
        log.info(format_args!(
            "controller {kind} (code {}) initialised with {source}",
            kind.code()
        ));
        self.controller = Some(controller);
        self.gains_origin = GainsOrigin::of(&located);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &mut Log) -> Result<StepOutcome, ModelError> {
        let inputs = self.inputs();
        let controller = self
            .controller
            .as_mut()
            .ok_or_else(|| ModelError::failed("the controller is not initialised"))?;
        // Controller::step leaves the controller unchanged when it fails.
        controller.step(t, h, &inputs).map_err(|e| match e {
            // Nothing was adopted: fmi2Discard at t (docs/reliability.md, F3).
            ControllerError::NonFinite(_) => ModelError::discard(format!(
                "{e}: the measurements drive the controller's observer and integrators beyond what f64 represents"
            )),
            other => ModelError::invalid(other.to_string()),
        })?;
        Ok(StepOutcome::Complete)
    }

    fn outputs_finite(&self) -> Option<bool> {
        // Every Real output is a field of `ControllerOutputs` (the table has no locals).
        Some(self.controller.as_ref()?.outputs().is_finite())
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        self.store.save(&mut w);
        w.str(&self.gains_file);
        match &self.controller {
            Some(c) => w.bool(true).bytes(&c.save()).str(self.gains_origin.name()),
            None => w.bool(false),
        };
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let bad = |e: String| ModelError::invalid(format!("controller FMU state: {e}"));
        let mut r = Reader::new(bytes);
        let store = self.store.restore(&mut r).map_err(bad)?;
        let gains_file = r.str().map_err(bad)?.to_string();
        let (controller, gains_origin) = if r.bool().map_err(bad)? {
            let snapshot = r.bytes().map_err(bad)?;
            let controller = Controller::restore(snapshot).map_err(|e| bad(e.to_string()))?;
            let origin = r.str().map_err(bad)?;
            let origin = GainsOrigin::from_name(origin)
                .ok_or_else(|| bad(format!("unknown gains source `{origin}`")))?;
            (Some(controller), origin)
        } else {
            (None, GainsOrigin::Compiled)
        };
        r.finish().map_err(bad)?;
        // The controller is built from the stored parameters: a re-signed buffer must not pair
        // the ones fmi2GetReal shows with others the controller runs on (docs/reliability.md, F8).
        if let Some(c) = &controller {
            let stored = ControllerFmu {
                store: store.clone(),
                gains_file: String::new(),
                resource_dir: None,
                controller: None,
                gains_origin,
            };
            let config = c.config();
            if config.kind != stored.kind()?
                || config.params != stored.params()?
                || config.tunables != stored.tunables()
                || config.allow_gains_mismatch != stored.boolean(vr::ALLOW_GAINS_MISMATCH)
            {
                return Err(bad(
                    "the controller's configuration differs from the stored parameters".into(),
                ));
            }
        }
        // Everything parsed: assign.
        self.store = store;
        self.gains_file = gains_file;
        self.controller = controller;
        self.gains_origin = gains_origin;
        Ok(())
    }
}

fmi2::export_fmi2!(ControllerFmu);
// The same binary is the FMI 3.0 FMU: all its symbols are fmi3*, none clashes (docs/fmi.md).
fmi3::export_fmi3!(ControllerFmu);

#[cfg(test)]
mod tests;
