//! Helpers shared by the integration suites in `tests/tests`.

pub mod generate;

use salt_compiler::ir::opt::OptLevel;
use salt_compiler::CompileOptions;
use salt_runtime::gpu::{gpu_required, Gpu, GpuError};
use salt_runtime::render::{HitColumns, ShadingPoints};
use salt_runtime::scene::Scene;
use std::sync::OnceLock;

/// The GPU (lavapipe in CI), opened once per test binary; `None` skips a
/// GPU test, unless `SALT_REQUIRE_GPU=1` makes a missing GPU a failure.
pub fn gpu() -> Option<&'static Gpu> {
    static GPU: OnceLock<Result<Gpu, GpuError>> = OnceLock::new();
    match GPU.get_or_init(Gpu::new) {
        Ok(g) => Some(g),
        Err(e) if gpu_required() => panic!("SALT_REQUIRE_GPU=1 but no GPU: {e}"),
        Err(e) => {
            eprintln!("skipping GPU test: {e}");
            None
        }
    }
}

/// `k` (emitted as `m`) on the GPU at points `0..n` of `src` (point ids
/// `0..n`), with loop budget `budget`: its outputs, or the GPU's error
/// (inputs that cannot be packed are `Unsupported`).
pub fn run_on_gpu(
    g: &Gpu,
    k: &salt_compiler::ir::Kernel,
    m: &salt_compiler::backend::wgsl::GpuModule,
    src: &dyn salt_runtime::kernel::Source,
    n: usize,
    budget: u32,
) -> Result<Vec<f32>, GpuError> {
    let (inputs, uniforms) = salt_runtime::kernel::pack(k, &m.layout, src, n)
        .map_err(|e| GpuError::Unsupported(format!("cannot pack the inputs: {e}")))?;
    let ids: Vec<u32> = (0..n as u32).collect();
    let batch = salt_runtime::gpu::GpuBatch {
        n,
        inputs: &inputs,
        uniforms: &uniforms,
        point_ids: &ids,
        textures: None,
        rays: None,
    };
    g.run(k, m, &batch, budget)
}

/// Runs `f` with panics on this thread unreported (the fuzzers catch a
/// panic per case and report them together). Other threads' panics are
/// reported as usual: the hook is installed once, for the process, and
/// is silent only on threads inside `quietly`, so tests running beside a
/// fuzzer in the same binary keep their messages.
pub fn quietly<T>(f: impl FnOnce() -> T) -> T {
    use std::cell::Cell;
    thread_local! {
        static QUIET: Cell<bool> = const { Cell::new(false) };
    }
    static INSTALLED: std::sync::Once = std::sync::Once::new();
    INSTALLED.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(Cell::get) {
                default(info);
            }
        }));
    });
    struct Reset(bool);
    impl Drop for Reset {
        fn drop(&mut self) {
            QUIET.with(|q| q.set(self.0));
        }
    }
    let _reset = Reset(QUIET.with(|q| q.replace(true)));
    f()
}

/// The bits every backend and level must reproduce of an `f32`: its own,
/// except that every NaN is one value. IEEE 754 and WGSL leave a NaN's
/// sign and payload unspecified, and a fused multiply-add returns
/// whichever NaN operand its instruction form reads first, which the
/// register allocator picks (docs/optimizer.md, "Fused multiply-add").
pub fn value_bits(x: f32) -> u32 {
    if x.is_nan() {
        f32::NAN.to_bits()
    } else {
        x.to_bits()
    }
}

/// [`value_bits`] of an `f64` (an interpreter value widened, or a value
/// of the f64 interpreter).
pub fn value_bits64(x: f64) -> u64 {
    if x.is_nan() {
        f64::NAN.to_bits()
    } else {
        x.to_bits()
    }
}

/// The levels the suites compile at (OSL runs each case unoptimized and
/// optimized): results must be bit-identical between them on the
/// interpreter, as the optimizer's passes are exact.
pub const LEVELS: [OptLevel; 2] = [OptLevel::O0, OptLevel::O2];

/// The default options at optimization level `level`.
pub fn options_at(level: OptLevel) -> CompileOptions {
    let mut o = CompileOptions::default();
    o.lower.opt_level = level;
    o
}

/// A shader file's text as Salt's tools read it (Latin-1 where it is not
/// UTF-8), for suites that walk the shader folders.
pub fn read_shader(path: &std::path::Path) -> String {
    salt_compiler::source::read_source(path)
        .unwrap_or_else(|e| panic!("{e}"))
        .text
}

/// What a conformance file expects, from its header comments.
pub enum Expect {
    Value(String, Vec<f64>),
    Error(usize, usize, String),
    /// The shader compiles with a warning at this line and column whose
    /// message starts so.
    Warning(usize, usize, String),
}

/// `LINE:COL: message` of an `error:` or `warning:` header.
fn position_and_message(rest: &str) -> (usize, usize, String) {
    let mut parts = rest.trim().splitn(3, ':');
    let l = parts.next().unwrap().trim().parse().unwrap();
    let c = parts.next().unwrap().trim().parse().unwrap();
    (l, c, parts.next().unwrap().trim().to_string())
}

pub fn expectations(text: &str) -> Vec<Expect> {
    let mut v = Vec::new();
    for line in text.lines() {
        let line = line.trim_end_matches('\r');
        if let Some(rest) = line.strip_prefix("// expect:") {
            let (name, vals) = rest.split_once('=').expect("expect: NAME = values");
            let vals = vals
                .split_whitespace()
                .map(|x| x.parse().expect("number"))
                .collect();
            v.push(Expect::Value(name.trim().to_string(), vals));
        } else if let Some(rest) = line.strip_prefix("// error:") {
            let (l, c, message) = position_and_message(rest);
            v.push(Expect::Error(l, c, message));
        } else if let Some(rest) = line.strip_prefix("// warning:") {
            let (l, c, message) = position_and_message(rest);
            v.push(Expect::Warning(l, c, message));
        }
    }
    v
}

/// Four shading points of the default plane around its centre (lane 0
/// exactly at the centre).
pub fn centre_points(scene: &Scene) -> ShadingPoints {
    let mut hits = Vec::new();
    for k in 0..4 {
        let d = [0.001 * (k & 1) as f64, -0.001 * (k >> 1) as f64, 1.0];
        hits.push(scene.intersect(d).expect("the plane covers the centre"));
    }
    ShadingPoints {
        hits: HitColumns::from_hits(&hits, [1.0; 3], [1.0; 3]),
        sample: vec![0; 4],
        pixel: vec![0, 1, 2, 3],
        du: vec![0.0004; 4],
        dv: vec![0.0004; 4],
        ..ShadingPoints::empty(2, 2, 1)
    }
}
