//! SIMD helpers of the four-lane code: lane constants and selects, lane
//! masks, work done lane by lane, and the x86 instructions Cranelift has
//! no portable form of (each with its portable path beside it).

use super::*;

impl<'a, 'f> Gen<'a, 'f> {
    /// A four-lane vector of `ty` with `bits` in every lane, from the
    /// constant pool.
    pub(super) fn lane_constant(&mut self, ty: Type, bits: u32) -> Value {
        let lanes: Vec<u8> = (0..4).flat_map(|_| bits.to_le_bytes()).collect();
        let lanes = self.b.func.dfg.constants.insert(ConstantData::from(lanes));
        self.b.ins().vconst(ty, lanes)
    }

    /// `c ? x : y` for a boolean `c` of this mode.
    pub(super) fn select(&mut self, c: Value, x: Value, y: Value) -> Value {
        if !self.four() {
            return self.b.ins().select(c, x, y);
        }
        // On the integer lanes, so that a condition straight from a
        // comparison becomes one blend instruction (Cranelift blends only
        // for a select whose mask it can see is a comparison's).
        self.on_int_lanes(x, y, |g, x, y| g.b.ins().bitselect(c, x, y))
    }

    /// `blend(x, y)` computed on `x` and `y` as `i32x4` (bit casts there
    /// and back for floats).
    pub(super) fn on_int_lanes(
        &mut self,
        x: Value,
        y: Value,
        blend: impl FnOnce(&mut Self, Value, Value) -> Value,
    ) -> Value {
        let ty = self.b.func.dfg.value_type(x);
        if ty == types::I32X4 {
            return blend(self, x, y);
        }
        let x = self.b.ins().bitcast(types::I32X4, MemFlagsData::new(), x);
        let y = self.b.ins().bitcast(types::I32X4, MemFlagsData::new(), y);
        let v = blend(self, x, y);
        self.b.ins().bitcast(ty, MemFlagsData::new(), v)
    }

    /// In four-lane mode, `w` where `cond` is `w < 0` for an integer `w`:
    /// a select on it needs no comparison on x86, whose `blendvps` takes
    /// each lane's choice from its sign bit (the edge gradients' `a is x`
    /// test; `tests/ir/select_by_sign.ir`).
    pub(super) fn sign_condition(&self, cond: Handle<Expression>) -> Option<Handle<Expression>> {
        match self.k.exprs()[cond].expr {
            Expr::Binary(BinaryOp::Lt, w, zero)
                if self.four()
                    && self.k.exprs()[w].ty == Ty::Int
                    && self.int_constants.get(&zero.index()) == Some(&0) =>
            {
                Some(w)
            }
            _ => None,
        }
    }

    /// `w < 0 ? x : y` lane by lane, by `blendvps` on `w`'s sign bits.
    pub(super) fn select_by_sign_x86_lanes(&mut self, w: Value, x: Value, y: Value) -> Value {
        self.on_int_lanes(x, y, |g, x, y| g.b.ins().blendv(w, x, y))
    }

    /// Four-lane mode: a mask variable of every lane, set for this pass.
    pub(super) fn start_mask(&mut self) {
        if self.four() {
            let var = *self
                .mask
                .get_or_insert_with(|| self.b.declare_var(types::I32X4));
            let all = self.iconst(-1);
            self.b.def_var(var, all);
            self.all_lanes = true;
        }
    }

    /// The current lanes (four-lane mode).
    pub(super) fn lanes_now(&mut self) -> Res<Value> {
        match self.mask {
            Some(m) => Ok(self.b.use_var(m)),
            None => err("a lane mask outside four-lane code"),
        }
    }

    pub(super) fn set_lanes(&mut self, v: Value) -> Res<()> {
        self.all_lanes = false;
        match self.mask {
            Some(m) => {
                self.b.def_var(m, v);
                Ok(())
            }
            None => err("a lane mask outside four-lane code"),
        }
    }

    pub(super) fn not(&mut self, b: Value) -> Value {
        if self.four() {
            self.b.ins().bnot(b)
        } else {
            self.b.ins().bxor_imm_s(b, 1)
        }
    }

    /// Runs `f` on each lane's scalars of `args` (four-lane mode) and
    /// gathers its `results` scalar results into vectors; in one-lane
    /// mode, `f` on the values themselves.
    pub(super) fn per_lane(
        &mut self,
        args: &[Value],
        results: usize,
        mut f: impl FnMut(&mut Self, &[Value]) -> Res<Vec<Value>>,
    ) -> Res<Vec<Value>> {
        if !self.four() {
            return f(self, args);
        }
        let mut out: Vec<Value> = Vec::with_capacity(results);
        for lane in 0..4u8 {
            let scalars: Vec<Value> = args
                .iter()
                .map(|a| self.b.ins().extractlane(*a, lane))
                .collect();
            let r = f(self, &scalars)?;
            for (i, x) in r.into_iter().enumerate().take(results) {
                if lane == 0 {
                    let ty = self.b.func.dfg.value_type(x).by(4).expect("a lane type");
                    out.push(self.b.ins().scalar_to_vector(ty, x));
                } else {
                    out[i] = self.b.ins().insertlane(out[i], x, lane);
                }
            }
        }
        Ok(out)
    }

    /// Four-lane [`Gen::float_to_int`] in the four instructions x86 needs
    /// (Cranelift's saturating conversion takes a dozen): `minps` clamps
    /// above, keeping NaN; the raw truncation gives `i32::MIN` below
    /// -2^31, at -inf and at NaN; NaN lanes are then masked to 0.
    pub(super) fn float_to_int_x86_lanes(&mut self, x: Value) -> Value {
        let max = self.fconst(INT_CONVERSION_MAX as f32);
        // `max < x ? max : x`, the form Cranelift lowers to `minps`.
        let above = self.b.ins().fcmp(FloatCC::LessThan, max, x);
        let above = self
            .b
            .ins()
            .bitcast(types::F32X4, MemFlagsData::new(), above);
        let clamped = self.b.ins().bitselect(above, max, x);
        let truncated = self.b.ins().x86_cvtt2dq(types::I32X4, clamped);
        let ordered = self.b.ins().fcmp(FloatCC::Equal, x, x);
        self.b.ins().band(truncated, ordered)
    }

    /// The 32-bit lanes `lanes` (0-3 of `a`, 4-7 of `b`) as an i32x4.
    pub(super) fn shuffle_lanes(&mut self, a: Value, b: Value, lanes: [u8; 4]) -> Value {
        let little = MemFlagsData::new().with_endianness(Endianness::Little);
        let bytes: Vec<u8> = lanes
            .iter()
            .flat_map(|l| (0..4).map(move |i| l * 4 + i))
            .collect();
        let mask = self.b.func.dfg.immediates.push(ConstantData::from(bytes));
        let a = self.b.ins().bitcast(types::I8X16, little, a);
        let b = self.b.ins().bitcast(types::I8X16, little, b);
        let s = self.b.ins().shuffle(a, b, mask);
        self.b.ins().bitcast(types::I32X4, little, s)
    }

    /// The high 32 bits of each lane's signed 64-bit product `a * m`.
    pub(super) fn mul_high(&mut self, a: Value, m: i32) -> Value {
        // A vector constant, not a splat: Cranelift folds the widening of
        // a splat, and the widened product then misses `pmuldq`.
        let m = self.lane_constant(types::I32X4, m as u32);
        let (a_low, m_low) = (self.b.ins().swiden_low(a), self.b.ins().swiden_low(m));
        let low = self.b.ins().imul(a_low, m_low);
        let (a_high, m_high) = (self.b.ins().swiden_high(a), self.b.ins().swiden_high(m));
        let high = self.b.ins().imul(a_high, m_high);
        self.shuffle_lanes(low, high, [1, 3, 5, 7])
    }

    /// `a >> b` (logical) or `a << b` with an amount per lane, taken mod
    /// 32 (SSE has no per-lane shift): `a << k` is `a * 2^k`, and `a >> k`
    /// the high word of the unsigned product `a * 2^(32 - k)` (k = 0
    /// keeps `a`). The powers of two are built as floats from their
    /// exponent and converted: 2^31 converts to `0x8000_0000`, the
    /// conversion's out-of-range value, which is 2^31 as an unsigned word.
    /// `in_range`: every amount is known to be in 1..=31 (PCG's `(state
    /// >> 28) + 4`), so neither the mod 32 nor the k = 0 case is needed.
    pub(super) fn shift_by_lanes(
        &mut self,
        a: Value,
        b: Value,
        right: bool,
        in_range: bool,
    ) -> Value {
        if !self.x86() {
            return self.shift_by_lanes_portable(a, b, right);
        }
        let k = if in_range {
            b
        } else {
            let low_bits = self.lane_constant(types::I32X4, 31);
            self.b.ins().band(b, low_bits)
        };
        let exponent = if right {
            let bias = self.lane_constant(types::I32X4, 127 + 32);
            self.b.ins().isub(bias, k)
        } else {
            let bias = self.lane_constant(types::I32X4, 127);
            self.b.ins().iadd(k, bias)
        };
        let bits = self.b.ins().ishl_imm_s(exponent, 23);
        let power = self
            .b
            .ins()
            .bitcast(types::F32X4, MemFlagsData::new(), bits);
        let power = self.b.ins().x86_cvtt2dq(types::I32X4, power);
        if !right {
            return self.b.ins().imul(a, power);
        }
        let (a_low, p_low) = (self.b.ins().uwiden_low(a), self.b.ins().uwiden_low(power));
        let low = self.b.ins().imul(a_low, p_low);
        let (a_high, p_high) = (self.b.ins().uwiden_high(a), self.b.ins().uwiden_high(power));
        let high = self.b.ins().imul(a_high, p_high);
        let shifted = self.shuffle_lanes(low, high, [1, 3, 5, 7]);
        if in_range {
            return shifted;
        }
        let zero = self.iconst(0);
        let unshifted = self.b.ins().icmp(IntCC::Equal, k, zero);
        self.b.ins().bitselect(unshifted, a, shifted)
    }

    /// [`Gen::shift_by_lanes`] without x86's conversion: each lane shifted
    /// by its own amount, scalar (Cranelift's scalar shifts take the
    /// amount mod 32, as `ir::scalar` does).
    fn shift_by_lanes_portable(&mut self, a: Value, b: Value, right: bool) -> Value {
        let mut out = a;
        for lane in 0..4u8 {
            let (x, k) = (
                self.b.ins().extractlane(a, lane),
                self.b.ins().extractlane(b, lane),
            );
            let shifted = if right {
                self.b.ins().ushr(x, k)
            } else {
                self.b.ins().ishl(x, k)
            };
            out = self.b.ins().insertlane(out, shifted, lane);
        }
        out
    }
}
