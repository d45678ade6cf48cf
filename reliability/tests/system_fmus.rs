//! The generated FMUs of a system file under the reliability harness (docs/reliability.md,
//! "The generated FMUs of a system file"): the generic binaries build their interface at
//! instantiation from the resources the master passes, so a missing or wrong resource location,
//! the gains of another system or another system's resources must be a NULL instance with one
//! logged reason, never a crash; and seeded programs through both ABIs reach what the
//! call-sequence fuzzer is for without a violation.

use octorotor::splitmix::SplitMix64;
use reliability::binaries::{self, Fmus, Which};
use reliability::fmu::Loaded;
use reliability::fuzz::oracle::{F, M};
use reliability::fuzz::{self, Options, Stats, Std};
use reliability::slave::Slave;

fn loaded(which: Which) -> Loaded {
    Loaded::load_system(which, binaries::system_files()).unwrap_or_else(|e| panic!("{e}"))
}

fn uri(p: &std::path::Path) -> String {
    format!("file://{}/", p.display())
}

#[test]
fn the_generated_pair_instantiates_only_with_its_own_resources() {
    let files = binaries::system_files();
    for std in Std::BOTH {
        let instantiate = match std {
            Std::Fmi2 => "fmi2Instantiate: ",
            Std::Fmi3 => "fmi3InstantiateCoSimulation: ",
        };
        for which in Which::BOTH {
            let fmu = loaded(which);
            let ok = Slave::new_in(&fmu, "right", Some(&uri(&files.resources)), std);
            assert!(ok.is_ok(), "{std:?} {which:?}: {:?}", ok.err());
            let mut cases = vec![
                (None, "no resource location was given"),
                (
                    Some("file:///nonexistent/resources/".to_string()),
                    "cannot read /nonexistent/resources/system.toml",
                ),
                (Some(uri(&files.other_system)), "does not match"),
            ];
            if std == Std::Fmi2 {
                cases.push((
                    Some("http://example.invalid/resources/".into()),
                    "no resource location was given (or it is not a local file)",
                ));
            }
            if which == Which::Ftc {
                cases.push((
                    Some(uri(&files.other_gains)),
                    "gains file was made for system `robot_arm`",
                ));
            } else {
                // The plant reads no gains file.
                assert!(Slave::new_in(&fmu, "gains", Some(&uri(&files.other_gains)), std).is_ok());
            }
            for (location, reason) in cases {
                let e = Slave::new_in(&fmu, "wrong", location.as_deref(), std)
                    .err()
                    .unwrap_or_else(|| panic!("{std:?} {which:?} accepted {location:?}"));
                assert!(
                    e.contains(instantiate)
                        && e.contains(reason)
                        && e.matches(instantiate).count() == 1,
                    "{std:?} {which:?} {location:?}: {e}"
                );
            }
        }
    }
}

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
fn seeded_programs_drive_the_generated_pair_deep_through_both_abis_without_a_violation() {
    for std in Std::BOTH {
        let options = Options {
            std,
            fmus: Fmus::System,
            ..Options::default()
        };
        let mut total = Stats::default();
        for p in programs(21, 2000) {
            total.merge(&fuzz::run_bytes(&p, &options));
        }
        let seen = |w: u8, f: F, m: M, status: i32| {
            total
                .coverage
                .iter()
                .any(|(x, g, n, r)| *x == w && *g == f && *n == m && *r == status)
        };
        for w in [0, 1] {
            for (f, m, r) in [
                (F::Instantiate, M::Instantiated, 0),
                (F::Instantiate, M::Instantiated, 3),
                (F::SetReal, M::StepComplete, 0),
                (F::GetReal, M::StepComplete, 0),
                (F::DoStep, M::StepComplete, 0),
                (F::GetFMUstate, M::Instantiated, 0),
                (F::SetFMUstate, M::Instantiated, 0),
                (F::DeSerializeFMUstate, M::StepComplete, 3),
            ] {
                assert!(
                    seen(w, f, m, r),
                    "{std:?}: never saw FMU {w} {f:?} in {m:?} return {r}"
                );
            }
        }
        assert!(
            total.statuses[0] > 1000 && total.statuses[3] > 1000,
            "{std:?}: {:?}",
            total.statuses
        );
    }
}
