//! Noise: the IR expansion (run by the interpreter) against the independent
//! f64 reference and the shared reference vectors, and the properties each
//! method must have.

use salt_compiler::ir::opt::OptLevel;
use salt_compiler::ir::NoiseKind;
use salt_compiler::noise::reference::{self, OlanoTexture};
use salt_compiler::noise::spec::{Spec, PRESETS};
use salt_compiler::noise::{eval_kernel, eval_kernel_at};
use salt_runtime::backend::Backend;
use salt_runtime::cpu::{CpuKernel, Lanes};
use salt_runtime::eval::{eval_rows, parse_csv};
use salt_runtime::kernel::RunOptions;
use salt_tests::value_bits64;
use std::path::Path;

fn vectors(name: &str, dim: usize) -> Vec<(Vec<f64>, f64)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("vectors")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let (_, rows) = parse_csv(&text, dim + 1).unwrap();
    rows.into_iter()
        .map(|r| (r[..dim].to_vec(), r[dim]))
        .collect()
}

/// The noise at `pts` on the interpreter, from the kernel at `-O0` and at
/// `-O2`, which must agree bit for bit.
fn eval(spec: &Spec, kind: NoiseKind, dim: usize, pts: &[Vec<f64>], f64_mode: bool) -> Vec<f64> {
    let opts = RunOptions::default();
    let run = |k: &salt_compiler::ir::Kernel| {
        if f64_mode {
            eval_rows::<f64>(k, pts, &opts).unwrap()
        } else {
            eval_rows::<f32>(k, pts, &opts).unwrap()
        }
    };
    let plain = run(&eval_kernel(spec, kind, dim));
    let optimized = run(&eval_kernel_at(spec, kind, dim, OptLevel::O2).unwrap());
    assert_bits_equal(
        &plain,
        &optimized,
        &format!("{} {kind:?} {dim}D", spec.ident()),
    );
    plain
}

fn assert_bits_equal(a: &[f64], b: &[f64], what: &str) {
    if let Some(i) = (0..a.len()).find(|&i| value_bits64(a[i]) != value_bits64(b[i])) {
        panic!(
            "{what}: -O2 gives {} where -O0 gives {} (point {i})",
            b[i], a[i]
        );
    }
}

fn assert_native_equal(pts: &[Vec<f64>], interp: &[f64], native: &[f64], what: &str) {
    if let Some(i) = (0..interp.len()).find(|&i| value_bits64(interp[i]) != value_bits64(native[i]))
    {
        panic!(
            "{what}: the native backend gives {} where the interpreter gives {} (point {i}: {:?})",
            native[i], interp[i], pts[i]
        );
    }
}

/// Every method, kind and dimension: `-O2` computes the same bits as
/// `-O0` on 10,000 points and special inputs, with fewer operations; the
/// native backend computes the interpreter's bits from both.
#[test]
fn optimized_noise_is_bit_identical_and_smaller() {
    use salt_compiler::ir::opt::Size;
    let mut report = String::new();
    for name in PRESETS {
        let spec = Spec::preset(name).unwrap();
        for kind in [NoiseKind::Snoise, NoiseKind::Pnoise, NoiseKind::Cell] {
            for dim in 1..=4 {
                let mut pts = points(dim, 10_000, 11 + dim as u64);
                for special in [f64::NAN, f64::INFINITY, -f64::INFINITY, -0.0, 1e30] {
                    pts.push(vec![special; dim]);
                }
                if kind == NoiseKind::Pnoise {
                    for (i, p) in pts.iter_mut().enumerate() {
                        p.extend((0..dim).map(|c| ((i + c) % 7) as f64));
                    }
                }
                let plain = eval_kernel(&spec, kind, dim);
                let optimized = eval_kernel_at(&spec, kind, dim, OptLevel::O2).unwrap();
                let (before, after) = (Size::of(&plain).ops, Size::of(&optimized).ops);
                assert!(
                    after <= before,
                    "{name} {kind:?} {dim}D: {before} -> {after} ops"
                );
                report.push_str(&format!("{name} {kind:?} {dim}D: {before} -> {after}\n"));
                let opts = RunOptions::default();
                let a = eval_rows::<f32>(&plain, &pts, &opts).unwrap();
                let b = eval_rows::<f32>(&optimized, &pts, &opts).unwrap();
                assert_bits_equal(&a, &b, &format!("{name} {kind:?} {dim}D"));
                // The native backend, from either kernel: the same bits.
                let native = RunOptions {
                    backend: Backend::Cpu,
                    ..RunOptions::default()
                };
                // One point at a time, scalar: the same bits too.
                let scalar =
                    CpuKernel::compile_with(&optimized, Lanes::One, salt_runtime::cpu::Isa::host())
                        .unwrap();
                assert!(!scalar.is_vectorized());
                let ids: Vec<u32> = (0..pts.len() as u32).collect();
                let inputs = salt_runtime::kernel::bind_all::<f32>(
                    &optimized,
                    &salt_runtime::eval::Rows::new(&optimized, &pts),
                    0..pts.len(),
                )
                .unwrap();
                let d = scalar.run(&inputs, &ids, pts.len(), &opts).unwrap();
                let d: Vec<f64> = d.into_iter().map(f64::from).collect();
                assert_native_equal(&pts, &a, &d, &format!("{name} {kind:?} {dim}D scalar"));
                for (k, level) in [(&plain, "-O0"), (&optimized, "-O2")] {
                    let c = eval_rows::<f32>(k, &pts, &native).unwrap();
                    assert_native_equal(&pts, &a, &c, &format!("{name} {kind:?} {dim}D {level}"));
                }
            }
        }
    }
    // Perlin's improved noise in 3D at most 130 operations (as `salt
    // bench` counts them): the expansion's 134 (the edge selectors in the
    // permutation pairs' spare bits, the fades and lerps fused) and the
    // optimizer's exact rules give 126; see docs/optimizer.md.
    let spec = Spec::preset("perlin02").unwrap();
    let k = eval_kernel_at(&spec, NoiseKind::Snoise, 3, OptLevel::O2).unwrap();
    let ops = salt_compiler::noise::cost::kernel_cost(&k).alu;
    assert!(ops <= 130, "perlin02 3D: {ops} ALU ops at -O2\n{report}");
    eprintln!("{report}");
}

/// Deterministic pseudo-random points: uniform in [-r, r]^d, plus negative
/// and large (1e4) magnitudes.
fn points(dim: usize, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut s = seed;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|i| {
            let r = [8.0, 64.0, 1e3, 1e4][i % 4];
            (0..dim).map(|_| (next() * 2.0 - 1.0) * r).collect()
        })
        .collect()
}

fn f32_round(p: &[f64]) -> Vec<f64> {
    p.iter().map(|x| *x as f32 as f64).collect()
}

#[test]
fn perlin02_matches_perlins_reference_vectors() {
    let rows = vectors("perlin02_improved_3d.csv", 3);
    assert_eq!(rows.len(), 2000);
    let spec = Spec::preset("perlin02").unwrap();
    let pts: Vec<Vec<f64>> = rows.iter().map(|r| r.0.clone()).collect();
    let got64 = eval(&spec, NoiseKind::Snoise, 3, &pts, true);
    let max64 = rows
        .iter()
        .zip(&got64)
        .map(|(r, g)| (r.1 - g).abs())
        .fold(0.0, f64::max);
    assert!(max64 < 1e-12, "f64 max error {max64:e}");
    // f32 arithmetic, against the f64 reference at the f32-rounded input.
    let got32 = eval(&spec, NoiseKind::Snoise, 3, &pts, false);
    let max32 = pts
        .iter()
        .zip(&got32)
        .map(|(p, g)| (reference::perlin02(&f32_round(p)) - g).abs())
        .fold(0.0, f64::max);
    assert!(max32 < 2e-6, "f32 max error {max32:e}");
    // Perlin's Java values (3.14 is his test input, not an approximation of PI).
    #[allow(clippy::approx_constant)]
    let x = 3.14;
    assert!((reference::perlin02_3(x, 42.0, 7.0) - 0.13691995878400012).abs() < 1e-15);
    assert!((reference::perlin02_3(-4.2, 10.0, 6.0) - 0.14208000000000043).abs() < 1e-15);
    assert_eq!(reference::fade(0.75), 0.896484375);
    println!("perlin02 3D vs Perlin: f64 max {max64:e}, f32 max {max32:e}");
}

#[test]
fn olano_matches_the_pinned_vectors_in_every_dimension() {
    let spec = Spec::preset("olano").unwrap();
    for dim in 1..=4 {
        let rows = vectors(&format!("olano_{dim}d.csv"), dim);
        let pts: Vec<Vec<f64>> = rows.iter().map(|r| r.0.clone()).collect();
        let got = eval(&spec, NoiseKind::Snoise, dim, &pts, true);
        let max = rows
            .iter()
            .zip(&got)
            .map(|(r, g)| (r.1 - g).abs())
            .fold(0.0, f64::max);
        assert!(max < 1e-12, "olano {dim}D f64 max error {max:e}");
        let got32 = eval(&spec, NoiseKind::Snoise, dim, &pts, false);
        let max32 = pts
            .iter()
            .zip(&got32)
            .map(|(p, g)| (reference::snoise(&spec, &f32_round(p)) - g).abs())
            .fold(0.0, f64::max);
        // f32 arithmetic on inputs up to 1000 (fractions keep ~2^-14 there).
        assert!(max32 < 2e-5, "olano {dim}D f32 max error {max32:e}");
        println!("olano {dim}D: f64 max {max:e}, f32 max {max32:e}");
    }
}

#[test]
fn every_method_expansion_matches_its_reference_in_f64() {
    for name in PRESETS {
        let spec = Spec::preset(name).unwrap();
        for dim in 1..=4 {
            let n = if *name == "value-cubic" && dim == 4 {
                2000
            } else {
                10_000
            };
            let pts = points(dim, n, 7 + dim as u64);
            let got = eval(&spec, NoiseKind::Snoise, dim, &pts, true);
            let max = pts
                .iter()
                .zip(&got)
                .map(|(p, g)| (reference::snoise(&spec, p) - g).abs())
                .fold(0.0, f64::max);
            assert!(
                max < 1e-12,
                "{name} {dim}D: max |interp f64 - reference| = {max:e}"
            );
        }
    }
}

#[test]
fn combinations_of_parts_match_their_reference() {
    for text in [
        "olano:hash=perm256",
        "gradient=corner,fade=quintic,hash=mod289",
        "perlin02:hash=pcg",
        "value:hash=mod61",
        "perlin85:fade=quintic",
        "olano:eval=texture-hw",
    ] {
        let spec = Spec::parse(text).unwrap();
        for dim in 1..=4 {
            let pts = points(dim, 2000, 99);
            let got = eval(&spec, NoiseKind::Snoise, dim, &pts, true);
            let max = pts
                .iter()
                .zip(&got)
                .map(|(p, g)| (reference::snoise(&spec, p) - g).abs())
                .fold(0.0, f64::max);
            assert!(max < 1e-12, "{text} {dim}D: {max:e}");
        }
    }
}

#[test]
fn unknown_method_names_list_the_valid_ones() {
    let e = Spec::parse("perlin03").unwrap_err();
    assert!(
        e.contains(
            "valid methods are value, value-cubic, perlin85, perlin02, olano, olano-texture, cell"
        ),
        "{e}"
    );
    let e = Spec::parse("olano:hash=md5").unwrap_err();
    assert!(
        e.contains("valid values are perm256, mod61, mod289, pcg"),
        "{e}"
    );
}

fn raw(spec: &Spec, dim: usize, pts: &[Vec<f64>]) -> Vec<f64> {
    let k = salt_compiler::noise::eval_kernel_with(spec, NoiseKind::Snoise, dim, false);
    eval_rows::<f64>(&k, pts, &RunOptions::default()).unwrap()
}

#[test]
fn olano_lower_dimensions_are_exact_slices() {
    let spec = Spec::preset("olano").unwrap();
    let pts2 = points(2, 2000, 3);
    let r2 = raw(&spec, 2, &pts2);
    let p3: Vec<Vec<f64>> = pts2.iter().map(|p| vec![p[0], p[1], 0.0]).collect();
    let p4: Vec<Vec<f64>> = pts2.iter().map(|p| vec![p[0], p[1], 0.0, 0.0]).collect();
    let p1: Vec<Vec<f64>> = pts2.iter().map(|p| vec![p[0]]).collect();
    let p2y0: Vec<Vec<f64>> = pts2.iter().map(|p| vec![p[0], 0.0]).collect();
    let (r3, r4, r1, r2y0) = (
        raw(&spec, 3, &p3),
        raw(&spec, 4, &p4),
        raw(&spec, 1, &p1),
        raw(&spec, 2, &p2y0),
    );
    for i in 0..pts2.len() {
        // The unscaled lattice sums are equal bit for bit.
        assert_eq!(r2[i], r3[i], "2D vs 3D at z = 0, point {:?}", pts2[i]);
        assert_eq!(r2[i], r4[i], "2D vs 4D at z = w = 0");
        assert_eq!(r1[i], r2y0[i], "1D vs 2D at y = 0");
    }
    // The user-visible values differ by the documented factors (2/d).
    let s2 = eval(&spec, NoiseKind::Snoise, 2, &pts2, true);
    let s3 = eval(&spec, NoiseKind::Snoise, 3, &p3, true);
    for i in 0..pts2.len() {
        assert!(
            (s2[i] - 1.5 * s3[i]).abs() <= 1e-15,
            "snoise2 = 1.5 snoise3(z = 0)"
        );
    }
}

#[test]
fn olano_texture_reproduces_texels_and_stays_near_olano() {
    let exact = Spec::preset("olano-texture").unwrap();
    let olano = Spec::preset("olano").unwrap();
    let tex = OlanoTexture::new(exact.texels);
    // At texel centres (multiples of 1/texels) the filter returns the texel.
    let n = exact.texels as f64;
    let pts: Vec<Vec<f64>> = (0..500)
        .map(|i| {
            vec![
                (i % 61) as f64 / n + (i / 61) as f64,
                ((i * 7) % 97) as f64 / n,
            ]
        })
        .collect();
    let got = eval(&exact, NoiseKind::Snoise, 2, &pts, true);
    for (p, g) in pts.iter().zip(&got) {
        let t = tex.texel((p[0] * n).round() as i64, (p[1] * n).round() as i64);
        assert_eq!(*g, t[0], "texel centre {p:?}");
    }
    // Elsewhere it is within the interpolation error of the exact noise.
    for dim in 1..=4 {
        let pts = points(dim, 4000, 11);
        let a = eval(&exact, NoiseKind::Snoise, dim, &pts, true);
        let b = eval(&olano, NoiseKind::Snoise, dim, &pts, true);
        let max = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        let rms = (a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            / a.len() as f64)
            .sqrt();
        // Bilinear interpolation of a C2 function sampled at h = 1/4 has
        // error <= h^2/8 max|f''|. Measured at 4 texels/unit (max, rms):
        // 1D 0.087, 0.045; 2D 0.107, 0.034; 3D 0.074, 0.022; 4D 0.053, 0.015.
        assert!(
            max < 0.15 && rms < 0.06,
            "olano-texture {dim}D differs from olano by max {max}, rms {rms}"
        );
        println!("olano-texture {dim}D at 4 texels/unit: max |difference| from olano {max:.4}, rms {rms:.4}");
    }
}

#[test]
fn gradient_noise_is_zero_at_lattice_points() {
    for name in ["perlin85", "perlin02", "olano"] {
        let spec = Spec::preset(name).unwrap();
        for dim in 1..=4 {
            let pts: Vec<Vec<f64>> = (0..200)
                .map(|i| {
                    (0..dim)
                        .map(|j| ((i * 7 + j * 13) % 41) as f64 - 20.0)
                        .collect()
                })
                .collect();
            for v in eval(&spec, NoiseKind::Snoise, dim, &pts, true) {
                assert_eq!(v, 0.0, "{name} {dim}D at a lattice point");
            }
        }
    }
}

/// Largest jump of the numerical derivative of order `order` across x = 1
/// (a cell face), for 1D noise of `name`.
fn face_jump(name: &str, order: u32) -> f64 {
    let spec = Spec::preset(name).unwrap();
    let f = |x: f64| reference::snoise(&spec, &[x, 0.37, 0.61]);
    let h = 1e-4;
    let d = |x: f64| match order {
        1 => (f(x + h) - f(x - h)) / (2.0 * h),
        _ => (f(x + h) - 2.0 * f(x) + f(x - h)) / (h * h),
    };
    (0..20)
        .map(|i| (d(i as f64 + 1.0 + 2.0 * h) - d(i as f64 + 1.0 - 2.0 * h)).abs())
        .fold(0.0, f64::max)
}

#[test]
fn fades_give_c1_and_c2_continuity_across_cell_faces() {
    // Value across a face: continuous for all.
    for name in ["perlin85", "perlin02", "olano"] {
        assert!(face_jump(name, 1) < 1e-2, "{name}: first derivative jumps");
    }
    // Second derivative: the cubic fade jumps, the quintic does not.
    let cubic = face_jump("perlin85", 2);
    let quintic = face_jump("perlin02", 2);
    assert!(
        cubic > 0.1,
        "perlin85's second derivative should jump (got {cubic})"
    );
    assert!(
        quintic < 0.05,
        "perlin02's second derivative should be continuous (got {quintic})"
    );
}

#[test]
fn outputs_stay_within_documented_bounds_and_noise_averages_one_half() {
    let bounds = [
        ("value", 1.0),
        ("value-cubic", 1.6),
        ("perlin85", 1.0),
        ("perlin02", 1.1),
        ("olano", 1.0),
        ("cell", 1.0),
    ];
    for (name, bound) in bounds {
        let spec = Spec::preset(name).unwrap();
        for dim in 1..=4 {
            // Whole hash periods of many cells, so the sample mean converges.
            let n = if name == "value-cubic" {
                100_000
            } else {
                1_000_000
            };
            let pts: Vec<Vec<f64>> = points(dim, n, 5)
                .into_iter()
                .map(|p| {
                    p.iter()
                        .map(|x| (x * 1e3).rem_euclid(61.0 * 256.0))
                        .collect()
                })
                .collect();
            let mut sum = 0.0;
            for p in &pts {
                let v = reference::snoise(&spec, p);
                assert!(v.abs() <= bound, "{name} {dim}D: |{v}| > {bound} at {p:?}");
                sum += 0.5 + 0.5 * v;
            }
            let mean = sum / pts.len() as f64;
            assert!(
                (mean - 0.5).abs() < 0.01,
                "{name} {dim}D: mean of noise() = {mean}"
            );
        }
    }
}

#[test]
fn interpreter_noise_is_unsigned_in_zero_one() {
    for name in PRESETS {
        let spec = Spec::preset(name).unwrap();
        let v = eval(&spec, NoiseKind::Noise, 3, &points(3, 20_000, 1), false);
        assert!(v.iter().all(|x| (-0.3..=1.3).contains(x)), "{name}");
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        assert!((mean - 0.5).abs() < 0.02, "{name} mean {mean}");
    }
}

#[test]
fn pnoise_repeats_with_its_period() {
    for name in ["perlin02", "olano", "value", "perlin85"] {
        let spec = Spec::preset(name).unwrap();
        for dim in 1..=4 {
            let per = [3.0, 5.0, 7.0, 4.0];
            let base = points(dim, 500, 21);
            let mut a = Vec::new();
            let mut b = Vec::new();
            for p in &base {
                let p: Vec<f64> = p.iter().map(|x| x / 100.0).collect();
                let mut r = p.clone();
                r.extend_from_slice(&per[..dim]);
                a.push(r);
                let mut q: Vec<f64> = p
                    .iter()
                    .enumerate()
                    .map(|(j, x)| x + per[j] * 2.0)
                    .collect();
                q.extend_from_slice(&per[..dim]);
                b.push(q);
            }
            let va = eval(&spec, NoiseKind::Pnoise, dim, &a, true);
            let vb = eval(&spec, NoiseKind::Pnoise, dim, &b, true);
            for (x, y) in va.iter().zip(&vb) {
                assert!(
                    (x - y).abs() < 1e-9,
                    "{name} {dim}D pnoise not periodic: {x} vs {y}"
                );
            }
        }
    }
}

#[test]
fn cellnoise_is_constant_within_a_cell_and_in_zero_one() {
    let spec = Spec::preset("cell").unwrap();
    let cells = points(3, 300, 4);
    let mut a = Vec::new();
    let mut b = Vec::new();
    for c in &cells {
        let base: Vec<f64> = c.iter().map(|x| x.floor()).collect();
        a.push(base.iter().map(|x| x + 0.01).collect::<Vec<_>>());
        b.push(base.iter().map(|x| x + 0.98).collect::<Vec<_>>());
    }
    let va = eval(&spec, NoiseKind::Cell, 3, &a, false);
    let vb = eval(&spec, NoiseKind::Cell, 3, &b, false);
    assert_eq!(va, vb);
    assert!(va.iter().all(|v| (0.0..1.0).contains(v)));
}

/// A perm256 chain reads the two neighbours of a lattice point along an
/// axis from one entry of the pair table: half the reads of the plain
/// chain, which periodic noise keeps (its neighbours wrap at the period).
#[test]
fn perm_chains_read_one_pair_for_two_neighbours() {
    let reads = |name: &str, kind: NoiseKind, dim: usize| {
        let spec = Spec::preset(name).unwrap();
        let mut b = salt_compiler::ir::Builder::new("reads");
        let f = salt_compiler::noise::expand::function(&mut b, &spec, kind, dim);
        salt_compiler::noise::cost::cost(&b.kernel().functions()[f as usize]).table_lookups
    };
    // 3D: 1 + 2 + 4 pair reads for 8 corners (the plain chain: 2 + 4 + 8).
    assert_eq!(reads("perlin02", NoiseKind::Snoise, 3), 7);
    assert_eq!(reads("value", NoiseKind::Snoise, 3), 7);
    assert_eq!(reads("perlin02", NoiseKind::Snoise, 4), 15);
    // 2D perlin02 hashes (x, y, 0): 1 + 2 pair reads, then 4 plain ones.
    assert_eq!(reads("perlin02", NoiseKind::Snoise, 2), 7);
    // Catmull-Rom's offsets -1, 0 | 1, 2 pair up: 2 + 8 + 32 for 64 points.
    assert_eq!(reads("value-cubic", NoiseKind::Snoise, 3), 42);
    assert_eq!(reads("perlin02", NoiseKind::Pnoise, 3), 14);
    // The table of edge selectors serves the edge gradients up to 3D:
    // periodic 2D reads it, 4D (32 gradients from `h & 31`) does not.
    let tables = |dim: usize| {
        let spec = Spec::preset("perlin02").unwrap();
        let mut b = salt_compiler::ir::Builder::new("tables");
        let f = salt_compiler::noise::expand::function(&mut b, &spec, NoiseKind::Pnoise, dim);
        let body = &b.kernel().functions()[f as usize].body;
        body.tables()
            .iter()
            .map(|t| t.name.clone())
            .collect::<Vec<_>>()
    };
    assert!(
        tables(2).iter().any(|t| t == "salt_perm_edge"),
        "{:?}",
        tables(2)
    );
    assert!(
        !tables(4).iter().any(|t| t == "salt_perm_edge"),
        "{:?}",
        tables(4)
    );
}

/// Lattice neighbours are integer neighbours: beyond 2^24, where
/// `floor(x) + 1` rounds back to `floor(x)` in f32, the neighbour is still
/// `floor(x) + 1`, and below the saturated conversion the add wraps as the
/// IR's integers do. The noise's fraction is 0 there, so its value is the
/// lower corner's: the reference's, the same at -O0 and -O2.
#[test]
fn lattice_neighbours_are_integer_neighbours() {
    assert_eq!(reference::lattice(16_777_216.0, 1), 16_777_217);
    assert_eq!(reference::lattice(-3.0, -1), -4);
    assert_eq!(reference::lattice(1e30, 1), 2_147_483_521);
    assert_eq!(reference::lattice(-1e30, -1), i32::MAX as i64);
    assert_eq!(reference::lattice(f64::NAN, 1), 1);
    for name in ["perlin02", "value", "value-cubic", "olano"] {
        let spec = Spec::preset(name).unwrap();
        let pts = vec![vec![16_777_216.0, 3.0e7, -1e30]; 1];
        let plain = eval_kernel(&spec, NoiseKind::Snoise, 3);
        let optimized = eval_kernel_at(&spec, NoiseKind::Snoise, 3, OptLevel::O2).unwrap();
        let opts = RunOptions::default();
        let a = eval_rows::<f32>(&plain, &pts, &opts).unwrap();
        let b = eval_rows::<f32>(&optimized, &pts, &opts).unwrap();
        assert_bits_equal(&a, &b, name);
        let want = reference::snoise(&spec, &pts[0]);
        assert!(
            a[0].is_finite() && (a[0] - want).abs() < 1e-6,
            "{name}: {} vs {want}",
            a[0]
        );
    }
}

#[test]
fn hash_periods_are_exact() {
    use salt_compiler::noise::spec::Hash;
    for (hash, period) in [(Hash::Perm256, 256), (Hash::Mod61, 61), (Hash::Mod289, 289)] {
        // Periodic with `period`...
        for n in -1000..1000 {
            assert_eq!(
                reference::hash1(hash, n),
                reference::hash1(hash, n + period),
                "{hash:?}"
            );
        }
        // ... and with no smaller period.
        for q in 1..period {
            assert!(
                (0..period).any(|n| reference::hash1(hash, n) != reference::hash1(hash, n + q)),
                "{hash:?} has period {q}"
            );
        }
    }
    // The noise inherits it.
    for (name, period) in [("perlin02", 256.0), ("olano", 61.0)] {
        let spec = Spec::preset(name).unwrap();
        let pts = points(3, 500, 8);
        let shifted: Vec<Vec<f64>> = pts
            .iter()
            .map(|p| vec![p[0] / 64.0 + period, p[1] / 64.0, p[2] / 64.0])
            .collect();
        let orig: Vec<Vec<f64>> = pts
            .iter()
            .map(|p| vec![p[0] / 64.0, p[1] / 64.0, p[2] / 64.0])
            .collect();
        let a = eval(&spec, NoiseKind::Snoise, 3, &orig, true);
        let b = eval(&spec, NoiseKind::Snoise, 3, &shifted, true);
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (x - y).abs() < 1e-9,
                "{name} not periodic in x with {period}"
            );
        }
    }
}

#[test]
fn special_inputs_never_panic_and_are_documented() {
    // NaN propagates; infinities and huge magnitudes give finite values
    // or NaN but never an out-of-range table index or a panic.
    let specials = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        -0.0,
        0.0,
        1.0,
        -1.0,
        0.99999994,
        1e30,
        -1e30,
        2147483647.0,
        -2147483648.0,
    ];
    for name in PRESETS {
        let spec = Spec::preset(name).unwrap();
        for dim in 1..=4 {
            let pts: Vec<Vec<f64>> = specials.iter().map(|s| vec![*s; dim]).collect();
            let v32 = eval(&spec, NoiseKind::Snoise, dim, &pts, false);
            let v64 = eval(&spec, NoiseKind::Snoise, dim, &pts, true);
            assert!(
                v32[0].is_nan() || *name == "cell",
                "{name} {dim}D: NaN input gives {}",
                v32[0]
            );
            for (i, s) in specials.iter().enumerate().skip(3) {
                if s.is_finite() && s.abs() < 1e9 {
                    assert!(v64[i].is_finite(), "{name} {dim}D at {s}: {}", v64[i]);
                }
            }
        }
    }
}

/// Every noise expansion (each preset and combination part, kind and
/// dimension) is a valid kernel: the backends may assume it.
#[test]
fn every_noise_kernel_validates() {
    use salt_compiler::ir::validate::{validate, Stage};
    let extra = [
        "olano:hash=perm256",
        "gradient=corner,fade=quintic,hash=mod289",
        "perlin02:hash=pcg",
        "value:fade=catmull-rom",
        "olano:eval=texture-hw",
    ];
    let mut checked = 0;
    for name in PRESETS.iter().copied().chain(extra) {
        let spec = Spec::parse(name).unwrap();
        for kind in [
            NoiseKind::Noise,
            NoiseKind::Snoise,
            NoiseKind::Pnoise,
            NoiseKind::Cell,
        ] {
            for dim in 1..=4 {
                let k = eval_kernel(&spec, kind, dim);
                validate(&k, Stage::Final)
                    .unwrap_or_else(|e| panic!("{name} {kind:?} {dim}D: {e}"));
                checked += 1;
            }
        }
    }
    assert_eq!(checked, (PRESETS.len() + extra.len()) * 16);
}

#[test]
fn only_the_noise_a_shader_uses_is_emitted() {
    use salt_compiler::{compile_source, CompileOptions};
    let c = compile_source(
        "t.sl",
        "surface t() { Ci = noise(s); }",
        &CompileOptions::default(),
    );
    let k = &c.shader.unwrap().kernel;
    let names: Vec<&str> = k.functions().iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["salt_noise_perlin02_1"]);
    assert!(k.noise_textures().is_empty());
    let c = compile_source(
        "t.sl",
        "surface t() { Ci = noise(\"olano-texture\", P) + snoise(\"olano-texture\", P, 1); }",
        &CompileOptions::default(),
    );
    let k = &c.shader.unwrap().kernel;
    let names: Vec<&str> = k.functions().iter().map(|f| f.name.as_str()).collect();
    assert_eq!(
        names,
        ["salt_noise_olano_texture_3", "salt_snoise_olano_texture_4"]
    );
    assert_eq!(
        k.noise_textures().len(),
        1,
        "one texture serves every dimension"
    );
    // Fetch counts: 2 lookups in 3D and 4 in 4D, each 4 exact texel loads.
    let fetches: Vec<usize> = k
        .functions()
        .iter()
        .map(|f| salt_compiler::noise::cost::cost(f).texture_fetches)
        .collect();
    assert_eq!(fetches, [8, 16]);
}

/// Prints the per-method table of the closing note: max error against the
/// reference (f64 and f32) and the operation counts of each expansion.
/// `cargo test -p salt-tests --test noise report -- --ignored --nocapture`
#[test]
#[ignore]
fn report() {
    println!(
        "| method | dim | max err f64 | max err f32 | ALU ops | table lookups | texture fetches |"
    );
    println!("|---|---|---|---|---|---|---|");
    for name in PRESETS {
        let spec = Spec::preset(name).unwrap();
        for dim in 1..=4 {
            let pts: Vec<Vec<f64>> = points(dim, 20_000, 17)
                .into_iter()
                .map(|p| p.iter().map(|x| x / 1e4 * 64.0).collect())
                .collect();
            let g64 = eval(&spec, NoiseKind::Snoise, dim, &pts, true);
            let g32 = eval(&spec, NoiseKind::Snoise, dim, &pts, false);
            let e64 = pts
                .iter()
                .zip(&g64)
                .map(|(p, g)| (reference::snoise(&spec, p) - g).abs())
                .fold(0.0, f64::max);
            let e32 = pts
                .iter()
                .zip(&g32)
                .map(|(p, g)| (reference::snoise(&spec, &f32_round(p)) - g).abs())
                .fold(0.0, f64::max);
            let mut b = salt_compiler::ir::Builder::new("cost");
            let f = salt_compiler::noise::expand::function(&mut b, &spec, NoiseKind::Snoise, dim);
            let c = salt_compiler::noise::cost::cost(&b.kernel().functions()[f as usize]);
            println!(
                "| {name} | {dim} | {e64:.1e} | {e32:.1e} | {} | {} | {} |",
                c.alu, c.table_lookups, c.texture_fetches
            );
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// Any input, special values included, gives a finite value or NaN on
    /// every method and dimension: no panic, no out-of-range table index.
    #[test]
    fn any_input_is_safe(coords in proptest::collection::vec(proptest::prop_oneof![
        proptest::num::f64::ANY,
        proptest::prelude::Just(f64::NAN),
        proptest::prelude::Just(f64::INFINITY),
        proptest::prelude::Just(f64::NEG_INFINITY),
        proptest::prelude::Just(-0.0),
        -1e30..1e30f64,
        -3.0..3.0f64,
    ], 4)) {
        for name in PRESETS {
            let spec = Spec::preset(name).unwrap();
            for dim in 1..=4 {
                let p = vec![coords[..dim].to_vec()];
                for v in eval(&spec, NoiseKind::Snoise, dim, &p, false).iter().chain(&eval(&spec, NoiseKind::Snoise, dim, &p, true)) {
                    proptest::prop_assert!(v.is_nan() || v.abs() <= 2.0, "{} {}D at {:?}: {}", name, dim, p[0], v);
                }
            }
        }
    }
}
