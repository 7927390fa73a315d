//! Charts of the stability studies (plotters, log axes; see
//! [`crate::plot`] for the font).

use super::{MagnitudeRow, TextureRow};
use crate::plot::ensure_font;
use plotters::prelude::*;
use std::path::Path;

const COLORS: [RGBColor; 8] = [
    RGBColor(228, 26, 28),
    RGBColor(55, 126, 184),
    RGBColor(77, 175, 74),
    RGBColor(152, 78, 163),
    RGBColor(255, 127, 0),
    RGBColor(166, 86, 40),
    RGBColor(247, 129, 191),
    RGBColor(90, 90, 90),
];

/// One line: label, points, thin (a variant), color index.
type Series = (String, Vec<(f64, f64)>, bool, usize);

/// A log-log line chart.
fn lines(
    path: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Series],
    band: Option<(f64, f64)>,
) -> Result<(), String> {
    ensure_font()?;
    let root = BitMapBackend::new(path, (1000, 700)).into_drawing_area();
    let e = |x: DrawingAreaErrorKind<_>| format!("{x}");
    root.fill(&WHITE).map_err(e)?;
    let all = series.iter().flat_map(|s| s.1.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in all {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(y.max(1e-12));
        y1 = y1.max(*y);
    }
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(
            (x0 / 1.2..x1 * 1.2).log_scale(),
            (y0 / 3.0..y1 * 3.0).log_scale(),
        )
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&|v| {
            if *v >= 100.0 {
                format!("{v:.0e}")
            } else if *v >= 1.0 {
                format!("{v:.0}")
            } else {
                format!("{v:.2}")
            }
        })
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(e)?;
    if let Some((a, b)) = band {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a, y0 / 3.0), (b, y1 * 3.0)],
                RGBColor(255, 230, 150).mix(0.5).filled(),
            )))
            .map_err(e)?
            .label("the paper's 3-4 texels per unit")
            .legend(|(x, y)| {
                Rectangle::new(
                    [(x, y - 4), (x + 16, y + 4)],
                    RGBColor(255, 230, 150).filled(),
                )
            });
    }
    for (label, pts, dashed, color) in series {
        let c = COLORS[color % COLORS.len()];
        let c = if *dashed { c.mix(0.6) } else { c.mix(1.0) };
        let pts: Vec<(f64, f64)> = pts.iter().map(|(x, y)| (*x, y.max(1e-12))).collect();
        let style = c.stroke_width(if *dashed { 1 } else { 2 });
        chart
            .draw_series(LineSeries::new(pts.clone(), style))
            .map_err(e)?
            .label(label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], style));
        chart
            .draw_series(pts.iter().map(|p| Circle::new(*p, 2, c.filled())))
            .map_err(e)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    root.present().map_err(e)
}

/// `magnitude.png`: RMS error against |p|, each method plain (solid) and
/// reduced by its period (thin).
pub fn magnitude(dir: &Path, rows: &[MagnitudeRow], methods: &[&str]) -> Result<(), String> {
    let mut series = Vec::new();
    for (i, m) in methods.iter().enumerate() {
        for mitigated in [false, true] {
            let pts: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.method == *m && r.backend == "interp" && r.mitigated == mitigated)
                .map(|r| (r.magnitude, r.rms))
                .collect();
            if !pts.is_empty() {
                let label = if mitigated {
                    format!("{m}, reduced by its period")
                } else {
                    m.to_string()
                };
                series.push((label, pts, mitigated, i));
            }
        }
    }
    lines(
        &dir.join("magnitude.png"),
        "f32 noise error as coordinates grow (3D, interpreter = GPU arithmetic)",
        "|p| (coordinates in [m, 2m))",
        "RMS error vs f64",
        &series,
        None,
    )
}

/// `texture_rate.png`: RMS error of the factored texture against texels
/// per lattice unit.
pub fn texture_rate(dir: &Path, rows: &[TextureRow]) -> Result<(), String> {
    let series: Vec<Series> = ["exact", "filtered", "filtered-8bit", "gpu-filtered"]
        .iter()
        .enumerate()
        .map(|(i, mode)| {
            (
                format!("olano texture, {mode}"),
                rows.iter()
                    .filter(|r| r.mode == *mode)
                    .map(|r| (r.texels as f64, r.rms))
                    .collect(),
                false,
                i,
            )
        })
        .collect();
    lines(
        &dir.join("texture_rate.png"),
        "Olano's factored texture against his exact noise (3D)",
        "texels per lattice unit",
        "RMS error",
        &series,
        Some((3.0, 4.0)),
    )
}

/// `spectrum.png`: radially averaged power spectra, one line per method.
pub fn spectrum(dir: &Path, spectra: &[(String, Vec<(f64, f64)>)]) -> Result<(), String> {
    let series: Vec<Series> = spectra
        .iter()
        .enumerate()
        .map(|(i, (m, s))| (m.clone(), s.clone(), false, i))
        .collect();
    lines(
        &dir.join("spectrum.png"),
        "Radially averaged power spectrum of a 2D slice (3D noise)",
        "frequency (cycles per lattice unit)",
        "power",
        &series,
        None,
    )
}
