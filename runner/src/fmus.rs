//! One FMU of the closed loop, in either standard: opened by the importer of its archive's
//! `fmiVersion` (`fmi2_import`, `fmi3_import`) and driven from then on through `fmi_import`'s
//! [`CoSimFmu`] / [`Slave`] traits — the only place the runner names a standard is here, when
//! it picks the importer. Variables are seen under FMI 2.0-style names (`loe[2]`, `y[3]`),
//! values read and written a whole block at a time (docs/runner.md).

use std::path::Path;
use std::sync::Arc;

use anyhow::{Result, bail};

pub use fmi_import::{CoSimFmu, FmiVersion, Reader, Slave, SlaveOptions, VarInfo, Writer};

/// An opened FMU of either standard (shared: the sweeps' threads instantiate it in parallel).
pub type LoopFmu = Arc<dyn CoSimFmu>;

/// Opens `path` with the importer of its `fmiVersion`.
pub fn open(path: &Path) -> Result<LoopFmu> {
    let version = fmi_import::archive::fmi_version(path)?;
    match version.as_str() {
        "2.0" => Ok(Arc::new(fmi2_import::Fmu::open(path)?)),
        v if v.starts_with("3.") => Ok(Arc::new(fmi3_import::Fmu::open(path)?)),
        other => bail!(
            "`{}` declares fmiVersion=\"{other}\": octoftc runs FMI 2.0 and FMI 3.0 FMUs",
            path.display()
        ),
    }
}

/// An instance named `name`, FMU logging off (our FMUs log errors regardless).
pub fn instantiate(fmu: &dyn CoSimFmu, name: &str) -> Result<Box<dyn Slave>> {
    let options = SlaveOptions {
        logging_on: false,
        ..Default::default()
    };
    Ok(fmu.instantiate(name, &options)?)
}
