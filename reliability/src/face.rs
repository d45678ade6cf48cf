//! One standard's C ABI as the harness's plain master ([`crate::slave::Slave`]) drives it: a
//! [`Face`] per standard over a loaded binary, so the slave (and the closed loop, the hostile
//! cases, the threads test and the soak on it) is written once. References are the FMI 2.0
//! element references (`y[3]`) in both; FMI 3.0 reads and writes the arrays that hold them
//! (docs/fmi.md, "FMI 3.0"). Statuses come back as the FMU returned them. (The call-sequence
//! fuzzer drives each ABI's raw functions itself, bad arguments included: it is per standard by
//! design.)

use crate::abi::{self, C};
use crate::fmu::{Abi, Loaded};
use crate::fuzz::Std;
use crate::log::{self, Sink};
use fmi_abi::fmi2::CallbackFunctions;
use std::ffi::{CStr, CString};

/// What the slave calls, in one standard.
///
/// # Safety
/// Every method with a `c` takes a live instance made by [`Face::instantiate`] of the same
/// face.
pub trait Face: Send + Sync {
    fn std(&self) -> Std;
    /// The functions whose C signature is the same in both standards (exit initialization,
    /// terminate, reset, free, the FMU-state functions), of this standard's table.
    fn shared(&self) -> Abi<'_>;
    /// An instance named `name` with the binary's GUID / token, `resources` (a `file:` URI;
    /// FMI 3.0 is given its path) and the harness's logger writing into `sink` (through
    /// `callbacks` for FMI 2.0). NULL on failure.
    ///
    /// # Safety
    /// The strings, `sink` and `callbacks` outlive the instance.
    unsafe fn instantiate(
        &self,
        name: &CStr,
        resources: Option<&CStr>,
        sink: &Sink,
        callbacks: &CallbackFunctions,
    ) -> C;
    /// The experiment at `start` (no tolerance, no stop time) and Initialization Mode: the
    /// failing function and its status on failure.
    ///
    /// # Safety
    /// See the trait.
    unsafe fn enter_initialization(&self, c: C, start: f64) -> Result<(), (&'static str, i32)>;
    /// One scalar Integer (an Int32 in FMI 3.0).
    ///
    /// # Safety
    /// See the trait.
    unsafe fn set_integer(&self, c: C, vr: u32, x: i32) -> i32;
    /// One String.
    ///
    /// # Safety
    /// See the trait.
    unsafe fn set_string(&self, c: C, vr: u32, text: &CStr) -> i32;
    /// Reals by element reference.
    ///
    /// # Safety
    /// See the trait.
    unsafe fn set_reals(&self, c: C, vrs: &[u32], xs: &[f64]) -> i32;
    /// Reals by element reference into `out`.
    ///
    /// # Safety
    /// See the trait.
    unsafe fn get_reals(&self, c: C, vrs: &[u32], out: &mut [f64]) -> i32;
    /// One step from `t`; FMI 3.0 also gives `lastSuccessfulTime`.
    ///
    /// # Safety
    /// See the trait.
    unsafe fn do_step(&self, c: C, t: f64, h: f64) -> (i32, Option<f64>);
    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`; None where the standard has no status
    /// query (FMI 3.0: the step's out-argument is the answer).
    ///
    /// # Safety
    /// See the trait.
    unsafe fn last_successful_time(&self, c: C) -> Option<(i32, f64)>;
}

/// FMI 2.0 of a loaded binary.
struct Fmi2<'a>(&'a Loaded);
/// FMI 3.0 of a loaded binary.
struct Fmi3<'a>(&'a Loaded);

/// The face of `std` of `fmu`.
pub fn of(fmu: &Loaded, std: Std) -> Box<dyn Face + '_> {
    match std {
        Std::Fmi2 => Box::new(Fmi2(fmu)),
        Std::Fmi3 => Box::new(Fmi3(fmu)),
    }
}

fn ptr(s: Option<&CStr>) -> *const core::ffi::c_char {
    s.map_or(core::ptr::null(), CStr::as_ptr)
}

fn guid(fmu: &Loaded) -> CString {
    CString::new(fmu.guid.as_str()).expect("a GUID has no NUL")
}

impl Face for Fmi2<'_> {
    fn std(&self) -> Std {
        Std::Fmi2
    }

    fn shared(&self) -> Abi<'_> {
        self.0.abi(Std::Fmi2)
    }

    unsafe fn instantiate(
        &self,
        name: &CStr,
        resources: Option<&CStr>,
        _sink: &Sink,
        callbacks: &CallbackFunctions,
    ) -> C {
        let guid = guid(self.0);
        // SAFETY: the caller's contract; the FMU copies the GUID during the call.
        unsafe {
            (self.0.api.instantiate)(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                ptr(resources),
                callbacks,
                0,
                0,
            )
        }
    }

    unsafe fn enter_initialization(&self, c: C, start: f64) -> Result<(), (&'static str, i32)> {
        let api = &self.0.api;
        // SAFETY: the trait's contract.
        let r = unsafe { (api.setup_experiment)(c, 0, 0.0, start, 0, 0.0) };
        if r != abi::OK {
            return Err(("fmi2SetupExperiment", r));
        }
        // SAFETY: as above.
        let r = unsafe { (api.enter_initialization_mode)(c) };
        if r != abi::OK {
            return Err(("fmi2EnterInitializationMode", r));
        }
        Ok(())
    }

    unsafe fn set_integer(&self, c: C, vr: u32, x: i32) -> i32 {
        // SAFETY: one reference and one value.
        unsafe { (self.0.api.set_integer)(c, &vr, 1, &x) }
    }

    unsafe fn set_string(&self, c: C, vr: u32, text: &CStr) -> i32 {
        let p = text.as_ptr();
        // SAFETY: one reference and one NUL-terminated string.
        unsafe { (self.0.api.set_string)(c, &vr, 1, &p) }
    }

    unsafe fn set_reals(&self, c: C, vrs: &[u32], xs: &[f64]) -> i32 {
        assert_eq!(vrs.len(), xs.len());
        // SAFETY: both slices have `vrs.len()` elements.
        unsafe { (self.0.api.set_real)(c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }

    unsafe fn get_reals(&self, c: C, vrs: &[u32], out: &mut [f64]) -> i32 {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: as above.
        unsafe { (self.0.api.get_real)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    unsafe fn do_step(&self, c: C, t: f64, h: f64) -> (i32, Option<f64>) {
        // SAFETY: the trait's contract.
        (unsafe { (self.0.api.do_step)(c, t, h, 1) }, None)
    }

    unsafe fn last_successful_time(&self, c: C) -> Option<(i32, f64)> {
        let mut t = f64::NAN;
        // SAFETY: a valid out-pointer; 2 = fmi2LastSuccessfulTime.
        let r = unsafe { (self.0.api.get_real_status)(c, 2, &mut t) };
        Some((r, t))
    }
}

impl Fmi3<'_> {
    /// The arrays holding the elements `vrs` (each once, in order of first use), a buffer for
    /// all their values, and each element's place in it (None: not an element).
    fn arrays_of(&self, vrs: &[u32]) -> (Vec<u32>, Vec<f64>, Vec<Option<usize>>) {
        let mut refs: Vec<u32> = Vec::new();
        let mut starts: Vec<usize> = Vec::new();
        let mut total = 0;
        let places = vrs
            .iter()
            .map(|vr| {
                let (var, k) = self.0.array_of(*vr)?;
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

    /// fmi3GetFloat64 (`set` false) or fmi3SetFloat64 of the whole arrays `refs`.
    ///
    /// # Safety
    /// `c` is live.
    unsafe fn arrays_call(&self, c: C, refs: &[u32], values: &mut [f64], set: bool) -> i32 {
        let a = &self.0.api3;
        let (r, n, p, nv) = (refs.as_ptr(), refs.len(), values.as_mut_ptr(), values.len());
        // SAFETY: `values` holds the arrays' total size.
        unsafe {
            if set {
                (a.set_float64)(c, r, n, p, nv)
            } else {
                (a.get_float64)(c, r, n, p, nv)
            }
        }
    }
}

impl Face for Fmi3<'_> {
    fn std(&self) -> Std {
        Std::Fmi3
    }

    fn shared(&self) -> Abi<'_> {
        self.0.abi(Std::Fmi3)
    }

    unsafe fn instantiate(
        &self,
        name: &CStr,
        resources: Option<&CStr>,
        sink: &Sink,
        _callbacks: &CallbackFunctions,
    ) -> C {
        let guid = guid(self.0);
        // FMI 3.0 passes a native path, the URI's without its scheme.
        let path = resources.map(|r| {
            CString::new(
                r.to_bytes()
                    .strip_prefix(b"file://")
                    .unwrap_or(r.to_bytes()),
            )
            .expect("from a C string: no NUL")
        });
        // SAFETY: the caller's contract.
        unsafe {
            (self.0.api3.instantiate_co_simulation)(
                name.as_ptr(),
                guid.as_ptr(),
                ptr(path.as_deref()),
                0,
                0,
                0,
                0,
                core::ptr::null(),
                0,
                sink as *const Sink as *mut core::ffi::c_void,
                Some(log::fmi3_log_message),
                None,
            )
        }
    }

    unsafe fn enter_initialization(&self, c: C, start: f64) -> Result<(), (&'static str, i32)> {
        // SAFETY: the trait's contract.
        let r = unsafe { (self.0.api3.enter_initialization_mode)(c, 0, 0.0, start, 0, 0.0) };
        if r != abi::OK {
            return Err(("fmi3EnterInitializationMode", r));
        }
        Ok(())
    }

    unsafe fn set_integer(&self, c: C, vr: u32, x: i32) -> i32 {
        // SAFETY: one reference and one value.
        unsafe { (self.0.api3.set_int32)(c, &vr, 1, &x, 1) }
    }

    unsafe fn set_string(&self, c: C, vr: u32, text: &CStr) -> i32 {
        let p = text.as_ptr();
        // SAFETY: one reference and one NUL-terminated string.
        unsafe { (self.0.api3.set_string)(c, &vr, 1, &p, 1) }
    }

    /// One fmi3SetFloat64 of every array touched, the elements not given keeping their
    /// current values (read first: so a partial array can only be set where reads are
    /// allowed).
    unsafe fn set_reals(&self, c: C, vrs: &[u32], xs: &[f64]) -> i32 {
        assert_eq!(vrs.len(), xs.len());
        let (refs, mut values, places) = self.arrays_of(vrs);
        let partial = places.iter().any(|p| p.is_none()) || values.len() != vrs.len();
        if partial {
            // SAFETY: the trait's contract.
            let r = unsafe { self.arrays_call(c, &refs, &mut values, false) };
            if r != abi::OK {
                return r;
            }
        }
        for ((vr, x), place) in vrs.iter().zip(xs).zip(&places) {
            let k = place.unwrap_or_else(|| panic!("vr {vr} is no FMI 3.0 element"));
            values[k] = *x;
        }
        // SAFETY: as above.
        unsafe { self.arrays_call(c, &refs, &mut values, true) }
    }

    unsafe fn get_reals(&self, c: C, vrs: &[u32], out: &mut [f64]) -> i32 {
        assert_eq!(vrs.len(), out.len());
        let (refs, mut values, places) = self.arrays_of(vrs);
        // SAFETY: the trait's contract.
        let r = unsafe { self.arrays_call(c, &refs, &mut values, false) };
        if r == abi::OK {
            for (o, place) in out.iter_mut().zip(&places) {
                *o = values[place.expect("an FMI 3.0 element")];
            }
        }
        r
    }

    unsafe fn do_step(&self, c: C, t: f64, h: f64) -> (i32, Option<f64>) {
        let (mut event, mut terminate, mut early) = (0u8, 0u8, 0u8);
        let mut last = f64::NAN;
        // SAFETY: the trait's contract; valid out-pointers.
        let r = unsafe {
            (self.0.api3.do_step)(
                c,
                t,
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
        (r, Some(last))
    }

    unsafe fn last_successful_time(&self, _c: C) -> Option<(i32, f64)> {
        None
    }
}
