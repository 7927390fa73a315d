//! The logos lexer for RenderMan Shading Language source text.
//!
//! The lexer runs before the preprocessor and keeps what the preprocessor
//! needs: newlines (directives end at a line end), `#`, and the exact byte
//! range of every token (a function-like macro is one whose `(` touches its
//! name). Comments and line continuations (`\` + newline) are skipped here.
//! Unterminated comments and strings become error tokens so that they are
//! reported with a span instead of silently swallowing the file.
//!
//! RSL has no integer literals: every number is a float (`#if` expressions
//! reinterpret them as integers).

use logos::Logos;
use std::fmt;

/// A token of RSL. Keywords are their own variants; built-in function names
/// (`texture`, `noise`, ...) are ordinary identifiers.
#[derive(Logos, Clone, Debug, PartialEq)]
#[logos(skip r"[ \t\x0C\r]+")]
#[logos(skip r"\\\r?\n")]
#[logos(skip(r"//[^\n]*", allow_greedy = true))]
#[logos(skip r"/\*([^*]|\*+[^*/])*\*+/")]
pub enum Token {
    #[token("\n")]
    Newline,
    #[token("#")]
    Hash,
    #[token("##")]
    HashHash,

    #[regex(r"[A-Za-z_][A-Za-z0-9_]*", |lex| lex.slice().to_string())]
    Ident(String),
    // C's `f` suffix (`0.5f`), which shader writers carry over from C and
    // PRMan accepts, is read and dropped.
    #[regex(r"[0-9]+(\.[0-9]*)?([eE][+-]?[0-9]+)?[fF]?", number)]
    #[regex(r"\.[0-9]+([eE][+-]?[0-9]+)?[fF]?", number)]
    Number(f64),
    #[regex(r#""([^"\\\n]|\\.)*""#, |lex| unescape(lex.slice()))]
    Str(String),

    #[regex(r#""([^"\\\n]|\\.)*"#, priority = 0)]
    UnterminatedString,
    #[regex(r"/\*([^*]|\*+[^*/])*\**", priority = 0)]
    UnterminatedComment,

    // Keywords.
    #[token("float")]
    Float,
    #[token("point")]
    Point,
    #[token("vector")]
    Vector,
    #[token("normal")]
    Normal,
    #[token("color")]
    Color,
    #[token("matrix")]
    Matrix,
    #[token("string")]
    String,
    #[token("void")]
    Void,
    #[token("uniform")]
    Uniform,
    #[token("varying")]
    Varying,
    #[token("output")]
    Output,
    #[token("extern")]
    Extern,
    #[token("if")]
    If,
    #[token("else")]
    Else,
    #[token("for")]
    For,
    #[token("while")]
    While,
    #[token("break")]
    Break,
    #[token("continue")]
    Continue,
    #[token("return")]
    Return,
    #[token("illuminance")]
    Illuminance,
    #[token("illuminate")]
    Illuminate,
    #[token("solar")]
    Solar,
    #[token("surface")]
    Surface,
    #[token("displacement")]
    Displacement,
    #[token("light")]
    Light,
    #[token("volume")]
    Volume,
    #[token("imager")]
    Imager,

    // Punctuation and operators.
    #[token("(")]
    LParen,
    #[token(")")]
    RParen,
    #[token("{")]
    LBrace,
    #[token("}")]
    RBrace,
    #[token("[")]
    LBracket,
    #[token("]")]
    RBracket,
    #[token(";")]
    Semi,
    #[token(",")]
    Comma,
    #[token("?")]
    Question,
    #[token(":")]
    Colon,
    #[token(".")]
    Dot,
    #[token("^")]
    Caret,
    #[token("+")]
    Plus,
    #[token("-")]
    Minus,
    #[token("*")]
    Star,
    #[token("/")]
    Slash,
    #[token("%")]
    Percent,
    #[token("=")]
    Assign,
    #[token("+=")]
    PlusAssign,
    #[token("-=")]
    MinusAssign,
    #[token("*=")]
    StarAssign,
    #[token("/=")]
    SlashAssign,
    #[token("==")]
    EqEq,
    #[token("!=")]
    NotEq,
    #[token("<")]
    Lt,
    #[token(">")]
    Gt,
    #[token("<=")]
    Le,
    #[token(">=")]
    Ge,
    #[token("&&")]
    AndAnd,
    #[token("||")]
    OrOr,
    #[token("!")]
    Not,
    #[token("&")]
    Amp,
    #[token("|")]
    Pipe,
    #[token("~")]
    Tilde,
    #[token("<<")]
    Shl,
    #[token(">>")]
    Shr,

    /// A type keyword that casts the unary expression after it, in
    /// expression context (`color 0`, `float noise(P)`, `vector p`);
    /// produced by the parser facade, never by the lexer, so the grammar
    /// can tell a cast from a declaration or a function definition.
    CastType(String),
    /// `gather` opening a gather statement (`gather (...) stmt else
    /// stmt`), marked by the parser facade at a statement's start; the
    /// name stays an identifier everywhere else.
    Gather,
    /// The same, followed by a space name (`point "world" Q`,
    /// `color "hsv" noise(P)`).
    CastTypeInSpace(String),

    /// A byte that starts no token (reported by the preprocessor).
    Unknown(char),
}

/// The type names the lexer reserves (what editors highlight as types).
pub const TYPE_WORDS: &[&str] = &[
    "float", "point", "vector", "normal", "color", "matrix", "string", "void",
];

/// The other words the lexer reserves.
pub const KEYWORDS: &[&str] = &[
    "uniform",
    "varying",
    "output",
    "extern",
    "if",
    "else",
    "for",
    "while",
    "break",
    "continue",
    "return",
    "illuminance",
    "illuminate",
    "solar",
    "surface",
    "displacement",
    "light",
    "volume",
    "imager",
];

/// Words that are keywords only where a statement starts (elsewhere
/// identifiers): `gather`.
pub const STATEMENT_WORDS: &[&str] = &["gather"];

/// Lexer errors carry nothing: the span says where, and the preprocessor
/// turns them into [`Token::Unknown`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LexError;

impl From<std::num::ParseFloatError> for LexError {
    fn from(_: std::num::ParseFloatError) -> LexError {
        LexError
    }
}

/// A number literal's value, without C's `f` suffix.
fn number(lex: &mut logos::Lexer<Token>) -> Option<f64> {
    lex.slice().trim_end_matches(['f', 'F']).parse::<f64>().ok()
}

fn unescape(quoted: &str) -> String {
    let inner = &quoted[1..quoted.len() - 1];
    let mut out = String::with_capacity(inner.len());
    let mut chars = inner.chars();
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        match chars.next() {
            Some('n') => out.push('\n'),
            Some('t') => out.push('\t'),
            Some('r') => out.push('\r'),
            Some('0') => out.push('\0'),
            Some(other) => out.push(other),
            None => {}
        }
    }
    out
}

/// Lexes `text` into `(token, start, end)` triples; bytes that start no
/// token become [`Token::Unknown`].
pub fn lex(text: &str) -> Vec<(Token, usize, usize)> {
    let mut out = Vec::new();
    let mut lexer = Token::lexer(text);
    while let Some(result) = lexer.next() {
        let span = lexer.span();
        let tok = match result {
            Ok(t) => t,
            Err(_) => Token::Unknown(text[span.clone()].chars().next().unwrap_or('?')),
        };
        out.push((tok, span.start, span.end));
    }
    out
}

impl Token {
    /// Whether this token is a type keyword (`float`, `point`, ...).
    pub fn is_type(&self) -> bool {
        matches!(
            self,
            Token::Float
                | Token::Point
                | Token::Vector
                | Token::Normal
                | Token::Color
                | Token::Matrix
                | Token::String
                | Token::Void
        )
    }

    /// The identifier a token spells, keywords included (macro names and
    /// `#if` operands may be keywords).
    pub fn word(&self) -> Option<String> {
        match self {
            Token::Ident(s) => Some(s.clone()),
            other => {
                let s = other.to_string();
                if s.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
                    Some(s)
                } else {
                    None
                }
            }
        }
    }
}

impl fmt::Display for Token {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Token::Newline => "newline",
            Token::Hash => "#",
            Token::HashHash => "##",
            Token::Ident(s) => return write!(f, "{s}"),
            Token::Number(n) => return write!(f, "{n}"),
            Token::Str(s) => return write!(f, "{s:?}"),
            Token::UnterminatedString => "unterminated string",
            Token::UnterminatedComment => "unterminated comment",
            Token::Float => "float",
            Token::Point => "point",
            Token::Vector => "vector",
            Token::Normal => "normal",
            Token::Color => "color",
            Token::Matrix => "matrix",
            Token::String => "string",
            Token::Void => "void",
            Token::Uniform => "uniform",
            Token::Varying => "varying",
            Token::Output => "output",
            Token::Extern => "extern",
            Token::If => "if",
            Token::Else => "else",
            Token::For => "for",
            Token::While => "while",
            Token::Break => "break",
            Token::Continue => "continue",
            Token::Return => "return",
            Token::Illuminance => "illuminance",
            Token::Illuminate => "illuminate",
            Token::Solar => "solar",
            Token::Surface => "surface",
            Token::Displacement => "displacement",
            Token::Light => "light",
            Token::Volume => "volume",
            Token::Imager => "imager",
            Token::LParen => "(",
            Token::RParen => ")",
            Token::LBrace => "{",
            Token::RBrace => "}",
            Token::LBracket => "[",
            Token::RBracket => "]",
            Token::Semi => ";",
            Token::Comma => ",",
            Token::Question => "?",
            Token::Colon => ":",
            Token::Dot => ".",
            Token::Caret => "^",
            Token::Plus => "+",
            Token::Minus => "-",
            Token::Star => "*",
            Token::Slash => "/",
            Token::Percent => "%",
            Token::Assign => "=",
            Token::PlusAssign => "+=",
            Token::MinusAssign => "-=",
            Token::StarAssign => "*=",
            Token::SlashAssign => "/=",
            Token::EqEq => "==",
            Token::NotEq => "!=",
            Token::Lt => "<",
            Token::Gt => ">",
            Token::Le => "<=",
            Token::Ge => ">=",
            Token::AndAnd => "&&",
            Token::OrOr => "||",
            Token::Not => "!",
            Token::Amp => "&",
            Token::Pipe => "|",
            Token::Tilde => "~",
            Token::Shl => "<<",
            Token::Shr => ">>",
            Token::CastType(t) | Token::CastTypeInSpace(t) => return write!(f, "{t}"),
            Token::Gather => "gather",
            Token::Unknown(c) => return write!(f, "{c}"),
        };
        f.write_str(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The word lists are the lexer's: each word lexes as a keyword, and
    /// every word-shaped `#[token]` of this file is listed.
    #[test]
    fn word_lists_match_the_lexer() {
        for w in TYPE_WORDS.iter().chain(KEYWORDS) {
            let toks = lex(w);
            assert_eq!(toks.len(), 1, "{w}");
            assert!(!matches!(toks[0].0, Token::Ident(_)), "{w} lexes as a name");
            assert_eq!(toks[0].0.to_string(), *w);
        }
        for w in STATEMENT_WORDS {
            assert!(matches!(&lex(w)[0].0, Token::Ident(n) if n == w));
        }
        let source = include_str!("lexer.rs");
        let declared: Vec<&str> = source
            .split("#[token(\"")
            .skip(1)
            .filter_map(|rest| rest.split('"').next())
            .filter(|w| w.chars().all(|c| c.is_ascii_alphabetic()) && !w.is_empty())
            .collect();
        let mut listed: Vec<&str> = TYPE_WORDS.iter().chain(KEYWORDS).copied().collect();
        listed.sort_unstable();
        let mut declared = declared;
        declared.sort_unstable();
        assert_eq!(declared, listed);
    }
}
