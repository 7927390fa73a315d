//! salt-compiler: RenderMan Shading Language source to Salt IR.
//!
//! Data flows one way: [`preprocess`] (tokens with original spans) ->
//! [`parse`] (AST) -> [`lower`] (name resolution, types, RSL's rules, and
//! lowering to the [`ir`] in one pass) -> backends in `salt-runtime`.
//! Every user-facing error is a [`diag::Diagnostic`]; the compiler never
//! panics on user input.

pub mod api;
pub mod ast;
pub mod backend;
pub mod diag;
pub mod format;
pub mod ir;
pub mod lexer;
pub mod linalg;
pub mod lower;
pub mod model;
pub mod parse;
pub mod preprocess;
pub mod source;
pub mod stdlib;
pub mod stop;

use diag::{Diagnostics, SourceMap};
use preprocess::{Directives, IncludeResolver, Preprocessor, SearchPath};
use std::path::{Path, PathBuf};

pub use api::{CompileError, CompiledShader};
pub use lower::{LightSpec, LowerOptions, ParamInfo, ParamValue};

/// Everything one compilation is given besides the source text.
#[derive(Clone, Debug, Default)]
pub struct CompileOptions {
    /// `-D NAME[=VALUE]`.
    pub defines: Vec<String>,
    /// `-I DIR`, searched after the shader's own folder.
    pub include_dirs: Vec<PathBuf>,
    /// Which shader of the file to compile (default: the first).
    pub shader: Option<String>,
    pub lower: LowerOptions,
}

/// The outcome of a compilation: always the sources and diagnostics; the
/// AST and kernel when the phases got that far.
pub struct Compilation {
    pub sources: SourceMap,
    pub diagnostics: Diagnostics,
    pub ast: Option<ast::Program>,
    pub shader: Option<lower::Lowered>,
}

impl Compilation {
    /// Whether the shader compiled without errors.
    pub fn ok(&self) -> bool {
        !self.diagnostics.has_errors() && self.shader.is_some()
    }

    pub fn render_diagnostics(&self) -> String {
        self.diagnostics.render(&self.sources)
    }
}

/// Compiles source text; `path` names the file for diagnostics and the
/// `#include` search (its folder is searched first).
pub fn compile_source(path: &str, text: &str, opts: &CompileOptions) -> Compilation {
    let resolver = SearchPath::files(opts.include_dirs.clone());
    compile_with(path, text, opts, &resolver)
}

/// [`compile_source`] with a caller-supplied include resolver.
pub fn compile_with(
    path: &str,
    text: &str,
    opts: &CompileOptions,
    resolver: &dyn IncludeResolver,
) -> Compilation {
    let mut sources = SourceMap::new();
    let parsed = parse_shader(&mut sources, path, text, opts, resolver);
    let mut diagnostics = parsed.diagnostics;
    let Some(program) = parsed.program else {
        return Compilation {
            sources,
            diagnostics,
            ast: None,
            shader: None,
        };
    };
    let lowering = lower::lower_program(&program, &opts.lower, opts.shader.as_deref());
    diagnostics.extend(lowering.diagnostics);
    Compilation {
        sources,
        diagnostics,
        ast: Some(program),
        shader: lowering.shader,
    }
}

/// A shader file preprocessed and parsed: the program (`None` after an
/// error), the diagnostics and what the preprocessor did.
pub struct Parsed {
    pub program: Option<ast::Program>,
    pub diagnostics: Diagnostics,
    pub directives: Directives,
}

/// Preprocesses and parses one shader file into `sources`, with the
/// prelude's functions before the file's (the input of
/// [`lower::lower_network`], which connects several files).
pub fn parse_shader(
    sources: &mut SourceMap,
    path: &str,
    text: &str,
    opts: &CompileOptions,
    resolver: &dyn IncludeResolver,
) -> Parsed {
    let file = sources.add(path, text);
    let dir = Path::new(path).parent().map(Path::to_path_buf);
    let mut pp = Preprocessor::new(sources, resolver);
    for d in &opts.defines {
        pp.define(d);
    }
    let pre = pp.run(file, dir.as_deref());
    let mut parsed = Parsed {
        program: None,
        diagnostics: pre.diagnostics,
        directives: pre.directives,
    };
    if parsed.diagnostics.has_errors() {
        return parsed;
    }
    let mut program = match parse::parse_program(&pre.tokens) {
        Ok(p) => p,
        Err(d) => {
            parsed.diagnostics.extend(d);
            return parsed;
        }
    };
    let prelude = prelude_items(sources, resolver);
    parsed.diagnostics.extend(prelude.1);
    let user = std::mem::take(&mut program.items);
    program.items = prelude.0;
    program.items.extend(user);
    parsed.program = Some(program);
    parsed
}

/// Parses the stdlib prelude (its functions precede the user's, so the
/// user's shadow them).
fn prelude_items(
    sources: &mut SourceMap,
    resolver: &dyn IncludeResolver,
) -> (Vec<ast::Item>, Diagnostics) {
    let file = sources.add("<stdlib/prelude.sl>", stdlib::PRELUDE);
    let pre = Preprocessor::new(sources, resolver).run(file, None);
    let mut diags = pre.diagnostics;
    match parse::parse_program(&pre.tokens) {
        Ok(p) => (p.items, diags),
        Err(d) => {
            diags.extend(d);
            (Vec::new(), diags)
        }
    }
}
pub mod noise;
