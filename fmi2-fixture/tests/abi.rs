//! The fixture FMU driven through its C ABI (libloading), as a master would.

mod common;

use common::*;
use core::ffi::c_char;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

#[test]
fn exports_all_34_functions_and_the_version_strings() {
    let api = Api::load();
    let lib = unsafe { libloading::Library::new(so_path()) }.unwrap();
    for name in fmi2::export::EXPORTED_FUNCTIONS {
        let sym: Result<libloading::Symbol<unsafe extern "C" fn()>, _> =
            unsafe { lib.get(format!("{name}\0").as_bytes()) };
        assert!(sym.is_ok(), "{name} is not exported");
    }
    let s = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_str().unwrap();
    assert_eq!(s(unsafe { (api.get_version)() }), "2.0");
    assert_eq!(s(unsafe { (api.get_types_platform)() }), "default");
}

#[test]
fn legal_sequence_follows_the_analytic_damped_oscillation() {
    let api = Api::load();
    let f = Fmu::new(&api, "legal");
    assert_eq!(f.set_reals(&[vr::C], &[0.0]), OK); // undamped: x = x0 cos(wt)
    assert_eq!(f.setup(0.0, Some(1.0)), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.real(vr::X), 0.1, "x is x0 in initialization mode");
    assert_eq!(f.exit(), OK);
    let h = 0.01;
    let mut t = 0.0;
    for _ in 0..100 {
        assert_eq!(f.step(t, h), OK);
        t += h;
    }
    let w = 10f64.sqrt();
    assert!((f.real(vr::X) - 0.1 * (w * t).cos()).abs() < 1e-8);
    assert_eq!(f.real(vr::TIME), t);
    assert_eq!(f.integer(vr::STEPS), 100);
    assert_eq!(f.string(vr::STATUS), "spring: 100 steps");
    assert!((f.real(vr::OMEGA_N) - w).abs() < 1e-15);
    assert_eq!(unsafe { (api.terminate)(f.c) }, OK);
    assert_eq!(
        f.real(vr::STEPS.min(vr::X)),
        f.real(vr::X),
        "getters work after terminate"
    );
    assert!(
        f.sink.all().is_empty(),
        "logging off: no messages for a clean run"
    );
}

#[test]
fn illegal_call_sequences_are_logged_errors_that_change_nothing() {
    let api = Api::load();
    let f = Fmu::new(&api, "seq");
    assert_eq!(f.step(0.0, 0.1), ERROR);
    assert!(f.sink.has("fmi2DoStep: Illegal call sequence"));
    assert!(f.sink.has("instantiated"), "the state is named");
    assert_eq!(f.exit(), ERROR);
    assert_eq!(unsafe { (api.terminate)(f.c) }, ERROR);
    assert_eq!(
        f.reals(&[vr::X]),
        Err(ERROR),
        "no GetReal before initialization"
    );
    assert_eq!(f.enter(), OK);
    assert_eq!(f.setup(0.0, None), ERROR);
    assert!(f.sink.has("fmi2SetupExperiment: Illegal call sequence"));
    assert_eq!(f.enter(), ERROR);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.exit(), ERROR);
    // Still fully usable: the errors changed nothing.
    assert_eq!(f.step(0.0, 0.1), OK);
    assert_eq!(unsafe { (api.terminate)(f.c) }, OK);
    assert_eq!(f.step(0.1, 0.1), ERROR);
    assert_eq!(unsafe { (api.terminate)(f.c) }, ERROR);
    for e in f.sink.all() {
        assert_eq!(e.status, ERROR);
        assert_eq!(e.category, "logStatusError");
        assert_eq!(e.instance, "seq");
    }
}

#[test]
fn null_pointers_are_errors_never_crashes() {
    let api = Api::load();
    let n = null_mut();
    unsafe {
        assert_eq!((api.do_step)(n, 0.0, 0.1, 1), ERROR);
        assert_eq!((api.enter_initialization_mode)(n), ERROR);
        assert_eq!((api.get_real)(n, null(), 0, null_mut()), ERROR);
        assert_eq!((api.set_fmu_state)(n, n), ERROR);
        assert_eq!((api.get_status)(n, 0, null_mut()), ERROR);
        (api.free_instance)(n);
        // No callbacks at all: NULL (nothing to log with).
        let guid = std::ffi::CString::new(api.guid()).unwrap();
        let c = (api.instantiate)(c"x".as_ptr(), 1, guid.as_ptr(), null(), null(), 0, 0);
        assert!(c.is_null());
    }
    // NULL instance name / GUID: NULL, with a logged reason.
    let sink = Sink::default();
    let cb = callbacks(&sink);
    let guid = std::ffi::CString::new(api.guid()).unwrap();
    let c = unsafe { (api.instantiate)(null(), 1, guid.as_ptr(), null(), &*cb, 0, 0) };
    assert!(c.is_null());
    assert!(sink.has("instanceName is NULL"));
    let c = unsafe { (api.instantiate)(c"x".as_ptr(), 1, null(), null(), &*cb, 0, 0) };
    assert!(c.is_null());
    assert!(sink.has("fmuGUID is NULL"));

    let f = Fmu::initialized(&api, "nulls", None);
    let x_before = f.real(vr::X);
    unsafe {
        assert_eq!((api.get_real)(f.c, null(), 1, [0.0].as_mut_ptr()), ERROR);
        assert_eq!((api.get_real)(f.c, &vr::X, 1, null_mut()), ERROR);
        assert_eq!((api.set_real)(f.c, null(), 1, [0.0].as_ptr()), ERROR);
        assert_eq!((api.set_real)(f.c, &vr::F, 1, null()), ERROR);
        assert_eq!(
            (api.set_string)(f.c, &vr::LABEL, 1, [null()].as_ptr()),
            ERROR
        );
        assert_eq!((api.get_fmu_state)(f.c, null_mut()), ERROR);
        assert_eq!((api.set_fmu_state)(f.c, null_mut()), ERROR);
        assert_eq!((api.free_fmu_state)(f.c, null_mut()), ERROR);
        let mut none = null_mut();
        assert_eq!(
            (api.free_fmu_state)(f.c, &mut none),
            OK,
            "freeing NULL is a no-op"
        );
        assert_eq!(
            (api.serialized_fmu_state_size)(f.c, null_mut(), null_mut()),
            ERROR
        );
        assert_eq!(
            (api.de_serialize_fmu_state)(f.c, null(), 10, null_mut()),
            ERROR
        );
        assert_eq!((api.get_real_status)(f.c, 2, null_mut()), ERROR);
        assert_eq!((api.set_debug_logging)(f.c, 1, 2, null()), ERROR);
        // nvr = 0 with NULL arrays is fine.
        assert_eq!((api.get_real)(f.c, null(), 0, null_mut()), OK);
        assert_eq!((api.set_real)(f.c, null(), 0, null()), OK);
    }
    assert!(f.sink.has("vr is NULL"));
    assert_eq!(f.real(vr::X), x_before);
    assert_eq!(f.step(0.0, 0.1), OK);
}

#[test]
fn unknown_or_mistyped_vr_is_rejected_before_any_write() {
    let api = Api::load();
    let f = Fmu::initialized(&api, "vr", None);
    // A valid vr first, then an unknown one: nothing may be written.
    assert_eq!(f.set_reals(&[vr::F, 999], &[5.0, 1.0]), ERROR);
    assert!(f.sink.has("unknown value reference 999"));
    assert_eq!(f.real(vr::F), 0.0);
    // Integer vr through SetReal.
    assert_eq!(f.set_reals(&[vr::F, vr::SUBSTEPS], &[5.0, 1.0]), ERROR);
    assert!(f.sink.has("of type Integer, not Real"));
    assert_eq!(f.real(vr::F), 0.0);
    // GetReal: the output array is untouched on error.
    let mut out = [7.0, 7.0];
    let vrs = [vr::X, 12345];
    assert_eq!(
        unsafe { (api.get_real)(f.c, vrs.as_ptr(), 2, out.as_mut_ptr()) },
        ERROR
    );
    assert_eq!(out, [7.0, 7.0]);
    let mut b = [5, 5];
    let bv = [vr::MOVING, vr::X];
    assert_eq!(
        unsafe { (api.get_boolean)(f.c, bv.as_ptr(), 2, b.as_mut_ptr()) },
        ERROR
    );
    assert_eq!(b, [5, 5]);
    assert_eq!(
        f.step(0.0, 0.1),
        OK,
        "the instance is still in stepComplete"
    );
}

#[test]
fn non_finite_and_out_of_range_values_are_rejected() {
    let api = Api::load();
    let f = Fmu::new(&api, "nan");
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(f.set_reals(&[vr::F], &[bad]), ERROR);
        assert_eq!(f.set_reals(&[vr::M], &[bad]), ERROR);
    }
    assert!(f.sink.has("is not finite"));
    assert_eq!(f.set_reals(&[vr::M], &[-1.0]), ERROR, "below min");
    assert!(f.sink.has("outside [0.000001, +inf]") || f.sink.has("outside [1e-6, +inf]"));
    assert_eq!(f.set_integer(vr::SUBSTEPS, 0), ERROR, "below min 1");
    assert_eq!(f.set_integer(vr::SUBSTEPS, 1001), ERROR, "above max 1000");
    assert_eq!(
        f.set_boolean(vr::ENABLED, 2),
        ERROR,
        "not fmi2True/fmi2False"
    );
    assert_eq!(
        f.set_string(vr::LABEL, ""),
        ERROR,
        "the model's own validation"
    );
    assert!(f.sink.has("label must be 1 to 64 bytes"));
    f.setup(0.0, None);
    f.enter();
    f.exit();
    assert_eq!(f.real(vr::M), 1.0);
    assert_eq!(f.real(vr::F), 0.0);
    assert_eq!(f.integer(vr::SUBSTEPS), 10);
    assert_eq!(f.boolean(vr::ENABLED), 1);
    assert_eq!(f.string(vr::LABEL), "spring");
}

#[test]
fn set_rules_follow_causality_variability_and_state() {
    let api = Api::load();
    let f = Fmu::new(&api, "rules");
    // Instantiated: parameters (exact), inputs; never outputs, calculated parameters, time.
    assert_eq!(f.set_reals(&[vr::M, vr::K, vr::F], &[2.0, 8.0, 1.0]), OK);
    assert_eq!(f.set_string(vr::LABEL, "bob"), OK);
    assert_eq!(f.set_reals(&[vr::X], &[1.0]), ERROR);
    assert_eq!(f.set_reals(&[vr::OMEGA_N], &[1.0]), ERROR);
    assert_eq!(f.set_reals(&[vr::TIME], &[1.0]), ERROR);
    assert_eq!(f.set_reals(&[vr::ENERGY], &[1.0]), ERROR);
    f.setup(0.0, None);
    f.enter();
    // Initialization mode: exact variables and inputs.
    assert_eq!(f.set_reals(&[vr::X0, vr::F], &[0.2, 0.0]), OK);
    assert_eq!(f.set_integer(vr::SUBSTEPS, 4), OK);
    assert_eq!(f.set_reals(&[vr::X], &[1.0]), ERROR);
    f.exit();
    // Step mode: inputs and tunable parameters only.
    assert_eq!(f.set_reals(&[vr::K, vr::C, vr::F], &[9.0, 0.1, 0.5]), OK);
    assert_eq!(f.set_integer(vr::FAULT_MODE, 0), OK);
    assert_eq!(f.set_boolean(vr::ENABLED, 0), OK);
    let before = f.reals(&[vr::M, vr::X0]).unwrap();
    assert_eq!(
        f.set_reals(&[vr::F, vr::M], &[3.0, 5.0]),
        ERROR,
        "m is fixed"
    );
    assert!(
        f.sink.has(
            "\"m\" (causality=parameter, variability=fixed) cannot be set in state stepComplete"
        )
    );
    assert_eq!(f.real(vr::F), 0.5, "the whole call was rejected");
    assert_eq!(f.set_integer(vr::SUBSTEPS, 2), ERROR);
    assert_eq!(f.set_string(vr::LABEL, "late"), ERROR);
    assert_eq!(f.reals(&[vr::M, vr::X0]).unwrap(), before);
    assert_eq!(f.string(vr::LABEL), "bob");
    assert_eq!(f.real(vr::X), 0.2);
    assert_eq!(f.real(vr::OMEGA_N), (9.0f64 / 2.0).sqrt());
}

#[test]
fn step_size_time_and_stop_time_are_checked() {
    let api = Api::load();
    let f = Fmu::initialized(&api, "steps", Some(1.0));
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert_eq!(f.step(0.0, h), ERROR, "h = {h}");
    }
    assert!(f.sink.has("communicationStepSize must be finite and > 0"));
    assert_eq!(f.last_successful_time(), 0.0);
    assert_eq!(f.step(1e-6, 0.1), ERROR, "time mismatch");
    assert!(f.sink.has("does not match the FMU time"));
    assert_eq!(f.step(f64::NAN, 0.1), ERROR);
    assert_eq!(f.step(0.5e-9, 0.1), OK, "within 1e-9 * max(1, |t|)");
    // Accumulated time, as masters do it.
    let mut t = 0.5e-9 + 0.1;
    for _ in 0..8 {
        assert_eq!(f.step(t, 0.1), OK);
        t += 0.1;
    }
    assert_eq!(f.step(t, 0.2), ERROR, "past stopTime");
    assert!(f.sink.has("past stopTime"));
    assert_eq!(f.step(t, 0.1), OK, "exactly to stopTime (within tolerance)");
    assert_eq!(f.integer(vr::STEPS), 10);
}

#[test]
fn wrong_guid_or_fmu_type_gives_null_with_a_logged_reason() {
    let api = Api::load();
    let e = Fmu::try_new(
        &api,
        "g",
        "{00000000-0000-0000-0000-000000000000}",
        1,
        false,
    )
    .err()
    .expect("wrong GUID accepted");
    assert!(
        e.iter()
            .any(|e| e.message.contains("does not match this binary's GUID"))
    );
    assert!(e.iter().all(|e| e.status == ERROR && e.format == "%s"));
    let e = Fmu::try_new(&api, "me", &api.guid(), 0, false)
        .err()
        .expect("Model Exchange accepted");
    assert!(e.iter().any(|e| e.message.contains("Co-Simulation only")));
    let e = Fmu::try_new(&api, "t7", &api.guid(), 7, false)
        .err()
        .unwrap();
    assert!(e[0].message.contains("fmuType 7"));
    let e = Fmu::try_new(&api, "", &api.guid(), 1, false).err().unwrap();
    assert!(e[0].message.contains("instanceName is empty"));
}

#[test]
fn messages_go_out_as_percent_s_so_percent_signs_are_harmless() {
    let api = Api::load();
    let f = Fmu::new(&api, "pct%s%n");
    let cat = std::ffi::CString::new("%n%s%x%p").unwrap();
    let p = cat.as_ptr();
    assert_eq!(unsafe { (api.set_debug_logging)(f.c, 1, 1, &p) }, ERROR);
    let all = f.sink.all();
    let e = all.last().unwrap();
    assert_eq!(e.format, "%s");
    assert!(
        e.message.contains("unknown log category \"%n%s%x%p\""),
        "{}",
        e.message
    );
    assert_eq!(e.instance, "pct%s%n");
}

#[test]
fn debug_logging_categories_are_honoured() {
    let api = Api::load();
    let f = Fmu::new(&api, "log");
    f.setup(0.0, None);
    f.enter();
    assert!(
        f.sink.all().is_empty(),
        "loggingOn = false: no info messages"
    );
    let cats = [c"logEvents".as_ptr()];
    assert_eq!(
        unsafe { (api.set_debug_logging)(f.c, 1, 1, cats.as_ptr()) },
        OK
    );
    f.exit();
    let all = f.sink.take();
    assert_eq!(all.len(), 1);
    assert_eq!(all[0].category, "logEvents");
    assert!(all[0].message.contains("initialized"));
    assert_eq!(all[0].status, OK);
    // logCalls via logAll, then everything off again.
    let all_cat = [c"logAll".as_ptr()];
    assert_eq!(
        unsafe { (api.set_debug_logging)(f.c, 1, 1, all_cat.as_ptr()) },
        OK
    );
    f.step(0.0, 0.1);
    assert!(
        f.sink
            .take()
            .iter()
            .any(|e| e.category == "logCalls" && e.message.contains("fmi2DoStep: t = 0"))
    );
    assert_eq!(unsafe { (api.set_debug_logging)(f.c, 0, 0, null()) }, OK);
    f.sink.take(); // the trace line of that very call
    f.step(0.1, 0.1);
    assert!(f.sink.take().is_empty());
    // Errors are logged regardless.
    f.step(0.0, 0.1);
    assert_eq!(f.sink.take().len(), 1);
    // loggingOn at instantiation enables all categories.
    let g = Fmu::try_new(&api, "verbose", &api.guid(), 1, true)
        .ok()
        .unwrap();
    g.setup(0.0, None);
    g.enter();
    assert!(g.sink.has("initialization from t = 0"));
}

#[test]
fn fmu_state_restores_bit_identically_in_the_same_and_another_instance() {
    let api = Api::load();
    let f = Fmu::initialized(&api, "a", Some(10.0));
    let outs = [vr::X, vr::V, vr::A, vr::ENERGY, vr::TIME];
    let h = 0.001;
    let mut t = 0.0;
    let run = |f: &Fmu, t0: f64, n: usize| -> (Vec<u64>, f64) {
        let mut t = t0;
        let mut bits = Vec::new();
        for k in 0..n {
            let force = (k as f64 * 0.01).sin();
            assert_eq!(f.set_reals(&[vr::F], &[force]), OK);
            assert_eq!(f.step(t, h), OK);
            t += h;
            bits.extend(f.reals(&outs).unwrap().iter().map(|x| x.to_bits()));
        }
        bits.push(f.integer(vr::STEPS) as u64);
        (bits, t)
    };
    assert_eq!(f.set_reals(&[vr::K], &[25.0]), OK);
    (_, t) = run(&f, t, 500);
    let s = f.get_state();
    let (reference, t_end) = run(&f, t, 500);
    // Same instance.
    assert_eq!(f.set_state(s), OK);
    assert_eq!(f.real(vr::TIME), t);
    let (again, _) = run(&f, t, 500);
    assert_eq!(again, reference);
    // Another instance, fresh (instantiated), through the byte format.
    let bytes = f.serialize(s);
    let g = Fmu::new(&api, "b");
    let gs = g.deserialize(&bytes).unwrap();
    assert_eq!(g.set_state(gs), OK);
    assert_eq!(
        g.integer(vr::STEPS),
        500,
        "state machine restored: getters allowed"
    );
    let (other, t_other) = run(&g, t, 500);
    assert_eq!(other, reference);
    assert_eq!(t_other.to_bits(), t_end.to_bits());
    // Overwriting an existing state reuses it.
    let mut s2 = s;
    assert_eq!(unsafe { (api.get_fmu_state)(f.c, &mut s2) }, OK);
    assert_eq!(s2, s);
    assert_eq!(f.free_state(s), OK);
    assert_eq!(f.free_state(s), ERROR, "double free detected");
    assert_eq!(g.set_state(s), ERROR, "another instance's (freed) state");
    assert_eq!(g.free_state(gs), OK);
}

#[test]
fn corrupt_truncated_or_foreign_state_buffers_are_rejected_unchanged() {
    let api = Api::load();
    let f = Fmu::initialized(&api, "c", None);
    f.step(0.0, 0.1);
    let s = f.get_state();
    let good = f.serialize(s);
    f.step(0.1, 0.1);
    let x = f.real(vr::X);
    let mut cases: Vec<(String, Vec<u8>)> = vec![
        ("empty".into(), vec![]),
        ("truncated".into(), good[..good.len() - 1].to_vec()),
        ("header only".into(), good[..80].to_vec()),
        ("padded".into(), [good.clone(), vec![0]].concat()),
        (
            "foreign".into(),
            (0..good.len()).map(|i| (i * 7) as u8).collect(),
        ),
    ];
    for i in [0, 9, 20, 29, 40, 85, good.len() - 33, good.len() - 1] {
        let mut b = good.clone();
        b[i] ^= 1;
        cases.push((format!("flipped byte {i}"), b));
    }
    for (what, b) in &cases {
        assert_eq!(f.deserialize(b), Err(ERROR), "{what}");
    }
    assert!(f.sink.has("too short"));
    assert!(f.sink.has("checksum mismatch"));
    assert!(f.sink.has("bad magic"));
    assert!(f.sink.has("truncated or padded"));
    // A valid buffer of another FMU interface: same format, different GUID.
    let mut other = good.clone();
    other[12] ^= 0xff;
    let n = other.len() - 32;
    let digest = sha256(&other[..n]);
    other[n..].copy_from_slice(&digest);
    assert_eq!(f.deserialize(&other), Err(ERROR));
    assert!(f.sink.has("GUID mismatch"));
    assert_eq!(f.real(vr::X), x, "the instance is unchanged");
    assert_eq!(f.step(0.2, 0.1), OK);
    // A too-small serialization buffer.
    let mut small = vec![0u8; good.len() - 1];
    assert_eq!(
        unsafe {
            (api.serialize_fmu_state)(f.c, s, small.as_mut_ptr() as *mut c_char, small.len())
        },
        ERROR
    );
    // A pointer that is not one of ours.
    let mut fake = 0u64;
    assert_eq!(f.set_state(&mut fake as *mut u64 as *mut _), ERROR);
    assert!(f.sink.has("not created by this instance"));
}

fn sha256(b: &[u8]) -> [u8; 32] {
    use sha2::Digest;
    sha2::Sha256::digest(b).into()
}

#[test]
fn two_instances_on_two_threads_give_identical_results() {
    let run = || {
        let api = Api::load();
        let f = Fmu::initialized(&api, "thread", None);
        let mut t = 0.0;
        let mut out = Vec::new();
        for k in 0..2000 {
            f.set_reals(&[vr::F], &[(k as f64 * 1e-3).cos()]);
            assert_eq!(f.step(t, 1e-3), OK);
            t += 1e-3;
            out.push(f.real(vr::X).to_bits());
        }
        out
    };
    let a = std::thread::spawn(run);
    let b = std::thread::spawn(run);
    let (a, b) = (a.join().unwrap(), b.join().unwrap());
    assert_eq!(a, b);
    assert_eq!(a, run(), "and identical to a run on this thread");
}

#[test]
fn instances_are_independent_and_free_in_any_order() {
    let api = Api::load();
    let fs: Vec<Fmu> = (0..4)
        .map(|i| {
            let f = Fmu::new(&api, &format!("i{i}"));
            f.set_reals(&[vr::X0], &[i as f64]);
            f.setup(0.0, None);
            f.enter();
            f.exit();
            f
        })
        .collect();
    // Outstanding FMUstates are released with their instance.
    let _leaked = fs[1].get_state();
    for (i, f) in fs.iter().enumerate() {
        assert_eq!(f.real(vr::X), i as f64);
    }
    let mut fs: Vec<Option<Fmu>> = fs.into_iter().map(Some).collect();
    for i in [2, 0, 3, 1] {
        fs[i] = None; // Drop → fmi2FreeInstance
        for (j, f) in fs.iter().enumerate() {
            if let Some(f) = f {
                assert_eq!(f.real(vr::X), j as f64);
            }
        }
    }
}

/// F10 (docs/reliability.md): the component check read a magic word at the model-dependent
/// offset of that field, through a reference to the model's instance type. Memory that starts
/// like an instance (here: the magic everywhere) passed that check and was then used as one;
/// another FMU's smaller instance was read past its end (AddressSanitizer). The check now reads
/// a 16-byte header at offset 0, which names the binary, and refuses anything else.
#[test]
fn memory_that_is_not_an_instance_of_this_binary_is_refused() {
    let api = Api::load();
    let mut fake = vec![u64::from_le_bytes(*b"FMI2INST"); 512];
    let c = fake.as_mut_ptr() as C;
    let mut x = 0.0;
    unsafe {
        assert_eq!((api.do_step)(c, 0.0, 1e-3, 1), ERROR);
        assert_eq!((api.get_real)(c, &vr::X, 1, &mut x), ERROR);
        assert_eq!((api.enter_initialization_mode)(c), ERROR);
        (api.free_instance)(c);
    }
    assert!(
        fake.iter().all(|w| *w == u64::from_le_bytes(*b"FMI2INST")),
        "nothing was written"
    );
    // A real instance still works next to it.
    let f = Fmu::initialized(&api, "real", None);
    assert_eq!(f.step(0.0, 1e-3), OK);
}

#[test]
fn a_panic_in_do_step_is_fatal_and_contained() {
    let api = Api::load();
    let f = Fmu::initialized(&api, "panic", None);
    assert_eq!(f.set_integer(vr::FAULT_MODE, 1), OK);
    assert_eq!(f.step(0.0, 0.1), FATAL);
    assert!(
        f.sink
            .has("panic in the model: fault_mode = 1: deliberate panic")
    );
    assert!(
        f.sink
            .all()
            .iter()
            .any(|e| e.status == FATAL && e.category == "logStatusFatal")
    );
    // Fatal: everything but fmi2FreeInstance is refused.
    assert_eq!(f.reals(&[vr::X]), Err(ERROR));
    assert_eq!(f.step(0.0, 0.1), ERROR);
    assert_eq!(unsafe { (api.reset)(f.c) }, ERROR);
    assert!(
        f.sink
            .has("Illegal call sequence (the instance is in state fatal)")
    );
    // Other instances are unaffected.
    let g = Fmu::initialized(&api, "other", None);
    assert_eq!(g.step(0.0, 0.1), OK);
}

#[test]
fn a_non_finite_state_after_a_step_is_fatal() {
    let api = Api::load();
    let f = Fmu::initialized(&api, "nan-state", None);
    f.set_integer(vr::FAULT_MODE, 2);
    assert_eq!(f.step(0.0, 0.1), FATAL);
    assert!(f.sink.has("non-finite value NaN of \"x\" after the step"));
}

#[test]
fn a_model_failure_enters_error_and_reset_or_set_state_recovers() {
    let api = Api::load();
    let f = Fmu::initialized(&api, "fail", None);
    assert_eq!(f.step(0.0, 0.1), OK);
    let s = f.get_state();
    f.set_integer(vr::FAULT_MODE, 3);
    assert_eq!(f.step(0.1, 0.1), ERROR);
    assert!(
        f.sink
            .has("deliberate model failure (the instance is now in state error)")
    );
    assert_eq!(f.step(0.1, 0.1), ERROR, "no stepping in error");
    assert_eq!(
        unsafe { (api.terminate)(f.c) },
        ERROR,
        "no terminate in error"
    );
    assert!(f.reals(&[vr::X]).is_ok(), "getters allowed for debugging");
    // Restore a good state: back to stepComplete with fault_mode 0.
    assert_eq!(f.set_state(s), OK);
    assert_eq!(f.integer(vr::FAULT_MODE), 0);
    assert_eq!(f.step(0.1, 0.1), OK);
    // Reset: back to instantiated with start values.
    f.set_integer(vr::FAULT_MODE, 3);
    assert_eq!(f.step(0.2, 0.1), ERROR);
    assert_eq!(unsafe { (api.reset)(f.c) }, OK);
    assert_eq!(
        f.set_reals(&[vr::M], &[2.0]),
        OK,
        "fixed parameters settable again"
    );
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.integer(vr::STEPS), 0);
    assert_eq!(f.integer(vr::FAULT_MODE), 0);
    assert_eq!(f.real(vr::X), 0.1);
    assert_eq!(f.step(0.0, 0.1), OK);
}

#[test]
fn discard_with_terminate_is_reported_through_the_status_functions() {
    let api = Api::load();
    let f = Fmu::initialized(&api, "discard", None);
    f.set_integer(vr::FAULT_MODE, 4);
    assert_eq!(f.step(0.0, 0.2), DISCARD);
    let mut b = -1;
    assert_eq!(unsafe { (api.get_boolean_status)(f.c, 3, &mut b) }, OK);
    assert_eq!(b, 1);
    assert_eq!(f.last_successful_time(), 0.1);
    assert_eq!(f.real(vr::TIME), 0.1);
    let mut st = -1;
    assert_eq!(unsafe { (api.get_status)(f.c, 0, &mut st) }, DISCARD);
    assert_eq!(unsafe { (api.get_status)(f.c, 99, &mut st) }, ERROR);
    let mut i = 0;
    assert_eq!(unsafe { (api.get_integer_status)(f.c, 0, &mut i) }, DISCARD);
    let mut sp = null();
    assert_eq!(unsafe { (api.get_string_status)(f.c, 1, &mut sp) }, DISCARD);
    assert_eq!(f.step(0.1, 0.1), ERROR, "stepFailed: no more steps");
    assert_eq!(unsafe { (api.terminate)(f.c) }, OK);
    assert_eq!(f.integer(vr::STEPS), 1);
}

#[test]
fn unsupported_optional_functions_return_logged_errors() {
    let api = Api::load();
    let f = Fmu::initialized(&api, "opt", None);
    let v = [vr::X];
    let mut d = [0.0];
    let o = [1];
    unsafe {
        assert_eq!(
            (api.get_directional_derivative)(
                f.c,
                v.as_ptr(),
                1,
                v.as_ptr(),
                1,
                d.as_ptr(),
                d.as_mut_ptr()
            ),
            ERROR
        );
        assert_eq!(
            (api.set_real_input_derivatives)(f.c, v.as_ptr(), 1, o.as_ptr(), d.as_ptr()),
            ERROR
        );
        assert_eq!(
            (api.get_real_output_derivatives)(f.c, v.as_ptr(), 1, o.as_ptr(), d.as_mut_ptr()),
            ERROR
        );
        assert_eq!((api.cancel_step)(f.c), ERROR);
    }
    for s in [
        "providesDirectionalDerivative",
        "canInterpolateInputs",
        "maxOutputDerivativeOrder",
        "fmi2CancelStep",
    ] {
        assert!(f.sink.has(s), "{s}");
    }
    assert_eq!(f.step(0.0, 0.1), OK, "none of them changed the state");
}

#[test]
fn get_string_pointers_stay_valid_until_the_variable_is_read_again() {
    let api = Api::load();
    let f = Fmu::initialized(&api, "str", None);
    let vrs = [vr::LABEL, vr::STATUS];
    let mut p = [null(); 2];
    assert_eq!(
        unsafe { (api.get_string)(f.c, vrs.as_ptr(), 2, p.as_mut_ptr()) },
        OK
    );
    f.step(0.0, 0.1);
    let _ = f.real(vr::X);
    let s = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_owned();
    assert_eq!(s(p[0]), "spring");
    assert_eq!(s(p[1]), "spring: 0 steps");
    assert_eq!(f.string(vr::STATUS), "spring: 1 steps");
    assert_eq!(
        s(p[0]),
        "spring",
        "another variable's read does not invalidate it"
    );
}

#[test]
fn model_description_from_the_binary_matches_its_runtime_guid() {
    let api = Api::load();
    let xml = api.text(fmi2::ffi::text_kind::MODEL_DESCRIPTION);
    assert!(xml.contains(&format!("guid=\"{}\"", api.guid())));
    assert_eq!(
        api.text(fmi2::ffi::text_kind::MODEL_IDENTIFIER),
        "fmi2_fixture"
    );
    assert_eq!(unsafe { (api.get_text)(99, null_mut(), 0) }, 0);
}

#[test]
fn the_tests_value_references_match_the_binarys_model_description() {
    let api = Api::load();
    let xml = api.text(fmi2::ffi::text_kind::MODEL_DESCRIPTION);
    for (name, r) in vr::ALL {
        let needle = format!("name=\"{name}\" valueReference=\"{r}\"");
        assert!(xml.contains(&needle), "{needle}");
    }
}
