//! The layer adds no heap allocation in fmi2DoStep, fmi2GetReal and fmi2SetReal: a counting
//! global allocator watches the exported functions of a model defined here.

use fmi_core::{
    CoSimModel, InstantiationInfo, Interface, Log, ModelError, ModelInfo, StepOutcome, Variable,
};
use fmi2::types::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCS.with(|c| c.get())
}

/// First-order lag y' = (u - y) / tau.
pub struct Lag {
    tau: f64,
    u: f64,
    y: f64,
}

const INFO: ModelInfo = ModelInfo::new("lag", "Lag");
static VARIABLES: [Variable; 4] = [
    Variable::real("time", 0).independent(),
    Variable::real("tau", 1)
        .parameter(0.5)
        .tunable()
        .unit("s")
        .min(1e-9),
    Variable::real("u", 2).input(1.0),
    Variable::real("y", 3)
        .output()
        .depends_on(&[])
        .initial_depends_on(&[]),
];

impl CoSimModel for Lag {
    fn interface(_: &InstantiationInfo) -> Result<&'static Interface, ModelError> {
        Ok(Interface::compiled(&INFO, &VARIABLES)?)
    }
    fn new(_: &InstantiationInfo, _: &'static Interface) -> Result<Self, ModelError> {
        Ok(Lag {
            tau: 0.5,
            u: 1.0,
            y: 0.0,
        })
    }
    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        match vr {
            1 => Ok(self.tau),
            2 => Ok(self.u),
            3 => Ok(self.y),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }
    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError> {
        match vr {
            1 => self.tau = v,
            2 => self.u = v,
            _ => return Err(ModelError::unknown_vr(vr)),
        }
        Ok(())
    }
    fn do_step(&mut self, _t: f64, h: f64, _: &mut Log) -> Result<StepOutcome, ModelError> {
        self.y += (self.u - self.y) * (1.0 - (-h / self.tau).exp());
        Ok(StepOutcome::Complete)
    }
    fn save_state(&self, out: &mut Vec<u8>) {
        fmi_core::state::Writer(out).f64s(&[self.tau, self.u, self.y]);
    }
    fn restore_state(&mut self, b: &[u8]) -> Result<(), ModelError> {
        let mut r = fmi_core::state::Reader::new(b);
        let v = [r.f64(), r.f64(), r.f64()];
        let [Ok(tau), Ok(u), Ok(y)] = v else {
            return Err(ModelError::invalid("short state"));
        };
        r.finish().map_err(ModelError::invalid)?;
        *self = Lag { tau, u, y };
        Ok(())
    }
}

fmi2::export_fmi2!(Lag);

#[test]
fn do_step_get_real_and_set_real_do_not_allocate() {
    use fmi2_export::*;
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let guid = std::ffi::CString::new(fmi2::guid::<Lag>()).unwrap();
    unsafe {
        let c = fmi2Instantiate(
            c"lag".as_ptr(),
            fmi2Type::CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            fmi2False,
            fmi2False,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status::OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
        let vrs = [2u32, 3];
        let mut out = [0.0; 2];
        let mut t = 0.0;
        let before = allocations();
        for k in 0..10_000 {
            let u = [(k as f64) * 1e-4];
            assert_eq!(fmi2SetReal(c, vrs.as_ptr(), 1, u.as_ptr()), fmi2Status::OK);
            assert_eq!(fmi2DoStep(c, t, 1e-3, fmi2True), fmi2Status::OK);
            t += 1e-3;
            assert_eq!(
                fmi2GetReal(c, vrs.as_ptr(), 2, out.as_mut_ptr()),
                fmi2Status::OK
            );
        }
        assert_eq!(allocations() - before, 0, "allocations in the step loop");
        assert!(out[1] > 0.0);
        // FMUstate reuse: overwriting an existing state allocates nothing either.
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut s), fmi2Status::OK);
        let before = allocations();
        for _ in 0..100 {
            assert_eq!(fmi2GetFMUstate(c, &mut s), fmi2Status::OK);
            assert_eq!(fmi2SetFMUstate(c, s), fmi2Status::OK);
        }
        assert_eq!(
            allocations() - before,
            0,
            "allocations in Get/SetFMUstate reuse"
        );
        assert_eq!(fmi2FreeFMUstate(c, &mut s), fmi2Status::OK);
        fmi2FreeInstance(c);
    }
}
