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

/// The series legend of every chart here, at `position`.
fn series_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())
}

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
    series_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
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

/// The period drawn for "no period up to the search's limit".
const NO_PERIOD: f64 = 2.0 * super::PERIOD_SEARCH as f64;

/// `periods.png`: left, the measured period along x, y and z of each hash
/// (bars, log; "none" at the top); right, the correlation of 1D noise
/// with its mirror image, corr(noise(x), noise(-x)), per method.
pub fn periods(
    dir: &Path,
    periods: &[(String, [Option<u32>; 3])],
    mirror: &[(String, f64)],
) -> Result<(), String> {
    ensure_font()?;
    let path = dir.join("periods.png");
    let root = BitMapBackend::new(&path, (1200, 560)).into_drawing_area();
    let e = |x: DrawingAreaErrorKind<_>| format!("{x}");
    root.fill(&WHITE).map_err(e)?;
    let (left, right) = root.split_horizontally(640);
    // Group i spans x in [i, i + 1]; ticks every half unit, named at the
    // centres.
    let names = |labels: Vec<String>| {
        move |v: &f64| {
            let centre = (v - v.floor() - 0.5).abs() < 1e-6;
            let name = labels.get(v.floor() as usize).filter(|_| centre);
            name.cloned().unwrap_or_default()
        }
    };
    let n = periods.len();
    let mut chart = ChartBuilder::on(&left)
        .caption("Measured period of each hash (3D)", ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(90)
        .build_cartesian_2d(
            0.0..n as f64,
            (30.0..NO_PERIOD * 1.8)
                .log_scale()
                .with_key_points(vec![50.0, 61.0, 100.0, 256.0, 289.0, NO_PERIOD]),
        )
        .map_err(e)?;
    let label = names(periods.iter().map(|p| p.0.clone()).collect());
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(2 * n + 1)
        .x_label_formatter(&label)
        .y_label_formatter(&|v| {
            if *v == NO_PERIOD {
                format!("none <= {}", super::PERIOD_SEARCH)
            } else {
                format!("{v:.0}")
            }
        })
        .y_desc("lattice cells")
        .draw()
        .map_err(e)?;
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        let c = COLORS[axis + 1];
        chart
            .draw_series(periods.iter().enumerate().map(|(i, (_, p))| {
                let x = i as f64 + 0.2 + 0.2 * axis as f64;
                let top = p[axis].map_or(NO_PERIOD, f64::from);
                let fill = if p[axis].is_some() {
                    c.filled()
                } else {
                    c.mix(0.35).filled()
                };
                Rectangle::new([(x, 30.0), (x + 0.18, top)], fill)
            }))
            .map_err(e)?
            .label(format!("along {name}"))
            .legend(move |(x, y)| Rectangle::new([(x, y - 4), (x + 12, y + 4)], c.filled()));
    }
    series_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    let n = mirror.len();
    let mut chart = ChartBuilder::on(&right)
        .caption("1D noise against its mirror image", ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(0.0..n as f64, -1.1..1.1)
        .map_err(e)?;
    let label = names(mirror.iter().map(|m| m.0.clone()).collect());
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(2 * n + 1)
        .x_label_formatter(&label)
        .y_label_formatter(&|v: &f64| {
            if v.abs() < 1e-9 {
                "0".into()
            } else {
                format!("{v:+.1}")
            }
        })
        .light_line_style(WHITE.mix(0.0))
        .y_desc("corr(noise(x), noise(-x))")
        .draw()
        .map_err(e)?;
    chart
        .draw_series(mirror.iter().enumerate().map(|(i, (_, c))| {
            let x = i as f64 + 0.25;
            Rectangle::new([(x, 0.0), (x + 0.5, *c)], COLORS[0].filled())
        }))
        .map_err(e)?;
    chart
        .draw_series(mirror.iter().enumerate().map(|(i, (_, c))| {
            let y = if *c < 0.0 { c - 0.07 } else { c + 0.08 };
            Text::new(format!("{c:+.3}"), (i as f64 + 0.32, y), ("sans-serif", 13))
        }))
        .map_err(e)?;
    root.present().map_err(e)
}

/// `histogram.png`: the share of values per bin of 0.1 over [-1.2, 1.2],
/// a line per method, a panel per dimension.
pub fn histogram(dir: &Path, rows: &[(String, usize, Vec<usize>)]) -> Result<(), String> {
    ensure_font()?;
    let path = dir.join("histogram.png");
    let root = BitMapBackend::new(&path, (1200, 860)).into_drawing_area();
    let e = |x: DrawingAreaErrorKind<_>| format!("{x}");
    root.fill(&WHITE).map_err(e)?;
    let (title, body) = root.split_vertically(36);
    title
        .titled(
            "Distribution of noise values (f64 reference)",
            ("sans-serif", 20),
        )
        .map_err(e)?;
    let share = |h: &[usize]| -> Vec<f64> {
        let total = h.iter().sum::<usize>().max(1) as f64;
        h.iter().map(|c| *c as f64 / total).collect()
    };
    let top = rows.iter().flat_map(|r| share(&r.2)).fold(0.0f64, f64::max);
    let mut methods: Vec<&str> = Vec::new();
    for r in rows {
        if !methods.contains(&r.0.as_str()) {
            methods.push(&r.0);
        }
    }
    for (area, dim) in body.split_evenly((2, 2)).iter().zip(1..=4) {
        let mut chart = ChartBuilder::on(area)
            .caption(format!("{dim}D"), ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(34)
            .y_label_area_size(50)
            .build_cartesian_2d(-1.2..1.2, 0.0..top * 1.1)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("value")
            .y_desc("share of points per 0.1")
            .y_label_formatter(&|v| format!("{v:.2}"))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(e)?;
        for (i, m) in methods.iter().enumerate() {
            let Some(r) = rows.iter().find(|r| r.0 == *m && r.1 == dim) else {
                continue;
            };
            let c = COLORS[i % COLORS.len()];
            let pts: Vec<(f64, f64)> = share(&r.2)
                .into_iter()
                .enumerate()
                .map(|(b, s)| (-1.2 + 0.1 * b as f64 + 0.05, s))
                .collect();
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(e)?
                .label(m.to_string())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
                });
        }
        series_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    root.present().map_err(e)
}
