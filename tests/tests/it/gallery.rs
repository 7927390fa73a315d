//! The gallery's RIB scenes (`examples/*.rib`) re-rendered on both
//! backends against their committed images (`docs/gallery/NAME.png`,
//! written by `salt render examples/NAME.rib -o docs/gallery/NAME.png
//! --backend interp`; `SALT_BLESS=1` rewrites them from this test).
//!
//! Tolerance: a pixel matches when every channel is within 2/255. At most
//! 0.5% of the pixels may miss, because a sample on a hard edge of a
//! pattern (a checker square, a cellnoise dot, a gobo threshold) can fall
//! on either side between f32 on the GPU and the interpreter, or between
//! machines' libm; a changed look misses on far more. The mean difference
//! must stay under 0.25/255.

use salt_runtime::api::Backend;
use salt_runtime::rib::{self, render as rib_render};
use salt_tests::{gpu, value_bits};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Reads and compiles `examples/NAME.rib`.
pub fn compiled(name: &str) -> rib_render::CompiledScene {
    compiled_at(&root().join("examples").join(format!("{name}.rib")))
}

/// Reads and compiles the scene at `path`.
fn compiled_at(path: &Path) -> rib_render::CompiledScene {
    compiled_with(path, &rib_render::SceneOptions::default())
}

fn compiled_with(path: &Path, opts: &rib_render::SceneOptions) -> rib_render::CompiledScene {
    let text = std::fs::read_to_string(path).unwrap();
    let mut sources = salt_compiler::diag::SourceMap::new();
    let (scene, diags) = rib::read(&mut sources, &path.display().to_string(), &text);
    assert!(!diags.has_errors(), "{}", diags.render(&sources));
    match rib_render::compile_scene(scene, path, sources, opts) {
        Ok(cs) => {
            assert!(!cs.warnings.has_errors());
            cs
        }
        Err((sources, d)) => panic!("{}", d.render(&sources)),
    }
}

fn check(name: &str, backend: Backend) {
    check_at(
        &root().join("examples").join(format!("{name}.rib")),
        &root().join("docs/gallery").join(format!("{name}.png")),
        backend,
    );
}

/// Renders the scene `rib` and compares it with the image `file`; no
/// pixel may be NaN or infinite. On the interpreter, the CPU backend's
/// render must be the same bits.
fn check_at(rib: &Path, file: &Path, backend: Backend) {
    let name = rib.file_stem().unwrap().to_string_lossy();
    let cs = compiled_at(rib);
    let img = rib_render::render(&cs, backend).unwrap();
    assert!(
        img.rgba.iter().all(|p| p.iter().all(|c| c.is_finite())),
        "{name}: a pixel is not finite"
    );
    // The CPU backend renders the interpreter's image bit for bit.
    if matches!(backend, Backend::Interpreter) {
        let native = rib_render::render(&cs, Backend::Cpu).unwrap();
        let first = (0..img.rgba.len())
            .find(|&i| img.rgba[i].map(value_bits) != native.rgba[i].map(value_bits));
        if let Some(i) = first {
            panic!(
                "{name}: pixel {i} is {:?} on the CPU backend, {:?} on the interpreter",
                native.rgba[i], img.rgba[i]
            );
        }
    }
    let got = img.to_rgba8();
    if std::env::var("SALT_BLESS").is_ok_and(|v| v == "1")
        && matches!(backend, Backend::Interpreter)
    {
        img.save_png(file).unwrap();
    }
    let reference = image::open(file)
        .unwrap_or_else(|e| panic!("{}: {e}", file.display()))
        .to_rgba8();
    assert_eq!(
        reference.dimensions(),
        (img.width as u32, img.height as u32)
    );
    let diffs: Vec<i32> = got
        .chunks(4)
        .zip(reference.as_raw().chunks(4))
        .map(|(a, b)| {
            (0..4)
                .map(|c| (a[c] as i32 - b[c] as i32).abs())
                .max()
                .unwrap()
        })
        .collect();
    let off = diffs.iter().filter(|d| **d > 2).count();
    let mean = diffs.iter().sum::<i32>() as f64 / diffs.len() as f64;
    let max = diffs.iter().max().copied().unwrap_or(0);
    eprintln!("{name}: {off} pixels over 2/255, mean {mean:.4}/255, max {max}/255");
    assert!(
        off * 200 <= diffs.len() && mean < 0.25,
        "{name}: {off} of {} pixels differ by more than 2/255 (mean {mean:.3}/255)",
        diffs.len()
    );
    // Something was drawn: most pixels are covered by an object or the imager.
    assert!(got.chunks(4).filter(|p| p[3] > 0).count() * 4 > diffs.len());
}

macro_rules! scene_tests {
    ($($name:ident),*) => {$(
        mod $name {
            use super::*;

            #[test]
            fn interpreter() {
                check(stringify!($name), Backend::Interpreter);
            }

            #[test]
            fn gpu() {
                let Some(g) = super::gpu() else { return };
                check(stringify!($name), Backend::Gpu(g));
            }
        }
    )*};
}

scene_tests!(noises, dented, clouds, spots, shadows);

/// Scenes in the style of the classic collections (`tests/rib/classic/`:
/// BMRT-era headers, `Declare`, `FrameBegin`, `ReadArchive`, patch
/// meshes, NURBS, subdivision, points and curves), against the images
/// beside them.
macro_rules! classic_tests {
    ($($name:ident),*) => {$(
        mod $name {
            use super::*;

            fn paths() -> (PathBuf, PathBuf) {
                let dir = root().join("tests/rib/classic");
                let name = stringify!($name);
                (dir.join(format!("{name}.rib")), dir.join(format!("{name}.png")))
            }

            #[test]
            fn interpreter() {
                let (rib, png) = paths();
                check_at(&rib, &png, Backend::Interpreter);
            }

            #[test]
            fn gpu() {
                let Some(g) = super::gpu() else { return };
                let (rib, png) = paths();
                check_at(&rib, &png, Backend::Gpu(g));
            }
        }
    )*};
}

mod classic {
    use super::*;
    classic_tests!(patches, nurbs_subdiv, points_curves);
}

/// Tiles change nothing: a scene large enough for several tiles renders
/// bit-identically tiled and as one tile of the whole frame, on every
/// backend.
#[test]
fn tiled_renders_are_bit_identical_to_one_tile() {
    let mut cs = compiled("noises");
    let (sx, sy) = rib_render::samples(&cs.scene);
    // Two tiles and a part: rows of 700 pixels.
    cs.scene.width = 700;
    cs.scene.height = salt_runtime::render::POINTS_PER_TILE * 5 / 2 / (700 * sx * sy);
    cs.world = cs.scene.world();
    let (w, h) = (cs.scene.width, cs.scene.height);
    assert!(salt_runtime::render::tiles(w, h, sx * sy).len() >= 3);
    let mut backends = vec![Backend::Interpreter, Backend::Cpu];
    if let Some(g) = gpu() {
        backends.push(Backend::Gpu(g));
    }
    for backend in backends {
        let tiled = rib_render::render(&cs, backend).unwrap();
        let frame = salt_runtime::render::Window::full(w, h);
        let points = rib_render::visibility(&cs, &frame).unwrap();
        let whole = rib_render::shade(&cs, &points, backend).unwrap();
        assert_eq!((tiled.width, tiled.height), (w, h));
        let same = tiled
            .rgba
            .iter()
            .zip(&whole.rgba)
            .all(|(a, b)| a.map(value_bits) == b.map(value_bits));
        assert!(same, "tiled and whole differ");
    }
}

/// A CropWindow renders just its pixels: the same values as those pixels
/// of the whole frame, on every backend.
#[test]
fn a_crop_window_renders_its_part_of_the_frame() {
    let rib = root().join("tests/rib/classic/patches.rib");
    let mut cs = compiled_at(&rib);
    let mut backends = vec![Backend::Interpreter, Backend::Cpu];
    if let Some(g) = gpu() {
        backends.push(Backend::Gpu(g));
    }
    for backend in backends {
        cs.scene.crop_window = [0.0, 1.0, 0.0, 1.0];
        let whole = rib_render::render(&cs, backend).unwrap();
        cs.scene.crop_window = [0.25, 0.75, 0.1, 0.5];
        let part = rib_render::render(&cs, backend).unwrap();
        let crop = rib_render::crop_window(&cs.scene);
        assert_eq!((part.width, part.height), (crop.width(), crop.height()));
        for (i, p) in part.rgba.iter().enumerate() {
            let (x, y) = (
                crop.columns.start + i % part.width,
                crop.rows.start + i / part.width,
            );
            assert_eq!(*p, whole.rgba[y * whole.width + x], "pixel ({x}, {y})");
        }
    }
}

/// The gallery and the classic-style scenes unspecialized (`salt bench
/// --scenes`' "off" kernels:
/// parameter values and coordinate systems read as uniform inputs, no
/// optimizer) renders the specialized image on every backend: the same
/// values reach the shaders, only later. Folding computes in f64 what
/// the unspecialized kernels compute in f32, so pixels agree to 1/255
/// except where a sample sits on a hard edge (at most 0.1% of them; none
/// here).
#[test]
fn unspecialized_kernels_render_the_specialized_images() {
    let mut off = rib_render::SceneOptions {
        specialize: false,
        ..Default::default()
    };
    off.compile.lower.opt_level = salt_compiler::ir::opt::OptLevel::O0;
    let (mut params, mut spaces, mut spaces_folded) = (0, 0, 0);
    let gallery =
        ["noises", "dented", "clouds", "spots", "shadows"].map(|n| format!("examples/{n}.rib"));
    let classic =
        ["patches", "nurbs_subdiv", "points_curves"].map(|n| format!("tests/rib/classic/{n}.rib"));
    for file in gallery.iter().chain(&classic) {
        let path = root().join(file);
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        // A quarter of each side at one sample per pixel keeps this test
        // short; every object is still in the frame.
        let small = |mut cs: rib_render::CompiledScene| {
            cs.scene.width /= 4;
            cs.scene.height /= 4;
            cs.scene.pixel_samples = (1.0, 1.0);
            cs.world = cs.scene.world();
            cs
        };
        let (on, cs) = (small(compiled_at(&path)), small(compiled_with(&path, &off)));
        use salt_compiler::ir::InputKind;
        let inputs = |k: &salt_compiler::ir::Kernel, param: bool| {
            k.inputs()
                .iter()
                .filter(|i| matches!(i.kind, InputKind::Param(_)) == param)
                .filter(|i| param || matches!(i.kind, InputKind::Space { .. }))
                .count()
        };
        params += cs.kernels.iter().map(|k| inputs(k, true)).sum::<usize>();
        spaces += cs.kernels.iter().map(|k| inputs(k, false)).sum::<usize>();
        spaces_folded += on.kernels.iter().map(|k| inputs(k, false)).sum::<usize>();
        let want = rib_render::render(&on, Backend::Interpreter)
            .unwrap()
            .to_rgba8();
        let mut backends = vec![("interpreter", Backend::Interpreter), ("cpu", Backend::Cpu)];
        backends.extend(gpu().map(|g| ("gpu", Backend::Gpu(g))));
        for (label, backend) in backends {
            let got = rib_render::render(&cs, backend).unwrap().to_rgba8();
            let off_pixels = got
                .chunks(4)
                .zip(want.chunks(4))
                .filter(|(a, b)| (0..4).any(|c| (a[c] as i32 - b[c] as i32).abs() > 1))
                .count();
            eprintln!("{name} unspecialized on the {label}: {off_pixels} pixels over 1/255");
            assert!(
                off_pixels * 1000 <= got.len() / 4,
                "{name} on the {label}: {off_pixels} pixels differ by more than 1/255"
            );
        }
    }
    assert!(params >= 4, "{params} parameter inputs over the gallery");
    assert!(
        spaces > spaces_folded,
        "{spaces} coordinate-system inputs unspecialized, {spaces_folded} specialized"
    );
}
