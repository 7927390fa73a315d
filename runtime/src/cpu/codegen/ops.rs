//! Expressions: the one match over IR operations, each lowered as
//! `salt_compiler::ir::scalar` defines it (elementary functions through
//! the interpreter's own [`super::externs`]), arrays, tables, textures and
//! helper calls.

use super::*;

impl<'a, 'f> Gen<'a, 'f> {
    pub(super) fn expr(&mut self, h: Handle<Expression>) -> Res<Vec<Value>> {
        let k = self.k;
        let e = &k.exprs()[h];
        let w = e.ty.width();
        Ok(match &e.expr {
            Expr::Float(v) => {
                self.float_constants.insert(h.index(), vec![*v as f32]);
                vec![self.fconst(*v as f32)]
            }
            Expr::Int(v) => {
                self.int_constants.insert(h.index(), i64::from(*v));
                vec![self.iconst(i64::from(*v))]
            }
            Expr::Str(v) => vec![self.iconst(i64::from(*v))],
            Expr::Bool(v) => vec![self.bconst(*v)],
            Expr::Compose(cs) => {
                let mut out = Vec::with_capacity(cs.len());
                for c in cs {
                    out.push(self.get1(*c)?);
                }
                let constants: Option<Vec<f32>> = cs
                    .iter()
                    .map(|c| self.float_constants.get(&c.index()).map(|v| v[0]))
                    .collect();
                if let Some(c) = constants {
                    self.float_constants.insert(h.index(), c);
                }
                out
            }
            Expr::Splat(a, ty) => {
                let x = self.get1(*a)?;
                if let (Some(c), false) = (self.float_constants.get(&a.index()), *ty == Ty::Mat4) {
                    let c = vec![c[0]; w];
                    self.float_constants.insert(h.index(), c);
                }
                if *ty == Ty::Mat4 {
                    let z = self.fconst(0.0);
                    (0..16).map(|c| if c % 5 == 0 { x } else { z }).collect()
                } else {
                    vec![x; w]
                }
            }
            Expr::Extract(a, c) => vec![self.get(*a)?[*c as usize]],
            Expr::Input(idx) => self.input(*idx as usize, e.ty)?,
            Expr::Load(l) => {
                let vars = self.scalars[l.index()].clone();
                vars.into_iter().map(|v| self.b.use_var(v)).collect()
            }
            Expr::LoadElem(l, idx) if self.four() => {
                let ix = self.get1(*idx)?;
                let ty = clif(e.ty);
                let word = if ty == types::I8 { types::I32 } else { ty };
                let mut out: Vec<Value> = Vec::with_capacity(w);
                for lane in 0..4u8 {
                    let i = self.b.ins().extractlane(ix, lane);
                    let addr = self.element_lane(*l, i, lane)?;
                    for c in 0..w {
                        let x = self.load_scalar(word, addr, 16 * c as i32);
                        if lane == 0 {
                            let vty = word.by(4).expect("a lane type");
                            out.push(self.b.ins().splat(vty, x));
                        } else {
                            out[c] = self.b.ins().insertlane(out[c], x, lane);
                        }
                    }
                }
                out
            }
            Expr::LoadElem(l, idx) => {
                let addr = self.element(*l, *idx)?;
                (0..w)
                    .map(|c| self.load_word(e.ty, addr, 4 * c as i32))
                    .collect()
            }
            Expr::Unary(op, a) => {
                let x = self.get(*a)?;
                match (op, k.exprs()[*a].ty) {
                    (UnaryOp::Neg, Ty::Int) => vec![self.b.ins().ineg(x[0])],
                    (UnaryOp::Neg, _) => x.into_iter().map(|v| self.fneg(v)).collect(),
                    (UnaryOp::Not, _) => vec![self.not(x[0])],
                }
            }
            Expr::Binary(BinaryOp::FlipSign, x, s) => vec![self.flip_sign(*x, *s)?],
            Expr::Binary(op @ (BinaryOp::Shr | BinaryOp::Shl), a, b)
                if self.four()
                    && !self.int_constants.contains_key(&b.index())
                    && self.bounds[b.index()].is_some_and(|(lo, hi)| lo >= 1 && hi <= 31) =>
            {
                // A per-lane amount known to be in 1..=31: no wrap, no 0.
                let (x, y) = (self.get1(*a)?, self.get1(*b)?);
                vec![self.shift_by_lanes(x, y, *op == BinaryOp::Shr, true)]
            }
            Expr::Binary(op, a, b) => {
                if let (BinaryOp::Div | BinaryOp::Mod, Some((d, how))) =
                    (op, self.bounded_division(*a, *b))
                {
                    let x = self.get1(*a)?;
                    let modulo = *op == BinaryOp::Mod;
                    return Ok(vec![self.int_div_mod_bounded(x, d, how, modulo)]);
                }
                let (x, y) = (self.get(*a)?, self.get(*b)?);
                let amount = self.int_constants.get(&b.index()).copied();
                self.binary(*op, k.exprs()[*a].ty, x, y, w, amount)?
            }
            Expr::Select {
                cond,
                accept,
                reject,
            } => {
                let (x, y) = (self.get(*accept)?, self.get(*reject)?);
                if let Some(w) = self.sign_condition(*cond).filter(|_| self.x86()) {
                    let w = self.get1(w)?;
                    return Ok(x
                        .into_iter()
                        .zip(y)
                        .map(|(x, y)| self.select_by_sign_x86_lanes(w, x, y))
                        .collect());
                }
                let c = self.get1(*cond)?;
                x.into_iter()
                    .zip(y)
                    .map(|(x, y)| self.select(c, x, y))
                    .collect()
            }
            Expr::Math(f, args) => {
                if let Some(c) = self.math_of_constants(*f, args, w) {
                    let out = c.iter().map(|x| self.fconst(*x)).collect();
                    self.float_constants.insert(h.index(), c);
                    return Ok(out);
                }
                let vs = args.iter().map(|a| self.get(*a)).collect::<Res<Vec<_>>>()?;
                self.math(*f, &vs, w)?
            }
            Expr::Convert(a, to) => {
                let x = self.get1(*a)?;
                match (k.exprs()[*a].ty, to) {
                    (Ty::Int, _) => {
                        let f = self.ty(Ty::Float);
                        vec![self.b.ins().fcvt_from_sint(f, x)]
                    }
                    (Ty::Bool, _) => vec![self.bool_to_float(x)],
                    (_, Ty::Int) => vec![self.float_to_int(x)],
                    (from, to) => return err(format!("conversion of {from:?} to {to:?}")),
                }
            }
            Expr::Call(f, args) => self.call(*f as usize, args, e.ty)?,
            Expr::Table(t, idx) => {
                let base = self.table_base(*t as usize)?;
                let ix = self.get1(*idx)?;
                if self.four() && (base.len as u64).is_power_of_two() {
                    vec![self.table_gather(base, ix)]
                } else {
                    self.per_lane(&[ix], 1, |g, ix| Ok(vec![g.table_read(base, ix[0])]))?
                }
            }
            Expr::NoiseTexel { texture, x, y } => {
                let (x, y) = (self.get1(*x)?, self.get1(*y)?);
                self.per_lane(&[x, y], 3, |g, xy| {
                    g.texel_call("salt_cpu_noise_texel", *texture, types::I32, xy[0], xy[1])
                })?
            }
            Expr::NoiseSample { texture, x, y } => {
                let (x, y) = (self.get1(*x)?, self.get1(*y)?);
                self.per_lane(&[x, y], 3, |g, xy| {
                    g.texel_call("salt_cpu_noise_sample", *texture, types::F32, xy[0], xy[1])
                })?
            }
            Expr::PointId => vec![self.point_id],
            Expr::ImageSize { file, axis } => {
                let slot = self.unit.image_slot(&k.strings()[*file as usize]);
                let ptr = self.ptr();
                let slot = self.b.ins().iconst(types::I32, i64::from(slot));
                let axis = self.b.ins().iconst(types::I32, i64::from(*axis));
                let env = self.env;
                let size = self
                    .call_import(
                        "salt_cpu_image_size",
                        &[ptr, types::I32, types::I32],
                        Some(types::I32),
                        &[env, slot, axis],
                    )?
                    .expect("a result");
                vec![if self.four() {
                    self.b.ins().splat(types::I32X4, size)
                } else {
                    size
                }]
            }
            Expr::ImageTexel {
                file,
                channels,
                channel,
                x,
                y,
            } => {
                let slot = self.unit.image_slot(&k.strings()[*file as usize]);
                let (ch, x, y) = (self.get1(*channel)?, self.get1(*x)?, self.get1(*y)?);
                let n = u32::from(*channels);
                self.per_lane(&[ch, x, y], n as usize, |g, a| {
                    let out = g.scratch(n);
                    let ptr = g.ptr();
                    let addr = g.b.ins().stack_addr(ptr, out, 0);
                    let slot = g.b.ins().iconst(types::I32, i64::from(slot));
                    let nv = g.b.ins().iconst(types::I32, i64::from(n));
                    let env = g.env;
                    let i32t = types::I32;
                    g.call_import(
                        "salt_cpu_image_texel",
                        &[ptr, i32t, i32t, i32t, i32t, i32t, ptr],
                        None,
                        &[env, slot, nv, a[0], a[1], a[2], addr],
                    )?;
                    Ok((0..n)
                        .map(|c| g.load_scalar(types::F32, addr, 4 * c as i32))
                        .collect())
                })?
            }
            Expr::SceneWords { at, width } => {
                let at = self.get1(*at)?;
                let n = usize::from(*width);
                self.per_lane(&[at], n, |g, a| Ok(g.scene_words(a[0], n)))?
            }
            Expr::Format { format, args } => {
                let mut shapes = Vec::new();
                let mut words = Vec::new();
                for a in args {
                    let ty = k.exprs()[*a].ty;
                    shapes.push(match ty {
                        Ty::Str => None,
                        Ty::Int => Some(0),
                        Ty::Bool => return err("a `format` of a boolean"),
                        Ty::Float | Ty::Vec3 | Ty::Mat4 => Some(ty.width()),
                    });
                    words.extend(self.get(*a)?);
                }
                let slot = self.unit.format_slot(super::FormatCall {
                    format: k.strings()[*format as usize].clone(),
                    args: shapes,
                    span: k.exprs().span(h),
                });
                self.per_lane(&words, 1, |g, a| {
                    let buf = g.scratch(a.len().max(1) as u32);
                    let ptr = g.ptr();
                    let addr = g.b.ins().stack_addr(ptr, buf, 0);
                    for (j, v) in a.iter().enumerate() {
                        g.b.ins()
                            .store(MemFlagsData::trusted(), *v, addr, 4 * j as i32);
                    }
                    let slot = g.b.ins().iconst(types::I32, i64::from(slot));
                    let env = g.env;
                    let i32t = types::I32;
                    let id = g
                        .call_import(
                            "salt_cpu_format",
                            &[ptr, i32t, ptr],
                            Some(i32t),
                            &[env, slot, addr],
                        )?
                        .expect("a result");
                    Ok(vec![id])
                })?
            }
            Expr::Deriv { .. } => {
                return err("a `Deriv` reached the backend (ir::deriv removes them)")
            }
        })
    }

    /// [`BinaryOp::FlipSign`]: `x ^ (s & 0x8000_0000)` on the bits (the
    /// mask left out where `s` is a shift left by 31, whose other bits
    /// are zero).
    pub(super) fn flip_sign(&mut self, x: Handle<Expression>, s: Handle<Expression>) -> Res<Value> {
        let (float, int) = if self.four() {
            (types::F32X4, types::I32X4)
        } else {
            (types::F32, types::I32)
        };
        let only_sign = match self.k.exprs()[s].expr {
            Expr::Binary(BinaryOp::Shl, _, k) => self.int_constants.get(&k.index()) == Some(&31),
            _ => false,
        };
        let (x, mut signs) = (self.get1(x)?, self.get1(s)?);
        if !only_sign {
            let sign = self.iconst(i64::from(i32::MIN));
            signs = self.b.ins().band(signs, sign);
        }
        let bits = self.b.ins().bitcast(int, MemFlagsData::new(), x);
        let flipped = self.b.ins().bxor(bits, signs);
        Ok(self.b.ins().bitcast(float, MemFlagsData::new(), flipped))
    }

    /// `-x`: in four-lane mode an `xor` with the sign bits from the
    /// constant pool (Cranelift's vector `fneg` builds them in two
    /// instructions each time).
    pub(super) fn fneg(&mut self, x: Value) -> Value {
        if !self.four() {
            return self.b.ins().fneg(x);
        }
        let signs = self.lane_constant(types::F32X4, (-0.0f32).to_bits());
        self.b.ins().bxor(x, signs)
    }

    /// Array `local`'s stack slot, its length and its elements' width.
    fn array_slot(
        &self,
        local: Handle<salt_compiler::ir::Local>,
    ) -> Res<(cranelift_codegen::ir::StackSlot, i64, i64)> {
        let l = &self.k.locals()[local];
        let Some(slot) = self.arrays[local.index()] else {
            return err(format!("`{}` is not an array", l.name));
        };
        Ok((slot, i64::from(l.len.unwrap_or(1)), l.ty.width() as i64))
    }

    /// The address of element `index` (clamped) of array `local`.
    pub(super) fn element(
        &mut self,
        local: Handle<salt_compiler::ir::Local>,
        index: Handle<Expression>,
    ) -> Res<Value> {
        let (slot, len, w) = self.array_slot(local)?;
        let i = self.get1(index)?;
        let i = self.clamp_int(i, 0, len - 1);
        let i = self.b.ins().sextend(types::I64, i);
        let off = self.b.ins().imul_imm_s(i, 4 * w);
        let ptr = self.ptr();
        let base = self.b.ins().stack_addr(ptr, slot, 0);
        Ok(self.b.ins().iadd(base, off))
    }

    /// Four-lane mode: the address of lane `lane` of element `i` (a scalar,
    /// clamped) of array `local`, whose element c of component k of lane
    /// l is at `((c * width + k) * 4 + l) * 4`.
    pub(super) fn element_lane(
        &mut self,
        local: Handle<salt_compiler::ir::Local>,
        i: Value,
        lane: u8,
    ) -> Res<Value> {
        let (slot, len, w) = self.array_slot(local)?;
        let i = self.clamp_int(i, 0, len - 1);
        let i = self.b.ins().sextend(types::I64, i);
        let off = self.b.ins().imul_imm_s(i, 16 * w);
        let off = self.b.ins().iadd_imm_s(off, 4 * i64::from(lane));
        let ptr = self.ptr();
        let base = self.b.ins().stack_addr(ptr, slot, 0);
        Ok(self.b.ins().iadd(base, off))
    }

    pub(super) fn clamp_int(&mut self, i: Value, lo: i64, hi: i64) -> Value {
        let lo_v = self.b.ins().iconst(types::I32, lo);
        let hi_v = self.b.ins().iconst(types::I32, hi);
        let below = self.b.ins().icmp(IntCC::SignedLessThan, i, lo_v);
        let i = self.b.ins().select(below, lo_v, i);
        let above = self.b.ins().icmp(IntCC::SignedGreaterThan, i, hi_v);
        self.b.ins().select(above, hi_v, i)
    }

    pub(super) fn texel_call(
        &mut self,
        name: &'static str,
        texture: u32,
        coord: Type,
        x: Value,
        y: Value,
    ) -> Res<Vec<Value>> {
        let out = self.scratch(3);
        let ptr = self.ptr();
        let addr = self.b.ins().stack_addr(ptr, out, 0);
        let t = self.b.ins().iconst(types::I32, i64::from(texture));
        let env = self.env;
        self.call_import(
            name,
            &[ptr, types::I32, coord, coord, ptr],
            None,
            &[env, t, x, y, addr],
        )?;
        Ok((0..3)
            .map(|c| self.load_scalar(types::F32, addr, 4 * c))
            .collect())
    }

    pub(super) fn call(
        &mut self,
        f: usize,
        args: &[Handle<Expression>],
        ty: Ty,
    ) -> Res<Vec<Value>> {
        let Some(id) = self.helpers.get(f).copied() else {
            return err(format!("no function {f}"));
        };
        let r = self.func_ref(id);
        let bytes = self.word_bytes();
        let out = self.scratch(ty.width() as u32 * bytes as u32 / 4);
        let ptr = self.ptr();
        let addr = self.b.ins().stack_addr(ptr, out, 0);
        let mut vals = vec![self.frame, self.point_id, addr];
        for a in args {
            vals.extend(self.get(*a)?);
        }
        let call = self.b.ins().call(r, &vals);
        let status = self.b.inst_results(call)[0];
        self.propagate(status);
        Ok((0..ty.width())
            .map(|c| self.load_word(ty, addr, bytes * c as i32))
            .collect())
    }

    /// Table `t` of this body, copied once to a stable address.
    pub(super) fn table_base(&mut self, t: usize) -> Res<TableRef> {
        if let Some(r) = self.table_refs.get(&t) {
            return Ok(*r);
        }
        let Some(table) = self.k.tables().get(t) else {
            return err(format!("no table {t}"));
        };
        let words: Box<[u32]> = table
            .data
            .iter()
            .map(|v| {
                if table.ty == Ty::Int {
                    *v as i32 as u32
                } else {
                    (*v as f32).to_bits()
                }
            })
            .collect();
        if words.is_empty() {
            return err(format!("table `{}` is empty", table.name));
        }
        let r = TableRef {
            address: words.as_ptr() as i64,
            len: words.len() as i64,
            ty: if table.ty == Ty::Int {
                types::I32
            } else {
                types::F32
            },
        };
        self.unit.tables.push(words);
        self.table_refs.insert(t, r);
        Ok(r)
    }

    /// Four-lane `table[ix]` for a table of 2^n entries: the indices
    /// wrapped in one vector, taken out two at a time as 64-bit halves,
    /// and each lane's load (scaled by the addressing mode) put straight
    /// into its lane.
    pub(super) fn table_gather(&mut self, table: TableRef, ix: Value) -> Value {
        let little = MemFlagsData::new().with_endianness(Endianness::Little);
        let wrap = self.iconst(table.len - 1);
        let wrapped = self.b.ins().band(ix, wrap);
        let pairs = self.b.ins().bitcast(types::I64X2, little, wrapped);
        let ptr = self.ptr();
        let base = self.b.ins().iconst(ptr, table.address);
        let flags = MemFlagsData::trusted().with_readonly();
        let mut out = None;
        for lane in 0..4u8 {
            let pair = self.b.ins().extractlane(pairs, lane / 2);
            let offset = if lane % 2 == 0 {
                let low = self.b.ins().ireduce(types::I32, pair);
                self.b.ins().uextend(types::I64, low)
            } else {
                self.b.ins().ushr_imm_s(pair, 32)
            };
            let offset = self.b.ins().ishl_imm_s(offset, 2);
            let at = self.b.ins().iadd(base, offset);
            let x = self.b.ins().load(table.ty, flags, at, 0);
            out = Some(match out {
                None => {
                    let ty = table.ty.by(4).expect("a lane type");
                    self.b.ins().scalar_to_vector(ty, x)
                }
                Some(v) => self.b.ins().insertlane(v, x, lane),
            });
        }
        out.expect("four lanes")
    }

    /// Words `at .. at + n` of the frame's ray scene for a scalar index,
    /// read in place; 0 outside the scene (an index out of range reads
    /// word 0, which always exists, and is replaced by 0).
    pub(super) fn scene_words(&mut self, at: Value, n: usize) -> Vec<Value> {
        let ptr = self.ptr();
        let fl = MemFlagsData::trusted();
        let base = self.b.ins().load(ptr, fl, self.frame, frame::RAYS);
        let len = self
            .b
            .ins()
            .load(types::I64, fl, self.frame, frame::RAYS_LEN);
        let at = self.b.ins().sextend(types::I64, at);
        let zero_i = self.b.ins().iconst(types::I64, 0);
        let zero_f = self.b.ins().f32const(0.0);
        (0..n as i64)
            .map(|c| {
                let i = self.b.ins().iadd_imm_s(at, c);
                // Unsigned: a negative index is past the end too.
                let inside = self.b.ins().icmp(IntCC::UnsignedLessThan, i, len);
                let safe = self.b.ins().select(inside, i, zero_i);
                let off = self.b.ins().imul_imm_s(safe, 4);
                let addr = self.b.ins().iadd(base, off);
                let word = self.b.ins().load(types::F32, fl.with_readonly(), addr, 0);
                self.b.ins().select(inside, word, zero_f)
            })
            .collect()
    }

    /// `table[ix]` for a scalar index, wrapped into the table.
    pub(super) fn table_read(&mut self, table: TableRef, ix: Value) -> Value {
        let len = table.len;
        let wrapped = if (len as u64).is_power_of_two() {
            self.b.ins().band_imm_s(ix, len - 1)
        } else {
            let r = self.b.ins().srem_imm_s(ix, len);
            let neg = self.b.ins().icmp_imm_s(IntCC::SignedLessThan, r, 0);
            let up = self.b.ins().iadd_imm_s(r, len);
            self.b.ins().select(neg, up, r)
        };
        let ptr = self.ptr();
        let wrapped = self.b.ins().uextend(types::I64, wrapped);
        let off = self.b.ins().imul_imm_s(wrapped, 4);
        let base = self.b.ins().iconst(ptr, table.address);
        let at = self.b.ins().iadd(base, off);
        self.b
            .ins()
            .load(table.ty, MemFlagsData::trusted().with_readonly(), at, 0)
    }

    pub(super) fn binary(
        &mut self,
        op: BinaryOp,
        ta: Ty,
        x: Vec<Value>,
        y: Vec<Value>,
        w: usize,
        constant_b: Option<i64>,
    ) -> Res<Vec<Value>> {
        use BinaryOp::*;
        // A string is its interned id, an integer (only `==` and `!=`
        // take strings).
        if matches!(ta, Ty::Int | Ty::Str) {
            let (a, b) = (x[0], y[0]);
            let shift = |g: &mut Self, a: Value, b: Value| {
                if op == Shr {
                    g.b.ins().ushr(a, b)
                } else {
                    g.b.ins().ishl(a, b)
                }
            };
            let v = match op {
                Add => self.b.ins().iadd(a, b),
                Sub => self.b.ins().isub(a, b),
                Mul => self.b.ins().imul(a, b),
                // No vector division: lane by lane; by a positive constant
                // without the guards (Cranelift divides by multiplying).
                Div | Mod => {
                    return match constant_b.filter(|d| *d > 0) {
                        Some(d) if self.four() => match i32::try_from(d) {
                            Ok(d) => Ok(vec![self.int_div_mod_by_lanes(a, d, op == Mod)]),
                            Err(_) => err(format!("an integer divisor {d}")),
                        },
                        Some(d) => self.per_lane(&[a], 1, |g, v| {
                            Ok(vec![g.int_div_mod_by(v[0], d, op == Mod)])
                        }),
                        None => self.per_lane(&[a, b], 1, |g, v| {
                            Ok(vec![g.int_div_mod(v[0], v[1], op == Mod)])
                        }),
                    }
                }
                BitAnd => self.b.ins().band(a, b),
                BitXor => self.b.ins().bxor(a, b),
                // Vector shifts take one amount for every lane: a constant
                // one directly, per-lane amounts as multiplications.
                Shr | Shl => match (self.four(), constant_b) {
                    (false, _) => shift(self, a, b),
                    (true, Some(amount)) => {
                        let amount = self.b.ins().iconst(types::I32, amount);
                        shift(self, a, amount)
                    }
                    (true, None) => self.shift_by_lanes(a, b, op == Shr, false),
                },
                Eq => self.b.ins().icmp(IntCC::Equal, a, b),
                Ne => self.b.ins().icmp(IntCC::NotEqual, a, b),
                Lt => self.b.ins().icmp(IntCC::SignedLessThan, a, b),
                Le => self.b.ins().icmp(IntCC::SignedLessThanOrEqual, a, b),
                Gt => self.b.ins().icmp(IntCC::SignedGreaterThan, a, b),
                Ge => self.b.ins().icmp(IntCC::SignedGreaterThanOrEqual, a, b),
                And | Or => return err("a logical operator on integers"),
                FlipSign => return err("a sign flip of an integer"),
            };
            return Ok(vec![v]);
        }
        if ta == Ty::Bool {
            let (a, b) = (x[0], y[0]);
            let ins = self.b.ins();
            return Ok(vec![match op {
                And => ins.band(a, b),
                Or => ins.bor(a, b),
                Eq => ins.icmp(IntCC::Equal, a, b),
                Ne => ins.icmp(IntCC::NotEqual, a, b),
                Add | Sub | Mul | Div | Mod | Lt | Le | Gt | Ge | BitAnd | BitXor | Shr | Shl
                | FlipSign => return err(format!("{op:?} on booleans")),
            }]);
        }
        if matches!(op, Eq | Ne) && x.len() > 1 {
            // All components equal (Eq) or any differs (Ne).
            let mut all = self.b.ins().fcmp(FloatCC::Equal, x[0], y[0]);
            for c in 1..x.len() {
                let e = self.b.ins().fcmp(FloatCC::Equal, x[c], y[c]);
                all = self.b.ins().band(all, e);
            }
            return Ok(vec![if op == Eq { all } else { self.not(all) }]);
        }
        let comps = w.max(x.len()).max(y.len());
        let pick = |v: &[Value], c: usize| if v.len() == 1 { v[0] } else { v[c] };
        let mut out = Vec::with_capacity(comps);
        for c in 0..comps {
            let (a, b) = (pick(&x, c), pick(&y, c));
            let ins = self.b.ins();
            out.push(match op {
                Add => ins.fadd(a, b),
                Sub => ins.fsub(a, b),
                Mul => ins.fmul(a, b),
                Div => ins.fdiv(a, b),
                Mod => {
                    // a - b * floor(a / b)
                    let q = ins.fdiv(a, b);
                    let f = self.b.ins().floor(q);
                    let m = self.b.ins().fmul(b, f);
                    self.b.ins().fsub(a, m)
                }
                Eq => ins.fcmp(FloatCC::Equal, a, b),
                Ne => ins.fcmp(FloatCC::NotEqual, a, b),
                Lt => ins.fcmp(FloatCC::LessThan, a, b),
                Le => ins.fcmp(FloatCC::LessThanOrEqual, a, b),
                Gt => ins.fcmp(FloatCC::GreaterThan, a, b),
                Ge => ins.fcmp(FloatCC::GreaterThanOrEqual, a, b),
                And | Or | BitAnd | BitXor | Shr | Shl => return err(format!("{op:?} on reals")),
                FlipSign => return err("FlipSign reached the component-wise operations"),
            });
        }
        Ok(out)
    }

    /// `op` on each component of `a`.
    pub(super) fn each(
        &mut self,
        a: &[Value],
        op: impl Fn(&mut FunctionBuilder<'f>, Value) -> Value,
    ) -> Vec<Value> {
        a.iter().map(|v| op(&mut self.b, *v)).collect()
    }

    /// An elementary function that compiles to a call, of constant
    /// arguments, evaluated now by the function the code would call (so
    /// with the same bits): the optimizer leaves `cos(pi / 2)` to the
    /// backends, since f32 and f64 round it differently, and a light's
    /// cone test would otherwise call `cos` at every point.
    pub(super) fn math_of_constants(
        &self,
        f: MathFn,
        args: &[Handle<Expression>],
        w: usize,
    ) -> Option<Vec<f32>> {
        let constants: Vec<&Vec<f32>> = args
            .iter()
            .map(|a| self.float_constants.get(&a.index()))
            .collect::<Option<_>>()?;
        let function = externs::math_extern(f)?;
        (0..w)
            .map(|c| {
                let a: Vec<f32> = constants.iter().map(|v| v[c]).collect();
                function.eval(&a)
            })
            .collect()
    }

    pub(super) fn math(&mut self, f: MathFn, args: &[Vec<Value>], w: usize) -> Res<Vec<Value>> {
        use MathFn::*;
        if let Some(function) = externs::math_extern(f) {
            let (name, params) = (function.name, vec![types::F32; function.arity()]);
            let mut out = Vec::with_capacity(w);
            for c in 0..w {
                let a: Vec<Value> = args.iter().map(|v| v[c]).collect();
                let r = self.per_lane(&a, 1, |g, a| {
                    let r = g.call_import(name, &params, Some(types::F32), a)?;
                    Ok(vec![r.expect("a result")])
                })?;
                out.push(r[0]);
            }
            return Ok(out);
        }
        let dot = |g: &mut Self, x: &[Value], y: &[Value]| {
            let a = g.b.ins().fmul(x[0], y[0]);
            let b = g.b.ins().fmul(x[1], y[1]);
            let c = g.b.ins().fmul(x[2], y[2]);
            let s = g.b.ins().fadd(a, b);
            g.b.ins().fadd(s, c)
        };
        Ok(match f {
            Dot => vec![dot(self, &args[0], &args[1])],
            Length => {
                let d = dot(self, &args[0], &args[0]);
                vec![self.b.ins().sqrt(d)]
            }
            Cross => {
                let (x, y) = (&args[0], &args[1]);
                let mut out = Vec::with_capacity(3);
                for (i, j) in [(1, 2), (2, 0), (0, 1)] {
                    let p = self.b.ins().fmul(x[i], y[j]);
                    let q = self.b.ins().fmul(x[j], y[i]);
                    out.push(self.b.ins().fsub(p, q));
                }
                out
            }
            Sqrt => self.each(&args[0], |b, a| b.ins().sqrt(a)),
            Abs => self.each(&args[0], |b, a| b.ins().fabs(a)),
            Floor => self.each(&args[0], |b, a| b.ins().floor(a)),
            Ceil => self.each(&args[0], |b, a| b.ins().ceil(a)),
            Trunc => self.each(&args[0], |b, a| b.ins().trunc(a)),
            // `vfmadd` where the CPU has FMA, otherwise Cranelift calls
            // libm's `fmaf` per lane: rounded once either way.
            Fma => (0..w)
                .map(|c| self.b.ins().fma(args[0][c], args[1][c], args[2][c]))
                .collect(),
            Min | Max => {
                // `if b < a { b } else { a }` (`>` for max).
                let cc = if f == Min {
                    FloatCC::LessThan
                } else {
                    FloatCC::GreaterThan
                };
                (0..w)
                    .map(|c| {
                        let (a, b) = (args[0][c], args[1][c]);
                        let t = self.b.ins().fcmp(cc, b, a);
                        self.select(t, b, a)
                    })
                    .collect()
            }
            Sin | Cos | Tan | Asin | Acos | Atan | Atan2 | Pow | Exp | Log => {
                return err(format!("{} has no native symbol", f.name()))
            }
        })
    }

    /// [`salt_compiler::ir::float_to_int`]: truncation, saturating to
    /// [-2^31, INT_CONVERSION_MAX], NaN to 0.
    pub(super) fn float_to_int(&mut self, x: Value) -> Value {
        if self.four() && self.x86() {
            return self.float_to_int_x86_lanes(x);
        }
        let max = self.fconst(INT_CONVERSION_MAX as f32);
        let above = self.b.ins().fcmp(FloatCC::GreaterThan, x, max);
        let x = self.select(above, max, x);
        let ity = self.ty(Ty::Int);
        self.b.ins().fcvt_to_sint_sat(ity, x)
    }
}
