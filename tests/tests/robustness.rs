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
fn long_operator_chain_is_an_error() {
    let e = format!("surface t() {{ Ci = 1{}; }}", " + 1".repeat(10_000));
    let c = compile(&e);
    assert!(!c.ok());
    assert!(c
        .diagnostics
        .list
        .iter()
        .any(|d| d.message == "expression nested too deeply"));
}

#[test]
fn endless_loop_is_a_runtime_error() {
    use salt_runtime::interp::{RunError, RunOptions};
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
