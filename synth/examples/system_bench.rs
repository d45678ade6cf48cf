//! Design time of `synth design --system` against the number of states (issue 19's speed
//! target: n ≤ 12 in ≤ 5 s median; growth measured up to n = 30).
//!
//! The systems: chains of k masses on springs (n = 2k states), each pushed by its own input
//! and pulled by a Lipschitz term 0.5 sin(x_i); every position and velocity measured
//! clean, a second (faulty) sensor on x1; one actuator fault channel per input (k + 1 fault channels). `cargo run --release -p synth --example system_bench
//! -- [max_n] [repeats]` prints, per n, the median and range of the wall time of the design
//! (analysis, Lipschitz bound, the LMIs, the sampled-data check with its γ₀ halvings, the gains
//! and their verification) over the repeats, and the time of the sampled-data checks alone
//! (every γ₀ the design tried, and the final one).

use std::time::Instant;

use lipsys::System;
use lmi::Settings;

fn chain(k: usize) -> String {
    let n = 2 * k;
    let states: Vec<String> = (1..=k)
        .map(|i| format!("\"x{i}\""))
        .chain((1..=k).map(|i| format!("\"v{i}\"")))
        .collect();
    let inputs: Vec<String> = (1..=k).map(|i| format!("\"u{i}\"")).collect();
    let mut a = vec![vec![0.0; n]; n];
    for i in 0..k {
        a[i][k + i] = 1.0;
        a[k + i][i] = -2.0;
        if i > 0 {
            a[k + i][i - 1] = 1.0;
        }
        if i + 1 < k {
            a[k + i][i + 1] = 1.0;
        }
        a[k + i][k + i] = -0.5;
    }
    let row = |r: &[f64]| {
        format!(
            "[{}]",
            r.iter()
                .map(|v| format!("{v:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let b: Vec<String> = (0..n)
        .map(|i| {
            row(&(0..k)
                .map(|j| if i == k + j { 1.0 } else { 0.0 })
                .collect::<Vec<_>>())
        })
        .collect();
    let f: Vec<String> = (0..n)
        .map(|i| {
            if i < k {
                "\"0\"".into()
            } else {
                format!("\"0.5 * sin(x{})\"", i - k + 1)
            }
        })
        .collect();
    // Clean: every position and velocity; faulty: a second sensor on x1 (a redundant position
    // sensor; with x1's only sensor faulty, constant actuator faults could hold a static
    // offset that cancels its bias, and analyze refuses).
    let clean_names: Vec<String> = (1..=k)
        .map(|i| format!("\"x{i}\""))
        .chain((1..=k).map(|i| format!("\"v{i}\"")))
        .collect();
    let clean_rows: Vec<usize> = (0..n).collect();
    let clean_c = clean_rows
        .iter()
        .map(|&c| {
            row(&(0..n)
                .map(|j| if j == c { 1.0 } else { 0.0 })
                .collect::<Vec<_>>())
        })
        .collect::<Vec<_>>()
        .join(", ");
    format!(
        "name = \"chain{k}\"\nstates = [{}]\ninputs = [{}]\nA = [{}]\nB = [{}]\nf = [{}]\n\n[sensors]\nclean = {{ names = [{}], C = [{}] }}\nfaulty = {{ names = [{}], C = [{}] }}\n\n[faults]\nactuator = \"B\"\n",
        states.join(", "),
        inputs.join(", "),
        a.iter().map(|r| row(r)).collect::<Vec<_>>().join(", "),
        b.join(", "),
        f.join(", "),
        clean_names.join(", "),
        clean_c,
        "\"x1_backup\"",
        row(&(0..n)
            .map(|j| if j == 0 { 1.0 } else { 0.0 })
            .collect::<Vec<_>>()),
    )
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let max_n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(30);
    let repeats: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5);
    println!(
        "| n | m | faults | observer | matching | γ₀ halvings | median s | min s | max s | LMI unknowns | sampled checks, every γ₀ tried s | the final γ₀'s check s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for k in (1..=max_n / 2).filter(|k| [1, 2, 3, 4, 5, 6, 8, 10, 12, 15].contains(k)) {
        let sys = System::from_toml_str(&chain(k)).expect("the chain is a valid system");
        let mut times = Vec::new();
        let mut row = String::new();
        for _ in 0..repeats {
            let started = Instant::now();
            let d = synth::general::design(&sys, &Settings::default())
                .unwrap_or_else(|e| panic!("n = {}: {e}", 2 * k));
            let gains = d.gains(&sys, std::path::Path::new("chain.toml"));
            let v = synth::certify::verify_system(&sys, &gains).unwrap();
            assert!(v.passed, "n = {}", 2 * k);
            times.push(started.elapsed().as_secs_f64());
            // The sampled-data check (every law at h and 2h) as the design ran it, once per γ₀
            // it tried (requested / 2^j, j = 0..=halvings; Γ ∝ γ₀, so the tried gains are the
            // final ones with Γ scaled back up), and once at the final γ₀ alone
            // (docs/synth.md, "Design time against n": what these columns found).
            let all = Instant::now();
            for j in 0..=d.gamma0_halvings {
                let mut tried = gains.clone();
                let up = 2f64.powi((d.gamma0_halvings - j) as i32);
                tried.observer.gamma.iter_mut().for_each(|g| *g *= up);
                synth::general::sampled_loops(&sys, &tried).unwrap();
            }
            let all = all.elapsed().as_secs_f64();
            let last = Instant::now();
            synth::general::sampled_loops(&sys, &gains).unwrap();
            row = format!(
                "{} | {} | {} | {} | {:.3} | {:.3}",
                gains.observer.structure,
                gains.observer.matching,
                d.gamma0_halvings,
                d.observer.summary.unknowns + d.feedback.summary.unknowns,
                all,
                last.elapsed().as_secs_f64()
            );
        }
        times.sort_by(f64::total_cmp);
        let cols: Vec<&str> = row.split(" | ").collect();
        println!(
            "| {} | {} | {} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {} | {} | {} |",
            2 * k,
            k,
            k + 1,
            cols[0],
            cols[1],
            cols[2],
            times[times.len() / 2],
            times[0],
            times[times.len() - 1],
            cols[3],
            cols[4],
            cols[5]
        );
    }
}
