//! Expressions: literals, names, assignments and lvalues, RSL's
//! conversions between types; the rest of an expression's kinds are in
//! `operators`, `spaces` (casts), `calls` and `special`.

use super::calls::similar_name;
use super::types::{conversion_cost, Base, SlTy};
use super::{Lowerer, Sym, Val, H};
use crate::ast::{self, BinOp, ExprKind, ShaderKind, UnOp};
use crate::diag::Span;
use crate::diag::{Code, Diagnostic};
use crate::ir::{BinaryOp, Expr, Handle, Local, Ty, UnaryOp};
use crate::model::Meaning;

impl<'a> Lowerer<'a> {
    /// The value `h` as RSL type `ty`. The IR type the builder inferred
    /// must be `ty`'s: a mismatch is a bug in the lowering, reported as an
    /// internal error rather than left for a backend to trip over.
    pub(super) fn val(&mut self, h: H, ty: SlTy) -> Val {
        if ty != SlTy::VOID && ty.array.is_none() && self.b.ty(h) != ty.ir() {
            self.error(
                Code::Internal,
                self.b.kernel().exprs().span(h),
                format!(
                    "internal error: a {ty} lowered to IR of type {:?}",
                    self.b.ty(h)
                ),
            );
        }
        Val { h, ty, arr: None }
    }

    pub(super) fn op(&mut self, expr: Expr, ty: SlTy, span: Span) -> Val {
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
                    Code::TypeMismatch,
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
                self.error(
                    Code::ArrayUse,
                    span,
                    "`{ ... }` is only allowed as an array initializer",
                );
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
                        self.error(
                            Code::TypeMismatch,
                            span,
                            format!("cannot negate a {}", v.ty),
                        );
                        None
                    }
                }
            }
            ExprKind::Binary { .. } => self.binary_chain(e, want),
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
                        Code::TypeMismatch,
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
                if ty.base == Base::String {
                    // Known strings under a known condition fold.
                    match self.b.expr(c) {
                        Expr::Bool(true) => return Some(a),
                        Expr::Bool(false) => return Some(b),
                        _ => {}
                    }
                }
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
                if b.arr.is_none() && b.ty.is_triple() {
                    // `c[0]`: a component, as PRMan reads a colour or point.
                    let i = self.expr_as(index, SlTy::FLOAT)?;
                    let c = self.component(b.h, 3, i.h, span);
                    return Some(self.val(c, SlTy::FLOAT));
                }
                let Some(arr) = b.arr else {
                    self.error(
                        Code::TypeMismatch,
                        base.span,
                        format!("cannot index a {}", b.ty),
                    )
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

    pub(super) fn ident(&mut self, name: &str, span: Span) -> Option<Val> {
        match self.lookup(name).cloned() {
            Some(Sym::Var {
                decl,
                local,
                ty,
                str_value,
                ..
            }) => {
                self.note_use(span, Meaning::Declared(decl));
                self.read.insert(local);
                if ty.array.is_some() {
                    let dummy = self.push_expr(Expr::Float(0.0), span);
                    return Some(Val {
                        h: dummy,
                        ty,
                        arr: Some(local),
                    });
                }
                if ty.base == Base::String {
                    // A string known here folds to its id; one chosen at
                    // run time (assigned under a condition, in a loop) is
                    // read from its local like any value.
                    let Some(s) = str_value else {
                        return Some(self.op(Expr::Load(local), ty, span));
                    };
                    let id = self.string_id(&s);
                    return Some(self.op(Expr::Str(id), ty, span));
                }
                Some(self.op(Expr::Load(local), ty, span))
            }
            Some(Sym::Funcs(_)) => {
                self.error(
                    Code::NotAFunction,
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
                    let light_var = match name {
                        "L" => Some((l, SlTy::VECTOR)),
                        "Cl" => Some((cl, SlTy::COLOR)),
                        _ => None,
                    };
                    if let Some((local, ty)) = light_var {
                        self.note_use(span, Meaning::Global(name.to_string()));
                        return Some(self.op(Expr::Load(local), ty, span));
                    }
                }
                if !self.inline_stack.is_empty() {
                    self.global_without_extern(name, span);
                }
                if let Some((local, ty, _)) = self.global(name, span) {
                    self.note_use(span, Meaning::Global(name.to_string()));
                    self.read.insert(local);
                    return Some(self.op(Expr::Load(local), ty, span));
                }
                if let Some(v) = self.old_global(name, span) {
                    return Some(v);
                }
                self.unknown_name(name, span);
                None
            }
        }
    }

    /// A function reading or writing shader global `name` with no
    /// `extern`: RSL wants the declaration, PRMan 3.x went on without it,
    /// and so does Salt, with a warning.
    fn global_without_extern(&mut self, name: &str, span: Span) {
        if let Some((gty, _)) = super::globals::lookup(self.kind, name) {
            let d = Diagnostic::warning(
                Code::Lenient,
                span,
                format!("global `{name}` used in a function without `extern`"),
            )
            .with_note(format!(
                "help: RSL wants it declared in the function: `extern {gty} {name};`"
            ));
            self.diags.push(d);
        }
    }

    /// Globals PRMan let shader types read that RISpec does not list for
    /// them, read as what they meant there (with a warning): `Ps` in a
    /// surface is the surface point `P`; `I` in a light is the view ray
    /// to the point being lit, `Ps - E`.
    fn old_global(&mut self, name: &str, span: Span) -> Option<Val> {
        let (meaning, value) = match (self.kind, name) {
            (ShaderKind::Surface, "Ps") => ("the surface point `P`", self.global_load("P", span)?),
            (ShaderKind::Light, "I") => {
                let ps = self.global_load("Ps", span)?;
                let e = self.global_load("E", span)?;
                let i = self.push_expr(Expr::Binary(BinaryOp::Sub, ps, e), span);
                ("`Ps - E`, the view ray to the point being lit", i)
            }
            _ => return None,
        };
        self.note_use(span, Meaning::Global(name.to_string()));
        let what = self.kind.name();
        self.diags.push(Diagnostic::warning(
            Code::Lenient,
            span,
            format!(
                "`{name}` is not a global of {what} shaders; it is read as {meaning}, as PRMan did"
            ),
        ));
        let ty = if name == "I" {
            SlTy::VECTOR
        } else {
            SlTy::POINT
        };
        Some(self.val(value, ty))
    }

    pub(super) fn unknown_name(&mut self, name: &str, span: Span) {
        if (name == "L" || name == "Cl") && self.kind == crate::ast::ShaderKind::Surface {
            self.error(
                Code::GlobalUnavailable,
                span,
                format!("`{name}` is only defined inside an `illuminance` loop"),
            );
            return;
        }
        if super::globals::exists_elsewhere(name) {
            let kinds = super::globals::kinds_with(name).join(", ");
            self.error(
                Code::GlobalUnavailable,
                span,
                format!("`{name}` is not available in {} shaders", self.kind.name()),
            )
            .notes
            .push(format!("note: `{name}` is a global of {kinds} shaders"));
            return;
        }
        // Suggestions come from the variables in scope and the shader
        // type's globals (not from functions: this is not a call).
        let mut in_scope: Vec<&str> = super::globals::names(self.kind).collect();
        // The first scope holds the global functions only.
        for scope in self.scopes.iter().skip(1) {
            for (n, sym) in scope {
                if matches!(sym, Sym::Var { .. }) && !n.starts_with("salt_") {
                    in_scope.push(n);
                }
            }
        }
        in_scope.sort_unstable();
        let best = similar_name(name, &in_scope).map(str::to_string);
        let d = self.error(
            Code::UnknownName,
            span,
            format!("unknown identifier `{name}`"),
        );
        d.label = "not declared".into();
        if let Some(best) = best {
            d.notes.push(format!("help: did you mean `{best}`?"));
        }
    }

    pub(super) fn tuple(
        &mut self,
        items: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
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
                self.error(Code::ArrayUse, span, format!("a parenthesized list must have 3 (a triple) or 16 (a matrix) elements, not {n}"));
                None
            }
        }
    }

    pub(super) fn assign(
        &mut self,
        op: Option<BinOp>,
        target: &'a ast::Expr,
        value: &'a ast::Expr,
        span: Span,
    ) -> Option<Val> {
        if let ast::ExprKind::Index { base, index } = &target.kind {
            if self.names_a_triple(base) {
                return self.assign_component(op, base, index, value, span);
            }
        }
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
        self.store_at(local, index, v.h);
        Some(v)
    }

    /// Whether `e` is a variable holding one triple (not an array), whose
    /// `[i]` is a component.
    fn names_a_triple(&self, e: &ast::Expr) -> bool {
        let ast::ExprKind::Ident(name) = &e.kind else {
            return false;
        };
        let ty = match self.lookup(name) {
            Some(Sym::Var { ty, .. }) => Some(*ty),
            Some(Sym::Funcs(_)) => None,
            None => super::globals::lookup(self.kind, name).map(|g| g.0),
        };
        ty.is_some_and(|t| t.array.is_none() && t.is_triple())
    }

    /// `c[i] = x` (and `c[i] += x`) on a triple: the whole triple is
    /// stored with one component replaced.
    fn assign_component(
        &mut self,
        op: Option<BinOp>,
        base: &'a ast::Expr,
        index: &'a ast::Expr,
        value: &'a ast::Expr,
        span: Span,
    ) -> Option<Val> {
        let (local, _, _) = self.lvalue(base)?;
        let i = self.expr_as(index, SlTy::FLOAT)?;
        let whole = self.push_expr(Expr::Load(local), base.span);
        let x = match op {
            None => self.expr_as(value, SlTy::FLOAT)?,
            Some(bop) => {
                let c = self.component(whole, 3, i.h, base.span);
                let cur = self.val(c, SlTy::FLOAT);
                let rhs = self.expr(value, Some(SlTy::FLOAT))?;
                let r = self.binary_vals(bop, cur, rhs, span, base.span, value.span)?;
                self.coerce(r, SlTy::FLOAT, span)?
            }
        };
        let new = self.with_component(whole, 3, i.h, x.h, span);
        self.store_at(local, None, new);
        Some(x)
    }

    /// The local (and element index) an assignment writes.
    pub(super) fn lvalue(
        &mut self,
        target: &'a ast::Expr,
    ) -> Option<(Handle<Local>, SlTy, Option<H>)> {
        match &target.kind {
            ExprKind::Ident(name) => match self.lookup(name).cloned() {
                Some(Sym::Var {
                    decl,
                    local,
                    ty,
                    writable,
                    ..
                }) => {
                    self.note_use(target.span, Meaning::Declared(decl));
                    if !writable {
                        self.read_only(name, target.span);
                        return None;
                    }
                    self.written.insert(local);
                    Some((local, ty, None))
                }
                Some(Sym::Funcs(_)) => {
                    self.error(
                        Code::NotAFunction,
                        target.span,
                        format!("cannot assign to function `{name}`"),
                    );
                    None
                }
                None => {
                    if self.light_vars.last().is_some() && (name == "L" || name == "Cl") {
                        self.read_only(name, target.span);
                        return None;
                    }
                    if !self.inline_stack.is_empty() {
                        self.global_without_extern(name, target.span);
                    }
                    match self.global(name, target.span) {
                        Some((l, ty, true)) => {
                            self.note_use(target.span, Meaning::Global(name.clone()));
                            self.written.insert(l);
                            Some((l, ty, None))
                        }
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
                    self.error(
                        Code::TypeMismatch,
                        base.span,
                        format!("cannot index a {ty}"),
                    );
                    return None;
                }
                let i = self.expr_as(index, SlTy::FLOAT)?;
                let ih = self.push_expr(Expr::Convert(i.h, Ty::Int), index.span);
                Some((local, ty, Some(ih)))
            }
            _ => {
                self.error(
                    Code::NotAssignable,
                    target.span,
                    "this cannot be assigned to",
                )
                .set_label("not a variable");
                None
            }
        }
    }

    pub(super) fn read_only(&mut self, name: &str, span: Span) {
        let kind = self.kind.name();
        let ty = super::globals::lookup(self.kind, name)
            .map(|g| g.0.to_string())
            .unwrap_or_else(|| "float".into());
        self.error(
            Code::NotAssignable,
            span,
            format!("cannot assign to `{name}`: it is read-only in {kind} shaders"),
        )
        .set_label("read-only")
        .add_note(format!(
            "help: copy it into a local variable first: `{ty} my{name} = {name};`"
        ));
    }

    pub(super) fn store_maybe_elem(&mut self, local: Handle<Local>, idx: Option<H>, value: H) {
        self.store_at(local, idx, value);
    }
}
