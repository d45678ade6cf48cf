//! `synth`: from plant parameters to the gains file the controller FMU loads.
//!
//! - [`systems`]: the matrices of the design models (SPEC §3–§4) for observer designs A and B;
//! - [`lipschitz`]: the Lipschitz constants γ_p and γ_φ over a stated flight envelope (SPEC §5);
//! - [`analysis`]: the structural facts that decide whether a fault can be estimated at all;
//! - [`lmis`]: the corrected LMIs of SPEC §5 and §7 as `lmi` models;
//! - [`design`]: `synth design` — the solves, in order, and the gains file they produce;
//! - [`family`]: the airframe family `synth design` works on at its defaults, and a seeded
//!   sampler of it;
//! - [`general`]: `synth analyze|design|verify --system FILE` — the same LMIs for any system
//!   file (`lipsys`);
//! - [`sampled`]: the sampled-data closed loop of a system design (holds, RK4 substeps) as
//!   one transition matrix, and its spectral radius;
//! - [`paper`]: `synth check-paper` — the paper's (9), (9) with (10) or (23), and (26) as printed;
//! - [`certify`]: `synth verify` — every LMI re-assembled numerically from a gains file, margins
//!   recomputed, closed-loop and observer eigenvalues checked (left half plane, RK4 region);
//! - [`export`]: `synth export` — a gains file as a flight controller's blob and C source.

pub mod analysis;
pub mod certify;
pub mod design;
pub mod export;
pub mod family;
pub mod general;
pub mod lipschitz;
pub mod lmis;
pub mod paper;
pub mod sampled;
pub mod systems;
