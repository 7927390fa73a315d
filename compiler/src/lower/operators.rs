//! Operators with RSL's typing rules: arithmetic, comparisons, logic,
//! dot and cross products, and the matrix operators.

use super::types::{conversion_cost, Base, SlTy};
use super::{Lowerer, Val};
use crate::ast::{self, BinOp};
use crate::diag::Code;
use crate::diag::Span;
use crate::ir::{BinaryOp, Expr, MathFn};

impl<'a> Lowerer<'a> {
    /// A chain of binary operators (`a + b * c - d`: `e` and its left
    /// operands), folded from its first operand in a loop, so a sum of
    /// thousands of terms costs no stack. `&&` and `||` take conditions.
    pub(super) fn binary_chain(&mut self, e: &'a ast::Expr, want: Option<SlTy>) -> Option<Val> {
        let (first, links) = e.chain();
        let logical = |op: BinOp| matches!(op, BinOp::And | BinOp::Or);
        let mut acc = match links.first() {
            Some((op, ..)) if logical(*op) => {
                let c = self.condition(first);
                c.map(|h| self.val(h, SlTy::BOOL))
            }
            Some(_) | None => self.expr(first, want),
        };
        let mut left_span = first.span;
        for (op, rhs, span) in links {
            acc = if logical(op) {
                let a = acc.and_then(|v| self.truth(v, left_span));
                let b = self.condition(rhs);
                let bop = if op == BinOp::And {
                    BinaryOp::And
                } else {
                    BinaryOp::Or
                };
                match (a, b) {
                    (Some(a), Some(b)) => Some(self.op(Expr::Binary(bop, a, b), SlTy::BOOL, span)),
                    _ => None,
                }
            } else {
                let b = self.expr(rhs, want);
                match (acc, b) {
                    (Some(a), Some(b)) => self.binary_vals(op, a, b, span, left_span, rhs.span),
                    _ => None,
                }
            };
            left_span = span;
        }
        acc
    }

    pub(super) fn binary_vals(
        &mut self,
        op: BinOp,
        a: Val,
        b: Val,
        span: Span,
        ls: Span,
        rs: Span,
    ) -> Option<Val> {
        let mismatch = |this: &mut Self| {
            this.error(
                Code::TypeMismatch,
                span,
                format!(
                    "operator `{}` cannot combine {} and {}",
                    op.symbol(),
                    a.ty,
                    b.ty
                ),
            )
            .add_secondary(ls, format!("{}", a.ty))
            .add_secondary(rs, format!("{}", b.ty));
            None
        };
        if a.ty.array.is_some()
            || b.ty.array.is_some()
            || a.ty.base == Base::Void
            || b.ty.base == Base::Void
        {
            return mismatch(self);
        }
        match op {
            BinOp::Dot => {
                if a.ty.is_triple()
                    && b.ty.is_triple()
                    && (a.ty.is_geometric() == b.ty.is_geometric())
                {
                    return Some(self.op(
                        Expr::Math(MathFn::Dot, vec![a.h, b.h]),
                        SlTy::FLOAT,
                        span,
                    ));
                }
                mismatch(self)
            }
            BinOp::Cross => {
                if a.ty.is_geometric() && b.ty.is_geometric() {
                    return Some(self.op(
                        Expr::Math(MathFn::Cross, vec![a.h, b.h]),
                        SlTy::VECTOR,
                        span,
                    ));
                }
                mismatch(self)
            }
            BinOp::Eq | BinOp::Ne | BinOp::Lt | BinOp::Gt | BinOp::Le | BinOp::Ge => {
                let ordered = !matches!(op, BinOp::Eq | BinOp::Ne);
                if a.ty.base == Base::String || b.ty.base == Base::String {
                    if a.ty != b.ty || ordered {
                        return mismatch(self);
                    }
                    // Known strings compare here; others by id at run time
                    // (ids are interned: equal strings, equal ids).
                    if let (Some(x), Some(y)) = (self.str_const(a.h), self.str_const(b.h)) {
                        let v = (x == y) == (op == BinOp::Eq);
                        return Some(self.op(Expr::Bool(v), SlTy::BOOL, span));
                    }
                    let bop = if op == BinOp::Eq {
                        BinaryOp::Eq
                    } else {
                        BinaryOp::Ne
                    };
                    return Some(self.op(Expr::Binary(bop, a.h, b.h), SlTy::BOOL, span));
                }
                let Some(ty) = self.common_type(a.ty, b.ty) else {
                    return mismatch(self);
                };
                if ordered && !ty.is_float() {
                    self.error(
                        Code::TypeMismatch,
                        span,
                        format!("`{}` compares floats, not {}", op.symbol(), ty),
                    );
                    return None;
                }
                let a = self.coerce(a, ty, ls)?;
                let b = self.coerce(b, ty, rs)?;
                let bop = match op {
                    BinOp::Eq => BinaryOp::Eq,
                    BinOp::Ne => BinaryOp::Ne,
                    BinOp::Lt => BinaryOp::Lt,
                    BinOp::Gt => BinaryOp::Gt,
                    BinOp::Le => BinaryOp::Le,
                    _ => BinaryOp::Ge,
                };
                Some(self.op(Expr::Binary(bop, a.h, b.h), SlTy::BOOL, span))
            }
            BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div => {
                let bop = match op {
                    BinOp::Add => BinaryOp::Add,
                    BinOp::Sub => BinaryOp::Sub,
                    BinOp::Mul => BinaryOp::Mul,
                    _ => BinaryOp::Div,
                };
                if a.ty.base == Base::String
                    || b.ty.base == Base::String
                    || a.ty.base == Base::Bool
                    || b.ty.base == Base::Bool
                {
                    return mismatch(self);
                }
                // Matrices.
                if a.ty.base == Base::Matrix || b.ty.base == Base::Matrix {
                    return self
                        .matrix_binary(bop, a, b, span)
                        .or_else(|| mismatch(self));
                }
                let ty = match (a.ty.is_float(), b.ty.is_float()) {
                    (true, true) => SlTy::FLOAT,
                    (true, false) => b.ty,
                    (false, true) => a.ty,
                    (false, false) => {
                        if a.ty == b.ty {
                            if a.ty.base == Base::Point && bop == BinaryOp::Sub {
                                SlTy::VECTOR
                            } else {
                                a.ty
                            }
                        } else if a.ty.is_geometric() && b.ty.is_geometric() {
                            if a.ty.base == Base::Point
                                && b.ty.base == Base::Point
                                && bop == BinaryOp::Sub
                            {
                                SlTy::VECTOR
                            } else if b.ty.base == Base::Point && a.ty.base != Base::Point {
                                SlTy::POINT
                            } else {
                                a.ty
                            }
                        } else {
                            return mismatch(self);
                        }
                    }
                };
                // Vec3 * float and Vec3 / float stay mixed; everything else
                // is widened to the result type.
                let (ah, bh) = if ty.is_triple()
                    && matches!(bop, BinaryOp::Mul | BinaryOp::Div)
                    && b.ty.is_float()
                {
                    (a.h, b.h)
                } else if ty.is_triple() && bop == BinaryOp::Mul && a.ty.is_float() {
                    (b.h, a.h)
                } else {
                    let a2 = self.coerce(
                        a,
                        SlTy {
                            base: ty.base,
                            array: None,
                        },
                        ls,
                    )?;
                    let b2 = self.coerce(
                        b,
                        SlTy {
                            base: ty.base,
                            array: None,
                        },
                        rs,
                    )?;
                    (a2.h, b2.h)
                };
                Some(self.op(Expr::Binary(bop, ah, bh), ty, span))
            }
            BinOp::And | BinOp::Or => unreachable!("handled by binary"),
        }
    }

    pub(super) fn matrix_binary(
        &mut self,
        bop: BinaryOp,
        a: Val,
        b: Val,
        span: Span,
    ) -> Option<Val> {
        let m = SlTy::MATRIX;
        match (a.ty.base, b.ty.base, bop) {
            (Base::Matrix, Base::Matrix, BinaryOp::Mul) => Some({
                let h = self.b.matmul(a.h, b.h, span);
                self.val(h, m)
            }),
            (Base::Matrix, Base::Matrix, BinaryOp::Div) => {
                let inv = self.b.inverse(b.h, span);
                Some({
                    let h = self.b.matmul(a.h, inv, span);
                    self.val(h, m)
                })
            }
            (Base::Matrix, Base::Matrix, BinaryOp::Add | BinaryOp::Sub) => {
                Some(self.op(Expr::Binary(bop, a.h, b.h), m, span))
            }
            (Base::Matrix, Base::Float, BinaryOp::Mul | BinaryOp::Div) => {
                Some(self.op(Expr::Binary(bop, a.h, b.h), m, span))
            }
            (Base::Float, Base::Matrix, BinaryOp::Mul) => {
                Some(self.op(Expr::Binary(bop, b.h, a.h), m, span))
            }
            (Base::Float, Base::Matrix, BinaryOp::Div) => {
                let inv = self.b.inverse(b.h, span);
                Some(self.op(Expr::Binary(BinaryOp::Mul, inv, a.h), m, span))
            }
            _ => None,
        }
    }

    /// The common type of two branches or operands, if one converts to the other.
    pub(super) fn common_type(&self, a: SlTy, b: SlTy) -> Option<SlTy> {
        if a == b {
            return Some(a);
        }
        if (!a.is_float() || b.is_float()) && conversion_cost(b, a).is_some() {
            return Some(a);
        }
        if conversion_cost(a, b).is_some() {
            return Some(b);
        }
        None
    }
}
