//! `fuzz-campaign`: the call-sequence fuzzer on the stable toolchain, with random programs
//! from a seeded generator (no coverage guidance; the coverage-guided campaign is the
//! cargo-fuzz target in `reliability/fuzz/`). Runs for a time budget or a number of programs,
//! stops at nothing: every violation is written to `--out` as a reproducer (the raw program
//! bytes, replayable with `--replay FILE`), and the figures are printed at the end.
//!
//! ```text
//! cargo run --release -p reliability --bin fuzz-campaign -- --seconds 600 --seed 1
//! cargo run --release -p reliability --bin fuzz-campaign -- --replay target/reliability/crashes/xxx.bin
//! cargo run --release -p reliability --bin fuzz-campaign -- --std fmi3 --seconds 600 --seed 1
//! ```
//!
//! `--std` picks the ABI the programs drive: `fmi2` (the default), `fmi3`, or `both` (every
//! generated program run through each, with figures per standard).
//!
//! `--fmus` picks the pair of binaries: `octorotor` (the default: the octorotor plant and
//! controller) or `system`, the generated FMUs of a system file (the generic binaries
//! `liblipsys_plant.so` / `liblipsys_ftc.so` with the resources `octoftc fmus` packs for
//! `--system` and `--gains`, default the flexible-joint robot of examples/systems/).

use clap::{Parser, ValueEnum};
use octorotor::splitmix::SplitMix64;
use reliability::binaries::Fmus;
use reliability::fuzz::{self, Options, Stats, Std};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// The call-sequence fuzzer with a seeded random generator (stable toolchain).
#[derive(Parser)]
#[command(name = "fuzz-campaign")]
struct Args {
    /// Time budget in seconds: the campaign stops when it is spent, whatever --programs says
    /// (the safety net of the CI smoke run).
    #[arg(long, default_value_t = 60.0, value_parser = positive_seconds, allow_negative_numbers = true)]
    seconds: f64,
    /// Number of programs to run (the smoke run fixes it, so its work is deterministic).
    #[arg(long, default_value_t = u64::MAX, value_parser = clap::value_parser!(u64).range(1..))]
    programs: u64,
    /// Seed of the program generator (SplitMix64).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Longest program in bytes (each program's length is uniform in 0..=max-len).
    #[arg(long, default_value_t = 2048, value_parser = clap::value_parser!(u64).range(1..=1 << 20))]
    max_len: u64,
    /// Never pass one FMU's instance to the other FMU's functions.
    #[arg(long)]
    no_cross: bool,
    /// Directory for reproducers (the raw bytes of each violating program).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Decode, print and re-run reproducers instead of generating programs.
    #[arg(long, value_name = "FILE")]
    replay: Vec<PathBuf>,
    /// The C ABI the programs drive (both FMU binaries export both).
    #[arg(long, value_enum, default_value_t = Which::Fmi2)]
    std: Which,
    /// The pair of FMU binaries: the octorotor FMUs, or the generated FMUs of a system file.
    #[arg(long, value_enum, default_value_t = Pair::Octorotor)]
    fmus: Pair,
    /// With `--fmus system`: the system file (default examples/systems/flexible_joint.toml).
    #[arg(long, value_name = "FILE", requires = "gains")]
    system: Option<PathBuf>,
    /// With `--fmus system`: the gains file of `--system`.
    #[arg(long, value_name = "FILE", requires = "system")]
    gains: Option<PathBuf>,
}

/// `--fmus`.
#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
enum Pair {
    Octorotor,
    System,
}

impl Pair {
    fn fmus(self) -> Fmus {
        match self {
            Pair::Octorotor => Fmus::Octorotor,
            Pair::System => Fmus::System,
        }
    }
}

/// `--std`.
#[derive(Copy, Clone, PartialEq, Eq, ValueEnum)]
enum Which {
    Fmi2,
    Fmi3,
    Both,
}

impl Which {
    fn stds(self) -> &'static [Std] {
        match self {
            Which::Fmi2 => &[Std::Fmi2],
            Which::Fmi3 => &[Std::Fmi3],
            Which::Both => &Std::BOTH,
        }
    }
}

/// The tag of a reproducer's file name (none for the octorotor FMUs through FMI 2.0, whose
/// files keep the names they had before FMI 3.0 and the generated pair).
fn tag(fmus: Fmus, std: Std) -> String {
    let pair = match fmus {
        Fmus::Octorotor => "",
        Fmus::System => "-system",
    };
    let std = match std {
        Std::Fmi2 => "",
        Std::Fmi3 => "-fmi3",
    };
    format!("{pair}{std}")
}

fn positive_seconds(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|e| format!("not a number: {e}"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{x} is not a finite number of seconds > 0"))
    }
}

fn message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "(panic)".into())
}

fn main() {
    let a = Args::parse();
    let fmus = a.fmus.fmus();
    let options = |std: Std| Options {
        cross_fmu: !a.no_cross,
        std,
        fmus,
        ..Options::default()
    };
    if let (Some(system), Some(gains)) = (&a.system, &a.gains) {
        if fmus != Fmus::System {
            eprintln!("error: --system and --gains need --fmus system");
            std::process::exit(2);
        }
        if let Err(e) = reliability::binaries::set_system_files(system, gains) {
            eprintln!("error: --system / --gains: {e}");
            std::process::exit(2);
        }
    }
    // A missing or unloadable binary is a setup error, said once, not a panic per program.
    let harness = match fmus {
        Fmus::Octorotor => reliability::fuzz::Harness::load(),
        Fmus::System => reliability::fuzz::Harness::load_system(),
    };
    if let Err(e) = harness {
        eprintln!("error: cannot load the {} FMUs: {e}", fmus.name());
        std::process::exit(2);
    }
    drop(harness);
    reliability::fuzz::Harness::global_for(fmus);
    // Violations are panics caught per program and reported below; the default hook would
    // print each one a second time.
    std::panic::set_hook(Box::new(|_| {}));
    if !a.replay.is_empty() {
        for f in &a.replay {
            let data = std::fs::read(f).unwrap_or_else(|e| {
                eprintln!("error: --replay {}: {e}", f.display());
                std::process::exit(2)
            });
            for &std in a.std.stds() {
                let ops = fuzz::decode(&data, &options(std));
                println!("{} ({}):", f.display(), std.name());
                for (k, op) in ops.iter().enumerate() {
                    println!("{k:4} {op:?}");
                }
                match catch_unwind(AssertUnwindSafe(|| fuzz::run_bytes(&data, &options(std)))) {
                    Ok(_) => println!("{} ({}): no violation", f.display(), std.name()),
                    Err(p) => println!("{} ({}): {}", f.display(), std.name(), message(p.as_ref())),
                }
            }
        }
        return;
    }
    let out = a.out.clone().unwrap_or_else(|| {
        reliability::binaries::workspace_root().join("target/reliability/crashes")
    });
    if let Err(e) = std::fs::create_dir_all(&out) {
        eprintln!("error: --out {}: {e}", out.display());
        std::process::exit(2);
    }
    let mut rng = SplitMix64(a.seed);
    let stds = a.std.stds();
    let mut totals: Vec<Stats> = vec![Stats::default(); stds.len()];
    let mut violations: Vec<Vec<String>> = vec![Vec::new(); stds.len()];
    let started = Instant::now();
    let budget = Duration::from_secs_f64(a.seconds);
    let mut last_report = Instant::now();
    let mut n = 0u64;
    while n < a.programs && started.elapsed() < budget {
        n += 1;
        let len = (rng.next_u64() % (a.max_len + 1)) as usize;
        let data: Vec<u8> = (0..len).map(|_| rng.next_u64() as u8).collect();
        for (k, &std) in stds.iter().enumerate() {
            let (total, violations) = (&mut totals[k], &mut violations[k]);
            match catch_unwind(AssertUnwindSafe(|| fuzz::run_bytes(&data, &options(std)))) {
                Ok(stats) => total.merge(&stats),
                Err(p) => {
                    let m = message(p.as_ref());
                    let file = out.join(format!("seed{}-program{n}{}.bin", a.seed, tag(fmus, std)));
                    std::fs::write(&file, &data).expect("write the reproducer");
                    eprintln!("VIOLATION ({}, {}): {m}", std.name(), file.display());
                    violations.push(m);
                    total.programs += 1;
                }
            }
            if last_report.elapsed() > Duration::from_secs(30) {
                last_report = Instant::now();
                eprintln!(
                    "{:.0} s, {}: {} programs, {} calls, {} distinct sequences, {} violations",
                    started.elapsed().as_secs_f64(),
                    std.name(),
                    total.programs,
                    total.calls,
                    total.sequences.len(),
                    violations.len()
                );
            }
        }
    }
    let secs = started.elapsed().as_secs_f64();
    println!("seed {}: {:.1} s", a.seed, secs);
    if n < a.programs && a.programs != u64::MAX {
        println!(
            "the time cap of {} s stopped the run after {n} of {} programs",
            a.seconds, a.programs
        );
    }
    if fmus == Fmus::System {
        let h = reliability::fuzz::Harness::global_for(fmus);
        println!(
            "the generated FMUs {} and {} of {}",
            h.plant.identifier,
            h.ftc.identifier,
            reliability::binaries::system_files().system.display()
        );
    }
    for (k, &std) in stds.iter().enumerate() {
        report(fmus, std, &totals[k], &violations[k], secs);
    }
    if violations.iter().any(|v| !v.is_empty()) {
        std::process::exit(1);
    }
}

/// The figures of one standard's programs.
fn report(fmus: Fmus, std: Std, total: &Stats, violations: &[String], secs: f64) {
    let (label, functions) = match std {
        Std::Fmi2 => (String::new(), reliability::fuzz::oracle::F::COUNT),
        Std::Fmi3 => (
            format!("{}: ", std.name()),
            reliability::fuzz::oracle::F::COUNT3,
        ),
    };
    // The generated pair's lines say so; the octorotor lines are as they were.
    let label = match fmus {
        Fmus::Octorotor => label,
        Fmus::System => format!("generated pair: {label}"),
    };
    if std == Std::Fmi3 {
        println!("{}:", std.name());
    }
    println!("programs (executions): {}", total.programs);
    println!(
        "FMI calls: {} ({:.0}/s)",
        total.calls,
        total.calls as f64 / secs
    );
    println!("distinct call sequences: {}", total.sequences.len());
    println!(
        "(FMU, function, state) triples exercised: {} of {}",
        total.state_function_pairs(),
        2 * 7 * functions
    );
    println!(
        "(FMU, function, state, status) outcomes seen: {}",
        total.coverage.len()
    );
    println!(
        "statuses: OK {} Warning {} Discard {} Error {} Fatal {} Pending {}",
        total.statuses[0],
        total.statuses[1],
        total.statuses[2],
        total.statuses[3],
        total.statuses[4],
        total.statuses[5]
    );
    println!("Error into the error state: {}", total.into_error_state);
    println!("distinct error reasons: {}", total.reasons.len());
    println!("violations: {}", violations.len());
    // One line with the figures, for `cargo xtask test`'s summary.
    println!(
        "fuzz figures: {label}{} programs, {} calls, {} distinct call sequences, {} violations in {secs:.1} s",
        total.programs,
        total.calls,
        total.sequences.len(),
        violations.len()
    );
    let mut kinds: std::collections::BTreeMap<String, usize> = Default::default();
    for v in violations {
        let key: String = v.split(": ").skip(1).collect::<Vec<_>>().join(": ");
        let key: String = key.chars().take(160).collect();
        *kinds.entry(key).or_default() += 1;
    }
    for (k, c) in kinds {
        println!("  {c} × {k}");
    }
}
