//! Interpreter throughput of every noise preset and dimension, f32
//! (`cargo bench -p salt-runtime --bench noise`): 65,536 points uniform in
//! [-64, 64]^d per iteration; throughput in evaluations per second.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use salt_compiler::ir::NoiseKind;
use salt_compiler::noise::eval_kernel;
use salt_compiler::noise::spec::{Spec, PRESETS};
use salt_runtime::eval::eval_rows;
use salt_runtime::kernel::RunOptions;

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
            let pts = salt_cli::bench::points(dim, n, 1);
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
