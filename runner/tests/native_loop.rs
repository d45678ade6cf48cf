//! The runner's master through the packaged FMUs against the native loop (`sim::simulate`):
//! the same Gauss–Seidel order, the same grid t_k = k h and the same code behind the C ABI give
//! the same trace bit for bit — every recorded signal of every sample, and how the run ended.

use ftc::{Gains, Tunables};
use octoftc::{ClosedLoopFmus, ControllerChoice, RunSpec};
use sim::{Sample, Scenario, SimConfig, Termination, Trace};

fn fmus() -> ClosedLoopFmus {
    let paths = fmu_tests::packaged_fmus();
    ClosedLoopFmus::open(&paths.plant, &paths.ftc).expect("the packaged FMUs open")
}

fn native(spec: &RunSpec) -> Trace {
    let mut config = SimConfig::new(spec.scenario, spec.controller.kind, Gains::bundled());
    config.tunables = Tunables {
        smc_enabled: spec.controller.smc_enabled,
        ..Tunables::default()
    };
    config.duration = spec.duration;
    config.faults = spec.faults;
    sim::simulate(&config).expect("the native loop runs")
}

fn bits(sample: &Sample) -> Vec<u64> {
    let mut values = Vec::new();
    sim::fmu_names::sample_values(sample, &mut values);
    values.extend(sample.reference.iter());
    values.iter().map(|v| v.to_bits()).collect()
}

/// The first difference, named by column, or None.
fn first_difference(a: &Trace, b: &Trace) -> Option<String> {
    if a.samples.len() != b.samples.len() {
        return Some(format!(
            "{} samples against {}",
            a.samples.len(),
            b.samples.len()
        ));
    }
    let columns = octoftc::output::trace_columns();
    for (k, (x, y)) in a.samples.iter().zip(&b.samples).enumerate() {
        let (bx, by) = (bits(x), bits(y));
        if let Some(c) = (0..bx.len()).find(|&c| bx[c] != by[c]) {
            return Some(format!(
                "step {k}, {}: {:?} against {:?}",
                columns[c],
                f64::from_bits(bx[c]),
                f64::from_bits(by[c])
            ));
        }
    }
    None
}

fn same_end(a: &Termination, b: &Termination) -> bool {
    match (a, b) {
        (Termination::Completed, Termination::Completed) => true,
        (Termination::NonFinite { t: ta, .. }, Termination::NonFinite { t: tb, .. }) => ta == tb,
        _ => false,
    }
}

#[test]
fn the_fmu_loop_reproduces_the_native_loop_bit_for_bit_in_every_paper_scenario() {
    let fmus = fmus();
    let mut checked = 0;
    for scenario in Scenario::PAPER {
        for controller in ControllerChoice::STUDY {
            let spec = RunSpec::new(scenario, controller);
            let through_fmus = fmus.run(&spec).expect("the FMU loop runs");
            let reference = native(&spec);
            assert_eq!(through_fmus.samples.len(), 25_000);
            assert!(
                same_end(&through_fmus.termination, &reference.termination),
                "{scenario} × {controller}: {:?} against {:?}",
                through_fmus.termination,
                reference.termination
            );
            if let Some(d) = first_difference(&through_fmus, &reference) {
                panic!("{scenario} × {controller}: first difference at {d}");
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 18);
}

#[test]
fn beyond_the_paper_the_noisy_gusty_and_rotor_loss_runs_match_too() {
    let fmus = fmus();
    for (scenario, controller) in [
        ("noisy_actuator_sensor", "proposed"),
        ("wind", "ftc2"),
        ("rotor_loss_1", "proposed"),
        ("rotor_loss_2_adjacent", "proposed"),
    ] {
        let mut spec = RunSpec::new(
            Scenario::from_name(scenario).unwrap(),
            ControllerChoice::from_name(controller).unwrap(),
        );
        spec.duration = 10.0;
        let through_fmus = fmus.run(&spec).unwrap();
        let reference = native(&spec);
        assert!(same_end(&through_fmus.termination, &reference.termination));
        assert_eq!(
            first_difference(&through_fmus, &reference),
            None,
            "{scenario}"
        );
    }
}

#[test]
fn run_with_a_plant_file_reproduces_the_native_loop_on_that_airframe_bit_for_bit() {
    // A user's airframe (a 2.5 kg coaxial X8 from a partial plant file) with gains designed for
    // it by `synth design --plant`: `--plant` must set the plant FMU's physical parameters and
    // the controller FMU's model of them, so that the FMU loop is the native loop on that plant.
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let plant = octorotor::PlantParams::from_toml_file(&data.join("coaxial_plant.toml")).unwrap();
    assert_eq!(plant.geometry, octorotor::Geometry::Coaxial);
    let gains_path = data.join("coaxial_gains.toml");
    let gains = Gains::from_file(&gains_path).unwrap();
    assert_eq!(
        gains.plant, plant,
        "the committed gains are for the committed plant file"
    );
    let fmus = fmus();
    for controller in [ControllerChoice::STUDY[0], ControllerChoice::STUDY[4]] {
        let mut spec = RunSpec::new(Scenario::ActuatorSensor, controller);
        spec.plant = plant;
        spec.gains_file = Some(gains_path.clone());
        let through_fmus = fmus.run(&spec).expect("the FMU loop runs");
        let mut config = SimConfig::new(spec.scenario, controller.kind, gains.clone());
        config.params = plant;
        config.faults = spec.faults;
        let reference = sim::simulate(&config).expect("the native loop runs");
        assert_eq!(through_fmus.termination, Termination::Completed);
        assert!(same_end(&through_fmus.termination, &reference.termination));
        if let Some(d) = first_difference(&through_fmus, &reference) {
            panic!("{controller} on the coaxial airframe: {d}");
        }
        // And it is that airframe that flew: the hover speed of the 2.5 kg frame, not SPEC §2's.
        let omega = through_fmus.samples[0].plant.omega_actual[0];
        assert!((omega - plant.hover_speed()).abs() < 1e-6, "{omega}");
    }
}
