//! `salt bench`: speed against accuracy for every noise method and
//! dimension, on the GPU, the interpreter and natively, next to the `noise`
//! crate; a CSV, a chart ([`chart`]) and the table `--noise auto` reads.
//!
//! - **Speed**: one large batch per run, the median of 5 runs after one
//!   warm-up: 4,194,304 points on the GPU, 1,048,576 on the CPU rows
//!   (65,536 everywhere with `--quick`). The GPU is timed by wall clock
//!   around upload, dispatch and readback (no timestamp queries); the
//!   interpreter and the native rows use every core (rayon).
//! - **Accuracy**: the f32 interpreter against the exact f64 value of the
//!   method's *function* (for texture evaluations: Olano's noise computed
//!   exactly, so the figure includes the texture's sampling error), on a
//!   seeded point set uniform in [-64, 64]^d. The GPU computes the same
//!   IR (checked against the interpreter in `tests/tests/it/gpu.rs`).
//! - **Cost**: operations of the emitted helper function
//!   ([`salt_compiler::noise::cost`]).

pub mod chart;
pub mod scenes;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use salt_compiler::backend::wgsl;
use salt_compiler::ir::opt::OptLevel;
use salt_compiler::ir::NoiseKind;
use salt_compiler::noise::spec::{Eval, Spec, PRESETS};
use salt_compiler::noise::{cost::kernel_cost, eval_kernel, eval_kernel_at, reference};
use salt_runtime::eval::eval_rows;
use salt_runtime::gpu::{Gpu, GpuBatch};
use salt_runtime::kernel::RunOptions;
use std::time::Instant;

use crate::stability::{self, Quality};

/// What to measure.
#[derive(Clone, Debug)]
pub struct BenchOptions {
    pub quick: bool,
    pub gpu: bool,
    pub interp: bool,
    /// The native CPU backend's rows (all cores and one thread).
    pub cpu: bool,
    pub dims: Vec<usize>,
    /// The level the timed kernels are optimized at (`-O`, default 2).
    pub level: OptLevel,
}

/// The device of the rows timed on one thread (the per-core figures).
pub const ONE_THREAD: &str = "cpu (1 thread)";

/// One CSV row.
#[derive(Clone, Debug)]
pub struct Row {
    pub method: String,
    pub dim: usize,
    /// `gpu`, `interp`, `cpu` (Salt's native backend) or `native`
    /// (Rust code: the f64 reference and the peers).
    pub backend: &'static str,
    pub device: String,
    pub driver: String,
    pub points: usize,
    pub runs: usize,
    pub median_ns: f64,
    pub min_ns: f64,
    pub max_ns: f64,
    /// `None` for peers (not the same function).
    pub max_error: Option<f64>,
    pub rms_error: Option<f64>,
    /// Operations per evaluation at the bench's level, and unoptimized.
    pub alu: usize,
    pub alu_unoptimized: usize,
    pub table_lookups: usize,
    pub texture_fetches: usize,
    /// Spectrum and period of the interpreter's values (3D rows of Salt's
    /// methods only; the same on every backend, which compute one IR).
    pub quality: Option<Quality>,
    /// On the CPU backend's one-thread rows in 2D and 3D: how many times
    /// faster than `fastnoise-lite`'s Perlin noise on one thread, timed
    /// in alternation with it ([`paired_ratio`]).
    pub vs_fastnoise_lite: Option<f64>,
}

/// Every method the bench measures, as parseable method names: the
/// presets, hash and gradient variants, and the texture evaluations at 1,
/// 2, 3, 4, 8 and 16 texels per lattice unit, read exactly and filtered.
pub fn methods() -> Vec<String> {
    let mut v: Vec<String> = PRESETS.iter().map(|p| p.to_string()).collect();
    for m in [
        "perlin02:hash=mod61",
        "perlin02:hash=mod289",
        "perlin02:hash=pcg",
        "perlin02:gradient=corner",
        "perlin02:gradient=sphere",
        "olano:hash=perm256",
        "value:hash=mod289",
    ] {
        v.push(m.into());
    }
    for t in [1, 2, 3, 4, 8, 16] {
        for e in ["texture", "texture-hw"] {
            v.push(format!("olano:eval={e},texels={t}"));
        }
    }
    // One name per distinct method (olano-texture is texture at 4 texels).
    let mut seen: Vec<Spec> = Vec::new();
    v.retain(|m| {
        let s = Spec::parse(m).expect("bench methods parse");
        let new = !seen.contains(&s);
        seen.push(s);
        new
    });
    v
}

/// `n` seeded points uniform in [-64, 64]^dim (row per point).
pub fn points(dim: usize, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..n)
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
        .collect()
}

/// Seed of the accuracy point set of dimension `dim`.
pub fn accuracy_seed(dim: usize) -> u64 {
    1000 + dim as u64
}

/// Max and RMS error of the f32 interpreter against the exact f64 value
/// of the method's function on `pts`.
pub fn accuracy(spec: &Spec, dim: usize, pts: &[Vec<f64>]) -> (f64, f64) {
    let k = eval_kernel(spec, NoiseKind::Snoise, dim);
    let got = eval_rows::<f32>(&k, pts, &RunOptions::default()).expect("noise kernels run");
    let exact = Spec {
        eval: Eval::Alu,
        ..*spec
    };
    let (mut max, mut sum) = (0.0f64, 0.0f64);
    for (p, g) in pts.iter().zip(&got) {
        // The reference at the input as the f32 kernel saw it.
        let q: Vec<f64> = p.iter().map(|x| *x as f32 as f64).collect();
        let e = (g - reference::snoise(&exact, &q)).abs();
        max = max.max(e);
        sum += e * e;
    }
    (max, (sum / pts.len() as f64).sqrt())
}

fn stats(mut ns: Vec<f64>) -> (f64, f64, f64) {
    ns.sort_by(f64::total_cmp);
    (ns[ns.len() / 2], ns[0], ns[ns.len() - 1])
}

/// How many times faster `a` runs than `b`: the two timed in
/// alternation (a warm-up of each, then `pairs` pairs), the median over
/// pairs of b's time over a's. On a shared machine whose speed drifts,
/// both sides of each pair see the same moment, where two rows timed
/// seconds apart need not.
fn paired_ratio(pairs: usize, mut a: impl FnMut(), mut b: impl FnMut()) -> f64 {
    a();
    b();
    let mut ratios: Vec<f64> = (0..pairs)
        .map(|_| {
            let t = Instant::now();
            a();
            let ta = t.elapsed().as_secs_f64();
            let t = Instant::now();
            b();
            t.elapsed().as_secs_f64() / ta
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    ratios[ratios.len() / 2]
}

/// Pairs of runs behind [`Row::vs_fastnoise_lite`].
const PAIRS: usize = 9;

/// Times `f` (one evaluation of every point per call): one warm-up, then
/// `runs` timed calls; nanoseconds per evaluation (median, min, max).
fn time(runs: usize, n: usize, mut f: impl FnMut()) -> (f64, f64, f64) {
    f();
    stats(
        (0..runs)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64() * 1e9 / n as f64
            })
            .collect(),
    )
}

/// Runs the bench; rows in method, dimension, backend order, then peers.
pub fn run(opts: &BenchOptions, gpu: Option<&Gpu>) -> Vec<Row> {
    let n = if opts.quick { 65_536 } else { 4 * 1024 * 1024 };
    let n_cpu = if opts.quick { n } else { 1024 * 1024 };
    let n_acc = if opts.quick { 20_000 } else { 200_000 };
    let runs = 5;
    let methods = methods();
    let cpu = format!("cpu ({} threads)", rayon::current_num_threads());
    let (gpu_name, gpu_driver) = gpu
        .map(|g| {
            (
                g.adapter.name.clone(),
                format!("{} {}", g.adapter.driver, g.adapter.driver_info)
                    .trim()
                    .to_string(),
            )
        })
        .unwrap_or_default();
    let bar = ProgressBar::new((methods.len() * opts.dims.len()) as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut rows = Vec::new();
    for &dim in &opts.dims {
        let speed_pts = points(dim, n, 7 + dim as u64);
        let acc_pts = points(dim, n_acc, accuracy_seed(dim));
        let mut soa = vec![0f32; dim * n];
        for (i, p) in speed_pts.iter().enumerate() {
            for c in 0..dim {
                soa[c * n + i] = p[c] as f32;
            }
        }
        let ids: Vec<u32> = (0..n as u32).collect();
        // fastnoise-lite has 2D and 3D noise.
        let peer_dim = dim == 2 || dim == 3;
        let peer_pts = if peer_dim {
            fastnoise_lite_points(&speed_pts[..n_cpu])
        } else {
            Vec::new()
        };
        let perlin = fastnoise_lite(fastnoise_lite::NoiseType::Perlin);
        for m in &methods {
            bar.set_message(format!("{m} {dim}D"));
            let spec = Spec::parse(m).expect("bench methods parse");
            let plain = kernel_cost(&eval_kernel(&spec, NoiseKind::Snoise, dim));
            let k = eval_kernel_at(&spec, NoiseKind::Snoise, dim, opts.level)
                .expect("the optimizer keeps an evaluation kernel valid");
            let c = kernel_cost(&k);
            let (max_e, rms_e) = accuracy(&spec, dim, &acc_pts);
            let quality = (dim == 3).then(|| {
                let slice = stability::spectrum_slice(dim);
                let values = eval_rows::<f32>(&k, &slice, &RunOptions::default())
                    .expect("noise kernels run");
                stability::quality(
                    &values,
                    stability::measured_period(m, 0, stability::PERIOD_SEARCH),
                )
            });
            let row = |backend, device: &str, driver: &str, t: (f64, f64, f64)| Row {
                vs_fastnoise_lite: None,
                method: m.clone(),
                dim,
                backend,
                device: device.to_string(),
                driver: driver.to_string(),
                points: if backend == "gpu" { n } else { n_cpu },
                runs,
                median_ns: t.0,
                min_ns: t.1,
                max_ns: t.2,
                max_error: Some(max_e),
                rms_error: Some(rms_e),
                alu: c.alu,
                alu_unoptimized: plain.alu,
                table_lookups: c.table_lookups,
                texture_fetches: c.texture_fetches,
                quality,
            };
            if let (Some(g), true) = (gpu, opts.gpu) {
                if let Ok(module) = wgsl::emit(&k) {
                    let batch = GpuBatch {
                        n,
                        inputs: &soa,
                        uniforms: &[],
                        point_ids: &ids,
                        textures: None,
                        rays: None,
                    };
                    let mut ok = true;
                    let t = time(runs, n, || {
                        ok &= g.run(&k, &module, &batch, 1000).is_ok();
                    });
                    if ok {
                        rows.push(row("gpu", &gpu_name, &gpu_driver, t));
                    }
                    g.forget_pipelines();
                }
            }
            let cpu_pts = &speed_pts[..n_cpu];
            if opts.interp {
                let ro = RunOptions::default();
                let t = time(runs, n_cpu, || {
                    let _ = eval_rows::<f32>(&k, cpu_pts, &ro);
                });
                rows.push(row("interp", &cpu, "salt interpreter f32", t));
            }
            if opts.cpu {
                let native = salt_runtime::cpu::compiled(&k, salt_runtime::cpu::Lanes::Four)
                    .expect("noise kernels compile");
                let soa = &soa;
                let shade = || time(runs, n_cpu, native_pass(&native, dim, soa, n, n_cpu));
                rows.push(row("cpu", &cpu, "salt cpu (Cranelift)", shade()));
                let single = single_thread().install(|| {
                    let t = shade();
                    let vs = peer_dim.then(|| {
                        paired_ratio(PAIRS, native_pass(&native, dim, soa, n, n_cpu), || {
                            std::hint::black_box(fastnoise_lite_sum(&perlin, dim, &peer_pts));
                        })
                    });
                    (t, vs)
                });
                rows.push(Row {
                    vs_fastnoise_lite: single.1,
                    ..row("cpu", ONE_THREAD, "salt cpu (Cranelift)", single.0)
                });
            }
            let t = time(runs, n_cpu, || {
                let s: f64 = cpu_pts
                    .par_iter()
                    .map(|p| reference::snoise(&spec, p))
                    .sum();
                std::hint::black_box(s);
            });
            rows.push(row("native", &cpu, "salt f64 reference (Rust)", t));
            bar.inc(1);
        }
        rows.extend(peers(dim, &speed_pts[..n_cpu], runs, &cpu));
    }
    bar.finish_and_clear();
    rows
}

/// A pool of one thread (the per-core figures).
fn single_thread() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool")
}

/// One pass of the native backend over the first `n_cpu` of `n` points
/// (`soa`: `dim` components of `n` values), in batches over the pool's
/// threads.
fn native_pass<'a>(
    native: &'a salt_runtime::cpu::CpuKernel,
    dim: usize,
    soa: &'a [f32],
    n: usize,
    n_cpu: usize,
) -> impl FnMut() + 'a {
    use salt_runtime::cpu::InputView;
    const CHUNK: usize = 16_384;
    let ids: Vec<u32> = (0..CHUNK as u32).collect();
    let ro = RunOptions::default();
    move || {
        (0..n_cpu.div_ceil(CHUNK)).into_par_iter().for_each(|c| {
            let r = c * CHUNK..((c + 1) * CHUNK).min(n_cpu);
            let views: Vec<InputView> = (0..dim)
                .map(|d| InputView::Varying(&soa[d * n + r.start..d * n + r.end]))
                .collect();
            std::hint::black_box(native.run_views(&views, &ids, r.len(), &ro).ok());
        });
    }
}

/// The `noise` crate's gradient noises on the same points (CPU, all
/// cores): the library a Rust user would otherwise pick, and
/// `fastnoise-lite`'s (2D and 3D). Not the same functions, so no error
/// columns.
fn peers(dim: usize, pts: &[Vec<f64>], runs: usize, cpu: &str) -> Vec<Row> {
    use noise::{NoiseFn, OpenSimplex, Perlin, Value};
    fn bench<F: Sync>(
        f: &F,
        pts: &[Vec<f64>],
        runs: usize,
        eval: fn(&F, &[f64]) -> f64,
    ) -> (f64, f64, f64) {
        time(runs, pts.len(), || {
            let s: f64 = pts.par_iter().map(|p| eval(f, p)).sum();
            std::hint::black_box(s);
        })
    }
    fn at<N: NoiseFn<f64, 2> + NoiseFn<f64, 3> + NoiseFn<f64, 4>>(f: &N, p: &[f64]) -> f64 {
        match p.len() {
            2 => NoiseFn::<f64, 2>::get(f, [p[0], p[1]]),
            3 => NoiseFn::<f64, 3>::get(f, [p[0], p[1], p[2]]),
            _ => NoiseFn::<f64, 4>::get(f, [p[0], p[1], p[2], p[3]]),
        }
    }
    if dim < 2 {
        return Vec::new();
    }
    let timed = [
        ("noise-crate:perlin", bench(&Perlin::new(0), pts, runs, at)),
        ("noise-crate:value", bench(&Value::new(0), pts, runs, at)),
        (
            "noise-crate:open-simplex",
            bench(&OpenSimplex::new(0), pts, runs, at),
        ),
    ];
    let quality_of = |name: &str| (dim == 3).then(|| peer_quality(name)).flatten();
    let row_on = |device: &str, name: &str, driver: &str, t: (f64, f64, f64), quality| Row {
        vs_fastnoise_lite: None,
        method: name.into(),
        dim,
        backend: "native",
        device: device.into(),
        driver: driver.into(),
        points: pts.len(),
        runs,
        median_ns: t.0,
        min_ns: t.1,
        max_ns: t.2,
        max_error: None,
        rms_error: None,
        alu: 0,
        alu_unoptimized: 0,
        table_lookups: 0,
        texture_fetches: 0,
        quality,
    };
    let mut rows: Vec<Row> = timed
        .into_iter()
        .map(|(name, t)| row_on(cpu, name, "noise 0.9 (f64)", t, quality_of(name)))
        .collect();
    if dim <= 3 {
        // All cores, and one (the per-core figure beside the CPU
        // backend's one-thread rows), with each noise's quality measured
        // once.
        let driver = "fastnoise-lite 1.1.1 (f32)";
        let mut measured = Vec::new();
        for (name, t) in fastnoise_lite_peers(dim, pts, runs) {
            let quality = quality_of(name);
            measured.push((name, quality));
            rows.push(row_on(cpu, name, driver, t, quality));
        }
        for (name, t) in single_thread().install(|| fastnoise_lite_peers(dim, pts, runs)) {
            let quality = measured.iter().find(|m| m.0 == name).and_then(|m| m.1);
            rows.push(row_on(ONE_THREAD, name, driver, t, quality));
        }
    }
    rows
}

/// The [`Quality`] of a peer's 3D noise, measured as Salt's methods' is
/// (f64 output of the `noise` crate, f32 of `fastnoise-lite`).
fn peer_quality(name: &str) -> Option<Quality> {
    use fastnoise_lite::NoiseType;
    use noise::{NoiseFn, OpenSimplex, Perlin, Value};
    type Noise3 = Box<dyn Fn(&[f64]) -> f64 + Sync>;
    fn crate_noise(n: impl NoiseFn<f64, 3> + Sync + 'static) -> Noise3 {
        Box::new(move |p| n.get([p[0], p[1], p[2]]))
    }
    let fastnoise = |ty| -> Noise3 {
        let f = fastnoise_lite(ty);
        Box::new(move |p| f64::from(f.get_noise_3d(p[0] as f32, p[1] as f32, p[2] as f32)))
    };
    let f = match name {
        "noise-crate:perlin" => crate_noise(Perlin::new(0)),
        "noise-crate:value" => crate_noise(Value::new(0)),
        "noise-crate:open-simplex" => crate_noise(OpenSimplex::new(0)),
        "fastnoise-lite:perlin" => fastnoise(NoiseType::Perlin),
        "fastnoise-lite:value" => fastnoise(NoiseType::Value),
        "fastnoise-lite:open-simplex2" => fastnoise(NoiseType::OpenSimplex2),
        _ => return None,
    };
    let values: Vec<f64> = stability::spectrum_slice(3)
        .par_iter()
        .map(|p| f(p))
        .collect();
    let period = stability::period_of(&*f, 0, stability::PERIOD_SEARCH);
    Some(stability::quality(&values, period))
}

/// A `fastnoise-lite` noise at frequency 1 (one unit is one lattice
/// cell, as in Salt).
fn fastnoise_lite(ty: fastnoise_lite::NoiseType) -> fastnoise_lite::FastNoiseLite {
    let mut f = fastnoise_lite::FastNoiseLite::new();
    f.set_noise_type(Some(ty));
    f.set_frequency(Some(1.0));
    f
}

/// Points as `fastnoise-lite` takes them (f32; z = 0 in 2D).
fn fastnoise_lite_points(pts: &[Vec<f64>]) -> Vec<[f32; 3]> {
    pts.iter()
        .map(|p| {
            [
                p[0] as f32,
                p[1] as f32,
                p.get(2).copied().unwrap_or(0.0) as f32,
            ]
        })
        .collect()
}

/// The sum of `f` over `pts` in `dim` (2 or 3) dimensions, on the pool's
/// threads.
fn fastnoise_lite_sum(f: &fastnoise_lite::FastNoiseLite, dim: usize, pts: &[[f32; 3]]) -> f64 {
    pts.par_iter()
        .map(|p| {
            f64::from(if dim == 2 {
                f.get_noise_2d(p[0], p[1])
            } else {
                f.get_noise_3d(p[0], p[1], p[2])
            })
        })
        .sum()
}

/// `fastnoise-lite`'s noises in 2D and 3D, on the pool's threads: the
/// fastest Rust peer.
fn fastnoise_lite_peers(
    dim: usize,
    pts: &[Vec<f64>],
    runs: usize,
) -> Vec<(&'static str, (f64, f64, f64))> {
    use fastnoise_lite::NoiseType;
    let pts = fastnoise_lite_points(pts);
    [
        ("fastnoise-lite:perlin", NoiseType::Perlin),
        ("fastnoise-lite:value", NoiseType::Value),
        ("fastnoise-lite:open-simplex2", NoiseType::OpenSimplex2),
    ]
    .into_iter()
    .map(|(name, ty)| {
        let f = fastnoise_lite(ty);
        let t = time(runs, pts.len(), || {
            std::hint::black_box(fastnoise_lite_sum(&f, dim, &pts));
        });
        (name, t)
    })
    .collect()
}

/// The CSV text (`bench.csv`).
pub fn csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "method,dim,backend,device,driver,points,runs,median_ns,min_ns,max_ns,max_error,rms_error,alu_ops,table_lookups,texture_fetches,alu_ops_o0,power_below_band,power_above_band,anisotropy,period_x,vs_fastnoise_lite\n",
    );
    let err = |e: Option<f64>| e.map_or("not comparable".to_string(), |v| format!("{v:e}"));
    for r in rows {
        let quality = r.quality.map_or(",,,".to_string(), |q| {
            let period = q
                .period
                .map_or(format!("none up to {}", stability::PERIOD_SEARCH), |p| {
                    p.to_string()
                });
            format!(
                "{:.5},{:.5},{:.4},{period}",
                q.power_below_band, q.power_above_band, q.anisotropy
            )
        });
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{:.4},{:.4},{:.4},{},{},{},{},{},{},{quality},{}\n",
            r.method.replace(',', ";"),
            r.dim,
            r.backend,
            r.device.replace(',', ";"),
            r.driver.replace(',', ";"),
            r.points,
            r.runs,
            r.median_ns,
            r.min_ns,
            r.max_ns,
            err(r.max_error),
            err(r.rms_error),
            r.alu,
            r.table_lookups,
            r.texture_fetches,
            r.alu_unoptimized,
            r.vs_fastnoise_lite
                .map_or(String::new(), |v| format!("{v:.3}"))
        ));
    }
    s
}

/// The table `--noise auto` reads: method, dim, backend, speed, errors of
/// the Salt methods on the GPU and the interpreter.
pub fn auto_table(rows: &[Row]) -> String {
    let mut s = String::from("method,dim,backend,device,median_ns,max_error,rms_error\n");
    for r in rows
        .iter()
        .filter(|r| r.max_error.is_some() && matches!(r.backend, "gpu" | "interp"))
    {
        s.push_str(&format!(
            "{},{},{},{},{:.4},{:e},{:e}\n",
            r.method.replace(',', ";"),
            r.dim,
            r.backend,
            r.device.replace(',', ";"),
            r.median_ns,
            r.max_error.unwrap_or(f64::NAN),
            r.rms_error.unwrap_or(f64::NAN)
        ));
    }
    s
}
