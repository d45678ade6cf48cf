//! The streamed metrics (`sim::metrics::Accumulator`, what `octoftc` computes while a run goes
//! on) against the kept buffered computation (`sim::compute_metrics` over the whole trace): bit
//! for bit, on every paper scenario × controller of the native loop, and on traces altered to
//! stress the settle-time bookkeeping.

use ftc::{ControllerKind, Gains};
use sim::metrics::{Metrics, compute_streamed};
use sim::{Scenario, SimConfig, Trace, compute_metrics, simulate};

/// Every figure as text: `{:?}` tells -0.0 from 0.0 and prints NaN, so equal text is equal bits
/// for every value these metrics take.
fn bits(m: &Metrics) -> String {
    format!("{m:?}")
}

fn both(trace: &Trace, config: &SimConfig) -> (Metrics, Metrics) {
    let fault_time = config.scenario.fault_time();
    let envelope = &config.gains.envelope;
    (
        compute_metrics(trace, &config.params, envelope, fault_time),
        compute_streamed(trace, &config.params, envelope, fault_time),
    )
}

/// The six controllers of the study: the five kinds and the proposed law without its sliding term.
fn study_configs(scenario: Scenario) -> Vec<(String, SimConfig)> {
    let mut configs: Vec<(String, SimConfig)> = ControllerKind::ALL
        .iter()
        .map(|&k| (k.to_string(), SimConfig::new(scenario, k, Gains::bundled())))
        .collect();
    let mut nosmc = SimConfig::new(scenario, ControllerKind::Proposed, Gains::bundled());
    nosmc.tunables.smc_enabled = false;
    configs.push(("proposed-nosmc".into(), nosmc));
    configs
}

#[test]
fn streamed_metrics_equal_the_buffered_ones_bit_for_bit_on_every_paper_run() {
    let mut settled = 0;
    for scenario in Scenario::PAPER {
        for (name, config) in study_configs(scenario) {
            let trace = simulate(&config).unwrap();
            let (buffered, streamed) = both(&trace, &config);
            assert_eq!(bits(&streamed), bits(&buffered), "{scenario} × {name}");
            settled += buffered
                .fault_estimate_settle_time
                .to_array()
                .iter()
                .filter(|t| t.is_some())
                .count();
        }
    }
    // The settle times are not all None (which both sides would agree on trivially).
    assert!(settled > 10, "only {settled} settle times");
}

/// A small deterministic generator (SplitMix64) for the altered traces.
struct Mix(u64);
impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Estimates that decay, jump, turn NaN, and faults that grow late, end early or stay zero:
/// the cases where the last violation of the final tolerance is hard to know early.
#[test]
fn streamed_settle_times_match_on_adversarial_estimates_and_faults() {
    let config = SimConfig {
        duration: 2.0,
        ..SimConfig::new(Scenario::Actuator, ControllerKind::Ftc2, Gains::bundled())
    };
    let base = simulate(&config).unwrap();
    let mut rng = Mix(7);
    let mut nan_cases = 0usize;
    for case in 0..200 {
        let mut trace = base.clone();
        let n = trace.samples.len();
        if case % 3 == 0 {
            trace.samples.truncate(1 + (rng.next() as usize % n));
        }
        let n = trace.samples.len();
        let onset = rng.next() as usize % n;
        let amplitude = 10f64.powf(4.0 * rng.unit() - 2.0);
        let decay = 1.0 + 0.05 * rng.unit();
        for (k, s) in trace.samples.iter_mut().enumerate() {
            for i in 0..4 {
                let mode = (case + i) % 5;
                let fault = match mode {
                    0 => 0.0,
                    1 if k >= onset => amplitude * (1.0 + k as f64 / n as f64),
                    2 if k >= onset => amplitude * (k as f64 * 0.01).sin(),
                    3 => amplitude * rng.unit(),
                    _ => 0.0,
                };
                let error = match (case / 5 + i) % 4 {
                    0 => amplitude * 3.0 * decay.powi(-(k as i32)),
                    1 => amplitude * rng.unit() * 0.3,
                    2 if rng.unit() < 0.01 => {
                        nan_cases += 1;
                        f64::NAN
                    }
                    2 => amplitude * 0.2 * (1.0 - k as f64 / n as f64),
                    _ => amplitude * 0.05,
                };
                s.plant.fa_true[i] = fault;
                s.controller.fa_hat[i] = fault + error;
                s.plant.fs_true[2 + i] = fault * 0.5;
                s.controller.fs_hat[i] = fault * 0.5 - error;
            }
        }
        let (buffered, streamed) = both(&trace, &config);
        assert_eq!(bits(&streamed), bits(&buffered), "case {case}");
    }
    assert!(nan_cases > 0, "no case had a NaN estimate");
}

/// What the accumulator holds in memory does not grow with the run: the settle-time staircase,
/// its only state that is not of a fixed size, spills past 4 096 entries per channel.
#[test]
fn the_accumulator_keeps_a_bounded_staircase_in_memory_on_a_paper_run() {
    let config = SimConfig::new(
        Scenario::ActuatorSensor,
        ControllerKind::Proposed,
        Gains::bundled(),
    );
    let trace = simulate(&config).unwrap();
    let mut acc = sim::metrics::Accumulator::new(trace.step, &config.params);
    let (mut largest, mut in_memory) = (0, 0);
    for s in &trace.samples {
        acc.push(s);
        let (all, memory) = acc.retained();
        largest = largest.max(all);
        in_memory = in_memory.max(memory);
    }
    assert_eq!(acc.samples(), trace.samples.len());
    // Measured: 23 564 entries at the end (the channels without a fault, whose estimate errors
    // keep decreasing), so the spill is exercised here; at most 4 096 per channel in memory.
    let (all, memory) = acc.retained();
    assert!(
        largest > 20_000,
        "the staircase reached only {largest} entries"
    );
    assert!(
        all > memory,
        "nothing was spilled ({all} entries, {memory} in memory)"
    );
    assert!(in_memory <= 8 * 4096, "{in_memory} entries in memory");
    assert!(acc.error().is_none());
}

/// One ±∞ or NaN anywhere the stability verdict looks (state, outputs, virtual input, rotor
/// commands) makes both computations call the run unstable, and leaves every other figure equal.
#[test]
fn a_non_finite_value_anywhere_gives_the_same_unstable_verdict() {
    let config = SimConfig::new(
        Scenario::ActuatorSensor,
        ControllerKind::Proposed,
        Gains::bundled(),
    );
    let trace = simulate(&config).unwrap();
    let (clean, _) = both(&trace, &config);
    assert!(clean.stable);
    let k = trace.samples.len() / 2;
    for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
        for field in 0..4 {
            let mut altered = trace.clone();
            let s = &mut altered.samples[k];
            match field {
                0 => s.plant.x_true[7] = bad,
                1 => s.plant.y[11] = bad,
                2 => s.controller.u[3] = bad,
                _ => s.controller.omega_cmd[5] = bad,
            }
            let (buffered, streamed) = both(&altered, &config);
            assert!(!buffered.stable, "{bad} in field {field}");
            assert_eq!(bits(&streamed), bits(&buffered), "{bad} in field {field}");
        }
    }
}
