//! What a shader asks of the renderer: `gather` and the answers of
//! `option`, `attribute`, `rendererinfo` and `textureinfo` stored in the
//! caller's variable.

use super::types::{Base, SlTy};
use super::{Lowerer, Val, H};
use crate::ast;
use crate::diag::Code;
use crate::diag::Span;
use crate::ir::{Expr, Stmt};
use crate::lower::ParamValue;

impl<'a> Lowerer<'a> {
    /// `gather(category, P, dir, angle, samples, "name", variable, ...)`,
    /// the condition of a gather statement. Salt traces no rays from
    /// shaders, so every sample misses: the condition is 0 and the
    /// statement runs its `else` branch; the hit branch is checked all
    /// the same. The variables keep their values, as they do on a miss.
    pub(super) fn gather(&mut self, args: &'a [ast::Expr], span: Span) -> Option<Val> {
        if args.len() < 5 || args.len().is_multiple_of(2) {
            self.error(Code::WrongArguments,
                span,
                format!("`gather` takes a category, a point, a direction, a cone angle and a sample count, then pairs of an output name and a variable ({} arguments given)", args.len()),
            );
            return None;
        }
        let string = self.expr(&args[0], Some(SlTy::STRING))?;
        self.str_arg(&string, &args[0])?;
        self.expr_as(&args[1], SlTy::POINT)?;
        self.expr_as(&args[2], SlTy::VECTOR)?;
        self.expr_as(&args[3], SlTy::FLOAT)?;
        self.expr_as(&args[4], SlTy::FLOAT)?;
        for pair in args[5..].chunks(2) {
            let name = self.expr(&pair[0], Some(SlTy::STRING))?;
            self.str_arg(&name, &pair[0])?;
            if !matches!(
                pair[1].kind,
                ast::ExprKind::Ident(_) | ast::ExprKind::Index { .. }
            ) {
                self.error(
                    Code::WrongArguments,
                    pair[1].span,
                    "`gather` writes its results to variables; this is not one",
                );
                return None;
            }
            self.expr(&pair[1], None)?;
        }
        self.warn_once(Code::Unsupported,
            "gather",
            span,
            "`gather` finds no hits: Salt does not ray trace from shaders, so every sample misses and the `else` branch runs",
        );
        Some(self.op(Expr::Float(0.0), SlTy::FLOAT, span))
    }
}

impl<'a> Lowerer<'a> {
    /// Stores a query's answer in `target` when it fits the variable's
    /// type (a float, a triple or matrix of as many numbers, a float
    /// array of as many elements, a string): 1, or 0 with the variable
    /// unchanged (an unknown name, or an answer of another shape).
    pub(super) fn answer_query(
        &mut self,
        answer: Option<ParamValue>,
        target: &'a ast::Expr,
        span: Span,
    ) -> Option<Val> {
        let (local, ty, index) = self.lvalue(target)?;
        let elem = ty.elem();
        let numbers = |v: &ParamValue| -> Option<Vec<f64>> {
            match v {
                ParamValue::Float(f) => Some(vec![*f]),
                ParamValue::Triple(t) => Some(t.to_vec()),
                ParamValue::Matrix(m) => Some(m.to_vec()),
                ParamValue::Array(a) => Some(a.clone()),
                ParamValue::Str(_) => None,
            }
        };
        let stored = match (&answer, ty.array, index) {
            (None, _, _) => false,
            (Some(ParamValue::Str(text)), None, None) if elem.base == Base::String => {
                if let ast::ExprKind::Ident(name) = &target.kind {
                    for scope in self.scopes.iter_mut().rev() {
                        if let Some(super::Sym::Var { str_value, .. }) = scope.get_mut(name) {
                            *str_value = Some(text.clone());
                            break;
                        }
                    }
                }
                let id = self.string_id(text);
                let h = self.push_expr(Expr::Str(id), span);
                self.store(local, h);
                true
            }
            (Some(v), Some(_), None) => match numbers(v) {
                Some(nums)
                    if elem.is_float() && Some(nums.len()) == ty.array.map(|n| n as usize) =>
                {
                    for (i, x) in nums.iter().enumerate() {
                        let at = self.push_expr(Expr::Int(i as i32), span);
                        let value = self.fconst(*x, span);
                        self.push_stmt(Stmt::StoreElem {
                            local,
                            index: at,
                            value,
                        });
                    }
                    true
                }
                _ => false,
            },
            (Some(v), _, _) => {
                let width = elem.ir().width();
                match numbers(v) {
                    Some(nums) if elem.base != Base::String && nums.len() == width => {
                        let comps: Vec<H> = nums.iter().map(|x| self.fconst(*x, span)).collect();
                        let value = if width == 1 {
                            comps[0]
                        } else {
                            self.push_expr(Expr::Compose(comps), span)
                        };
                        self.store_at(local, index, value);
                        true
                    }
                    _ => false,
                }
            }
        };
        let result = if stored { 1.0 } else { 0.0 };
        Some(self.op(Expr::Float(result), SlTy::FLOAT, span))
    }
}
