//! The gains file: the committed default, validation with named fields, plant binding, atomic
//! writes.

use ftc::ObserverDesign;
use ftc::gains::{
    DEFAULT_GAINS_TOML, Gains, GainsError, MAX_FILE_BYTES, dynamic_matrix, read_file,
};
use ftc::inner::InnerModel;
use nalgebra::DMatrix;
use octorotor::PlantParams;
use std::path::Path;

/// Largest real part of the eigenvalues (Schur with an iteration limit, balanced first: the
/// observer error matrices mix entries from 1e-4 to 1e5).
fn max_real_part(m: &DMatrix<f64>) -> f64 {
    let mut balanced = m.clone();
    nalgebra::linalg::balancing::balance_parlett_reinsch(&mut balanced);
    let schur = nalgebra::Schur::try_new(balanced, 1e-13, 100_000).expect("Schur converges");
    schur
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// [[A − LC, E], [−ΓRC, −ΓΣ]] of SPEC §4 for one design, built from the inner-loop model alone.
fn observer_error_matrix(g: &Gains, design: ObserverDesign) -> DMatrix<f64> {
    let model = InnerModel::new(&g.plant);
    let og = g.observer(design);
    let a_f = og.a_f;
    let n = design.observer_states();
    // Row offset of the velocity block: design A's state is [position; velocity; ω̂], B's [v; ω̂].
    let v0 = n - 8;
    let mut a = DMatrix::zeros(n, n);
    let mut e = DMatrix::zeros(n, 8);
    let mut c = DMatrix::zeros(8, n);
    for i in 0..4 {
        if v0 == 4 {
            a[(i, 4 + i)] = 1.0;
            a[(8 + i, i)] = a_f;
        }
        a[(v0 + 4 + i, v0 + 4 + i)] = -a_f;
        e[(v0 + i, i)] = model.b_tau[i];
        e[(v0 + 4 + i, 4 + i)] = a_f;
        c[(i, v0 + i)] = 1.0;
        c[(4 + i, v0 + 4 + i)] = 1.0;
    }
    let l = dynamic_matrix("L", &og.l, n, 8).unwrap();
    let r = dynamic_matrix("R", &og.r, 8, 8).unwrap();
    let gamma = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&og.gamma));
    let sigma = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&og.sigma));
    let mut m = DMatrix::zeros(n + 8, n + 8);
    m.view_mut((0, 0), (n, n)).copy_from(&(&a - &l * &c));
    m.view_mut((0, n), (n, 8)).copy_from(&e);
    m.view_mut((n, 0), (8, n)).copy_from(&(-(&gamma * &r * &c)));
    m.view_mut((n, n), (8, 8)).copy_from(&(-(&gamma * &sigma)));
    m
}

#[test]
fn committed_default_gains_are_certified_lmi_gains_for_the_default_plant() {
    // The numeric reproduction (objectives, margins, eigenvalues) is synth's test
    // (synth/tests/reproduce.rs); here, what ftc can check without an SDP solver.
    let committed = Gains::bundled();
    assert_eq!(
        committed.method, "lmi",
        "regenerate with `cargo xtask gains`"
    );
    assert_eq!(committed.plant_hash, PlantParams::default().design_hash());
    let names: Vec<&str> = committed.lmi.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "observer B (partitioned)",
            "observer A (augmented)",
            "controller F",
            "FTC-II K∞ (bounded real)"
        ]
    );
    for r in &committed.lmi {
        assert_eq!(r.status, "verified", "{}", r.name);
        assert!(
            r.margin >= 0.5 * committed.design.margin,
            "{}: margin {}",
            r.name,
            r.margin
        );
        assert!(r.objective.is_finite() && r.iterations > 0, "{}", r.name);
    }
    assert!(committed.gamma_p.unwrap() > 0.0 && committed.gamma_phi.unwrap() > 0.0);
    for design in [ObserverDesign::Partitioned, ObserverDesign::Augmented] {
        let worst = max_real_part(&observer_error_matrix(&committed, design));
        assert!(worst < 0.0, "{}: max Re λ = {worst}", design.name());
    }
    let model = InnerModel::new(&committed.plant);
    let (a_p, b_p) = (InnerModel::a_p(), model.b_p());
    let a_p = DMatrix::from_fn(8, 8, |i, j| a_p[(i, j)]);
    let b_p = DMatrix::from_fn(8, 4, |i, j| b_p[(i, j)]);
    for (name, rows) in [("F", &committed.f), ("K∞", &committed.ftc2.k_inf)] {
        let k = dynamic_matrix(name, rows, 4, 8).unwrap();
        let worst = max_real_part(&(&a_p - &b_p * k));
        // The LMI places the closed loop left of −α.
        assert!(
            worst < -committed.design.control_alpha,
            "{name}: max Re λ = {worst}"
        );
    }
}

#[test]
fn round_trip_through_toml_is_exact() {
    let g = Gains::bundled();
    assert_eq!(Gains::from_toml_str(&g.to_toml_string()).unwrap(), g);
}

#[test]
fn unknown_field_is_rejected_by_name() {
    let text = DEFAULT_GAINS_TOML.replace("method = ", "colour = \"blue\"\nmethod = ");
    let err = Gains::from_toml_str(&text).unwrap_err().to_string();
    assert!(err.contains("colour"), "{err}");
}

#[test]
fn wrong_matrix_shape_is_rejected_by_field() {
    let mut g = Gains::bundled();
    g.observer.partitioned.l.pop();
    let err = Gains::from_toml_str(&g.to_toml_string()).unwrap_err();
    assert!(
        matches!(&err, GainsError::Shape { field, .. } if field == "observer.partitioned.L"),
        "{err}"
    );
}

#[test]
fn non_positive_adaptation_gain_is_rejected_by_field() {
    let mut g = Gains::bundled();
    g.observer.augmented.sigma[3] = 0.0;
    let err = Gains::from_toml_str(&g.to_toml_string())
        .unwrap_err()
        .to_string();
    assert!(err.contains("observer.augmented.sigma[4]"), "{err}");
}

#[test]
fn other_format_version_is_rejected_with_a_version_message() {
    let text = DEFAULT_GAINS_TOML.replace("format_version = 2", "format_version = 7");
    assert_eq!(
        Gains::from_toml_str(&text),
        Err(GainsError::Version { found: 7 })
    );
}

#[test]
fn tampered_plant_section_is_caught_by_the_hash() {
    let text = DEFAULT_GAINS_TOML.replace("m = 1.64", "m = 1.65");
    let err = Gains::from_toml_str(&text).unwrap_err().to_string();
    assert!(err.contains("plant_hash"), "{err}");
}

#[test]
fn gains_for_other_plant_parameters_are_rejected_unless_overridden() {
    let g = Gains::bundled();
    let other = PlantParams {
        izz: 0.09,
        ..Default::default()
    };
    let err = g.check_plant(&other, false).unwrap_err().to_string();
    assert!(
        err.contains("Izz = 0.09") && err.contains("allow_gains_mismatch"),
        "{err}"
    );
    g.check_plant(&other, true).unwrap();
    g.check_plant(&PlantParams::default(), false).unwrap();
}

#[test]
fn atomic_write_replaces_whole_files_and_leaves_nothing_on_failure() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("gains.toml");
    std::fs::write(&path, "old").unwrap();
    let g = Gains::bundled();
    g.write_atomic(&path).unwrap();
    assert_eq!(Gains::from_file(&path).unwrap(), g);
    let missing = dir.path().join("no/such/dir/gains.toml");
    assert!(g.write_atomic(&missing).is_err());
    let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(leftovers.len(), 1, "only gains.toml remains");
}

#[test]
fn only_regular_files_of_bounded_size_are_read() {
    for special in ["/dev/zero", "/dev/urandom", "/tmp"] {
        let e = read_file(Path::new(special)).unwrap_err().to_string();
        assert!(e.contains("not a regular file"), "{special}: {e}");
    }
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.toml");
    std::fs::write(&big, vec![b'#'; MAX_FILE_BYTES as usize + 1]).unwrap();
    let e = read_file(&big).unwrap_err().to_string();
    assert!(e.contains("larger than"), "{e}");
    let fine = dir.path().join("fine.toml");
    std::fs::write(&fine, vec![b'#'; MAX_FILE_BYTES as usize]).unwrap();
    assert_eq!(read_file(&fine).unwrap().len(), MAX_FILE_BYTES as usize);
}

#[test]
fn the_gains_a_controller_runs_with_come_from_the_given_file_the_resources_or_the_binary() {
    use ftc::gains::{DEFAULT_GAINS_TOML, Fallback, GainsSource, RESOURCE_NAME, locate};
    let dir = tempfile::tempdir().unwrap();
    let parse = ftc::Gains::from_toml_str;
    // No resources: the compiled-in copy, saying why.
    let (g, s) = locate(None, None, parse).unwrap();
    assert_eq!(
        (g, s),
        (
            ftc::Gains::bundled(),
            GainsSource::Compiled(Fallback::NoResources)
        )
    );
    // Resources without the file: the compiled-in copy, naming the file it could not read.
    let (_, s) = locate(None, Some(dir.path()), parse).unwrap();
    assert!(
        matches!(&s, GainsSource::Compiled(Fallback::Unreadable { path, .. }) if path.ends_with(RESOURCE_NAME)),
        "{s:?}"
    );
    // The bundled file: used; broken: an error of that source, not a fallback.
    let bundled = dir.path().join(RESOURCE_NAME);
    std::fs::write(&bundled, DEFAULT_GAINS_TOML).unwrap();
    let (_, s) = locate(None, Some(dir.path()), parse).unwrap();
    assert_eq!(s, GainsSource::Resources(bundled.clone()));
    std::fs::write(&bundled, "format_version = 9\n").unwrap();
    let (s, e) = *locate(None, Some(dir.path()), parse).unwrap_err();
    assert_eq!(s, GainsSource::Resources(bundled.clone()));
    assert!(e.to_string().contains("format version 9"), "{e}");
    // A given file wins over the resources, and its errors name it.
    let given = dir.path().join("mine.toml");
    std::fs::write(&given, DEFAULT_GAINS_TOML).unwrap();
    let (_, s) = locate(Some(&given), Some(dir.path()), parse).unwrap();
    assert_eq!(s, GainsSource::Given(given.clone()));
    let missing = dir.path().join("absent.toml");
    let (s, e) = *locate(Some(&missing), None, parse).unwrap_err();
    assert_eq!(s, GainsSource::Given(missing));
    assert!(e.to_string().contains("absent.toml"), "{e}");
}
