//! Closed-loop step cost: the two FMUs through the FMI C ABI (`octoftc`'s master) against the
//! native loop (`ftc::Controller` and `octorotor::Plant` linked directly, the loop of
//! `sim::simulate`), on `actuator_sensor` with the proposed controller.
//!
//! - `step/*`: 1 000 communication steps (1 s of flight from t = 4.5 s, across the fault
//!   onset), setup (instantiation, initialization, the first 4.5 s) excluded;
//! - `run/*`: a whole 25 s run, setup included (what one sweep run costs).
//!
//! `cargo bench -p octoftc --bench closed_loop` (needs the packaged FMUs: `cargo xtask fmus`,
//! or OCTOROTOR_PLANT_FMU / OCTOROTOR_FTC_FMU). The ratio of medians is in docs/performance.md.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use ftc::reference::paper_reference;
use ftc::{Controller, ControllerConfig, ControllerInputs, ControllerKind, Gains, Tunables};
use octoftc::{ClosedLoopFmus, ControllerChoice, RunSpec};
use octorotor::dynamics::State;
use octorotor::{Plant, PlantParams};
use sim::{Sample, Scenario, SimConfig};

const WARM_STEPS: usize = 4_500;
const STEPS: usize = 1_000;
const H: f64 = 1e-3;

/// The native loop of `sim::simulate`, stepped from `k`; records samples as it does.
struct Native {
    plant: Plant,
    controller: Controller,
    k: usize,
}

impl Native {
    fn new() -> Self {
        let params = PlantParams::default();
        Native {
            plant: Plant::new(
                params,
                Scenario::ActuatorSensor.faults(),
                State::zeros(),
                0.0,
            )
            .unwrap(),
            controller: Controller::new(ControllerConfig {
                kind: ControllerKind::Proposed,
                params,
                gains: Gains::bundled(),
                tunables: Tunables::default(),
                allow_gains_mismatch: false,
            })
            .unwrap(),
            k: 0,
        }
    }

    fn step(&mut self, samples: &mut Vec<Sample>) {
        let t = self.k as f64 * H;
        self.k += 1;
        let measured = self.plant.outputs();
        let reference = paper_reference(t);
        let commands = *self
            .controller
            .step(
                t,
                H,
                &ControllerInputs {
                    y: measured.y,
                    reference,
                },
            )
            .unwrap();
        samples.push(Sample {
            t,
            reference,
            plant: measured,
            controller: commands,
        });
        self.plant.set_rotor_commands(&commands.omega_cmd);
        self.plant.step(t, H).unwrap();
    }
}

fn bench(c: &mut Criterion) {
    let paths = fmu_tests::packaged_fmus();
    let fmus = ClosedLoopFmus::open(&paths.plant, &paths.ftc).unwrap();
    let spec = RunSpec::new(
        Scenario::ActuatorSensor,
        ControllerChoice::new(ControllerKind::Proposed),
    );

    let mut group = c.benchmark_group("step");
    group
        .sample_size(30)
        .measurement_time(Duration::from_secs(8));
    group.bench_function("native_1000_steps", |b| {
        b.iter_batched(
            || {
                let mut native = Native::new();
                let mut warm = Vec::with_capacity(WARM_STEPS);
                for _ in 0..WARM_STEPS {
                    native.step(&mut warm);
                }
                (native, Vec::with_capacity(STEPS))
            },
            |(mut native, mut samples)| {
                for _ in 0..STEPS {
                    native.step(&mut samples);
                }
                black_box(samples)
            },
            BatchSize::PerIteration,
        )
    });
    group.bench_function("fmi_abi_1000_steps", |b| {
        b.iter_batched(
            || {
                let mut session = fmus.session(&spec).unwrap();
                let mut warm = Vec::with_capacity(WARM_STEPS);
                for _ in 0..WARM_STEPS {
                    assert!(session.step(&mut warm).unwrap().is_none());
                }
                (session, Vec::with_capacity(STEPS))
            },
            |(mut session, mut samples)| {
                for _ in 0..STEPS {
                    assert!(session.step(&mut samples).unwrap().is_none());
                }
                black_box(samples)
            },
            BatchSize::PerIteration,
        )
    });
    group.finish();

    let mut group = c.benchmark_group("run");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    let config = SimConfig::new(
        Scenario::ActuatorSensor,
        ControllerKind::Proposed,
        Gains::bundled(),
    );
    group.bench_function("native_25s", |b| {
        b.iter(|| black_box(sim::simulate(&config).unwrap()))
    });
    group.bench_function("fmi_abi_25s", |b| {
        b.iter(|| black_box(fmus.run(&spec).unwrap()))
    });
    group.finish();
}

// No criterion plots: plotters is built with `ab_glyph` for octoftc's figures (features unify),
// and criterion's plotting would need a registered font.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
