//! The FMI 3.0 functions on a small model, called in-process through `fmi3::ffi` as the export
//! macro's wrappers call them: the FMI 3.0 specific bad input — a wrong `nValues`, an array
//! parameter set in Step Mode, a wrong instantiation token, a NULL `logMessage` — is each a
//! logged `fmi3Error` that changes nothing and does not crash.

use core::ffi::{c_char, c_int, c_void};
use fmi_core::blocks::{block, concat};
use fmi_core::{
    CoSimModel, InstantiationInfo, Interface, Log, MachineState, ModelError, ModelInfo, Standard,
    StepOutcome, Variable, indexed_names,
};
use fmi3::ffi as f;
use fmi3::types::*;
use std::ffi::{CStr, CString};
use std::sync::Mutex;

/// `x' = -k x` per element, `k` a fixed parameter array, `x` outputs; a step with the input
/// `u` above 1 is discarded (nothing computed).
struct Decay {
    k: [f64; 3],
    x: [f64; 3],
    u: f64,
}

const TIME: [Variable; 1] = [Variable::real("time", 0).independent()];
const K: [Variable; 3] = block(
    Variable::real("", 0).parameter(1.0).min(0.0),
    100,
    indexed_names!("k"; 1 2 3),
    ["rate", "rate", "rate"],
);
const X: [Variable; 3] = block(
    Variable::real("", 0).output().depends_on(&[]),
    200,
    indexed_names!("x"; 1 2 3),
    ["state", "state", "state"],
);
const U: [Variable; 1] = [Variable::real("u", 300).input(0.0)];
static TABLE: [Variable; 8] = concat(&[&TIME, &K, &X, &U]);

const INFO: ModelInfo = ModelInfo::new("decay", "Decay");

impl CoSimModel for Decay {
    fn interface(_: &InstantiationInfo) -> Result<&'static Interface, ModelError> {
        Ok(Interface::compiled(&INFO, &TABLE)?)
    }
    fn new(_: &InstantiationInfo, _: &'static Interface) -> Result<Self, ModelError> {
        Ok(Decay {
            k: [1.0; 3],
            x: [1.0; 3],
            u: 0.0,
        })
    }
    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        match vr {
            100..=102 => Ok(self.k[(vr - 100) as usize]),
            200..=202 => Ok(self.x[(vr - 200) as usize]),
            300 => Ok(self.u),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }
    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError> {
        match vr {
            100..=102 => self.k[(vr - 100) as usize] = v,
            300 => self.u = v,
            _ => return Err(ModelError::unknown_vr(vr)),
        }
        Ok(())
    }
    fn do_step(&mut self, _t: f64, h: f64, _: &mut Log) -> Result<StepOutcome, ModelError> {
        if self.u > 1.0 {
            return Err(ModelError::discard(format!("u = {} > 1", self.u)));
        }
        for (x, k) in self.x.iter_mut().zip(self.k) {
            *x *= (-k * h).exp();
        }
        Ok(StepOutcome::Complete)
    }
    fn save_state(&self, out: &mut Vec<u8>) {
        for v in self.k.iter().chain(&self.x).chain([&self.u]) {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    fn restore_state(&mut self, b: &[u8]) -> Result<(), ModelError> {
        if b.len() != 56 {
            return Err(ModelError::invalid("bad state"));
        }
        let v: Vec<f64> = b
            .chunks(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        self.k.copy_from_slice(&v[..3]);
        self.x.copy_from_slice(&v[3..6]);
        self.u = v[6];
        Ok(())
    }
}

/// Another standard on the same core (its own magic word), to see that an FMI 3.0 instance
/// is refused by functions made for another standard.
struct Other;

impl Standard for Other {
    const NAME: &'static str = "other";
    const INSTANCE_MAGIC: u64 = u64::from_le_bytes(*b"OTHRINST");
    const DO_STEP: &'static str = "otherDoStep";
    const TOKEN: &'static str = "token";
    const TRUE: &'static str = "true";
    const FALSE: &'static str = "false";
    const DISCARD_KEEPS_STEP_MODE: bool = false;
    type InstanceData = ();
    fn state_name(s: MachineState) -> &'static str {
        s.name()
    }
    fn instance_data(_: &'static Interface) -> Result<(), String> {
        Ok(())
    }
}

static LOG: Mutex<Vec<(usize, i32, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn logger(
    env: *mut c_void,
    status: c_int,
    _cat: *const c_char,
    msg: *const c_char,
) {
    let m = unsafe { CStr::from_ptr(msg) }
        .to_string_lossy()
        .into_owned();
    LOG.lock().unwrap().push((env as usize, status, m));
}

/// The messages logged for environment `env` since the last call.
fn take_log(env: usize) -> String {
    let mut l = LOG.lock().unwrap();
    let (mine, rest): (Vec<_>, Vec<_>) = l.drain(..).partition(|(e, _, _)| *e == env);
    *l = rest;
    mine.into_iter()
        .map(|(_, _, m)| m)
        .collect::<Vec<_>>()
        .join("\n")
}

fn token() -> CString {
    CString::new(fmi_core::interface::<Decay>().unwrap().guid()).unwrap()
}

fn instantiate(env: usize, token: &CStr, logged: bool) -> fmi3Instance {
    let name = c"decay";
    unsafe {
        f::instantiate_co_simulation::<Decay>(
            name.as_ptr(),
            token.as_ptr(),
            c"/nowhere/".as_ptr(),
            0,
            0,
            0,
            0,
            core::ptr::null(),
            0,
            env as *mut c_void,
            if logged { Some(logger) } else { None },
            None,
        )
    }
}

fn in_step_mode(env: usize, logged: bool) -> fmi3Instance {
    let c = instantiate(env, &token(), logged);
    assert!(!c.is_null());
    unsafe {
        assert_eq!(
            f::enter_initialization_mode::<Decay>(c, 0, 0.0, 0.0, 0, 0.0),
            fmi3Status::OK
        );
        assert_eq!(f::exit_initialization_mode::<Decay>(c), fmi3Status::OK);
    }
    c
}

fn get(c: fmi3Instance, vrs: &[u32], n: usize) -> (fmi3Status, Vec<f64>) {
    let mut out = vec![-7.0; n + 2];
    let s = unsafe { f::get_float64::<Decay>(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n) };
    (s, out)
}

#[test]
fn a_wrong_n_values_is_a_logged_error_that_reads_and_writes_nothing() {
    let c = in_step_mode(1, true);
    for n in [2usize, 4, 0] {
        let (s, out) = get(c, &[100], n);
        assert_eq!(s, fmi3Status::Error);
        assert!(out.iter().all(|&x| x == -7.0), "nothing written: {out:?}");
        let log = take_log(1);
        assert!(
            log.contains(&format!("nValues = {n}")) && log.contains("hold 3 values"),
            "{log}"
        );
    }
    // A setter with a wrong count changes nothing, even in a state where k is settable.
    let c2 = instantiate(11, &token(), true);
    let v = [5.0; 4];
    let s = unsafe { f::set_float64::<Decay>(c2, [100u32].as_ptr(), 1, v.as_ptr(), 4) };
    assert_eq!(s, fmi3Status::Error);
    assert!(take_log(11).contains("nValues = 4"));
    unsafe {
        f::enter_initialization_mode::<Decay>(c2, 0, 0.0, 0.0, 0, 0.0);
    }
    assert_eq!(get(c2, &[100], 3).1[..3], [1.0; 3]);
    // The right count reads the whole array, the time and a second array in one call.
    let (s, out) = get(c, &[200, 0, 100], 7);
    assert_eq!(s, fmi3Status::OK);
    assert_eq!(out[..7], [1.0, 1.0, 1.0, 0.0, 1.0, 1.0, 1.0]);
    unsafe {
        f::free_instance::<Decay>(c);
        f::free_instance::<Decay>(c2);
    }
}

#[test]
fn an_element_reference_is_not_an_fmi3_variable() {
    let c = in_step_mode(2, true);
    let (s, _) = get(c, &[201], 1);
    assert_eq!(s, fmi3Status::Error);
    assert!(take_log(2).contains("element 2 of the array \"x\""));
    unsafe { f::free_instance::<Decay>(c) };
}

#[test]
fn a_fixed_parameter_array_is_refused_in_step_mode_and_unchanged() {
    let c = in_step_mode(3, true);
    let v = [0.5; 3];
    let s = unsafe { f::set_float64::<Decay>(c, [100u32].as_ptr(), 1, v.as_ptr(), 3) };
    assert_eq!(s, fmi3Status::Error);
    let log = take_log(3);
    assert!(
        log.contains(
            "\"k[1]\" (causality=parameter, variability=fixed) cannot be set in state Step Mode"
        ),
        "{log}"
    );
    assert_eq!(get(c, &[100], 3).1[..3], [1.0; 3]);
    unsafe { f::free_instance::<Decay>(c) };
}

#[test]
fn a_parameter_array_is_set_in_initialization_mode() {
    let c = instantiate(4, &token(), true);
    unsafe {
        assert_eq!(
            f::enter_initialization_mode::<Decay>(c, 0, 0.0, 0.0, 0, 0.0),
            fmi3Status::OK
        );
        let v = [0.0, 1.0, 2.0];
        assert_eq!(
            f::set_float64::<Decay>(c, [100u32].as_ptr(), 1, v.as_ptr(), 3),
            fmi3Status::OK
        );
        assert_eq!(f::exit_initialization_mode::<Decay>(c), fmi3Status::OK);
        let (mut e, mut t, mut r, mut last) = (true, true, true, -1.0);
        assert_eq!(
            f::do_step::<Decay>(c, 0.0, 0.5, 1, &mut e, &mut t, &mut r, &mut last),
            fmi3Status::OK
        );
        assert!(!e && !t && !r);
        assert_eq!(last, 0.5);
        let x = get(c, &[200], 3).1;
        assert_eq!(x[..3], [1.0, (-0.5f64).exp(), (-1.0f64).exp()]);
        f::free_instance::<Decay>(c);
    }
}

#[test]
fn a_wrong_instantiation_token_gives_null_with_a_logged_reason() {
    let c = instantiate(5, c"{00000000-0000-0000-0000-000000000000}", true);
    assert!(c.is_null());
    let log = take_log(5);
    assert!(
        log.contains(
            "instantiationToken \"{00000000-0000-0000-0000-000000000000}\" does not match"
        ),
        "{log}"
    );
}

#[test]
fn a_null_log_message_callback_is_legal() {
    let c = in_step_mode(6, false);
    // Errors with nothing to log to: still fmi3Error, no crash, nothing logged anywhere.
    assert_eq!(get(c, &[999], 1).0, fmi3Status::Error);
    assert_eq!(get(c, &[100], 1).0, fmi3Status::Error);
    assert_eq!(take_log(6), "");
    assert!(instantiate(6, c"wrong", false).is_null());
    assert_eq!(get(c, &[200], 3).0, fmi3Status::OK);
    unsafe { f::free_instance::<Decay>(c) };
}

#[test]
fn unsupported_functions_and_types_are_logged_errors() {
    let c = in_step_mode(7, true);
    unsafe {
        assert_eq!(
            f::unsupported::<Decay>(c, "fmi3EnterEventMode", f::why::EVENTS),
            fmi3Status::Error
        );
        assert!(
            take_log(7).contains("fmi3EnterEventMode: not supported: this FMU has no Event Mode")
        );
        let s = f::no_variables_of_type::<Decay>(
            c,
            "fmi3GetFloat32",
            "Float32",
            false,
            [200u32].as_ptr(),
            1,
            Some(1),
        );
        assert_eq!(s, fmi3Status::Error);
        assert!(take_log(7).contains("\"x\" of type Float64, not Float32"));
        // No reference: fmi3OK with nValues = 0, an error naming it with any other count.
        for (n_values, want) in [
            (Some(0), fmi3Status::OK),
            (None, fmi3Status::OK),
            (Some(3), fmi3Status::Error),
        ] {
            let s = f::no_variables_of_type::<Decay>(
                c,
                "fmi3SetInt8",
                "Int8",
                true,
                core::ptr::null(),
                0,
                n_values,
            );
            assert_eq!(s, want, "nValues {n_values:?}");
        }
        assert!(
            take_log(7)
                .contains("fmi3SetInt8: nValues = 3, but the 0 value references hold 0 values")
        );
        // An FMI 3.0 instance is not another standard's: that one's functions refuse it,
        // unlogged (the FMU crates check the same against the FMI 2.0 functions).
        assert_eq!(
            fmi_core::frame::terminate::<Decay, Other>(c, "otherTerminate"),
            fmi_core::Status::Error
        );
        f::free_instance::<Decay>(c);
    }
}

#[test]
fn fmu_state_round_trips_through_serialization() {
    let c = in_step_mode(8, true);
    unsafe {
        let mut st: fmi3FMUState = core::ptr::null_mut();
        assert_eq!(f::get_fmu_state::<Decay>(c, &mut st), fmi3Status::OK);
        let mut size = 0usize;
        assert_eq!(
            f::serialized_fmu_state_size::<Decay>(c, st, &mut size),
            fmi3Status::OK
        );
        let mut buf = vec![0u8; size];
        assert_eq!(
            f::serialize_fmu_state::<Decay>(c, st, buf.as_mut_ptr(), size),
            fmi3Status::OK
        );
        let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
        f::do_step::<Decay>(c, 0.0, 1.0, 1, &mut e, &mut t, &mut r, &mut last);
        let mut st2: fmi3FMUState = core::ptr::null_mut();
        assert_eq!(
            f::deserialize_fmu_state::<Decay>(c, buf.as_ptr(), size, &mut st2),
            fmi3Status::OK
        );
        assert_eq!(f::set_fmu_state::<Decay>(c, st2), fmi3Status::OK);
        assert_eq!(get(c, &[200], 3).1[..3], [1.0; 3]);
        assert_eq!(f::free_fmu_state::<Decay>(c, &mut st), fmi3Status::OK);
        assert_eq!(f::free_fmu_state::<Decay>(c, &mut st2), fmi3Status::OK);
        f::free_instance::<Decay>(c);
    }
}

#[test]
fn one_refused_element_refuses_the_whole_call_and_is_named() {
    let c = instantiate(12, &token(), true);
    unsafe {
        assert_eq!(
            f::enter_initialization_mode::<Decay>(c, 0, 0.0, 0.0, 0, 0.0),
            fmi3Status::OK
        );
    }
    let set = |vrs: &[u32], v: &[f64]| unsafe {
        f::set_float64::<Decay>(c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len())
    };
    // The last element below its minimum, or not finite; an output array after a valid one.
    for (vrs, v, why) in [
        (
            &[100u32][..],
            &[0.5, 0.5, -1.0][..],
            "value -1 for \"k[3]\" is outside [0, +inf]",
        ),
        (
            &[100],
            &[0.5, f64::NAN, 0.5],
            "value NaN for \"k[2]\" is not finite",
        ),
        (
            &[100, 200],
            &[0.5; 6],
            "\"x[1]\" (causality=output, variability=continuous) cannot be set",
        ),
    ] {
        assert_eq!(set(vrs, v), fmi3Status::Error, "{why}");
        let log = take_log(12);
        assert!(log.contains(why), "{log}");
        assert_eq!(get(c, &[100], 3).1[..3], [1.0; 3], "nothing written: {why}");
    }
    assert_eq!(set(&[100], &[0.5, 0.25, 0.0]), fmi3Status::OK);
    assert_eq!(get(c, &[100], 3).1[..3], [0.5, 0.25, 0.0]);
    unsafe { f::free_instance::<Decay>(c) };
}

#[test]
fn a_discarded_step_stays_in_step_mode_and_a_retry_succeeds() {
    let c = in_step_mode(13, true);
    let set_u =
        |u: f64| unsafe { f::set_float64::<Decay>(c, [300u32].as_ptr(), 1, [u].as_ptr(), 1) };
    let step = |h: f64| {
        let (mut e, mut t, mut r, mut last) = (true, true, true, -1.0);
        let s = unsafe { f::do_step::<Decay>(c, 0.0, h, 1, &mut e, &mut t, &mut r, &mut last) };
        (s, last)
    };
    assert_eq!(set_u(2.0), fmi3Status::OK);
    assert_eq!(step(0.5), (fmi3Status::Discard, 0.0));
    let log = take_log(13);
    assert!(
        log.contains("u = 2 > 1") && log.contains("(state Step Mode: the step may be retried)"),
        "{log}"
    );
    assert_eq!(get(c, &[200], 3).1[..3], [1.0; 3], "nothing computed");
    // FMI 3.0 §2.2.3: the FMU is as before the call, so the master retries with another input.
    assert_eq!(set_u(0.0), fmi3Status::OK);
    assert_eq!(step(0.5), (fmi3Status::OK, 0.5));
    assert_eq!(get(c, &[200], 3).1[..3], [(-0.5f64).exp(); 3]);
    unsafe { f::free_instance::<Decay>(c) };
}
