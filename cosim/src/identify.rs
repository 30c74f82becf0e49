//! Strain-gauge identification of paper III-B: the modal coordinates q_r(t) from the eight
//! gauge strains by least squares over eq. 48, and the tip vibration rebuilt by eq. 2.
//!
//! Eq. 48 at gauge i (outer surface of the +v side, h = -D/2, the FlexibleArm's `strain[i]`):
//! `strain_i = -(D/2) sum_r psi_r''(x_i) q_r`, i.e. `s = G q` with the 8 x n matrix
//! `G_ir = -(D/2) psi_r''(x_i)`. With n <= 8 and G of full column rank the least-squares
//! solution is `q = G^+ s`; `G^+` comes from one SVD at construction, so each sample costs one
//! small matrix-vector product. Then `v(L) = sum_r psi_r(L) q_r` (eq. 2). The modes are the
//! FlexibleArm's own ([`physics::arm::FlexibleBar`]), so the q_r are directly comparable to
//! its `arm.q[r]`.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector, SVector};
use physics::arm::modes::ModeShapes;
use physics::arm::outputs::GAUGES;
use physics::arm::types::Parameters;
use physics::arm::FlexibleBar;
use std::fmt::Write as _;
use std::path::Path;

/// Smallest ratio of the smallest to the largest singular value of G: below it the gauges do
/// not separate the modes (e.g. two gauges at one place, or a gauge where all curvatures
/// vanish), and the least-squares problem is ill-posed.
pub const MIN_SINGULAR_RATIO: f64 = 1e-8;
/// Name of the time column in the input and output CSV.
pub const TIME_COLUMN: &str = "time";

/// The least-squares inverse of eq. 48 and the tip row of eq. 2 for one arm and gauge set.
#[derive(Clone, Debug)]
pub struct StrainIdentification {
    /// G^+, n x 8.
    pseudo_inverse: DMatrix<f64>,
    /// psi_r(L).
    tip: DVector<f64>,
    /// Largest over smallest singular value of G.
    condition: f64,
}

/// One identified sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Identified {
    /// q_1..q_n (m).
    pub q: Vec<f64>,
    /// v(L) (m), eq. 2.
    pub tip_deflection: f64,
}

impl StrainIdentification {
    /// G from the arm's modes (`arm.modes` of them) at its gauge positions (m from the root).
    pub fn new(params: &Parameters) -> Result<Self> {
        let bar = FlexibleBar::new(params)?;
        let (l, gauges) = (params.arm.length, &params.gauge.position);
        if let Some((i, x)) = gauges
            .iter()
            .enumerate()
            .find(|(_, x)| !(x.is_finite() && (0.0..=l).contains(*x)))
        {
            return Err(Error::GaugeOffArm {
                gauge: i + 1,
                position: *x,
                length: l,
            });
        }
        let n = bar.modes.count();
        let half_d = params.arm.outer_diameter / 2.0;
        let g = DMatrix::from_fn(GAUGES, n, |i, r| {
            -half_d * bar.modes.eval(r, gauges[i]).curvature
        });
        let svd = g.svd(true, true);
        let (max, min) = (svd.singular_values.max(), svd.singular_values.min());
        // NaN singular values fail this test too.
        if min.is_nan() || min <= MIN_SINGULAR_RATIO * max {
            return Err(Error::GaugesInseparable { modes: n, max, min });
        }
        let pseudo_inverse = svd
            .pseudo_inverse(0.0)
            .expect("U and V were computed and the threshold is not negative");
        let tip = DVector::from_fn(n, |r, _| bar.modes.eval(r, l).value);
        Ok(Self {
            pseudo_inverse,
            tip,
            condition: max / min,
        })
    }

    /// With the FlexibleArm declaration's start values, `modes` modes.
    pub fn with_defaults(modes: usize) -> Result<Self> {
        let mut params = Parameters::default();
        params.arm.modes = i32::try_from(modes).unwrap_or(i32::MAX);
        Self::new(&params)
    }

    /// Number of modes n.
    pub fn modes(&self) -> usize {
        self.tip.len()
    }

    /// Condition number of G (how much strain noise is amplified into q).
    pub fn condition_number(&self) -> f64 {
        self.condition
    }

    /// Standard deviation of each identified q_r for independent strain noise of standard
    /// deviation `sigma` on every gauge: sigma times the norm of row r of G^+.
    pub fn noise_gain(&self, sigma: f64) -> Vec<f64> {
        self.pseudo_inverse
            .row_iter()
            .map(|row| sigma * row.norm())
            .collect()
    }

    /// q = G^+ s and v(L) of eq. 2.
    pub fn identify(&self, strain: &[f64; GAUGES]) -> Identified {
        let q = &self.pseudo_inverse * SVector::<f64, GAUGES>::from(*strain);
        Identified {
            tip_deflection: self.tip.dot(&q),
            q: q.iter().copied().collect(),
        }
    }
}

/// A time series of gauge strains as read from CSV.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StrainSeries {
    pub time: Vec<f64>,
    pub strain: Vec<[f64; GAUGES]>,
}

/// Column name of gauge i (0-based): `strain[i+1]`, the FlexibleArm's output name.
fn strain_column(i: usize) -> String {
    format!("strain[{}]", i + 1)
}

/// Parses CSV text with a header naming `time` and `strain[1]` … `strain[8]` (any order,
/// other columns ignored, names optionally in double quotes). Empty lines are skipped.
pub fn parse_strain_csv(text: &str) -> Result<StrainSeries> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or(Error::EmptyStrainCsv)?;
    let names: Vec<&str> = header
        .split(',')
        .map(|c| c.trim().trim_matches('"'))
        .collect();
    let find = |name: &str| {
        names
            .iter()
            .position(|c| *c == name)
            .ok_or_else(|| Error::NoStrainColumn(name.to_string()))
    };
    let time_col = find(TIME_COLUMN)?;
    let strain_cols: Vec<usize> = (0..GAUGES)
        .map(|i| find(&strain_column(i)))
        .collect::<Result<_>>()?;
    let mut series = StrainSeries::default();
    for (index, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let value = |col: usize| -> Result<f64> {
            let cell = cells.get(col).ok_or(Error::MissingCell {
                line: index + 1,
                cells: cells.len(),
                column: col + 1,
            })?;
            cell.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| Error::NotANumber {
                    line: index + 1,
                    cell: cell.to_string(),
                })
        };
        series.time.push(value(time_col)?);
        let mut s = [0.0; GAUGES];
        for (slot, &col) in s.iter_mut().zip(&strain_cols) {
            *slot = value(col)?;
        }
        series.strain.push(s);
    }
    Ok(series)
}

/// The identified series as CSV: `time,q[1],…,q[n],tip.deflection`.
pub fn identified_csv(ident: &StrainIdentification, series: &StrainSeries) -> String {
    let mut out = String::from(TIME_COLUMN);
    for r in 1..=ident.modes() {
        let _ = write!(out, ",q[{r}]");
    }
    out.push_str(",tip.deflection\n");
    for (t, s) in series.time.iter().zip(&series.strain) {
        let id = ident.identify(s);
        let _ = write!(out, "{t}");
        for q in &id.q {
            let _ = write!(out, ",{q}");
        }
        let _ = writeln!(out, ",{}", id.tip_deflection);
    }
    out
}

/// The CLI's `identify`: reads `input` (columns `time`, `strain[1]` … `strain[8]`), identifies
/// `modes` modal coordinates with the FlexibleArm's default parameters and gauge positions,
/// and writes `output` (`time,q[1],…,q[n],tip.deflection`).
pub fn identify_csv(input: &Path, output: &Path, modes: usize) -> Result<()> {
    let ident = StrainIdentification::with_defaults(modes)?;
    let text = std::fs::read_to_string(input).map_err(|source| Error::Read {
        path: input.to_path_buf(),
        source,
    })?;
    let series = parse_strain_csv(&text).map_err(|e| Error::StrainFile {
        path: input.to_path_buf(),
        source: Box::new(e),
    })?;
    std::fs::write(output, identified_csv(&ident, &series)).map_err(|source| Error::Write {
        path: output.to_path_buf(),
        source,
    })
}
