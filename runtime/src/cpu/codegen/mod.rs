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
//!   heavy arm that no lane takes: `control::SKIPPED_ARM_WEIGHT`), a loop runs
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
//!
//! In parts, after wasmtime's Cranelift translator: [`unit`] the module
//! plumbing (each function declared, built and defined once), `function`
//! the frame calling convention (the kernel's entry, a helper's
//! signature, locals, inputs, outputs), `control` the statements (masked
//! and branching side by side), `ops` the one match over operations,
//! `lanes` the SIMD helpers and x86-64's own instructions (each with the
//! portable path beside it, chosen by [`super::Isa`]), `divide` division
//! by constants. This file holds what they share: [`Gen`], the state of
//! one function being generated. Integer bounds come from
//! `salt_compiler::ir::ranges`.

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

mod control;
mod divide;
mod function;
mod lanes;
mod ops;
mod unit;

pub(crate) use unit::{compile_kernel, Unit};

/// Status: the run's deadline passed.
pub(super) const STATUS_DEADLINE: u32 = 1;
/// Status of [`Unit::sites`]`[0]`.
pub(super) const STATUS_FIRST_SITE: u32 = 2;

/// Where a run can stop.
#[derive(Clone, Debug)]
pub(super) enum Site {
    /// A loop past the iteration budget; the span is the interpreter's.
    Loop(Span),
    /// A `Fail` statement.
    Fail { span: Span, message: String },
}

/// A `format` call of the kernel (`Expr::Format`): its format, what each
/// argument is, and where it is. The code stores a lane's argument
/// components as 32-bit words (ids and integers as `i32`, the rest as
/// `f32`) and calls `salt_cpu_format` with the call's slot.
#[derive(Clone, Debug)]
pub struct FormatCall {
    pub format: String,
    /// Per argument: `None` for a string id, else its number of
    /// components (an `Int` is one, read as an integer: `Some(0)`).
    pub args: Vec<Option<usize>>,
    pub span: Span,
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

fn err<T>(m: impl Into<String>) -> Res<T> {
    Err(CompileError(m.into()))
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
        slots: Vec<SlotValues>,
    },
    /// A helper's arguments, per input its components.
    Params(Vec<Vec<Value>>),
}

/// Where the values of one kernel input lie (the code's values of the
/// frame's `cpu::InputSlot`): component `c` of the point
/// at lane `i` is the f32 at `base + 4 * (c * component_stride + i *
/// lane_stride)`.
#[derive(Clone, Copy)]
struct SlotValues {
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
    refs: HashMap<FuncId, FuncRef>,
    /// The native values of each emitted expression, per component.
    vals: Vec<Option<Vec<Value>>>,
    /// Bounds of integer values, by expression
    /// ([`salt_compiler::ir::ranges`]).
    bounds: Vec<Option<(i64, i64)>>,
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
    pub(super) fn new(
        unit: &'a mut Unit,
        k: &'a Kernel,
        b: FunctionBuilder<'f>,
        helpers: Vec<FuncId>,
        lanes: Lanes,
    ) -> Gen<'a, 'f> {
        Gen {
            unit,
            k,
            b,
            helpers,
            refs: HashMap::new(),
            vals: vec![None; k.exprs().len()],
            bounds: salt_compiler::ir::ranges::int_ranges(k),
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

    pub(super) fn ty(&self, ty: Ty) -> Type {
        clif_in(self.lanes, ty)
    }

    /// Seals every block and finalizes the function.
    pub(super) fn finish(self) {
        let cfg = self.unit.module.target_config();
        let mut b = self.b;
        b.seal_all_blocks();
        b.finalize(cfg);
    }

    /// Whether the code may use x86-64's own instructions
    /// ([`super::Isa::X86`]); each has a portable path beside it.
    pub(super) fn x86(&self) -> bool {
        self.unit.isa == super::Isa::X86
    }

    pub(super) fn four(&self) -> bool {
        self.lanes == Lanes::Four
    }

    /// A float constant in every lane.
    pub(super) fn fconst(&mut self, x: f32) -> Value {
        let v = self.b.ins().f32const(x);
        if self.four() {
            self.b.ins().splat(types::F32X4, v)
        } else {
            v
        }
    }

    /// A 32-bit integer constant in every lane.
    pub(super) fn iconst(&mut self, x: i64) -> Value {
        let v = self.b.ins().iconst(types::I32, x);
        if self.four() {
            self.b.ins().splat(types::I32X4, v)
        } else {
            v
        }
    }

    /// A boolean constant: 0/1 (i8), or a lane mask of 0/-1.
    pub(super) fn bconst(&mut self, b: bool) -> Value {
        if self.four() {
            self.iconst(-i64::from(b))
        } else {
            self.b.ins().iconst(types::I8, i64::from(b))
        }
    }

    pub(super) fn ptr(&self) -> Type {
        self.unit.ptr()
    }

    /// Bytes of one component in memory: a word, or four.
    pub(super) fn word_bytes(&self) -> i32 {
        if self.four() {
            16
        } else {
            4
        }
    }

    pub(super) fn get(&self, h: Handle<Expression>) -> Res<Vec<Value>> {
        match &self.vals[h.index()] {
            Some(v) => Ok(v.clone()),
            None => err(format!("{h:?} is used before it is emitted")),
        }
    }

    pub(super) fn get1(&self, h: Handle<Expression>) -> Res<Value> {
        Ok(self.get(h)?[0])
    }

    pub(super) fn func_ref(&mut self, id: FuncId) -> FuncRef {
        if let Some(r) = self.refs.get(&id) {
            return *r;
        }
        let r = self.unit.module.declare_func_in_func(id, self.b.func);
        self.refs.insert(id, r);
        r
    }

    pub(super) fn call_import(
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
    pub(super) fn after_terminator(&mut self) {
        let next = self.b.create_block();
        self.b.switch_to_block(next);
    }

    /// Returns `status` from the function when it is nonzero.
    pub(super) fn propagate(&mut self, status: Value) {
        let fail = self.b.create_block();
        let ok = self.b.create_block();
        self.b.ins().brif(status, fail, &[], ok, &[]);
        self.b.switch_to_block(fail);
        self.b.ins().return_(&[status]);
        self.b.switch_to_block(ok);
    }

    pub(super) fn load_scalar(&mut self, ty: Type, addr: Value, offset: i32) -> Value {
        self.b.ins().load(ty, MemFlagsData::trusted(), addr, offset)
    }

    /// A stack slot of `words` 4-byte words for a callee's results.
    pub(super) fn scratch(&mut self, words: u32) -> StackSlot {
        self.b.create_sized_stack_slot(StackSlotData::new(
            StackSlotKind::ExplicitSlot,
            4 * words,
            2,
        ))
    }

    /// A value as the 32-bit word memory holds (booleans widened).
    pub(super) fn b_store_word(&mut self, v: Value) -> Value {
        if self.b.func.dfg.value_type(v) == types::I8 {
            self.b.ins().uextend(types::I32, v)
        } else {
            v
        }
    }

    /// A word read back as a value of type `ty`.
    pub(super) fn load_word(&mut self, ty: Ty, addr: Value, offset: i32) -> Value {
        let fl = MemFlagsData::trusted();
        match self.ty(ty) {
            types::I8 => {
                let w = self.b.ins().load(types::I32, fl, addr, offset);
                self.b.ins().ireduce(types::I8, w)
            }
            t => self.b.ins().load(t, fl, addr, offset),
        }
    }
}
