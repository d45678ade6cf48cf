//! Unit tests of the plant FMU's model: the table against the committed modelDescription.xml
//! and the library defaults, the name mapping of `sim::fmu_names`, validation, the step against
//! the native loop, FMUstate, and no allocation in the step path.

use super::*;
use fmi_core::table::{Causality, VarType, Variable};
use ftc::reference::paper_reference;
use ftc::{Controller, ControllerConfig, ControllerInputs, ControllerKind, Gains, Tunables};
use sim::fmu_names::{self, ParameterValue};
use sim::{Scenario, SimConfig};

const COMMITTED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../modelDescription/octorotor_plant.xml"
);

fn info() -> InstantiationInfo {
    InstantiationInfo {
        instance_name: "test".into(),
        resource_location: None,
        resource_dir: None,
        visible: false,
    }
}

fn variable(name: &str) -> &'static Variable {
    table::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable \"{name}\" in the plant table"))
}

fn set(fmu: &mut PlantFmu, name: &str, value: ParameterValue) {
    let v = variable(name);
    match value {
        ParameterValue::Real(x) => fmu.set_real(v.vr, x).unwrap(),
        ParameterValue::Integer(i) => fmu.set_integer(v.vr, i).unwrap(),
    }
}

fn initialised(parameters: &[(String, ParameterValue)]) -> PlantFmu {
    let mut fmu = PlantFmu::new(&info(), interface()).unwrap();
    for (name, value) in parameters {
        set(&mut fmu, name, *value);
    }
    let mut log = Log::silent();
    let exp = Experiment {
        start_time: 0.0,
        stop_time: None,
        tolerance: None,
    };
    fmu.enter_initialization(&exp, &mut log).unwrap();
    fmu.exit_initialization(&mut log).unwrap();
    fmu
}

fn plant_outputs(fmu: &PlantFmu) -> Vec<f64> {
    fmu_names::names(&fmu_names::PLANT_OUTPUTS)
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

#[test]
fn model_description_matches_the_committed_file() {
    let generated = fmi2::model_description::<PlantFmu>().unwrap();
    let committed = std::fs::read_to_string(COMMITTED).unwrap_or_default();
    assert!(
        generated == committed,
        "modelDescription/octorotor_plant.xml differs from the variable table; regenerate it \
         with `cargo xtask fmus --update-model-descriptions` and commit it"
    );
}

#[test]
fn table_start_values_are_the_library_defaults() {
    let fmu = PlantFmu::new(&info(), interface()).unwrap();
    assert_eq!(fmu.params().unwrap(), PlantParams::default());
    assert_eq!(fmu.faults().unwrap(), FaultConfig::default());
    assert_eq!(fmu.x0(), State::zeros());
    assert_eq!(
        table::HOVER_SPEED.to_bits(),
        PlantParams::default().hover_speed().to_bits(),
        "Omega's start value is the default hover speed"
    );
}

#[test]
fn every_scenario_parameter_is_a_plant_parameter_of_its_type_and_every_parameter_is_mapped() {
    let parameters: Vec<&Variable> = table::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .collect();
    for scenario in Scenario::ALL {
        let mapped = scenario.plant_parameters();
        for (name, value) in &mapped {
            let v = variable(name);
            assert_eq!(v.causality, Causality::Parameter, "{scenario}: {name}");
            let ty = match value {
                ParameterValue::Real(_) => VarType::Real,
                ParameterValue::Integer(_) => VarType::Integer,
            };
            assert_eq!(v.ty, ty, "{scenario}: {name}");
        }
        for v in &parameters {
            assert!(
                mapped.iter().any(|(n, _)| n == v.name),
                "{scenario}: the plant parameter {} is not produced by Scenario::plant_parameters",
                v.name
            );
        }
    }
}

#[test]
fn the_native_trace_columns_are_the_plant_outputs_in_value_reference_order() {
    let outputs: Vec<&str> = table::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.name)
        .collect();
    assert_eq!(fmu_names::names(&fmu_names::PLANT_OUTPUTS), outputs);
}

#[test]
fn bad_parameters_are_refused_at_initialization_by_name() {
    // The table's bounds already stop most of these at fmi2SetReal; these reach the model's own
    // validation (a master that bypasses the bounds, or a limit the table cannot express).
    for (name, value, expected) in [
        ("m", -1.0, "`m`"),
        ("loe[1]", 1.5, "`loe[1]`"),
        ("Omega_max", 400.0, "`Omega_max`"),
        ("gust_tau", 0.0, "`gust_tau`"),
        ("x0[5]", f64::INFINITY, "`x0[5]`"),
    ] {
        let mut fmu = PlantFmu::new(&info(), interface()).unwrap();
        set(&mut fmu, name, ParameterValue::Real(value));
        let err = fmu.exit_initialization(&mut Log::silent()).unwrap_err();
        assert_eq!(err.kind, fmi_core::ErrorKind::Invalid, "{name}");
        assert!(err.message.contains(expected), "{name}: {err}");
        assert!(fmu.plant.is_none(), "{name}: nothing was initialised");
    }
    let mut fmu = PlantFmu::new(&info(), interface()).unwrap();
    set(&mut fmu, "geometry", ParameterValue::Integer(3)); // 0–2 are geometries
    let err = fmu.exit_initialization(&mut Log::silent()).unwrap_err();
    assert!(err.message.contains("`geometry`"), "{err}");
}

#[test]
fn outputs_do_not_feed_through_from_the_rotor_commands() {
    let mut fmu = initialised(&[]);
    let before = plant_outputs(&fmu);
    for i in 0..8 {
        fmu.set_real(vr::OMEGA + i, 700.0).unwrap();
    }
    assert_bits_equal(&plant_outputs(&fmu), &before, "outputs after setting Omega");
    fmu.do_step(0.0, 1e-3, &mut Log::silent()).unwrap();
    assert_eq!(fmu.get_real(vr::OMEGA_ACTUAL).unwrap(), 700.0);
}

/// The plant FMU's model driven by the native controller reproduces `sim::simulate` exactly.
#[test]
fn closed_loop_through_the_fmu_model_matches_the_native_loop_bit_for_bit() {
    let scenario = Scenario::ActuatorSensor;
    let config = SimConfig {
        duration: 6.0,
        ..SimConfig::new(scenario, ControllerKind::Proposed, Gains::bundled())
    };
    let native = sim::simulate(&config).unwrap();
    let mut fmu = initialised(&scenario.plant_parameters());
    let mut controller = Controller::new(ControllerConfig {
        kind: ControllerKind::Proposed,
        params: PlantParams::default(),
        gains: Gains::bundled(),
        tunables: Tunables::default(),
        allow_gains_mismatch: false,
    })
    .unwrap();
    let h = config.step;
    let mut log = Log::silent();
    for (k, sample) in native.samples.iter().enumerate() {
        let t = k as f64 * h;
        let mut expected = Vec::new();
        fmu_names::plant_output_values(&sample.plant, &mut expected);
        let got = plant_outputs(&fmu);
        assert_bits_equal(&got, &expected, &format!("plant outputs at step {k}"));
        let inputs = ControllerInputs {
            y: sample.plant.y,
            reference: paper_reference(t),
        };
        let out = *controller.step(t, h, &inputs).unwrap();
        for (i, w) in out.omega_cmd.iter().enumerate() {
            fmu.set_real(vr::OMEGA + i as u32, *w).unwrap();
        }
        fmu.do_step(t, h, &mut log).unwrap();
    }
}

#[test]
fn a_restored_state_continues_bit_identically_and_a_corrupt_one_changes_nothing() {
    let mut parameters = Scenario::NoisyActuatorSensor.plant_parameters();
    parameters.push(("gust_std[1]".into(), ParameterValue::Real(0.3)));
    let mut fmu = initialised(&parameters);
    let mut log = Log::silent();
    let h = 1e-3;
    for i in 0..8 {
        fmu.set_real(vr::OMEGA + i, 455.0 + i as f64).unwrap();
    }
    for k in 0..100 {
        fmu.do_step(k as f64 * h, h, &mut log).unwrap();
    }
    let mut saved = Vec::new();
    fmu.save_state(&mut saved);
    let run = |fmu: &mut PlantFmu| {
        for k in 100..300 {
            fmu.do_step(k as f64 * h, h, &mut Log::silent()).unwrap();
        }
        plant_outputs(fmu)
    };
    let first = run(&mut fmu);
    let mut other = PlantFmu::new(&info(), interface()).unwrap();
    other.restore_state(&saved).unwrap();
    assert_bits_equal(&run(&mut other), &first, "restored in a new instance");
    let before = plant_outputs(&fmu);
    assert!(fmu.restore_state(&saved[..saved.len() - 8]).is_err());
    assert_bits_equal(&plant_outputs(&fmu), &before, "after a rejected restore");
}

/// A counting allocator for the whole unit-test binary; counts per thread, so other tests
/// running in parallel do not disturb the count.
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

/// Through the exported C functions, as a master calls them: no heap allocation per step.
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
    let guid = std::ffi::CString::new(fmi2::guid::<PlantFmu>()).unwrap();
    let outputs: Vec<u32> = table::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.vr)
        .collect();
    let omega: Vec<u32> = (0..8).map(|i| vr::OMEGA + i).collect();
    let mut values = vec![0.0; outputs.len()];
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
        let noise = variable("noise_std[3]").vr;
        assert_eq!(fmi2SetReal(c, &noise, 1, &0.01), fmi2Status::OK);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status::OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
        let before = allocation::count();
        for k in 0..2000 {
            let command = [450.0 + (k % 7) as f64; 8];
            let set = fmi2SetReal(c, omega.as_ptr(), 8, command.as_ptr());
            assert_eq!(set, fmi2Status::OK);
            let step = fmi2DoStep(c, k as f64 * 1e-3, 1e-3, fmi2True);
            assert_eq!(step, fmi2Status::OK);
            let get = fmi2GetReal(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr());
            assert_eq!(get, fmi2Status::OK);
        }
        assert_eq!(
            allocation::count() - before,
            0,
            "allocations in the step loop"
        );
        fmi2FreeInstance(c);
    }
    assert!(values.iter().all(|v| v.is_finite()));
}

#[test]
fn the_fast_finite_check_sees_a_non_finite_value_in_every_output() {
    let fmu = initialised(&Scenario::Actuator.plant_parameters());
    assert_eq!(fmu.outputs_finite(), Some(true));
    assert_eq!(
        PlantFmu::new(&info(), interface())
            .unwrap()
            .outputs_finite(),
        None
    );
    let mut values = Vec::new();
    fmu_names::plant_output_values(&fmu.outputs, &mut values);
    assert_eq!(values.len(), 49);
    for i in 0..values.len() {
        for bad in [f64::NAN, f64::INFINITY] {
            let mut v = values.clone();
            v[i] = bad;
            let outputs = fmu_names::plant_outputs_from_values(&v).unwrap();
            assert!(!outputs.is_finite(), "output {i} = {bad} not seen");
        }
    }
}

#[test]
fn the_bulk_read_gives_what_reading_each_value_gives() {
    let mut fmu = initialised(&Scenario::ActuatorSensor.plant_parameters());
    fmu.do_step(0.0, 1e-3, &mut Log::silent()).unwrap();
    let outputs: Vec<u32> = fmu_names::names(&fmu_names::PLANT_OUTPUTS)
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
    // A parameter among them: left to the layer.
    let mixed = [outputs[0], variable("m").vr];
    assert!(!fmu.get_reals(&mixed, &mut [0.0; 2]).unwrap());
    assert!(
        !PlantFmu::new(&info(), interface())
            .unwrap()
            .get_reals(&outputs, &mut bulk)
            .unwrap()
    );
}

#[test]
fn whole_arrays_read_and_write_what_each_value_gives() {
    let mut fmu = initialised(&Scenario::ActuatorSensor.plant_parameters());
    fmu.do_step(0.0, 1e-3, &mut Log::silent()).unwrap();
    let runs = fmi_core::conformance::check_real_runs(&mut fmu).unwrap();
    // y, x_true, fa_true, fs_true, Omega_actual read whole; Omega and the 13 parameter arrays
    // (x0, loe, …, gust_std) written whole.
    assert_eq!((runs.read_whole, runs.written_whole), (5, 14));
    // Before initialization the layer reads the outputs value by value.
    let before =
        fmi_core::conformance::check_real_runs(&mut PlantFmu::new(&info(), interface()).unwrap())
            .unwrap();
    assert_eq!((before.read_whole, before.written_whole), (0, 14));
}

/// The FMU's interface (what the layer hands `new`).
fn interface() -> &'static fmi_core::Interface {
    fmi_core::interface::<PlantFmu>().unwrap()
}
