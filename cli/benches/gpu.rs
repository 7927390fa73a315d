//! GPU backend figures (`cargo bench -p salt-runtime --bench gpu`), each
//! beside the interpreter on the same machine:
//! - `compile/plastic`: source to validated WGSL;
//! - `pipeline/perlin02_3d`: pipeline creation from that WGSL;
//! - `eval4m/{gpu,interp}_{perlin02,olano}_3d`: 4,194,304 points in
//!   [-64, 64]^3 (upload, dispatch, readback included for the GPU);
//! - `eval4m/gpu_perlin02_3d_handwritten`: the same points through
//!   `perlin02_handwritten.wgsl`, Perlin's improved noise written by hand
//!   in WGSL with Salt's bindings, run by the same host code (its values
//!   are checked against Salt's kernel first);
//! - `marble1024/{gpu,interp}`: `examples/marble.sl` shading a 1024x1024
//!   sphere (visibility excluded);
//! - `tables4m/{storage,private}_{perlin02,perlin85}_3d`: the noise tables
//!   in the read-only storage buffer and in private arrays, on the same
//!   device and points (the runtime picks private arrays on a CPU adapter,
//!   the buffer on a GPU).
//!
//! Without an adapter the GPU rows are skipped.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use salt_compiler::backend::wgsl;
use salt_compiler::ir::NoiseKind;
use salt_compiler::noise::{eval_kernel, spec::Spec};
use salt_compiler::{compile_source, CompileOptions};
use salt_runtime::eval::eval_rows;
use salt_runtime::gpu::{Gpu, GpuBatch};
use salt_runtime::kernel::RunOptions;
use salt_runtime::render::{shade_cpu, shade_gpu, shading_points};
use salt_runtime::scene::{Primitive, Scene};

const N: usize = 4 * 1024 * 1024;

fn points() -> Vec<Vec<f64>> {
    salt_cli::bench::points(3, N, 9)
}

/// The points as the GPU's structure-of-arrays inputs, and their ids.
fn soa(pts: &[Vec<f64>]) -> (Vec<f32>, Vec<u32>) {
    let mut inputs = vec![0f32; 3 * N];
    for (i, p) in pts.iter().enumerate() {
        for c in 0..3 {
            inputs[c * N + i] = p[c] as f32;
        }
    }
    (inputs, (0..N as u32).collect())
}

fn batch<'a>(inputs: &'a [f32], ids: &'a [u32]) -> GpuBatch<'a> {
    GpuBatch {
        n: N,
        inputs,
        uniforms: &[],
        point_ids: ids,
        textures: None,
        rays: None,
    }
}

fn bench(c: &mut Criterion) {
    let src = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/plastic.sl"
    ))
    .unwrap();
    c.bench_function("compile/plastic", |b| {
        b.iter(|| {
            let r = compile_source("plastic.sl", &src, &CompileOptions::default());
            wgsl::emit(&r.shader.unwrap().kernel).unwrap()
        })
    });
    let mut gpu = Gpu::new()
        .map_err(|e| eprintln!("skipping GPU rows: {e}"))
        .ok();
    let pts = points();
    let mut g = c.benchmark_group("eval4m");
    g.sample_size(10);
    g.throughput(Throughput::Elements(N as u64));
    for name in ["perlin02", "olano"] {
        let k = eval_kernel(&Spec::preset(name).unwrap(), NoiseKind::Snoise, 3);
        if let Some(gpu) = &gpu {
            let m = wgsl::emit(&k).unwrap();
            let (inputs, ids) = soa(&pts);
            let batch = batch(&inputs, &ids);
            let salt = gpu.run(&k, &m, &batch, 1000).unwrap();
            g.bench_function(format!("gpu_{name}_3d"), |b| {
                b.iter(|| gpu.run(&k, &m, &batch, 1000).unwrap())
            });
            if name == "perlin02" {
                let hand = handwritten(&m.layout);
                let out = gpu.run(&k, &hand, &batch, 1000).unwrap();
                let worst = out
                    .iter()
                    .zip(&salt)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0f32, f32::max);
                assert!(worst <= 1e-5, "hand-written kernel differs by {worst}");
                g.bench_function("gpu_perlin02_3d_handwritten", |b| {
                    b.iter(|| gpu.run(&k, &hand, &batch, 1000).unwrap())
                });
            }
        }
        let opts = RunOptions::default();
        g.bench_function(format!("interp_{name}_3d"), |b| {
            b.iter(|| eval_rows::<f32>(&k, &pts, &opts).unwrap())
        });
    }
    g.finish();
    let src = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/marble.sl"
    ))
    .unwrap();
    let marble = compile_source("marble.sl", &src, &CompileOptions::default())
        .shader
        .unwrap()
        .kernel;
    let scene = Scene::new(Primitive::Sphere);
    let pts = shading_points(&scene, 1024, 1024, 1);
    let mut g = c.benchmark_group("marble1024");
    g.sample_size(10);
    g.throughput(Throughput::Elements(pts.hits.len() as u64));
    if let Some(gpu) = &gpu {
        g.bench_function("gpu", |b| {
            b.iter(|| shade_gpu(gpu, &marble, &scene, &pts, 1000, None).unwrap())
        });
    }
    let opts = RunOptions::default();
    g.bench_function("interp", |b| {
        b.iter(|| shade_cpu::<f32>(&marble, &scene, &pts, &opts).unwrap())
    });
    g.finish();
    if let Some(gpu) = gpu.as_mut() {
        let (inputs, ids) = soa(&points());
        let batch = batch(&inputs, &ids);
        let mut g = c.benchmark_group("tables4m");
        g.sample_size(10);
        g.throughput(Throughput::Elements(N as u64));
        let chosen = gpu.tables;
        for name in ["perlin02", "perlin85"] {
            let k = eval_kernel(&Spec::preset(name).unwrap(), NoiseKind::Snoise, 3);
            let m = wgsl::emit(&k).unwrap();
            for (label, placement) in [
                ("storage", wgsl::TablePlacement::Storage),
                ("private", wgsl::TablePlacement::Private),
            ] {
                gpu.tables = placement;
                gpu.forget_pipelines();
                g.bench_function(format!("{label}_{name}_3d"), |b| {
                    b.iter(|| gpu.run(&k, &m, &batch, 1000).unwrap())
                });
            }
        }
        gpu.tables = chosen;
        gpu.forget_pipelines();
        g.finish();
    }
    if let Some(gpu) = &gpu {
        let k = eval_kernel(&Spec::preset("perlin02").unwrap(), NoiseKind::Snoise, 3);
        let m = wgsl::emit(&k).unwrap();
        c.bench_function("pipeline/perlin02_3d", |b| {
            b.iter(|| {
                gpu.forget_pipelines();
                gpu.prepare(&k, &m).unwrap()
            })
        });
        eprintln!("device: {}", gpu.describe());
    }
}

/// The hand-written kernel as a module `Gpu::run` accepts (parsed and
/// validated by naga like Salt's own).
fn handwritten(layout: &wgsl::Layout) -> wgsl::GpuModule {
    let wgsl = include_str!("perlin02_handwritten.wgsl");
    let module = naga::front::wgsl::parse_str(wgsl).unwrap();
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .unwrap();
    // Its permutation is a private array: no tables buffer to bind.
    let layout = wgsl::Layout {
        tables: Vec::new(),
        table_offsets: Vec::new(),
        table_binding: None,
        ..layout.clone()
    };
    wgsl::GpuModule {
        module,
        info,
        wgsl: wgsl.to_string(),
        layout,
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
