//! Reading the textual IR that [`super::print_kernel`] writes (the format
//! is described there). The result is the kernel as written, not yet
//! validated: [`parse_kernel`] reads, [`super::validate::validate`]
//! judges, so a file test can also state an invalid kernel and the error
//! the validator gives.

use super::print::{binary_name, ty_name, BINARY_OPS};
use super::{
    Arena, Block, Expr, Expression, Function, Handle, Input, InputKind, Kernel, Local, MathFn,
    NoiseTexture, Output, Stmt, Table, Ty, UnaryOp,
};
use crate::diag::Span;
use std::fmt;

/// Where and why a text is not IR.
#[derive(Clone, Debug, PartialEq)]
pub struct ParseError {
    /// 1-based.
    pub line: usize,
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for ParseError {}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Word(String),
    Str(String),
    Punct(char),
}

/// Splits the text into (line, token); `;` comments are dropped.
fn tokenize(text: &str) -> Result<Vec<(usize, Tok)>, ParseError> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line_no = n + 1;
        let chars: Vec<char> = line.chars().collect();
        let mut i = 0;
        while i < chars.len() {
            let c = chars[i];
            if c.is_whitespace() {
                i += 1;
            } else if c == ';' {
                break;
            } else if c == '"' {
                let (s, next) = string(&chars, i + 1).ok_or(ParseError {
                    line: line_no,
                    message: "unterminated string".into(),
                })?;
                out.push((line_no, Tok::Str(s)));
                i = next;
            } else if "{}()[],=".contains(c) {
                out.push((line_no, Tok::Punct(c)));
                i += 1;
            } else {
                let start = i;
                while i < chars.len()
                    && !chars[i].is_whitespace()
                    && !"{}()[],=\";".contains(chars[i])
                {
                    i += 1;
                }
                let mut w: String = chars[start..i].iter().collect();
                // A trailing ':' is punctuation ("%3: float", "x: float").
                if w.len() > 1 && w.ends_with(':') {
                    w.pop();
                    out.push((line_no, Tok::Word(w)));
                    out.push((line_no, Tok::Punct(':')));
                } else {
                    out.push((line_no, Tok::Word(w)));
                }
            }
        }
    }
    Ok(out)
}

/// A string's text from just after its opening quote, with Rust's
/// escapes (what `{:?}` writes); the index after the closing quote.
fn string(chars: &[char], mut i: usize) -> Option<(String, usize)> {
    let mut s = String::new();
    while i < chars.len() {
        match chars[i] {
            '"' => return Some((s, i + 1)),
            '\\' => {
                i += 1;
                match chars.get(i)? {
                    'n' => s.push('\n'),
                    't' => s.push('\t'),
                    'r' => s.push('\r'),
                    '0' => s.push('\0'),
                    '\\' => s.push('\\'),
                    '"' => s.push('"'),
                    '\'' => s.push('\''),
                    'u' => {
                        let close = chars[i..].iter().position(|c| *c == '}')? + i;
                        let hex: String = chars[i + 2..close].iter().collect();
                        s.push(char::from_u32(u32::from_str_radix(&hex, 16).ok()?)?);
                        i = close;
                    }
                    _ => return None,
                }
            }
            c => s.push(c),
        }
        i += 1;
    }
    None
}

/// Reads a kernel (its helper functions first) from its textual form.
pub fn parse_kernel(text: &str) -> Result<Kernel, ParseError> {
    let toks = tokenize(text)?;
    let mut p = Parser { toks, pos: 0 };
    let mut functions = Vec::new();
    loop {
        let line = p.line();
        match p.word()?.as_str() {
            "fn" => functions.push(p.function()?),
            "kernel" => {
                let name = p.word()?;
                let mut k = p.body(name, Vec::new(), &functions)?;
                k.functions = functions;
                if p.pos < p.toks.len() {
                    return Err(p.error("text after the kernel"));
                }
                return Ok(k);
            }
            w => {
                return Err(ParseError {
                    line,
                    message: format!("expected `fn` or `kernel`, found `{w}`"),
                })
            }
        }
    }
}

struct Parser {
    toks: Vec<(usize, Tok)>,
    pos: usize,
}

/// An expression as written, before the arena is assembled.
struct Written {
    index: usize,
    line: usize,
    expression: Expression,
}

fn parse_ty(w: &str) -> Option<Ty> {
    [Ty::Bool, Ty::Int, Ty::Float, Ty::Vec3, Ty::Mat4, Ty::Str]
        .into_iter()
        .find(|t| ty_name(*t) == w)
}

impl Parser {
    /// The line of the next token.
    fn line(&self) -> usize {
        self.toks
            .get(self.pos)
            .or(self.toks.last())
            .map_or(1, |t| t.0)
    }

    /// An error at the token just read (the one found wrong).
    fn error(&self, message: impl Into<String>) -> ParseError {
        let line = self.toks.get(self.pos.saturating_sub(1)).map_or(1, |t| t.0);
        ParseError {
            line,
            message: message.into(),
        }
    }

    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos).map(|t| &t.1)
    }

    fn next(&mut self) -> Result<Tok, ParseError> {
        let t = self.toks.get(self.pos).cloned().ok_or_else(|| ParseError {
            line: self.line(),
            message: "unexpected end of text".into(),
        })?;
        self.pos += 1;
        Ok(t.1)
    }

    fn word(&mut self) -> Result<String, ParseError> {
        match self.next()? {
            Tok::Word(w) => Ok(w),
            t => Err(self.error(format!("expected a word, found {t:?}"))),
        }
    }

    fn keyword(&mut self, k: &str) -> Result<(), ParseError> {
        let w = self.word()?;
        if w == k {
            Ok(())
        } else {
            Err(self.error(format!("expected `{k}`, found `{w}`")))
        }
    }

    fn punct(&mut self, c: char) -> Result<(), ParseError> {
        match self.next()? {
            Tok::Punct(p) if p == c => Ok(()),
            t => Err(self.error(format!("expected `{c}`, found {t:?}"))),
        }
    }

    fn at_punct(&self, c: char) -> bool {
        self.peek() == Some(&Tok::Punct(c))
    }

    fn string(&mut self) -> Result<String, ParseError> {
        match self.next()? {
            Tok::Str(s) => Ok(s),
            t => Err(self.error(format!("expected a string, found {t:?}"))),
        }
    }

    fn ty(&mut self) -> Result<Ty, ParseError> {
        let w = self.word()?;
        parse_ty(&w).ok_or_else(|| self.error(format!("unknown type `{w}`")))
    }

    fn number<T: std::str::FromStr>(&mut self) -> Result<T, ParseError> {
        let w = self.word()?;
        w.parse()
            .map_err(|_| self.error(format!("expected a number, found `{w}`")))
    }

    /// `%N`.
    fn value(&mut self) -> Result<Handle<Expression>, ParseError> {
        let w = self.word()?;
        match w.strip_prefix('%').and_then(|n| n.parse().ok()) {
            Some(n) => Ok(Handle::new(n)),
            None => Err(self.error(format!("expected a value `%N`, found `{w}`"))),
        }
    }

    /// `%lN`.
    fn local(&mut self, k: &Kernel) -> Result<Handle<Local>, ParseError> {
        let w = self.word()?;
        match w.strip_prefix("%l").and_then(|n| n.parse::<usize>().ok()) {
            Some(n) if n < k.locals.len() => Ok(Handle::new(n)),
            Some(n) => Err(self.error(format!("local %l{n} is not declared"))),
            None => Err(self.error(format!("expected a local `%lN`, found `{w}`"))),
        }
    }

    /// Values to the end of the current line.
    fn values_on(&mut self, line: usize) -> Result<Vec<Handle<Expression>>, ParseError> {
        let mut v = Vec::new();
        while self.toks.get(self.pos).is_some_and(|t| t.0 == line) && !self.at_punct('}') {
            v.push(self.value()?);
        }
        Ok(v)
    }

    fn function(&mut self) -> Result<Function, ParseError> {
        let name = self.word()?;
        self.punct('(')?;
        let mut params = Vec::new();
        while !self.at_punct(')') {
            let p = self.word()?;
            self.punct(':')?;
            let ty = self.ty()?;
            params.push(Input {
                kind: InputKind::Param(p),
                ty,
            });
            if !self.at_punct(')') {
                self.punct(',')?;
            }
        }
        self.punct(')')?;
        self.keyword("->")?;
        let result = self.value()?;
        let body = self.body(name.clone(), params, &[])?;
        Ok(Function { name, body, result })
    }

    /// `{ declarations statements }` of a kernel or function.
    fn body(
        &mut self,
        name: String,
        inputs: Vec<Input>,
        functions: &[Function],
    ) -> Result<Kernel, ParseError> {
        let mut k = Kernel {
            name,
            inputs,
            ..Kernel::default()
        };
        self.punct('{')?;
        let mut written = Vec::new();
        let body = self.block(&mut k, functions, &mut written)?;
        k.body = body;
        // The arena, in index order: every index written exactly once.
        written.sort_by_key(|w: &Written| w.index);
        let mut exprs = Arena::default();
        for w in written {
            if w.index != exprs.len() {
                return Err(ParseError {
                    line: w.line,
                    message: format!(
                        "%{} is written where %{} is expected (each index once, none missing)",
                        w.index,
                        exprs.len()
                    ),
                });
            }
            exprs.append(w.expression, Span::default());
        }
        k.exprs = exprs;
        Ok(k)
    }

    /// Declarations and statements up to the closing `}`.
    fn block(
        &mut self,
        k: &mut Kernel,
        functions: &[Function],
        written: &mut Vec<Written>,
    ) -> Result<Block, ParseError> {
        let mut out = Vec::new();
        loop {
            if self.at_punct('}') {
                self.pos += 1;
                return Ok(out);
            }
            let word = self.word()?;
            match word.as_str() {
                "table" => {
                    let name = self.word()?;
                    let ty = self.ty()?;
                    self.punct('[')?;
                    let mut data = Vec::new();
                    while !self.at_punct(']') {
                        data.push(self.number::<f64>()?);
                        if !self.at_punct(']') {
                            self.punct(',')?;
                        }
                    }
                    self.punct(']')?;
                    k.tables.push(Table { name, ty, data });
                }
                "string" => {
                    let s = self.string()?;
                    k.strings.push(s);
                }
                "noise_texture" => {
                    let texels_per_unit = self.number()?;
                    k.noise_textures.push(NoiseTexture { texels_per_unit });
                }
                "input" => {
                    let kw = self.word()?;
                    let name = self.word()?;
                    self.punct(':')?;
                    let ty = self.ty()?;
                    let kind = match kw.as_str() {
                        "global" => InputKind::Global(name),
                        "param" => InputKind::Param(name),
                        "space" | "space_inv" => InputKind::Space {
                            name,
                            inverse: kw == "space_inv",
                        },
                        "du" | "dv" => InputKind::Tangent {
                            of: name,
                            wrt_v: kw == "dv",
                        },
                        _ => return Err(self.error(format!("unknown input kind `{kw}`"))),
                    };
                    k.inputs.push(Input { kind, ty });
                }
                "local" => {
                    let w = self.word()?;
                    if w != format!("%l{}", k.locals.len()) {
                        return Err(self.error(format!(
                            "locals are declared in order: expected %l{}, found `{w}`",
                            k.locals.len()
                        )));
                    }
                    let name = self.word()?;
                    self.punct(':')?;
                    let ty = self.ty()?;
                    let len = if self.at_punct('[') {
                        self.pos += 1;
                        let n = self.number()?;
                        self.punct(']')?;
                        Some(n)
                    } else {
                        None
                    };
                    k.locals.append(Local { name, ty, len }, Span::default());
                }
                "output" => {
                    let name = self.word()?;
                    self.punct('=')?;
                    let local = self.local(k)?;
                    let ty = k.locals[local].ty;
                    k.outputs.push(Output { name, ty, local });
                }
                "emit" => {
                    self.punct('{')?;
                    let mut range: Option<(usize, usize)> = None;
                    while !self.at_punct('}') {
                        let w = self.expression(k, functions)?;
                        range = Some(match range {
                            None => (w.index, w.index + 1),
                            Some((a, b)) if w.index == b => (a, b + 1),
                            Some(_) => {
                                return Err(ParseError {
                                    line: w.line,
                                    message: format!(
                                        "an emit covers consecutive values; %{} breaks the run",
                                        w.index
                                    ),
                                })
                            }
                        });
                        written.push(w);
                    }
                    self.pos += 1;
                    let (a, b) = range.ok_or_else(|| self.error("an empty emit"))?;
                    out.push(Stmt::Emit(a as u32, b as u32));
                }
                "store" => {
                    let local = self.local(k)?;
                    let index = if self.at_punct('[') {
                        self.pos += 1;
                        let i = self.value()?;
                        self.punct(']')?;
                        Some(i)
                    } else {
                        None
                    };
                    self.punct('=')?;
                    let value = self.value()?;
                    out.push(match index {
                        Some(index) => Stmt::StoreElem {
                            local,
                            index,
                            value,
                        },
                        None => Stmt::Store { local, value },
                    });
                }
                "if" => {
                    let cond = self.value()?;
                    self.punct('{')?;
                    let accept = self.block(k, functions, written)?;
                    let reject = if self.peek() == Some(&Tok::Word("else".into())) {
                        self.pos += 1;
                        self.punct('{')?;
                        self.block(k, functions, written)?
                    } else {
                        Vec::new()
                    };
                    out.push(Stmt::If {
                        cond,
                        accept,
                        reject,
                    });
                }
                "loop" => {
                    self.punct('{')?;
                    let body = self.block(k, functions, written)?;
                    let continuing = if self.peek() == Some(&Tok::Word("continuing".into())) {
                        self.pos += 1;
                        self.punct('{')?;
                        self.block(k, functions, written)?
                    } else {
                        Vec::new()
                    };
                    out.push(Stmt::Loop {
                        body,
                        continuing,
                        span: Span::default(),
                    });
                }
                "break" => out.push(Stmt::Break),
                "continue" => out.push(Stmt::Continue),
                "printf" => {
                    let line = self.line();
                    let format = self.string()?;
                    let args = self.values_on(line)?;
                    out.push(Stmt::Printf { format, args });
                }
                "fail" => {
                    let line = self.line();
                    let message = self.string()?;
                    match self.values_on(line)?.as_slice() {
                        [at] => out.push(Stmt::Fail { message, at: *at }),
                        _ => return Err(self.error("`fail` takes a message and one value")),
                    }
                }
                w => return Err(self.error(format!("unknown statement `{w}`"))),
            }
        }
    }

    fn string_index(&self, k: &Kernel, s: &str) -> Result<u32, ParseError> {
        k.strings
            .iter()
            .position(|x| x == s)
            .map(|i| i as u32)
            .ok_or_else(|| self.error(format!("string {s:?} is not declared")))
    }

    /// `%N: TYPE = OPERATION OPERANDS`.
    fn expression(&mut self, k: &Kernel, functions: &[Function]) -> Result<Written, ParseError> {
        let line = self.line();
        let index = self.value()?.index();
        self.punct(':')?;
        let ty = self.ty()?;
        self.punct('=')?;
        let op = self.word()?;
        let expr = match op.as_str() {
            "float" => Expr::Float(self.number()?),
            "int" => Expr::Int(self.number()?),
            "bool" => Expr::Bool(self.number()?),
            "str" => {
                let s = self.string()?;
                Expr::Str(self.string_index(k, &s)?)
            }
            "compose" => Expr::Compose(self.values_on(line)?),
            "splat" => Expr::Splat(self.value()?, self.ty()?),
            "extract" => Expr::Extract(self.value()?, self.number()?),
            "input" => {
                let name = self.word()?;
                let i = k
                    .inputs
                    .iter()
                    .position(|i| i.name() == name)
                    .ok_or_else(|| self.error(format!("input `{name}` is not declared")))?;
                Expr::Input(i as u32)
            }
            "load" => Expr::Load(self.local(k)?),
            "load_elem" => Expr::LoadElem(self.local(k)?, self.value()?),
            "neg" => Expr::Unary(UnaryOp::Neg, self.value()?),
            "not" => Expr::Unary(UnaryOp::Not, self.value()?),
            "select" => Expr::Select {
                cond: self.value()?,
                accept: self.value()?,
                reject: self.value()?,
            },
            "convert" => Expr::Convert(self.value()?, self.ty()?),
            "call" => {
                let name = self.word()?;
                let f = functions
                    .iter()
                    .position(|f| f.name == name)
                    .ok_or_else(|| self.error(format!("function `{name}` is not defined")))?;
                Expr::Call(f as u32, self.values_on(line)?)
            }
            "table" => {
                let name = self.word()?;
                let t = k
                    .tables
                    .iter()
                    .position(|t| t.name == name)
                    .ok_or_else(|| self.error(format!("table `{name}` is not declared")))?;
                Expr::Table(t as u32, self.value()?)
            }
            "noise_texel" => Expr::NoiseTexel {
                texture: self.number()?,
                x: self.value()?,
                y: self.value()?,
            },
            "noise_sample" => Expr::NoiseSample {
                texture: self.number()?,
                x: self.value()?,
                y: self.value()?,
            },
            "point_id" => Expr::PointId,
            "scene_words" => Expr::SceneWords {
                width: self.number()?,
                at: self.value()?,
            },
            "format" => {
                let s = self.string()?;
                Expr::Format {
                    format: self.string_index(k, &s)?,
                    args: self.values_on(line)?,
                }
            }
            "image_size" => {
                let s = self.string()?;
                Expr::ImageSize {
                    file: self.string_index(k, &s)?,
                    axis: self.number()?,
                }
            }
            "image_texel" => {
                let s = self.string()?;
                Expr::ImageTexel {
                    file: self.string_index(k, &s)?,
                    channels: self.number()?,
                    channel: self.value()?,
                    x: self.value()?,
                    y: self.value()?,
                }
            }
            "deriv_u" | "deriv_v" => Expr::Deriv {
                value: self.value()?,
                wrt_v: op == "deriv_v",
            },
            other => {
                if let Some(b) = BINARY_OPS.into_iter().find(|b| binary_name(*b) == other) {
                    Expr::Binary(b, self.value()?, self.value()?)
                } else if let Some(f) = MathFn::from_name(other) {
                    Expr::Math(f, self.values_on(line)?)
                } else {
                    return Err(self.error(format!("unknown operation `{other}`")));
                }
            }
        };
        if self.toks.get(self.pos).is_some_and(|t| t.0 == line) && !self.at_punct('}') {
            return Err(ParseError {
                line,
                message: "more operands than the operation takes".into(),
            });
        }
        Ok(Written {
            index,
            line,
            expression: Expression { expr, ty },
        })
    }
}
