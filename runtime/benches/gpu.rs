//! GPU backend figures (`cargo bench -p salt-runtime --bench gpu`), each
//! beside the interpreter on the same machine:
//! - `compile/plastic`: source to validated WGSL;
//! - `pipeline/perlin02_3d`: pipeline creation from that WGSL;
//! - `eval4m/{gpu,interp}_{perlin02,olano}_3d`: 4,194,304 points in
//!   [-64, 64]^3 (upload, dispatch, readback included for the GPU).
//!
//! Without an adapter the GPU rows are skipped.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use salt_compiler::ir::NoiseKind;
use salt_compiler::noise::{eval_kernel, spec::Spec};
use salt_compiler::{compile_source, naga_out, CompileOptions};
use salt_runtime::eval::eval_rows;
use salt_runtime::gpu::{Gpu, GpuBatch};
use salt_runtime::interp::RunOptions;

const N: usize = 4 * 1024 * 1024;

fn points() -> Vec<Vec<f64>> {
    let mut s: u64 = 9;
    (0..N)
        .map(|_| {
            (0..3)
                .map(|_| {
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    ((s >> 11) as f64 / (1u64 << 53) as f64) * 128.0 - 64.0
                })
                .collect()
        })
        .collect()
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
            naga_out::emit(&r.shader.unwrap().kernel).unwrap()
        })
    });
    let gpu = Gpu::new()
        .map_err(|e| eprintln!("skipping GPU rows: {e}"))
        .ok();
    let pts = points();
    let mut g = c.benchmark_group("eval4m");
    g.sample_size(10);
    g.throughput(Throughput::Elements(N as u64));
    for name in ["perlin02", "olano"] {
        let k = eval_kernel(&Spec::preset(name).unwrap(), NoiseKind::Snoise, 3);
        if let Some(gpu) = &gpu {
            let m = naga_out::emit(&k).unwrap();
            let mut inputs = vec![0f32; 3 * N];
            for (i, p) in pts.iter().enumerate() {
                for c in 0..3 {
                    inputs[c * N + i] = p[c] as f32;
                }
            }
            let ids: Vec<u32> = (0..N as u32).collect();
            let batch = GpuBatch {
                n: N,
                inputs: &inputs,
                uniforms: &[],
                point_ids: &ids,
                textures: None,
            };
            gpu.run(&k, &m, &batch, 1000).unwrap();
            g.bench_function(format!("gpu_{name}_3d"), |b| {
                b.iter(|| gpu.run(&k, &m, &batch, 1000).unwrap())
            });
        }
        let opts = RunOptions::default();
        g.bench_function(format!("interp_{name}_3d"), |b| {
            b.iter(|| eval_rows::<f32>(&k, &pts, &opts).unwrap())
        });
    }
    g.finish();
    if let Some(gpu) = &gpu {
        let k = eval_kernel(&Spec::preset("perlin02").unwrap(), NoiseKind::Snoise, 3);
        let m = naga_out::emit(&k).unwrap();
        c.bench_function("pipeline/perlin02_3d", |b| {
            b.iter(|| {
                gpu.forget_pipelines();
                gpu.prepare(&k, &m).unwrap()
            })
        });
        eprintln!("device: {}", gpu.describe());
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
