//! A tiny FMI 2.0 host for the ABI tests: loads the fixture `.so` with libloading and calls it
//! only through the C ABI. The logger is the C-variadic function of `tests/c/logger.c`.
#![allow(dead_code, non_snake_case)]

use core::ffi::{c_char, c_int, c_void};
use fmi_abi::Complete;
use fmi_abi::fmi2::CallbackFunctions;
use libloading::Library;
use std::ffi::{CStr, CString};
use std::path::PathBuf;
use std::sync::Mutex;

/// Value references of the fixture (the test cannot link the cdylib; `abi.rs` checks these
/// against the modelDescription.xml read from the binary).
pub mod vr {
    pub const TIME: u32 = 0;
    pub const M: u32 = 1;
    pub const K: u32 = 2;
    pub const C: u32 = 3;
    pub const X0: u32 = 4;
    pub const V0: u32 = 5;
    pub const F: u32 = 6;
    pub const X: u32 = 7;
    pub const V: u32 = 8;
    pub const A: u32 = 9;
    pub const OMEGA_N: u32 = 10;
    pub const ENERGY: u32 = 11;
    pub const SUBSTEPS: u32 = 12;
    pub const STEPS: u32 = 13;
    pub const MOVING: u32 = 14;
    pub const LABEL: u32 = 15;
    pub const STATUS: u32 = 16;
    pub const FAULT_MODE: u32 = 17;
    pub const ENABLED: u32 = 18;
    pub const ALL: [(&str, u32); 19] = [
        ("time", TIME),
        ("m", M),
        ("k", K),
        ("c", C),
        ("x0", X0),
        ("v0", V0),
        ("F", F),
        ("x", X),
        ("v", V),
        ("a", A),
        ("omega_n", OMEGA_N),
        ("energy", ENERGY),
        ("substeps", SUBSTEPS),
        ("steps", STEPS),
        ("moving", MOVING),
        ("label", LABEL),
        ("status", STATUS),
        ("fault_mode", FAULT_MODE),
        ("enabled", ENABLED),
    ];
}

pub const OK: i32 = 0;
pub const WARNING: i32 = 1;
pub const DISCARD: i32 = 2;
pub const ERROR: i32 = 3;
pub const FATAL: i32 = 4;

#[link(name = "fixture_logger", kind = "static")]
unsafe extern "C" {
    fn fixture_c_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
}

#[derive(Clone, Debug)]
pub struct Entry {
    pub instance: String,
    pub status: i32,
    pub category: String,
    /// The format string the FMU passed (must always be "%s").
    pub format: String,
    /// What a C host prints.
    pub message: String,
}

#[derive(Default)]
pub struct Sink {
    pub entries: Mutex<Vec<Entry>>,
}

impl Sink {
    pub fn all(&self) -> Vec<Entry> {
        self.entries.lock().unwrap().clone()
    }
    pub fn take(&self) -> Vec<Entry> {
        std::mem::take(&mut *self.entries.lock().unwrap())
    }
    pub fn has(&self, needle: &str) -> bool {
        self.all().iter().any(|e| e.message.contains(needle))
    }
}

/// Called by the C logger.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fixture_record_log(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    formatted: *const c_char,
) {
    let s = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    let sink = unsafe { &*(env as *const Sink) };
    sink.entries.lock().unwrap().push(Entry {
        instance: s(instance),
        status,
        category: s(category),
        format: s(format),
        message: s(formatted),
    });
}

pub type C = *mut c_void;

/// The layer's own export (`fmi2::ffi::text_kind`): not part of the standard.
type GetText = unsafe extern "C" fn(c_int, *mut c_char, usize) -> usize;

/// Function table of the fixture (`fmi_abi`'s, all of it), resolved once per test; derefs to
/// the FMI 2.0 functions.
pub struct Api {
    functions: fmi_abi::fmi2::Functions<Complete>,
    pub get_text: GetText,
    /// Kept last: the function pointers are valid while the library is loaded.
    _lib: Library,
}

impl std::ops::Deref for Api {
    type Target = fmi_abi::fmi2::Functions<Complete>;
    fn deref(&self) -> &Self::Target {
        &self.functions
    }
}

/// `FMI2_FIXTURE_SO`, else `target/<profile>/libfmi2_fixture.so`, built once per test process
/// (`cargo test` does not build a cdylib-only crate's library for its integration tests).
pub fn so_path() -> PathBuf {
    if let Ok(p) = std::env::var("FMI2_FIXTURE_SO") {
        return PathBuf::from(p);
    }
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| fmu_tests::cdylib("fmi2_fixture", "libfmi2_fixture.so"))
        .clone()
}

impl Api {
    pub fn load() -> Api {
        let path = so_path();
        let lib = unsafe { Library::new(&path) }
            .unwrap_or_else(|e| panic!("cannot load {}: {e}", path.display()));
        let functions = unsafe { fmi_abi::fmi2::Functions::<Complete>::resolve(&lib) }
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let get_text: GetText = *unsafe { lib.get(b"fmi2rs_get_text\0") }
            .unwrap_or_else(|e| panic!("symbol fmi2rs_get_text: {e}"));
        Api {
            functions,
            get_text,
            _lib: lib,
        }
    }

    pub fn text(&self, kind: i32) -> String {
        let n = unsafe { (self.get_text)(kind, std::ptr::null_mut(), 0) };
        assert!(n > 0);
        let mut b = vec![0u8; n];
        unsafe { (self.get_text)(kind, b.as_mut_ptr() as *mut c_char, n) };
        b.pop();
        String::from_utf8(b).unwrap()
    }

    pub fn guid(&self) -> String {
        self.text(fmi2::ffi::text_kind::GUID)
    }
}

/// One instance with its own log sink. Dropping frees it.
pub struct Fmu<'a> {
    pub api: &'a Api,
    pub c: C,
    pub sink: Box<Sink>,
    _callbacks: Box<CallbackFunctions>,
}

pub fn callbacks(sink: &Sink) -> Box<CallbackFunctions> {
    Box::new(CallbackFunctions {
        logger: Some(fixture_c_logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: sink as *const Sink as *mut c_void,
    })
}

impl<'a> Fmu<'a> {
    /// Instantiate with the right GUID, Co-Simulation, logging off.
    pub fn new(api: &'a Api, name: &str) -> Fmu<'a> {
        Self::try_new(api, name, &api.guid(), 1, false).expect("fmi2Instantiate returned NULL")
    }

    pub fn try_new(
        api: &'a Api,
        name: &str,
        guid: &str,
        fmu_type: i32,
        logging_on: bool,
    ) -> Result<Fmu<'a>, Vec<Entry>> {
        let sink = Box::<Sink>::default();
        let cb = callbacks(&sink);
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        let c = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                c"file:///nonexistent/resources".as_ptr(),
                &*cb,
                0,
                logging_on as c_int,
            )
        };
        if c.is_null() {
            return Err(sink.all());
        }
        Ok(Fmu {
            api,
            c,
            sink,
            _callbacks: cb,
        })
    }

    /// Instantiated → stepComplete at t = 0 with stop time `stop`.
    pub fn initialized(api: &'a Api, name: &str, stop: Option<f64>) -> Fmu<'a> {
        let f = Fmu::new(api, name);
        assert_eq!(f.setup(0.0, stop), OK);
        assert_eq!(f.enter(), OK);
        assert_eq!(f.exit(), OK);
        f
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> i32 {
        unsafe {
            (self.api.setup_experiment)(
                self.c,
                0,
                0.0,
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter(&self) -> i32 {
        unsafe { (self.api.enter_initialization_mode)(self.c) }
    }
    pub fn exit(&self) -> i32 {
        unsafe { (self.api.exit_initialization_mode)(self.c) }
    }
    pub fn step(&self, t: f64, h: f64) -> i32 {
        unsafe { (self.api.do_step)(self.c, t, h, 1) }
    }
    pub fn reals(&self, vrs: &[u32]) -> Result<Vec<f64>, i32> {
        let mut out = vec![f64::from_bits(0xdead_beef); vrs.len()];
        match unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) } {
            OK => Ok(out),
            s => Err(s),
        }
    }
    pub fn real(&self, vr: u32) -> f64 {
        self.reals(&[vr]).unwrap()[0]
    }
    pub fn set_reals(&self, vrs: &[u32], vals: &[f64]) -> i32 {
        unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
    pub fn integer(&self, vr: u32) -> i32 {
        let mut v = 0;
        assert_eq!(
            unsafe { (self.api.get_integer)(self.c, &vr, 1, &mut v) },
            OK
        );
        v
    }
    pub fn set_integer(&self, vr: u32, v: i32) -> i32 {
        unsafe { (self.api.set_integer)(self.c, &vr, 1, &v) }
    }
    pub fn boolean(&self, vr: u32) -> i32 {
        let mut v = -1;
        assert_eq!(
            unsafe { (self.api.get_boolean)(self.c, &vr, 1, &mut v) },
            OK
        );
        v
    }
    pub fn set_boolean(&self, vr: u32, v: i32) -> i32 {
        unsafe { (self.api.set_boolean)(self.c, &vr, 1, &v) }
    }
    pub fn string(&self, vr: u32) -> String {
        let mut p: *const c_char = std::ptr::null();
        assert_eq!(unsafe { (self.api.get_string)(self.c, &vr, 1, &mut p) }, OK);
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
    pub fn set_string(&self, vr: u32, s: &str) -> i32 {
        let cs = CString::new(s).unwrap();
        let p = cs.as_ptr();
        unsafe { (self.api.set_string)(self.c, &vr, 1, &p) }
    }
    pub fn get_state(&self) -> *mut c_void {
        let mut s = std::ptr::null_mut();
        assert_eq!(unsafe { (self.api.get_fmu_state)(self.c, &mut s) }, OK);
        s
    }
    pub fn set_state(&self, s: *mut c_void) -> i32 {
        unsafe { (self.api.set_fmu_state)(self.c, s) }
    }
    pub fn serialize(&self, s: *mut c_void) -> Vec<u8> {
        let mut n = 0usize;
        assert_eq!(
            unsafe { (self.api.serialized_fmu_state_size)(self.c, s, &mut n) },
            OK
        );
        let mut b = vec![0u8; n];
        assert_eq!(
            unsafe { (self.api.serialize_fmu_state)(self.c, s, b.as_mut_ptr() as *mut c_char, n) },
            OK
        );
        b
    }
    pub fn deserialize(&self, b: &[u8]) -> Result<*mut c_void, i32> {
        let mut s = std::ptr::null_mut();
        match unsafe {
            (self.api.de_serialize_fmu_state)(self.c, b.as_ptr() as *const c_char, b.len(), &mut s)
        } {
            OK => Ok(s),
            e => Err(e),
        }
    }
    pub fn free_state(&self, mut s: *mut c_void) -> i32 {
        let r = unsafe { (self.api.free_fmu_state)(self.c, &mut s) };
        if r == OK {
            assert!(s.is_null());
        }
        r
    }
    pub fn last_successful_time(&self) -> f64 {
        let mut t = f64::NAN;
        assert_eq!(unsafe { (self.api.get_real_status)(self.c, 2, &mut t) }, OK);
        t
    }
    /// Every log line so far must have used the "%s" format.
    pub fn assert_percent_s(&self) {
        for e in self.sink.all() {
            assert_eq!(e.format, "%s", "log line not sent as (\"%s\", msg): {e:?}");
        }
    }
}

impl Drop for Fmu<'_> {
    fn drop(&mut self) {
        self.assert_percent_s();
        unsafe { (self.api.free_instance)(self.c) };
    }
}
