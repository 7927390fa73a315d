//! The debugger (`salt_runtime::debug`, `salt debug`): pixel traces of the
//! shaders in `tests/debug/` against committed snapshots (`NAME.trace`;
//! `SALT_BLESS=1` rewrites them) and against the interpreter's own values,
//! and `--nan` finding planted non-finite values at their line and column.

use salt_compiler::compile_source;
use salt_compiler::ir::opt::OptLevel;
use salt_runtime::debug::{self, PixelTrace};
use salt_runtime::interp::TraceEvent;
use salt_runtime::kernel::RunOptions;
use salt_runtime::render::{shade_cpu, shading_points};
use salt_runtime::scene::{Primitive, Scene};
use salt_tests::options_at;
use std::path::Path;

const SIZE: usize = 32;

fn compile(path: &Path) -> salt_compiler::Compilation {
    let text = std::fs::read_to_string(path).unwrap();
    // A name relative to the tests crate (the working directory of its
    // tests) keeps the snapshots independent of the checkout; includes
    // are found beside it.
    let name = format!("debug/{}", path.file_name().unwrap().to_string_lossy());
    // The debugger traces the kernel as lowered (`salt debug` is -O0).
    let c = compile_source(&name, &text, &options_at(OptLevel::O0));
    assert!(c.ok(), "{}", c.render_diagnostics());
    c
}

fn trace(c: &salt_compiler::Compilation, pixel: (usize, usize)) -> PixelTrace {
    let k = &c.shader.as_ref().unwrap().kernel;
    let scene = Scene::new(Primitive::Plane);
    let pts = shading_points(&scene, SIZE, SIZE, 1);
    debug::trace_pixel(k, &scene, &pts, pixel, &RunOptions::default()).unwrap()
}

/// Each traced pixel: the snapshot matches, the trace's outputs are the
/// values a normal interpreter render gives that pixel, and each output's
/// last traced assignment holds its final value.
#[test]
fn traces_match_snapshots_and_the_interpreter() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("debug");
    let bless = std::env::var_os("SALT_BLESS").is_some();
    let scene = Scene::new(Primitive::Plane);
    let pts = shading_points(&scene, SIZE, SIZE, 1);
    let mut n = 0;
    for name in ["branches", "loops", "includes"] {
        let path = dir.join(format!("{name}.sl"));
        let c = compile(&path);
        let k = &c.shader.as_ref().unwrap().kernel;
        let (img, _) = shade_cpu::<f32>(k, &scene, &pts, &RunOptions::default()).unwrap();
        let mut text = String::new();
        for pixel in [(4, 16), (13, 16), (28, 16)] {
            let t = trace(&c, pixel);
            let ci = &t.outputs.iter().find(|(n, _)| n == "Ci").unwrap().1;
            let px = img.rgba[pixel.1 * SIZE + pixel.0];
            for ch in 0..3 {
                assert_eq!(ci[ch] as f32, px[ch], "{name} {pixel:?}: Ci[{ch}]");
            }
            for (out, value) in &t.outputs {
                let last = t.events.iter().rev().find_map(|e| match e {
                    TraceEvent::Assign { local, value, .. } if &k.locals()[*local].name == out => {
                        Some(value)
                    }
                    _ => None,
                });
                assert_eq!(last, Some(value), "{name} {pixel:?}: last store to {out}");
            }
            text.push_str(&debug::format_text(&t, k, &c.sources, &[]));
        }
        if name == "includes" {
            assert!(text.contains("debug/stripes.h:5:"), "{text}");
        }
        if name == "loops" {
            assert!(text.contains("loop ran"), "{text}");
        }
        let snap = dir.join(format!("{name}.trace"));
        if bless {
            std::fs::write(&snap, &text).unwrap();
        } else {
            let want = std::fs::read_to_string(&snap).unwrap_or_default();
            for (i, (g, w)) in text.lines().zip(want.lines()).enumerate() {
                assert_eq!(
                    g,
                    w,
                    "{}: line {} differs (SALT_BLESS=1 to accept)",
                    snap.display(),
                    i + 1
                );
            }
            assert_eq!(
                text.lines().count(),
                want.lines().count(),
                "{}",
                snap.display()
            );
        }
        n += 1;
    }
    assert_eq!(n, 3);
}

#[test]
fn watch_limits_assignments_and_json_has_the_same_events() {
    let c = compile(&Path::new(env!("CARGO_MANIFEST_DIR")).join("debug/loops.sl"));
    let k = &c.shader.as_ref().unwrap().kernel;
    let t = trace(&c, (13, 16));
    let watched = debug::format_text(&t, k, &c.sources, &["sum".into()]);
    let assigns: Vec<&str> = watched.lines().filter(|l| l.contains(" = ")).collect();
    assert!(
        assigns
            .iter()
            .all(|l| l.contains("sum =") || l.starts_with("  ")),
        "{watched}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&debug::to_json(&t, k, &c.sources, &["sum".into()])).unwrap();
    let events = json["events"].as_array().unwrap();
    let sums = events.iter().filter(|e| e["name"] == "sum").count();
    assert_eq!(
        sums,
        watched.lines().filter(|l| l.contains("sum =")).count()
    );
    assert!(events.iter().any(|e| e["kind"] == "loop" && e["line"] == 5));
}

/// `--nan`: the first non-finite value of the first bad pixel is reported
/// at the planted expression.
#[test]
fn nan_search_finds_the_planted_expression() {
    for (expr, col) in [
        ("sqrt(-b)", 13),
        ("(b - b) / (b - b)", 13),
        ("log(b - b)", 13),
    ] {
        let src = format!(
            "surface nan() {{\n    float a = s * 2;\n    float b = a - 1;\n    if (b > 0.5)\n        a = {expr};\n    Ci = color(a, b, 0);\n    Oi = 1;\n}}\n"
        );
        let c = compile_source("nan.sl", &src, &options_at(OptLevel::O0));
        let k = &c.shader.as_ref().unwrap().kernel;
        let scene = Scene::new(Primitive::Plane);
        let pts = shading_points(&scene, SIZE, SIZE, 1);
        let bad = debug::nonfinite_pixels(k, &scene, &pts, &RunOptions::default()).unwrap();
        // b > 0.5 where s > 0.75: the right quarter of the plane.
        assert!(
            !bad.is_empty() && bad.iter().all(|(x, _)| *x >= SIZE * 3 / 4 - 1),
            "{expr}"
        );
        let t = debug::trace_pixel(k, &scene, &pts, bad[0], &RunOptions::default()).unwrap();
        let span = t
            .events
            .iter()
            .find_map(|e| match e {
                TraceEvent::NonFinite { span, .. } => Some(*span),
                _ => None,
            })
            .unwrap_or_else(|| panic!("{expr}: no non-finite event"));
        let (line, c0) = c.sources.line_col(span);
        assert_eq!((line, c0), (5, col), "{expr}");
        let msg = debug::explain_nonfinite(&t, &c.sources).unwrap();
        assert!(msg.contains("nan.sl:5:13"), "{msg}");
    }
}
