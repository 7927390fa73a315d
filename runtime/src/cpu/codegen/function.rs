//! The frame calling convention: the kernel's entry (the loop over the
//! frame's points, its input slots and output rows read once before it),
//! a helper's signature (its arguments as native values), locals and
//! their zeroing, inputs.

use super::*;

impl<'a, 'f> Gen<'a, 'f> {
    /// Declares the locals (variables and slots) once per function.
    pub(super) fn declare_locals(&mut self) {
        for (_, l) in self.k.locals().iter() {
            match l.len {
                None => {
                    let vars = (0..l.ty.width())
                        .map(|_| self.b.declare_var(clif_in(self.lanes, l.ty)))
                        .collect();
                    self.scalars.push(vars);
                    self.arrays.push(None);
                }
                Some(len) => {
                    let bytes = self.word_bytes() as u32 * l.ty.width() as u32 * len;
                    let slot = self.b.create_sized_stack_slot(StackSlotData::new(
                        StackSlotKind::ExplicitSlot,
                        bytes,
                        2,
                    ));
                    self.scalars.push(Vec::new());
                    self.arrays.push(Some(slot));
                }
            }
        }
    }

    /// Every local starts at zero (as the interpreter's do), per point.
    pub(super) fn zero_locals(&mut self) {
        let cfg = self.unit.module.target_config();
        for (h, l) in self.k.locals().iter() {
            let i = h.index();
            if let Some(slot) = self.arrays[i] {
                let bytes =
                    self.word_bytes() as u64 * l.ty.width() as u64 * u64::from(l.len.unwrap_or(1));
                let ptr = self.ptr();
                let addr = self.b.ins().stack_addr(ptr, slot, 0);
                self.b
                    .emit_small_memset(cfg, addr, 0, bytes, 4, MemFlagsData::trusted());
            } else {
                let z = self.zero(l.ty);
                for v in self.scalars[i].clone() {
                    self.b.def_var(v, z);
                }
            }
        }
    }

    pub(super) fn zero(&mut self, ty: Ty) -> Value {
        match ty {
            Ty::Float | Ty::Vec3 | Ty::Mat4 => self.fconst(0.0),
            Ty::Int | Ty::Str => self.iconst(0),
            Ty::Bool => self.bconst(false),
        }
    }

    /// The top-level kernel: the loop over the frame's points.
    pub(super) fn top(&mut self) -> Res<()> {
        let ptr = self.ptr();
        let entry = self.b.create_block();
        self.b.append_block_params_for_function_params(entry);
        self.b.switch_to_block(entry);
        self.frame = self.b.block_params(entry)[0];
        let fl = MemFlagsData::trusted();
        self.env = self.b.ins().load(ptr, fl, self.frame, frame::ENV);
        let n = self.b.ins().load(types::I64, fl, self.frame, frame::N);
        let outputs = self.b.ins().load(ptr, fl, self.frame, frame::OUTPUTS);
        let ids = self.b.ins().load(ptr, fl, self.frame, frame::POINT_IDS);
        let lane = self.b.declare_var(types::I64);
        let zero = self.b.ins().iconst(types::I64, 0);
        self.b.def_var(lane, zero);
        // The slots and output rows do not change during a run: read
        // once here, not at every point (the loop's stores and calls
        // would keep Cranelift from hoisting the loads).
        let slots_at = self.b.ins().load(ptr, fl, self.frame, frame::INPUTS);
        let slots = (0..self.k.inputs().len())
            .map(|idx| {
                let at = (idx * frame::INPUT_SLOT_BYTES) as i32;
                let mut field =
                    |ty: Type, offset: i32| self.b.ins().load(ty, fl, slots_at, at + offset);
                SlotValues {
                    base: field(ptr, frame::SLOT_PTR),
                    component_stride: field(types::I64, frame::SLOT_COMPONENT_STRIDE),
                    lane_stride: field(types::I64, frame::SLOT_LANE_STRIDE),
                }
            })
            .collect();
        let output_words: usize = self.k.outputs().iter().map(|o| o.ty.width()).sum();
        let rows: Vec<Value> = (0..output_words)
            .map(|r| {
                let row_at = r as i32 * std::mem::size_of::<*mut f32>() as i32;
                self.b.ins().load(ptr, fl, outputs, row_at)
            })
            .collect();
        self.inputs = Inputs::Frame { lane, slots };
        self.declare_locals();
        let head = self.b.create_block();
        let point = self.b.create_block();
        let done = self.b.create_block();
        self.b.ins().jump(head, &[]);

        self.b.switch_to_block(head);
        let i = self.b.use_var(lane);
        let more = self.b.ins().icmp(IntCC::SignedLessThan, i, n);
        self.b.ins().brif(more, point, &[], done, &[]);

        self.b.switch_to_block(point);
        let i = self.b.use_var(lane);
        self.b.ins().store(fl, zero, self.frame, frame::ITERATIONS);
        let off = self.b.ins().imul_imm_s(i, 4);
        let at = self.b.ins().iadd(ids, off);
        let id_ty = self.ty(Ty::Int);
        self.point_id = self.b.ins().load(id_ty, fl, at, 0);
        self.start_mask();
        self.zero_locals();
        let body = self.k.body();
        self.block(body)?;
        // Outputs: component c of output o in row first_o + c, at i.
        let mut first = 0;
        let byte = self.b.ins().imul_imm_s(i, 4);
        for o in self.k.outputs() {
            let vars = self.scalars[o.local.index()].clone();
            for (c, v) in vars.into_iter().enumerate() {
                let x = self.b.use_var(v);
                let x = self.output_word(o.ty, x);
                let at = self.b.ins().iadd(rows[first + c], byte);
                self.b.ins().store(fl, x, at, 0);
            }
            first += o.ty.width();
        }
        let step = if self.four() { 4 } else { 1 };
        let next = self.b.ins().iadd_imm_s(i, step);
        self.b.def_var(lane, next);
        self.b.ins().jump(head, &[]);

        self.b.switch_to_block(done);
        let ok = self.b.ins().iconst(types::I32, 0);
        self.b.ins().return_(&[ok]);
        Ok(())
    }

    /// An output's component as the f32 the interpreter reports.
    pub(super) fn output_word(&mut self, ty: Ty, x: Value) -> Value {
        match ty {
            Ty::Float | Ty::Vec3 | Ty::Mat4 => x,
            Ty::Bool => self.bool_to_float(x),
            Ty::Int | Ty::Str => {
                let f = self.ty(Ty::Float);
                self.b.ins().fcvt_from_sint(f, x)
            }
        }
    }

    pub(super) fn bool_to_float(&mut self, x: Value) -> Value {
        let one = self.fconst(1.0);
        let zero = self.fconst(0.0);
        self.select(x, one, zero)
    }

    /// A helper function's body; its result goes to the result pointer.
    pub(super) fn helper(&mut self, result: Handle<Expression>) -> Res<()> {
        let entry = self.b.create_block();
        self.b.append_block_params_for_function_params(entry);
        self.b.switch_to_block(entry);
        let params = self.b.block_params(entry).to_vec();
        self.frame = params[0];
        self.point_id = params[1];
        let out = params[2];
        let ptr = self.ptr();
        let fl = MemFlagsData::trusted();
        self.env = self.b.ins().load(ptr, fl, self.frame, frame::ENV);
        let mut args = params[3..].iter().copied();
        let inputs = self
            .k
            .inputs()
            .iter()
            .map(|i| args.by_ref().take(i.ty.width()).collect())
            .collect();
        self.inputs = Inputs::Params(inputs);
        self.declare_locals();
        self.start_mask();
        self.zero_locals();
        let body = self.k.body();
        self.block(body)?;
        let r = self.get(result)?;
        let bytes = self.word_bytes();
        for (c, v) in r.into_iter().enumerate() {
            let v = self.b_store_word(v);
            self.b.ins().store(fl, v, out, bytes * c as i32);
        }
        let ok = self.b.ins().iconst(types::I32, 0);
        self.b.ins().return_(&[ok]);
        Ok(())
    }

    /// Input `idx` of type `ty`: a helper's argument, or the frame's slot
    /// at the current point (floats; booleans are nonzero floats).
    pub(super) fn input(&mut self, idx: usize, ty: Ty) -> Res<Vec<Value>> {
        let (lane, slot) = match &self.inputs {
            Inputs::Params(p) => {
                return p
                    .get(idx)
                    .cloned()
                    .ok_or_else(|| CompileError(format!("no argument {idx}")))
            }
            Inputs::Frame { lane, slots } => match slots.get(idx) {
                Some(slot) => (*lane, *slot),
                None => return err(format!("no input {idx}")),
            },
        };
        let fl = MemFlagsData::trusted();
        let i = self.b.use_var(lane);
        // Four lanes read four consecutive floats: four points of a
        // varying input (lane stride 1), or the four copies the runtime
        // makes of a uniform's component (component stride 4, lane
        // stride 0).
        let li = self.b.ins().imul(i, slot.lane_stride);
        let fty = self.ty(Ty::Float);
        let mut out = Vec::new();
        for c in 0..ty.width() as i64 {
            let ci = self.b.ins().imul_imm_s(slot.component_stride, c);
            let e = self.b.ins().iadd(ci, li);
            let byte = self.b.ins().imul_imm_s(e, 4);
            let at = self.b.ins().iadd(slot.base, byte);
            let x = self.b.ins().load(fty, fl, at, 0);
            out.push(match ty {
                Ty::Float | Ty::Vec3 | Ty::Mat4 => x,
                Ty::Bool => {
                    let z = self.fconst(0.0);
                    self.b.ins().fcmp(FloatCC::NotEqual, x, z)
                }
                Ty::Int | Ty::Str => self.float_to_int(x),
            });
        }
        Ok(out)
    }
}
