//! The controller FMU of a system: `lipsys::controller::Controller` (the observer and SPEC §6's
//! law) behind the table of [`crate::layout::ftc_interface`], with the octorotor controller
//! FMU's step rules (SPEC §9): `DoStep(t_k, h)` computes u from the measurements it holds and
//! its states at t_k, outputs it, then integrates over the step; no output depends directly on
//! an input. The gains are `resources/gains.toml`, refused at instantiation when made for
//! another system; Γ and Σ overrides are logged as uncertified. Parameters are validated at
//! ExitInitializationMode (the setpoint must be an equilibrium inside the Lipschitz box).

use std::sync::Arc;

use fmi_core::state::{Reader, Writer};
use fmi_core::{CoSimModel, InstantiationInfo, Interface, Log, ModelError, StepOutcome};
use lipsys::controller::{Controller, ControllerConfig, ControllerError, Outputs, Variant};

use crate::definition::{self, FtcDefinition};
use crate::layout::{FtcGroup as G, decode, ftc_misc};
use crate::values::Values;

pub struct FtcModel {
    def: Arc<FtcDefinition>,
    values: Values,
    controller: Option<Controller>,
    /// The outputs before the first step (u_ff once initialised, zeros before).
    idle: Outputs,
}

impl FtcModel {
    fn vr(&self, group: G, index: usize) -> u32 {
        group as u32 * self.def.stride + index as u32
    }

    fn misc(&self, i: u32) -> u32 {
        self.vr(G::Misc, i as usize)
    }

    fn variant(&self) -> Result<Variant, ModelError> {
        let code = self.values.integer(self.misc(ftc_misc::CONTROLLER))?;
        Variant::from_code(code)
            .ok_or_else(|| ModelError::invalid(format!("controller = {code}: not 0, 1 or 2")))
    }

    fn config(&self) -> Result<ControllerConfig, ModelError> {
        let sys = &self.def.system;
        let setpoint = self.values.reals(self.vr(G::Setpoint, 0), sys.n()).to_vec();
        let mut config = ControllerConfig::new(sys, self.variant()?, setpoint);
        config.gamma_scale = self.real(self.misc(ftc_misc::GAMMA_SCALE));
        config.sigma_scale = self.real(self.misc(ftc_misc::SIGMA_SCALE));
        Ok(config)
    }

    fn real(&self, vr: u32) -> f64 {
        self.values
            .real(vr)
            .expect("the value reference is a stored Real of the table")
    }

    fn build(&self) -> Result<Controller, ModelError> {
        Controller::new(&self.def.system, &self.def.gains, self.config()?).map_err(|e| {
            let hint = match e {
                ControllerError::Setpoint(_) | ControllerError::OutsideBox { .. } => {
                    " (the setpoint is the parameters r.<state>)"
                }
                _ => "",
            };
            ModelError::invalid(format!("{e}{hint}"))
        })
    }

    /// What the outputs are now: the controller's after a step, else u_ff and zero estimates.
    fn outputs(&self) -> &Outputs {
        match &self.controller {
            Some(c) if c.is_started() => c.outputs(),
            _ => &self.idle,
        }
    }

    fn output(&self, vr: u32) -> Option<f64> {
        let o = self.outputs();
        let (group, i) = decode(vr, self.def.stride);
        let block: &[f64] = match group {
            g if g == G::Command as u32 => &o.u,
            g if g == G::ActuatorEstimate as u32 => &o.fa_hat,
            g if g == G::SensorEstimate as u32 => &o.fs_hat,
            g if g == G::StateEstimate as u32 => &o.x_hat,
            g if g == G::FeedForward as u32 => {
                return self.controller.as_ref()?.feed_forward().get(i).copied();
            }
            g if g == G::Misc as u32 && i == ftc_misc::RHO_BAR as usize => {
                return Some(o.rho_bar);
            }
            _ => return None,
        };
        block.get(i).copied()
    }

    fn idle_outputs(def: &FtcDefinition, u: &[f64]) -> Outputs {
        let lay = (def.system.n(), def.system.m());
        Outputs {
            u: u.to_vec(),
            fa_hat: vec![0.0; def.system.actuator_channels.len()],
            fs_hat: vec![0.0; def.system.faulty.names.len()],
            x_hat: vec![0.0; lay.0],
            delta: vec![0.0; lay.1],
            rho_bar: 0.0,
        }
    }
}

impl CoSimModel for FtcModel {
    fn interface(info: &InstantiationInfo) -> Result<&'static Interface, ModelError> {
        Ok(definition::ftc(info)?.interface)
    }

    fn new(info: &InstantiationInfo, interface: &'static Interface) -> Result<Self, ModelError> {
        let def = definition::ftc(info)?;
        if !core::ptr::eq(def.interface, interface) {
            return Err(ModelError::invalid(
                "resources/ changed while the FMU was being instantiated",
            ));
        }
        Ok(FtcModel {
            idle: Self::idle_outputs(&def, &vec![0.0; def.system.m()]),
            values: Values::new(interface),
            controller: None,
            def,
        })
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        if let Some(x) = self.output(vr) {
            return Ok(x);
        }
        if let Some(x) = self.values.real(vr) {
            return Ok(x);
        }
        if self.controller.is_none() {
            // Initialization mode: u_ff of the setpoint as set.
            let (group, i) = decode(vr, self.def.stride);
            if group == G::FeedForward as u32 {
                return Ok(self.build()?.feed_forward()[i]);
            }
        }
        Err(ModelError::unknown_vr(vr))
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        self.values.put_real(vr, value)
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        self.values.integer(vr)
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        self.values.put_integer(vr, value)
    }

    fn validate_integer(&self, vr: u32, value: i32) -> Result<(), ModelError> {
        if vr == self.misc(ftc_misc::CONTROLLER) && Variant::from_code(value).is_none() {
            return Err(ModelError::invalid(format!(
                "controller = {value}: not 0 (proposed), 1 (proposed-nosmc) or 2 (linear)"
            )));
        }
        Ok(())
    }

    fn get_string(&self, vr: u32) -> Result<&str, ModelError> {
        if vr == self.misc(ftc_misc::SYSTEM_HASH) {
            Ok(&self.def.system.hash)
        } else if vr == self.misc(ftc_misc::GAINS_HASH) {
            Ok(&self.def.gains_hash)
        } else {
            Err(ModelError::unknown_vr(vr))
        }
    }

    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError> {
        let controller = self.build()?;
        for w in controller.warnings() {
            log.warning(format_args!("{w}"));
        }
        log.info(format_args!(
            "{} controller of the system `{}` ({}) initialised; u_ff = {:?}",
            self.variant()?.name(),
            self.def.system.name,
            self.def.system.hash,
            controller.feed_forward()
        ));
        self.idle = Self::idle_outputs(&self.def, controller.feed_forward());
        self.controller = Some(controller);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &mut Log) -> Result<StepOutcome, ModelError> {
        let p = self.def.system.sensor_names().len();
        let y_vr = self.vr(G::Sensor, 0);
        let controller = self
            .controller
            .as_mut()
            .ok_or_else(|| ModelError::failed("the controller is not initialised"))?;
        let y = self.values.reals(y_vr, p);
        match controller.step(t, h, y) {
            Ok(_) => Ok(StepOutcome::Complete),
            // The step would diverge; the controller is unchanged (Controller::step).
            Err(e @ ControllerError::NonFinite(_)) => Err(ModelError::discard(e.to_string())),
            Err(e) => Err(ModelError::invalid(e.to_string())),
        }
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        self.values.save(&mut w);
        match &self.controller {
            Some(c) => {
                let s = c.snapshot();
                let o = &s.outputs;
                w.bool(true).f64(s.time).bool(s.initialised);
                for block in [
                    &s.state,
                    &s.x_hat_initial,
                    &o.u,
                    &o.fa_hat,
                    &o.fs_hat,
                    &o.x_hat,
                    &o.delta,
                ] {
                    w.f64s(block);
                }
                w.f64(o.rho_bar);
            }
            None => {
                w.bool(false);
            }
        }
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let bad = |e: String| ModelError::invalid(format!("controller FMU state: {e}"));
        let mut r = Reader::new(bytes);
        let values = self.values.restore(&mut r).map_err(bad)?;
        let mut restored = FtcModel {
            def: self.def.clone(),
            values,
            controller: None,
            idle: self.idle.clone(),
        };
        if r.bool().map_err(bad)? {
            // The controller is rebuilt from the stored parameters (docs/reliability.md, F8),
            // then given the stored past.
            let mut c = restored.build().map_err(|e| bad(e.message.into()))?;
            let mut s = c.snapshot();
            s.time = r.f64().map_err(bad)?;
            s.initialised = r.bool().map_err(bad)?;
            let o = &mut s.outputs;
            for block in [
                &mut s.state,
                &mut s.x_hat_initial,
                &mut o.u,
                &mut o.fa_hat,
                &mut o.fs_hat,
                &mut o.x_hat,
                &mut o.delta,
            ] {
                for v in block.iter_mut() {
                    *v = r.f64().map_err(bad)?;
                }
            }
            o.rho_bar = r.f64().map_err(bad)?;
            c.restore(&s).map_err(|e| bad(e.to_string()))?;
            restored.idle = Self::idle_outputs(&self.def, c.feed_forward());
            restored.controller = Some(c);
        }
        r.finish().map_err(bad)?;
        *self = restored;
        Ok(())
    }
}
