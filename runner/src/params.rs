//! Sweep parameters: `NAME=LO:HI:N` (grid) or `NAME=LO:HI` (Monte Carlo), where NAME is
//!
//! - a parameter of the plant FMU (`loe[2]`, `sensor_t0[4]`, `sensor_bias[4]`, `m`, …), checked
//!   against its modelDescription.xml: it must exist, be a Real or Integer parameter, and LO, HI
//!   must lie inside its declared `min`/`max`;
//! - `ftc.NAME`, a parameter of the controller FMU (`ftc.eta_s`, `ftc.k_rho`, `ftc.smc_enabled`
//!   as 0/1, …), checked the same way;
//! - an octoftc-level parameter acting on the scenario's faults: `fault_scale` multiplies every
//!   fault magnitude of the scenario (LOE factors capped at 1), `fault_time` moves the onset of
//!   every fault of the scenario (and the metrics' settle times with it).
//!
//! An unknown name is an error that names it and suggests the closest known names.

use std::fmt;

use anyhow::{Result, bail};
use fmi_import::{Causality, VarType};
use octorotor::names::edit_distance;

use crate::fmus::{LoopFmu, VarInfo};
use crate::master::ClosedLoopFmus;
use crate::spec::{RunSpec, Value};

/// The octoftc-level parameters, with what they do.
pub const LEVEL_PARAMETERS: [(&str, &str); 2] = [
    (
        "fault_scale",
        "multiplies every fault magnitude of the scenario (LOE capped at 1)",
    ),
    ("fault_time", "onset of every fault of the scenario (s)"),
];

/// Controller parameters a sweep may not set: the run itself chooses them.
const RESERVED: [&str; 3] = ["controller", "gains_file", "use_builtin_reference"];

/// What a sweep parameter acts on.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A plant FMU parameter.
    Plant {
        name: String,
        var_type: VarType,
    },
    /// A controller FMU parameter (`ftc.` prefix stripped).
    Controller {
        name: String,
        var_type: VarType,
    },
    FaultScale,
    FaultTime,
}

/// One swept parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// As the user wrote it (`loe[2]`, `ftc.eta_s`, `fault_time`): the CSV column.
    pub name: String,
    pub target: Target,
    pub lo: f64,
    pub hi: f64,
    /// Grid points (None for Monte Carlo).
    pub n: Option<usize>,
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.n {
            Some(n) => write!(f, "{}={:?}:{:?}:{n}", self.name, self.lo, self.hi),
            None => write!(f, "{}={:?}:{:?}", self.name, self.lo, self.hi),
        }
    }
}

fn number(text: &str, what: &str, spec: &str) -> Result<f64> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => bail!("--param `{spec}`: {what} `{text}` is not a finite number"),
    }
}

/// `NAME=LO:HI[:N]` split and checked as text: (NAME, LO, HI, N), LO ≤ HI, N ≥ 1. Shared by
/// the octorotor's sweeps and a system's (`system_sweep`), which check NAME against their FMUs.
pub fn parse_range(spec: &str) -> Result<(&str, f64, f64, Option<usize>)> {
    let Some((name, range)) = spec.split_once('=') else {
        bail!("--param `{spec}`: expected NAME=LO:HI:N (grid) or NAME=LO:HI (Monte Carlo)");
    };
    let name = name.trim();
    let parts: Vec<&str> = range.split(':').collect();
    let (lo, hi, n) = match parts.as_slice() {
        [lo, hi] => (number(lo, "LO", spec)?, number(hi, "HI", spec)?, None),
        [lo, hi, n] => {
            let count: usize = n.trim().parse().ok().filter(|&c| c >= 1).ok_or_else(|| {
                anyhow::anyhow!("--param `{spec}`: N `{n}` is not a whole number ≥ 1")
            })?;
            (
                number(lo, "LO", spec)?,
                number(hi, "HI", spec)?,
                Some(count),
            )
        }
        _ => bail!("--param `{spec}`: expected NAME=LO:HI:N (grid) or NAME=LO:HI (Monte Carlo)"),
    };
    if lo > hi {
        bail!("--param `{spec}`: LO {lo} is above HI {hi}");
    }
    Ok((name, lo, hi, n))
}

/// Parses `NAME=LO:HI[:N]` and checks NAME and the range against the FMUs.
pub fn parse(spec: &str, fmus: &ClosedLoopFmus) -> Result<Param> {
    let (name, lo, hi, n) = parse_range(spec)?;
    let target = resolve(name, fmus)?;
    check_range(name, &target, lo, hi, fmus)?;
    Ok(Param {
        name: name.to_string(),
        target,
        lo,
        hi,
        n,
    })
}

fn settable(v: &VarInfo) -> bool {
    v.causality == Causality::Parameter
        && matches!(
            v.var_type,
            VarType::Real | VarType::Integer | VarType::Boolean
        )
}

fn candidates(fmus: &ClosedLoopFmus) -> Vec<String> {
    let mut names: Vec<String> = LEVEL_PARAMETERS
        .iter()
        .map(|(n, _)| n.to_string())
        .collect();
    names.extend(
        fmus.plant()
            .variables()
            .into_iter()
            .filter(settable)
            .map(|v| v.name),
    );
    names.extend(
        fmus.controller()
            .variables()
            .into_iter()
            .filter(|v| settable(v) && !RESERVED.contains(&v.name.as_str()))
            .map(|v| format!("ftc.{}", v.name)),
    );
    names
}

/// Up to four known names closest to `name` (same base before `[` first).
pub fn suggestions(name: &str, known: &[String]) -> Vec<String> {
    let base = |s: &str| s.split('[').next().unwrap_or(s).to_string();
    let mut scored: Vec<(usize, &String)> = known
        .iter()
        .map(|k| {
            let d = edit_distance(&name.to_lowercase(), &k.to_lowercase());
            (if base(k) == base(name) { d.min(1) } else { d }, k)
        })
        .filter(|(d, k)| *d <= (name.chars().count() / 3).clamp(2, 4) || base(k) == base(name))
        .collect();
    scored.sort();
    scored.into_iter().take(4).map(|(_, k)| k.clone()).collect()
}

fn unknown(name: &str, fmus: &ClosedLoopFmus, why: &str) -> anyhow::Error {
    let known = candidates(fmus);
    let close = suggestions(name, &known);
    let hint = if close.is_empty() {
        String::from(
            "; parameters are the plant FMU's, `ftc.` + the controller FMU's, or fault_scale, fault_time",
        )
    } else {
        format!(
            "; did you mean {}?",
            close
                .iter()
                .map(|c| format!("`{c}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    anyhow::anyhow!("unknown sweep parameter `{name}`: {why}{hint}")
}

fn fmu_target(
    name: &str,
    variable_name: &str,
    fmu: &LoopFmu,
    model: &str,
    fmus: &ClosedLoopFmus,
) -> Result<VarType> {
    let Ok(v) = fmu.variable(variable_name) else {
        return Err(unknown(
            name,
            fmus,
            &format!("the {model} FMU has no such variable"),
        ));
    };
    if !settable(&v) {
        bail!(
            "sweep parameter `{name}` is a {} {} of the {model} FMU; only Real, Integer and Boolean parameters can be swept",
            v.var_type,
            v.causality
        );
    }
    Ok(v.var_type)
}

/// What `name` refers to.
pub fn resolve(name: &str, fmus: &ClosedLoopFmus) -> Result<Target> {
    match name {
        "fault_scale" => return Ok(Target::FaultScale),
        "fault_time" => return Ok(Target::FaultTime),
        _ => {}
    }
    if let Some(rest) = name.strip_prefix("ftc.") {
        if RESERVED.contains(&rest) {
            bail!("`{name}` cannot be swept: the run sets it (use --controller / --gains)");
        }
        let var_type = fmu_target(name, rest, fmus.controller(), "controller", fmus)?;
        return Ok(Target::Controller {
            name: rest.to_string(),
            var_type,
        });
    }
    let var_type = fmu_target(name, name, fmus.plant(), "plant", fmus)?;
    Ok(Target::Plant {
        name: name.to_string(),
        var_type,
    })
}

fn check_range(name: &str, target: &Target, lo: f64, hi: f64, fmus: &ClosedLoopFmus) -> Result<()> {
    let (variable, fmu) = match target {
        Target::Plant { name, .. } => (name.as_str(), fmus.plant()),
        Target::Controller { name, .. } => (name.as_str(), fmus.controller()),
        Target::FaultScale => {
            if lo < 0.0 {
                bail!("sweep parameter `fault_scale`: LO {lo} is negative");
            }
            return Ok(());
        }
        Target::FaultTime => {
            if lo < 0.0 {
                bail!("sweep parameter `fault_time`: LO {lo} s is negative");
            }
            return Ok(());
        }
    };
    let v = fmu.variable(variable)?;
    let (min, max) = match v.var_type {
        VarType::Boolean => (Some(0.0), Some(1.0)),
        _ => (v.min, v.max),
    };
    if let Some(min) = min.filter(|&m| lo < m) {
        bail!("sweep parameter `{name}`: LO {lo} is below the FMU's min = {min}");
    }
    if let Some(max) = max.filter(|&m| hi > m) {
        bail!("sweep parameter `{name}`: HI {hi} is above the FMU's max = {max}");
    }
    Ok(())
}

/// Grid point i of n in [lo, hi] (by multiplication, so every shard computes the same value).
pub fn grid_value(lo: f64, hi: f64, n: usize, i: usize) -> f64 {
    if n <= 1 {
        lo
    } else if i + 1 == n {
        hi
    } else {
        lo + (hi - lo) * (i as f64 / (n - 1) as f64)
    }
}

/// Whether a scenario has a fault that `fault_scale` / `fault_time` can act on.
pub fn scenario_has_faults(spec: &RunSpec) -> bool {
    let f = &spec.faults;
    f.loe.iter().any(|&v| v != 0.0)
        || f.rotor_loe.iter().any(|&v| v != 0.0)
        || f.sensor_bias.iter().any(|&v| v != 0.0)
        || f.sensor_sine_amp.iter().any(|&v| v != 0.0)
        || f.sensor_drift.iter().any(|&v| v != 0.0)
}

impl Target {
    /// Sets this parameter to `value` in `spec`.
    pub fn apply(&self, spec: &mut RunSpec, value: f64) {
        let typed = |var_type: VarType| match var_type {
            VarType::Integer | VarType::Enumeration => Value::Integer(value.round() as i32),
            VarType::Boolean => Value::Boolean(value.round() != 0.0),
            _ => Value::Real(value),
        };
        match self {
            Target::Plant { name, var_type } => {
                spec.plant_overrides.push((name.clone(), typed(*var_type)))
            }
            Target::Controller { name, var_type } => spec
                .controller_overrides
                .push((name.clone(), typed(*var_type))),
            Target::FaultScale => {
                let f = &mut spec.faults;
                for v in f.loe.iter_mut().chain(f.rotor_loe.iter_mut()) {
                    *v = (*v * value).min(1.0);
                }
                for v in f
                    .sensor_bias
                    .iter_mut()
                    .chain(f.sensor_sine_amp.iter_mut())
                    .chain(f.sensor_drift.iter_mut())
                {
                    *v *= value;
                }
            }
            Target::FaultTime => {
                let f = &mut spec.faults;
                for (w, t0) in f.loe.iter().zip(f.loe_t0.iter_mut()) {
                    if *w != 0.0 {
                        *t0 = value;
                    }
                }
                for (w, t0) in f.rotor_loe.iter().zip(f.rotor_loe_t0.iter_mut()) {
                    if *w != 0.0 {
                        *t0 = value;
                    }
                }
                for c in 0..f.sensor_t0.len() {
                    if f.sensor_bias[c] != 0.0
                        || f.sensor_sine_amp[c] != 0.0
                        || f.sensor_drift[c] != 0.0
                    {
                        f.sensor_t0[c] = value;
                    }
                }
                spec.fault_time = Some(value);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_values_hit_both_ends_exactly() {
        assert_eq!(grid_value(0.2, 0.9, 8, 0), 0.2);
        assert_eq!(grid_value(0.2, 0.9, 8, 7), 0.9);
        assert_eq!(grid_value(1.0, 2.0, 3, 1), 1.5);
        assert_eq!(grid_value(3.0, 4.0, 1, 0), 3.0);
    }

    #[test]
    fn suggestions_prefer_the_same_vector_and_small_edits() {
        let known: Vec<String> = [
            "loe[1]",
            "loe[2]",
            "loe_t0[2]",
            "rotor_loe[2]",
            "m",
            "fault_time",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let s = suggestions("loe[9]", &known);
        assert_eq!(s[..2], ["loe[1]".to_string(), "loe[2]".to_string()]);
        assert_eq!(suggestions("fault_tme", &known), ["fault_time".to_string()]);
    }

    #[test]
    fn fault_time_moves_only_the_scenarios_faults() {
        let mut spec = RunSpec::new(
            sim::Scenario::ActuatorSensor,
            crate::ControllerChoice::new(ftc::ControllerKind::Proposed),
        );
        Target::FaultTime.apply(&mut spec, 8.0);
        assert_eq!(spec.faults.loe_t0[1], 8.0);
        assert_eq!(spec.faults.sensor_t0[2], 8.0);
        assert_eq!(spec.faults.sensor_t0[3], 8.0);
        assert_eq!(spec.faults.sensor_t0[0], 0.0, "no fault on x");
        assert_eq!(spec.faults.loe_t0[0], 5.0, "no LOE on u_z: untouched");
        assert_eq!(spec.fault_time, Some(8.0));
        Target::FaultScale.apply(&mut spec, 1.5);
        assert_eq!(spec.faults.loe[1], 1.0, "0.8 × 1.5 capped at 1");
        assert_eq!(spec.faults.loe[2], 0.75);
        assert_eq!(spec.faults.sensor_bias[3], 0.375);
    }
}
