//! The speed-vs-accuracy chart of `salt bench`, drawn with plotters: one
//! panel per dimension, x = nanoseconds per evaluation (log), y = RMS error
//! (log), one labelled marker per method, the Pareto front as a line, and
//! the `noise` crate's Perlin as a vertical speed anchor.
//!
//! Text needs a TrueType font (see [`crate::plot`]).

use super::Row;
use crate::plot::ensure_font;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Errors below this are drawn here (a log axis has no 0).
const FLOOR: f64 = 1e-10;

/// The speed backend the chart uses: the GPU when it was measured.
pub fn speed_backend(rows: &[Row]) -> &'static str {
    if rows.iter().any(|r| r.backend == "gpu") {
        "gpu"
    } else {
        "interp"
    }
}

/// (method, ns, rms) of the Salt methods at `dim` on the speed backend
/// (`cell`, exact and not a gradient noise, is left to the CSV).
pub fn points(rows: &[Row], dim: usize) -> Vec<(String, f64, f64)> {
    let b = speed_backend(rows);
    rows.iter()
        .filter(|r| r.dim == dim && r.backend == b && r.method != "cell")
        .filter_map(|r| Some((r.method.clone(), r.median_ns, r.rms_error?.max(FLOOR))))
        .collect()
}

/// The Pareto front: points no other point beats in both speed and error,
/// by increasing time.
pub fn pareto(pts: &[(String, f64, f64)]) -> Vec<(String, f64, f64)> {
    let mut v = pts.to_vec();
    v.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.2.total_cmp(&b.2)));
    let mut front: Vec<(String, f64, f64)> = Vec::new();
    for p in v {
        if front.last().is_none_or(|l| p.2 < l.2) {
            front.push(p);
        }
    }
    front
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    rows: &[Row],
    dims: &[usize],
    title: &str,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let (top, body) = root.split_vertically(40);
    top.titled(title, ("sans-serif", 20)).map_err(e)?;
    let cols = if dims.len() > 1 { 2 } else { 1 };
    let rows_n = dims.len().div_ceil(cols);
    let panels = body.split_evenly((rows_n, cols));
    for (panel, &dim) in panels.iter().zip(dims) {
        let pts = points(rows, dim);
        if pts.is_empty() {
            continue;
        }
        let anchor = rows
            .iter()
            .find(|r| r.dim == dim && r.method == "noise-crate:perlin")
            .map(|r| r.median_ns);
        let fastnoise = rows
            .iter()
            .find(|r| r.dim == dim && r.method == "fastnoise-lite:perlin")
            .map(|r| r.median_ns);
        let xs = pts.iter().map(|p| p.1).chain(anchor).chain(fastnoise);
        let (xmin, xmax) = xs.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
        let (ymin, ymax) = pts
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.2), b.max(p.2)));
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("{dim}D"), ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(52)
            .build_cartesian_2d(
                (xmin / 1.6..xmax * 1.6).log_scale(),
                (ymin / 4.0..ymax * 4.0).log_scale(),
            )
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc(format!("ns per evaluation ({}, log)", speed_backend(rows)))
            .y_desc("RMS error vs f64 (log)")
            .x_label_formatter(&|v| {
                if *v >= 10.0 {
                    format!("{v:.0}")
                } else {
                    format!("{v:.2}")
                }
            })
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .label_style(("sans-serif", 11))
            .draw()
            .map_err(e)?;
        let front = pareto(&pts);
        chart
            .draw_series(LineSeries::new(
                front.iter().map(|p| (p.1, p.2)),
                RED.stroke_width(2),
            ))
            .map_err(e)?
            .label("Pareto front")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RED.stroke_width(2)));
        if let Some(a) = anchor {
            chart
                .draw_series(LineSeries::new(
                    [(a, ymin / 4.0), (a, ymax * 4.0)],
                    BLUE.stroke_width(1),
                ))
                .map_err(e)?
                .label("noise crate Perlin (CPU)")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLUE));
        }
        if let Some(a) = fastnoise {
            let green = RGBColor(0, 140, 60);
            chart
                .draw_series(LineSeries::new(
                    [(a, ymin / 4.0), (a, ymax * 4.0)],
                    green.stroke_width(1),
                ))
                .map_err(e)?
                .label("fastnoise-lite Perlin (CPU)")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], green));
        }
        chart
            .draw_series(pts.iter().map(|p| {
                EmptyElement::at((p.1, p.2))
                    + Circle::new((0, 0), 3, BLACK.filled())
                    + Text::new(
                        p.0.replace("olano:eval=", "").replace("texels=", "t"),
                        (4, -10),
                        ("sans-serif", 9),
                    )
            }))
            .map_err(e)?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 10))
            .draw()
            .map_err(e)?;
    }
    root.present().map_err(e)
}

/// Writes `speed_vs_accuracy.svg` and `.png` under `dir`; the title names
/// the device. Fails (with the reason) when no font is available.
pub fn write(dir: &std::path::Path, rows: &[Row], dims: &[usize]) -> Result<(), String> {
    ensure_font()?;
    let b = speed_backend(rows);
    let device = rows
        .iter()
        .find(|r| r.backend == b)
        .map(|r| r.device.clone())
        .unwrap_or_default();
    let title = format!("Salt noise: speed vs accuracy on {device}");
    let size = (1400, 1100);
    draw(
        SVGBackend::new(&dir.join("speed_vs_accuracy.svg"), size).into_drawing_area(),
        rows,
        dims,
        &title,
    )?;
    draw(
        BitMapBackend::new(&dir.join("speed_vs_accuracy.png"), size).into_drawing_area(),
        rows,
        dims,
        &title,
    )
}
