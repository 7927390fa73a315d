//! GPU backend against the interpreter (the oracle). Without an adapter
//! these tests skip with a printed reason; with `SALT_REQUIRE_GPU=1` (as
//! `.ci/run` sets after installing lavapipe) a missing adapter fails them.

use salt_compiler::{compile_source, CompileOptions};
use salt_runtime::gpu::GpuError;
use salt_runtime::kernel::RunOptions;
use salt_runtime::render::{shade_cpu, shade_gpu, shading_points};
use salt_runtime::scene::{Primitive, Scene};
use salt_tests::gpu;
use std::path::Path;

/// Max per-channel difference between the two backends for a shader.
fn diff(path: &Path, method: Option<&str>, scene: Primitive, size: usize) -> Result<f32, GpuError> {
    let g = gpu().expect("checked by caller");
    let text = std::fs::read_to_string(path).unwrap();
    let mut opts = CompileOptions::default();
    if let Some(m) = method {
        opts.lower.noise_method = m.into();
    }
    let c = compile_source(&path.display().to_string(), &text, &opts);
    assert!(c.ok(), "{}", c.render_diagnostics());
    let k = &c.shader.as_ref().unwrap().kernel;
    let scene = Scene::new(scene);
    let pts = shading_points(&scene, size, size, 1);
    let a = shade_gpu(g, k, &scene, &pts, 1_000_000, None)?;
    let (b, _) = shade_cpu::<f32>(k, &scene, &pts, &RunOptions::default()).unwrap();
    Ok(a.rgba
        .iter()
        .zip(&b.rgba)
        .flat_map(|(x, y)| (0..4).map(move |i| (x[i] - y[i]).abs()))
        .fold(0.0, f32::max))
}

#[test]
fn examples_match_the_interpreter() {
    if gpu().is_none() {
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let mut ran = 0;
    let files = std::fs::read_dir(root.join("examples"))
        .unwrap()
        .chain(std::fs::read_dir(root.join("stdlib/shaders")).unwrap());
    for e in files {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "sl") {
            continue;
        }
        match diff(&p, None, Primitive::Sphere, 64) {
            Ok(d) => {
                assert!(
                    d <= 1e-4,
                    "{}: GPU vs interpreter max difference {d}",
                    p.display()
                );
                println!("{}: max |GPU - interp| = {d:e}", p.display());
                ran += 1;
            }
            Err(e) => panic!("{}: {e}", p.display()),
        }
    }
    assert!(
        ran >= 28,
        "{ran} examples and standard shaders ran on the GPU"
    );
}

#[test]
fn every_noise_method_matches_the_interpreter() {
    if gpu().is_none() {
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let golden = root.join("tests/shaders/noise_golden.sl");
    for m in salt_compiler::noise::spec::PRESETS.iter().copied().chain([
        "olano:eval=texture-hw",
        "perlin02:hash=pcg",
        "gradient=corner,fade=quintic,hash=mod289",
    ]) {
        let d = diff(&golden, Some(m), Primitive::Plane, 64).unwrap();
        println!("{m}: max |GPU - interp| = {d:e}");
        assert!(d <= 1e-4, "{m}: GPU vs interpreter max difference {d}");
    }
}

/// The value cases of the conformance suite, on the GPU; a case marked
/// `// gpu-refuses:` must be refused, with that message.
#[test]
fn conformance_values_on_the_gpu() {
    use salt_runtime::gpu::GpuBatch;
    use salt_runtime::render::{point_ids, ScenePoints};
    use salt_tests::{centre_points, expectations, Expect};
    let Some(g) = gpu() else { return };
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("conformance");
    let (mut ran, mut refused, mut unsupported) = (0, 0, Vec::<String>::new());
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "sl") {
            continue;
        }
        let text = salt_tests::read_shader(&p);
        let expects = expectations(&text);
        if !expects.iter().any(|e| matches!(e, Expect::Value(..))) {
            continue;
        }
        let c = compile_source(&p.display().to_string(), &text, &CompileOptions::default());
        let k = &c.shader.as_ref().unwrap().kernel;
        let refuses = text
            .lines()
            .find_map(|l| l.strip_prefix("// gpu-refuses:"))
            .map(str::trim);
        let m = match (salt_compiler::backend::wgsl::emit(k), refuses) {
            (
                Err(salt_compiler::backend::wgsl::GpuError::UnsupportedAt { what: w, .. }),
                Some(want),
            ) => {
                assert!(w.contains(want), "{}: `{w}` lacks `{want}`", p.display());
                refused += 1;
                continue;
            }
            (Ok(_), Some(want)) => panic!("{}: emitted; `{want}` was expected", p.display()),
            (Ok(m), None) => m,
            (Err(salt_compiler::backend::wgsl::GpuError::Unsupported(w)), None) => {
                unsupported.push(format!("{}: {w}", p.display()));
                continue;
            }
            (Err(e), _) => panic!("{}: {e}", p.display()),
        };
        let scene = Scene::new(Primitive::Plane);
        let pts = centre_points(&scene);
        let src = ScenePoints {
            pts: &pts,
            uniforms: &scene,
        };
        let (inputs, uniforms) = salt_runtime::kernel::pack(k, &m.layout, &src, 4).unwrap();
        let ids = point_ids(&pts);
        let out = g
            .run(
                k,
                &m,
                &GpuBatch {
                    n: 4,
                    inputs: &inputs,
                    uniforms: &uniforms,
                    point_ids: &ids,
                    textures: None,
                    rays: None,
                },
                100_000,
            )
            .unwrap();
        for e in &expects {
            if let Expect::Value(name, want) = e {
                let o = k.outputs().iter().position(|o| &o.name == name).unwrap();
                let base = m.layout.outputs[o] as usize;
                for (c, w) in want.iter().enumerate() {
                    let got = out[(base + c) * 4] as f64;
                    assert!(
                        (got - w).abs() <= 1e-5 * w.abs().max(1.0),
                        "{}: {name}[{c}] = {got} on the GPU, expected {w}",
                        p.display()
                    );
                }
            }
        }
        ran += 1;
    }
    println!(
        "{ran} conformance cases on the GPU; interpreter only:\n{}",
        unsupported.join("\n")
    );
    assert!(ran >= 60, "only {ran} cases ran on the GPU");
    assert!(refused >= 1, "the cases the GPU refuses by design");
    assert!(
        unsupported.is_empty(),
        "interpreter-only cases: {unsupported:?}"
    );
}

#[test]
fn endless_loops_stop_on_the_gpu() {
    let Some(g) = gpu() else { return };
    let c = compile_source(
        "t.sl",
        "surface t() { float i = 0; while (1) { i += 1; } Ci = i; }",
        &CompileOptions::default(),
    );
    let k = &c.shader.as_ref().unwrap().kernel;
    let scene = Scene::new(Primitive::Plane);
    let pts = shading_points(&scene, 8, 8, 1);
    let r = shade_gpu(g, k, &scene, &pts, 1000, None);
    assert!(
        matches!(r, Err(GpuError::EndlessLoop { limit: 1000 })),
        "{:?}",
        r.err()
    );
}

/// WGSL snapshots of small shaders (`tests/wgsl/NAME.sl` -> `NAME.wgsl`),
/// so changes to the output are reviewed; `SALT_BLESS=1` rewrites them.
/// Each output also parses and validates again with naga's WGSL front end.
#[test]
fn wgsl_snapshots() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("wgsl");
    let bless = std::env::var_os("SALT_BLESS").is_some();
    let mut drift = Vec::new();
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "sl") {
            continue;
        }
        let text = salt_tests::read_shader(&p);
        let c = compile_source("snapshot.sl", &text, &CompileOptions::default());
        assert!(c.ok(), "{}", c.render_diagnostics());
        let m = salt_compiler::backend::wgsl::emit(&c.shader.unwrap().kernel).unwrap();
        let reparsed = naga::front::wgsl::parse_str(&m.wgsl)
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::default(),
        )
        .validate(&reparsed)
        .unwrap_or_else(|e| panic!("{}: {e:?}", p.display()));
        let snap = p.with_extension("wgsl");
        if bless {
            std::fs::write(&snap, &m.wgsl).unwrap();
        } else if std::fs::read_to_string(&snap).unwrap_or_default() != m.wgsl {
            drift.push(snap.display().to_string());
        }
        n += 1;
    }
    assert!(n >= 5);
    assert!(
        drift.is_empty(),
        "WGSL snapshots changed (SALT_BLESS=1 to accept): {drift:?}"
    );
}

/// Bindings 4 (`point_ids`) and 5 (`status`) exist only where they are
/// used: in kernels that call `random()`, and in kernels where a point can
/// stop (a loop, bounded by the budget); a noise kernel has neither, and
/// the layout entries an embedder creates follow the same flags.
#[test]
fn point_ids_and_status_are_bound_only_when_used() {
    let layout = |src: &str| {
        let c = compile_source("bindings.sl", src, &CompileOptions::default());
        assert!(c.ok(), "{}", c.render_diagnostics());
        salt_compiler::backend::wgsl::emit(&c.shader.unwrap().kernel)
            .unwrap()
            .layout
    };
    let noise = layout("surface s() { Ci = noise(P * 4); }");
    let random = layout("surface s() { Ci = color random(); }");
    let looped = layout(
        "surface s(float n = 3) { float i, t = 0; for (i = 0; i < n * s; i += 1) t += noise(i); Ci = t; }",
    );
    assert!(!noise.point_ids && !noise.status, "{noise:?}");
    assert!(random.point_ids && !random.status, "{random:?}");
    assert!(!looped.point_ids && looped.status, "{looped:?}");
    let bindings = |l: &salt_compiler::backend::wgsl::Layout| -> Vec<u32> {
        salt_runtime::gpu::bind_group_layout_entries(l, false)
            .iter()
            .map(|e| e.binding)
            .filter(|b| (4..=5).contains(b))
            .collect()
    };
    assert_eq!(bindings(&noise), Vec::<u32>::new());
    assert_eq!(bindings(&random), vec![4]);
    assert_eq!(bindings(&looped), vec![5]);
}

/// `random()` is an integer hash of (point id, call site, channel): the
/// backends agree bit for bit.
#[test]
fn random_is_identical_on_both_backends() {
    if gpu().is_none() {
        return;
    }
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("wgsl/random.sl");
    let d = diff(&p, None, Primitive::Plane, 32).unwrap();
    assert_eq!(d, 0.0);
}

/// Does the GPU path contract `a * b - c` into a fused multiply-add? With
/// a = 1 + 2^-12, a * a rounds to 1 + 2^-11 in f32, so the separately
/// rounded result is 0 and the fused one 2^-24. On lavapipe (CI) the
/// backends agree exactly: no contraction, and the interpreter (which never
/// fuses) matches. A driver that fuses would fail here with 5.96e-8.
#[test]
fn multiply_add_is_not_fused_on_this_adapter() {
    let Some(g) = gpu() else { return };
    let src = "surface fma() { float a = 1 + 0.000244140625 * step(0, s); Ci = color(a * a - (1 + 0.00048828125), 0, 0); Oi = 1; }";
    let c = compile_source("fma.sl", src, &CompileOptions::default());
    let k = &c.shader.as_ref().unwrap().kernel;
    let scene = Scene::new(Primitive::Plane);
    let pts = shading_points(&scene, 4, 4, 1);
    let a = shade_gpu(g, k, &scene, &pts, 1000, None).unwrap();
    let (b, _) = shade_cpu::<f32>(k, &scene, &pts, &RunOptions::default()).unwrap();
    for (x, y) in a.rgba.iter().zip(&b.rgba) {
        assert_eq!(
            x[0],
            y[0],
            "{}: GPU {} vs interpreter {}",
            g.describe(),
            x[0],
            y[0]
        );
    }
    assert_eq!(b.rgba[5][0], 0.0);
}

/// `texture()` and `environment()` of an image file on both backends
/// (bilinear, repeating; the GPU filters in code, so they agree to f32
/// rounding), and a missing file fails the GPU run only where it is read.
#[test]
fn image_textures_match_the_interpreter() {
    use salt_runtime::render::TextureCache;
    let Some(g) = gpu() else { return };
    let dir = std::env::temp_dir().join(format!("salt-gpu-tex-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (w, h) = (5u32, 3u32);
    let px: Vec<u8> = (0..w * h)
        .flat_map(|i| {
            [
                (i * 17) as u8,
                (255 - i * 13) as u8,
                (i * 40 % 256) as u8,
                255,
            ]
        })
        .collect();
    image::save_buffer(dir.join("t.png"), &px, w, h, image::ColorType::Rgba8).unwrap();
    let src = "surface t() {
        color a = texture(\"t.png\", s * 3.3 - 1, t * 2.1);
        float b = texture(\"t.png\"[1], t, s);
        color e = environment(\"t.png\", vector(N) + vector(s, t, 0));
        Ci = a * 0.5 + b * 0.25 + e * 0.25; Oi = 1;
    }";
    let c = compile_source("t.sl", src, &CompileOptions::default());
    assert!(c.ok(), "{}", c.render_diagnostics());
    let k = &c.shader.as_ref().unwrap().kernel;
    let scene = Scene::new(Primitive::Plane);
    let pts = shading_points(&scene, 32, 32, 1);
    let cache = TextureCache::new(vec![dir.clone()]);
    let a = shade_gpu(g, k, &scene, &pts, 1000, Some(&cache)).unwrap();
    let opts = RunOptions {
        textures: cache.clone(),
        ..RunOptions::default()
    };
    let (b, _) = shade_cpu::<f32>(k, &scene, &pts, &opts).unwrap();
    let d = a
        .rgba
        .iter()
        .zip(&b.rgba)
        .flat_map(|(x, y)| (0..4).map(move |i| (x[i] - y[i]).abs()))
        .fold(0.0f32, f32::max);
    println!("texture/environment: max |GPU - interp| = {d:e}");
    assert!(d <= 1e-4, "{d}");
    let spread = a.rgba.iter().map(|p| p[0]).fold(0.0f32, f32::max)
        - a.rgba.iter().map(|p| p[0]).fold(1.0f32, f32::min);
    assert!(spread > 0.2, "the lookups vary over the image");
    // A missing file is one warning, at the shader's first lookup of it,
    // and reads 0 on both backends (as RenderMan renderers do).
    let src = "surface t() {\n  Ci = 0.5 + texture(\"nope.png\", s, t);\n  Oi = 1;\n}";
    let c = compile_source("t.sl", src, &CompileOptions::default());
    let k = &c.shader.as_ref().unwrap().kernel;
    let warnings = cache.warnings(k);
    assert_eq!(warnings.len(), 1);
    assert_eq!(warnings[0].message, "texture file `nope.png` not found");
    let (line, col) = c.sources.line_col(warnings[0].span);
    assert_eq!((line, col), (2, 14), "at `texture(`");
    assert!(cache.warnings(k).is_empty(), "warned once");
    let on_gpu = shade_gpu(g, k, &scene, &pts, 1000, Some(&cache)).unwrap();
    let (interp, _) = shade_cpu::<f32>(k, &scene, &pts, &opts).unwrap();
    for img in [&on_gpu, &interp] {
        assert!(img.rgba.iter().all(|p| p[..3] == [0.5; 3]));
    }
    std::fs::remove_dir_all(&dir).ok();
}
