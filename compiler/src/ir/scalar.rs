//! The scalar semantics of the IR's operations, shared by the
//! interpreter (which maps them over lanes) and the optimizer's constant
//! folding (which evaluates them once), so a folded value is the value
//! the interpreter would compute.
//!
//! [`Real`] is the float type the interpreter computes in: f32 (as the
//! GPU does) or f64.

use super::{BinaryOp, MathFn};
use std::ops::{Add, Div, Mul, Neg, Sub};

pub trait Real:
    Copy
    + PartialOrd
    + Default
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    fn of(v: f64) -> Self;
    fn to_f64(self) -> f64;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn tan(self) -> Self;
    fn asin(self) -> Self;
    fn acos(self) -> Self;
    fn atan(self) -> Self;
    fn atan2(self, x: Self) -> Self;
    fn powf(self, e: Self) -> Self;
    fn exp(self) -> Self;
    fn ln(self) -> Self;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    fn floor(self) -> Self;
    fn ceil(self) -> Self;
    fn trunc(self) -> Self;
    fn is_nan(self) -> bool;
    fn is_finite(self) -> bool;
    /// `self * b + c` rounded once ([`MathFn::Fma`]).
    fn mul_add(self, b: Self, c: Self) -> Self;
    /// `out[i] = a[i] * b[i] + c[i]` rounded once, an operand of length
    /// 1 standing for every row (a uniform).
    fn mul_add_rows(out: &mut [Self], a: &[Self], b: &[Self], c: &[Self]);
}

/// [`Real::mul_add_rows`] as plain Rust: with the CPU's FMA instructions
/// where the compiler may use them, otherwise one libm `fma` call per row.
#[inline(always)]
fn mul_add_rows_portable<R: Real>(out: &mut [R], a: &[R], b: &[R], c: &[R]) {
    let at = |s: &[R], i: usize| if s.len() == 1 { s[0] } else { s[i] };
    match (a.len() == 1, b.len() == 1, c.len() == 1) {
        // The noise library's shapes: a lerp (all varying) and the fades
        // (a varying value times a varying or constant, plus a constant).
        (false, false, false) => {
            for (((o, x), y), z) in out.iter_mut().zip(a).zip(b).zip(c) {
                *o = x.mul_add(*y, *z);
            }
        }
        (false, true, true) => {
            let (y, z) = (b[0], c[0]);
            for (o, x) in out.iter_mut().zip(a) {
                *o = x.mul_add(y, z);
            }
        }
        (false, false, true) => {
            let z = c[0];
            for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
                *o = x.mul_add(*y, z);
            }
        }
        _ => {
            for (i, o) in out.iter_mut().enumerate() {
                *o = at(a, i).mul_add(at(b, i), at(c, i));
            }
        }
    }
}

/// [`mul_add_rows_portable`] compiled for CPUs with FMA, so that each
/// row is one `vfmadd` instead of a call.
///
/// # Safety
/// The CPU must have the FMA extension.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn mul_add_rows_fma<R: Real>(out: &mut [R], a: &[R], b: &[R], c: &[R]) {
    mul_add_rows_portable(out, a, b, c)
}

/// The fastest [`Real::mul_add_rows`] this CPU runs.
fn mul_add_rows_native<R: Real>(out: &mut [R], a: &[R], b: &[R], c: &[R]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has FMA, checked just above.
        return unsafe { mul_add_rows_fma(out, a, b, c) };
    }
    mul_add_rows_portable(out, a, b, c)
}

macro_rules! real {
    ($t:ty) => {
        impl Real for $t {
            #[inline(always)]
            fn of(v: f64) -> Self {
                v as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn sin(self) -> Self {
                <$t>::sin(self)
            }
            #[inline(always)]
            fn cos(self) -> Self {
                <$t>::cos(self)
            }
            #[inline(always)]
            fn tan(self) -> Self {
                <$t>::tan(self)
            }
            #[inline(always)]
            fn asin(self) -> Self {
                <$t>::asin(self)
            }
            #[inline(always)]
            fn acos(self) -> Self {
                <$t>::acos(self)
            }
            #[inline(always)]
            fn atan(self) -> Self {
                <$t>::atan(self)
            }
            #[inline(always)]
            fn atan2(self, x: Self) -> Self {
                <$t>::atan2(self, x)
            }
            #[inline(always)]
            fn powf(self, e: Self) -> Self {
                <$t>::powf(self, e)
            }
            #[inline(always)]
            fn exp(self) -> Self {
                <$t>::exp(self)
            }
            #[inline(always)]
            fn ln(self) -> Self {
                <$t>::ln(self)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            #[inline(always)]
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            #[inline(always)]
            fn floor(self) -> Self {
                <$t>::floor(self)
            }
            #[inline(always)]
            fn ceil(self) -> Self {
                <$t>::ceil(self)
            }
            #[inline(always)]
            fn trunc(self) -> Self {
                <$t>::trunc(self)
            }
            #[inline(always)]
            fn is_nan(self) -> bool {
                <$t>::is_nan(self)
            }
            #[inline(always)]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline(always)]
            fn mul_add(self, b: Self, c: Self) -> Self {
                <$t>::mul_add(self, b, c)
            }
            fn mul_add_rows(out: &mut [Self], a: &[Self], b: &[Self], c: &[Self]) {
                mul_add_rows_native(out, a, b, c)
            }
        }
    };
}

real!(f32);
real!(f64);

/// `1` or `0` for a boolean (the interpreter holds booleans as reals).
#[inline(always)]
pub fn of_bool<R: Real>(b: bool) -> R {
    if b {
        R::of(1.0)
    } else {
        R::of(0.0)
    }
}

/// RSL `mod`: `a - b * floor(a / b)`.
#[inline(always)]
pub fn real_mod<R: Real>(a: R, b: R) -> R {
    a - b * (a / b).floor()
}

/// [`MathFn::Min`]: the first argument where unordered.
#[inline(always)]
pub fn real_min<R: Real>(a: R, b: R) -> R {
    if b < a {
        b
    } else {
        a
    }
}

/// [`MathFn::Max`]: the first argument where unordered.
#[inline(always)]
pub fn real_max<R: Real>(a: R, b: R) -> R {
    if b > a {
        b
    } else {
        a
    }
}

/// Integer division; division by zero is 0 (as WGSL defines it).
#[inline(always)]
pub fn int_div(a: i32, b: i32) -> i32 {
    if b == 0 {
        0
    } else {
        a.wrapping_div(b)
    }
}

/// Euclidean integer `mod` (result in [0, |b|)); by zero, 0.
#[inline(always)]
pub fn int_mod(a: i32, b: i32) -> i32 {
    if b == 0 {
        0
    } else {
        a.wrapping_rem_euclid(b)
    }
}

/// Logical right shift of the 32-bit pattern, the amount taken mod 32.
#[inline(always)]
pub fn int_shr(a: i32, b: i32) -> i32 {
    (a as u32).wrapping_shr(b as u32) as i32
}

/// Left shift, the amount taken mod 32.
#[inline(always)]
pub fn int_shl(a: i32, b: i32) -> i32 {
    a.wrapping_shl(b as u32)
}

/// [`BinaryOp::FlipSign`]: `x` negated (its sign bit flipped) where `s`
/// has bit 31 set.
#[inline(always)]
pub fn flip_sign<R: Real>(x: R, s: i32) -> R {
    if s < 0 {
        -x
    } else {
        x
    }
}

/// An integer operation yielding an `Int` (`None`: the operation is a
/// comparison or not defined on integers).
pub fn int_binary(op: BinaryOp, a: i32, b: i32) -> Option<i32> {
    use BinaryOp::*;
    Some(match op {
        Add => a.wrapping_add(b),
        Sub => a.wrapping_sub(b),
        Mul => a.wrapping_mul(b),
        Div => int_div(a, b),
        Mod => int_mod(a, b),
        BitAnd => a & b,
        BitXor => a ^ b,
        Shr => int_shr(a, b),
        Shl => int_shl(a, b),
        Eq | Ne | Lt | Le | Gt | Ge | And | Or | FlipSign => return None,
    })
}

/// A comparison of two scalars (`None`: not a comparison).
pub fn compare<T: PartialOrd>(op: BinaryOp, a: T, b: T) -> Option<bool> {
    use BinaryOp::*;
    Some(match op {
        Eq => a == b,
        Ne => a != b,
        Lt => a < b,
        Le => a <= b,
        Gt => a > b,
        Ge => a >= b,
        Add | Sub | Mul | Div | Mod | And | Or | BitAnd | BitXor | Shr | Shl | FlipSign => {
            return None
        }
    })
}

/// An arithmetic operation on reals (`None`: not arithmetic).
pub fn real_binary<R: Real>(op: BinaryOp, a: R, b: R) -> Option<R> {
    use BinaryOp::*;
    Some(match op {
        Add => a + b,
        Sub => a - b,
        Mul => a * b,
        Div => a / b,
        Mod => real_mod(a, b),
        Eq | Ne | Lt | Le | Gt | Ge | And | Or | BitAnd | BitXor | Shr | Shl | FlipSign => {
            return None
        }
    })
}

/// A component-wise math function of its [`MathFn::arity`] first reals
/// (`None`: `Dot`, `Cross` and `Length`, which take triples).
pub fn real_math<R: Real>(f: MathFn, [a, b, c]: [R; 3]) -> Option<R> {
    use MathFn::*;
    Some(match f {
        Sin => a.sin(),
        Cos => a.cos(),
        Tan => a.tan(),
        Asin => a.asin(),
        Acos => a.acos(),
        Atan => a.atan(),
        Exp => a.exp(),
        Log => a.ln(),
        Sqrt => a.sqrt(),
        Abs => a.abs(),
        Floor => a.floor(),
        Ceil => a.ceil(),
        Trunc => a.trunc(),
        Atan2 => a.atan2(b),
        Pow => a.powf(b),
        Min => real_min(a, b),
        Max => real_max(a, b),
        Fma => a.mul_add(b, c),
        Dot | Cross | Length => return None,
    })
}

/// `dot`, in the IR's order: `x0 * y0 + x1 * y1 + x2 * y2`.
#[inline(always)]
pub fn dot<R: Real>(x: [R; 3], y: [R; 3]) -> R {
    x[0] * y[0] + x[1] * y[1] + x[2] * y[2]
}

/// `cross(x, y)`.
#[inline(always)]
pub fn cross<R: Real>(x: [R; 3], y: [R; 3]) -> [R; 3] {
    [
        x[1] * y[2] - x[2] * y[1],
        x[2] * y[0] - x[0] * y[2],
        x[0] * y[1] - x[1] * y[0],
    ]
}
