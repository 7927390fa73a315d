//! The type of an IR expression, derived from its operands (naga's
//! typifier). The validator checks every expression's recorded type
//! against it, so the rules here are the IR's typing rules: what each
//! operation accepts and what it yields.

use super::{BinaryOp, Expr, Kernel, MathFn, Ty, UnaryOp};
use std::fmt;

/// Why an expression has no type.
#[derive(Clone, Debug, PartialEq)]
pub enum TypeError {
    /// The operation does not take operands of these types.
    Operands { op: String, operands: Vec<Ty> },
    /// The wrong number of operands.
    Arity {
        op: String,
        expected: usize,
        got: usize,
    },
    /// A component index past the value's width.
    Component { index: u8, ty: Ty },
    /// An element read of a local that is not an array.
    NotAnArray { local: String },
    /// A whole-array read.
    ArrayLoad { local: String },
    /// The expression records one type, its operation yields another.
    Recorded { recorded: Ty, derived: Ty },
    /// A result type the operation cannot have.
    Result { op: String, ty: Ty },
}

impl fmt::Display for TypeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TypeError::Operands { op, operands } => {
                write!(f, "`{op}` does not take operands {operands:?}")
            }
            TypeError::Arity { op, expected, got } => {
                write!(f, "`{op}` takes {expected} operands, not {got}")
            }
            TypeError::Component { index, ty } => write!(f, "component {index} of a {ty:?}"),
            TypeError::NotAnArray { local } => write!(f, "`{local}` is not an array"),
            TypeError::ArrayLoad { local } => {
                write!(f, "`{local}` is an array, read by element only")
            }
            TypeError::Recorded { recorded, derived } => {
                write!(
                    f,
                    "recorded as {recorded:?} but its operation yields {derived:?}"
                )
            }
            TypeError::Result { op, ty } => write!(f, "`{op}` cannot yield a {ty:?}"),
        }
    }
}

/// What the typifier reads besides the expression's operands: the body
/// the expression is in (its arena, locals, inputs, functions, tables).
pub struct Context<'k> {
    pub kernel: &'k Kernel,
}

fn operands(op: impl Into<String>, tys: &[Ty]) -> TypeError {
    TypeError::Operands {
        op: op.into(),
        operands: tys.to_vec(),
    }
}

fn arity(op: impl Into<String>, expected: usize, got: usize) -> Result<(), TypeError> {
    if expected == got {
        Ok(())
    } else {
        Err(TypeError::Arity {
            op: op.into(),
            expected,
            got,
        })
    }
}

fn real(t: Ty) -> bool {
    matches!(t, Ty::Float | Ty::Vec3)
}

/// The type `expr` yields.
pub fn type_of(ctx: &Context, expr: &Expr) -> Result<Ty, TypeError> {
    let k = ctx.kernel;
    let t = |h: super::Handle<super::Expression>| k.exprs[h].ty;
    match expr {
        Expr::Float(_) => Ok(Ty::Float),
        Expr::Int(_) => Ok(Ty::Int),
        Expr::Bool(_) => Ok(Ty::Bool),
        Expr::Str(_) => Ok(Ty::Str),
        Expr::Format { format, args } => {
            let tys: Vec<Ty> = args.iter().map(|a| t(*a)).collect();
            if *format as usize >= k.strings.len() || tys.contains(&Ty::Bool) {
                return Err(operands("format", &tys));
            }
            Ok(Ty::Str)
        }
        Expr::Compose(parts) => {
            let tys: Vec<Ty> = parts.iter().map(|p| t(*p)).collect();
            if tys.iter().any(|x| *x != Ty::Float) {
                return Err(operands("compose", &tys));
            }
            match parts.len() {
                3 => Ok(Ty::Vec3),
                16 => Ok(Ty::Mat4),
                _ => Err(operands("compose", &tys)),
            }
        }
        Expr::Splat(a, to) => {
            if t(*a) != Ty::Float {
                return Err(operands("splat", &[t(*a)]));
            }
            match to {
                Ty::Vec3 | Ty::Mat4 => Ok(*to),
                _ => Err(TypeError::Result {
                    op: "splat".into(),
                    ty: *to,
                }),
            }
        }
        Expr::Extract(a, i) => {
            let ty = t(*a);
            if (*i as usize) < ty.width() && matches!(ty, Ty::Vec3 | Ty::Mat4) {
                Ok(Ty::Float)
            } else {
                Err(TypeError::Component { index: *i, ty })
            }
        }
        Expr::Input(i) => Ok(k.inputs[*i as usize].ty),
        Expr::Load(l) => {
            let local = &k.locals[*l];
            if local.len.is_some() {
                return Err(TypeError::ArrayLoad {
                    local: local.name.clone(),
                });
            }
            Ok(local.ty)
        }
        Expr::LoadElem(l, i) => {
            let local = &k.locals[*l];
            if local.len.is_none() {
                return Err(TypeError::NotAnArray {
                    local: local.name.clone(),
                });
            }
            if t(*i) != Ty::Int {
                return Err(operands("load element", &[t(*i)]));
            }
            Ok(local.ty)
        }
        Expr::Unary(op, a) => {
            let ty = t(*a);
            match (op, ty) {
                (UnaryOp::Neg, Ty::Int | Ty::Float | Ty::Vec3 | Ty::Mat4) => Ok(ty),
                (UnaryOp::Not, Ty::Bool) => Ok(Ty::Bool),
                _ => Err(operands(format!("{op:?}"), &[ty])),
            }
        }
        Expr::Binary(op, a, b) => binary(*op, t(*a), t(*b)),
        Expr::Select {
            cond,
            accept,
            reject,
        } => {
            let (c, a, r) = (t(*cond), t(*accept), t(*reject));
            if c != Ty::Bool || a != r {
                return Err(operands("select", &[c, a, r]));
            }
            Ok(a)
        }
        Expr::Math(f, args) => math(*f, &args.iter().map(|a| t(*a)).collect::<Vec<_>>()),
        Expr::Convert(a, to) => {
            let from = t(*a);
            match (from, to) {
                (Ty::Int | Ty::Bool, Ty::Float) | (Ty::Float, Ty::Int) => Ok(*to),
                _ => Err(operands(format!("convert to {to:?}"), &[from])),
            }
        }
        Expr::Call(f, args) => {
            let func = &k.functions[*f as usize];
            let params = &func.body.inputs;
            arity(&func.name, params.len(), args.len())?;
            let tys: Vec<Ty> = args.iter().map(|a| t(*a)).collect();
            if tys.iter().zip(params).any(|(a, p)| *a != p.ty) {
                return Err(operands(&func.name, &tys));
            }
            Ok(func.body.exprs[func.result].ty)
        }
        Expr::Table(tb, i) => {
            if t(*i) != Ty::Int {
                return Err(operands("table", &[t(*i)]));
            }
            Ok(k.tables[*tb as usize].ty)
        }
        Expr::NoiseTexel { x, y, .. } => {
            if (t(*x), t(*y)) != (Ty::Int, Ty::Int) {
                return Err(operands("noise texel", &[t(*x), t(*y)]));
            }
            Ok(Ty::Vec3)
        }
        Expr::NoiseSample { x, y, .. } => {
            if (t(*x), t(*y)) != (Ty::Float, Ty::Float) {
                return Err(operands("noise sample", &[t(*x), t(*y)]));
            }
            Ok(Ty::Vec3)
        }
        Expr::PointId => Ok(Ty::Int),
        Expr::SceneWords { at, width } => {
            if t(*at) != Ty::Int {
                return Err(operands("scene words", &[t(*at)]));
            }
            match width {
                1 => Ok(Ty::Float),
                3 => Ok(Ty::Vec3),
                _ => Err(operands(format!("{width} scene words"), &[t(*at)])),
            }
        }
        Expr::ImageSize { file, axis } => {
            if *axis > 1 || *file as usize >= k.strings.len() {
                return Err(operands("image size", &[]));
            }
            Ok(Ty::Int)
        }
        Expr::ImageTexel {
            channels,
            channel,
            x,
            y,
            ..
        } => {
            let tys = [t(*channel), t(*x), t(*y)];
            if tys != [Ty::Int; 3] {
                return Err(operands("image texel", &tys));
            }
            match channels {
                1 => Ok(Ty::Float),
                3 => Ok(Ty::Vec3),
                _ => Err(operands(
                    format!("image texel of {channels} channels"),
                    &tys,
                )),
            }
        }
        Expr::Deriv { value, .. } => {
            let ty = t(*value);
            if !real(ty) {
                return Err(operands("deriv", &[ty]));
            }
            Ok(ty)
        }
    }
}

/// The result of `a op b`.
pub fn binary(op: BinaryOp, a: Ty, b: Ty) -> Result<Ty, TypeError> {
    use BinaryOp::*;
    use Ty::*;
    let bad = || Err(operands(format!("{op:?}"), &[a, b]));
    match op {
        Add | Sub | Mul | Div | Mod => match (a, b) {
            (Int, Int) => Ok(Int),
            (Float, Float) => Ok(Float),
            (Vec3, Vec3) | (Vec3, Float) | (Float, Vec3) => Ok(Vec3),
            (Mat4, Mat4) if matches!(op, Add | Sub) => Ok(Mat4),
            (Mat4, Float) if op == Mul => Ok(Mat4),
            _ => bad(),
        },
        Eq | Ne => match (a, b) {
            (Int, Int) | (Float, Float) | (Vec3, Vec3) | (Bool, Bool) | (Str, Str) => Ok(Bool),
            _ => bad(),
        },
        Lt | Le | Gt | Ge => match (a, b) {
            (Int, Int) | (Float, Float) => Ok(Bool),
            _ => bad(),
        },
        And | Or => match (a, b) {
            (Bool, Bool) => Ok(Bool),
            _ => bad(),
        },
        BitAnd | BitXor | Shr | Shl => match (a, b) {
            (Int, Int) => Ok(Int),
            _ => bad(),
        },
        FlipSign => match (a, b) {
            (Float, Int) => Ok(Float),
            _ => bad(),
        },
    }
}

/// The result of a math function on arguments of these types.
pub fn math(f: MathFn, args: &[Ty]) -> Result<Ty, TypeError> {
    use MathFn::*;
    let name = f.name();
    arity(name, f.arity(), args.len())?;
    let bad = || Err(operands(name, args));
    match f {
        // Component-wise: every argument of one real type.
        Sin | Cos | Tan | Asin | Acos | Atan | Atan2 | Pow | Exp | Log | Sqrt | Abs | Floor
        | Ceil | Trunc | Min | Max | Fma => {
            if real(args[0]) && args.iter().all(|t| *t == args[0]) {
                Ok(args[0])
            } else {
                bad()
            }
        }
        Dot | Cross => {
            if args != [Ty::Vec3, Ty::Vec3] {
                return bad();
            }
            Ok(if f == Dot { Ty::Float } else { Ty::Vec3 })
        }
        Length => {
            if args != [Ty::Vec3] {
                return bad();
            }
            Ok(Ty::Float)
        }
    }
}
