//! Bad input specific to FMI 3.0, on the real FMU binaries through their `fmi3*` symbols
//! (issue 11, "Bad input specific to FMI 3"; docs/reliability.md, "FMI 3.0"): a wrong
//! `nValues`, array setters on fixed parameters outside Instantiated / Initialization Mode, a
//! wrong instantiation token — each an `fmi3Error` (or NULL) with a logged reason, nothing
//! changed, no write past a buffer — and a NULL `logMessage`, which FMI 3.0 allows: the
//! instance then logs nothing and works.

use reliability::abi;
use reliability::binaries::Which;
use reliability::closed_loop;
use reliability::fmu::{Loaded, Var3};
use reliability::fuzz::Std;
use reliability::log::{self, Sink};
use reliability::slave::Slave;
use std::ffi::CString;

const H: f64 = 1e-3;
const GUARD: f64 = -123.456;

fn loaded(which: Which) -> Loaded {
    Loaded::load(which).unwrap_or_else(|e| panic!("{e}"))
}

/// The controller needs its resources; the plant none.
fn slave<'a>(fmu: &'a Loaded, name: &str) -> Slave<'a> {
    let uri = closed_loop::ftc_resource_uri();
    let res = (fmu.which == Which::Ftc).then_some(uri.as_str());
    Slave::new_in(fmu, name, res, Std::Fmi3).unwrap()
}

fn last_error(s: &Slave) -> String {
    s.messages()
        .iter()
        .rev()
        .find(|e| e.status == abi::ERROR)
        .map(|e| e.message.clone())
        .unwrap_or_default()
}

fn arrays(fmu: &Loaded) -> Vec<&Var3> {
    fmu.vars3
        .iter()
        .filter(|v| v.elements.len() > 1 && v.ty == fmi2_import::VarType::Real)
        .collect()
}

#[test]
fn a_wrong_n_values_is_an_error_naming_it_and_nothing_is_read_or_written_past_it() {
    for which in Which::BOTH {
        let fmu = loaded(which);
        let mut s = slave(&fmu, "n-values");
        s.initialize(0.0, &[], &[]).unwrap();
        assert_eq!(s.step(H), abi::OK);
        let c = s.component();
        // The arrays of modelDescription/fmi3/*.xml (their FMI 2.0 blocks grouped).
        let expected = match which {
            Which::Plant => 19,
            Which::Ftc => 10,
        };
        assert_eq!(arrays(&fmu).len(), expected);
        for v in arrays(&fmu) {
            let n = v.elements.len();
            for wrong in [0, 1, n - 1, n + 1, 2 * n] {
                // A getter: `wrong` values and a guard behind them that must stay.
                let mut buf = vec![GUARD; wrong + 4];
                let before = s.state_bytes().unwrap();
                let r = unsafe { (fmu.api3.get_float64)(c, &v.vr, 1, buf.as_mut_ptr(), wrong) };
                assert_eq!(
                    r,
                    abi::ERROR,
                    "{}: get {} with nValues = {wrong}",
                    which.model_identifier(),
                    v.name
                );
                let why = last_error(&s);
                assert!(
                    why.starts_with("fmi3GetFloat64: ")
                        && why.contains(&format!("nValues = {wrong}")),
                    "{why}"
                );
                assert!(
                    buf.iter().all(|x| *x == GUARD),
                    "{}: a refused get wrote",
                    v.name
                );
                assert_eq!(s.state_bytes().unwrap(), before);
                // A setter of an input array (the only arrays settable in Step Mode): refused
                // for the count before anything is written.
                if v.name == "Omega" || v.name == "y" || v.name == "ref" {
                    let vals = vec![1.0; wrong.max(1)];
                    let r = unsafe { (fmu.api3.set_float64)(c, &v.vr, 1, vals.as_ptr(), wrong) };
                    assert_eq!(r, abi::ERROR, "set {} with nValues = {wrong}", v.name);
                    assert!(
                        last_error(&s).contains(&format!("nValues = {wrong}")),
                        "{}",
                        last_error(&s)
                    );
                    assert_eq!(
                        s.state_bytes().unwrap(),
                        before,
                        "a refused set changed the instance"
                    );
                }
            }
            // Two arrays in one call: the count is their sum.
            let refs = [v.vr, v.vr];
            let mut buf = vec![GUARD; 2 * n + 4];
            let r = unsafe { (fmu.api3.get_float64)(c, refs.as_ptr(), 2, buf.as_mut_ptr(), n) };
            assert_eq!(r, abi::ERROR, "{} twice with nValues = {n}", v.name);
            let r = unsafe { (fmu.api3.get_float64)(c, refs.as_ptr(), 2, buf.as_mut_ptr(), 2 * n) };
            assert_eq!(r, abi::OK, "{} twice with nValues = {}", v.name, 2 * n);
            assert_eq!(buf[..n], buf[n..2 * n], "the same array read twice");
            assert!(buf[2 * n..].iter().all(|x| *x == GUARD));
        }
        assert_eq!(s.step(H), abi::OK, "the instance stays usable");
    }
}

#[test]
fn fixed_array_parameters_are_set_only_in_instantiated_and_initialization_mode() {
    let fmu = loaded(Which::Plant);
    let params: Vec<&Var3> = arrays(&fmu)
        .into_iter()
        .filter(|v| {
            fmu.var(v.vr)
                .is_some_and(|e| e.causality == fmi2_import::Causality::Parameter)
        })
        .collect();
    assert_eq!(
        params.len(),
        13,
        "the plant's array parameters (x0 … gust_std)"
    );
    let mut s = slave(&fmu, "fixed-arrays");
    let c = s.component();
    let set = |v: &Var3, x: f64| {
        let vals = vec![x; v.elements.len()];
        unsafe { (fmu.api3.set_float64)(c, &v.vr, 1, vals.as_ptr(), vals.len()) }
    };
    // Instantiated and Initialization Mode: allowed (FMI 3.0 §2.3.2, §2.3.3; initial = exact).
    // The value set is each array's own start (so the run below stays the default one).
    let start = |v: &Var3| fmu.var(v.vr).and_then(|e| e.start).unwrap_or(0.0);
    for state in ["Instantiated", "Initialization Mode"] {
        if state == "Initialization Mode" {
            let r = unsafe { (fmu.api3.enter_initialization_mode)(c, 0, 0.0, 0.0, 0, 0.0) };
            assert_eq!(r, abi::OK);
        }
        for v in &params {
            let r = set(v, start(v));
            assert_eq!(r, abi::OK, "{} in {state}: {}", v.name, last_error(&s));
        }
    }
    assert_eq!(unsafe { (fmu.api3.exit_initialization_mode)(c) }, abi::OK);
    // Step Mode and Terminated: refused (Step Mode sets inputs and tunable parameters only,
    // FMI 3.0 §4.2.1; Terminated sets nothing), naming the element and the state.
    for (state, enter) in [("Step Mode", false), ("Terminated", true)] {
        if enter {
            assert_eq!(unsafe { (fmu.api3.terminate)(c) }, abi::OK);
        }
        for v in &params {
            let before = s.state_bytes().unwrap();
            assert_eq!(set(v, start(v) + 0.5), abi::ERROR, "{} in {state}", v.name);
            let why = last_error(&s);
            // Step Mode names the element that cannot be set; Terminated allows no setter.
            let names_it = if enter {
                why.contains("Illegal call sequence")
            } else {
                why.contains(&format!("\"{}[1]\"", v.name))
            };
            assert!(
                why.starts_with("fmi3SetFloat64: ") && names_it && why.contains(state),
                "{why}"
            );
            assert_eq!(
                s.state_bytes().unwrap(),
                before,
                "{}: nothing changed",
                v.name
            );
        }
    }
}

/// `fmi3InstantiateCoSimulation` with `token` (None: NULL): the instance, and what it logged.
fn instantiate(fmu: &Loaded, token: Option<&str>, logger: bool) -> (abi::C, Box<Sink>) {
    let sink = Box::<Sink>::default();
    let name = c"token-test";
    let token = token.map(|t| CString::new(t).unwrap());
    let c = unsafe {
        (fmu.api3.instantiate_co_simulation)(
            name.as_ptr(),
            token.as_ref().map_or(core::ptr::null(), |t| t.as_ptr()),
            core::ptr::null(),
            0,
            1,
            0,
            0,
            core::ptr::null(),
            0,
            &*sink as *const Sink as *mut core::ffi::c_void,
            logger.then_some(log::fmi3_log_message as fmi_abi::fmi3::LogMessageCallback),
            None,
        )
    };
    (c, sink)
}

#[test]
fn a_wrong_instantiation_token_is_refused_with_a_logged_reason() {
    let plant = loaded(Which::Plant);
    let ftc = loaded(Which::Ftc);
    for (fmu, other) in [(&plant, &ftc), (&ftc, &plant)] {
        let wrong = other.guid.clone();
        let braces_off = fmu.guid.trim_matches(|c| c == '{' || c == '}').to_string();
        for token in [
            Some(wrong.as_str()),
            Some(""),
            Some("%s%n"),
            Some(braces_off.as_str()),
            None,
        ] {
            let (c, sink) = instantiate(fmu, token, true);
            assert!(
                c.is_null(),
                "{}: token {token:?} accepted",
                fmu.which.model_identifier()
            );
            let msgs = sink.all();
            assert_eq!(msgs.len(), 1, "{msgs:?}");
            assert_eq!(msgs[0].status, abi::ERROR);
            assert!(
                msgs[0].message.starts_with("fmi3InstantiateCoSimulation: ")
                    && msgs[0].message.contains("instantiationToken"),
                "{msgs:?}"
            );
        }
        // And without a logger: NULL, and nothing to crash on.
        assert!(instantiate(fmu, Some(&wrong), false).0.is_null());
        let (c, _sink) = instantiate(fmu, Some(&fmu.guid), true);
        assert!(!c.is_null(), "the right token");
        unsafe { (fmu.api3.free_instance)(c) };
    }
}

#[test]
fn a_null_log_message_is_legal_the_instance_works_and_logs_nothing() {
    for which in Which::BOTH {
        let fmu = loaded(which);
        // The same run with and without a logger (logging on in both): the same outputs.
        let mut outputs = Vec::new();
        for logger in [true, false] {
            let (c, sink) = instantiate(&fmu, Some(&fmu.guid), logger);
            assert!(
                !c.is_null(),
                "{}: NULL logMessage refused",
                which.model_identifier()
            );
            unsafe {
                assert_eq!(
                    (fmu.api3.set_debug_logging)(c, 1, 0, core::ptr::null()),
                    abi::OK
                );
                assert_eq!(
                    (fmu.api3.enter_initialization_mode)(c, 0, 0.0, 0.0, 0, 0.0),
                    abi::OK
                );
                assert_eq!((fmu.api3.exit_initialization_mode)(c), abi::OK);
            }
            let refs = &fmu.refs3[0];
            let total: usize = refs
                .iter()
                .map(|r| fmu.var3(*r).unwrap().elements.len())
                .sum();
            let mut t = 0.0;
            let mut out = vec![0.0; total];
            for _ in 0..100 {
                let (mut e, mut term, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
                let r = unsafe {
                    (fmu.api3.do_step)(c, t, H, 1, &mut e, &mut term, &mut early, &mut last)
                };
                assert_eq!(r, abi::OK);
                t += H;
                let r = unsafe {
                    (fmu.api3.get_float64)(c, refs.as_ptr(), refs.len(), out.as_mut_ptr(), total)
                };
                assert_eq!(r, abi::OK);
                outputs.push((logger, out.iter().map(|x| x.to_bits()).collect::<Vec<_>>()));
            }
            // Errors still come back as fmi3Error without a logger to report them to.
            let mut one = [0.0];
            let r = unsafe { (fmu.api3.get_float64)(c, refs.as_ptr(), 1, one.as_mut_ptr(), 0) };
            assert_eq!(r, abi::ERROR);
            assert_eq!(unsafe { (fmu.api3.enter_event_mode)(c) }, abi::ERROR);
            unsafe { (fmu.api3.free_instance)(c) };
            if logger {
                assert!(!sink.is_empty(), "logging on with a logger logs (logCalls)");
            } else {
                assert!(sink.is_empty(), "nothing can have been logged");
            }
        }
        let (with, without): (Vec<_>, Vec<_>) = outputs.into_iter().partition(|(l, _)| *l);
        assert_eq!(
            with.into_iter().map(|x| x.1).collect::<Vec<_>>(),
            without.into_iter().map(|x| x.1).collect::<Vec<_>>(),
            "{}: the logger changes nothing",
            which.model_identifier()
        );
    }
}
