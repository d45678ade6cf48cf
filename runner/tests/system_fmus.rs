//! The generated FMUs of the example systems (`octoftc fmus`, `octoftc run --system`), through
//! the FMI C ABI of both standards: the closed loop equals `lipsys::closed_loop::run` (the
//! native loop of the same system and gains) bit for bit, the estimates converge, and bad
//! input — gains of another system, a setpoint that is not an equilibrium, an unknown `--set`
//! name — is refused with a message that names it.

use std::io::{Read as _, Write as _};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use fmi_import::Value;
use lipsys::System;
use lipsys::closed_loop;
use lipsys::controller::{Controller, ControllerConfig, Variant};
use lipsys::equilibrium::equilibrium;
use lipsys::gains::SystemGains;
use lipsys::plant::{FaultSignal, Plant, PlantConfig};
use lipsys_fmu::package::{PLATFORMS, PlatformBinaries, write_fmus};
use octoftc::fmus::FmiVersion;
use octoftc::system_run::{Side, SystemFmus, SystemRun, fly};
use octoftc::system_sweep::{self, SystemSweep};

const H: f64 = 1e-3;
const DURATION: f64 = 8.0;
const ONSET: f64 = 2.0;

struct Case {
    name: &'static str,
    fixed: &'static [(&'static str, f64)],
    actuator: Vec<FaultSignal>,
    sensor: Vec<FaultSignal>,
}

fn cases() -> Vec<Case> {
    let step = |a| FaultSignal::step(a, ONSET);
    let sine = |a, hz| FaultSignal::sine(a, ONSET, hz);
    vec![
        Case {
            name: "flexible_joint",
            fixed: &[("theta_l", 0.5), ("omega_m", 0.0), ("omega_l", 0.0)],
            actuator: vec![step(0.5)],
            sensor: vec![sine(0.1, 0.5)],
        },
        Case {
            name: "octorotor_inner",
            fixed: &[
                ("z", 1.0),
                ("phi", 0.0),
                ("theta", 0.0),
                ("psi", 0.0),
                ("w", 0.0),
                ("p", 0.0),
                ("q", 0.0),
                ("r", 0.0),
            ],
            actuator: vec![step(-2.0), step(0.02), step(-0.02), step(0.01)],
            sensor: vec![sine(0.5, 0.5), step(0.05), step(-0.05), sine(0.1, 0.2)],
        },
        Case {
            name: "vtol",
            fixed: &[("theta", 0.05), ("q", 0.0)],
            actuator: vec![step(0.5), step(-0.3)],
            sensor: vec![sine(0.05, 0.5)],
        },
        Case {
            name: "robot_arm",
            fixed: &[("theta", 0.5), ("omega", 0.0)],
            actuator: vec![step(1.0)],
            sensor: vec![step(0.1)],
        },
    ]
}

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

fn system_file(name: &str) -> PathBuf {
    root().join(format!("examples/systems/{name}.toml"))
}

fn gains_file(name: &str) -> PathBuf {
    root().join(format!("examples/systems/gains/{name}.toml"))
}

/// This host's generic binaries, built in the test's profile, in a `--binaries` folder.
fn binaries() -> &'static (tempfile::TempDir, Vec<PlatformBinaries>) {
    static DIR: OnceLock<(tempfile::TempDir, Vec<PlatformBinaries>)> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let host = &PLATFORMS[0];
        let folder = dir.path().join(host.fmi2_folder);
        std::fs::create_dir_all(&folder).unwrap();
        for model in ["plant", "ftc"] {
            let built = fmu_tests::cdylib(
                &format!("lipsys-{model}-fmu"),
                &format!("liblipsys_{model}.so"),
            );
            std::fs::copy(built, folder.join(format!("lipsys_{model}.so"))).unwrap();
        }
        let found = octoftc::system_fmus::binaries_in(dir.path());
        assert_eq!(found.len(), 1, "the host's two binaries");
        (dir, found)
    })
}

fn generate(name: &str, fmi: FmiVersion) -> SystemFmus {
    SystemFmus::generate(
        &system_file(name),
        &gains_file(name),
        Some(binaries().0.path()),
        fmi,
    )
    .unwrap_or_else(|e| panic!("{name}: {e:#}"))
}

/// The setpoint of a case: the equilibrium with its fixed states.
fn setpoint(sys: &System, case: &Case) -> Vec<f64> {
    let fixed: Vec<(usize, f64)> = case
        .fixed
        .iter()
        .map(|(n, v)| (sys.variable(n).unwrap(), *v))
        .collect();
    equilibrium(sys, &fixed, &vec![0.0; sys.n()]).unwrap().0
}

/// What the native loop and the FMUs are compared on, per step.
type Row = Vec<f64>;

fn native(sys: &System, case: &Case, x_r: &[f64], variant: Variant) -> Vec<Row> {
    let gains = SystemGains::from_file(&gains_file(case.name)).unwrap();
    let mut config = PlantConfig::fault_free(sys, vec![0.0; sys.n()]);
    config.actuator_faults.clone_from(&case.actuator);
    config.sensor_faults.clone_from(&case.sensor);
    let mut plant = Plant::new(sys, config).unwrap();
    let mut controller = Controller::new(
        sys,
        &gains,
        ControllerConfig::new(sys, variant, x_r.to_vec()),
    )
    .unwrap();
    let mut rows = Vec::new();
    let steps = (DURATION / H).round() as usize;
    closed_loop::run(&mut controller, &mut plant, H, steps, |p, c, t| {
        let o = c.outputs();
        let mut row = vec![t];
        for block in [p.state(), &o.u, &o.x_hat, &o.fa_hat, &o.fs_hat] {
            row.extend_from_slice(block);
        }
        rows.push(row);
    })
    .unwrap();
    rows
}

fn spec(sys: &System, case: &Case, x_r: &[f64], variant: Variant) -> SystemRun {
    let mut run = SystemRun::new(DURATION, H).unwrap();
    run.set(
        Side::Ftc,
        "controller".into(),
        Value::Integer(variant.code()),
    );
    for (name, r) in sys.states.iter().zip(x_r) {
        run.set(Side::Ftc, format!("r.{name}"), Value::Real(*r));
    }
    for (c, f) in sys.actuator_channels.iter().zip(&case.actuator) {
        run.set(Side::Plant, format!("fa.{c}"), Value::Real(f.magnitude));
        run.set(Side::Plant, format!("fa.{c}.t0"), Value::Real(f.onset));
    }
    for (s, f) in sys.faulty.names.iter().zip(&case.sensor) {
        run.set(Side::Plant, format!("fs.{s}"), Value::Real(f.magnitude));
        run.set(Side::Plant, format!("fs.{s}.t0"), Value::Real(f.onset));
        run.set(
            Side::Plant,
            format!("fs.{s}.freq"),
            Value::Real(f.frequency),
        );
    }
    run
}

fn through_fmus(fmus: &SystemFmus, run: &SystemRun) -> Vec<Row> {
    let mut rows = Vec::new();
    let flight = fly(fmus, run, &mut |_, s| {
        let mut row = vec![s.t];
        for block in [&s.x, &s.u, &s.x_hat, &s.fa_hat, &s.fs_hat] {
            row.extend_from_slice(block);
        }
        rows.push(row);
        Ok(())
    })
    .unwrap();
    assert_eq!(flight.stopped, None);
    rows
}

#[test]
fn every_example_flies_through_its_generated_fmus_bit_for_bit_as_the_native_loop() {
    for case in cases() {
        let sys = System::from_file(&system_file(case.name)).unwrap();
        let x_r = setpoint(&sys, &case);
        let expected = native(&sys, &case, &x_r, Variant::Proposed);
        for fmi in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
            let fmus = generate(case.name, fmi);
            let got = through_fmus(&fmus, &spec(&sys, &case, &x_r, Variant::Proposed));
            assert_eq!(got.len(), expected.len());
            for (k, (g, e)) in got.iter().zip(&expected).enumerate() {
                let same = g.iter().zip(e).all(|(a, b)| a.to_bits() == b.to_bits());
                assert!(
                    same,
                    "{} {}: step {k} differs:\n{g:?}\n{e:?}",
                    case.name,
                    fmi.name()
                );
            }
        }
        // The estimates converge: after 3 s from the onset, within 10 % of each fault's size.
        let n = sys.n();
        let m = sys.m();
        let faults = case.actuator.iter().chain(&case.sensor);
        for (k, f) in faults.enumerate() {
            let column = 1 + n + m + n + k;
            let errors: Vec<f64> = expected
                .iter()
                .filter(|r| r[0] >= ONSET + 3.0)
                .map(|r| r[column] - f.value(r[0]))
                .collect();
            let rms = closed_loop::rms(errors);
            assert!(
                rms <= 0.1 * f.magnitude.abs(),
                "{}: fault {k} estimated with RMS error {rms} of {}",
                case.name,
                f.magnitude
            );
        }
    }
}

#[test]
fn a_state_saved_mid_run_restores_to_the_same_continuation() {
    // Through the importer's FMU-state calls: save both FMUs at 1 s, run on, restore, run on
    // again: the two continuations are the same bits.
    use octoftc::fmus::instantiate;
    let fmus = generate("flexible_joint", FmiVersion::Fmi2);
    let mut plant = instantiate(fmus.plant.as_ref(), "p").unwrap();
    plant.setup(None, 0.0, None).unwrap();
    plant
        .set_parameters(&[
            ("x0.theta_l".into(), Value::Real(0.2)),
            ("fs.theta_m".into(), Value::Real(0.1)),
            ("fs.theta_m.freq".into(), Value::Real(2.0)),
            ("noise.theta_l".into(), Value::Real(0.01)),
        ])
        .unwrap();
    plant.initialize().unwrap();
    let reader = fmus
        .plant
        .reader(&[("theta_l", 1), ("theta_m", 1)])
        .unwrap();
    let writer = fmus.plant.writer(&[("u", 1, 0..1)]).unwrap();
    let mut y = [0.0; 2];
    let mut step = |plant: &mut Box<dyn fmi_import::Slave>, k: usize| {
        plant.write(&writer, &[(k as f64 * 1e-3).sin()]).unwrap();
        plant.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        plant.read(&reader, &mut y).unwrap();
        y
    };
    for k in 0..1000 {
        step(&mut plant, k);
    }
    let saved = plant.get_fmu_state().unwrap();
    let bytes = plant.serialize_fmu_state(&saved).unwrap();
    let first: Vec<[f64; 2]> = (1000..1500).map(|k| step(&mut plant, k)).collect();
    let restored = plant.deserialize_fmu_state(&bytes).unwrap();
    plant.set_fmu_state(&restored).unwrap();
    let second: Vec<[f64; 2]> = (1000..1500).map(|k| step(&mut plant, k)).collect();
    assert_eq!(first, second);
    assert_ne!(first[0], first[1], "the run moves");
}

/// `fmu` with `resources/gains.toml` replaced by `gains`.
fn with_gains(fmu: &Path, gains: &Path, out: &Path) {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut writer = zip::ZipWriter::new(std::fs::File::create(out).unwrap());
    for i in 0..archive.len() {
        let mut entry = archive.by_index(i).unwrap();
        let name = entry.name().unwrap().to_string();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if name == "resources/gains.toml" {
            bytes = std::fs::read(gains).unwrap();
        }
        writer
            .start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        writer.write_all(&bytes).unwrap();
    }
    writer.finish().unwrap();
}

#[test]
fn a_controller_fmu_carrying_another_systems_gains_is_refused_at_instantiation() {
    let fmus = generate("flexible_joint", FmiVersion::Fmi2);
    let dir = tempfile::tempdir().unwrap();
    let forged = dir.path().join("flexible_joint_ftc.fmu");
    with_gains(fmus.ftc.path(), &gains_file("robot_arm"), &forged);
    let fmu = octoftc::fmus::open(&forged).unwrap();
    let err = match octoftc::fmus::instantiate(fmu.as_ref(), "c") {
        Ok(_) => panic!("instantiated with another system's gains"),
        Err(e) => format!("{e:#}"),
    };
    assert!(err.contains("gains.toml"), "{err}");
    assert!(err.contains("system"), "{err}");
}

#[test]
fn bad_input_is_refused_with_its_name_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fmus");
    let err = write_fmus(
        &system_file("flexible_joint"),
        &gains_file("vtol"),
        &binaries().1,
        &out,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("vtol.toml"), "{err}");
    assert!(!out.exists(), "nothing is left behind: {}", out.display());

    let fmus = generate("flexible_joint", FmiVersion::Fmi3);
    let err = fmus.resolve_set("fa.uu=1").unwrap_err().to_string();
    assert!(err.contains("did you mean `fa.u`"), "{err}");
    let err = fmus
        .resolve_set("controller=proposed")
        .unwrap_err()
        .to_string();
    assert!(err.contains("not an integer"), "{err}");

    // θ_l = 0.5 with θ_m = 0 is not an equilibrium: the spring would move the link.
    let mut run = SystemRun::new(1.0, H).unwrap();
    run.set(Side::Ftc, "r.theta_l".into(), Value::Real(0.5));
    let err = match fly(&fmus, &run, &mut |_, _| Ok(())) {
        Ok(_) => panic!("flew to a setpoint that is not an equilibrium"),
        Err(e) => format!("{e:#}"),
    };
    assert!(err.contains("not an equilibrium"), "{err}");
    assert!(err.contains("r.<state>"), "{err}");
}

/// A system sweep of `mode` over fa.u and fs.theta_m.freq of the flexible joint.
fn flexible_joint_sweep(fmus: &SystemFmus, mode: octoftc::sweep::Mode) -> SystemSweep {
    let mut base = SystemRun::new(4.0, H).unwrap();
    base.set(Side::Ftc, "controller".into(), Value::Integer(0));
    for (name, v) in [
        ("fa.u.t0", 1.0),
        ("fs.theta_m", 0.1),
        ("fs.theta_m.t0", 1.0),
    ] {
        base.set(Side::Plant, name.into(), Value::Real(v));
    }
    let grid = matches!(mode, octoftc::sweep::Mode::Grid);
    let params = [
        if grid { "fa.u=0:1:3" } else { "fa.u=0:1" },
        if grid {
            "fs.theta_m.freq=0:1:2"
        } else {
            "fs.theta_m.freq=0:1"
        },
    ]
    .iter()
    .map(|p| system_sweep::parse_param(p, fmus).unwrap())
    .collect();
    SystemSweep {
        base,
        controller: "proposed".into(),
        params,
        mode,
    }
}

#[test]
fn a_system_sweeps_shards_merge_into_the_unsharded_sweep_byte_for_byte() {
    use octoftc::sweep::{Mode, Shard};
    let fmus = generate("flexible_joint", FmiVersion::Fmi2);
    let files = (system_file("flexible_joint"), gains_file("flexible_joint"));
    let files = (files.0.as_path(), files.1.as_path());
    for mode in [Mode::Grid, Mode::MonteCarlo { runs: 5, seed: 3 }] {
        let sweep = flexible_joint_sweep(&fmus, mode);
        sweep.validate().unwrap();
        let dir = tempfile::tempdir().unwrap();
        let whole = dir.path().join("whole");
        std::fs::create_dir(&whole).unwrap();
        let written = system_sweep::execute(&whole, &fmus, &sweep, files, None).unwrap();
        let summary = written.summary.expect("a whole sweep has a summary");
        assert_eq!(summary.runs, sweep.total_runs());
        assert_eq!(
            summary.stable, summary.runs,
            "every run of the sweep is stable"
        );
        let mut shards = Vec::new();
        for k in [2, 0, 1] {
            let d = dir.path().join(format!("shard-{k}"));
            std::fs::create_dir(&d).unwrap();
            system_sweep::execute(&d, &fmus, &sweep, files, Some(Shard { k, n: 3 })).unwrap();
            shards.push(d);
        }
        let merged = dir.path().join("merged");
        std::fs::create_dir(&merged).unwrap();
        system_sweep::merge(&shards, &merged).unwrap();
        let read = |d: &Path, f: &str| std::fs::read_to_string(d.join(f)).unwrap();
        assert_eq!(
            read(&whole, "runs.csv"),
            read(&merged, "runs.csv"),
            "{mode:?}"
        );
        assert_eq!(read(&whole, "summary.json"), read(&merged, "summary.json"));
        let rows = read(&whole, "runs.csv");
        assert_eq!(rows.lines().count(), sweep.total_runs() + 1);
        // The swept values reach the plant: the run without an actuator fault estimates ~0,
        // the one with fa.u = 1 has a tracking error after the fault where fa.u = 0 has none.
        if mode == Mode::Grid {
            let lines: Vec<Vec<&str>> = rows
                .lines()
                .skip(1)
                .map(|l| l.split(',').collect())
                .collect();
            assert_eq!(lines[0][1], "0.0");
            assert_eq!(lines[4][1], "1.0");
            let header: Vec<&str> = rows.lines().next().unwrap().split(',').collect();
            let col = header
                .iter()
                .position(|c| *c == "rms_after.omega_m")
                .unwrap();
            let value = |r: usize| lines[r][col].parse::<f64>().unwrap();
            assert!(
                value(4) > 1e3 * value(0),
                "{} against {}",
                value(4),
                value(0)
            );
        }
        // A shard missing, or given twice, is refused before anything is written.
        let again = dir.path().join("again");
        std::fs::create_dir(&again).unwrap();
        let err = system_sweep::merge(&shards[..2], &again).unwrap_err();
        assert!(
            format!("{err:#}").contains("missing shards: 1/3"),
            "{err:#}"
        );
        let err = system_sweep::merge(&[shards[0].clone(), shards[0].clone()], &again).unwrap_err();
        assert!(format!("{err:#}").contains("given twice"), "{err:#}");
        assert!(!again.join("runs.csv").exists());
    }
}

#[test]
fn a_system_sweep_refuses_unknown_reserved_and_out_of_range_parameters() {
    let fmus = generate("robot_arm", FmiVersion::Fmi2);
    let err = |spec: &str| format!("{:#}", system_sweep::parse_param(spec, &fmus).unwrap_err());
    assert!(err("fa.torq=0:1").contains("did you mean `fa.torque`"));
    assert!(err("controller=0:2:3").contains("chosen by the sweep"));
    assert!(err("fa.torque=1:0").contains("LO 1 is above HI 0"));
    assert!(err("fa.torque=0:x").contains("HI `x` is not a finite number"));
    assert!(err("noise.theta=-1:1").contains("outside"));
}
