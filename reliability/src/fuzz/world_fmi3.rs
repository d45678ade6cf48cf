//! The FMI 3.0 side of the executor (`World::with_std(h, Std::Fmi3)`): the calls whose
//! arguments differ from FMI 2.0's, through `fmi_abi::fmi3::Functions` resolved from the same
//! two binaries. Everything else — the shadow, the predictions, the checks after every call —
//! is `world.rs`'s, shared with FMI 2.0.

use super::*;
pub(super) use crate::fmu::Abi;
pub use crate::fuzz::oracle::FMI3_ONLY;
use fmi_abi::fmi3 as f3;

/// What the oracle knows of the value references of a Get/Set call: the array passed (None:
/// NULL) and its length; the FMI 2.0 element each value belongs to, in order (None for the
/// value of an invalid reference: in FMI 3.0 an array is all its elements); whether every
/// reference is a variable of the call's type.
pub(super) struct Refs {
    pub vrs: Option<Vec<u32>>,
    pub nvr: usize,
    pub elems: Vec<Option<u32>>,
    pub ok: bool,
}

pub(super) fn var_type(ty: Ty) -> VarType {
    match ty {
        Ty::Real => VarType::Real,
        Ty::Integer => VarType::Integer,
        Ty::Boolean => VarType::Boolean,
        Ty::String => VarType::String,
    }
}

/// One getter (`set` false) or setter of `ty` through either ABI. `p` is the values: `f64`,
/// `c_int` (FMI 2.0 Booleans too), `u8` (FMI 3.0 Booleans) or string pointers, as `ty` and the
/// ABI say; a setter only reads it. `nv` (FMI 3.0's `nValues`) is unused in FMI 2.0.
///
/// # Safety
/// The FMI pointer contract of the function called.
#[allow(clippy::too_many_arguments)]
pub(super) unsafe fn values_call(
    api: Abi,
    c: C,
    ty: Ty,
    set: bool,
    vp: *const u32,
    nvr: usize,
    p: *mut u8,
    nv: usize,
) -> i32 {
    let q = p.cast_const();
    unsafe {
        match (api, set, ty) {
            (Abi::V2(a), false, Ty::Real) => (a.get_real)(c, vp, nvr, p.cast()),
            (Abi::V2(a), false, Ty::Integer) => (a.get_integer)(c, vp, nvr, p.cast()),
            (Abi::V2(a), false, Ty::Boolean) => (a.get_boolean)(c, vp, nvr, p.cast()),
            (Abi::V2(a), false, Ty::String) => (a.get_string)(c, vp, nvr, p.cast()),
            (Abi::V2(a), true, Ty::Real) => (a.set_real)(c, vp, nvr, q.cast()),
            (Abi::V2(a), true, Ty::Integer) => (a.set_integer)(c, vp, nvr, q.cast()),
            (Abi::V2(a), true, Ty::Boolean) => (a.set_boolean)(c, vp, nvr, q.cast()),
            (Abi::V2(a), true, Ty::String) => (a.set_string)(c, vp, nvr, q.cast()),
            (Abi::V3(a), false, Ty::Real) => (a.get_float64)(c, vp, nvr, p.cast(), nv),
            (Abi::V3(a), false, Ty::Integer) => (a.get_int32)(c, vp, nvr, p.cast(), nv),
            (Abi::V3(a), false, Ty::Boolean) => (a.get_boolean)(c, vp, nvr, p, nv),
            (Abi::V3(a), false, Ty::String) => (a.get_string)(c, vp, nvr, p.cast(), nv),
            (Abi::V3(a), true, Ty::Real) => (a.set_float64)(c, vp, nvr, q.cast(), nv),
            (Abi::V3(a), true, Ty::Integer) => (a.set_int32)(c, vp, nvr, q.cast(), nv),
            (Abi::V3(a), true, Ty::Boolean) => (a.set_boolean)(c, vp, nvr, q, nv),
            (Abi::V3(a), true, Ty::String) => (a.set_string)(c, vp, nvr, q.cast(), nv),
        }
    }
}

/// Values after `nValues` in a getter's buffer, which the FMU must leave alone.
pub(super) const GUARD: usize = 4;
pub(super) const GUARD_PTR: *const c_char = 0x5a5a_5a5a as *const c_char;

impl<'h> World<'h> {
    /// The value buffer of `ty` a Get/Set call passes (`[f64, c_int, u8, string pointers]`;
    /// NULL with `null`).
    pub(super) fn value_buffer(&self, ty: Ty, null: bool, [r, i, b, s]: [*mut u8; 4]) -> *mut u8 {
        match (null, self.std, ty) {
            (true, ..) => core::ptr::null_mut(),
            (_, _, Ty::Real) => r,
            (_, Std::Fmi3, Ty::Boolean) => b,
            (_, _, Ty::Integer | Ty::Boolean) => i,
            (_, _, Ty::String) => s,
        }
    }

    /// A status's name in this world's standard, for messages.
    pub(super) fn status_name(&self, r: i32) -> &'static str {
        match self.std {
            Std::Fmi2 => abi::status_name(r),
            Std::Fmi3 => f3::status_name(r),
        }
    }

    /// The ABI of `w` this world drives.
    pub(super) fn abi(&self, w: Which) -> Abi<'h> {
        let h: &'h Harness = self.h;
        h.fmu(w).abi(self.std)
    }

    /// `fmi3InstantiateCoSimulation` with `Op::Instantiate`'s arguments mapped as its
    /// documentation says (`strings`: the token and the resource path).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn instantiate3(
        &self,
        w: Which,
        name: *const c_char,
        strings: [&Option<CString>; 2],
        sink: &Sink,
        fmu_type: i32,
        logger: bool,
        [visible, logging_on]: [i32; 2],
    ) -> C {
        let fmu = self.h.fmu(w);
        // fmu_type: 1 a Co-Simulation master without events; 0 asks for Event Mode, any
        // other value for intermediate variables: both refused (hasEventMode="false",
        // providesIntermediateUpdate="false").
        let required = [fmu.real_inputs[0], fmu.max_vr];
        let n_required = match fmu_type {
            0 | 1 => 0,
            k => 1 + (k.unsigned_abs() % 2) as usize,
        };
        let ptr = |s: &Option<CString>| s.as_ref().map_or(core::ptr::null(), |r| r.as_ptr());
        let log_message: Option<f3::LogMessageCallback> = logger.then_some(log::fmi3_log_message);
        // SAFETY: every pointer is NULL or valid for the call (the sink for the instance).
        unsafe {
            (fmu.api3.instantiate_co_simulation)(
                name,
                ptr(strings[0]),
                ptr(strings[1]),
                visible as u8,
                logging_on as u8,
                u8::from(fmu_type == 0),
                u8::from(visible & 2 != 0),
                required.as_ptr(),
                n_required,
                sink as *const Sink as *mut c_void,
                log_message,
                None,
            )
        }
    }

    /// fmi3DoStep's out-arguments after OK or Discard: every flag written as a byte 0/1, no
    /// event and no early return (neither was allowed), lastSuccessfulTime the step's end
    /// after OK and, after a discard, the FMU's last successful time before the call: a
    /// discard leaves the FMU in the state before the call (FMI 3.0 §2.2.3, F14), whose time
    /// is only within the tolerance of the master's t_k, so it may lie outside [t_k, t_k + h]
    /// when h is below the tolerance (the fuzzer's finding on the generated plant: t_k =
    /// −5e-10, h = 1e-300, the FMU at 0; the bound "within the step" was the oracle's error).
    pub(super) fn check_step_outputs(
        &mut self,
        w: Which,
        s: usize,
        r: i32,
        flags: [u8; 3],
        last: f64,
        end: f64,
    ) {
        if flags.iter().any(|b| *b > 1) {
            violation!(
                self,
                "fmi3DoStep left an out-flag unwritten or not 0/1: {flags:?}"
            );
        }
        if flags[0] != 0 || flags[2] != 0 {
            violation!(
                self,
                "fmi3DoStep signalled eventHandlingNeeded / earlyReturn ({flags:?}) though neither was allowed"
            );
        }
        let ok = if r == abi::OK {
            last.to_bits() == end.to_bits()
        } else {
            last == self.inst(w, s).sh.last_successful_time
        };
        if !ok {
            violation!(
                self,
                "fmi3DoStep returned {} with lastSuccessfulTime = {last:e} (step end {end:e}, the FMU's last successful time before the call {:e})",
                f3::status_name(r),
                self.inst(w, s).sh.last_successful_time
            );
        }
    }

    /// The FMI 3.0 derivative functions (providesDirectionalDerivatives,
    /// providesAdjointDerivatives false, maxOutputDerivativeOrder 0), with garbage arguments:
    /// they are never read.
    pub(super) fn unsupported3(&mut self, w: Which, d: Dest, f: F) {
        let junk = self.scratch.as_mut_ptr();
        self.invoke(w, d, f, Pred::MustError, |api, c| unsafe {
            let Abi::V3(a) = api else { unreachable!() };
            let derivative = match f {
                F::GetDirectionalDerivative => a.get_directional_derivative,
                F::GetAdjointDerivative => a.get_adjoint_derivative,
                _ => {
                    return (a.get_output_derivatives)(
                        c,
                        junk as *const u32,
                        usize::MAX,
                        core::ptr::null(),
                        junk as *mut f64,
                        7,
                    );
                }
            };
            derivative(
                c,
                junk as *const u32,
                3,
                core::ptr::null(),
                usize::MAX,
                junk as *const f64,
                9,
                core::ptr::null_mut(),
                usize::MAX,
            )
        });
    }

    /// One of [`FMI3_ONLY`], with `n` value references (Float64 ones: variables, but not of
    /// the function's type).
    pub(super) fn fmi3_only(&mut self, w: Which, t: Target, function: u8, n: u8) {
        let d = self.dest(w, t);
        let f = FMI3_ONLY[function as usize % FMI3_ONLY.len()];
        let refs = &self.h.fmu(w).refs3[0];
        let vrs: Vec<u32> = (0..n as usize).map(|k| refs[k % refs.len()]).collect();
        let n = vrs.len();
        let typed = matches!(
            f,
            F::GetFloat32
                | F::SetFloat32
                | F::GetInt8
                | F::SetUInt64
                | F::GetBinary
                | F::SetBinary
                | F::GetClock
                | F::SetClock
        );
        // A getter or setter of a type with no variables: nothing to read or write is fmi3OK.
        let pred = if typed && n == 0 {
            Pred::MustOk
        } else {
            Pred::MustError
        };
        let vp = vrs.as_ptr();
        let m = n.max(1);
        let (mut f64s, mut f32s, mut u64s) = (vec![0.0f64; m], vec![0.0f32; m], vec![0u64; m]);
        let (mut sizes, mut bytes, mut ints) = (vec![0usize; m], vec![0u8; 8], vec![0i32; m]);
        let mut bins: Vec<f3::Binary> = vec![core::ptr::null(); m];
        let mut vr_out = vec![0u32; m];
        let fp = f64s.as_mut_ptr();
        self.invoke(w, d, f, pred, |api, c| unsafe {
            let Abi::V3(a) = api else { unreachable!() };
            let b = bytes.as_mut_ptr();
            match f {
                F::EnterEventMode => (a.enter_event_mode)(c),
                F::EnterStepMode => (a.enter_step_mode)(c),
                F::EnterConfigurationMode => (a.enter_configuration_mode)(c),
                F::ExitConfigurationMode => (a.exit_configuration_mode)(c),
                F::EvaluateDiscreteStates => (a.evaluate_discrete_states)(c),
                F::UpdateDiscreteStates => {
                    (a.update_discrete_states)(c, b, b.add(1), b.add(2), b.add(3), b.add(4), fp)
                }
                F::GetNumberOfVariableDependencies => (a.get_number_of_variable_dependencies)(
                    c,
                    vrs.first().copied().unwrap_or(0),
                    sizes.as_mut_ptr(),
                ),
                F::GetVariableDependencies => (a.get_variable_dependencies)(
                    c,
                    vrs.first().copied().unwrap_or(0),
                    sizes.as_mut_ptr(),
                    vr_out.as_mut_ptr(),
                    u64s.as_mut_ptr().cast(),
                    ints.as_mut_ptr(),
                    n,
                ),
                F::GetAdjointDerivative => {
                    (a.get_adjoint_derivative)(c, vp, n, vp, n, fp, n, fp, n)
                }
                F::GetIntervalDecimal => (a.get_interval_decimal)(c, vp, n, fp, ints.as_mut_ptr()),
                F::SetIntervalDecimal => (a.set_interval_decimal)(c, vp, n, fp),
                F::GetShiftDecimal => (a.get_shift_decimal)(c, vp, n, fp),
                F::GetFloat32 => (a.get_float32)(c, vp, n, f32s.as_mut_ptr(), n),
                F::SetFloat32 => (a.set_float32)(c, vp, n, f32s.as_ptr(), n),
                F::GetInt8 => (a.get_int8)(c, vp, n, bytes.as_mut_ptr().cast(), n.min(8)),
                F::SetUInt64 => (a.set_uint64)(c, vp, n, u64s.as_ptr(), n),
                F::GetBinary => (a.get_binary)(c, vp, n, sizes.as_mut_ptr(), bins.as_mut_ptr(), n),
                F::SetBinary => (a.set_binary)(c, vp, n, sizes.as_ptr(), bins.as_ptr(), n),
                F::GetClock => (a.get_clock)(c, vp, n, b),
                _ => (a.set_clock)(c, vp, n, b),
            }
        });
    }

    /// `fmi3GetVersion`.
    pub(super) fn version3(&mut self, w: Which) {
        let a = &self.h.fmu(w).api3;
        self.stats.calls += 1;
        // SAFETY: the function returns a static NUL-terminated string.
        let v = unsafe { CStr::from_ptr((a.get_version)()) };
        if v.to_bytes() != b"3.0" {
            violation!(self, "fmi3GetVersion returned {v:?}");
        }
    }
}
