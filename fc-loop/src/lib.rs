//! The paper's closed loop as a flight controller runs it: the plant (`octorotor`, `no_std`)
//! beside the controller through ftc-fc's C ABI, on the grid t_k = k h in the order of SPEC §9
//! (the order `sim::simulate` and the FMU master use).
//!
//! The same code is the firmware for QEMU's mps2-an500 (`src/main.rs` for `target_os = "none"`,
//! the controller's step on a stack of its own between two markers a TCG plugin counts
//! instructions between) and its host twin (`src/main.rs` on the host): `cargo xtask fc-test`
//! checks that the two write the same trace, byte for byte.
//!
//! - [`spec`]: what one run is (airframe, faults, controller code, grid), as bytes;
//! - [`record`]: one sample of the trace, as bytes;
//! - [`trace`]: the trace file's header and trailer;
//! - [`run`]: the loop.

#![cfg_attr(not(test), no_std)]

pub mod record;
pub mod spec;
pub mod trace;

use ftc::reference::paper_reference;
use ftc_fc::Status;
use ftc_fc::ffi::{self, Airframe, Context, Outputs};
use octorotor::Plant;

use record::Record;
use spec::RunSpec;

/// The gains the runs use: `synth export` of the committed default gains file.
pub static GAINS: &[u8] = include_bytes!("../../ftc-fc/gains/octoftc_gains.bin");

/// The arguments of one controller step, passed through [`step_thunk`] (a C function, so
/// that the firmware can call it on another stack).
#[repr(C)]
pub struct StepArgs {
    pub ctx: *mut Context,
    pub t: f64,
    pub y: [f64; 12],
    pub reference: [f64; 4],
    pub omega: [f64; 8],
    pub status: Status,
}

/// Where the instruction count of a controller step starts (a TCG plugin watches this
/// address). Each marker stores a different value, so the two are never merged.
#[unsafe(no_mangle)]
#[inline(never)]
pub extern "C" fn fc_window_begin() {
    // SAFETY: a plain store to a static nothing else writes concurrently (one core, no
    // interrupt touches it).
    unsafe { core::ptr::write_volatile(&raw mut WINDOW, 1) };
}

/// Where it ends.
#[unsafe(no_mangle)]
#[inline(never)]
pub extern "C" fn fc_window_end() {
    // SAFETY: as in `fc_window_begin`.
    unsafe { core::ptr::write_volatile(&raw mut WINDOW, 2) };
}

static mut WINDOW: u32 = 0;

/// One controller step between the markers.
///
/// # Safety
/// `args` points to a [`StepArgs`] whose `ctx` is an initialised context.
pub unsafe extern "C" fn step_thunk(args: *mut core::ffi::c_void) {
    // SAFETY: the caller's contract.
    let a = unsafe { &mut *args.cast::<StepArgs>() };
    fc_window_begin();
    a.status = unsafe {
        ffi::octoftc_step(
            a.ctx,
            a.t,
            a.y.as_ptr(),
            a.reference.as_ptr(),
            a.omega.as_mut_ptr(),
        )
    };
    fc_window_end();
}

/// An empty window: what the markers themselves cost, subtracted from every step's count.
pub extern "C" fn calibration_thunk(_: *mut core::ffi::c_void) {
    fc_window_begin();
    fc_window_end();
}

/// What the loop hands to its surroundings.
pub trait Sink {
    /// Runs `thunk(args)`: on the firmware on the controller's own stack, on the host directly.
    fn call(&mut self, thunk: unsafe extern "C" fn(*mut core::ffi::c_void), args: &mut StepArgs);
    /// One sample of the trace.
    fn record(&mut self, record: &Record);
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ended {
    /// Every step of the spec ran.
    Completed,
    /// The controller refused a step at time `t`.
    Controller { t: f64, status: Status },
    /// The plant's state became non-finite at time `t`.
    Plant { t: f64 },
}

/// Why a run could not start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StartError {
    /// The spec's plant or faults fail validation.
    Plant,
    /// `octoftc_init` refused (its status).
    Controller(Status),
}

/// The closed loop of `spec` on `gains`: per step the plant's outputs y(t_k), the controller's
/// step at t_k through the C ABI, the record, the commands held over [t_k, t_k + h].
pub fn run<S: Sink>(spec: &RunSpec, gains: &[u8], sink: &mut S) -> Result<Ended, StartError> {
    let mut plant =
        Plant::new(spec.airframe, spec.faults, spec.x0, 0.0).map_err(|_| StartError::Plant)?;
    let mut ctx = Context {
        storage: [0; ftc_fc::ffi::OCTOFTC_CTX_SIZE / 8],
    };
    let airframe = Airframe::from(&spec.airframe);
    // SAFETY: every pointer is to a live local of the right type.
    let status = unsafe {
        ffi::octoftc_init(
            &mut ctx,
            gains.as_ptr(),
            gains.len(),
            &airframe,
            spec.controller,
            spec.step,
            &spec.tunables,
        )
    };
    if status != Status::Ok {
        return Err(StartError::Controller(status));
    }
    let mut args = StepArgs {
        ctx: &mut ctx,
        t: 0.0,
        y: [0.0; 12],
        reference: [0.0; 4],
        omega: [0.0; 8],
        status: Status::Ok,
    };
    sink.call(calibration_thunk, &mut args);
    for k in 0..spec.steps {
        let t = k as f64 * spec.step;
        let measured = plant.outputs();
        let reference = paper_reference(t);
        args.t = t;
        args.y.copy_from_slice(measured.y.as_slice());
        args.reference.copy_from_slice(reference.as_slice());
        sink.call(step_thunk, &mut args);
        if args.status != Status::Ok {
            return Ok(Ended::Controller {
                t,
                status: args.status,
            });
        }
        let mut outputs = core::mem::MaybeUninit::<Outputs>::uninit();
        // SAFETY: `ctx` is initialised; `outputs` is written whole on success.
        let outputs = unsafe {
            if ffi::octoftc_get_outputs(args.ctx, outputs.as_mut_ptr()) != Status::Ok {
                return Ok(Ended::Controller {
                    t,
                    status: Status::NotInitialised,
                });
            }
            outputs.assume_init()
        };
        sink.record(&Record::of(t, &reference, &measured, &outputs));
        plant.set_rotor_commands(&nalgebra::SVector::from(args.omega));
        if plant.step(t, spec.step).is_err() {
            return Ok(Ended::Plant { t: t + spec.step });
        }
    }
    Ok(Ended::Completed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use octorotor::{FaultConfig, PlantParams};

    fn spec() -> RunSpec {
        let mut faults = FaultConfig::default();
        faults.loe[1] = 0.8;
        faults.sensor_sine_amp[2] = 0.5;
        faults.noise_seed = 7;
        RunSpec {
            controller: 0,
            tunables: ftc_fc::ffi::TunablesAbi::from(&ftc::Tunables::default()),
            steps: 300,
            step: 1e-3,
            airframe: PlantParams::default(),
            // Rolled by 0.05 rad: the controller has something to correct.
            x0: octorotor::dynamics::State::from_fn(|i, _| if i == 3 { 0.05 } else { 0.0 }),
            faults,
        }
    }

    #[test]
    fn a_run_file_reads_back_to_the_same_bits() {
        let s = spec();
        let bytes = s.encode();
        assert_eq!(RunSpec::decode(&bytes), Ok(s));
        assert_eq!(RunSpec::decode(&bytes[1..]), Err(spec::SpecError::Length));
        let mut other = bytes;
        other[0] = b'X';
        assert_eq!(RunSpec::decode(&other), Err(spec::SpecError::Magic));
    }

    struct Collect(Vec<Record>);

    impl Sink for Collect {
        fn call(&mut self, thunk: unsafe extern "C" fn(*mut core::ffi::c_void), a: &mut StepArgs) {
            unsafe { thunk((a as *mut StepArgs).cast()) };
        }
        fn record(&mut self, r: &Record) {
            self.0.push(*r);
        }
    }

    #[test]
    fn the_loop_writes_one_record_per_step_that_reads_back() {
        let mut sink = Collect(Vec::new());
        assert_eq!(run(&spec(), GAINS, &mut sink), Ok(Ended::Completed));
        assert_eq!(sink.0.len(), 300);
        for (k, r) in sink.0.iter().enumerate() {
            assert_eq!(r.t, k as f64 * 1e-3);
            assert_eq!(Record::decode(&r.encode()), Some(*r));
        }
        // The controller levels the plant.
        let (first, last) = (sink.0[0], sink.0[299]);
        let omega = first.controller.omega_cmd;
        assert!(omega.iter().any(|w| *w != omega[0]));
        assert!(
            last.x_true[3].abs() < 0.5 * first.x_true[3],
            "{}",
            last.x_true[3]
        );
        let trailer = trace::Trailer::new(300, Ok(Ended::Plant { t: 0.3 }));
        assert_eq!(trace::Trailer::decode(&trailer.encode()), Some(trailer));
    }

    #[test]
    fn a_run_the_controller_refuses_says_so() {
        let mut s = spec();
        s.controller = 9;
        let mut sink = Collect(Vec::new());
        assert_eq!(
            run(&s, GAINS, &mut sink),
            Err(StartError::Controller(Status::ControllerCode))
        );
        s.controller = 0;
        s.airframe.m = 1.8; // the gains are for 1.64 kg
        assert_eq!(
            run(&s, GAINS, &mut sink),
            Err(StartError::Controller(Status::AirframeMismatch))
        );
    }
}
