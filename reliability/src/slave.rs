//! A plain master-side wrapper of one instance, for the hostile-input cases, the threads
//! test and the soak: instantiate with our logger, set parameters by name, initialise, step,
//! read by value reference into preallocated arrays. Every call goes through the C ABI of the
//! loaded binary; statuses are returned as they come.

use crate::abi::{self, C};
use crate::fmu::Loaded;
use crate::log::{self, Entry, Sink};
use core::ffi::c_char;
use fmi_abi::fmi2::CallbackFunctions;
use std::ffi::CString;

/// One instance. Not `Sync`; `Send`, so each thread of the threads test owns its own.
pub struct Slave<'a> {
    pub fmu: &'a Loaded,
    c: C,
    sink: Box<Sink>,
    _callbacks: Box<CallbackFunctions>,
    /// The FMU time as the master tracks it (t_k = k h, SPEC §9).
    pub time: f64,
}

// SAFETY: the instance is only used through `&mut self` (FMI: calls on one instance are
// serialized); the layer's instances may move between threads (docs/fmi.md), and the sink is
// only touched by calls on this instance.
unsafe impl Send for Slave<'_> {}

impl<'a> Slave<'a> {
    /// Instantiate (Co-Simulation, the right GUID, logging off) with `resources` as
    /// `fmuResourceLocation` (a `file:` URI, or None).
    pub fn new(fmu: &'a Loaded, name: &str, resources: Option<&str>) -> Result<Self, String> {
        let sink = Box::<Sink>::default();
        let cb = Box::new(log::callbacks(&*sink, true));
        let name = CString::new(name).map_err(|e| e.to_string())?;
        let guid = CString::new(fmu.guid.clone()).map_err(|e| e.to_string())?;
        let res = resources
            .map(CString::new)
            .transpose()
            .map_err(|e| e.to_string())?;
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            (fmu.api.instantiate)(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                res.as_ref().map_or(core::ptr::null(), |r| r.as_ptr()),
                &*cb,
                0,
                0,
            )
        };
        if c.is_null() {
            return Err(format!("fmi2Instantiate returned NULL: {:?}", sink.all()));
        }
        Ok(Slave {
            fmu,
            c,
            sink,
            _callbacks: cb,
            time: 0.0,
        })
    }

    pub fn messages(&self) -> Vec<Entry> {
        self.sink.all()
    }

    /// The messages since the last call of `take_messages`.
    pub fn take_messages(&mut self) -> Vec<Entry> {
        let m = self.sink.all();
        self.sink.clear();
        m
    }

    fn check(&self, what: &str, r: i32) -> Result<(), String> {
        if r == abi::OK {
            Ok(())
        } else {
            Err(format!(
                "{what} returned {}: {:?}",
                abi::status_name(r),
                self.sink.all().last()
            ))
        }
    }

    /// SetupExperiment (no tolerance, no stop time), EnterInitializationMode, the parameters
    /// (Reals, then Integers), ExitInitializationMode.
    pub fn initialize(
        &mut self,
        start: f64,
        reals: &[(&str, f64)],
        integers: &[(&str, i32)],
    ) -> Result<(), String> {
        // SAFETY (all calls below): `self.c` is live.
        let r = unsafe { (self.fmu.api.setup_experiment)(self.c, 0, 0.0, start, 0, 0.0) };
        self.check("fmi2SetupExperiment", r)?;
        let r = unsafe { (self.fmu.api.enter_initialization_mode)(self.c) };
        self.check("fmi2EnterInitializationMode", r)?;
        for (name, x) in reals {
            let r = self.set_real(self.fmu.vr(name), *x);
            self.check(&format!("fmi2SetReal({name} = {x})"), r)?;
        }
        for (name, x) in integers {
            let vr = self.fmu.vr(name);
            let r = unsafe { (self.fmu.api.set_integer)(self.c, &vr, 1, x) };
            self.check(&format!("fmi2SetInteger({name} = {x})"), r)?;
        }
        let r = unsafe { (self.fmu.api.exit_initialization_mode)(self.c) };
        self.check("fmi2ExitInitializationMode", r)?;
        self.time = start;
        Ok(())
    }

    /// `fmi2SetString` of one variable by name.
    pub fn set_string(&mut self, name: &str, text: &str) -> Result<(), String> {
        let vr = self.fmu.vr(name);
        let text = CString::new(text).map_err(|e| e.to_string())?;
        let p = text.as_ptr();
        // SAFETY: `self.c` is live; one vr and one NUL-terminated string.
        let r = unsafe { (self.fmu.api.set_string)(self.c, &vr, 1, &p) };
        self.check(&format!("fmi2SetString({name})"), r)
    }

    pub fn set_real(&mut self, vr: u32, x: f64) -> i32 {
        unsafe { (self.fmu.api.set_real)(self.c, &vr, 1, &x) }
    }

    pub fn set_reals(&mut self, vrs: &[u32], xs: &[f64]) -> i32 {
        assert_eq!(vrs.len(), xs.len());
        unsafe { (self.fmu.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }

    pub fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> i32 {
        assert_eq!(vrs.len(), out.len());
        unsafe { (self.fmu.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    /// One Real by name (panics on a non-OK status).
    pub fn real(&mut self, name: &str) -> f64 {
        let mut x = [f64::NAN];
        let r = self.get_reals(&[self.fmu.vr(name)], &mut x);
        assert_eq!(r, abi::OK, "reading {name}: {:?}", self.sink.all().last());
        x[0]
    }

    /// `fmi2DoStep(t, h)` at the master's time; on fmi2OK the time advances to t_k+1 given by
    /// the caller (`next`), so a master can use t_k = k h.
    pub fn step_to(&mut self, h: f64, next: f64) -> i32 {
        let r = unsafe { (self.fmu.api.do_step)(self.c, self.time, h, 1) };
        if r == abi::OK {
            self.time = next;
        }
        r
    }

    /// `fmi2DoStep(t, h)`, t += h on fmi2OK.
    pub fn step(&mut self, h: f64) -> i32 {
        let next = self.time + h;
        self.step_to(h, next)
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&mut self) -> (i32, f64) {
        let mut t = f64::NAN;
        let r = unsafe { (self.fmu.api.get_real_status)(self.c, 2, &mut t) };
        (r, t)
    }

    /// The serialized FMUstate (get, serialize, free).
    pub fn state_bytes(&mut self) -> Result<Vec<u8>, String> {
        let api = &self.fmu.api;
        let mut s = core::ptr::null_mut();
        self.check("fmi2GetFMUstate", unsafe {
            (api.get_fmu_state)(self.c, &mut s)
        })?;
        let mut n = 0;
        self.check("fmi2SerializedFMUstateSize", unsafe {
            (api.serialized_fmu_state_size)(self.c, s, &mut n)
        })?;
        let mut b = vec![0u8; n];
        self.check("fmi2SerializeFMUstate", unsafe {
            (api.serialize_fmu_state)(self.c, s, b.as_mut_ptr() as *mut c_char, n)
        })?;
        self.check("fmi2FreeFMUstate", unsafe {
            (api.free_fmu_state)(self.c, &mut s)
        })?;
        Ok(b)
    }

    /// The raw component (for tests that call the ABI directly).
    pub fn component(&self) -> C {
        self.c
    }
}

impl Drop for Slave<'_> {
    fn drop(&mut self) {
        // SAFETY: live, not used again.
        unsafe { (self.fmu.api.free_instance)(self.c) };
    }
}
