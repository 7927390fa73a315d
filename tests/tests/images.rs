//! The examples render with the interpreter and match the stored
//! reference images (`tests/reference/*.png`, 96x96) within 2/255 per
//! channel (f32 transcendental differences between machines stay far below
//! one 8-bit step; a real change of a shader's look exceeds it).
//! Regenerate with `salt render examples/NAME.sl -o tests/reference/NAME.png --size 96x96`.

use salt_compiler::{compile_source, CompileOptions};
use salt_runtime::interp::RunOptions;
use salt_runtime::render::render_default;
use salt_runtime::scene::{Primitive, Scene};
use std::path::Path;

fn check(name: &str) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let path = root.join("examples").join(format!("{name}.sl"));
    let text = std::fs::read_to_string(&path).unwrap();
    let c = compile_source(
        &path.display().to_string(),
        &text,
        &CompileOptions::default(),
    );
    assert!(c.ok(), "{}", c.render_diagnostics());
    let img = render_default(
        &c.shader.unwrap().kernel,
        &Scene::new(Primitive::Sphere),
        96,
        96,
        1,
        &RunOptions::default(),
    )
    .unwrap();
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
