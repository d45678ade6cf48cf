//! The gains blob: the committed one is the committed gains file, it reads back to the same
//! bits, and every way of damaging it is refused with its own error.

use ftc::{FixedGains, Gains};
use ftc_fc::blob::{self, BlobError, LEN};
use sha2::{Digest, Sha256};
use std::path::Path;

fn bundled() -> FixedGains {
    Gains::bundled().fixed().unwrap()
}

/// `blob` with its checksum recomputed, as someone who edits a blob on purpose would.
fn resign(mut blob: Vec<u8>) -> Vec<u8> {
    let end = blob.len() - 32;
    let digest: [u8; 32] = Sha256::digest(&blob[..end]).into();
    blob[end..].copy_from_slice(&digest);
    blob
}

#[test]
fn the_committed_blob_is_the_committed_gains_file() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("gains/octoftc_gains.bin");
    let encoded = blob::encode(&bundled());
    if std::env::var_os("OCTOFTC_BLESS").is_some() {
        std::fs::write(&path, encoded).unwrap();
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == encoded,
        "{} is not `synth export` of ftc/gains/default.toml; regenerate it with \
         `cargo run -p synth -- export --out ftc-fc/gains/octoftc_gains`",
        path.display()
    );
}

#[test]
fn a_blob_reads_back_to_the_same_bits() {
    let gains = bundled();
    gains.validate().unwrap();
    let blob = blob::encode(&gains);
    assert_eq!(blob.len(), LEN);
    assert_eq!(blob::decode(&blob), Ok(gains));
    // Design B's position rows are not stored, and come back as zeros.
    assert!(
        gains
            .partitioned
            .l
            .fixed_rows::<4>(0)
            .iter()
            .all(|x| *x == 0.0)
    );
}

#[test]
fn a_short_long_or_foreign_blob_is_refused_before_its_checksum() {
    let blob = blob::encode(&bundled()).to_vec();
    assert_eq!(blob::decode(&[]), Err(BlobError::Length));
    assert_eq!(blob::decode(&blob[..15]), Err(BlobError::Length));
    assert_eq!(blob::decode(&blob[..LEN - 1]), Err(BlobError::Length));
    let mut longer = blob.clone();
    longer.push(0);
    assert_eq!(blob::decode(&longer), Err(BlobError::Length));
    let mut foreign = blob.clone();
    foreign[0] = b'X';
    assert_eq!(blob::decode(&foreign), Err(BlobError::Magic));
    let mut newer = blob.clone();
    newer[8..12].copy_from_slice(&2u32.to_le_bytes());
    assert_eq!(blob::decode(&newer), Err(BlobError::Version(2)));
    let mut wrong_length = blob;
    wrong_length[12..16].copy_from_slice(&100u32.to_le_bytes());
    assert_eq!(blob::decode(&wrong_length), Err(BlobError::Length));
}

#[test]
fn any_flipped_bit_after_the_header_is_a_checksum_error() {
    let blob = blob::encode(&bundled()).to_vec();
    for at in (16..LEN).step_by(37).chain([LEN - 1]) {
        for bit in [0, 7] {
            let mut damaged = blob.clone();
            damaged[at] ^= 1 << bit;
            assert_eq!(
                blob::decode(&damaged),
                Err(BlobError::Checksum),
                "byte {at} bit {bit}"
            );
        }
    }
}

#[test]
fn a_resigned_blob_with_a_bad_value_is_refused_by_field() {
    let blob = blob::encode(&bundled()).to_vec();
    // The first gain after the airframe (48 + 11·8 + 4): F[0][0], made NaN.
    let f00 = 48 + 11 * 8 + 4;
    let mut nan = blob.clone();
    nan[f00..f00 + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    match blob::decode(&resign(nan)) {
        Err(BlobError::Invalid(e)) => assert_eq!(e.field, "F"),
        other => panic!("{other:?}"),
    }
    // The mass (the airframe's first value) changed: its digest no longer matches.
    let mut heavier = blob.clone();
    heavier[48..56].copy_from_slice(&1.8f64.to_le_bytes());
    match blob::decode(&resign(heavier)) {
        Err(BlobError::Invalid(e)) => assert_eq!(e.field, "plant_hash"),
        other => panic!("{other:?}"),
    }
    let geometry = 48 + 11 * 8;
    let mut unknown = blob;
    unknown[geometry..geometry + 4].copy_from_slice(&7u32.to_le_bytes());
    assert_eq!(blob::decode(&resign(unknown)), Err(BlobError::Geometry(7)));
}

#[test]
fn fixed_gains_validation_names_the_field_a_gains_file_would() {
    let good = bundled();
    type Damage = fn(&mut FixedGains);
    let cases: [(&str, Damage); 6] = [
        ("observer.partitioned.gamma", |g| {
            g.partitioned.gamma[3] = 0.0
        }),
        ("observer.augmented.L", |g| {
            g.augmented.l[(2, 2)] = f64::INFINITY
        }),
        ("observer.partitioned.L", |g| g.partitioned.l[(0, 1)] = 1.0),
        ("ftc1.kappa", |g| g.ftc1.kappa = -1.0),
        ("ftc1.gamma_max", |g| g.ftc1.gamma_max = 0.5),
        ("ftc2.k_inf", |g| g.k_inf_norm = f64::NAN),
    ];
    for (field, damage) in cases {
        let mut g = good;
        damage(&mut g);
        assert_eq!(g.validate().map_err(|e| e.field), Err(field));
    }
}
