//! The gains blob: [`FixedGains`] in a fixed binary layout with a version and a checksum, so that
//! a flight controller reads its gains without a parser (`synth export` writes it, as a `.bin`
//! and as a C source that compiles it in).
//!
//! Layout (version [`VERSION`], little-endian, [`LEN`] bytes):
//!
//! | offset | bytes | field |
//! |---|---|---|
//! | 0 | 8 | magic `OCTOFTCG` |
//! | 8 | 4 | layout version (u32) |
//! | 12 | 4 | total length in bytes (u32), checksum included |
//! | 16 | 32 | the airframe's `PlantParams::design_digest` (SHA-256) |
//! | 48 | 8 × 11 + 4 | the airframe: m, g, Ixx, Iyy, Izz, Jr, b, d, l, Omega_max, tau_motor (f64), geometry code (u32) |
//! | … | 8 × each | F (4×8, row-major), ‖F‖, K∞ (4×8), ‖K∞‖; per observer design (partitioned, then augmented): a_f, L (8×8 for partitioned, 12×8 for augmented), R (8×8), Γ (8), Σ (8); FTC-I: λ (4), k_c (4), Φ (4), κ, γ_min, γ_max |
//! | LEN − 32 | 32 | SHA-256 of every byte before it |
//!
//! Decoding checks, in order: length, magic, version, the length field, the checksum, the
//! geometry code, then every value ([`FixedGains::validate`]): a blob that is short, foreign,
//! of another version, corrupted or out of its domain is refused with its own [`BlobError`].

use ftc::gains::Ftc1Gains;
use ftc::{FixedGains, FixedObserverGains};
use nalgebra::{SMatrix, SVector};
use octorotor::{Geometry, PlantParams};
use sha2::{Digest, Sha256};

use crate::bytes::{Reader, Visit, Writer};

/// The first bytes of every blob.
pub const MAGIC: [u8; 8] = *b"OCTOFTCG";
/// The layout this build reads and writes.
pub const VERSION: u32 = 1;
/// Magic, version and length.
const HEADER: usize = 16;
/// The checksum's length (SHA-256).
const CHECKSUM: usize = 32;

/// How many f64 the layout holds (see the table above).
const VALUES: usize = 11 // airframe
    + 32 + 1 + 32 + 1 // F, ‖F‖, K∞, ‖K∞‖
    + (1 + 64 + 64 + 8 + 8) // partitioned
    + (1 + 96 + 64 + 8 + 8) // augmented
    + (4 + 4 + 4 + 3); // FTC-I
/// The blob's length in bytes.
pub const LEN: usize = HEADER + 32 + 4 + 8 * VALUES + CHECKSUM;

/// Why a blob was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlobError {
    /// Not [`LEN`] bytes long, or its length field says otherwise.
    Length,
    /// Does not start with [`MAGIC`]: not a gains blob.
    Magic,
    /// Written in another layout version.
    Version(u32),
    /// The checksum does not match: the blob is corrupted.
    Checksum,
    /// An unknown geometry code.
    Geometry(u32),
    /// A value outside its domain (named by its gains-file field).
    Invalid(ftc::fixed_gains::FixedGainsError),
}

/// Rows `first..R` of `m`, row-major (the gains file's order).
fn rows<V: Visit, const R: usize, const C: usize>(
    v: &mut V,
    m: &mut SMatrix<f64, R, C>,
    first: usize,
) {
    for i in first..R {
        for j in 0..C {
            v.f64(&mut m[(i, j)]);
        }
    }
}

fn values<V: Visit>(v: &mut V, xs: &mut [f64]) {
    for x in xs {
        v.f64(x);
    }
}

fn observer<V: Visit>(v: &mut V, o: &mut FixedObserverGains, first_row: usize) {
    v.f64(&mut o.a_f);
    rows(v, &mut o.l, first_row);
    rows(v, &mut o.r, 0);
    values(v, o.gamma.as_mut_slice());
    values(v, o.sigma.as_mut_slice());
}

/// The layout between the header and the checksum; `geometry` is the plant's geometry code.
fn layout<V: Visit>(v: &mut V, g: &mut FixedGains, geometry: &mut u32) {
    v.bytes(&mut g.plant_digest);
    crate::bytes::airframe(v, &mut g.plant);
    v.u32(geometry);
    rows(v, &mut g.f, 0);
    v.f64(&mut g.f_norm);
    rows(v, &mut g.k_inf, 0);
    v.f64(&mut g.k_inf_norm);
    // Design B's L is 8×8 on [v̂; ω̂]: rows 4..12 of the 12-row form.
    observer(v, &mut g.partitioned, 4);
    observer(v, &mut g.augmented, 0);
    let f1 = &mut g.ftc1;
    values(v, &mut f1.lambda);
    values(v, &mut f1.k_c);
    values(v, &mut f1.phi);
    v.f64(&mut f1.kappa);
    v.f64(&mut f1.gamma_min);
    v.f64(&mut f1.gamma_max);
}

/// The blob of `gains` (which should pass [`FixedGains::validate`]).
pub fn encode(gains: &FixedGains) -> [u8; LEN] {
    let mut out = [0u8; LEN];
    let mut g = *gains;
    let mut geometry = g.plant.geometry.code() as u32;
    let mut w = Writer::new(&mut out);
    w.put(&MAGIC);
    w.put(&VERSION.to_le_bytes());
    w.put(&(LEN as u32).to_le_bytes());
    layout(&mut w, &mut g, &mut geometry);
    let end = w.at;
    let digest: [u8; 32] = Sha256::digest(&out[..end]).into();
    out[end..].copy_from_slice(&digest);
    out
}

/// The gains in `blob`, checked (see the module documentation for the order of the checks).
pub fn decode(blob: &[u8]) -> Result<FixedGains, BlobError> {
    if blob.len() < HEADER {
        return Err(BlobError::Length);
    }
    let mut r = Reader::new(blob);
    if r.take::<8>() != MAGIC {
        return Err(BlobError::Magic);
    }
    let version = u32::from_le_bytes(r.take());
    if version != VERSION {
        return Err(BlobError::Version(version));
    }
    let length = u32::from_le_bytes(r.take());
    if blob.len() != LEN || length as usize != LEN {
        return Err(BlobError::Length);
    }
    let (body, checksum) = blob.split_at(LEN - CHECKSUM);
    let digest: [u8; 32] = Sha256::digest(body).into();
    if digest[..] != checksum[..] {
        return Err(BlobError::Checksum);
    }
    let mut gains = zero_gains();
    let mut geometry = 0;
    layout(&mut r, &mut gains, &mut geometry);
    gains.plant.geometry = i32::try_from(geometry)
        .ok()
        .and_then(Geometry::from_code)
        .ok_or(BlobError::Geometry(geometry))?;
    gains.validate().map_err(BlobError::Invalid)?;
    Ok(gains)
}

/// A value every field of which [`decode`] overwrites.
fn zero_gains() -> FixedGains {
    let observer = FixedObserverGains {
        a_f: 0.0,
        l: SMatrix::zeros(),
        r: SMatrix::zeros(),
        gamma: SVector::zeros(),
        sigma: SVector::zeros(),
    };
    FixedGains {
        plant: PlantParams::default(),
        plant_digest: [0; 32],
        f: SMatrix::zeros(),
        f_norm: 0.0,
        k_inf: SMatrix::zeros(),
        k_inf_norm: 0.0,
        partitioned: observer,
        augmented: observer,
        ftc1: Ftc1Gains::default(),
    }
}
