//! `synth design` on the SPEC defaults reproduces the committed default gains file: objectives,
//! verified margins and closed-loop eigenvalues to 1e-6 relative, at the file's own (tightened)
//! solver tolerances. SDP optima need not be unique, so raw matrices are not compared.

use ftc::ObserverDesign;
use ftc::gains::{DesignChoices, Envelope, Gains};
use lmi::Settings;
use octorotor::PlantParams;
use synth::certify::{self, Spectrum};
use synth::design;

fn close(what: &str, a: f64, b: f64) {
    let tol = 1e-6 * a.abs().max(b.abs());
    assert!(
        (a - b).abs() <= tol,
        "{what}: committed {a:e}, recomputed {b:e}"
    );
}

fn sorted(s: &Spectrum) -> (Vec<f64>, Vec<f64>) {
    let mut re: Vec<f64> = s.eigenvalues.iter().map(|e| e.0).collect();
    let mut abs: Vec<f64> = s.eigenvalues.iter().map(|e| e.0.hypot(e.1)).collect();
    re.sort_by(f64::total_cmp);
    abs.sort_by(f64::total_cmp);
    (re, abs)
}

#[test]
fn design_on_the_spec_defaults_reproduces_the_committed_gains() {
    let committed = Gains::bundled();
    assert_eq!(committed.method, "lmi");
    let settings = Settings::builder()
        .gap_tolerance(committed.solver.gap_abs, committed.solver.gap_rel)
        .feasibility_tolerance(committed.solver.feas_tol)
        .build()
        .unwrap();
    assert!(
        committed.solver.gap_rel < 1e-8 && committed.solver.gap_abs < 1e-8,
        "the committed file should be made with tightened gap tolerances"
    );
    let d = design::design(
        &PlantParams::default(),
        &Envelope::default(),
        &DesignChoices::default(),
        10.0,
        ObserverDesign::Partitioned,
        &settings,
    )
    .unwrap();
    let fresh = d.gains(10.0);
    assert_eq!(fresh.plant_hash, committed.plant_hash);
    close("γ_p", committed.gamma_p.unwrap(), fresh.gamma_p.unwrap());
    close(
        "γ_φ",
        committed.gamma_phi.unwrap(),
        fresh.gamma_phi.unwrap(),
    );
    close(
        "design A σ₀",
        committed.design.augmented_sigma0,
        fresh.design.augmented_sigma0,
    );
    assert_eq!(committed.lmi.len(), fresh.lmi.len());
    for (c, f) in committed.lmi.iter().zip(&fresh.lmi) {
        assert_eq!(c.name, f.name);
        assert_eq!(f.status, "verified", "{}", f.name);
        close(&format!("{} objective", c.name), c.objective, f.objective);
        close(&format!("{} margin", c.name), c.margin, f.margin);
    }
    let (vc, vf) = (
        certify::verify(&committed).unwrap(),
        certify::verify(&fresh).unwrap(),
    );
    assert!(vc.passed && vf.passed);
    assert_eq!(vc.spectra.len(), vf.spectra.len());
    for (c, f) in vc.spectra.iter().zip(&vf.spectra) {
        let ((cre, cabs), (fre, fabs)) = (sorted(c), sorted(f));
        for k in 0..cre.len() {
            close(&format!("{} Re λ[{k}]", c.name), cre[k], fre[k]);
            close(&format!("{} |λ|[{k}]", c.name), cabs[k], fabs[k]);
        }
    }
}

/// The gains file without its solve times (the only wall-clock figures in it).
fn without_times(g: &Gains) -> String {
    g.to_toml_string()
        .lines()
        .filter(|l| !l.starts_with("solve_time_s"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn designs_racing_for_the_cores_write_the_same_gains_file() {
    // Design A's σ₀ bisection runs on two threads with a speculative second solve
    // (`lmi::bisect_speculative`); two designs at once, each with three threads on the
    // machine's cores, finish their solves in different orders. The files must not differ.
    let p = synth::family::Family::default().sample(12, 1);
    let run = || design::design_at_defaults(&p).unwrap();
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(run);
        let b = s.spawn(run);
        (a.join().unwrap(), b.join().unwrap())
    });
    assert!(a.sigma_search.steps > 2, "the bisection ran");
    let (a, b) = (a.gains(design::DEFAULT_A_F), b.gains(design::DEFAULT_A_F));
    assert_eq!(without_times(&a), without_times(&b));
}
