//! `soak`: a long closed-loop flight through both FMUs' C ABI (SPEC §9, h = 1 ms), checked
//! against the flight envelope at every step, with the process's memory read from
//! `/proc/self/status` at the start, at every report and at the end.
//!
//! ```text
//! cargo build --release -p fmu-plant -p fmu-controller --lib
//! OCTOFTC_PLANT_SO=target/release/liboctorotor_plant.so \
//! OCTOFTC_FTC_SO=target/release/liboctorotor_ftc.so \
//!     cargo run --release -p reliability --bin soak -- --seconds 3600
//! ```
//!
//! Exit status 1 when the flight leaves the envelope, a step fails, or the resident set grows
//! by more than `--max-growth-kib` between the first report and the end; 2 on bad arguments.

use clap::Parser;
use reliability::binaries::Which;
use reliability::closed_loop::Loop;
use reliability::fmu::Loaded;
use reliability::fuzz::Std;
use sim::Scenario;
use std::time::Instant;

#[derive(Parser)]
#[command(name = "soak")]
struct Args {
    /// Simulated flight time in seconds (3600 = 3.6 M steps of 1 ms).
    #[arg(long, default_value_t = 3600.0, value_parser = positive, allow_negative_numbers = true)]
    seconds: f64,
    /// Simulated seconds between two reports (memory, envelope margins, wall time).
    #[arg(long, default_value_t = 600.0, value_parser = positive)]
    report_every: f64,
    /// The plant's faults (a SPEC §8 scenario name).
    #[arg(long, default_value = "actuator_sensor", value_parser = scenario)]
    scenario: Scenario,
    /// Controller code 0..=4 (0 proposed, 1 proposed-augmented, 2 ftc1, 3 ftc2, 4 nominal).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(i32).range(0..=4))]
    controller: i32,
    /// Largest distance (m) of the true position from the reference once it has settled
    /// (t ≥ 30 s, after the reference's last step at 18 s and the faults at 5 s).
    #[arg(long, default_value_t = 0.1, value_parser = positive)]
    max_position_error: f64,
    /// Largest allowed growth of VmRSS and VmHWM from the first report to the end, in KiB.
    #[arg(long, default_value_t = 1024)]
    max_growth_kib: u64,
}

fn positive(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|e| format!("not a number: {e}"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{x} is not a finite number > 0"))
    }
}

fn scenario(s: &str) -> Result<Scenario, String> {
    Scenario::from_name(s)
        .ok_or_else(|| format!("unknown scenario (one of {})", Scenario::names().join(", ")))
}

/// VmRSS and VmHWM of this process, in KiB.
fn memory() -> (u64, u64) {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let field = |name: &str| {
        status
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .unwrap_or(0)
    };
    (field("VmRSS:"), field("VmHWM:"))
}

/// The largest excursions seen since the last report.
#[derive(Default)]
struct Margins {
    tilt: f64,
    rate: f64,
    position_error: f64,
}

fn main() {
    let a = Args::parse();
    let plant = Loaded::load(Which::Plant);
    let ftc = Loaded::load(Which::Ftc);
    let (plant, ftc) = match (plant, ftc) {
        (Ok(p), Ok(f)) => (p, f),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("error: cannot load the FMU binaries: {e}");
            std::process::exit(2);
        }
    };
    println!("plant: {}", plant.api.path.display());
    println!("controller: {}", ftc.api.path.display());
    let envelope = ftc::gains::Gains::bundled().envelope;
    let mut l = match Loop::new_in(
        &plant,
        &ftc,
        "soak",
        a.scenario,
        &[],
        a.controller,
        Std::Fmi2,
    ) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let omega_max = l.plant.real("Omega_max");
    let steps = (a.seconds / l.h).round() as u64;
    let every = ((a.report_every / l.h).round() as u64).max(1);
    let settled = (30.0 / l.h).round() as u64;
    let start_mem = memory();
    println!(
        "{} s of {} with controller {} ({steps} steps of {} s); envelope |φ|,|θ| ≤ {} rad, |p|,|q|,|r| ≤ {} rad/s, position error ≤ {} m from t = 30 s",
        a.seconds,
        a.scenario.name(),
        a.controller,
        l.h,
        envelope.angle_max,
        envelope.rate_max,
        a.max_position_error
    );
    println!(
        "memory at start: VmRSS {} KiB, VmHWM {} KiB",
        start_mem.0, start_mem.1
    );
    let started = Instant::now();
    let mut margins = Margins::default();
    let mut overall = Margins::default();
    let mut first_report_mem = None;
    let mut failures = Vec::new();
    while l.k < steps {
        if let Err(stop) = l.step() {
            failures.push(format!("{stop:?}"));
            break;
        }
        let t = l.time();
        if let Some(bad) = l
            .plant_out
            .iter()
            .chain(&l.ftc_out)
            .find(|x| !x.is_finite())
        {
            failures.push(format!("t = {t}: a non-finite output {bad} with fmi2OK"));
            break;
        }
        if let Some(w) = l
            .omega_cmd()
            .iter()
            .find(|w| !(0.0..=omega_max).contains(*w))
        {
            failures.push(format!("t = {t}: Omega_cmd = {w} outside [0, {omega_max}]"));
            break;
        }
        let x = l.x_true();
        margins.tilt = margins.tilt.max(x[3].abs()).max(x[4].abs());
        margins.rate = x[9..12].iter().fold(margins.rate, |m, w| m.max(w.abs()));
        if l.k >= settled {
            let r = ftc::reference::paper_reference(t);
            let e = ((x[0] - r[0]).powi(2) + (x[1] - r[1]).powi(2) + (x[2] - r[2]).powi(2)).sqrt();
            margins.position_error = margins.position_error.max(e);
        }
        if l.k % every == 0 || l.k == steps {
            let mem = memory();
            first_report_mem.get_or_insert(mem);
            println!(
                "t = {t:7.0} s: wall {:7.1} s, VmRSS {} KiB, VmHWM {} KiB; max |φ|,|θ| {:.3e} rad, max |p|,|q|,|r| {:.3e} rad/s, max position error {:.3e} m",
                started.elapsed().as_secs_f64(),
                mem.0,
                mem.1,
                margins.tilt,
                margins.rate,
                margins.position_error
            );
            overall.tilt = overall.tilt.max(margins.tilt);
            overall.rate = overall.rate.max(margins.rate);
            overall.position_error = overall.position_error.max(margins.position_error);
            margins = Margins::default();
        }
    }
    let wall = started.elapsed().as_secs_f64();
    let end_mem = memory();
    println!(
        "memory at end: VmRSS {} KiB, VmHWM {} KiB",
        end_mem.0, end_mem.1
    );
    println!(
        "{} steps in {wall:.1} s wall ({:.2} µs per closed-loop step)",
        l.k,
        wall * 1e6 / l.k.max(1) as f64
    );
    if overall.tilt > envelope.angle_max {
        failures.push(format!("|φ| or |θ| reached {} rad", overall.tilt));
    }
    if overall.rate > envelope.rate_max {
        failures.push(format!("a body rate reached {} rad/s", overall.rate));
    }
    if overall.position_error > a.max_position_error {
        failures.push(format!(
            "the position error reached {} m",
            overall.position_error
        ));
    }
    if let Some(first) = first_report_mem {
        let growth = |end: u64, first: u64| end.saturating_sub(first);
        let (rss, hwm) = (growth(end_mem.0, first.0), growth(end_mem.1, first.1));
        println!(
            "memory growth from the first report to the end: VmRSS +{rss} KiB, VmHWM +{hwm} KiB"
        );
        if rss.max(hwm) > a.max_growth_kib {
            failures.push(format!(
                "memory grew by {} KiB (limit {} KiB)",
                rss.max(hwm),
                a.max_growth_kib
            ));
        }
    }
    if failures.is_empty() {
        println!("soak: within the envelope");
    } else {
        for f in &failures {
            println!("soak FAILED: {f}");
        }
        std::process::exit(1);
    }
}
