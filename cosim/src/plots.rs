//! The paper's Figs. 6-9 as PNGs (plotters, bitmap backend). Text is drawn with DejaVu Sans
//! shipped inside the `dejavu` crate through plotters' `ab_glyph` feature: no system fonts,
//! no fontconfig or freetype.

use crate::error::{Error, Result};
use crate::results::Results;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::{Path, PathBuf};
use std::sync::Once;

const SIZE: (u32, u32) = (900, 540);
const FONT: &str = "sans-serif";
const RAD_TO_DEG: f64 = 180.0 / std::f64::consts::PI;
const PA_TO_MPA: f64 = 1e-6;
const M_TO_MM: f64 = 1e3;

/// One curve: legend, results column, scale to the plotted unit, colour.
struct Curve {
    label: &'static str,
    column: &'static str,
    scale: f64,
    color: RGBColor,
}

/// One figure of the paper.
struct Figure {
    file: &'static str,
    caption: &'static str,
    y_label: &'static str,
    curves: &'static [Curve],
}

const FIGURES: [Figure; 4] = [
    Figure {
        file: "fig6_base_position",
        caption: "Fig. 6. Flexible arm base position",
        y_label: "base angle θ6 [deg]",
        curves: &[Curve {
            label: "base.angle",
            column: "arm.base.angle",
            scale: RAD_TO_DEG,
            color: BLUE,
        }],
    },
    Figure {
        file: "fig7_port_pressures",
        caption: "Fig. 7. Cylinder ports pressure",
        y_label: "pressure [MPa abs]",
        curves: &[
            Curve {
                label: "port 1 (cap side)",
                column: "actuator.chamber1.pressure",
                scale: PA_TO_MPA,
                color: BLUE,
            },
            Curve {
                label: "port 2 (rod side)",
                column: "actuator.chamber2.pressure",
                scale: PA_TO_MPA,
                color: RED,
            },
        ],
    },
    Figure {
        file: "fig8_rod_force",
        caption: "Fig. 8. Piston rod force",
        y_label: "rod force [N]",
        curves: &[Curve {
            label: "rod.force",
            column: "actuator.rod.force",
            scale: 1.0,
            color: BLUE,
        }],
    },
    Figure {
        file: "fig9_tip_vibration",
        caption: "Fig. 9. Flexible arm free end vibration",
        y_label: "tip deflection v(L, t) [mm]",
        curves: &[Curve {
            label: "tip.deflection",
            column: "arm.tip.deflection",
            scale: M_TO_MM,
            color: BLUE,
        }],
    },
];

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is a valid TrueType file shipped in the `dejavu` crate.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
    });
}

/// Writes `<prefix>_fig6_base_position.png` ... `<prefix>_fig9_tip_vibration.png` into `out`.
pub fn paper_figures(results: &Results, out: &Path, prefix: &str) -> Result<Vec<PathBuf>> {
    register_font();
    FIGURES
        .iter()
        .map(|f| {
            let path = out.join(format!("{prefix}_{}.png", f.file));
            draw(results, f, &path)?;
            Ok(path)
        })
        .collect()
}

/// The range of the curves with 5 % margin (and a minimal span, so a flat line shows).
fn range(series: &[Vec<f64>]) -> (f64, f64) {
    let (lo, hi) = series
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let span = (hi - lo).max(1e-9 * hi.abs().max(1.0));
    (lo - 0.05 * span, hi + 0.05 * span)
}

fn draw(results: &Results, fig: &Figure, path: &Path) -> Result<()> {
    let plot = |e: DrawingAreaErrorKind<_>| Error::Plot {
        path: path.to_path_buf(),
        source: Box::new(e),
    };
    let time = results.require("time")?;
    let series: Vec<Vec<f64>> = fig
        .curves
        .iter()
        .map(|c| {
            Ok(results
                .require(c.column)?
                .iter()
                .map(|v| v * c.scale)
                .collect())
        })
        .collect::<Result<_>>()?;
    let (y0, y1) = range(&series);
    let t1 = time.last().copied().unwrap_or(1.0).max(1e-9);
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(plot)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(fig.caption, (FONT, 24))
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..t1, y0..y1)
        .map_err(plot)?;
    chart
        .configure_mesh()
        .x_desc("time [s]")
        .y_desc(fig.y_label)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .draw()
        .map_err(plot)?;
    for (curve, ys) in fig.curves.iter().zip(&series) {
        let color = curve.color;
        chart
            .draw_series(LineSeries::new(
                time.iter().copied().zip(ys.iter().copied()),
                color.stroke_width(2),
            ))
            .map_err(plot)?
            .label(curve.label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font((FONT, 16))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(plot)?;
    root.present().map_err(plot)
}
