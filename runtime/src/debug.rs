//! The shader debugger's engine: one shading point traced by the
//! interpreter ([`crate::interp::TraceEvent`]), formatted as text or JSON
//! with source locations, and the search for pixels whose outputs are not
//! finite (`salt debug --nan`).
//!
//! A backend mismatch is found with `salt diff` (GPU vs interpreter per
//! pixel) and then explained here, on the interpreter, which is the oracle.

use crate::interp::{Batch, Machine, Real, TraceEvent};
use crate::kernel::{RunError, RunOptions};
use crate::render::{point_id, shade_cpu, ScenePoints, ShadingPoints, Uniforms};
use salt_compiler::diag::Code;

use salt_compiler::diag::{Diagnostic, Diagnostics, SourceMap, Span};
use salt_compiler::ir::Kernel;
use serde_json::json;

/// The trace of one pixel's shading point.
pub struct PixelTrace {
    pub pixel: (usize, usize),
    pub events: Vec<TraceEvent>,
    /// Final values of the kernel's outputs.
    pub outputs: Vec<(String, Vec<f64>)>,
}

/// Why a pixel could not be traced.
#[derive(Debug)]
pub enum DebugError {
    /// The pixel is outside the image or sees no surface.
    NoSurface(String),
    Run(RunError),
}

impl std::fmt::Display for DebugError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DebugError::NoSurface(m) => f.write_str(m),
            DebugError::Run(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for DebugError {}

/// Traces the first sample of pixel (x, y) with the interpreter in f32.
pub fn trace_pixel(
    kernel: &Kernel,
    scene: &dyn Uniforms,
    pts: &ShadingPoints,
    (x, y): (usize, usize),
    opts: &RunOptions,
) -> Result<PixelTrace, DebugError> {
    if x >= pts.width || y >= pts.height {
        return Err(DebugError::NoSurface(format!(
            "pixel ({x}, {y}) is outside the {}x{} image",
            pts.width, pts.height
        )));
    }
    let pixel = y * pts.width + x;
    let i = (0..pts.hits.len())
        .find(|i| pts.pixel[*i] == pixel)
        .ok_or_else(|| DebugError::NoSurface(format!("pixel ({x}, {y}) sees no surface")))?;
    let src = ScenePoints {
        pts,
        uniforms: scene,
    };
    let inputs = crate::kernel::bind_all::<f32>(kernel, &src, i..i + 1)
        .map_err(|e| DebugError::Run(RunError::MissingInput(e.to_string())))?;
    let opts = RunOptions {
        trace: true,
        printf: true,
        ..opts.clone()
    };
    let batch = Batch {
        n: 1,
        inputs,
        point_ids: vec![point_id(pts, i)],
    };
    let res = Machine::<f32>::new(kernel, opts)
        .run(&batch)
        .map_err(DebugError::Run)?;
    let outputs = kernel
        .outputs()
        .iter()
        .zip(&res.outputs)
        .map(|(o, v)| (o.name.clone(), v.iter().map(|x| x.to_f64()).collect()))
        .collect();
    Ok(PixelTrace {
        pixel: (x, y),
        events: res.trace,
        outputs,
    })
}

/// Whether a variable is the compiler's (flags, loop counters, tangents)
/// rather than the shader writer's: such stores are not shown.
pub fn is_internal(name: &str) -> bool {
    name.starts_with("salt_") || name.contains('\'')
}

fn show(v: &[f64]) -> String {
    match v {
        [x] => fmt_num(*x),
        _ => format!(
            "({})",
            v.iter().map(|x| fmt_num(*x)).collect::<Vec<_>>().join(", ")
        ),
    }
}

fn fmt_num(x: f64) -> String {
    if x.is_finite() && x == x.trunc() && x.abs() < 1e9 {
        format!("{x}")
    } else {
        format!("{x:.6}")
    }
}

fn located(sources: &SourceMap, span: Span) -> bool {
    span != Span::default() || !sources.text(span.file).is_empty()
}

/// The events to list: all but assignments to the compiler's own
/// variables and, with a non-empty `watch`, to variables not watched.
fn shown<'t>(
    t: &'t PixelTrace,
    k: &'t Kernel,
    watch: &'t [String],
) -> impl Iterator<Item = &'t TraceEvent> {
    t.events.iter().filter(move |e| match e {
        TraceEvent::Assign { local, .. } => {
            let name = &k.locals()[*local].name;
            !is_internal(name) && (watch.is_empty() || watch.contains(name))
        }
        _ => true,
    })
}

/// One line per event, `file:line:col  what`, then the outputs. With a
/// non-empty `watch`, only assignments to those variables are listed
/// (branches and loops stay, for context).
pub fn format_text(t: &PixelTrace, k: &Kernel, sources: &SourceMap, watch: &[String]) -> String {
    let mut out = format!("pixel ({}, {})\n", t.pixel.0, t.pixel.1);
    for e in shown(t, k, watch) {
        let line = match e {
            TraceEvent::Assign {
                local,
                index,
                span,
                value,
            } => {
                let name = &k.locals()[*local].name;
                let target = match index {
                    Some(i) => format!("{name}[{i}]"),
                    None => name.clone(),
                };
                (*span, format!("{target} = {}", show(value)))
            }
            TraceEvent::Branch {
                span,
                taken,
                loop_test,
            } => (
                *span,
                format!(
                    "{} ({}) -> {taken}",
                    if *loop_test { "loop test" } else { "if" },
                    sources.snippet(*span).trim()
                ),
            ),
            TraceEvent::Loop { span, iterations } => (
                *span,
                format!(
                    "loop ran {iterations} time{}",
                    if *iterations == 1 { "" } else { "s" }
                ),
            ),
            TraceEvent::NonFinite { span, value } => (
                *span,
                format!(
                    "first non-finite value: {} = {}",
                    sources.snippet(*span).trim(),
                    show(value)
                ),
            ),
            TraceEvent::Print(text) => (Span::default(), format!("printf: {text}")),
            TraceEvent::Truncated { limit } => (
                Span::default(),
                format!("... the trace stops here, after {limit} events"),
            ),
        };
        let loc = if located(sources, line.0) {
            sources.location(line.0)
        } else {
            "<prologue>".into()
        };
        out.push_str(&format!("{loc:<28} {}\n", line.1));
    }
    out.push_str("outputs:\n");
    for (name, v) in &t.outputs {
        out.push_str(&format!("  {name} = {}\n", show(v)));
    }
    out
}

/// The same trace as JSON: `{pixel, events: [{kind, file, line, col, ...}], outputs}`.
pub fn to_json(t: &PixelTrace, k: &Kernel, sources: &SourceMap, watch: &[String]) -> String {
    let at = |span: Span| {
        let (line, col) = sources.line_col(span);
        json!({"file": sources.name(span.file), "line": line, "col": col})
    };
    let mut events = Vec::new();
    for e in shown(t, k, watch) {
        let mut v = match e {
            TraceEvent::Assign {
                local,
                index,
                span,
                value,
            } => {
                let name = &k.locals()[*local].name;
                let mut v = at(*span);
                v["kind"] = json!("assign");
                v["name"] = json!(name);
                v["index"] = json!(index);
                v["value"] = nums(value);
                v
            }
            TraceEvent::Branch {
                span,
                taken,
                loop_test,
            } => {
                let mut v = at(*span);
                v["kind"] = json!(if *loop_test { "loop_test" } else { "branch" });
                v["taken"] = json!(taken);
                v
            }
            TraceEvent::Loop { span, iterations } => {
                let mut v = at(*span);
                v["kind"] = json!("loop");
                v["iterations"] = json!(iterations);
                v
            }
            TraceEvent::NonFinite { span, value } => {
                let mut v = at(*span);
                v["kind"] = json!("nonfinite");
                v["value"] = nums(value);
                v
            }
            TraceEvent::Print(text) => json!({"kind": "printf", "text": text}),
            TraceEvent::Truncated { limit } => json!({"kind": "truncated", "limit": limit}),
        };
        if let Some(o) = v.as_object_mut() {
            o.retain(|_, x| !x.is_null());
        }
        events.push(v);
    }
    let outputs: serde_json::Map<String, serde_json::Value> = t
        .outputs
        .iter()
        .map(|(n, v)| (n.clone(), nums(v)))
        .collect();
    serde_json::to_string_pretty(&json!({
        "pixel": [t.pixel.0, t.pixel.1],
        "events": events,
        "outputs": outputs,
    }))
    .unwrap_or_default()
}

/// Numbers for JSON: finite ones as numbers, others as "NaN", "inf", "-inf".
fn nums(v: &[f64]) -> serde_json::Value {
    v.iter()
        .map(|x| {
            if x.is_finite() {
                json!(x)
            } else {
                json!(x.to_string())
            }
        })
        .collect()
}

/// The pixels (x, y) of the points' window whose resolved color or alpha
/// is NaN or infinite, in raster order.
pub fn nonfinite_pixels(
    kernel: &Kernel,
    scene: &dyn Uniforms,
    pts: &ShadingPoints,
    opts: &RunOptions,
) -> Result<Vec<(usize, usize)>, RunError> {
    let (img, _) = shade_cpu::<f32>(kernel, scene, pts, opts)?;
    Ok(pts
        .window
        .pixels(pts.width)
        .zip(&img.rgba)
        .filter(|(_, p)| p.iter().any(|c| !c.is_finite()))
        .map(|((x, y, _), _)| (x, y))
        .collect())
}

/// The first non-finite value of a trace as a diagnostic at the
/// expression that computed it.
pub fn nonfinite_diagnostic(t: &PixelTrace) -> Option<Diagnostic> {
    t.events.iter().find_map(|e| match e {
        TraceEvent::NonFinite { span, value } => Some(
            Diagnostic::warning(
                Code::NonFinite,
                *span,
                format!(
                    "the first non-finite value at pixel ({}, {}) appears here",
                    t.pixel.0, t.pixel.1
                ),
            )
            .with_label(format!("this is {}", show(value))),
        ),
        _ => None,
    })
}

/// [`nonfinite_diagnostic`] rendered against `sources`.
pub fn explain_nonfinite(t: &PixelTrace, sources: &SourceMap) -> Option<String> {
    let mut ds = Diagnostics::default();
    ds.push(nonfinite_diagnostic(t)?);
    Some(ds.render(sources))
}
