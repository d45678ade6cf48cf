//! A plain master-side wrapper of one instance, for the hostile-input cases, the threads
//! test and the soak: instantiate with our logger, set parameters by name, initialise, step,
//! read by value reference into preallocated arrays. Every call goes through the C ABI of the
//! loaded binary; statuses are returned as they come.
//!
//! [`Slave::new_in`] drives the FMI 3.0 ABI of the same binary instead, behind the same
//! methods: references stay the FMI 2.0 element references (`y[3]`), and a call reads or
//! writes the FMI 3.0 arrays that hold them (docs/fmi.md, "FMI 3.0") — so every case written
//! for FMI 2.0 runs through FMI 3.0 unchanged.

use crate::abi::{self, C};
use crate::fmu::Loaded;
use crate::fuzz::Std;
use crate::log::{self, Entry, Sink};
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
        let sink = Box::<Sink>::default();
        let cb = Box::new(log::callbacks(&*sink, true));
        let name = CString::new(name).map_err(|e| e.to_string())?;
        let guid = CString::new(fmu.guid.clone()).map_err(|e| e.to_string())?;
        let res = resources
            .map(CString::new)
            .transpose()
            .map_err(|e| e.to_string())?;
        let path = res
            .as_ref()
            .map(|r| {
                CString::new(
                    r.to_bytes()
                        .strip_prefix(b"file://")
                        .unwrap_or(r.to_bytes()),
                )
            })
            .transpose()
            .map_err(|e| e.to_string())?;
        let ptr = |s: &Option<CString>| s.as_ref().map_or(core::ptr::null(), |r| r.as_ptr());
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            match std {
                Std::Fmi2 => {
                    (fmu.api.instantiate)(name.as_ptr(), 1, guid.as_ptr(), ptr(&res), &*cb, 0, 0)
                }
                Std::Fmi3 => (fmu.api3.instantiate_co_simulation)(
                    name.as_ptr(),
                    guid.as_ptr(),
                    ptr(&path),
                    0,
                    0,
                    0,
                    0,
                    core::ptr::null(),
                    0,
                    &*sink as *const Sink as *mut core::ffi::c_void,
                    Some(log::fmi3_log_message),
                    None,
                ),
            }
        };
        if c.is_null() {
            return Err(format!(
                "{std:?}: instantiation returned NULL: {:?}",
                sink.all()
            ));
        }
        Ok(Slave {
            fmu,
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

    /// SetupExperiment (no tolerance, no stop time), EnterInitializationMode, the parameters
    /// (Reals, then Integers), ExitInitializationMode.
    pub fn initialize(
        &mut self,
        start: f64,
        reals: &[(&str, f64)],
        integers: &[(&str, i32)],
    ) -> Result<(), String> {
        // SAFETY (all calls below): `self.c` is live.
        if self.std == Std::Fmi3 {
            let r =
                unsafe { (self.fmu.api3.enter_initialization_mode)(self.c, 0, 0.0, start, 0, 0.0) };
            self.check("fmi3EnterInitializationMode", r)?;
        } else {
            let r = unsafe { (self.fmu.api.setup_experiment)(self.c, 0, 0.0, start, 0, 0.0) };
            self.check("fmi2SetupExperiment", r)?;
            let r = unsafe { (self.fmu.api.enter_initialization_mode)(self.c) };
            self.check("fmi2EnterInitializationMode", r)?;
        }
        for (name, x) in reals {
            let r = self.set_real(self.fmu.vr(name), *x);
            self.check(&format!("set Real {name} = {x}"), r)?;
        }
        for (name, x) in integers {
            let r = self.set_integer(self.fmu.vr(name), *x);
            self.check(&format!("set Integer {name} = {x}"), r)?;
        }
        let r = unsafe { self.fmu.abi(self.std).exit_initialization_mode(self.c) };
        self.check("ExitInitializationMode", r)?;
        self.time = start;
        self.last_successful = start;
        Ok(())
    }

    /// One scalar Integer (an Int32 in FMI 3.0).
    pub fn set_integer(&mut self, vr: u32, x: i32) -> i32 {
        // SAFETY: `self.c` is live; one reference and one value.
        unsafe {
            match self.std {
                Std::Fmi2 => (self.fmu.api.set_integer)(self.c, &vr, 1, &x),
                Std::Fmi3 => (self.fmu.api3.set_int32)(self.c, &vr, 1, &x, 1),
            }
        }
    }

    /// `fmi2SetString` of one variable by name.
    pub fn set_string(&mut self, name: &str, text: &str) -> Result<(), String> {
        let vr = self.fmu.vr(name);
        let text = CString::new(text).map_err(|e| e.to_string())?;
        let p = text.as_ptr();
        // SAFETY: `self.c` is live; one vr and one NUL-terminated string.
        let r = unsafe {
            match self.std {
                Std::Fmi2 => (self.fmu.api.set_string)(self.c, &vr, 1, &p),
                Std::Fmi3 => (self.fmu.api3.set_string)(self.c, &vr, 1, &p, 1),
            }
        };
        self.check(&format!("set String {name}"), r)
    }

    pub fn set_real(&mut self, vr: u32, x: f64) -> i32 {
        self.set_reals(&[vr], &[x])
    }

    /// Set Reals by element reference. FMI 3.0: one fmi3SetFloat64 of every array touched,
    /// the elements not given keeping their current values (read first: so a partial array
    /// can only be set where reads are allowed).
    pub fn set_reals(&mut self, vrs: &[u32], xs: &[f64]) -> i32 {
        assert_eq!(vrs.len(), xs.len());
        if self.std == Std::Fmi2 {
            return unsafe {
                (self.fmu.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr())
            };
        }
        let (refs, mut values, places) = self.arrays_of(vrs);
        let partial = places.iter().any(|p| p.is_none()) || values.len() != vrs.len();
        if partial {
            let r = self.read_arrays(&refs, &mut values);
            if r != abi::OK {
                return r;
            }
        }
        for ((vr, x), place) in vrs.iter().zip(xs).zip(&places) {
            let k = place.unwrap_or_else(|| panic!("vr {vr} is no FMI 3.0 element"));
            values[k] = *x;
        }
        self.arrays_call(&refs, &mut values, true)
    }

    pub fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> i32 {
        assert_eq!(vrs.len(), out.len());
        if self.std == Std::Fmi2 {
            return unsafe {
                (self.fmu.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
            };
        }
        let (refs, mut values, places) = self.arrays_of(vrs);
        let r = self.read_arrays(&refs, &mut values);
        if r == abi::OK {
            for (o, place) in out.iter_mut().zip(&places) {
                *o = values[place.expect("an FMI 3.0 element")];
            }
        }
        r
    }

    /// FMI 3.0: the arrays holding the elements `vrs` (each once, in order of first use), a
    /// buffer for all their values, and each element's place in it (None: not an element).
    fn arrays_of(&self, vrs: &[u32]) -> (Vec<u32>, Vec<f64>, Vec<Option<usize>>) {
        let mut refs: Vec<u32> = Vec::new();
        let mut starts: Vec<usize> = Vec::new();
        let mut total = 0;
        let places = vrs
            .iter()
            .map(|vr| {
                let (var, k) = self.fmu.array_of(*vr)?;
                let i = match refs.iter().position(|r| *r == var.vr) {
                    Some(i) => i,
                    None => {
                        refs.push(var.vr);
                        starts.push(total);
                        total += var.elements.len();
                        refs.len() - 1
                    }
                };
                Some(starts[i] + k)
            })
            .collect();
        (refs, vec![f64::NAN; total], places)
    }

    fn read_arrays(&mut self, refs: &[u32], values: &mut [f64]) -> i32 {
        self.arrays_call(refs, values, false)
    }

    /// fmi3GetFloat64 (`set` false) or fmi3SetFloat64 of the whole arrays `refs`.
    fn arrays_call(&mut self, refs: &[u32], values: &mut [f64], set: bool) -> i32 {
        let a = &self.fmu.api3;
        let (r, n, p, nv) = (refs.as_ptr(), refs.len(), values.as_mut_ptr(), values.len());
        // SAFETY: `self.c` is live; `values` holds the arrays' total size.
        unsafe {
            if set {
                (a.set_float64)(self.c, r, n, p, nv)
            } else {
                (a.get_float64)(self.c, r, n, p, nv)
            }
        }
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
        let r = match self.std {
            Std::Fmi2 => unsafe { (self.fmu.api.do_step)(self.c, self.time, h, 1) },
            Std::Fmi3 => {
                let (mut event, mut terminate, mut early) = (0u8, 0u8, 0u8);
                let mut last = f64::NAN;
                let r = unsafe {
                    (self.fmu.api3.do_step)(
                        self.c,
                        self.time,
                        h,
                        1,
                        &mut event,
                        &mut terminate,
                        &mut early,
                        &mut last,
                    )
                };
                assert_eq!(
                    (event, early),
                    (0, 0),
                    "fmi3DoStep: an event or early return"
                );
                self.last_successful = last;
                r
            }
        };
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
        if self.std == Std::Fmi3 {
            return (abi::OK, self.last_successful);
        }
        let mut t = f64::NAN;
        let r = unsafe { (self.fmu.api.get_real_status)(self.c, 2, &mut t) };
        (r, t)
    }

    /// The serialized FMUstate (get, serialize, free).
    pub fn state_bytes(&mut self) -> Result<Vec<u8>, String> {
        let api = self.fmu.abi(self.std);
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
        unsafe { self.fmu.abi(self.std).free_instance(self.c) }
    }
}
