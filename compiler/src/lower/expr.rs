//! Expressions: names, operators with RSL's typing rules, casts with
//! coordinate and colour spaces, and calls of user and built-in functions.

use super::builtins::{self, Op, Special, P};
use super::types::{conversion_cost, Base, SlTy};
use super::{Lowerer, Sym, Val, H};
use crate::ast::{self, BinOp, ExprKind, UnOp};
use crate::diag::{Diagnostic, Span};
use crate::ir::{BinaryOp, Expr, Handle, Local, MathFn, NoiseKind, Stmt, Ty, UnaryOp};
use crate::noise::{expand, spec::Spec};

const SPACES: &[&str] = &[
    "current", "camera", "world", "object", "shader", "screen", "raster", "NDC",
];
const COLOR_SPACES: &[&str] = &["rgb", "hsv", "hsl", "XYZ", "YIQ"];

impl<'a> Lowerer<'a> {
    /// The value `h` as RSL type `ty`. The IR type the builder inferred
    /// must be `ty`'s: a mismatch is a bug in the lowering, reported as an
    /// internal error rather than left for a backend to trip over.
    fn val(&mut self, h: H, ty: SlTy) -> Val {
        if ty != SlTy::VOID && ty.array.is_none() && self.b.ty(h) != ty.ir() {
            self.error(
                self.b.kernel().exprs().span(h),
                format!(
                    "internal error: a {ty} lowered to IR of type {:?}",
                    self.b.ty(h)
                ),
            );
        }
        Val { h, ty, arr: None }
    }

    fn op(&mut self, expr: Expr, ty: SlTy, span: Span) -> Val {
        let h = self.push_expr(expr, span);
        self.val(h, ty)
    }

    /// Lowers `e` and converts it to `ty`.
    pub(super) fn expr_as(&mut self, e: &'a ast::Expr, ty: SlTy) -> Option<Val> {
        let v = self.expr(e, Some(ty))?;
        self.coerce(v, ty, e.span)
    }

    /// Converts a value to `to` by RSL's implicit rules.
    pub(super) fn coerce(&mut self, v: Val, to: SlTy, span: Span) -> Option<Val> {
        if v.ty == to {
            return Some(v);
        }
        match conversion_cost(v.ty, to) {
            Some(0 | 1) => Some(Val { ty: to, ..v }),
            Some(_) => {
                let h = self.push_expr(Expr::Splat(v.h, to.ir()), span);
                Some(self.val(h, to))
            }
            None => {
                let mut d = crate::diag::Diagnostic::error(
                    span,
                    format!("type mismatch: expected {to}, found {}", v.ty),
                )
                .with_label(format!("this is a {}", v.ty));
                if v.ty.is_triple() && to.is_triple() {
                    d = d.with_note(format!(
                        "help: convert explicitly with a cast: `{} (...)`",
                        to
                    ));
                } else if v.ty.base == Base::Bool {
                    d = d
                        .with_note("help: a comparison is not a number in RSL; use `cond ? 1 : 0`");
                }
                self.diags.push(d);
                None
            }
        }
    }

    pub(super) fn expr(&mut self, e: &'a ast::Expr, want: Option<SlTy>) -> Option<Val> {
        let span = e.span;
        match &e.kind {
            ExprKind::Number(n) => Some(self.op(Expr::Float(*n), SlTy::FLOAT, span)),
            ExprKind::Str(s) => {
                let id = self.string_id(s);
                Some(self.op(Expr::Str(id), SlTy::STRING, span))
            }
            ExprKind::Ident(name) => self.ident(name, span),
            ExprKind::Tuple(items) => self.tuple(items, want, span),
            ExprKind::ArrayLit(_) => {
                self.error(span, "`{ ... }` is only allowed as an array initializer");
                None
            }
            ExprKind::Unary { op, operand } => {
                let v = self.expr(operand, want)?;
                match op {
                    UnOp::Neg
                        if v.ty.array.is_none()
                            && v.ty.base != Base::String
                            && v.ty.base != Base::Bool =>
                    {
                        Some(self.op(Expr::Unary(UnaryOp::Neg, v.h), v.ty, span))
                    }
                    UnOp::Not => {
                        let c = self.truth(v, operand.span)?;
                        Some(self.op(Expr::Unary(UnaryOp::Not, c), SlTy::BOOL, span))
                    }
                    _ => {
                        self.error(span, format!("cannot negate a {}", v.ty));
                        None
                    }
                }
            }
            ExprKind::Binary { op, lhs, rhs } => self.binary(*op, lhs, rhs, want, span),
            ExprKind::Assign { op, target, value } => self.assign(*op, target, value, span),
            ExprKind::Cond {
                cond,
                then,
                otherwise,
            } => {
                let c = self.condition(cond)?;
                let a = self.expr(then, want);
                let b = self.expr(otherwise, want);
                let (a, b) = (a?, b?);
                let ty = self.common_type(a.ty, b.ty).or(want);
                let Some(ty) = ty else {
                    self.error(
                        span,
                        format!(
                            "the branches of `?:` have different types: {} and {}",
                            a.ty, b.ty
                        ),
                    );
                    return None;
                };
                let a = self.coerce(a, ty, then.span)?;
                let b = self.coerce(b, ty, otherwise.span)?;
                Some(self.op(
                    Expr::Select {
                        cond: c,
                        accept: a.h,
                        reject: b.h,
                    },
                    ty,
                    span,
                ))
            }
            ExprKind::Cast { ty, space, operand } => {
                self.cast(SlTy::from_ast(*ty), space.as_ref(), operand, span)
            }
            ExprKind::Index { base, index } => {
                let b = self.expr(base, None)?;
                let Some(arr) = b.arr else {
                    self.error(base.span, format!("cannot index a {}", b.ty))
                        .notes
                        .push("help: use xcomp()/comp() for components of a triple".into());
                    return None;
                };
                let i = self.expr_as(index, SlTy::FLOAT)?;
                let ih = self.push_expr(Expr::Convert(i.h, Ty::Int), index.span);
                Some(self.op(Expr::LoadElem(arr, ih), b.ty.elem(), span))
            }
            ExprKind::Call { name, args } => self.call(name, args, want, span),
        }
    }

    fn ident(&mut self, name: &str, span: Span) -> Option<Val> {
        match self.lookup(name).cloned() {
            Some(Sym::Var {
                local,
                ty,
                str_value,
                ..
            }) => {
                if ty.array.is_some() {
                    let dummy = self.push_expr(Expr::Float(0.0), span);
                    return Some(Val {
                        h: dummy,
                        ty,
                        arr: Some(local),
                    });
                }
                if ty.base == Base::String {
                    let Some(s) = str_value else {
                        self.error(
                            span,
                            format!("the value of string `{name}` is not known at compile time"),
                        );
                        return None;
                    };
                    let id = self.string_id(&s);
                    return Some(self.op(Expr::Str(id), ty, span));
                }
                Some(self.op(Expr::Load(local), ty, span))
            }
            Some(Sym::Funcs(_)) => {
                self.error(
                    span,
                    format!("`{name}` is a function; call it with `{name}(...)`"),
                );
                None
            }
            None => {
                if name == "PI" {
                    return Some(self.op(Expr::Float(std::f64::consts::PI), SlTy::FLOAT, span));
                }
                if let Some(lv) = self.light_vars.last() {
                    let (l, cl) = (lv.l, lv.cl);
                    if name == "L" {
                        return Some(self.op(Expr::Load(l), SlTy::VECTOR, span));
                    }
                    if name == "Cl" {
                        return Some(self.op(Expr::Load(cl), SlTy::COLOR, span));
                    }
                }
                if let Some((gty, _)) = super::globals::lookup(self.kind, name)
                    .filter(|_| !self.inline_stack.is_empty())
                {
                    self.error(
                        span,
                        format!("global `{name}` is not visible in a function without `extern`"),
                    )
                    .add_note(format!(
                        "help: declare it in the function: `extern {gty} {name};`"
                    ));
                    return None;
                }
                if let Some((local, ty, _)) = self.global(name, span) {
                    return Some(self.op(Expr::Load(local), ty, span));
                }
                self.unknown_name(name, span);
                None
            }
        }
    }

    fn unknown_name(&mut self, name: &str, span: Span) {
        if (name == "L" || name == "Cl") && self.kind == crate::ast::ShaderKind::Surface {
            self.error(
                span,
                format!("`{name}` is only defined inside an `illuminance` loop"),
            );
            return;
        }
        if super::globals::exists_elsewhere(name) {
            let kinds = super::globals::kinds_with(name).join(", ");
            self.error(
                span,
                format!("`{name}` is not available in {} shaders", self.kind.name()),
            )
            .notes
            .push(format!("note: `{name}` is a global of {kinds} shaders"));
            return;
        }
        let d = self.error(span, format!("unknown identifier `{name}`"));
        d.label = "not declared".into();
        if let Some(best) = similar_name(name, &self_names_placeholder()) {
            d.notes.push(format!("help: did you mean `{best}`?"));
        }
    }

    /// The common type of two branches or operands, if one converts to the other.
    fn common_type(&self, a: SlTy, b: SlTy) -> Option<SlTy> {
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

    fn tuple(&mut self, items: &'a [ast::Expr], want: Option<SlTy>, span: Span) -> Option<Val> {
        match items.len() {
            3 => {
                let mut hs = Vec::new();
                for it in items {
                    hs.push(self.expr_as(it, SlTy::FLOAT));
                }
                let hs: Option<Vec<H>> = hs.into_iter().map(|v| v.map(|v| v.h)).collect();
                let ty = want.filter(|w| w.is_triple()).unwrap_or(SlTy::POINT);
                Some(self.op(Expr::Compose(hs?), ty, span))
            }
            16 => {
                let mut hs = Vec::new();
                for it in items {
                    hs.push(self.expr_as(it, SlTy::FLOAT));
                }
                let hs: Option<Vec<H>> = hs.into_iter().map(|v| v.map(|v| v.h)).collect();
                Some(self.op(Expr::Compose(hs?), SlTy::MATRIX, span))
            }
            n => {
                self.error(span, format!("a parenthesized list must have 3 (a triple) or 16 (a matrix) elements, not {n}"));
                None
            }
        }
    }

    fn binary(
        &mut self,
        op: BinOp,
        lhs: &'a ast::Expr,
        rhs: &'a ast::Expr,
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        if matches!(op, BinOp::And | BinOp::Or) {
            let a = self.condition(lhs);
            let b = self.condition(rhs);
            let bop = if op == BinOp::And {
                BinaryOp::And
            } else {
                BinaryOp::Or
            };
            return Some(self.op(Expr::Binary(bop, a?, b?), SlTy::BOOL, span));
        }
        let a = self.expr(lhs, want);
        let b = self.expr(rhs, want);
        let (a, b) = (a?, b?);
        self.binary_vals(op, a, b, span, lhs.span, rhs.span)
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
                    if a.ty == b.ty && !ordered {
                        // Strings are compile-time constants.
                        let (x, y) = (self.str_const(a.h), self.str_const(b.h));
                        let eq = x == y;
                        let v = if op == BinOp::Eq { eq } else { !eq };
                        return Some(self.op(Expr::Bool(v), SlTy::BOOL, span));
                    }
                    return mismatch(self);
                }
                let Some(ty) = self.common_type(a.ty, b.ty) else {
                    return mismatch(self);
                };
                if ordered && !ty.is_float() {
                    self.error(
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

    fn matrix_binary(&mut self, bop: BinaryOp, a: Val, b: Val, span: Span) -> Option<Val> {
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

    fn assign(
        &mut self,
        op: Option<BinOp>,
        target: &'a ast::Expr,
        value: &'a ast::Expr,
        span: Span,
    ) -> Option<Val> {
        let (local, ty, index) = self.lvalue(target)?;
        let elem = ty.elem();
        let v = match op {
            None => self.expr_as(value, elem)?,
            Some(bop) => {
                let cur = match index {
                    Some(i) => self.op(Expr::LoadElem(local, i), elem, target.span),
                    None => self.op(Expr::Load(local), elem, target.span),
                };
                let rhs = self.expr(value, Some(elem))?;
                let r = self.binary_vals(bop, cur, rhs, span, target.span, value.span)?;
                self.coerce(r, elem, span)?
            }
        };
        if elem.base == Base::String {
            let s = self.str_const(v.h);
            if let ast::ExprKind::Ident(name) = &target.kind {
                for scope in self.scopes.iter_mut().rev() {
                    if let Some(Sym::Var { str_value, .. }) = scope.get_mut(name) {
                        *str_value = s;
                        break;
                    }
                }
            }
        }
        match index {
            Some(i) => self.push_stmt(Stmt::StoreElem {
                local,
                index: i,
                value: v.h,
            }),
            None => self.store(local, v.h),
        }
        Some(v)
    }

    /// The local (and element index) an assignment writes.
    fn lvalue(&mut self, target: &'a ast::Expr) -> Option<(Handle<Local>, SlTy, Option<H>)> {
        match &target.kind {
            ExprKind::Ident(name) => match self.lookup(name).cloned() {
                Some(Sym::Var {
                    local,
                    ty,
                    writable,
                    ..
                }) => {
                    if !writable {
                        self.read_only(name, target.span);
                        return None;
                    }
                    Some((local, ty, None))
                }
                Some(Sym::Funcs(_)) => {
                    self.error(target.span, format!("cannot assign to function `{name}`"));
                    None
                }
                None => {
                    if self.light_vars.last().is_some() && (name == "L" || name == "Cl") {
                        self.read_only(name, target.span);
                        return None;
                    }
                    if !self.inline_stack.is_empty()
                        && super::globals::lookup(self.kind, name).is_some()
                    {
                        self.error(
                            target.span,
                            format!(
                                "global `{name}` is not visible in a function without `extern`"
                            ),
                        );
                        return None;
                    }
                    match self.global(name, target.span) {
                        Some((l, ty, true)) => Some((l, ty, None)),
                        Some((_, _, false)) => {
                            self.read_only(name, target.span);
                            None
                        }
                        None => {
                            self.unknown_name(name, target.span);
                            None
                        }
                    }
                }
            },
            ExprKind::Index { base, index } => {
                let (local, ty, _) = self.lvalue(base)?;
                if ty.array.is_none() {
                    self.error(base.span, format!("cannot index a {ty}"));
                    return None;
                }
                let i = self.expr_as(index, SlTy::FLOAT)?;
                let ih = self.push_expr(Expr::Convert(i.h, Ty::Int), index.span);
                Some((local, ty, Some(ih)))
            }
            _ => {
                self.error(target.span, "this cannot be assigned to")
                    .set_label("not a variable");
                None
            }
        }
    }

    fn read_only(&mut self, name: &str, span: Span) {
        let kind = self.kind.name();
        let ty = super::globals::lookup(self.kind, name)
            .map(|g| g.0.to_string())
            .unwrap_or_else(|| "float".into());
        self.error(
            span,
            format!("cannot assign to `{name}`: it is read-only in {kind} shaders"),
        )
        .set_label("read-only")
        .add_note(format!(
            "help: copy it into a local variable first: `{ty} my{name} = {name};`"
        ));
    }

    fn space_matrix(&mut self, space: &str, inverse: bool, span: Span) -> Option<H> {
        if space == "current" || space == "camera" {
            return None;
        }
        let known = match (space, self.shader_space) {
            ("shader", Some(m)) => Some(m),
            _ => self
                .opts
                .spaces
                .iter()
                .find(|(n, _)| n == space)
                .map(|(_, m)| *m),
        };
        if let Some(m) = known {
            // Folded: the scene fixes this space for the whole kernel.
            let m = if inverse {
                crate::linalg::inverse(&m)
            } else {
                m
            };
            let comps: Vec<H> = m.iter().map(|x| self.fconst(*x, span)).collect();
            return Some(self.push_expr(Expr::Compose(comps), span));
        }
        if !SPACES.contains(&space) {
            self.warn_once(
                "space",
                span,
                &format!(
                    "coordinate system \"{space}\" must be defined by the scene (CoordinateSystem)"
                ),
            );
        }
        let kind = crate::ir::InputKind::Space {
            name: space.to_string(),
            inverse,
        };
        let idx = self.b.input(kind, Ty::Mat4);
        Some(self.push_expr(Expr::Input(idx), span))
    }

    /// Transforms a point, vector or normal (by `base`) by matrix `m`.
    fn transform_by(&mut self, base: Base, m: H, v: H, span: Span) -> H {
        match base {
            Base::Point => self.b.transform_point(m, v, span),
            Base::Normal => self.b.transform_normal(m, v, span),
            _ => self.b.transform_vector(m, v, span),
        }
    }

    /// Transforms a triple between named spaces (`from` to `to`).
    fn transform_between(&mut self, v: Val, from: &str, to: &str, span: Span) -> Val {
        let mut h = v.h;
        if let Some(m) = self.space_matrix(from, false, span) {
            h = self.transform_by(v.ty.base, m, h, span);
        }
        if let Some(m) = self.space_matrix(to, true, span) {
            h = self.transform_by(v.ty.base, m, h, span);
        }
        self.val(h, v.ty)
    }

    fn cast(
        &mut self,
        ty: SlTy,
        space: Option<&(String, Span)>,
        operand: &'a ast::Expr,
        span: Span,
    ) -> Option<Val> {
        let v = self.expr(operand, Some(ty))?;
        if ty.base == Base::Void || ty.base == Base::String {
            self.error(span, format!("cannot cast to {ty}"));
            return None;
        }
        let v = if v.ty.is_triple() && ty.is_triple() {
            Val { ty, ..v }
        } else {
            self.coerce(v, ty, operand.span)?
        };
        let Some((name, sspan)) = space else {
            return Some(v);
        };
        if ty.base == Base::Color {
            if !COLOR_SPACES.contains(&name.as_str()) {
                self.error(*sspan, format!("unknown color space \"{name}\""))
                    .notes
                    .push(format!(
                        "help: valid color spaces are {}",
                        COLOR_SPACES.join(", ")
                    ));
                return None;
            }
            return Some(self.color_to_rgb(v, name, span));
        }
        if ty.is_geometric() || ty.base == Base::Matrix {
            if ty.base == Base::Matrix {
                // matrix "space" (m): m given in `space`, to current.
                return match self.space_matrix(name, false, span) {
                    Some(m) => Some({
                        let h = self.b.matmul(v.h, m, span);
                        self.val(h, ty)
                    }),
                    None => Some(v),
                };
            }
            return Some(self.transform_between(v, name, "current", span));
        }
        self.error(*sspan, format!("a {ty} cast takes no space name"));
        None
    }

    fn rgb_matrix(&mut self, v: H, rows: [[f64; 3]; 3], span: Span) -> H {
        let mut comps = Vec::new();
        for r in rows {
            let row = self.vconst3(r, span);
            comps.push(self.push_expr(Expr::Math(MathFn::Dot, vec![row, v]), span));
        }
        self.push_expr(Expr::Compose(comps), span)
    }

    pub(super) fn vconst3(&mut self, v: [f64; 3], span: Span) -> H {
        let c: Vec<H> = v.iter().map(|x| self.fconst(*x, span)).collect();
        self.push_expr(Expr::Compose(c), span)
    }

    /// Converts a colour given in `space` to RGB.
    fn color_to_rgb(&mut self, v: Val, space: &str, span: Span) -> Val {
        let h = match space {
            "hsv" => self.hsv_to_rgb(v.h, span),
            "hsl" => {
                // hsl -> hsv: v = l + s*min(l, 1-l); s' = v == 0 ? 0 : 2(1 - l/v)
                let hh = self.push_expr(Expr::Extract(v.h, 0), span);
                let s = self.push_expr(Expr::Extract(v.h, 1), span);
                let l = self.push_expr(Expr::Extract(v.h, 2), span);
                let one = self.fconst(1.0, span);
                let oml = self.push_expr(Expr::Binary(BinaryOp::Sub, one, l), span);
                let m = self.push_expr(Expr::Math(MathFn::Min, vec![l, oml]), span);
                let sm = self.push_expr(Expr::Binary(BinaryOp::Mul, s, m), span);
                let vv = self.push_expr(Expr::Binary(BinaryOp::Add, l, sm), span);
                let ratio = self.push_expr(Expr::Binary(BinaryOp::Div, l, vv), span);
                let omr = self.push_expr(Expr::Binary(BinaryOp::Sub, one, ratio), span);
                let two = self.fconst(2.0, span);
                let s2 = self.push_expr(Expr::Binary(BinaryOp::Mul, two, omr), span);
                let zero = self.fconst(0.0, span);
                let isz = self.push_expr(Expr::Binary(BinaryOp::Le, vv, zero), span);
                let s3 = self.push_expr(
                    Expr::Select {
                        cond: isz,
                        accept: zero,
                        reject: s2,
                    },
                    span,
                );
                let hsv = self.push_expr(Expr::Compose(vec![hh, s3, vv]), span);
                self.hsv_to_rgb(hsv, span)
            }
            "XYZ" => self.rgb_matrix(
                v.h,
                [
                    [3.240479, -1.537150, -0.498535],
                    [-0.969256, 1.875992, 0.041556],
                    [0.055648, -0.204043, 1.057311],
                ],
                span,
            ),
            "YIQ" => self.rgb_matrix(
                v.h,
                [
                    [1.0, 0.956, 0.621],
                    [1.0, -0.272, -0.647],
                    [1.0, -1.105, 1.702],
                ],
                span,
            ),
            _ => v.h,
        };
        self.val(h, SlTy::COLOR)
    }

    /// HSV (hue in [0,1)) to RGB: `v * mix(1, clamp(|fract(h + k) * 6 - 3| - 1, 0, 1), s)`
    /// with k = (1, 2/3, 1/3).
    fn hsv_to_rgb(&mut self, c: H, span: Span) -> H {
        let h = self.push_expr(Expr::Extract(c, 0), span);
        let s = self.push_expr(Expr::Extract(c, 1), span);
        let v = self.push_expr(Expr::Extract(c, 2), span);
        let k = self.vconst3([1.0, 2.0 / 3.0, 1.0 / 3.0], span);
        let hv = self.push_expr(Expr::Splat(h, Ty::Vec3), span);
        let hk = self.push_expr(Expr::Binary(BinaryOp::Add, hv, k), span);
        let one = self.fconst(1.0, span);
        let ones = self.push_expr(Expr::Splat(one, Ty::Vec3), span);
        let fr = self.push_expr(Expr::Binary(BinaryOp::Mod, hk, ones), span);
        let six = self.fconst(6.0, span);
        let f6 = self.push_expr(Expr::Binary(BinaryOp::Mul, fr, six), span);
        let three = self.fconst(3.0, span);
        let t3 = self.push_expr(Expr::Splat(three, Ty::Vec3), span);
        let d = self.push_expr(Expr::Binary(BinaryOp::Sub, f6, t3), span);
        let a = self.push_expr(Expr::Math(MathFn::Abs, vec![d]), span);
        let am1 = self.push_expr(Expr::Binary(BinaryOp::Sub, a, ones), span);
        let zero = self.fconst(0.0, span);
        let zeros = self.push_expr(Expr::Splat(zero, Ty::Vec3), span);
        let cl = self.b.clamp(am1, zeros, ones, span);
        let sv = self.push_expr(Expr::Splat(s, Ty::Vec3), span);
        let mixed = self.b.mix(ones, cl, sv, span);
        self.push_expr(Expr::Binary(BinaryOp::Mul, mixed, v), span)
    }

    /// RGB to a colour space (for `ctransform`).
    fn rgb_to_space(&mut self, v: Val, space: &str, span: Span) -> Val {
        let h = match space {
            "XYZ" => self.rgb_matrix(
                v.h,
                [
                    [0.412453, 0.357580, 0.180423],
                    [0.212671, 0.715160, 0.072169],
                    [0.019334, 0.119193, 0.950227],
                ],
                span,
            ),
            "YIQ" => self.rgb_matrix(
                v.h,
                [
                    [0.299, 0.587, 0.114],
                    [0.596, -0.275, -0.321],
                    [0.212, -0.523, 0.311],
                ],
                span,
            ),
            "hsv" | "hsl" => {
                self.warn_once(
                    "ctransform",
                    span,
                    "ctransform to hsv/hsl is not supported; the colour is returned as rgb",
                );
                v.h
            }
            _ => v.h,
        };
        self.val(h, SlTy::COLOR)
    }

    // ---- calls ----------------------------------------------------------

    fn call(
        &mut self,
        name: &'a ast::Ident,
        args: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        // User functions and their overloads shadow built-ins.
        if let Some(Sym::Funcs(list)) = self.lookup(&name.name).cloned() {
            return self.call_user(name, &list, args, want, span);
        }
        if let Some(Sym::Var { .. }) = self.lookup(&name.name) {
            self.error(
                name.span,
                format!("`{}` is a variable, not a function", name.name),
            );
            return None;
        }
        let entries: Vec<(&str, Op)> = builtins::BUILTINS
            .iter()
            .filter(|(n, _, _)| *n == name.name)
            .map(|(_, s, o)| (*s, *o))
            .collect();
        if entries.is_empty() {
            let d = self.error(name.span, format!("unknown function `{}`", name.name));
            d.label = "not a built-in or a function of this file".into();
            return None;
        }
        if let Op::Special(sp) = entries[0].1 {
            return self.special(sp, name, args, want, span);
        }
        // Lower the arguments once; then choose the overload.
        let mut vals = Vec::new();
        for a in args {
            vals.push(self.expr(a, None));
        }
        let vals: Option<Vec<Val>> = vals.into_iter().collect();
        let vals = vals?;
        let mut best: Option<(u32, usize, Vec<SlTy>, SlTy)> = None;
        for (i, (sig, _)) in entries.iter().enumerate() {
            let Some((ret, params)) = builtins::parse_sig(sig) else {
                continue;
            };
            if let Some((cost, tys, rty)) = match_sig(ret, &params, &vals, want) {
                if best.as_ref().is_none_or(|b| cost < b.0) {
                    best = Some((cost, i, tys, rty));
                }
            }
        }
        let Some((_, i, tys, rty)) = best else {
            let got: Vec<String> = vals.iter().map(|v| v.ty.to_string()).collect();
            let sigs: Vec<String> = entries
                .iter()
                .map(|(s, _)| format!("{}{}", name.name, sig_text(s)))
                .collect();
            self.error(
                span,
                format!("no form of `{}` takes ({})", name.name, got.join(", ")),
            )
            .set_label("wrong arguments")
            .notes
            .push(format!("forms: {}", sigs.join("; ")));
            return None;
        };
        let mut hs = Vec::new();
        for ((v, t), a) in vals.iter().zip(&tys).zip(args) {
            if matches!(t.base, Base::Void) {
                hs.push(*v);
                continue;
            }
            hs.push(self.coerce(*v, *t, a.span)?);
        }
        self.builtin(entries[i].1, args, &hs, rty, span)
    }

    fn call_user(
        &mut self,
        name: &ast::Ident,
        list: &[usize],
        args: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        let mut vals = Vec::new();
        for a in args {
            vals.push(self.expr(a, None));
        }
        let vals: Option<Vec<Val>> = vals.into_iter().collect();
        let vals = vals?;
        // Choose the overload with the cheapest conversions; on a tie, the
        // one whose return type matches the context, then the latest defined.
        let mut best: Option<(u32, usize)> = None;
        for &fi in list.iter().rev() {
            let f = self.funcs[fi];
            if f.params.len() != vals.len() {
                continue;
            }
            let mut cost = 0;
            let mut ok = true;
            for (p, v) in f.params.iter().zip(&vals) {
                let pty = SlTy {
                    array: if p.array.is_some() { v.ty.array } else { None },
                    ..SlTy::from_ast(p.ty)
                };
                match conversion_cost(v.ty, pty) {
                    Some(c) => cost += c,
                    None => ok = false,
                }
            }
            if want.is_some_and(|w| SlTy::from_ast(f.ret) != w) {
                cost += 1;
            }
            if ok && best.is_none_or(|b| cost < b.0) {
                best = Some((cost, fi));
            }
        }
        let Some((_, fi)) = best else {
            let got: Vec<String> = vals.iter().map(|v| v.ty.to_string()).collect();
            let f = self.funcs[list[0]];
            let want_n = f.params.len();
            let d = if list.len() == 1 && want_n != vals.len() {
                self.error(
                    span,
                    format!(
                        "`{}` takes {want_n} argument{}, {} given",
                        name.name,
                        if want_n == 1 { "" } else { "s" },
                        vals.len()
                    ),
                )
            } else {
                self.error(
                    span,
                    format!(
                        "no definition of `{}` takes ({})",
                        name.name,
                        got.join(", ")
                    ),
                )
            };
            d.secondary.push((f.name.span, "defined here".into()));
            return None;
        };
        let f = self.funcs[fi];
        // Bind each parameter to a local holding the argument.
        let mut bound = Vec::new();
        let mut writeback = Vec::new();
        for ((p, v), a) in f.params.iter().zip(&vals).zip(args) {
            let pty = SlTy {
                array: if p.array.is_some() { v.ty.array } else { None },
                ..SlTy::from_ast(p.ty)
            };
            if let Some(arr) = v.arr {
                // Arrays are passed by reference.
                bound.push((arr, pty));
                continue;
            }
            let cv = self.coerce(*v, pty, a.span)?;
            let local = self.new_local(&p.name.name, pty.ir(), None, p.name.span);
            self.store(local, cv.h);
            bound.push((local, pty));
            if p.output {
                match self.lvalue(a) {
                    Some((target, tty, idx)) => {
                        writeback.push((local, pty, target, tty, idx, a.span))
                    }
                    None => return None,
                }
            }
        }
        let ret = self.inline_body(fi, &bound, span);
        if ret.is_none() && f.ret != ast::BaseType::Void {
            return None; // the inlining failed and said why
        }
        for (local, pty, target, tty, idx, aspan) in writeback {
            let v = self.op(Expr::Load(local), pty, aspan);
            let v = self.coerce(v, tty.elem(), aspan)?;
            match idx {
                Some(i) => self.push_stmt(Stmt::StoreElem {
                    local: target,
                    index: i,
                    value: v.h,
                }),
                None => self.store(target, v.h),
            }
        }
        match ret {
            Some((l, ty)) => Some(self.op(Expr::Load(l), ty, span)),
            None => {
                let z = self.push_expr(Expr::Float(0.0), span);
                Some(Val {
                    h: z,
                    ty: SlTy::VOID,
                    arr: None,
                })
            }
        }
    }

    fn builtin(
        &mut self,
        op: Op,
        args: &'a [ast::Expr],
        v: &[Val],
        rty: SlTy,
        span: Span,
    ) -> Option<Val> {
        let h = |i: usize| v[i].h;
        Some(match op {
            Op::Math(f) => {
                let args: Vec<H> = v.iter().map(|x| x.h).collect();
                let h = self.b.math(f, &args, span);
                self.val(h, rty)
            }
            Op::Lib(f) => {
                let args: Vec<H> = v.iter().map(|x| x.h).collect();
                let h = f(&mut self.b, &args, span);
                self.val(h, rty)
            }
            Op::Faceforward => {
                // faceforward(N, I [, Nref]) = sign(-I . Nref) * N
                let nref = if v.len() == 3 {
                    h(2)
                } else {
                    self.geometric_normal(span)?
                };
                let d = self.push_expr(Expr::Math(MathFn::Dot, vec![h(1), nref]), span);
                let z = self.fconst(0.0, span);
                let front = self.push_expr(Expr::Binary(BinaryOp::Lt, d, z), span);
                let neg = self.push_expr(Expr::Unary(UnaryOp::Neg, h(0)), span);
                self.op(
                    Expr::Select {
                        cond: front,
                        accept: h(0),
                        reject: neg,
                    },
                    rty,
                    span,
                )
            }
            Op::Refract => self.refract(h(0), h(1), h(2), span),
            Op::Ptlined => self.ptlined(h(0), h(1), h(2), span),
            Op::Comp(i) => self.op(Expr::Extract(h(0), i), SlTy::FLOAT, span),
            Op::SetComp(i) => {
                let (local, ty, idx) = self.lvalue(&args[0])?;
                let mut comps = Vec::new();
                for c in 0..3u8 {
                    comps.push(if c == i {
                        h(1)
                    } else {
                        self.push_expr(Expr::Extract(h(0), c), span)
                    });
                }
                let nv = self.push_expr(Expr::Compose(comps), span);
                let _ = ty;
                match idx {
                    Some(ix) => self.push_stmt(Stmt::StoreElem {
                        local,
                        index: ix,
                        value: nv,
                    }),
                    None => self.store(local, nv),
                }
                Val {
                    h: nv,
                    ty: SlTy::VOID,
                    arr: None,
                }
            }
            Op::CompIndex => {
                let idx = self.component_index(&args[1..], v, span)?;
                let width = v[0].ty.ir().width() as u8;
                let mut acc = self.push_expr(Expr::Extract(h(0), 0), span);
                for c in 1..width {
                    let e = self.push_expr(Expr::Extract(h(0), c), span);
                    let k = self.fconst(c as f64, span);
                    let is = self.push_expr(Expr::Binary(BinaryOp::Eq, idx, k), span);
                    acc = self.push_expr(
                        Expr::Select {
                            cond: is,
                            accept: e,
                            reject: acc,
                        },
                        span,
                    );
                }
                self.val(acc, SlTy::FLOAT)
            }
            Op::SetCompIndex => {
                let (local, _, ix) = self.lvalue(&args[0])?;
                let idx = self.component_index(&args[1..args.len() - 1], v, span)?;
                let x = v[v.len() - 1].h;
                let width = v[0].ty.ir().width();
                let mut comps = Vec::new();
                for c in 0..width {
                    let e = self.push_expr(Expr::Extract(h(0), c as u8), span);
                    let k = self.fconst(c as f64, span);
                    let is = self.push_expr(Expr::Binary(BinaryOp::Eq, idx, k), span);
                    comps.push(self.push_expr(
                        Expr::Select {
                            cond: is,
                            accept: x,
                            reject: e,
                        },
                        span,
                    ));
                }
                let nv = self.push_expr(Expr::Compose(comps), span);
                match ix {
                    Some(i) => self.push_stmt(Stmt::StoreElem {
                        local,
                        index: i,
                        value: nv,
                    }),
                    None => self.store(local, nv),
                }
                Val {
                    h: nv,
                    ty: SlTy::VOID,
                    arr: None,
                }
            }
            Op::Du | Op::Dv => self.op(
                Expr::Deriv {
                    value: h(0),
                    wrt_v: matches!(op, Op::Dv),
                },
                rty,
                span,
            ),
            Op::Deriv => {
                // Deriv(num, den) = Du(num)/Du(den) + Dv(num)/Dv(den)
                let dun = self.push_expr(
                    Expr::Deriv {
                        value: h(0),
                        wrt_v: false,
                    },
                    span,
                );
                let dud = self.push_expr(
                    Expr::Deriv {
                        value: h(1),
                        wrt_v: false,
                    },
                    span,
                );
                let dvn = self.push_expr(
                    Expr::Deriv {
                        value: h(0),
                        wrt_v: true,
                    },
                    span,
                );
                let dvd = self.push_expr(
                    Expr::Deriv {
                        value: h(1),
                        wrt_v: true,
                    },
                    span,
                );
                let a = self.push_expr(Expr::Binary(BinaryOp::Div, dun, dud), span);
                let b = self.push_expr(Expr::Binary(BinaryOp::Div, dvn, dvd), span);
                self.op(Expr::Binary(BinaryOp::Add, a, b), rty, span)
            }
            Op::Area => {
                let (du, dv) = (self.global_load("du", span)?, self.global_load("dv", span)?);
                let (pu, pv) = self.derivs(h(0), span);
                let a = self.push_expr(Expr::Binary(BinaryOp::Mul, pu, du), span);
                let b = self.push_expr(Expr::Binary(BinaryOp::Mul, pv, dv), span);
                let c = self.push_expr(Expr::Math(MathFn::Cross, vec![a, b]), span);
                self.op(Expr::Math(MathFn::Length, vec![c]), SlTy::FLOAT, span)
            }
            Op::CalculateNormal => {
                let (pu, pv) = self.derivs(h(0), span);
                self.op(Expr::Math(MathFn::Cross, vec![pu, pv]), SlTy::NORMAL, span)
            }
            Op::FilterStep => {
                // Box-filtered step: clamp((x1 - e) / (x1 - x0)) over the
                // filter footprint [x0, x1].
                let (x0, x1) = if v.len() == 3 {
                    (h(1), h(2))
                } else {
                    let fw = self.filter_width(h(1), span)?;
                    let half = self.fconst(0.5, span);
                    let hw = self.push_expr(Expr::Binary(BinaryOp::Mul, fw, half), span);
                    (
                        self.push_expr(Expr::Binary(BinaryOp::Sub, h(1), hw), span),
                        self.push_expr(Expr::Binary(BinaryOp::Add, h(1), hw), span),
                    )
                };
                let w = self.push_expr(Expr::Binary(BinaryOp::Sub, x1, x0), span);
                let eps = self.fconst(1e-6, span);
                let w = self.push_expr(Expr::Math(MathFn::Max, vec![w, eps]), span);
                let num = self.push_expr(Expr::Binary(BinaryOp::Sub, x1, h(0)), span);
                let r = self.push_expr(Expr::Binary(BinaryOp::Div, num, w), span);
                let z = self.fconst(0.0, span);
                let o = self.fconst(1.0, span);
                {
                    let h = self.b.clamp(r, z, o, span);
                    self.val(h, SlTy::FLOAT)
                }
            }
            Op::ArrayLength => match v[0].ty.array {
                Some(n) => self.op(Expr::Float(n as f64), SlTy::FLOAT, span),
                None => {
                    self.error(args[0].span, "`arraylength` needs an array");
                    return None;
                }
            },
            Op::Special(_) => unreachable!("specials are dispatched before overloads"),
        })
    }

    /// `(Du(x), Dv(x))`.
    fn derivs(&mut self, x: H, span: Span) -> (H, H) {
        let du = self.push_expr(
            Expr::Deriv {
                value: x,
                wrt_v: false,
            },
            span,
        );
        let dv = self.push_expr(
            Expr::Deriv {
                value: x,
                wrt_v: true,
            },
            span,
        );
        (du, dv)
    }

    /// `abs(Du(x) * du) + abs(Dv(x) * dv)`.
    fn filter_width(&mut self, x: H, span: Span) -> Option<H> {
        let (du, dv) = (self.global_load("du", span)?, self.global_load("dv", span)?);
        let (a, b) = self.derivs(x, span);
        let a = self.push_expr(Expr::Binary(BinaryOp::Mul, a, du), span);
        let b = self.push_expr(Expr::Binary(BinaryOp::Mul, b, dv), span);
        let a = self.push_expr(Expr::Math(MathFn::Abs, vec![a]), span);
        let b = self.push_expr(Expr::Math(MathFn::Abs, vec![b]), span);
        Some(self.push_expr(Expr::Binary(BinaryOp::Add, a, b), span))
    }

    fn global_load(&mut self, name: &str, span: Span) -> Option<H> {
        match self.global(name, span) {
            Some((l, _, _)) => Some(self.push_expr(Expr::Load(l), span)),
            None => {
                self.error(
                    span,
                    format!(
                        "this needs the global `{name}`, which {} shaders do not have",
                        self.kind.name()
                    ),
                );
                None
            }
        }
    }

    fn geometric_normal(&mut self, span: Span) -> Option<H> {
        self.global_load("Ng", span)
    }

    fn component_index(&mut self, idx_args: &[ast::Expr], v: &[Val], span: Span) -> Option<H> {
        if v[0].ty.base == Base::Matrix {
            // row * 4 + col
            let r = v[1].h;
            let c = v[2].h;
            let four = self.fconst(4.0, span);
            let r4 = self.push_expr(Expr::Binary(BinaryOp::Mul, r, four), span);
            Some(self.push_expr(Expr::Binary(BinaryOp::Add, r4, c), span))
        } else {
            let _ = idx_args;
            Some(v[1].h)
        }
    }

    fn refract(&mut self, i: H, n: H, eta: H, span: Span) -> Val {
        // k = 1 - eta^2 (1 - (I.N)^2); k < 0 ? 0 : eta I - (eta (I.N) + sqrt(k)) N
        let d = self.push_expr(Expr::Math(MathFn::Dot, vec![i, n]), span);
        let one = self.fconst(1.0, span);
        let d2 = self.push_expr(Expr::Binary(BinaryOp::Mul, d, d), span);
        let om = self.push_expr(Expr::Binary(BinaryOp::Sub, one, d2), span);
        let e2 = self.push_expr(Expr::Binary(BinaryOp::Mul, eta, eta), span);
        let t = self.push_expr(Expr::Binary(BinaryOp::Mul, e2, om), span);
        let k = self.push_expr(Expr::Binary(BinaryOp::Sub, one, t), span);
        let z = self.fconst(0.0, span);
        let kc = self.push_expr(Expr::Math(MathFn::Max, vec![k, z]), span);
        let sk = self.push_expr(Expr::Math(MathFn::Sqrt, vec![kc]), span);
        let ed = self.push_expr(Expr::Binary(BinaryOp::Mul, eta, d), span);
        let s = self.push_expr(Expr::Binary(BinaryOp::Add, ed, sk), span);
        let sn = self.push_expr(Expr::Binary(BinaryOp::Mul, n, s), span);
        let ei = self.push_expr(Expr::Binary(BinaryOp::Mul, i, eta), span);
        let r = self.push_expr(Expr::Binary(BinaryOp::Sub, ei, sn), span);
        let zv = self.push_expr(Expr::Splat(z, Ty::Vec3), span);
        let tir = self.push_expr(Expr::Binary(BinaryOp::Lt, k, z), span);
        self.op(
            Expr::Select {
                cond: tir,
                accept: zv,
                reject: r,
            },
            SlTy::VECTOR,
            span,
        )
    }

    fn ptlined(&mut self, p0: H, p1: H, q: H, span: Span) -> Val {
        // Distance from q to the segment p0-p1.
        let d = self.push_expr(Expr::Binary(BinaryOp::Sub, p1, p0), span);
        let w = self.push_expr(Expr::Binary(BinaryOp::Sub, q, p0), span);
        let dd = self.push_expr(Expr::Math(MathFn::Dot, vec![d, d]), span);
        let wd = self.push_expr(Expr::Math(MathFn::Dot, vec![w, d]), span);
        let eps = self.fconst(1e-30, span);
        let dd = self.push_expr(Expr::Math(MathFn::Max, vec![dd, eps]), span);
        let t = self.push_expr(Expr::Binary(BinaryOp::Div, wd, dd), span);
        let z = self.fconst(0.0, span);
        let o = self.fconst(1.0, span);
        let t = self.b.clamp(t, z, o, span);
        let dt = self.push_expr(Expr::Binary(BinaryOp::Mul, d, t), span);
        let c = self.push_expr(Expr::Binary(BinaryOp::Add, p0, dt), span);
        let r = self.push_expr(Expr::Binary(BinaryOp::Sub, q, c), span);
        self.op(Expr::Math(MathFn::Length, vec![r]), SlTy::FLOAT, span)
    }

    // ---- special forms --------------------------------------------------

    fn special(
        &mut self,
        sp: Special,
        name: &'a ast::Ident,
        args: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        match sp {
            Special::Noise(kind) => self.noise(kind, name, args, want, span),
            Special::Random => {
                if !args.is_empty() {
                    self.error(span, "`random` takes no arguments");
                    return None;
                }
                let ty = want.filter(|w| w.is_triple()).unwrap_or(SlTy::FLOAT);
                let site = self.random_sites;
                self.random_sites += 1;
                let h = self.b.random(site, ty.ir(), span);
                Some(self.val(h, ty))
            }
            Special::Transform | Special::VTransform | Special::NTransform => {
                let base = match sp {
                    Special::Transform => SlTy::POINT,
                    Special::VTransform => SlTy::VECTOR,
                    _ => SlTy::NORMAL,
                };
                self.transform_call(base, name, args, span)
            }
            Special::CTransform => {
                let mut vals = Vec::new();
                for a in args {
                    vals.push(self.expr(a, Some(SlTy::COLOR)));
                }
                let vals: Option<Vec<Val>> = vals.into_iter().collect();
                let vals = vals?;
                let (from, to, c) = match vals.len() {
                    2 => (
                        "rgb".to_string(),
                        self.str_arg(&vals[0], &args[0])?,
                        vals[1],
                    ),
                    3 => (
                        self.str_arg(&vals[0], &args[0])?,
                        self.str_arg(&vals[1], &args[1])?,
                        vals[2],
                    ),
                    _ => {
                        self.error(
                            span,
                            "`ctransform` takes (tospace, color) or (fromspace, tospace, color)",
                        );
                        return None;
                    }
                };
                for s in [&from, &to] {
                    if !COLOR_SPACES.contains(&s.as_str()) {
                        self.error(span, format!("unknown color space \"{s}\""))
                            .notes
                            .push(format!(
                                "help: valid color spaces are {}",
                                COLOR_SPACES.join(", ")
                            ));
                        return None;
                    }
                }
                let c = self.coerce(c, SlTy::COLOR, span)?;
                let rgb = self.color_to_rgb(c, &from, span);
                Some(self.rgb_to_space(rgb, &to, span))
            }
            Special::Spline => self.spline(args, want, span),
            Special::Texture | Special::Environment | Special::Shadow | Special::Bump => {
                self.texture_call(sp, args, want, span)
            }
            Special::Trace => {
                for a in args {
                    self.expr(a, None)?;
                }
                self.warn_once(
                    "trace",
                    span,
                    "`trace` returns black: Salt does not ray trace from shaders",
                );
                let z = self.fconst(0.0, span);
                let ty = want.filter(|w| w.is_float()).unwrap_or(SlTy::COLOR);
                Some(if ty.is_float() {
                    self.val(z, ty)
                } else {
                    self.op(Expr::Splat(z, ty.ir()), ty, span)
                })
            }
            Special::TextureInfo => {
                for a in args {
                    self.expr(a, None)?;
                }
                self.warn_once(
                    "textureinfo",
                    span,
                    "`textureinfo` returns 0 (not found) in Salt",
                );
                Some(self.op(Expr::Float(0.0), SlTy::FLOAT, span))
            }
            Special::Concat => {
                let mut out = String::new();
                for a in args {
                    let v = self.expr(a, Some(SlTy::STRING))?;
                    out.push_str(&self.str_arg(&v, a)?);
                }
                let id = self.string_id(&out);
                Some(self.op(Expr::Str(id), SlTy::STRING, span))
            }
            Special::Format => {
                let Some(first) = args.first() else {
                    self.error(span, "`format` needs a format string");
                    return None;
                };
                let f = self.expr(first, Some(SlTy::STRING))?;
                let fmt = self.str_arg(&f, first)?;
                let mut consts = Vec::new();
                for a in &args[1..] {
                    let v = self.expr(a, None)?;
                    match self.b.expr(v.h) {
                        Expr::Float(x) => consts.push(FmtArg::Num(*x)),
                        Expr::Str(i) => {
                            consts.push(FmtArg::Str(self.b.kernel().strings()[*i as usize].clone()))
                        }
                        _ => {
                            self.error(a.span, "`format` arguments must be constants in Salt (strings are compile-time values)");
                            return None;
                        }
                    }
                }
                let s = format_rsl(&fmt, &consts);
                let id = self.string_id(&s);
                Some(self.op(Expr::Str(id), SlTy::STRING, span))
            }
            Special::Match => {
                if args.len() != 2 {
                    self.error(span, "`match` takes (pattern, subject)");
                    return None;
                }
                let p = self.expr(&args[0], Some(SlTy::STRING))?;
                let s = self.expr(&args[1], Some(SlTy::STRING))?;
                let (p, s) = (self.str_arg(&p, &args[0])?, self.str_arg(&s, &args[1])?);
                let m = regex_match(&p, &s);
                Some(self.op(Expr::Float(if m { 1.0 } else { 0.0 }), SlTy::FLOAT, span))
            }
            Special::Printf => {
                let Some(first) = args.first() else {
                    self.error(span, "`printf` needs a format string");
                    return None;
                };
                let f = self.expr(first, Some(SlTy::STRING))?;
                let fmt = self.str_arg(&f, first)?;
                let mut hs = Vec::new();
                for a in &args[1..] {
                    let v = self.expr(a, None)?;
                    hs.push(v.h);
                }
                self.push_stmt(Stmt::Printf {
                    format: fmt,
                    args: hs,
                });
                let z = self.push_expr(Expr::Float(0.0), span);
                Some(Val {
                    h: z,
                    ty: SlTy::VOID,
                    arr: None,
                })
            }
            Special::Message => self.message(&name.name, args, span),
            Special::Ambient => {
                if !args.is_empty() {
                    self.error(span, "`ambient` takes no arguments");
                    return None;
                }
                if let Some(lights) = self.network_lights(true) {
                    let p = self.global_load("P", span)?;
                    let mut sum = self.vconst3([0.0; 3], span);
                    for light in &lights {
                        let (_, cl, _) = self.inline_light(light, p, span);
                        sum = self.push_expr(Expr::Binary(BinaryOp::Add, sum, cl), span);
                    }
                    return Some(self.val(sum, SlTy::COLOR));
                }
                let mut c = [0.0; 3];
                for l in &self.opts.lights {
                    if let super::LightSpec::Ambient { color } = l {
                        for i in 0..3 {
                            c[i] += color[i];
                        }
                    }
                }
                let h = self.vconst3(c, span);
                Some(self.val(h, SlTy::COLOR))
            }
            Special::Fresnel => self.fresnel(args, span),
        }
    }

    /// Message passing: `surface("name", v)`, `displacement(...)`,
    /// `atmosphere(...)` and, in an `illuminance` loop, `lightsource(...)`
    /// read a parameter of another shader of the network (see
    /// `network.rs`): 1 and `v` set when it exists, else 0.
    fn message(&mut self, func: &str, args: &'a [ast::Expr], span: Span) -> Option<Val> {
        if args.len() != 2 {
            self.error(span, format!("`{func}` takes (name, output variable)"));
            return None;
        }
        let n = self.expr(&args[0], None)?;
        let param = self.str_arg(&n, &args[0])?;
        let (local, ty, index) = self.lvalue(&args[1])?;
        let elem = ty.elem();
        // (condition, value) pairs; the first true one is taken.
        let mut sources: Vec<(Option<H>, Handle<Local>, SlTy)> = Vec::new();
        if func == "lightsource" {
            if let Some(lv) = self.light_vars.last().cloned() {
                if let Some(counter) = lv.counter {
                    for (k, params) in lv.params.iter().enumerate() {
                        if let Some(&(l, t)) = params.get(&param) {
                            let i = self.push_expr(Expr::Load(counter), span);
                            let kc = self.push_expr(Expr::Int(k as i32), span);
                            let is = self.push_expr(Expr::Binary(BinaryOp::Eq, i, kc), span);
                            sources.push((Some(is), l, t));
                        }
                    }
                }
            }
        } else {
            let kind = match func {
                "surface" => crate::ast::ShaderKind::Surface,
                "displacement" => crate::ast::ShaderKind::Displacement,
                _ => crate::ast::ShaderKind::Volume,
            };
            if kind != self.kind {
                if let Some(&(l, t)) = self.messages.get(&kind).and_then(|m| m.get(&param)) {
                    sources.push((None, l, t));
                }
            }
        }
        // Only values that convert to the variable's type are passed.
        sources.retain(|(_, _, t)| {
            t.array.is_none() && elem.base != Base::String && conversion_cost(*t, elem).is_some()
        });
        if sources.is_empty() {
            return Some(self.op(Expr::Float(0.0), SlTy::FLOAT, span));
        }
        let current = match index {
            Some(i) => self.op(Expr::LoadElem(local, i), elem, span),
            None => self.op(Expr::Load(local), elem, span),
        };
        let mut value = current.h;
        let mut found = self.push_expr(Expr::Bool(false), span);
        for (cond, l, t) in sources.into_iter().rev() {
            let v = self.op(Expr::Load(l), t, span);
            let v = self.coerce(v, elem, span)?;
            match cond {
                Some(c) => {
                    value = self.push_expr(
                        Expr::Select {
                            cond: c,
                            accept: v.h,
                            reject: value,
                        },
                        span,
                    );
                    found = self.push_expr(Expr::Binary(BinaryOp::Or, c, found), span);
                }
                None => {
                    value = v.h;
                    found = self.push_expr(Expr::Bool(true), span);
                }
            }
        }
        match index {
            Some(i) => self.push_stmt(Stmt::StoreElem {
                local,
                index: i,
                value,
            }),
            None => self.store(local, value),
        }
        let one = self.push_expr(Expr::Float(1.0), span);
        let zero = self.push_expr(Expr::Float(0.0), span);
        let r = self.push_expr(
            Expr::Select {
                cond: found,
                accept: one,
                reject: zero,
            },
            span,
        );
        Some(self.val(r, SlTy::FLOAT))
    }

    fn str_arg(&mut self, v: &Val, a: &ast::Expr) -> Option<String> {
        if v.ty.base != Base::String {
            self.error(a.span, format!("expected a string, found {}", v.ty));
            return None;
        }
        match self.str_const(v.h) {
            Some(s) => Some(s),
            None => {
                self.error(a.span, "this string is not known at compile time");
                None
            }
        }
    }

    fn transform_call(
        &mut self,
        base: SlTy,
        name: &ast::Ident,
        args: &'a [ast::Expr],
        span: Span,
    ) -> Option<Val> {
        let mut vals = Vec::new();
        for a in args {
            vals.push(self.expr(a, Some(base)));
        }
        let vals: Option<Vec<Val>> = vals.into_iter().collect();
        let vals = vals?;
        let last = *vals.last()?;
        if !last.ty.is_geometric() && !last.ty.is_float() {
            self.error(
                args[args.len() - 1].span,
                format!(
                    "`{}` transforms a point, vector or normal, not a {}",
                    name.name, last.ty
                ),
            );
            return None;
        }
        let p = self.coerce(
            last,
            if last.ty.is_geometric() {
                last.ty
            } else {
                base
            },
            span,
        )?;
        let p = if base.base != Base::Point {
            Val { ty: base, ..p }
        } else {
            p
        };
        match vals.len() {
            2 if vals[0].ty.base == Base::Matrix => {
                let h = self.transform_by(base.base, vals[0].h, p.h, span);
                Some(self.val(h, p.ty))
            }
            2 => {
                let to = self.str_arg(&vals[0], &args[0])?;
                Some(self.transform_between(p, "current", &to, span))
            }
            3 if vals[1].ty.base == Base::Matrix => {
                let from = self.str_arg(&vals[0], &args[0])?;
                let q = self.transform_between(p, &from, "current", span);
                let h = self.transform_by(base.base, vals[1].h, q.h, span);
                Some(self.val(h, p.ty))
            }
            3 => {
                let from = self.str_arg(&vals[0], &args[0])?;
                let to = self.str_arg(&vals[1], &args[1])?;
                Some(self.transform_between(p, &from, &to, span))
            }
            _ => {
                self.error(
                    span,
                    format!(
                        "`{}` takes (tospace, p), (fromspace, tospace, p) or (matrix, p)",
                        name.name
                    ),
                );
                None
            }
        }
    }

    /// The evaluation `--noise auto` chooses for a call (see
    /// [`crate::noise::auto`]); a note says why when explaining.
    fn auto_noise(
        &mut self,
        base: &Spec,
        dim: usize,
        scope: crate::noise::auto::Scope,
        span: Span,
    ) -> Option<Spec> {
        use crate::noise::auto;
        // The table is parsed once per compilation, at the first `auto`.
        let opts = self.opts;
        let table = self.auto_table.get_or_init(|| {
            auto::parse_table(opts.noise_table.as_deref().unwrap_or(auto::DEFAULT_TABLE))
        });
        let chosen = match table {
            Ok(t) => auto::choose(base, dim, self.opts.tolerance, scope, t),
            Err(e) => Err(e.clone()),
        };
        match chosen {
            Ok(c) => {
                if self.opts.explain_noise {
                    self.diags.push(Diagnostic::note(
                        span,
                        format!(
                            "noise: `{}` chosen: {}",
                            c.method.replace(';', ","),
                            c.reason
                        ),
                    ));
                }
                Some(c.spec)
            }
            Err(m) => {
                self.error(span, format!("cannot choose a noise method: {m}"));
                None
            }
        }
    }

    /// `noise`, `snoise`, `pnoise`, `cellnoise`: domain float, (float,
    /// float), point or (point, float); result float or triple by context;
    /// an optional leading method name (`noise("perlin02", P)`).
    fn noise(
        &mut self,
        kind: NoiseKind,
        name: &ast::Ident,
        args: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        let mut method_text = self.opts.noise_method.clone();
        let mut method_span = span;
        let mut args = args;
        if let Some(ast::Expr {
            kind: ExprKind::Str(m),
            span: mspan,
            ..
        }) = args.first()
        {
            if kind == NoiseKind::Cell {
                self.error(*mspan, "`cellnoise` takes no method name");
                return None;
            }
            method_text = m.clone();
            method_span = *mspan;
            args = &args[1..];
        }
        let auto = crate::noise::auto::request(&method_text);
        if let Some((base, _)) = &auto {
            method_text = base.clone();
        }
        let mut spec = match Spec::parse(&method_text) {
            Ok(s) => s,
            Err(msg) => {
                let (head, help) = match msg.split_once("; ") {
                    Some((h, rest)) => (h.to_string(), format!("help: {rest}")),
                    None => (msg.clone(), String::new()),
                };
                let d = self.error(method_span, head);
                d.set_label("not a noise method");
                if !help.is_empty() {
                    d.add_note(help);
                }
                return None;
            }
        };
        let mut vals = Vec::new();
        for a in args {
            vals.push(self.expr(a, None));
        }
        let vals: Option<Vec<Val>> = vals.into_iter().collect();
        let vals = vals?;
        let shape: Vec<SlTy> = vals.iter().map(|v| v.ty).collect();
        let periodic = kind == NoiseKind::Pnoise;
        let n = if periodic {
            shape.len() / 2
        } else {
            shape.len()
        };
        let domain = &vals[..n.min(vals.len())];
        let dim = match domain.iter().map(|v| v.ty).collect::<Vec<_>>().as_slice() {
            [a] if a.is_float() => 1,
            [a, b] if a.is_float() && b.is_float() => 2,
            [a] if a.is_geometric() => 3,
            [a, b] if a.is_geometric() && b.is_float() => 4,
            _ => 0,
        };
        let periods_ok = !periodic
            || (shape.len() == 2 * n
                && (0..n).all(|i| {
                    shape[n + i] == shape[i]
                        || (shape[i].is_geometric() && shape[n + i].is_geometric())
                }));
        if dim == 0 || !periods_ok {
            let got: Vec<String> = shape.iter().map(|t| t.to_string()).collect();
            let forms = if periodic {
                "(float, float), (float, float, float, float), (point, point), (point, float, point, float)"
            } else {
                "(float), (float, float), (point), (point, float)"
            };
            self.error(
                span,
                format!("no form of `{}` takes ({})", name.name, got.join(", ")),
            )
            .set_label("wrong arguments")
            .notes
            .push(format!("forms: {}{forms}", name.name));
            return None;
        }
        let ty = match want {
            Some(w) if w.is_triple() => w,
            _ => SlTy::FLOAT,
        };
        // The domain and periods as floats.
        let flat = |this: &mut Self, vs: &[Val]| -> Vec<H> {
            let mut out = Vec::new();
            for v in vs {
                if v.ty.is_float() {
                    out.push(v.h);
                } else {
                    for c in 0..3 {
                        out.push(this.push_expr(Expr::Extract(v.h, c), span));
                    }
                }
            }
            out
        };
        let domain = flat(self, &vals[..n]);
        let periods = if periodic {
            flat(self, &vals[n..])
        } else {
            Vec::new()
        };
        if let Some((_, scope)) = auto {
            spec = self.auto_noise(&spec, dim as usize, scope, method_span)?;
        }
        let func = expand::function(&mut self.b, &spec, kind, dim as usize);
        let mut channels = Vec::new();
        for c in 0..ty.ir().width() {
            let mut args: Vec<H> = domain
                .iter()
                .enumerate()
                .map(|(j, x)| {
                    let off = expand::CHANNEL_OFFSETS[c][j];
                    if off == 0.0 {
                        *x
                    } else {
                        let o = self.fconst(off, span);
                        self.push_expr(Expr::Binary(BinaryOp::Add, *x, o), span)
                    }
                })
                .collect();
            args.extend(periods.iter().copied());
            channels.push(self.push_expr(Expr::Call(func, args), span));
        }
        if channels.len() == 1 {
            return Some(self.val(channels[0], ty));
        }
        Some(self.op(Expr::Compose(channels), ty, span))
    }

    /// `spline([basis,] t, v0, v1, ..., vn)` or `spline([basis,] t, array)`.
    fn spline(&mut self, args: &'a [ast::Expr], want: Option<SlTy>, span: Span) -> Option<Val> {
        let mut args = args;
        let mut basis = "catmull-rom".to_string();
        if let Some(ast::Expr {
            kind: ExprKind::Str(b),
            span: bspan,
            ..
        }) = args.first()
        {
            basis = b.clone();
            if !SPLINE_BASES.iter().any(|(n, _, _)| *n == basis) {
                let names: Vec<&str> = SPLINE_BASES.iter().map(|b| b.0).collect();
                self.error(*bspan, format!("unknown spline basis \"{basis}\""))
                    .notes
                    .push(format!("help: valid bases are {}", names.join(", ")));
                return None;
            }
            args = &args[1..];
        }
        if args.len() < 2 {
            self.error(
                span,
                "`spline` needs a parameter and at least 4 knots (or an array)",
            );
            return None;
        }
        let t = self.expr_as(&args[0], SlTy::FLOAT)?;
        // The knots, in an array local.
        let (arr, elem, n) = if args.len() == 2 {
            let a = self.expr(&args[1], want)?;
            match (a.arr, a.ty.array) {
                (Some(l), Some(n)) => (l, a.ty.elem(), n),
                _ => {
                    self.error(
                        args[1].span,
                        "`spline` with one knot argument needs an array",
                    );
                    return None;
                }
            }
        } else {
            let mut knots = Vec::new();
            for a in &args[1..] {
                knots.push(self.expr(a, want)?);
            }
            let elem = knots
                .iter()
                .map(|k| k.ty)
                .find(|t| !t.is_float())
                .or(want.filter(|w| w.is_triple()))
                .unwrap_or(SlTy::FLOAT);
            let local = self.new_local("salt_knots", elem.ir(), Some(knots.len() as u32), span);
            for (i, k) in knots.iter().enumerate() {
                let kv = self.coerce(*k, elem, args[i + 1].span)?;
                let idx = self.push_expr(Expr::Int(i as i32), span);
                self.push_stmt(Stmt::StoreElem {
                    local,
                    index: idx,
                    value: kv.h,
                });
            }
            (local, elem, knots.len() as u32)
        };
        let (_, step, m) = *SPLINE_BASES
            .iter()
            .find(|(b, _, _)| *b == basis)
            .expect("validated");
        if basis == "linear" {
            return Some(self.linear_spline(arr, elem, n, t.h, span));
        }
        if n < 4 || (n - 4) % step != 0 {
            self.error(
                span,
                format!("a {basis} spline needs 4 + {step}k knots, not {n}"),
            );
            return None;
        }
        let nseg = (n - 4) / step + 1;
        // x = clamp(t, 0, 1) * nseg; seg = min(floor(x), nseg - 1); u = x - seg
        let z = self.fconst(0.0, span);
        let o = self.fconst(1.0, span);
        let tc = self.b.clamp(t.h, z, o, span);
        let ns = self.fconst(nseg as f64, span);
        let x = self.push_expr(Expr::Binary(BinaryOp::Mul, tc, ns), span);
        let fl = self.push_expr(Expr::Math(MathFn::Floor, vec![x]), span);
        let last = self.fconst((nseg - 1) as f64, span);
        let seg = self.push_expr(Expr::Math(MathFn::Min, vec![fl, last]), span);
        let u = self.push_expr(Expr::Binary(BinaryOp::Sub, x, seg), span);
        let stp = self.fconst(step as f64, span);
        let first = self.push_expr(Expr::Binary(BinaryOp::Mul, seg, stp), span);
        let u2 = self.push_expr(Expr::Binary(BinaryOp::Mul, u, u), span);
        let u3 = self.push_expr(Expr::Binary(BinaryOp::Mul, u2, u), span);
        let powers = [u3, u2, u, o];
        let mut acc: Option<H> = None;
        #[allow(clippy::needless_range_loop)] // j indexes the basis columns and the knots
        for j in 0..4 {
            // weight_j = sum_i powers[i] * m[i][j]
            let mut w: Option<H> = None;
            for (i, pw) in powers.iter().enumerate() {
                let c = m[i][j];
                if c == 0.0 {
                    continue;
                }
                let ch = self.fconst(c, span);
                let term = self.push_expr(Expr::Binary(BinaryOp::Mul, *pw, ch), span);
                w = Some(match w {
                    Some(p) => self.push_expr(Expr::Binary(BinaryOp::Add, p, term), span),
                    None => term,
                });
            }
            let Some(w) = w else { continue };
            let off = self.fconst(j as f64, span);
            let ix = self.push_expr(Expr::Binary(BinaryOp::Add, first, off), span);
            let ixi = self.push_expr(Expr::Convert(ix, Ty::Int), span);
            let knot = self.push_expr(Expr::LoadElem(arr, ixi), span);
            let term = self.push_expr(Expr::Binary(BinaryOp::Mul, knot, w), span);
            acc = Some(match acc {
                Some(p) => self.push_expr(Expr::Binary(BinaryOp::Add, p, term), span),
                None => term,
            });
        }
        Some(self.val(acc.expect("a basis has weights"), elem))
    }

    fn linear_spline(&mut self, arr: Handle<Local>, elem: SlTy, n: u32, t: H, span: Span) -> Val {
        // Knots 1..n-2 interpolated piecewise linearly (the end knots are
        // the curve's tangent controls, as for the other bases).
        let inner = n.saturating_sub(2).max(2);
        let nseg = inner - 1;
        let z = self.fconst(0.0, span);
        let o = self.fconst(1.0, span);
        let tc = self.b.clamp(t, z, o, span);
        let ns = self.fconst(nseg as f64, span);
        let x = self.push_expr(Expr::Binary(BinaryOp::Mul, tc, ns), span);
        let fl = self.push_expr(Expr::Math(MathFn::Floor, vec![x]), span);
        let last = self.fconst((nseg - 1) as f64, span);
        let seg = self.push_expr(Expr::Math(MathFn::Min, vec![fl, last]), span);
        let u = self.push_expr(Expr::Binary(BinaryOp::Sub, x, seg), span);
        let base = if n >= 4 { 1.0 } else { 0.0 };
        let b = self.fconst(base, span);
        let i0 = self.push_expr(Expr::Binary(BinaryOp::Add, seg, b), span);
        let i1 = self.push_expr(Expr::Binary(BinaryOp::Add, i0, o), span);
        let i0 = self.push_expr(Expr::Convert(i0, Ty::Int), span);
        let i1 = self.push_expr(Expr::Convert(i1, Ty::Int), span);
        let a = self.push_expr(Expr::LoadElem(arr, i0), span);
        let c = self.push_expr(Expr::LoadElem(arr, i1), span);
        let uu = if elem.is_float() {
            u
        } else {
            self.push_expr(Expr::Splat(u, Ty::Vec3), span)
        };
        let h = self.b.mix(a, c, uu, span);
        self.val(h, elem)
    }

    /// `texture`, `environment`, `shadow`, `bump` with optional
    /// `"name", value` parameter pairs (`"blur"`, `"width"`, `"filter"`,
    /// ... are accepted; Salt's filtering is bilinear).
    fn texture_call(
        &mut self,
        sp: Special,
        args: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        let Some(first) = args.first() else {
            self.error(span, "expected a texture file name");
            return None;
        };
        // name or name[channel]
        let (name_expr, channel) = match &first.kind {
            ExprKind::Index { base, index } => (&**base, Some(&**index)),
            _ => (first, None),
        };
        let nv = self.expr(name_expr, Some(SlTy::STRING))?;
        let file = self.str_arg(&nv, name_expr)?;
        let ch = match channel {
            Some(c) => self.expr_as(c, SlTy::FLOAT)?.h,
            None => self.fconst(0.0, span),
        };
        // Positional arguments end at the first string (parameter list).
        let rest = &args[1..];
        let npos = rest
            .iter()
            .position(|a| matches!(a.kind, ExprKind::Str(_)))
            .unwrap_or(rest.len());
        let (pos, params) = rest.split_at(npos);
        if params.len() % 2 != 0 {
            self.error(
                params[params.len() - 1].span,
                "texture parameters come in \"name\", value pairs",
            );
            return None;
        }
        for pair in params.chunks(2) {
            if let ExprKind::Str(pname) = &pair[0].kind {
                const KNOWN: &[&str] = &[
                    "blur", "sblur", "tblur", "width", "swidth", "twidth", "filter", "fill",
                    "samples", "bias", "lerp",
                ];
                if !KNOWN.contains(&pname.as_str()) {
                    self.error(
                        pair[0].span,
                        format!("unknown texture parameter \"{pname}\""),
                    )
                    .notes
                    .push(format!("help: known parameters are {}", KNOWN.join(", ")));
                    return None;
                }
            }
            self.expr(&pair[1], None)?;
        }
        let fid = self.string_id(&file);
        let ty = match want {
            Some(w) if w.is_float() => SlTy::FLOAT,
            Some(w) if w.base == Base::Color => SlTy::COLOR,
            _ if sp == Special::Shadow => SlTy::FLOAT,
            _ if sp == Special::Bump => SlTy::NORMAL,
            _ => SlTy::FLOAT,
        };
        match sp {
            Special::Texture => {
                let (s, t) = match pos.len() {
                    0 => (self.global_load("s", span)?, self.global_load("t", span)?),
                    2 => (
                        self.expr_as(&pos[0], SlTy::FLOAT)?.h,
                        self.expr_as(&pos[1], SlTy::FLOAT)?.h,
                    ),
                    8 => {
                        // Four corners: sample at their average.
                        let mut ss = Vec::new();
                        for p in pos {
                            ss.push(self.expr_as(p, SlTy::FLOAT)?.h);
                        }
                        let q = self.fconst(0.25, span);
                        let avg = |this: &mut Self, idx: [usize; 4]| {
                            let a = this.push_expr(
                                Expr::Binary(BinaryOp::Add, ss[idx[0]], ss[idx[1]]),
                                span,
                            );
                            let b = this.push_expr(
                                Expr::Binary(BinaryOp::Add, ss[idx[2]], ss[idx[3]]),
                                span,
                            );
                            let c = this.push_expr(Expr::Binary(BinaryOp::Add, a, b), span);
                            this.push_expr(Expr::Binary(BinaryOp::Mul, c, q), span)
                        };
                        (avg(self, [0, 2, 4, 6]), avg(self, [1, 3, 5, 7]))
                    }
                    _ => {
                        self.error(
                            span,
                            "`texture` takes (name), (name, s, t) or (name, s1, t1, ..., s4, t4)",
                        );
                        return None;
                    }
                };
                let h = self
                    .b
                    .image_lookup(fid, ty.ir().width() as u8, ch, s, t, span);
                Some(self.val(h, ty))
            }
            Special::Environment => {
                if pos.len() != 1 && pos.len() != 4 {
                    self.error(
                        span,
                        "`environment` takes (name, direction) or (name, D1, D2, D3, D4)",
                    );
                    return None;
                }
                let d = self.expr_as(&pos[0], SlTy::VECTOR)?;
                for p in &pos[1..] {
                    self.expr_as(p, SlTy::VECTOR)?;
                }
                let ty = if ty.is_float() && want.is_none() {
                    SlTy::COLOR
                } else {
                    ty
                };
                let h = self
                    .b
                    .environment(fid, ty.ir().width() as u8, ch, d.h, span);
                Some(self.val(h, ty))
            }
            Special::Shadow => {
                for p in pos {
                    self.expr(p, None)?;
                }
                self.warn_once(
                    "shadow",
                    span,
                    "`shadow` returns 0 (unshadowed): Salt has no shadow maps",
                );
                let z = self.fconst(0.0, span);
                Some(if ty.is_float() {
                    self.val(z, ty)
                } else {
                    self.op(Expr::Splat(z, ty.ir()), ty, span)
                })
            }
            _ => {
                // bump(name, N, dPds, dPdt [, s, t]): without bump maps the
                // normal is returned unchanged.
                let Some(n) = pos.first() else {
                    self.error(span, "`bump` takes (name, N, dPds, dPdt)");
                    return None;
                };
                let nv = self.expr_as(n, SlTy::NORMAL)?;
                for p in &pos[1..] {
                    self.expr(p, None)?;
                }
                self.warn_once(
                    "bump",
                    span,
                    "`bump` returns its normal unchanged: Salt has no bump-map files",
                );
                Some(Val {
                    ty: SlTy::NORMAL,
                    ..nv
                })
            }
        }
    }

    /// `fresnel(I, N, eta, Kr, Kt [, R, T])`: Schlick-free exact dielectric
    /// Fresnel terms written to the output arguments.
    fn fresnel(&mut self, args: &'a [ast::Expr], span: Span) -> Option<Val> {
        if args.len() != 5 && args.len() != 7 {
            self.error(
                span,
                "`fresnel` takes (I, N, eta, Kr, Kt) or (I, N, eta, Kr, Kt, R, T)",
            );
            return None;
        }
        let i = self.expr_as(&args[0], SlTy::VECTOR)?;
        let n = self.expr_as(&args[1], SlTy::NORMAL)?;
        let eta = self.expr_as(&args[2], SlTy::FLOAT)?;
        // c = |I.N| / |I|; g^2 = 1/eta^2 - 1 + c^2;
        // Kr = 0.5 ((g-c)/(g+c))^2 (1 + ((c(g+c)-1)/(c(g-c)+1))^2), 1 if g^2 < 0
        let il = self.b.normalize(i.h, span);
        let nl = self.b.normalize(n.h, span);
        let d = self.push_expr(Expr::Math(MathFn::Dot, vec![il, nl]), span);
        let c = self.push_expr(Expr::Math(MathFn::Abs, vec![d]), span);
        let one = self.fconst(1.0, span);
        let e2 = self.push_expr(Expr::Binary(BinaryOp::Mul, eta.h, eta.h), span);
        let inv = self.push_expr(Expr::Binary(BinaryOp::Div, one, e2), span);
        let c2 = self.push_expr(Expr::Binary(BinaryOp::Mul, c, c), span);
        let g2a = self.push_expr(Expr::Binary(BinaryOp::Sub, inv, one), span);
        let g2 = self.push_expr(Expr::Binary(BinaryOp::Add, g2a, c2), span);
        let z = self.fconst(0.0, span);
        let g2c = self.push_expr(Expr::Math(MathFn::Max, vec![g2, z]), span);
        let g = self.push_expr(Expr::Math(MathFn::Sqrt, vec![g2c]), span);
        let gmc = self.push_expr(Expr::Binary(BinaryOp::Sub, g, c), span);
        let gpc = self.push_expr(Expr::Binary(BinaryOp::Add, g, c), span);
        let r1 = self.push_expr(Expr::Binary(BinaryOp::Div, gmc, gpc), span);
        let r1s = self.push_expr(Expr::Binary(BinaryOp::Mul, r1, r1), span);
        let a = self.push_expr(Expr::Binary(BinaryOp::Mul, c, gpc), span);
        let a = self.push_expr(Expr::Binary(BinaryOp::Sub, a, one), span);
        let b = self.push_expr(Expr::Binary(BinaryOp::Mul, c, gmc), span);
        let b = self.push_expr(Expr::Binary(BinaryOp::Add, b, one), span);
        let r2 = self.push_expr(Expr::Binary(BinaryOp::Div, a, b), span);
        let r2s = self.push_expr(Expr::Binary(BinaryOp::Mul, r2, r2), span);
        let t = self.push_expr(Expr::Binary(BinaryOp::Add, one, r2s), span);
        let half = self.fconst(0.5, span);
        let kr = self.push_expr(Expr::Binary(BinaryOp::Mul, r1s, t), span);
        let kr = self.push_expr(Expr::Binary(BinaryOp::Mul, kr, half), span);
        let tir = self.push_expr(Expr::Binary(BinaryOp::Lt, g2, z), span);
        let kr = self.push_expr(
            Expr::Select {
                cond: tir,
                accept: one,
                reject: kr,
            },
            span,
        );
        let kr = self.b.clamp(kr, z, one, span);
        let kt = self.push_expr(Expr::Binary(BinaryOp::Sub, one, kr), span);
        let (krl, _, kri) = self.lvalue(&args[3])?;
        self.store_maybe_elem(krl, kri, kr);
        let (ktl, _, kti) = self.lvalue(&args[4])?;
        self.store_maybe_elem(ktl, kti, kt);
        if args.len() == 7 {
            let rv = self.reflect_vals(i.h, nl, span);
            let (rl, _, ri) = self.lvalue(&args[5])?;
            self.store_maybe_elem(rl, ri, rv);
            let tv = self.refract(il, nl, eta.h, span);
            let (tl, _, ti) = self.lvalue(&args[6])?;
            self.store_maybe_elem(tl, ti, tv.h);
        }
        let zz = self.push_expr(Expr::Float(0.0), span);
        Some(Val {
            h: zz,
            ty: SlTy::VOID,
            arr: None,
        })
    }

    fn reflect_vals(&mut self, i: H, n: H, span: Span) -> H {
        let d = self.push_expr(Expr::Math(MathFn::Dot, vec![i, n]), span);
        let two = self.fconst(2.0, span);
        let d2 = self.push_expr(Expr::Binary(BinaryOp::Mul, d, two), span);
        let s = self.push_expr(Expr::Binary(BinaryOp::Mul, n, d2), span);
        self.push_expr(Expr::Binary(BinaryOp::Sub, i, s), span)
    }

    fn store_maybe_elem(&mut self, local: Handle<Local>, idx: Option<H>, value: H) {
        match idx {
            Some(i) => self.push_stmt(Stmt::StoreElem {
                local,
                index: i,
                value,
            }),
            None => self.store(local, value),
        }
    }
}

/// Spline bases: (name, knot step per segment, coefficient matrix with rows
/// for u^3, u^2, u, 1).
#[allow(clippy::type_complexity)]
const SPLINE_BASES: &[(&str, u32, [[f64; 4]; 4])] = &[
    (
        "catmull-rom",
        1,
        [
            [-0.5, 1.5, -1.5, 0.5],
            [1.0, -2.5, 2.0, -0.5],
            [-0.5, 0.0, 0.5, 0.0],
            [0.0, 1.0, 0.0, 0.0],
        ],
    ),
    (
        "bspline",
        1,
        [
            [-1.0 / 6.0, 0.5, -0.5, 1.0 / 6.0],
            [0.5, -1.0, 0.5, 0.0],
            [-0.5, 0.0, 0.5, 0.0],
            [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0, 0.0],
        ],
    ),
    (
        "b-spline",
        1,
        [
            [-1.0 / 6.0, 0.5, -0.5, 1.0 / 6.0],
            [0.5, -1.0, 0.5, 0.0],
            [-0.5, 0.0, 0.5, 0.0],
            [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0, 0.0],
        ],
    ),
    (
        "bezier",
        3,
        [
            [-1.0, 3.0, -3.0, 1.0],
            [3.0, -6.0, 3.0, 0.0],
            [-3.0, 3.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
        ],
    ),
    (
        "hermite",
        2,
        [
            [2.0, 1.0, -2.0, 1.0],
            [-3.0, -2.0, 3.0, -1.0],
            [0.0, 1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
        ],
    ),
    ("linear", 1, [[0.0; 4]; 4]),
];

/// Matches a built-in signature against argument types. Returns the total
/// conversion cost, the parameter types, and the return type.
fn match_sig(
    ret: P,
    params: &[P],
    vals: &[Val],
    want: Option<SlTy>,
) -> Option<(u32, Vec<SlTy>, SlTy)> {
    if params.len() != vals.len() {
        return None;
    }
    // Bind generics from the first argument that can bind them (prefer a
    // triple over a float so that mix(color, color, float) is a color mix).
    let mut generic: Option<SlTy> = None;
    let mut geometric: Option<SlTy> = None;
    for (p, v) in params.iter().zip(vals) {
        match p {
            P::Generic
                if builtins::binds(*p, v.ty)
                    && generic.is_none_or(|g| g.is_float() && !v.ty.is_float()) =>
            {
                generic = Some(v.ty);
            }
            P::Geometric if builtins::binds(*p, v.ty) && geometric.is_none() => {
                geometric = Some(v.ty)
            }
            _ => {}
        }
    }
    if generic.is_some_and(|g| g.is_float()) && matches!(ret, P::Generic) {
        if let Some(w) = want.filter(|w| w.is_triple()) {
            generic = Some(w);
        }
    }
    let mut cost = 0;
    let mut tys = Vec::new();
    for (p, v) in params.iter().zip(vals) {
        let t = match p {
            P::Fixed(t) => *t,
            P::Generic => generic?,
            P::Geometric => geometric?,
            P::AnyTriple => {
                if !v.ty.is_triple() {
                    return None;
                }
                v.ty
            }
            P::Any => {
                tys.push(SlTy::VOID);
                continue;
            }
        };
        cost += conversion_cost(v.ty, t)?;
        tys.push(t);
    }
    let rty = match ret {
        P::Fixed(t) => t,
        P::Generic => generic.unwrap_or(SlTy::FLOAT),
        P::Geometric => geometric.unwrap_or(SlTy::VECTOR),
        _ => SlTy::FLOAT,
    };
    Some((cost, tys, rty))
}

fn sig_text(sig: &str) -> String {
    let (_, args) = sig.split_once('(').unwrap_or(("", ")"));
    let names: Vec<&str> = args
        .trim_end_matches(')')
        .split(',')
        .filter(|s| !s.is_empty())
        .map(|a| match a {
            "f" => "float",
            "p" => "point",
            "v" => "vector",
            "n" => "normal",
            "c" => "color",
            "m" => "matrix",
            "s" => "string",
            "T" => "T",
            "G" => "point|vector|normal",
            "3" => "triple",
            _ => "array",
        })
        .collect();
    format!("({})", names.join(", "))
}

fn self_names_placeholder() -> Vec<&'static str> {
    builtins::BUILTINS.iter().map(|b| b.0).collect()
}

/// The closest name by edit distance (at most 2 edits).
fn similar_name<'n>(name: &str, candidates: &[&'n str]) -> Option<&'n str> {
    fn dist(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut prev: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut cur = vec![i + 1];
            for (j, cb) in b.iter().enumerate() {
                cur.push(
                    (prev[j] + (ca != *cb) as usize)
                        .min(prev[j + 1] + 1)
                        .min(cur[j] + 1),
                );
            }
            prev = cur;
        }
        prev[b.len()]
    }
    candidates
        .iter()
        .map(|c| (dist(name, c), *c))
        .filter(|(d, _)| *d <= 2 && *d > 0)
        .min()
        .map(|(_, c)| c)
}

enum FmtArg {
    Num(f64),
    Str(String),
}

/// RSL's `format`/`printf` conversions on constant arguments.
fn format_rsl(fmt: &str, args: &[FmtArg]) -> String {
    let mut out = String::new();
    let mut it = args.iter();
    let mut chars = fmt.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '%' {
            out.push(c);
            continue;
        }
        // Skip flags/width/precision.
        let mut spec = String::new();
        while let Some(&n) = chars.peek() {
            if n.is_ascii_digit() || n == '.' || n == '-' {
                spec.push(n);
                chars.next();
            } else {
                break;
            }
        }
        match chars.next() {
            Some('%') => out.push('%'),
            Some('f' | 'g' | 'e' | 'd' | 'i') => match it.next() {
                Some(FmtArg::Num(x)) => out.push_str(&format!("{x}")),
                Some(FmtArg::Str(s)) => out.push_str(s),
                None => {}
            },
            Some('s') => match it.next() {
                Some(FmtArg::Str(s)) => out.push_str(s),
                Some(FmtArg::Num(x)) => out.push_str(&format!("{x}")),
                None => {}
            },
            Some(o) => {
                out.push('%');
                out.push_str(&spec);
                out.push(o);
            }
            None => out.push('%'),
        }
    }
    out
}

/// `match(pattern, subject)`: a regular expression search supporting
/// literals, `.`, `*`, `+`, `?`, `^` and `$` (what shaders use it for).
pub fn regex_match(pattern: &str, subject: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let s: Vec<char> = subject.chars().collect();
    fn here(p: &[char], s: &[char]) -> bool {
        if p.is_empty() {
            return true;
        }
        if p[0] == '$' && p.len() == 1 {
            return s.is_empty();
        }
        if p.len() >= 2 && matches!(p[1], '*' | '+' | '?') {
            let min = if p[1] == '+' { 1 } else { 0 };
            let max = if p[1] == '?' { 1 } else { usize::MAX };
            let mut n = 0;
            while n < s.len() && n < max && (p[0] == '.' || p[0] == s[n]) {
                n += 1;
            }
            loop {
                if n >= min && here(&p[2..], &s[n..]) {
                    return true;
                }
                if n == 0 || n <= min {
                    return false;
                }
                n -= 1;
            }
        }
        !s.is_empty() && (p[0] == '.' || p[0] == s[0]) && here(&p[1..], &s[1..])
    }
    if p.first() == Some(&'^') {
        return here(&p[1..], &s);
    }
    (0..=s.len()).any(|i| here(&p, &s[i..]))
}
