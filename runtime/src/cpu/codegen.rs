//! The IR to Cranelift: one native function per kernel body.
//!
//! - The top-level kernel becomes `fn(frame: *mut Frame) -> u32`, a loop
//!   over the frame's points (the input slots and output rows read once
//!   before it); each point runs the body once, scalar, and writes its
//!   outputs into the frame's structure-of-arrays buffer.
//! - Each helper function becomes `fn(frame, point_id, result, args...)
//!   -> u32` with its arguments as native values, called by the bodies
//!   that use it.
//! - Every expression is a list of native values, one per component
//!   (`Float`/`Vec3`/`Mat4`: f32; `Int`, `Str`: i32; `Bool`: i8 0 or 1).
//!   Scalar locals are frontend variables (SSA built by
//!   `cranelift-frontend`), arrays stack slots of 4-byte elements.
//! - The status is 0, or a failure: [`STATUS_DEADLINE`] or
//!   `STATUS_FIRST_SITE + i` for [`Unit::sites`]`[i]` (an endless loop or a
//!   `Fail`), returned through every caller at once.
//!
//! - In [`Lanes::Four`] mode (the default) every value is a 4-lane
//!   vector (f32x4, i32x4; booleans i32x4 masks) and four points run at
//!   once with lane masks, as the interpreter runs a batch: every
//!   expression is computed in all four lanes, stores select by the
//!   current mask, `if` runs both arms under their masks (jumping over a
//!   heavy arm that no lane takes: [`SKIPPED_ARM_WEIGHT`]), a loop runs
//!   while any lane is in it (`break`/`continue` take lanes out), `Fail`
//!   fires when any active lane reaches it. What has no vector
//!   instruction (elementary functions, table reads, integer division,
//!   texture reads, array elements) runs lane by lane.
//!
//! Each operation is written as the interpreter computes it (see
//! `salt_compiler::ir::scalar`): Cranelift's IEEE f32 arithmetic without
//! contraction, `floor`/`ceil`/`trunc`/`sqrt`/`fabs` as instructions, the
//! other elementary functions as calls of the Rust functions the
//! interpreter uses ([`super::externs`]), guarded integer division.

use super::externs;
use super::frame;
use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::{
    types, AbiParam, Block as ClifBlock, ConstantData, Endianness, FuncRef, InstBuilder,
    MemFlagsData, StackSlot, StackSlotData, StackSlotKind, Type, Value,
};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext, Variable};
use cranelift_jit::JITModule;
use cranelift_module::{FuncId, Linkage, Module};
use salt_compiler::diag::Span;
use salt_compiler::ir::{
    BinaryOp, Block, Expr, Expression, Handle, Kernel, MathFn, Stmt, Ty, UnaryOp,
    INT_CONVERSION_MAX,
};
use std::collections::HashMap;

/// Status: the run's deadline passed.
pub(super) const STATUS_DEADLINE: u32 = 1;
/// Status of [`Unit::sites`]`[0]`.
pub(super) const STATUS_FIRST_SITE: u32 = 2;

/// Loop iterations between two deadline checks.
const DEADLINE_EVERY: i64 = 1 << 14;

/// Where a run can stop.
#[derive(Clone, Debug)]
pub(super) enum Site {
    /// A loop past the iteration budget; the span is the interpreter's.
    Loop(Span),
    /// A `Fail` statement.
    Fail { span: Span, message: String },
}

/// Why a kernel cannot be compiled (a broken IR invariant or a
/// Cranelift error: a bug in Salt, reported, never a panic).
#[derive(Debug)]
pub struct CompileError(pub String);

impl std::fmt::Display for CompileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the CPU backend cannot compile this kernel: {}", self.0)
    }
}

impl std::error::Error for CompileError {}

type Res<T> = Result<T, CompileError>;

/// The [`arm_weight`] from which a four-lane `if` arm is jumped over when
/// no lane takes it: a helper call, or about 32 vector instructions.
const SKIPPED_ARM_WEIGHT: usize = 32;

/// About how many vector instructions (or lane-by-lane calls) a block
/// runs: what decides whether testing for a lane is worth it.
fn arm_weight(k: &Kernel, block: &Block) -> usize {
    block
        .iter()
        .map(|s| match s {
            Stmt::Emit(a, b) => (*a..*b)
                .map(|i| expr_weight(&k.exprs()[Handle::new(i as usize)].expr))
                .sum(),
            Stmt::If { accept, reject, .. } => arm_weight(k, accept) + arm_weight(k, reject),
            Stmt::Loop {
                body, continuing, ..
            } => arm_weight(k, body) + arm_weight(k, continuing),
            Stmt::Store { .. } | Stmt::StoreElem { .. } | Stmt::Printf { .. } => 1,
            Stmt::Break | Stmt::Continue | Stmt::Fail { .. } => 0,
        })
        .sum()
}

/// A helper call weighs a whole arm; what runs lane by lane (a call per
/// lane, a load per lane) 4; the rest as the optimizer counts operations
/// ([`Expr::is_alu`]: constants and inputs are free).
fn expr_weight(e: &Expr) -> usize {
    match e {
        Expr::Call(..) => SKIPPED_ARM_WEIGHT,
        Expr::Math(f, _) if externs::math_extern(*f).is_some() => 4,
        Expr::LoadElem(..)
        | Expr::Table(..)
        | Expr::NoiseTexel { .. }
        | Expr::NoiseSample { .. }
        | Expr::ImageSize { .. }
        | Expr::ImageTexel { .. } => 4,
        other => usize::from(other.is_alu()),
    }
}

fn err<T>(m: impl Into<String>) -> Res<T> {
    Err(CompileError(m.into()))
}

/// What every function of one kernel shares while it is compiled.
pub(super) struct Unit {
    pub module: JITModule,
    pub sites: Vec<Site>,
    /// Table contents as 32-bit patterns (f32 or i32), at stable addresses.
    pub tables: Vec<Box<[u32]>>,
    /// Image files by slot (the `Env`'s `images`).
    pub image_names: Vec<String>,
    /// Imported runtime functions by symbol.
    imports: HashMap<&'static str, FuncId>,
    functions: usize,
}

impl Unit {
    pub fn new(module: JITModule) -> Unit {
        Unit {
            module,
            sites: Vec::new(),
            tables: Vec::new(),
            image_names: Vec::new(),
            imports: HashMap::new(),
            functions: 0,
        }
    }

    fn ptr(&self) -> Type {
        self.module.target_config().pointer_type()
    }

    fn import(&mut self, name: &'static str, params: &[Type], ret: Option<Type>) -> Res<FuncId> {
        if let Some(id) = self.imports.get(name) {
            return Ok(*id);
        }
        let mut sig = self.module.make_signature();
        sig.params.extend(params.iter().map(|t| AbiParam::new(*t)));
        sig.returns.extend(ret.map(AbiParam::new));
        let id = self
            .module
            .declare_function(name, Linkage::Import, &sig)
            .map_err(|e| CompileError(e.to_string()))?;
        self.imports.insert(name, id);
        Ok(id)
    }

    fn image_slot(&mut self, name: &str) -> u32 {
        match self.image_names.iter().position(|n| n == name) {
            Some(i) => i as u32,
            None => {
                self.image_names.push(name.to_string());
                self.image_names.len() as u32 - 1
            }
        }
    }

    fn site(&mut self, s: Site) -> u32 {
        self.sites.push(s);
        STATUS_FIRST_SITE + self.sites.len() as u32 - 1
    }

    fn define(&mut self, id: FuncId, func: cranelift_codegen::ir::Function) -> Res<()> {
        let mut ctx = self.module.make_context();
        ctx.func = func;
        if std::env::var_os("SALT_CPU_DUMP").is_some() {
            ctx.set_disasm(true);
        }
        self.module
            .define_function(id, &mut ctx)
            .map_err(|e| CompileError(format!("{e:?}")))?;
        if let Some(code) = ctx.compiled_code().and_then(|c| c.vcode.as_ref()) {
            eprintln!("{code}");
        }
        Ok(())
    }

    fn fresh_name(&mut self, what: &str) -> String {
        self.functions += 1;
        format!("salt_{what}_{}", self.functions)
    }
}

/// How many points one run of the generated code shades.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lanes {
    /// One point per pass, scalar: any kernel.
    One,
    /// Four points per pass in SIMD vectors, with lane masks.
    Four,
}

/// The native scalar type of each component of `ty`.
fn clif(ty: Ty) -> Type {
    match ty {
        Ty::Float | Ty::Vec3 | Ty::Mat4 => types::F32,
        Ty::Int | Ty::Str => types::I32,
        Ty::Bool => types::I8,
    }
}

/// The native type of each component of `ty` in `lanes` mode.
fn clif_in(lanes: Lanes, ty: Ty) -> Type {
    match (lanes, ty) {
        (Lanes::One, _) => clif(ty),
        (Lanes::Four, Ty::Float | Ty::Vec3 | Ty::Mat4) => types::F32X4,
        (Lanes::Four, Ty::Int | Ty::Str | Ty::Bool) => types::I32X4,
    }
}

/// Compiles kernel `k` and its helpers; returns the entry function.
pub(super) fn compile_kernel(unit: &mut Unit, k: &Kernel, lanes: Lanes) -> Res<FuncId> {
    let helpers = compile_functions(unit, k, lanes)?;
    let ptr = unit.ptr();
    let mut sig = unit.module.make_signature();
    sig.params.push(AbiParam::new(ptr));
    sig.returns.push(AbiParam::new(types::I32));
    let name = unit.fresh_name("kernel");
    let id = unit
        .module
        .declare_function(&name, Linkage::Export, &sig)
        .map_err(|e| CompileError(e.to_string()))?;
    let mut func = cranelift_codegen::ir::Function::with_name_signature(Default::default(), sig);
    let mut fctx = FunctionBuilderContext::new();
    {
        let cfg = unit.module.target_config();
        let b = FunctionBuilder::new(&mut func, &mut fctx);
        let mut g = Gen::new(unit, k, b, helpers, lanes);
        g.top()?;
        g.b.seal_all_blocks();
        g.b.finalize(cfg);
    }
    unit.define(id, func)?;
    Ok(id)
}

/// Compiles the helper functions of body `k` (each with its own helpers
/// first), in `k.functions()` order.
fn compile_functions(unit: &mut Unit, k: &Kernel, lanes: Lanes) -> Res<Vec<FuncId>> {
    let mut ids = Vec::new();
    let ptr = unit.ptr();
    for f in k.functions() {
        let helpers = compile_functions(unit, &f.body, lanes)?;
        let mut sig = unit.module.make_signature();
        sig.params.push(AbiParam::new(ptr));
        sig.params.push(AbiParam::new(clif_in(lanes, Ty::Int)));
        sig.params.push(AbiParam::new(ptr));
        for i in f.body.inputs() {
            for _ in 0..i.ty.width() {
                sig.params.push(AbiParam::new(clif_in(lanes, i.ty)));
            }
        }
        sig.returns.push(AbiParam::new(types::I32));
        let name = unit.fresh_name(&f.name);
        let id = unit
            .module
            .declare_function(&name, Linkage::Local, &sig)
            .map_err(|e| CompileError(e.to_string()))?;
        let mut func =
            cranelift_codegen::ir::Function::with_name_signature(Default::default(), sig);
        let mut fctx = FunctionBuilderContext::new();
        {
            let cfg = unit.module.target_config();
            let b = FunctionBuilder::new(&mut func, &mut fctx);
            let mut g = Gen::new(unit, &f.body, b, helpers, lanes);
            g.helper(f.result)?;
            g.b.seal_all_blocks();
            g.b.finalize(cfg);
        }
        unit.define(id, func)?;
        ids.push(id);
    }
    Ok(ids)
}

/// A table's contents as the code reads them.
#[derive(Clone, Copy)]
struct TableRef {
    address: i64,
    len: i64,
    ty: Type,
}

/// Where a body's inputs come from.
enum Inputs {
    /// The frame's input slots (each read once, before the loop over
    /// the points), at the point in variable `lane`.
    Frame {
        lane: Variable,
        slots: Vec<InputSlot>,
    },
    /// A helper's arguments, per input its components.
    Params(Vec<Vec<Value>>),
}

/// Where the values of one kernel input lie: component `c` of the point
/// at lane `i` is the f32 at `base + 4 * (c * component_stride + i *
/// lane_stride)`.
#[derive(Clone, Copy)]
struct InputSlot {
    base: Value,
    component_stride: Value,
    lane_stride: Value,
}

/// One function being generated.
struct Gen<'a, 'f> {
    unit: &'a mut Unit,
    k: &'a Kernel,
    b: FunctionBuilder<'f>,
    helpers: Vec<FuncId>,
    helper_refs: Vec<Option<FuncRef>>,
    refs: HashMap<FuncId, FuncRef>,
    /// The native values of each emitted expression, per component.
    vals: Vec<Option<Vec<Value>>>,
    /// Bounds of integer values, by expression ([`Gen::int_bounds`]).
    bounds: Vec<Option<(i64, i64)>>,
    /// The smallest and largest entry of each table.
    table_bounds: Vec<Option<(i64, i64)>>,
    /// Per local: a variable per component (scalars) or a slot (arrays).
    scalars: Vec<Vec<Variable>>,
    arrays: Vec<Option<StackSlot>>,
    /// Per enclosing loop: where `continue` and `break` go.
    loops: Vec<(ClifBlock, ClifBlock)>,
    frame: Value,
    env: Value,
    point_id: Value,
    inputs: Inputs,
    lanes: Lanes,
    /// The lanes the code at hand runs for (four-lane mode).
    mask: Option<Variable>,
    /// Whether the mask is still the all-lanes value its pass began with
    /// (no `if`, loop or `return` has set it since): a store then needs
    /// no blend.
    all_lanes: bool,
    /// Per enclosing loop (four-lane mode): the lanes that broke out of
    /// it, and the lanes that continued.
    loop_masks: Vec<(Variable, Variable)>,
    /// Integer constants by expression (vector shifts take a scalar
    /// amount).
    int_constants: HashMap<usize, i64>,
    /// Float constants by expression, per component (f32, as the code
    /// computes them): what an elementary function of constants is
    /// evaluated from at compile time ([`externs::MathExtern::eval`]).
    float_constants: HashMap<usize, Vec<f32>>,
    table_refs: HashMap<usize, TableRef>,
}

impl<'a, 'f> Gen<'a, 'f> {
    fn new(
        unit: &'a mut Unit,
        k: &'a Kernel,
        b: FunctionBuilder<'f>,
        helpers: Vec<FuncId>,
        lanes: Lanes,
    ) -> Gen<'a, 'f> {
        let n = helpers.len();
        Gen {
            unit,
            k,
            b,
            helpers,
            helper_refs: vec![None; n],
            refs: HashMap::new(),
            vals: vec![None; k.exprs().len()],
            bounds: vec![None; k.exprs().len()],
            table_bounds: k
                .tables()
                .iter()
                .map(|t| {
                    let lo = t.data.iter().copied().reduce(f64::min)?;
                    let hi = t.data.iter().copied().reduce(f64::max)?;
                    Some((lo as i64, hi as i64))
                })
                .collect(),
            scalars: Vec::new(),
            arrays: Vec::new(),
            loops: Vec::new(),
            // Placeholders until the entry block defines them.
            frame: Value::from_u32(0),
            env: Value::from_u32(0),
            point_id: Value::from_u32(0),
            inputs: Inputs::Params(Vec::new()),
            lanes,
            mask: None,
            all_lanes: false,
            loop_masks: Vec::new(),
            int_constants: HashMap::new(),
            float_constants: HashMap::new(),
            table_refs: HashMap::new(),
        }
    }

    fn ty(&self, ty: Ty) -> Type {
        clif_in(self.lanes, ty)
    }

    fn four(&self) -> bool {
        self.lanes == Lanes::Four
    }

    /// A float constant in every lane.
    fn fconst(&mut self, x: f32) -> Value {
        let v = self.b.ins().f32const(x);
        if self.four() {
            self.b.ins().splat(types::F32X4, v)
        } else {
            v
        }
    }

    /// A 32-bit integer constant in every lane.
    fn iconst(&mut self, x: i64) -> Value {
        let v = self.b.ins().iconst(types::I32, x);
        if self.four() {
            self.b.ins().splat(types::I32X4, v)
        } else {
            v
        }
    }

    /// A boolean constant: 0/1 (i8), or a lane mask of 0/-1.
    fn bconst(&mut self, b: bool) -> Value {
        if self.four() {
            self.iconst(-i64::from(b))
        } else {
            self.b.ins().iconst(types::I8, i64::from(b))
        }
    }

    /// [`BinaryOp::FlipSign`]: `x ^ (s & 0x8000_0000)` on the bits (the
    /// mask left out where `s` is a shift left by 31, whose other bits
    /// are zero).
    fn flip_sign(&mut self, x: Handle<Expression>, s: Handle<Expression>) -> Res<Value> {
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
    fn fneg(&mut self, x: Value) -> Value {
        if !self.four() {
            return self.b.ins().fneg(x);
        }
        let signs = self.lane_constant(types::F32X4, (-0.0f32).to_bits());
        self.b.ins().bxor(x, signs)
    }

    /// A four-lane vector of `ty` with `bits` in every lane, from the
    /// constant pool.
    fn lane_constant(&mut self, ty: Type, bits: u32) -> Value {
        let lanes: Vec<u8> = (0..4).flat_map(|_| bits.to_le_bytes()).collect();
        let lanes = self.b.func.dfg.constants.insert(ConstantData::from(lanes));
        self.b.ins().vconst(ty, lanes)
    }

    /// `c ? x : y` for a boolean `c` of this mode.
    fn select(&mut self, c: Value, x: Value, y: Value) -> Value {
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
    fn on_int_lanes(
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
    #[cfg(target_arch = "x86_64")]
    fn sign_condition(&self, cond: Handle<Expression>) -> Option<Handle<Expression>> {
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
    #[cfg(target_arch = "x86_64")]
    fn select_by_sign_x86_lanes(&mut self, w: Value, x: Value, y: Value) -> Value {
        self.on_int_lanes(x, y, |g, x, y| g.b.ins().blendv(w, x, y))
    }

    /// Four-lane mode: a mask variable of every lane, set for this pass.
    fn start_mask(&mut self) {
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
    fn lanes_now(&mut self) -> Res<Value> {
        match self.mask {
            Some(m) => Ok(self.b.use_var(m)),
            None => err("a lane mask outside four-lane code"),
        }
    }

    fn set_lanes(&mut self, v: Value) -> Res<()> {
        self.all_lanes = false;
        match self.mask {
            Some(m) => {
                self.b.def_var(m, v);
                Ok(())
            }
            None => err("a lane mask outside four-lane code"),
        }
    }

    fn not(&mut self, b: Value) -> Value {
        if self.four() {
            self.b.ins().bnot(b)
        } else {
            self.b.ins().bxor_imm_s(b, 1)
        }
    }

    /// Runs `f` on each lane's scalars of `args` (four-lane mode) and
    /// gathers its `results` scalar results into vectors; in one-lane
    /// mode, `f` on the values themselves.
    fn per_lane(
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

    fn ptr(&self) -> Type {
        self.unit.ptr()
    }

    /// Declares the locals (variables and slots) once per function.
    fn declare_locals(&mut self) {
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
    fn zero_locals(&mut self) {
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

    fn zero(&mut self, ty: Ty) -> Value {
        match ty {
            Ty::Float | Ty::Vec3 | Ty::Mat4 => self.fconst(0.0),
            Ty::Int | Ty::Str => self.iconst(0),
            Ty::Bool => self.bconst(false),
        }
    }

    /// The top-level kernel: the loop over the frame's points.
    fn top(&mut self) -> Res<()> {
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
                InputSlot {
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
    fn output_word(&mut self, ty: Ty, x: Value) -> Value {
        match ty {
            Ty::Float | Ty::Vec3 | Ty::Mat4 => x,
            Ty::Bool => self.bool_to_float(x),
            Ty::Int | Ty::Str => {
                let f = self.ty(Ty::Float);
                self.b.ins().fcvt_from_sint(f, x)
            }
        }
    }

    fn bool_to_float(&mut self, x: Value) -> Value {
        let one = self.fconst(1.0);
        let zero = self.fconst(0.0);
        self.select(x, one, zero)
    }

    /// A helper function's body; its result goes to the result pointer.
    fn helper(&mut self, result: Handle<Expression>) -> Res<()> {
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

    /// Bytes of one component in memory: a word, or four.
    fn word_bytes(&self) -> i32 {
        if self.four() {
            16
        } else {
            4
        }
    }

    /// A value as the 32-bit word memory holds (booleans widened).
    fn b_store_word(&mut self, v: Value) -> Value {
        if self.b.func.dfg.value_type(v) == types::I8 {
            self.b.ins().uextend(types::I32, v)
        } else {
            v
        }
    }

    /// A word read back as a value of type `ty`.
    fn load_word(&mut self, ty: Ty, addr: Value, offset: i32) -> Value {
        let fl = MemFlagsData::trusted();
        match self.ty(ty) {
            types::I8 => {
                let w = self.b.ins().load(types::I32, fl, addr, offset);
                self.b.ins().ireduce(types::I8, w)
            }
            t => self.b.ins().load(t, fl, addr, offset),
        }
    }

    fn get(&self, h: Handle<Expression>) -> Res<Vec<Value>> {
        match &self.vals[h.index()] {
            Some(v) => Ok(v.clone()),
            None => err(format!("{h:?} is used before it is emitted")),
        }
    }

    fn get1(&self, h: Handle<Expression>) -> Res<Value> {
        Ok(self.get(h)?[0])
    }

    fn func_ref(&mut self, id: FuncId) -> FuncRef {
        if let Some(r) = self.refs.get(&id) {
            return *r;
        }
        let r = self.unit.module.declare_func_in_func(id, self.b.func);
        self.refs.insert(id, r);
        r
    }

    fn call_import(
        &mut self,
        name: &'static str,
        params: &[Type],
        ret: Option<Type>,
        args: &[Value],
    ) -> Res<Option<Value>> {
        let id = self.unit.import(name, params, ret)?;
        let r = self.func_ref(id);
        let call = self.b.ins().call(r, args);
        Ok(self.b.inst_results(call).first().copied())
    }

    /// Starts a fresh block for what follows a jump or return (code the
    /// IR may still hold after a `break`).
    fn after_terminator(&mut self) {
        let next = self.b.create_block();
        self.b.switch_to_block(next);
    }

    /// Returns `status` from the function when it is nonzero.
    fn propagate(&mut self, status: Value) {
        let fail = self.b.create_block();
        let ok = self.b.create_block();
        self.b.ins().brif(status, fail, &[], ok, &[]);
        self.b.switch_to_block(fail);
        self.b.ins().return_(&[status]);
        self.b.switch_to_block(ok);
    }

    fn block(&mut self, block: &'a Block) -> Res<()> {
        for s in block {
            self.stmt(s)?;
        }
        Ok(())
    }

    /// One arm of a four-lane `if`, under `lanes`: an arm of at least
    /// [`SKIPPED_ARM_WEIGHT`] is jumped over when no lane takes it (as the
    /// interpreter skips an arm without lanes), a lighter one runs
    /// predicated, where the test would cost more than it saves.
    fn arm(&mut self, block: &'a Block, lanes: Value) -> Res<()> {
        if arm_weight(self.k, block) < SKIPPED_ARM_WEIGHT {
            return self.block(block);
        }
        let (run, after) = (self.b.create_block(), self.b.create_block());
        let any = self.b.ins().vany_true(lanes);
        self.b.ins().brif(any, run, &[], after, &[]);
        self.b.switch_to_block(run);
        self.block(block)?;
        self.b.ins().jump(after, &[]);
        self.b.switch_to_block(after);
        Ok(())
    }

    fn stmt(&mut self, s: &'a Stmt) -> Res<()> {
        match s {
            Stmt::Emit(a, b) => {
                for i in *a..*b {
                    let h = Handle::new(i as usize);
                    self.bounds[i as usize] = self.int_bounds(h);
                    let v = self.expr(h)?;
                    self.vals[i as usize] = Some(v);
                }
            }
            Stmt::Store { local, value } => {
                let v = self.get(*value)?;
                let vars = self.scalars[local.index()].clone();
                if vars.len() != v.len() {
                    return err(format!("store of {value:?} into a local of another type"));
                }
                for (var, x) in vars.into_iter().zip(v) {
                    let x = if self.four() {
                        // Lanes not running keep their value (where the
                        // mask may have lost a lane since the pass began).
                        if self.all_lanes {
                            x
                        } else {
                            let m = self.lanes_now()?;
                            let old = self.b.use_var(var);
                            self.select(m, x, old)
                        }
                    } else {
                        x
                    };
                    self.b.def_var(var, x);
                }
            }
            Stmt::StoreElem {
                local,
                index,
                value,
            } if self.four() => {
                let v = self.get(*value)?;
                let ix = self.get1(*index)?;
                let m = self.lanes_now()?;
                for lane in 0..4u8 {
                    let i = self.b.ins().extractlane(ix, lane);
                    let on = self.b.ins().extractlane(m, lane);
                    let addr = self.element_lane(*local, i, lane)?;
                    let fl = MemFlagsData::trusted();
                    for (c, x) in v.iter().enumerate() {
                        let new = self.b.ins().extractlane(*x, lane);
                        let off = 16 * c as i32;
                        let ty = self.b.func.dfg.value_type(new);
                        let old = self.b.ins().load(ty, fl, addr, off);
                        let x = self.b.ins().select(on, new, old);
                        self.b.ins().store(fl, x, addr, off);
                    }
                }
            }
            Stmt::StoreElem {
                local,
                index,
                value,
            } => {
                let v = self.get(*value)?;
                let addr = self.element(*local, *index)?;
                let fl = MemFlagsData::trusted();
                for (c, x) in v.into_iter().enumerate() {
                    let x = self.b_store_word(x);
                    self.b.ins().store(fl, x, addr, 4 * c as i32);
                }
            }
            Stmt::If {
                cond,
                accept,
                reject,
            } if self.four() => {
                // Predicated: each arm runs under its lanes' mask; after
                // it, the lanes of both arms that did not leave a loop.
                let c = self.get1(*cond)?;
                let outer = self.lanes_now()?;
                let not_c = self.not(c);
                let yes = self.b.ins().band(outer, c);
                let no = self.b.ins().band(outer, not_c);
                self.set_lanes(yes)?;
                self.arm(accept, yes)?;
                let after_yes = self.lanes_now()?;
                self.set_lanes(no)?;
                self.arm(reject, no)?;
                let after_no = self.lanes_now()?;
                let both = self.b.ins().bor(after_yes, after_no);
                self.set_lanes(both)?;
            }
            Stmt::If {
                cond,
                accept,
                reject,
            } => {
                let c = self.get1(*cond)?;
                let (yes, no, merge) = (
                    self.b.create_block(),
                    self.b.create_block(),
                    self.b.create_block(),
                );
                self.b.ins().brif(c, yes, &[], no, &[]);
                self.b.switch_to_block(yes);
                self.block(accept)?;
                self.b.ins().jump(merge, &[]);
                self.b.switch_to_block(no);
                self.block(reject)?;
                self.b.ins().jump(merge, &[]);
                self.b.switch_to_block(merge);
            }
            Stmt::Loop {
                body,
                continuing,
                span,
            } if self.four() => {
                // While any lane runs: the body under the running lanes,
                // then `continuing` under them and the lanes that
                // continued; the lanes that broke run on after the loop.
                let site = self.unit.site(Site::Loop(*span));
                let broke = self.b.declare_var(types::I32X4);
                let continued = self.b.declare_var(types::I32X4);
                let none = self.iconst(0);
                self.b.def_var(broke, none);
                self.b.def_var(continued, none);
                let (head, run, exit) = (
                    self.b.create_block(),
                    self.b.create_block(),
                    self.b.create_block(),
                );
                self.b.ins().jump(head, &[]);
                self.b.switch_to_block(head);
                let running = self.lanes_now()?;
                let any = self.b.ins().vany_true(running);
                self.b.ins().brif(any, run, &[], exit, &[]);
                self.b.switch_to_block(run);
                self.count_iteration(site)?;
                self.loop_masks.push((broke, continued));
                self.block(body)?;
                let stayed = self.lanes_now()?;
                let back = self.b.use_var(continued);
                let again = self.b.ins().bor(stayed, back);
                self.set_lanes(again)?;
                let none = self.iconst(0);
                self.b.def_var(continued, none);
                self.block(continuing)?;
                self.loop_masks.pop();
                self.b.ins().jump(head, &[]);
                self.b.switch_to_block(exit);
                let out = self.b.use_var(broke);
                self.set_lanes(out)?;
            }
            Stmt::Loop {
                body,
                continuing,
                span,
            } => {
                let site = self.unit.site(Site::Loop(*span));
                let (head, cont, exit) = (
                    self.b.create_block(),
                    self.b.create_block(),
                    self.b.create_block(),
                );
                self.b.ins().jump(head, &[]);
                self.b.switch_to_block(head);
                self.count_iteration(site)?;
                self.loops.push((cont, exit));
                self.block(body)?;
                self.b.ins().jump(cont, &[]);
                self.b.switch_to_block(cont);
                self.block(continuing)?;
                self.b.ins().jump(head, &[]);
                self.loops.pop();
                self.b.switch_to_block(exit);
            }
            Stmt::Break | Stmt::Continue if self.four() => {
                let Some((broke, continued)) = self.loop_masks.last().copied() else {
                    return err("a break outside a loop");
                };
                let to = if matches!(s, Stmt::Break) {
                    broke
                } else {
                    continued
                };
                let now = self.lanes_now()?;
                let had = self.b.use_var(to);
                let joined = self.b.ins().bor(had, now);
                self.b.def_var(to, joined);
                let none = self.iconst(0);
                self.set_lanes(none)?;
            }
            Stmt::Break | Stmt::Continue => {
                let Some((cont, exit)) = self.loops.last().copied() else {
                    return err("a break outside a loop");
                };
                let to = if matches!(s, Stmt::Break) { exit } else { cont };
                self.b.ins().jump(to, &[]);
                self.after_terminator();
            }
            Stmt::Fail { message, at } => {
                let site = self.unit.site(Site::Fail {
                    span: self.k.exprs().span(*at),
                    message: message.clone(),
                });
                let st = self.b.ins().iconst(types::I32, i64::from(site));
                if self.four() {
                    // Only where a running lane reaches it.
                    let now = self.lanes_now()?;
                    let any = self.b.ins().vany_true(now);
                    let zero = self.b.ins().iconst(types::I32, 0);
                    let status = self.b.ins().select(any, st, zero);
                    self.propagate(status);
                } else {
                    self.b.ins().return_(&[st]);
                    self.after_terminator();
                }
            }
            // `printf` runs on the interpreter only; a kernel run with
            // printf on is given to the interpreter (see `kernel::run`).
            Stmt::Printf { .. } => {}
        }
        Ok(())
    }

    /// One more iteration of the point's budget; past it, the loop's
    /// status; every [`DEADLINE_EVERY`] iterations, the deadline.
    fn count_iteration(&mut self, site: u32) -> Res<()> {
        let fl = MemFlagsData::trusted();
        let it = self
            .b
            .ins()
            .load(types::I64, fl, self.frame, frame::ITERATIONS);
        let it = self.b.ins().iadd_imm_s(it, 1);
        self.b.ins().store(fl, it, self.frame, frame::ITERATIONS);
        let budget = self.b.ins().load(types::I64, fl, self.frame, frame::BUDGET);
        let over = self.b.ins().icmp(IntCC::UnsignedGreaterThan, it, budget);
        let st = self.b.ins().iconst(types::I32, i64::from(site));
        let zero = self.b.ins().iconst(types::I32, 0);
        let status = self.b.ins().select(over, st, zero);
        self.propagate(status);
        let low = self.b.ins().band_imm_s(it, DEADLINE_EVERY - 1);
        let check = self.b.create_block();
        let go_on = self.b.create_block();
        self.b.ins().brif(low, go_on, &[], check, &[]);
        self.b.switch_to_block(check);
        let ptr = self.ptr();
        let env = self.env;
        let past = self
            .call_import("salt_cpu_past_deadline", &[ptr], Some(types::I32), &[env])?
            .expect("a result");
        let st = self.b.ins().iconst(types::I32, i64::from(STATUS_DEADLINE));
        let zero = self.b.ins().iconst(types::I32, 0);
        let status = self.b.ins().select(past, st, zero);
        self.propagate(status);
        self.b.ins().jump(go_on, &[]);
        self.b.switch_to_block(go_on);
        Ok(())
    }

    /// The address of element `index` (clamped) of array `local`.
    fn element(
        &mut self,
        local: Handle<salt_compiler::ir::Local>,
        index: Handle<Expression>,
    ) -> Res<Value> {
        let l = &self.k.locals()[local];
        let Some(slot) = self.arrays[local.index()] else {
            return err(format!("`{}` is not an array", l.name));
        };
        let len = i64::from(l.len.unwrap_or(1));
        let w = l.ty.width() as i64;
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
    fn element_lane(
        &mut self,
        local: Handle<salt_compiler::ir::Local>,
        i: Value,
        lane: u8,
    ) -> Res<Value> {
        let l = &self.k.locals()[local];
        let Some(slot) = self.arrays[local.index()] else {
            return err(format!("`{}` is not an array", l.name));
        };
        let len = i64::from(l.len.unwrap_or(1));
        let w = l.ty.width() as i64;
        let i = self.clamp_int(i, 0, len - 1);
        let i = self.b.ins().sextend(types::I64, i);
        let off = self.b.ins().imul_imm_s(i, 16 * w);
        let off = self.b.ins().iadd_imm_s(off, 4 * i64::from(lane));
        let ptr = self.ptr();
        let base = self.b.ins().stack_addr(ptr, slot, 0);
        Ok(self.b.ins().iadd(base, off))
    }

    fn clamp_int(&mut self, i: Value, lo: i64, hi: i64) -> Value {
        let lo_v = self.b.ins().iconst(types::I32, lo);
        let hi_v = self.b.ins().iconst(types::I32, hi);
        let below = self.b.ins().icmp(IntCC::SignedLessThan, i, lo_v);
        let i = self.b.ins().select(below, lo_v, i);
        let above = self.b.ins().icmp(IntCC::SignedGreaterThan, i, hi_v);
        self.b.ins().select(above, hi_v, i)
    }

    fn expr(&mut self, h: Handle<Expression>) -> Res<Vec<Value>> {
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
                #[cfg(target_arch = "x86_64")]
                if let Some(w) = self.sign_condition(*cond) {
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
            Expr::Deriv { .. } => {
                return err("a `Deriv` reached the backend (ir::deriv removes them)")
            }
        })
    }

    fn load_scalar(&mut self, ty: Type, addr: Value, offset: i32) -> Value {
        self.b.ins().load(ty, MemFlagsData::trusted(), addr, offset)
    }

    /// A stack slot of `words` 4-byte words for a callee's results.
    fn scratch(&mut self, words: u32) -> StackSlot {
        self.b.create_sized_stack_slot(StackSlotData::new(
            StackSlotKind::ExplicitSlot,
            4 * words,
            2,
        ))
    }

    fn texel_call(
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

    /// Input `idx` of type `ty`: a helper's argument, or the frame's slot
    /// at the current point (floats; booleans are nonzero floats).
    fn input(&mut self, idx: usize, ty: Ty) -> Res<Vec<Value>> {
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

    /// [`salt_compiler::ir::float_to_int`]: truncation, saturating to
    /// [-2^31, INT_CONVERSION_MAX], NaN to 0.
    fn float_to_int(&mut self, x: Value) -> Value {
        #[cfg(target_arch = "x86_64")]
        if self.four() {
            return self.float_to_int_x86_lanes(x);
        }
        let max = self.fconst(INT_CONVERSION_MAX as f32);
        let above = self.b.ins().fcmp(FloatCC::GreaterThan, x, max);
        let x = self.select(above, max, x);
        let ity = self.ty(Ty::Int);
        self.b.ins().fcvt_to_sint_sat(ity, x)
    }

    /// Four-lane [`Gen::float_to_int`] in the four instructions x86 needs
    /// (Cranelift's saturating conversion takes a dozen): `minps` clamps
    /// above, keeping NaN; the raw truncation gives `i32::MIN` below
    /// -2^31, at -inf and at NaN; NaN lanes are then masked to 0.
    #[cfg(target_arch = "x86_64")]
    fn float_to_int_x86_lanes(&mut self, x: Value) -> Value {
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

    fn call(&mut self, f: usize, args: &[Handle<Expression>], ty: Ty) -> Res<Vec<Value>> {
        let Some(id) = self.helpers.get(f).copied() else {
            return err(format!("no function {f}"));
        };
        let r = match self.helper_refs[f] {
            Some(r) => r,
            None => {
                let r = self.func_ref(id);
                self.helper_refs[f] = Some(r);
                r
            }
        };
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
    fn table_base(&mut self, t: usize) -> Res<TableRef> {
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
    fn table_gather(&mut self, table: TableRef, ix: Value) -> Value {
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

    /// `table[ix]` for a scalar index, wrapped into the table.
    fn table_read(&mut self, table: TableRef, ix: Value) -> Value {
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

    fn binary(
        &mut self,
        op: BinaryOp,
        ta: Ty,
        x: Vec<Value>,
        y: Vec<Value>,
        w: usize,
        constant_b: Option<i64>,
    ) -> Res<Vec<Value>> {
        use BinaryOp::*;
        if ta == Ty::Int {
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

    /// Bounds `(low, high)` of integer expression `h`'s value where they
    /// follow from its operands' (computed in emission order, so operands
    /// have theirs): constants, `mod` by a positive constant, masks by a
    /// non-negative one, logical right shifts, integer tables' entries,
    /// and sums, differences and products that cannot wrap.
    fn int_bounds(&self, h: Handle<Expression>) -> Option<(i64, i64)> {
        let e = &self.k.exprs()[h];
        if e.ty != Ty::Int {
            return None;
        }
        let of = |x: Handle<Expression>| self.bounds[x.index()];
        let constant = |x: Handle<Expression>| self.int_constants.get(&x.index()).copied();
        let fits = |lo: i64, hi: i64| {
            (lo >= i64::from(i32::MIN) && hi <= i64::from(i32::MAX)).then_some((lo, hi))
        };
        match e.expr {
            Expr::Int(c) => Some((i64::from(c), i64::from(c))),
            Expr::Table(t, _) => {
                let (lo, hi) = self.table_bounds[t as usize]?;
                fits(lo, hi)
            }
            Expr::Binary(op, x, y) => match op {
                // Euclidean: in [0, c - 1].
                BinaryOp::Mod => constant(y).filter(|c| *c > 0).map(|c| (0, c - 1)),
                BinaryOp::BitAnd => match (constant(x), constant(y)) {
                    (_, Some(m)) | (Some(m), _) if m >= 0 => Some((0, m)),
                    _ => None,
                },
                BinaryOp::Shr => {
                    let k = constant(y)? & 31;
                    match of(x) {
                        Some((lo, hi)) if lo >= 0 => Some((lo >> k, hi >> k)),
                        _ if k > 0 => Some((0, i64::from(u32::MAX >> k))),
                        _ => None,
                    }
                }
                BinaryOp::Add | BinaryOp::Sub | BinaryOp::Mul => {
                    let ((a0, a1), (b0, b1)) = (of(x)?, of(y)?);
                    match op {
                        BinaryOp::Add => fits(a0 + b0, a1 + b1),
                        BinaryOp::Sub => fits(a0 - b1, a1 - b0),
                        _ => {
                            let p = [a0 * b0, a0 * b1, a1 * b0, a1 * b1];
                            fits(*p.iter().min()?, *p.iter().max()?)
                        }
                    }
                }
                BinaryOp::Div
                | BinaryOp::BitXor
                | BinaryOp::Shl
                | BinaryOp::Eq
                | BinaryOp::Ne
                | BinaryOp::Lt
                | BinaryOp::Le
                | BinaryOp::Gt
                | BinaryOp::Ge
                | BinaryOp::And
                | BinaryOp::Or
                | BinaryOp::FlipSign => None,
            },
            _ => None,
        }
    }

    /// For a four-lane `a / d` or `a mod d` with `d >= 2` constant and `a`
    /// known to lie in `[0, high]`: `d` and the cheapest exact way
    /// ([`BoundedDivision`]).
    fn bounded_division(
        &self,
        a: Handle<Expression>,
        b: Handle<Expression>,
    ) -> Option<(i64, BoundedDivision)> {
        if !self.four() {
            return None;
        }
        let d = self
            .int_constants
            .get(&b.index())
            .copied()
            .filter(|d| *d >= 2)?;
        let (low, high) = self.bounds[a.index()]?;
        if low < 0 {
            return None;
        }
        if high < d {
            return Some((d, BoundedDivision::Below));
        }
        if let Some((m, s)) = small_divisor_magic(d as u64, high as u64) {
            return Some((d, BoundedDivision::Magic { m, s }));
        }
        (high + d < 1 << 24).then_some((d, BoundedDivision::Float))
    }

    /// `a / d` or `a mod d` as [`Gen::bounded_division`] chose: the
    /// dividend is not negative, so no sign fix-up either way.
    fn int_div_mod_bounded(
        &mut self,
        a: Value,
        d: i64,
        how: BoundedDivision,
        modulo: bool,
    ) -> Value {
        let q = match how {
            BoundedDivision::Below => {
                return if modulo { a } else { self.iconst(0) };
            }
            BoundedDivision::Magic { m, s } => {
                let multiplier = self.iconst(i64::from(m as i32));
                let product = self.b.ins().imul(a, multiplier);
                self.b.ins().ushr_imm_s(product, i64::from(s))
            }
            BoundedDivision::Float => {
                let af = self.b.ins().fcvt_from_sint(types::F32X4, a);
                let df = self.fconst(d as f32);
                let quotient = self.b.ins().fdiv(af, df);
                // In [0, 2^24): any truncating conversion is exact.
                if cfg!(target_arch = "x86_64") {
                    self.b.ins().x86_cvtt2dq(types::I32X4, quotient)
                } else {
                    self.b.ins().fcvt_to_sint_sat(types::I32X4, quotient)
                }
            }
        };
        if !modulo {
            return q;
        }
        let divisor = self.iconst(d);
        let qd = self.b.ins().imul(q, divisor);
        self.b.ins().isub(a, qd)
    }

    /// Four-lane [`Gen::int_div_mod_by`]: the truncating quotient by a
    /// multiply-high with [`DivisorMagic`] (x86 and Arm have no vector
    /// division), the Euclidean remainder from it.
    fn int_div_mod_by_lanes(&mut self, a: Value, d: i32, modulo: bool) -> Value {
        if d == 1 {
            return if modulo { self.iconst(0) } else { a };
        }
        let magic = DivisorMagic::of(d);
        let mut t = self.mul_high(a, magic.multiplier);
        if magic.multiplier < 0 {
            t = self.b.ins().iadd(t, a);
        }
        let t = self.b.ins().sshr_imm_s(t, i64::from(magic.shift));
        let negative = self.b.ins().ushr_imm_s(a, 31);
        let q = self.b.ins().iadd(t, negative);
        if !modulo {
            return q;
        }
        let divisor = self.iconst(i64::from(d));
        let qd = self.b.ins().imul(q, divisor);
        let r = self.b.ins().isub(a, qd);
        let zero = self.iconst(0);
        let below = self.b.ins().icmp(IntCC::SignedLessThan, r, zero);
        let up = self.b.ins().band(below, divisor);
        self.b.ins().iadd(r, up)
    }

    /// `a >> b` (logical) or `a << b` with an amount per lane, taken mod
    /// 32 (SSE has no per-lane shift): `a << k` is `a * 2^k`, and `a >> k`
    /// the high word of the unsigned product `a * 2^(32 - k)` (k = 0
    /// keeps `a`). The powers of two are built as floats from their
    /// exponent and converted: 2^31 converts to `0x8000_0000`, the
    /// conversion's out-of-range value, which is 2^31 as an unsigned word.
    /// `in_range`: every amount is known to be in 1..=31 (PCG's `(state
    /// >> 28) + 4`), so neither the mod 32 nor the k = 0 case is needed.
    fn shift_by_lanes(&mut self, a: Value, b: Value, right: bool, in_range: bool) -> Value {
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

    /// The high 32 bits of each lane's signed 64-bit product `a * m`.
    fn mul_high(&mut self, a: Value, m: i32) -> Value {
        // A vector constant, not a splat: Cranelift folds the widening of
        // a splat, and the widened product then misses `pmuldq`.
        let m = self.lane_constant(types::I32X4, m as u32);
        let (a_low, m_low) = (self.b.ins().swiden_low(a), self.b.ins().swiden_low(m));
        let low = self.b.ins().imul(a_low, m_low);
        let (a_high, m_high) = (self.b.ins().swiden_high(a), self.b.ins().swiden_high(m));
        let high = self.b.ins().imul(a_high, m_high);
        self.shuffle_lanes(low, high, [1, 3, 5, 7])
    }

    /// The 32-bit lanes `lanes` (0-3 of `a`, 4-7 of `b`) as an i32x4.
    fn shuffle_lanes(&mut self, a: Value, b: Value, lanes: [u8; 4]) -> Value {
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

    /// [`Gen::int_div_mod`] by a constant `d > 0` (no zero divisor, no
    /// overflow).
    fn int_div_mod_by(&mut self, a: Value, d: i64, modulo: bool) -> Value {
        if !modulo {
            return self.b.ins().sdiv_imm_s(a, d);
        }
        let r = self.b.ins().srem_imm_s(a, d);
        let neg = self.b.ins().icmp_imm_s(IntCC::SignedLessThan, r, 0);
        let up = self.b.ins().iadd_imm_s(r, d);
        self.b.ins().select(neg, up, r)
    }

    /// [`salt_compiler::ir::scalar::int_div`] and `int_mod`: 0 for a zero
    /// divisor, wrapping at `i32::MIN / -1`, the remainder Euclidean.
    fn int_div_mod(&mut self, a: Value, b: Value, modulo: bool) -> Value {
        let zero = self.b.ins().iconst(types::I32, 0);
        let one = self.b.ins().iconst(types::I32, 1);
        let b_zero = self.b.ins().icmp_imm_s(IntCC::Equal, b, 0);
        let a_min = self
            .b
            .ins()
            .icmp_imm_s(IntCC::Equal, a, i64::from(i32::MIN));
        let b_neg1 = self.b.ins().icmp_imm_s(IntCC::Equal, b, -1);
        let overflow = self.b.ins().band(a_min, b_neg1);
        let bad = self.b.ins().bor(b_zero, overflow);
        // A divisor of 1 where the hardware would trap: a / 1 = a is
        // i32::MIN / -1 wrapped, and a % 1 = 0 is its remainder.
        let safe_b = self.b.ins().select(bad, one, b);
        let v = if modulo {
            let r = self.b.ins().srem(a, safe_b);
            let neg = self.b.ins().icmp_imm_s(IntCC::SignedLessThan, r, 0);
            let b_lt0 = self.b.ins().icmp_imm_s(IntCC::SignedLessThan, b, 0);
            let minus = self.b.ins().isub(r, b);
            let plus = self.b.ins().iadd(r, b);
            let up = self.b.ins().select(b_lt0, minus, plus);
            self.b.ins().select(neg, up, r)
        } else {
            self.b.ins().sdiv(a, safe_b)
        };
        self.b.ins().select(b_zero, zero, v)
    }

    /// `op` on each component of `a`.
    fn each(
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
    fn math_of_constants(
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

    fn math(&mut self, f: MathFn, args: &[Vec<Value>], w: usize) -> Res<Vec<Value>> {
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
}

/// How a four-lane `a / d` or `a mod d` (`d >= 2`) is computed for a
/// dividend known to lie in `[0, high]`.
#[derive(Clone, Copy)]
enum BoundedDivision {
    /// `high < d`: the quotient is 0 and the remainder `a`.
    Below,
    /// `(a * m) >> s`, a 32-bit multiply and a shift
    /// ([`small_divisor_magic`]).
    Magic { m: u32, s: u32 },
    /// `high + d < 2^24`: the f32 quotient `a / d`, truncated. Exact:
    /// `a` and `d` are f32 integers, and with `a = q d + r`, `0 <= r < d`,
    /// the exact `a / d` lies in `[q, q + 1 - 1/d]`, while rounding moves
    /// it by at most half an ulp, below `(q + 1) 2^-24 < 1/d`; so the
    /// rounded quotient is at least `q` (an f32) and below `q + 1`. The
    /// mod-289 hash's `(34x + 10) x`, below 2^22, takes this path.
    Float,
}

/// `(m, s)` with `floor(x * m / 2^s) == floor(x / d)` for every `x` in
/// `[0, high]` and `high * m < 2^32`, the smallest such `s`: with `m =
/// ceil(2^s / d)` and `e = m * d - 2^s`, `x * m / 2^s` is `x / d + x * e /
/// (d * 2^s)`, which stays below the next integer while `x * e < 2^s`.
fn small_divisor_magic(d: u64, high: u64) -> Option<(u32, u32)> {
    (0..32).find_map(|s| {
        let m = (1u64 << s).div_ceil(d);
        let e = m * d - (1u64 << s);
        (high * e < 1u64 << s && high * m < 1u64 << 32).then_some((m as u32, s))
    })
}

/// The multiplier and shift that divide a 32-bit integer by a constant
/// `d >= 2` with a multiply-high (Hacker's Delight, 2nd ed., section 10-4):
/// `q = ((mulhs(a, multiplier) [+ a if multiplier < 0]) >> shift) + (a < 0)`
/// is `a / d` truncated. Cranelift has the same computation, but not as a
/// public API, so Salt keeps its own with an exhaustive-edge test.
#[derive(Clone, Copy, Debug, PartialEq)]
struct DivisorMagic {
    multiplier: i32,
    shift: u32,
}

impl DivisorMagic {
    fn of(d: i32) -> DivisorMagic {
        assert!(d >= 2, "a divisor of 2 or more");
        let d = d as u32;
        let two31: u32 = 1 << 31;
        // The largest value whose remainder by d is d - 1, below 2^31.
        let anc = two31 - 1 - two31 % d;
        let mut p = 31u32;
        let (mut q1, mut r1) = (two31 / anc, two31 % anc);
        let (mut q2, mut r2) = (two31 / d, two31 % d);
        loop {
            p += 1;
            q1 = q1.wrapping_mul(2);
            r1 = r1.wrapping_mul(2);
            if r1 >= anc {
                q1 = q1.wrapping_add(1);
                r1 = r1.wrapping_sub(anc);
            }
            q2 = q2.wrapping_mul(2);
            r2 = r2.wrapping_mul(2);
            if r2 >= d {
                q2 = q2.wrapping_add(1);
                r2 = r2.wrapping_sub(d);
            }
            let delta = d - r2;
            if !(q1 < delta || (q1 == delta && r1 == 0)) {
                break;
            }
        }
        DivisorMagic {
            multiplier: q2.wrapping_add(1) as i32,
            shift: p - 32,
        }
    }

    /// The quotient as the four-lane code computes it, one lane.
    #[cfg(test)]
    fn divide(self, a: i32) -> i32 {
        let product = (i64::from(a) * i64::from(self.multiplier)) >> 32;
        let mut t = product as i32;
        if self.multiplier < 0 {
            t = t.wrapping_add(a);
        }
        (t >> self.shift).wrapping_add(((a as u32) >> 31) as i32)
    }
}

#[cfg(test)]
mod tests {
    use super::{small_divisor_magic, DivisorMagic};

    /// Every divisor up to 4,096, a spread of larger ones and i32::MAX,
    /// against the edge dividends and a sweep; the four-lane code computes
    /// exactly `DivisorMagic::divide`.
    #[test]
    fn divisor_magic_divides_exactly() {
        let mut divisors: Vec<i32> = (2..=4096).collect();
        divisors.extend((13..31).map(|k| (1 << k) + 1));
        divisors.extend((13..31).map(|k| (1 << k) - 1));
        divisors.extend([641, 6_700_417, 1_000_000_007, i32::MAX]);
        let mut dividends: Vec<i32> =
            vec![0, 1, -1, i32::MIN, i32::MIN + 1, i32::MAX, i32::MAX - 1];
        let mut x: u32 = 0x9E37_79B9;
        for _ in 0..2000 {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            dividends.push(x as i32);
        }
        dividends.extend(-3000..3000);
        for d in divisors {
            let magic = DivisorMagic::of(d);
            for k in [-2i64, -1, 0, 1, 2] {
                for base in [i64::from(i32::MIN), 0, i64::from(i32::MAX)] {
                    let n = base / i64::from(d) * i64::from(d) + k;
                    if let Ok(n) = i32::try_from(n) {
                        assert_eq!(magic.divide(n), n / d, "{n} / {d}");
                    }
                }
            }
            for &n in &dividends {
                assert_eq!(magic.divide(n), n / d, "{n} / {d} with {magic:?}");
            }
        }
    }

    /// The small-dividend magic divides every dividend of its range
    /// exactly, for every divisor up to 300 and ranges that reach the
    /// hashes' (a square below 61^2, Olano's; below 289 * 9,802, the
    /// mod-289 permutation's) and beyond; the ranges it refuses are
    /// refused because no shift satisfies both conditions.
    #[test]
    fn small_divisor_magic_divides_its_range_exactly() {
        let mut found = 0;
        for d in 2u64..=300 {
            for high in [d - 1, 255, 3600, 83_521, 1 << 17, 2_835_000] {
                let Some((m, s)) = small_divisor_magic(d, high) else {
                    continue;
                };
                found += 1;
                for x in 0..=high {
                    let q = (x as u32).wrapping_mul(m) >> s;
                    assert_eq!(u64::from(q), x / d, "{x} / {d} by ({m}, {s}) up to {high}");
                }
            }
        }
        assert!(found > 1000, "{found} magics");
        assert_eq!(small_divisor_magic(61, 3600).map(|(_, s)| s), Some(17));
        assert_eq!(small_divisor_magic(7, u64::from(u32::MAX)), None);
    }
}
