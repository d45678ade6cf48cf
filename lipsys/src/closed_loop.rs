//! The native closed loop of a system: the [`Controller`] and the [`Plant`] in SPEC §9's
//! order on the grid t_k = k h — exactly what a co-simulation of the two FMUs does, so the
//! two agree bit for bit. Also the metrics of issue 19's simulation check.

use crate::controller::{Controller, ControllerError};
use crate::plant::{Plant, PlantError};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoopError {
    #[error("controller at t = {t} s: {source}")]
    Controller {
        t: f64,
        #[source]
        source: ControllerError,
    },
    #[error("plant at t = {t} s: {source}")]
    Plant {
        t: f64,
        #[source]
        source: PlantError,
    },
}

/// One sample of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub x: Vec<f64>,
    pub u: Vec<f64>,
    pub fa: Vec<f64>,
    pub fs: Vec<f64>,
    pub fa_hat: Vec<f64>,
    pub fs_hat: Vec<f64>,
    pub x_hat: Vec<f64>,
}

/// Runs `steps` steps of h. `record` gets every sample after the controller's step at t_k
/// (the estimates at t_k, the true faults at t_k).
pub fn run(
    controller: &mut Controller,
    plant: &mut Plant,
    h: f64,
    steps: usize,
    mut record: impl FnMut(&Plant, &Controller, f64),
) -> Result<(), LoopError> {
    let mut y = plant.outputs().to_vec();
    for k in 0..steps {
        let t = k as f64 * h;
        y.copy_from_slice(plant.outputs());
        let u = &controller
            .step(t, h, &y)
            .map_err(|source| LoopError::Controller { t, source })?
            .u;
        plant
            .set_inputs(u)
            .map_err(|source| LoopError::Plant { t, source })?;
        record(plant, controller, t);
        plant
            .step(t, h)
            .map_err(|source| LoopError::Plant { t, source })?;
    }
    Ok(())
}

/// Root-mean-square of a series.
pub fn rms(values: impl IntoIterator<Item = f64>) -> f64 {
    let (mut sum, mut count) = (0.0, 0usize);
    for v in values {
        sum += v * v;
        count += 1;
    }
    if count == 0 {
        0.0
    } else {
        (sum / count as f64).sqrt()
    }
}
