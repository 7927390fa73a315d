//! The charts of `salt bench`, drawn with plotters. Both read the same
//! way: the colour is the noise family (the preset a method starts from),
//! the marker is the evaluation (circle: arithmetic; square: factored
//! texture, texels read exactly; triangle: the texture unit's filter), a
//! hollow marker is a hash or gradient variant of its family, and only
//! the Pareto front is labelled (`salt bench` prints it too).
//!
//! - `speed_vs_accuracy`: a panel per dimension, nanoseconds per
//!   evaluation (log) against the RMS error against the method's own f64
//!   formula (log). The peers compute other functions, so they have no
//!   error here: they are vertical lines at their speed.
//! - `speed_vs_quality`: 3D, speed against what the stability studies
//!   measure ([`Quality`]): spectral power above the band limit,
//!   anisotropy and period, with the peers as points among Salt's methods.
//!
//! Speeds are of one device: Salt's CPU backend on every core when it was
//! measured (the peers' device), else the GPU, else the interpreter.
//! Text needs a TrueType font (see [`crate::plot`]).

use super::{Row, ONE_THREAD};
use crate::plot::ensure_font;
use crate::stability::{Quality, PERIOD_SEARCH};
use plotters::coord::Shift;
use plotters::prelude::*;
use salt_compiler::noise::spec::{Eval, Spec};

/// Errors below this are drawn here (a log axis has no 0).
const FLOOR: f64 = 1e-10;

/// The accuracy chart's size in pixels.
pub const ACCURACY_SIZE: (u32, u32) = (1400, 1100);
/// The quality chart's size in pixels.
pub const QUALITY_SIZE: (u32, u32) = (1500, 620);

/// The Pareto front's colour.
const FRONT: RGBColor = RGBColor(220, 30, 30);

/// The speed backend the charts use: Salt's CPU backend when it was
/// measured (on the cores the peers use), else the GPU, else the
/// interpreter.
pub fn speed_backend(rows: &[Row]) -> &'static str {
    ["cpu", "gpu"]
        .into_iter()
        .find(|b| rows.iter().any(|r| r.backend == *b))
        .unwrap_or("interp")
}

/// Whether `r` is a row of the charts' speed figures (Salt's methods on
/// the speed backend, the peers natively; every core, not one thread).
fn timed_here(r: &Row, backend: &str) -> bool {
    let salt = r.max_error.is_some();
    r.device != ONE_THREAD
        && if salt {
            r.backend == backend
        } else {
            r.backend == "native"
        }
}

/// (method, ns, rms) of the Salt methods at `dim` on the speed backend
/// (`cell`, exact and not a gradient noise, is left to the CSV).
pub fn points(rows: &[Row], dim: usize) -> Vec<(String, f64, f64)> {
    let b = speed_backend(rows);
    rows.iter()
        .filter(|r| r.dim == dim && r.method != "cell" && timed_here(r, b))
        .filter_map(|r| Some((r.method.clone(), r.median_ns, r.rms_error?.max(FLOOR))))
        .collect()
}

/// (method, ns, quality) of every 3D method with a quality figure, the
/// peers included, on the speed backend.
pub fn quality_points(rows: &[Row]) -> Vec<(String, f64, Quality)> {
    let b = speed_backend(rows);
    rows.iter()
        .filter(|r| r.dim == 3 && r.method != "cell" && timed_here(r, b))
        .filter_map(|r| Some((r.method.clone(), r.median_ns, r.quality?)))
        .collect()
}

/// The Pareto front: points no other point beats in both speed and error,
/// by increasing time.
pub fn pareto(pts: &[(String, f64, f64)]) -> Vec<(String, f64, f64)> {
    pareto_by(pts, |y| y)
}

/// The Pareto front when `badness(y)` is what lower is better of.
fn pareto_by(pts: &[(String, f64, f64)], badness: impl Fn(f64) -> f64) -> Vec<(String, f64, f64)> {
    let mut v = pts.to_vec();
    v.sort_by(|a, b| {
        a.1.total_cmp(&b.1)
            .then(badness(a.2).total_cmp(&badness(b.2)))
    });
    let mut front: Vec<(String, f64, f64)> = Vec::new();
    for p in v {
        if front.last().is_none_or(|l| badness(p.2) < badness(l.2)) {
            front.push(p);
        }
    }
    front
}

/// A marker's outline.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Shape {
    Circle,
    Square,
    Triangle,
    Cross,
}

/// How one method is drawn.
#[derive(Clone, Copy)]
struct Style {
    color: RGBColor,
    shape: Shape,
    filled: bool,
}

/// The families, by the preset a method's name starts from, and the
/// peers; in legend order.
const FAMILIES: &[(&str, &str, RGBColor)] = &[
    ("value", "value noise", RGBColor(230, 125, 0)),
    ("perlin85", "Perlin 1985", RGBColor(130, 60, 175)),
    ("perlin02", "Perlin 2002", RGBColor(20, 90, 210)),
    ("olano", "Olano 2005", RGBColor(0, 150, 100)),
    ("noise-crate", "noise crate (f64)", RGBColor(90, 90, 90)),
    (
        "fastnoise-lite",
        "fastnoise-lite (f32)",
        RGBColor(150, 90, 40),
    ),
];

/// Where the peers start in [`FAMILIES`].
const PEERS: usize = 4;

fn family_color(method: &str) -> RGBColor {
    let base = method.split(':').next().unwrap_or(method);
    let base = match base {
        "value-cubic" => "value",
        "olano-texture" => "olano",
        b => b,
    };
    FAMILIES.iter().find(|f| f.0 == base).map_or(BLACK, |f| f.2)
}

fn style(method: &str) -> Style {
    let color = family_color(method);
    match Spec::parse(method) {
        Ok(spec) => Style {
            color,
            shape: match spec.eval {
                Eval::Alu => Shape::Circle,
                Eval::TextureExact => Shape::Square,
                Eval::TextureHardware => Shape::Triangle,
            },
            filled: !(method.contains("hash=") || method.contains("gradient=")),
        },
        // A peer library.
        Err(_) => Style {
            color,
            shape: Shape::Cross,
            filled: true,
        },
    }
}

/// The name a label shows.
fn short(method: &str) -> String {
    method
        .replace("noise-crate:", "noise crate ")
        .replace("fastnoise-lite:", "fastnoise-lite ")
        .replace("eval=", "")
        .replace("texels=", "t")
        .replace([':', ';', '='], " ")
}

type DrawResult = Result<(), String>;

fn err<E: std::error::Error + Send + Sync>(x: DrawingAreaErrorKind<E>) -> String {
    x.to_string()
}

/// Draws a marker at pixel `at` of `area`.
fn mark<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    s: Style,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let line = ShapeStyle {
        color: s.color.to_rgba(),
        filled: false,
        stroke_width: 2,
    };
    let fill = ShapeStyle {
        filled: s.filled,
        ..line
    };
    match s.shape {
        Shape::Circle => area.draw(&Circle::new((x, y), 4, fill)),
        Shape::Square => area.draw(&Rectangle::new([(x - 4, y - 4), (x + 4, y + 4)], fill)),
        Shape::Triangle => {
            let corners = vec![(x, y - 5), (x + 5, y + 4), (x - 5, y + 4), (x, y - 5)];
            if s.filled {
                area.draw(&Polygon::new(corners, fill))
            } else {
                area.draw(&PathElement::new(corners, line))
            }
        }
        Shape::Cross => area.draw(&Cross::new((x, y), 5, line)),
    }
    .map_err(err)
}

/// Ticks for a log axis over `lo..hi`: decades when it spans many,
/// 1-2-5 when a few, finer when less than about one.
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let decades = (hi / lo).log10();
    let mantissas: &[f64] = if decades > 3.0 {
        &[1.0]
    } else if decades > 1.2 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 7.0]
    };
    let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    (e0..=e1)
        .flat_map(|e| mantissas.iter().map(move |m| m * 10f64.powi(e)))
        .filter(|v| (lo..=hi).contains(v))
        .collect()
}

fn format_ns(v: &f64) -> String {
    if *v >= 10.0 {
        format!("{v:.0}")
    } else if *v >= 1.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// A vertical line across a panel at a peer's speed (its legend entry is in
/// the strip above the panels).
struct SpeedLine {
    ns: f64,
    color: RGBColor,
}

/// One scatter panel: methods at (ns, y), the front by `badness`
/// labelled, optional horizontal reference lines (value, label) and
/// vertical speed lines.
struct Panel<'a> {
    caption: String,
    x_desc: String,
    y_desc: &'a str,
    pts: Vec<(String, f64, f64)>,
    y_log: bool,
    badness: &'a dyn Fn(f64) -> f64,
    y_format: &'a dyn Fn(&f64) -> String,
    references: Vec<(f64, String)>,
    speeds: Vec<SpeedLine>,
}

fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let xs = p
        .pts
        .iter()
        .map(|q| q.1)
        .chain(p.speeds.iter().map(|s| s.ns));
    let (xmin, xmax) = xs.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    let ys = p
        .pts
        .iter()
        .map(|q| q.2)
        .chain(p.references.iter().map(|r| r.0));
    let (ymin, ymax) = ys.fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
    let (x0, x1) = (xmin / 1.4, xmax * 1.6);
    let (y0, y1) = if p.y_log {
        (ymin / 3.0, ymax * 3.0)
    } else {
        let pad = (ymax - ymin).max(0.05) * 0.12;
        (ymin - pad, ymax + pad)
    };
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(&p.caption, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(38)
        .y_label_area_size(56);
    let x = (x0..x1).log_scale().with_key_points(log_ticks(x0, x1));
    // The two y axes differ in type; everything after building is shared.
    macro_rules! finish {
        ($y:expr) => {{
            let mut chart = builder.build_cartesian_2d(x, $y).map_err(err)?;
            chart
                .configure_mesh()
                .x_desc(p.x_desc.as_str())
                .y_desc(p.y_desc)
                .x_label_formatter(&format_ns)
                .y_label_formatter(p.y_format)
                .label_style(("sans-serif", 12))
                .bold_line_style(BLACK.mix(0.12))
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(err)?;
            for (y, label) in &p.references {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(x0, *y), (x1, *y)],
                        6,
                        4,
                        BLACK.mix(0.5).stroke_width(1),
                    ))
                    .map_err(err)?;
                // At the right end, where the fastest methods are not.
                let style = ("sans-serif", 11).into_font().color(&BLACK.mix(0.7));
                let (w, _) = root.estimate_text_size(label, &style).map_err(err)?;
                let (px, py) = chart.backend_coord(&(x1, *y));
                root.draw(&Text::new(
                    label.clone(),
                    (px - w as i32 - 4, py - 14),
                    style,
                ))
                .map_err(err)?;
            }
            for s in &p.speeds {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(s.ns, y0), (s.ns, y1)],
                        8,
                        4,
                        s.color.stroke_width(2),
                    ))
                    .map_err(err)?;
            }
            let front = pareto_by(&p.pts, p.badness);
            chart
                .draw_series(LineSeries::new(
                    front.iter().map(|q| (q.1, q.2)),
                    FRONT.stroke_width(2),
                ))
                .map_err(err)?;
            for q in &p.pts {
                mark(root, chart.backend_coord(&(q.1, q.2)), style(&q.0))?;
            }
            // Each label takes the first place beside its marker that
            // no earlier label covers.
            let font: TextStyle = ("sans-serif", 12).into();
            let mut taken: Vec<(i32, i32, i32, i32)> = Vec::new();
            for q in &front {
                let text = short(&q.0);
                let (w, h) = root.estimate_text_size(&text, &font).map_err(err)?;
                let (w, h) = (w as i32, h as i32);
                let (px, py) = chart.backend_coord(&(q.1, q.2));
                let places = [
                    (7, -h - 4),
                    (7, 4),
                    (-w - 7, -h - 4),
                    (-w - 7, 4),
                    (7, -2 * h - 8),
                    (7, h + 8),
                ];
                let free = |(dx, dy): (i32, i32)| {
                    let (x, y) = (px + dx, py + dy);
                    taken
                        .iter()
                        .all(|t| x + w <= t.0 || x >= t.2 || y + h <= t.1 || y >= t.3)
                };
                let (dx, dy) = places.into_iter().find(|d| free(*d)).unwrap_or(places[0]);
                let (x, y) = (px + dx, py + dy);
                taken.push((x, y, x + w, y + h));
                root.draw(&Text::new(text, (x, y), font.clone()))
                    .map_err(err)?;
            }
        }};
    }
    if p.y_log {
        finish!((y0..y1).log_scale().with_key_points(log_ticks(y0, y1)))
    } else {
        finish!(y0..y1)
    }
    Ok(())
}

/// The legend strip shared by a chart's panels: families, evaluations,
/// the front and, on the accuracy chart, the peers' lines.
fn legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, peer_lines: bool) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let font: TextStyle = ("sans-serif", 13).into();
    let mut x = 16;
    let mut y = 12;
    let item = |x: &mut i32, y: i32, draw: &dyn Fn((i32, i32)) -> DrawResult, text: &str| {
        draw((*x + 6, y))?;
        area.draw(&Text::new(text.to_string(), (*x + 18, y - 7), font.clone()))
            .map_err(err)?;
        let (w, _) = area.estimate_text_size(text, &font).map_err(err)?;
        *x += 18 + w as i32 + 22;
        Ok::<(), String>(())
    };
    for (_, name, color) in FAMILIES[..PEERS].iter() {
        let s = Style {
            color: *color,
            shape: Shape::Circle,
            filled: true,
        };
        item(&mut x, y, &|at| mark(area, at, s), name)?;
    }
    let grey = RGBColor(60, 60, 60);
    for (shape, name) in [
        (Shape::Circle, "arithmetic"),
        (Shape::Square, "texture, exact reads"),
        (Shape::Triangle, "texture, hardware filter"),
    ] {
        let s = Style {
            color: grey,
            shape,
            filled: true,
        };
        item(&mut x, y, &|at| mark(area, at, s), name)?;
    }
    let hollow = Style {
        color: grey,
        shape: Shape::Circle,
        filled: false,
    };
    item(
        &mut x,
        y,
        &|at| mark(area, at, hollow),
        "hash or gradient variant",
    )?;
    x = 16;
    y += 22;
    let line = |color: RGBColor, dashed: bool| {
        move |(px, py): (i32, i32)| -> DrawResult {
            let pts = if dashed {
                vec![(px - 8, py), (px - 2, py), (px + 2, py), (px + 8, py)]
            } else {
                vec![(px - 8, py), (px + 8, py)]
            };
            for seg in pts.chunks(2) {
                area.draw(&PathElement::new(seg.to_vec(), color.stroke_width(2)))
                    .map_err(err)?;
            }
            Ok(())
        }
    };
    item(&mut x, y, &line(FRONT, false), "Pareto front (labelled)")?;
    if peer_lines {
        for (_, name, color) in &FAMILIES[PEERS..] {
            let text = format!("{name} Perlin, CPU: accuracy not comparable (another function)");
            item(&mut x, y, &line(*color, true), &text)?;
        }
    } else {
        for (_, name, color) in &FAMILIES[PEERS..] {
            let s = Style {
                color: *color,
                shape: Shape::Cross,
                filled: true,
            };
            item(&mut x, y, &|at| mark(area, at, s), name)?;
        }
    }
    Ok(())
}

fn device_of(rows: &[Row]) -> String {
    let b = speed_backend(rows);
    let device = rows
        .iter()
        .find(|r| r.backend == b && r.device != ONE_THREAD)
        .map(|r| r.device.clone())
        .unwrap_or_default();
    match b {
        "cpu" => format!("Salt's CPU backend, {device}"),
        "gpu" => device,
        _ => format!("Salt's interpreter, {device}"),
    }
}

fn draw_accuracy<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    rows: &[Row],
    dims: &[usize],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let (top, body) = root.split_vertically(90);
    let (title, strip) = top.split_vertically(40);
    let name = format!("Salt noise: speed vs accuracy ({})", device_of(rows));
    title.titled(&name, ("sans-serif", 20)).map_err(err)?;
    legend(&strip, true)?;
    let cols = if dims.len() > 1 { 2 } else { 1 };
    let panels = body.split_evenly((dims.len().div_ceil(cols), cols));
    let b = speed_backend(rows);
    for (area, &dim) in panels.iter().zip(dims) {
        let pts = points(rows, dim);
        if pts.is_empty() {
            continue;
        }
        let speeds = FAMILIES[PEERS..]
            .iter()
            .filter_map(|(family, _, color)| {
                let peer = format!("{family}:perlin");
                rows.iter()
                    .find(|r| r.dim == dim && r.method == peer && timed_here(r, b))
                    .map(|r| SpeedLine {
                        ns: r.median_ns,
                        color: *color,
                    })
            })
            .collect();
        let panel = Panel {
            caption: format!("{dim}D"),
            x_desc: format!("ns per evaluation ({b}, log)"),
            y_desc: "RMS error vs its f64 formula (log)",
            pts,
            y_log: true,
            badness: &|y| y,
            y_format: &|v| format!("{v:.0e}"),
            references: Vec::new(),
            speeds,
        };
        draw_panel(&root, area, &panel)?;
    }
    root.present().map_err(err)
}

/// Where a method without a period up to [`PERIOD_SEARCH`] is drawn.
const NO_PERIOD: f64 = 2.0 * PERIOD_SEARCH as f64;

fn draw_quality<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, rows: &[Row]) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let (top, body) = root.split_vertically(90);
    let (title, strip) = top.split_vertically(40);
    let name = format!(
        "Salt noise 3D: speed vs quality ({}; spectrum of a 2D slice, period along x)",
        device_of(rows)
    );
    title.titled(&name, ("sans-serif", 20)).map_err(err)?;
    legend(&strip, false)?;
    let q = quality_points(rows);
    if q.is_empty() {
        return root.present().map_err(err);
    }
    let b = speed_backend(rows);
    let with = |f: fn(&Quality) -> f64| -> Vec<(String, f64, f64)> {
        q.iter().map(|(m, ns, q)| (m.clone(), *ns, f(q))).collect()
    };
    let x_desc = format!("ns per evaluation ({b}, log)");
    let panels = body.split_evenly((1, 3));
    let power = Panel {
        caption: "power outside 0.25-1 cycles per unit (lower is better)".into(),
        x_desc: x_desc.clone(),
        y_desc: "share of the spectrum's power (log)",
        pts: with(|q| q.out_of_band().max(1e-6)),
        y_log: true,
        badness: &|y| y,
        y_format: &|v| format!("{v:.3}"),
        references: Vec::new(),
        speeds: Vec::new(),
    };
    let anisotropy = Panel {
        caption: "anisotropy (1 is isotropic)".into(),
        x_desc: x_desc.clone(),
        y_desc: "power near axes / near diagonals",
        pts: with(|q| q.anisotropy),
        y_log: false,
        badness: &|y: f64| y.ln().abs(),
        y_format: &|v| format!("{v:.2}"),
        references: vec![(1.0, "isotropic".into())],
        speeds: Vec::new(),
    };
    let period = Panel {
        caption: "period along x (longer is better)".into(),
        x_desc,
        y_desc: "lattice cells (log)",
        pts: with(|q| q.period.map_or(NO_PERIOD, f64::from)),
        y_log: true,
        badness: &|y| -y,
        y_format: &|v| format!("{v:.0}"),
        references: vec![(NO_PERIOD, format!("none up to {PERIOD_SEARCH}"))],
        speeds: Vec::new(),
    };
    for (area, panel) in panels.iter().zip([power, anisotropy, period]) {
        draw_panel(&root, area, &panel)?;
    }
    root.present().map_err(err)
}

/// Writes `speed_vs_accuracy` and (with 3D rows) `speed_vs_quality`, as
/// `.svg` and `.png`, under `dir`. Fails (with the reason) when no font
/// is available.
pub fn write(dir: &std::path::Path, rows: &[Row], dims: &[usize]) -> Result<(), String> {
    ensure_font()?;
    let path = |name: &str| dir.join(name);
    draw_accuracy(
        SVGBackend::new(&path("speed_vs_accuracy.svg"), ACCURACY_SIZE).into_drawing_area(),
        rows,
        dims,
    )?;
    draw_accuracy(
        BitMapBackend::new(&path("speed_vs_accuracy.png"), ACCURACY_SIZE).into_drawing_area(),
        rows,
        dims,
    )?;
    if dims.contains(&3) {
        draw_quality(
            SVGBackend::new(&path("speed_vs_quality.svg"), QUALITY_SIZE).into_drawing_area(),
            rows,
        )?;
        draw_quality(
            BitMapBackend::new(&path("speed_vs_quality.png"), QUALITY_SIZE).into_drawing_area(),
            rows,
        )?;
    }
    Ok(())
}
