//! The property behind docs/synth.md's "Other airframes": `synth design` at its default settings
//! succeeds on airframes drawn from the stated family (`synth::family`), its gains pass `synth
//! verify`'s independent check, and the proposed controller with those gains flies the
//! `actuator_sensor` scenario on that airframe stably. A seeded sample of three airframes (one
//! per geometry) keeps it quick enough for CI; `examples/family_bench.rs` runs 100.

use ftc::ControllerKind;
use sim::{Scenario, SimConfig, compute_metrics, simulate};
use synth::certify;
use synth::design;
use synth::family::Family;

/// The seed of the CI sample (the benchmark's is 1).
const SEED: u64 = 12;

#[test]
fn seeded_airframes_of_the_family_design_verify_and_fly_at_the_defaults() {
    let family = Family::default();
    let mut geometries = Vec::new();
    for i in 0..3 {
        let p = family.sample(SEED, i);
        let d =
            design::design_at_defaults(&p).unwrap_or_else(|e| panic!("airframe {i} ({p:?}): {e}"));
        let gains = d.gains(design::DEFAULT_A_F);
        gains.validate().unwrap();
        let v = certify::verify(&gains).unwrap();
        let failed: Vec<_> = v.failures().map(|f| f.name.clone()).collect();
        assert!(failed.is_empty(), "airframe {i}: {failed:?}");

        let mut config = SimConfig::new(Scenario::ActuatorSensor, ControllerKind::Proposed, gains);
        config.params = p;
        let trace = simulate(&config).unwrap();
        let m = compute_metrics(
            &trace,
            &config.params,
            &config.gains.envelope,
            config.scenario.fault_time(),
        );
        // The sweep's success criterion (docs/runner.md): stable, RMS z ≤ 0.1 m and φ ≤ 0.05 rad
        // after 5.5 s; SPEC §2's airframe gives 0.028 m and 0.0038 rad.
        assert!(m.stable, "airframe {i}: not stable");
        assert!(
            m.rms_after_fault.z <= 0.1 && m.rms_after_fault.phi <= 0.05,
            "airframe {i}: RMS after 5.5 s z {} m, φ {} rad",
            m.rms_after_fault.z,
            m.rms_after_fault.phi
        );
        geometries.push(p.geometry);
    }
    assert_eq!(geometries, octorotor::Geometry::ALL);
}
