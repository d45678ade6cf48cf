//! `target/fmu/octoftc.ssp` (SSP 1.0), written by `cargo xtask fmus` beside the FMUs: both
//! FMUs, the closed loop's connections (`sim::fmu_names::CONNECTIONS`, the runner's table) and
//! one parameter set per scenario, so other SSP masters run the same closed loop.
//!
//! Shaped for fmpy's SSP master (`fmpy.ssp.simulation.simulate_ssp`, docs/runner.md):
//! - it needs every declared input connected, so the controller's `ref` inputs are not
//!   declared (its built-in reference is on by default);
//! - it applies only the parameter set it is given (`parameter_set=read_ssv(…)`), ignoring the
//!   SSD's own bindings; the SSD still binds `fault_free.ssv` for masters that read bindings;
//! - it reads every Boolean of an .ssv as true, so the sets hold only Reals and Integers (the
//!   plant has no Boolean parameter; the controller's are left at their start values);
//! - it starts every connector at 0.0 and steps the components Jacobi-style, so its run differs
//!   from the Gauss–Seidel one of `octoftc run` by a stated tolerance.
//!
//! The archive is deterministic (fixed entry order and timestamps) and written atomically.

use std::io::{Cursor, Write as _};
use std::path::Path;

use anyhow::{Context, Result};
use sim::Scenario;
use sim::fmu_names::{CONNECTIONS, ParameterValue, Side};

/// Component names in the SSD (the prefixes of the .ssv parameter names).
pub const PLANT: &str = "plant";
pub const CONTROLLER: &str = "ftc";

/// Outputs declared (so recorded by an SSP master) beyond the connected ones.
pub const RECORDED: [(Side, &str, usize); 5] = [
    (Side::Plant, "x_true", 12),
    (Side::Plant, "fa_true", 4),
    (Side::Plant, "fs_true", 12),
    (Side::Controller, "fa_hat", 4),
    (Side::Controller, "fs_hat", 4),
];

fn element(side: Side) -> &'static str {
    match side {
        Side::Plant => PLANT,
        Side::Controller => CONTROLLER,
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn indexed(base: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{base}[{i}]")).collect()
}

/// The connectors of one component: (name, kind) in a fixed order.
pub fn connectors(side: Side) -> Vec<(String, &'static str)> {
    let mut out = Vec::new();
    for c in CONNECTIONS.iter().filter(|c| c.to == side) {
        out.extend(c.pairs().into_iter().map(|(_, input)| (input, "input")));
    }
    for c in CONNECTIONS.iter().filter(|c| c.from == side) {
        out.extend(c.pairs().into_iter().map(|(output, _)| (output, "output")));
    }
    for (s, base, n) in RECORDED {
        if s == side {
            out.extend(indexed(base, n).into_iter().map(|name| (name, "output")));
        }
    }
    out
}

/// `SystemStructure.ssd`.
pub fn ssd(plant_fmu: &str, controller_fmu: &str) -> String {
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(
        "<ssd:SystemStructureDescription xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" version=\"1.0\" \
         name=\"octoftc\" generationTool=\"octoftc cargo xtask fmus\">\n",
    );
    x.push_str(
        "  <ssd:System name=\"octoftc\" description=\"Octorotor plant and fault-tolerant controller in closed loop (SPEC §9); the controller tracks its built-in SPEC §8 reference\">\n",
    );
    x.push_str("    <ssd:ParameterBindings>\n");
    x.push_str(
        "      <ssd:ParameterBinding source=\"resources/fault_free.ssv\" description=\"the fault-free scenario; the other scenarios are the other .ssv files in resources/\"/>\n",
    );
    x.push_str("    </ssd:ParameterBindings>\n");
    x.push_str("    <ssd:Elements>\n");
    for (side, source) in [(Side::Plant, plant_fmu), (Side::Controller, controller_fmu)] {
        x.push_str(&format!(
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}\" implementation=\"CoSimulation\">\n",
            element(side),
            escape(source)
        ));
        x.push_str("        <ssd:Connectors>\n");
        for (name, kind) in connectors(side) {
            x.push_str(&format!(
                "          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:Real/></ssd:Connector>\n",
                escape(&name)
            ));
        }
        x.push_str("        </ssd:Connectors>\n");
        x.push_str("      </ssd:Component>\n");
    }
    x.push_str("    </ssd:Elements>\n");
    x.push_str("    <ssd:Connections>\n");
    for c in CONNECTIONS {
        for (output, input) in c.pairs() {
            x.push_str(&format!(
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>\n",
                element(c.from),
                escape(&output),
                element(c.to),
                escape(&input)
            ));
        }
    }
    x.push_str("    </ssd:Connections>\n");
    x.push_str("  </ssd:System>\n");
    x.push_str(&format!(
        "  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"{:?}\"/>\n",
        sim::scenario::DURATION
    ));
    x.push_str("</ssd:SystemStructureDescription>\n");
    x
}

/// `<scenario>.ssv`: every plant parameter of the scenario (`sim::fmu_names`), no Booleans.
pub fn ssv(scenario: Scenario) -> String {
    let plant: Vec<(&str, String, ParameterValue)> = scenario
        .plant_parameters()
        .into_iter()
        .map(|(n, v)| (PLANT, n, v))
        .collect();
    parameter_set(scenario.name(), scenario.description(), &plant)
}

/// `<name>.ssv` for an airframe (`cargo xtask fmus --plant FILE`): its physical parameters on the
/// plant and the controller's model of them, so that any SSP master loads that airframe.
pub fn airframe_ssv(name: &str, params: &octorotor::PlantParams) -> String {
    let mut values: Vec<(&str, String, ParameterValue)> =
        sim::fmu_names::physical_parameters(params)
            .into_iter()
            .map(|(n, v)| (PLANT, n, v))
            .collect();
    values.extend(
        sim::fmu_names::controller_physical_parameters(params)
            .into_iter()
            .map(|(n, v)| (CONTROLLER, n, v)),
    );
    parameter_set(
        name,
        &format!("the airframe of {name}.toml on both FMUs (pair it with gains designed for it)"),
        &values,
    )
}

fn parameter_set(
    name: &str,
    description: &str,
    values: &[(&str, String, ParameterValue)],
) -> String {
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(&format!(
        "<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"{}\" description=\"{}\">\n",
        escape(name),
        escape(description)
    ));
    x.push_str("  <ssv:Parameters>\n");
    for (component, name, value) in values {
        let typed = match value {
            // `{:?}` is the shortest text that reads back as the same f64 (xs:double).
            ParameterValue::Real(v) => format!("<ssv:Real value=\"{v:?}\"/>"),
            ParameterValue::Integer(i) => format!("<ssv:Integer value=\"{i}\"/>"),
        };
        x.push_str(&format!(
            "    <ssv:Parameter name=\"{component}.{}\">{typed}</ssv:Parameter>\n",
            escape(name)
        ));
    }
    x.push_str("  </ssv:Parameters>\n");
    x.push_str("</ssv:ParameterSet>\n");
    x
}

/// Writes `out` (the .ssp) from the two packaged FMUs.
pub fn write(plant_fmu: &Path, controller_fmu: &Path, out: &Path) -> Result<()> {
    write_with(plant_fmu, controller_fmu, out, None)
}

/// [`write`], with `resources/<name>.ssv` for an airframe when given.
pub fn write_with(
    plant_fmu: &Path,
    controller_fmu: &Path,
    out: &Path,
    airframe: Option<(&str, &octorotor::PlantParams)>,
) -> Result<()> {
    let name = |p: &Path| -> Result<String> {
        Ok(p.file_name()
            .context("an FMU path has a file name")?
            .to_string_lossy()
            .into_owned())
    };
    let (plant_name, controller_name) = (name(plant_fmu)?, name(controller_fmu)?);
    let mut entries: Vec<(String, Vec<u8>)> = vec![(
        "SystemStructure.ssd".into(),
        ssd(&plant_name, &controller_name).into_bytes(),
    )];
    for (fmu, n) in [(plant_fmu, &plant_name), (controller_fmu, &controller_name)] {
        entries.push((
            format!("resources/{n}"),
            std::fs::read(fmu).with_context(|| format!("reading {}", fmu.display()))?,
        ));
    }
    for scenario in Scenario::ALL {
        entries.push((
            format!("resources/{}.ssv", scenario.name()),
            ssv(scenario).into_bytes(),
        ));
    }
    if let Some((name, params)) = airframe {
        entries.push((
            format!("resources/{name}.ssv"),
            airframe_ssv(name, params).into_bytes(),
        ));
    }
    let mut buffer = Cursor::new(Vec::new());
    {
        let mut zip = zip::ZipWriter::new(&mut buffer);
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .last_modified_time(zip::DateTime::default())
            .unix_permissions(0o644);
        for (entry, bytes) in &entries {
            zip.start_file(entry.as_str(), options)?;
            zip.write_all(bytes)?;
        }
        zip.finish()?;
    }
    ftc::gains::write_atomic(out, buffer.get_ref())
        .with_context(|| format!("writing {}", out.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_declared_input_is_connected_and_every_connection_names_declared_connectors() {
        let text = ssd("octorotor_plant.fmu", "octorotor_ftc.fmu");
        for side in [Side::Plant, Side::Controller] {
            for (name, kind) in connectors(side) {
                let connector = format!("<ssd:Connector name=\"{name}\" kind=\"{kind}\">");
                assert!(text.contains(&connector), "{connector}");
                if kind == "input" {
                    let end = format!("endElement=\"{}\" endConnector=\"{name}\"", element(side));
                    assert_eq!(text.matches(&end).count(), 1, "{end}");
                }
            }
        }
        assert!(
            !text.contains("\"ref[1]\""),
            "the reference inputs are not declared"
        );
        assert_eq!(text.matches("<ssd:Connection ").count(), 20);
    }

    #[test]
    fn parameter_sets_carry_the_scenario_under_prefixed_names_and_no_booleans() {
        let text = ssv(Scenario::ActuatorSensor);
        assert!(text.contains("<ssv:Parameter name=\"plant.loe[2]\"><ssv:Real value=\"0.8\"/>"));
        assert!(
            text.contains(
                "<ssv:Parameter name=\"plant.sensor_bias[4]\"><ssv:Real value=\"0.25\"/>"
            )
        );
        assert!(text.contains("<ssv:Parameter name=\"plant.geometry\"><ssv:Integer value=\"0\"/>"));
        assert!(!text.contains("ssv:Boolean"));
        assert_eq!(
            text.matches("<ssv:Parameter ").count(),
            Scenario::ActuatorSensor.plant_parameters().len()
        );
    }

    #[test]
    fn an_airframe_set_carries_its_parameters_on_both_fmus() {
        let params = octorotor::PlantParams {
            m: 2.5,
            geometry: octorotor::Geometry::Coaxial,
            ..Default::default()
        };
        let text = airframe_ssv("x8", &params);
        assert!(text.contains("<ssv:Parameter name=\"plant.m\"><ssv:Real value=\"2.5\"/>"));
        assert!(text.contains("<ssv:Parameter name=\"ftc.m\"><ssv:Real value=\"2.5\"/>"));
        assert!(text.contains("<ssv:Parameter name=\"plant.geometry\"><ssv:Integer value=\"2\"/>"));
        assert!(text.contains("<ssv:Parameter name=\"ftc.geometry\"><ssv:Integer value=\"2\"/>"));
        assert!(text.contains("plant.tau_motor") && !text.contains("ftc.tau_motor"));
    }

    #[test]
    fn the_archive_is_deterministic() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.fmu"), dir.path().join("b.fmu"));
        std::fs::write(&a, b"plant").unwrap();
        std::fs::write(&b, b"ftc").unwrap();
        let (one, two) = (dir.path().join("1.ssp"), dir.path().join("2.ssp"));
        write(&a, &b, &one).unwrap();
        write(&a, &b, &two).unwrap();
        assert_eq!(std::fs::read(&one).unwrap(), std::fs::read(&two).unwrap());
    }
}
