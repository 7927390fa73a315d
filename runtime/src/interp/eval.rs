//! Evaluation of one expression into its register, over all lanes.

use super::{Batch, InputData, Machine, Real, Reg, RunError};
use salt_compiler::ir::scalar::{self, of_bool as b2r};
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
fn map2<A: Copy, B: Copy, R: Copy>(out: &mut [R], a: &[A], b: &[B], f: impl Fn(A, B) -> R) {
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
        let function = &self.k.functions()[f];
        if self.subs.len() <= f {
            self.subs.resize_with(self.k.functions().len(), || None);
        }
        let tex = self.noise_tex.clone();
        let opts = self.opts.clone();
        let strings = self.strings.clone();
        let sub = self.subs[f].get_or_insert_with(|| {
            let mut m = super::Machine::new(&function.body, opts);
            m.noise_tex = tex;
            m.strings = strings;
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
        let e = &k.exprs()[salt_compiler::ir::Handle::new(i)];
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
            Expr::Splat(a, _) => {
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
                    return Err(RunError::MissingInput(k.inputs()[*idx as usize].name()));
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
                let len = k.locals()[*l].len.unwrap_or(1) as i32;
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
                let aty = k.exprs()[*a].ty;
                // The validator admits `Not` on Bool only.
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
            Expr::Convert(a, to) => {
                let ra = r(*a);
                let from = k.exprs()[*a].ty;
                if from == Ty::Int {
                    set_shape(&mut out, ra.uniform, false);
                    for (o, x) in out.vals.iter_mut().zip(&ra.ints) {
                        *o = R::of(*x as f64);
                    }
                } else if *to == Ty::Int {
                    set_shape(&mut out, ra.uniform, true);
                    // Truncation toward zero, saturating to the f32 values
                    // an i32 holds; NaN -> 0 (as WGSL's i32() on naga).
                    for (o, x) in out.ints.iter_mut().zip(&ra.vals) {
                        *o = salt_compiler::ir::float_to_int(x.to_f64());
                    }
                } else {
                    // Bool to Float: booleans are held as 0 and 1 already.
                    set_shape(&mut out, ra.uniform, false);
                    out.vals.copy_from_slice(&ra.vals);
                }
            }
            Expr::Math(f, args) => self.math(&mut out, *f, args, e.ty),
            Expr::Call(..) => unreachable!("calls are evaluated by eval_call"),
            Expr::Table(t, idx) => {
                let table = &k.tables()[*t as usize];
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
            Expr::PointId => {
                set_shape(&mut out, false, true);
                for lane in 0..n {
                    let id = self.point_ids.get(lane).copied().unwrap_or(lane as u32);
                    out.ints[lane] = id as i32;
                }
            }
            Expr::Format { format, args } => {
                let uni = args.iter().all(|a| r(*a).uniform);
                set_shape(&mut out, uni, false);
                let format = &k.strings()[*format as usize];
                for lane in 0..self.lanes_of(uni) {
                    let Some(id) = self.strings.build(format, &self.lane_args(args, lane)) else {
                        let span = k.exprs().span(salt_compiler::ir::Handle::new(i));
                        return Err(crate::kernel::strings::too_many(span));
                    };
                    out.vals[lane] = R::of(f64::from(id));
                }
            }
            Expr::ImageSize { file, axis } => {
                let name = &k.strings()[*file as usize];
                let tex = self.opts.textures.get(name);
                let (w, h) = tex.size();
                set_shape(&mut out, true, true);
                out.ints[0] = (if *axis == 0 { w } else { h }).max(1) as i32;
            }
            Expr::ImageTexel {
                file,
                channels,
                channel,
                x,
                y,
            } => {
                let name = &k.strings()[*file as usize];
                let tex = self.opts.textures.get(name);
                let (rc, rx, ry) = (r(*channel), r(*x), r(*y));
                let uni = rc.uniform && rx.uniform && ry.uniform;
                set_shape(&mut out, uni, false);
                let ln = self.lanes_of(uni);
                let at = |reg: &Reg<R>, lane: usize| {
                    if reg.uniform {
                        reg.ints[0]
                    } else {
                        reg.ints[lane]
                    }
                };
                for lane in 0..ln {
                    let texel = tex.texel(at(rx, lane), at(ry, lane));
                    let ch = at(rc, lane).max(0);
                    for c in 0..*channels as usize {
                        let i = (ch + c as i32).min(3) as usize;
                        out.vals[c * ln + lane] = R::of(texel[i]);
                    }
                }
            }
            Expr::SceneWords { at, width } => {
                let ra = r(*at);
                set_shape(&mut out, ra.uniform, false);
                let ln = self.lanes_of(ra.uniform);
                for lane in 0..ln {
                    let base = i64::from(ra.ints[lane]);
                    for c in 0..*width as usize {
                        let word = self.opts.rays.word(base + c as i64);
                        out.vals[c * ln + lane] = R::of(f64::from(word));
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
        let (ta, tb) = (k.exprs()[a].ty, k.exprs()[b].ty);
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
                    BinaryOp::Div => map2(o, x, y, scalar::int_div),
                    BinaryOp::Mod => map2(o, x, y, scalar::int_mod),
                    BinaryOp::BitAnd => map2(o, x, y, |a, b| a & b),
                    BinaryOp::BitXor => map2(o, x, y, |a, b| a ^ b),
                    BinaryOp::Shr => map2(o, x, y, scalar::int_shr),
                    BinaryOp::Shl => map2(o, x, y, scalar::int_shl),
                    BinaryOp::Eq
                    | BinaryOp::Ne
                    | BinaryOp::Lt
                    | BinaryOp::Le
                    | BinaryOp::Gt
                    | BinaryOp::Ge
                    | BinaryOp::And
                    | BinaryOp::Or => unreachable!("comparisons yield Bool, not Int"),
                    BinaryOp::FlipSign => unreachable!("the validator types FlipSign's x as Float"),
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
                    BinaryOp::Ge => cmp(o, |a, b| a >= b),
                    BinaryOp::Add
                    | BinaryOp::Sub
                    | BinaryOp::Mul
                    | BinaryOp::Div
                    | BinaryOp::Mod
                    | BinaryOp::And
                    | BinaryOp::Or
                    | BinaryOp::BitAnd
                    | BinaryOp::BitXor
                    | BinaryOp::Shr
                    | BinaryOp::Shl
                    | BinaryOp::FlipSign => unreachable!("the validator types Int operations"),
                }
            }
            return;
        }
        let w = ty.width();
        out.uniform = uni;
        out.vals.resize(w * ln, R::default());
        match op {
            BinaryOp::FlipSign => map2(&mut out.vals, comp(ra, 0, n), &rb.ints, scalar::flip_sign),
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
                        BinaryOp::Mod => map2(dst, x, y, scalar::real_mod),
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
                        BinaryOp::BitAnd
                        | BinaryOp::BitXor
                        | BinaryOp::Shr
                        | BinaryOp::Shl
                        | BinaryOp::FlipSign => {
                            unreachable!("the validator admits bit operations on Int only")
                        }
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
        let n = self.n;
        let regs: Vec<&Reg<R>> = args.iter().map(|a| &self.regs[a.index()]).collect();
        let uni = regs.iter().all(|r| r.uniform);
        let ln = self.lanes_of(uni);
        let w = ty.width();
        out.uniform = uni;
        out.vals.resize(w * ln, R::default());
        let a = |i: usize, c: usize| comp(regs[i], c, n);
        let g = |i: usize, c: usize, lane: usize| {
            let s = comp(regs[i], c, n);
            if s.len() == 1 {
                s[0]
            } else {
                s[lane]
            }
        };
        use MathFn::*;
        // Component-wise functions: every argument has the result's width.
        let unary = |out: &mut Reg<R>, op: fn(R) -> R| {
            for c in 0..w {
                map1(&mut out.vals[c * ln..(c + 1) * ln], a(0, c), op);
            }
        };
        let binary = |out: &mut Reg<R>, op: fn(R, R) -> R| {
            for c in 0..w {
                map2(&mut out.vals[c * ln..(c + 1) * ln], a(0, c), a(1, c), op);
            }
        };
        match f {
            Sin => unary(out, |v| v.sin()),
            Cos => unary(out, |v| v.cos()),
            Tan => unary(out, |v| v.tan()),
            Asin => unary(out, |v| v.asin()),
            Acos => unary(out, |v| v.acos()),
            Atan => unary(out, |v| v.atan()),
            Exp => unary(out, |v| v.exp()),
            Log => unary(out, |v| v.ln()),
            Sqrt => unary(out, |v| v.sqrt()),
            Abs => unary(out, |v| v.abs()),
            Floor => unary(out, |v| v.floor()),
            Ceil => unary(out, |v| v.ceil()),
            Trunc => unary(out, |v| v.trunc()),
            Atan2 => binary(out, |y, x| y.atan2(x)),
            Pow => binary(out, |x, e| x.powf(e)),
            Min => binary(out, scalar::real_min),
            Max => binary(out, scalar::real_max),
            Fma => {
                for c in 0..w {
                    let rows = &mut out.vals[c * ln..(c + 1) * ln];
                    R::mul_add_rows(rows, a(0, c), a(1, c), a(2, c));
                }
            }
            Dot => {
                for lane in 0..ln {
                    let x = [g(0, 0, lane), g(0, 1, lane), g(0, 2, lane)];
                    let y = [g(1, 0, lane), g(1, 1, lane), g(1, 2, lane)];
                    out.vals[lane] = scalar::dot(x, y);
                }
            }
            Length => {
                for lane in 0..ln {
                    let v = [g(0, 0, lane), g(0, 1, lane), g(0, 2, lane)];
                    out.vals[lane] = scalar::dot(v, v).sqrt();
                }
            }
            Cross => {
                for lane in 0..ln {
                    let x = [g(0, 0, lane), g(0, 1, lane), g(0, 2, lane)];
                    let y = [g(1, 0, lane), g(1, 1, lane), g(1, 2, lane)];
                    let c = scalar::cross(x, y);
                    for (k, v) in c.into_iter().enumerate() {
                        out.vals[k * ln + lane] = v;
                    }
                }
            }
        }
    }
}
