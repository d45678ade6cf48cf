//! `synth design` at its defaults over seeded airframes of the family (docs/synth.md, "Other
//! airframes"): success rate, median and max design time.
//!
//!     cargo run --release -p synth --example family_bench -- [COUNT] [SEED] [FIRST]
//!
//! (airframes FIRST .. FIRST + COUNT of the seed; FIRST = 0 by default, so that a long run can be
//! split over processes).
//!
//! Each airframe goes through the same path as `synth design`: the design, the gains file, its
//! validation and `synth verify`'s independent check. One line per airframe, then a summary.
//!
//! Three times per airframe: wall; CPU of the whole process (every thread); and the critical
//! path (`Design::critical_path_cpu`: the CPU time of the longest chain of dependent work, each
//! round of the two-thread σ₀ bisection counted at its longer thread) plus the verification.
//! On a shared machine wall time measures the load; on idle cores it is about the larger of
//! the critical path and half the CPU time.

use std::time::Instant;

use synth::certify;
use synth::design;
use synth::family::Family;

/// CPU time of this process so far (user + system, every thread), from /proc/self/stat.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command name (which is in parentheses): utime and stime are the 12th
    // and 13th, in clock ticks (100 per second on Linux).
    let after = stat.rsplit_once(')').map_or("", |(_, rest)| rest);
    let fields: Vec<&str> = after.split_whitespace().collect();
    let ticks = |i: usize| {
        fields
            .get(i)
            .and_then(|f| f.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    (ticks(11) + ticks(12)) / 100.0
}

fn median(sorted: &[f64]) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => sorted[n / 2],
        n => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let count: u64 = args.next().map_or(100, |a| a.parse().expect("COUNT"));
    let seed: u64 = args.next().map_or(1, |a| a.parse().expect("SEED"));
    let first: u64 = args.next().map_or(0, |a| a.parse().expect("FIRST"));
    let family = Family::default();
    let (mut times, mut cpu_times, mut critical, mut failures) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for i in first..first + count {
        let p = family.sample(seed, i);
        let (started, cpu_started) = (Instant::now(), cpu_seconds());
        let outcome = design::design_at_defaults(&p)
            .map_err(|e| e.to_string())
            .and_then(|d| {
                let verify_started = lmi::thread_cpu_time();
                let gains = d.gains(design::DEFAULT_A_F);
                gains.validate().map_err(|e| e.to_string())?;
                let v = certify::verify(&gains).map_err(|e| e.to_string())?;
                let failed: Vec<String> = v.failures().map(|f| f.name.clone()).collect();
                let path =
                    d.critical_path_cpu + lmi::thread_cpu_time().saturating_sub(verify_started);
                let s = &d.sigma_search;
                let search = format!(
                    "σ₀ {:.4} ({} solves + {} discarded)",
                    s.threshold, s.steps, s.discarded
                );
                if failed.is_empty() {
                    Ok((path.as_secs_f64(), search))
                } else {
                    Err(format!("verification: {}", failed.join("; ")))
                }
            });
        let t = started.elapsed().as_secs_f64();
        let cpu = cpu_seconds() - cpu_started;
        println!(
            "{i:3} m={:.3} l={:.3} Ixx={:.4} Izz={:.4} b={:.3e} Ωmax={:.0} hover={:.2} {:<8} {t:6.2} s wall {cpu:6.2} s CPU {} {}",
            p.m,
            p.l,
            p.ixx,
            p.izz,
            p.b,
            p.omega_max,
            p.hover_speed() / p.omega_max,
            p.geometry.name(),
            match &outcome {
                Ok((path, _)) => format!("{path:6.2} s critical path"),
                Err(_) => String::new(),
            },
            match &outcome {
                Ok((_, search)) => format!("ok {search}"),
                Err(e) => format!("FAILED: {e}"),
            }
        );
        times.push(t);
        cpu_times.push(cpu);
        match outcome {
            Ok((path, _)) => critical.push(path),
            Err(_) => failures.push(i),
        }
    }
    times.sort_by(f64::total_cmp);
    cpu_times.sort_by(f64::total_cmp);
    critical.sort_by(f64::total_cmp);
    let verified = count as usize - failures.len();
    println!(
        "{count} airframes (seed {seed}): {verified} verified ({:.1} %); design time wall median {:.2} s, max {:.2} s; CPU (all threads) median {:.2} s, max {:.2} s; critical path median {:.2} s, max {:.2} s; failed: {failures:?}",
        100.0 * verified as f64 / count as f64,
        median(&times),
        times.last().copied().unwrap_or(f64::NAN),
        median(&cpu_times),
        cpu_times.last().copied().unwrap_or(f64::NAN),
        median(&critical),
        critical.last().copied().unwrap_or(f64::NAN),
    );
}
