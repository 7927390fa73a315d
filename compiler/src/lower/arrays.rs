//! Resizable arrays (PRMan 13): `arraylength`, `resize`, `push`, `pop`
//! and `reserve`.

use super::builtins::ArrayOp;
use super::types::SlTy;
use super::{Lowerer, Val, H};
use crate::ast;
use crate::diag::Code;
use crate::diag::Span;
use crate::ir::{BinaryOp, Expr, MathFn, Stmt};

impl<'a> Lowerer<'a> {
    /// `arraylength(a)`: a resizable array's length, a fixed one's size.
    pub(super) fn array_length(&mut self, args: &'a [ast::Expr], span: Span) -> Option<Val> {
        let [array] = args else {
            self.error(Code::WrongArguments, span, "`arraylength` takes 1 argument");
            return None;
        };
        // Any array, read-only ones included.
        let v = self.expr(array, None)?;
        let (Some(local), Some(capacity)) = (v.arr, v.ty.array) else {
            self.error(
                Code::WrongArguments,
                array.span,
                format!("`arraylength` takes an array, not a {}", v.ty),
            );
            return None;
        };
        Some(match self.lengths.get(&local).copied() {
            Some(l) => self.op(Expr::Load(l), SlTy::FLOAT, span),
            None => self.op(Expr::Float(capacity as f64), SlTy::FLOAT, span),
        })
    }

    /// `push(a, v)`, `pop(a)`, `resize(a, n)` and `reserve(a, n)` of a
    /// resizable array. Growing past [`super::MAX_RESIZABLE_ARRAY`] stops
    /// the run with an error here.
    pub(super) fn array_op(
        &mut self,
        op: ArrayOp,
        args: &'a [ast::Expr],
        span: Span,
    ) -> Option<Val> {
        let name = match op {
            ArrayOp::Push => "push",
            ArrayOp::Pop => "pop",
            ArrayOp::Resize => "resize",
            ArrayOp::Reserve => "reserve",
        };
        let arity = match op {
            ArrayOp::Pop => 1,
            ArrayOp::Push | ArrayOp::Resize | ArrayOp::Reserve => 2,
        };
        if args.len() != arity {
            self.error(
                Code::WrongArguments,
                span,
                format!(
                    "`{name}` takes {arity} argument{}",
                    if arity == 1 { "" } else { "s" }
                ),
            );
            return None;
        }
        let (local, ty, index) = self.lvalue(&args[0])?;
        let (Some(capacity), None) = (ty.array, index) else {
            self.error(
                Code::WrongArguments,
                args[0].span,
                format!("`{name}` takes an array variable, not a {}", ty.elem()),
            );
            return None;
        };
        let Some(length) = self.lengths.get(&local).copied() else {
            self.error(Code::WrongArguments, args[0].span, format!("`{name}` changes the length of a resizable array; this one has a fixed size of {capacity}"))
                .notes
                .push("help: declare it without a size, as `float a[];`".into());
            return None;
        };
        let elem = ty.elem();
        let current = self.op(Expr::Load(length), SlTy::FLOAT, span);
        let max = self.fconst(capacity as f64, span);
        let overflow = |this: &mut Self, past: H, what: String| {
            this.begin_block();
            this.push_stmt(Stmt::Fail {
                message: what,
                at: past,
            });
            let accept = this.end_block();
            (accept, past)
        };
        match op {
            ArrayOp::Push => {
                let v = self.expr_as(&args[1], elem)?;
                let full = self.push_expr(Expr::Binary(BinaryOp::Ge, current.h, max), span);
                let (accept, _) = overflow(
                    self,
                    full,
                    format!("`push` past the {capacity} elements a resizable array holds"),
                );
                self.begin_block();
                let at = self.push_expr(Expr::Convert(current.h, crate::ir::Ty::Int), span);
                self.store_at(local, Some(at), v.h);
                let one = self.fconst(1.0, span);
                let grown = self.push_expr(Expr::Binary(BinaryOp::Add, current.h, one), span);
                self.store(length, grown);
                let reject = self.end_block();
                self.push_stmt(Stmt::If {
                    cond: full,
                    accept,
                    reject,
                });
                Some(self.op(Expr::Float(0.0), SlTy::VOID, span))
            }
            ArrayOp::Pop => {
                // The last element, and one fewer; an empty array stays
                // empty and gives its first element (0).
                let zero = self.fconst(0.0, span);
                let one = self.fconst(1.0, span);
                let less = self.push_expr(Expr::Binary(BinaryOp::Sub, current.h, one), span);
                let last = self.push_expr(Expr::Math(MathFn::Max, vec![less, zero]), span);
                let at = self.push_expr(Expr::Convert(last, crate::ir::Ty::Int), span);
                let value = self.op(Expr::LoadElem(local, at), elem, span);
                self.store(length, last);
                Some(value)
            }
            ArrayOp::Resize | ArrayOp::Reserve => {
                let n = self.expr_as(&args[1], SlTy::FLOAT)?;
                let zero = self.fconst(0.0, span);
                let whole = self.push_expr(Expr::Math(MathFn::Floor, vec![n.h]), span);
                let wanted = self.push_expr(Expr::Math(MathFn::Max, vec![whole, zero]), span);
                let past = self.push_expr(Expr::Binary(BinaryOp::Gt, wanted, max), span);
                let (accept, _) = overflow(
                    self,
                    past,
                    format!("`{name}` past the {capacity} elements a resizable array holds"),
                );
                self.begin_block();
                if op == ArrayOp::Resize {
                    self.store(length, wanted);
                }
                let reject = self.end_block();
                self.push_stmt(Stmt::If {
                    cond: past,
                    accept,
                    reject,
                });
                Some(self.op(Expr::Float(0.0), SlTy::VOID, span))
            }
        }
    }
}
