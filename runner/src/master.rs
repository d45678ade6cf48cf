//! The co-simulation master: the plant and controller FMUs — FMI 2.0 or FMI 3.0, each loaded
//! through the C ABI by its importer and driven through `fmi_import`'s `CoSimFmu` / `Slave`
//! traits ([`crate::fmus`]), with no per-standard code here — connected as
//! [`sim::fmu_names::CONNECTIONS`] declares, stepped with a fixed communication step in the
//! Gauss–Seidel order of SPEC §9.
//!
//! Step k at t_k = k·h (a product, never a sum, so the grid is the native loop's bit for bit):
//! read the plant's outputs y(t_k); set the controller's inputs from them; `doStep` the
//! controller (u from y(t_k)); read its outputs; set the plant's inputs from them; record the
//! sample (plant outputs before its step, controller outputs after its step: what
//! `sim::simulate` records); `doStep` the plant. Every value-reference and value array is
//! allocated before the first step; the loop itself does not allocate. With FMI 3.0 a read is
//! one `fmi3GetFloat64` of every output array and a write one `fmi3SetFloat64` per connected
//! array; with FMI 2.0 one `fmi2GetReal` of the recorded scalars and one `fmi2SetReal` per
//! connected vector. A run either hands each
//! sample to a sink as it is taken ([`ClosedLoopFmus::run_streaming`]: memory independent of the
//! duration) or keeps them all ([`ClosedLoopFmus::run`], for the tests against the native loop).

use std::ops::Range;
use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use fmi_import::{Causality, Expected, VarType};
use ftc::reference::paper_reference;
use sim::fmu_names::{self, CONNECTIONS, CONTROLLER_OUTPUTS, PLANT_OUTPUTS, Side};
use sim::{Sample, Termination, Trace};

use crate::fmus::{self, CoSimFmu, FmiVersion, LoopFmu, Reader, Slave, Writer};
use crate::spec::RunSpec;

/// What the loop reads from and writes to each FMU, resolved once per FMU pair.
#[derive(Debug, Clone)]
struct Wiring {
    /// The plant's outputs in [`PLANT_OUTPUTS`] order (what a sample records).
    plant_outputs: Reader,
    /// The controller's outputs in [`CONTROLLER_OUTPUTS`] order.
    controller_outputs: Reader,
    /// The controller's inputs, from the plant's outputs.
    to_controller: Writer,
    /// The plant's inputs, from the controller's outputs.
    to_plant: Writer,
}

fn blocks(side: Side) -> &'static [(&'static str, usize)] {
    match side {
        Side::Plant => &PLANT_OUTPUTS,
        Side::Controller => &CONTROLLER_OUTPUTS,
    }
}

/// The interface a master needs from each FMU: every connected input, every recorded output.
fn expected(side: Side) -> (Vec<String>, Vec<String>) {
    let outputs = fmu_names::names(blocks(side));
    let inputs = CONNECTIONS
        .iter()
        .filter(|c| c.to == side)
        .flat_map(|c| c.pairs().into_iter().map(|(_, input)| input))
        .collect();
    (inputs, outputs)
}

/// The connections into `to`: (input base name, length, range of the source's recorded array).
fn inputs_of(to: Side) -> Result<Vec<(&'static str, usize, Range<usize>)>> {
    CONNECTIONS
        .iter()
        .filter(|c| c.to == to)
        .map(|c| {
            let mut offset = 0;
            for &(base, len) in blocks(c.from) {
                if base == c.output {
                    if len != c.len {
                        bail!("connection source `{base}` has {len} values, not {}", c.len);
                    }
                    return Ok((c.input, c.len, offset..offset + len));
                }
                offset += len;
            }
            Err(anyhow!("connection source `{}` is not recorded", c.output))
        })
        .collect()
}

impl Wiring {
    fn resolve(plant: &dyn CoSimFmu, controller: &dyn CoSimFmu) -> Result<Self> {
        Ok(Wiring {
            plant_outputs: plant.reader(&PLANT_OUTPUTS)?,
            controller_outputs: controller.reader(&CONTROLLER_OUTPUTS)?,
            to_controller: controller.writer(&inputs_of(Side::Controller)?)?,
            to_plant: plant.writer(&inputs_of(Side::Plant)?)?,
        })
    }
}

/// The two FMUs of the closed loop, opened and checked against the connections.
#[derive(Debug, Clone)]
pub struct ClosedLoopFmus {
    plant: LoopFmu,
    controller: LoopFmu,
    wiring: Wiring,
}

/// The parameters a run may set on the plant: everything `sim::fmu_names` produces.
fn plant_parameter_checks() -> Vec<(String, VarType)> {
    sim::Scenario::FaultFree
        .plant_parameters()
        .into_iter()
        .map(|(name, value)| {
            let t = match value {
                fmu_names::ParameterValue::Real(_) => VarType::Real,
                fmu_names::ParameterValue::Integer(_) => VarType::Integer,
            };
            (name, t)
        })
        .collect()
}

/// The controller parameters every run sets.
const CONTROLLER_PARAMETERS: [(&str, VarType); 3] = [
    ("controller", VarType::Integer),
    ("smc_enabled", VarType::Boolean),
    ("gains_file", VarType::String),
];

fn check(fmu: &dyn CoSimFmu, side: Side, parameters: &[(String, VarType)]) -> Result<()> {
    let (inputs, outputs) = expected(side);
    let mut wanted: Vec<Expected<'_>> = Vec::new();
    wanted.extend(inputs.iter().map(|n| Expected::real_input(n)));
    wanted.extend(outputs.iter().map(|n| Expected::real_output(n)));
    wanted.extend(
        parameters
            .iter()
            .map(|(n, t)| Expected::new(n, *t, Causality::Parameter)),
    );
    fmu.check_connections(&wanted).with_context(|| {
        format!(
            "`{}` cannot be the {} of the closed loop",
            fmu.path().display(),
            match side {
                Side::Plant => "plant",
                Side::Controller => "controller",
            }
        )
    })
}

impl ClosedLoopFmus {
    /// Opens (unzips, `dlopen`s) both FMUs — each FMI 2.0 or FMI 3.0 as its archive says — and
    /// checks that each offers what the connections, the recorded outputs and the run
    /// parameters need; every mismatch is reported at once.
    pub fn open(plant: &Path, controller: &Path) -> Result<Self> {
        let open = |path: &Path, what: &str| {
            if !path.is_file() {
                bail!(
                    "the {what} FMU `{}` does not exist (build the FMUs with `cargo xtask fmus`, or name one with --{what}-fmu)",
                    path.display()
                );
            }
            fmus::open(path).with_context(|| format!("cannot open the {what} FMU"))
        };
        let plant = open(plant, "plant")?;
        let controller = open(controller, "controller")?;
        check(&*plant, Side::Plant, &plant_parameter_checks())?;
        let controller_parameters: Vec<(String, VarType)> = CONTROLLER_PARAMETERS
            .iter()
            .map(|(n, t)| (n.to_string(), *t))
            .collect();
        check(&*controller, Side::Controller, &controller_parameters)?;
        let wiring = Wiring::resolve(&*plant, &*controller)?;
        Ok(ClosedLoopFmus {
            plant,
            controller,
            wiring,
        })
    }

    pub fn plant(&self) -> &LoopFmu {
        &self.plant
    }

    pub fn controller(&self) -> &LoopFmu {
        &self.controller
    }

    /// The FMI version of the pair, when both FMUs have the same one.
    pub fn version(&self) -> Option<FmiVersion> {
        let v = self.plant.fmi_version();
        (v == self.controller.fmi_version()).then_some(v)
    }

    /// Instantiates and initializes both FMUs for one run.
    pub fn session(&self, spec: &RunSpec) -> Result<Session> {
        spec.validate()?;
        check_grid(spec)?;
        let stop = spec.steps() as f64 * spec.step;
        let mut plant = fmus::instantiate(&*self.plant, "plant")?;
        let mut controller = fmus::instantiate(&*self.controller, "ftc")?;
        for (instance, parameters, what) in [
            (&mut plant, spec.plant_parameters()?, "plant"),
            (&mut controller, spec.controller_parameters(), "controller"),
        ] {
            instance.setup(None, 0.0, Some(stop))?;
            instance
                .set_parameters(&parameters)
                .with_context(|| format!("setting the {what}'s parameters"))?;
        }
        for (instance, what) in [(&mut plant, "plant"), (&mut controller, "controller")] {
            instance
                .initialize()
                .with_context(|| format!("initializing the {what} FMU"))?;
        }
        let w = self.wiring.clone();
        Ok(Session {
            plant_out: vec![0.0; w.plant_outputs.len()],
            controller_out: vec![0.0; w.controller_outputs.len()],
            wiring: w,
            plant,
            controller,
            step: spec.step,
            steps: spec.steps(),
            k: 0,
        })
    }

    /// One complete run as a `sim::Trace` (what `sim::simulate` returns for the native loop).
    /// It holds every sample: for long runs use [`run_streaming`](Self::run_streaming).
    pub fn run(&self, spec: &RunSpec) -> Result<Trace> {
        let mut session = self.session(spec)?;
        let mut samples = Vec::new();
        let termination = session.run_into(&mut samples)?;
        Ok(Trace {
            step: spec.step,
            samples,
            termination,
        })
    }

    /// One complete run, each sample handed to `sink` as it is taken and then dropped: memory
    /// does not depend on the run's duration. Stops with an error when `sink` fails or a stop
    /// was asked for (Ctrl-C, [`crate::interrupt`]).
    pub fn run_streaming(
        &self,
        spec: &RunSpec,
        sink: &mut dyn FnMut(&Sample) -> Result<()>,
    ) -> Result<Termination> {
        let mut session = self.session(spec)?;
        session.run_with(sink)
    }
}

/// Steps past 2^53 would make t_k = k·h inexact (and a run that long cannot end in any
/// lifetime): refused with the reason, before anything is instantiated.
fn check_grid(spec: &RunSpec) -> Result<()> {
    const EXACT: f64 = (1u64 << 53) as f64;
    let steps = (spec.duration / spec.step).round();
    if steps > EXACT {
        bail!(
            "--duration {} s is {steps:e} steps of {} s, more than 2^53 (t_k = k·h would no longer be exact; at a million steps per second it would take {:.0} years)",
            spec.duration,
            spec.step,
            steps / 1e6 / 3.15576e7
        );
    }
    Ok(())
}

/// Two initialized instances and the loop's preallocated arrays.
pub struct Session {
    wiring: Wiring,
    plant: Box<dyn Slave>,
    controller: Box<dyn Slave>,
    plant_out: Vec<f64>,
    controller_out: Vec<f64>,
    step: f64,
    steps: usize,
    k: usize,
}

impl Session {
    /// Number of communication steps of the run.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Steps already taken.
    pub fn taken(&self) -> usize {
        self.k
    }

    /// Communication step k in the SPEC §9 order, pushing the sample at t_k onto `samples`
    /// (see [`step_with`](Self::step_with)). No allocation while `samples` has room.
    #[inline]
    pub fn step(&mut self, samples: &mut Vec<Sample>) -> Result<Option<Termination>> {
        self.step_with(&mut |s: &Sample| {
            samples.push(*s);
            Ok(())
        })
    }

    /// Communication step k in the SPEC §9 order, handing the sample at t_k to `sink`.
    /// `Ok(Some(termination))` when the run ends early: a `doStep` failed (a non-finite state
    /// is `fmi2Fatal` / `fmi3Fatal`), as `sim::simulate` stops on a non-finite state — the controller's
    /// failure at t_k before the sample, the plant's at t_k + h after it. No allocation (an
    /// FMU's messages are collected only on failure).
    #[inline]
    pub fn step_with(
        &mut self,
        sink: &mut dyn FnMut(&Sample) -> Result<()>,
    ) -> Result<Option<Termination>> {
        let w = &self.wiring;
        let h = self.step;
        // t_k = k h, as the native loop (SPEC §9): no drift from summing.
        let t = self.k as f64 * h;
        self.k += 1;
        self.plant.read(&w.plant_outputs, &mut self.plant_out)?;
        self.controller.write(&w.to_controller, &self.plant_out)?;
        if let Err(e) = self.controller.do_step(t, h) {
            return Ok(Some(Termination::NonFinite {
                t,
                message: e.to_string(),
            }));
        }
        self.controller
            .read(&w.controller_outputs, &mut self.controller_out)?;
        self.plant.write(&w.to_plant, &self.controller_out)?;
        sink(&Sample {
            t,
            reference: paper_reference(t),
            plant: fmu_names::plant_outputs_from_values(&self.plant_out)?,
            controller: fmu_names::controller_outputs_from_values(&self.controller_out)?,
        })?;
        if let Err(e) = self.plant.do_step(t, h) {
            return Ok(Some(Termination::NonFinite {
                t: t + h,
                message: e.to_string(),
            }));
        }
        Ok(None)
    }

    /// The remaining steps into `samples`; returns how the run ended. The buffer is reserved up
    /// front, so a run too long to hold is refused here rather than aborting on an allocation.
    pub fn run_into(&mut self, samples: &mut Vec<Sample>) -> Result<Termination> {
        let remaining = self.steps - self.k.min(self.steps);
        samples.try_reserve_exact(remaining).map_err(|_| {
            anyhow!(
                "holding the {remaining} samples of this run in memory needs {:.1} GB, more than can be allocated; stream it instead",
                remaining as f64 * std::mem::size_of::<Sample>() as f64 / 1e9
            )
        })?;
        self.run_with(&mut |s: &Sample| {
            samples.push(*s);
            Ok(())
        })
    }

    /// The remaining steps, each sample handed to `sink`; returns how the run ended. Checks for
    /// a stop request (Ctrl-C) every step.
    pub fn run_with(&mut self, sink: &mut dyn FnMut(&Sample) -> Result<()>) -> Result<Termination> {
        while self.k < self.steps {
            crate::interrupt::check()?;
            if let Some(end) = self.step_with(sink)? {
                return Ok(end);
            }
        }
        Ok(Termination::Completed)
    }
}
