//! Results of the same run on two platforms, compared within a relative tolerance: the same
//! structure, the same text and verdicts, every number within `tolerance`. Two builds of the
//! same code differ only where the C runtime's maths library rounds its last bit differently
//! (sin, cos, exp, powf), so the numbers of a stable closed loop agree to round-off, not to
//! the bit.

use std::path::Path;

use anyhow::{Context, Result, bail};
use serde_json::Value;

/// The study's controllers (`ftc::Variant::STUDY`, the one table of controllers): the platform
/// stages (Wine, qemu) run `actuator_sensor` with each.
pub const CONTROLLERS: [&str; ftc::Variant::STUDY_LEN] = ftc::Variant::STUDY_NAMES;

/// The `octoftc` arguments of a platform stage's run: `actuator_sensor` with `controller`,
/// metrics only.
pub fn run_args(controller: &str) -> [&str; 7] {
    [
        "run",
        "--scenario",
        "actuator_sensor",
        "--controller",
        controller,
        "--trace-every",
        "0",
    ]
}

/// The file `name` of two output directories: a `.csv` by [`csv`], anything else by [`json`]
/// (with `locations` ignored).
pub fn files(
    a: &Path,
    b: &Path,
    name: &str,
    tolerance: f64,
    locations: &[&str],
) -> Result<Agreement> {
    let read = |dir: &Path| {
        let p = dir.join(name);
        std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))
    };
    let (a, b) = (read(a)?, read(b)?);
    if name.ends_with(".csv") {
        csv(&a, &b, tolerance)
    } else {
        json(&a, &b, tolerance, locations)
    }
}

/// Numbers below this magnitude are round-off themselves (the RMS error of a zero fault's
/// estimate, ~1e-9): their relative difference is reported apart, and two such numbers agree
/// when within [`ABSOLUTE`] of each other.
pub const SIGNIFICANT: f64 = 1e-6;
/// The absolute part of the tolerance: far below any physical meaning of a metric (metres,
/// radians, seconds, newtons), far above the round-off of a quantity that is zero in exact
/// arithmetic.
pub const ABSOLUTE: f64 = 1e-12;

/// What a comparison found: the largest differences, where, and how many numbers.
#[derive(Debug, Default, Clone)]
pub struct Agreement {
    /// The largest relative difference among numbers of magnitude ≥ [`SIGNIFICANT`], and where.
    pub max_relative: f64,
    pub at: String,
    /// The largest absolute difference among smaller numbers, and where.
    pub max_absolute_small: f64,
    pub at_small: String,
    pub numbers: usize,
    pub identical_bits: bool,
}

impl Agreement {
    pub fn new() -> Self {
        Agreement {
            identical_bits: true,
            ..Agreement::default()
        }
    }

    /// `a` and `b` agree when `|a − b| ≤ tolerance · max(|a|, |b|) + ABSOLUTE` (or both NaN).
    fn number(&mut self, a: f64, b: f64, at: &str, tolerance: f64) -> Result<()> {
        self.numbers += 1;
        if a.to_bits() == b.to_bits() {
            return Ok(());
        }
        self.identical_bits = false;
        if a.is_nan() && b.is_nan() {
            return Ok(());
        }
        let scale = a.abs().max(b.abs());
        let difference = (a - b).abs();
        if !difference.is_finite() || difference > tolerance * scale + ABSOLUTE {
            bail!(
                "{at}: {a:e} against {b:e} (difference {difference:.3e} > {tolerance:e} relative + {ABSOLUTE:e})"
            );
        }
        if scale >= SIGNIFICANT {
            let relative = difference / scale;
            if relative > self.max_relative {
                self.max_relative = relative;
                self.at = at.to_string();
            }
        } else if difference > self.max_absolute_small {
            self.max_absolute_small = difference;
            self.at_small = at.to_string();
        }
        Ok(())
    }

    /// Folds another comparison's figures into this one.
    pub fn merge(&mut self, other: &Agreement) {
        self.numbers += other.numbers;
        self.identical_bits &= other.identical_bits;
        if other.max_relative > self.max_relative {
            self.max_relative = other.max_relative;
            self.at = other.at.clone();
        }
        if other.max_absolute_small > self.max_absolute_small {
            self.max_absolute_small = other.max_absolute_small;
            self.at_small = other.at_small.clone();
        }
    }

    /// One line: bit-identical, or the largest differences and where.
    pub fn describe(&self) -> String {
        if self.identical_bits {
            return "bit-identical".into();
        }
        let mut text = format!(
            "largest relative difference {:.2e} ({})",
            self.max_relative, self.at
        );
        if self.max_absolute_small > 0.0 {
            text += &format!(
                "; among numbers below {SIGNIFICANT:e}, largest absolute difference {:.2e} ({})",
                self.max_absolute_small, self.at_small
            );
        }
        text
    }
}

/// Two JSON documents: equal structure, strings, booleans and nulls; numbers within
/// `tolerance` (relative). The values at `locations` (JSON paths such as `$.run.plant_fmu`:
/// file names, which each platform spells its own way) must exist in both and are not compared.
pub fn json(a: &str, b: &str, tolerance: f64, locations: &[&str]) -> Result<Agreement> {
    let (a, b): (Value, Value) = (serde_json::from_str(a)?, serde_json::from_str(b)?);
    let mut agreement = Agreement::new();
    walk(&a, &b, "$", tolerance, locations, &mut agreement)?;
    Ok(agreement)
}

fn walk(
    a: &Value,
    b: &Value,
    at: &str,
    tolerance: f64,
    locations: &[&str],
    out: &mut Agreement,
) -> Result<()> {
    if locations.contains(&at) {
        return Ok(());
    }
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64(), y.as_f64());
            match (x, y) {
                (Some(x), Some(y)) => out.number(x, y, at, tolerance),
                _ => bail!("{at}: {a} against {b}"),
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            let keys = |m: &serde_json::Map<String, Value>| m.keys().cloned().collect::<Vec<_>>();
            if keys(x) != keys(y) {
                bail!("{at}: keys {:?} against {:?}", keys(x), keys(y));
            }
            for (k, v) in x {
                walk(v, &y[k], &format!("{at}.{k}"), tolerance, locations, out)?;
            }
            Ok(())
        }
        (Value::Array(x), Value::Array(y)) => {
            if x.len() != y.len() {
                bail!("{at}: {} elements against {}", x.len(), y.len());
            }
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                walk(v, w, &format!("{at}[{i}]"), tolerance, locations, out)?;
            }
            Ok(())
        }
        _ if a == b => Ok(()),
        _ => bail!("{at}: {a} against {b}"),
    }
}

/// Two CSV texts: the same header and the same rows; cells that parse as numbers within
/// `tolerance`, every other cell equal.
pub fn csv(a: &str, b: &str, tolerance: f64) -> Result<Agreement> {
    let (rows_a, rows_b): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    if rows_a.len() != rows_b.len() {
        bail!("{} lines against {}", rows_a.len(), rows_b.len());
    }
    let header: Vec<&str> = rows_a
        .first()
        .map(|h| h.split(',').collect())
        .unwrap_or_default();
    let mut agreement = Agreement::new();
    for (line, (ra, rb)) in rows_a.iter().zip(&rows_b).enumerate() {
        let (ca, cb): (Vec<&str>, Vec<&str>) = (ra.split(',').collect(), rb.split(',').collect());
        if ca.len() != cb.len() {
            bail!("line {}: {} cells against {}", line + 1, ca.len(), cb.len());
        }
        for (col, (x, y)) in ca.iter().zip(&cb).enumerate() {
            let at = format!(
                "line {} column {}",
                line + 1,
                header.get(col).copied().unwrap_or("?")
            );
            match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(x), Ok(y)) => agreement.number(x, y, &at, tolerance)?,
                _ if x == y => {}
                _ => bail!("{at}: {x:?} against {y:?}"),
            }
        }
    }
    Ok(agreement)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_are_compared_by_their_kind_and_a_missing_one_is_named() {
        let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        for dir in [a.path(), b.path()] {
            std::fs::write(dir.join("m.csv"), "x,y\n1,2\n").unwrap();
        }
        std::fs::write(a.path().join("m.json"), r#"{"x": 1}"#).unwrap();
        std::fs::write(b.path().join("m.json"), r#"{"x": 2}"#).unwrap();
        assert_eq!(
            files(a.path(), b.path(), "m.csv", 0.0, &[])
                .unwrap()
                .numbers,
            2
        );
        assert!(files(a.path(), b.path(), "m.json", 1e-9, &[]).is_err());
        let missing = files(a.path(), b.path(), "none.json", 1e-9, &[]).unwrap_err();
        assert!(format!("{missing:#}").contains("none.json"), "{missing:#}");
    }

    #[test]
    fn numbers_within_the_tolerance_agree_and_report_the_largest_gap() {
        let a = r#"{"rms": {"z": 0.028, "phi": 0.00375}, "stable": true, "t10": null}"#;
        let b = r#"{"rms": {"z": 0.028000000000001, "phi": 0.00375}, "stable": true, "t10": null}"#;
        let agreement = json(a, b, 1e-9, &[]).unwrap();
        assert!(!agreement.identical_bits);
        assert_eq!(agreement.numbers, 2);
        assert_eq!(agreement.at, "$.rms.z");
        assert!(agreement.max_relative > 1e-14 && agreement.max_relative < 1e-12);
        assert!(json(a, a, 0.0, &[]).unwrap().identical_bits);
        // Round-off-sized numbers agree within the absolute part, and are reported apart.
        let tiny = json(
            r#"{"fs": 5.954924265993631e-9}"#,
            r#"{"fs": 5.954924278763084e-9}"#,
            1e-9,
            &[],
        )
        .unwrap();
        assert_eq!(tiny.max_relative, 0.0);
        assert!(tiny.max_absolute_small > 1e-17 && tiny.max_absolute_small < 1e-16);
        // …but a real difference of a small number is one.
        assert!(json(r#"{"fs": 5e-9}"#, r#"{"fs": 6e-9}"#, 1e-9, &[]).is_err());
        assert!(json(r#"{"fs": 0.0}"#, r#"{"fs": 2e-12}"#, 1e-9, &[]).is_err());
        assert!(json(r#"{"fs": 0.0}"#, r#"{"fs": 5e-13}"#, 1e-9, &[]).is_ok());
    }

    #[test]
    fn differences_beyond_the_tolerance_or_in_kind_are_named() {
        let base = r#"{"rms": {"z": 0.028}, "stable": true}"#;
        let e = json(base, r#"{"rms": {"z": 0.029}, "stable": true}"#, 1e-9, &[]).unwrap_err();
        assert!(e.to_string().contains("$.rms.z"), "{e}");
        let e = json(base, r#"{"rms": {"z": 0.028}, "stable": false}"#, 1e-9, &[]).unwrap_err();
        assert!(e.to_string().contains("$.stable"), "{e}");
        let e = json(base, r#"{"rms": {"x": 0.028}, "stable": true}"#, 1e-9, &[]).unwrap_err();
        assert!(e.to_string().contains("keys"), "{e}");
        let located = r#"{"rms": {"z": 0.028}, "stable": true, "run": {"fmu": "/a/x.fmu"}}"#;
        let windows = r#"{"rms": {"z": 0.028}, "stable": true, "run": {"fmu": "Z:\\a\\x.fmu"}}"#;
        assert!(json(located, windows, 1e-9, &[]).is_err());
        assert!(json(located, windows, 1e-9, &["$.run.fmu"]).is_ok());
    }

    #[test]
    fn csv_cells_compare_as_numbers_or_as_text() {
        let a = "scenario,controller,rms_z\nactuator,proposed,0.0128\n";
        let b = "scenario,controller,rms_z\nactuator,proposed,0.01280000000001\n";
        assert!(csv(a, b, 1e-9).is_ok());
        let e = csv(a, "scenario,controller,rms_z\nactuator,ftc2,0.0128\n", 1e-9).unwrap_err();
        assert!(e.to_string().contains("controller"), "{e}");
        let e = csv(
            a,
            "scenario,controller,rms_z\nactuator,proposed,0.0129\n",
            1e-9,
        )
        .unwrap_err();
        assert!(e.to_string().contains("rms_z"), "{e}");
        assert!(csv(a, "scenario,controller,rms_z\n", 1e-9).is_err());
    }
}
