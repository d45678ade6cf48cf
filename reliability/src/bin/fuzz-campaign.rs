//! `fuzz-campaign`: the call-sequence fuzzer on the stable toolchain, with random programs
//! from a seeded generator (no coverage guidance; the coverage-guided campaign is the
//! cargo-fuzz target in `reliability/fuzz/`). Runs for a time budget or a number of programs,
//! stops at nothing: every violation is written to `--out` as a reproducer (the raw program
//! bytes, replayable with `--replay FILE`), and the figures are printed at the end.
//!
//! ```text
//! cargo run --release -p reliability --bin fuzz-campaign -- --seconds 600 --seed 1
//! cargo run --release -p reliability --bin fuzz-campaign -- --replay target/reliability/crashes/xxx.bin
//! ```

use reliability::fuzz::{self, Options, Stats};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::time::{Duration, Instant};

struct Args {
    seconds: f64,
    programs: u64,
    seed: u64,
    max_len: usize,
    cross: bool,
    out: PathBuf,
    replay: Vec<PathBuf>,
}

fn args() -> Args {
    let mut a = Args {
        seconds: 60.0,
        programs: u64::MAX,
        seed: 1,
        max_len: 2048,
        cross: true,
        out: reliability::binaries::workspace_root().join("target/reliability/crashes"),
        replay: Vec::new(),
    };
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let mut v = || it.next().unwrap_or_else(|| panic!("{k} needs a value"));
        match k.as_str() {
            "--seconds" => a.seconds = v().parse().expect("--seconds"),
            "--programs" => a.programs = v().parse().expect("--programs"),
            "--seed" => a.seed = v().parse().expect("--seed"),
            "--max-len" => a.max_len = v().parse().expect("--max-len"),
            "--no-cross" => a.cross = false,
            "--out" => a.out = PathBuf::from(v()),
            "--replay" => a.replay.push(PathBuf::from(v())),
            other => panic!("unknown argument {other}"),
        }
    }
    a
}

/// SplitMix64.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

fn message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<String>()
        .cloned()
        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "(panic)".into())
}

fn main() {
    let a = args();
    let options = Options {
        cross_fmu: a.cross,
        ..Options::default()
    };
    std::panic::set_hook(Box::new(|_| {}));
    reliability::fuzz::Harness::global();
    if !a.replay.is_empty() {
        for f in &a.replay {
            let data = std::fs::read(f).expect("read the reproducer");
            let ops = fuzz::decode(&data, &options);
            for (k, op) in ops.iter().enumerate() {
                println!("{k:4} {op:?}");
            }
            match catch_unwind(AssertUnwindSafe(|| fuzz::run_bytes(&data, &options))) {
                Ok(_) => println!("{}: no violation", f.display()),
                Err(p) => println!("{}: {}", f.display(), message(p.as_ref())),
            }
        }
        return;
    }
    std::fs::create_dir_all(&a.out).expect("create --out");
    let mut rng = Rng(a.seed);
    let mut total = Stats::default();
    let mut violations: Vec<String> = Vec::new();
    let started = Instant::now();
    let budget = Duration::from_secs_f64(a.seconds);
    let mut last_report = Instant::now();
    let mut n = 0u64;
    while n < a.programs && started.elapsed() < budget {
        n += 1;
        let len = (rng.next() as usize) % (a.max_len + 1);
        let data: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        match catch_unwind(AssertUnwindSafe(|| fuzz::run_bytes(&data, &options))) {
            Ok(stats) => total.merge(&stats),
            Err(p) => {
                let m = message(p.as_ref());
                let file = a.out.join(format!("seed{}-program{n}.bin", a.seed));
                std::fs::write(&file, &data).expect("write the reproducer");
                eprintln!("VIOLATION ({}): {m}", file.display());
                violations.push(m);
                total.programs += 1;
            }
        }
        if last_report.elapsed() > Duration::from_secs(30) {
            last_report = Instant::now();
            eprintln!(
                "{:.0} s: {} programs, {} calls, {} distinct sequences, {} violations",
                started.elapsed().as_secs_f64(),
                total.programs,
                total.calls,
                total.sequences.len(),
                violations.len()
            );
        }
    }
    let secs = started.elapsed().as_secs_f64();
    println!("seed {}: {:.1} s", a.seed, secs);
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
        2 * 7 * 34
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
    println!("fmi2Error into the error state: {}", total.into_error_state);
    println!("distinct error reasons: {}", total.reasons.len());
    println!("violations: {}", violations.len());
    let mut kinds: std::collections::BTreeMap<String, usize> = Default::default();
    for v in &violations {
        let key: String = v.split(": ").skip(1).collect::<Vec<_>>().join(": ");
        let key: String = key.chars().take(160).collect();
        *kinds.entry(key).or_default() += 1;
    }
    for (k, c) in kinds {
        println!("  {c} × {k}");
    }
    if !violations.is_empty() {
        std::process::exit(1);
    }
}
