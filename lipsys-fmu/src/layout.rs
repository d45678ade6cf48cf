//! The variable tables of a system's two FMUs, named after the system (docs/fmi.md, "The
//! generated FMUs of a system file"): built from the [`System`] alone, so the binary at
//! instantiation and `octoftc fmus` writing the modelDescription.xml make the same table and
//! the same GUID.
//!
//! Value references are `group · stride + index`: the group says what a variable is
//! ([`PlantGroup`], [`FtcGroup`]), the index which state, input, sensor or channel. The stride
//! is 100, or the next power of ten above the longest group of a larger system, so that a
//! reference decodes with one division and the table's index stays dense.

use fmi_core::table::{Variability, Variable};
use fmi_core::{Interface, ModelError, ModelInfo, intern_str, intern_vrs};
use lipsys::System;
use lipsys::controller::Variant;

/// The groups of the plant FMU's table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum PlantGroup {
    /// The system's inputs, by name.
    Input = 1,
    /// The disturbances ζ (M's columns), `zeta.<name>`.
    Disturbance = 2,
    /// Every sensor by name, clean then faulty (with its fault and noise).
    Sensor = 3,
    /// The true states, `x.<state>`.
    State = 4,
    /// `x0.<state>`.
    InitialState = 5,
    /// `fa.<channel>`, `fa.<channel>.t0`.
    ActuatorFault = 6,
    ActuatorOnset = 7,
    /// `fs.<sensor>`, `fs.<sensor>.t0`, `fs.<sensor>.freq`.
    SensorFault = 8,
    SensorOnset = 9,
    SensorFrequency = 10,
    /// `noise.<sensor>`: standard deviation of white measurement noise.
    Noise = 11,
    /// `noise_seed`, `system_hash`.
    Misc = 12,
}

/// The groups of the controller FMU's table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum FtcGroup {
    /// The sensors by name, clean then faulty.
    Sensor = 1,
    /// The commanded inputs, by the system's input names.
    Command = 2,
    /// `fa_hat.<channel>`, `fs_hat.<sensor>`, `xhat.<state>`.
    ActuatorEstimate = 3,
    SensorEstimate = 4,
    StateEstimate = 5,
    /// `r.<state>`: the setpoint.
    Setpoint = 6,
    /// `u_ff.<input>`: the feed-forward that holds the setpoint (calculated).
    FeedForward = 7,
    /// `controller`, `gamma_scale`, `sigma_scale`, `rho_bar`, `system_hash`, `gains_hash`.
    Misc = 8,
}

/// Positions inside [`PlantGroup::Misc`].
pub mod plant_misc {
    pub const NOISE_SEED: u32 = 0;
    pub const SYSTEM_HASH: u32 = 1;
}

/// Positions inside [`FtcGroup::Misc`].
pub mod ftc_misc {
    pub const CONTROLLER: u32 = 0;
    pub const GAMMA_SCALE: u32 = 1;
    pub const SIGMA_SCALE: u32 = 2;
    pub const RHO_BAR: u32 = 3;
    pub const SYSTEM_HASH: u32 = 4;
    pub const GAINS_HASH: u32 = 5;
    /// How many entries the group has.
    pub const LEN: usize = 6;
}

/// The stride of a system's references: 100, or the next power of ten at least as long as
/// its longest group.
pub fn stride(sys: &System) -> u32 {
    let longest = [
        sys.n(),
        sys.m(),
        sys.clean.names.len() + sys.faulty.names.len(),
        sys.actuator_channels.len(),
        sys.disturbances.len(),
        ftc_misc::LEN,
    ]
    .into_iter()
    .max()
    .unwrap_or(0) as u32;
    let mut stride = 100;
    while stride < longest {
        stride *= 10;
    }
    stride
}

/// A reference decoded: (group, index).
#[inline]
pub fn decode(vr: u32, stride: u32) -> (u32, usize) {
    (vr / stride, (vr % stride) as usize)
}

/// The model identifiers: `<name>_plant` and `<name>_ftc`.
pub fn plant_identifier(sys: &System) -> String {
    format!("{}_plant", sys.name)
}

pub fn ftc_identifier(sys: &System) -> String {
    format!("{}_ftc", sys.name)
}

/// A table under construction: references from the group and index, strings interned.
struct Table {
    stride: u32,
    vars: Vec<Variable>,
}

impl Table {
    fn new(sys: &System) -> Self {
        Table {
            stride: stride(sys),
            vars: vec![
                Variable::real("time", 0)
                    .independent()
                    .unit("s")
                    .describe("simulation time"),
            ],
        }
    }

    fn vr(&self, group: u32, index: usize) -> u32 {
        group * self.stride + index as u32
    }

    /// One variable per name of `names`, `prefix` + name, made by `make`.
    fn group<S: AsRef<str>>(
        &mut self,
        group: u32,
        prefix: &str,
        names: &[S],
        make: impl Fn(Variable, &str) -> Variable,
    ) {
        for (i, name) in names.iter().enumerate() {
            let full = intern_str(&format!("{prefix}{}", name.as_ref()));
            let v = Variable::real(full, self.vr(group, i));
            self.vars.push(make(v, name.as_ref()));
        }
    }

    fn push(&mut self, v: Variable) {
        self.vars.push(v);
    }

    fn finish(self, info: ModelInfo) -> Result<&'static Interface, ModelError> {
        Interface::intern(info, self.vars).map_err(|e| {
            ModelError::invalid(format!(
                "the system's FMU variables are not a valid FMI table (two names alike?): {e}"
            ))
        })
    }
}

fn text(s: String) -> &'static str {
    intern_str(&s)
}

fn info(sys: &System, identifier: String, what: &str) -> ModelInfo {
    let description = match &sys.description {
        Some(d) => format!("{what} of the system `{}`: {d}", sys.name),
        None => format!("{what} of the system `{}`", sys.name),
    };
    ModelInfo::new(text(identifier.clone()), text(identifier))
        .description(text(description))
        .author("octoftc")
        .version(env!("CARGO_PKG_VERSION"))
        .default_experiment(0.0, 20.0, sys.design.step)
}

/// The plant FMU's interface.
pub fn plant_interface(sys: &System) -> Result<&'static Interface, ModelError> {
    use PlantGroup as G;
    let mut t = Table::new(sys);
    let sensors = sys.sensor_names();
    let no_feedthrough = intern_vrs(&[]);
    t.group(G::Input as u32, "", &sys.inputs, |v, n| {
        v.input(0.0)
            .describe(text(format!("input `{n}`, held over each step")))
    });
    t.group(G::Disturbance as u32, "zeta.", &sys.disturbances, |v, n| {
        v.input(0.0).describe(text(format!(
            "disturbance `{n}` (a column of M), held over each step"
        )))
    });
    t.group(G::Sensor as u32, "", &sensors, |v, n| {
        let faulty = sys.faulty.names.iter().any(|f| f == n);
        let what = if faulty {
            "faulty sensor"
        } else {
            "clean sensor"
        };
        v.output().depends_on(no_feedthrough).describe(text(format!(
            "{what} `{n}`: its reading with its fault and noise"
        )))
    });
    t.group(G::State as u32, "x.", &sys.states, |v, n| {
        v.output()
            .depends_on(no_feedthrough)
            .describe(text(format!("true state `{n}`")))
    });
    t.group(G::InitialState as u32, "x0.", &sys.states, |v, n| {
        v.parameter(0.0)
            .describe(text(format!("initial value of state `{n}`")))
    });
    let channels = &sys.actuator_channels;
    t.group(G::ActuatorFault as u32, "fa.", channels, |v, n| {
        v.parameter(0.0).describe(text(format!(
            "actuator fault on channel `{n}`: the magnitude of a step added through E from its onset"
        )))
    });
    let onsets: Vec<String> = channels.iter().map(|c| format!("{c}.t0")).collect();
    t.group(G::ActuatorOnset as u32, "fa.", &onsets, |v, _| {
        v.parameter(0.0)
            .unit("s")
            .describe("onset of the actuator fault")
    });
    let faulty = &sys.faulty.names;
    t.group(G::SensorFault as u32, "fs.", faulty, |v, n| {
        v.parameter(0.0).describe(text(format!(
            "fault of sensor `{n}`: the magnitude of a step (or a sine, with a frequency) added to its reading"
        )))
    });
    let onsets: Vec<String> = faulty.iter().map(|s| format!("{s}.t0")).collect();
    t.group(G::SensorOnset as u32, "fs.", &onsets, |v, _| {
        v.parameter(0.0)
            .unit("s")
            .describe("onset of the sensor fault")
    });
    let freqs: Vec<String> = faulty.iter().map(|s| format!("{s}.freq")).collect();
    t.group(G::SensorFrequency as u32, "fs.", &freqs, |v, _| {
        v.parameter(0.0)
            .unit("Hz")
            .min(0.0)
            .describe("0: a step; else a sine of this frequency, continuous at its onset")
    });
    t.group(G::Noise as u32, "noise.", &sensors, |v, n| {
        v.parameter(0.0).min(0.0).describe(text(format!(
            "standard deviation of white measurement noise on `{n}`"
        )))
    });
    let misc = G::Misc as u32;
    t.push(
        Variable::integer("noise_seed", t.vr(misc, plant_misc::NOISE_SEED as usize))
            .parameter(1.0)
            .describe("seed of the measurement noise (one stream per output sample)"),
    );
    t.push(hash_variable(
        "system_hash",
        t.vr(misc, plant_misc::SYSTEM_HASH as usize),
        &sys.hash,
        "the hash of the system file in resources/system.toml",
    ));
    t.finish(info(sys, plant_identifier(sys), "The plant"))
}

/// A constant String output carrying a hash: in the GUID, so the GUID follows the content.
fn hash_variable(name: &'static str, vr: u32, hash: &str, what: &'static str) -> Variable {
    Variable::string(name, vr)
        .causality(fmi_core::Causality::Output)
        .variability(Variability::Constant)
        .start_str(intern_str(hash))
        .describe(what)
}

/// The controller FMU's interface; `gains_hash` is the SHA-256 of the gains file's text.
pub fn ftc_interface(sys: &System, gains_hash: &str) -> Result<&'static Interface, ModelError> {
    use FtcGroup as G;
    let mut t = Table::new(sys);
    let sensors = sys.sensor_names();
    let no_feedthrough = intern_vrs(&[]);
    t.group(G::Sensor as u32, "", &sensors, |v, n| {
        v.input(0.0)
            .describe(text(format!("measurement of sensor `{n}`")))
    });
    t.group(G::Command as u32, "", &sys.inputs, |v, n| {
        v.output()
            .depends_on(no_feedthrough)
            .describe(text(format!("commanded input `{n}`")))
    });
    t.group(
        G::ActuatorEstimate as u32,
        "fa_hat.",
        &sys.actuator_channels,
        |v, n| {
            v.output()
                .depends_on(no_feedthrough)
                .describe(text(format!("estimate of the actuator fault on `{n}`")))
        },
    );
    t.group(
        G::SensorEstimate as u32,
        "fs_hat.",
        &sys.faulty.names,
        |v, n| {
            v.output()
                .depends_on(no_feedthrough)
                .describe(text(format!("estimate of the fault of sensor `{n}`")))
        },
    );
    t.group(G::StateEstimate as u32, "xhat.", &sys.states, |v, n| {
        v.output()
            .depends_on(no_feedthrough)
            .describe(text(format!("the observer's estimate of state `{n}`")))
    });
    t.group(G::Setpoint as u32, "r.", &sys.states, |v, n| {
        v.parameter(0.0).describe(text(format!(
            "setpoint of state `{n}`: all of r must be an equilibrium the inputs can hold"
        )))
    });
    t.group(G::FeedForward as u32, "u_ff.", &sys.inputs, |v, n| {
        v.calculated_parameter().describe(text(format!(
            "the input `{n}` that holds the setpoint (computed at initialization)"
        )))
    });
    let misc = G::Misc as u32;
    let at = |i: u32| t.vr(misc, i as usize);
    let variants = Variant::ALL
        .iter()
        .map(|v| format!("{} = {}", v.code(), v.name()))
        .collect::<Vec<_>>()
        .join(", ");
    let misc_vars = [
        Variable::integer("controller", at(ftc_misc::CONTROLLER))
            .parameter(f64::from(Variant::Proposed.code()))
            .min(0.0)
            .max(2.0)
            .describe(text(format!("the control law: {variants}"))),
        Variable::real("gamma_scale", at(ftc_misc::GAMMA_SCALE))
            .parameter(1.0)
            .min(1e-12)
            .describe("multiplies the gains file's Γ (anything but 1 is uncertified, logged)"),
        Variable::real("sigma_scale", at(ftc_misc::SIGMA_SCALE))
            .parameter(1.0)
            .min(1e-12)
            .describe("multiplies the gains file's Σ (anything but 1 is uncertified, logged)"),
        Variable::real("rho_bar", at(ftc_misc::RHO_BAR))
            .output()
            .depends_on(no_feedthrough)
            .describe("the sliding term's adaptive gain"),
        hash_variable(
            "system_hash",
            at(ftc_misc::SYSTEM_HASH),
            &sys.hash,
            "the hash of the system file in resources/system.toml",
        ),
        hash_variable(
            "gains_hash",
            at(ftc_misc::GAINS_HASH),
            gains_hash,
            "the SHA-256 of resources/gains.toml",
        ),
    ];
    for v in misc_vars {
        t.push(v);
    }
    t.finish(info(sys, ftc_identifier(sys), "The FTC controller"))
}
