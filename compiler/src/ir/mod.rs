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

mod builder;
pub mod deriv;
pub mod library;
pub mod opt;
mod parse;
mod print;
pub mod ranges;
pub mod rays;
pub mod scalar;
pub mod typifier;
pub mod validate;

pub use builder::Builder;

use crate::diag::Span;
use std::fmt;
use std::marker::PhantomData;

pub use parse::{parse_kernel, ParseError};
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

impl<T: PartialEq> PartialEq for Arena<T> {
    fn eq(&self, o: &Self) -> bool {
        self.items == o.items && self.spans == o.spans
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
    /// Drops the items from `len` on (a pass going back to a
    /// [`builder::Checkpoint`]).
    pub(crate) fn truncate(&mut self, len: usize) {
        self.items.truncate(len);
        self.spans.truncate(len);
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
/// `Mul`/`Div` of `Vec3` by `Float`, matrix products and `FlipSign`).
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
    /// `FlipSign(x, s)`: the `Float` `x` with its sign bit flipped where
    /// the `Int` `s` is negative (its bit 31 set), else `x` unchanged
    /// (Julia's `flipsign`). `-x` flips only the sign bit, so this is
    /// `s < 0 ? -x : x` bit for bit, NaN included: Perlin's gradient signs
    /// `bit k of h ? -x : x` are `FlipSign(x, h << (31 - k))`.
    FlipSign,
}

/// The elementary functions every backend provides natively (both WGSL
/// and Rust's `f32`/`f64` have them). Everything built on them —
/// `smoothstep`, `mix`, `clamp`, `round`, `normalize`, the transforms,
/// `inverse`, `random()`, image filtering — is written once, in
/// [`library`], as IR made of these.
///
/// Component-wise functions take arguments of one real type (`Float` or
/// `Vec3`); [`Builder::math`] splats floats beside triples.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MathFn {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    /// `atan2(y, x)`.
    Atan2,
    /// `x^y` for `x >= 0` (backends differ below 0: RSL's `pow` is
    /// [`Builder::pow`], which reaches this only with `|x|`).
    Pow,
    Exp,
    /// The natural logarithm.
    Log,
    Sqrt,
    Abs,
    Floor,
    Ceil,
    /// Rounding toward zero.
    Trunc,
    /// `if b < a { b } else { a }` (the first argument where unordered).
    Min,
    /// `if b > a { b } else { a }` (the first argument where unordered).
    Max,
    /// `x0 * y0 + x1 * y1 + x2 * y2`, in that order.
    Dot,
    Cross,
    /// `sqrt(dot(v, v))`.
    Length,
    /// `fma(a, b, c)`: `a * b + c` rounded once (IEEE 754's
    /// fusedMultiplyAdd; Rust's `mul_add`, WGSL's `fma`). The noise
    /// library writes its fades and lerps with it; no rule contracts a
    /// shader's own `a * b + c`, which rounds twice.
    Fma,
}

impl MathFn {
    /// Every function, for tables and tests.
    pub const ALL: [MathFn; 21] = [
        MathFn::Sin,
        MathFn::Cos,
        MathFn::Tan,
        MathFn::Asin,
        MathFn::Acos,
        MathFn::Atan,
        MathFn::Atan2,
        MathFn::Pow,
        MathFn::Exp,
        MathFn::Log,
        MathFn::Sqrt,
        MathFn::Abs,
        MathFn::Floor,
        MathFn::Ceil,
        MathFn::Trunc,
        MathFn::Min,
        MathFn::Max,
        MathFn::Dot,
        MathFn::Cross,
        MathFn::Length,
        MathFn::Fma,
    ];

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
            Abs => "abs",
            Floor => "floor",
            Ceil => "ceil",
            Trunc => "trunc",
            Min => "min",
            Max => "max",
            Dot => "dot",
            Cross => "cross",
            Length => "length",
            Fma => "fma",
        }
    }

    /// The function of that name (the textual IR's spelling).
    pub fn from_name(name: &str) -> Option<MathFn> {
        MathFn::ALL.into_iter().find(|f| f.name() == name)
    }

    /// How many arguments it takes.
    pub fn arity(self) -> usize {
        use MathFn::*;
        match self {
            Fma => 3,
            Atan2 | Pow | Min | Max | Dot | Cross => 2,
            Sin | Cos | Tan | Asin | Acos | Atan | Exp | Log | Sqrt | Abs | Floor | Ceil
            | Trunc | Length => 1,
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
/// one, e.g. `salt_snoise_olano_3`, and each tangent twin `NAME_d`). Its
/// body is a kernel whose inputs are the parameters, with no outputs;
/// its value is `result`, computed by the body.
#[derive(Clone)]
pub struct Function {
    pub name: String,
    pub body: Kernel,
    pub result: Handle<Expression>,
}

impl PartialEq for Function {
    fn eq(&self, o: &Self) -> bool {
        self.name == o.name && self.body == o.body && self.result == o.result
    }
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

/// An operation. The type each yields is [`typifier::type_of`]'s.
#[derive(Clone, Debug)]
pub enum Expr {
    Float(f64),
    Int(i32),
    Bool(bool),
    /// An index into the kernel's strings; strings are uniform.
    Str(u32),
    /// Builds a `Vec3` from 3 floats or a `Mat4` from 16 (row-major).
    Compose(Vec<Handle<Expression>>),
    /// A float copied into every component of a `Vec3`, or onto the
    /// diagonal of a `Mat4` (the other components 0): the type is given.
    Splat(Handle<Expression>, Ty),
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
    /// Numeric conversion to the given type: int -> float, bool -> float
    /// (0 or 1), float -> int (see [`float_to_int`]).
    Convert(Handle<Expression>, Ty),
    /// A call of the kernel's function `index`.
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
    /// The shading point's id (an `Int`, the bits of a u32): what
    /// `random()` hashes ([`library`]).
    PointId,
    /// The width (`axis` 0) or height (1) in texels of image file
    /// `strings[file]`, an `Int` of at least 1.
    ImageSize {
        file: u32,
        axis: u8,
    },
    /// Texel (x, y) of image file `strings[file]`, channels `channel` to
    /// `channel + channels - 1` (1 channel: a `Float`, 3: a `Vec3`);
    /// coordinates clamped to the image, channels to 0..=3 (RGBA). The
    /// top row is y = 0. Reading an image the runtime could not load is
    /// a run error at this expression.
    ImageTexel {
        file: u32,
        channels: u8,
        channel: Handle<Expression>,
        x: Handle<Expression>,
        y: Handle<Expression>,
    },
    /// A string built at run time (`format`, `concat` of strings chosen at
    /// run time): `strings[format]` with `args` in its fields (RSL's
    /// `%f %d %s %p %c %m`), interned: equal strings get equal ids, and
    /// a string of [`Kernel::strings`] gets its index there. The
    /// interpreter and the CPU backend build it; the GPU backend refuses
    /// a kernel that does.
    Format {
        format: u32,
        args: Vec<Handle<Expression>>,
    },
    /// Words `at .. at + width` of the run's ray scene (`width` 1: a
    /// `Float`, 3: a `Vec3`), each 0 past the scene's end or at a
    /// negative index: the triangles and the threaded hierarchy that rays
    /// cast from shaders meet, in [`rays`]' layout, which the runtime
    /// packs and binds (an empty scene, word 0 = 0 nodes, where it has
    /// none).
    SceneWords {
        at: Handle<Expression>,
        width: u8,
    },
    /// Derivative of a value with respect to the surface parameter u
    /// (`Du`), or v (`Dv`). Lowering writes it; [`deriv::differentiate`]
    /// replaces it by forward-mode tangents, so backends never see it.
    Deriv {
        value: Handle<Expression>,
        wrt_v: bool,
    },
}

/// Structural identity, floats by their bits (so `0.0` and `-0.0` differ
/// and a NaN equals itself): what value numbering needs.
impl PartialEq for Expr {
    fn eq(&self, o: &Expr) -> bool {
        use Expr::*;
        match (self, o) {
            (Float(a), Float(b)) => a.to_bits() == b.to_bits(),
            (Int(a), Int(b)) => a == b,
            (Bool(a), Bool(b)) => a == b,
            (Str(a), Str(b)) => a == b,
            (Compose(a), Compose(b)) => a == b,
            (Splat(a, t), Splat(b, u)) => a == b && t == u,
            (Extract(a, i), Extract(b, j)) => a == b && i == j,
            (Input(a), Input(b)) => a == b,
            (Load(a), Load(b)) => a == b,
            (LoadElem(a, i), LoadElem(b, j)) => a == b && i == j,
            (Unary(p, a), Unary(q, b)) => p == q && a == b,
            (Binary(p, a, b), Binary(q, c, d)) => p == q && a == c && b == d,
            (
                Select {
                    cond: a,
                    accept: b,
                    reject: c,
                },
                Select {
                    cond: d,
                    accept: e,
                    reject: f,
                },
            ) => a == d && b == e && c == f,
            (Math(f, a), Math(g, b)) => f == g && a == b,
            (Convert(a, t), Convert(b, u)) => a == b && t == u,
            (Call(f, a), Call(g, b)) => f == g && a == b,
            (Table(t, a), Table(u, b)) => t == u && a == b,
            (
                NoiseTexel {
                    texture: t,
                    x: a,
                    y: b,
                },
                NoiseTexel {
                    texture: u,
                    x: c,
                    y: d,
                },
            )
            | (
                NoiseSample {
                    texture: t,
                    x: a,
                    y: b,
                },
                NoiseSample {
                    texture: u,
                    x: c,
                    y: d,
                },
            ) => t == u && a == c && b == d,
            (PointId, PointId) => true,
            (ImageSize { file: f, axis: a }, ImageSize { file: g, axis: b }) => f == g && a == b,
            (
                ImageTexel {
                    file: f,
                    channels: n,
                    channel: c,
                    x,
                    y,
                },
                ImageTexel {
                    file: g,
                    channels: m,
                    channel: d,
                    x: x2,
                    y: y2,
                },
            ) => f == g && n == m && c == d && x == x2 && y == y2,
            (Deriv { value: a, wrt_v: p }, Deriv { value: b, wrt_v: q }) => a == b && p == q,
            (Format { format: f, args: a }, Format { format: g, args: b }) => f == g && a == b,
            (SceneWords { at: a, width: n }, SceneWords { at: b, width: m }) => a == b && n == m,
            _ => false,
        }
    }
}

impl Eq for Expr {}

impl std::hash::Hash for Expr {
    fn hash<S: std::hash::Hasher>(&self, state: &mut S) {
        std::mem::discriminant(self).hash(state);
        match self {
            Expr::Float(v) => v.to_bits().hash(state),
            Expr::Int(v) => v.hash(state),
            Expr::Bool(v) => v.hash(state),
            Expr::Str(v) | Expr::Input(v) => v.hash(state),
            Expr::Splat(_, t) | Expr::Convert(_, t) => t.hash(state),
            Expr::Extract(_, i) => i.hash(state),
            Expr::Load(l) | Expr::LoadElem(l, _) => l.hash(state),
            Expr::Unary(op, _) => (*op as u8).hash(state),
            Expr::Binary(op, ..) => (*op as u8).hash(state),
            Expr::Math(f, _) => f.hash(state),
            Expr::Call(f, _) | Expr::Table(f, _) => f.hash(state),
            Expr::NoiseTexel { texture, .. } | Expr::NoiseSample { texture, .. } => {
                texture.hash(state)
            }
            Expr::ImageSize { file, axis } => (file, axis).hash(state),
            Expr::ImageTexel { file, channels, .. } => (file, channels).hash(state),
            Expr::Deriv { wrt_v, .. } => wrt_v.hash(state),
            Expr::Format { format, .. } => format.hash(state),
            Expr::SceneWords { width, .. } => width.hash(state),
            Expr::Compose(_) | Expr::Select { .. } | Expr::PointId => {}
        }
        for o in self.operands() {
            o.hash(state);
        }
    }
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
    /// `continuing`. `span` is where the loop's diagnostics point (the
    /// loop budget error): its condition, or the loop statement.
    Loop {
        body: Block,
        continuing: Block,
        span: Span,
    },
    Break,
    Continue,
    /// `printf`: interpreter only (the GPU backend drops it with a note).
    Printf {
        format: String,
        args: Vec<Handle<Expression>>,
    },
    /// Stops the run with an error, `message` at the source of `at` (an
    /// expression already emitted): a resizable array grown past its
    /// capacity. The interpreter returns it; the GPU flags the point's
    /// status.
    Fail {
        message: String,
        at: Handle<Expression>,
    },
}

impl Stmt {
    /// A `break`, `continue`, `printf` or `Fail` with its operand handles
    /// passed through `f` (what a rewriting pass copies as it is); `None`
    /// for the other statements.
    pub fn map_leaf(
        &self,
        mut f: impl FnMut(Handle<Expression>) -> Handle<Expression>,
    ) -> Option<Stmt> {
        match self {
            Stmt::Break => Some(Stmt::Break),
            Stmt::Continue => Some(Stmt::Continue),
            Stmt::Printf { format, args } => Some(Stmt::Printf {
                format: format.clone(),
                args: args.iter().map(|a| f(*a)).collect(),
            }),
            Stmt::Fail { message, at } => Some(Stmt::Fail {
                message: message.clone(),
                at: f(*at),
            }),
            Stmt::Emit(..)
            | Stmt::Store { .. }
            | Stmt::StoreElem { .. }
            | Stmt::If { .. }
            | Stmt::Loop { .. } => None,
        }
    }
}

/// Calls `f` on every statement of `b`, each before the statements
/// nested in it, in order: the one block walker the kernel's queries
/// share.
pub fn visit_stmts(b: &[Stmt], f: &mut impl FnMut(&Stmt)) {
    for s in b {
        f(s);
        match s {
            Stmt::If { accept, reject, .. } => {
                visit_stmts(accept, f);
                visit_stmts(reject, f);
            }
            Stmt::Loop {
                body, continuing, ..
            } => {
                visit_stmts(body, f);
                visit_stmts(continuing, f);
            }
            Stmt::Emit(..)
            | Stmt::Store { .. }
            | Stmt::StoreElem { .. }
            | Stmt::Break
            | Stmt::Continue
            | Stmt::Printf { .. }
            | Stmt::Fail { .. } => {}
        }
    }
}

/// Every store of a block and its nested blocks: the local and the value.
pub fn stores_in(b: &Block, out: &mut Vec<(Handle<Local>, Handle<Expression>)>) {
    visit_stmts(b, &mut |s| {
        if let Stmt::Store { local, value } | Stmt::StoreElem { local, value, .. } = s {
            out.push((*local, *value));
        }
    });
}

/// What a kernel input is. The runtime binds each kind in one place
/// (`salt_runtime::kernel::bind`), so a kernel's interface is typed, not a
/// naming convention.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum InputKind {
    /// A shading global (`P`, `N`, `s`, `du`, `Cs`, ...).
    Global(String),
    /// The matrix from coordinate system `name` to current space, or from
    /// current space to `name` when `inverse`.
    Space { name: String, inverse: bool },
    /// The derivative of global `of` along the surface parameter u, or v
    /// when `wrt_v` (added by `ir::deriv` for the globals that vary).
    Tangent { of: String, wrt_v: bool },
    /// A value the caller supplies by name: a helper function's parameter,
    /// or the coordinates of an evaluation kernel (`salt eval`).
    Param(String),
}

impl InputKind {
    /// The input's name as printed (`P`, `space:world`,
    /// `space_inv:shader`, `Du:P`, `x`); [`InputKind::parse`] reads it back.
    pub fn name(&self) -> String {
        match self {
            InputKind::Global(n) | InputKind::Param(n) => n.clone(),
            InputKind::Space { name, inverse } => {
                format!("{}:{name}", if *inverse { "space_inv" } else { "space" })
            }
            InputKind::Tangent { of, wrt_v } => {
                format!("{}:{of}", if *wrt_v { "Dv" } else { "Du" })
            }
        }
    }

    /// The kind a printed name stands for; `globals` decides whether a
    /// plain name is a global or a parameter.
    pub fn parse(text: &str, is_global: impl Fn(&str) -> bool) -> InputKind {
        let split = text.split_once(':');
        match split {
            Some(("space", n)) => InputKind::Space {
                name: n.into(),
                inverse: false,
            },
            Some(("space_inv", n)) => InputKind::Space {
                name: n.into(),
                inverse: true,
            },
            Some(("Du", n)) => InputKind::Tangent {
                of: n.into(),
                wrt_v: false,
            },
            Some(("Dv", n)) => InputKind::Tangent {
                of: n.into(),
                wrt_v: true,
            },
            _ if is_global(text) => InputKind::Global(text.into()),
            _ => InputKind::Param(text.into()),
        }
    }
}

/// A shading-point input the kernel reads.
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    pub kind: InputKind,
    pub ty: Ty,
}

impl Input {
    /// The input's printed name (see [`InputKind::name`]).
    pub fn name(&self) -> String {
        self.kind.name()
    }

    /// Whether this is global `name`.
    pub fn is_global(&self, name: &str) -> bool {
        matches!(&self.kind, InputKind::Global(n) if n == name)
    }
}

/// A value the kernel produces: the final value of `local`.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    pub name: String,
    pub ty: Ty,
    pub local: Handle<Local>,
}

/// One compiled shading kernel (or, as a [`Function`]'s body, one helper).
/// Built by a [`Builder`] (or an IR-to-IR pass of this module) and read
/// through its accessors: backends see kernels only as `&Kernel`, and
/// every kernel they see has passed [`validate::validate`].
#[derive(Clone, Default)]
pub struct Kernel {
    name: String,
    exprs: Arena<Expression>,
    locals: Arena<Local>,
    inputs: Vec<Input>,
    outputs: Vec<Output>,
    /// String constants (texture and file names).
    strings: Vec<String>,
    /// The kernel's code.
    body: Block,
    functions: Vec<Function>,
    tables: Vec<Table>,
    noise_textures: Vec<NoiseTexture>,
}

/// Structural identity, spans included and floats (constants and table
/// entries) by their bits: the same code and the same diagnostics, what a
/// cache of compiled kernels needs (`salt_runtime::cpu::compiled`).
impl PartialEq for Kernel {
    fn eq(&self, o: &Self) -> bool {
        let same_tables = self.tables.len() == o.tables.len()
            && self.tables.iter().zip(&o.tables).all(|(a, b)| {
                a.name == b.name
                    && a.ty == b.ty
                    && a.data.len() == b.data.len()
                    && a.data
                        .iter()
                        .zip(&b.data)
                        .all(|(x, y)| x.to_bits() == y.to_bits())
            });
        self.name == o.name
            && self.exprs == o.exprs
            && self.locals == o.locals
            && self.inputs == o.inputs
            && self.outputs == o.outputs
            && self.strings == o.strings
            && self.body == o.body
            && self.functions == o.functions
            && same_tables
            && self.noise_textures == o.noise_textures
    }
}

impl Kernel {
    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn exprs(&self) -> &Arena<Expression> {
        &self.exprs
    }
    pub fn locals(&self) -> &Arena<Local> {
        &self.locals
    }
    pub fn inputs(&self) -> &[Input] {
        &self.inputs
    }
    pub fn outputs(&self) -> &[Output] {
        &self.outputs
    }
    pub fn strings(&self) -> &[String] {
        &self.strings
    }
    pub fn body(&self) -> &Block {
        &self.body
    }
    pub fn functions(&self) -> &[Function] {
        &self.functions
    }
    pub fn tables(&self) -> &[Table] {
        &self.tables
    }
    pub fn noise_textures(&self) -> &[NoiseTexture] {
        &self.noise_textures
    }

    /// Whether the kernel or one of its functions reads noise texture
    /// `texture` through its filtering sampler (`Expr::NoiseSample`), not
    /// only texel by texel.
    pub fn samples_noise_texture(&self, texture: u32) -> bool {
        std::iter::once(self)
            .chain(self.functions.iter().map(|f| &f.body))
            .any(|k| {
                k.exprs.iter().any(
                    |(_, e)| matches!(e.expr, Expr::NoiseSample { texture: t, .. } if t == texture),
                )
            })
    }

    /// The image files the kernel reads (indices into [`Kernel::strings`]),
    /// each once, in order of their first lookup, with its span.
    pub fn image_files(&self) -> Vec<(u32, Span)> {
        let mut files: Vec<(u32, Span)> = Vec::new();
        for (h, e) in self.exprs.iter() {
            if let Expr::ImageTexel { file, .. } | Expr::ImageSize { file, .. } = e.expr {
                if !files.iter().any(|(f, _)| *f == file) {
                    files.push((file, self.exprs.span(h)));
                }
            }
        }
        files
    }

    /// Renames the kernel (a network's kernel takes its object's name).
    pub fn set_name(&mut self, name: impl Into<String>) {
        self.name = name.into();
    }

    pub fn input_index(&self, kind: &InputKind) -> Option<usize> {
        self.inputs.iter().position(|i| i.kind == *kind)
    }

    /// The expression behind a handle.
    pub fn expr(&self, h: Handle<Expression>) -> &Expression {
        &self.exprs[h]
    }

    /// The kernel's `Fail` statements in order (the GPU numbers them so):
    /// each message and the source it points at.
    pub fn failures(&self) -> Vec<(String, Span)> {
        let mut out = Vec::new();
        visit_stmts(&self.body, &mut |s| {
            if let Stmt::Fail { message, at } = s {
                out.push((message.clone(), self.exprs.span(*at)));
            }
        });
        out
    }

    /// Whether the kernel has a `printf` (which only the interpreter runs).
    pub fn uses_printf(&self) -> bool {
        any_stmt(&self.body, &|s| matches!(s, Stmt::Printf { .. }))
    }

    /// Whether the kernel or one of its helpers reads the point's id
    /// (`random()` seeds from it): the GPU binds `point_ids` only then.
    pub fn uses_point_ids(&self) -> bool {
        std::iter::once(self)
            .chain(self.functions.iter().map(|f| &f.body))
            .any(|k| k.exprs.iter().any(|(_, e)| matches!(e.expr, Expr::PointId)))
    }

    /// Whether the kernel or one of its helpers reads the ray scene
    /// ([`Expr::SceneWords`]): the runtime builds and binds one only then.
    pub fn uses_rays(&self) -> bool {
        std::iter::once(self)
            .chain(self.functions.iter().map(|f| &f.body))
            .any(|k| {
                k.exprs
                    .iter()
                    .any(|(_, e)| matches!(e.expr, Expr::SceneWords { .. }))
            })
    }

    /// Whether a point can stop early in the kernel or one of its helpers:
    /// a loop (bounded by the iteration budget) or a `Fail`. The GPU binds
    /// and reads back `status` only then.
    pub fn can_stop(&self) -> bool {
        std::iter::once(self)
            .chain(self.functions.iter().map(|f| &f.body))
            .any(|k| {
                any_stmt(&k.body, &|s| {
                    matches!(s, Stmt::Loop { .. } | Stmt::Fail { .. })
                })
            })
    }

    /// Number of statements in the kernel, nested blocks included.
    pub fn stmt_count(&self) -> usize {
        let mut n = 0;
        visit_stmts(&self.body, &mut |_| n += 1);
        n
    }
}

/// Whether `b` or a block nested in it has a statement `f` holds for.
fn any_stmt(b: &Block, f: &impl Fn(&Stmt) -> bool) -> bool {
    let mut found = false;
    visit_stmts(b, &mut |s| found |= f(s));
    found
}

/// A kernel shows as its textual IR.
impl fmt::Debug for Kernel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&print_kernel(self))
    }
}

/// The largest f32 below 2^31: where float-to-int conversion saturates.
pub const INT_CONVERSION_MAX: f64 = 2147483520.0;

/// Float to `Int` as the IR converts (`Convert`): truncation toward zero,
/// saturating to [-2^31, 2^31 - 128] (the f32 values an i32 holds, as
/// WGSL's `i32()` does on naga), NaN to 0.
#[inline]
pub fn float_to_int(x: f64) -> i32 {
    if x.is_nan() {
        0
    } else {
        x.clamp(-2147483648.0, INT_CONVERSION_MAX) as i32
    }
}

impl Expr {
    /// Whether the expression is an operation a backend executes
    /// (constants, inputs and component extractions are free; table and
    /// texture reads are counted apart).
    pub fn is_alu(&self) -> bool {
        match self {
            Expr::Float(_)
            | Expr::Int(_)
            | Expr::Bool(_)
            | Expr::Str(_)
            | Expr::Input(_)
            | Expr::PointId
            | Expr::Extract(..)
            | Expr::Table(..)
            | Expr::NoiseTexel { .. }
            | Expr::NoiseSample { .. }
            | Expr::ImageTexel { .. }
            | Expr::SceneWords { .. } => false,
            Expr::Compose(_)
            | Expr::Splat(..)
            | Expr::Load(_)
            | Expr::LoadElem(..)
            | Expr::Unary(..)
            | Expr::Binary(..)
            | Expr::Select { .. }
            | Expr::Math(..)
            | Expr::Convert(..)
            | Expr::Call(..)
            | Expr::ImageSize { .. }
            | Expr::Format { .. }
            | Expr::Deriv { .. } => true,
        }
    }

    /// The same expression with every operand handle passed through `f`.
    pub fn map_operands(
        &self,
        mut f: impl FnMut(Handle<Expression>) -> Handle<Expression>,
    ) -> Expr {
        let mut all = |v: &[Handle<Expression>]| v.iter().map(|h| f(*h)).collect::<Vec<_>>();
        match self {
            Expr::Float(_)
            | Expr::Int(_)
            | Expr::Bool(_)
            | Expr::Str(_)
            | Expr::Input(_)
            | Expr::Load(_)
            | Expr::PointId
            | Expr::ImageSize { .. } => self.clone(),
            Expr::Compose(v) => Expr::Compose(all(v)),
            Expr::Math(m, v) => Expr::Math(*m, all(v)),
            Expr::Call(i, v) => Expr::Call(*i, all(v)),
            Expr::Format { format, args } => Expr::Format {
                format: *format,
                args: all(args),
            },
            Expr::Splat(a, t) => Expr::Splat(all(&[*a])[0], *t),
            Expr::Extract(a, i) => Expr::Extract(all(&[*a])[0], *i),
            Expr::LoadElem(l, i) => Expr::LoadElem(*l, all(&[*i])[0]),
            Expr::Unary(op, a) => Expr::Unary(*op, all(&[*a])[0]),
            Expr::Convert(a, t) => Expr::Convert(all(&[*a])[0], *t),
            Expr::Table(t, i) => Expr::Table(*t, all(&[*i])[0]),
            Expr::SceneWords { at, width } => Expr::SceneWords {
                at: all(&[*at])[0],
                width: *width,
            },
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
            Expr::ImageTexel {
                file,
                channels,
                channel,
                x,
                y,
            } => {
                let v = all(&[*channel, *x, *y]);
                Expr::ImageTexel {
                    file: *file,
                    channels: *channels,
                    channel: v[0],
                    x: v[1],
                    y: v[2],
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
