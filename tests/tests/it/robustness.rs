//! The compiler never panics on bad input, and deep nesting is an error,
//! not a stack overflow.

use proptest::prelude::*;
use salt_compiler::{compile_source, CompileOptions};

fn compile(text: &str) -> salt_compiler::Compilation {
    compile_source("fuzz.sl", text, &CompileOptions::default())
}

const WORDS: &[&str] = &[
    "surface",
    "t",
    "(",
    ")",
    "{",
    "}",
    "float",
    "color",
    "point",
    "x",
    "=",
    "1",
    ";",
    "+",
    "*",
    "if",
    "else",
    "for",
    "while",
    "break",
    "return",
    "illuminance",
    "P",
    "N",
    "Ci",
    "noise",
    "#define",
    "#if",
    "#endif",
    "\n",
    "\"s\"",
    ",",
    ".",
    "^",
    "?",
    ":",
    "[",
    "]",
    "output",
    "extern",
    "/*",
    "*/",
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = compile(&text);
    }

    #[test]
    fn token_soup_never_panics(idx in proptest::collection::vec(0..WORDS.len(), 0..120)) {
        let text: Vec<&str> = idx.iter().map(|i| WORDS[*i]).collect();
        let _ = compile(&text.join(" "));
    }
}

#[test]
fn deep_parentheses_are_an_error() {
    let e = format!(
        "surface t() {{ Ci = {}1{}; }}",
        "(".repeat(10_000),
        ")".repeat(10_000)
    );
    let c = compile(&e);
    assert!(!c.ok());
    assert!(c
        .diagnostics
        .list
        .iter()
        .any(|d| d.message == "expression nested too deeply"));
}

#[test]
fn a_long_operator_chain_compiles() {
    // A chain leaning left is one nesting level (tests/hostile.rs has the
    // limits); 10,000 terms once were "nested too deeply".
    let e = format!("surface t() {{ Ci = 1{}; }}", " + 1".repeat(10_000));
    let c = compile(&e);
    assert!(c.ok(), "{}", c.render_diagnostics());
}

#[test]
fn endless_loop_is_a_runtime_error() {
    use salt_runtime::kernel::{RunError, RunOptions};
    use salt_runtime::render::render_default;
    use salt_runtime::scene::{Primitive, Scene};
    let c = compile("surface t() { float i = 0; while (1) { i += 1; } Ci = i; }");
    assert!(c.ok());
    let opts = RunOptions {
        max_loop_iterations: 1000,
        ..RunOptions::default()
    };
    let r = render_default(
        &c.shader.unwrap().kernel,
        &Scene::new(Primitive::Plane),
        4,
        4,
        1,
        &opts,
    );
    assert!(matches!(r, Err(RunError::EndlessLoop { limit: 1000, .. })));
}

#[test]
fn a_deadline_stops_a_run_that_the_loop_budget_would_let_go_on() {
    use salt_runtime::kernel::{RunError, RunOptions};
    use salt_runtime::render::render_default;
    use salt_runtime::scene::{Primitive, Scene};
    let c = compile("surface t() { float i = 0; while (1) { i += 1; } Ci = i; }");
    let kernel = c.shader.unwrap().kernel;
    let opts = RunOptions {
        max_loop_iterations: u64::MAX,
        deadline: Some(std::time::Instant::now() + std::time::Duration::from_millis(200)),
        ..RunOptions::default()
    };
    let start = std::time::Instant::now();
    let r = render_default(&kernel, &Scene::new(Primitive::Plane), 64, 64, 1, &opts);
    assert!(matches!(r, Err(RunError::TimeLimit)), "{:?}", r.err());
    // Stopped at the deadline, not long after (generous for a loaded machine).
    assert!(start.elapsed() < std::time::Duration::from_secs(5));
    // A deadline that has passed stops a kernel without loops too.
    let c = compile("surface t() { Ci = 1; }");
    let past = RunOptions {
        deadline: Some(std::time::Instant::now()),
        ..RunOptions::default()
    };
    std::thread::sleep(std::time::Duration::from_millis(2));
    let r = render_default(
        &c.shader.unwrap().kernel,
        &Scene::new(Primitive::Plane),
        4,
        4,
        1,
        &past,
    );
    assert!(matches!(r, Err(RunError::TimeLimit)));
}

#[test]
fn diagnostics_show_file_line_and_source() {
    let c = compile("surface t() {\n  Ci = color(1, unknownthing, 0);\n}\n");
    let text = c.render_diagnostics();
    assert!(text.contains("fuzz.sl:2:17"), "{text}");
    assert!(text.contains("Ci = color(1, unknownthing, 0);"), "{text}");
}

#[test]
fn stdlib_headers_check_like_user_code() {
    for name in salt_compiler::stdlib::names() {
        let c = compile(&format!("#include \"{name}\"\nsurface t() {{ Ci = 1; }}\n"));
        assert!(c.ok(), "{name}: {}", c.render_diagnostics());
    }
}

/// RIB requests with `#` where a number goes.
const RIB_REQUESTS: &[&str] = &[
    "Sphere # # # #",
    "Disk # # #",
    "Cylinder # # # #",
    "Cone # # #",
    "Hyperboloid # # # # # # #",
    "Torus # # # # #",
    "Patch \"bilinear\" \"P\" [# # # # # # # # # # # #]",
    "Polygon \"P\" [# # # # # # # # #]",
    "PointsPolygons [4] [0 1 2 3] \"P\" [# # # # # # # # # # # #] \"N\" [# # # # # # # # # # # #]",
    "Translate # # #",
    "Rotate # # # #",
    "Scale # # #",
    "ConcatTransform [# # # # # # # # # # # # # # # #]",
    "Sides 1",
    "ReverseOrientation",
    "Color [# # #]",
    "Opacity [# # #]",
    "Surface \"plastic\" \"roughness\" #",
    "Surface \"screen\" \"density\" #",
    "Displacement \"dented\" \"Km\" #",
    "Atmosphere \"fog\" \"distance\" #",
    "LightSource \"pointlight\" 1 \"from\" [# # #] \"intensity\" #",
    "LightSource \"spotlight\" 2 \"coneangle\" #",
    "AttributeBegin",
    "AttributeEnd",
];

const RIB_NUMBERS: &[&str] = &[
    "0", "-0", "1", "-1", "0.5", "2", "360", "-90", "1e-30", "1e30", "-1e30", "7",
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Random scenes of real requests with hostile numbers (zero radii,
    /// flat cones, 1e30 transforms, degenerate patches) are read,
    /// compiled and rendered (8x8, one sample, the interpreter) without a
    /// panic; what is wrong is a diagnostic or an error.
    #[test]
    fn random_scenes_never_panic(
        requests in proptest::collection::vec((0..RIB_REQUESTS.len(), proptest::collection::vec(0..RIB_NUMBERS.len(), 16)), 0..12),
        fov in 0..RIB_NUMBERS.len(),
    ) {
        let mut text = format!("Projection \"perspective\" \"fov\" [{}]\nTranslate 0 0 5\nWorldBegin\n", RIB_NUMBERS[fov]);
        for (r, nums) in &requests {
            let mut n = nums.iter().cycle();
            let line: String = RIB_REQUESTS[*r]
                .split('#')
                .enumerate()
                .map(|(i, part)| if i == 0 { part.to_string() } else { format!("{}{part}", RIB_NUMBERS[*n.next().unwrap()]) })
                .collect();
            text.push_str(&line);
            text.push('\n');
        }
        text.push_str("WorldEnd\n");
        let mut sources = salt_compiler::diag::SourceMap::new();
        let (mut scene, diags) = salt_runtime::rib::read(&mut sources, "fuzz.rib", &text);
        if !diags.has_errors() {
            scene.width = 8;
            scene.height = 8;
            scene.pixel_samples = (1.0, 1.0);
            let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/fuzz.rib"));
            if let Ok(cs) = salt_runtime::rib::render::compile_scene(scene, path, sources, &Default::default()) {
                let _ = salt_runtime::rib::render::render(&cs, salt_runtime::api::Backend::Interpreter);
            }
        }
    }
}

/// A shader that grows a string in a loop stops at the run's string
/// limit with an error at the `concat` (bounded memory), on the
/// interpreter and the CPU backend; the GPU backend refuses the kernel
/// as it is emitted, naming what it cannot do.
#[test]
fn strings_built_at_run_time_are_bounded_and_refused_on_the_gpu() {
    use salt_runtime::api::Backend;
    use salt_runtime::kernel::strings::MAX_BUILT_STRINGS;
    use salt_runtime::kernel::{RunError, RunOptions};
    use salt_runtime::render::render_default;
    use salt_runtime::scene::{Primitive, Scene};
    let text = "surface t() {\n    string s = \"\";\n    float i;\n    for (i = 0; i < 5000; i += 1)\n        s = concat(s, \"x\");\n    Ci = s == \"\" ? 1 : 0;\n}\n";
    let c = compile(text);
    assert!(c.ok(), "{}", c.render_diagnostics());
    let kernel = &c.shader.as_ref().unwrap().kernel;
    for backend in [Backend::Interpreter, Backend::Cpu, Backend::CpuScalar] {
        let opts = RunOptions {
            backend,
            ..RunOptions::default()
        };
        let r = render_default(kernel, &Scene::new(Primitive::Plane), 2, 2, 1, &opts);
        match r {
            Err(RunError::Failed { span, message }) => {
                assert!(
                    message.contains(&format!("more than {MAX_BUILT_STRINGS} different strings")),
                    "{message}"
                );
                assert_eq!(c.sources.line_col(span), (5, 13), "at `concat`");
            }
            other => panic!("{backend:?}: {:?}", other.err()),
        }
    }
    let Err(e) = salt_compiler::backend::wgsl::emit(kernel) else {
        panic!("the GPU backend emitted a kernel that builds strings");
    };
    assert!(
        e.to_string()
            .contains("the GPU backend does not support building a string as the shader runs"),
        "{e}"
    );
}
