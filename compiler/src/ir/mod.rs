//! Salt's IR: one shading kernel as typed expressions in an arena and
//! structured control flow that maps one-to-one onto naga's.
//!
//! Semantics, in naga's terms:
//! - An [`Expression`] is a value; it is computed when a [`Stmt::Emit`]
//!   range covering its handle runs. Every expression is covered by exactly
//!   one `Emit`, and an expression comes after every expression it uses.
//!   Expressions emitted in a block may be used in blocks nested in it.
//! - Locals are the only mutable state. [`Stmt::Store`] writes a local in
//!   the lanes that are active; `Load` reads it at the point it is emitted.
//! - Control flow is structured: `If`, `Loop { body, continuing }` with
//!   `Break`/`Continue` (innermost loop only). Multi-level `break n`,
//!   `return` from inlined functions and from the shader are lowered to
//!   flag locals checked after each loop.
//! - Numbers follow the GPU: f32 arithmetic (f64 in the interpreter's f64
//!   mode), `mod(a, b) = a - b * floor(a / b)`, `x / 0` is IEEE (inf/NaN),
//!   an out-of-range array index is clamped to the array, `Int` is i32 with
//!   wrapping arithmetic, float-to-int conversion saturates
//!   ([`float_to_int`]).
//! - The kernel's inputs (shading-point globals) are read-only; its outputs
//!   are the final values of locals named in [`Kernel::outputs`].

pub mod deriv;
mod print;
pub mod typifier;
pub mod validate;

use crate::diag::Span;
use std::fmt;
use std::marker::PhantomData;

pub use print::print_kernel;

/// A typed index into an [`Arena`].
pub struct Handle<T> {
    index: u32,
    _marker: PhantomData<fn() -> T>,
}

impl<T> Handle<T> {
    pub fn new(index: usize) -> Handle<T> {
        Handle {
            index: index as u32,
            _marker: PhantomData,
        }
    }
    pub fn index(self) -> usize {
        self.index as usize
    }
}

impl<T> Clone for Handle<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Handle<T> {}
impl<T> PartialEq for Handle<T> {
    fn eq(&self, o: &Self) -> bool {
        self.index == o.index
    }
}
impl<T> Eq for Handle<T> {}
impl<T> std::hash::Hash for Handle<T> {
    fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
        self.index.hash(h)
    }
}
impl<T> fmt::Debug for Handle<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "%{}", self.index)
    }
}

/// Items with their source spans, addressed by [`Handle`].
pub struct Arena<T> {
    items: Vec<T>,
    spans: Vec<Span>,
}

impl<T> Default for Arena<T> {
    fn default() -> Self {
        Arena {
            items: Vec::new(),
            spans: Vec::new(),
        }
    }
}

impl<T: Clone> Clone for Arena<T> {
    fn clone(&self) -> Self {
        Arena {
            items: self.items.clone(),
            spans: self.spans.clone(),
        }
    }
}

impl<T> Arena<T> {
    pub fn append(&mut self, item: T, span: Span) -> Handle<T> {
        self.items.push(item);
        self.spans.push(span);
        Handle::new(self.items.len() - 1)
    }
    pub fn len(&self) -> usize {
        self.items.len()
    }
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }
    pub fn span(&self, h: Handle<T>) -> Span {
        self.spans[h.index()]
    }
    pub fn iter(&self) -> impl Iterator<Item = (Handle<T>, &T)> {
        self.items
            .iter()
            .enumerate()
            .map(|(i, t)| (Handle::new(i), t))
    }
}

impl<T> std::ops::Index<Handle<T>> for Arena<T> {
    type Output = T;
    fn index(&self, h: Handle<T>) -> &T {
        &self.items[h.index()]
    }
}

/// Value types of the IR. All of RSL's triples are `Vec3`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Ty {
    Bool,
    Int,
    Float,
    Vec3,
    Mat4,
    /// An index into [`Kernel::strings`]; strings are uniform.
    Str,
}

impl Ty {
    /// Number of scalar components.
    pub fn width(self) -> usize {
        match self {
            Ty::Vec3 => 3,
            Ty::Mat4 => 16,
            _ => 1,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnaryOp {
    Neg,
    Not,
}

/// Component-wise binary operators (both operands of one type, except
/// `Mul`/`Div` of `Vec3` by `Float` and matrix products).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    /// `a - b * floor(a / b)` (RSL and GLSL `mod`, not C's `%`).
    Mod,
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
    And,
    Or,
    /// Integer bitwise operators (used by noise hashes). On `Int`, `Mod`
    /// is Euclidean (result in [0, |b|)), `Shr` is a logical shift of the
    /// 32-bit pattern, `Add`/`Sub`/`Mul` wrap.
    BitAnd,
    BitXor,
    Shr,
    Shl,
}

/// Built-in functions the backends implement directly. Each maps onto a
/// WGSL built-in (or a short WGSL sequence documented on the variant).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MathFn {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Pow,
    Exp,
    Log,
    Sqrt,
    InverseSqrt,
    Abs,
    Sign,
    Floor,
    Ceil,
    /// Round half away from zero (RSL), not WGSL's half-to-even.
    Round,
    Min,
    Max,
    Clamp,
    Mix,
    Step,
    Smoothstep,
    Dot,
    Cross,
    Length,
    Normalize,
    /// `m * p` with w = 1 and the perspective divide.
    TransformPoint,
    /// `m * v` with w = 0.
    TransformVector,
    /// `transpose(inverse(m)) * n`.
    TransformNormal,
    MatMul,
    Inverse,
    Determinant,
    Transpose,
}

impl MathFn {
    pub fn name(self) -> &'static str {
        use MathFn::*;
        match self {
            Sin => "sin",
            Cos => "cos",
            Tan => "tan",
            Asin => "asin",
            Acos => "acos",
            Atan => "atan",
            Atan2 => "atan2",
            Pow => "pow",
            Exp => "exp",
            Log => "log",
            Sqrt => "sqrt",
            InverseSqrt => "inversesqrt",
            Abs => "abs",
            Sign => "sign",
            Floor => "floor",
            Ceil => "ceil",
            Round => "round",
            Min => "min",
            Max => "max",
            Clamp => "clamp",
            Mix => "mix",
            Step => "step",
            Smoothstep => "smoothstep",
            Dot => "dot",
            Cross => "cross",
            Length => "length",
            Normalize => "normalize",
            TransformPoint => "transform_point",
            TransformVector => "transform_vector",
            TransformNormal => "transform_normal",
            MatMul => "matmul",
            Inverse => "inverse",
            Determinant => "determinant",
            Transpose => "transpose",
        }
    }
}

/// Which noise function an intrinsic call is (RSL's family).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NoiseKind {
    /// `noise`: unsigned, [0, 1].
    Noise,
    /// `snoise`: signed, [-1, 1].
    Snoise,
    /// `pnoise`: unsigned and periodic; the last arguments are the periods.
    Pnoise,
    /// `cellnoise`: constant per unit cell, [0, 1).
    Cell,
}

/// A pure helper function of the kernel (each used noise expansion is
/// one, e.g. `salt_snoise_olano_3`). Its body is a kernel whose inputs are
/// the parameters, whose body is a single `Emit`, and whose value is
/// `result`.
#[derive(Clone)]
pub struct Function {
    pub name: String,
    pub body: Kernel,
    pub result: Handle<Expression>,
}

/// A constant table (permutation, gradient vectors), read by [`Expr::Table`].
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub name: String,
    /// `Int` or `Float`.
    pub ty: Ty,
    pub data: Vec<f64>,
}

/// A noise texture the runtime generates and binds: Olano's factored
/// planes (zconst, zgrad, wgrad) over one 61 x 61 hash period.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct NoiseTexture {
    pub texels_per_unit: u32,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Float(f64),
    Int(i32),
    Bool(bool),
    Str(u32),
    /// Builds a `Vec3` from 3 floats or a `Mat4` from 16 (row-major).
    Compose(Vec<Handle<Expression>>),
    /// A float copied into every component of a `Vec3` (or `diag` of a `Mat4`).
    Splat(Handle<Expression>),
    /// One component of a `Vec3`/`Mat4`.
    Extract(Handle<Expression>, u8),
    /// A shading-point input (index into [`Kernel::inputs`]).
    Input(u32),
    Load(Handle<Local>),
    /// `local[index]` of an array local; the index is clamped.
    LoadElem(Handle<Local>, Handle<Expression>),
    Unary(UnaryOp, Handle<Expression>),
    Binary(BinaryOp, Handle<Expression>, Handle<Expression>),
    Select {
        cond: Handle<Expression>,
        accept: Handle<Expression>,
        reject: Handle<Expression>,
    },
    Math(MathFn, Vec<Handle<Expression>>),
    /// Numeric conversion to the expression's type (float <-> int, bool -> float).
    Convert(Handle<Expression>),
    /// A call of `Kernel::functions[index]`.
    Call(u32, Vec<Handle<Expression>>),
    /// `tables[table][index]`, the index wrapped into the table.
    Table(u32, Handle<Expression>),
    /// Texel (x, y) of the top-level kernel's `noise_textures[texture]`
    /// (also inside helper functions), coordinates wrapped
    /// (an exact load, WGSL `textureLoad`). A `Vec3`.
    NoiseTexel {
        texture: u32,
        x: Handle<Expression>,
        y: Handle<Expression>,
    },
    /// Bilinear filtering by the texture unit at (x, y) in texels
    /// (WGSL `textureSampleLevel` with a repeating linear sampler). A `Vec3`.
    NoiseSample {
        texture: u32,
        x: Handle<Expression>,
        y: Handle<Expression>,
    },
    /// `random()`: uniform in [0, 1) per component, deterministic per
    /// shading point and call site.
    Random {
        site: u32,
    },
    /// `texture(name, s, t)` (bilinear, repeat) of an image file.
    Texture {
        file: u32,
        channel: Handle<Expression>,
        s: Handle<Expression>,
        t: Handle<Expression>,
    },
    /// `environment(name, dir)`: a latitude-longitude image.
    Environment {
        file: u32,
        channel: Handle<Expression>,
        dir: Handle<Expression>,
    },
    /// Derivative of a value with respect to the surface parameter u
    /// (`Du`), or v (`Dv`). Lowering writes it; [`deriv::differentiate`]
    /// replaces it by forward-mode tangents, so backends never see it.
    Deriv {
        value: Handle<Expression>,
        wrt_v: bool,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Expression {
    pub expr: Expr,
    pub ty: Ty,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Local {
    pub name: String,
    pub ty: Ty,
    /// `Some(n)` for an array of n elements.
    pub len: Option<u32>,
}

pub type Block = Vec<Stmt>;

#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// Computes expressions `start..end` (handle indices).
    Emit(u32, u32),
    Store {
        local: Handle<Local>,
        value: Handle<Expression>,
    },
    StoreElem {
        local: Handle<Local>,
        index: Handle<Expression>,
        value: Handle<Expression>,
    },
    If {
        cond: Handle<Expression>,
        accept: Block,
        reject: Block,
    },
    /// Runs `body`, then `continuing`, until a `Break`. `Continue` jumps to
    /// `continuing`.
    Loop {
        body: Block,
        continuing: Block,
    },
    Break,
    Continue,
    /// `printf`: interpreter only (the GPU backend drops it with a note).
    Printf {
        format: String,
        args: Vec<Handle<Expression>>,
    },
}

/// A shading-point input the kernel reads (`P`, `N`, `s`, ...).
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    pub name: String,
    pub ty: Ty,
}

/// A value the kernel produces: the final value of `local`.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    pub name: String,
    pub ty: Ty,
    pub local: Handle<Local>,
}

/// One compiled shading kernel.
#[derive(Clone, Default)]
pub struct Kernel {
    pub name: String,
    pub exprs: Arena<Expression>,
    pub locals: Arena<Local>,
    pub inputs: Vec<Input>,
    pub outputs: Vec<Output>,
    /// String constants (texture and file names).
    pub strings: Vec<String>,
    /// The kernel's code. Named coordinate systems are `Mat4` inputs:
    /// `space:NAME` maps NAME to current space, `space_inv:NAME` the reverse.
    pub body: Block,
    pub functions: Vec<Function>,
    pub tables: Vec<Table>,
    pub noise_textures: Vec<NoiseTexture>,
}

impl Kernel {
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|i| i.name == name)
    }

    /// Whether the kernel has a `printf` (which only the interpreter runs).
    pub fn uses_printf(&self) -> bool {
        fn any(b: &Block) -> bool {
            b.iter().any(|s| match s {
                Stmt::Printf { .. } => true,
                Stmt::If { accept, reject, .. } => any(accept) || any(reject),
                Stmt::Loop { body, continuing } => any(body) || any(continuing),
                _ => false,
            })
        }
        any(&self.body)
    }

    /// Number of statements in the kernel, nested blocks included.
    pub fn stmt_count(&self) -> usize {
        fn count(b: &Block) -> usize {
            b.iter()
                .map(|s| match s {
                    Stmt::If { accept, reject, .. } => 1 + count(accept) + count(reject),
                    Stmt::Loop { body, continuing } => 1 + count(body) + count(continuing),
                    _ => 1,
                })
                .sum()
        }
        count(&self.body)
    }
}

/// The largest f32 below 2^31: where float-to-int conversion saturates.
pub const INT_CONVERSION_MAX: f64 = 2147483520.0;

/// Float to `Int` as the IR converts (`Convert`): truncation toward zero,
/// saturating to [-2^31, 2^31 - 128] (the f32 values an i32 holds, as
/// WGSL's `i32()` does on naga), NaN to 0.
pub fn float_to_int(x: f64) -> i32 {
    if x.is_nan() {
        0
    } else {
        x.clamp(-2147483648.0, INT_CONVERSION_MAX) as i32
    }
}

impl Expr {
    /// The same expression with every operand handle passed through `f`.
    pub fn map_operands(
        &self,
        mut f: impl FnMut(Handle<Expression>) -> Handle<Expression>,
    ) -> Expr {
        let mut all = |v: &[Handle<Expression>]| v.iter().map(|h| f(*h)).collect::<Vec<_>>();
        match self {
            Expr::Float(_) | Expr::Int(_) | Expr::Bool(_) | Expr::Str(_) | Expr::Input(_) => {
                self.clone()
            }
            Expr::Load(_) | Expr::Random { .. } => self.clone(),
            Expr::Compose(v) => Expr::Compose(all(v)),
            Expr::Math(m, v) => Expr::Math(*m, all(v)),
            Expr::Call(i, v) => Expr::Call(*i, all(v)),
            Expr::Splat(a) => Expr::Splat(all(&[*a])[0]),
            Expr::Extract(a, i) => Expr::Extract(all(&[*a])[0], *i),
            Expr::LoadElem(l, i) => Expr::LoadElem(*l, all(&[*i])[0]),
            Expr::Unary(op, a) => Expr::Unary(*op, all(&[*a])[0]),
            Expr::Convert(a) => Expr::Convert(all(&[*a])[0]),
            Expr::Table(t, i) => Expr::Table(*t, all(&[*i])[0]),
            Expr::Deriv { value, wrt_v } => Expr::Deriv {
                value: all(&[*value])[0],
                wrt_v: *wrt_v,
            },
            Expr::Binary(op, a, b) => {
                let v = all(&[*a, *b]);
                Expr::Binary(*op, v[0], v[1])
            }
            Expr::Select {
                cond,
                accept,
                reject,
            } => {
                let v = all(&[*cond, *accept, *reject]);
                Expr::Select {
                    cond: v[0],
                    accept: v[1],
                    reject: v[2],
                }
            }
            Expr::NoiseTexel { texture, x, y } => {
                let v = all(&[*x, *y]);
                Expr::NoiseTexel {
                    texture: *texture,
                    x: v[0],
                    y: v[1],
                }
            }
            Expr::NoiseSample { texture, x, y } => {
                let v = all(&[*x, *y]);
                Expr::NoiseSample {
                    texture: *texture,
                    x: v[0],
                    y: v[1],
                }
            }
            Expr::Texture {
                file,
                channel,
                s,
                t,
            } => {
                let v = all(&[*channel, *s, *t]);
                Expr::Texture {
                    file: *file,
                    channel: v[0],
                    s: v[1],
                    t: v[2],
                }
            }
            Expr::Environment { file, channel, dir } => {
                let v = all(&[*channel, *dir]);
                Expr::Environment {
                    file: *file,
                    channel: v[0],
                    dir: v[1],
                }
            }
        }
    }

    /// The operand handles of the expression.
    pub fn operands(&self) -> Vec<Handle<Expression>> {
        let mut v = Vec::new();
        self.map_operands(|h| {
            v.push(h);
            h
        });
        v
    }
}
