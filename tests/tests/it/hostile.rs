//! Hostile input is bounded: each case is the smallest input of a family
//! that used to crash, hang or grow without bound, with the diagnostic it
//! now gets (and a generous time bound, so a regression fails rather than
//! stalls CI).

use salt_compiler::{compile_source, CompileOptions};
use std::path::Path;
use std::time::{Duration, Instant};

fn compile(path: &str, text: &str) -> salt_compiler::Compilation {
    compile_source(path, text, &CompileOptions::default())
}

/// The first error's message.
fn first_error(c: &salt_compiler::Compilation) -> String {
    c.diagnostics
        .list
        .iter()
        .find(|d| d.severity == salt_compiler::diag::Severity::Error)
        .map(|d| d.message.clone())
        .unwrap_or_else(|| panic!("no error:\n{}", c.render_diagnostics()))
}

fn quickly<T>(f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let v = f();
    assert!(
        start.elapsed() < Duration::from_secs(20),
        "took {:?}",
        start.elapsed()
    );
    v
}

/// A scratch directory for files the cases include.
fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("salt-hostile-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn if_expressions_short_circuit() {
    let c = compile(
        "t.sl",
        "#if 0 && 1/0\nsyntax error\n#endif\nsurface s() { Ci = 1; }\n",
    );
    assert!(c.ok(), "{}", c.render_diagnostics());
    let c = compile("t.sl", "#if 1 || 1/0\nsurface s() { Ci = 1; }\n#endif\n");
    assert!(c.ok(), "{}", c.render_diagnostics());
    let c = compile("t.sl", "#if 1 ? 1 : 1/0\nsurface s() { Ci = 1; }\n#endif\n");
    assert!(c.ok(), "{}", c.render_diagnostics());
    // Evaluated, it is still an error.
    let c = compile("t.sl", "#if 1 && 1/0\n#endif\nsurface s() { Ci = 1; }\n");
    assert_eq!(first_error(&c), "division by zero in `#if` expression");
}

#[test]
fn if_expressions_are_nested_at_most_256_deep() {
    let limit = salt_compiler::parse::MAX_DEPTH as usize;
    for (open, close) in [("(", ")"), ("!", "")] {
        let at = |n: usize| {
            format!(
                "#if {}1{}\n#endif\nsurface s() {{ Ci = 1; }}\n",
                open.repeat(n),
                close.repeat(n)
            )
        };
        let c = quickly(|| compile("t.sl", &at(limit)));
        assert!(c.ok(), "{open}: {}", c.render_diagnostics());
        let c = quickly(|| compile("t.sl", &at(limit + 1)));
        assert_eq!(
            first_error(&c),
            "`#if` expression nested deeper than 256 levels"
        );
        // Far beyond the limit (these overflowed the stack before).
        let c = quickly(|| compile("t.sl", &at(66_000)));
        assert_eq!(
            first_error(&c),
            "`#if` expression nested deeper than 256 levels"
        );
    }
}

#[test]
fn includes_are_regular_text_files_of_bounded_size() {
    let d = scratch("include");
    std::fs::create_dir_all(d.join("adir")).unwrap();
    std::fs::write(
        d.join("latin1.h"),
        b"// caf\xe9\nfloat one() { return 1; }\n",
    )
    .unwrap();
    let main = d.join("main.sl");
    let at = |inc: &str| {
        let text = format!("#include \"{inc}\"\nsurface s() {{ Ci = 1; }}\n");
        quickly(|| compile(&main.display().to_string(), &text))
    };
    let e = first_error(&at("adir"));
    assert!(
        e.starts_with("#include \"adir\": cannot read")
            && e.ends_with("it is a directory, not a file"),
        "{e}"
    );
    // Not UTF-8: read as Latin-1, with one warning at the first such byte.
    let c = at("latin1.h");
    assert!(c.ok(), "{}", c.render_diagnostics());
    let w = c
        .diagnostics
        .list
        .iter()
        .find(|d| d.code == salt_compiler::diag::Code::Lenient)
        .expect("a Latin-1 warning");
    assert!(
        w.message
            .ends_with("latin1.h` is not UTF-8 (line 1, column 7); it is read as Latin-1"),
        "{}",
        w.message
    );
    assert_eq!(c.sources.line_col(w.span), (1, 7));
    #[cfg(unix)]
    {
        let e = first_error(&at("/dev/zero"));
        assert!(e.ends_with("it is a device, not a file"), "{e}");
        let fifo = d.join("pipe.h");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let e = first_error(&at("pipe.h"));
            assert!(e.ends_with("it is a FIFO, not a file"), "{e}");
        }
    }
    let e = first_error(&at("missing.h"));
    assert_eq!(e, "cannot find include file `missing.h`");
    std::fs::remove_dir_all(&d).ok();
}

/// Constants beyond f32 (from the shader, `--param` or a RIB) are the
/// f32 value RSL gives them, infinity, on every backend; they used to
/// fail naga's validation.
#[test]
fn constants_beyond_f32_are_infinite_on_every_backend() {
    use salt_runtime::api::{run, Backend, Points};
    let src = "surface s(float k = 1e39) { Ci = color(k, -1e39, 1e39 * 0); }";
    let shader =
        salt_compiler::CompiledShader::compile("big.sl", src, &CompileOptions::default()).unwrap();
    let pts = Points::new(1);
    let want = |c: [f32; 3]| {
        assert_eq!(c[0], f32::INFINITY);
        assert_eq!(c[1], f32::NEG_INFINITY);
        assert!(c[2].is_nan());
    };
    for backend in [Backend::Interpreter, Backend::Cpu] {
        want(
            run(&shader, &pts, backend)
                .unwrap()
                .triple("Ci", 0)
                .unwrap(),
        );
    }
    let wgsl = shader.wgsl().expect("the module validates");
    assert!(wgsl.wgsl.contains("bitcast<f32>"), "{}", wgsl.wgsl);
    // WGSL lets a GPU assume no infinity or NaN in arithmetic (inf * 0
    // may fold to 0), so the GPU is held to the constants themselves.
    if let Some(g) = salt_tests::gpu() {
        let c = run(&shader, &pts, Backend::Gpu(g))
            .unwrap()
            .triple("Ci", 0)
            .unwrap();
        assert_eq!((c[0], c[1]), (f32::INFINITY, f32::NEG_INFINITY), "{c:?}");
    }
    let nan = shader
        .with_params(&[("k", salt_compiler::ParamValue::Float(f64::NAN))])
        .unwrap();
    for backend in [Backend::Interpreter, Backend::Cpu] {
        let ci = run(&nan, &pts, backend).unwrap().triple("Ci", 0).unwrap();
        assert!(ci[0].is_nan());
    }
    if let Some(g) = salt_tests::gpu() {
        assert!(run(&nan, &pts, Backend::Gpu(g))
            .unwrap()
            .triple("Ci", 0)
            .unwrap()[0]
            .is_nan());
    }
}

#[test]
fn a_long_parameter_value_is_counted_not_echoed() {
    let v = salt_compiler::ParamValue::Array(vec![0.5; 1_000_000]);
    assert_eq!(v.describe(), "1000000 numbers");
    let short = salt_compiler::ParamValue::Triple([1.0, 2.0, 3.0]);
    assert_eq!(short.describe(), "3 numbers [1 2 3]");
    let _ = Path::new("");
}

/// `f_k(x) = f_{k-1}(x) + f_{k-1}(x)`: 2^22 inlined copies at depth 22.
/// The size is checked as functions are inlined.
#[test]
fn an_inlining_bomb_stops_at_the_kernel_size_limit() {
    let mut text = String::from("float f0(float x) { return x * 1.5; }\n");
    for k in 1..=22 {
        text.push_str(&format!(
            "float f{k}(float x) {{ return f{}(x) + f{}(x); }}\n",
            k - 1,
            k - 1
        ));
    }
    text.push_str("surface s() { Ci = f22(s); }\n");
    let c = quickly(|| compile("bomb.sl", &text));
    let e = first_error(&c);
    assert!(
        e.starts_with(&format!(
            "the shader grows past {} operations while inlining",
            salt_compiler::lower::MAX_KERNEL_EXPRESSIONS
        )),
        "{e}"
    );
    let notes = &c.diagnostics.list[0].notes;
    assert!(notes.iter().any(|n| n.contains("<- f22")), "{notes:?}");
    // Reported once, not at every call that follows.
    assert_eq!(c.diagnostics.error_count(), 1, "{}", c.render_diagnostics());
    // Under the limit: 2^10 copies compile.
    let small = text.replace("Ci = f22(s)", "Ci = f10(s)");
    assert!(quickly(|| compile("ok.sl", &small)).ok());
}

/// A chain of 2,000 one-line functions, one with an error that every
/// caller would repeat: checked in linear time, the error reported once.
#[test]
fn a_long_chain_of_functions_is_checked_once() {
    let mut text = String::from("float g0(float x) { return x + undefined_thing; }\n");
    for k in 1..2000 {
        text.push_str(&format!(
            "float g{k}(float x) {{ return g{}(x); }}\n",
            k - 1
        ));
    }
    text.push_str("surface s() { Ci = 1; }\n");
    let c = quickly(|| compile("chain.sl", &text));
    assert_eq!(c.diagnostics.error_count(), 1, "{}", c.render_diagnostics());
}

/// 100,000 erroneous lines: linear, and the output shows the first 100.
#[test]
fn many_errors_are_counted_after_the_first_hundred() {
    let mut text = String::from("surface s() {\n");
    for i in 0..100_000 {
        text.push_str(&format!("  Ci = nope{i};\n"));
    }
    text.push_str("}\n");
    let c = quickly(|| compile("many.sl", &text));
    assert_eq!(c.diagnostics.error_count(), 100_000);
    let shown = quickly(|| c.render_diagnostics());
    assert_eq!(
        shown.matches("error[N001]: unknown identifier").count(),
        100
    );
    assert!(
        shown.ends_with("and 99900 more errors and 0 more warnings in many.sl\n"),
        "{}",
        &shown[shown.len() - 200..]
    );
}

/// A loop nest: one iteration budget for every loop of a point (a batch
/// on the interpreter), on every backend. Each loop alone stays far under
/// the budget; together they pass it.
#[test]
fn nested_loops_share_one_iteration_budget() {
    use salt_runtime::api::{run, Backend, Points};
    let nest = |n: usize| {
        format!(
            "surface s() {{\n  float acc = 0, i, j;\n  for (i = 0; i < {n}; i += 1)\n    for (j = 0; j < {n}; j += 1)\n      acc += 1;\n  Ci = acc;\n}}\n"
        )
    };
    // 10^4 x 10^4 against the default budget of 10^6 (the inner loop alone
    // runs 10^4 per pass): an error at the loop, quickly.
    let shader = salt_compiler::CompiledShader::compile(
        "nest.sl",
        &nest(10_000),
        &CompileOptions::default(),
    )
    .unwrap();
    let e = quickly(|| run(&shader, &Points::new(4), Backend::Interpreter)).unwrap_err();
    assert!(e.to_string().contains("nest.sl:"), "{e}");
    assert!(
        e.to_string().contains("iterations (an endless loop?)"),
        "{e}"
    );
    // The CPU backend stops with the same diagnostic, at the same loop.
    let native = quickly(|| run(&shader, &Points::new(4), Backend::Cpu)).unwrap_err();
    assert_eq!(native.to_string(), e.to_string());
    // 100 x 100 = 10,100 iterations against a budget of 1,000, on both
    // backends (lavapipe ends any one loop past 65,535 iterations by
    // itself, so the GPU is checked under that).
    let k =
        &salt_compiler::CompiledShader::compile("small.sl", &nest(100), &CompileOptions::default())
            .unwrap()
            .ir()
            .clone();
    let opts = salt_runtime::kernel::RunOptions {
        max_loop_iterations: 1000,
        ..Default::default()
    };
    let pts = Points::new(4);
    for engine in [
        salt_runtime::backend::Backend::Interpreter,
        salt_runtime::backend::Backend::Cpu,
    ] {
        let opts = salt_runtime::kernel::RunOptions {
            backend: engine,
            ..opts.clone()
        };
        let r = salt_runtime::kernel::run_batched::<f32>(k, 4, &pts, &|i| i as u32, &opts);
        assert!(
            matches!(
                r,
                Err(salt_runtime::kernel::RunError::EndlessLoop { limit: 1000, .. })
            ),
            "{engine:?} ran a 100 x 100 nest within 1,000 iterations"
        );
    }
    if let Some(g) = salt_tests::gpu() {
        let m = salt_compiler::backend::wgsl::emit(k).unwrap();
        let r = salt_tests::run_on_gpu(g, k, &m, &pts, 4, 1000);
        assert!(
            matches!(
                r,
                Err(salt_runtime::gpu::GpuError::EndlessLoop { limit: 1000 })
            ),
            "the GPU ran a 100 x 100 nest within 1,000 iterations"
        );
    }
    // 500 x 500 = 250,500 iterations fit the default budget of 1,000,000.
    let shader =
        salt_compiler::CompiledShader::compile("fits.sl", &nest(500), &CompileOptions::default())
            .unwrap();
    for backend in [Backend::Interpreter, Backend::Cpu] {
        let out = run(&shader, &pts, backend).unwrap();
        assert_eq!(out.triple("Ci", 0), Some([250_000.0; 3]));
    }
}

/// CRC-32 (PNG's), for a hand-made header.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for b in bytes {
        c ^= *b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// A PNG whose header declares 20,000 x 20,000 pixels (a few dozen bytes,
/// no pixel data): the decoder's limits refuse it before allocating, with
/// a warning at the lookup.
#[test]
fn a_texture_declaring_a_huge_image_is_refused() {
    let d = scratch("texture");
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut chunk = |kind: &[u8], data: &[u8]| {
        png.extend((data.len() as u32).to_be_bytes());
        let mut body = kind.to_vec();
        body.extend(data);
        png.extend(&body);
        png.extend(crc32(&body).to_be_bytes());
    };
    let mut ihdr = Vec::new();
    ihdr.extend(20_000u32.to_be_bytes());
    ihdr.extend(20_000u32.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    chunk(b"IHDR", &ihdr);
    chunk(b"IEND", &[]);
    std::fs::write(d.join("huge.png"), &png).unwrap();
    let cache = salt_runtime::texture::TextureCache::new(vec![d.clone()]);
    let c = compile("t.sl", "surface s() { Ci = texture(\"huge.png\", s, t); }");
    let kernel = &c.shader.as_ref().expect("compiles").kernel;
    let warnings = quickly(|| cache.warnings(kernel));
    assert_eq!(warnings.len(), 1);
    assert!(
        warnings[0]
            .message
            .starts_with("cannot read texture `huge.png`"),
        "{}",
        warnings[0].message
    );
    // It goes on: the texture reads as one black texel.
    assert_eq!(cache.get("huge.png").size(), (1, 1));
    std::fs::remove_dir_all(&d).ok();
}

/// `#define m0(x) m1(x x)` 30 times doubles the argument at every level:
/// every token an expansion produces counts against the limit, argument
/// pre-expansion included.
#[test]
fn a_macro_argument_bomb_stops_at_the_token_limit() {
    let mut text = String::new();
    for k in 0..30 {
        text.push_str(&format!("#define m{k}(x) m{}(x x)\n", k + 1));
    }
    text.push_str("#define m30(x) x\nsurface s() { float a = 1; Ci = m0(a); }\n");
    let c = quickly(|| compile("bomb.sl", &text));
    assert_eq!(first_error(&c), "macro expansion too large");
    // Arguments nested in macros: past 256 levels an error; far past it
    // (the arguments are read again at every level), the token limit.
    let nested = |n: usize| {
        format!(
            "#define id(x) x\nsurface s() {{ Ci = {}1{}; }}\n",
            "id(".repeat(n),
            ")".repeat(n)
        )
    };
    let c = quickly(|| compile("deep.sl", &nested(300)));
    assert_eq!(
        first_error(&c),
        "macro arguments nested deeper than 256 levels"
    );
    let c = quickly(|| compile("deeper.sl", &nested(100_000)));
    assert_eq!(first_error(&c), "macro expansion too large");
    let ok = format!(
        "#define id(x) x\nsurface s() {{ Ci = {}1{}; }}\n",
        "id(".repeat(200),
        ")".repeat(200)
    );
    assert!(quickly(|| compile("ok.sl", &ok)).ok());
}

/// Statements inside statements nest at most 256 deep, checked as they
/// are parsed (every later pass recurses over statements): 16,000 `if`s
/// or 48,000 `for`s are an error, not a stack overflow.
#[test]
fn statements_nest_at_most_256_deep() {
    let limit = salt_compiler::parse::MAX_DEPTH as usize;
    let ifs = |n: usize| format!("surface s() {{ {}Ci = 1; }}\n", "if (s > 0) ".repeat(n));
    let c = quickly(|| compile("ifs.sl", &ifs(16_000)));
    assert_eq!(first_error(&c), "statements nested deeper than 256 levels");
    let c = quickly(|| compile("ifs.sl", &ifs(limit)));
    assert_eq!(first_error(&c), "statements nested deeper than 256 levels");
    let c = quickly(|| compile("ifs.sl", &ifs(limit - 1)));
    assert!(c.ok(), "{}", c.render_diagnostics());
    let fors = format!(
        "surface s() {{ float i; {}Ci = 1; }}\n",
        "for (i = 0; i < 1; i += 1) ".repeat(48_000)
    );
    let c = quickly(|| compile("fors.sl", &fors));
    assert_eq!(first_error(&c), "statements nested deeper than 256 levels");
}

/// An `else if` chain is a chain: 16,000 arms compile in linear time to
/// IR and WGSL of linear size, and choose the right arm on both backends.
#[test]
fn an_else_if_chain_of_any_length_compiles_flat() {
    use salt_runtime::api::{run, Backend, Points};
    let chain = |n: usize| {
        let mut t =
            String::from("surface s() {\n  float k = floor(u * 16000);\n  if (k == 0) Ci = 0;\n");
        for i in 1..n {
            t.push_str(&format!("  else if (k == {i}) Ci = {i};\n"));
        }
        t.push_str("  else Ci = -1;\n}\n");
        t
    };
    let shader = quickly(|| {
        salt_compiler::CompiledShader::compile(
            "chain.sl",
            &chain(16_000),
            &CompileOptions::default(),
        )
    })
    .unwrap();
    let mut pts = Points::new(3);
    pts.set_float("u", &[0.0, 0.5, 0.99999]).unwrap();
    let out = run(&shader, &pts, Backend::Interpreter).unwrap();
    assert_eq!(out.float("Ci", 0), Some(0.0));
    assert_eq!(out.float("Ci", 1), Some(8000.0));
    assert_eq!(out.float("Ci", 2), Some(15999.0));
    let wgsl = quickly(|| shader.wgsl().map(|m| m.wgsl.len())).unwrap();
    assert!(wgsl < 8_000_000, "{wgsl} bytes of WGSL for 16,000 arms");
    let small = quickly(|| {
        salt_compiler::CompiledShader::compile(
            "chain.sl",
            &chain(1_600),
            &CompileOptions::default(),
        )
    })
    .unwrap();
    let small_wgsl = small.wgsl().unwrap().wgsl.len();
    // Linear: ten times the arms, about ten times the text.
    assert!(wgsl < 12 * small_wgsl, "{wgsl} vs {small_wgsl}");
    // The GPU runs a chain of 200 arms (flat too: more than 8); lavapipe's
    // compile of 16,000 arms alone would take minutes.
    let gpu_chain = chain(200).replace("16000", "200");
    let shader =
        salt_compiler::CompiledShader::compile("chain.sl", &gpu_chain, &CompileOptions::default())
            .unwrap();
    let want = run(&shader, &pts, Backend::Interpreter).unwrap();
    assert_eq!(want.float("Ci", 1), Some(100.0));
    if let Some(g) = salt_tests::gpu() {
        let out = run(&shader, &pts, Backend::Gpu(g)).unwrap();
        assert_eq!(out.get("Ci"), want.get("Ci"));
    }
}

/// A resizable array holds `MAX_RESIZABLE_ARRAY` elements: that many
/// pushes run, one more stops the run with an error at the push, on both
/// backends (the GPU flags the point and the message comes back).
#[test]
fn a_resizable_array_past_its_capacity_is_an_error_at_the_push() {
    use salt_runtime::api::{run, Backend, Points};
    let max = salt_compiler::lower::MAX_RESIZABLE_ARRAY;
    let pushes = |n: u32| {
        format!(
            "surface s() {{\n  float a[];\n  float i;\n  for (i = 0; i < {n}; i += 1)\n    push(a, i);\n  Ci = arraylength(a) + a[{n} - 1];\n}}\n"
        )
    };
    let pts = Points::new(4);
    let at_limit =
        salt_compiler::CompiledShader::compile("fits.sl", &pushes(max), &CompileOptions::default())
            .unwrap();
    let out = run(&at_limit, &pts, Backend::Interpreter).unwrap();
    let want = (max + max - 1) as f32;
    assert_eq!(out.triple("Ci", 0), Some([want; 3]));
    let past = salt_compiler::CompiledShader::compile(
        "past.sl",
        &pushes(max + 1),
        &CompileOptions::default(),
    )
    .unwrap();
    let message = format!("`push` past the {max} elements a resizable array holds");
    let e = run(&past, &pts, Backend::Interpreter).unwrap_err();
    assert!(e.to_string().contains(&message), "{e}");
    assert!(e.to_string().contains("past.sl:5:5"), "{e}");
    let out = run(&at_limit, &pts, Backend::Cpu).unwrap();
    assert_eq!(out.triple("Ci", 0), Some([want; 3]));
    let native = run(&past, &pts, Backend::Cpu).unwrap_err();
    assert_eq!(native.to_string(), e.to_string());
    if let Some(g) = salt_tests::gpu() {
        let out = run(&at_limit, &pts, Backend::Gpu(g)).unwrap();
        assert_eq!(out.triple("Ci", 0), Some([want; 3]));
        let e = run(&past, &pts, Backend::Gpu(g)).unwrap_err();
        assert!(e.to_string().contains(&message), "{e}");
    }
}

/// The source position of a compilation's first error (line, column).
fn first_error_at(c: &salt_compiler::Compilation) -> (usize, usize) {
    let d = c
        .diagnostics
        .list
        .iter()
        .find(|d| d.severity == salt_compiler::diag::Severity::Error)
        .expect("an error");
    c.sources.line_col(d.span)
}

#[test]
fn format_fields_past_100_characters_are_errors_at_the_format_string() {
    let max = salt_compiler::format::MAX_FIELD;
    for call in ["format", "printf"] {
        let src = |spec: &str| {
            let value = if call == "format" {
                format!("string q = format(\"{spec}\", 1);")
            } else {
                format!("printf(\"{spec}\", 1);")
            };
            format!("surface s() {{\n  {value}\n  Ci = 1;\n}}\n")
        };
        let c = compile("t.sl", &src(&format!("%.{max}f")));
        assert!(c.ok(), "{call} at the limit: {}", c.render_diagnostics());
        for past in [
            format!("%.{}f", max + 1),
            format!("%{}d", max + 1),
            "%.65536f".into(),
            "%.2147483647f".into(),
            "%.99999999999999999999999999g".into(),
        ] {
            let c = quickly(|| compile("t.sl", &src(&past)));
            let e = first_error(&c);
            assert!(
                e.contains(&past) && e.contains("more than 100 characters"),
                "{e}"
            );
            let col = src(&past).lines().nth(1).unwrap().find('"').unwrap() + 1;
            assert_eq!(first_error_at(&c), (2, col), "{call} {past}");
        }
    }
}

#[test]
fn nested_constant_loops_unroll_within_a_bounded_attempt() {
    let nest = |depth: usize| {
        let names: Vec<String> = (0..depth).map(|k| format!("i{k}")).collect();
        let mut src = format!("surface s() {{\n  float x = 0, {};\n", names.join(", "));
        for n in &names {
            src.push_str(&format!("  for ({n} = 0; {n} < 16; {n} += 1)\n"));
        }
        src.push_str("    x += 1;\n  Ci = x;\n}\n");
        src
    };
    // Loops that multiply out to 16^8 copies: each attempt to unroll stops
    // at its work bound, and the kernel keeps the loops that did not pay.
    for depth in [6, 8, 12] {
        let c = quickly(|| compile("nest.sl", &nest(depth)));
        assert!(c.ok(), "{}", c.render_diagnostics());
        let k = &c.shader.as_ref().unwrap().kernel;
        assert!(
            k.exprs().len() < 100_000,
            "{depth} deep: {} expressions",
            k.exprs().len()
        );
    }
    // Unrolled or not, the value is the loops': 16^4 on every backend.
    use salt_runtime::api::{run, Backend, Points};
    let shader =
        salt_compiler::CompiledShader::compile("nest.sl", &nest(4), &CompileOptions::default())
            .unwrap();
    for backend in [Backend::Interpreter, Backend::Cpu] {
        let out = run(&shader, &Points::new(4), backend).unwrap();
        assert_eq!(out.triple("Ci", 0), Some([65_536.0; 3]));
    }
}

#[test]
fn many_functions_cost_linear_time() {
    // 32,000 functions took over two minutes when each call copied the
    // table of every function.
    let mut src = String::new();
    for i in 0..32_000 {
        src.push_str(&format!(
            "float f{i}(float x) {{ extern vector I; return x + xcomp(I); }}\n"
        ));
    }
    src.push_str("surface s() { Ci = f31999(1); }\n");
    let c = quickly(|| compile("many.sl", &src));
    assert!(c.ok(), "{}", c.render_diagnostics());
    // Each one warned of (a global without `extern`): the same, with
    // 32,000 diagnostics counted.
    let lenient = src.replace("extern vector I; ", "");
    let c = quickly(|| compile("many.sl", &lenient));
    let warned = c
        .diagnostics
        .list
        .iter()
        .filter(|d| d.code == salt_compiler::diag::Code::Lenient)
        .count();
    assert_eq!(warned, 32_000);
}

#[test]
fn a_compilation_stops_at_its_deadline_or_when_cancelled() {
    use std::sync::atomic::AtomicBool;
    use std::sync::Arc;
    let src =
        "surface s() { float i, x = 0; for (i = 0; i < 8; i += 1) x += noise(P * i); Ci = x; }";
    let mut opts = CompileOptions::default();
    opts.lower.stop = salt_compiler::stop::Stop::at(Instant::now());
    let c = compile_source("t.sl", src, &opts);
    assert!(!c.ok());
    assert_eq!(
        first_error(&c),
        "compilation stopped: it took longer than its time limit"
    );
    assert_eq!(first_error_at(&c), (1, 9), "at the shader's name");
    let cancel = Arc::new(AtomicBool::new(true));
    opts.lower.stop = salt_compiler::stop::Stop {
        deadline: None,
        cancel: Some(cancel.clone()),
    };
    let c = compile_source("t.sl", src, &opts);
    assert_eq!(first_error(&c), "compilation cancelled");
    cancel.store(false, std::sync::atomic::Ordering::Relaxed);
    assert!(compile_source("t.sl", src, &opts).ok());
}

#[test]
fn a_flat_chain_of_one_operator_is_not_nesting() {
    use salt_runtime::api::{run, Backend, Points};
    let limit = salt_compiler::parse::MAX_DEPTH as usize;
    // Generated code writes long sums: 100,000 terms, of one operator and
    // of several, compile and run.
    for (terms, op) in [(limit + 1, "+"), (100_000, "+"), (20_000, " * 1 + ")] {
        let src = format!("surface s() {{ Ci = {}; }}\n", vec!["1"; terms].join(op));
        let shader = quickly(|| {
            salt_compiler::CompiledShader::compile("sum.sl", &src, &CompileOptions::default())
        })
        .unwrap_or_else(|e| panic!("{terms} terms: {e}"));
        for backend in [Backend::Interpreter, Backend::Cpu] {
            let out = run(&shader, &Points::new(4), backend).unwrap();
            assert_eq!(
                out.triple("Ci", 0),
                Some([terms as f32; 3]),
                "{terms} terms"
            );
        }
    }
    // A chain in the other direction is nesting, as before.
    let right = format!(
        "surface s() {{ Ci = {}1{}; }}\n",
        "1 + (".repeat(limit + 1),
        ")".repeat(limit + 1)
    );
    let c = quickly(|| compile("t.sl", &right));
    assert_eq!(first_error(&c), "expression nested too deeply");
}

#[test]
fn working_memory_and_traces_are_bounded_before_they_grow() {
    use salt_runtime::api::Points;
    use salt_runtime::kernel::{RunError, RunOptions};
    let src = "surface s() { color a[65536]; color b[65536]; a[3] = 1; b[4] = a[3]; Ci = b[4]; }";
    let k = salt_compiler::CompiledShader::compile("big.sl", src, &CompileOptions::default())
        .unwrap()
        .ir()
        .clone();
    let needed = salt_runtime::interp::working_memory::<f32>(&k, 64);
    let pts = Points::new(64);
    let at = |limit: usize| RunOptions {
        max_memory: limit,
        ..RunOptions::default()
    };
    let r = salt_runtime::kernel::run_batched::<f32>(&k, 64, &pts, &|i| i as u32, &at(needed - 1));
    assert!(
        matches!(r, Err(RunError::Memory { limit, .. }) if limit == needed - 1),
        "one byte short"
    );
    let r = salt_runtime::kernel::run_batched::<f32>(&k, 64, &pts, &|i| i as u32, &at(needed));
    let ci = r.expect("at the limit").output(0, 3)[0];
    assert_eq!(ci, 1.0);
    // A trace stops at its event limit, with a last event that says so.
    let long = "surface s() { float i, x = 0; for (i = 0; i < 100000; i += 1) x += 1; Ci = x; }";
    let k = salt_compiler::CompiledShader::compile("long.sl", long, &CompileOptions::default())
        .unwrap()
        .ir()
        .clone();
    let batch = salt_runtime::interp::Batch::<f32> {
        n: 1,
        inputs: salt_runtime::kernel::bind_all(&k, &Points::new(1), 0..1).unwrap(),
        point_ids: vec![0],
    };
    let opts = RunOptions {
        trace: true,
        max_trace_events: 1000,
        ..RunOptions::default()
    };
    let r = salt_runtime::interp::run(&k, &batch, &opts).unwrap();
    assert_eq!(r.trace.len(), 1001);
    assert_eq!(
        r.trace.last(),
        Some(&salt_runtime::interp::TraceEvent::Truncated { limit: 1000 })
    );
}

#[test]
fn the_kernel_size_limit_holds_at_every_statement() {
    // Each `color a[65536]` is zeroed element by element: seven fit in
    // 500,000 operations, the eighth is an error at its declaration.
    let arrays = |n: usize| {
        let mut src = String::from("surface s() {\n");
        for k in 0..n {
            src.push_str(&format!("    color a{k}[65536];\n"));
        }
        src.push_str("    Ci = a0[1];\n}\n");
        src
    };
    let c = quickly(|| compile("a.sl", &arrays(7)));
    assert!(c.ok(), "{}", c.render_diagnostics());
    let c = quickly(|| compile("a.sl", &arrays(150)));
    assert_eq!(
        first_error(&c),
        "the shader grows past 500000 operations here"
    );
    assert_eq!(first_error_at(&c), (9, 5), "at the eighth declaration");
    assert_eq!(c.diagnostics.error_count(), 1, "reported once");
}

#[test]
fn large_local_arrays_run_in_a_small_stack_on_every_cpu_engine() {
    use salt_runtime::api::Points;
    use salt_runtime::backend::Backend;
    use salt_runtime::kernel::RunOptions;
    // 65,536 points four lanes wide are 3 MiB: more than a thread's stack
    // (the CPU backend keeps arrays in its frame), so the interpreter runs
    // it; 2,048 fit, and the CPU backend runs them, alike.
    for n in [2048, 65_536] {
        let src = format!(
            "surface s() {{ point a[{n}]; float i = floor(s * 3); a[i] = P; Ci = color a[i] + color a[{n} - 1]; }}"
        );
        let k = salt_compiler::CompiledShader::compile("a.sl", &src, &CompileOptions::default())
            .unwrap()
            .ir()
            .clone();
        assert_eq!(salt_runtime::cpu::fits_stack(&k), n == 2048);
        let out = std::thread::Builder::new()
            .stack_size(2 << 20)
            .spawn(move || {
                let pts = Points::new(8);
                let run = |engine| {
                    let opts = RunOptions {
                        backend: engine,
                        ..RunOptions::default()
                    };
                    salt_runtime::kernel::run_batched::<f32>(&k, 8, &pts, &|i| i as u32, &opts)
                        .unwrap()
                        .values
                };
                (run(Backend::Interpreter), run(Backend::Cpu))
            })
            .unwrap()
            .join()
            .expect("no stack overflow");
        assert_eq!(out.0, out.1, "{n}");
    }
}

#[test]
fn a_diagnostic_on_a_2_mb_line_shows_a_window_of_it() {
    // A shader whose one line is 2 MB, with an error near its end, and a
    // RIB exporter's mesh on one line with one bad value in the middle.
    let pad = format!("/* {} */ ", "padding ".repeat(250_000));
    let src = format!("surface s() {{ float x = 0; {pad}Ci = nosuch; }}\n");
    let c = compile("long.sl", &src);
    let text = c.render_diagnostics();
    let col = src.find("nosuch").unwrap() + 1;
    assert!(text.contains(&format!("long.sl:1:{col}")), "{text}");
    assert!(
        text.contains("1 │ ...") && text.contains("padding padding"),
        "{text}"
    );
    assert!(text.contains("nosuch"), "{text}");
    for line in text.lines() {
        assert!(line.len() < 400, "{} bytes: {}...", line.len(), &line[..80]);
    }
    assert!(text.len() < 2000, "{} bytes", text.len());
    // The caret is under the name.
    let shown = text.lines().find(|l| l.contains("Ci = nosuch")).unwrap();
    let caret = text.lines().find(|l| l.contains("^^^^^^")).unwrap();
    assert_eq!(shown.find("nosuch"), caret.find('^'), "{text}");

    let mesh: String = (0..300_000)
        .map(|i| {
            if i == 150_000 {
                "nan ".to_string()
            } else {
                format!("{} ", i % 7)
            }
        })
        .collect();
    let rib = format!("WorldBegin\nPointsPolygons [3] [0 1 2] \"P\" [{mesh}]\nWorldEnd\n");
    let mut sources = salt_compiler::diag::SourceMap::new();
    let (_, diags) = salt_runtime::rib::read(&mut sources, "mesh.rib", &rib);
    let text = diags.render(&sources);
    assert!(
        text.contains("mesh.rib:2:") && text.contains(" ..."),
        "{text}"
    );
    for line in text.lines() {
        assert!(line.len() < 400, "{} bytes", line.len());
    }
    assert!(
        text.len() < 4000,
        "{} bytes:\n{}",
        text.len(),
        &text[..text.len().min(2000)]
    );
}
