//! The compiler's semantic model of a file, for the tools around it (the
//! language server, the playground), as rust-analyzer's `hir` is for its
//! `ide` layer: every declaration and the scope it is visible in, what
//! each name written in the file was resolved to, the preprocessor's
//! macros and includes, the file's shaders with their parameters, and the
//! diagnostics (each with its stable [`crate::diag::Code`]).
//!
//! Resolution is the lowerer's own: [`Use`]s are recorded as it resolves
//! names (an overload chosen by its arguments' types, an `extern` followed
//! to the caller's variable or the global), so a tool shows what the
//! compiler compiled. Where the lowerer did not reach a place (a name
//! being typed, code an error kept it from), [`Analysis::meaning`] falls
//! back on the scopes with RSL's rule: the nearest declaration before the
//! place in an enclosing block, the item's parameters, the functions, then
//! the shader type's globals and the built-ins.

use crate::ast::{self, Detail, Item, Param, ShaderKind, Stmt};
use crate::diag::{Code, Diagnostic, FileId, SourceMap, Span};
use crate::lower::{builtin_doc, globals, ParamInfo};
use crate::preprocess::{Directives, IncludeResolver, IncludeSite};
use crate::CompileOptions;

/// What a name written in the source means.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Meaning {
    /// A declaration in the sources, by the span of its name.
    Declared(Span),
    /// A global variable of the shader type (`P`, `Ci`, or an
    /// `illuminance` loop's `L` and `Cl`).
    Global(String),
    /// A built-in function.
    Builtin(String),
    /// A macro, by its index in [`Directives::macros`] (the
    /// preprocessor's meaning; the lowerer never sees macro names).
    Macro(usize),
}

/// A name written at `span` and what it means.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Use {
    pub span: Span,
    pub meaning: Meaning,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeclKind {
    Shader(ShaderKind),
    Function,
    Param,
    Local,
}

/// One declaration.
#[derive(Clone, Debug)]
pub struct Decl {
    pub name: String,
    /// Its name where it is declared.
    pub span: Span,
    pub kind: DeclKind,
    /// The declaration as RSL writes it (`output varying color Ct = 0`,
    /// `float twice(float x)`).
    pub detail: String,
    /// The scope it is visible in (from its declaration on, for a local or
    /// a nested function); `None` for a top-level shader or function,
    /// visible everywhere.
    pub scope: Option<usize>,
}

/// Where names are declared: a shader or function (its parameters and
/// body) or a `{ }` block.
#[derive(Clone, Copy, Debug)]
pub struct Scope {
    pub span: Span,
    pub parent: Option<usize>,
    /// The shader or function whose own scope this is (`None`: a block).
    pub item: Option<usize>,
    /// The shader type, for a shader's own scope.
    pub shader: Option<ShaderKind>,
}

/// A shader the file defines.
#[derive(Clone, Debug)]
pub struct Shader {
    pub name: String,
    pub kind: ShaderKind,
    /// Its name.
    pub span: Span,
    /// As the lowerer declared them (empty where lowering was stopped).
    pub params: Vec<ParamInfo>,
}

/// The semantic model of one file and what it includes.
#[derive(Clone, Debug, Default)]
pub struct Model {
    /// In the order of the source, each scope's declarations after it.
    pub decls: Vec<Decl>,
    /// Each scope after its parent.
    pub scopes: Vec<Scope>,
    /// Sorted by place.
    pub uses: Vec<Use>,
    pub directives: Directives,
    /// In the file's order; a compilation without a shader name compiles
    /// the first.
    pub shaders: Vec<Shader>,
}

/// A file's diagnostics and model, with the sources they point into.
pub struct Analysis {
    pub sources: SourceMap,
    /// The analyzed file in `sources`.
    pub file: FileId,
    /// Of every shader of the file (a file without one, a header, has its
    /// functions checked and is not asked for a shader).
    pub diagnostics: Vec<Diagnostic>,
    pub model: Model,
    /// Whether the file parsed (else the model holds the directives only).
    pub parsed: bool,
}

/// Preprocesses and parses `text` as the file at `path` once and lowers
/// every shader it defines, recording what the tools ask about it.
pub fn analyze(
    path: &str,
    text: &str,
    opts: &CompileOptions,
    resolver: &dyn IncludeResolver,
) -> Analysis {
    let mut sources = SourceMap::new();
    let parsed = crate::parse_shader(&mut sources, path, text, opts, resolver);
    let file = sources.find(path).unwrap_or_default();
    let mut diagnostics = parsed.diagnostics.list;
    let mut model = Model {
        directives: parsed.directives,
        ..Model::default()
    };
    let Some(program) = parsed.program else {
        return Analysis {
            sources,
            file,
            diagnostics,
            model,
            parsed: false,
        };
    };
    let names: Vec<&str> = program
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Shader(s) => Some(s.name.name.as_str()),
            Item::Function(_) => None,
        })
        .collect();
    let mut uses = Vec::new();
    let mut merge = |lowering: crate::lower::Lowering, diagnostics: &mut Vec<Diagnostic>| {
        for d in lowering.diagnostics.list {
            // A header's functions are checked where a shader calls them.
            let headerless = names.is_empty() && d.code == Code::NoShader;
            if !headerless && !diagnostics.contains(&d) {
                diagnostics.push(d);
            }
        }
        uses.extend(lowering.uses);
        lowering.shader
    };
    // The shader a compilation chooses first (with its warning about the
    // others), then each other one.
    let first = merge(
        crate::lower::lower_program(&program, &opts.lower, opts.shader.as_deref()),
        &mut diagnostics,
    );
    let mut lowered = vec![first];
    for name in names.iter() {
        if lowered.iter().flatten().any(|l| l.name == *name) {
            continue;
        }
        let l = crate::lower::lower_program(&program, &opts.lower, Some(name));
        lowered.push(merge(l, &mut diagnostics));
    }
    uses.sort_by_key(|u: &Use| u.span);
    uses.dedup_by_key(|u| u.span);
    model.uses = uses;
    model.index(&program, &sources);
    for s in &mut model.shaders {
        if let Some(l) = lowered.iter().flatten().find(|l| l.name == s.name) {
            s.params = l.params.clone();
        }
    }
    Analysis {
        sources,
        file,
        diagnostics,
        model,
        parsed: true,
    }
}

impl Model {
    /// Declarations, scopes and shaders of a parsed program.
    fn index(&mut self, program: &ast::Program, sources: &SourceMap) {
        for item in &program.items {
            match item {
                Item::Shader(s) => {
                    self.shaders.push(Shader {
                        name: s.name.name.clone(),
                        kind: s.kind,
                        span: s.name.span,
                        params: Vec::new(),
                    });
                    let head = (DeclKind::Shader(s.kind), s.kind.name(), &s.name, s.span);
                    self.item(head, &s.params, &s.body, None, sources);
                }
                Item::Function(f) => {
                    let head = (DeclKind::Function, f.ret.name(), &f.name, f.span);
                    self.item(head, &f.params, &f.body, None, sources);
                }
            }
        }
    }

    /// A shader or function (`head`: its kind, the word before its name,
    /// the name and the whole definition), declared in scope `outer`.
    fn item(
        &mut self,
        (kind, word, name, span): (DeclKind, &str, &ast::Ident, Span),
        params: &[Param],
        body: &[Stmt],
        outer: Option<usize>,
        sources: &SourceMap,
    ) {
        let decl = self.decls.len();
        self.decls.push(Decl {
            name: name.name.clone(),
            span: name.span,
            kind,
            detail: format!("{word} {}({})", name.name, params_text(params, sources)),
            scope: outer,
        });
        let scope = self.scope(Scope {
            span,
            parent: outer,
            item: Some(decl),
            shader: match kind {
                DeclKind::Shader(k) => Some(k),
                DeclKind::Function | DeclKind::Param | DeclKind::Local => None,
            },
        });
        for p in params {
            self.decls.push(Decl {
                name: p.name.name.clone(),
                span: p.name.span,
                kind: DeclKind::Param,
                detail: param_text(p, sources),
                scope: Some(scope),
            });
        }
        self.stmts(body, scope, sources);
    }

    fn scope(&mut self, s: Scope) -> usize {
        self.scopes.push(s);
        self.scopes.len() - 1
    }

    fn stmts(&mut self, stmts: &[Stmt], scope: usize, sources: &SourceMap) {
        for s in stmts {
            self.stmt(s, scope, sources);
        }
    }

    fn stmt(&mut self, stmt: &Stmt, scope: usize, sources: &SourceMap) {
        match stmt {
            Stmt::Decl {
                external,
                detail,
                ty,
                vars,
                ..
            } => {
                for v in vars {
                    let mut text = String::new();
                    if *external {
                        text.push_str("extern ");
                    }
                    if let Some(d) = detail {
                        text.push_str(detail_word(*d));
                        text.push(' ');
                    }
                    text.push_str(ty.name());
                    text.push(' ');
                    text.push_str(&v.name.name);
                    if v.array.is_some() {
                        text.push_str("[]");
                    }
                    self.decls.push(Decl {
                        name: v.name.name.clone(),
                        span: v.name.span,
                        kind: DeclKind::Local,
                        detail: text,
                        scope: Some(scope),
                    });
                }
            }
            Stmt::If {
                arms, otherwise, ..
            } => {
                for (_, body) in arms {
                    self.stmt(body, scope, sources);
                }
                if let Some(o) = otherwise {
                    self.stmt(o, scope, sources);
                }
            }
            Stmt::While { body, .. } | Stmt::For { body, .. } | Stmt::LightLoop { body, .. } => {
                self.stmt(body, scope, sources)
            }
            Stmt::Block { body, span } => {
                let inner = self.scope(Scope {
                    span: *span,
                    parent: Some(scope),
                    item: None,
                    shader: None,
                });
                self.stmts(body, inner, sources);
            }
            Stmt::Function(f) => {
                let head = (DeclKind::Function, f.ret.name(), &f.name, f.span);
                self.item(head, &f.params, &f.body, Some(scope), sources)
            }
            Stmt::Expr(_)
            | Stmt::Break { .. }
            | Stmt::Continue { .. }
            | Stmt::Return { .. }
            | Stmt::Empty => {}
        }
    }

    /// The innermost scope around `offset` of `file`.
    pub fn scope_at(&self, file: FileId, offset: u32) -> Option<usize> {
        // Scopes nest, each after its parent, so the last that holds the
        // place is the innermost.
        self.scopes
            .iter()
            .rposition(|s| contains(s.span, file, offset))
    }

    /// The shader type of the shader around `offset`.
    pub fn shader_kind_at(&self, file: FileId, offset: u32) -> Option<ShaderKind> {
        let mut at = self.scope_at(file, offset);
        while let Some(i) = at {
            if let Some(k) = self.scopes[i].shader {
                return Some(k);
            }
            at = self.scopes[i].parent;
        }
        None
    }

    /// Declarations visible at `offset`, nearest first: those of the
    /// enclosing scopes declared before it (parameters throughout their
    /// item), then the top-level shaders and functions.
    pub fn visible_at(&self, file: FileId, offset: u32) -> Vec<&Decl> {
        let mut chain = Vec::new();
        let mut at = self.scope_at(file, offset);
        while let Some(i) = at {
            chain.push(i);
            at = self.scopes[i].parent;
        }
        let mut out: Vec<(usize, &Decl)> = self
            .decls
            .iter()
            .filter_map(|d| {
                let depth = chain.iter().position(|&c| Some(c) == d.scope)?;
                let declared_before = match d.kind {
                    DeclKind::Param => true,
                    DeclKind::Local | DeclKind::Function | DeclKind::Shader(_) => {
                        d.span.file != file || d.span.start <= offset
                    }
                };
                declared_before.then_some((depth, d))
            })
            .collect();
        out.sort_by_key(|(depth, d)| (*depth, std::cmp::Reverse(d.span.start)));
        let mut visible: Vec<&Decl> = out.into_iter().map(|(_, d)| d).collect();
        visible.extend(self.decls.iter().filter(|d| d.scope.is_none()));
        visible
    }

    /// The declaration whose name is at `span`.
    pub fn decl(&self, span: Span) -> Option<&Decl> {
        self.decls.iter().find(|d| d.span == span)
    }

    /// The recorded use around `offset`.
    pub fn use_at(&self, file: FileId, offset: u32) -> Option<&Use> {
        let i = self
            .uses
            .partition_point(|u| (u.span.file, u.span.start) <= (file, offset));
        self.uses[..i]
            .iter()
            .rev()
            .take_while(|u| u.span.file == file)
            .find(|u| contains(u.span, file, offset) || u.span.end == offset)
    }

    /// The `#include` line around `offset`.
    pub fn include_at(&self, file: FileId, offset: u32) -> Option<&IncludeSite> {
        self.directives.includes.iter().find(|i| {
            contains(i.span, file, offset) || (i.span.file == file && i.span.end == offset)
        })
    }

    /// The file's own shaders and functions, each with its parameters.
    pub fn outline(&self, file: FileId) -> Vec<(&Decl, Vec<&Decl>)> {
        self.scopes
            .iter()
            .enumerate()
            .filter_map(|(i, s)| {
                let item = &self.decls[s.item?];
                let top = item.scope.is_none() && item.span.file == file;
                top.then(|| {
                    let params = self
                        .decls
                        .iter()
                        .filter(|d| d.kind == DeclKind::Param && d.scope == Some(i))
                        .collect();
                    (item, params)
                })
            })
            .collect()
    }
}

impl Analysis {
    /// What `name`, written around `offset` of the analyzed file, means:
    /// a macro expanded there, the lowerer's resolution of that place, or
    /// else by the scopes (see the module's documentation), and last a
    /// macro of that name.
    pub fn meaning(&self, name: &str, offset: u32) -> Option<Meaning> {
        let file = self.file;
        let m = &self.model;
        let macros = &m.directives.macros;
        let expanded = m
            .directives
            .expansions
            .iter()
            .find(|e| e.span.file == file && e.span.start <= offset && offset <= e.span.end);
        if let Some(e) = expanded.filter(|e| macros.get(e.def).is_some_and(|d| d.name == name)) {
            return Some(Meaning::Macro(e.def));
        }
        if let Some(u) = m
            .use_at(file, offset)
            .filter(|u| self.sources.snippet(u.span) == name)
        {
            return Some(u.meaning.clone());
        }
        if let Some(d) = m
            .visible_at(file, offset)
            .into_iter()
            .find(|d| d.name == name)
        {
            return Some(Meaning::Declared(d.span));
        }
        let is_global = match m.shader_kind_at(file, offset) {
            Some(k) => globals::lookup(k, name).is_some(),
            None => globals::exists_elsewhere(name),
        };
        if is_global {
            return Some(Meaning::Global(name.to_string()));
        }
        if builtin_doc(name).is_some() {
            return Some(Meaning::Builtin(name.to_string()));
        }
        macros
            .iter()
            .rposition(|d| d.name == name)
            .map(Meaning::Macro)
    }
}

fn contains(span: Span, file: FileId, offset: u32) -> bool {
    span.file == file && span.start <= offset && offset < span.end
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
        s.push_str(detail_word(d));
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

fn detail_word(d: Detail) -> &'static str {
    match d {
        Detail::Uniform => "uniform",
        Detail::Varying => "varying",
    }
}
