//! A mutation fuzzer over real inputs: the conformance corpus, the
//! examples' shaders and the RIB scenes, each edited at random (tokens
//! and lines deleted, repeated, swapped; hostile tokens and numbers put
//! in), then checked, and rendered (4x4 on the interpreter) when they
//! still compile. Nothing may panic, and no case may take long.
//!
//! CI runs `SALT_FUZZ_CASES` cases (default 20,000, about 9 s);
//! `SALT_FUZZ_CASES=1000000` is the long run. Each case is reproducible
//! from its number (`SALT_FUZZ_FIRST=N SALT_FUZZ_CASES=1`). A crash found
//! here becomes a committed regression case in `tests/regressions/`,
//! which every run checks first.
//!
//! A second fuzzer generates programs from the grammar
//! ([`salt_tests::generate`]) and runs each through `check`, the WGSL
//! writer, the interpreter and the CPU backend (which must agree bit for
//! bit), the GPU for one case in [`GPU_EVERY`], and the services' request
//! handlers (the playground's compile, render and debug; the language
//! server's analysis): `SALT_GEN_CASES` (default 1,500),
//! `SALT_GEN_FIRST=N SALT_GEN_CASES=1` replays case N.

use salt_compiler::{compile_source, CompileOptions};
use salt_tests::generate::Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// The corpus: (path, text) of every shader and scene the fuzzer edits.
fn corpus() -> Vec<(PathBuf, String)> {
    let mut files = Vec::new();
    for dir in [
        "tests/conformance",
        "examples",
        "tests/rib",
        "tests/rib/classic",
        "tests/regressions",
        // Written in the styles of the public collections.
        "tests/library/surfaces",
        "tests/library/displacement",
        "tests/library/lights",
        "tests/library/volumes",
        "tests/library/imagers",
    ] {
        let Ok(entries) = std::fs::read_dir(root().join(dir)) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == "sl" || x == "rib") {
                files.push(p);
            }
        }
    }
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let text = salt_tests::read_shader(&p);
            (p, text)
        })
        .collect()
}

const SHADER_TOKENS: &[&str] = &[
    "(",
    ")",
    "{",
    "}",
    ";",
    ",",
    "=",
    "+=",
    "?",
    ":",
    "[",
    "]",
    "\"",
    "/*",
    "*/",
    "//",
    "\\\n",
    "if (1)",
    "else",
    "for (;;)",
    "while (1)",
    "break",
    "continue 3",
    "return",
    "illuminance (P)",
    "gather (\"illuminance\", P, N, 1, 4)",
    "color 0",
    "point \"world\"",
    "solar()",
    "illuminate(P)",
    "float",
    "color",
    "point",
    "vector",
    "normal",
    "matrix",
    "string",
    "output",
    "uniform",
    "varying",
    "extern",
    "surface",
    "light",
    "volume",
    "displacement",
    "imager",
    "#define X X X",
    "#if 1",
    "#if 0",
    "#else",
    "#endif",
    "#include \"nope.h\"",
    "#undef",
    "noise(",
    "texture(\"nope.tif\",",
    "environment(",
    "Du(",
    "Dv(",
    "Deriv(",
    "spline(",
    "printf(\"%f %c\",",
    "format(",
    "transform(\"nope\",",
    "Ci",
    "Oi",
    "P",
    "N",
    "s",
    "t",
    "1e39",
    "-1e39",
    "0",
    "-0",
    "1e-45",
    "4294967296",
    "2147483648",
    "1/0",
    "0/0",
];

const RIB_TOKENS: &[&str] = &[
    "[",
    "]",
    "\"",
    "#",
    "\n",
    "WorldBegin",
    "WorldEnd",
    "AttributeBegin",
    "AttributeEnd",
    "TransformBegin",
    "TransformEnd",
    "FrameBegin 1",
    "FrameEnd",
    "ObjectBegin 1",
    "ObjectEnd",
    "ObjectInstance 1",
    "Sphere",
    "Disk",
    "Torus",
    "Patch \"bilinear\"",
    "Polygon",
    "PointsPolygons",
    "PointsGeneralPolygons",
    "PatchMesh \"bicubic\" 4 \"periodic\" 4 \"nonperiodic\"",
    "NuPatch 2 2 [0 0 1 1] 0 1 2 2 [0 0 1 1] 0 1",
    "SubdivisionMesh \"catmull-clark\" [4] [0 1 2 3]",
    "Points",
    "Curves \"cubic\" [4] \"nonperiodic\"",
    "Basis \"b-spline\" 1 \"hermite\" 2",
    "\"Pw\"",
    "\"constantwidth\"",
    "\"P\"",
    "\"N\"",
    "\"st\"",
    "Surface \"plastic\"",
    "LightSource \"pointlight\" 1",
    "Illuminate 1 0",
    "Format",
    "PixelSamples",
    "Projection \"perspective\" \"fov\"",
    "Clipping",
    "ScreenWindow",
    "Exposure",
    "Imager \"background\"",
    "Declare \"x\" \"uniform float\"",
    "ReadArchive \"nope.rib\"",
    "Option \"searchpath\" \"archive\" \"..\"",
    "Display \"/etc/x\"",
    "Translate",
    "Rotate",
    "Scale 0 0 0",
    "ConcatTransform",
    "Transform",
    "CoordinateSystem \"a\"",
    "1e39",
    "-1e39",
    "0",
    "-1",
    "1e12",
    "16385",
    "nan",
    "inf",
    "1e-45",
];

/// Applies 1 to 4 random edits to `text`.
fn mutate(text: &str, rib: bool, rng: &mut Rng) -> String {
    let tokens = if rib { RIB_TOKENS } else { SHADER_TOKENS };
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        lines.push(String::new());
    }
    for _ in 0..1 + rng.below(4) {
        let n = lines.len();
        let at = rng.below(n);
        match rng.below(8) {
            0 => {
                lines.remove(at);
                if lines.is_empty() {
                    lines.push(String::new());
                }
            }
            1 => {
                let copy = lines[at].clone();
                let bound = if rng.below(8) == 0 { 300 } else { 3 };
                let times = 1 + rng.below(bound);
                for _ in 0..times {
                    lines.insert(at, copy.clone());
                }
            }
            2 => {
                let other = rng.below(n);
                lines.swap(at, other);
            }
            3 | 4 => {
                // A token in the middle of a line, at a character boundary.
                let line = &mut lines[at];
                let cut = line
                    .char_indices()
                    .map(|(i, _)| i)
                    .nth(rng.below(line.chars().count() + 1))
                    .unwrap_or(line.len());
                line.insert_str(cut, &format!(" {} ", tokens[rng.below(tokens.len())]));
            }
            5 => {
                // Delete a run of characters.
                let line = &mut lines[at];
                let chars: Vec<char> = line.chars().collect();
                if !chars.is_empty() {
                    let from = rng.below(chars.len());
                    let to = (from + 1 + rng.below(12)).min(chars.len());
                    *line = chars[..from].iter().chain(&chars[to..]).collect();
                }
            }
            6 => {
                // Replace a number with a hostile one.
                let hostile = ["1e39", "0", "-0", "1e-45", "-1", "1e12", "16385", "3.4e38"];
                let line = &mut lines[at];
                if let Some(start) = line.find(|c: char| c.is_ascii_digit()) {
                    let end = line[start..]
                        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
                        .map_or(line.len(), |e| start + e);
                    line.replace_range(start..end, hostile[rng.below(hostile.len())]);
                }
            }
            _ => {
                // Cut the file short.
                lines.truncate(at.max(1));
            }
        }
    }
    lines.join("\n")
}

/// What the fuzzer did with a case: the verb that took longest.
struct Timing {
    verb: &'static str,
    elapsed: Duration,
}

/// Checks a shader (its includes found beside `path` and in the
/// library's header folder) and, if it compiles, emits its WGSL
/// (validated by naga) and renders it 4x4 on the interpreter.
fn run_shader(path: &Path, text: &str) -> Vec<Timing> {
    let start = Instant::now();
    let opts = CompileOptions {
        include_dirs: vec![root().join("tests/library/include")],
        ..CompileOptions::default()
    };
    let c = compile_source(&path.display().to_string(), text, &opts);
    let mut out = vec![Timing {
        verb: "check (shader)",
        elapsed: start.elapsed(),
    }];
    if let Some(shader) = c.shader.as_ref().filter(|_| c.ok()) {
        let start = Instant::now();
        let _ = salt_compiler::backend::wgsl::emit(&shader.kernel);
        out.push(Timing {
            verb: "emit WGSL",
            elapsed: start.elapsed(),
        });
        let start = Instant::now();
        let scene = salt_runtime::scene::Scene::new(salt_runtime::scene::Primitive::Sphere);
        let opts = salt_runtime::kernel::RunOptions {
            max_loop_iterations: 10_000,
            ..Default::default()
        };
        let _ = salt_runtime::render::render_default(&shader.kernel, &scene, 4, 4, 1, &opts);
        out.push(Timing {
            verb: "render (shader, 4x4)",
            elapsed: start.elapsed(),
        });
    }
    out
}

/// Reads a scene and, if it has no errors, compiles and renders it 4x4
/// (shaders found beside `path`).
fn run_scene(path: &Path, text: &str) -> Vec<Timing> {
    let start = Instant::now();
    let mut sources = salt_compiler::diag::SourceMap::new();
    let (mut scene, diags) =
        salt_runtime::rib::read(&mut sources, &path.display().to_string(), text);
    let mut out = vec![Timing {
        verb: "check (RIB)",
        elapsed: start.elapsed(),
    }];
    if !diags.has_errors() {
        let start = Instant::now();
        scene.width = scene.width.min(4);
        scene.height = scene.height.min(4);
        scene.pixel_samples = (1.0, 1.0);
        if let Ok(cs) =
            salt_runtime::rib::render::compile_scene(scene, path, sources, &Default::default())
        {
            let _ = salt_runtime::rib::render::render(&cs, salt_runtime::api::Backend::Interpreter);
        }
        out.push(Timing {
            verb: "render (RIB, 4x4)",
            elapsed: start.elapsed(),
        });
    }
    out
}

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Runs one input, catching a panic.
fn run_caught(path: &Path, text: &str) -> Result<Vec<Timing>, ()> {
    let rib = path.extension().is_some_and(|x| x == "rib");
    catch_unwind(AssertUnwindSafe(|| {
        if rib {
            run_scene(path, text)
        } else {
            run_shader(path, text)
        }
    }))
    .map_err(|_| ())
}

#[test]
fn mutated_inputs_never_panic_or_stall() {
    let corpus = corpus();
    assert!(corpus.len() > 100, "{} files", corpus.len());
    for style in ["clay.sl", "uberish.sl", "knotted_oak.sl", "haze.sl"] {
        assert!(
            corpus.iter().any(|(p, _)| p.ends_with(style)),
            "the corpus has the collection-style {style}"
        );
    }
    let cases = env_number("SALT_FUZZ_CASES", 20_000);
    let first = env_number("SALT_FUZZ_FIRST", 0);
    // Panics are caught per case and reported together (quietly).
    salt_tests::quietly(|| mutate_the_corpus(&corpus, cases, first));
}

fn mutate_the_corpus(corpus: &[(PathBuf, String)], cases: u64, first: u64) {
    let mut crashes = Vec::new();
    let mut slowest: Vec<(&'static str, Duration, String, usize)> = Vec::new();
    let mut record = |timings: Vec<Timing>, case: String| {
        for t in timings {
            match slowest.iter_mut().find(|s| s.0 == t.verb) {
                Some(s) if s.1 >= t.elapsed => s.3 += 1,
                Some(s) => *s = (t.verb, t.elapsed, case.clone(), s.3 + 1),
                None => slowest.push((t.verb, t.elapsed, case.clone(), 1)),
            }
        }
    };
    let (scenes, shaders): (Vec<_>, Vec<_>) = corpus
        .iter()
        .partition(|(p, _)| p.extension().is_some_and(|x| x == "rib"));
    let started = Instant::now();
    // Every crash found before, unmutated, first.
    for (path, text) in corpus
        .iter()
        .filter(|(p, _)| p.parent().is_some_and(|d| d.ends_with("regressions")))
    {
        match run_caught(path, text) {
            Ok(timings) => record(timings, path.display().to_string()),
            Err(()) => crashes.push(format!("regression {}", path.display())),
        }
    }
    for case in first..first + cases {
        let mut rng = Rng(case.wrapping_mul(0x2545_f491_4f6c_dd1d) ^ 0x5a17);
        // A quarter of the cases are scenes (they are fewer than shaders).
        let pool = if rng.below(4) == 0 { &scenes } else { &shaders };
        let (path, text) = pool[rng.below(pool.len())];
        let rib = path.extension().is_some_and(|x| x == "rib");
        let mutated = mutate(text, rib, &mut rng);
        match run_caught(path, &mutated) {
            Ok(timings) => {
                // A slow case is kept for replay, as a crash is.
                if timings.iter().any(|t| t.elapsed.as_secs() >= 10) {
                    let saved = std::env::temp_dir().join(format!(
                        "salt-fuzz-slow-{case}.{}",
                        if rib { "rib" } else { "sl" }
                    ));
                    std::fs::write(&saved, &mutated).ok();
                    println!("case {case} is slow: {}", saved.display());
                }
                record(timings, format!("case {case}"))
            }
            Err(()) => {
                let saved = std::env::temp_dir().join(format!(
                    "salt-fuzz-{case}.{}",
                    if rib { "rib" } else { "sl" }
                ));
                std::fs::write(&saved, &mutated).ok();
                crashes.push(format!(
                    "case {case} (from {}): {}",
                    path.display(),
                    saved.display()
                ));
            }
        }
    }
    println!(
        "{cases} cases from {} files in {:.1} s; {} crashes",
        corpus.len(),
        started.elapsed().as_secs_f64(),
        crashes.len()
    );
    for (verb, elapsed, case, runs) in &slowest {
        println!(
            "{verb}: {runs} runs, slowest {:.1} ms ({case})",
            elapsed.as_secs_f64() * 1e3
        );
    }
    assert!(crashes.is_empty(), "crashes:\n{}", crashes.join("\n"));
    for (verb, elapsed, case, _) in &slowest {
        assert!(elapsed.as_secs() < 10, "{case} took {elapsed:?} to {verb}");
    }
}

/// One generated case in this many also runs on the GPU (each is a
/// pipeline to compile; the differential suite covers the GPU's values).
const GPU_EVERY: u64 = 50;

/// The playground's and the language server's handlers on `src`.
fn services(src: &str) {
    let job = salt_playground::service::Job {
        source: src.to_string(),
        params: Vec::new(),
        width: 6,
        height: 6,
        deadline: Some(Instant::now() + Duration::from_secs(10)),
        memory: Some(256 << 20),
    };
    let _ = salt_playground::service::compile(&job);
    let _ = salt_playground::service::render_png(&job);
    let _ = salt_playground::service::debug(&job, 3, 3);
    let _ = salt_lsp::analysis::analyze(
        "gen.sl",
        src,
        &CompileOptions::default(),
        &salt_compiler::preprocess::SearchPath::default(),
    );
}

/// How far a generated program got.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Reached {
    /// Diagnosed (an error, as designed for some programs).
    Diagnosed,
    /// Compiled, and ran (or failed alike) on every CPU engine.
    Ran,
}

/// One generated case in this many also goes through the services'
/// request handlers.
const SERVICES_EVERY: u64 = 3;

/// Runs one generated program everywhere it can go; `Err` is a
/// disagreement between backends, or a well-typed program refused.
fn run_generated(seed: u64, program: &salt_tests::generate::Program) -> Result<Reached, String> {
    use salt_runtime::backend::Backend;
    use salt_runtime::kernel::RunOptions;
    let src = program.source.as_str();
    let c = compile_source("gen.sl", src, &CompileOptions::default());
    if seed.is_multiple_of(SERVICES_EVERY) {
        services(src);
    }
    let Some(shader) = c.shader.as_ref().filter(|_| c.ok()) else {
        if !program.hostile {
            return Err(format!(
                "a well-typed program was refused:\n{}",
                c.render_diagnostics()
            ));
        }
        return Ok(Reached::Diagnosed);
    };
    let k = &shader.kernel;
    let wgsl = salt_compiler::backend::wgsl::emit(k);
    let pts = salt_runtime::api::Points::new(4);
    let run = |engine| {
        let opts = RunOptions {
            backend: engine,
            max_loop_iterations: 10_000,
            ..RunOptions::default()
        };
        salt_runtime::kernel::run_batched::<f32>(k, 4, &pts, &|i| i as u32, &opts)
    };
    match (run(Backend::Interpreter), run(Backend::Cpu)) {
        (Ok(a), Ok(b)) => {
            let bits = |v: &[f32]| {
                v.iter()
                    .map(|x| salt_tests::value_bits(*x))
                    .collect::<Vec<_>>()
            };
            if bits(&a.values) != bits(&b.values) {
                return Err(format!(
                    "the CPU backend and the interpreter disagree: {:?} vs {:?}",
                    &b.values[..b.values.len().min(12)],
                    &a.values[..a.values.len().min(12)]
                ));
            }
        }
        (Err(_), Err(_)) => {}
        (a, b) => {
            return Err(format!(
                "one engine failed: interpreter {:?}, CPU backend {:?}",
                a.err(),
                b.err()
            ))
        }
    }
    if seed.is_multiple_of(GPU_EVERY) {
        if let (Some(g), Ok(m)) = (salt_tests::gpu(), wgsl) {
            // Any failure is the GPU's to report; only a panic would fail.
            let _ = salt_tests::run_on_gpu(g, k, &m, &pts, 4, 10_000);
        }
    }
    Ok(Reached::Ran)
}

#[test]
fn generated_programs_never_panic_stall_or_disagree() {
    let cases = env_number("SALT_GEN_CASES", 1_500);
    let first = env_number("SALT_GEN_FIRST", 0);
    salt_tests::quietly(|| generate(cases, first));
}

fn generate(cases: u64, first: u64) {
    let started = Instant::now();
    let mut failures = Vec::new();
    let mut ran = 0;
    let mut slowest = (Duration::ZERO, 0);
    for seed in first..first + cases {
        let program = salt_tests::generate::program(seed);
        let src = &program.source;
        let t = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| run_generated(seed, &program)));
        if t.elapsed() > slowest.0 {
            slowest = (t.elapsed(), seed);
        }
        let save = |why: &str| {
            let saved = std::env::temp_dir().join(format!("salt-gen-{seed}.sl"));
            std::fs::write(&saved, src).ok();
            format!("case {seed} {why}: {}", saved.display())
        };
        match outcome {
            Ok(Ok(Reached::Ran)) => ran += 1,
            Ok(Ok(Reached::Diagnosed)) => {}
            Ok(Err(e)) => failures.push(save(&e)),
            Err(_) => failures.push(save("panicked")),
        }
    }
    println!(
        "{cases} generated programs in {:.1} s: {ran} compiled and ran on every CPU engine, {} failures; slowest case {} ({:.0} ms)",
        started.elapsed().as_secs_f64(),
        failures.len(),
        slowest.1,
        slowest.0.as_secs_f64() * 1e3
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(
        ran * 2 >= cases as usize,
        "only {ran} of {cases} programs compiled"
    );
    assert!(
        slowest.0 < Duration::from_secs(10),
        "case {} took {:?}",
        slowest.1,
        slowest.0
    );
}
