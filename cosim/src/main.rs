//! `flexarm-cosim run [SCENARIO] --actuator A.fmu --arm B.fmu --out DIR`: co-simulates any FMU
//! pair that honours the contract, writes the results CSV and the paper's four figures.

use clap::{Parser, Subcommand};
use cosim::{plots, Error, Fmus, Results, Scenario, Scheme};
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

#[derive(Subcommand)]
enum Command {
    /// Runs a scenario through the two FMUs.
    Run {
        /// Scenario file (TOML); default: the paper's experiment (scenarios/paper.toml).
        scenario: Option<PathBuf>,
        /// The PneumaticActuator FMU (or any FMU honouring its contract).
        #[arg(long, default_value = "dist/PneumaticActuator.fmu")]
        actuator: PathBuf,
        /// The FlexibleArm FMU (or any FMU honouring its contract).
        #[arg(long, default_value = "dist/FlexibleArm.fmu")]
        arm: PathBuf,
        /// Output folder for the CSV and the PNGs.
        #[arg(long, default_value = "dist")]
        out: PathBuf,
        /// Coupling scheme, overriding the scenario's: gauss-seidel, gauss-seidel-admittance,
        /// jacobi, jacobi-admittance, iterative.
        #[arg(long)]
        scheme: Option<Scheme>,
        /// Macro step in s, overriding the scenario's.
        #[arg(long)]
        step: Option<f64>,
        /// Skip the PNG figures.
        #[arg(long)]
        no_plots: bool,
    },
}

fn main() -> ExitCode {
    let Command::Run {
        scenario,
        actuator,
        arm,
        out,
        scheme,
        step,
        no_plots,
    } = Cli::parse().command;
    let outcome = (|| -> Result<(), Error> {
        let mut scenario = match &scenario {
            Some(path) => Scenario::from_file(path)?,
            None => Scenario::paper(),
        };
        if let Some(h) = step {
            scenario = scenario.with_macro_step(h)?;
        }
        let scheme = scheme.unwrap_or(scenario.scheme);
        for (what, path) in [("actuator", &actuator), ("arm", &arm)] {
            if !path.is_file() {
                return Err(Error::Io(format!(
                    "{what} FMU {} not found (build it with `bash scripts/build.sh`)",
                    path.display()
                )));
            }
        }
        let fmus = Fmus::open(&actuator, &arm)?;
        std::fs::create_dir_all(&out).map_err(|e| Error::Io(format!("{}: {e}", out.display())))?;
        let results = simulate(&scenario, &fmus, scheme);
        save(&results, &scenario, &out, !no_plots)?;
        results.error.map_or(Ok(()), Err)
    })();
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("flexarm-cosim: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn simulate(scenario: &Scenario, fmus: &Fmus, scheme: Scheme) -> Results {
    let bar =
        ProgressBar::with_draw_target(Some(scenario.steps() as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} steps, t = {msg} s, eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let h = scenario.macro_step;
    let results = cosim::run_with_progress(scenario, fmus, scheme, &mut |t| {
        bar.set_position((t / h).round() as u64);
        bar.set_message(format!("{t:.3}"));
    });
    bar.finish_and_clear();
    let s = results.stats;
    eprintln!(
        "flexarm-cosim: {} ({}): {} steps to t = {:.3} s in {:.2} s wall ({:.1}x real time){}",
        scenario.description,
        scheme.name(),
        s.steps,
        s.steps as f64 * h,
        s.wall_time,
        s.steps as f64 * h / s.wall_time.max(1e-12),
        if s.unconverged > 0 {
            format!(", {} steps not converged", s.unconverged)
        } else {
            String::new()
        }
    );
    results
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
