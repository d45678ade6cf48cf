//! `fuzz-campaign`'s command line: bad input is refused by name, and a run is determined by
//! its seed and program count (what the CI smoke run relies on).

use std::process::Command;

fn campaign(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fuzz-campaign"))
        .args(args)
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
    let out = campaign(&[
        "--std",
        std,
        "--seed",
        seed,
        "--programs",
        "300",
        "--seconds",
        "100",
    ]);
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
