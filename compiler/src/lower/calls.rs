//! Calls: user functions (inlined), overload resolution against the
//! built-in registry, and the built-ins that are registry rows.

use super::builtins::{self, Op, P};
use super::types::{conversion_cost, Base, SlTy};
use super::{Lowerer, Sym, Val, H};
use crate::ast::{self};
use crate::diag::Code;
use crate::diag::Span;
use crate::ir::{BinaryOp, Expr, MathFn, Stmt, Ty, UnaryOp};
use crate::model::Meaning;

impl<'a> Lowerer<'a> {
    pub(super) fn call(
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
                Code::NotAFunction,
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
            // Suggestions: the built-ins and this file's functions.
            let mut candidates: Vec<&str> = builtins::BUILTINS.iter().map(|b| b.0).collect();
            candidates.extend(self.funcs.iter().map(|f| f.name.name.as_str()));
            candidates.sort_unstable();
            let best = similar_name(&name.name, &candidates).map(str::to_string);
            let d = self.error(
                Code::UnknownName,
                name.span,
                format!("unknown function `{}`", name.name),
            );
            d.label = "not a built-in or a function of this file".into();
            if let Some(best) = best {
                d.notes.push(format!("help: did you mean `{best}`?"));
            }
            return None;
        }
        self.note_use(name.span, Meaning::Builtin(name.name.clone()));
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
            let Some((ret, mut params)) = builtins::parse_sig(sig) else {
                continue;
            };
            if builtins::is_variadic(sig) {
                if let Some(&last) = params.last() {
                    params.resize(vals.len().max(params.len()), last);
                }
            }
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
                Code::NoMatchingForm,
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

    pub(super) fn call_user(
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
        let chosen = best.map_or(list[0], |(_, fi)| fi);
        self.note_use(name.span, Meaning::Declared(self.funcs[chosen].name.span));
        let Some((_, fi)) = best else {
            let got: Vec<String> = vals.iter().map(|v| v.ty.to_string()).collect();
            let f = self.funcs[list[0]];
            let want_n = f.params.len();
            let d = if list.len() == 1 && want_n != vals.len() {
                self.error(
                    Code::NoMatchingForm,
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
                    Code::NoMatchingForm,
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
                bound.push((arr, pty, None));
                continue;
            }
            let cv = self.coerce(*v, pty, a.span)?;
            let local = self.new_local(&p.name.name, pty.ir(), None, p.name.span);
            self.store(local, cv.h);
            // A string argument known here is known in the body (a space
            // or map name passed down, as the book's displace.h does).
            bound.push((local, pty, self.string_value(pty, Some(cv.h))));
            if p.output {
                match self.lvalue(a) {
                    Some((target, tty, idx)) => {
                        writeback.push((local, pty, target, tty, idx, a.span))
                    }
                    None => return None,
                }
            }
        }
        let ret = if self.checking_uncalled {
            // Checking an uncalled function needs its callees' signatures,
            // not their bodies: those are checked on their own, once.
            let ret_ty = SlTy::from_ast(f.ret);
            (ret_ty.base != Base::Void).then(|| {
                let l = self.new_local(&format!("{}_result", f.name.name), ret_ty.ir(), None, span);
                self.zero_local(l, ret_ty, span);
                (l, ret_ty)
            })
        } else {
            self.inline_body(fi, &bound, span)
        };
        if ret.is_none() && f.ret != ast::BaseType::Void {
            return None; // the inlining failed and said why
        }
        for (local, pty, target, tty, idx, aspan) in writeback {
            let v = self.op(Expr::Load(local), pty, aspan);
            let v = self.coerce(v, tty.elem(), aspan)?;
            self.store_at(target, idx, v.h);
            if pty.base == Base::String {
                self.forget_string_in(target);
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

    pub(super) fn builtin(
        &mut self,
        op: Op,
        args: &'a [ast::Expr],
        v: &[Val],
        rty: SlTy,
        span: Span,
    ) -> Option<Val> {
        let h = |i: usize| v[i].h;
        Some(match op {
            Op::Math(f @ (MathFn::Min | MathFn::Max)) => {
                // Two or more values, from the left.
                let mut acc = h(0);
                for x in &v[1..] {
                    acc = self.b.math(f, &[acc, x.h], span);
                }
                self.val(acc, rty)
            }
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
            Op::Depth => self.depth(h(0), span),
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
                let c = self.component(h(0), width, idx, span);
                self.val(c, SlTy::FLOAT)
            }
            Op::SetCompIndex => {
                let (local, _, ix) = self.lvalue(&args[0])?;
                let idx = self.component_index(&args[1..args.len() - 1], v, span)?;
                let x = v[v.len() - 1].h;
                let width = v[0].ty.ir().width() as u8;
                let nv = self.with_component(h(0), width, idx, x, span);
                self.store_at(local, ix, nv);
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
                let a = self.quotient_or_zero(dun, dud, rty, span);
                let b = self.quotient_or_zero(dvn, dvd, rty, span);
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
                let n = self.push_expr(Expr::Math(MathFn::Cross, vec![pu, pv]), span);
                let n = self.oriented_like_ng(n, span);
                self.val(n, SlTy::NORMAL)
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
            Op::Special(_) => unreachable!("specials are dispatched before overloads"),
        })
    }

    /// `(Du(x), Dv(x))`.
    pub(super) fn derivs(&mut self, x: H, span: Span) -> (H, H) {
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
    pub(super) fn filter_width(&mut self, x: H, span: Span) -> Option<H> {
        let (du, dv) = (self.global_load("du", span)?, self.global_load("dv", span)?);
        let (a, b) = self.derivs(x, span);
        let a = self.push_expr(Expr::Binary(BinaryOp::Mul, a, du), span);
        let b = self.push_expr(Expr::Binary(BinaryOp::Mul, b, dv), span);
        let a = self.push_expr(Expr::Math(MathFn::Abs, vec![a]), span);
        let b = self.push_expr(Expr::Math(MathFn::Abs, vec![b]), span);
        Some(self.push_expr(Expr::Binary(BinaryOp::Add, a, b), span))
    }

    pub(super) fn global_load(&mut self, name: &str, span: Span) -> Option<H> {
        match self.global(name, span) {
            Some((l, _, _)) => Some(self.push_expr(Expr::Load(l), span)),
            None => {
                self.error(
                    Code::GlobalUnavailable,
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

    pub(super) fn geometric_normal(&mut self, span: Span) -> Option<H> {
        self.global_load("Ng", span)
    }

    /// `n` (a `dPdu ^ dPdv`-style cross product) turned the way the
    /// primitive turns `Ng`: where the scene's orientation or a mirroring
    /// transform flips `Ng` against `dPdu ^ dPdv`, RenderMan flips
    /// `calculatenormal` too, so that `N = calculatenormal(P)` of an
    /// undisplaced P is `Ng`. Shader types without `Ng` keep `n`.
    fn oriented_like_ng(&mut self, n: H, span: Span) -> H {
        if super::globals::lookup(self.kind, "Ng").is_none() {
            return n;
        }
        let (Some(ng), Some(pu), Some(pv)) = (
            self.global_load("Ng", span),
            self.global_load("dPdu", span),
            self.global_load("dPdv", span),
        ) else {
            return n;
        };
        let own = self.push_expr(Expr::Math(MathFn::Cross, vec![pu, pv]), span);
        let agree = self.push_expr(Expr::Math(MathFn::Dot, vec![ng, own]), span);
        let zero = self.fconst(0.0, span);
        let flipped = self.push_expr(Expr::Binary(BinaryOp::Lt, agree, zero), span);
        let minus = self.push_expr(Expr::Unary(UnaryOp::Neg, n), span);
        self.push_expr(
            Expr::Select {
                cond: flipped,
                accept: minus,
                reject: n,
            },
            span,
        )
    }

    /// Component `idx` (a float, 0-based) of `v`, a value `width` wide:
    /// `comp(v, i)`, and `v[i]` as PRMan reads a triple.
    pub(super) fn component(&mut self, v: H, width: u8, idx: H, span: Span) -> H {
        let mut acc = self.push_expr(Expr::Extract(v, 0), span);
        for c in 1..width {
            let e = self.push_expr(Expr::Extract(v, c), span);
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
        acc
    }

    /// `v` with component `idx` replaced by `x`.
    pub(super) fn with_component(&mut self, v: H, width: u8, idx: H, x: H, span: Span) -> H {
        let mut comps = Vec::new();
        for c in 0..width {
            let e = self.push_expr(Expr::Extract(v, c), span);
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
        self.push_expr(Expr::Compose(comps), span)
    }

    pub(super) fn component_index(
        &mut self,
        idx_args: &[ast::Expr],
        v: &[Val],
        span: Span,
    ) -> Option<H> {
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

    pub(super) fn refract(&mut self, i: H, n: H, eta: H, span: Span) -> Val {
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

    /// RISpec's `depth(P)`: camera-space z mapped to 0 at the near and 1
    /// at the far clipping plane (the scene's `Clipping`; RenderMan's
    /// default, near epsilon and far infinity, makes every depth 0).
    fn depth(&mut self, p: H, span: Span) -> Val {
        let (near, far) = match self.opts.queries.option("Clipping") {
            Some(crate::ParamValue::Array(v)) if v.len() == 2 => (v[0], v[1]),
            _ => (f64::EPSILON, f64::INFINITY),
        };
        let z = self.push_expr(Expr::Extract(p, 2), span);
        let scale = self.fconst(1.0 / (far - near), span);
        let near = self.fconst(near, span);
        let from_near = self.push_expr(Expr::Binary(BinaryOp::Sub, z, near), span);
        self.op(
            Expr::Binary(BinaryOp::Mul, from_near, scale),
            SlTy::FLOAT,
            span,
        )
    }

    pub(super) fn ptlined(&mut self, p0: H, p1: H, q: H, span: Span) -> Val {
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

    pub(super) fn reflect_vals(&mut self, i: H, n: H, span: Span) -> H {
        let d = self.push_expr(Expr::Math(MathFn::Dot, vec![i, n]), span);
        let two = self.fconst(2.0, span);
        let d2 = self.push_expr(Expr::Binary(BinaryOp::Mul, d, two), span);
        let s = self.push_expr(Expr::Binary(BinaryOp::Mul, n, d2), span);
        self.push_expr(Expr::Binary(BinaryOp::Sub, i, s), span)
    }
}

pub(super) fn match_sig(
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

pub(super) fn sig_text(sig: &str) -> String {
    let (_, args) = sig.split_once('(').unwrap_or(("", ")"));
    let names: Vec<String> = args
        .trim_end_matches(')')
        .split(',')
        .filter(|s| !s.is_empty())
        .map(|a| match a.trim_end_matches("...") {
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
        .zip(args.split(','))
        .map(|(name, a)| {
            if a.trim_end_matches(')').ends_with("...") {
                format!("{name}...")
            } else {
                name.to_string()
            }
        })
        .collect();
    format!("({})", names.join(", "))
}

/// The closest name by edit distance (at most 2 edits).
pub(super) fn similar_name<'n>(name: &str, candidates: &[&'n str]) -> Option<&'n str> {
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

impl Lowerer<'_> {
    /// `num / den` for `Deriv`'s terms, or 0 where the float `den` is 0:
    /// as renderers do, a term whose coordinate does not change along
    /// that direction is dropped (`Deriv(x, s)` on a surface where s
    /// varies only along u), instead of making the whole object inf/NaN.
    fn quotient_or_zero(&mut self, num: H, den: H, ty: SlTy, span: Span) -> H {
        let zero = self.fconst(0.0, span);
        let one = self.fconst(1.0, span);
        let flat = self.push_expr(Expr::Binary(BinaryOp::Eq, den, zero), span);
        let reciprocal = self.push_expr(Expr::Binary(BinaryOp::Div, one, den), span);
        let scale = self.push_expr(
            Expr::Select {
                cond: flat,
                accept: zero,
                reject: reciprocal,
            },
            span,
        );
        let scale = if ty.is_triple() {
            self.push_expr(Expr::Splat(scale, ty.ir()), span)
        } else {
            scale
        };
        self.push_expr(Expr::Binary(BinaryOp::Mul, num, scale), span)
    }
}
