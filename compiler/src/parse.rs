//! The parser facade: preprocessed tokens in, [`ast::Program`] out, every
//! syntax error a [`Diagnostic`]. LALRPOP's types stay behind this module.
//!
//! A location in the generated parser is the index of a token in the
//! preprocessed stream; [`sp`] maps a token range back to its source span.

use crate::ast::{self, Expr, ExprKind};
use crate::diag::Code;
use crate::diag::{Diagnostic, Diagnostics, Span};
use crate::lexer::Token;
use crate::preprocess::PToken;
use lalrpop_util::ParseError;

lalrpop_util::lalrpop_mod!(
    #[allow(clippy::all, clippy::pedantic, unused)]
    grammar
);

pub type PT = PToken;

/// Expressions (and brackets) nested deeper than this are refused, so no
/// later recursive pass can overflow the stack. Real shaders stay far below.
pub const MAX_DEPTH: u32 = 256;

/// A parse problem raised by a grammar action.
#[derive(Clone, Debug, PartialEq)]
pub enum ParseIssue {
    TooDeep(usize),
    /// Statements nested deeper than [`MAX_DEPTH`], at this token.
    StmtTooDeep(usize),
}

/// The span of the tokens `l..r`.
pub fn sp(toks: &[PToken], l: usize, r: usize) -> Span {
    let Some(first) = toks.get(l).or(toks.last()) else {
        return Span::default();
    };
    let last = if r > l {
        toks.get(r - 1).unwrap_or(first)
    } else {
        first
    };
    first.span.to(last.span)
}

/// Builds an expression node, refusing trees deeper than [`MAX_DEPTH`].
pub fn mk(
    toks: &[PToken],
    l: usize,
    kind: ExprKind,
    r: usize,
) -> Result<Expr, ParseError<usize, Token, ParseIssue>> {
    let e = Expr::new(kind, sp(toks, l, r));
    if e.depth > MAX_DEPTH {
        return Err(ParseError::User {
            error: ParseIssue::TooDeep(l),
        });
    }
    Ok(e)
}

/// The depth of a statement with body `body`, refusing nesting deeper
/// than [`MAX_DEPTH`] (so every recursive pass over statements is bounded).
pub fn nest(
    _toks: &[PToken],
    l: usize,
    body: &ast::Stmt,
) -> Result<u32, ParseError<usize, Token, ParseIssue>> {
    let depth = 1 + body.depth();
    if depth > MAX_DEPTH {
        return Err(ParseError::User {
            error: ParseIssue::StmtTooDeep(l),
        });
    }
    Ok(depth)
}

/// `if (cond) then [else otherwise]`; an `else if` joins the chain of the
/// `if` it is (one arm more, no deeper).
pub fn if_else(
    toks: &[PToken],
    l: usize,
    cond: Expr,
    then: ast::Stmt,
    otherwise: Option<ast::Stmt>,
) -> Result<ast::Stmt, ParseError<usize, Token, ParseIssue>> {
    let d = nest(toks, l, &then)?;
    match otherwise {
        Some(ast::Stmt::If {
            mut arms,
            otherwise,
            depth,
        }) => {
            arms.push_front((cond, Box::new(then)));
            Ok(ast::Stmt::If {
                arms,
                otherwise,
                depth: depth.max(d),
            })
        }
        otherwise => {
            let d = match &otherwise {
                Some(o) => d.max(nest(toks, l, o)?),
                None => d,
            };
            Ok(ast::Stmt::If {
                arms: [(cond, Box::new(then))].into(),
                otherwise: otherwise.map(Box::new),
                depth: d,
            })
        }
    }
}

/// The base type a type keyword names.
pub fn base_type(word: &str) -> ast::BaseType {
    match word {
        "point" => ast::BaseType::Point,
        "vector" => ast::BaseType::Vector,
        "normal" => ast::BaseType::Normal,
        "color" => ast::BaseType::Color,
        "matrix" => ast::BaseType::Matrix,
        "string" => ast::BaseType::String,
        "void" => ast::BaseType::Void,
        _ => ast::BaseType::Float,
    }
}

/// Whether a token leaves the parser expecting an operand: a type
/// keyword after it (outside a parameter list) begins a cast.
fn expects_operand(tok: &Token) -> bool {
    matches!(
        tok,
        Token::Assign
            | Token::PlusAssign
            | Token::MinusAssign
            | Token::StarAssign
            | Token::SlashAssign
            | Token::LParen
            | Token::LBracket
            | Token::Comma
            | Token::Return
            | Token::Question
            | Token::Colon
            | Token::Plus
            | Token::Minus
            | Token::Star
            | Token::Slash
            | Token::Dot
            | Token::Caret
            | Token::EqEq
            | Token::NotEq
            | Token::Lt
            | Token::Gt
            | Token::Le
            | Token::Ge
            | Token::AndAnd
            | Token::OrOr
            | Token::Not
    )
}

/// Whether a token can begin the operand of a cast other than a
/// parenthesised one (which the grammar reads as a cast of a tuple).
fn starts_operand(tok: &Token) -> bool {
    tok.is_type()
        || matches!(
            tok,
            Token::Number(_)
                | Token::Str(_)
                | Token::Ident(_)
                | Token::Minus
                | Token::Not
                | Token::Plus
        )
}

/// Whether the `(` at `i` opens a parameter list: `float f(`,
/// `surface name(` at a statement start (in expression context the same
/// tokens are a cast of a call, `x = float f(1)`).
fn opens_parameters(toks: &[PToken], i: usize) -> bool {
    if i < 2 || !matches!(toks[i - 1].tok, Token::Ident(_)) {
        return false;
    }
    let kind = &toks[i - 2].tok;
    let defines = kind.is_type()
        || matches!(
            kind,
            Token::Surface | Token::Displacement | Token::Light | Token::Volume | Token::Imager
        );
    defines && (i < 3 || !expects_operand(&toks[i - 3].tok))
}

/// Marks the type keywords that begin a cast (RSL: a type, optionally a
/// space name, then any unary expression: `color 0`, `vector p`,
/// `point "world" Q`, `float noise(P)`). A type keyword is a cast when it
/// follows a token that expects an operand, outside a parameter list
/// (`float f(float x, color c = color 1)`: the first two are
/// declarations, the third a cast), and what follows is an operand other
/// than `(`: `color (1, 0, 0)` and `color "hsv" (h, s, v)` stay plain
/// type keywords, read by the grammar's tuple-cast rule. At a statement
/// start a type keyword begins a declaration or a definition, and
/// `gather (` a gather statement.
fn mark_casts(toks: &[PToken]) -> Vec<PToken> {
    let mut out = toks.to_vec();
    let mut depth = 0usize;
    // The parenthesis depths at which a parameter list is open.
    let mut parameter_lists: Vec<usize> = Vec::new();
    for i in 0..toks.len() {
        match toks[i].tok {
            Token::LParen => {
                depth += 1;
                if opens_parameters(toks, i) {
                    parameter_lists.push(depth);
                }
                continue;
            }
            Token::RParen => {
                if parameter_lists.last() == Some(&depth) {
                    parameter_lists.pop();
                }
                depth = depth.saturating_sub(1);
                continue;
            }
            _ => {}
        }
        let statement_start = i == 0 || !expects_operand(&toks[i - 1].tok);
        if toks[i].tok == Token::Ident("gather".into())
            && statement_start
            && toks.get(i + 1).is_some_and(|t| t.tok == Token::LParen)
        {
            out[i].tok = Token::Gather;
            continue;
        }
        if i == 0 || !toks[i].tok.is_type() {
            continue;
        }
        let declares = matches!(toks[i - 1].tok, Token::LParen | Token::Comma)
            && parameter_lists.last() == Some(&depth);
        // `= { color 0, ... }`: an array's initializer, not a block.
        let initializer =
            toks[i - 1].tok == Token::LBrace && i >= 2 && toks[i - 2].tok == Token::Assign;
        // `color point "object" Q`: a cast of a cast.
        let in_cast = matches!(out[i - 1].tok, Token::CastType(_))
            || (i >= 2 && matches!(out[i - 2].tok, Token::CastTypeInSpace(_)));
        if declares || !(initializer || in_cast || expects_operand(&toks[i - 1].tok)) {
            continue;
        }
        let next = toks.get(i + 1).map(|t| &t.tok);
        let after = toks.get(i + 2).map(|t| &t.tok);
        let word = toks[i].tok.to_string();
        match (next, after) {
            (Some(Token::Str(_)), Some(Token::LParen)) => {}
            (Some(Token::Str(_)), Some(a)) if starts_operand(a) => {
                out[i].tok = Token::CastTypeInSpace(word);
            }
            (Some(n), _) if starts_operand(n) => out[i].tok = Token::CastType(word),
            _ => {}
        }
    }
    out
}

/// Parses a whole shader file.
pub fn parse_program(toks: &[PToken]) -> Result<ast::Program, Diagnostics> {
    let marked = mark_casts(toks);
    let toks = &marked[..];
    if let Some(d) = check_nesting(toks) {
        let mut ds = Diagnostics::default();
        ds.push(d);
        return Err(ds);
    }
    let stream = toks
        .iter()
        .enumerate()
        .map(|(i, t)| Ok::<_, ParseIssue>((i, t.tok.clone(), i + 1)));
    grammar::ProgramParser::new()
        .parse(toks, stream)
        .map_err(|e| {
            let mut ds = Diagnostics::default();
            ds.push(syntax_error(toks, e));
            ds
        })
}

/// Bracket nesting is checked on tokens before parsing: statements nest
/// through braces, which the expression depth limit does not see.
fn check_nesting(toks: &[PToken]) -> Option<Diagnostic> {
    let mut depth = 0u32;
    for t in toks {
        match t.tok {
            Token::LParen | Token::LBrace | Token::LBracket => {
                depth += 1;
                if depth > MAX_DEPTH {
                    return Some(too_deep(t.span));
                }
            }
            Token::RParen | Token::RBrace | Token::RBracket => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    None
}

fn too_deep(span: Span) -> Diagnostic {
    Diagnostic::error(Code::Nesting, span, "expression nested too deeply")
        .with_label("nesting limit reached here")
        .with_note(format!(
            "help: Salt accepts at most {MAX_DEPTH} levels of nesting; split the expression"
        ))
}

fn describe(tok: &Token) -> String {
    match tok {
        Token::Ident(s) => format!("identifier `{s}`"),
        Token::Number(_) => "number".into(),
        Token::Str(_) => "string literal".into(),
        t => format!("`{t}`"),
    }
}

fn expected_list(expected: &[String]) -> String {
    if expected.iter().any(|e| e == "IDENT") && expected.iter().any(|e| e == "NUM") {
        return "an expression".into();
    }
    let mut names: Vec<String> = expected
        .iter()
        .filter(|e| e.as_str() != "CASTTYPE")
        .map(|e| match e.as_str() {
            "IDENT" => "identifier".to_string(),
            "NUM" => "number".to_string(),
            "STR" => "string".to_string(),
            s => format!("`{}`", s.trim_matches('"')),
        })
        .collect();
    names.dedup();
    if names.len() == 1 {
        return names.remove(0);
    }
    if names.len() > 8 {
        names.truncate(8);
        names.push("...".into());
    }
    format!("one of {}", names.join(", "))
}

fn syntax_error(toks: &[PToken], e: ParseError<usize, Token, ParseIssue>) -> Diagnostic {
    match e {
        ParseError::UnrecognizedToken {
            token: (l, tok, _),
            expected,
        } => {
            let span = toks.get(l).map(|t| t.span).unwrap_or_default();
            let mut d =
                Diagnostic::error(Code::Syntax, span, format!("syntax error: unexpected {}", describe(&tok)))
                    .with_label("unexpected here");
            if !expected.is_empty() {
                d = d.with_note(format!("expected {}", expected_list(&expected)));
            }
            if tok == Token::RBrace || tok.is_type() {
                if let Some(prev) = l.checked_sub(1).and_then(|p| toks.get(p)) {
                    if expected.iter().any(|e| e == "\";\"") {
                        d = d.with_secondary(prev.span, "help: a `;` may be missing after this");
                    }
                }
            }
            d
        }
        ParseError::UnrecognizedEof { expected, .. } => {
            let span = toks.last().map(|t| t.span).unwrap_or_default();
            let mut d = Diagnostic::error(Code::Syntax,
                Span {
                    start: span.end,
                    ..span
                },
                "syntax error: unexpected end of file",
            )
            .with_label("the file ends here");
            if !expected.is_empty() {
                d = d.with_note(format!("expected {}", expected_list(&expected)));
            }
            d
        }
        ParseError::ExtraToken { token: (l, tok, _) } => {
            let span = toks.get(l).map(|t| t.span).unwrap_or_default();
            Diagnostic::error(Code::Syntax, span, format!("syntax error: unexpected {}", describe(&tok)))
        }
        ParseError::InvalidToken { location } => {
            let span = toks.get(location).map(|t| t.span).unwrap_or_default();
            Diagnostic::error(Code::Syntax, span, "syntax error: invalid token")
        }
        ParseError::User {
            error: ParseIssue::TooDeep(l),
        } => too_deep(toks.get(l).map(|t| t.span).unwrap_or_default()),
        ParseError::User {
            error: ParseIssue::StmtTooDeep(l),
        } => Diagnostic::error(Code::Nesting,
            toks.get(l).map(|t| t.span).unwrap_or_default(),
            format!("statements nested deeper than {MAX_DEPTH} levels"),
        )
        .with_label("nesting limit reached here")
        .with_note("help: an `else if` chain does not nest; other statements inside statements do (use a function, or braces and fewer levels)"),
    }
}
