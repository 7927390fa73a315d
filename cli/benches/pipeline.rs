//! Front-end and interpreter benchmarks (`cargo bench -p salt-runtime`).
//!
//! - `frontend/1000_lines`: preprocess + parse + check + lower of a
//!   generated 1,000-line shader (`tests/big_1000_lines.sl`).
//! - `shade/plastic_512`: interpreter f32 shading of `examples/plastic.sl`
//!   over the 262,144 shading points of a 512x512 sphere image (visibility
//!   is computed once, outside the measurement). Throughput is reported in
//!   shading points per second.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use salt_compiler::{compile_source, CompileOptions};
use salt_runtime::kernel::RunOptions;
use salt_runtime::render::{shade_cpu, shading_points};
use salt_runtime::scene::{Primitive, Scene};
use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("workspace root")
}

fn frontend(c: &mut Criterion) {
    let path = root().join("tests/big_1000_lines.sl");
    let text = std::fs::read_to_string(&path).expect("bench shader");
    let opts = CompileOptions::default();
    c.bench_function("frontend/1000_lines", |b| {
        b.iter(|| {
            let r = compile_source("big.sl", &text, &opts);
            assert!(r.ok());
        })
    });
}

fn shade(c: &mut Criterion) {
    let path = root().join("examples/plastic.sl");
    let text = std::fs::read_to_string(&path).expect("plastic.sl");
    let comp = compile_source("plastic.sl", &text, &CompileOptions::default());
    let kernel = &comp.shader.as_ref().expect("compiles").kernel;
    let scene = Scene::new(Primitive::Sphere);
    let pts = shading_points(&scene, 512, 512, 1);
    let opts = RunOptions::default();
    let mut g = c.benchmark_group("shade");
    g.throughput(Throughput::Elements(pts.hits.len() as u64));
    g.sample_size(20);
    g.bench_function("plastic_512", |b| {
        b.iter(|| shade_cpu::<f32>(kernel, &scene, &pts, &opts).expect("runs"))
    });
    g.finish();
}

criterion_group!(benches, frontend, shade);
criterion_main!(benches);
