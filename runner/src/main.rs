//! `octoftc`: the paper's study end to end through the FMUs (docs/runner.md).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, anyhow};
use clap::{Args, Parser, Subcommand};
use octoftc::evaluate::{GainsInfo, evaluate_streaming};
use octoftc::fmus::FmiVersion;
use octoftc::output::{self, MetricsJson, OutputDir, RunInfo};
use octoftc::sweep::{self, Mode, Success, Sweep};
use octoftc::{ClosedLoopFmus, ControllerChoice, RunSpec, paper, params};
use octorotor::PlantParams;
use sim::Scenario;

#[derive(Parser)]
#[command(
    name = "octoftc",
    version,
    about = "The paper's fault-tolerant-control study through the plant and controller FMUs"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// One scenario with one controller: DIR/trace.csv and DIR/metrics.json.
    Run(RunArgs),
    /// The paper's three scenarios × every controller: metrics.csv, report.md, figures.
    Paper(PaperArgs),
    /// A grid or Monte-Carlo sweep over parameters, in parallel, optionally one shard of it.
    Sweep(SweepArgs),
    /// Joins the output directories of a sweep's shards into the sweep's result.
    Merge(MergeArgs),
    /// The plant and FTC controller FMUs of a system file (FMI 2.0 and 3.0) and their SSP.
    Fmus(FmusArgs),
}

#[derive(Args)]
struct FmusArgs {
    /// The system file (docs/synth.md, "The system file")
    #[arg(long, value_name = "FILE")]
    system: PathBuf,
    /// Its gains file (`synth design --system FILE --out GAINS`)
    #[arg(long, value_name = "GAINS")]
    gains: PathBuf,
    /// Where to write <name>_plant.fmu, <name>_ftc.fmu, fmi3/… and <name>.ssp
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// The folder of the generic binaries [default: $OCTOFTC_LIPSYS_BINARIES, else
    /// lipsys-binaries/ beside octoftc, else target/fmu/lipsys-binaries]
    #[arg(long, value_name = "DIR")]
    binaries: Option<PathBuf>,
}

#[derive(Args)]
struct PaperArgs {
    #[command(flatten)]
    fmus: FmuArgs,
    /// Output directory (written complete or not at all)
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Replace --out if it exists and is not empty
    #[arg(long)]
    force: bool,
    /// Only these scenarios (repeatable) [default: fault_free, actuator, actuator_sensor]
    #[arg(long = "scenario", value_name = "S")]
    scenarios: Vec<String>,
    /// Only these controllers (repeatable) [default: all six]
    #[arg(long = "controller", value_name = "C")]
    controllers: Vec<String>,
    /// Length of each run (s)
    #[arg(long, default_value_t = sim::scenario::DURATION)]
    duration: f64,
}

#[derive(Args)]
struct SweepArgs {
    /// The octorotor's scenario (as `run`)
    #[arg(long, required_unless_present = "system", conflicts_with = "system")]
    scenario: Option<String>,
    #[arg(long, default_value = "proposed")]
    controller: String,
    /// NAME=LO:HI:N (grid) or NAME=LO:HI (with --runs); repeatable. NAME: a plant FMU
    /// parameter (loe[2], sensor_t0[4], …), ftc.NAME (a controller FMU parameter), fault_scale
    /// or fault_time
    #[arg(long = "param", value_name = "NAME=LO:HI[:N]", required = true)]
    params: Vec<String>,
    /// Monte Carlo: this many runs, each parameter uniform in [LO, HI]
    #[arg(long)]
    runs: Option<usize>,
    /// Monte Carlo: the sweep's seed (run i's seed is derived from it and i)
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Only the runs i with i mod N = K (0 ≤ K < N); join shards with `octoftc merge`
    #[arg(long, value_name = "K/N")]
    shard: Option<octoftc::sweep::Shard>,
    /// Sweep your own system instead of the octorotor: its generated FMUs, with --gains; the
    /// parameters are the FMUs' own names (fa.u=0:1, fs.theta_m.freq=0.1:2:5, ftc.gamma_scale=…)
    #[arg(long, value_name = "FILE", requires = "gains")]
    system: Option<PathBuf>,
    /// With --system: the folder of the generic FMU binaries (as `octoftc fmus --binaries`)
    #[arg(long, value_name = "DIR", requires = "system")]
    binaries: Option<PathBuf>,
    /// With --system: the communication step (s) [default: the system's design step]
    #[arg(long, value_name = "S", requires = "system")]
    step: Option<f64>,
    /// With --system: a parameter every run sets (NAME=VALUE on the FMUs' names; repeatable)
    #[arg(long = "set", value_name = "NAME=VALUE", requires = "system")]
    set: Vec<String>,
    #[command(flatten)]
    fmus: FmuArgs,
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    #[arg(long)]
    force: bool,
    /// Length of each run (s)
    #[arg(long, default_value_t = sim::scenario::DURATION)]
    duration: f64,
    /// A run succeeds when stable with an RMS z error after 5.5 s at most this (m)
    #[arg(long, default_value_t = 0.1)]
    success_rms_z: f64,
    /// … and RMS φ and θ errors after 5.5 s at most this (rad)
    #[arg(long, default_value_t = 0.05)]
    success_rms_angle: f64,
    /// Worker threads [default: every core]
    #[arg(long)]
    jobs: Option<usize>,
    /// No progress bar
    #[arg(long)]
    quiet: bool,
}

#[derive(Args)]
struct MergeArgs {
    /// The shards' output directories (all shards of one sweep)
    #[arg(required = true, value_name = "SHARD_DIR")]
    shards: Vec<PathBuf>,
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    #[arg(long)]
    force: bool,
}

/// Where the two FMUs are.
#[derive(Args, Clone)]
struct FmuArgs {
    /// The plant FMU, FMI 2.0 or 3.0 (its archive says which) [default: $OCTOROTOR_PLANT_FMU,
    /// else target/fmu/octorotor_plant.fmu; with --fmi 3: $OCTOROTOR_PLANT_FMU3, else
    /// target/fmu/fmi3/octorotor_plant.fmu]
    #[arg(long, value_name = "FILE")]
    plant_fmu: Option<PathBuf>,
    /// The controller FMU, FMI 2.0 or 3.0 [default: $OCTOROTOR_FTC_FMU, else
    /// target/fmu/octorotor_ftc.fmu; with --fmi 3: $OCTOROTOR_FTC_FMU3, else
    /// target/fmu/fmi3/octorotor_ftc.fmu]
    #[arg(long, value_name = "FILE")]
    controller_fmu: Option<PathBuf>,
    /// Which standard's FMUs to run: 2 (FMI 2.0) or 3 (FMI 3.0); picks the default FMUs and
    /// refuses a named FMU of the other standard [default: 2, or what --plant-fmu is]
    #[arg(long, value_name = "2|3", value_parser = clap::value_parser!(u8).range(2..=3))]
    fmi: Option<u8>,
    /// A gains file for the controller FMU (its `gains_file`) [default: the FMU's own]
    #[arg(long, value_name = "FILE")]
    gains: Option<PathBuf>,
    /// A plant file (TOML, any subset of the plant FMU's parameter names, the rest SPEC §2's):
    /// sets the plant FMU's physical parameters and the controller FMU's model of them; pair it
    /// with --gains from `synth design --plant FILE`
    #[arg(long, value_name = "FILE")]
    plant: Option<PathBuf>,
}

#[derive(Args)]
struct RunArgs {
    /// fault_free, actuator, actuator_sensor, rotor_loss_1, rotor_loss_2_adjacent,
    /// rotor_loss_2_opposite, noisy_actuator_sensor, rate_bias, wind (the octorotor's)
    #[arg(long, required_unless_present = "system", conflicts_with = "system")]
    scenario: Option<String>,
    /// proposed, proposed-nosmc, proposed-augmented, ftc1, ftc2, nominal; with --system:
    /// proposed, proposed-nosmc or linear [default there: proposed]
    #[arg(long, required_unless_present = "system")]
    controller: Option<String>,
    /// Fly your own system instead of the octorotor: its generated FMUs (`octoftc fmus`),
    /// with --gains its gains file; faults, setpoint and initial state by --set on the FMUs'
    /// parameter names (fa.u=0.5, fs.theta_m.freq=0.5, r.theta_l=…, x0.theta_m=…)
    #[arg(long, value_name = "FILE", requires = "gains")]
    system: Option<PathBuf>,
    /// With --system: the folder of the generic FMU binaries (as `octoftc fmus --binaries`)
    #[arg(long, value_name = "DIR", requires = "system")]
    binaries: Option<PathBuf>,
    /// With --system: the communication step (s) [default: the system's design step]
    #[arg(long, value_name = "S", requires = "system")]
    step: Option<f64>,
    #[command(flatten)]
    fmus: FmuArgs,
    /// Output directory (written complete or not at all)
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Replace --out if it exists and is not empty
    #[arg(long)]
    force: bool,
    /// Length of the run (s)
    #[arg(long, default_value_t = sim::scenario::DURATION)]
    duration: f64,
    /// Write every Nth communication point to trace.csv (1: all of them, 25 000 rows for
    /// 25 s; 0: no trace.csv, metrics.json only). The metrics always use every point.
    #[arg(long, value_name = "N", default_value_t = 1)]
    trace_every: usize,
    /// One FMU parameter for this run, after --plant (repeatable): a plant FMU parameter
    /// (m, loe[2], geometry=coaxial, …) or ftc.NAME for the controller FMU's
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // Ctrl-C / SIGTERM stop the run in order, so its temporary output is removed.
    octoftc::interrupt::install();
    let result = match cli.command {
        Command::Run(args) => run(args),
        Command::Paper(args) => paper(args),
        Command::Sweep(args) => sweep(args),
        Command::Merge(args) => merge(args),
        Command::Fmus(args) => fmus(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("octoftc: error: {e:#}");
            octoftc::interrupt::received().map_or(ExitCode::FAILURE, |s| {
                octoftc::interrupt::exit_code(s).into()
            })
        }
    }
}

pub fn parse_scenario(name: &str) -> Result<Scenario> {
    Scenario::from_name(name).ok_or_else(|| {
        anyhow!(
            "unknown scenario `{name}`; known: {}",
            Scenario::names().join(", ")
        )
    })
}

pub fn parse_controller(name: &str) -> Result<ControllerChoice> {
    ControllerChoice::from_name(name).ok_or_else(|| {
        anyhow!(
            "unknown controller `{name}`; known: {}",
            ControllerChoice::names().join(", ")
        )
    })
}

/// The default FMU: `./target/fmu/NAME`, else `target/fmu/NAME` beside the `target/<profile>/`
/// directory this binary was built into.
fn default_fmu(name: &str) -> PathBuf {
    let local = Path::new("target/fmu").join(name);
    if local.is_file() {
        return local;
    }
    std::env::current_exe()
        .ok()
        .and_then(|exe| Some(exe.parent()?.parent()?.join("fmu").join(name)))
        .filter(|p| p.is_file())
        .unwrap_or(local)
}

impl FmuArgs {
    /// With `--system`: its gains file (clap requires it), and none of the octorotor's FMU
    /// options, which a system's own FMUs replace (`verb`: what the command does with them).
    fn system_gains(&self, verb: &str) -> Result<&std::path::Path> {
        if self.plant_fmu.is_some() || self.controller_fmu.is_some() || self.plant.is_some() {
            anyhow::bail!(
                "--system {verb} the system's own FMUs: --plant-fmu, --controller-fmu and --plant are the octorotor's"
            );
        }
        Ok(self
            .gains
            .as_deref()
            .expect("clap: --system requires --gains"))
    }

    /// `--X-fmu`, else the standard's environment variable, else its default file.
    fn path(&self, given: &Option<PathBuf>, file: &str, env2: &str) -> PathBuf {
        let (env, default) = match self.fmi {
            Some(3) => (format!("{env2}3"), format!("fmi3/{file}")),
            _ => (env2.to_string(), file.to_string()),
        };
        given
            .clone()
            .or_else(|| std::env::var_os(env).map(PathBuf::from))
            .unwrap_or_else(|| default_fmu(&default))
    }

    fn open(&self) -> Result<ClosedLoopFmus> {
        let plant = self.path(
            &self.plant_fmu,
            "octorotor_plant.fmu",
            "OCTOROTOR_PLANT_FMU",
        );
        let controller = self.path(
            &self.controller_fmu,
            "octorotor_ftc.fmu",
            "OCTOROTOR_FTC_FMU",
        );
        let fmus = ClosedLoopFmus::open(&plant, &controller)?;
        if let Some(n) = self.fmi {
            let wanted = if n == 3 {
                FmiVersion::Fmi3
            } else {
                FmiVersion::Fmi2
            };
            for fmu in [fmus.plant(), fmus.controller()] {
                if fmu.fmi_version() != wanted {
                    anyhow::bail!(
                        "--fmi {n}: `{}` is an {} FMU",
                        fmu.path().display(),
                        fmu.fmi_version().name()
                    );
                }
            }
        }
        Ok(fmus)
    }

    /// `--plant`'s airframe, or SPEC §2's.
    fn plant(&self) -> Result<PlantParams> {
        match &self.plant {
            Some(path) => Ok(PlantParams::from_toml_file(path)?),
            None => Ok(PlantParams::default()),
        }
    }

    /// `--gains` as an absolute path (the FMU resolves relative paths against the process's
    /// working directory; absolute is unambiguous in the run record too).
    fn gains_file(&self) -> Result<Option<PathBuf>> {
        self.gains
            .as_ref()
            .map(|p| std::path::absolute(p).with_context(|| format!("--gains `{}`", p.display())))
            .transpose()
    }
}

fn run(args: RunArgs) -> Result<()> {
    if args.system.is_some() {
        return run_system(args);
    }
    let scenario = parse_scenario(args.scenario.as_deref().unwrap_or_default())?;
    let controller = parse_controller(args.controller.as_deref().unwrap_or_default())?;
    let mut spec = RunSpec::new(scenario, controller);
    spec.duration = args.duration;
    spec.gains_file = args.fmus.gains_file()?;
    spec.plant = args.fmus.plant()?;
    spec.validate()?;
    let fmus = args.fmus.open()?;
    for text in &args.set {
        let (name, value) = octoftc::spec::parse_set(text)?;
        params::resolve(&name, &fmus)
            .with_context(|| format!("--set `{text}`"))?
            .apply(&mut spec, value);
    }
    let gains = GainsInfo::resolve(&fmus, spec.gains_file.as_ref())?;
    let out = OutputDir::create(&args.out, args.force)?;
    output::check_trace_fits(out.path(), spec.steps(), args.trace_every)?;
    // Streamed: the metrics accumulate and trace.csv is written as the run goes.
    let mut trace = match args.trace_every {
        0 => None,
        every => Some(output::TraceWriter::create(
            &out.path().join("trace.csv"),
            every,
        )?),
    };
    let scored = evaluate_streaming(&fmus, &spec, &gains, &mut |s| match &mut trace {
        Some(w) => w.push(s),
        None => Ok(()),
    })?;
    if let Some(w) = trace {
        w.finish()?;
    }
    let json = MetricsJson {
        scenario: scenario.name(),
        controller: controller.name(),
        metrics: &scored.metrics,
        control_authority: scored.authority,
        run: RunInfo {
            plant_fmu: fmus.plant().path().display().to_string(),
            controller_fmu: fmus.controller().path().display().to_string(),
            gains: gains.source.clone(),
            step: spec.step,
            duration: spec.duration,
            steps: spec.steps(),
            samples: scored.samples,
            termination: output::termination_text(&scored.termination),
            master: output::MASTER,
        },
    };
    let text = serde_json::to_string_pretty(&json)? + "\n";
    output::write_file(out.path(), "metrics.json", text.as_bytes())?;
    let dir = out.commit()?;
    let m = &scored.metrics;
    println!(
        "{scenario} × {controller}: {}, RMS after 5.5 s z {:.4} m, φ {:.4} rad; wrote {}",
        if m.stable { "stable" } else { "NOT stable" },
        m.rms_after_fault.z,
        m.rms_after_fault.phi,
        dir.display()
    );
    Ok(())
}

fn paper(args: PaperArgs) -> Result<()> {
    let scenarios = if args.scenarios.is_empty() {
        Scenario::PAPER.to_vec()
    } else {
        args.scenarios
            .iter()
            .map(|s| parse_scenario(s))
            .collect::<Result<_>>()?
    };
    let controllers = if args.controllers.is_empty() {
        ControllerChoice::STUDY.to_vec()
    } else {
        args.controllers
            .iter()
            .map(|c| parse_controller(c))
            .collect::<Result<_>>()?
    };
    let options = paper::PaperOptions {
        out: args.out,
        force: args.force,
        scenarios,
        controllers,
        duration: args.duration,
        gains_file: args.fmus.gains_file()?,
        plant: args.fmus.plant()?,
    };
    RunSpec {
        duration: options.duration,
        ..RunSpec::new(Scenario::FaultFree, ControllerChoice::STUDY[0])
    }
    .validate()?;
    let fmus = args.fmus.open()?;
    paper::run(&fmus, &options)?;
    Ok(())
}

fn print_summary(summary: &sweep::Summary, dir: &Path) {
    println!(
        "{} runs: {} stable, {} successful ({:.1} %); RMS z after 5.5 s median {:.4} m (p90 {:.4}), φ median {:.4} rad (p90 {:.4}); wrote {}",
        summary.runs,
        summary.stable,
        summary.successes,
        100.0 * summary.success_rate,
        summary.rms_after_z.median,
        summary.rms_after_z.p90,
        summary.rms_after_phi.median,
        summary.rms_after_phi.p90,
        dir.display()
    );
}

fn sweep(args: SweepArgs) -> Result<()> {
    if args.system.is_some() {
        return sweep_system(args);
    }
    let scenario = parse_scenario(
        args.scenario
            .as_deref()
            .expect("clap: --scenario or --system"),
    )?;
    let controller = parse_controller(&args.controller)?;
    if let Some(jobs) = args.jobs {
        rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.max(1))
            .build_global()
            .context("setting up the worker threads")?;
    }
    for (name, v) in [
        ("--success-rms-z", args.success_rms_z),
        ("--success-rms-angle", args.success_rms_angle),
    ] {
        if !(v.is_finite() && v > 0.0) {
            anyhow::bail!("{name} {v} must be finite and > 0");
        }
    }
    let fmus = args.fmus.open()?;
    let params = args
        .params
        .iter()
        .map(|p| params::parse(p, &fmus))
        .collect::<Result<Vec<_>>>()?;
    let sweep = Sweep {
        scenario,
        controller,
        params,
        mode: match args.runs {
            Some(runs) => Mode::MonteCarlo {
                runs,
                seed: args.seed,
            },
            None => Mode::Grid,
        },
        duration: args.duration,
        success: Success {
            max_rms_z: args.success_rms_z,
            max_rms_angle: args.success_rms_angle,
        },
        gains_file: args.fmus.gains_file()?,
        plant: args.fmus.plant()?,
    };
    sweep.validate()?;
    if args.shard.is_none() {
        octoftc::plots::ensure_font()?;
    }
    let gains = GainsInfo::resolve(&fmus, sweep.gains_file.as_ref())?;
    let out = OutputDir::create(&args.out, args.force)?;
    let start = std::time::Instant::now();
    let written = sweep::execute(out.path(), &fmus, &sweep, &gains, args.shard, !args.quiet)?;
    let elapsed = start.elapsed().as_secs_f64();
    let rows = written.rows;
    match (args.shard, &written.summary) {
        (Some(shard), _) => {
            let dir = out.commit()?;
            println!(
                "shard {shard}: {rows} of {} runs; wrote {} (join the shards with `octoftc merge`)",
                written.record.runs,
                dir.display()
            );
        }
        (None, summary) => {
            let dir = out.commit()?;
            if let Some(summary) = summary {
                print_summary(summary, &dir);
            }
        }
    }
    println!(
        "{rows} runs in {elapsed:.1} s on {} threads",
        rayon::current_num_threads()
    );
    Ok(())
}

fn merge(args: MergeArgs) -> Result<()> {
    if args
        .shards
        .first()
        .is_some_and(|d| octoftc::system_sweep::is_system_sweep(d))
    {
        // A system sweep's shards (checked to be one whole sweep before anything is created).
        let out = OutputDir::create(&args.out, args.force)?;
        let written = octoftc::system_sweep::merge(&args.shards, out.path())?;
        let dir = out.commit()?;
        if let Some(summary) = &written.summary {
            print_system_summary(summary, &dir);
        }
        return Ok(());
    }
    octoftc::plots::ensure_font()?;
    // The shards' records are checked before anything is created; their rows are streamed.
    let plan = sweep::MergePlan::open(&args.shards)?;
    let out = OutputDir::create(&args.out, args.force)?;
    let written = plan.write(out.path())?;
    let dir = out.commit()?;
    if let Some(summary) = &written.summary {
        print_summary(summary, &dir);
    }
    Ok(())
}

fn fmus(args: FmusArgs) -> Result<()> {
    let binaries = octoftc::system_fmus::locate(args.binaries.as_deref())?;
    let written = lipsys_fmu::package::write_fmus(&args.system, &args.gains, &binaries, &args.out)?;
    let platforms = binaries
        .iter()
        .map(|b| b.platform.fmi2_folder)
        .collect::<Vec<_>>()
        .join(", ");
    println!(
        "the FMUs of the system `{}` ({platforms}; plant GUID {}, controller GUID {}):",
        written.system, written.plant_guid, written.ftc_guid
    );
    for file in &written.files {
        println!("  {}", file.display());
    }
    Ok(())
}

/// What `run --system` and `sweep --system` share: the files, the FMUs and the base run.
struct SystemArgs<'a> {
    system: &'a std::path::Path,
    gains: &'a std::path::Path,
    binaries: Option<&'a std::path::Path>,
    fmi: Option<u8>,
    controller: Option<&'a str>,
    duration: f64,
    step: Option<f64>,
    set: &'a [String],
}

/// Generates and opens the system's FMU pair and builds the run every flight starts from:
/// the controller choice and `--set` on the FMUs' own names.
fn open_system(
    a: &SystemArgs,
) -> Result<(
    octoftc::system_run::SystemFmus,
    octoftc::system_run::SystemRun,
    lipsys::controller::Variant,
)> {
    use octoftc::system_run::{Side, SystemFmus, SystemRun};
    let name = a.controller.unwrap_or("proposed");
    let variant = lipsys::controller::Variant::ALL
        .into_iter()
        .find(|v| v.name() == name)
        .ok_or_else(|| {
            let known = lipsys::controller::Variant::ALL.map(|v| v.name());
            let hint = octorotor::names::nearest(name, &known)
                .map(|n| format!("; did you mean `{n}`?"))
                .unwrap_or_default();
            anyhow!(
                "unknown controller `{name}` for a system{hint} (known: {})",
                known.join(", ")
            )
        })?;
    let fmi = match a.fmi {
        Some(3) => FmiVersion::Fmi3,
        _ => FmiVersion::Fmi2,
    };
    let fmus = SystemFmus::generate(a.system, a.gains, a.binaries, fmi)?;
    let mut spec = SystemRun::new(a.duration, a.step.unwrap_or(fmus.system.design.step))?;
    spec.set(
        Side::Ftc,
        "controller".into(),
        octoftc::Value::Integer(variant.code()),
    );
    for text in a.set {
        let (side, name, value) = fmus.resolve_set(text)?;
        spec.set(side, name, value);
    }
    Ok((fmus, spec, variant))
}

/// `octoftc sweep --system FILE --gains GAINS`: a sweep over the system's generated FMUs.
fn sweep_system(args: SweepArgs) -> Result<()> {
    use octoftc::system_sweep::{self, SystemSweep};
    let system = args.system.as_deref().expect("--system is given");
    let gains = args.fmus.system_gains("sweeps")?;
    if let Some(jobs) = args.jobs {
        rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.max(1))
            .build_global()
            .context("setting up the worker threads")?;
    }
    let (fmus, base, variant) = open_system(&SystemArgs {
        system,
        gains,
        binaries: args.binaries.as_deref(),
        fmi: args.fmus.fmi,
        controller: Some(&args.controller),
        duration: args.duration,
        step: args.step,
        set: &args.set,
    })?;
    let params = args
        .params
        .iter()
        .map(|p| system_sweep::parse_param(p, &fmus))
        .collect::<Result<Vec<_>>>()?;
    let sweep = SystemSweep {
        base,
        controller: variant.name().to_string(),
        params,
        mode: match args.runs {
            Some(runs) => Mode::MonteCarlo {
                runs,
                seed: args.seed,
            },
            None => Mode::Grid,
        },
    };
    sweep.validate()?;
    let out = OutputDir::create(&args.out, args.force)?;
    let start = std::time::Instant::now();
    let written = system_sweep::execute(out.path(), &fmus, &sweep, (system, gains), args.shard)?;
    let elapsed = start.elapsed().as_secs_f64();
    let dir = out.commit()?;
    match (args.shard, &written.summary) {
        (Some(shard), _) => println!(
            "shard {shard}: {} of {} runs; wrote {} (join the shards with `octoftc merge`)",
            written.rows,
            written.record.runs,
            dir.display()
        ),
        (None, Some(summary)) => print_system_summary(summary, &dir),
        (None, None) => {}
    }
    println!(
        "{} runs in {elapsed:.1} s on {} threads",
        written.rows,
        rayon::current_num_threads()
    );
    Ok(())
}

fn print_system_summary(s: &octoftc::system_sweep::SystemSummary, dir: &std::path::Path) {
    println!(
        "{} runs: {} completed, {} stable, {} held the setpoint; wrote {}",
        s.runs,
        s.completed,
        s.stable,
        s.setpoint_held,
        dir.display()
    );
    for (column, worst) in &s.worst {
        println!("  worst {column}: {worst:e}");
    }
}

/// `octoftc run --system FILE --gains GAINS`: the system's generated FMUs in closed loop.
fn run_system(args: RunArgs) -> Result<()> {
    use octoftc::system_report::{Accumulator, SystemTrace};
    use octoftc::system_run::fly;
    let system = args.system.as_deref().expect("--system is given");
    let gains = args.fmus.system_gains("flies")?;
    let (fmus, spec, variant) = open_system(&SystemArgs {
        system,
        gains,
        binaries: args.binaries.as_deref(),
        fmi: args.fmus.fmi,
        controller: args.controller.as_deref(),
        duration: args.duration,
        step: args.step,
        set: &args.set,
    })?;
    let out = OutputDir::create(&args.out, args.force)?;
    let mut trace = match args.trace_every {
        0 => None,
        every => Some(SystemTrace::create(
            &out.path().join("trace.csv"),
            &fmus.system,
            every,
        )?),
    };
    let steps = spec.steps();
    let mut metrics: Option<Accumulator> = None;
    let flight = fly(&fmus, &spec, &mut |setup, s| {
        metrics
            .get_or_insert_with(|| Accumulator::new(&fmus.system, spec.duration, steps, setup))
            .push(s, setup);
        match &mut trace {
            Some(t) => t.push(s),
            None => Ok(()),
        }
    })?;
    if let Some(t) = trace {
        t.finish()?;
    }
    let metrics = metrics
        .unwrap_or_else(|| Accumulator::new(&fmus.system, spec.duration, steps, &flight.setup));
    let parameters = spec
        .plant
        .iter()
        .map(|(n, v)| (format!("plant.{n}"), v.to_string()))
        .chain(
            spec.ftc
                .iter()
                .map(|(n, v)| (format!("ftc.{n}"), v.to_string())),
        )
        .collect();
    let result = metrics.finish(
        &fmus.system,
        &flight.setup,
        &flight,
        steps,
        spec.step,
        variant.name(),
        (
            system.display().to_string(),
            gains.display().to_string(),
            fmus.plant.fmi_version().name(),
        ),
        parameters,
    );
    let text = serde_json::to_string_pretty(&result)? + "\n";
    output::write_file(out.path(), "metrics.json", text.as_bytes())?;
    metrics.figures(&fmus.system, &flight.setup, out.path())?;
    let dir = out.commit()?;
    let v = &result.verdict;
    println!(
        "{} × {}: {}{}; wrote {}",
        fmus.system.name,
        variant.name(),
        if v.stable { "stable" } else { "NOT stable" },
        v.stopped
            .as_deref()
            .map(|s| format!(" ({s})"))
            .unwrap_or_default(),
        dir.display()
    );
    Ok(())
}
