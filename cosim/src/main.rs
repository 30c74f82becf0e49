//! `flexarm-cosim`: co-simulates any FMU pair that honours the contract (`run`), identifies the
//! modal coordinates from strain-gauge records (`identify`), and tabulates the coupling error
//! of every scheme against the monolithic reference (`coupling-error`).

use clap::{Parser, Subcommand};
use cosim::{accuracy, identify, plots, Error, Fmus, Results, Scenario, Scheme};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    version,
    about = "Co-simulation master for the pneumatic flexible arm (FMI 2.0)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The two FMUs, as every FMU-driving subcommand takes them.
#[derive(clap::Args)]
struct FmuPaths {
    /// The PneumaticActuator FMU (or any FMU honouring its contract).
    #[arg(long, default_value = "dist/PneumaticActuator.fmu")]
    actuator: PathBuf,
    /// The FlexibleArm FMU (or any FMU honouring its contract).
    #[arg(long, default_value = "dist/FlexibleArm.fmu")]
    arm: PathBuf,
}

#[derive(Subcommand)]
enum Command {
    /// Runs a scenario through the two FMUs.
    Run {
        /// Scenario file (TOML); default: the paper's experiment (scenarios/paper.toml).
        scenario: Option<PathBuf>,
        #[command(flatten)]
        fmus: FmuPaths,
        /// Output folder for the CSV and the PNGs.
        #[arg(long, default_value = "dist")]
        out: PathBuf,
        /// Coupling scheme, overriding the scenario's: gauss-seidel, gauss-seidel-admittance,
        /// gauss-seidel-arm-first, gauss-seidel-arm-first-admittance, jacobi,
        /// jacobi-admittance, jacobi-extrapolated-admittance, jacobi-interpolated-admittance,
        /// adaptive (variable steps, bounds and tolerances in the scenario's
        /// `[adaptive]`; `--step` is then its first step).
        #[arg(long)]
        scheme: Option<Scheme>,
        /// Macro step in s, overriding the scenario's.
        #[arg(long)]
        step: Option<f64>,
        /// Skip the PNG figures.
        #[arg(long)]
        no_plots: bool,
    },
    /// Identifies q_r(t) from the eight strain channels by least squares (paper eq. 48) and
    /// rebuilds the tip vibration (eq. 2).
    Identify {
        /// CSV with a `time` column and `strain[1]` … `strain[8]` (other columns ignored).
        input: PathBuf,
        /// Output CSV: `time`, `q[1]` … `q[n]`, `tip.deflection`.
        #[arg(long)]
        out: PathBuf,
        /// Number of modes n identified (at most 8, the number of gauges).
        #[arg(long, default_value_t = 4)]
        modes: usize,
    },
    /// Runs every scheme at macro steps 0.1 to 20 ms, and the adaptive one at three force
    /// tolerances, and tabulates the error against the monolithic reference (markdown).
    CouplingError {
        /// Scenario file (TOML); default: the paper's experiment.
        scenario: Option<PathBuf>,
        #[command(flatten)]
        fmus: FmuPaths,
        /// Write the page here; `-` for standard output.
        #[arg(long, default_value = accuracy::RESULTS_PAGE)]
        out: PathBuf,
        /// Only these macro steps, in ms (comma-separated; default: 0.1 to 20).
        #[arg(long, value_delimiter = ',')]
        steps: Vec<f64>,
        /// Only these schemes (comma-separated; default: all).
        #[arg(long, value_delimiter = ',')]
        schemes: Vec<Scheme>,
    },
}

fn main() -> ExitCode {
    let outcome = match Cli::parse().command {
        Command::Run {
            scenario,
            fmus,
            out,
            scheme,
            step,
            no_plots,
        } => run(scenario.as_deref(), &fmus, &out, scheme, step, !no_plots),
        Command::Identify { input, out, modes } => identify::identify_csv(&input, &out, modes),
        Command::CouplingError {
            scenario,
            fmus,
            out,
            steps,
            schemes,
        } => {
            let steps: Vec<f64> = match steps.is_empty() {
                true => accuracy::MACRO_STEPS.to_vec(),
                false => steps.iter().map(|ms| ms * 1e-3).collect(),
            };
            let schemes = match schemes.is_empty() {
                true => Scheme::all(),
                false => schemes,
            };
            coupling_error(scenario.as_deref(), &fmus, &out, &steps, &schemes)
        }
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("flexarm-cosim: error: {}", cosim::report(&e));
            ExitCode::FAILURE
        }
    }
}

/// The scenario file, or the paper's experiment.
fn load_scenario(path: Option<&Path>) -> Result<Scenario, Error> {
    path.map_or_else(|| Ok(Scenario::paper()), Scenario::from_file)
}

/// Both FMUs, with a hint to build them when one is missing.
fn open_fmus(paths: &FmuPaths) -> Result<Fmus, Error> {
    for (role, path) in [("actuator", &paths.actuator), ("arm", &paths.arm)] {
        if !path.is_file() {
            return Err(Error::FmuNotFound {
                role,
                path: path.clone(),
            });
        }
    }
    Fmus::open(&paths.actuator, &paths.arm)
}

/// `run`: one co-simulation, its CSV and figures.
fn run(
    scenario: Option<&Path>,
    paths: &FmuPaths,
    out: &Path,
    scheme: Option<Scheme>,
    step: Option<f64>,
    figures: bool,
) -> Result<(), Error> {
    let mut scenario = load_scenario(scenario)?;
    if let Some(h) = step {
        scenario = scenario.with_macro_step(h)?;
    }
    let scheme = scheme.unwrap_or(scenario.scheme);
    let fmus = open_fmus(paths)?;
    std::fs::create_dir_all(out).map_err(|source| Error::CreateDir {
        path: out.to_path_buf(),
        source,
    })?;
    let results = simulate(&scenario, &fmus, scheme);
    save(&results, &scenario, out, figures)?;
    results.error.map_or(Ok(()), Err)
}

/// `coupling-error`: the schemes at the macro steps (default: all, [`accuracy::MACRO_STEPS`])
/// against the reference, as a markdown page.
fn coupling_error(
    scenario: Option<&Path>,
    paths: &FmuPaths,
    out: &Path,
    steps: &[f64],
    schemes: &[Scheme],
) -> Result<(), Error> {
    let scenario = load_scenario(scenario)?;
    let fmus = open_fmus(paths)?;
    let clock = std::time::Instant::now();
    let reference = accuracy::reference_for(&scenario)?;
    eprintln!(
        "flexarm-cosim: reference in {:.2} s wall",
        clock.elapsed().as_secs_f64()
    );
    let (rows, adaptive_rows) =
        accuracy::all_rows(&scenario, &fmus, steps, schemes, &reference, &mut |row| {
            eprintln!(
                "flexarm-cosim: {} at {} ms: {:.2} s wall",
                row.scheme.name(),
                row.macro_step * 1e3,
                row.stats.wall_time
            )
        })?;
    let floor = accuracy::timing::floor(&scenario, &reference)?;
    let page = accuracy::page(&scenario, &rows, &adaptive_rows, &floor, &reference);
    if out == Path::new("-") {
        print!("{page}");
        return Ok(());
    }
    if let Some(folder) = out.parent() {
        std::fs::create_dir_all(folder).map_err(|source| Error::CreateDir {
            path: folder.to_path_buf(),
            source,
        })?;
    }
    std::fs::write(out, page).map_err(|source| Error::Write {
        path: out.to_path_buf(),
        source,
    })?;
    eprintln!("flexarm-cosim: wrote {}", out.display());
    Ok(())
}

fn simulate(scenario: &Scenario, fmus: &Fmus, scheme: Scheme) -> Results {
    let ms = |t: f64| (t * 1e3).round() as u64;
    let bar =
        ProgressBar::with_draw_target(Some(ms(scenario.stop_time)), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:40} t = {msg} s, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let results = cosim::run_with_progress(scenario, fmus, scheme, &mut |t| {
        bar.set_position(ms(t));
        bar.set_message(format!("{t:.3}"));
    });
    bar.finish_and_clear();
    eprintln!("flexarm-cosim: {}", summary(scenario, scheme, &results));
    results
}

/// The run in one line: what ran, how far, at what cost, and its own error estimate.
fn summary(scenario: &Scenario, scheme: Scheme, results: &Results) -> String {
    let (s, e) = (results.stats, results.estimate);
    let reached = results
        .column("time")
        .and_then(|t| t.last().copied())
        .unwrap_or(0.0);
    let mut line = format!(
        "{} ({}): {} steps to t = {reached:.3} s in {:.3} s wall ({:.1}x real time)",
        scenario.description,
        scheme.name(),
        s.steps,
        s.wall_time,
        reached / s.wall_time.max(1e-12),
    );
    if scheme == Scheme::Adaptive {
        line += &format!(
            ", macro step {:.2e} s mean ({:.2e} to {:.2e}), {} rollbacks",
            reached / s.steps.max(1) as f64,
            s.min_step,
            s.max_step,
            s.rollbacks
        );
        if s.forced > 0 {
            line += &format!(", {} steps accepted above tolerance", s.forced);
        }
    }
    line += &format!(
        "; error estimate: bond energy residual {:.3e} J in all ({:.3e} J at most per step)",
        e.sum, e.largest
    );
    if scheme == Scheme::Adaptive {
        line += &format!(", rod.force residual {:.3} N at most", e.force);
    }
    line
}

/// Writes what there is (also after a failure), saying where.
fn save(results: &Results, scenario: &Scenario, out: &Path, figures: bool) -> Result<(), Error> {
    let csv = out.join(&scenario.output.csv);
    results.write_csv(&csv)?;
    let partial = if results.error.is_some() {
        " (partial)"
    } else {
        ""
    };
    eprintln!("flexarm-cosim: wrote {}{partial}", csv.display());
    if figures && !results.is_empty() {
        for png in plots::paper_figures(results, out, &scenario.output.plots)? {
            eprintln!("flexarm-cosim: wrote {}{partial}", png.display());
        }
    }
    Ok(())
}
