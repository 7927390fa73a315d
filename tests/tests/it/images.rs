//! The examples render with the interpreter and match the stored
//! reference images (`tests/reference/*.png`, 96x96) within 2/255 per
//! channel (f32 transcendental differences between machines stay far below
//! one 8-bit step; a real change of a shader's look exceeds it).
//! Regenerate with `salt render examples/NAME.sl -o tests/reference/NAME.png --size 96x96`.
//! Each renders from the kernel at `-O0` and at `-O2`, bit-identically.

use salt_compiler::{compile_source, CompileOptions};
use salt_runtime::backend::Backend;
use salt_runtime::kernel::RunOptions;
use salt_runtime::render::{render_default, Image};
use salt_runtime::scene::{Primitive, Scene};
use salt_tests::{value_bits, LEVELS};
use std::path::Path;

/// The shader at `path` rendered on the interpreter, compiled at every
/// level of [`LEVELS`]: the images must be bit-identical, and the CPU
/// backend's the same bits.
fn render_levels(path: &Path, opts: &CompileOptions, prim: Primitive, w: usize, h: usize) -> Image {
    let text = std::fs::read_to_string(path).unwrap();
    let mut first: Option<Image> = None;
    for level in LEVELS {
        let mut opts = opts.clone();
        opts.lower.opt_level = level;
        let c = compile_source(&path.display().to_string(), &text, &opts);
        assert!(c.ok(), "{}", c.render_diagnostics());
        let kernel = &c.shader.unwrap().kernel;
        let scene = Scene::new(prim);
        let img = render_default(kernel, &scene, w, h, 1, &RunOptions::default()).unwrap();
        let bits =
            |i: &Image| -> Vec<u32> { i.rgba.iter().flatten().map(|c| value_bits(*c)).collect() };
        let native = RunOptions {
            backend: Backend::Cpu,
            ..RunOptions::default()
        };
        let on_cpu = render_default(kernel, &scene, w, h, 1, &native).unwrap();
        assert!(
            bits(&on_cpu) == bits(&img),
            "{}: the CPU backend renders other bits than the interpreter at {level}",
            path.display()
        );
        match &first {
            Some(f) => assert!(
                bits(f) == bits(&img),
                "{}: {level} renders other bits than -O0",
                path.display()
            ),
            None => first = Some(img),
        }
    }
    first.expect("a level")
}

fn check(name: &str) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let path = root.join("examples").join(format!("{name}.sl"));
    let img = render_levels(&path, &CompileOptions::default(), Primitive::Sphere, 96, 96);
    let got = img.to_rgba8();
    let reference = image::open(root.join("tests/reference").join(format!("{name}.png")))
        .unwrap()
        .to_rgba8();
    assert_eq!(reference.dimensions(), (96, 96));
    let max = got
        .iter()
        .zip(reference.as_raw())
        .map(|(a, b)| (*a as i32 - *b as i32).abs())
        .max()
        .unwrap();
    assert!(
        max <= 2,
        "{name}: max channel difference {max}/255 against the reference"
    );
    // Not a blank image: the sphere is lit.
    assert!(got.chunks(4).filter(|p| p[3] > 0).count() > 96 * 96 / 3);
}

#[test]
fn plastic_matches_reference() {
    check("plastic");
}

#[test]
fn matte_matches_reference() {
    check("matte");
}

#[test]
fn checker_matches_reference() {
    check("checker");
}

/// Every shader of the gallery compiles without errors or warnings.
#[test]
fn every_example_compiles() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let mut n = 0;
    for e in std::fs::read_dir(root.join("examples")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "sl") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        let c = compile_source(&p.display().to_string(), &text, &CompileOptions::default());
        assert!(
            c.ok() && c.diagnostics.list.is_empty(),
            "{}:\n{}",
            p.display(),
            c.render_diagnostics()
        );
        n += 1;
    }
    assert!(n >= 10, "{n} examples");
}

/// One golden image per noise method in OSL's layout
/// (`tests/shaders/noise_golden.sl`, 128x64 on the plane), tolerance
/// 2/255 per channel. Regenerate with
/// `salt render tests/shaders/noise_golden.sl --scene plane --size 128x64 --noise METHOD -o tests/reference/noise_METHOD.png`.
#[test]
fn noise_golden_images_per_method() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let path = root.join("tests/shaders/noise_golden.sl");
    for method in salt_compiler::noise::spec::PRESETS {
        let mut opts = CompileOptions::default();
        opts.lower.noise_method = method.to_string();
        let img = render_levels(&path, &opts, Primitive::Plane, 128, 64);
        let got = img.to_rgba8();
        let reference = image::open(root.join(format!("tests/reference/noise_{method}.png")))
            .unwrap()
            .to_rgba8();
        let max = got
            .iter()
            .zip(reference.as_raw())
            .map(|(a, b)| (*a as i32 - *b as i32).abs())
            .max()
            .unwrap();
        assert!(
            max <= 2,
            "{method}: max channel difference {max}/255 against the golden image"
        );
    }
}

/// The seed's "Using noise" examples render with every noise method.
#[test]
fn noise_examples_render_with_every_method() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    for ex in ["noise3d", "turbulence", "wood", "marble"] {
        let path = root.join("examples").join(format!("{ex}.sl"));
        let text = std::fs::read_to_string(&path).unwrap();
        for method in salt_compiler::noise::spec::PRESETS {
            let mut opts = CompileOptions::default();
            opts.lower.noise_method = method.to_string();
            let c = compile_source(&path.display().to_string(), &text, &opts);
            assert!(c.ok(), "{ex} with {method}: {}", c.render_diagnostics());
            let img = render_default(
                &c.shader.unwrap().kernel,
                &Scene::new(Primitive::Sphere),
                16,
                16,
                1,
                &RunOptions::default(),
            )
            .unwrap();
            assert!(
                img.rgba.iter().all(|p| p.iter().all(|c| c.is_finite())),
                "{ex} with {method}"
            );
            assert!(
                img.rgba.iter().any(|p| p[0] > 0.0),
                "{ex} with {method} is black"
            );
        }
    }
}

/// Resolving points into pixels (which runs in parallel on large sets of
/// points in pixel order) sums each pixel's samples in point order: the
/// bits of one serial pass, with points spread unevenly over the pixels.
#[test]
fn resolved_pixels_sum_their_samples_in_point_order() {
    use salt_runtime::render::{resolve, HitColumns, ShadingPoints, Window};
    let c = compile_source(
        "s.sl",
        "surface s() { Ci = 1; Oi = 1; }",
        &CompileOptions::default(),
    );
    let kernel = &c.shader.unwrap().kernel;
    let (w, h, samples) = (300, 200, 4);
    let window = Window {
        columns: 10..290,
        rows: 5..195,
    };
    let mut pixel = Vec::new();
    let mut seed = 12345u32;
    let mut next = || {
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        seed
    };
    for y in window.rows.clone() {
        for x in window.columns.clone() {
            for _ in 0..next() % (samples as u32 + 1) {
                pixel.push(y * w + x);
            }
        }
    }
    let n = pixel.len();
    assert!(n > 100_000, "{n} points");
    let mut offsets = Vec::new();
    let mut total = 0;
    for o in kernel.outputs() {
        offsets.push(total as u32);
        total += o.ty.width();
    }
    let outputs: Vec<f32> = (0..total * n)
        .map(|_| (next() >> 8) as f32 / 65536.0)
        .collect();
    let pts = ShadingPoints {
        window: window.clone(),
        hits: HitColumns::from_hits(&vec![Default::default(); n], [1.0; 3], [1.0; 3]),
        sample: vec![0; n],
        du: vec![0.0; n],
        dv: vec![0.0; n],
        pixel: pixel.clone(),
        ..ShadingPoints::empty(w, h, samples)
    };
    let image = resolve(kernel, &outputs, &offsets, &pts);
    let at = |name: &str, c: usize, i: usize| {
        let o = kernel
            .outputs()
            .iter()
            .position(|o| o.name == name)
            .unwrap();
        outputs[(offsets[o] as usize + c) * n + i]
    };
    let mut want = vec![[0f32; 4]; window.width() * window.height()];
    for (i, p) in pixel.iter().enumerate() {
        let a = (at("Oi", 0, i) + at("Oi", 1, i) + at("Oi", 2, i)) / 3.0;
        let v = [at("Ci", 0, i), at("Ci", 1, i), at("Ci", 2, i), a];
        let dst = &mut want[window.local(*p, w)];
        for k in 0..4 {
            dst[k] += v[k] * (1.0 / samples as f32);
        }
    }
    let bits =
        |px: &[[f32; 4]]| -> Vec<u32> { px.iter().flatten().map(|c| value_bits(*c)).collect() };
    assert!(
        bits(&image.rgba) == bits(&want),
        "the resolved pixels differ from one pass"
    );
}
