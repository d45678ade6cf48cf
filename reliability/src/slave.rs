//! A plain master-side wrapper of one instance, for the hostile-input cases, the threads
//! test and the soak: instantiate with our logger, set parameters by name, initialise, step,
//! read by value reference into preallocated arrays. Every call goes through the C ABI of the
//! loaded binary; statuses are returned as they come.
//!
//! [`Slave::new_in`] drives the FMI 3.0 ABI of the same binary instead, behind the same
//! methods: every call goes through the standard's [`Face`](crate::face::Face), with no
//! per-standard code here. References stay the FMI 2.0 element references (`y[3]`), and an FMI
//! 3.0 call reads or writes the arrays that hold them (docs/fmi.md, "FMI 3.0") — so every case
//! written for FMI 2.0 runs through FMI 3.0 unchanged.

use crate::abi::{self, C};
use crate::face::{self, Face};
use crate::fmu::Loaded;
use crate::fuzz::Std;
use crate::log::{self, Entry, Sink};
use fmi_abi::fmi2::CallbackFunctions;
use std::ffi::CString;

/// One instance. Not `Sync`; `Send`, so each thread of the threads test owns its own.
pub struct Slave<'a> {
    pub fmu: &'a Loaded,
    face: Box<dyn Face + 'a>,
    c: C,
    sink: Box<Sink>,
    _callbacks: Box<CallbackFunctions>,
    /// The FMU time as the master tracks it (t_k = k h, SPEC §9).
    pub time: f64,
    pub std: Std,
    /// FMI 3.0: `lastSuccessfulTime` of the last fmi3DoStep (FMI 3.0 has no status query).
    last_successful: f64,
}

// SAFETY: the instance is only used through `&mut self` (FMI: calls on one instance are
// serialized); the layer's instances may move between threads (docs/fmi.md), and the sink is
// only touched by calls on this instance.
unsafe impl Send for Slave<'_> {}

impl<'a> Slave<'a> {
    /// Instantiate (Co-Simulation, the right GUID, logging off) with `resources` as
    /// `fmuResourceLocation` (a `file:` URI, or None).
    pub fn new(fmu: &'a Loaded, name: &str, resources: Option<&str>) -> Result<Self, String> {
        Self::new_in(fmu, name, resources, Std::Fmi2)
    }

    /// As [`Slave::new`], through the `std` ABI (FMI 3.0: `fmi3InstantiateCoSimulation` with
    /// the instantiation token, the URI's path as `resourcePath`, our `logMessage`).
    pub fn new_in(
        fmu: &'a Loaded,
        name: &str,
        resources: Option<&str>,
        std: Std,
    ) -> Result<Self, String> {
        let face = face::of(fmu, std);
        let sink = Box::<Sink>::default();
        let cb = Box::new(log::callbacks(&*sink, true));
        let name = CString::new(name).map_err(|e| e.to_string())?;
        let res = resources
            .map(CString::new)
            .transpose()
            .map_err(|e| e.to_string())?;
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe { face.instantiate(&name, res.as_deref(), &sink, &cb) };
        if c.is_null() {
            return Err(format!(
                "{std:?}: instantiation returned NULL: {:?}",
                sink.all()
            ));
        }
        Ok(Slave {
            fmu,
            face,
            c,
            sink,
            _callbacks: cb,
            time: 0.0,
            std,
            last_successful: 0.0,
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

    /// The experiment (no tolerance, no stop time), EnterInitializationMode, the parameters
    /// (Reals, then Integers), ExitInitializationMode.
    pub fn initialize(
        &mut self,
        start: f64,
        reals: &[(&str, f64)],
        integers: &[(&str, i32)],
    ) -> Result<(), String> {
        // SAFETY (all calls below): `self.c` is live, made by this face.
        unsafe { self.face.enter_initialization(self.c, start) }
            .or_else(|(what, r)| self.check(what, r))?;
        for (name, x) in reals {
            let r = self.set_real(self.fmu.vr(name), *x);
            self.check(&format!("set Real {name} = {x}"), r)?;
        }
        for (name, x) in integers {
            let r = self.set_integer(self.fmu.vr(name), *x);
            self.check(&format!("set Integer {name} = {x}"), r)?;
        }
        let r = unsafe { self.face.shared().exit_initialization_mode(self.c) };
        self.check("ExitInitializationMode", r)?;
        self.time = start;
        self.last_successful = start;
        Ok(())
    }

    /// One scalar Integer (an Int32 in FMI 3.0).
    pub fn set_integer(&mut self, vr: u32, x: i32) -> i32 {
        // SAFETY: `self.c` is live.
        unsafe { self.face.set_integer(self.c, vr, x) }
    }

    /// One String by name.
    pub fn set_string(&mut self, name: &str, text: &str) -> Result<(), String> {
        let vr = self.fmu.vr(name);
        let text = CString::new(text).map_err(|e| e.to_string())?;
        // SAFETY: `self.c` is live.
        let r = unsafe { self.face.set_string(self.c, vr, &text) };
        self.check(&format!("set String {name}"), r)
    }

    pub fn set_real(&mut self, vr: u32, x: f64) -> i32 {
        self.set_reals(&[vr], &[x])
    }

    /// Set Reals by element reference (FMI 3.0: the arrays holding them).
    pub fn set_reals(&mut self, vrs: &[u32], xs: &[f64]) -> i32 {
        // SAFETY: `self.c` is live.
        unsafe { self.face.set_reals(self.c, vrs, xs) }
    }

    /// Read Reals by element reference (FMI 3.0: the arrays holding them).
    pub fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> i32 {
        // SAFETY: `self.c` is live.
        unsafe { self.face.get_reals(self.c, vrs, out) }
    }

    /// One Real by name (panics on a non-OK status).
    pub fn real(&mut self, name: &str) -> f64 {
        let mut x = [f64::NAN];
        let r = self.get_reals(&[self.fmu.vr(name)], &mut x);
        assert_eq!(r, abi::OK, "reading {name}: {:?}", self.sink.all().last());
        x[0]
    }

    /// A step `(t, h)` at the master's time; on OK the time advances to t_k+1 given by the
    /// caller (`next`), so a master can use t_k = k h.
    pub fn step_to(&mut self, h: f64, next: f64) -> i32 {
        // SAFETY: `self.c` is live.
        let (r, last) = unsafe { self.face.do_step(self.c, self.time, h) };
        if let Some(last) = last {
            self.last_successful = last;
        }
        if r == abi::OK {
            self.time = next;
        }
        r
    }

    /// A step, t += h on OK.
    pub fn step(&mut self, h: f64) -> i32 {
        let next = self.time + h;
        self.step_to(h, next)
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`; FMI 3.0: the last step's
    /// `lastSuccessfulTime`.
    pub fn last_successful_time(&mut self) -> (i32, f64) {
        // SAFETY: `self.c` is live.
        unsafe { self.face.last_successful_time(self.c) }.unwrap_or((abi::OK, self.last_successful))
    }

    /// The serialized FMUstate (get, serialize, free).
    pub fn state_bytes(&mut self) -> Result<Vec<u8>, String> {
        let api = self.face.shared();
        let mut s = core::ptr::null_mut();
        // SAFETY (all four): `self.c` is live; the pointers are valid locals.
        self.check("GetFMUState", unsafe { api.get_fmu_state(self.c, &mut s) })?;
        let mut n = 0;
        self.check("SerializedFMUStateSize", unsafe {
            api.serialized_fmu_state_size(self.c, s, &mut n)
        })?;
        let mut b = vec![0u8; n];
        self.check("SerializeFMUState", unsafe {
            api.serialize_fmu_state(self.c, s, b.as_mut_ptr(), n)
        })?;
        self.check("FreeFMUState", unsafe {
            api.free_fmu_state(self.c, &mut s)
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
        unsafe { self.face.shared().free_instance(self.c) }
    }
}
