//! The FMI 3.0 side of the executor (`World::with_std(h, Std::Fmi3)`): the calls whose
//! arguments differ from FMI 2.0's, through `fmi_abi::fmi3::Functions` resolved from the same
//! two binaries. Everything else — the shadow, the predictions, the checks after every call —
//! is `world.rs`'s, shared with FMI 2.0.

use super::*;
use fmi_abi::fmi3 as f3;

/// The ABI of one binary a call goes through.
#[derive(Copy, Clone)]
pub(super) enum Abi<'a> {
    V2(&'a abi::Api),
    V3(&'a f3::Functions),
}

/// The functions whose C signature is the same in both standards (up to `char` vs `uint8_t`
/// buffers), called through either.
macro_rules! same_in_both {
    ($($name:ident / $v2:ident ($($a:ident: $t:ty),*) $(-> $r:ty)?;)*) => {
        #[allow(clippy::unnecessary_cast)]
        impl Abi<'_> {
            $(
                /// # Safety
                /// The FMI pointer contract of the function.
                pub(super) unsafe fn $name(self, c: C $(, $a: $t)*) $(-> $r)? {
                    unsafe {
                        match self {
                            Abi::V2(x) => (x.$v2)(c $(, $a as _)*),
                            Abi::V3(x) => (x.$name)(c $(, $a as _)*),
                        }
                    }
                }
            )*
        }
    };
}

same_in_both! {
    get_fmu_state / get_fmu_state (s: *mut State) -> i32;
    free_fmu_state / free_fmu_state (s: *mut State) -> i32;
    serialized_fmu_state_size / serialized_fmu_state_size (s: State, n: *mut usize) -> i32;
    serialize_fmu_state / serialize_fmu_state (s: State, b: *mut u8, n: usize) -> i32;
    deserialize_fmu_state / de_serialize_fmu_state (b: *const u8, n: usize, s: *mut State) -> i32;
}

impl<'a> Abi<'a> {
    /// The FMI 2.0 table, for the functions FMI 3.0 does not have.
    pub(super) fn v2(self) -> &'a abi::Api {
        match self {
            Abi::V2(a) => a,
            Abi::V3(_) => panic!("an FMI 2.0-only function called in an FMI 3.0 program"),
        }
    }
    /// # Safety
    /// `c` NULL or a live instance.
    pub(super) unsafe fn free_instance(self, c: C) {
        match self {
            Abi::V2(a) => unsafe { (a.free_instance)(c) },
            Abi::V3(a) => unsafe { (a.free_instance)(c) },
        }
    }
    /// # Safety
    /// `c` NULL or a live instance.
    pub(super) unsafe fn set_fmu_state(self, c: C, s: State) -> i32 {
        match self {
            Abi::V2(a) => unsafe { (a.set_fmu_state)(c, s) },
            Abi::V3(a) => unsafe { (a.set_fmu_state)(c, s) },
        }
    }
    /// The functions that take only the instance: 0 exit initialization, 1 terminate, 2 reset.
    ///
    /// # Safety
    /// `c` NULL or a live instance.
    unsafe fn instance_only(self, c: C, k: u8) -> i32 {
        let (f2, f3) = match self {
            Abi::V2(a) => (
                Some([a.exit_initialization_mode, a.terminate, a.reset]),
                None,
            ),
            Abi::V3(a) => (
                None,
                Some([a.exit_initialization_mode, a.terminate, a.reset]),
            ),
        };
        match (f2, f3) {
            (Some(f), _) => unsafe { f[k as usize](c) },
            (_, Some(f)) => unsafe { f[k as usize](c) },
            _ => unreachable!(),
        }
    }
    pub(super) unsafe fn exit_initialization_mode(self, c: C) -> i32 {
        unsafe { self.instance_only(c, 0) }
    }
    pub(super) unsafe fn terminate(self, c: C) -> i32 {
        unsafe { self.instance_only(c, 1) }
    }
    pub(super) unsafe fn reset(self, c: C) -> i32 {
        unsafe { self.instance_only(c, 2) }
    }
}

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

/// Values after `nValues` in a getter's buffer, which the FMU must leave alone.
pub(super) const GUARD: usize = 4;
pub(super) const GUARD_PTR: *const c_char = 0x5a5a_5a5a as *const c_char;

/// The FMI 3.0 functions `Op::Fmi3Only` picks from: all refused by this FMU, the getters and
/// setters of types it has no variables of refusing every reference and accepting none.
pub const FMI3_ONLY: [F; 20] = [
    F::EnterEventMode,
    F::EnterStepMode,
    F::EnterConfigurationMode,
    F::ExitConfigurationMode,
    F::EvaluateDiscreteStates,
    F::UpdateDiscreteStates,
    F::GetNumberOfVariableDependencies,
    F::GetVariableDependencies,
    F::GetAdjointDerivative,
    F::GetIntervalDecimal,
    F::SetIntervalDecimal,
    F::GetShiftDecimal,
    F::GetFloat32,
    F::SetFloat32,
    F::GetInt8,
    F::SetUInt64,
    F::GetBinary,
    F::SetBinary,
    F::GetClock,
    F::SetClock,
];

impl<'h> World<'h> {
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
        match self.std {
            Std::Fmi2 => Abi::V2(&h.fmu(w).api),
            Std::Fmi3 => Abi::V3(&h.fmu(w).api3),
        }
    }

    /// `fmi3InstantiateCoSimulation`; the FMI 2.0 `Op::Instantiate` arguments mapped as the
    /// op's documentation says.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn instantiate3(
        &mut self,
        w: Which,
        slot: usize,
        name: &Str,
        fmu_type: i32,
        token: u8,
        resources: u8,
        callbacks: u8,
        visible: i32,
        logging_on: i32,
    ) {
        let (name_bytes, name_ok) = self.instance_name(w, slot, name);
        let fmu = self.h.fmu(w);
        let token_s: Option<CString> = match token {
            0 => Some(CString::new(fmu.guid.clone()).expect("token")),
            1 => Some(CString::new(self.h.fmu(other(w)).guid.clone()).expect("token")),
            2 => Some(c"{not-a-token}%s".to_owned()),
            _ => None,
        };
        // FMI 3.0's resourcePath is a native path with a trailing separator.
        let res: Option<CString> = match resources {
            0 => None,
            1 => Some(CString::new(self.h.dir_ok.clone()).expect("path")),
            2 => Some(CString::new(self.h.dir_bad.clone()).expect("path")),
            3 => Some(c"/nonexistent/resources/".to_owned()),
            4 => Some(CString::new(self.h.resources_ok.clone()).expect("uri")),
            _ => Some(c"\x01%s%n".to_owned()),
        };
        let sink = Box::<Sink>::default();
        let logger = callbacks == 2;
        // fmu_type: 1 a Co-Simulation master without events; 0 asks for Event Mode, any
        // other value for intermediate variables: both refused (hasEventMode="false",
        // providesIntermediateUpdate="false").
        let required = [fmu.real_inputs[0], fmu.max_vr];
        let n_required = match fmu_type {
            0 | 1 => 0,
            k => 1 + (k.unsigned_abs() % 2) as usize,
        };
        let name_ptr = name_bytes
            .as_ref()
            .map_or(core::ptr::null(), |b| b.as_ptr() as *const c_char);
        let log_message: Option<f3::LogMessageCallback> = logger.then_some(log::fmi3_log_message);
        // SAFETY: every pointer is NULL or valid for the call (the sink for the instance).
        let c = unsafe {
            (fmu.api3.instantiate_co_simulation)(
                name_ptr,
                token_s.as_ref().map_or(core::ptr::null(), |g| g.as_ptr()),
                res.as_ref().map_or(core::ptr::null(), |r| r.as_ptr()),
                visible as u8,
                logging_on as u8,
                u8::from(fmu_type == 0),
                u8::from(visible & 2 != 0),
                required.as_ptr(),
                n_required,
                &*sink as *const Sink as *mut c_void,
                log_message,
                None,
            )
        };
        // A NULL logMessage is legal in FMI 3.0: the instance then logs nothing.
        let expect_ok = name_ok && fmu_type == 1 && token == 0;
        self.instantiated(w, c, expect_ok, logger, &sink);
        if !c.is_null() {
            let cb = Box::new(log::callbacks(&*sink, false));
            self.adopt(w, slot, c, &name_bytes, sink, cb, logger);
        }
    }

    /// fmi3DoStep's out-arguments after OK or Discard: every flag written as a byte 0/1, no
    /// event and no early return (neither was allowed), lastSuccessfulTime the step's end
    /// after OK and within the step after a discard.
    pub(super) fn check_step_outputs(
        &mut self,
        _w: Which,
        _s: usize,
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
            last.is_finite() && last <= end
        };
        if !ok {
            violation!(
                self,
                "fmi3DoStep returned {} with lastSuccessfulTime = {last:e} (step end {end:e})",
                f3::status_name(r)
            );
        }
    }

    /// The FMI 3.0 derivative functions (providesDirectionalDerivatives,
    /// providesAdjointDerivatives false, maxOutputDerivativeOrder 0), with garbage arguments:
    /// they are never read.
    pub(super) fn unsupported3(&mut self, w: Which, t: Target, k: u8) {
        let d = self.dest(w, t);
        let f = [
            F::GetDirectionalDerivative,
            F::GetAdjointDerivative,
            F::GetRealOutputDerivatives,
        ][k as usize % 3];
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
