//! What the editor asks of a document, answered from the compiler's
//! semantic model ([`salt_compiler::model`]): hover text, definitions,
//! completion candidates and the outline. This layer only presents: which
//! declaration a name means, which block a local belongs to, what a macro
//! or an `#include` is, all come from the compiler.

use salt_compiler::ast::ShaderKind;
use salt_compiler::diag::Span;
use salt_compiler::lower::{builtin_doc, builtin_names, globals};
use salt_compiler::model::{Decl, DeclKind, Meaning};
use salt_compiler::noise::spec::PRESETS;

pub use salt_compiler::model::{analyze, Analysis};

const SHADER_KINDS: [ShaderKind; 5] = [
    ShaderKind::Surface,
    ShaderKind::Displacement,
    ShaderKind::Light,
    ShaderKind::Volume,
    ShaderKind::Imager,
];

/// The identifier around byte `offset` of `text`, with its start.
pub fn word_at(text: &str, offset: usize) -> Option<(usize, &str)> {
    let is_ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let bytes = text.as_bytes();
    let offset = offset.min(bytes.len());
    let mut start = offset;
    while start > 0 && is_ident(bytes[start - 1]) {
        start -= 1;
    }
    let mut end = offset;
    while end < bytes.len() && is_ident(bytes[end]) {
        end += 1;
    }
    (start < end && !bytes[start].is_ascii_digit()).then(|| (start, &text[start..end]))
}

/// Markdown for a hover over `name` at `offset`.
pub fn hover(a: &Analysis, name: &str, offset: u32) -> Option<String> {
    Some(match a.meaning(name, offset)? {
        Meaning::Declared(span) => {
            let d = a.model.decl(span)?;
            let what = match d.kind {
                DeclKind::Shader(_) => "shader".to_string(),
                DeclKind::Function => "function".to_string(),
                DeclKind::Param => {
                    format!("parameter ({})", storage(&d.detail, "uniform by default"))
                }
                DeclKind::Local => format!(
                    "local variable ({})",
                    storage(&d.detail, "varying by default")
                ),
            };
            declared_at(a, &d.detail, &what, d.span)
        }
        Meaning::Macro(i) => {
            let m = a.model.directives.macros.get(i)?;
            declared_at(a, &m.text, "macro", m.span)
        }
        Meaning::Global(name) => {
            let kind = a.model.shader_kind_at(a.file, offset);
            let ty = kind
                .into_iter()
                .chain(SHADER_KINDS)
                .find_map(|k| globals::lookup(k, &name))
                .map(|(ty, _)| ty.to_string())
                .unwrap_or_default();
            match kind {
                Some(k) => {
                    let writable = globals::lookup(k, &name)
                        .is_some_and(|(_, access)| access == globals::Access::Write);
                    let access = if writable { "writable" } else { "read-only" };
                    format!(
                        "```rsl\nvarying {ty} {name}\n```\nglobal variable, {access} in {} shaders",
                        k.name()
                    )
                }
                None => format!(
                    "```rsl\nvarying {ty} {name}\n```\nglobal variable of {} shaders",
                    globals::kinds_with(&name).join(", ")
                ),
            }
        }
        Meaning::Builtin(name) => {
            let doc = builtin_doc(&name)?;
            format!(
                "```rsl\n{}\n```\n{}",
                doc.signatures.join("\n"),
                doc.description
            )
        }
    })
}

fn declared_at(a: &Analysis, detail: &str, what: &str, span: Span) -> String {
    let file = a.sources.name(span.file);
    let (line, _) = a.sources.line_col(span);
    format!("```rsl\n{detail}\n```\n{what}, {file}:{line}")
}

/// The storage class a declaration states, else RSL's default for it.
fn storage<'a>(detail: &'a str, default: &'a str) -> &'a str {
    detail
        .split(' ')
        .find(|w| *w == "uniform" || *w == "varying")
        .unwrap_or(default)
}

/// Where `name` at `offset` is declared, when that is in a real file (an
/// `#include` line goes to the file it read).
pub fn definition(a: &Analysis, name: Option<&str>, offset: u32) -> Option<(String, Span)> {
    if let Some(site) = a.model.include_at(a.file, offset) {
        let file = site.file.clone()?;
        return (!file.starts_with('<')).then_some((file, Span::default()));
    }
    let span = match a.meaning(name?, offset)? {
        Meaning::Declared(span) => span,
        Meaning::Macro(i) => a.model.directives.macros.get(i)?.span,
        Meaning::Global(_) | Meaning::Builtin(_) => return None,
    };
    let file = a.sources.name(span.file);
    (!file.starts_with('<')).then(|| (file.to_string(), span))
}

/// Completion candidates at `offset`: what is visible there, the shader
/// type's globals, the built-ins and the macros.
pub fn completions(a: &Analysis, offset: u32) -> Vec<Completion> {
    let mut out = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for d in a.model.visible_at(a.file, offset) {
        if seen.insert(d.name.clone()) && !d.name.is_empty() {
            out.push(Completion {
                label: d.name.clone(),
                kind: d.kind.into(),
                detail: d.detail.clone(),
                documentation: String::new(),
            });
        }
    }
    let kinds: Vec<ShaderKind> = match a.model.shader_kind_at(a.file, offset) {
        Some(k) => vec![k],
        None => SHADER_KINDS.to_vec(),
    };
    for k in kinds {
        for g in globals::names(k) {
            if seen.insert(g.to_string()) {
                let ty = globals::lookup(k, g).map(|(t, _)| t.to_string());
                out.push(Completion {
                    label: g.to_string(),
                    kind: CompletionKind::Global,
                    detail: format!("varying {} {g}", ty.unwrap_or_default()),
                    documentation: String::new(),
                });
            }
        }
    }
    for name in builtin_names() {
        if let Some(doc) = builtin_doc(name) {
            if seen.insert(name.to_string()) {
                out.push(Completion {
                    label: name.to_string(),
                    kind: CompletionKind::Builtin,
                    detail: doc.signatures.join("\n"),
                    documentation: doc.description.to_string(),
                });
            }
        }
    }
    for m in a.model.directives.macros.iter().rev() {
        if seen.insert(m.name.clone()) {
            out.push(Completion {
                label: m.name.clone(),
                kind: CompletionKind::Macro,
                detail: m.text.clone(),
                documentation: String::new(),
            });
        }
    }
    out
}

/// The document's own shaders and functions, each with its parameters.
pub fn outline(a: &Analysis) -> Vec<(&Decl, Vec<&Decl>)> {
    a.model.outline(a.file)
}

/// The string completion inside `noise("`, `snoise("` or `pnoise("`: the
/// line's text before the cursor ends in such an open first argument.
pub fn noise_method_context(line_before: &str) -> bool {
    let Some(quote) = line_before.rfind('"') else {
        return false;
    };
    let typed = &line_before[quote + 1..];
    if !typed
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "_:=-".contains(c))
    {
        return false;
    }
    let before = line_before[..quote].trim_end();
    let Some(before) = before.strip_suffix('(') else {
        return false;
    };
    let before = before.trim_end();
    ["noise", "snoise", "pnoise", "cellnoise"]
        .iter()
        .any(|f| before.ends_with(f) && word_at(before, before.len()).map(|w| w.1) == Some(f))
}

/// The noise method presets, for completion inside `noise("`.
pub fn noise_methods() -> &'static [&'static str] {
    PRESETS
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CompletionKind {
    Shader,
    Function,
    Variable,
    Macro,
    Global,
    Builtin,
    Method,
}

impl From<DeclKind> for CompletionKind {
    fn from(k: DeclKind) -> CompletionKind {
        match k {
            DeclKind::Shader(_) => CompletionKind::Shader,
            DeclKind::Function => CompletionKind::Function,
            DeclKind::Param | DeclKind::Local => CompletionKind::Variable,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Completion {
    pub label: String,
    pub kind: CompletionKind,
    pub detail: String,
    pub documentation: String,
}

#[cfg(test)]
mod tests {
    use super::*;
    use salt_compiler::preprocess::SearchPath;
    use salt_compiler::CompileOptions;

    const SHADER: &str = "#define SCALE 4\nfloat twice(float x) { return 2 * x; }\nsurface\nwood(float Kd = 0.5; output varying color Ct = 0)\n{\n    uniform float rings = SCALE;\n    float r = twice(rings) * Kd;\n    Ci = color(r);\n}\n";

    fn analysis() -> Analysis {
        analyze(
            "/tmp/wood.sl",
            SHADER,
            &CompileOptions::default(),
            &SearchPath::default(),
        )
    }

    fn at(needle: &str) -> u32 {
        SHADER.find(needle).unwrap() as u32
    }

    #[test]
    fn hover_names_types_storage_and_builtin_docs() {
        let a = analysis();
        assert!(a.parsed);
        assert!(a.diagnostics.is_empty(), "{:?}", a.diagnostics);
        let h = hover(&a, "rings", at("rings) *")).unwrap();
        assert!(
            h.contains("uniform float rings") && h.contains("local variable (uniform)"),
            "{h}"
        );
        let h = hover(&a, "Kd", at("Kd;")).unwrap();
        assert!(
            h.contains("float Kd = 0.5") && h.contains("uniform by default"),
            "{h}"
        );
        let h = hover(&a, "Ci", at("Ci =")).unwrap();
        assert!(
            h.contains("varying color Ci") && h.contains("writable in surface"),
            "{h}"
        );
        let h = hover(&a, "twice", at("twice(rings")).unwrap();
        assert!(h.contains("float twice(float x)"), "{h}");
        let h = hover(&a, "SCALE", at("SCALE;")).unwrap();
        assert!(h.contains("#define SCALE 4"), "{h}");
        let h = hover(&a, "smoothstep", 0).unwrap();
        assert!(
            h.contains("T smoothstep(T, T, T)") && h.contains("Hermite"),
            "{h}"
        );
    }

    #[test]
    fn definitions_point_at_declarations() {
        let a = analysis();
        let (file, span) = definition(&a, Some("rings"), at("rings) *")).unwrap();
        assert_eq!(file, "/tmp/wood.sl");
        assert_eq!(span.start, at("rings ="));
        let (_, span) = definition(&a, Some("Kd"), at("Kd;")).unwrap();
        assert_eq!(span.start, at("Kd ="));
        let (_, span) = definition(&a, Some("twice"), at("twice(rings")).unwrap();
        assert_eq!(span.start, at("twice(float"));
        // A local is not visible before its declaration.
        assert!(definition(&a, Some("r"), at("rings =")).is_none());
        assert!(definition(&a, Some("sin"), 0).is_none());
    }

    #[test]
    fn completion_offers_scope_globals_builtins() {
        let a = analysis();
        let c = completions(&a, at("Ci ="));
        let label = |l: &str| c.iter().find(|x| x.label == l);
        assert_eq!(label("rings").unwrap().kind, CompletionKind::Variable);
        assert_eq!(label("Kd").unwrap().kind, CompletionKind::Variable);
        assert_eq!(label("Ci").unwrap().kind, CompletionKind::Global);
        assert!(label("L").is_none(), "L is a light shader's global");
        assert!(label("noise").unwrap().detail.contains("noise("));
        let early = completions(&a, at("uniform float"));
        assert!(!early.iter().any(|x| x.label == "r"));
        assert!(noise_method_context("  float n = noise(\"per"));
        assert!(noise_method_context("snoise ( \""));
        assert!(!noise_method_context("printf(\"per"));
        assert!(!noise_method_context("noise(\"a b"));
    }

    #[test]
    fn outline_lists_items_with_their_parameters() {
        let a = analysis();
        let o = outline(&a);
        let names: Vec<_> = o.iter().map(|(s, _)| s.name.as_str()).collect();
        assert_eq!(names, ["twice", "wood"]);
        let wood: Vec<_> = o[1].1.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(wood, ["Kd", "Ct"]);
    }

    fn analysis_of(text: &str) -> Analysis {
        analyze(
            "/tmp/t.sl",
            text,
            &CompileOptions::default(),
            &SearchPath::default(),
        )
    }

    #[test]
    fn a_local_of_a_closed_block_is_out_of_scope() {
        let text = "surface s()\n{\n    float x = 1;\n    {\n        float inner = 2;\n        x += inner;\n    }\n    Ci = x + inner;\n}\n";
        let a = analysis_of(text);
        let at = |needle: &str| text.find(needle).unwrap() as u32;
        let (_, span) = definition(&a, Some("inner"), at("inner;")).unwrap();
        assert_eq!(span.start, at("inner = 2"));
        assert!(definition(&a, Some("inner"), at("inner;\n}")).is_none());
        assert!(!completions(&a, at("Ci ="))
            .iter()
            .any(|c| c.label == "inner"));
        assert!(completions(&a, at("x += inner"))
            .iter()
            .any(|c| c.label == "inner"));
        // The compiler says the same.
        assert_eq!(a.diagnostics.len(), 1, "{:?}", a.diagnostics);
        assert!(a.diagnostics[0]
            .message
            .contains("unknown identifier `inner`"));
    }

    #[test]
    fn calls_resolve_to_the_overload_compiled_and_externs_to_their_variable() {
        let text = "float f(float x) { return x; }\nfloat f(color c) { return comp(c, 0); }\nfloat g() { extern color Cs; return f(Cs); }\nsurface s() { float Kd = 1; Ci = f(Cs) * g() * Kd; }\n";
        let a = analysis_of(text);
        assert!(a.diagnostics.is_empty(), "{:?}", a.diagnostics);
        let at = |needle: &str| text.find(needle).unwrap() as u32;
        let (_, span) = definition(&a, Some("f"), at("f(Cs) *")).unwrap();
        assert_eq!(span.start, at("f(color"), "the color overload");
        // In `g`, `Cs` is the extern declaration, which is the global.
        let (_, span) = definition(&a, Some("Cs"), at("Cs); }")).unwrap();
        assert_eq!(span.start, at("Cs; return"));
        assert_eq!(
            a.meaning("Cs", at("Cs; return")),
            Some(Meaning::Global("Cs".into()))
        );
        let h = hover(&a, "Cs", at("Cs) * g")).unwrap();
        assert!(
            h.contains("varying color Cs") && h.contains("read-only in surface"),
            "{h}"
        );
    }

    #[test]
    fn macros_and_includes_come_from_the_preprocessor() {
        let dir = std::env::temp_dir().join(format!("salt-lsp-model-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("k.h"), "#define KD 0.25\n").unwrap();
        let text = "#include \"k.h\"\n#ifdef NOT_DEFINED\n#define KD 9\n#endif\n#define TWICE(x) (2 * (x))\nsurface s() { Ci = TWICE(KD); }\n";
        let path = dir.join("s.sl");
        let a = analyze(
            &path.display().to_string(),
            text,
            &CompileOptions::default(),
            &SearchPath::default(),
        );
        assert!(a.diagnostics.is_empty(), "{:?}", a.diagnostics);
        let at = |needle: &str| text.find(needle).unwrap() as u32;
        let h = hover(&a, "KD", at("KD);")).unwrap();
        assert!(h.contains("#define KD 0.25") && h.contains("k.h:1"), "{h}");
        let h = hover(&a, "TWICE", at("TWICE(KD")).unwrap();
        assert!(h.contains("#define TWICE(x) (2 * (x))"), "{h}");
        let (file, _) = definition(&a, None, at("include")).unwrap();
        assert_eq!(file, dir.join("k.h").display().to_string());
        // The branch `#ifdef` left out defines nothing.
        assert_eq!(a.model.directives.macros.len(), 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn header_files_are_not_asked_for_a_shader() {
        let a = analyze(
            "/tmp/lib.h",
            "float f(float x) { return x +; }\n",
            &CompileOptions::default(),
            &SearchPath::default(),
        );
        assert_eq!(a.diagnostics.len(), 1, "{:?}", a.diagnostics);
        let a = analyze(
            "/tmp/lib.h",
            "float f(float x) { return x; }\n",
            &CompileOptions::default(),
            &SearchPath::default(),
        );
        assert!(a.diagnostics.is_empty(), "{:?}", a.diagnostics);
    }
}

#[cfg(test)]
mod grammar_tests {
    /// The editor grammar highlights every built-in of the registry and
    /// every word the lexer reserves (so a new one without highlighting
    /// fails here).
    #[test]
    fn textmate_grammar_names_every_builtin_and_keyword() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../editors/vscode/syntaxes/rsl.tmLanguage.json"
        );
        let grammar: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let words = |names: &[&str]| -> std::collections::HashSet<String> {
            grammar["patterns"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|p| names.iter().any(|n| p["name"] == *n))
                .flat_map(|p| {
                    let pattern = p["match"].as_str().unwrap();
                    let inner = pattern
                        .trim_start_matches("\\b(")
                        .split(')')
                        .next()
                        .unwrap();
                    inner.split('|').map(str::to_string).collect::<Vec<_>>()
                })
                .collect()
        };
        let builtins = words(&["support.function.builtin.rsl"]);
        for name in salt_compiler::lower::builtin_names() {
            assert!(builtins.contains(name), "{name} is not highlighted");
        }
        let keywords = words(&[
            "storage.type.shader.rsl",
            "keyword.control.rsl",
            "storage.type.rsl",
            "storage.modifier.rsl",
        ]);
        use salt_compiler::lexer::{KEYWORDS, STATEMENT_WORDS, TYPE_WORDS};
        for w in KEYWORDS.iter().chain(TYPE_WORDS).chain(STATEMENT_WORDS) {
            assert!(keywords.contains(*w), "keyword {w} is not highlighted");
        }
    }
}
