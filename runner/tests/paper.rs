//! `octoftc paper` through the built binary: the study's files, the figures, and the report's
//! numbers against the native loop's metrics.

mod common;

use std::collections::HashMap;

use common::{entries, octoftc, stderr, stdout};
use ftc::{Gains, Tunables};
use octoftc::ControllerChoice;
use sim::{Scenario, SimConfig};

#[test]
fn the_paper_study_writes_its_tables_figures_and_claims_from_the_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    let o = octoftc(&["paper", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let printed = stdout(&o);
    for s in Scenario::PAPER {
        assert!(
            printed.contains(&format!("{s}: "))
                && printed.contains("control authority index 0.363"),
            "{printed}"
        );
    }

    // Figures: five per faulty scenario, four without faults (no fault to estimate); PNG and SVG.
    let files = entries(&out);
    let mut figures = 0;
    for s in Scenario::PAPER {
        for what in ["tracking", "xy", "inputs", "sliding", "faults"] {
            let stem = format!("{s}_{what}");
            let expected = !(s == Scenario::FaultFree && what == "faults");
            for ext in ["png", "svg"] {
                let name = format!("{stem}.{ext}");
                assert_eq!(files.contains(&name), expected, "{name}");
            }
            if expected {
                let png = std::fs::read(out.join(format!("{stem}.png"))).unwrap();
                assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{stem}.png is a PNG");
                assert!(png.len() > 50_000, "{stem}.png has content");
                let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
                assert!(
                    svg.starts_with("<svg") && svg.contains("<polyline"),
                    "{stem}.svg"
                );
                assert!(svg.contains("proposed-nosmc"), "{stem}.svg has the legend");
                figures += 1;
            }
        }
    }
    assert_eq!(figures, 14);

    // metrics.csv: 3 scenarios × 6 controllers, the native loop's numbers exactly.
    let csv = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.join(","), octoftc::paper::CSV_HEADER);
    let rows: HashMap<(String, String), Vec<String>> = lines
        .map(|l| {
            let c: Vec<String> = l.split(',').map(String::from).collect();
            ((c[0].clone(), c[1].clone()), c)
        })
        .collect();
    assert_eq!(rows.len(), 18);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (scenario, choice) in [
        (Scenario::ActuatorSensor, ControllerChoice::STUDY[0]),
        (Scenario::Actuator, ControllerChoice::STUDY[1]),
        (Scenario::FaultFree, ControllerChoice::STUDY[4]),
    ] {
        let mut config = SimConfig::new(scenario, choice.kind, Gains::bundled());
        config.tunables = Tunables {
            smc_enabled: choice.smc_enabled,
            ..Tunables::default()
        };
        let native = sim::simulate(&config).unwrap();
        let m = sim::compute_metrics(
            &native,
            &config.params,
            &Gains::bundled().envelope,
            scenario.fault_time(),
        );
        let row = &rows[&(scenario.name().to_string(), choice.name().to_string())];
        let value = |name: &str| -> f64 { row[col(name)].parse().unwrap() };
        assert_eq!(
            value("rms_after_z"),
            m.rms_after_fault.z,
            "{scenario} × {choice}"
        );
        assert_eq!(
            value("rms_filtered_after_phi"),
            m.rms_filtered_after_fault.phi
        );
        assert_eq!(value("fe_fs_phi"), m.fault_estimate_rms.fs_phi);
        assert_eq!(value("chattering"), m.chattering);
    }

    // report.md and claims.json: every claim with a verdict and its numbers.
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let claims: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("claims.json")).unwrap()).unwrap();
    let claims = claims.as_array().unwrap();
    assert_eq!(claims.len(), 8);
    for c in claims {
        let id = c["id"].as_str().unwrap();
        let verdict = c["verdict"].as_str().unwrap();
        assert!(
            ["supported", "not_supported"].contains(&verdict),
            "{id}: {verdict}"
        );
        let evidence = c["evidence"].as_str().unwrap();
        assert!(report.contains(evidence), "{id}'s evidence is in report.md");
        assert!(
            evidence.chars().any(|ch| ch.is_ascii_digit()),
            "{id} has numbers"
        );
    }
    // The report quotes metrics.csv: C6's proposed z after the fault.
    let z = rows[&("actuator_sensor".into(), "proposed".into())][col("rms_after_z")]
        .parse::<f64>()
        .unwrap();
    let c6 = claims.iter().find(|c| c["id"] == "C6").unwrap();
    assert!(
        c6["evidence"]
            .as_str()
            .unwrap()
            .contains(&format!("z {} m", octoftc::report::sig(z)))
    );
    for section in [
        "## The paper's claims",
        "## Ranking",
        "## fault_free",
        "## actuator",
        "## actuator_sensor",
    ] {
        assert!(report.contains(section), "{section}");
    }
    assert!(report.contains("![actuator_sensor_faults](actuator_sensor_faults.png)"));
}
