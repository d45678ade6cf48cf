//! `fuzz-campaign`'s command line: bad input is refused by name, and a run is determined by
//! its seed and program count (what the CI smoke run relies on).

use std::process::Command;

fn campaign(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fuzz-campaign"))
        .args(args)
        .current_dir(reliability::binaries::workspace_root())
        .output()
        .expect("run fuzz-campaign")
}

#[test]
fn bad_arguments_exit_with_status_2_and_name_the_argument() {
    for (args, name) in [
        (&["--seconds", "-1"][..], "--seconds"),
        (&["--seconds", "inf"][..], "--seconds"),
        (&["--programs", "0"][..], "--programs"),
        (&["--seed", "x"][..], "--seed"),
        (&["--max-len", "0"][..], "--max-len"),
        (&["--replay", "/nonexistent/reproducer.bin"][..], "--replay"),
        (&["--bogus"][..], "--bogus"),
        (&["--std", "fmi4"][..], "--std"),
        (&["--fmus", "quadrotor"][..], "--fmus"),
        (&["--system", "examples/systems/vtol.toml"][..], "--gains"),
        (
            &[
                "--system",
                "examples/systems/vtol.toml",
                "--gains",
                "examples/systems/gains/vtol.toml",
            ][..],
            "--fmus system",
        ),
    ] {
        let out = campaign(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(name), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

/// The figures of a run without its wall time.
fn figures(seed: &str) -> String {
    figures_in("fmi2", seed)
}

fn figures_in(std: &str, seed: &str) -> String {
    figures_of(&["--std", std], seed)
}

fn figures_of(pair: &[&str], seed: &str) -> String {
    let mut args = pair.to_vec();
    args.extend(["--seed", seed, "--programs", "300", "--seconds", "100"]);
    let out = campaign(&args);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "{stdout}");
    let line = stdout
        .lines()
        .find(|l| l.starts_with("fuzz figures:"))
        .unwrap_or_else(|| panic!("no figures line: {stdout}"))
        .to_string();
    assert!(
        line.contains("300 programs") && line.contains(" 0 violations"),
        "{line}"
    );
    line.split(" in ").next().unwrap().to_string()
}

#[test]
fn a_seed_and_a_program_count_determine_the_run() {
    let a = figures("7");
    assert_eq!(a, figures("7"));
    assert_ne!(a, figures("8"), "another seed runs other programs");
}

#[test]
fn an_fmi3_run_is_determined_by_its_seed_and_reported_as_fmi3() {
    let a = figures_in("fmi3", "7");
    assert!(a.starts_with("fuzz figures: FMI 3.0: 300 programs"), "{a}");
    assert_eq!(a, figures_in("fmi3", "7"));
    assert_ne!(
        a,
        figures_in("fmi3", "8"),
        "another seed runs other programs"
    );
    // The same bytes through the other ABI are other calls.
    assert_ne!(a.replace("FMI 3.0: ", ""), figures("7"));
}

#[test]
fn a_generated_pair_run_is_determined_by_its_seed_and_reported_as_such() {
    let a = figures_of(&["--fmus", "system"], "7");
    assert!(
        a.starts_with("fuzz figures: generated pair: 300 programs"),
        "{a}"
    );
    assert_eq!(a, figures_of(&["--fmus", "system"], "7"));
    let b = figures_of(&["--fmus", "system", "--std", "fmi3"], "7");
    assert!(
        b.starts_with("fuzz figures: generated pair: FMI 3.0: 300 programs"),
        "{b}"
    );
    // Another system through the same binaries: its own interface, from its resources.
    let out = campaign(&[
        "--fmus",
        "system",
        "--system",
        "examples/systems/robot_arm.toml",
        "--gains",
        "examples/systems/gains/robot_arm.toml",
        "--seed",
        "7",
        "--programs",
        "300",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(
        stdout.contains("the generated FMUs robot_arm_plant and robot_arm_ftc")
            && stdout.contains(" 0 violations"),
        "{stdout}"
    );
}
