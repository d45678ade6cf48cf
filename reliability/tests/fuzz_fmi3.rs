//! The FMI 3.0 fuzzer reaches what it is for (docs/reliability.md, "FMI 3.0"): seeded FMI 3.0
//! programs exercise the array getters and setters with right and wrong `nValues` in Step
//! Mode, the FMU-state functions and the functions FMI 3.0 adds, with both outcomes the oracle
//! predicts (fmi3OK where it says valid, fmi3Error where it says invalid: any disagreement
//! would be a violation, which `run_bytes` panics on).

use octorotor::splitmix::SplitMix64;
use reliability::fuzz::oracle::{F, M};
use reliability::fuzz::{self, Options, Stats};

/// Programs drawn as fuzz-campaign draws them.
fn programs(seed: u64, n: usize) -> Vec<Vec<u8>> {
    let mut rng = SplitMix64(seed);
    let mut next = || rng.next_u64();
    (0..n)
        .map(|_| {
            let len = (next() % 2049) as usize;
            (0..len).map(|_| next() as u8).collect()
        })
        .collect()
}

#[test]
fn seeded_fmi3_programs_reach_arrays_states_and_the_fmi3_functions_without_a_violation() {
    let mut total = Stats::default();
    for p in programs(11, 1500) {
        total.merge(&fuzz::run_bytes(&p, &Options::fmi3()));
    }
    let seen = |f: F, m: M, status: i32| {
        total
            .coverage
            .iter()
            .any(|(_, g, n, r)| *g == f && *n == m && *r == status)
    };
    for (f, m, r) in [
        (F::SetReal, M::StepComplete, 0),
        (F::SetReal, M::StepComplete, 3),
        (F::GetReal, M::StepComplete, 0),
        (F::GetBoolean, M::Init, 0),
        (F::DoStep, M::StepComplete, 0),
        (F::EnterInitializationMode, M::Instantiated, 0),
        (F::GetFMUstate, M::StepComplete, 0),
        (F::DeSerializeFMUstate, M::StepComplete, 3),
        (F::EnterStepMode, M::StepComplete, 3),
    ] {
        assert!(seen(f, m, r), "never saw {f:?} in {m:?} return {r}");
    }
    let reason = |needle: &str| total.reasons.keys().any(|k| k.contains(needle));
    assert!(
        reason("fmi3GetFloat64: nValues"),
        "{:?}",
        total.reasons.keys()
    );
    assert!(reason("fmi3SetFloat64: nValues"));
    assert!(reason("fmi3EnterEventMode: not supported"));
    assert!(
        total.statuses[0] > 1000 && total.statuses[3] > 1000,
        "{:?}",
        total.statuses
    );
}
