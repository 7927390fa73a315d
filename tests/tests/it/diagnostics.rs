//! docs/diagnostics.md against the compiler: every diagnostic code has a
//! section there, and each section's example reports its code when it is
//! compiled (`rsl`), compiled with an option (`rsl stop`, `rsl
//! explain-noise`), rendered (`rsl run`), traced (`rsl debug`) or read
//! and compiled as a RIB scene (`rib`).

use salt_compiler::diag::{Code, Diagnostic};
use salt_compiler::{compile_source, CompileOptions};
use salt_runtime::kernel::RunOptions;
use salt_runtime::scene::{Primitive, Scene};
use std::path::Path;

/// One section: its code's id and its example (the code block's info
/// string and text), if it has one.
struct Section {
    id: String,
    example: Option<(String, String)>,
}

fn sections() -> Vec<Section> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/diagnostics.md");
    let text = std::fs::read_to_string(path).unwrap();
    let mut out: Vec<Section> = Vec::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        if let Some(head) = line.strip_prefix("### ") {
            out.push(Section {
                id: head.split_whitespace().next().unwrap().to_string(),
                example: None,
            });
        } else if let Some(kind) = line.strip_prefix("```").filter(|k| !k.is_empty()) {
            let mut body = Vec::new();
            for l in lines.by_ref() {
                if l == "```" {
                    break;
                }
                body.push(l);
            }
            let section = out.last_mut().expect("an example inside a section");
            section.example = Some((kind.to_string(), body.join("\n") + "\n"));
        }
    }
    out
}

/// The codes an example reports, run as its info string says.
fn codes_of(kind: &str, src: &str) -> Vec<Code> {
    let mut opts = CompileOptions::default();
    let mode = kind.split_whitespace().nth(1).unwrap_or("");
    let language = kind.split_whitespace().next().unwrap();
    if language == "rib" {
        return rib_codes(src);
    }
    match mode {
        "stop" => opts.lower.stop = salt_compiler::stop::Stop::at(std::time::Instant::now()),
        "explain-noise" => opts.lower.explain_noise = true,
        "debug" => opts.lower.opt_level = salt_compiler::ir::opt::OptLevel::O0,
        _ => {}
    }
    let c = compile_source("example.sl", src, &opts);
    let mut codes: Vec<Code> = c.diagnostics.list.iter().map(|d| d.code).collect();
    let Some(shader) = c.shader.as_ref().filter(|_| c.ok()) else {
        return codes;
    };
    let scene = Scene::new(Primitive::Sphere);
    let run = RunOptions::default();
    match mode {
        "run" => {
            codes.extend(run.textures.warnings(&shader.kernel).iter().map(|d| d.code));
            if let Err(e) =
                salt_runtime::render::render_default(&shader.kernel, &scene, 4, 4, 1, &run)
            {
                codes.extend(e.diagnostic().map(|d| d.code));
            }
        }
        "debug" => {
            let pts = salt_runtime::render::shading_points(&scene, 8, 8, 1);
            let t = salt_runtime::debug::trace_pixel(&shader.kernel, &scene, &pts, (4, 4), &run)
                .unwrap();
            codes.extend(salt_runtime::debug::nonfinite_diagnostic(&t).map(|d: Diagnostic| d.code));
        }
        _ => {}
    }
    codes
}

/// The codes of a RIB example: read, then compiled (its shaders are the
/// standard ones).
fn rib_codes(text: &str) -> Vec<Code> {
    let dir = std::env::temp_dir().join(format!("salt-diag-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("example.rib");
    let mut sources = salt_compiler::diag::SourceMap::new();
    let (scene, diags) = salt_runtime::rib::read(&mut sources, &path.display().to_string(), text);
    let mut codes: Vec<Code> = diags.list.iter().map(|d| d.code).collect();
    if !diags.has_errors() {
        match salt_runtime::rib::render::compile_scene(scene, &path, sources, &Default::default()) {
            Ok(cs) => codes.extend(cs.warnings.list.iter().map(|d| d.code)),
            Err((_, d)) => codes.extend(d.list.iter().map(|d| d.code)),
        }
    }
    codes
}

#[test]
fn every_code_has_a_section_and_each_example_reports_its_code() {
    let sections = sections();
    for code in Code::ALL {
        assert!(
            sections.iter().any(|s| s.id == code.id()),
            "docs/diagnostics.md has no section for {} ({})",
            code.id(),
            code.name()
        );
    }
    let mut checked = 0;
    for s in &sections {
        let code = Code::ALL
            .iter()
            .find(|c| c.id() == s.id)
            .unwrap_or_else(|| panic!("section {} names no code", s.id));
        let Some((kind, src)) = &s.example else {
            assert_eq!(*code, Code::Internal, "{} has no example", s.id);
            continue;
        };
        let codes = codes_of(kind, src);
        assert!(
            codes.contains(code),
            "the example of {} reports {codes:?}:\n{src}",
            s.id
        );
        checked += 1;
    }
    assert_eq!(checked, Code::ALL.len() - 1);
}
