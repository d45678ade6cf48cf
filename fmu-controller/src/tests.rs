//! Unit tests of the controller FMU's model: the table against the committed
//! modelDescription.xml and the library defaults, the SPEC §9 semantics against the native
//! loop, validation and gains loading, FMUstate, and no allocation in the step path.

use super::*;
use fmi_core::Experiment;
use fmi_core::table::{Causality, VarType, Variable};
use octorotor::dynamics::State;
use octorotor::{FaultConfig, Plant};
use sim::fmu_names::{self, ParameterValue};
use sim::{Scenario, SimConfig};

const COMMITTED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../modelDescription/octorotor_ftc.xml"
);

fn info(resource_dir: Option<PathBuf>) -> InstantiationInfo {
    InstantiationInfo {
        instance_name: "test".into(),
        resource_location: None,
        resource_dir,
        visible: false,
    }
}

fn variable(name: &str) -> &'static Variable {
    table::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable \"{name}\" in the controller table"))
}

fn fresh() -> ControllerFmu {
    ControllerFmu::new(&info(None), interface()).unwrap()
}

fn enter(fmu: &mut ControllerFmu) {
    let exp = Experiment {
        start_time: 0.0,
        stop_time: None,
        tolerance: None,
    };
    fmu.enter_initialization(&exp, &mut Log::silent()).unwrap();
}

fn initialised(kind: ControllerKind) -> ControllerFmu {
    let mut fmu = fresh();
    fmu.set_integer(vr::CONTROLLER, kind.code()).unwrap();
    enter(&mut fmu);
    fmu.exit_initialization(&mut Log::silent()).unwrap();
    fmu
}

fn controller_outputs(fmu: &ControllerFmu) -> Vec<f64> {
    fmu_names::names(&fmu_names::CONTROLLER_OUTPUTS)
        .iter()
        .map(|n| fmu.get_real(variable(n).vr).unwrap())
        .collect()
}

fn assert_bits_equal(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(x.to_bits(), y.to_bits(), "{what}: element {i}: {x} vs {y}");
    }
}

fn init_error(fmu: &mut ControllerFmu) -> String {
    let err = fmu.exit_initialization(&mut Log::silent()).unwrap_err();
    assert_eq!(err.kind, fmi_core::ErrorKind::Invalid, "{err}");
    assert!(fmu.controller.is_none(), "nothing was initialised: {err}");
    err.message.into_owned()
}

#[test]
fn model_description_matches_the_committed_file() {
    let generated = fmi2::model_description::<ControllerFmu>().unwrap();
    let committed = std::fs::read_to_string(COMMITTED).unwrap_or_default();
    assert!(
        generated == committed,
        "modelDescription/octorotor_ftc.xml differs from the variable table; regenerate it \
         with `cargo xtask fmus --update-model-descriptions` and commit it"
    );
}

#[test]
fn table_start_values_are_the_library_defaults() {
    let fmu = fresh();
    assert_eq!(fmu.kind().unwrap(), ControllerKind::Proposed);
    assert_eq!(fmu.params().unwrap(), PlantParams::default());
    assert_eq!(fmu.tunables(), Tunables::default());
    assert!(!fmu.boolean(vr::ALLOW_GAINS_MISMATCH));
    assert_eq!(fmu.get_string(vr::GAINS_FILE).unwrap(), "");
}

#[test]
fn the_native_trace_columns_are_the_controller_outputs_in_value_reference_order() {
    let outputs: Vec<&str> = table::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.name)
        .collect();
    assert_eq!(fmu_names::names(&fmu_names::CONTROLLER_OUTPUTS), outputs);
}

#[test]
fn the_plant_parameters_it_takes_carry_the_plant_fmus_names_and_types() {
    // Which rows the controller takes is the interface's (`fmu_interface`'s physical rows, whose
    // own test names the ones it leaves out); here: each it takes is the plant's, as the plant
    // declares it, and is in this FMU's table that way.
    let plant = fmu_names::physical_parameters(&PlantParams::default());
    let taken = fmu_names::controller_physical_parameters(&PlantParams::default());
    assert!(!taken.is_empty());
    for (name, value) in taken {
        assert!(
            plant.contains(&(name.clone(), value)),
            "{name} = {value:?} is not a plant parameter of that name, type and default"
        );
        let v = variable(&name);
        assert_eq!(v.causality, Causality::Parameter, "{name}");
        match value {
            ParameterValue::Real(x) => {
                assert_eq!(v.ty, VarType::Real, "{name}");
                assert_eq!(v.start, Some(fmi_core::Start::Real(x)), "{name}");
            }
            ParameterValue::Integer(i) => {
                assert_eq!(v.ty, VarType::Integer, "{name}");
                assert_eq!(v.start, Some(fmi_core::Start::Integer(i)), "{name}");
            }
        }
    }
}

#[test]
fn before_its_first_step_it_outputs_hover_on_every_rotor_and_zeros_elsewhere() {
    let mut fmu = fresh();
    fmu.set_real(vr::M, 1.8).unwrap();
    fmu.set_boolean(vr::ALLOW_GAINS_MISMATCH, true).unwrap();
    enter(&mut fmu);
    let hover = PlantParams {
        m: 1.8,
        ..Default::default()
    }
    .hover_speed();
    for stage in ["initialization mode", "after initialization"] {
        let out = controller_outputs(&fmu);
        assert!(out[..8].iter().all(|w| *w == hover), "{stage}: {out:?}");
        assert!(out[8..].iter().all(|x| *x == 0.0), "{stage}: {out:?}");
        fmu.exit_initialization(&mut Log::silent()).unwrap();
    }
}

#[test]
fn outputs_change_only_inside_the_step() {
    // The nominal law acts on the raw measurements, so a new y shows in the very next step.
    let mut fmu = initialised(ControllerKind::Nominal);
    fmu.do_step(0.0, 1e-3, &mut Log::silent()).unwrap();
    let before = controller_outputs(&fmu);
    fmu.set_real(vr::Y + 2, 0.5).unwrap();
    fmu.set_real(vr::Y + 8, -0.3).unwrap();
    assert_bits_equal(
        &controller_outputs(&fmu),
        &before,
        "outputs after setting y",
    );
    fmu.do_step(1e-3, 1e-3, &mut Log::silent()).unwrap();
    assert_ne!(controller_outputs(&fmu), before);
}

/// The controller FMU's model driving the native plant reproduces `sim::simulate` exactly, for
/// every controller code.
#[test]
fn closed_loop_through_the_fmu_model_matches_the_native_loop_bit_for_bit() {
    let scenario = Scenario::ActuatorSensor;
    for kind in ControllerKind::ALL {
        let config = SimConfig {
            duration: 6.0,
            ..SimConfig::new(scenario, kind, Gains::bundled())
        };
        let native = sim::simulate(&config).unwrap();
        let mut plant = Plant::new(
            PlantParams::default(),
            scenario.faults(),
            State::zeros(),
            0.0,
        )
        .unwrap();
        let mut fmu = initialised(kind);
        let h = config.step;
        let mut log = Log::silent();
        for (k, sample) in native.samples.iter().enumerate() {
            let t = k as f64 * h;
            let y = plant.outputs().y;
            for (i, v) in y.iter().enumerate() {
                fmu.set_real(vr::Y + i as u32, *v).unwrap();
            }
            fmu.do_step(t, h, &mut log).unwrap();
            let mut expected = Vec::new();
            fmu_names::controller_output_values(&sample.controller, &mut expected);
            let got = controller_outputs(&fmu);
            assert_bits_equal(&got, &expected, &format!("{kind}: outputs at step {k}"));
            let omega: [f64; 8] = std::array::from_fn(|i| got[i]);
            plant.set_rotor_commands(&omega.into());
            plant.step(t, h).unwrap();
        }
    }
}

#[test]
fn with_the_builtin_reference_off_it_tracks_the_ref_inputs() {
    let mut fmu = fresh();
    fmu.set_boolean(vr::USE_BUILTIN_REFERENCE, false).unwrap();
    fmu.set_real(vr::REF + 2, 1.0).unwrap();
    enter(&mut fmu);
    fmu.exit_initialization(&mut Log::silent()).unwrap();
    fmu.do_step(0.0, 1e-3, &mut Log::silent()).unwrap();
    // The command filter starts at its input's first value: z_r = 1 m at once.
    assert_eq!(fmu.get_real(vr::X_REF).unwrap(), 1.0);
    let mut builtin = initialised(ControllerKind::Proposed);
    builtin.do_step(0.0, 1e-3, &mut Log::silent()).unwrap();
    assert_eq!(builtin.get_real(vr::X_REF).unwrap(), 0.0);
}

#[test]
fn bad_parameters_are_refused_at_initialization_by_name() {
    for (name, value, expected) in [
        ("m", -1.0, "`m`"),
        ("Omega_max", 100.0, "`Omega_max`"),
        ("rho_p", 0.0, "`rho_p`"),
        ("filter_zeta", 0.0, "`filter_zeta`"),
        ("a_f", f64::NAN, "`a_f`"),
    ] {
        let mut fmu = fresh();
        fmu.set_real(variable(name).vr, value).unwrap();
        let message = init_error(&mut fmu);
        assert!(message.contains(expected), "{name}: {message}");
    }
    let mut fmu = fresh();
    fmu.set_integer(vr::CONTROLLER, 7).unwrap();
    assert!(init_error(&mut fmu).contains("`controller`"));
    let mut fmu = fresh();
    fmu.set_integer(vr::GEOMETRY, -1).unwrap();
    assert!(init_error(&mut fmu).contains("`geometry`"));
}

#[test]
fn gains_made_for_another_plant_are_refused_unless_allowed() {
    let mut fmu = fresh();
    fmu.set_real(vr::M, 1.8).unwrap();
    let message = init_error(&mut fmu);
    assert!(
        message.contains("gains compiled into the binary") && message.contains("m = 1.8"),
        "{message}"
    );
    fmu.set_boolean(vr::ALLOW_GAINS_MISMATCH, true).unwrap();
    fmu.exit_initialization(&mut Log::silent()).unwrap();
    let warnings = fmu.controller.as_ref().unwrap().warnings();
    assert!(warnings.iter().any(|w| w.starts_with("uncertified")));
}

#[test]
fn a_gains_file_is_read_from_gains_file_or_the_resources_and_its_errors_name_it() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.toml");
    std::fs::write(&good, ftc::gains::DEFAULT_GAINS_TOML).unwrap();
    let mut fmu = fresh();
    fmu.set_string(vr::GAINS_FILE, good.to_str().unwrap())
        .unwrap();
    fmu.exit_initialization(&mut Log::silent()).unwrap();

    let mut fmu = fresh();
    let missing = dir.path().join("missing.toml");
    fmu.set_string(vr::GAINS_FILE, missing.to_str().unwrap())
        .unwrap();
    assert!(init_error(&mut fmu).contains("gains_file = \""));

    // A malformed F: the message names the file and the field.
    let broken = dir.path().join("broken.toml");
    let text = ftc::gains::DEFAULT_GAINS_TOML.replacen("F = [", "F = [[1.0], ", 1);
    assert_ne!(text, ftc::gains::DEFAULT_GAINS_TOML);
    std::fs::write(&broken, text).unwrap();
    let uri = format!("file://{}", broken.display());
    let mut fmu = fresh();
    fmu.set_string(vr::GAINS_FILE, &uri).unwrap();
    let message = init_error(&mut fmu);
    assert!(
        message.contains("gains_file") && message.contains("`F`"),
        "{message}"
    );

    // An empty gains_file reads resources/gains.toml: a broken one there is an error naming it.
    let resources = dir.path().join("resources");
    std::fs::create_dir(&resources).unwrap();
    std::fs::copy(&broken, resources.join(RESOURCE_GAINS)).unwrap();
    let mut fmu = ControllerFmu::new(&info(Some(resources.clone())), interface()).unwrap();
    let message = init_error(&mut fmu);
    assert!(message.contains("bundled gains file"), "{message}");
    // An unreadable resources directory falls back to the compiled-in gains.
    let mut fmu = ControllerFmu::new(&info(Some(dir.path().join("nowhere"))), interface()).unwrap();
    fmu.exit_initialization(&mut Log::silent()).unwrap();
}

#[test]
fn the_envelope_and_the_gains_source_are_asked_of_the_fmu_in_initialization_mode_and_after() {
    use fmu_interface::controller::ENVELOPE_FIELDS;
    let envelope = |fmu: &ControllerFmu| -> Vec<f64> {
        (0..ENVELOPE_FIELDS.len())
            .map(|i| fmu.get_real(vr::ENVELOPE + i as u32).unwrap())
            .collect()
    };
    let bundled = Gains::bundled().envelope;
    let bundled = [
        bundled.angle_max,
        bundled.rate_max,
        bundled.thrust_ratio_min,
        bundled.thrust_ratio_max,
        bundled.safety_factor,
    ];
    // A gains file whose envelope is not the bundled one: what the FMU reports is the file's.
    let dir = tempfile::tempdir().unwrap();
    let mut gains = Gains::bundled();
    gains.envelope.angle_max = 0.125;
    gains.envelope.rate_max = 0.75;
    let file = dir.path().join("narrow.toml");
    std::fs::write(&file, gains.to_toml_string()).unwrap();
    let mut fmu = fresh();
    assert_eq!(fmu.get_string(vr::GAINS_SOURCE).unwrap(), "compiled");
    assert_eq!(envelope(&fmu), bundled);
    fmu.set_string(vr::GAINS_FILE, file.to_str().unwrap())
        .unwrap();
    fmu.set_boolean(vr::ALLOW_GAINS_MISMATCH, true).unwrap();
    let narrow = [0.125, 0.75, bundled[2], bundled[3], bundled[4]];
    assert_eq!(envelope(&fmu), narrow, "initialization mode");
    assert_eq!(fmu.get_string(vr::GAINS_SOURCE).unwrap(), "gains_file");
    fmu.exit_initialization(&mut Log::silent()).unwrap();
    assert_eq!(envelope(&fmu), narrow, "after initialization");
    assert_eq!(fmu.get_string(vr::GAINS_SOURCE).unwrap(), "gains_file");
    // It survives a saved and restored state.
    let mut saved = Vec::new();
    fmu.save_state(&mut saved);
    let mut other = fresh();
    other.restore_state(&saved).unwrap();
    assert_eq!(envelope(&other), narrow);
    assert_eq!(other.get_string(vr::GAINS_SOURCE).unwrap(), "gains_file");
    // The FMU's own resources/gains.toml.
    let resources = dir.path().join("resources");
    std::fs::create_dir(&resources).unwrap();
    std::fs::copy(&file, resources.join(RESOURCE_GAINS)).unwrap();
    let mut fmu = ControllerFmu::new(&info(Some(resources)), interface()).unwrap();
    fmu.set_boolean(vr::ALLOW_GAINS_MISMATCH, true).unwrap();
    fmu.exit_initialization(&mut Log::silent()).unwrap();
    assert_eq!(envelope(&fmu), narrow);
    assert_eq!(fmu.get_string(vr::GAINS_SOURCE).unwrap(), "resources");
}

#[test]
fn a_restored_state_continues_bit_identically_in_a_new_instance() {
    let mut fmu = initialised(ControllerKind::Proposed);
    let mut plant = Plant::new(
        PlantParams::default(),
        FaultConfig::default(),
        State::zeros(),
        0.0,
    )
    .unwrap();
    let h = 1e-3;
    let run = |fmu: &mut ControllerFmu, plant: &mut Plant, from: usize, to: usize| {
        for k in from..to {
            let t = k as f64 * h;
            for (i, v) in plant.outputs().y.iter().enumerate() {
                fmu.set_real(vr::Y + i as u32, *v).unwrap();
            }
            fmu.do_step(t, h, &mut Log::silent()).unwrap();
            let omega: [f64; 8] =
                std::array::from_fn(|i| fmu.get_real(vr::OMEGA_CMD + i as u32).unwrap());
            plant.set_rotor_commands(&omega.into());
            plant.step(t, h).unwrap();
        }
        controller_outputs(fmu)
    };
    run(&mut fmu, &mut plant, 0, 1500);
    let mut saved = Vec::new();
    fmu.save_state(&mut saved);
    let plant_saved = plant.clone();
    let first = run(&mut fmu, &mut plant, 1500, 2500);
    let mut other = fresh();
    other.restore_state(&saved).unwrap();
    let mut plant = plant_saved;
    assert_bits_equal(&run(&mut other, &mut plant, 1500, 2500), &first, "restored");
    let before = controller_outputs(&fmu);
    assert!(fmu.restore_state(&saved[..saved.len() / 2]).is_err());
    assert_bits_equal(
        &controller_outputs(&fmu),
        &before,
        "after a rejected restore",
    );
}

mod allocation {
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::cell::Cell;

    struct Counting;

    thread_local! {
        static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
    }

    unsafe impl GlobalAlloc for Counting {
        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            ALLOCATIONS.with(|c| c.set(c.get() + 1));
            unsafe { System.alloc(layout) }
        }
        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            unsafe { System.dealloc(ptr, layout) }
        }
        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
            ALLOCATIONS.with(|c| c.set(c.get() + 1));
            unsafe { System.realloc(ptr, layout, size) }
        }
    }

    #[global_allocator]
    static GLOBAL: Counting = Counting;

    pub fn count() -> usize {
        ALLOCATIONS.with(|c| c.get())
    }
}

/// Through the exported C functions, for every controller code: no heap allocation per step.
#[test]
fn do_step_get_real_and_set_real_do_not_allocate() {
    use crate::fmi2_export::*;
    use fmi2::types::*;
    let callbacks = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let guid = std::ffi::CString::new(fmi2::guid::<ControllerFmu>()).unwrap();
    let outputs: Vec<u32> = table::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.vr)
        .collect();
    let mut values = vec![0.0; outputs.len()];
    for kind in ControllerKind::ALL {
        unsafe {
            let c = fmi2Instantiate(
                c"alloc".as_ptr(),
                fmi2Type::CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                fmi2False,
                fmi2False,
            );
            assert!(!c.is_null());
            let code = kind.code();
            assert_eq!(fmi2SetInteger(c, &vr::CONTROLLER, 1, &code), fmi2Status::OK);
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status::OK);
            assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
            assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
            let before = allocation::count();
            for k in 0..1000 {
                let mut y = [0.0; 12];
                y[2] = 1e-4 * k as f64;
                y[3] = 1e-3 * ((k as f64) * 0.01).sin();
                let set = fmi2SetReal(c, table::Y_VRS.as_ptr(), 12, y.as_ptr());
                assert_eq!(set, fmi2Status::OK);
                let step = fmi2DoStep(c, k as f64 * 1e-3, 1e-3, fmi2True);
                assert_eq!(step, fmi2Status::OK);
                let get = fmi2GetReal(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr());
                assert_eq!(get, fmi2Status::OK);
            }
            assert_eq!(
                allocation::count() - before,
                0,
                "{kind}: allocations in the step loop"
            );
            fmi2FreeInstance(c);
        }
        assert!(values.iter().all(|v| v.is_finite()), "{kind}");
    }
}

#[test]
fn the_fast_finite_check_sees_a_non_finite_value_in_every_output() {
    let mut fmu = initialised(ControllerKind::Proposed);
    assert_eq!(fresh().outputs_finite(), None);
    fmu.do_step(0.0, 1e-3, &mut Log::silent()).unwrap();
    assert_eq!(fmu.outputs_finite(), Some(true));
    let mut values = Vec::new();
    fmu_names::controller_output_values(fmu.controller.as_ref().unwrap().outputs(), &mut values);
    assert_eq!(values.len(), 43);
    for i in 0..values.len() {
        for bad in [f64::NAN, f64::NEG_INFINITY] {
            let mut v = values.clone();
            v[i] = bad;
            let outputs = fmu_names::controller_outputs_from_values(&v).unwrap();
            assert!(!outputs.is_finite(), "output {i} = {bad} not seen");
        }
    }
}

#[test]
fn the_bulk_read_gives_what_reading_each_value_gives() {
    let mut fmu = initialised(ControllerKind::Proposed);
    fmu.do_step(0.0, 1e-3, &mut Log::silent()).unwrap();
    let outputs: Vec<u32> = fmu_names::names(&fmu_names::CONTROLLER_OUTPUTS)
        .iter()
        .map(|n| variable(n).vr)
        .collect();
    let mut bulk = vec![0.0; outputs.len()];
    assert!(fmu.get_reals(&outputs, &mut bulk).unwrap());
    let each: Vec<f64> = outputs
        .iter()
        .map(|&vr| fmu.get_real(vr).unwrap())
        .collect();
    assert_bits_equal(&bulk, &each, "outputs");
    let mixed = [outputs[0], variable("y[1]").vr];
    assert!(!fmu.get_reals(&mixed, &mut [0.0; 2]).unwrap());
    assert!(!fresh().get_reals(&outputs, &mut bulk).unwrap());
}

#[test]
fn whole_arrays_read_and_write_what_each_value_gives() {
    let mut fmu = initialised(ControllerKind::Proposed);
    fmu.do_step(0.0, 1e-3, &mut Log::silent()).unwrap();
    let runs = fmi_core::conformance::check_real_runs(&mut fmu).unwrap();
    // Omega_cmd, u, fa_hat, fs_hat, x_hat, delta, att_cmd, x_ref read whole; y and ref written.
    assert_eq!((runs.read_whole, runs.written_whole), (8, 2));
    // Before initialization the layer reads the outputs value by value.
    let before = fmi_core::conformance::check_real_runs(&mut fresh()).unwrap();
    assert_eq!((before.read_whole, before.written_whole), (0, 2));
}

/// The FMU's interface (what the layer hands `new`).
fn interface() -> &'static fmi_core::Interface {
    fmi_core::interface::<ControllerFmu>().unwrap()
}
