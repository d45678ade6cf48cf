//! Drives the hand-written C FMU (tests/c_fmu/lag.c) through the importer.

mod common;

use std::sync::{Arc, Mutex};

use common::{LAG_XML, Variant, lag_fmu, lag_response, package};
use fmi2_import::{
    Causality, Echo, Error, Fmu, Instance, InstanceOptions, LogMessage, Outcome, Status, VarType,
};

struct Vrs {
    u: u32,
    y: u32,
    tau: u32,
    k: u32,
    x0: u32,
    steps: u32,
    hold: u32,
    label: u32,
}

fn vrs(fmu: &Fmu) -> Vrs {
    let md = fmu.description();
    Vrs {
        u: md.vr_real("u").unwrap(),
        y: md.vr_real("y").unwrap(),
        tau: md.vr_real("T").unwrap(),
        k: md.vr_real("k").unwrap(),
        x0: md.vr_real("x0").unwrap(),
        steps: md.vr_integer("steps").unwrap(),
        hold: md.vr_boolean("hold").unwrap(),
        label: md.vr_string("label").unwrap(),
    }
}

/// Instantiated, parameters set, initialized at t = 0 (optionally with a stop time).
fn ready(fmu: &Fmu, name: &str, params: [f64; 3], stop: Option<f64>) -> Instance {
    let v = vrs(fmu);
    let mut s = fmu.instantiate(name).unwrap();
    s.setup_experiment(None, 0.0, stop).unwrap();
    s.set_real(&[v.tau, v.k, v.x0], &params).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    s
}

fn y_of(s: &Instance, y: u32) -> f64 {
    let mut out = [f64::NAN];
    s.get_real(&[y], &mut out).unwrap();
    out[0]
}

#[test]
fn description_of_the_c_fmu_is_typed() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let md = fmu.description();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "lag");
    assert_eq!(md.co_simulation.model_identifier, "lag");
    assert!(md.co_simulation.can_get_and_set_fmu_state);
    assert!(md.co_simulation.can_serialize_fmu_state);
    assert!(!md.has_model_exchange);
    assert_eq!(md.default_experiment.unwrap().step_size, Some(0.01));
    assert_eq!(md.variables.len(), 9);
    assert_eq!(md.variable("T").unwrap().unit(), Some("s"));
    let outputs: Vec<_> = md.outputs().map(|v| v.name.as_str()).collect();
    assert_eq!(outputs, ["y", "steps"]);
    let inputs: Vec<_> = md
        .variables_with(Causality::Input)
        .map(|v| (v.name.as_str(), v.var_type()))
        .collect();
    assert_eq!(inputs, [("u", VarType::Real), ("hold", VarType::Boolean)]);
    assert_eq!(fmu.version(), "2.0");
    assert_eq!(fmu.types_platform(), "default");
}

#[test]
fn output_follows_the_analytic_step_response() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let v = vrs(&fmu);
    let (tau, k, x0) = (0.5, 2.0, 0.25);
    let mut s = ready(&fmu, "lag1", [tau, k, x0], Some(3.0));
    assert_eq!(y_of(&s, v.y), x0);

    // u = 1 on [0, 1), u = -0.5 on [1, 3]: 300 steps of 10 ms.
    let h = 0.01;
    let mut t = 0.0;
    let mut y = [0.0];
    let mut worst: f64 = 0.0;
    for n in 0..300 {
        let u = if n < 100 { 1.0 } else { -0.5 };
        s.set_real(&[v.u], &[u]).unwrap();
        assert_eq!(s.do_step(t, h).unwrap(), Outcome::Ok);
        t += h;
        s.get_real(&[v.y], &mut y).unwrap();
        let exact = if n < 100 {
            lag_response(k, tau, 1.0, x0, (n + 1) as f64 * h)
        } else {
            let y1 = lag_response(k, tau, 1.0, x0, 1.0);
            lag_response(k, tau, -0.5, y1, (n - 99) as f64 * h)
        };
        worst = worst.max((y[0] - exact).abs());
    }
    assert!(worst < 1e-12, "max |y - analytic| = {worst:e}");
    // Four time constants after the input changed, y is near k·u = -1.
    assert!((y[0] + 1.0).abs() < 0.06, "y(3) = {}", y[0]);

    let mut steps = [0];
    s.get_integer(&[v.steps], &mut steps).unwrap();
    assert_eq!(steps, [300]);
    s.terminate().unwrap();
}

#[test]
fn warning_is_ok_and_keeps_the_message() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let v = vrs(&fmu);
    let mut s = ready(&fmu, "warn", [0.5, 2.0, 0.0], None);
    s.take_messages();
    let outcome = s.set_real(&[v.u], &[50.0]).unwrap();
    assert_eq!(outcome, Outcome::Warning);
    assert!(outcome.is_warning());
    let mut u = [0.0];
    s.get_real(&[v.u], &mut u).unwrap();
    assert_eq!(u, [10.0], "clamped to u_max");
    let messages = s.take_messages();
    assert_eq!(messages.len(), 1, "{messages:?}");
    assert_eq!(messages[0].status, Status::Warning);
    assert_eq!(
        messages[0].message,
        "fmi2SetReal: u = 50 clamped to +/-u_max = 10"
    );
}

#[test]
fn fmi2_error_carries_the_fmus_formatted_message() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let v = vrs(&fmu);
    let mut s = ready(&fmu, "bad_step", [0.5, 2.0, 0.0], None);
    let err = s.do_step(0.0, -0.1).unwrap_err();
    assert_eq!(err.function, "fmi2DoStep");
    assert_eq!(err.status, Status::Error);
    assert!(err.is_error() && !err.is_discard() && !err.is_fatal());
    assert_eq!(err.instance, "bad_step");
    assert_eq!(err.messages.len(), 1, "{err}");
    assert_eq!(
        err.messages[0].message,
        "fmi2DoStep: communicationStepSize must be > 0 (got -0.1 at t = 0)"
    );
    assert_eq!(err.messages[0].category, "logStatusError");
    let text = err.to_string();
    assert!(
        text.starts_with("fmi2DoStep returned fmi2Error (instance `bad_step`): [logStatusError]"),
        "{text}"
    );
    // A bad argument leaves the state unchanged: stepping on works.
    s.set_real(&[v.u], &[1.0]).unwrap();
    s.do_step(0.0, 0.1).unwrap();
    assert!((y_of(&s, v.y) - lag_response(2.0, 0.5, 1.0, 0.0, 0.1)).abs() < 1e-14);

    // The message of a later error is only that call's.
    let err = s.do_step(5.0, 0.1).unwrap_err();
    assert_eq!(err.messages.len(), 1, "{err}");
    assert!(
        err.messages[0]
            .message
            .contains("does not match the FMU time")
    );

    // Into the crate-wide error, with the message intact.
    let wrapped: Error = err.into();
    assert!(wrapped.to_string().contains("does not match the FMU time"));
}

#[test]
fn discard_is_distinguishable_from_error() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let mut s = ready(&fmu, "discard", [0.5, 2.0, 0.0], Some(0.05));
    let err = s.do_step(0.0, 0.1).unwrap_err();
    assert_eq!(err.status, Status::Discard);
    assert!(err.is_discard() && !err.is_error());
    assert!(
        err.messages[0]
            .message
            .contains("would pass stopTime = 0.05")
    );
    assert_eq!(s.last_successful_time().unwrap(), 0.0);
    assert!(!s.terminated().unwrap());
    // A step that fits is accepted.
    s.do_step(0.0, 0.05).unwrap();
    assert_eq!(s.last_successful_time().unwrap(), 0.05);
}

#[test]
fn illegal_call_sequence_and_unknown_reference_are_reported() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let mut s = fmu.instantiate("seq").unwrap();
    let err = s.do_step(0.0, 0.1).unwrap_err();
    assert!(
        err.messages[0]
            .message
            .starts_with("fmi2DoStep: Illegal call sequence"),
        "{err}"
    );
    let err = s.get_real(&[99], &mut [0.0]).unwrap_err();
    assert_eq!(err.function, "fmi2GetReal");
    assert_eq!(
        err.messages[0].message,
        "fmi2GetReal: unknown value reference 99"
    );
    let v = vrs(&fmu);
    let err = s.set_real(&[v.y], &[1.0]).unwrap_err();
    assert!(err.messages[0].message.contains("is an output"), "{err}");
}

#[test]
fn bad_parameter_fails_initialization_with_the_reason() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let v = vrs(&fmu);
    let mut s = fmu.instantiate("bad_T").unwrap();
    s.set_real(&[v.tau], &[0.0]).unwrap();
    s.enter_initialization_mode().unwrap();
    let err = s.exit_initialization_mode().unwrap_err();
    assert_eq!(err.function, "fmi2ExitInitializationMode");
    assert!(
        err.messages[0]
            .message
            .contains("time constant T must be > 0 (got 0)"),
        "{err}"
    );
    // Reset brings the defaults back and the instance can be initialized again.
    s.reset().unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    let mut tau = [0.0];
    s.get_real(&[v.tau], &mut tau).unwrap();
    assert_eq!(tau, [0.5]);
}

#[test]
fn integer_boolean_and_string_variables() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let v = vrs(&fmu);
    let mut s = fmu.instantiate("types").unwrap();
    let mut label = [String::from("stale")];
    s.get_string(&[v.label], &mut label).unwrap();
    assert_eq!(label[0], "lag");
    s.set_string(&[v.label], &["second lag"]).unwrap();
    s.get_string(&[v.label], &mut label).unwrap();
    assert_eq!(label[0], "second lag");
    assert!(matches!(
        s.set_string(&[v.label], &["a\0b"]),
        Err(Error::NulInString { .. })
    ));

    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    s.set_real(&[v.u], &[1.0]).unwrap();
    s.do_step(0.0, 0.1).unwrap();
    let y1 = y_of(&s, v.y);
    s.set_boolean(&[v.hold], &[true]).unwrap();
    let mut hold = [false];
    s.get_boolean(&[v.hold], &mut hold).unwrap();
    assert_eq!(hold, [true]);
    s.do_step(0.1, 0.1).unwrap();
    assert_eq!(y_of(&s, v.y), y1, "hold freezes the state");
    let mut steps = [0];
    s.get_integer(&[v.steps], &mut steps).unwrap();
    assert_eq!(steps, [2]);
    let err = s.set_integer(&[v.steps], &[7]).unwrap_err();
    assert!(err.messages[0].message.contains("is an output"));

    // More than one stack chunk of booleans (64) in one call.
    let many_vrs = vec![v.hold; 150];
    let mut many = vec![false; 150];
    s.get_boolean(&many_vrs, &mut many).unwrap();
    assert!(many.iter().all(|&b| b));
}

#[test]
fn fmu_state_round_trips_in_memory_and_serialized() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let v = vrs(&fmu);
    let mut s = ready(&fmu, "states", [0.5, 2.0, 0.0], None);
    s.set_real(&[v.u], &[1.0]).unwrap();
    let mut t = 0.0;
    for _ in 0..10 {
        s.do_step_with(t, 0.01, false).unwrap();
        t += 0.01;
    }
    let saved = s.get_fmu_state().unwrap();
    let t_saved = t;
    for _ in 0..10 {
        s.do_step_with(t, 0.01, false).unwrap();
        t += 0.01;
    }
    let y_after = y_of(&s, v.y);

    s.set_fmu_state(&saved).unwrap();
    let mut t = t_saved;
    for _ in 0..10 {
        s.do_step_with(t, 0.01, false).unwrap();
        t += 0.01;
    }
    assert_eq!(y_of(&s, v.y), y_after, "replay from the saved state");

    let bytes = s.serialize_fmu_state(&saved).unwrap();
    assert!(!bytes.is_empty());
    let restored = s.deserialize_fmu_state(&bytes).unwrap();
    s.set_fmu_state(&restored).unwrap();
    let exact = lag_response(2.0, 0.5, 1.0, 0.0, t_saved);
    assert!(
        (y_of(&s, v.y) - exact).abs() < 1e-14,
        "deserialized state is the saved one"
    );
    let err = s.deserialize_fmu_state(&bytes[1..]).unwrap_err();
    assert!(err.to_string().contains("fmi2DeSerializeFMUstate"), "{err}");

    // Overwrite in place, then free explicitly; the rest is freed with the instance.
    let mut moving = s.get_fmu_state().unwrap();
    s.do_step_with(t_saved, 0.01, false).unwrap();
    s.update_fmu_state(&mut moving).unwrap();
    s.free_fmu_state(moving).unwrap();

    // A state of one instance cannot be used with another.
    let mut other = ready(&fmu, "other", [0.5, 2.0, 0.0], None);
    assert!(matches!(
        other.set_fmu_state(&saved),
        Err(Error::ForeignState)
    ));
    drop(s);
    drop(other);
    // `saved` outlives its instance harmlessly: the state was freed with the instance.
    let _ = saved;
}

#[test]
fn fmu_state_calls_respect_the_capability_flags() {
    let xml = LAG_XML
        .replace(
            r#"canGetAndSetFMUstate="true""#,
            r#"canGetAndSetFMUstate="false""#,
        )
        .replace(
            r#"canSerializeFMUstate="true""#,
            r#"canSerializeFMUstate="false""#,
        );
    let fmu = Fmu::open(package(
        "lag_no_state_flags",
        Some(&xml),
        Some(Variant::NoFmuState),
    ))
    .expect("optional symbols may be absent when not claimed");
    let mut s = fmu.instantiate("flags").unwrap();
    let err = s.get_fmu_state().unwrap_err();
    assert!(
        matches!(
            err,
            Error::Unsupported {
                function: "fmi2GetFMUstate",
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("canGetAndSetFMUstate"), "{err}");
}

#[test]
fn instances_of_one_and_of_several_fmus_are_independent() {
    let a = Fmu::open(lag_fmu()).unwrap();
    // The same file opened again and a copy under another name: separate unpacked
    // directories, separately loaded binaries.
    let b = Fmu::open(lag_fmu()).unwrap();
    let copy = common::scratch().join("lag_copy.fmu");
    std::fs::copy(lag_fmu(), &copy).unwrap();
    let c = Fmu::open(&copy).unwrap();
    assert_ne!(a.unpacked_dir(), b.unpacked_dir());
    assert_ne!(a.binary_path(), c.binary_path());

    let v = vrs(&a);
    let mut slaves = vec![
        ready(&a, "a1", [0.5, 1.0, 0.0], None),
        ready(&a, "a2", [0.2, 3.0, 1.0], None),
        ready(&b, "b1", [1.0, -2.0, 0.5], None),
        ready(&c, "c1", [0.1, 0.5, -1.0], None),
    ];
    assert_eq!(a.live_instances(), 2);
    assert_eq!(b.live_instances(), 1);
    let params = [
        [0.5, 1.0, 0.0],
        [0.2, 3.0, 1.0],
        [1.0, -2.0, 0.5],
        [0.1, 0.5, -1.0],
    ];
    let mut t = 0.0;
    for _ in 0..50 {
        for s in &mut slaves {
            s.set_real(&[v.u], &[1.0]).unwrap();
            s.do_step(t, 0.02).unwrap();
        }
        t += 0.02;
    }
    for (s, [tau, k, x0]) in slaves.iter().zip(params) {
        let exact = lag_response(k, tau, 1.0, x0, t);
        assert!((y_of(s, v.y) - exact).abs() < 1e-12, "{}", s.name());
    }
    drop(slaves);
    assert_eq!(a.live_instances(), 0);
}

#[test]
fn library_and_directory_live_as_long_as_an_instance() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let dir = fmu.unpacked_dir().to_owned();
    assert!(dir.join("binaries").is_dir());
    assert!(dir.join("resources/README.txt").is_file());
    let v = vrs(&fmu);
    let mut s = ready(&fmu, "survivor", [0.5, 2.0, 0.0], None);
    drop(fmu);
    // The Fmu handle is gone; the instance still works (library loaded, dir present).
    assert!(dir.is_dir());
    s.set_real(&[v.u], &[1.0]).unwrap();
    s.do_step(0.0, 0.1).unwrap();
    assert!(y_of(&s, v.y) > 0.0);
    drop(s);
    assert!(
        !dir.exists(),
        "temporary directory removed after the last user"
    );
}

#[test]
fn instance_moves_to_another_thread() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let v = vrs(&fmu);
    let handles: Vec<_> = (0..2)
        .map(|i| {
            let mut s = ready(&fmu, &format!("thread{i}"), [0.5, 2.0, 0.0], None);
            std::thread::spawn(move || {
                s.set_real(&[v.u], &[1.0]).unwrap();
                let mut t = 0.0;
                for _ in 0..100 {
                    s.do_step(t, 0.01).unwrap();
                    t += 0.01;
                }
                y_of(&s, v.y)
            })
        })
        .collect();
    for h in handles {
        let y = h.join().unwrap();
        assert!((y - lag_response(2.0, 0.5, 1.0, 0.0, 1.0)).abs() < 1e-12);
    }
}

#[test]
fn messages_are_echoed_and_resource_location_is_a_file_uri() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let seen: Arc<Mutex<Vec<LogMessage>>> = Arc::default();
    let sink = seen.clone();
    let options = InstanceOptions {
        echo: Echo::Callback(Arc::new(move |m: &LogMessage| {
            sink.lock().unwrap().push(m.clone())
        })),
        ..InstanceOptions::default()
    };
    let mut s = fmu.instantiate_with("echo", &options).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    let seen = seen.lock().unwrap().clone();
    assert_eq!(seen, s.messages());
    assert_eq!(seen.len(), 2, "{seen:?}");
    let uri = seen[0]
        .message
        .strip_prefix("fmi2Instantiate: resources at ")
        .unwrap();
    assert_eq!(uri, fmu.resource_uri());
    let path = uri.strip_prefix("file://").unwrap();
    assert!(
        std::path::Path::new(path).join("README.txt").is_file(),
        "{uri}"
    );
    assert_eq!(seen[1].message, "initialized at t = 0 with x = 0");
    assert_eq!(seen[1].category, "logEvents");
    assert_eq!(seen[1].instance, "echo");
}

#[test]
fn logging_off_silences_information_but_not_errors() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let options = InstanceOptions {
        logging_on: false,
        ..InstanceOptions::default()
    };
    let mut s = fmu.instantiate_with("quiet", &options).unwrap();
    s.enter_initialization_mode().unwrap();
    s.exit_initialization_mode().unwrap();
    assert!(s.messages().is_empty());
    let err = s.do_step(0.0, 0.0).unwrap_err();
    assert_eq!(err.messages.len(), 1);

    let err = s.set_debug_logging(true, &["logNonsense"]).unwrap_err();
    assert!(
        err.to_string()
            .contains("unknown log category \"logNonsense\""),
        "{err}"
    );
    s.set_debug_logging(true, &["logEvents"]).unwrap();
    let options = InstanceOptions {
        categories: Some(vec!["logBogus".into()]),
        ..InstanceOptions::default()
    };
    assert!(fmu.instantiate_with("bogus", &options).is_err());
}

#[test]
fn wrong_guid_fails_instantiate_with_the_fmus_reason() {
    let xml = LAG_XML.replace("{7b8a3c1e-lag-0001-c-test-fmu}", "{another-guid}");
    let fmu = Fmu::open(package("lag_wrong_guid", Some(&xml), Some(Variant::Full))).unwrap();
    let err = fmu.instantiate("g").unwrap_err();
    let Error::Instantiate {
        instance, messages, ..
    } = &err
    else {
        panic!("{err}")
    };
    assert_eq!(instance, "g");
    assert!(
        messages[0]
            .message
            .contains("wrong GUID \"{another-guid}\""),
        "{err}"
    );
    assert!(err.to_string().contains("wrong GUID"), "{err}");
    assert_eq!(fmu.live_instances(), 0);
}

#[test]
fn unsupported_optional_calls_surface_the_fmus_error() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let s = ready(&fmu, "opt", [0.5, 2.0, 0.0], None);
    let err = s
        .get_directional_derivative(&[1], &[0], &[1.0], &mut [0.0])
        .unwrap_err();
    assert!(
        err.to_string()
            .contains("fmi2GetDirectionalDerivative is not supported by lag"),
        "{err}"
    );
}
