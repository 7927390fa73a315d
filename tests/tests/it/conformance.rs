//! The conformance suite: every `tests/conformance/*.sl` states its own
//! expectation in header comments and runs in every execution mode (the
//! interpreter in f32 and in f64, the native CPU backend at one lane and
//! at four, with x86-64's instructions and with the portable paths that
//! other hosts take), compiled at `-O0` and at `-O2`, which must give the
//! same bits (the CPU backend the f32 interpreter's).
//!
//! - `// expect: NAME = v1 [v2 v3]` — after shading the centre of the
//!   default plane, output NAME (a global like `Ci` or an output
//!   parameter) has these values (tolerance 1e-5).
//! - `// error: LINE:COL: message` — compilation fails with a diagnostic
//!   at that position whose message starts with `message`.
//! - `// warning: LINE:COL: message` — compilation succeeds with such a
//!   warning (with `expect:` lines for the values).
//! - `// gpu-refuses: TEXT` — the GPU backend refuses the kernel with a
//!   message containing TEXT (`gpu::conformance_values_on_the_gpu`
//!   checks it; the values are checked here).

use salt_compiler::diag::Severity;
use salt_compiler::{compile_source, CompileOptions};
use salt_runtime::cpu::{CpuKernel, Isa, Lanes};
use salt_runtime::interp::{self, Batch, Real};
use salt_runtime::kernel::bind_all;
use salt_runtime::kernel::RunOptions;
use salt_runtime::render::ScenePoints;
use salt_runtime::scene::{Primitive, Scene};
use salt_tests::{centre_points, expectations, options_at, value_bits64, Expect, LEVELS};
use std::path::Path;

/// The kernel's inputs at the four points around the default plane's
/// centre.
fn centre_inputs<R: Real>(
    k: &salt_compiler::ir::Kernel,
) -> Result<Vec<interp::InputData<R>>, String> {
    let scene = Scene::new(Primitive::Plane);
    let pts = centre_points(&scene);
    let src = ScenePoints {
        pts: &pts,
        uniforms: &scene,
    };
    bind_all::<R>(k, &src, 0..4).map_err(|e| e.to_string())
}

fn run_mode<R: Real>(
    k: &salt_compiler::ir::Kernel,
    name: &str,
    want: &[f64],
    file: &str,
    mode: &str,
) -> Result<Vec<u64>, String> {
    let inputs = centre_inputs::<R>(k)?;
    let batch = Batch {
        n: 4,
        inputs,
        point_ids: vec![0, 1, 2, 3],
    };
    let res = interp::run(k, &batch, &RunOptions::default())
        .map_err(|e| format!("{file} ({mode}): {e}"))?;
    let o = k
        .outputs()
        .iter()
        .position(|o| o.name == name)
        .ok_or_else(|| format!("{file}: no output `{name}`"))?;
    let got: Vec<f64> = (0..want.len())
        .map(|c| res.outputs[o][c * 4].to_f64())
        .collect();
    for (g, w) in got.iter().zip(want) {
        if (g - w).abs() > 1e-5 * w.abs().max(1.0) {
            return Err(format!(
                "{file} ({mode}): {name} = {got:?}, expected {want:?}"
            ));
        }
    }
    Ok(got.iter().map(|g| value_bits64(*g)).collect())
}

/// Output `name` (its first `width` components, at lane 0) on the native
/// CPU backend, as bits of f32 widened to f64 (what `run_mode` returns).
fn run_native(
    k: &salt_compiler::ir::Kernel,
    name: &str,
    width: usize,
    file: &str,
    lanes: Lanes,
    isa: Isa,
) -> Result<Vec<u64>, String> {
    let inputs = centre_inputs::<f32>(k)?;
    let native = CpuKernel::compile_with(k, lanes, isa).map_err(|e| format!("{file}: {e}"))?;
    let out = native
        .run(&inputs, &[0, 1, 2, 3], 4, &RunOptions::default())
        .map_err(|e| format!("{file} (cpu, {lanes:?}, {isa:?}): {e}"))?;
    let mut first = 0;
    for o in k.outputs() {
        if o.name == name {
            return Ok((0..width)
                .map(|c| value_bits64(f64::from(out[(first + c) * 4])))
                .collect());
        }
        first += o.ty.width();
    }
    Err(format!("{file}: no output `{name}`"))
}

/// Whether `c` reports a diagnostic of `severity` at `at` (line, column)
/// whose message starts with `message`.
fn reported(
    c: &salt_compiler::Compilation,
    severity: Severity,
    at: (usize, usize),
    message: &str,
    file: &str,
) -> Result<(), String> {
    let found = c.diagnostics.list.iter().any(|d| {
        d.severity == severity && c.sources.line_col(d.span) == at && d.message.starts_with(message)
    });
    if found {
        return Ok(());
    }
    Err(format!(
        "{file}: no {severity:?} `{message}` at {}:{}; got:\n{}",
        at.0,
        at.1,
        c.diagnostics.render_short(&c.sources)
    ))
}

fn check_file(path: &Path) -> Result<(), String> {
    let file = path.display().to_string();
    let text = salt_tests::read_shader(path);
    let expects = expectations(&text);
    if expects.is_empty() {
        return Err(format!("{file}: no `// expect:` or `// error:` header"));
    }
    let c = compile_source(&file, &text, &CompileOptions::default());
    let wants_error = expects.iter().any(|e| matches!(e, Expect::Error(..)));
    if wants_error {
        if c.ok() {
            return Err(format!("{file}: expected errors, but it compiled"));
        }
        for e in &expects {
            if let Expect::Error(l, col, msg) = e {
                reported(&c, Severity::Error, (*l, *col), msg, &file)?;
            }
        }
        return Ok(());
    }
    if !c.ok() {
        return Err(format!(
            "{file}: failed to compile:\n{}",
            c.render_diagnostics()
        ));
    }
    for e in &expects {
        if let Expect::Warning(l, col, msg) = e {
            reported(&c, Severity::Warning, (*l, *col), msg, &file)?;
        }
    }
    let mut first: Option<Vec<Vec<u64>>> = None;
    for level in LEVELS {
        let c = compile_source(&file, &text, &options_at(level));
        let k = &c
            .shader
            .as_ref()
            .ok_or(format!("{file}: no kernel at {level}"))?
            .kernel;
        let mut bits = Vec::new();
        for e in &expects {
            if let Expect::Value(name, want) = e {
                let interp = run_mode::<f32>(k, name, want, &file, &format!("f32 {level}"))?;
                for (lanes, isa) in [
                    (Lanes::Four, Isa::host()),
                    (Lanes::Four, Isa::Portable),
                    (Lanes::One, Isa::host()),
                ] {
                    let native = run_native(k, name, want.len(), &file, lanes, isa)?;
                    if native != interp {
                        return Err(format!(
                            "{file} ({level}): {name} is {:?} on the CPU backend ({lanes:?}, {isa:?}), {:?} on the interpreter",
                            native.iter().map(|b| f64::from_bits(*b)).collect::<Vec<_>>(),
                            interp.iter().map(|b| f64::from_bits(*b)).collect::<Vec<_>>()
                        ));
                    }
                }
                bits.push(interp);
                bits.push(run_mode::<f64>(
                    k,
                    name,
                    want,
                    &file,
                    &format!("f64 {level}"),
                )?);
            }
        }
        match &first {
            None => first = Some(bits),
            Some(b) if *b != bits => {
                return Err(format!("{file}: {level} computes other bits than -O0"));
            }
            Some(_) => {}
        }
    }
    Ok(())
}

#[test]
fn conformance_suite() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("conformance");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "sl"))
        .collect();
    files.sort();
    assert!(files.len() >= 60, "the suite has {} cases", files.len());
    let failures: Vec<String> = files.iter().filter_map(|f| check_file(f).err()).collect();
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}

/// Every error case's full diagnostic output (codespan's rendering, with
/// file:line:col and the source line) is compared with the committed
/// `NAME.stderr` beside it. `SALT_BLESS=1` rewrites them.
#[test]
fn diagnostic_snapshots() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("conformance");
    let bless = std::env::var_os("SALT_BLESS").is_some();
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.extension().is_some_and(|e| e == "sl")
                && p.file_name().unwrap().to_string_lossy().starts_with("err_")
        })
        .collect();
    files.sort();
    assert!(files.len() >= 25, "{} diagnostic cases", files.len());
    let mut drift = Vec::new();
    for f in &files {
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        let text = salt_tests::read_shader(f);
        let c = compile_source(&name, &text, &CompileOptions::default());
        let got = c.render_diagnostics();
        assert!(
            got.contains(&format!("{name}:")),
            "{name}: the rendering names the file:\n{got}"
        );
        let snap = f.with_extension("stderr");
        if bless {
            std::fs::write(&snap, &got).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(&snap).unwrap_or_default();
        if want != got {
            drift.push(format!("--- {}\n{want}+++ got\n{got}", snap.display()));
        }
    }
    assert!(
        drift.is_empty(),
        "diagnostic snapshots drifted (SALT_BLESS=1 to accept):\n{}",
        drift.join("\n")
    );
}

/// The standard shaders a RIB may name without a file: every one the
/// RenderMan standard lists is there, compiles without a diagnostic, and
/// is of the right shader type.
#[test]
fn standard_shaders_compile() {
    use salt_compiler::ast::ShaderKind;
    let want = [
        ("constant", ShaderKind::Surface),
        ("matte", ShaderKind::Surface),
        ("metal", ShaderKind::Surface),
        ("shinymetal", ShaderKind::Surface),
        ("plastic", ShaderKind::Surface),
        ("paintedplastic", ShaderKind::Surface),
        ("defaultsurface", ShaderKind::Surface),
        ("ambientlight", ShaderKind::Light),
        ("distantlight", ShaderKind::Light),
        ("pointlight", ShaderKind::Light),
        ("spotlight", ShaderKind::Light),
        ("shadowspot", ShaderKind::Light),
        ("shadowpoint", ShaderKind::Light),
        ("shadowdistant", ShaderKind::Light),
        ("fog", ShaderKind::Volume),
        ("depthcue", ShaderKind::Volume),
        ("bumpy", ShaderKind::Displacement),
        ("background", ShaderKind::Imager),
    ];
    assert_eq!(
        salt_compiler::stdlib::standard_shader_names().count(),
        want.len()
    );
    for (name, kind) in want {
        let src = salt_compiler::stdlib::standard_shader(name).unwrap_or_else(|| panic!("{name}"));
        let c = compile_source(
            &format!("<stdlib/shaders/{name}.sl>"),
            src,
            &CompileOptions::default(),
        );
        assert!(
            c.ok() && c.diagnostics.list.is_empty(),
            "{name}: {}",
            c.render_diagnostics()
        );
        let sh = c.shader.unwrap();
        assert_eq!((sh.name.as_str(), sh.kind), (name, kind));
    }
}
