//! Differential testing: random well-typed shaders, run on the GPU and on
//! the interpreter, must agree within 1e-4 (relative to the magnitude);
//! compiled at `-O0` and `-O2`, the interpreter gives the same bits, and
//! the native CPU backend gives the interpreter's bits at both levels.
//!
//! The generator (seeded, reproducible; a failure prints its seed, replay
//! with `SALT_DIFF_SEED=N`) covers: float, color and point arithmetic
//! (+ - * /, with divisors kept away from 0), unary minus, comparisons and
//! && || in conditions, `?:`, if/else, bounded for loops with break and
//! continue, user functions, the math built-ins sin cos abs floor ceil
//! mod min max clamp mix step smoothstep sqrt (of abs) pow (of abs) exp (of
//! clamped) length normalize, the . and ^ operators, `random()`, `Du`/`Dv`
//! (forward-mode derivatives through all of the above), and noise/snoise/
//! pnoise/cellnoise of every preset in 1-4 dimensions. Values are kept in
//! moderate ranges (|x| < 1e3) where f32 transcendentals of both backends
//! agree to ~1e-6. Comparisons carry an offset (`a < b + 0.0371`) so that
//! values equal by construction do not tie: GPU compilers reassociate
//! (Mesa's NIR folds `s * (1 - w) + s * w` into `s`), so an exact tie
//! between two differently computed values may break differently (seed
//! 374 once compared `abs(s) < mix(s, s, 0.3)`).

use salt_compiler::compile_source;
use salt_compiler::ir::opt::OptLevel;
use salt_runtime::backend::Backend;
use salt_runtime::gpu::{gpu_required, Gpu};
use salt_runtime::kernel::RunOptions;
use salt_runtime::render::{shade_cpu, shade_gpu, shading_points};
use salt_runtime::scene::{Primitive, Scene};
use salt_tests::{options_at, value_bits, LEVELS};

/// Shaders per CI run, split over [`SHARDS`] tests that the harness runs in
/// parallel. Each shader needs its own pipeline, and on lavapipe compiling
/// the noise expansions dominates: with a cold shader cache on this 2-core
/// machine, 40 shaders take 6 s without noise and 25 s with one noise call
/// each. So one shader in [`NOISE_EVERY`] makes one noise call (the
/// methods themselves are covered in depth by `gpu.rs` and `noise.rs`).
/// `SALT_DIFF_COUNT=N` runs N instead.
const SHADERS_PER_RUN: u64 = 500;
const SHARDS: u64 = 4;
const NOISE_EVERY: u64 = 3;
/// Every shader runs on the interpreter at `-O0` and `-O2` (same bits) and
/// on the GPU at `-O2`; one in [`GPU_O0_EVERY`] also on the GPU at `-O0`
/// (each level is its own pipeline, the cost that sizes the run).
/// `SALT_DIFF_ALL_LEVELS=1` runs every shader on the GPU at both levels.
const GPU_O0_EVERY: u64 = 5;

struct Gen {
    state: u64,
    vars: Vec<String>,
    noise_left: u32,
}

impl Gen {
    fn next(&mut self, n: usize) -> usize {
        self.state = self
            .state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.state >> 33) as usize) % n
    }

    fn num(&mut self) -> String {
        format!("{:.3}", (self.next(2000) as f64 - 1000.0) / 250.0)
    }

    fn float(&mut self, depth: u32) -> String {
        if depth == 0 {
            return match self.next(4) {
                0 => self.num(),
                1 => "s".into(),
                2 => "t".into(),
                _ => {
                    let i = self.next(self.vars.len());
                    self.vars[i].clone()
                }
            };
        }
        let a = self.float(depth - 1);
        let b = self.float(depth - 1);
        let method = salt_compiler::noise::spec::PRESETS[self.next(7)];
        let mut choice = self.next(24);
        if (17..=21).contains(&choice) {
            if self.noise_left == 0 {
                choice = 0;
            } else {
                self.noise_left -= 1;
            }
        }
        match choice {
            0 => format!("({a} + {b})"),
            1 => format!("({a} - {b})"),
            2 => format!("({a} * {b})"),
            3 => format!("({a} / (1.5 + abs({b})))"),
            4 => format!("sin({a})"),
            5 => format!("cos({a})"),
            6 => format!("abs({a})"),
            7 => format!("floor({a})"),
            8 => format!("mod({a}, 1.7)"),
            9 => format!("min({a}, {b})"),
            10 => format!("clamp({a}, -2, 2)"),
            11 => format!("mix({a}, {b}, 0.3)"),
            12 => format!("smoothstep(-1, 1, {a})"),
            13 => format!("sqrt(abs({a}))"),
            14 => format!("pow(abs({a}) + 0.5, 1.3)"),
            15 => format!("exp(clamp({a}, -3, 3))"),
            16 => format!("({a} > {b} + 0.0371 ? {a} : {b} * 0.5)"),
            17 => format!("noise(\"{method}\", {a})"),
            18 => format!("snoise(\"{method}\", {a}, {b})"),
            19 => format!("noise(\"{method}\", point({a}, {b}, 0.25))"),
            20 => format!("snoise(\"{method}\", point({b}, 0.5, {a}), {a})"),
            21 => format!("cellnoise({a} * 3)"),
            22 => format!("Du({a})"),
            _ => format!("(Dv({a} * {b}) * 0.1)"),
        }
    }

    fn color(&mut self, depth: u32) -> String {
        let a = self.float(depth);
        let b = self.float(depth);
        let c = self.float(depth);
        let mut choice = self.next(6);
        if choice == 1 && self.noise_left == 0 {
            choice = 0;
        }
        match choice {
            0 => format!("color({a}, {b}, {c})"),
            1 => format!("color noise(point({a}, {b}, {c}))"),
            2 => format!("(color({a}, {b}, {c}) * {a})"),
            3 => "color random()".into(),
            4 => format!("mix(color({a}, 0, 1), color(0, {b}, {c}), 0.5)"),
            _ => format!("color(length(vector({a}, {b}, 1)), (normalize(vector({a}, 1, {c})) . vector(1, 0, 0)), xcomp(vector({a}, {b}, {c}) ^ vector(0, 1, 0)))"),
        }
    }

    fn shader(&mut self) -> String {
        self.vars = vec!["s".into()];
        self.noise_left = u32::from(self.state.is_multiple_of(NOISE_EVERY));
        let mut body = String::new();
        body.push_str("float helper(float x) { if (x > 1) return x * 0.5; return x + 0.25; }\n");
        body.push_str("surface random_shader() {\n");
        let count = 2 + self.next(4);
        for i in 0..count {
            let depth = 1 + self.next(2) as u32;
            let e = self.float(depth);
            body.push_str(&format!("    float v{i} = {e};\n"));
            self.vars.push(format!("v{i}"));
        }
        let mut stmt = self.next(3);
        if stmt == 2 && self.noise_left == 0 {
            stmt = 0;
        }
        match stmt {
            0 => {
                let a = self.float(1);
                let b = self.float(1);
                let ci = self.next(self.vars.len());
                let c = self.vars[ci].clone();
                body.push_str(&format!(
                    "    if ({a} < {b} + 0.0371 && {c} != 0) v0 = helper({a}); else v0 = {b};\n"
                ));
            }
            1 => {
                let e = self.float(1);
                let n = 1 + self.next(6);
                body.push_str(&format!(
                    "    float i; for (i = 0; i < {n}; i += 1) {{ if (i == 2) continue; v0 += {e} * 0.1; if (v0 > 50) break; }}\n"
                ));
            }
            _ => {
                self.noise_left = 0;
                let p = self.float(1);
                body.push_str(&format!(
                    "    v0 = pnoise(point({p}, v0, 0.5), point(4, 4, 4)) + Du(v0);\n"
                ));
            }
        }
        let c = self.color(1);
        body.push_str(&format!(
            "    Ci = {c} * 0.5 + color(v0, 0, 0) * 0.25;\n    Oi = 1;\n}}\n"
        ));
        body
    }
}

#[test]
fn random_shaders_agree_on_both_backends_0() {
    run_shard(0);
}

#[test]
fn random_shaders_agree_on_both_backends_1() {
    run_shard(1);
}

#[test]
fn random_shaders_agree_on_both_backends_2() {
    run_shard(2);
}

#[test]
fn random_shaders_agree_on_both_backends_3() {
    run_shard(3);
}

fn bits_of(p: &[f32; 4]) -> [u32; 4] {
    p.map(value_bits)
}

/// Runs the seeds `s` with `s % SHARDS == shard`.
fn run_shard(shard: u64) {
    let gpu = match Gpu::new() {
        Ok(g) => Some(g),
        Err(e) if gpu_required() => panic!("SALT_REQUIRE_GPU=1 but no GPU: {e}"),
        Err(e) => {
            eprintln!("skipping the GPU in the differential test: {e}");
            None
        }
    };
    let native = RunOptions {
        backend: Backend::Cpu,
        ..RunOptions::default()
    };
    let seeds: Vec<u64> = match std::env::var("SALT_DIFF_SEED") {
        Ok(s) if shard == 0 => vec![s.parse().expect("a seed")],
        Ok(_) => Vec::new(),
        Err(_) => {
            let n = std::env::var("SALT_DIFF_COUNT")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(SHADERS_PER_RUN);
            (1..=n).filter(|s| s % SHARDS == shard).collect()
        }
    };
    let gpu_both_levels = std::env::var_os("SALT_DIFF_ALL_LEVELS").is_some();
    let scene = Scene::new(Primitive::Plane);
    let pts = shading_points(&scene, 8, 8, 1);
    let mut worst = (0.0f32, 0u64);
    for seed in seeds {
        let mut g = Gen {
            state: seed,
            vars: Vec::new(),
            noise_left: 0,
        };
        let src = g.shader();
        // The interpreter at -O0 is the oracle; -O2 must give its bits.
        let mut oracle = None;
        for level in LEVELS {
            let c = compile_source("random.sl", &src, &options_at(level));
            assert!(
                c.ok(),
                "seed {seed} generated an invalid shader:\n{src}\n{}",
                c.render_diagnostics()
            );
            let k = &c.shader.as_ref().unwrap().kernel;
            let (b, _) = shade_cpu::<f32>(k, &scene, &pts, &RunOptions::default()).unwrap();
            let bits = |i: &salt_runtime::render::Image| -> Vec<u32> {
                i.rgba.iter().flatten().map(|c| value_bits(*c)).collect()
            };
            match &oracle {
                None => oracle = Some(bits(&b)),
                Some(o) => assert!(
                    *o == bits(&b),
                    "seed {seed}: the interpreter at {level} differs from -O0 (replay with SALT_DIFF_SEED={seed}):\n{src}"
                ),
            }
            // The native CPU backend: the interpreter's bits, every seed
            // at every level.
            let (c, _) = shade_cpu::<f32>(k, &scene, &pts, &native).unwrap();
            if let Some(i) = (0..b.rgba.len()).find(|&i| bits_of(&c.rgba[i]) != bits_of(&b.rgba[i]))
            {
                panic!(
                    "seed {seed} at {level}: pixel {i} is {:?} on the CPU backend, {:?} on the interpreter (replay with SALT_DIFF_SEED={seed}):\n{src}",
                    c.rgba[i], b.rgba[i]
                );
            }
            let Some(gpu) = &gpu else { continue };
            if level == OptLevel::O0 && !(gpu_both_levels || seed % GPU_O0_EVERY == 0) {
                continue;
            }
            let a = shade_gpu(gpu, k, &scene, &pts, 100_000, None)
                .unwrap_or_else(|e| panic!("seed {seed} at {level}: {e}\n{src}"));
            for (x, y) in a.rgba.iter().zip(&b.rgba) {
                for i in 0..4 {
                    let d = (x[i] - y[i]).abs() / y[i].abs().max(1.0);
                    if d > worst.0 {
                        worst = (d, seed);
                    }
                    assert!(d <= 1e-4, "seed {seed} at {level}: GPU {} vs interpreter {} (replay with SALT_DIFF_SEED={seed}):\n{src}", x[i], y[i]);
                }
            }
        }
    }
    println!(
        "shard {shard}: worst relative difference {:e} (seed {})",
        worst.0, worst.1
    );
}
