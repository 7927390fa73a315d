//! Every shader type renders on its own (`salt render X.sl`): the
//! preview scene (runtime/src/rib/preview.rs) shows a displacement,
//! light, volume or imager shader with partners, on both backends.

use salt_compiler::ast::ShaderKind;
use salt_runtime::api::Backend;
use salt_runtime::render::Image;
use salt_runtime::rib::{self, preview, render as rib_render};
use salt_runtime::scene::Primitive;
use salt_tests::gpu;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// The preview of the shader in `file` (relative to the repository),
/// 48x48, on the interpreter, checked against the GPU.
fn render(file: &str, kind: ShaderKind, params: &[(&str, f64)]) -> Image {
    let file = root().join(file);
    let stem = file.file_stem().unwrap().to_string_lossy().into_owned();
    let frame = preview::Frame {
        width: 48,
        height: 48,
        samples: 1,
    };
    let shown = preview::preview(
        kind,
        &stem,
        Primitive::Sphere,
        &preview::Partners::default(),
        &frame,
    );
    let path = file.with_file_name(format!("{stem}.preview.rib"));
    let mut sources = salt_compiler::diag::SourceMap::new();
    let (mut scene, d) = rib::read(&mut sources, &path.display().to_string(), &shown.rib);
    assert!(!d.has_errors(), "{}", d.render(&sources));
    let params: Vec<_> = params
        .iter()
        .map(|(n, v)| (n.to_string(), salt_compiler::ParamValue::Float(*v)))
        .collect();
    shown.bind(&mut scene, &params);
    let cs = rib_render::compile_scene(scene, &path, sources, &Default::default())
        .unwrap_or_else(|(s, d)| panic!("{}", d.render(&s)));
    let image = rib_render::render(&cs, Backend::Interpreter).unwrap();
    if let Some(g) = gpu() {
        let on_gpu = rib_render::render(&cs, Backend::Gpu(g)).unwrap();
        let worst = image
            .rgba
            .iter()
            .zip(&on_gpu.rgba)
            .flat_map(|(a, b)| (0..4).map(move |c| (a[c] - b[c]).abs()))
            .fold(0.0f32, f32::max);
        assert!(worst < 2e-3, "{}: GPU differs by {worst}", file.display());
    }
    image
}

/// The mean absolute difference of two images' colours.
fn difference(a: &Image, b: &Image) -> f32 {
    let sum: f32 = a
        .rgba
        .iter()
        .zip(&b.rgba)
        .map(|(p, q)| (0..3).map(|c| (p[c] - q[c]).abs()).sum::<f32>())
        .sum();
    sum / (3 * a.rgba.len()) as f32
}

/// The spread of an image's brightness: 0 for a flat image.
fn spread(a: &Image) -> f32 {
    let lum: Vec<f32> = a.rgba.iter().map(|p| p[0] + p[1] + p[2]).collect();
    let max = lum.iter().copied().fold(f32::MIN, f32::max);
    let min = lum.iter().copied().fold(f32::MAX, f32::min);
    max - min
}

#[test]
fn every_shader_type_shows_what_it_does() {
    let plain = render("stdlib/shaders/plastic.sl", ShaderKind::Surface, &[]);
    assert!(spread(&plain) > 0.5, "the plastic sphere is lit");
    let dented = render("examples/dented.sl", ShaderKind::Displacement, &[]);
    assert!(spread(&dented) > 0.5);
    assert!(
        difference(&dented, &plain) > 0.003,
        "the dents change the image: {}",
        difference(&dented, &plain)
    );
    let matte = render("stdlib/shaders/matte.sl", ShaderKind::Surface, &[]);
    let spot = render("stdlib/shaders/spotlight.sl", ShaderKind::Light, &[]);
    assert!(spread(&spot) > 0.01, "the spotlight lights the sphere");
    assert!(
        difference(&spot, &matte) > 0.01,
        "and replaces the distant light"
    );
    let fog = render(
        "stdlib/shaders/fog.sl",
        ShaderKind::Volume,
        &[("distance", 8.0)],
    );
    assert!(spread(&fog) > 0.05);
    assert!(difference(&fog, &matte) > 0.01, "the fog shows");
    let vignette = render("examples/vignette.sl", ShaderKind::Imager, &[]);
    assert!(
        difference(&vignette, &matte) > 0.01,
        "the imager changes the frame"
    );
    for image in [&dented, &spot, &fog, &vignette] {
        assert!(image.rgba.iter().all(|p| p.iter().all(|c| c.is_finite())));
    }
}
