//! The C ABI on bad input: every case a status, the stated output, and a controller that a
//! refused call leaves as it was. Docs: docs/flight-controller.md ("Bad input").

use ftc::{ControllerInputs, ControllerKind, Gains, Tunables};
use ftc_fc::Status;
use ftc_fc::blob;
use ftc_fc::ffi::{self, Airframe, Context, Outputs, TunablesAbi};
use octorotor::PlantParams;
use std::ptr;

const H: f64 = 1e-3;

fn gains() -> Vec<u8> {
    blob::encode(&Gains::bundled().fixed().unwrap()).to_vec()
}

fn airframe() -> Airframe {
    Airframe::from(&PlantParams::default())
}

fn new_context() -> Box<Context> {
    Box::new(Context {
        storage: [0; ffi::OCTOFTC_CTX_SIZE / 8],
    })
}

fn init(ctx: &mut Context, blob: &[u8], airframe: &Airframe, code: i32, period: f64) -> Status {
    unsafe {
        ffi::octoftc_init(
            ctx,
            blob.as_ptr(),
            blob.len(),
            airframe,
            code,
            period,
            ptr::null(),
        )
    }
}

fn ready(code: i32) -> Box<Context> {
    let mut ctx = new_context();
    assert_eq!(init(&mut ctx, &gains(), &airframe(), code, H), Status::Ok);
    ctx
}

fn step(ctx: &mut Context, t: f64, y: &[f64; 12]) -> (Status, [f64; 8]) {
    let mut omega = [f64::NAN; 8];
    let reference = [0.0; 4];
    let status =
        unsafe { ffi::octoftc_step(ctx, t, y.as_ptr(), reference.as_ptr(), omega.as_mut_ptr()) };
    (status, omega)
}

fn outputs(ctx: &Context) -> Outputs {
    let mut out = std::mem::MaybeUninit::<Outputs>::uninit();
    assert_eq!(
        unsafe { ffi::octoftc_get_outputs(ctx, out.as_mut_ptr()) },
        Status::Ok
    );
    unsafe { out.assume_init() }
}

/// A measurement of a vehicle a little off hover at step k.
fn y_at(k: usize) -> [f64; 12] {
    let t = k as f64 * H;
    let mut y = [0.0; 12];
    y[2] = 0.05 * t;
    y[3] = 0.02 * (7.0 * t).sin();
    y[9] = 0.14 * (7.0 * t).cos();
    y
}

fn default_tunables() -> TunablesAbi {
    let mut t = std::mem::MaybeUninit::<TunablesAbi>::uninit();
    assert_eq!(
        unsafe { ffi::octoftc_tunables_default(t.as_mut_ptr()) },
        Status::Ok
    );
    unsafe { t.assume_init() }
}

fn init_with(ctx: &mut Context, tunables: &TunablesAbi) -> Status {
    let blob = gains();
    let a = airframe();
    unsafe { ffi::octoftc_init(ctx, blob.as_ptr(), blob.len(), &a, 0, H, tunables) }
}

fn hover() -> f64 {
    PlantParams::default().hover_speed()
}

#[test]
fn the_context_holds_the_controller_with_room_to_spare() {
    // The C header's size is what the library checks at compile time; say what is used.
    let used = std::mem::size_of::<ftc_fc::FlightController>() + 8;
    println!("context: {used} of {} bytes used", ffi::OCTOFTC_CTX_SIZE);
    assert!(used <= ffi::OCTOFTC_CTX_SIZE);
    assert_eq!(ffi::octoftc_abi_version(), ffi::OCTOFTC_ABI_VERSION);
}

#[test]
fn the_abi_steps_exactly_as_the_gains_file_controller_does() {
    // Blob → FixedGains → ControllerCore through the C ABI, against the FMU's path
    // (gains file → Controller), for every controller code over 1500 steps.
    for kind in ControllerKind::ALL {
        let mut ctx = ready(kind.code());
        let mut reference = ftc::Controller::new(ftc::ControllerConfig {
            kind,
            params: PlantParams::default(),
            gains: Gains::bundled(),
            tunables: Tunables::default(),
            allow_gains_mismatch: false,
        })
        .unwrap();
        for k in 0..1500 {
            let y = y_at(k);
            let (status, omega) = step(&mut ctx, k as f64 * H, &y);
            assert_eq!(status, Status::Ok);
            let expected = *reference
                .step(
                    k as f64 * H,
                    H,
                    &ControllerInputs {
                        y: y.into(),
                        reference: Default::default(),
                    },
                )
                .unwrap();
            assert_eq!(omega[..], *expected.omega_cmd.as_slice(), "{kind} step {k}");
            let out = outputs(&ctx);
            assert_eq!(
                out.fa_hat[..],
                *expected.fa_hat.as_slice(),
                "{kind} step {k}"
            );
            assert_eq!(
                out.fs_hat[..],
                *expected.fs_hat.as_slice(),
                "{kind} step {k}"
            );
            assert_eq!(out.t, k as f64 * H);
        }
    }
}

#[test]
fn a_step_before_init_commands_zero_on_every_rotor() {
    let mut ctx = new_context();
    let (status, omega) = step(&mut ctx, 0.0, &y_at(0));
    assert_eq!(status, Status::NotInitialised);
    assert_eq!(omega, [0.0; 8]);
    let mut out = std::mem::MaybeUninit::<Outputs>::uninit();
    assert_eq!(
        unsafe { ffi::octoftc_get_outputs(&*ctx, out.as_mut_ptr()) },
        Status::NotInitialised
    );
    assert_eq!(unsafe { ffi::octoftc_last_input(&*ctx) }, 0);
}

#[test]
fn null_and_misaligned_pointers_are_refused() {
    let blob = gains();
    let a = airframe();
    let mut ctx = new_context();
    let y = y_at(0);
    let mut omega = [1.0; 8];
    unsafe {
        assert_eq!(
            ffi::octoftc_init(
                ptr::null_mut(),
                blob.as_ptr(),
                blob.len(),
                &a,
                0,
                H,
                ptr::null()
            ),
            Status::Pointer
        );
        assert_eq!(
            ffi::octoftc_init(&mut *ctx, ptr::null(), 0, &a, 0, H, ptr::null()),
            Status::Pointer
        );
        assert_eq!(
            ffi::octoftc_init(
                &mut *ctx,
                blob.as_ptr(),
                blob.len(),
                ptr::null(),
                0,
                H,
                ptr::null()
            ),
            Status::Pointer
        );
        let misaligned = (&mut *ctx as *mut Context)
            .cast::<u8>()
            .add(4)
            .cast::<Context>();
        assert_eq!(
            ffi::octoftc_step(misaligned, 0.0, y.as_ptr(), ptr::null(), omega.as_mut_ptr()),
            Status::Pointer
        );
        assert_eq!(
            ffi::octoftc_step(&mut *ctx, 0.0, y.as_ptr(), ptr::null(), ptr::null_mut()),
            Status::Pointer
        );
        assert_eq!(
            ffi::octoftc_tunables_default(ptr::null_mut()),
            Status::Pointer
        );
    }
    // A NULL measurement pointer on a running controller: the last command (hover).
    let mut ctx = ready(0);
    let status =
        unsafe { ffi::octoftc_step(&mut *ctx, 0.0, ptr::null(), ptr::null(), omega.as_mut_ptr()) };
    assert_eq!(status, Status::Pointer);
    assert_eq!(omega, [hover(); 8]);
}

#[test]
fn a_damaged_or_foreign_blob_is_refused_and_leaves_the_context_as_it_was() {
    let good = gains();
    let a = airframe();
    let mut ctx = ready(0);
    step(&mut ctx, 0.0, &y_at(0));
    let before = ctx.storage;
    let mut corrupted = good.clone();
    corrupted[1000] ^= 0x10;
    let mut newer = good.clone();
    newer[8] = 9;
    let mut foreign = good.clone();
    foreign[..8].copy_from_slice(b"GAINS!!!");
    for (blob, expected) in [
        (&good[..100], Status::BlobLength),
        (&foreign[..], Status::BlobMagic),
        (&newer[..], Status::BlobVersion),
        (&corrupted[..], Status::BlobChecksum),
    ] {
        assert_eq!(init(&mut ctx, blob, &a, 0, H), expected);
        assert_eq!(ctx.storage, before, "{expected:?} changed the context");
    }
    // The running controller is still there and steps on.
    assert_eq!(step(&mut ctx, H, &y_at(1)).0, Status::Ok);
}

#[test]
fn gains_for_another_airframe_or_an_invalid_one_are_refused() {
    let blob = gains();
    let mut ctx = new_context();
    let mut heavier = airframe();
    heavier.m = 1.8;
    assert_eq!(
        init(&mut ctx, &blob, &heavier, 0, H),
        Status::AirframeMismatch
    );
    let mut star = airframe();
    star.geometry = 1;
    assert_eq!(init(&mut ctx, &blob, &star, 0, H), Status::AirframeMismatch);
    let mut lagged = airframe();
    lagged.tau_motor = 0.02; // not a design parameter: the same airframe
    assert_eq!(init(&mut ctx, &blob, &lagged, 0, H), Status::Ok);
    for damage in [
        |a: &mut Airframe| a.m = -1.0,
        |a: &mut Airframe| a.omega_max = 100.0,
        |a: &mut Airframe| a.geometry = 5,
        |a: &mut Airframe| a.l = f64::NAN,
    ] {
        let mut a = airframe();
        damage(&mut a);
        let mut fresh = new_context();
        assert_eq!(init(&mut fresh, &blob, &a, 0, H), Status::AirframeInvalid);
        assert_eq!(step(&mut fresh, 0.0, &y_at(0)).0, Status::NotInitialised);
    }
}

#[test]
fn a_bad_code_period_or_tunable_is_refused() {
    let blob = gains();
    let a = airframe();
    let mut ctx = new_context();
    for code in [-1, 5, i32::MAX] {
        assert_eq!(init(&mut ctx, &blob, &a, code, H), Status::ControllerCode);
    }
    for period in [0.0, -1e-3, f64::NAN, f64::INFINITY, 1e9] {
        assert_eq!(
            init(&mut ctx, &blob, &a, 0, period),
            Status::Period,
            "{period}"
        );
    }
    let defaults = default_tunables();
    for damage in [
        |t: &mut TunablesAbi| t.a_f = 0.0,
        |t: &mut TunablesAbi| t.rho_p = f64::NAN,
        |t: &mut TunablesAbi| t.kp = -1.0,
        |t: &mut TunablesAbi| t.smc_enabled = 2,
        |t: &mut TunablesAbi| t.use_builtin_reference = 255,
    ] {
        let mut bad = defaults;
        damage(&mut bad);
        let status =
            unsafe { ffi::octoftc_init(&mut *ctx, blob.as_ptr(), blob.len(), &a, 0, H, &bad) };
        assert_eq!(status, Status::Tunables);
    }
    assert_eq!(step(&mut ctx, 0.0, &y_at(0)).0, Status::NotInitialised);
}

#[test]
fn a_nan_or_out_of_range_measurement_holds_the_last_command_and_changes_nothing() {
    let mut ctx = ready(0);
    let mut twin = ready(0);
    // Before the first step the held command is hover.
    let mut y = y_at(0);
    y[4] = f64::NAN;
    let (status, omega) = step(&mut ctx, 0.0, &y);
    assert_eq!(status, Status::MeasurementNotFinite);
    assert_eq!(unsafe { ffi::octoftc_last_input(&*ctx) }, 5);
    assert_eq!(omega, [hover(); 8]);
    for k in 0..200 {
        assert_eq!(step(&mut ctx, k as f64 * H, &y_at(k)).0, Status::Ok);
        step(&mut twin, k as f64 * H, &y_at(k));
    }
    let last = outputs(&ctx).omega_cmd;
    let t = 200.0 * H;
    for (index, value, expected) in [
        (1, f64::INFINITY, Status::MeasurementNotFinite),
        (3, 2.0e4, Status::MeasurementRange),
        (4, 1.6, Status::MeasurementRange),
        (5, -1.6, Status::MeasurementRange),
        (6, 1.0e4, Status::MeasurementRange),
        (9, -150.0, Status::MeasurementRange),
        (12, 40.0, Status::MeasurementRange),
    ] {
        let mut y = y_at(200);
        y[index - 1] = value;
        let (status, omega) = step(&mut ctx, t, &y);
        assert_eq!(status, expected, "y[{index}] = {value}");
        assert_eq!(unsafe { ffi::octoftc_last_input(&*ctx) }, index as u32);
        assert_eq!(omega, last, "the last command is held");
        assert_eq!(
            outputs(&ctx),
            outputs(&twin),
            "y[{index}] changed the outputs"
        );
    }
    // From here on it steps as the twin that never saw the bad samples.
    for k in 200..260 {
        let t = k as f64 * H;
        assert_eq!(step(&mut ctx, t, &y_at(k)), step(&mut twin, t, &y_at(k)));
        assert_eq!(outputs(&ctx), outputs(&twin));
    }
    assert_eq!(unsafe { ffi::octoftc_last_input(&*ctx) }, 0);
}

#[test]
fn an_external_reference_is_checked_and_required() {
    let mut tunables = default_tunables();
    tunables.use_builtin_reference = 0;
    let mut ctx = new_context();
    assert_eq!(init_with(&mut ctx, &tunables), Status::Ok);
    let y = y_at(0);
    let mut omega = [0.0; 8];
    for (reference, index) in [([0.0, f64::NAN, 0.0, 0.0], 2), ([0.0, 0.0, 0.0, 2e3], 4)] {
        let status = unsafe {
            ffi::octoftc_step(
                &mut *ctx,
                0.0,
                y.as_ptr(),
                reference.as_ptr(),
                omega.as_mut_ptr(),
            )
        };
        assert_eq!(status, Status::Reference);
        assert_eq!(unsafe { ffi::octoftc_last_input(&*ctx) }, index);
        assert_eq!(omega, [hover(); 8]);
    }
    let status =
        unsafe { ffi::octoftc_step(&mut *ctx, 0.0, y.as_ptr(), ptr::null(), omega.as_mut_ptr()) };
    assert_eq!(
        status,
        Status::Pointer,
        "no reference without the built-in one"
    );
    let reference = [0.0, 0.0, 1.0, 0.0];
    let status = unsafe {
        ffi::octoftc_step(
            &mut *ctx,
            0.0,
            y.as_ptr(),
            reference.as_ptr(),
            omega.as_mut_ptr(),
        )
    };
    assert_eq!(status, Status::Ok);
}

#[test]
fn a_time_that_does_not_increase_is_refused() {
    let mut ctx = ready(0);
    assert_eq!(step(&mut ctx, 0.5, &y_at(0)).0, Status::Ok);
    let before = ctx.storage;
    for t in [0.5, 0.4, -1.0, f64::NAN, f64::INFINITY] {
        let (status, omega) = step(&mut ctx, t, &y_at(1));
        assert_eq!(status, Status::Time, "t = {t}");
        assert_eq!(omega, outputs(&ctx).omega_cmd);
        assert_eq!(ctx.storage[..], before[..]);
    }
    assert_eq!(step(&mut ctx, 0.5 + H, &y_at(1)).0, Status::Ok);
    // A first step may come at any finite time.
    let mut late = ready(0);
    assert_eq!(step(&mut late, 1234.5, &y_at(0)).0, Status::Ok);
}

#[test]
fn a_step_that_would_diverge_is_refused_with_the_state_kept() {
    // Γ scaled by 1e300 is a valid tunable that overflows the fault law at once.
    let mut tunables = default_tunables();
    tunables.gamma_scale = 1e300;
    let mut ctx = new_context();
    assert_eq!(init_with(&mut ctx, &tunables), Status::Ok);
    let before = ctx.storage;
    let (status, omega) = step(&mut ctx, 0.0, &y_at(3));
    assert_eq!(status, Status::Diverged);
    assert_eq!(omega, [hover(); 8]);
    assert_eq!(ctx.storage[..], before[..]);
}

#[test]
fn every_status_has_its_c_name() {
    for s in Status::ALL {
        let name = unsafe { std::ffi::CStr::from_ptr(ffi::octoftc_status_name(s as i32)) };
        assert!(
            name.to_str().unwrap().starts_with("OCTOFTC_STATUS_"),
            "{s:?}"
        );
    }
    let unknown = unsafe { std::ffi::CStr::from_ptr(ffi::octoftc_status_name(99)) };
    assert_eq!(unknown.to_str().unwrap(), "OCTOFTC_STATUS_UNKNOWN");
    let mut a = std::mem::MaybeUninit::<Airframe>::uninit();
    let blob = gains();
    assert_eq!(
        unsafe { ffi::octoftc_blob_airframe(blob.as_ptr(), blob.len(), a.as_mut_ptr()) },
        Status::Ok
    );
    assert_eq!(unsafe { a.assume_init() }, airframe());
}
