//! `salt bench` and `--noise auto`: the quick bench covers every method and
//! dimension with finite, positive figures and draws its chart; two error
//! figures are recomputed through independent code; `auto` picks methods
//! whose error is really within the tolerance.

use salt_cli::bench::{self, BenchOptions};
use salt_compiler::ir::NoiseKind;
use salt_compiler::noise::spec::Spec;
use salt_compiler::noise::{eval_kernel, reference};
use salt_compiler::{compile_source, CompileOptions};
use salt_runtime::eval::eval_rows;
use salt_runtime::kernel::RunOptions;

/// Max and RMS of `got - want`.
fn errors(got: &[f64], want: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut max, mut sum) = (0.0f64, 0.0);
    for (g, w) in got.iter().zip(want) {
        max = max.max((g - w).abs());
        sum += (g - w) * (g - w);
    }
    (max, (sum / got.len() as f64).sqrt())
}

#[test]
fn quick_bench_covers_every_method_and_dimension_and_draws_the_chart() {
    let gpu = salt_tests::gpu();
    let dims = vec![1, 2, 3, 4];
    // lavapipe spends most of this test compiling pipelines, so the GPU's
    // rows are timed in 3D only unless SALT_FULL_BENCH=1 asks for every
    // dimension (the GPU's values in every dimension are tests/tests/it/noise.rs's).
    let gpu_dims = if std::env::var_os("SALT_FULL_BENCH").is_some() {
        dims.clone()
    } else {
        vec![3]
    };
    let opts = BenchOptions {
        quick: true,
        gpu: false,
        interp: true,
        cpu: true,
        dims: dims.clone(),
        level: salt_compiler::ir::opt::OptLevel::O2,
    };
    let mut rows = bench::run(&opts, None);
    if let Some(gpu) = gpu {
        let on_gpu = BenchOptions {
            gpu: true,
            interp: false,
            cpu: false,
            dims: gpu_dims.clone(),
            ..opts
        };
        rows.extend(
            bench::run(&on_gpu, Some(gpu))
                .into_iter()
                .filter(|r| r.backend == "gpu"),
        );
    }
    // The optimizer never adds operations, and it removes some from
    // Perlin's improved noise (shift by zero, masks before table reads).
    for r in &rows {
        assert!(
            r.alu <= r.alu_unoptimized || r.method.starts_with("noise-crate"),
            "{} {}D: {} > {} ops",
            r.method,
            r.dim,
            r.alu,
            r.alu_unoptimized
        );
    }
    let perlin = rows
        .iter()
        .find(|r| r.method == "perlin02" && r.dim == 3)
        .expect("perlin02 3D");
    assert!(
        perlin.alu < perlin.alu_unoptimized,
        "perlin02 3D: {} ops at -O2, {} at -O0",
        perlin.alu,
        perlin.alu_unoptimized
    );
    let backends = |d: usize| -> &[&str] {
        if gpu.is_some() && gpu_dims.contains(&d) {
            &["gpu", "interp", "cpu", "native"]
        } else {
            &["interp", "cpu", "native"]
        }
    };
    for m in bench::methods() {
        for &d in &dims {
            for b in backends(d) {
                let r = rows
                    .iter()
                    .find(|r| r.method == m && r.dim == d && r.backend == *b)
                    .unwrap_or_else(|| panic!("no row for {m} {d}D {b}"));
                assert!(r.median_ns.is_finite() && r.median_ns > 0.0, "{m} {d}D {b}");
                assert!(r.min_ns <= r.median_ns && r.median_ns <= r.max_ns);
                assert!(r.runs >= 5 && r.points > 0);
                let (max, rms) = (r.max_error.unwrap(), r.rms_error.unwrap());
                assert!(max.is_finite() && rms.is_finite() && rms <= max, "{m} {d}D");
            }
        }
    }
    // The native backend on one thread too, in 2D and 3D with its speed
    // against fastnoise-lite's Perlin noise timed in alternation: a ratio
    // near the two rows' (the pairs are timed apart from the rows, on a
    // machine whose speed drifts, so only within a factor of 3; this test
    // is a binary of its own, so no other suite runs beside it).
    for m in bench::methods() {
        for &d in &dims {
            let r = rows
                .iter()
                .find(|r| {
                    r.method == m
                        && r.dim == d
                        && r.backend == "cpu"
                        && r.device == "cpu (1 thread)"
                        && r.median_ns > 0.0
                })
                .unwrap_or_else(|| panic!("no one-thread cpu row for {m} {d}D"));
            let fastnoise = rows.iter().find(|p| {
                p.method == "fastnoise-lite:perlin" && p.dim == d && p.device == "cpu (1 thread)"
            });
            match (r.vs_fastnoise_lite, fastnoise) {
                (Some(vs), Some(p)) => {
                    let rows_ratio = p.median_ns / r.median_ns;
                    assert!(
                        vs.is_finite() && vs > rows_ratio / 3.0 && vs < rows_ratio * 3.0,
                        "{m} {d}D: {vs} times fastnoise-lite paired, {rows_ratio} by rows"
                    );
                }
                (None, None) => assert!(!(2..=3).contains(&d), "{m} {d}D"),
                (vs, p) => panic!("{m} {d}D: {vs:?} against {p:?}"),
            }
        }
    }
    assert!(rows
        .iter()
        .all(|r| r.vs_fastnoise_lite.is_none() || r.device == "cpu (1 thread)"));
    for d in 2..=4 {
        assert!(rows
            .iter()
            .any(|r| r.method == "noise-crate:perlin" && r.dim == d && r.max_error.is_none()));
    }
    // fastnoise-lite, the faster Rust peer, in the dimensions it has.
    for d in 2..=3 {
        for m in ["perlin", "value", "open-simplex2"] {
            let r = rows
                .iter()
                .find(|r| r.method == format!("fastnoise-lite:{m}") && r.dim == d)
                .unwrap_or_else(|| panic!("no fastnoise-lite:{m} {d}D row"));
            assert!(r.median_ns > 0.0 && r.max_error.is_none(), "{r:?}");
            assert!(
                rows.iter()
                    .any(|r| r.method == format!("fastnoise-lite:{m}")
                        && r.dim == d
                        && r.device == "cpu (1 thread)"
                        && r.median_ns > 0.0),
                "no one-thread fastnoise-lite:{m} {d}D row"
            );
        }
    }
    // The CSV round-trips into the auto table reader.
    let csv = bench::csv(&rows);
    assert_eq!(csv.lines().count(), rows.len() + 1);
    let table = salt_compiler::noise::auto::parse_table(&csv).unwrap();
    assert_eq!(table.len(), bench::methods().len() * dims.len());
    // The quality columns (3D): Perlin's permutation repeats every 256
    // cells, Olano's hash (and the texture built from it) every 61, PCG and
    // fastnoise-lite's prime hashing not up to 300; Perlin's edge gradients
    // are isotropic to 10% and Olano's corner gradients are not; value noise
    // keeps more power outside the band than gradient noise.
    let q = |m: &str| {
        rows.iter()
            .find(|r| r.method == m && r.dim == 3)
            .and_then(|r| r.quality)
            .unwrap_or_else(|| panic!("no quality for {m}"))
    };
    assert_eq!(q("perlin02").period, Some(256));
    assert_eq!(q("noise-crate:perlin").period, Some(256));
    assert_eq!(q("olano").period, Some(61));
    assert_eq!(q("olano:eval=texture-hw,texels=4").period, Some(61));
    assert_eq!(q("perlin02:hash=pcg").period, None);
    assert_eq!(q("fastnoise-lite:perlin").period, None);
    let a = q("perlin02").anisotropy;
    assert!((0.9..1.1).contains(&a), "perlin02 anisotropy {a}");
    assert!(q("olano").anisotropy > a + 0.05);
    assert!(
        q("value").out_of_band() > 1.5 * q("perlin02").out_of_band(),
        "{:?} vs {:?}",
        q("value"),
        q("perlin02")
    );
    // The CSV carries them on the 3D rows.
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let perlin = csv
        .lines()
        .find(|l| l.starts_with("perlin02,3,interp"))
        .unwrap();
    let cells: Vec<&str> = perlin.split(',').collect();
    assert_eq!(cells[col("period_x")], "256");
    assert_eq!(cells[col("vs_fastnoise_lite")], "");
    let one_thread = csv
        .lines()
        .find(|l| l.starts_with("perlin02,3,cpu,cpu (1 thread)"))
        .unwrap();
    let cells: Vec<&str> = one_thread.split(',').collect();
    assert!(cells[col("vs_fastnoise_lite")].parse::<f64>().unwrap() > 0.0);
    assert!(cells[col("anisotropy")].parse::<f64>().unwrap() > 0.9);
    let dir = std::env::temp_dir().join(format!("salt-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    bench::chart::write(&dir, &rows, &dims).unwrap();
    let svg = std::fs::read_to_string(dir.join("speed_vs_accuracy.svg")).unwrap();
    // A marker per plotted method and dimension (circles, squares and
    // triangles by evaluation), the legend of the front and of the peers'
    // lines; the file's size depends on how many ticks the measured
    // ranges get, so it is not checked.
    let plotted: usize = dims
        .iter()
        .map(|d| bench::chart::points(&rows, *d).len())
        .sum();
    assert!(
        plotted >= bench::methods().len() - 1,
        "{plotted} points plotted"
    );
    let markers = |svg: &str| {
        ["<circle", "<rect", "<polygon"]
            .map(|m| svg.matches(m).count())
            .iter()
            .sum::<usize>()
    };
    assert!(
        markers(&svg) >= plotted
            && svg.contains("Pareto front")
            && svg.contains("fastnoise-lite (f32) Perlin, CPU: accuracy not comparable"),
        "{} markers for {plotted} points",
        markers(&svg)
    );
    let png = image::open(dir.join("speed_vs_accuracy.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(png.dimensions(), (1400, 1100));
    let dark = png
        .pixels()
        .filter(|p| p.0.iter().all(|c| *c < 100))
        .count();
    let red = png.pixels().filter(|p| p.0[0] > 200 && p.0[1] < 60).count();
    assert!(
        dark > 5_000 && red > 200,
        "the chart has text, markers and a front ({dark}, {red})"
    );
    // The quality chart: every 3D method and peer with a quality figure
    // is a marker in each of its three panels.
    let quality = bench::chart::quality_points(&rows);
    assert!(
        quality.len() >= bench::methods().len() - 1 + 6,
        "{} points",
        quality.len()
    );
    let svg = std::fs::read_to_string(dir.join("speed_vs_quality.svg")).unwrap();
    assert!(markers(&svg) + svg.matches("<polyline").count() >= 3 * quality.len());
    assert!(svg.contains("anisotropy") && svg.contains("none up to 300"));
    let png = image::open(dir.join("speed_vs_quality.png")).unwrap();
    assert_eq!((png.width(), png.height()), bench::chart::QUALITY_SIZE);
    std::fs::remove_dir_all(&dir).ok();
}

/// The bench's error figures for two methods, recomputed through other
/// code: Perlin's own 3D reference function, and Olano's factored noise
/// with its planes computed exactly.
#[test]
fn error_figures_agree_with_an_independent_computation() {
    let n = 20_000;
    // perlin02 3D against `perlin02_3`.
    let pts = bench::points(3, n, bench::accuracy_seed(3));
    let spec = Spec::parse("perlin02").unwrap();
    let got = eval_rows::<f32>(
        &eval_kernel(&spec, NoiseKind::Snoise, 3),
        &pts,
        &RunOptions::default(),
    )
    .unwrap();
    let want = pts
        .iter()
        .map(|p| reference::perlin02_3(p[0] as f32 as f64, p[1] as f32 as f64, p[2] as f32 as f64));
    let (max, rms) = errors(&got, want);
    let (bmax, brms) = bench::accuracy(&spec, 3, &pts);
    assert!(
        (max - bmax).abs() <= 1e-12 && (rms - brms).abs() <= 1e-12,
        "{max} {bmax} {rms} {brms}"
    );
    assert!(max > 0.0 && max < 2e-6, "perlin02 3D f32 error {max}");
    // The 4-texel factored texture in 2D against Olano's noise with exact planes.
    let pts = bench::points(2, n, bench::accuracy_seed(2));
    let spec = Spec::parse("olano-texture").unwrap();
    let got = eval_rows::<f32>(
        &eval_kernel(&spec, NoiseKind::Snoise, 2),
        &pts,
        &RunOptions::default(),
    )
    .unwrap();
    let tex = reference::texture(4);
    let want = pts.iter().map(|p| {
        let q = [p[0] as f32 as f64, p[1] as f32 as f64];
        spec.scale(2) * reference::olano_factored(&q, &tex, false, true)
    });
    let (max, rms) = errors(&got, want);
    let (bmax, brms) = bench::accuracy(&spec, 2, &pts);
    assert!(
        (max - bmax).abs() <= 1e-9 * bmax && (rms - brms).abs() <= 1e-9 * brms,
        "{max} {bmax} {rms} {brms}"
    );
    assert!(rms > 1e-4, "the texture's sampling error shows: {rms}");
}

/// `noise("auto", P)` under three tolerances: the chosen method's error,
/// measured on fresh points, is within the tolerance (1.5x slack for the
/// difference between the table's point set and these).
#[test]
fn auto_noise_meets_its_tolerance() {
    let src = "surface a() { Ci = noise(\"auto\", P); }";
    let pts = bench::points(3, 20_000, 99);
    let mut chosen = Vec::new();
    for tol in [0.2, 0.02, 1e-4] {
        let mut opts = CompileOptions::default();
        opts.lower.tolerance = tol;
        opts.lower.explain_noise = true;
        let c = compile_source("a.sl", src, &opts);
        assert!(c.ok(), "{}", c.render_diagnostics());
        let note = c.render_diagnostics();
        let method = note
            .split('`')
            .nth(1)
            .unwrap_or_else(|| panic!("no explanation: {note}"))
            .to_string();
        assert!(note.contains("chosen"), "{note}");
        let spec = Spec::parse(&method).unwrap();
        let (max, _) = bench::accuracy(&spec, 3, &pts);
        assert!(
            max <= 1.5 * tol,
            "tolerance {tol}: {method} has max error {max}"
        );
        chosen.push(method);
    }
    println!("auto choices for 0.2, 0.02, 1e-4: {chosen:?}");
    assert!(chosen[2].starts_with("olano"), "{chosen:?}");
    // Texture density from the tolerance: fewer texels for looser ones.
    let mut texels = Vec::new();
    for tol in [0.5, 0.1, 0.01] {
        let mut opts = CompileOptions::default();
        opts.lower.tolerance = tol;
        opts.lower.explain_noise = true;
        let c = compile_source(
            "t.sl",
            "surface t() { Ci = noise(\"olano-texture:texels=auto\", P); }",
            &opts,
        );
        let note = c.render_diagnostics();
        let method = note.split('`').nth(1).unwrap().to_string();
        let spec = Spec::parse(&method).unwrap();
        let (max, _) = bench::accuracy(&spec, 3, &pts);
        assert!(
            max <= 1.5 * tol,
            "texels=auto at {tol}: {method} has max error {max}"
        );
        texels.push(spec.texels);
    }
    println!("texels=auto for 0.5, 0.1, 0.01: {texels:?}");
    assert!(texels[0] < texels[1] && texels[1] < texels[2], "{texels:?}");
}
