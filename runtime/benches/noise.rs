//! Interpreter throughput of every noise preset and dimension, f32
//! (`cargo bench -p salt-runtime --bench noise`): 65,536 points uniform in
//! [-64, 64]^d per iteration; throughput in evaluations per second.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use salt_compiler::ir::NoiseKind;
use salt_compiler::noise::eval_kernel;
use salt_compiler::noise::spec::{Spec, PRESETS};
use salt_runtime::eval::eval_rows;
use salt_runtime::interp::RunOptions;

fn noise(c: &mut Criterion) {
    let mut g = c.benchmark_group("noise");
    g.sample_size(10);
    let n = 65_536;
    for name in PRESETS {
        for dim in 1..=4 {
            let spec = Spec::preset(name).unwrap();
            let k = eval_kernel(
                &spec,
                if *name == "cell" {
                    NoiseKind::Cell
                } else {
                    NoiseKind::Snoise
                },
                dim,
            );
            let mut s: u64 = 1;
            let pts: Vec<Vec<f64>> = (0..n)
                .map(|_| {
                    (0..dim)
                        .map(|_| {
                            s = s
                                .wrapping_mul(6364136223846793005)
                                .wrapping_add(1442695040888963407);
                            ((s >> 11) as f64 / (1u64 << 53) as f64) * 128.0 - 64.0
                        })
                        .collect()
                })
                .collect();
            let opts = RunOptions::default();
            g.throughput(Throughput::Elements(n as u64));
            g.bench_function(format!("{name}_{dim}d"), |b| {
                b.iter(|| eval_rows::<f32>(&k, &pts, &opts).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, noise);
criterion_main!(benches);
