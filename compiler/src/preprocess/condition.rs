//! The integer expressions of `#if` and `#elif`.

use super::PToken;
use crate::diag::Span;
use crate::lexer::Token;

/// The value of a macro-expanded `#if` expression, or the place and text
/// of its error.
pub(super) fn evaluate(toks: &[PToken]) -> Result<i64, (Span, String)> {
    let mut p = CondParser {
        toks,
        pos: 0,
        err: None,
        unevaluated: 0,
        depth: 0,
    };
    let v = p.ternary();
    if p.err.is_none() && p.pos < toks.len() {
        p.err = Some((
            toks[p.pos].span,
            format!("unexpected `{}` in `#if` expression", toks[p.pos].tok),
        ));
    }
    match p.err {
        Some(e) => Err(e),
        None => Ok(v),
    }
}

/// Integer expressions of `#if`, as cpp evaluates them (identifiers left
/// after expansion are 0). `&&`, `||` and `?:` short-circuit: an operand
/// that is not evaluated cannot fail (`#if 0 && 1/0` is false). Nesting
/// is limited to [`crate::parse::MAX_DEPTH`] levels of parentheses and
/// unary operators, so no expression overflows the stack.
struct CondParser<'t> {
    toks: &'t [PToken],
    pos: usize,
    err: Option<(Span, String)>,
    /// How many enclosing operands are not evaluated.
    unevaluated: u32,
    /// Current nesting of parentheses and unary operators.
    depth: u32,
}

impl CondParser<'_> {
    fn peek(&self) -> Option<&Token> {
        self.toks.get(self.pos).map(|t| &t.tok)
    }

    fn fail(&mut self, msg: &str) -> i64 {
        if self.err.is_none() {
            let span = self
                .toks
                .get(self.pos)
                .or(self.toks.last())
                .map(|t| t.span)
                .unwrap_or_default();
            self.err = Some((span, msg.to_string()));
        }
        0
    }

    /// `f` as an operand that is evaluated only when `evaluated`.
    fn operand(&mut self, evaluated: bool, f: impl FnOnce(&mut Self) -> i64) -> i64 {
        if !evaluated {
            self.unevaluated += 1;
        }
        let v = f(self);
        if !evaluated {
            self.unevaluated -= 1;
        }
        v
    }

    fn ternary(&mut self) -> i64 {
        let c = self.binary(0);
        if self.peek() == Some(&Token::Question) {
            self.pos += 1;
            let a = self.operand(c != 0, Self::ternary);
            if self.peek() != Some(&Token::Colon) {
                return self.fail("expected `:` in `#if` expression");
            }
            self.pos += 1;
            let b = self.operand(c == 0, Self::ternary);
            return if c != 0 { a } else { b };
        }
        c
    }

    fn binary(&mut self, level: usize) -> i64 {
        const LEVELS: &[&[Token]] = &[
            &[Token::OrOr],
            &[Token::AndAnd],
            &[Token::Pipe],
            &[Token::Caret],
            &[Token::Amp],
            &[Token::EqEq, Token::NotEq],
            &[Token::Lt, Token::Gt, Token::Le, Token::Ge],
            &[Token::Shl, Token::Shr],
            &[Token::Plus, Token::Minus],
            &[Token::Star, Token::Slash, Token::Percent],
        ];
        if level == LEVELS.len() {
            return self.unary();
        }
        let mut l = self.binary(level + 1);
        while let Some(op) = self.peek().filter(|t| LEVELS[level].contains(t)).cloned() {
            self.pos += 1;
            let evaluated = match op {
                Token::OrOr => l == 0,
                Token::AndAnd => l != 0,
                _ => true,
            };
            let r = self.operand(evaluated, |p| p.binary(level + 1));
            l = match op {
                Token::OrOr => (l != 0 || r != 0) as i64,
                Token::AndAnd => (l != 0 && r != 0) as i64,
                Token::Pipe => l | r,
                Token::Caret => l ^ r,
                Token::Amp => l & r,
                Token::EqEq => (l == r) as i64,
                Token::NotEq => (l != r) as i64,
                Token::Lt => (l < r) as i64,
                Token::Gt => (l > r) as i64,
                Token::Le => (l <= r) as i64,
                Token::Ge => (l >= r) as i64,
                Token::Shl => l.wrapping_shl(r as u32),
                Token::Shr => l.wrapping_shr(r as u32),
                Token::Plus => l.wrapping_add(r),
                Token::Minus => l.wrapping_sub(r),
                Token::Star => l.wrapping_mul(r),
                Token::Slash | Token::Percent if r == 0 && self.unevaluated > 0 => 0,
                Token::Slash | Token::Percent if r == 0 => {
                    self.pos -= 1;
                    return self.fail("division by zero in `#if` expression");
                }
                Token::Slash => l.wrapping_div(r),
                _ => l.wrapping_rem(r),
            };
        }
        l
    }

    fn unary(&mut self) -> i64 {
        let Some(t) = self.peek().cloned() else {
            return self.fail("expected a value in `#if` expression");
        };
        // MAX_DEPTH operators or parentheses around the innermost value.
        if self.depth > crate::parse::MAX_DEPTH {
            return self.fail(&format!(
                "`#if` expression nested deeper than {} levels",
                crate::parse::MAX_DEPTH
            ));
        }
        self.depth += 1;
        let v = self.unary_at(t);
        self.depth -= 1;
        v
    }

    fn unary_at(&mut self, t: Token) -> i64 {
        self.pos += 1;
        match t {
            Token::Not => (self.unary() == 0) as i64,
            Token::Minus => self.unary().wrapping_neg(),
            Token::Plus => self.unary(),
            Token::Tilde => !self.unary(),
            Token::LParen => {
                let v = self.ternary();
                if self.peek() != Some(&Token::RParen) {
                    return self.fail("expected `)` in `#if` expression");
                }
                self.pos += 1;
                v
            }
            Token::Number(n) => n as i64,
            t if t.word().is_some() => 0,
            _ => {
                self.pos -= 1;
                self.fail("expected a value in `#if` expression")
            }
        }
    }
}
