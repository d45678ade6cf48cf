//! `report.md`: a table per scenario, the ranking, and the paper's claims, each checked against
//! the runs with the numbers that decide it. Nothing here is a stored result: every number
//! and every verdict is computed from the runs passed in.

use std::fmt::Write as _;

use ftc::ControllerKind;
use sim::{Metrics, Scenario, Trace};

use crate::spec::ControllerChoice;

/// "Beats" means at least this much lower (relative); smaller differences are "comparable".
pub const MARGIN: f64 = 0.05;
/// "Several times lower" means at least this ratio.
pub const SEVERAL: f64 = 3.0;
/// A fault estimate "tracks" a fault when its RMS error after 5.5 s is at most this fraction of
/// the fault's largest magnitude.
pub const ESTIMATE_FRACTION: f64 = 0.10;
/// "Precise" tracking: RMS against the command-filtered reference, whole run (m; rad).
pub const PRECISE_Z: f64 = 0.01;
pub const PRECISE_ANGLE: f64 = 0.01;

const FAULT_NAMES: [&str; 8] = [
    "f_a,u_z", "f_a,τφ", "f_a,τθ", "f_a,τψ", "f_s,z", "f_s,φ", "f_s,θ", "f_s,ψ",
];
const FAULT_UNITS: [&str; 8] = ["m/s²", "N m", "N m", "N m", "m", "rad", "rad", "rad"];

/// What the report needs from one run (the trace itself is not kept).
#[derive(Debug, Clone)]
pub struct RunSummary {
    pub controller: ControllerChoice,
    pub metrics: Metrics,
    /// ρ̄ at the fault onset, at the end, and its largest value.
    pub rho_bar_at_onset: f64,
    pub rho_bar_max: f64,
    /// Sum of the increases of ρ̄ after the onset, and the part of it during steps with
    /// ‖δ‖ > ε_δ (outside the dead zone around the sliding manifold).
    pub rho_rise: f64,
    pub rho_rise_outside: f64,
    /// Fraction of the samples after the onset with ‖δ‖ > ε_δ, and the largest ‖δ‖ there.
    pub delta_outside: f64,
    pub delta_max: f64,
    /// Largest |true fault| per estimated channel after the onset.
    pub true_fault_max: [f64; 8],
}

impl RunSummary {
    /// The summary of a kept trace (what [`RunSummaryBuilder`] gives when fed its samples).
    pub fn new(
        controller: ControllerChoice,
        metrics: Metrics,
        trace: &Trace,
        fault_time: Option<f64>,
        epsilon_delta: f64,
    ) -> Self {
        let mut builder = RunSummaryBuilder::new(fault_time, epsilon_delta);
        for s in &trace.samples {
            builder.push(s);
        }
        builder.finish(controller, metrics)
    }
}

/// A [`RunSummary`] gathered while the run goes on, without its samples: everything it needs
/// is a running sum, count or maximum over the samples from the fault onset on.
#[derive(Debug, Clone)]
pub struct RunSummaryBuilder {
    onset: f64,
    epsilon_delta: f64,
    /// Samples from the onset on.
    after: usize,
    rho_bar_at_onset: Option<f64>,
    /// ρ̄ and ‖δ‖ of the previous sample after the onset.
    previous: Option<(f64, f64)>,
    rise: f64,
    outside: f64,
    n_outside: usize,
    true_fault_max: [f64; 8],
    rho_bar_max: f64,
    delta_max: f64,
}

impl RunSummaryBuilder {
    pub fn new(fault_time: Option<f64>, epsilon_delta: f64) -> Self {
        RunSummaryBuilder {
            onset: fault_time.unwrap_or(0.0),
            epsilon_delta,
            after: 0,
            rho_bar_at_onset: None,
            previous: None,
            rise: 0.0,
            outside: 0.0,
            n_outside: 0,
            true_fault_max: [0.0; 8],
            rho_bar_max: 0.0,
            delta_max: 0.0,
        }
    }

    /// The next sample, in order.
    pub fn push(&mut self, s: &sim::Sample) {
        let rho = s.controller.rho_bar;
        self.rho_bar_max = self.rho_bar_max.max(rho);
        // From the first sample at or after the onset, every later one.
        if self.after == 0 && s.t < self.onset - 1e-9 {
            return;
        }
        self.after += 1;
        let delta = s.controller.delta.norm();
        self.rho_bar_at_onset.get_or_insert(rho);
        if let Some((previous_rho, previous_delta)) = self.previous {
            let d = rho - previous_rho;
            if d > 0.0 {
                self.rise += d;
                if previous_delta > self.epsilon_delta {
                    self.outside += d;
                }
            }
        }
        self.previous = Some((rho, delta));
        self.n_outside += usize::from(delta > self.epsilon_delta);
        for (i, m) in self.true_fault_max.iter_mut().enumerate() {
            let f = if i < 4 {
                s.plant.fa_true[i]
            } else {
                s.plant.fs_true[2 + i - 4]
            };
            *m = m.max(f.abs());
        }
        self.delta_max = self.delta_max.max(delta);
    }

    pub fn finish(&self, controller: ControllerChoice, metrics: Metrics) -> RunSummary {
        RunSummary {
            controller,
            rho_bar_at_onset: self.rho_bar_at_onset.unwrap_or(0.0),
            rho_bar_max: self.rho_bar_max,
            rho_rise: self.rise,
            rho_rise_outside: self.outside,
            delta_outside: if self.after == 0 {
                0.0
            } else {
                self.n_outside as f64 / self.after as f64
            },
            delta_max: self.delta_max,
            true_fault_max: self.true_fault_max,
            metrics,
        }
    }
}

/// The runs of one scenario.
#[derive(Debug, Clone)]
pub struct ScenarioResult {
    pub scenario: Scenario,
    pub authority: f64,
    pub fault_time: Option<f64>,
    pub runs: Vec<RunSummary>,
}

impl ScenarioResult {
    pub fn run(&self, name: &str) -> Option<&RunSummary> {
        self.runs.iter().find(|r| r.controller.name() == name)
    }
}

/// Supported or not.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Supported,
    NotSupported,
    /// The runs the claim needs are missing (the scenario or a controller was not run).
    NotTested,
}

impl Verdict {
    fn plain(self) -> &'static str {
        match self {
            Verdict::Supported => "supported",
            Verdict::NotSupported => "not supported",
            Verdict::NotTested => "not tested",
        }
    }

    fn text(self) -> &'static str {
        match self {
            Verdict::Supported => "supported",
            Verdict::NotSupported => "**not supported**",
            Verdict::NotTested => "not tested",
        }
    }
}

/// One claim of the paper, checked.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Claim {
    pub id: &'static str,
    /// Where the paper says it.
    pub source: &'static str,
    pub claim: &'static str,
    pub verdict: Verdict,
    /// One sentence with the numbers that decide it.
    pub evidence: String,
}

/// A number with three significant digits (scientific below 1e-3).
pub fn sig(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if a < 1e-3 {
        return format!("{v:.2e}");
    }
    let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
    format!("{v:.decimals$}")
}

fn ratio(a: f64, b: f64) -> String {
    if b == 0.0 {
        "∞".into()
    } else {
        format!("{:.2}×", a / b)
    }
}

/// a at least MARGIN lower than b.
fn beats(a: f64, b: f64) -> bool {
    a.is_finite() && b.is_finite() && a <= (1.0 - MARGIN) * b || (a.is_finite() && !b.is_finite())
}

fn find(results: &[ScenarioResult], s: Scenario) -> Option<&ScenarioResult> {
    results.iter().find(|r| r.scenario == s)
}

fn not_tested(id: &'static str, source: &'static str, claim: &'static str, what: &str) -> Claim {
    Claim {
        id,
        source,
        claim,
        verdict: Verdict::NotTested,
        evidence: format!("Not run: {what}."),
    }
}

fn verdict(ok: bool) -> Verdict {
    if ok {
        Verdict::Supported
    } else {
        Verdict::NotSupported
    }
}

/// Every claim, checked against `results`.
pub fn claims(results: &[ScenarioResult], epsilon_delta: f64) -> Vec<Claim> {
    let mut out = Vec::new();

    // C1: precise tracking without faults (Fig. 3).
    let (id, source, claim) = (
        "C1",
        "§V-B.1, Fig. 3",
        "The proposed scheme tracks the reference precisely in the fault-free case, and FTC-I and FTC-II are comparable to it.",
    );
    match find(results, Scenario::FaultFree)
        .and_then(|r| Some((r.run("proposed")?, r.run("ftc1")?, r.run("ftc2")?)))
    {
        Some((p, f1, f2)) => {
            let m = &p.metrics;
            let f = &m.rms_filtered;
            let precise =
                m.stable && f.z <= PRECISE_Z && f.phi.max(f.theta).max(f.psi) <= PRECISE_ANGLE;
            out.push(Claim {
                id,
                source,
                claim,
                verdict: verdict(precise),
                evidence: format!(
                    "In fault_free the proposed scheme is {}, with RMS errors over the whole run against the command-filtered reference of z {} m, φ {}, θ {}, ψ {} rad (\"precise\": ≤ {PRECISE_Z} m and ≤ {PRECISE_ANGLE} rad); against the raw reference its z RMS is {} m, FTC-I's {} m and FTC-II's {} m.",
                    if m.stable { "stable" } else { "not stable" },
                    sig(f.z),
                    sig(f.phi),
                    sig(f.theta),
                    sig(f.psi),
                    sig(m.rms.z),
                    sig(f1.metrics.rms.z),
                    sig(f2.metrics.rms.z),
                ),
            });
        }
        None => out.push(not_tested(
            id,
            source,
            claim,
            "fault_free with proposed, ftc1, ftc2",
        )),
    }

    // C2: actuator fault, against FTC-I and FTC-II (Fig. 5).
    let (id, source, claim) = (
        "C2",
        "§V-B.2, Fig. 5",
        "Under the actuator fault the proposed scheme beats FTC-I and FTC-II, whose tracking deteriorates.",
    );
    match find(results, Scenario::Actuator)
        .and_then(|r| Some((r.run("proposed")?, r.run("ftc1")?, r.run("ftc2")?)))
    {
        Some((p, f1, f2)) => {
            let z = |r: &RunSummary| r.metrics.rms_filtered_after_fault.z;
            let ok = beats(z(p), z(f1)) && beats(z(p), z(f2));
            out.push(Claim {
                id,
                source,
                claim,
                verdict: verdict(ok),
                evidence: format!(
                    "In actuator (80 % loss on u_z) the RMS z error after 5.5 s against the filtered reference is {} m for the proposed scheme, {} m for FTC-I ({} the proposed's) and {} m for FTC-II ({}); against the raw reference {} / {} / {} m.",
                    sig(z(p)),
                    sig(z(f1)),
                    ratio(z(f1), z(p)),
                    sig(z(f2)),
                    ratio(z(f2), z(p)),
                    sig(p.metrics.rms_after_fault.z),
                    sig(f1.metrics.rms_after_fault.z),
                    sig(f2.metrics.rms_after_fault.z),
                ),
            });
        }
        None => out.push(not_tested(
            id,
            source,
            claim,
            "actuator with proposed, ftc1, ftc2",
        )),
    }

    // C3: both kinds of fault estimated (Fig. 8).
    let (id, source, claim) = (
        "C3",
        "§V-B.3, Fig. 8",
        "The adaptive observer estimates the actuator and the sensor faults simultaneously.",
    );
    match find(results, Scenario::ActuatorSensor).and_then(|r| r.run("proposed").map(|p| (r, p))) {
        Some((r, p)) => {
            let rms = p.metrics.fault_estimate_rms.to_array();
            let mut parts = Vec::new();
            let mut ok = true;
            for i in 0..8 {
                let max = p.true_fault_max[i];
                if max > 1e-6 {
                    let fraction = rms[i] / max;
                    ok &= fraction <= ESTIMATE_FRACTION;
                    parts.push(format!(
                        "{} {} {} against max |f| {} ({} %)",
                        FAULT_NAMES[i],
                        sig(rms[i]),
                        FAULT_UNITS[i],
                        sig(max),
                        sig(100.0 * fraction)
                    ));
                }
            }
            let augmented = r.run("proposed-augmented").map(|a| {
                let rms = a.metrics.fault_estimate_rms.to_array();
                let worst = (0..8)
                    .filter(|&i| a.true_fault_max[i] > 1e-6)
                    .map(|i| (rms[i] / a.true_fault_max[i], i))
                    .fold((0.0, 0), |best, x| if x.0 > best.0 { x } else { best });
                format!(
                    " Observer design A (proposed-augmented, the paper's augmented structure) does not: its worst channel, {}, has an RMS error of {:.0} % of the fault.",
                    FAULT_NAMES[worst.1],
                    100.0 * worst.0
                )
            });
            out.push(Claim {
                id,
                source,
                claim,
                verdict: verdict(ok && !parts.is_empty()),
                evidence: format!(
                    "In actuator_sensor the proposed scheme's (observer design B) RMS estimation errors after 5.5 s are {} (\"tracks\": ≤ {:.0} %).{}",
                    parts.join("; "),
                    100.0 * ESTIMATE_FRACTION,
                    augmented.unwrap_or_default()
                ),
            });
        }
        None => out.push(not_tested(
            id,
            source,
            claim,
            "actuator_sensor with proposed",
        )),
    }

    // C4: simultaneous faults, against FTC-II (Fig. 7).
    let (id, source, claim) = (
        "C4",
        "§V-B.3, Fig. 7",
        "Under simultaneous actuator and sensor faults the proposed scheme follows the reference and beats FTC-II, which does not follow it precisely.",
    );
    match find(results, Scenario::ActuatorSensor)
        .and_then(|r| Some((r.run("proposed")?, r.run("ftc2")?)))
    {
        Some((p, f2)) => {
            let (a, b) = (&p.metrics.rms_after_fault, &f2.metrics.rms_after_fault);
            let (fa, fb) = (
                &p.metrics.rms_filtered_after_fault,
                &f2.metrics.rms_filtered_after_fault,
            );
            let ok = beats(a.z, b.z) && beats(a.phi, b.phi);
            out.push(Claim {
                id,
                source,
                claim,
                verdict: verdict(ok),
                evidence: format!(
                    "In actuator_sensor the RMS errors after 5.5 s are z {} m and φ {} rad for the proposed scheme against {} m and {} rad for FTC-II ({} and {} of the proposed's; against the filtered reference z {} against {} m); \"beats\" needs ≥ {:.0} % lower on both.",
                    sig(a.z),
                    sig(a.phi),
                    sig(b.z),
                    sig(b.phi),
                    ratio(b.z, a.z),
                    ratio(b.phi, a.phi),
                    sig(fa.z),
                    sig(fb.z),
                    100.0 * MARGIN,
                ),
            });
        }
        None => out.push(not_tested(
            id,
            source,
            claim,
            "actuator_sensor with proposed, ftc2",
        )),
    }

    // C5: the adaptive gain (Fig. 9).
    let (id, source, claim) = (
        "C5",
        "§V-B.3, Fig. 9",
        "The adaptive law raises the gain when the sliding motion leaves the sliding manifold.",
    );
    let fault_runs: Vec<(&ScenarioResult, &RunSummary)> =
        [Scenario::Actuator, Scenario::ActuatorSensor]
            .into_iter()
            .filter_map(|s| find(results, s))
            .filter_map(|r| r.run("proposed").map(|p| (r, p)))
            .collect();
    if fault_runs.is_empty() {
        out.push(not_tested(
            id,
            source,
            claim,
            "actuator or actuator_sensor with proposed",
        ));
    } else {
        let mut parts = Vec::new();
        let mut ok = true;
        for (r, p) in &fault_runs {
            let rose = p.rho_rise > 0.0;
            let share = if p.rho_rise > 0.0 {
                p.rho_rise_outside / p.rho_rise
            } else {
                0.0
            };
            ok &= rose && share >= 0.99;
            parts.push(format!(
                "in {} ρ̄ goes from {} at the fault onset to {} (largest {}); after the onset ‖δ‖ reaches at most {} and is outside the dead zone ε_δ = {} for {} % of the time, and {} % of ρ̄'s rise happens there",
                r.scenario,
                sig(p.rho_bar_at_onset),
                sig(p.metrics.rho_bar_final),
                sig(p.rho_bar_max),
                sig(p.delta_max),
                sig(epsilon_delta),
                sig(100.0 * p.delta_outside),
                sig(100.0 * share)
            ));
        }
        out.push(Claim {
            id,
            source,
            claim,
            verdict: verdict(ok),
            evidence: format!(
                "For the proposed scheme, {} (\"supported\": ρ̄ rises after the fault and ≥ 99 % of the rise is outside the dead zone).",
                parts.join("; ")
            ),
        });
    }

    // C6: several times better than FTC-I and nominal (issue 5's acceptance criterion).
    let (id, source, claim) = (
        "C6",
        "§V-B.3 (and the project's acceptance criterion)",
        "After the simultaneous faults the proposed scheme's RMS errors in z and φ are several times lower than FTC-I's and the nominal controller's.",
    );
    match find(results, Scenario::ActuatorSensor)
        .and_then(|r| Some((r.run("proposed")?, r.run("ftc1")?, r.run("nominal")?)))
    {
        Some((p, f1, n)) => {
            let (a, b, c) = (
                &p.metrics.rms_after_fault,
                &f1.metrics.rms_after_fault,
                &n.metrics.rms_after_fault,
            );
            let ok = [b.z / a.z, b.phi / a.phi, c.z / a.z, c.phi / a.phi]
                .iter()
                .all(|r| *r >= SEVERAL);
            out.push(Claim {
                id,
                source,
                claim,
                verdict: verdict(ok),
                evidence: format!(
                    "In actuator_sensor the RMS errors after 5.5 s are z {} m, φ {} rad (proposed), z {} m, φ {} rad (FTC-I: {}, {}), z {} m, φ {} rad (nominal: {}, {}); \"several\" means ≥ {SEVERAL}×.",
                    sig(a.z),
                    sig(a.phi),
                    sig(b.z),
                    sig(b.phi),
                    ratio(b.z, a.z),
                    ratio(b.phi, a.phi),
                    sig(c.z),
                    sig(c.phi),
                    ratio(c.z, a.z),
                    ratio(c.phi, a.phi),
                ),
            });
        }
        None => out.push(not_tested(
            id,
            source,
            claim,
            "actuator_sensor with proposed, ftc1, nominal",
        )),
    }

    // C7: FTC-I cannot handle sensor faults.
    let (id, source, claim) = (
        "C7",
        "§V-B.3",
        "FTC-I cannot handle the sensor faults (the paper leaves it out of this scenario).",
    );
    match find(results, Scenario::ActuatorSensor).and_then(|r| r.run("ftc1")) {
        Some(f1) => {
            let bias =
                Scenario::ActuatorSensor.faults().sensor_bias[octorotor::dynamics::index::PHI];
            let phi = f1.metrics.rms_after_fault.phi;
            out.push(Claim {
                id,
                source,
                claim,
                verdict: verdict(!f1.metrics.stable || phi >= 0.5 * bias),
                evidence: format!(
                    "Run anyway, FTC-I's RMS φ error after 5.5 s in actuator_sensor is {} rad against the {} rad roll-sensor bias: it tracks the faulty measurement (\"supported\": unstable, or ≥ half the bias).",
                    sig(phi),
                    sig(bias)
                ),
            });
        }
        None => out.push(not_tested(id, source, claim, "actuator_sensor with ftc1")),
    }

    // C8: what the sliding term contributes.
    let (id, source, claim) = (
        "C8",
        "§V-B.3",
        "Coupling the sliding-mode law with the state feedback gives better resilience against faults than the feedback with fault compensation alone.",
    );
    let pairs: Vec<(&ScenarioResult, &RunSummary, &RunSummary)> =
        [Scenario::Actuator, Scenario::ActuatorSensor]
            .into_iter()
            .filter_map(|s| find(results, s))
            .filter_map(|r| Some((r, r.run("proposed")?, r.run("proposed-nosmc")?)))
            .collect();
    if pairs.is_empty() {
        out.push(not_tested(
            id,
            source,
            claim,
            "actuator / actuator_sensor with proposed and proposed-nosmc",
        ));
    } else {
        let mut ok = true;
        let mut parts = Vec::new();
        for (r, on, off) in &pairs {
            let (a, b) = (
                &on.metrics.rms_filtered_after_fault,
                &off.metrics.rms_filtered_after_fault,
            );
            ok &= beats(a.z, b.z) || beats(a.phi, b.phi);
            parts.push(format!(
                "in {} the filtered-reference RMS after 5.5 s is z {} m, φ {} rad with the sliding term and {} m, {} rad without it",
                r.scenario,
                sig(a.z),
                sig(a.phi),
                sig(b.z),
                sig(b.phi)
            ));
        }
        out.push(Claim {
            id,
            source,
            claim,
            verdict: verdict(ok),
            evidence: format!(
                "Switching the proposed scheme's sliding term off (smc_enabled = false, everything else equal): {} (\"supported\": ≥ {:.0} % lower in z or φ with it, in each fault scenario).",
                parts.join("; "),
                100.0 * MARGIN
            ),
        });
    }
    out
}

/// The ranking of a scenario's controllers: stable ones first, by the mean over z, φ, θ, ψ of
/// the RMS error after 5.5 s against the filtered reference, each divided by the best stable
/// controller's on that axis (1 = best on every axis).
pub fn ranking(result: &ScenarioResult) -> Vec<(ControllerChoice, bool, f64)> {
    let axes = |m: &Metrics| {
        let f = &m.rms_filtered_after_fault;
        [f.z, f.phi, f.theta, f.psi]
    };
    let stable: Vec<&RunSummary> = result.runs.iter().filter(|r| r.metrics.stable).collect();
    let best: [f64; 4] = std::array::from_fn(|i| {
        stable
            .iter()
            .map(|r| axes(&r.metrics)[i])
            .fold(f64::INFINITY, f64::min)
    });
    let mut ranked: Vec<(ControllerChoice, bool, f64)> = result
        .runs
        .iter()
        .map(|r| {
            let a = axes(&r.metrics);
            let score = (0..4)
                .map(|i| if best[i] > 0.0 { a[i] / best[i] } else { 1.0 })
                .sum::<f64>()
                / 4.0;
            (r.controller, r.metrics.stable, score)
        })
        .collect();
    ranked.sort_by(|a, b| b.1.cmp(&a.1).then(a.2.total_cmp(&b.2)));
    ranked
}

fn estimate_columns(result: &ScenarioResult) -> Vec<usize> {
    (0..8)
        .filter(|&i| result.runs.iter().any(|r| r.true_fault_max[i] > 1e-6))
        .collect()
}

/// What `report.md` says about how it was made.
pub struct ReportContext {
    pub plant_fmu: String,
    pub controller_fmu: String,
    pub gains: String,
    pub step: f64,
    pub duration: f64,
    pub epsilon_delta: f64,
    /// Figure stems per scenario.
    pub figures: Vec<(Scenario, Vec<String>)>,
}

/// `report.md`.
pub fn markdown(results: &[ScenarioResult], claims: &[Claim], ctx: &ReportContext) -> String {
    let mut md = String::new();
    let w = &mut md;
    let _ = writeln!(w, "# octoftc: the paper's study through the FMUs\n");
    let _ = writeln!(
        w,
        "Written by `octoftc paper` from {} runs: the plant FMU `{}` and the controller FMU `{}` \
         loaded through the FMI 2.0 C ABI, Gauss–Seidel in the SPEC §9 order, h = {} s, {} s per run, \
         t_k = k h; gains {}. Errors of x, y, z, ψ are against the raw reference, of φ, θ against \
         each controller's outer-loop commands; \"filtered\" errors are against the command-filtered \
         reference the inner loop tracks (the filter's lag alone puts ~0.028 m on the raw z RMS). \
         \"After the fault\" is t ≥ 5.5 s. Every number below is computed from these runs.\n",
        results.iter().map(|r| r.runs.len()).sum::<usize>(),
        ctx.plant_fmu,
        ctx.controller_fmu,
        ctx.step,
        ctx.duration,
        ctx.gains
    );

    let _ = writeln!(w, "## The paper's claims\n");
    let _ = writeln!(w, "| # | the paper (where) | verdict |\n|---|---|---|");
    for c in claims {
        let _ = writeln!(
            w,
            "| {} | {} ({}) | {} |",
            c.id,
            c.claim,
            c.source,
            c.verdict.text()
        );
    }
    let _ = writeln!(w);
    for c in claims {
        let _ = writeln!(w, "- **{} — {}.** {}", c.id, c.verdict.plain(), c.evidence);
    }
    let _ = writeln!(
        w,
        "\nThresholds, fixed before the runs: \"beats\" = at least {:.0} % lower; \"several times\" = ≥ {SEVERAL}×; an estimate \"tracks\" a fault when its RMS error is ≤ {:.0} % of the fault's largest magnitude.\n",
        100.0 * MARGIN,
        100.0 * ESTIMATE_FRACTION
    );

    let _ = writeln!(w, "## Ranking\n");
    let _ = writeln!(
        w,
        "Stable controllers first, then by the mean over z, φ, θ, ψ of the RMS error after 5.5 s against the filtered reference, each relative to the best stable controller on that axis (1.00 = best on every axis).\n"
    );
    for r in results {
        let ranked: Vec<String> = ranking(r)
            .iter()
            .map(|(c, stable, score)| {
                format!("{c} {score:.2}{}", if *stable { "" } else { " (unstable)" })
            })
            .collect();
        let _ = writeln!(w, "- **{}**: {}", r.scenario, ranked.join(" < "));
    }
    let _ = writeln!(w);

    for r in results {
        let _ = writeln!(w, "## {}\n", r.scenario);
        let _ = writeln!(
            w,
            "{}. Available control authority index {:.3} (SPEC §8; healthy 0.363, 0 = uncontrollable).\n",
            r.scenario.description(),
            r.authority
        );
        let faults = estimate_columns(r);
        let _ = write!(
            w,
            "| controller | stable | x | y | z | φ | θ | ψ | z filt. | φ filt. |"
        );
        for &i in &faults {
            let _ = write!(w, " f̂ err {} |", FAULT_NAMES[i]);
        }
        let _ = writeln!(w, " effort | chattering | sat. (s) | ρ̄ end | envelope |");
        let _ = write!(w, "|---|---|---|---|---|---|---|---|---|---|");
        for _ in &faults {
            let _ = write!(w, "---|");
        }
        let _ = writeln!(w, "---|---|---|---|---|");
        for run in &r.runs {
            let m = &run.metrics;
            let a = &m.rms_after_fault;
            let f = &m.rms_filtered_after_fault;
            let _ = write!(
                w,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                run.controller,
                if m.stable { "yes" } else { "**no**" },
                sig(a.x),
                sig(a.y),
                sig(a.z),
                sig(a.phi),
                sig(a.theta),
                sig(a.psi),
                sig(f.z),
                sig(f.phi)
            );
            let fe = m.fault_estimate_rms.to_array();
            for &i in &faults {
                let has = !matches!(
                    run.controller.kind,
                    ControllerKind::Ftc1 | ControllerKind::Nominal
                );
                let _ = write!(w, " {} |", if has { sig(fe[i]) } else { "–".into() });
            }
            let _ = writeln!(
                w,
                " {} | {} | {} | {} | {} |",
                sig(m.effort),
                sig(m.chattering),
                sig(m.saturation_time),
                sig(m.rho_bar_final),
                if m.envelope_ok { "ok" } else { "left" }
            );
        }
        let estimates = if faults.is_empty() {
            String::new()
        } else {
            format!(
                " f̂ err: RMS of f̂ − f after 5.5 s ({}), on the channels with a fault;",
                faults
                    .iter()
                    .map(|&i| format!("{} in {}", FAULT_NAMES[i], FAULT_UNITS[i]))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        let _ = writeln!(
            w,
            "\nRMS errors after 5.5 s (m for x, y, z; rad for angles);{estimates} effort ∫‖u_p‖² dt; \
             chattering: total variation of u_p per second; sat.: time with a rotor command at 0 or \
             Ω_max; envelope: whether the flight stayed inside the gains' Lipschitz envelope.\n"
        );
        if let Some((_, stems)) = ctx.figures.iter().find(|(s, _)| *s == r.scenario) {
            for stem in stems {
                let _ = writeln!(w, "![{stem}]({stem}.png)\n");
            }
        }
    }
    let _ = writeln!(
        w,
        "## Units and definitions\n\nSPEC §8 metrics, computed by `sim::metrics` (the code that scores the native loop). \
         The sliding term's dead zone is ε_δ = {}. `proposed-nosmc` is the proposed controller with `smc_enabled = false`.",
        sig(ctx.epsilon_delta)
    );
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_significant_digits() {
        assert_eq!(sig(0.02801), "0.0280");
        assert_eq!(sig(0.2307), "0.231");
        assert_eq!(sig(12.345), "12.3");
        assert_eq!(sig(448.4), "448");
        assert_eq!(sig(0.00045), "4.50e-4");
        assert_eq!(sig(0.0), "0");
    }

    fn metrics() -> Metrics {
        let trace = sim::simulate(&sim::SimConfig {
            duration: 0.01,
            ..sim::SimConfig::new(
                Scenario::FaultFree,
                ControllerKind::Nominal,
                ftc::Gains::bundled(),
            )
        })
        .unwrap();
        sim::compute_metrics(
            &trace,
            &octorotor::PlantParams::default(),
            &ftc::Gains::bundled().envelope,
            None,
        )
    }

    fn run(name: &str, edit: impl FnOnce(&mut RunSummary)) -> RunSummary {
        let mut r = RunSummary {
            controller: ControllerChoice::from_name(name).unwrap(),
            metrics: metrics(),
            rho_bar_at_onset: 0.0,
            rho_bar_max: 0.0,
            rho_rise: 0.0,
            rho_rise_outside: 0.0,
            delta_outside: 0.0,
            delta_max: 0.0,
            true_fault_max: [0.0; 8],
        };
        r.metrics.rms_filtered_after_fault = sim::metrics::InnerAxes {
            z: 1e-3,
            phi: 1e-4,
            theta: 1e-4,
            psi: 1e-4,
        };
        edit(&mut r);
        r
    }

    fn scenario(s: Scenario, runs: Vec<RunSummary>) -> ScenarioResult {
        ScenarioResult {
            scenario: s,
            authority: 0.363,
            fault_time: Some(5.0),
            runs,
        }
    }

    fn verdict_of(results: &[ScenarioResult], id: &str) -> Verdict {
        claims(results, 0.1)
            .into_iter()
            .find(|c| c.id == id)
            .unwrap()
            .verdict
    }

    #[test]
    fn beating_ftc2_under_simultaneous_faults_needs_both_axes_lower_by_the_margin() {
        let with = |pz: f64, pphi: f64| {
            vec![scenario(
                Scenario::ActuatorSensor,
                vec![
                    run("proposed", |r| {
                        r.metrics.rms_after_fault.z = pz;
                        r.metrics.rms_after_fault.phi = pphi;
                    }),
                    run("ftc2", |r| {
                        r.metrics.rms_after_fault.z = 0.03;
                        r.metrics.rms_after_fault.phi = 0.004;
                    }),
                ],
            )]
        };
        assert_eq!(verdict_of(&with(0.02, 0.003), "C4"), Verdict::Supported);
        assert_eq!(
            verdict_of(&with(0.0295, 0.003), "C4"),
            Verdict::NotSupported
        );
        assert_eq!(verdict_of(&with(0.02, 0.0041), "C4"), Verdict::NotSupported);
        assert_eq!(verdict_of(&[], "C4"), Verdict::NotTested);
    }

    #[test]
    fn estimates_track_when_every_faulty_channel_is_within_ten_percent() {
        let with = |error: f64| {
            vec![scenario(
                Scenario::ActuatorSensor,
                vec![run("proposed", |r| {
                    r.true_fault_max[1] = 0.1; // f_a on τφ
                    r.true_fault_max[5] = 0.25; // f_s on φ
                    r.metrics.fault_estimate_rms.fa_tau_phi = error;
                    r.metrics.fault_estimate_rms.fs_phi = 0.001;
                    r.metrics.fault_estimate_rms.fa_uz = 5.0; // no fault there: not judged
                })],
            )]
        };
        assert_eq!(verdict_of(&with(0.009), "C3"), Verdict::Supported);
        assert_eq!(verdict_of(&with(0.011), "C3"), Verdict::NotSupported);
    }

    #[test]
    fn the_adaptive_gain_claim_needs_a_rise_outside_the_dead_zone() {
        let with = |rise: f64, outside: f64| {
            vec![scenario(
                Scenario::Actuator,
                vec![run("proposed", |r| {
                    r.rho_rise = rise;
                    r.rho_rise_outside = outside;
                })],
            )]
        };
        assert_eq!(verdict_of(&with(2.0, 2.0), "C5"), Verdict::Supported);
        assert_eq!(verdict_of(&with(0.0, 0.0), "C5"), Verdict::NotSupported);
        assert_eq!(verdict_of(&with(2.0, 1.0), "C5"), Verdict::NotSupported);
    }

    #[test]
    fn several_times_lower_means_three_times_on_z_and_phi_against_both() {
        let with = |ftc1_phi: f64| {
            vec![scenario(
                Scenario::ActuatorSensor,
                vec![
                    run("proposed", |r| {
                        r.metrics.rms_after_fault.z = 0.03;
                        r.metrics.rms_after_fault.phi = 0.004;
                    }),
                    run("ftc1", |r| {
                        r.metrics.rms_after_fault.z = 0.3;
                        r.metrics.rms_after_fault.phi = ftc1_phi;
                    }),
                    run("nominal", |r| {
                        r.metrics.rms_after_fault.z = 0.2;
                        r.metrics.rms_after_fault.phi = 0.25;
                    }),
                ],
            )]
        };
        assert_eq!(verdict_of(&with(0.25), "C6"), Verdict::Supported);
        assert_eq!(verdict_of(&with(0.011), "C6"), Verdict::NotSupported);
    }

    #[test]
    fn the_ranking_puts_unstable_controllers_last_and_the_best_first() {
        let r = scenario(
            Scenario::Actuator,
            vec![
                run("nominal", |r| r.metrics.rms_filtered_after_fault.z *= 10.0),
                run("ftc1", |r| r.metrics.stable = false),
                run("ftc2", |_| {}),
            ],
        );
        let order: Vec<&str> = ranking(&r).iter().map(|(c, _, _)| c.name()).collect();
        assert_eq!(order, ["ftc2", "nominal", "ftc1"]);
    }

    #[test]
    fn beating_needs_the_margin() {
        assert!(beats(0.9, 1.0));
        assert!(!beats(0.97, 1.0));
        assert!(!beats(1.1, 1.0));
        assert!(beats(1.0, f64::INFINITY));
        assert!(!beats(f64::NAN, 1.0));
    }
}
