//! Constant evaluation: an operation whose operands are all constants
//! becomes its value.
//!
//! Values are computed with the interpreter's own scalar semantics
//! ([`scalar`]), in both of its precisions: a float result is folded to
//! the f64 value where that value, read as f32 (as an f32 run reads every
//! float constant), is exactly the f32 result, and both are finite. So a
//! folded kernel runs bit-identically to the unfolded one in either
//! precision (and the GPU, which computes in f32, sees the value it would
//! compute on exact hardware). Integer and boolean results are exact in
//! both.

use super::super::scalar::{self, Real};
use super::super::{float_to_int, BinaryOp, Builder, Expr, Handle, Kernel, MathFn, Ty, UnaryOp};
use crate::diag::Span;

type H = Handle<super::super::Expression>;

/// A constant: a boolean, an integer or 1 or 3 float components.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Value {
    Bool(bool),
    Int(i32),
    Real(Vec<f64>),
}

/// The constant behind `h`, if it is one (constants, and splats and
/// compositions of float constants into triples).
pub(super) fn value_of(k: &Kernel, h: H) -> Option<Value> {
    let e = &k.exprs[h];
    match &e.expr {
        Expr::Float(v) => Some(Value::Real(vec![*v])),
        Expr::Int(v) => Some(Value::Int(*v)),
        Expr::Bool(v) => Some(Value::Bool(*v)),
        Expr::Splat(a, Ty::Vec3) => match value_of(k, *a)? {
            Value::Real(v) if v.len() == 1 => Some(Value::Real(vec![v[0]; 3])),
            Value::Real(_) | Value::Int(_) | Value::Bool(_) => None,
        },
        Expr::Compose(cs) if e.ty == Ty::Vec3 => cs
            .iter()
            .map(|c| match k.exprs[*c].expr {
                Expr::Float(v) => Some(v),
                _ => None,
            })
            .collect::<Option<Vec<f64>>>()
            .map(Value::Real),
        _ => None,
    }
}

/// The constant for a float result computed in both precisions, if it
/// is finite and gives the f32 result when rounded to f32.
fn agreed(single: f32, double: f64) -> Option<f64> {
    (single.is_finite() && double.is_finite() && (double as f32).to_bits() == single.to_bits())
        .then_some(double)
}

/// A boolean both precisions agree on.
fn agreed_bool(single: bool, double: bool) -> Option<bool> {
    (single == double).then_some(single)
}

/// Component `c` of a real value (a scalar broadcasts).
fn at(v: &[f64], c: usize) -> f64 {
    v[if v.len() == 1 { 0 } else { c }]
}

fn real_op(op: BinaryOp, x: &[f64], y: &[f64], width: usize) -> Option<Value> {
    let n = x.len().max(y.len());
    if scalar::compare(op, 0.0, 0.0).is_some() {
        let truth = if n > 1 {
            // Eq/Ne of triples: all components equal / any differs.
            let single = (0..n).all(|c| at(x, c) as f32 == at(y, c) as f32);
            let double = (0..n).all(|c| at(x, c) == at(y, c));
            agreed_bool(single, double)? == (op == BinaryOp::Eq)
        } else {
            let single = scalar::compare(op, x[0] as f32, y[0] as f32)?;
            agreed_bool(single, scalar::compare(op, x[0], y[0])?)?
        };
        return Some(Value::Bool(truth));
    }
    (0..width)
        .map(|c| {
            let (a, b) = (at(x, c), at(y, c));
            agreed(
                scalar::real_binary(op, a as f32, b as f32)?,
                scalar::real_binary(op, a, b)?,
            )
        })
        .collect::<Option<Vec<f64>>>()
        .map(Value::Real)
}

fn triple<R: Real>(v: &[f64]) -> [R; 3] {
    [R::of(at(v, 0)), R::of(at(v, 1)), R::of(at(v, 2))]
}

fn math_op(f: MathFn, args: &[Vec<f64>], width: usize) -> Option<Value> {
    match f {
        MathFn::Dot | MathFn::Length => {
            let y = args.get(1).unwrap_or(&args[0]);
            let single = scalar::dot(triple::<f32>(&args[0]), triple::<f32>(y));
            let double = scalar::dot(triple::<f64>(&args[0]), triple::<f64>(y));
            let (single, double) = if f == MathFn::Length {
                (single.sqrt(), double.sqrt())
            } else {
                (single, double)
            };
            Some(Value::Real(vec![agreed(single, double)?]))
        }
        MathFn::Cross => {
            let single = scalar::cross(triple::<f32>(&args[0]), triple::<f32>(&args[1]));
            let double = scalar::cross(triple::<f64>(&args[0]), triple::<f64>(&args[1]));
            (0..3)
                .map(|c| agreed(single[c], double[c]))
                .collect::<Option<Vec<f64>>>()
                .map(Value::Real)
        }
        _ => (0..width)
            .map(|c| {
                let a = at(&args[0], c);
                let b = args.get(1).map_or(a, |v| at(v, c));
                let d = args.get(2).map_or(a, |v| at(v, c));
                agreed(
                    scalar::real_math(f, [a as f32, b as f32, d as f32])?,
                    scalar::real_math(f, [a, b, d])?,
                )
            })
            .collect::<Option<Vec<f64>>>()
            .map(Value::Real),
    }
}

/// The value of `e` (of type `ty`) when its operands are constants and
/// both precisions agree on it.
pub(super) fn fold(k: &Kernel, e: &Expr, ty: Ty) -> Option<Value> {
    let value = |h: &H| value_of(k, *h);
    match e {
        // Strings are interned: two ids are equal where the strings are.
        Expr::Binary(op @ (BinaryOp::Eq | BinaryOp::Ne), a, b) if k.exprs[*a].ty == Ty::Str => {
            match (&k.exprs[*a].expr, &k.exprs[*b].expr) {
                (Expr::Str(x), Expr::Str(y)) => {
                    Some(Value::Bool((x == y) == (*op == BinaryOp::Eq)))
                }
                _ => None,
            }
        }
        Expr::Unary(UnaryOp::Neg, a) => match value(a)? {
            Value::Int(v) => Some(Value::Int(v.wrapping_neg())),
            Value::Real(v) => Some(Value::Real(v.iter().map(|x| -x).collect())),
            Value::Bool(_) => None,
        },
        Expr::Unary(UnaryOp::Not, a) => match value(a)? {
            Value::Bool(v) => Some(Value::Bool(!v)),
            Value::Int(_) | Value::Real(_) => None,
        },
        Expr::Binary(op, a, b) => match (value(a)?, value(b)?) {
            (Value::Int(x), Value::Int(y)) => scalar::int_binary(*op, x, y)
                .map(Value::Int)
                .or_else(|| scalar::compare(*op, x, y).map(Value::Bool)),
            (Value::Bool(x), Value::Bool(y)) => match op {
                BinaryOp::And => Some(Value::Bool(x && y)),
                BinaryOp::Or => Some(Value::Bool(x || y)),
                BinaryOp::Eq => Some(Value::Bool(x == y)),
                BinaryOp::Ne => Some(Value::Bool(x != y)),
                _ => None,
            },
            (Value::Real(x), Value::Real(y)) => real_op(*op, &x, &y, ty.width()),
            (Value::Real(x), Value::Int(s)) if *op == BinaryOp::FlipSign => Some(Value::Real(
                x.iter().map(|v| scalar::flip_sign(*v, s)).collect(),
            )),
            _ => None,
        },
        Expr::Math(f, args) => {
            let args = args
                .iter()
                .map(|a| match value(a)? {
                    Value::Real(v) => Some(v),
                    Value::Int(_) | Value::Bool(_) => None,
                })
                .collect::<Option<Vec<_>>>()?;
            math_op(*f, &args, ty.width())
        }
        Expr::Convert(a, to) => match (value(a)?, to) {
            (Value::Int(i), Ty::Float) => agreed(i as f32, i as f64).map(|v| Value::Real(vec![v])),
            (Value::Bool(b), Ty::Float) => Some(Value::Real(vec![if b { 1.0 } else { 0.0 }])),
            (Value::Real(v), Ty::Int) if v.len() == 1 => {
                let single = float_to_int(v[0] as f32 as f64);
                (single == float_to_int(v[0])).then_some(Value::Int(single))
            }
            _ => None,
        },
        _ => None,
    }
}

/// Appends the constant `v` of type `ty`.
pub(super) fn emit(b: &mut Builder, v: &Value, ty: Ty, span: Span) -> H {
    match v {
        Value::Bool(x) => b.push(Expr::Bool(*x), span),
        Value::Int(x) => b.push(Expr::Int(*x), span),
        Value::Real(c) if ty == Ty::Vec3 && c.iter().all(|x| x.to_bits() == c[0].to_bits()) => {
            let s = b.float(c[0], span);
            b.push(Expr::Splat(s, Ty::Vec3), span)
        }
        Value::Real(c) if ty == Ty::Vec3 => {
            let parts = c.iter().map(|x| b.float(*x, span)).collect();
            b.push(Expr::Compose(parts), span)
        }
        Value::Real(c) => b.float(c[0], span),
    }
}
