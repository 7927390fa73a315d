//! The compiler's semantic model against the lowerer: on every
//! conformance shader and example, each local or parameter a name was
//! resolved to by the lowerer is also what the model's scopes give at
//! that place (so the scopes the tools fall back on are the compiler's),
//! and every declaration the lowerer resolved to is in the model.

use salt_compiler::model::{analyze, DeclKind, Meaning};
use salt_compiler::preprocess::SearchPath;
use salt_compiler::CompileOptions;
use std::path::Path;

fn shaders() -> Vec<std::path::PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut files = Vec::new();
    for dir in ["tests/conformance", "examples", "tests/shaders"] {
        for e in std::fs::read_dir(root.join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "sl") {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

#[test]
fn the_scopes_resolve_as_the_lowerer_did() {
    let mut checked = 0;
    for path in shaders() {
        let name = path.display().to_string();
        let text = salt_tests::read_shader(&path);
        let a = analyze(
            &name,
            &text,
            &CompileOptions::default(),
            &SearchPath::default(),
        );
        if !a.parsed {
            // The error files that stop before lowering.
            assert!(name.contains("/err_"), "{name} does not parse");
            continue;
        }
        for u in &a.model.uses {
            let Meaning::Declared(target) = &u.meaning else {
                continue;
            };
            let decl = a
                .model
                .decl(*target)
                .unwrap_or_else(|| panic!("{name}: {:?} resolves to no declaration", u));
            let word = a.sources.snippet(u.span);
            // A name a macro wrote carries the macro's place; functions
            // resolve by overload, which scopes alone cannot say; an
            // `extern` names both its declaration and what it binds.
            if u.span.file != a.file
                || a.model.decl(u.span).is_some()
                || word != decl.name
                || !matches!(decl.kind, DeclKind::Local | DeclKind::Param)
            {
                continue;
            }
            let by_scope = a
                .model
                .visible_at(u.span.file, u.span.start)
                .into_iter()
                .find(|d| d.name == word)
                .map(|d| d.span);
            assert_eq!(
                by_scope,
                Some(*target),
                "{name}:{}: `{word}`",
                a.sources.line_col(u.span).0
            );
            checked += 1;
        }
    }
    assert!(checked > 400, "{checked} uses checked");
}
