//! `synth design` at its defaults over seeded airframes of the family (docs/synth.md, "Other
//! airframes"): success rate, median and max design time.
//!
//!     cargo run --release -p synth --example family_bench -- [COUNT] [SEED]
//!
//! Each airframe goes through the same path as `synth design`: the design, the gains file, its
//! validation and `synth verify`'s independent check. One line per airframe, then a summary.

use std::time::Instant;

use ftc::ObserverDesign;
use ftc::gains::{DesignChoices, Envelope};
use lmi::Settings;
use synth::certify;
use synth::design;
use synth::family::Family;

fn main() {
    let mut args = std::env::args().skip(1);
    let count: u64 = args.next().map_or(100, |a| a.parse().expect("COUNT"));
    let seed: u64 = args.next().map_or(1, |a| a.parse().expect("SEED"));
    let family = Family::default();
    let settings = Settings::default();
    let (mut times, mut failures) = (Vec::new(), Vec::new());
    for i in 0..count {
        let p = family.sample(seed, i);
        let started = Instant::now();
        let outcome = design::design(
            &p,
            &Envelope::default(),
            &DesignChoices::default(),
            10.0,
            ObserverDesign::Partitioned,
            &settings,
        )
        .map_err(|e| e.to_string())
        .and_then(|d| {
            let gains = d.gains(10.0);
            gains.validate().map_err(|e| e.to_string())?;
            let v = certify::verify(&gains).map_err(|e| e.to_string())?;
            let failed: Vec<String> = v.failures().map(|f| f.name.clone()).collect();
            if failed.is_empty() {
                Ok(())
            } else {
                Err(format!("verification: {}", failed.join("; ")))
            }
        });
        let t = started.elapsed().as_secs_f64();
        println!(
            "{i:3} m={:.3} l={:.3} Ixx={:.4} Izz={:.4} b={:.3e} Ωmax={:.0} hover={:.2} {:<8} {t:6.2} s {}",
            p.m,
            p.l,
            p.ixx,
            p.izz,
            p.b,
            p.omega_max,
            p.hover_speed() / p.omega_max,
            p.geometry.name(),
            match &outcome {
                Ok(()) => "ok".to_string(),
                Err(e) => format!("FAILED: {e}"),
            }
        );
        times.push(t);
        if outcome.is_err() {
            failures.push(i);
        }
    }
    times.sort_by(f64::total_cmp);
    let median = if times.is_empty() {
        f64::NAN
    } else if times.len() % 2 == 1 {
        times[times.len() / 2]
    } else {
        0.5 * (times[times.len() / 2 - 1] + times[times.len() / 2])
    };
    println!(
        "{} airframes (seed {seed}): {} verified ({:.1} %), design time median {median:.2} s, max {:.2} s; failed: {failures:?}",
        count,
        count as usize - failures.len(),
        100.0 * (count as usize - failures.len()) as f64 / count as f64,
        times.last().copied().unwrap_or(f64::NAN),
    );
}
