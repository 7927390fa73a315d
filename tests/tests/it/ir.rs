//! The IR as text: file tests and the printer/parser round trip.
//!
//! `tests/ir/*.ir` are kernels written in the textual IR (Cranelift's
//! filetests are the model). A header line
//! - `; run: NAME=V ... => OUT=V ...` runs the kernel with those inputs
//!   (globals or parameters; triples as `x,y,z`) on the interpreter, the
//!   CPU backend and, where there is an adapter, on the GPU, and checks
//!   the outputs; `; run-cpu:` checks them on the interpreter and the CPU
//!   backend only (a rounding WGSL leaves to the driver, as `fma`'s);
//! - `; gpu-refuses: TEXT` expects the GPU backend to refuse the kernel
//!   as it emits it, with a message containing TEXT (its `; run-cpu:`
//!   lines run on the interpreter and the CPU backend);
//! - `; error: TEXT` expects the validator to reject the kernel with a
//!   message containing TEXT.
//! - `; rewrites: REASON; REASON xN` (the optimizer's file tests, `opt_*.ir`;
//!   `xN`: exactly N such rewrites)
//!   expects `-O2` to apply each rule, to print the kernel written after
//!   the line `; ==> -O2` (`SALT_BLESS=1` rewrites that part), and the
//!   optimized kernel to compute the same bits as the original on every
//!   run line, on every backend.
//!
//! The round trip: every kernel the compiler builds for the conformance
//! suite, the examples, the standard shaders and every noise method
//! prints, parses back and prints the same text, and what is parsed
//! validates.

use salt_compiler::ir::validate::{validate, Stage};
use salt_compiler::ir::{parse_kernel, print_kernel, Kernel};
use salt_compiler::{compile_source, CompileOptions};
use salt_runtime::backend::Backend;
use salt_runtime::cpu::{compiled_for, Isa, Lanes};
use salt_runtime::gpu::GpuBatch;
use salt_runtime::kernel::RunOptions;
use salt_runtime::kernel::{self, Source, Values};
use salt_tests::{gpu, value_bits};
use std::ops::Range;
use std::path::Path;

/// One `; run:` line: inputs and expected outputs by name.
struct RunLine {
    inputs: Vec<(String, Vec<f64>)>,
    outputs: Vec<(String, Vec<f64>)>,
    /// `false` for `; run-cpu:`: the GPU's outputs are not checked.
    on_gpu: bool,
}

fn values(text: &str) -> Vec<(String, Vec<f64>)> {
    text.split_whitespace()
        .map(|kv| {
            let (k, v) = kv.split_once('=').expect("NAME=VALUE");
            let v = v
                .split(',')
                .map(|x| x.parse().unwrap_or_else(|_| panic!("a number: `{x}`")))
                .collect();
            (k.to_string(), v)
        })
        .collect()
}

fn run_lines(text: &str) -> Vec<RunLine> {
    text.lines()
        .filter_map(|l| {
            let everywhere = l.strip_prefix("; run:").map(|r| (r, true));
            everywhere.or_else(|| l.strip_prefix("; run-cpu:").map(|r| (r, false)))
        })
        .map(|(l, on_gpu)| {
            let (i, o) = l.split_once("=>").expect("; run: INPUTS => OUTPUTS");
            RunLine {
                inputs: values(i),
                outputs: values(o),
                on_gpu,
            }
        })
        .collect()
}

/// The run lines as shading points, point i being line i; with
/// `uniform_where_equal`, an input the same on every line of a batch is
/// bound as a uniform value (as a scene binds parameters), which the
/// backends read in their own way (four-lane CPU code: four copies).
struct Lines<'a> {
    lines: &'a [RunLine],
    uniform_where_equal: bool,
}

impl Lines<'_> {
    fn get(&self, name: &str, width: usize, range: Range<usize>) -> Option<Values> {
        let n = range.len();
        let mut out = vec![0.0; width * n];
        for (lane, i) in range.clone().enumerate() {
            let (_, v) = self.lines[i].inputs.iter().find(|(k, _)| k == name)?;
            for c in 0..width {
                out[c * n + lane] = v[c.min(v.len() - 1)];
            }
        }
        let equal = (0..width).all(|c| out[c * n..(c + 1) * n].iter().all(|x| *x == out[c * n]));
        if self.uniform_where_equal && n > 0 && equal {
            return Some(Values::Uniform((0..width).map(|c| out[c * n]).collect()));
        }
        Some(Values::Varying(out))
    }
}

impl Source for Lines<'_> {
    fn global(&self, name: &str, width: usize, range: Range<usize>) -> Option<Values> {
        self.get(name, width, range)
    }
    fn tangent(&self, _: &str, _: bool, _: usize, _: Range<usize>) -> Option<Values> {
        None
    }
    fn space(&self, _: &str) -> Option<salt_runtime::linalg::Mat> {
        None
    }
    fn param(&self, name: &str, range: Range<usize>) -> Option<Values> {
        self.get(name, 1, range)
    }
}

/// Checks `got` (structure of arrays over the lines) against the lines.
fn check(file: &str, backend: &str, k: &Kernel, lines: &[RunLine], got: &[f32], offsets: &[u32]) {
    let n = lines.len();
    for (i, line) in lines.iter().enumerate() {
        if backend == "gpu" && !line.on_gpu {
            continue;
        }
        for (name, want) in &line.outputs {
            let o = k
                .outputs()
                .iter()
                .position(|o| o.name == *name)
                .unwrap_or_else(|| panic!("{file}: no output `{name}`"));
            for (c, w) in want.iter().enumerate() {
                let g = got[(offsets[o] as usize + c) * n + i] as f64;
                assert!(
                    (g - w).abs() <= 1e-6 * w.abs().max(1.0),
                    "{file} ({backend}), run line {}: {name}[{c}] = {g}, expected {w}",
                    i + 1
                );
            }
        }
    }
}

#[test]
fn file_tests_run_on_every_backend() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("ir");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ir"))
        .collect();
    files.sort();
    let (mut ran, mut rejected, mut optimized_files) = (0, 0, 0);
    for path in &files {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).unwrap();
        let head = text.split("; ==> -O2\n").next().unwrap_or_default();
        let k = parse_kernel(head).unwrap_or_else(|e| panic!("{file}: {e}"));
        let expected_error = text
            .lines()
            .find_map(|l| l.strip_prefix("; error:"))
            .map(str::trim);
        match (validate(&k, Stage::Final), expected_error) {
            (Ok(()), None) => {}
            (Err(e), Some(want)) => {
                assert!(e.to_string().contains(want), "{file}: `{e}` lacks `{want}`");
                rejected += 1;
                continue;
            }
            (Ok(()), Some(want)) => panic!("{file}: validates, but `{want}` was expected"),
            (Err(e), None) => panic!("{file}: {e}"),
        }
        let lines = run_lines(&text);
        assert!(!lines.is_empty(), "{file}: no `; run:` line");
        let optimized = optimized_as_expected(&file, path, &text, &k);
        let gpu_refuses = text
            .lines()
            .find_map(|l| l.strip_prefix("; gpu-refuses:"))
            .map(str::trim);
        for k in std::iter::once(&k).chain(&optimized) {
            run_everywhere(&file, k, &lines, gpu_refuses);
        }
        if let Some(o) = &optimized {
            let src = Lines {
                lines: &lines,
                uniform_where_equal: false,
            };
            let run = |k: &Kernel| {
                kernel::run_batched::<f32>(
                    k,
                    lines.len(),
                    &src,
                    &|i| i as u32,
                    &RunOptions::default(),
                )
                .unwrap()
            };
            let (a, b) = (run(&k), run(o));
            let bits = |v: &[f32]| v.iter().map(|x| value_bits(*x)).collect::<Vec<_>>();
            assert_eq!(
                bits(&a.values),
                bits(&b.values),
                "{file}: -O2 changed the bits"
            );
            optimized_files += 1;
        }
        ran += 1;
    }
    assert!(ran >= 5 && rejected >= 2, "{ran} run, {rejected} rejected");
    assert!(
        optimized_files >= 10,
        "{optimized_files} optimizer file tests"
    );
}

/// The `-O2` kernel of an optimizer file test, checked against the text
/// after `; ==> -O2` and the `; rewrites:` it names (`None`: not an
/// optimizer test).
fn optimized_as_expected(file: &str, path: &Path, text: &str, k: &Kernel) -> Option<Kernel> {
    use salt_compiler::ir::opt::{optimize, OptLevel, Reason};
    let rewrites = text.lines().find_map(|l| l.strip_prefix("; rewrites:"))?;
    let mut o = k.clone();
    let report = optimize(&mut o, OptLevel::O2, &Default::default())
        .unwrap_or_else(|e| panic!("{file}: {e}"));
    for want in rewrites.split(';').map(str::trim).filter(|w| !w.is_empty()) {
        // `REASON xN`: exactly N such rewrites; `REASON`: at least one.
        let (want, times) = match want.rsplit_once(" x").map(|(r, n)| (r, n.parse::<usize>())) {
            Some((reason, Ok(n))) => (reason, Some(n)),
            _ => (want, None),
        };
        let reason = Reason::from_text(want)
            .unwrap_or_else(|| panic!("{file}: `{want}` is no optimizer reason"));
        let n: usize = report.passes.iter().map(|(_, c)| c.of(reason)).sum();
        assert!(n > 0, "{file}: no `{want}` rewrite in\n{report}");
        if let Some(times) = times {
            assert_eq!(n, times, "{file}: `{want}` rewrites in\n{report}");
        }
    }
    const MARK: &str = "; ==> -O2\n";
    let got = print_kernel(&o);
    let at = text.find(MARK);
    if std::env::var_os("SALT_BLESS").is_some() {
        let head = &text[..at.unwrap_or(text.len())];
        std::fs::write(
            path,
            format!("{}{MARK}{got}", head.trim_end().to_string() + "\n"),
        )
        .unwrap();
    } else {
        let at = at.unwrap_or_else(|| panic!("{file}: no `; ==> -O2` section"));
        assert_eq!(
            got,
            text[at + MARK.len()..],
            "{file}: -O2 printed otherwise (SALT_BLESS=1 rewrites it)"
        );
    }
    Some(o)
}

/// Runs `k` on the run lines on the interpreter, the CPU backend and,
/// with an adapter, the GPU, and checks the expected outputs.
fn run_everywhere(file: &str, k: &Kernel, lines: &[RunLine], gpu_refuses: Option<&str>) {
    {
        let src = Lines {
            lines,
            uniform_where_equal: false,
        };
        let run =
            kernel::run_batched::<f32>(k, lines.len(), &src, &|i| i as u32, &RunOptions::default())
                .unwrap_or_else(|e| panic!("{file}: {e}"));
        check(file, "interpreter", k, lines, &run.values, &run.offsets);
        // The CPU backend, four lanes and one, with every input varying
        // and with the inputs equal on every line uniform: the
        // interpreter's bits.
        let uniform = Lines {
            lines,
            uniform_where_equal: true,
        };
        for engine in [Backend::Interpreter, Backend::Cpu, Backend::CpuScalar] {
            for (source, binding) in [(&src, "varying"), (&uniform, "uniform where equal")] {
                let opts = RunOptions {
                    backend: engine,
                    ..RunOptions::default()
                };
                let native =
                    kernel::run_batched::<f32>(k, lines.len(), source, &|i| i as u32, &opts)
                        .unwrap_or_else(|e| panic!("{file} ({engine:?}): {e}"));
                let bits = |v: &[f32]| v.iter().map(|x| value_bits(*x)).collect::<Vec<_>>();
                assert_eq!(
                    bits(&native.values),
                    bits(&run.values),
                    "{file}: {engine:?} with inputs {binding} differs from the interpreter"
                );
            }
        }
        // The portable paths beside the x86-64 instructions, four lanes.
        let portable = compiled_for(k, Lanes::Four, Isa::Portable)
            .unwrap_or_else(|e| panic!("{file} (portable): {e}"));
        let inputs = kernel::bind_all::<f32>(k, &src, 0..lines.len()).unwrap();
        let ids: Vec<u32> = (0..lines.len() as u32).collect();
        let out = portable
            .run(&inputs, &ids, lines.len(), &RunOptions::default())
            .unwrap_or_else(|e| panic!("{file} (portable): {e}"));
        let bits = |v: &[f32]| v.iter().map(|x| value_bits(*x)).collect::<Vec<_>>();
        assert_eq!(
            bits(&out),
            bits(&run.values),
            "{file}: the portable four-lane code differs from the interpreter"
        );
        if let Some(want) = gpu_refuses {
            match salt_compiler::backend::wgsl::emit(k) {
                Err(e) => assert!(e.to_string().contains(want), "{file}: `{e}` lacks `{want}`"),
                Ok(_) => panic!("{file}: the GPU backend emitted it; `{want}` was expected"),
            }
        } else if let Some(g) = gpu() {
            let m = salt_compiler::backend::wgsl::emit(k).unwrap_or_else(|e| panic!("{file}: {e}"));
            let (inputs, uniforms) = kernel::pack(k, &m.layout, &src, lines.len()).unwrap();
            let ids: Vec<u32> = (0..lines.len() as u32).collect();
            let batch = GpuBatch {
                n: lines.len(),
                inputs: &inputs,
                uniforms: &uniforms,
                point_ids: &ids,
                textures: None,
                rays: None,
            };
            let out = g
                .run(k, &m, &batch, 100_000)
                .unwrap_or_else(|e| panic!("{file}: {e}"));
            check(file, "gpu", k, lines, &out, &m.layout.outputs);
        }
    }
}

/// Print, parse, print: the same text, and a valid kernel.
fn round_trip(what: &str, k: &Kernel) {
    let text = print_kernel(k);
    let parsed = parse_kernel(&text).unwrap_or_else(|e| panic!("{what}: {e}\n{text}"));
    validate(&parsed, Stage::Final).unwrap_or_else(|e| panic!("{what}: {e}"));
    assert_eq!(print_kernel(&parsed), text, "{what}: the text changed");
}

#[test]
fn every_kernel_prints_and_parses_back() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut n = 0;
    for dir in ["tests/conformance", "examples", "stdlib/shaders"] {
        for e in std::fs::read_dir(root.join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_none_or(|x| x != "sl") {
                continue;
            }
            let text = salt_tests::read_shader(&p);
            let c = compile_source(&p.display().to_string(), &text, &CompileOptions::default());
            let Some(s) = c.shader.as_ref().filter(|_| c.ok()) else {
                continue;
            };
            round_trip(&p.display().to_string(), &s.kernel);
            n += 1;
        }
    }
    use salt_compiler::ir::NoiseKind;
    use salt_compiler::noise::{eval_kernel, spec::Spec, spec::PRESETS};
    for name in PRESETS {
        let spec = Spec::preset(name).unwrap();
        for kind in [
            NoiseKind::Noise,
            NoiseKind::Snoise,
            NoiseKind::Pnoise,
            NoiseKind::Cell,
        ] {
            for dim in 1..=4 {
                round_trip(
                    &format!("{name} {kind:?} {dim}D"),
                    &eval_kernel(&spec, kind, dim),
                );
                n += 1;
            }
        }
    }
    assert!(n > 150, "{n} kernels");
}

#[test]
fn parse_errors_name_their_line() {
    let e = parse_kernel("kernel k {\n  emit {\n    %0: float = frobnicate\n  }\n}\n").unwrap_err();
    assert_eq!(e.line, 3);
    assert!(e.message.contains("unknown operation `frobnicate`"), "{e}");
    let e = parse_kernel("kernel k {\n  emit {\n    %1: float = float 1\n  }\n}\n").unwrap_err();
    assert!(
        e.message.contains("%1 is written where %0 is expected"),
        "{e}"
    );
    let e = parse_kernel("kernel k {\n  store %l0 = %0\n}\n").unwrap_err();
    assert_eq!(
        (e.line, e.message.as_str()),
        (2, "local %l0 is not declared")
    );
}

/// Unrolling stops at its limit: a loop of 16 constant trips unrolls at
/// `-O2` (and its sum then folds to a constant), one of 17 stays a loop;
/// at both sizes the optimized kernel computes the `-O0` kernel's bits on
/// the interpreter and the CPU backend, and its values on the GPU.
#[test]
fn unrolling_stops_after_sixteen_trips() {
    use salt_compiler::ir::opt::OptLevel;
    use salt_compiler::CompiledShader;
    use salt_runtime::api::{run, Backend, Points};
    let n = 64;
    let mut pts = Points::new(n);
    let s: Vec<f32> = (0..n).map(|i| i as f32 * 0.173 - 2.0).collect();
    pts.set_float("s", &s).unwrap();
    for (trips, unrolled) in [(16, true), (17, false)] {
        let src = format!(
            "surface unroll() {{ float i, t = 0; for (i = 0; i < {trips}; i += 1) t += i * s + 1 / (i + 1); Ci = t; }}"
        );
        let at = |level| {
            CompiledShader::compile("unroll.sl", &src, &salt_tests::options_at(level)).unwrap()
        };
        let (plain, optimized) = (at(OptLevel::O0), at(OptLevel::O2));
        assert!(plain.ir().can_stop(), "{trips} trips: -O0 keeps the loop");
        assert_eq!(
            !optimized.ir().can_stop(),
            unrolled,
            "{trips} trips at -O2:\n{}",
            optimized.ir_text()
        );
        let want = run(&plain, &pts, Backend::Interpreter).unwrap();
        for backend in [Backend::Interpreter, Backend::Cpu] {
            let got = run(&optimized, &pts, backend).unwrap();
            for i in 0..n {
                let (a, b) = (want.triple("Ci", i).unwrap(), got.triple("Ci", i).unwrap());
                assert_eq!(
                    a.map(value_bits),
                    b.map(value_bits),
                    "{trips} trips, point {i}"
                );
            }
        }
        // The GPU within f32 rounding of the sum.
        if let Some(g) = gpu() {
            let got = run(&optimized, &pts, Backend::Gpu(g)).unwrap();
            for i in 0..n {
                let (a, b) = (want.triple("Ci", i).unwrap(), got.triple("Ci", i).unwrap());
                for c in 0..3 {
                    assert!(
                        (a[c] - b[c]).abs() <= 1e-5 * a[c].abs().max(1.0),
                        "{trips} trips, point {i}: GPU {b:?} vs {a:?}"
                    );
                }
            }
        }
    }
}

/// Every optimizer reason is named by an optimizer file test's
/// `; rewrites:` line, so each rule has a case that shows it applies.
#[test]
fn every_optimizer_reason_has_a_file_test() {
    use salt_compiler::ir::opt::Reason;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("ir");
    let mut named = std::collections::HashSet::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let text = std::fs::read_to_string(entry.unwrap().path()).unwrap();
        for line in text.lines().filter_map(|l| l.strip_prefix("; rewrites:")) {
            for want in line.split(';').map(str::trim).filter(|w| !w.is_empty()) {
                let want = want.rsplit_once(" x").map_or(want, |(r, n)| {
                    if n.parse::<usize>().is_ok() {
                        r
                    } else {
                        want
                    }
                });
                named.insert(Reason::from_text(want).expect("a reason"));
            }
        }
    }
    let missing: Vec<&str> = Reason::ALL
        .iter()
        .filter(|r| !named.contains(r))
        .map(|r| r.text())
        .collect();
    assert!(missing.is_empty(), "no file test names: {missing:?}");
}
