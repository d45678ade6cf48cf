//! The closed loop of SPEC §9 through both FMUs' C ABI, as a master would run it: the plant's
//! `y` into the controller, a controller step, its `Omega_cmd` into the plant, a plant step,
//! at t_k = k h. Used by the hostile dead-rotor cases, the threads test and the soak.
//!
//! Every step's outputs are folded into a SHA-256 digest of their bit patterns, so two runs
//! can be compared bit for bit without keeping millions of samples.

use crate::abi;
use crate::binaries;
use crate::fmu::Loaded;
use crate::fuzz::Std;
use crate::slave::Slave;
use sha2::{Digest, Sha256};
use sim::Scenario;
use sim::fmu_names::{CONTROLLER_OUTPUTS, PLANT_OUTPUTS, ParameterValue, names};

/// The controller's resources directory (the shipped gains) as a `file:` URI.
pub fn ftc_resource_uri() -> String {
    format!("file://{}/", binaries::ftc_resources().display())
}

/// Value references of `names` in `fmu`.
pub fn vrs(fmu: &Loaded, names: &[String]) -> Vec<u32> {
    names.iter().map(|n| fmu.vr(n)).collect()
}

/// What a step of the loop reports when it does not return fmi2OK.
#[derive(Debug, Clone)]
pub struct Stopped {
    pub side: &'static str,
    pub status: i32,
    pub time: f64,
    /// The last message the failing instance logged (its reason).
    pub reason: String,
}

/// One plant and one controller instance, connected.
pub struct Loop<'a> {
    pub plant: Slave<'a>,
    pub ftc: Slave<'a>,
    pub h: f64,
    pub k: u64,
    plant_out_vrs: Vec<u32>,
    ftc_out_vrs: Vec<u32>,
    plant_y_vrs: Vec<u32>,
    ftc_y_vrs: Vec<u32>,
    ftc_cmd_vrs: Vec<u32>,
    plant_omega_vrs: Vec<u32>,
    /// The plant's outputs in [`PLANT_OUTPUTS`] order, after the last step.
    pub plant_out: Vec<f64>,
    /// The controller's outputs in [`CONTROLLER_OUTPUTS`] order, after the last step.
    pub ftc_out: Vec<f64>,
    y: Vec<f64>,
    cmd: Vec<f64>,
    digest: Sha256,
}

impl<'a> Loop<'a> {
    /// Both instances initialised: the plant with `scenario`'s parameters plus `plant_extra`
    /// (set after them, so they override), the controller with its defaults and
    /// `controller` as its code.
    /// Both driven through the `std` ABI of their binaries.
    pub fn new_in(
        plant: &'a Loaded,
        ftc: &'a Loaded,
        name: &str,
        scenario: Scenario,
        plant_extra: &[(&str, f64)],
        controller: i32,
        std: Std,
    ) -> Result<Self, String> {
        let mut p = Slave::new_in(plant, &format!("{name}-plant"), None, std)?;
        let params = scenario.plant_parameters();
        let reals: Vec<(&str, f64)> = params
            .iter()
            .filter_map(|(n, v)| match v {
                ParameterValue::Real(x) => Some((n.as_str(), *x)),
                ParameterValue::Integer(_) => None,
            })
            .chain(plant_extra.iter().copied())
            .collect();
        let integers: Vec<(&str, i32)> = params
            .iter()
            .filter_map(|(n, v)| match v {
                ParameterValue::Integer(i) => Some((n.as_str(), *i)),
                ParameterValue::Real(_) => None,
            })
            .collect();
        p.initialize(0.0, &reals, &integers)?;
        let uri = ftc_resource_uri();
        let mut c = Slave::new_in(ftc, &format!("{name}-ftc"), Some(&uri), std)?;
        c.initialize(0.0, &[], &[("controller", controller)])?;
        let plant_out_vrs = vrs(plant, &names(&PLANT_OUTPUTS));
        let ftc_out_vrs = vrs(ftc, &names(&CONTROLLER_OUTPUTS));
        let y_names = names(&[("y", 12)]);
        let mut l = Loop {
            plant_y_vrs: vrs(plant, &y_names),
            ftc_y_vrs: vrs(ftc, &y_names),
            ftc_cmd_vrs: vrs(ftc, &names(&[("Omega_cmd", 8)])),
            plant_omega_vrs: vrs(plant, &names(&[("Omega", 8)])),
            plant_out: vec![0.0; plant_out_vrs.len()],
            ftc_out: vec![0.0; ftc_out_vrs.len()],
            plant_out_vrs,
            ftc_out_vrs,
            y: vec![0.0; 12],
            cmd: vec![0.0; 8],
            plant: p,
            ftc: c,
            h: sim::scenario::STEP,
            k: 0,
            digest: Sha256::new(),
        };
        l.read_outputs()?;
        Ok(l)
    }

    fn read_outputs(&mut self) -> Result<(), String> {
        let r = self
            .plant
            .get_reals(&self.plant_out_vrs, &mut self.plant_out);
        if r != abi::OK {
            return Err(format!("plant fmi2GetReal: {}", abi::status_name(r)));
        }
        let r = self.ftc.get_reals(&self.ftc_out_vrs, &mut self.ftc_out);
        if r != abi::OK {
            return Err(format!("controller fmi2GetReal: {}", abi::status_name(r)));
        }
        Ok(())
    }

    /// The master's time t_k = k h.
    pub fn time(&self) -> f64 {
        self.k as f64 * self.h
    }

    /// One communication step of SPEC §9; the outputs at t_k+1 are then in `plant_out` and
    /// `ftc_out` and folded into the digest.
    pub fn step(&mut self) -> Result<(), Stopped> {
        let next = (self.k + 1) as f64 * self.h;
        let stop = |s: &Slave, side, status, time| Stopped {
            side,
            status,
            time,
            // The line the refusal logged, not a warning that may have followed it.
            reason: s
                .messages()
                .iter()
                .rev()
                .find(|e| e.status == status)
                .map(|e| e.message.clone())
                .unwrap_or_default(),
        };
        let t = self.time();
        let r = self.plant.get_reals(&self.plant_y_vrs, &mut self.y);
        if r != abi::OK {
            return Err(stop(&self.plant, "plant", r, t));
        }
        let r = self.ftc.set_reals(&self.ftc_y_vrs, &self.y);
        if r != abi::OK {
            return Err(stop(&self.ftc, "controller", r, t));
        }
        let r = self.ftc.step_to(self.h, next);
        if r != abi::OK {
            return Err(stop(&self.ftc, "controller", r, t));
        }
        let r = self.ftc.get_reals(&self.ftc_cmd_vrs, &mut self.cmd);
        if r != abi::OK {
            return Err(stop(&self.ftc, "controller", r, t));
        }
        let r = self.plant.set_reals(&self.plant_omega_vrs, &self.cmd);
        if r != abi::OK {
            return Err(stop(&self.plant, "plant", r, t));
        }
        let r = self.plant.step_to(self.h, next);
        if r != abi::OK {
            return Err(stop(&self.plant, "plant", r, t));
        }
        self.k += 1;
        self.read_outputs().map_err(|reason| Stopped {
            side: "loop",
            status: abi::ERROR,
            time: next,
            reason,
        })?;
        for x in self.plant_out.iter().chain(&self.ftc_out) {
            self.digest.update(x.to_bits().to_le_bytes());
        }
        Ok(())
    }

    /// The digest of every step's outputs so far.
    pub fn digest(&self) -> [u8; 32] {
        self.digest.clone().finalize().into()
    }

    /// The plant's true state x_true[1..12] after the last step.
    pub fn x_true(&self) -> &[f64] {
        // PLANT_OUTPUTS: y (12), then x_true (12).
        &self.plant_out[12..24]
    }

    /// The controller's Omega_cmd[1..8] after the last step.
    pub fn omega_cmd(&self) -> &[f64] {
        &self.ftc_out[..8]
    }
}
