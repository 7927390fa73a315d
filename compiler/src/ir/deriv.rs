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
//! - Globals that vary over the surface ([`VARYING_INPUTS`]) get tangent
//!   inputs ([`InputKind::Tangent`], printed `Du:NAME` and `Dv:NAME`) that
//!   the runtime fills from the geometry; other inputs (parameters, `du`,
//!   coordinate systems) are constant over the surface.
//! - Tangent zero: integer and boolean values, `floor ceil trunc`, table
//!   and texel lookups (so `random()`, `texture()` and `environment()`,
//!   whose filters are not modelled), matrices (taken as constant over
//!   the surface), and derivatives themselves (no second derivatives).
//!   Piecewise functions (`min max abs`, `select`) take the derivative of
//!   the branch they pick. The library's functions (`smoothstep`,
//!   `normalize`, the transforms, ...) are primitives by the time this
//!   pass runs, so they are differentiated like any other code.
//!
//! Both backends run the rewritten kernel, so derivatives are identical on
//! the interpreter and the GPU.

use super::{
    BinaryOp, Block, Builder, Expr, Expression, Function, Handle, InputKind, Local, MathFn, Stmt,
    Ty, UnaryOp,
};
use crate::diag::Span;
use std::collections::HashMap;

type H = Handle<Expression>;

/// Shading-point inputs that vary over the surface and so get tangent inputs.
pub const VARYING_INPUTS: &[&str] = &["P", "Ps", "I", "N", "Ng", "s", "t", "u", "v"];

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
    let (b, old, body) = Builder::rebuild(std::mem::take(k));
    let mut rw = Rewriter::new(&old, &body, &seeds, 2, Inputs::Kernel, b);
    rw.block(&body);
    *k = rw.b.finish_block();
}

/// Where the tangents of `Input` expressions come from.
enum Inputs {
    /// The kernel's tangent inputs `Du:NAME` / `Dv:NAME`, added on demand.
    Kernel,
    /// A tangent twin: parameter `n + i` is the tangent of parameter `i`.
    Params(u32),
}

struct Rewriter<'a> {
    old: &'a super::Arena<Expression>,
    b: Builder,
    /// Directions differentiated: 2 (u, v) in a kernel, 1 in a twin.
    dirs: usize,
    need: Vec<bool>,
    map: Vec<Option<H>>,
    tan: Vec<[Option<H>; 2]>,
    shadow: HashMap<Handle<Local>, [Handle<Local>; 2]>,
    inputs: Inputs,
    /// Function index -> its twin's index (`None`: the function is flat).
    twins: HashMap<u32, Option<u32>>,
}

fn is_real(ty: Ty) -> bool {
    matches!(ty, Ty::Float | Ty::Vec3)
}

impl<'a> Rewriter<'a> {
    fn new(
        old: &'a super::Arena<Expression>,
        body: &Block,
        seeds: &[H],
        dirs: usize,
        inputs: Inputs,
        mut b: Builder,
    ) -> Rewriter<'a> {
        let (need, needed_locals) = needs(old, body, seeds);
        let mut shadow = HashMap::new();
        let mut sorted: Vec<_> = needed_locals.into_iter().collect();
        sorted.sort_by_key(|l| l.index());
        for l in sorted {
            let loc = b.kernel().locals[l].clone();
            let u = b.local(&format!("{}'u", loc.name), loc.ty, loc.len, Span::default());
            let v = b.local(&format!("{}'v", loc.name), loc.ty, loc.len, Span::default());
            shadow.insert(l, [u, v]);
        }
        Rewriter {
            old,
            b,
            dirs,
            need,
            map: vec![None; old.len()],
            tan: vec![[None; 2]; old.len()],
            shadow,
            inputs,
            twins: HashMap::new(),
        }
    }

    // ---- statements -----------------------------------------------------

    /// Re-emits block `b` (with tangents) into the builder's current block.
    fn block(&mut self, b: &Block) {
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
                    self.b.stmt(Stmt::Store {
                        local: *local,
                        value,
                    });
                    for (l, t) in tans {
                        self.b.stmt(Stmt::Store { local: l, value: t });
                    }
                }
                Stmt::StoreElem {
                    local,
                    index,
                    value,
                } => {
                    let tans = self.local_tangents(*local, *value);
                    let (index, value) = (self.m(*index), self.m(*value));
                    self.b.stmt(Stmt::StoreElem {
                        local: *local,
                        index,
                        value,
                    });
                    for (l, t) in tans {
                        self.b.stmt(Stmt::StoreElem {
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
                    let accept = self.sub_block(accept);
                    let reject = self.sub_block(reject);
                    self.b.stmt(Stmt::If {
                        cond,
                        accept,
                        reject,
                    });
                }
                Stmt::Loop {
                    body,
                    continuing,
                    span,
                } => {
                    let body = self.sub_block(body);
                    let continuing = self.sub_block(continuing);
                    self.b.stmt(Stmt::Loop {
                        body,
                        continuing,
                        span: *span,
                    });
                }
                Stmt::Break | Stmt::Continue | Stmt::Printf { .. } | Stmt::Fail { .. } => {
                    if let Some(s) = s.map_leaf(|h| self.m(h)) {
                        self.b.stmt(s);
                    }
                }
            }
        }
    }

    fn sub_block(&mut self, b: &Block) -> Block {
        self.b.begin_block();
        self.block(b);
        self.b.end_block()
    }

    /// (shadow local, tangent value) pairs to store with a store of `value`.
    fn local_tangents(&mut self, local: Handle<Local>, value: H) -> Vec<(Handle<Local>, H)> {
        let Some(sh) = self.shadow.get(&local).copied() else {
            return Vec::new();
        };
        let ty = self.old[value].ty;
        (0..2)
            .map(|d| {
                let t = match self.tan[value.index()][d] {
                    Some(t) => t,
                    None => self.zero(ty, Span::default()),
                };
                (sh[d], t)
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
            let t = match self.t(value, d) {
                Some(t) => t,
                None => self.zero(e.ty, span),
            };
            self.map[h.index()] = Some(t);
            return;
        }
        let expr = e.expr.map_operands(|x| self.m(x));
        let nh = self.b.push(expr, span);
        self.map[h.index()] = Some(nh);
        if self.need[h.index()] && is_real(e.ty) {
            for d in 0..self.dirs {
                self.tan[h.index()][d] = self.tangent(h, nh, d, span);
            }
        }
    }

    fn zero(&mut self, ty: Ty, span: Span) -> H {
        let z = self.b.float(0.0, span);
        match ty {
            Ty::Vec3 => self.b.push(Expr::Splat(z, Ty::Vec3), span),
            _ => z,
        }
    }

    fn or_zero(&mut self, x: H, d: usize, span: Span) -> H {
        match self.t(x, d) {
            Some(t) => t,
            None => {
                let ty = self.old[x].ty;
                self.zero(ty, span)
            }
        }
    }

    fn ty(&self, h: H) -> Ty {
        self.b.ty(h)
    }

    fn f(&mut self, v: f64, span: Span) -> H {
        self.b.float(v, span)
    }

    fn bin(&mut self, op: BinaryOp, a: H, b: H, span: Span) -> H {
        self.b.binary(op, a, b, span)
    }

    fn math(&mut self, f: MathFn, args: &[H], span: Span) -> H {
        self.b.math(f, args, span)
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
        a.map(|a| self.b.push(Expr::Unary(UnaryOp::Neg, a), span))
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
        match &e.expr {
            Expr::Compose(parts) => {
                if parts.iter().all(|p| self.t(*p, d).is_none()) {
                    return None;
                }
                let v = parts.iter().map(|p| self.or_zero(*p, d, span)).collect();
                Some(self.b.push(Expr::Compose(v), span))
            }
            Expr::Splat(a, to) => self
                .t(*a, d)
                .map(|x| self.b.push(Expr::Splat(x, *to), span)),
            Expr::Extract(a, i) => self
                .t(*a, d)
                .map(|x| self.b.push(Expr::Extract(x, *i), span)),
            Expr::Input(i) => self.input_tangent(*i, d, span),
            Expr::Load(l) => {
                let sh = self.shadow.get(l)?[d];
                Some(self.b.push(Expr::Load(sh), span))
            }
            Expr::LoadElem(l, idx) => {
                let sh = self.shadow.get(l)?[d];
                let idx = self.m(*idx);
                Some(self.b.push(Expr::LoadElem(sh, idx), span))
            }
            Expr::Unary(UnaryOp::Neg, a) => {
                let ta = self.t(*a, d);
                self.tneg(ta, span)
            }
            Expr::Binary(op, a, b) => {
                let (ta, tb) = (self.t(*a, d), self.t(*b, d));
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
                        let q = self.math(MathFn::Floor, &[q], span);
                        let y = self.tmul(tb, q, span);
                        self.tsub(ta, y, span)
                    }
                    // The sign flips where s < 0, and so does the slope.
                    BinaryOp::FlipSign => ta.map(|ta| self.b.push(Expr::Binary(*op, ta, mb), span)),
                    // Comparisons, logic and bit operations yield no reals.
                    BinaryOp::Eq
                    | BinaryOp::Ne
                    | BinaryOp::Lt
                    | BinaryOp::Le
                    | BinaryOp::Gt
                    | BinaryOp::Ge
                    | BinaryOp::And
                    | BinaryOp::Or
                    | BinaryOp::BitAnd
                    | BinaryOp::BitXor
                    | BinaryOp::Shr
                    | BinaryOp::Shl => None,
                }
            }
            Expr::Select {
                cond,
                accept,
                reject,
            } => {
                if self.t(*accept, d).is_none() && self.t(*reject, d).is_none() {
                    return None;
                }
                let (a, r) = (
                    self.or_zero(*accept, d, span),
                    self.or_zero(*reject, d, span),
                );
                let cond = self.m(*cond);
                Some(self.b.select(cond, a, r, span))
            }
            Expr::Math(f, args) => self.math_tangent(*f, args, nh, d, span),
            Expr::NoiseSample { texture, x, y } => {
                let (tx, ty_) = (self.t(*x, d), self.t(*y, d));
                if tx.is_none() && ty_.is_none() {
                    return None;
                }
                Some(self.bilinear_tangent(*texture, self.m(*x), self.m(*y), tx, ty_, span))
            }
            Expr::Call(fi, args) => {
                if args.iter().all(|a| self.t(*a, d).is_none()) {
                    return None;
                }
                let twin = self.twin(*fi)?;
                let mut v: Vec<H> = args.iter().map(|a| self.m(*a)).collect();
                for a in args {
                    let at = self.old[*a].ty;
                    let t = match (self.t(*a, d), at) {
                        (Some(t), _) => t,
                        (None, Ty::Int) => self.b.int(0, span),
                        (None, Ty::Bool) => self.b.push(Expr::Bool(false), span),
                        (None, _) => self.or_zero(*a, d, span),
                    };
                    v.push(t);
                }
                Some(self.b.push(Expr::Call(twin, v), span))
            }
            // No tangent: constants, logic, integer results, conversions
            // (from integers and booleans), lookups of constant data, and
            // `Deriv` (handled by `expr`).
            Expr::Float(_)
            | Expr::Int(_)
            | Expr::Bool(_)
            | Expr::Str(_)
            | Expr::Unary(UnaryOp::Not, _)
            | Expr::Convert(..)
            | Expr::Table(..)
            | Expr::NoiseTexel { .. }
            | Expr::PointId
            | Expr::ImageSize { .. }
            | Expr::ImageTexel { .. }
            | Expr::SceneWords { .. }
            | Expr::Format { .. }
            | Expr::Deriv { .. } => None,
        }
    }

    fn math_tangent(&mut self, f: MathFn, args: &[H], r: H, d: usize, span: Span) -> Option<H> {
        use MathFn::*;
        let ts: Vec<Option<H>> = args.iter().map(|a| self.t(*a, d)).collect();
        if ts.iter().all(Option::is_none) {
            return None;
        }
        let a: Vec<H> = args.iter().map(|x| self.m(*x)).collect();
        let ta = ts[0];
        Some(match f {
            Sin => {
                let c = self.math(Cos, &[a[0]], span);
                self.tmul(ta, c, span)?
            }
            Cos => {
                let s = self.math(Sin, &[a[0]], span);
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
                let s = self.math(Sqrt, &[q], span);
                let t = self.div(ta?, s, span);
                if f == Acos {
                    self.tneg(Some(t), span)?
                } else {
                    t
                }
            }
            Atan => {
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
                        let one = self.b.widen(one, self.ty(a[1]), span);
                        let bm1 = self.bin(BinaryOp::Sub, a[1], one, span);
                        let p = self.math(Pow, &[a[0], bm1], span);
                        let k = self.mul(p, a[1], span);
                        Some(self.mul(ta, k, span))
                    }
                    None => None,
                };
                let y = match ts[1] {
                    Some(tb) => {
                        let l = self.math(Log, &[a[0]], span);
                        let k = self.mul(l, r, span);
                        Some(self.mul(k, tb, span))
                    }
                    None => None,
                };
                self.tadd(x, y, span)?
            }
            Exp => self.tmul(ta, r, span)?,
            Log => self.div(ta?, a[0], span),
            Sqrt => {
                let two = self.f(2.0, span);
                let den = self.mul(r, two, span);
                self.div(ta?, den, span)
            }
            Abs => {
                let s = self.b.sign(a[0], span);
                self.tmul(ta, s, span)?
            }
            // Piecewise constant.
            Floor | Ceil | Trunc => return None,
            Min | Max => {
                // The tangent of the argument picked: min is b where
                // b < a, max is b where a < b.
                let (ta, tb) = (
                    self.or_zero(args[0], d, span),
                    self.or_zero(args[1], d, span),
                );
                if f == Min {
                    self.b.select_less(a[1], a[0], tb, ta, span)
                } else {
                    self.b.select_less(a[0], a[1], tb, ta, span)
                }
            }
            Dot | Cross => {
                let x = ts[0].map(|t| self.math(f, &[t, a[1]], span));
                let y = ts[1].map(|t| self.math(f, &[a[0], t], span));
                self.tadd(x, y, span)?
            }
            Length => {
                let dt = self.math(Dot, &[a[0], ta?], span);
                self.div(dt, r, span)
            }
            Fma => {
                // ta b + a tb + tc
                let x = self.tmul(ta, a[1], span);
                let y = ts[1].map(|tb| self.mul(a[0], tb, span));
                let xy = self.tadd(x, y, span);
                self.tadd(xy, ts[2], span)?
            }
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
            let f = s.math(MathFn::Floor, &[c], span);
            let frac = s.sub(c, f, span);
            let i = s.b.push(Expr::Convert(f, Ty::Int), span);
            let one = s.b.int(1, span);
            let i1 = s.bin(BinaryOp::Add, i, one, span);
            (frac, i, i1)
        };
        let (fx, i0, i1) = cell(self, x);
        let (fy, j0, j1) = cell(self, y);
        let texel = |s: &mut Self, x: H, y: H| s.b.push(Expr::NoiseTexel { texture, x, y }, span);
        let (a, b) = (texel(self, i0, j0), texel(self, i1, j0));
        let (c, d) = (texel(self, i0, j1), texel(self, i1, j1));
        let ba = self.sub(b, a, span);
        let dc = self.sub(d, c, span);
        let ddx = self.b.mix(ba, dc, fy, span);
        let ca = self.sub(c, a, span);
        let db = self.sub(d, b, span);
        let ddy = self.b.mix(ca, db, fx, span);
        let p = self.tmul(tx, ddx, span);
        let q = self.tmul(ty, ddy, span);
        self.tadd(p, q, span).expect("a coordinate varies")
    }

    fn input_tangent(&mut self, i: u32, d: usize, span: Span) -> Option<H> {
        let (j, ty) = match self.inputs {
            Inputs::Kernel => {
                let inp = self.b.kernel().inputs[i as usize].clone();
                let InputKind::Global(name) = &inp.kind else {
                    // Parameters and coordinate systems are constant over
                    // the surface.
                    return None;
                };
                if !is_real(inp.ty) || !VARYING_INPUTS.contains(&name.as_str()) {
                    return None;
                }
                let kind = InputKind::Tangent {
                    of: name.clone(),
                    wrt_v: d == 1,
                };
                (self.b.input(kind, inp.ty), inp.ty)
            }
            Inputs::Params(n) => {
                let ty = self.b.kernel().inputs[i as usize].ty;
                if !is_real(ty) {
                    return None;
                }
                (n + i, ty)
            }
        };
        let _ = ty;
        Some(self.b.push(Expr::Input(j), span))
    }

    /// The tangent twin of function `fi` (made on first use), or `None`
    /// when its value does not depend on its arguments' real parts.
    /// Helper bodies have no functions of their own (the validator sees
    /// to it), so twins are made only from the kernel's rewriter.
    fn twin(&mut self, fi: u32) -> Option<u32> {
        if let Some(t) = self.twins.get(&fi) {
            return *t;
        }
        let f = self.b.functions()[fi as usize].clone();
        let n = f.body.inputs.len() as u32;
        let (mut fb, old, body) = Builder::rebuild(f.body.clone());
        for i in &f.body.inputs {
            fb.param(&format!("d_{}", i.name()), i.ty);
        }
        let (fb, result) = {
            let mut rw = Rewriter::new(&old, &body, &[f.result], 1, Inputs::Params(n), fb);
            rw.block(&body);
            let result = rw.t(f.result, 0);
            (rw.b, result)
        };
        let Some(result) = result else {
            self.twins.insert(fi, None);
            return None;
        };
        let mut body = fb.finish_block();
        body.name = format!("{}_d", f.body.name);
        let idx = self.b.push_function(Function {
            name: format!("{}_d", f.name),
            body,
            result,
        });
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
    let mut all_stores = Vec::new();
    super::stores_in(body, &mut all_stores);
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
                Expr::Math(MathFn::Floor | MathFn::Ceil | MathFn::Trunc, _) => {}
                Expr::Binary(
                    BinaryOp::Add | BinaryOp::Sub | BinaryOp::Mul | BinaryOp::Div | BinaryOp::Mod,
                    a,
                    b,
                ) => {
                    need[a.index()] = true;
                    need[b.index()] = true;
                }
                Expr::Binary(BinaryOp::FlipSign, x, _) => {
                    need[x.index()] = true;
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
                | Expr::Splat(..)
                | Expr::Extract(..)
                | Expr::Unary(UnaryOp::Neg, _)
                | Expr::Math(..)
                | Expr::Call(..) => {
                    for o in e.expr.operands() {
                        need[o.index()] = true;
                    }
                }
                // No tangent flows through these (see `Rewriter::tangent`):
                // comparisons, logic and integer operations.
                Expr::Float(_)
                | Expr::Int(_)
                | Expr::Bool(_)
                | Expr::Str(_)
                | Expr::Input(_)
                | Expr::Unary(UnaryOp::Not, _)
                | Expr::Binary(..)
                | Expr::Convert(..)
                | Expr::Table(..)
                | Expr::NoiseTexel { .. }
                | Expr::PointId
                | Expr::ImageSize { .. }
                | Expr::ImageTexel { .. }
                | Expr::SceneWords { .. }
                | Expr::Format { .. }
                | Expr::Deriv { .. } => {}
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
