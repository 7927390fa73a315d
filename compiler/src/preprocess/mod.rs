//! The C-style preprocessor RenderMan shaders rely on: `#include`,
//! `#define` (object-like and function-like, with `#` and `##`), `#undef`,
//! `#if/#ifdef/#ifndef/#elif/#else/#endif` with integer expressions and
//! `defined()`, `#error`; `#pragma` and `#line` are ignored.
//!
//! Hand-written because every token must keep the span of the file it came
//! from: tokens substituted from a macro body carry the span of the macro's
//! invocation (where the user wrote it), tokens from macro arguments keep
//! their own. The crates on offer expand text and lose that mapping.
//!
//! Expansion follows cpp's hide-set rule (a macro is not re-expanded inside
//! its own expansion). A macro name that reaches its own hide set is reported
//! as an error: in shader code it is always a mistake (`#define A B`,
//! `#define B A`), and silently leaving the name behind produces a confusing
//! "unknown identifier" later.

mod condition;
mod search;

pub use search::{IncludeResolver, Reach, SearchPath};

use crate::diag::Code;
use crate::diag::{Diagnostic, Diagnostics, FileId, SourceMap, Span};
use crate::lexer::{lex, Token};
use crate::source::SourceError;
use std::collections::{HashMap, VecDeque};
use std::path::Path;

/// A token after preprocessing, with the span in its original file.
#[derive(Clone, Debug, PartialEq)]
pub struct PToken {
    pub tok: Token,
    pub span: Span,
}

#[derive(Clone, Debug)]
struct Macro {
    params: Option<Vec<String>>,
    body: Vec<PToken>,
    /// Its entry in [`Directives::macros`].
    def: usize,
}

/// What the preprocessor did, for tools (hover, go-to-definition): each
/// `#define` it ran, each macro name it expanded and each `#include`. Only
/// what the active branches of `#if` hold is here.
#[derive(Clone, Debug, Default)]
pub struct Directives {
    pub macros: Vec<MacroDef>,
    /// Where a macro name was written and expanded, once per place.
    pub expansions: Vec<Expansion>,
    pub includes: Vec<IncludeSite>,
}

/// One `#define` (or `-D`).
#[derive(Clone, Debug, PartialEq)]
pub struct MacroDef {
    pub name: String,
    /// The name in the `#define` line (for `-D`, its value in the
    /// `<command line -DNAME>` source).
    pub span: Span,
    /// The definition as written: `#define SQ(x) ((x)*(x))`.
    pub text: String,
}

/// A macro name in the source that was expanded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Expansion {
    pub span: Span,
    /// Index into [`Directives::macros`].
    pub def: usize,
}

/// One `#include` line.
#[derive(Clone, Debug, PartialEq)]
pub struct IncludeSite {
    /// The whole directive, `#` to the end of the name.
    pub span: Span,
    pub name: String,
    /// The file it read, as diagnostics name it (`<stdlib/noises.h>` for
    /// a stdlib header); `None` where it was not found or not read.
    pub file: Option<String>,
}

/// The preprocessor's output: tokens for the parser, its diagnostics and
/// what it did.
pub struct Preprocessed {
    pub tokens: Vec<PToken>,
    pub diagnostics: Diagnostics,
    pub directives: Directives,
}

struct Cond {
    /// Tokens in the current branch are kept.
    active: bool,
    /// Some branch of this group was taken already.
    taken: bool,
    parent_active: bool,
    else_seen: bool,
    span: Span,
}

/// A token on the expansion work list with its hide set (macro names that
/// produced it).
#[derive(Clone)]
struct HToken {
    tok: PToken,
    hide: Vec<u32>,
}

const MAX_INCLUDE_DEPTH: usize = 64;
const MAX_EXPANDED_TOKENS: usize = 2_000_000;

pub struct Preprocessor<'a> {
    sources: &'a mut SourceMap,
    resolver: &'a dyn IncludeResolver,
    macros: HashMap<String, Macro>,
    macro_ids: HashMap<String, u32>,
    pub diags: Diagnostics,
    out: Vec<PToken>,
    depth: usize,
    expanded: usize,
    /// Nesting of macro-argument pre-expansion.
    arg_depth: u32,
    /// Set once the token limit is reported.
    too_many_tokens: bool,
    directives: Directives,
    /// The places already in `directives.expansions`.
    expanded_at: std::collections::HashSet<Span>,
}

impl<'a> Preprocessor<'a> {
    pub fn new(sources: &'a mut SourceMap, resolver: &'a dyn IncludeResolver) -> Preprocessor<'a> {
        Preprocessor {
            sources,
            resolver,
            macros: HashMap::new(),
            macro_ids: HashMap::new(),
            diags: Diagnostics::default(),
            out: Vec::new(),
            depth: 0,
            expanded: 0,
            arg_depth: 0,
            too_many_tokens: false,
            directives: Directives::default(),
            expanded_at: Default::default(),
        }
    }

    /// Defines `NAME` or `NAME=VALUE` as `-D` does (VALUE defaults to 1).
    pub fn define(&mut self, def: &str) {
        let (name, value) = match def.split_once('=') {
            Some((n, v)) => (n.trim().to_string(), v.to_string()),
            None => (def.trim().to_string(), "1".to_string()),
        };
        let file = self
            .sources
            .add(format!("<command line -D{name}>"), value.clone());
        let body = lex(&value)
            .into_iter()
            .filter(|(t, _, _)| *t != Token::Newline)
            .map(|(tok, s, e)| PToken {
                tok,
                span: Span::new(file, s, e),
            })
            .collect();
        let def = self.record_macro(MacroDef {
            text: format!("-D{name}={value}"),
            span: Span::new(file, 0, value.len()),
            name: name.clone(),
        });
        self.macros.insert(
            name,
            Macro {
                params: None,
                body,
                def,
            },
        );
    }

    fn record_macro(&mut self, def: MacroDef) -> usize {
        self.directives.macros.push(def);
        self.directives.macros.len() - 1
    }

    /// Preprocesses one file already in the source map.
    pub fn run(mut self, file: FileId, dir: Option<&Path>) -> Preprocessed {
        self.process_file(file, dir);
        Preprocessed {
            tokens: self.out,
            diagnostics: self.diags,
            directives: self.directives,
        }
    }

    fn error(&mut self, code: Code, span: Span, msg: impl Into<String>) -> &mut Diagnostic {
        self.diags.report(Diagnostic::error(code, span, msg))
    }

    fn process_file(&mut self, file: FileId, dir: Option<&Path>) {
        let text = self.sources.text(file).to_string();
        let toks: Vec<PToken> = lex(&text)
            .into_iter()
            .map(|(tok, s, e)| PToken {
                tok,
                span: Span::new(file, s, e),
            })
            .collect();
        let mut conds: Vec<Cond> = Vec::new();
        let mut pending: Vec<PToken> = Vec::new();
        let mut i = 0;
        let mut at_line_start = true;
        while i < toks.len() {
            let t = &toks[i];
            if t.tok == Token::Newline {
                at_line_start = true;
                i += 1;
                continue;
            }
            if at_line_start && t.tok == Token::Hash {
                // A directive: the tokens up to the end of the line.
                let start = i;
                let mut end = i + 1;
                while end < toks.len() && toks[end].tok != Token::Newline {
                    end += 1;
                }
                let line: Vec<PToken> = toks[start + 1..end].to_vec();
                let active = conds.last().is_none_or(|c| c.active);
                if active && !pending.is_empty() {
                    let run = std::mem::take(&mut pending);
                    self.expand_into_output(run);
                }
                self.directive(&toks[start], &line, &mut conds, dir, &text);
                i = end;
                continue;
            }
            at_line_start = false;
            if conds.last().is_none_or(|c| c.active) {
                match &t.tok {
                    Token::UnterminatedComment => {
                        let d = self.error(Code::Unterminated, t.span, "unterminated comment");
                        d.label = "this comment is never closed".into();
                        d.notes.push("help: close it with `*/`".into());
                    }
                    Token::UnterminatedString => {
                        self.error(Code::Unterminated, t.span, "unterminated string literal")
                            .label = "missing closing `\"`".into();
                    }
                    Token::Unknown(c) => {
                        let msg = format!("unexpected character `{}`", c.escape_default());
                        self.error(Code::UnexpectedCharacter, t.span, msg);
                    }
                    _ => pending.push(t.clone()),
                }
            }
            i += 1;
        }
        if !pending.is_empty() {
            self.expand_into_output(pending);
        }
        for c in conds {
            self.error(
                Code::Directive,
                c.span,
                "unterminated conditional directive",
            )
            .label = "this `#if` has no `#endif`".into();
        }
    }

    fn directive(
        &mut self,
        hash: &PToken,
        line: &[PToken],
        conds: &mut Vec<Cond>,
        dir: Option<&Path>,
        text: &str,
    ) {
        let Some(first) = line.first() else { return }; // `#` alone: null directive
        let name = first.tok.word().unwrap_or_default();
        let active = conds.last().is_none_or(|c| c.active);
        let span = hash
            .span
            .to(line.last().map(|t| t.span).unwrap_or(hash.span));
        match name.as_str() {
            "ifdef" | "ifndef" => {
                let defined = match line.get(1).and_then(|t| t.tok.word()) {
                    Some(n) => self.macros.contains_key(&n),
                    None => {
                        if active {
                            self.error(
                                Code::Directive,
                                first.span,
                                format!("`#{name}` needs a macro name"),
                            );
                        }
                        false
                    }
                };
                let v = if name == "ifdef" { defined } else { !defined };
                conds.push(Cond {
                    active: active && v,
                    taken: v,
                    parent_active: active,
                    else_seen: false,
                    span,
                });
            }
            "if" => {
                let v = active && self.eval_condition(&line[1..], first.span);
                conds.push(Cond {
                    active: v,
                    taken: v,
                    parent_active: active,
                    else_seen: false,
                    span,
                });
            }
            "elif" => {
                let Some(c) = conds.last() else {
                    self.error(Code::Directive, first.span, "`#elif` without `#if`");
                    return;
                };
                if c.else_seen {
                    self.error(Code::Directive, first.span, "`#elif` after `#else`");
                }
                let (parent, taken) = (c.parent_active, c.taken);
                let v = parent && !taken && self.eval_condition(&line[1..], first.span);
                let c = conds.last_mut().expect("checked");
                c.active = v;
                c.taken |= v;
            }
            "else" => match conds.last_mut() {
                Some(c) => {
                    if c.else_seen {
                        let s = first.span;
                        self.error(Code::Directive, s, "second `#else` in one conditional");
                        return;
                    }
                    c.else_seen = true;
                    c.active = c.parent_active && !c.taken;
                    c.taken = true;
                }
                None => {
                    self.error(Code::Directive, first.span, "`#else` without `#if`");
                }
            },
            "endif" => {
                if conds.pop().is_none() {
                    self.error(Code::Directive, first.span, "`#endif` without `#if`");
                }
            }
            _ if !active => {}
            "define" => self.define_directive(first, &line[1..], text),
            "undef" => {
                if let Some(n) = line.get(1).and_then(|t| t.tok.word()) {
                    self.macros.remove(&n);
                } else {
                    self.error(Code::Directive, first.span, "`#undef` needs a macro name");
                }
            }
            "include" => self.include(first, &line[1..], span, dir, text),
            "pragma" | "line" | "ident" => {}
            "error" => {
                let msg = line_text(text, &line[1..]);
                self.error(Code::UserError, span, format!("#error {msg}"));
            }
            "warning" => {
                let msg = line_text(text, &line[1..]);
                self.diags.push(Diagnostic::warning(
                    Code::UserWarning,
                    span,
                    format!("#warning {msg}"),
                ));
            }
            _ => {
                self.error(Code::Directive, first.span, format!("unknown preprocessor directive `#{name}`")).notes.push(
                    "help: Salt knows #include #define #undef #if #ifdef #ifndef #elif #else #endif #error #pragma"
                        .into(),
                );
            }
        }
    }

    fn define_directive(&mut self, define: &PToken, rest: &[PToken], text: &str) {
        let Some(name_tok) = rest.first() else {
            self.error(Code::Directive, define.span, "`#define` needs a macro name");
            return;
        };
        let Some(name) = name_tok.tok.word() else {
            self.error(
                Code::Directive,
                name_tok.span,
                "macro names must be identifiers",
            );
            return;
        };
        let mut body_start = 1;
        let mut params = None;
        if let Some(lp) = rest.get(1) {
            if lp.tok == Token::LParen && lp.span.start == name_tok.span.end {
                // Function-like: parameters up to `)`.
                let mut ps = Vec::new();
                let mut j = 2;
                let mut ok = false;
                while j < rest.len() {
                    match &rest[j].tok {
                        Token::RParen => {
                            ok = true;
                            j += 1;
                            break;
                        }
                        Token::Comma => {}
                        t => match t.word() {
                            Some(p) => ps.push(p),
                            None => {
                                self.error(
                                    Code::Directive,
                                    rest[j].span,
                                    "expected a macro parameter name",
                                );
                                return;
                            }
                        },
                    }
                    j += 1;
                }
                if !ok {
                    self.error(
                        Code::Directive,
                        lp.span,
                        "unclosed parameter list in `#define`",
                    );
                    return;
                }
                params = Some(ps);
                body_start = j;
            }
        }
        let body = rest[body_start..].to_vec();
        let def = self.record_macro(MacroDef {
            text: format!("#define {}", line_text(text, rest)),
            span: name_tok.span,
            name: name.clone(),
        });
        self.macros.insert(name, Macro { params, body, def });
    }

    /// `#include` (`line`: the whole directive).
    fn include(
        &mut self,
        directive: &PToken,
        rest: &[PToken],
        line: Span,
        dir: Option<&Path>,
        text: &str,
    ) {
        let (name, span) = match rest.first() {
            Some(PToken {
                tok: Token::Str(s),
                span,
            }) => (s.clone(), *span),
            Some(t) if t.tok == Token::Lt => {
                let close = rest.iter().position(|t| t.tok == Token::Gt);
                match close {
                    Some(c) if c > 1 => {
                        let s = rest[1].span.to(rest[c - 1].span);
                        (
                            text[s.start as usize..s.end as usize].to_string(),
                            rest[0].span.to(rest[c].span),
                        )
                    }
                    _ => {
                        self.error(
                            Code::Include,
                            t.span,
                            "expected `>` to close the include name",
                        );
                        return;
                    }
                }
            }
            _ => {
                self.error(
                    Code::Include,
                    directive.span,
                    "`#include` expects \"file\" or <file>",
                );
                return;
            }
        };
        if self.depth >= MAX_INCLUDE_DEPTH {
            self.error(Code::Include, span, "#include nested too deeply")
                .notes
                .push(format!(
                    "help: more than {MAX_INCLUDE_DEPTH} levels; does this file include itself?"
                ));
            return;
        }
        let site = self.directives.includes.len();
        self.directives.includes.push(IncludeSite {
            span: line,
            name: name.clone(),
            file: None,
        });
        match self.resolver.resolve(&name, dir) {
            Ok((shown, body)) => {
                self.directives.includes[site].file = Some(shown.clone());
                let file = match self.sources.find(&shown) {
                    Some(f) => f,
                    None => {
                        let latin1 = body.latin1_warning(Path::new(&shown));
                        let at = body.latin1_from;
                        let f = self.sources.add(shown.clone(), body.text);
                        if let (Some(message), Some(at)) = (latin1, at) {
                            let end = self.sources.text(f)[at..]
                                .chars()
                                .next()
                                .map_or(at, |c| at + c.len_utf8());
                            let d =
                                Diagnostic::warning(Code::Lenient, Span::new(f, at, end), message)
                                    .with_label("not UTF-8");
                            self.diags.report(d);
                        }
                        f
                    }
                };
                let sub_dir = Path::new(&shown).parent().map(Path::to_path_buf);
                self.depth += 1;
                self.process_file(file, sub_dir.as_deref().filter(|_| !shown.starts_with('<')));
                self.depth -= 1;
            }
            Err(SourceError::NotFound(_)) => {
                let searched = self.resolver.searched(dir).join(", ");
                let d = self.error(
                    Code::Include,
                    span,
                    format!("cannot find include file `{name}`"),
                );
                d.label = "not found".into();
                d.notes.push(format!("searched: {searched}"));
            }
            Err(e) => {
                let d = self.error(Code::Include, span, format!("#include \"{name}\": {e}"));
                d.label = "included here".into();
            }
        }
    }

    fn eval_condition(&mut self, toks: &[PToken], at: Span) -> bool {
        // `defined X` and `defined(X)` are resolved before macro expansion.
        let mut resolved = Vec::new();
        let mut i = 0;
        while i < toks.len() {
            if toks[i].tok == Token::Ident("defined".into()) {
                let (name, adv) = match (toks.get(i + 1), toks.get(i + 2), toks.get(i + 3)) {
                    (Some(l), Some(n), Some(r))
                        if l.tok == Token::LParen && r.tok == Token::RParen =>
                    {
                        (n.tok.word(), 4)
                    }
                    (Some(n), _, _) => (n.tok.word(), 2),
                    _ => (None, 1),
                };
                let Some(name) = name else {
                    self.error(
                        Code::Directive,
                        toks[i].span,
                        "`defined` needs a macro name",
                    );
                    return false;
                };
                let v = if self.macros.contains_key(&name) {
                    1.0
                } else {
                    0.0
                };
                resolved.push(PToken {
                    tok: Token::Number(v),
                    span: toks[i].span,
                });
                i += adv;
            } else {
                resolved.push(toks[i].clone());
                i += 1;
            }
        }
        let expanded = self.expand(resolved);
        if expanded.is_empty() {
            self.error(Code::Directive, at, "`#if` with no expression");
            return false;
        }
        match condition::evaluate(&expanded) {
            Ok(v) => v != 0,
            Err((span, msg)) => {
                self.error(Code::IfExpression, span, msg);
                false
            }
        }
    }

    fn expand_into_output(&mut self, run: Vec<PToken>) {
        let v = self.expand(run);
        self.out.extend(v);
    }

    fn macro_id(&mut self, name: &str) -> u32 {
        let n = self.macro_ids.len() as u32;
        *self.macro_ids.entry(name.to_string()).or_insert(n)
    }

    fn report_too_many_tokens(&mut self, site: Span) {
        if !self.too_many_tokens {
            self.too_many_tokens = true;
            self.error(Code::MacroExpansion, site, "macro expansion too large").notes.push(format!(
                "help: expansion produced more than {MAX_EXPANDED_TOKENS} tokens; is a macro exponential?"
            ));
        }
    }

    /// Expands macros in a token run (cpp's rescanning with hide sets).
    fn expand(&mut self, run: Vec<PToken>) -> Vec<PToken> {
        let mut work: VecDeque<HToken> = run
            .into_iter()
            .map(|tok| HToken {
                tok,
                hide: Vec::new(),
            })
            .collect();
        let mut out = Vec::new();
        while let Some(ht) = work.pop_front() {
            let Token::Ident(name) = &ht.tok.tok else {
                out.push(ht.tok);
                continue;
            };
            let Some(mac) = self.macros.get(name).cloned() else {
                out.push(ht.tok);
                continue;
            };
            let id = self.macro_id(name);
            if ht.hide.contains(&id) {
                let msg = format!("macro `{name}` expands to itself");
                self.error(Code::MacroExpansion, ht.tok.span, msg).notes.push(
                    "help: a macro is not expanded again inside its own expansion; rename the macro or the name it produces"
                        .into(),
                );
                out.push(ht.tok);
                continue;
            }
            let mut hide = ht.hide.clone();
            hide.push(id);
            let site = ht.tok.span;
            let produced: Vec<HToken> = match &mac.params {
                None => mac
                    .body
                    .iter()
                    .map(|t| HToken {
                        tok: PToken {
                            tok: t.tok.clone(),
                            span: site,
                        },
                        hide: hide.clone(),
                    })
                    .collect(),
                Some(params) => {
                    if work.front().is_none_or(|t| t.tok.tok != Token::LParen) {
                        // A function-like macro name without arguments is just a name.
                        out.push(ht.tok);
                        continue;
                    }
                    let Some(args) = collect_args(&mut work) else {
                        self.error(
                            Code::MacroExpansion,
                            site,
                            format!("unterminated argument list of macro `{name}`"),
                        );
                        return out;
                    };
                    let args = if params.is_empty() && args.len() == 1 && args[0].is_empty() {
                        Vec::new()
                    } else {
                        args
                    };
                    if args.len() != params.len() {
                        let msg = format!(
                            "macro `{name}` takes {} argument{}, {} given",
                            params.len(),
                            if params.len() == 1 { "" } else { "s" },
                            args.len()
                        );
                        self.error(Code::MacroExpansion, site, msg);
                        continue;
                    }
                    // Arguments are expanded first (cpp's pre-expansion);
                    // macros in arguments nest no deeper than MAX_DEPTH.
                    if self.arg_depth >= crate::parse::MAX_DEPTH {
                        self.error(
                            Code::MacroExpansion,
                            site,
                            format!(
                                "macro arguments nested deeper than {} levels",
                                crate::parse::MAX_DEPTH
                            ),
                        );
                        return out;
                    }
                    // Pre-expansion reads the arguments again: their tokens
                    // count too, so deeply nested arguments stop at the
                    // token limit (time and memory bounded by it).
                    self.expanded += args.iter().map(Vec::len).sum::<usize>();
                    if self.expanded > MAX_EXPANDED_TOKENS {
                        self.report_too_many_tokens(site);
                        return out;
                    }
                    self.arg_depth += 1;
                    let expanded_args: Vec<Vec<PToken>> = args
                        .iter()
                        .map(|a| self.expand(a.iter().map(|h| h.tok.clone()).collect()))
                        .collect();
                    self.arg_depth -= 1;
                    if self.expanded > MAX_EXPANDED_TOKENS {
                        return out;
                    }
                    substitute(&mac.body, params, &args, &expanded_args, site)
                        .into_iter()
                        .map(|tok| HToken {
                            tok,
                            hide: hide.clone(),
                        })
                        .collect()
                }
            };
            if self.expanded_at.insert(site) {
                self.directives.expansions.push(Expansion {
                    span: site,
                    def: mac.def,
                });
            }
            // Every token an expansion produces counts, arguments included,
            // so a macro that doubles its argument stops at the limit.
            self.expanded += produced.len();
            if self.expanded > MAX_EXPANDED_TOKENS {
                self.report_too_many_tokens(site);
                return out;
            }
            for t in produced.into_iter().rev() {
                work.push_front(t);
            }
        }
        out
    }
}

/// Collects `( a, b, ... )` from the front of the work list; commas inside
/// nested parentheses do not split.
fn collect_args(work: &mut VecDeque<HToken>) -> Option<Vec<Vec<HToken>>> {
    work.pop_front(); // `(`
    let mut args = vec![Vec::new()];
    let mut depth = 0;
    loop {
        let t = work.pop_front()?;
        match t.tok.tok {
            Token::LParen => depth += 1,
            Token::RParen if depth == 0 => return Some(args),
            Token::RParen => depth -= 1,
            Token::Comma if depth == 0 => {
                args.push(Vec::new());
                continue;
            }
            _ => {}
        }
        args.last_mut().expect("non-empty").push(t);
    }
}

/// Replaces parameters in a function-like macro body; handles `#p`
/// (stringify) and `a ## b` (paste).
fn substitute(
    body: &[PToken],
    params: &[String],
    raw: &[Vec<HToken>],
    expanded: &[Vec<PToken>],
    site: Span,
) -> Vec<PToken> {
    let param_index = |t: &Token| match t {
        Token::Ident(n) => params.iter().position(|p| p == n),
        _ => None,
    };
    let mut out: Vec<PToken> = Vec::new();
    let mut i = 0;
    while i < body.len() {
        let t = &body[i];
        if t.tok == Token::Hash {
            if let Some(k) = body.get(i + 1).and_then(|n| param_index(&n.tok)) {
                let text: Vec<String> = raw[k].iter().map(|h| h.tok.tok.to_string()).collect();
                out.push(PToken {
                    tok: Token::Str(text.join(" ")),
                    span: site,
                });
                i += 2;
                continue;
            }
        }
        if t.tok == Token::HashHash {
            if let (Some(left), Some(next)) = (out.pop(), body.get(i + 1)) {
                let right: Vec<PToken> = match param_index(&next.tok) {
                    Some(k) => raw[k].iter().map(|h| h.tok.clone()).collect(),
                    None => vec![PToken {
                        tok: next.tok.clone(),
                        span: site,
                    }],
                };
                let glued = format!(
                    "{}{}",
                    left.tok,
                    right.first().map(|r| r.tok.to_string()).unwrap_or_default()
                );
                for (tok, _, _) in lex(&glued) {
                    out.push(PToken { tok, span: site });
                }
                out.extend(right.into_iter().skip(1));
                i += 2;
                continue;
            }
        }
        match param_index(&t.tok) {
            // An operand of `##` is pasted unexpanded.
            Some(k) if body.get(i + 1).is_some_and(|n| n.tok == Token::HashHash) => {
                out.extend(raw[k].iter().map(|h| h.tok.clone()))
            }
            Some(k) => out.extend(expanded[k].iter().cloned()),
            None => out.push(PToken {
                tok: t.tok.clone(),
                span: site,
            }),
        }
        i += 1;
    }
    out
}

fn line_text(text: &str, toks: &[PToken]) -> String {
    match (toks.first(), toks.last()) {
        (Some(a), Some(b)) => text
            .get(a.span.start as usize..b.span.end as usize)
            .unwrap_or("")
            .to_string(),
        _ => String::new(),
    }
}
