//! `salt stability`: where each noise method stops being good, measured.
//! Each study writes `DIR/NAME.csv` and a chart ([`chart`]).
//!
//! - [`magnitude`]: f32 error against the f64 reference as |p| sweeps
//!   1e0..1e8, with and without the mitigation of reducing coordinates by
//!   the hash's period in f64 before they become f32.
//! - [`texture_rate`]: factored-texture error against Olano's exact noise
//!   as texels per lattice unit go 1..16, read exactly, filtered exactly,
//!   and filtered with 8-bit weights (most GPUs; lavapipe filters exactly).
//! - [`smoothness`]: the jump of the second derivative across a cell face,
//!   cubic fade against quintic.

pub mod chart;

use salt_compiler::ir::NoiseKind;
use salt_compiler::noise::spec::{Eval, Hash, Spec};
use salt_compiler::noise::{eval_kernel, reference};
use salt_runtime::eval::eval_rows;
use salt_runtime::kernel::RunOptions;

/// The magnitudes of the sweep: 10^(k/2), k = 0..=16.
pub fn magnitudes() -> Vec<f64> {
    (0..=16).map(|k| 10f64.powf(k as f64 / 2.0)).collect()
}

/// The lattice period of a method's hash in each axis, if it has one.
pub fn period(spec: &Spec) -> Option<f64> {
    match spec.hash {
        Hash::Perm256 => Some(256.0),
        Hash::Mod61 => Some(61.0),
        Hash::Mod289 => Some(289.0),
        Hash::Pcg => None,
    }
}

/// One point of the magnitude sweep.
#[derive(Clone, Debug)]
pub struct MagnitudeRow {
    pub method: String,
    /// `interp` or `gpu`.
    pub backend: &'static str,
    pub magnitude: f64,
    pub mitigated: bool,
    pub rms: f64,
    pub max: f64,
}

/// Seeded points whose coordinates lie in [m, 2m) (3D).
fn points_at(m: f64, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut s = seed | 1;
    (0..n)
        .map(|_| {
            (0..3)
                .map(|_| {
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    m * (1.0 + (s >> 11) as f64 / (1u64 << 53) as f64)
                })
                .collect()
        })
        .collect()
}

/// 3D noise in f32 (on the interpreter and, when given, the GPU) against
/// the f64 reference at the exact point, plain and (for periodic hashes)
/// with coordinates reduced modulo the period in f64 first.
pub fn magnitude(
    methods: &[&str],
    n: usize,
    gpu: Option<&salt_runtime::gpu::Gpu>,
) -> Vec<MagnitudeRow> {
    let mut rows = Vec::new();
    for m in methods {
        let spec = Spec::parse(m).expect("study methods parse");
        let k = eval_kernel(&spec, NoiseKind::Snoise, 3);
        for (i, mag) in magnitudes().into_iter().enumerate() {
            let pts = points_at(mag, n, 31 + i as u64);
            let want: Vec<f64> = pts.iter().map(|p| reference::snoise(&spec, p)).collect();
            let mut variants = vec![(false, pts.clone())];
            if let Some(per) = period(&spec) {
                let reduced = pts
                    .iter()
                    .map(|p| p.iter().map(|x| x.rem_euclid(per)).collect())
                    .collect();
                variants.push((true, reduced));
            }
            for (mitigated, input) in variants {
                let mut results = vec![(
                    "interp",
                    eval_rows::<f32>(&k, &input, &RunOptions::default())
                        .expect("noise kernels run"),
                )];
                if let Some(g) = gpu.and_then(|g| run_gpu(g, &k, &input)) {
                    results.push(("gpu", g));
                }
                for (backend, got) in results {
                    let (mut max, mut sum) = (0.0f64, 0.0);
                    for (g, w) in got.iter().zip(&want) {
                        let e = (g - w).abs();
                        max = max.max(e);
                        sum += e * e;
                    }
                    rows.push(MagnitudeRow {
                        method: m.to_string(),
                        backend,
                        magnitude: mag,
                        mitigated,
                        rms: (sum / n as f64).sqrt(),
                        max,
                    });
                }
            }
        }
    }
    rows
}

/// An eval kernel on the GPU at rows of points (`None` if it cannot run).
fn run_gpu(
    g: &salt_runtime::gpu::Gpu,
    k: &salt_compiler::ir::Kernel,
    pts: &[Vec<f64>],
) -> Option<Vec<f64>> {
    let n = pts.len();
    let dim = pts.first().map_or(0, Vec::len);
    let inputs: Vec<f32> = (0..dim)
        .flat_map(|c| pts.iter().map(move |p| p[c] as f32))
        .collect();
    let m = salt_compiler::backend::wgsl::emit(k).ok()?;
    let ids: Vec<u32> = (0..n as u32).collect();
    let out = g
        .run(
            k,
            &m,
            &salt_runtime::gpu::GpuBatch {
                n,
                inputs: &inputs,
                uniforms: &[],
                point_ids: &ids,
                textures: None,
                rays: None,
            },
            1000,
        )
        .ok()?;
    Some(out[..n].iter().map(|v| *v as f64).collect())
}

/// The first magnitude at which the RMS error on `backend` exceeds
/// `threshold` (`None`: not within the sweep).
pub fn breakdown(
    rows: &[MagnitudeRow],
    method: &str,
    backend: &str,
    mitigated: bool,
    threshold: f64,
) -> Option<f64> {
    rows.iter()
        .filter(|r| r.method == method && r.backend == backend && r.mitigated == mitigated)
        .find(|r| r.rms > threshold)
        .map(|r| r.magnitude)
}

/// One density of the texture study.
#[derive(Clone, Debug)]
pub struct TextureRow {
    pub texels: u32,
    /// `exact` (texel loads), `filtered` (exact bilinear weights, as
    /// lavapipe), `filtered-8bit` (weights rounded to 8 bits), on the
    /// interpreter; `gpu-exact`, `gpu-filtered` (the GPU's texture unit).
    pub mode: &'static str,
    pub rms: f64,
    pub max: f64,
}

/// Factored-texture error against Olano's exact noise (3D).
pub fn texture_rate(n: usize, gpu: Option<&salt_runtime::gpu::Gpu>) -> Vec<TextureRow> {
    let pts = crate::bench::points(3, n, 4242);
    let olano = Spec::parse("olano").expect("preset");
    let want: Vec<f64> = pts
        .iter()
        .map(|p| {
            let q: Vec<f64> = p.iter().map(|x| *x as f32 as f64).collect();
            reference::snoise(&olano, &q)
        })
        .collect();
    let mut rows = Vec::new();
    for texels in [1, 2, 3, 4, 6, 8, 12, 16] {
        for (mode, eval, quantize) in [
            ("exact", Eval::TextureExact, false),
            ("filtered", Eval::TextureHardware, false),
            ("filtered-8bit", Eval::TextureHardware, true),
        ] {
            let spec = Spec {
                eval,
                texels,
                ..olano
            };
            let k = eval_kernel(&spec, NoiseKind::Snoise, 3);
            let opts = RunOptions {
                quantize_filter_weights: quantize,
                ..RunOptions::default()
            };
            let mut runs = vec![(
                mode,
                eval_rows::<f32>(&k, &pts, &opts).expect("noise kernels run"),
            )];
            if let (Some(g), false) = (gpu, quantize) {
                let gpu_mode = if eval == Eval::TextureExact {
                    "gpu-exact"
                } else {
                    "gpu-filtered"
                };
                if let Some(v) = run_gpu(g, &k, &pts) {
                    runs.push((gpu_mode, v));
                }
            }
            for (mode, got) in runs {
                let (mut max, mut sum) = (0.0f64, 0.0);
                for (g, w) in got.iter().zip(&want) {
                    max = max.max((g - w).abs());
                    sum += (g - w) * (g - w);
                }
                rows.push(TextureRow {
                    texels,
                    mode,
                    rms: (sum / n as f64).sqrt(),
                    max,
                });
            }
        }
    }
    rows
}

/// Weights of a one-sided second-derivative stencil over the points
/// 0, h, ..., 6h: exact for polynomials of degree 6 (noise along a line
/// inside a cell is one, for cubic and quintic fades alike).
fn one_sided_weights() -> [f64; 7] {
    // Solve sum_k w_k k^j = 2 * [j == 2] (j = 0..6), h = 1.
    let n = 7;
    let mut a = vec![vec![0.0f64; n + 1]; n];
    for (j, row) in a.iter_mut().enumerate() {
        for (k, x) in row.iter_mut().take(n).enumerate() {
            *x = (k as f64).powi(j as i32);
        }
        row[n] = if j == 2 { 2.0 } else { 0.0 };
    }
    // Gauss-Jordan elimination with partial pivoting.
    for c in 0..n {
        let p = (c..n)
            .max_by(|x, y| a[*x][c].abs().total_cmp(&a[*y][c].abs()))
            .expect("rows");
        a.swap(c, p);
        let pivot = a[c].clone();
        for (r, row) in a.iter_mut().enumerate() {
            if r != c {
                let f = row[c] / pivot[c];
                for (x, pv) in row.iter_mut().zip(&pivot).skip(c) {
                    *x -= f * pv;
                }
            }
        }
    }
    std::array::from_fn(|k| a[k][n] / a[k][k])
}

/// The largest jump of d²/dx² of a method's f64 noise across the face
/// x = i, over `lines` seeded lines (y, z fixed) and faces i = -4..4.
pub fn second_derivative_jump(method: &str, lines: usize) -> f64 {
    let spec = Spec::parse(method).expect("study methods parse");
    let w = one_sided_weights();
    let h = 0.05;
    let pts = crate::bench::points(2, lines, 77);
    let mut worst = 0.0f64;
    for yz in &pts {
        for face in -4..=4 {
            let x0 = face as f64;
            let f = |x: f64| reference::snoise(&spec, &[x, yz[0] + 0.37, yz[1] + 0.61]);
            let right: f64 = (0..7).map(|k| w[k] * f(x0 + k as f64 * h)).sum::<f64>() / (h * h);
            let left: f64 = (0..7).map(|k| w[k] * f(x0 - k as f64 * h)).sum::<f64>() / (h * h);
            worst = worst.max((right - left).abs());
        }
    }
    worst
}

/// The repetition period of a method along `axis` (0..3 of 3D noise):
/// [`period_of`] its f64 reference.
pub fn measured_period(method: &str, axis: usize, max: u32) -> Option<u32> {
    let spec = Spec::parse(method).expect("study methods parse");
    period_of(&|p: &[f64]| reference::snoise(&spec, p), axis, max)
}

/// The smallest integer shift T in 1..=max with f(p + T e) = f(p) (to
/// 1e-12) along `axis` at every one of 64 seeded 3D points (`None`: none
/// up to `max`).
pub fn period_of(f: &dyn Fn(&[f64]) -> f64, axis: usize, max: u32) -> Option<u32> {
    let pts = crate::bench::points(3, 64, 5);
    let base: Vec<f64> = pts.iter().map(|p| f(p)).collect();
    (1..=max).find(|t| {
        pts.iter().zip(&base).all(|(p, b)| {
            let mut q = [p[0], p[1], p[2]];
            q[axis] += *t as f64;
            (f(&q) - b).abs() < 1e-12
        })
    })
}

/// A bump-mapped plane lit at a grazing angle, its displacement from the
/// given noise method: a cubic fade's second-derivative jumps show as
/// creases along the lattice in the shading.
pub fn bump_image(method: &str, size: usize) -> Result<salt_runtime::render::Image, String> {
    let src = "surface bumps() {
        point Pd = P + normalize(N) * 0.12 * noise(P * 4);
        normal Nf = faceforward(normalize(calculatenormal(Pd)), I);
        vector H = normalize(vector(0.35, 0.3, -1));
        /* A tight highlight: its edges follow the normals' curvature. */
        float spec = pow(max(0, Nf . H), 60);
        Ci = color(0.1) + color(0.35) * max(0, Nf . H) + color(0.8) * spec;
        Oi = 1;
    }";
    let mut opts = salt_compiler::CompileOptions::default();
    opts.lower.noise_method = method.into();
    let c = salt_compiler::compile_source("bumps.sl", src, &opts);
    let k = &c
        .shader
        .as_ref()
        .ok_or_else(|| c.render_diagnostics())?
        .kernel;
    let scene = salt_runtime::scene::Scene::new(salt_runtime::scene::Primitive::Plane);
    salt_runtime::render::render_default(k, &scene, size, size, 1, &RunOptions::default())
        .map_err(|e| e.to_string())
}

/// Correlation of noise(x) with noise(-x) in 1D over seeded points (f64):
/// about 0 for a hash without symmetry; `x^2 mod 61` gives lattice points
/// x and -x the same gradient, so 1D gradient noise becomes odd
/// (correlation -1).
pub fn mirror_correlation(method: &str, n: usize) -> f64 {
    let spec = Spec::parse(method).expect("study methods parse");
    let pts = crate::bench::points(1, n, 11);
    let a: Vec<f64> = pts.iter().map(|p| reference::snoise(&spec, p)).collect();
    let b: Vec<f64> = pts
        .iter()
        .map(|p| reference::snoise(&spec, &[-p[0]]))
        .collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (ma, mb) = (mean(&a), mean(&b));
    let cov: f64 = a.iter().zip(&b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma) * (x - ma)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb) * (y - mb)).sum();
    cov / (va * vb).sqrt()
}

/// The distinct values `x^2 mod 61` takes for x in 0..61 (31: the
/// quadratic residues and 0).
pub fn mod61_range() -> usize {
    let mut v: Vec<u32> = (0..61u32).map(|x| x * x % 61).collect();
    v.sort_unstable();
    v.dedup();
    v.len()
}

/// The special inputs of the study, as (label, value).
pub const SPECIAL_INPUTS: &[(&str, f64)] = &[
    ("NaN", f64::NAN),
    ("+inf", f64::INFINITY),
    ("-inf", f64::NEG_INFINITY),
    ("-0", -0.0),
    ("0", 0.0),
    ("3", 3.0),
    ("3 - ulp", 2.9999998),
    ("-3 + ulp", -2.9999998),
    ("1e30", 1e30),
    ("-1e30", -1e30),
];

/// One special input of one method: the value on each backend (3D, the
/// input in every coordinate).
#[derive(Clone, Debug)]
pub struct SpecialRow {
    pub method: String,
    pub input: &'static str,
    pub interp: f32,
    pub gpu: Option<f32>,
}

/// Whether two results agree: both NaN, equal infinities, or within 1e-6.
pub fn agree(a: f32, b: f32) -> bool {
    (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() <= 1e-6
}

/// Every preset at every special input, on the interpreter and the GPU.
pub fn special_inputs(gpu: Option<&salt_runtime::gpu::Gpu>) -> Vec<SpecialRow> {
    let mut rows = Vec::new();
    for m in salt_compiler::noise::spec::PRESETS {
        let spec = Spec::parse(m).expect("preset");
        let k = eval_kernel(&spec, NoiseKind::Snoise, 3);
        let pts: Vec<Vec<f64>> = SPECIAL_INPUTS.iter().map(|(_, v)| vec![*v; 3]).collect();
        let interp = eval_rows::<f32>(&k, &pts, &RunOptions::default()).expect("noise kernels run");
        let on_gpu = gpu.and_then(|g| run_gpu(g, &k, &pts));
        for (i, (label, _)) in SPECIAL_INPUTS.iter().enumerate() {
            rows.push(SpecialRow {
                method: m.to_string(),
                input: label,
                interp: interp[i] as f32,
                gpu: on_gpu.as_ref().map(|v| v[i] as f32),
            });
        }
    }
    rows
}

/// Samples per side of the spectrum's 2D slice, and its spacing in
/// lattice units (the slice spans 32 cells).
pub const SPECTRUM_N: usize = 256;
pub const SPECTRUM_DX: f64 = 0.125;

/// The sample points of the spectrum's 2D slice of `dim`-D noise (2..=4;
/// the other coordinates 0.5 and 0.25), row-major.
pub fn spectrum_slice(dim: usize) -> Vec<Vec<f64>> {
    let n = SPECTRUM_N;
    (0..n * n)
        .map(|i| {
            let (x, y) = ((i % n) as f64 * SPECTRUM_DX, (i / n) as f64 * SPECTRUM_DX);
            [x + 0.31, y + 0.17, 0.5, 0.25][..dim.clamp(2, 4)].to_vec()
        })
        .collect()
}

/// The power spectrum of a 2D slice of a method's `dim`-D noise (f64
/// reference): [`power_spectrum_of`] its values on [`spectrum_slice`].
pub fn power_spectrum(method: &str, dim: usize) -> Vec<f64> {
    let spec = Spec::parse(method).expect("study methods parse");
    let values: Vec<f64> = spectrum_slice(dim)
        .iter()
        .map(|p| reference::snoise(&spec, p))
        .collect();
    power_spectrum_of(&values)
}

/// |F(kx, ky)|^2 of `SPECTRUM_N`^2 row-major samples with their mean
/// removed, row-major, by a separable DFT (lines in parallel). A direct
/// DFT of 256-sample lines costs about 0.1 s on two cores, so no FFT
/// crate is pulled in for it.
pub fn power_spectrum_of(values: &[f64]) -> Vec<f64> {
    use rayon::prelude::*;
    let n = SPECTRUM_N;
    assert_eq!(values.len(), n * n, "a spectrum takes SPECTRUM_N^2 samples");
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let mut re: Vec<f64> = values.iter().map(|v| v - mean).collect();
    let mut im = vec![0.0; n * n];
    let (cos, sin): (Vec<f64>, Vec<f64>) = (0..n)
        .map(|k| {
            let a = -2.0 * std::f64::consts::PI * k as f64 / n as f64;
            (a.cos(), a.sin())
        })
        .unzip();
    // The DFT of one line of (re, im).
    let dft = |r0: &[f64], i0: &[f64]| -> Vec<(f64, f64)> {
        (0..n)
            .map(|k| {
                let (mut sr, mut si) = (0.0, 0.0);
                for (j, (a, b)) in r0.iter().zip(i0).enumerate() {
                    let t = (j * k) % n;
                    sr += a * cos[t] - b * sin[t];
                    si += a * sin[t] + b * cos[t];
                }
                (sr, si)
            })
            .collect()
    };
    // Rows, then columns.
    for pass in 0..2 {
        let at = |line: usize, i: usize| {
            if pass == 0 {
                line * n + i
            } else {
                i * n + line
            }
        };
        let lines: Vec<Vec<(f64, f64)>> = (0..n)
            .into_par_iter()
            .map(|line| {
                let (r0, i0): (Vec<f64>, Vec<f64>) =
                    (0..n).map(|i| (re[at(line, i)], im[at(line, i)])).unzip();
                dft(&r0, &i0)
            })
            .collect();
        for (line, out) in lines.iter().enumerate() {
            for (k, (r, i)) in out.iter().enumerate() {
                re[at(line, k)] = *r;
                im[at(line, k)] = *i;
            }
        }
    }
    re.iter().zip(&im).map(|(a, b)| a * a + b * b).collect()
}

/// Frequency (cycles per lattice unit, signed) of DFT index `k`.
fn freq(k: usize) -> f64 {
    let n = SPECTRUM_N as f64;
    let k = if k > SPECTRUM_N / 2 {
        k as f64 - n
    } else {
        k as f64
    };
    k / (n * SPECTRUM_DX)
}

/// The radially averaged spectrum: (frequency, mean power) per ring of
/// width 1/32 cycles per unit, up to the Nyquist frequency (4).
pub fn radial(power: &[f64]) -> Vec<(f64, f64)> {
    let n = SPECTRUM_N;
    let step = 1.0 / (n as f64 * SPECTRUM_DX);
    let rings = n / 2;
    let mut sum = vec![0.0; rings];
    let mut count = vec![0usize; rings];
    for ky in 0..n {
        for kx in 0..n {
            let f = (freq(kx).powi(2) + freq(ky).powi(2)).sqrt();
            let r = (f / step).round() as usize;
            if r > 0 && r < rings {
                sum[r] += power[ky * n + kx];
                count[r] += 1;
            }
        }
    }
    (1..rings)
        .filter(|r| count[*r] > 0)
        .map(|r| (r as f64 * step, sum[r] / count[r] as f64))
        .collect()
}

/// Fraction of the spectrum's power at frequencies below `f` cycles/unit.
pub fn power_below(power: &[f64], f: f64) -> f64 {
    let n = SPECTRUM_N;
    let (mut below, mut total) = (0.0, 0.0);
    for ky in 0..n {
        for kx in 0..n {
            let p = power[ky * n + kx];
            total += p;
            if (freq(kx).powi(2) + freq(ky).powi(2)).sqrt() < f {
                below += p;
            }
        }
    }
    below / total
}

/// Anisotropy at 0.25-1 cycles per unit: mean power within 15 degrees of
/// the axes over mean power within 15 degrees of the diagonals (1 for an
/// isotropic noise).
pub fn anisotropy(power: &[f64]) -> f64 {
    let n = SPECTRUM_N;
    let (mut axes, mut na, mut diag, mut nd) = (0.0, 0usize, 0.0, 0usize);
    for ky in 0..n {
        for kx in 0..n {
            let (fx, fy) = (freq(kx), freq(ky));
            let f = (fx * fx + fy * fy).sqrt();
            if !(0.25..=1.0).contains(&f) {
                continue;
            }
            let a = fy.abs().atan2(fx.abs()).to_degrees(); // 0..90
            if !(15.0..=75.0).contains(&a) {
                axes += power[ky * n + kx];
                na += 1;
            } else if (a - 45.0).abs() < 15.0 {
                diag += power[ky * n + kx];
                nd += 1;
            }
        }
    }
    (axes / na as f64) / (diag / nd as f64)
}

/// The period search's limit, in lattice cells.
pub const PERIOD_SEARCH: u32 = 300;

/// What the speed-vs-quality chart plots of one method in 3D, from the
/// values a backend computed on [`spectrum_slice`] (so a texture
/// evaluation's sampling error shows) and the method's period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quality {
    /// Share of the slice's spectral power below 0.25 cycles per lattice
    /// unit (value noise keeps much of its power there).
    pub power_below_band: f64,
    /// Share above 1 cycle per lattice unit (where a texture's sampling
    /// or a hash's artefacts add power).
    pub power_above_band: f64,
    /// Power near the axes over power near the diagonals (1: isotropic).
    pub anisotropy: f64,
    /// The repetition period along x (`None`: none up to
    /// [`PERIOD_SEARCH`]; longer is better).
    pub period: Option<u32>,
}

impl Quality {
    /// The power outside the band of 0.25 to 1 cycles per unit, where
    /// band-limited lattice noise keeps its energy (lower is better: the
    /// octaves of fBm then overlap less).
    pub fn out_of_band(&self) -> f64 {
        self.power_below_band + self.power_above_band
    }
}

/// The [`Quality`] of a noise from its values on the 3D slice and its
/// period.
pub fn quality(slice_values: &[f64], period: Option<u32>) -> Quality {
    let power = power_spectrum_of(slice_values);
    Quality {
        power_below_band: power_below(&power, 0.25),
        power_above_band: 1.0 - power_below(&power, 1.0),
        anisotropy: anisotropy(&power),
        period,
    }
}

/// Mean, variance, min, max and a 24-bin histogram over [-1.2, 1.2] of a
/// method's `dim`-D noise at seeded points (f64 reference).
pub struct Statistics {
    pub mean: f64,
    pub variance: f64,
    pub min: f64,
    pub max: f64,
    pub histogram: Vec<usize>,
}

pub fn statistics(method: &str, dim: usize, n: usize) -> Statistics {
    let spec = Spec::parse(method).expect("study methods parse");
    let v: Vec<f64> = crate::bench::points(dim, n, 23)
        .iter()
        .map(|p| reference::snoise(&spec, p))
        .collect();
    let mean = v.iter().sum::<f64>() / n as f64;
    let variance = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
    let mut histogram = vec![0; 24];
    for x in &v {
        let b = ((x + 1.2) / 0.1).floor().clamp(0.0, 23.0) as usize;
        histogram[b] += 1;
    }
    Statistics {
        mean,
        variance,
        min: v.iter().copied().fold(f64::MAX, f64::min),
        max: v.iter().copied().fold(f64::MIN, f64::max),
        histogram,
    }
}
