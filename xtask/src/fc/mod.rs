//! `cargo xtask fc-test`: the controller as a flight controller runs it (issue 22;
//! docs/flight-controller.md), on QEMU's mps2-an500 (a Cortex-M7 with a double-precision FPU).
//! `cargo xtask test` runs it as one stage.
//!
//! 1. Installs Debian's Rust (rustc-web, cargo-web and rust-web-src for `-Zbuild-std=core`),
//!    qemu-system-arm, gcc-arm-none-eabi with newlib, and gcc for the TCG plugin.
//! 2. Builds in `target/fc` ([`build`]): fc-loop's firmware and ftc-fc's static library for
//!    thumbv7em-none-eabihf, fc-loop's host twin and ftc-fc's static library for the host, the
//!    instruction-counting plugin.
//! 3. The C example (ftc-fc/c) against each library: the M7 link is the proof that no panic
//!    path is linked (ftc-fc/src/panic.rs), a link that keeps the library's deliberate panic
//!    path must fail (the control); the M7 build runs on QEMU and the host build on the host,
//!    each must pass.
//! 4. The paper's `actuator_sensor` scenario with every controller: on QEMU (the plant on the
//!    emulated MCU beside the controller; the plugin counts each controller step's
//!    instructions; the controller runs on a painted stack of its own) and on the host twin.
//!    The two traces must be equal byte for byte ([`agree`]), and their metrics equal the
//!    `std` build's native loop (the FMU path) to [`TOLERANCE`] relative.
//! 5. The budget ([`budget`]): the proposed controller's longest step, its stack and static
//!    RAM, the core's flash; the stage fails above a target and prints every figure.

mod agree;
mod budget;
mod build;
mod emulate;

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use fc_loop::spec::RunSpec;
use ftc::ControllerKind;
use ftc_fc::ffi::{OCTOFTC_CTX_SIZE, TunablesAbi};
use sim::Scenario;

use crate::compare;
use build::{HOST, THUMB};
use emulate::Emulation;

/// What the stage installs: Debian's Rust with the standard library's sources, QEMU for Arm
/// boards, the Arm bare-metal gcc with newlib (the C example's printf and semihosting), gcc.
pub const PACKAGES: &[&str] = &[
    "rustc-web",
    "cargo-web",
    "rust-web-src",
    "qemu-system-arm",
    "gcc-arm-none-eabi",
    "libnewlib-arm-none-eabi",
    "gcc",
];

/// The metrics of the emulated run against the `std` build's (relative, plus
/// [`compare::ABSOLUTE`]): glibc's sin, cos and exp against the `libm` crate's, a last bit
/// apart now and then, which the stable closed loop does not amplify (docs/flight-controller.md).
pub const TOLERANCE: f64 = 1e-9;

const SCENARIO: Scenario = Scenario::ActuatorSensor;
/// A 25 s run on QEMU takes about 10 s on a quiet core; this is a hang, not a slow machine.
const RUN_TIMEOUT: Duration = Duration::from_secs(300);

/// The controller `name` of the study (`compare::CONTROLLERS`): its code and sliding term.
fn controller(name: &str) -> Result<(ControllerKind, bool)> {
    let (base, smc) = match name.strip_suffix("-nosmc") {
        Some(base) => (base, false),
        None => (name, true),
    };
    let kind = ControllerKind::from_name(base).with_context(|| format!("controller {name}"))?;
    Ok((kind, smc))
}

pub fn run(root: &Path) -> Result<()> {
    let started = Instant::now();
    crate::setup::ensure_debian_packages(PACKAGES)?;
    let fc = build::target_dir(root);
    let t = Instant::now();
    let firmware = build::fc_loop(root, THUMB)?;
    let twin = build::fc_loop(root, HOST)?;
    let m7_library = build::static_library(root, THUMB, "panic-never", "libftc_fc-m7.a")?;
    let host_library = build::static_library(root, HOST, "panic-never", "libftc_fc-host.a")?;
    let plugin = build::plugin(root)?;
    println!(
        "fc build: {:.0} s (Debian's rustc, `core` for {THUMB} built once and cached in {})",
        t.elapsed().as_secs_f64(),
        fc.display()
    );

    let no_heap = no_heap(&m7_library)?;
    let footprint = c_examples(root, &m7_library, &host_library)?;
    println!("fc heap: none ({no_heap})");
    soft_float(&firmware)?;

    let begin = emulate::symbol(&firmware, "fc_window_begin")?;
    let end = emulate::symbol(&firmware, "fc_window_end")?;
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    // Two QEMU runs at a time (one per core).
    let counted = Emulation {
        elf: &firmware,
        dir: &fc,
        plugin: Some((&plugin, begin, end)),
        icount: false,
        timeout: RUN_TIMEOUT,
    };
    for pair in compare::CONTROLLERS.chunks(2) {
        let mut running = Vec::new();
        for &name in pair {
            let dir = fc.join("runs").join(name);
            std::fs::create_dir_all(&dir)?;
            let (kind, smc) = controller(name)?;
            let config = agree::config(SCENARIO, kind, smc);
            let spec = RunSpec {
                controller: kind.code(),
                tunables: TunablesAbi::from(&config.tunables),
                steps: config.steps() as u64,
                step: config.step,
                airframe: config.params,
                x0: config.x0,
                faults: config.faults,
            };
            std::fs::write(dir.join("run.bin"), spec.encode())?;
            let _ = std::fs::remove_file(dir.join("trace.bin"));
            let t = Instant::now();
            let process = emulate::start("qemu-system-arm (fc-loop)", &counted.at(&dir))?;
            running.push((name, config, dir, process, t));
        }
        for (name, config, dir, process, t) in running {
            let ran = emulate::finish(process, &counted.at(&dir), t)?;
            match check_run(name, &config, &dir, &twin, &ran) {
                Ok(row) => rows.push(row),
                Err(e) => {
                    println!("fc {name}: FAILED: {e:#}");
                    failures.push(name);
                }
            }
        }
    }
    println!("fc budget (actuator_sensor, 25 s at 1 kHz, QEMU mps2-an500):");
    for line in budget::table(&rows, &footprint, OCTOFTC_CTX_SIZE as u64).lines() {
        println!("fc   {line}");
    }
    let proposed = rows.iter().find(|r| r.controller == "proposed");
    let misses = match proposed {
        Some(p) => budget::misses(p, &footprint, OCTOFTC_CTX_SIZE as u64),
        None => vec!["the proposed controller did not run".into()],
    };
    println!(
        "fc targets (proposed): max {} instructions/step, {} B stack + static RAM, {} B flash: {}",
        budget::MAX_INSTRUCTIONS,
        budget::MAX_RAM,
        budget::MAX_FLASH,
        if misses.is_empty() {
            "met".to_string()
        } else {
            misses.join("; ")
        }
    );
    println!("fc fc-test: {:.0} s", started.elapsed().as_secs_f64());
    if !failures.is_empty() {
        bail!("fc-test failed for {}", failures.join(", "));
    }
    if !misses.is_empty() {
        bail!("fc-test: budget missed: {}", misses.join("; "));
    }
    Ok(())
}

/// One controller's run: the firmware exited 0, its trace equals the host twin's byte for
/// byte, its metrics equal the `std` build's; its budget row.
fn check_run(
    name: &str,
    config: &sim::SimConfig,
    dir: &Path,
    twin: &Path,
    ran: &emulate::Ran,
) -> Result<budget::Row> {
    if ran.code != Some(0) {
        bail!(
            "the firmware exited with {:?} on QEMU:\n{}",
            ran.code,
            ran.console
        );
    }
    let emulated = agree::read(&dir.join("trace.bin"))?;
    let host_trace = dir.join("trace-host.bin");
    let status = std::process::Command::new(twin)
        .arg(dir.join("run.bin"))
        .arg(&host_trace)
        .status()
        .with_context(|| format!("cannot run {}", twin.display()))?;
    if !status.success() {
        bail!("the host twin failed ({status})");
    }
    let host = agree::read(&host_trace)?;
    let same = emulated.records == host.records
        && (
            emulated.trailer.records,
            emulated.trailer.end,
            emulated.trailer.status,
        ) == (host.trailer.records, host.trailer.end, host.trailer.status)
        && emulated.trailer.t.to_bits() == host.trailer.t.to_bits();
    let emulated_trace = agree::as_trace(&emulated, config.step);
    if !same {
        let host_trace = agree::as_trace(&host, config.step);
        bail!(
            "the emulated trace differs from the host no_std build's: {}",
            agree::first_difference(&emulated_trace, &host_trace)
                .unwrap_or_else(|| "in the trailer".into())
        );
    }
    if emulated.trailer.end != 0 || emulated_trace.samples.len() != config.steps() {
        bail!(
            "the run ended early ({} samples, end code {}, status {})",
            emulated_trace.samples.len(),
            emulated.trailer.end,
            emulated.trailer.status
        );
    }
    let native = sim::simulate(config)?;
    let agreement = compare::json(
        &agree::metrics(&emulated_trace, config)?,
        &agree::metrics(&native, config)?,
        TOLERANCE,
        &[],
    )?;
    let difference = agree::first_difference(&emulated_trace, &native)
        .unwrap_or_else(|| "none: every bit equal".into());
    if name == "proposed" {
        println!("fc libm: {}", agree::libm_against_glibc(&native, config));
    }
    let windows = emulate::counts(dir)?;
    let instructions = budget::instructions(&windows)?;
    println!(
        "fc {name}: QEMU {:.1} s; trace = host no_std twin's ({} samples, byte for byte); \
         metrics vs the std build (FMU path): {}; first bit difference from it: {difference}",
        ran.elapsed.as_secs_f64(),
        emulated_trace.samples.len(),
        agreement.describe(),
    );
    if agreement.max_relative > TOLERANCE {
        bail!("metrics beyond {TOLERANCE:e} of the std build's");
    }
    if instructions.steps != config.steps() {
        bail!(
            "the plugin counted {} steps, the run took {}",
            instructions.steps,
            config.steps()
        );
    }
    Ok(budget::Row {
        controller: name.to_string(),
        instructions,
        stack: emulated.trailer.stack_used,
    })
}

/// The C example (`ftc-fc/c`): built for the M7 against `m7` (the no-panic proof: it links)
/// and run on QEMU; for the host against `host` and run; linked against `host` again with the
/// library's deliberate panic path kept (the control), which must fail. Returns the controller
/// core's footprint in the M7 build's map.
fn c_examples(root: &Path, m7: &Path, host: &Path) -> Result<budget::Footprint> {
    let fc = build::target_dir(root);
    let c = root.join("ftc-fc/c");
    let include = |flags: &mut Vec<String>| {
        flags.push(format!("-I{}", root.join("ftc-fc/include").display()));
        flags.push(format!("-I{}", root.join("ftc-fc/gains").display()));
    };
    let gains = root.join("ftc-fc/gains/octoftc_gains.c");
    let common = [c.join("example/main.c"), gains];

    // The Cortex-M7 build: newlib's semihosting syscalls (rdimon) and our reset code.
    let mut cflags: Vec<String> = build::ARM_CFLAGS.iter().map(|s| s.to_string()).collect();
    include(&mut cflags);
    let cflags: Vec<&str> = cflags.iter().map(String::as_str).collect();
    let dir = fc.join("c-m7");
    let elf = dir.join("c-example.elf");
    let map = dir.join("c-example.map");
    let sources: Vec<PathBuf> = common
        .iter()
        .cloned()
        .chain([
            c.join("mps2-an500/startup.c"),
            c.join("mps2-an500/board_mps2.c"),
        ])
        .collect();
    let ldflags = [
        format!("-T{}", c.join("mps2-an500/mps2_an500.ld").display()),
        "-nostartfiles".into(),
        "--specs=rdimon.specs".into(),
        "-Wl,--gc-sections".into(),
        format!("-Wl,-Map={}", map.display()),
        "-lm".into(),
    ];
    let link = build::c_program(
        "arm-none-eabi-gcc",
        &cflags,
        &sources,
        m7,
        &ldflags,
        &dir,
        &elf,
    )?;
    if !link.success {
        bail!(
            "the C example does not link against the M7 library (a panic path reaches \
             `octoftc_panic_path_is_linked`?):\n{}",
            link.messages
        );
    }
    let ran = emulate::run(
        "qemu-system-arm (C example)",
        &Emulation {
            elf: &elf,
            dir: &dir,
            plugin: None,
            icount: true,
            timeout: RUN_TIMEOUT,
        },
    )?;
    let last = ran.console.lines().last().unwrap_or_default().to_string();
    if ran.code != Some(0) {
        bail!(
            "the C example failed on QEMU ({:?}):\n{}",
            ran.code,
            ran.console
        );
    }
    println!(
        "fc C example on QEMU mps2-an500: exit 0 in {:.1} s: {last}",
        ran.elapsed.as_secs_f64()
    );
    soft_float(&elf)?;

    // The host build, and the control.
    let mut host_flags = vec![
        "-O2".to_string(),
        "-Wall".into(),
        "-Wextra".into(),
        "-Werror".into(),
    ];
    include(&mut host_flags);
    let host_flags: Vec<&str> = host_flags.iter().map(String::as_str).collect();
    let sources: Vec<PathBuf> = common
        .iter()
        .cloned()
        .chain([c.join("host/board_host.c")])
        .collect();
    let host_ld = ["-Wl,--gc-sections".to_string(), "-lm".into()];
    let dir = fc.join("c-host");
    let program = dir.join("c-example");
    let link = build::c_program("gcc", &host_flags, &sources, host, &host_ld, &dir, &program)?;
    if !link.success {
        bail!(
            "the C example does not link against the host library:\n{}",
            link.messages
        );
    }
    let out = std::process::Command::new(&program).output()?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        bail!("the host C example failed ({}):\n{stdout}", out.status);
    }
    println!(
        "fc C example on the host: exit 0: {}",
        stdout.lines().last().unwrap_or_default()
    );
    // The probe is a root of the link (`--undefined`), as a call from firmware would make it.
    let probe_ld = [
        host_ld.to_vec(),
        vec!["-Wl,--undefined=octoftc_panic_probe".into()],
    ]
    .concat();
    let control = build::c_program(
        "gcc",
        &host_flags,
        &sources,
        host,
        &probe_ld,
        &fc.join("c-probe"),
        &fc.join("c-probe/c-example"),
    )?;
    if control.success || !control.messages.contains("octoftc_panic_path_is_linked") {
        bail!(
            "the control failed: a library with a panic path linked ({}), so a clean link \
             proves nothing:\n{}",
            control.success,
            control.messages
        );
    }
    println!(
        "fc no panic path: the C example links against the M7 library; the control (the same \
         link keeping one panic path) fails: undefined reference to `octoftc_panic_path_is_linked`"
    );
    let map = budget::read_map(&map)?;
    Ok(budget::footprint(
        &map,
        "libftc_fc-m7.a(",
        "octoftc_gains.o",
    ))
}

/// What shows there is no heap: `core` only in the build (no `alloc` crate at all), and no
/// allocator symbol in the static library.
fn no_heap(library: &Path) -> Result<String> {
    let symbols = emulate::symbols(library)?;
    let allocators = [
        "__rust_alloc",
        "__rust_alloc_zeroed",
        "malloc",
        "calloc",
        "realloc",
    ];
    if let Some(found) = symbols.iter().find(|s| allocators.contains(&s.as_str())) {
        bail!(
            "{} defines or needs `{found}`: the controller core allocates",
            library.display()
        );
    }
    Ok(format!(
        "-Zbuild-std=core builds no `alloc`; {} names none of {allocators:?}",
        library.file_name().unwrap_or_default().to_string_lossy()
    ))
}

/// No double-precision arithmetic through soft-float calls in `elf`: the M7's FPU does it.
fn soft_float(elf: &Path) -> Result<()> {
    let calls = [
        "__aeabi_dadd",
        "__aeabi_dsub",
        "__aeabi_dmul",
        "__aeabi_ddiv",
    ];
    let symbols = emulate::symbols(elf)?;
    if let Some(found) = symbols.iter().find(|s| calls.contains(&s.as_str())) {
        bail!(
            "{} links `{found}`: f64 arithmetic in software, not on the FPU",
            elf.display()
        );
    }
    println!(
        "fc FPU: {} links none of {calls:?}",
        elf.file_name().unwrap_or_default().to_string_lossy()
    );
    Ok(())
}
