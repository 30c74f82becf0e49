//! The time series of a run, kept column by column; written as CSV. A run that failed keeps what
//! it computed up to the failure, with the error beside it.

use crate::error::{Error, Result};
use std::io::Write;
use std::path::Path;

/// Cost of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stats {
    /// Macro steps completed.
    pub steps: usize,
    /// `fmi2DoStep` calls of each FMU (more than `steps` when the scheme retries steps).
    pub fmu_steps: usize,
    /// Steps of the adaptive scheme rolled back and retried (tolerance, discard, contact).
    pub rollbacks: usize,
    /// Steps of the adaptive scheme accepted above the tolerance: at `min_step`, or where a
    /// shorter retry did not halve the error ratio.
    pub forced: usize,
    /// Smallest and largest macro step taken, s.
    pub min_step: f64,
    pub max_step: f64,
    /// Wall time of the time loop, s.
    pub wall_time: f64,
}

/// The run's own estimate of its coupling error: the power bond's energy residual per step
/// (the energy the actuator says crossed the bond against the arm's rod.work increment).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ErrorEstimate {
    /// Residual of the last step, J.
    pub last: f64,
    /// The last step's length, s.
    pub last_step: f64,
    /// Sum over all steps, J.
    pub sum: f64,
    /// Largest residual of one step, J.
    pub largest: f64,
    /// Largest rod.force residual of one step (adaptive scheme: the actuator stepped again
    /// along the arm's path against the force the arm was given), N.
    pub force: f64,
}

impl ErrorEstimate {
    /// Books one step of `h` with residual `e`.
    pub fn add(&mut self, h: f64, e: f64) {
        self.last = e;
        self.last_step = h;
        self.sum += e;
        self.largest = self.largest.max(e);
    }
}

/// What a run produced: `time`, `valve.command`, then `actuator.<output>` and `arm.<output>`
/// for every Real output of each FMU, then the master's columns (`coupling::MASTER_COLUMNS`),
/// sampled at every communication point.
#[derive(Debug, Default)]
pub struct Results {
    pub columns: Vec<String>,
    pub data: Vec<Vec<f64>>,
    pub stats: Stats,
    pub estimate: ErrorEstimate,
    /// Set when the run stopped early; `data` holds everything up to the failure.
    pub error: Option<Error>,
}

impl Results {
    /// Empty series with these columns.
    pub fn new(columns: Vec<String>) -> Self {
        let data = vec![Vec::new(); columns.len()];
        Results {
            columns,
            data,
            ..Default::default()
        }
    }

    /// Appends one sample (one value per column).
    pub fn push(&mut self, row: &[f64]) {
        for (c, v) in self.data.iter_mut().zip(row) {
            c.push(*v);
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.data.first().map_or(0, Vec::len)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The series called `name` (e.g. `arm.base.angle`).
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(&self.data[i])
    }

    /// Like `column`, an error naming the column when it is missing.
    pub fn require(&self, name: &str) -> Result<&[f64]> {
        self.column(name)
            .ok_or_else(|| Error::NoColumn(name.to_string()))
    }

    /// Writes CSV: a header of column names, one row per sample, full precision.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        let io = |source| Error::Write {
            path: path.to_path_buf(),
            source,
        };
        let file = std::fs::File::create(path).map_err(io)?;
        let mut w = std::io::BufWriter::new(file);
        writeln!(w, "{}", self.columns.join(",")).map_err(io)?;
        for i in 0..self.len() {
            for (k, c) in self.data.iter().enumerate() {
                let sep = if k == 0 { "" } else { "," };
                write!(w, "{sep}{}", c[i]).map_err(io)?;
            }
            writeln!(w).map_err(io)?;
        }
        w.flush().map_err(io)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_every_value_exactly() {
        let mut r = Results::new(vec!["time".into(), "x".into()]);
        r.push(&[0.0, 1.0 / 3.0]);
        r.push(&[0.001, -2.5e-300]);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        r.write_csv(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "time,x");
        let back: Vec<f64> = lines[1..]
            .iter()
            .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
            .collect();
        assert_eq!(back, r.column("x").unwrap());
        assert!(r.require("y").unwrap_err().to_string().contains("`y`"));
    }
}
