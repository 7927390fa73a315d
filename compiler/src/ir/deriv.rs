//! Forward-mode derivatives: the pass that removes every [`Expr::Deriv`].
//!
//! Lowering writes `Du(x)` and `Dv(x)` (and what is built on them:
//! `Deriv`, `area`, `calculatenormal`, `filterwidth`, `filterstep`) as
//! `Deriv` expressions. [`differentiate`] rewrites the kernel so that every
//! value a `Deriv` reaches also carries its tangent in each direction
//! (d/du, d/dv), computed next to the value by the chain rule; each `Deriv`
//! becomes its operand's tangent. Only what a derivative needs is
//! differentiated: a backward pass from the `Deriv` operands marks the
//! expressions and locals involved, and nothing else changes.
//!
//! - Locals that carry a tangent get one shadow local per direction
//!   (`NAME'u`, `NAME'v`); each store to them also stores the tangent.
//! - A helper function called with a varying argument gets a tangent twin
//!   (`NAME_d`, parameters: the arguments then their tangents; value: the
//!   tangent of the result), made once per function and direction-agnostic.
//! - Inputs that vary over the surface ([`VARYING_INPUTS`]) get tangent
//!   inputs named `Du:NAME` and `Dv:NAME` that the runtime fills from the
//!   geometry; other inputs (parameters, `du`, coordinate systems) are
//!   constant over the surface.
//! - Tangent zero: integer and boolean values, `floor ceil round sign
//!   step`, table and texel lookups, `random()`, `texture()` and
//!   `environment()` (their filters are not modelled), matrices (taken as
//!   constant over the surface), and derivatives themselves (no second
//!   derivatives). Piecewise functions (`min max clamp abs`, `select`)
//!   take the derivative of the branch they pick.
//!
//! Both backends run the rewritten kernel, so derivatives are identical on
//! the interpreter and the GPU.

use super::{
    BinaryOp, Block, Expr, Expression, Function, Handle, Input, Local, MathFn, Stmt, Ty, UnaryOp,
};
use crate::diag::Span;
use std::collections::HashMap;

type H = Handle<Expression>;

/// Shading-point inputs that vary over the surface and so get tangent inputs.
pub const VARYING_INPUTS: &[&str] = &["P", "Ps", "I", "N", "Ng", "s", "t", "u", "v"];

/// The name of the tangent input of `name` in direction `dir` (0: u, 1: v).
pub fn tangent_input(dir: usize, name: &str) -> String {
    format!("{}:{name}", ["Du", "Dv"][dir])
}

/// Replaces every `Deriv` of the kernel by forward-mode tangents.
pub fn differentiate(k: &mut super::Kernel) {
    let seeds: Vec<H> = k
        .exprs
        .iter()
        .filter_map(|(_, e)| match e.expr {
            Expr::Deriv { value, .. } => Some(value),
            _ => None,
        })
        .collect();
    if seeds.is_empty() {
        return;
    }
    let old = std::mem::take(&mut k.exprs);
    let body = std::mem::take(&mut k.body);
    let mut twins = HashMap::new();
    let (exprs, body) = {
        let mut rw = Rewriter::new(
            &old,
            &body,
            &seeds,
            2,
            Inputs::Kernel(&mut k.inputs),
            &mut k.locals,
            &mut k.functions,
            &mut twins,
        );
        let b = rw.block(&body);
        (rw.new, b)
    };
    k.exprs = exprs;
    k.body = body;
}

/// Where the tangents of `Input` expressions come from.
enum Inputs<'a> {
    /// The kernel's tangent inputs `Du:NAME` / `Dv:NAME`, added on demand.
    Kernel(&'a mut Vec<Input>),
    /// A tangent twin: parameter `n + i` is the tangent of parameter `i`.
    Params(u32, Vec<Ty>),
}

struct Rewriter<'a> {
    old: &'a super::Arena<Expression>,
    new: super::Arena<Expression>,
    /// Directions differentiated: 2 (u, v) in a kernel, 1 in a twin.
    dirs: usize,
    need: Vec<bool>,
    map: Vec<Option<H>>,
    tan: Vec<[Option<H>; 2]>,
    shadow: HashMap<Handle<Local>, [Handle<Local>; 2]>,
    inputs: Inputs<'a>,
    funcs: &'a mut Vec<Function>,
    /// Function index -> its twin's index (`None`: the function is flat).
    twins: &'a mut HashMap<u32, Option<u32>>,
    emit_start: u32,
    /// Zero constants emitted first, so they dominate every use.
    zero: [H; 2],
}

fn is_real(ty: Ty) -> bool {
    matches!(ty, Ty::Float | Ty::Vec3)
}

impl<'a> Rewriter<'a> {
    #[allow(clippy::too_many_arguments)]
    fn new(
        old: &'a super::Arena<Expression>,
        body: &Block,
        seeds: &[H],
        dirs: usize,
        inputs: Inputs<'a>,
        locals: &'a mut super::Arena<Local>,
        funcs: &'a mut Vec<Function>,
        twins: &'a mut HashMap<u32, Option<u32>>,
    ) -> Rewriter<'a> {
        let (need, needed_locals) = needs(old, body, seeds);
        let mut shadow = HashMap::new();
        let mut sorted: Vec<_> = needed_locals.into_iter().collect();
        sorted.sort_by_key(|l| l.index());
        for l in sorted {
            let loc = locals[l].clone();
            let mk = |suffix: &str, locals: &mut super::Arena<Local>| {
                locals.append(
                    Local {
                        name: format!("{}'{suffix}", loc.name),
                        ..loc.clone()
                    },
                    Span::default(),
                )
            };
            let u = mk("u", locals);
            let v = mk("v", locals);
            shadow.insert(l, [u, v]);
        }
        let mut new = super::Arena::default();
        let zf = new.append(
            Expression {
                expr: Expr::Float(0.0),
                ty: Ty::Float,
            },
            Span::default(),
        );
        let zv = new.append(
            Expression {
                expr: Expr::Splat(zf),
                ty: Ty::Vec3,
            },
            Span::default(),
        );
        Rewriter {
            old,
            new,
            dirs,
            need,
            map: vec![None; old.len()],
            tan: vec![[None; 2]; old.len()],
            shadow,
            inputs,
            funcs,
            twins,
            emit_start: 0,
            zero: [zf, zv],
        }
    }

    // ---- statements -----------------------------------------------------

    fn flush(&mut self, out: &mut Block) {
        let len = self.new.len() as u32;
        if len > self.emit_start {
            out.push(Stmt::Emit(self.emit_start, len));
            self.emit_start = len;
        }
    }

    fn block(&mut self, b: &Block) -> Block {
        let mut out = Vec::new();
        for s in b {
            match s {
                Stmt::Emit(start, end) => {
                    for i in *start..*end {
                        self.expr(Handle::new(i as usize));
                    }
                }
                Stmt::Store { local, value } => {
                    let tans = self.local_tangents(*local, *value);
                    let value = self.m(*value);
                    self.flush(&mut out);
                    out.push(Stmt::Store {
                        local: *local,
                        value,
                    });
                    for (l, t) in tans {
                        out.push(Stmt::Store { local: l, value: t });
                    }
                }
                Stmt::StoreElem {
                    local,
                    index,
                    value,
                } => {
                    let tans = self.local_tangents(*local, *value);
                    let (index, value) = (self.m(*index), self.m(*value));
                    self.flush(&mut out);
                    out.push(Stmt::StoreElem {
                        local: *local,
                        index,
                        value,
                    });
                    for (l, t) in tans {
                        out.push(Stmt::StoreElem {
                            local: l,
                            index,
                            value: t,
                        });
                    }
                }
                Stmt::If {
                    cond,
                    accept,
                    reject,
                } => {
                    let cond = self.m(*cond);
                    self.flush(&mut out);
                    let accept = self.block(accept);
                    let reject = self.block(reject);
                    out.push(Stmt::If {
                        cond,
                        accept,
                        reject,
                    });
                }
                Stmt::Loop { body, continuing } => {
                    self.flush(&mut out);
                    let body = self.block(body);
                    let continuing = self.block(continuing);
                    out.push(Stmt::Loop { body, continuing });
                }
                Stmt::Break | Stmt::Continue => {
                    self.flush(&mut out);
                    out.push(s.clone());
                }
                Stmt::Printf { format, args } => {
                    let args = args.iter().map(|a| self.m(*a)).collect();
                    self.flush(&mut out);
                    out.push(Stmt::Printf {
                        format: format.clone(),
                        args,
                    });
                }
            }
        }
        self.flush(&mut out);
        out
    }

    /// (shadow local, tangent value) pairs to store with a store of `value`.
    fn local_tangents(&mut self, local: Handle<Local>, value: H) -> Vec<(Handle<Local>, H)> {
        let Some(sh) = self.shadow.get(&local).copied() else {
            return Vec::new();
        };
        let ty = self.old[value].ty;
        (0..2)
            .map(|d| {
                (
                    sh[d],
                    self.tan[value.index()][d].unwrap_or_else(|| self.zero(ty)),
                )
            })
            .collect()
    }

    // ---- expressions ----------------------------------------------------

    fn m(&self, h: H) -> H {
        self.map[h.index()].expect("operands precede their uses")
    }

    fn t(&self, h: H, d: usize) -> Option<H> {
        self.tan[h.index()][d]
    }

    fn expr(&mut self, h: H) {
        let old = self.old;
        let e = &old[h];
        let span = self.old.span(h);
        if let Expr::Deriv { value, wrt_v } = e.expr {
            let d = if self.dirs == 1 { 0 } else { wrt_v as usize };
            let t = self.t(value, d).unwrap_or_else(|| self.zero(e.ty));
            self.map[h.index()] = Some(t);
            return;
        }
        let expr = e.expr.map_operands(|x| self.m(x));
        let ty = e.ty;
        let nh = self.new.append(Expression { expr, ty }, span);
        self.map[h.index()] = Some(nh);
        if self.need[h.index()] && is_real(ty) {
            for d in 0..self.dirs {
                self.tan[h.index()][d] = self.tangent(h, nh, d, span);
            }
        }
    }

    fn zero(&self, ty: Ty) -> H {
        match ty {
            Ty::Vec3 => self.zero[1],
            _ => self.zero[0],
        }
    }

    fn add(&mut self, expr: Expr, ty: Ty, span: Span) -> H {
        self.new.append(Expression { expr, ty }, span)
    }

    fn ty(&self, h: H) -> Ty {
        self.new[h].ty
    }

    fn f(&mut self, v: f64, span: Span) -> H {
        self.add(Expr::Float(v), Ty::Float, span)
    }

    /// `a op b` with RSL's float-to-vector promotion (the IR takes
    /// `Vec3 * Float` and `Vec3 / Float`; other mixes are splatted).
    fn bin(&mut self, op: BinaryOp, a: H, b: H, span: Span) -> H {
        let (ta, tb) = (self.ty(a), self.ty(b));
        if ta == tb {
            return self.add(Expr::Binary(op, a, b), ta, span);
        }
        match (op, ta, tb) {
            (BinaryOp::Mul | BinaryOp::Div, Ty::Vec3, Ty::Float) => {
                self.add(Expr::Binary(op, a, b), Ty::Vec3, span)
            }
            (BinaryOp::Mul, Ty::Float, Ty::Vec3) => {
                self.add(Expr::Binary(op, b, a), Ty::Vec3, span)
            }
            _ => {
                let a = self.widen(a, span);
                let b = self.widen(b, span);
                self.add(Expr::Binary(op, a, b), Ty::Vec3, span)
            }
        }
    }

    fn widen(&mut self, a: H, span: Span) -> H {
        if self.ty(a) == Ty::Float {
            self.add(Expr::Splat(a), Ty::Vec3, span)
        } else {
            a
        }
    }

    fn math(&mut self, f: MathFn, args: Vec<H>, ty: Ty, span: Span) -> H {
        self.add(Expr::Math(f, args), ty, span)
    }

    fn mul(&mut self, a: H, b: H, span: Span) -> H {
        self.bin(BinaryOp::Mul, a, b, span)
    }

    fn div(&mut self, a: H, b: H, span: Span) -> H {
        self.bin(BinaryOp::Div, a, b, span)
    }

    fn sub(&mut self, a: H, b: H, span: Span) -> H {
        self.bin(BinaryOp::Sub, a, b, span)
    }

    fn tmul(&mut self, t: Option<H>, k: H, span: Span) -> Option<H> {
        t.map(|t| self.mul(t, k, span))
    }

    fn tadd(&mut self, a: Option<H>, b: Option<H>, span: Span) -> Option<H> {
        match (a, b) {
            (Some(a), Some(b)) => Some(self.bin(BinaryOp::Add, a, b, span)),
            (a, None) => a,
            (None, b) => b,
        }
    }

    fn tneg(&mut self, a: Option<H>, span: Span) -> Option<H> {
        a.map(|a| {
            let ty = self.ty(a);
            self.add(Expr::Unary(UnaryOp::Neg, a), ty, span)
        })
    }

    fn tsub(&mut self, a: Option<H>, b: Option<H>, span: Span) -> Option<H> {
        match (a, b) {
            (Some(a), Some(b)) => Some(self.sub(a, b, span)),
            (a, None) => a,
            (None, b) => self.tneg(b, span),
        }
    }

    /// The tangent of `h` (old handle; `nh` its new primal) in direction `d`.
    fn tangent(&mut self, h: H, nh: H, d: usize, span: Span) -> Option<H> {
        let e = self.old[h].clone();
        let ty = e.ty;
        let t = |s: &Self, x: H| s.t(x, d);
        let or_zero = |s: &Self, x: H| s.t(x, d).unwrap_or_else(|| s.zero(s.old[x].ty));
        match &e.expr {
            Expr::Compose(parts) => {
                if parts.iter().all(|p| t(self, *p).is_none()) {
                    return None;
                }
                let v = parts.iter().map(|p| or_zero(self, *p)).collect();
                Some(self.add(Expr::Compose(v), ty, span))
            }
            Expr::Splat(a) => t(self, *a).map(|x| self.add(Expr::Splat(x), ty, span)),
            Expr::Extract(a, i) => t(self, *a).map(|x| self.add(Expr::Extract(x, *i), ty, span)),
            Expr::Input(i) => self.input_tangent(*i, d, span),
            Expr::Load(l) => {
                let sh = self.shadow.get(l)?[d];
                Some(self.add(Expr::Load(sh), ty, span))
            }
            Expr::LoadElem(l, idx) => {
                let sh = self.shadow.get(l)?[d];
                let idx = self.m(*idx);
                Some(self.add(Expr::LoadElem(sh, idx), ty, span))
            }
            Expr::Unary(UnaryOp::Neg, a) => {
                let ta = t(self, *a);
                self.tneg(ta, span)
            }
            Expr::Binary(op, a, b) => {
                let (ta, tb) = (t(self, *a), t(self, *b));
                let (ma, mb) = (self.m(*a), self.m(*b));
                match op {
                    BinaryOp::Add => self.tadd(ta, tb, span),
                    BinaryOp::Sub => self.tsub(ta, tb, span),
                    BinaryOp::Mul => {
                        let x = ta.map(|ta| self.mul(ta, mb, span));
                        let y = tb.map(|tb| self.mul(ma, tb, span));
                        self.tadd(x, y, span)
                    }
                    BinaryOp::Div => {
                        // (ta - (a / b) tb) / b
                        let y = self.tmul(tb, nh, span);
                        let num = self.tsub(ta, y, span)?;
                        Some(self.div(num, mb, span))
                    }
                    BinaryOp::Mod => {
                        // a - b floor(a / b)
                        if tb.is_none() {
                            return ta;
                        }
                        let q = self.div(ma, mb, span);
                        let qty = self.ty(q);
                        let q = self.math(MathFn::Floor, vec![q], qty, span);
                        let y = self.tmul(tb, q, span);
                        self.tsub(ta, y, span)
                    }
                    _ => None,
                }
            }
            Expr::Select {
                cond,
                accept,
                reject,
            } => {
                if t(self, *accept).is_none() && t(self, *reject).is_none() {
                    return None;
                }
                let (a, r) = (or_zero(self, *accept), or_zero(self, *reject));
                let cond = self.m(*cond);
                Some(self.add(
                    Expr::Select {
                        cond,
                        accept: a,
                        reject: r,
                    },
                    ty,
                    span,
                ))
            }
            Expr::Math(f, args) => self.math_tangent(*f, args, nh, ty, d, span),
            Expr::NoiseSample { texture, x, y } => {
                let (tx, ty_) = (t(self, *x), t(self, *y));
                if tx.is_none() && ty_.is_none() {
                    return None;
                }
                Some(self.bilinear_tangent(*texture, self.m(*x), self.m(*y), tx, ty_, span))
            }
            Expr::Convert(a) if self.old[*a].ty == ty => t(self, *a),
            Expr::Call(fi, args) => {
                if args.iter().all(|a| t(self, *a).is_none()) {
                    return None;
                }
                let twin = self.twin(*fi)?;
                let mut v: Vec<H> = args.iter().map(|a| self.m(*a)).collect();
                for a in args {
                    let at = self.old[*a].ty;
                    let z = match at {
                        Ty::Int => self.add(Expr::Int(0), Ty::Int, span),
                        Ty::Bool => self.add(Expr::Bool(false), Ty::Bool, span),
                        _ => or_zero(self, *a),
                    };
                    v.push(self.t(*a, d).unwrap_or(z));
                }
                Some(self.add(Expr::Call(twin, v), ty, span))
            }
            _ => None,
        }
    }

    fn math_tangent(
        &mut self,
        f: MathFn,
        args: &[H],
        r: H,
        ty: Ty,
        d: usize,
        span: Span,
    ) -> Option<H> {
        use MathFn::*;
        let ts: Vec<Option<H>> = args.iter().map(|a| self.t(*a, d)).collect();
        if ts.iter().all(Option::is_none) {
            return None;
        }
        let a: Vec<H> = args.iter().map(|x| self.m(*x)).collect();
        let zero_of = |s: &Self, i: usize| ts[i].unwrap_or_else(|| s.zero(s.ty(a[i])));
        let ta = ts[0];
        Some(match f {
            Sin => {
                let c = self.math(Cos, vec![a[0]], ty, span);
                self.tmul(ta, c, span)?
            }
            Cos => {
                let s = self.math(Sin, vec![a[0]], ty, span);
                let t = self.tmul(ta, s, span);
                self.tneg(t, span)?
            }
            Tan => {
                // (1 + tan^2) ta
                let one = self.f(1.0, span);
                let r2 = self.mul(r, r, span);
                let k = self.bin(BinaryOp::Add, r2, one, span);
                self.tmul(ta, k, span)?
            }
            Asin | Acos => {
                let one = self.f(1.0, span);
                let x2 = self.mul(a[0], a[0], span);
                let q = self.bin(BinaryOp::Sub, one, x2, span);
                let s = self.math(Sqrt, vec![q], ty, span);
                let t = self.div(ta?, s, span);
                if f == Acos {
                    self.tneg(Some(t), span)?
                } else {
                    t
                }
            }
            Atan if args.len() == 1 => {
                let one = self.f(1.0, span);
                let x2 = self.mul(a[0], a[0], span);
                let q = self.bin(BinaryOp::Add, one, x2, span);
                self.div(ta?, q, span)
            }
            Atan2 => {
                // atan2(y, x): (x ty - y tx) / (x^2 + y^2)
                let (y, x) = (a[0], a[1]);
                let p = self.tmul(ts[0], x, span);
                let q = self.tmul(ts[1], y, span);
                let num = self.tsub(p, q, span)?;
                let x2 = self.mul(x, x, span);
                let y2 = self.mul(y, y, span);
                let den = self.bin(BinaryOp::Add, x2, y2, span);
                self.div(num, den, span)
            }
            Pow => {
                // b a^(b-1) ta + ln(a) a^b tb
                let x = match ta {
                    Some(ta) => {
                        let one = self.f(1.0, span);
                        let bty = self.ty(a[1]);
                        let bm1 = self.bin(BinaryOp::Sub, a[1], one, span);
                        debug_assert_eq!(self.ty(bm1), bty);
                        let p = self.math(Pow, vec![a[0], bm1], ty, span);
                        let k = self.mul(p, a[1], span);
                        Some(self.mul(ta, k, span))
                    }
                    None => None,
                };
                let y = match ts[1] {
                    Some(tb) => {
                        let l = self.math(Log, vec![a[0]], ty, span);
                        let k = self.mul(l, r, span);
                        Some(self.mul(k, tb, span))
                    }
                    None => None,
                };
                self.tadd(x, y, span)?
            }
            Exp => self.tmul(ta, r, span)?,
            Log if args.len() == 1 => self.div(ta?, a[0], span),
            Log => {
                // log_b(x) = ln x / ln b: (tx / x - r tb / b) / ln b
                let p = ta.map(|t| self.div(t, a[0], span));
                let q = ts[1].map(|t| {
                    let rt = self.mul(r, t, span);
                    self.div(rt, a[1], span)
                });
                let num = self.tsub(p, q, span)?;
                let bty = self.ty(a[1]);
                let lb = self.math(Log, vec![a[1]], bty, span);
                self.div(num, lb, span)
            }
            Sqrt => {
                let two = self.f(2.0, span);
                let den = self.mul(r, two, span);
                self.div(ta?, den, span)
            }
            InverseSqrt => {
                let k = self.f(-0.5, span);
                let r2 = self.mul(r, r, span);
                let r3 = self.mul(r2, r, span);
                let k = self.mul(r3, k, span);
                self.tmul(ta, k, span)?
            }
            Abs => {
                let s = self.math(Sign, vec![a[0]], ty, span);
                self.tmul(ta, s, span)?
            }
            Min | Max => {
                // step(b, a) is 1 where a >= b.
                let s = self.math(Step, vec![a[1], a[0]], ty, span);
                let (ta, tb) = (zero_of(self, 0), zero_of(self, 1));
                let (lo, hi) = if f == Min { (ta, tb) } else { (tb, ta) };
                self.math(Mix, vec![lo, hi, s], ty, span)
            }
            Clamp => {
                // min(max(x, lo), hi)
                let (tx, tlo, thi) = (zero_of(self, 0), zero_of(self, 1), zero_of(self, 2));
                let s1 = self.math(Step, vec![a[1], a[0]], ty, span);
                let t1 = self.math(Mix, vec![tlo, tx, s1], ty, span);
                let m1 = self.math(Max, vec![a[0], a[1]], ty, span);
                let s2 = self.math(Step, vec![a[2], m1], ty, span);
                self.math(Mix, vec![t1, thi, s2], ty, span)
            }
            Mix => {
                // mix(ta, tb, w) + (b - a) tw
                let x = if ts[0].is_some() || ts[1].is_some() {
                    let (ta, tb) = (zero_of(self, 0), zero_of(self, 1));
                    Some(self.math(Mix, vec![ta, tb, a[2]], ty, span))
                } else {
                    None
                };
                let y = match ts[2] {
                    Some(tw) => {
                        let ba = self.sub(a[1], a[0], span);
                        Some(self.mul(ba, tw, span))
                    }
                    None => None,
                };
                self.tadd(x, y, span)?
            }
            Smoothstep => {
                // s = clamp((x - e0) / (e1 - e0), 0, 1); r = s^2 (3 - 2s);
                // tr = 6 s (1 - s) ((tx - te0) - q (te1 - te0)) / (e1 - e0)
                let (e0, e1, x) = (a[0], a[1], a[2]);
                let w = self.sub(e1, e0, span);
                let xe = self.sub(x, e0, span);
                let q = self.div(xe, w, span);
                let qty = self.ty(q);
                let (z, one) = (self.f(0.0, span), self.f(1.0, span));
                let s = self.math(Clamp, vec![q, z, one], qty, span);
                let te = self.tsub(ts[1], ts[0], span);
                let qte = self.tmul(te, q, span);
                let dx = self.tsub(ts[2], ts[0], span);
                let num = self.tsub(dx, qte, span)?;
                let dq = self.div(num, w, span);
                let oms = self.bin(BinaryOp::Sub, one, s, span);
                let six = self.f(6.0, span);
                let k = self.mul(s, oms, span);
                let k = self.mul(k, six, span);
                self.mul(dq, k, span)
            }
            Dot | Cross => {
                let x = ts[0].map(|t| self.math(f, vec![t, a[1]], ty, span));
                let y = ts[1].map(|t| self.math(f, vec![a[0], t], ty, span));
                self.tadd(x, y, span)?
            }
            Length => {
                let dt = self.math(Dot, vec![a[0], ta?], Ty::Float, span);
                self.div(dt, r, span)
            }
            Normalize => {
                // (ta - n (n . ta)) / |a|
                let ta = ta?;
                let len = self.math(Length, vec![a[0]], Ty::Float, span);
                let nd = self.math(Dot, vec![r, ta], Ty::Float, span);
                let nn = self.mul(r, nd, span);
                let num = self.sub(ta, nn, span);
                self.div(num, len, span)
            }
            TransformPoint => {
                // r = h.xyz / h.w with h = [p 1] M: (M tp - r th.w) / h.w
                let (m, tp) = (a[0], ts[1]?);
                let col: Vec<H> = [3, 7, 11]
                    .iter()
                    .map(|i| self.add(Expr::Extract(m, *i), Ty::Float, span))
                    .collect();
                let col = self.add(Expr::Compose(col), Ty::Vec3, span);
                let m33 = self.add(Expr::Extract(m, 15), Ty::Float, span);
                let pw = self.math(Dot, vec![a[1], col], Ty::Float, span);
                let hw = self.bin(BinaryOp::Add, pw, m33, span);
                let (z, one) = (self.f(0.0, span), self.f(1.0, span));
                let is0 = self.add(Expr::Binary(BinaryOp::Eq, hw, z), Ty::Bool, span);
                let w = self.add(
                    Expr::Select {
                        cond: is0,
                        accept: one,
                        reject: hw,
                    },
                    Ty::Float,
                    span,
                );
                let thw = self.math(Dot, vec![tp, col], Ty::Float, span);
                let tv = self.math(TransformVector, vec![m, tp], Ty::Vec3, span);
                let rt = self.mul(r, thw, span);
                let num = self.sub(tv, rt, span);
                self.div(num, w, span)
            }
            TransformVector | TransformNormal => {
                let tv = ts[1]?;
                self.math(f, vec![a[0], tv], Ty::Vec3, span)
            }
            _ => return None,
        })
    }

    /// The tangent of the texture unit's bilinear filter at texel
    /// coordinates (x, y) (corners at the integer texels, as
    /// [`Expr::NoiseSample`] filters): the filter's slopes from the four
    /// texels, times the coordinates' tangents.
    fn bilinear_tangent(
        &mut self,
        texture: u32,
        x: H,
        y: H,
        tx: Option<H>,
        ty: Option<H>,
        span: Span,
    ) -> H {
        let cell = |s: &mut Self, c: H| {
            let f = s.math(MathFn::Floor, vec![c], Ty::Float, span);
            let frac = s.sub(c, f, span);
            let i = s.add(Expr::Convert(f), Ty::Int, span);
            let one = s.add(Expr::Int(1), Ty::Int, span);
            let i1 = s.add(Expr::Binary(BinaryOp::Add, i, one), Ty::Int, span);
            (frac, i, i1)
        };
        let (fx, i0, i1) = cell(self, x);
        let (fy, j0, j1) = cell(self, y);
        let texel =
            |s: &mut Self, x: H, y: H| s.add(Expr::NoiseTexel { texture, x, y }, Ty::Vec3, span);
        let (a, b) = (texel(self, i0, j0), texel(self, i1, j0));
        let (c, d) = (texel(self, i0, j1), texel(self, i1, j1));
        let ba = self.sub(b, a, span);
        let dc = self.sub(d, c, span);
        let ddx = self.math(MathFn::Mix, vec![ba, dc, fy], Ty::Vec3, span);
        let ca = self.sub(c, a, span);
        let db = self.sub(d, b, span);
        let ddy = self.math(MathFn::Mix, vec![ca, db, fx], Ty::Vec3, span);
        let p = self.tmul(tx, ddx, span);
        let q = self.tmul(ty, ddy, span);
        self.tadd(p, q, span).expect("a coordinate varies")
    }

    fn input_tangent(&mut self, i: u32, d: usize, span: Span) -> Option<H> {
        let (j, ty) = match &mut self.inputs {
            Inputs::Kernel(inputs) => {
                let inp = &inputs[i as usize];
                if !is_real(inp.ty) || !VARYING_INPUTS.contains(&inp.name.as_str()) {
                    return None;
                }
                let (name, ty) = (tangent_input(d, &inp.name), inp.ty);
                let j = match inputs.iter().position(|x| x.name == name) {
                    Some(j) => j,
                    None => {
                        inputs.push(Input { name, ty });
                        inputs.len() - 1
                    }
                };
                (j as u32, ty)
            }
            Inputs::Params(n, tys) => {
                let ty = tys[i as usize];
                if !is_real(ty) {
                    return None;
                }
                (*n + i, ty)
            }
        };
        Some(self.add(Expr::Input(j), ty, span))
    }

    /// The tangent twin of function `fi` (made on first use), or `None`
    /// when its value does not depend on its arguments' real parts.
    fn twin(&mut self, fi: u32) -> Option<u32> {
        if let Some(t) = self.twins.get(&fi) {
            return *t;
        }
        let f = self.funcs[fi as usize].clone();
        let n = f.body.inputs.len() as u32;
        let tys: Vec<Ty> = f.body.inputs.iter().map(|i| i.ty).collect();
        let mut locals = f.body.locals.clone();
        let (exprs, body, result) = {
            let mut rw = Rewriter::new(
                &f.body.exprs,
                &f.body.body,
                &[f.result],
                1,
                Inputs::Params(n, tys),
                &mut locals,
                &mut *self.funcs,
                &mut *self.twins,
            );
            let body = rw.block(&f.body.body);
            let result = rw.t(f.result, 0);
            (rw.new, body, result)
        };
        let Some(result) = result else {
            self.twins.insert(fi, None);
            return None;
        };
        let mut inputs = f.body.inputs.clone();
        inputs.extend(f.body.inputs.iter().map(|i| Input {
            name: format!("d_{}", i.name),
            ty: i.ty,
        }));
        let twin = Function {
            name: format!("{}_d", f.name),
            body: super::Kernel {
                name: format!("{}_d", f.body.name),
                exprs,
                locals,
                inputs,
                body,
                ..f.body.clone()
            },
            result,
        };
        self.funcs.push(twin);
        let idx = self.funcs.len() as u32 - 1;
        self.twins.insert(fi, Some(idx));
        Some(idx)
    }
}

/// Which expressions and locals carry tangents: everything the `seeds`
/// reach backwards through differentiable operands and through stores.
fn needs(
    exprs: &super::Arena<Expression>,
    body: &Block,
    seeds: &[H],
) -> (Vec<bool>, std::collections::HashSet<Handle<Local>>) {
    fn stores(b: &Block, out: &mut Vec<(Handle<Local>, H)>) {
        for s in b {
            match s {
                Stmt::Store { local, value } | Stmt::StoreElem { local, value, .. } => {
                    out.push((*local, *value))
                }
                Stmt::If { accept, reject, .. } => {
                    stores(accept, out);
                    stores(reject, out);
                }
                Stmt::Loop { body, continuing } => {
                    stores(body, out);
                    stores(continuing, out);
                }
                _ => {}
            }
        }
    }
    let mut all_stores = Vec::new();
    stores(body, &mut all_stores);
    let mut need = vec![false; exprs.len()];
    let mut locals = std::collections::HashSet::new();
    for s in seeds {
        need[s.index()] = true;
    }
    loop {
        for i in (0..exprs.len()).rev() {
            if !need[i] {
                continue;
            }
            let e = &exprs[Handle::new(i)];
            if !is_real(e.ty) {
                continue;
            }
            match &e.expr {
                Expr::Load(l) | Expr::LoadElem(l, _) => {
                    locals.insert(*l);
                }
                Expr::Math(
                    MathFn::Sign | MathFn::Floor | MathFn::Ceil | MathFn::Round | MathFn::Step,
                    _,
                ) => {}
                Expr::Binary(
                    BinaryOp::Add | BinaryOp::Sub | BinaryOp::Mul | BinaryOp::Div | BinaryOp::Mod,
                    a,
                    b,
                ) => {
                    need[a.index()] = true;
                    need[b.index()] = true;
                }
                Expr::Select { accept, reject, .. } => {
                    need[accept.index()] = true;
                    need[reject.index()] = true;
                }
                Expr::NoiseSample { x, y, .. } => {
                    need[x.index()] = true;
                    need[y.index()] = true;
                }
                Expr::Compose(_)
                | Expr::Splat(_)
                | Expr::Extract(..)
                | Expr::Unary(UnaryOp::Neg, _)
                | Expr::Math(..)
                | Expr::Convert(_)
                | Expr::Call(..) => {
                    for o in e.expr.operands() {
                        need[o.index()] = true;
                    }
                }
                _ => {}
            }
        }
        let mut changed = false;
        for (l, v) in &all_stores {
            if locals.contains(l) && !need[v.index()] {
                need[v.index()] = true;
                changed = true;
            }
        }
        if !changed {
            return (need, locals);
        }
    }
}
