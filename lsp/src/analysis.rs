//! What the server knows about one document: the compiler's diagnostics
//! and an index of the declarations the parse produced (shaders,
//! functions, parameters, locals, macros), with the queries an editor asks
//! of them (hover, definition, symbols, completion).
//!
//! Scoping is by declaration order within the enclosing top-level item: a
//! name at offset `o` means the nearest declaration before `o` in the same
//! shader or function, then the item's parameters, then functions, the
//! shader type's globals, built-ins and macros. That is RSL's rule for
//! everything but a local shadowed in an inner block that has closed,
//! which the index does not distinguish (the AST keeps no block extents).

use salt_compiler::ast::{self, Detail, Item, Param, ShaderKind, Stmt};
use salt_compiler::diag::{Diagnostic, FileId, SourceMap, Span};
use salt_compiler::lower::{builtin_doc, builtin_names, globals};
use salt_compiler::noise::spec::PRESETS;
use salt_compiler::preprocess::IncludeResolver;
use salt_compiler::CompileOptions;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SymbolKind {
    Shader(ShaderKind),
    Function,
    Param,
    Local,
    Macro,
}

/// One declaration.
#[derive(Clone, Debug)]
pub struct Symbol {
    pub name: String,
    /// The name where it is declared.
    pub span: Span,
    pub kind: SymbolKind,
    /// The declaration as RSL writes it (`output varying color Ct = 0`).
    pub detail: String,
    /// The top-level item it belongs to (`None` for items and macros).
    pub scope: Option<Scope>,
}

/// The extent of a top-level item in its file: from its first token to the
/// next item (or the end of the file).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Scope {
    pub file: FileId,
    pub start: u32,
    pub end: u32,
    /// The shader type, for a shader's scope.
    pub shader: Option<ShaderKind>,
}

impl Scope {
    fn contains(&self, file: FileId, offset: u32) -> bool {
        self.file == file && self.start <= offset && offset < self.end
    }
}

/// Diagnostics and index of one document, with the sources they point into.
pub struct Analysis {
    pub sources: SourceMap,
    /// The document's own file in `sources`.
    pub file: FileId,
    pub diagnostics: Vec<Diagnostic>,
    pub symbols: Vec<Symbol>,
    /// Whether the document parsed (else `symbols` holds macros only and
    /// the server keeps the previous index for queries).
    pub parsed: bool,
}

/// Compiles `text` as the file at `path`: every shader the file defines
/// (a header without one is only parsed), and indexes what it declares.
pub fn analyze(
    path: &str,
    text: &str,
    opts: &CompileOptions,
    resolver: &dyn IncludeResolver,
) -> Analysis {
    let first = salt_compiler::compile_with(path, text, opts, resolver);
    let mut sources = first.sources;
    let file = sources.find(path).unwrap_or(0);
    let mut diagnostics = first.diagnostics.list;
    let parsed = first.ast.is_some();
    let mut symbols = Vec::new();
    if let Some(program) = &first.ast {
        let shaders: Vec<&str> = program
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Shader(s) => Some(s.name.name.as_str()),
                Item::Function(_) => None,
            })
            .collect();
        if shaders.is_empty() {
            // A header: its functions are checked where a shader calls them.
            diagnostics.retain(|d| d.code != salt_compiler::diag::Code::NoShader);
        }
        for name in shaders.iter().skip(1) {
            let opts = CompileOptions {
                shader: Some(name.to_string()),
                ..opts.clone()
            };
            let c = salt_compiler::compile_with(path, text, &opts, resolver);
            for d in c.diagnostics.list {
                if !diagnostics.contains(&d) {
                    diagnostics.push(d);
                }
            }
        }
        symbols = index_program(program, &sources);
    }
    symbols.extend(index_macros(&mut sources));
    Analysis {
        sources,
        file,
        diagnostics,
        symbols,
        parsed,
    }
}

fn item_start(item: &Item) -> Span {
    match item {
        Item::Shader(s) => s.kind_span,
        Item::Function(f) => f.ret_span,
    }
}

fn index_program(program: &ast::Program, sources: &SourceMap) -> Vec<Symbol> {
    let mut out = Vec::new();
    let starts: Vec<Span> = program.items.iter().map(item_start).collect();
    for (i, item) in program.items.iter().enumerate() {
        let start = starts[i];
        let end = starts[i + 1..]
            .iter()
            .find(|s| s.file == start.file && s.start > start.start)
            .map(|s| s.start)
            .unwrap_or(u32::MAX);
        let mut scope = Scope {
            file: start.file,
            start: start.start,
            end,
            shader: None,
        };
        match item {
            Item::Shader(s) => {
                scope.shader = Some(s.kind);
                let head = (SymbolKind::Shader(s.kind), s.kind.name(), &s.name);
                index_item(head, &s.params, &s.body, None, scope, sources, &mut out);
            }
            Item::Function(f) => {
                let head = (SymbolKind::Function, f.ret.name(), &f.name);
                index_item(head, &f.params, &f.body, None, scope, sources, &mut out);
            }
        }
    }
    out
}

/// A shader or function (`head`: its kind, the word before its name, and
/// the name), its parameters and its body's declarations. `outer` is the
/// item a nested function is declared in.
fn index_item(
    (kind, word, name): (SymbolKind, &str, &ast::Ident),
    params: &[Param],
    body: &[Stmt],
    outer: Option<Scope>,
    scope: Scope,
    sources: &SourceMap,
    out: &mut Vec<Symbol>,
) {
    out.push(Symbol {
        name: name.name.clone(),
        span: name.span,
        kind,
        detail: format!("{word} {}({})", name.name, params_text(params, sources)),
        scope: outer,
    });
    index_params(params, scope, sources, out);
    index_stmts(body, scope, sources, out);
}

fn params_text(params: &[Param], sources: &SourceMap) -> String {
    params
        .iter()
        .map(|p| param_text(p, sources))
        .collect::<Vec<_>>()
        .join("; ")
}

fn param_text(p: &Param, sources: &SourceMap) -> String {
    let mut s = String::new();
    if p.output {
        s.push_str("output ");
    }
    if let Some(d) = p.detail {
        s.push_str(detail_name(d));
        s.push(' ');
    }
    s.push_str(p.ty.name());
    s.push(' ');
    s.push_str(&p.name.name);
    if p.array.is_some() {
        s.push_str("[]");
    }
    if let Some(d) = &p.default {
        s.push_str(" = ");
        s.push_str(sources.snippet(d.span));
    }
    s
}

fn detail_name(d: Detail) -> &'static str {
    match d {
        Detail::Uniform => "uniform",
        Detail::Varying => "varying",
    }
}

fn index_params(params: &[Param], scope: Scope, sources: &SourceMap, out: &mut Vec<Symbol>) {
    for p in params {
        out.push(Symbol {
            name: p.name.name.clone(),
            span: p.name.span,
            kind: SymbolKind::Param,
            detail: param_text(p, sources),
            scope: Some(scope),
        });
    }
}

fn index_stmts(stmts: &[Stmt], scope: Scope, sources: &SourceMap, out: &mut Vec<Symbol>) {
    for s in stmts {
        index_stmt(s, scope, sources, out);
    }
}

fn index_stmt(stmt: &Stmt, scope: Scope, sources: &SourceMap, out: &mut Vec<Symbol>) {
    match stmt {
        Stmt::Decl {
            detail, ty, vars, ..
        } => {
            for v in vars {
                let mut detail_text = String::new();
                if let Some(d) = detail {
                    detail_text.push_str(detail_name(*d));
                    detail_text.push(' ');
                }
                detail_text.push_str(ty.name());
                detail_text.push(' ');
                detail_text.push_str(&v.name.name);
                if v.array.is_some() {
                    detail_text.push_str("[]");
                }
                out.push(Symbol {
                    name: v.name.name.clone(),
                    span: v.name.span,
                    kind: SymbolKind::Local,
                    detail: detail_text,
                    scope: Some(scope),
                });
            }
        }
        Stmt::If {
            arms, otherwise, ..
        } => {
            for (_, body) in arms {
                index_stmt(body, scope, sources, out);
            }
            if let Some(o) = otherwise {
                index_stmt(o, scope, sources, out);
            }
        }
        Stmt::While { body, .. } | Stmt::For { body, .. } | Stmt::LightLoop { body, .. } => {
            index_stmt(body, scope, sources, out)
        }
        Stmt::Block(v) => index_stmts(v, scope, sources, out),
        Stmt::Function(f) => {
            let head = (SymbolKind::Function, f.ret.name(), &f.name);
            index_item(head, &f.params, &f.body, Some(scope), scope, sources, out)
        }
        Stmt::Expr(_)
        | Stmt::Break { .. }
        | Stmt::Continue { .. }
        | Stmt::Return { .. }
        | Stmt::Empty => {}
    }
}

/// `#define NAME[(args)] body` lines of every file the compilation read
/// (also those in branches `#if` left out: the index is for navigation).
fn index_macros(sources: &mut SourceMap) -> Vec<Symbol> {
    let mut out = Vec::new();
    for file in sources.files() {
        let text = sources.text(file);
        let mut offset = 0usize;
        for line in text.split_inclusive('\n') {
            let trimmed = line.trim_start();
            if let Some(rest) = trimmed.strip_prefix('#') {
                let rest = rest.trim_start();
                if let Some(def) = rest.strip_prefix("define") {
                    if def.starts_with([' ', '\t']) {
                        let def = def.trim_start();
                        let name: String = def
                            .chars()
                            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                            .collect();
                        if !name.is_empty() {
                            let at = offset + (line.len() - def.len());
                            out.push(Symbol {
                                detail: format!("#define {}", def.trim_end()),
                                span: Span::new(file, at, at + name.len()),
                                name,
                                kind: SymbolKind::Macro,
                                scope: None,
                            });
                        }
                    }
                }
            }
            offset += line.len();
        }
    }
    out
}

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

/// What a name at an offset of the document means.
#[derive(Clone, Debug)]
pub enum Meaning<'a> {
    Declared(&'a Symbol),
    Global {
        name: String,
        ty: String,
        writable: bool,
        kind: Option<ShaderKind>,
    },
    Builtin(salt_compiler::lower::BuiltinDoc),
}

impl Analysis {
    /// The scope (top-level item) of the document around `offset`.
    fn scope_at(&self, offset: u32) -> Option<Scope> {
        self.symbols
            .iter()
            .filter_map(|s| s.scope)
            .find(|s| s.contains(self.file, offset))
    }

    /// The shader type of the item around `offset`.
    pub fn shader_kind_at(&self, offset: u32) -> Option<ShaderKind> {
        self.scope_at(offset).and_then(|s| s.shader)
    }

    /// Declarations visible at `offset` in scope order (nearest first),
    /// locals and parameters of the enclosing item, then items and macros.
    pub fn visible_at(&self, offset: u32) -> Vec<&Symbol> {
        let scope = self.scope_at(offset);
        let mut locals: Vec<&Symbol> = self
            .symbols
            .iter()
            .filter(|s| {
                s.scope.is_some()
                    && s.scope == scope
                    && match s.kind {
                        SymbolKind::Local | SymbolKind::Function => {
                            s.span.file == self.file && s.span.start <= offset
                        }
                        SymbolKind::Param | SymbolKind::Shader(_) | SymbolKind::Macro => true,
                    }
            })
            .collect();
        // Nearest declaration first; parameters (declared first) last.
        locals.sort_by_key(|s| std::cmp::Reverse(s.span.start));
        locals.extend(self.symbols.iter().filter(|s| s.scope.is_none()));
        locals
    }

    /// What `name` means at `offset`.
    pub fn resolve(&self, name: &str, offset: u32) -> Option<Meaning<'_>> {
        let visible = self.visible_at(offset);
        let declared = visible
            .iter()
            .find(|s| s.name == name && s.kind != SymbolKind::Macro);
        if let Some(s) = declared {
            return Some(Meaning::Declared(s));
        }
        let kind = self.shader_kind_at(offset);
        let global = match kind {
            Some(k) => globals::lookup(k, name).map(|(ty, access)| (ty, access, Some(k))),
            None => [
                ShaderKind::Surface,
                ShaderKind::Displacement,
                ShaderKind::Light,
                ShaderKind::Volume,
                ShaderKind::Imager,
            ]
            .into_iter()
            .find_map(|k| globals::lookup(k, name))
            .map(|(ty, access)| (ty, access, None)),
        };
        if let Some((ty, access, kind)) = global {
            return Some(Meaning::Global {
                name: name.to_string(),
                ty: ty.to_string(),
                writable: access == globals::Access::Write,
                kind,
            });
        }
        if let Some(doc) = builtin_doc(name) {
            return Some(Meaning::Builtin(doc));
        }
        visible
            .into_iter()
            .rev()
            .find(|s| s.name == name && s.kind == SymbolKind::Macro)
            .map(Meaning::Declared)
    }

    /// Markdown for a hover over `name` at `offset`.
    pub fn hover(&self, name: &str, offset: u32) -> Option<String> {
        Some(match self.resolve(name, offset)? {
            Meaning::Declared(s) => {
                let what = match s.kind {
                    SymbolKind::Shader(_) => "shader".to_string(),
                    SymbolKind::Function => "function".to_string(),
                    SymbolKind::Param => {
                        format!("parameter ({})", storage(&s.detail, "uniform by default"))
                    }
                    SymbolKind::Local => format!(
                        "local variable ({})",
                        storage(&s.detail, "varying by default")
                    ),
                    SymbolKind::Macro => "macro".to_string(),
                };
                let file = self.sources.name(s.span.file);
                let (line, _) = self.sources.line_col(s.span);
                format!("```rsl\n{}\n```\n{what}, {file}:{line}", s.detail)
            }
            Meaning::Global {
                name,
                ty,
                writable,
                kind,
            } => {
                let access = if writable { "writable" } else { "read-only" };
                match kind {
                    Some(k) => format!(
                        "```rsl\nvarying {ty} {name}\n```\nglobal variable, {access} in {} shaders",
                        k.name()
                    ),
                    None => format!(
                        "```rsl\nvarying {ty} {name}\n```\nglobal variable of {} shaders",
                        globals::kinds_with(&name).join(", ")
                    ),
                }
            }
            Meaning::Builtin(doc) => format!(
                "```rsl\n{}\n```\n{}",
                doc.signatures.join("\n"),
                doc.description
            ),
        })
    }

    /// Completion candidates at `offset`: (label, kind, detail,
    /// documentation).
    pub fn completions(&self, offset: u32) -> Vec<Completion> {
        let mut out = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for s in self.visible_at(offset) {
            if seen.insert(s.name.clone()) && !s.name.is_empty() {
                out.push(Completion {
                    label: s.name.clone(),
                    kind: s.kind.into(),
                    detail: s.detail.clone(),
                    documentation: String::new(),
                });
            }
        }
        let kinds: Vec<ShaderKind> = match self.shader_kind_at(offset) {
            Some(k) => vec![k],
            None => vec![
                ShaderKind::Surface,
                ShaderKind::Displacement,
                ShaderKind::Light,
                ShaderKind::Volume,
                ShaderKind::Imager,
            ],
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
        out
    }

    /// Where `name` at `offset` is declared, when that is in a real file.
    pub fn definition(&self, name: &str, offset: u32) -> Option<(String, Span)> {
        match self.resolve(name, offset)? {
            Meaning::Declared(s) => {
                let file = self.sources.name(s.span.file);
                (!file.starts_with('<')).then(|| (file.to_string(), s.span))
            }
            Meaning::Global { .. } | Meaning::Builtin(_) => None,
        }
    }

    /// The document's own shaders and functions, each with its parameters.
    pub fn outline(&self) -> Vec<(&Symbol, Vec<&Symbol>)> {
        self.symbols
            .iter()
            .filter(|s| {
                s.span.file == self.file
                    && s.scope.is_none()
                    && matches!(s.kind, SymbolKind::Shader(_) | SymbolKind::Function)
            })
            .map(|item| {
                let children = self
                    .symbols
                    .iter()
                    .filter(|c| {
                        c.kind == SymbolKind::Param
                            && c.scope.is_some_and(|sc| {
                                sc.file == item.span.file
                                    && sc.start <= item.span.start
                                    && item.span.start < sc.end
                            })
                    })
                    .filter(|c| {
                        // The parameters of this item (not of a function
                        // nested in it): declared after its name, before
                        // its body.
                        c.span.start > item.span.start
                    })
                    .collect();
                (item, children)
            })
            .collect()
    }
}

/// The storage class a declaration states, else RSL's default for it.
fn storage<'a>(detail: &'a str, default: &'a str) -> &'a str {
    detail
        .split(' ')
        .find(|w| *w == "uniform" || *w == "varying")
        .unwrap_or(default)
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

impl From<SymbolKind> for CompletionKind {
    fn from(k: SymbolKind) -> CompletionKind {
        match k {
            SymbolKind::Shader(_) => CompletionKind::Shader,
            SymbolKind::Function => CompletionKind::Function,
            SymbolKind::Param | SymbolKind::Local => CompletionKind::Variable,
            SymbolKind::Macro => CompletionKind::Macro,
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

/// The target of an `#include` on the line around `offset`, resolved as
/// the preprocessor would (`None` off such a line or when not found).
pub fn include_target(
    text: &str,
    offset: usize,
    doc_dir: Option<&Path>,
    resolver: &dyn IncludeResolver,
) -> Option<String> {
    let offset = offset.min(text.len());
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    let line = text[line_start..line_end].trim_start();
    let rest = line
        .strip_prefix('#')?
        .trim_start()
        .strip_prefix("include")?;
    let rest = rest.trim();
    let name = rest
        .strip_prefix('"')
        .and_then(|r| r.split('"').next())
        .or_else(|| rest.strip_prefix('<').and_then(|r| r.split('>').next()))?;
    let (shown, _) = resolver.resolve(name, doc_dir).ok()?;
    (!shown.starts_with('<')).then_some(shown)
}

#[cfg(test)]
mod tests {
    use super::*;
    use salt_compiler::preprocess::FsResolver;

    const SHADER: &str = "#define SCALE 4\nfloat twice(float x) { return 2 * x; }\nsurface\nwood(float Kd = 0.5; output varying color Ct = 0)\n{\n    uniform float rings = SCALE;\n    float r = twice(rings) * Kd;\n    Ci = color(r);\n}\n";

    fn analysis() -> Analysis {
        analyze(
            "/tmp/wood.sl",
            SHADER,
            &CompileOptions::default(),
            &FsResolver::default(),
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
        let h = a.hover("rings", at("rings) *")).unwrap();
        assert!(
            h.contains("uniform float rings") && h.contains("local variable (uniform)"),
            "{h}"
        );
        let h = a.hover("Kd", at("Kd;")).unwrap();
        assert!(
            h.contains("float Kd = 0.5") && h.contains("uniform by default"),
            "{h}"
        );
        let h = a.hover("Ci", at("Ci =")).unwrap();
        assert!(
            h.contains("varying color Ci") && h.contains("writable in surface"),
            "{h}"
        );
        let h = a.hover("twice", at("twice(rings")).unwrap();
        assert!(h.contains("float twice(float x)"), "{h}");
        let h = a.hover("SCALE", at("SCALE;")).unwrap();
        assert!(h.contains("#define SCALE 4"), "{h}");
        let h = a.hover("smoothstep", 0).unwrap();
        assert!(
            h.contains("T smoothstep(T, T, T)") && h.contains("Hermite"),
            "{h}"
        );
    }

    #[test]
    fn definitions_point_at_declarations() {
        let a = analysis();
        let (file, span) = a.definition("rings", at("rings) *")).unwrap();
        assert_eq!(file, "/tmp/wood.sl");
        assert_eq!(span.start, at("rings ="));
        let (_, span) = a.definition("Kd", at("Kd;")).unwrap();
        assert_eq!(span.start, at("Kd ="));
        let (_, span) = a.definition("twice", at("twice(rings")).unwrap();
        assert_eq!(span.start, at("twice(float"));
        // A local is not visible before its declaration.
        assert!(a.definition("r", at("rings =")).is_none());
        assert!(a.definition("sin", 0).is_none());
    }

    #[test]
    fn completion_offers_scope_globals_builtins() {
        let a = analysis();
        let c = a.completions(at("Ci ="));
        let label = |l: &str| c.iter().find(|x| x.label == l);
        assert_eq!(label("rings").unwrap().kind, CompletionKind::Variable);
        assert_eq!(label("Kd").unwrap().kind, CompletionKind::Variable);
        assert_eq!(label("Ci").unwrap().kind, CompletionKind::Global);
        assert!(label("L").is_none(), "L is a light shader's global");
        assert!(label("noise").unwrap().detail.contains("noise("));
        let early = a.completions(at("uniform float"));
        assert!(!early.iter().any(|x| x.label == "r"));
        assert!(noise_method_context("  float n = noise(\"per"));
        assert!(noise_method_context("snoise ( \""));
        assert!(!noise_method_context("printf(\"per"));
        assert!(!noise_method_context("noise(\"a b"));
    }

    #[test]
    fn outline_lists_items_with_their_parameters() {
        let a = analysis();
        let o = a.outline();
        let names: Vec<_> = o.iter().map(|(s, _)| s.name.as_str()).collect();
        assert_eq!(names, ["twice", "wood"]);
        let wood: Vec<_> = o[1].1.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(wood, ["Kd", "Ct"]);
    }

    #[test]
    fn header_files_are_not_asked_for_a_shader() {
        let a = analyze(
            "/tmp/lib.h",
            "float f(float x) { return x +; }\n",
            &CompileOptions::default(),
            &FsResolver::default(),
        );
        assert_eq!(a.diagnostics.len(), 1, "{:?}", a.diagnostics);
        let a = analyze(
            "/tmp/lib.h",
            "float f(float x) { return x; }\n",
            &CompileOptions::default(),
            &FsResolver::default(),
        );
        assert!(a.diagnostics.is_empty(), "{:?}", a.diagnostics);
    }
}

#[cfg(test)]
mod grammar_tests {
    /// The editor grammar highlights every built-in of the registry (so a
    /// new built-in without highlighting fails here).
    #[test]
    fn textmate_grammar_names_every_builtin() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../editors/vscode/syntaxes/rsl.tmLanguage.json"
        );
        let grammar: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let rule = grammar["patterns"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["name"] == "support.function.builtin.rsl")
            .expect("a built-in rule");
        let pattern = rule["match"].as_str().unwrap();
        let alternatives: std::collections::HashSet<&str> = pattern
            .trim_start_matches("\\b(")
            .split(')')
            .next()
            .unwrap()
            .split('|')
            .collect();
        for name in salt_compiler::lower::builtin_names() {
            assert!(alternatives.contains(name), "{name} is not highlighted");
        }
    }
}
