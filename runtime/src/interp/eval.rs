//! Evaluation of one expression into its register, over all lanes.

use super::{Batch, InputData, Machine, Real, Reg, RunError};
use salt_compiler::ir::{BinaryOp, Expr, MathFn, Ty, UnaryOp};

/// Whether lane `i` of a boolean (or float) register is true.
pub(crate) fn truth<R: Real>(r: &Reg<R>, i: usize) -> bool {
    let v = if r.uniform { r.vals[0] } else { r.vals[i] };
    v != R::of(0.0)
}

/// Component `c` of a register as a slice of 1 (uniform) or n values.
#[inline(always)]
fn comp<R: Copy>(r: &Reg<R>, c: usize, n: usize) -> &[R] {
    if r.uniform {
        &r.vals[c..c + 1]
    } else {
        &r.vals[c * n..(c + 1) * n]
    }
}

#[inline(always)]
fn map1<R: Copy>(out: &mut [R], a: &[R], f: impl Fn(R) -> R) {
    // A uniform operand may feed a varying result (Compose of mixed parts).
    if a.len() == 1 {
        out.fill(f(a[0]));
    } else {
        for (o, x) in out.iter_mut().zip(a) {
            *o = f(*x);
        }
    }
}

#[inline(always)]
fn map2<R: Copy>(out: &mut [R], a: &[R], b: &[R], f: impl Fn(R, R) -> R) {
    match (a.len() == 1, b.len() == 1) {
        (false, false) => {
            for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
                *o = f(*x, *y);
            }
        }
        (true, false) => {
            let x = a[0];
            for (o, y) in out.iter_mut().zip(b) {
                *o = f(x, *y);
            }
        }
        (false, true) => {
            let y = b[0];
            for (o, x) in out.iter_mut().zip(a) {
                *o = f(*x, y);
            }
        }
        (true, true) => out.fill(f(a[0], b[0])),
    }
}

#[inline(always)]
fn map3<R: Copy>(out: &mut [R], a: &[R], b: &[R], c: &[R], f: impl Fn(R, R, R) -> R) {
    let g = |s: &[R], i: usize| if s.len() == 1 { s[0] } else { s[i] };
    for (i, o) in out.iter_mut().enumerate() {
        *o = f(g(a, i), g(b, i), g(c, i));
    }
}

fn rmin<R: Real>(a: R, b: R) -> R {
    if b < a {
        b
    } else {
        a
    }
}
fn rmax<R: Real>(a: R, b: R) -> R {
    if b > a {
        b
    } else {
        a
    }
}
fn b2r<R: Real>(b: bool) -> R {
    if b {
        R::of(1.0)
    } else {
        R::of(0.0)
    }
}

/// RSL round: half away from zero.
fn round<R: Real>(x: R) -> R {
    x.round()
}

fn sign<R: Real>(x: R) -> R {
    if x > R::of(0.0) {
        R::of(1.0)
    } else if x < R::of(0.0) {
        R::of(-1.0)
    } else {
        R::of(0.0)
    }
}

fn smoothstep<R: Real>(e0: R, e1: R, x: R) -> R {
    if x < e0 {
        return R::of(0.0);
    }
    if x >= e1 {
        return R::of(1.0);
    }
    let t = (x - e0) / (e1 - e0);
    t * t * (R::of(3.0) - R::of(2.0) * t)
}

impl<R: Real> Machine<'_, R> {
    /// Runs helper function `f` on the argument registers; its result
    /// becomes register `i`.
    fn eval_call(
        &mut self,
        i: usize,
        f: usize,
        args: &[salt_compiler::ir::Handle<salt_compiler::ir::Expression>],
        batch: &Batch<R>,
    ) -> Result<(), RunError> {
        let n = self.n;
        let inputs: Vec<InputData<R>> = args
            .iter()
            .map(|a| {
                let r = &self.regs[a.index()];
                if r.uniform {
                    InputData::Uniform(r.vals.clone())
                } else {
                    InputData::Varying(r.vals.clone())
                }
            })
            .collect();
        let sub_batch = Batch {
            n,
            inputs,
            point_ids: batch.point_ids.clone(),
        };
        let function = &self.k.functions[f];
        if self.subs.len() <= f {
            self.subs.resize_with(self.k.functions.len(), || None);
        }
        let tex = self.noise_tex.clone();
        let opts = self.opts.clone();
        let sub = self.subs[f].get_or_insert_with(|| {
            let mut m = super::Machine::new(&function.body, opts);
            m.noise_tex = tex;
            Box::new(m)
        });
        let reg = sub.run_function(&sub_batch, function.result.index())?;
        self.regs[i] = reg;
        Ok(())
    }

    fn lanes_of(&self, uniform: bool) -> usize {
        if uniform {
            1
        } else {
            self.n
        }
    }

    pub(super) fn eval(&mut self, i: usize, batch: &Batch<R>) -> Result<(), RunError> {
        let k = self.k;
        let e = &k.exprs[salt_compiler::ir::Handle::new(i)];
        if let Expr::Call(f, args) = &e.expr {
            return self.eval_call(i, *f as usize, args, batch);
        }
        let n = self.n;
        let w = e.ty.width();
        let mut out = std::mem::take(&mut self.regs[i]);
        let regs = &self.regs;
        let r = |h: salt_compiler::ir::Handle<salt_compiler::ir::Expression>| &regs[h.index()];
        let set_shape = |out: &mut Reg<R>, uniform: bool, int: bool| {
            out.uniform = uniform;
            let len = w * if uniform { 1 } else { n };
            // Every lane is written by the caller, so no zeroing is needed.
            if int {
                out.ints.resize(len, 0);
            } else {
                out.vals.resize(len, R::default());
            }
        };
        match &e.expr {
            Expr::Float(v) => {
                set_shape(&mut out, true, false);
                out.vals[0] = R::of(*v);
            }
            Expr::Str(v) => {
                set_shape(&mut out, true, false);
                out.vals[0] = R::of(*v as f64);
            }
            Expr::Bool(b) => {
                set_shape(&mut out, true, false);
                out.vals[0] = b2r(*b);
            }
            Expr::Int(v) => {
                set_shape(&mut out, true, true);
                out.ints[0] = *v;
            }
            Expr::Compose(cs) => {
                let uni = cs.iter().all(|c| r(*c).uniform);
                set_shape(&mut out, uni, false);
                let ln = self.lanes_of(uni);
                for (ci, c) in cs.iter().enumerate() {
                    let src = comp(r(*c), 0, n);
                    let dst = &mut out.vals[ci * ln..(ci + 1) * ln];
                    map1(dst, src, |x| x);
                }
            }
            Expr::Splat(a) => {
                let ra = r(*a);
                set_shape(&mut out, ra.uniform, false);
                let ln = self.lanes_of(ra.uniform);
                if e.ty == Ty::Mat4 {
                    for c in [0, 5, 10, 15] {
                        out.vals[c * ln..(c + 1) * ln].copy_from_slice(comp(ra, 0, n));
                    }
                } else {
                    for c in 0..w {
                        out.vals[c * ln..(c + 1) * ln].copy_from_slice(comp(ra, 0, n));
                    }
                }
            }
            Expr::Extract(a, c) => {
                let ra = r(*a);
                set_shape(&mut out, ra.uniform, false);
                out.vals.copy_from_slice(comp(ra, *c as usize, n));
            }
            Expr::Input(idx) => {
                let Some(data) = batch.inputs.get(*idx as usize) else {
                    return Err(RunError::MissingInput(k.inputs[*idx as usize].name.clone()));
                };
                match data {
                    InputData::Uniform(v) => {
                        set_shape(&mut out, true, false);
                        out.vals.copy_from_slice(&v[..w]);
                    }
                    InputData::Varying(v) => {
                        set_shape(&mut out, false, false);
                        out.vals.copy_from_slice(&v[..w * n]);
                    }
                }
            }
            Expr::Load(l) => {
                let src = &self.locals[l.index()];
                if e.ty == Ty::Int {
                    set_shape(&mut out, false, true);
                    out.ints.copy_from_slice(&src.ints[..n]);
                } else {
                    set_shape(&mut out, false, false);
                    out.vals.copy_from_slice(&src.vals[..w * n]);
                }
            }
            Expr::LoadElem(l, idx) => {
                let src = &self.locals[l.index()];
                let len = k.locals[*l].len.unwrap_or(1) as i32;
                let ri = r(*idx);
                let int = e.ty == Ty::Int;
                set_shape(&mut out, false, int);
                for lane in 0..n {
                    let ix = if ri.uniform {
                        ri.ints[0]
                    } else {
                        ri.ints[lane]
                    };
                    let el = ix.clamp(0, len - 1) as usize;
                    if int {
                        out.ints[lane] = src.ints[el * n + lane];
                    } else {
                        for c in 0..w {
                            out.vals[c * n + lane] = src.vals[(el * w + c) * n + lane];
                        }
                    }
                }
            }
            Expr::Unary(op, a) => {
                let ra = r(*a);
                let aty = k.exprs[*a].ty;
                if aty == Ty::Int {
                    set_shape(&mut out, ra.uniform, true);
                    for (o, x) in out.ints.iter_mut().zip(&ra.ints) {
                        *o = x.wrapping_neg();
                    }
                } else {
                    set_shape(&mut out, ra.uniform, false);
                    let ln = self.lanes_of(ra.uniform);
                    for c in 0..w {
                        let dst = &mut out.vals[c * ln..(c + 1) * ln];
                        match op {
                            UnaryOp::Neg => map1(dst, comp(ra, c, n), |x| -x),
                            UnaryOp::Not => map1(dst, comp(ra, c, n), |x| b2r(x == R::of(0.0))),
                        }
                    }
                }
            }
            Expr::Binary(op, a, b) => self.binary(&mut out, *op, *a, *b, e.ty),
            Expr::Select {
                cond,
                accept,
                reject,
            } => {
                let (rc, ra, rb) = (r(*cond), r(*accept), r(*reject));
                let uni = rc.uniform && ra.uniform && rb.uniform;
                let int = e.ty == Ty::Int;
                set_shape(&mut out, uni, int);
                let ln = self.lanes_of(uni);
                let c = comp(rc, 0, n);
                let zero = R::of(0.0);
                let at = |s: usize, i: usize| if s == 1 { 0 } else { i };
                if int {
                    let (x, y) = (&ra.ints[..], &rb.ints[..]);
                    for (i, o) in out.ints.iter_mut().enumerate() {
                        let pick = c[at(c.len(), i)] != zero;
                        *o = if pick {
                            x[at(x.len(), i)]
                        } else {
                            y[at(y.len(), i)]
                        };
                    }
                } else {
                    for ch in 0..w {
                        let (x, y) = (comp(ra, ch, n), comp(rb, ch, n));
                        let dst = &mut out.vals[ch * ln..(ch + 1) * ln];
                        if c.len() > 1 && x.len() > 1 && y.len() > 1 {
                            for (((o, cv), xv), yv) in dst.iter_mut().zip(c).zip(x).zip(y) {
                                *o = if *cv != zero { *xv } else { *yv };
                            }
                        } else {
                            for (i, o) in dst.iter_mut().enumerate() {
                                let pick = c[at(c.len(), i)] != zero;
                                *o = if pick {
                                    x[at(x.len(), i)]
                                } else {
                                    y[at(y.len(), i)]
                                };
                            }
                        }
                    }
                }
            }
            Expr::Convert(a) => {
                let ra = r(*a);
                let from = k.exprs[*a].ty;
                match (from, e.ty) {
                    (Ty::Int, Ty::Float) => {
                        set_shape(&mut out, ra.uniform, false);
                        for (o, x) in out.vals.iter_mut().zip(&ra.ints) {
                            *o = R::of(*x as f64);
                        }
                    }
                    (_, Ty::Int) => {
                        set_shape(&mut out, ra.uniform, true);
                        // Truncation toward zero, saturating to the f32 values
                        // an i32 holds; NaN -> 0 (as WGSL's i32() on naga).
                        for (o, x) in out.ints.iter_mut().zip(&ra.vals) {
                            *o = salt_compiler::ir::float_to_int(x.to_f64());
                        }
                    }
                    _ => {
                        set_shape(&mut out, ra.uniform, false);
                        out.vals.copy_from_slice(&ra.vals);
                    }
                }
            }
            Expr::Math(f, args) => self.math(&mut out, *f, args, e.ty),
            Expr::Call(..) => unreachable!("calls are evaluated by eval_call"),
            Expr::Table(t, idx) => {
                let table = &k.tables[*t as usize];
                let ri = r(*idx);
                let int = table.ty == Ty::Int;
                set_shape(&mut out, ri.uniform, int);
                let len = table.data.len();
                let wrap = |ix: i32| {
                    if len.is_power_of_two() {
                        ix as usize & (len - 1)
                    } else {
                        ix.rem_euclid(len as i32) as usize
                    }
                };
                if int {
                    for (o, ix) in out.ints.iter_mut().zip(&ri.ints) {
                        *o = table.data[wrap(*ix)] as i32;
                    }
                } else {
                    for (o, ix) in out.vals.iter_mut().zip(&ri.ints) {
                        *o = R::of(table.data[wrap(*ix)]);
                    }
                }
            }
            Expr::NoiseTexel { texture, x, y } => {
                let tex = self.noise_tex[*texture as usize].clone();
                let (rx, ry) = (r(*x), r(*y));
                let uni = rx.uniform && ry.uniform;
                set_shape(&mut out, uni, false);
                let ln = self.lanes_of(uni);
                for lane in 0..ln {
                    let xi = if rx.uniform {
                        rx.ints[0]
                    } else {
                        rx.ints[lane]
                    };
                    let yi = if ry.uniform {
                        ry.ints[0]
                    } else {
                        ry.ints[lane]
                    };
                    let t = tex.texel(xi as i64, yi as i64);
                    for c in 0..3 {
                        out.vals[c * ln + lane] = R::of(t[c]);
                    }
                }
            }
            Expr::NoiseSample { texture, x, y } => {
                let tex = self.noise_tex[*texture as usize].clone();
                let (rx, ry) = (r(*x), r(*y));
                let uni = rx.uniform && ry.uniform;
                set_shape(&mut out, uni, false);
                let ln = self.lanes_of(uni);
                let n_units = tex.texels as f64;
                for lane in 0..ln {
                    let xv = if rx.uniform {
                        rx.vals[0]
                    } else {
                        rx.vals[lane]
                    }
                    .to_f64();
                    let yv = if ry.uniform {
                        ry.vals[0]
                    } else {
                        ry.vals[lane]
                    }
                    .to_f64();
                    // The filter works in texel units; the texture's own
                    // sampler takes lattice units.
                    let t = tex.sample(
                        xv / n_units,
                        yv / n_units,
                        self.opts.quantize_filter_weights,
                    );
                    for c in 0..3 {
                        out.vals[c * ln + lane] = R::of(t[c]);
                    }
                }
            }
            Expr::Random { site } => {
                set_shape(&mut out, false, false);
                for lane in 0..n {
                    let id = self.point_ids.get(lane).copied().unwrap_or(lane as u32);
                    for c in 0..w {
                        out.vals[c * n + lane] = R::of(random_value(id, *site, c as u32));
                    }
                }
            }
            Expr::Texture {
                file,
                channel,
                s,
                t,
            } => {
                let name = &k.strings[*file as usize];
                let tex = self.opts.textures.get(name).map_err(RunError::Texture)?;
                set_shape(&mut out, false, false);
                let (rc, rs, rt) = (r(*channel), r(*s), r(*t));
                let g = |reg: &Reg<R>, lane: usize| {
                    if reg.uniform {
                        reg.vals[0]
                    } else {
                        reg.vals[lane]
                    }
                    .to_f64()
                };
                for lane in 0..n {
                    let ch = g(rc, lane).max(0.0) as usize;
                    let rgb = tex.sample(g(rs, lane), g(rt, lane));
                    for c in 0..w {
                        out.vals[c * n + lane] = R::of(rgb[(ch + c).min(3)]);
                    }
                }
            }
            Expr::Environment { file, channel, dir } => {
                let name = &k.strings[*file as usize];
                let tex = self.opts.textures.get(name).map_err(RunError::Texture)?;
                set_shape(&mut out, false, false);
                let (rc, rd) = (r(*channel), r(*dir));
                for lane in 0..n {
                    let ch = if rc.uniform {
                        rc.vals[0]
                    } else {
                        rc.vals[lane]
                    }
                    .to_f64()
                    .max(0.0) as usize;
                    let d: Vec<f64> = (0..3)
                        .map(|c| {
                            if rd.uniform {
                                rd.vals[c]
                            } else {
                                rd.vals[c * n + lane]
                            }
                            .to_f64()
                        })
                        .collect();
                    let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt().max(1e-30);
                    let s = 0.5 + d[0].atan2(d[2]) / (2.0 * std::f64::consts::PI);
                    let t = (d[1] / len).clamp(-1.0, 1.0).acos() / std::f64::consts::PI;
                    let rgb = tex.sample(s, t);
                    for c in 0..w {
                        out.vals[c * n + lane] = R::of(rgb[(ch + c).min(3)]);
                    }
                }
            }
            Expr::Deriv { .. } => {
                return Err(RunError::Internal(
                    "a `Deriv` reached the interpreter (ir::deriv::differentiate removes them)"
                        .into(),
                ))
            }
        }
        self.regs[i] = out;
        Ok(())
    }

    fn binary(
        &self,
        out: &mut Reg<R>,
        op: BinaryOp,
        a: salt_compiler::ir::Handle<salt_compiler::ir::Expression>,
        b: salt_compiler::ir::Handle<salt_compiler::ir::Expression>,
        ty: Ty,
    ) {
        let k = self.k;
        let n = self.n;
        let (ra, rb) = (&self.regs[a.index()], &self.regs[b.index()]);
        let (ta, tb) = (k.exprs[a].ty, k.exprs[b].ty);
        let uni = ra.uniform && rb.uniform;
        let ln = self.lanes_of(uni);
        if ta == Ty::Int {
            out.uniform = uni;
            let (x, y) = (&ra.ints[..], &rb.ints[..]);
            if ty == Ty::Int {
                out.ints.resize(ln, 0);
                let o = &mut out.ints[..];
                match op {
                    BinaryOp::Add => map2(o, x, y, |a, b| a.wrapping_add(b)),
                    BinaryOp::Sub => map2(o, x, y, |a, b| a.wrapping_sub(b)),
                    BinaryOp::Mul => map2(o, x, y, |a, b| a.wrapping_mul(b)),
                    BinaryOp::Div => {
                        map2(o, x, y, |a, b| if b == 0 { 0 } else { a.wrapping_div(b) })
                    }
                    BinaryOp::Mod => {
                        map2(
                            o,
                            x,
                            y,
                            |a, b| if b == 0 { 0 } else { a.wrapping_rem_euclid(b) },
                        )
                    }
                    BinaryOp::BitAnd => map2(o, x, y, |a, b| a & b),
                    BinaryOp::BitXor => map2(o, x, y, |a, b| a ^ b),
                    BinaryOp::Shr => map2(o, x, y, |a, b| (a as u32).wrapping_shr(b as u32) as i32),
                    BinaryOp::Shl => map2(o, x, y, |a, b| a.wrapping_shl(b as u32)),
                    _ => o.fill(0),
                }
            } else {
                out.vals.resize(ln, R::default());
                let o = &mut out.vals[..];
                let cmp = |o: &mut [R], f: fn(i32, i32) -> bool| match (x.len() == 1, y.len() == 1)
                {
                    (false, false) => o
                        .iter_mut()
                        .zip(x)
                        .zip(y)
                        .for_each(|((o, a), b)| *o = b2r(f(*a, *b))),
                    (true, false) => o.iter_mut().zip(y).for_each(|(o, b)| *o = b2r(f(x[0], *b))),
                    (false, true) => o.iter_mut().zip(x).for_each(|(o, a)| *o = b2r(f(*a, y[0]))),
                    (true, true) => o[0] = b2r(f(x[0], y[0])),
                };
                match op {
                    BinaryOp::Eq => cmp(o, |a, b| a == b),
                    BinaryOp::Ne => cmp(o, |a, b| a != b),
                    BinaryOp::Lt => cmp(o, |a, b| a < b),
                    BinaryOp::Le => cmp(o, |a, b| a <= b),
                    BinaryOp::Gt => cmp(o, |a, b| a > b),
                    _ => cmp(o, |a, b| a >= b),
                }
            }
            return;
        }
        let w = ty.width();
        out.uniform = uni;
        out.vals.resize(w * ln, R::default());
        match op {
            BinaryOp::Eq | BinaryOp::Ne if ta.width() > 1 => {
                // All components equal (Eq) / any differs (Ne).
                let wa = ta.width();
                for lane in 0..ln {
                    let mut all = true;
                    for c in 0..wa {
                        let x = comp(ra, c, n);
                        let y = comp(rb, c, n);
                        let xv = if x.len() == 1 { x[0] } else { x[lane] };
                        let yv = if y.len() == 1 { y[0] } else { y[lane] };
                        all &= xv == yv;
                    }
                    out.vals[lane] = b2r(if op == BinaryOp::Eq { all } else { !all });
                }
            }
            _ => {
                for c in 0..w {
                    let x = comp(ra, if ta.width() == 1 { 0 } else { c }, n);
                    let y = comp(rb, if tb.width() == 1 { 0 } else { c }, n);
                    let dst = &mut out.vals[c * ln..(c + 1) * ln];
                    match op {
                        BinaryOp::Add => map2(dst, x, y, |a, b| a + b),
                        BinaryOp::Sub => map2(dst, x, y, |a, b| a - b),
                        BinaryOp::Mul => map2(dst, x, y, |a, b| a * b),
                        BinaryOp::Div => map2(dst, x, y, |a, b| a / b),
                        BinaryOp::Mod => map2(dst, x, y, |a, b| a - b * (a / b).floor()),
                        BinaryOp::Eq => map2(dst, x, y, |a, b| b2r(a == b)),
                        BinaryOp::Ne => map2(dst, x, y, |a, b| b2r(a != b)),
                        BinaryOp::Lt => map2(dst, x, y, |a, b| b2r(a < b)),
                        BinaryOp::Le => map2(dst, x, y, |a, b| b2r(a <= b)),
                        BinaryOp::Gt => map2(dst, x, y, |a, b| b2r(a > b)),
                        BinaryOp::Ge => map2(dst, x, y, |a, b| b2r(a >= b)),
                        BinaryOp::And => {
                            map2(dst, x, y, |a, b| b2r(a != R::of(0.0) && b != R::of(0.0)))
                        }
                        BinaryOp::Or => {
                            map2(dst, x, y, |a, b| b2r(a != R::of(0.0) || b != R::of(0.0)))
                        }
                        BinaryOp::BitAnd | BinaryOp::BitXor | BinaryOp::Shr | BinaryOp::Shl => {}
                    }
                }
            }
        }
    }

    fn math(
        &self,
        out: &mut Reg<R>,
        f: MathFn,
        args: &[salt_compiler::ir::Handle<salt_compiler::ir::Expression>],
        ty: Ty,
    ) {
        let k = self.k;
        let n = self.n;
        let regs: Vec<&Reg<R>> = args.iter().map(|a| &self.regs[a.index()]).collect();
        let tys: Vec<Ty> = args.iter().map(|a| k.exprs[*a].ty).collect();
        let uni = regs.iter().all(|r| r.uniform);
        let ln = self.lanes_of(uni);
        let w = ty.width();
        out.uniform = uni;
        out.vals.resize(w * ln, R::default());
        // Component c of argument i (floats broadcast to every component).
        let a = |i: usize, c: usize| comp(regs[i], if tys[i].width() == 1 { 0 } else { c }, n);
        let g = |i: usize, c: usize, lane: usize| {
            let s = comp(regs[i], c, n);
            if s.len() == 1 {
                s[0]
            } else {
                s[lane]
            }
        };
        use MathFn::*;
        match f {
            Sin | Cos | Tan | Asin | Acos | Atan | Exp | Log | Sqrt | InverseSqrt | Abs | Sign
            | Floor | Ceil | Round
                if args.len() == 1 =>
            {
                for c in 0..w {
                    let dst = &mut out.vals[c * ln..(c + 1) * ln];
                    let x = a(0, c);
                    match f {
                        Sin => map1(dst, x, |v| v.sin()),
                        Cos => map1(dst, x, |v| v.cos()),
                        Tan => map1(dst, x, |v| v.tan()),
                        Asin => map1(dst, x, |v| v.asin()),
                        Acos => map1(dst, x, |v| v.acos()),
                        Atan => map1(dst, x, |v| v.atan()),
                        Exp => map1(dst, x, |v| v.exp()),
                        Log => map1(dst, x, |v| v.ln()),
                        Sqrt => map1(dst, x, |v| v.sqrt()),
                        InverseSqrt => map1(dst, x, |v| R::of(1.0) / v.sqrt()),
                        Abs => map1(dst, x, |v| v.abs()),
                        Sign => map1(dst, x, sign),
                        Floor => map1(dst, x, |v| v.floor()),
                        Ceil => map1(dst, x, |v| v.ceil()),
                        _ => map1(dst, x, round),
                    }
                }
            }
            Log => {
                // log(x, base)
                for c in 0..w {
                    map2(
                        &mut out.vals[c * ln..(c + 1) * ln],
                        a(0, c),
                        a(1, c),
                        |x, b| x.ln() / b.ln(),
                    );
                }
            }
            Atan2 | Pow | Min | Max | Step => {
                for c in 0..w {
                    let dst = &mut out.vals[c * ln..(c + 1) * ln];
                    let (x, y) = (a(0, c), a(1, c));
                    match f {
                        Atan2 => map2(dst, x, y, |y, x| y.atan2(x)),
                        Pow => map2(dst, x, y, |x, e| x.powf(e)),
                        Min => map2(dst, x, y, rmin),
                        Max => map2(dst, x, y, rmax),
                        _ => map2(dst, x, y, |e, x| b2r(x >= e || x.is_nan() || e.is_nan())),
                    }
                }
            }
            Clamp | Mix | Smoothstep => {
                for c in 0..w {
                    let dst = &mut out.vals[c * ln..(c + 1) * ln];
                    let (x, y, z) = (a(0, c), a(1, c), a(2, c));
                    match f {
                        Clamp => map3(dst, x, y, z, |v, lo, hi| rmin(rmax(v, lo), hi)),
                        Mix => map3(dst, x, y, z, |p, q, t| p * (R::of(1.0) - t) + q * t),
                        _ => map3(dst, x, y, z, smoothstep),
                    }
                }
            }
            Dot => {
                for lane in 0..ln {
                    let mut s = R::of(0.0);
                    for c in 0..3 {
                        s = s + g(0, c, lane) * g(1, c, lane);
                    }
                    out.vals[lane] = s;
                }
            }
            Length | Normalize => {
                for lane in 0..ln {
                    let v = [g(0, 0, lane), g(0, 1, lane), g(0, 2, lane)];
                    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                    if f == Length {
                        out.vals[lane] = l;
                    } else {
                        // normalize(0) = 0, as OSL and RenderMan renderers do.
                        let inv = if l > R::of(0.0) {
                            R::of(1.0) / l
                        } else {
                            R::of(0.0)
                        };
                        for c in 0..3 {
                            out.vals[c * ln + lane] = v[c] * inv;
                        }
                    }
                }
            }
            Cross => {
                for lane in 0..ln {
                    let x = [g(0, 0, lane), g(0, 1, lane), g(0, 2, lane)];
                    let y = [g(1, 0, lane), g(1, 1, lane), g(1, 2, lane)];
                    out.vals[lane] = x[1] * y[2] - x[2] * y[1];
                    out.vals[ln + lane] = x[2] * y[0] - x[0] * y[2];
                    out.vals[2 * ln + lane] = x[0] * y[1] - x[1] * y[0];
                }
            }
            TransformPoint | TransformVector | TransformNormal | MatMul | Inverse | Determinant
            | Transpose => {
                for lane in 0..ln {
                    let m: [f64; 16] = std::array::from_fn(|c| g(0, c, lane).to_f64());
                    let res: Vec<f64> = match f {
                        TransformPoint | TransformVector | TransformNormal => {
                            let p = [
                                g(1, 0, lane).to_f64(),
                                g(1, 1, lane).to_f64(),
                                g(1, 2, lane).to_f64(),
                            ];
                            crate::linalg::transform(f, &m, p).to_vec()
                        }
                        MatMul => {
                            let b: [f64; 16] = std::array::from_fn(|c| g(1, c, lane).to_f64());
                            crate::linalg::mul(&m, &b).to_vec()
                        }
                        Inverse => crate::linalg::inverse(&m).to_vec(),
                        Transpose => crate::linalg::transpose(&m).to_vec(),
                        _ => vec![crate::linalg::determinant(&m)],
                    };
                    for (c, v) in res.iter().enumerate() {
                        out.vals[c * ln + lane] = R::of(*v);
                    }
                }
            }
            _ => {}
        }
    }
}

/// `random()`: a PCG-style integer hash of (point id, call site, channel)
/// mapped to [0, 1) with 24 bits (exact in f32).
pub fn random_value(id: u32, site: u32, channel: u32) -> f64 {
    let mut v = [
        id,
        site.wrapping_mul(0x9E37_79B9) ^ channel,
        channel.wrapping_add(0x632B_E5AB),
    ];
    for _ in 0..2 {
        v[0] = v[0].wrapping_mul(1664525).wrapping_add(1013904223);
        v[1] = v[1].wrapping_mul(1664525).wrapping_add(1013904223);
        v[2] = v[2].wrapping_mul(1664525).wrapping_add(1013904223);
        v[0] = v[0].wrapping_add(v[1].wrapping_mul(v[2]));
        v[1] = v[1].wrapping_add(v[2].wrapping_mul(v[0]));
        v[2] = v[2].wrapping_add(v[0].wrapping_mul(v[1]));
        v[0] ^= v[0] >> 16;
        v[1] ^= v[1] >> 16;
        v[2] ^= v[2] >> 16;
    }
    (v[0] >> 8) as f64 / (1u32 << 24) as f64
}
