//! Algebraic simplification: rewrites that are exact in IEEE f32/f64 and
//! wrapping i32 (no reassociation of floats, no rule that changes a NaN,
//! an infinity or the sign of a zero). Each rule names its reason, which
//! the optimizer counts.

use super::super::{BinaryOp, Builder, Expr, Expression, Handle, MathFn, Ty, UnaryOp};
use super::Reason;
use crate::diag::Span;

type H = Handle<Expression>;

/// What an expression becomes.
pub(super) enum Rewrite {
    /// An expression already built.
    Use(H),
    /// A new expression (pushed, and numbered, by the caller).
    New(Expr),
}

fn int(b: &Builder, h: H) -> Option<i32> {
    match b.expr(h) {
        Expr::Int(v) => Some(*v),
        _ => None,
    }
}

fn boolean(b: &Builder, h: H) -> Option<bool> {
    match b.expr(h) {
        Expr::Bool(v) => Some(*v),
        _ => None,
    }
}

/// A float constant, or a triple splatted from one.
fn float(b: &Builder, h: H) -> Option<f64> {
    match b.expr(h) {
        Expr::Float(v) => Some(*v),
        Expr::Splat(a, Ty::Vec3) => match b.expr(*a) {
            Expr::Float(v) => Some(*v),
            _ => None,
        },
        _ => None,
    }
}

/// Whether `v` is +-2^k with 2^k and 2^-k both normal f32 values.
fn is_normal_power_of_two(v: f64) -> bool {
    let a = v.abs();
    a.to_bits() & ((1u64 << 52) - 1) == 0
        && a >= f64::from(f32::MIN_POSITIVE)
        && a <= 1.0 / f64::from(f32::MIN_POSITIVE)
}

fn is_bits(v: Option<f64>, bits: f64) -> bool {
    v.is_some_and(|v| v.to_bits() == bits.to_bits())
}

/// The rewrite of `e` (mapped operands, type `ty`) with its reason, if a
/// rule applies. New constants are pushed at `span`.
pub(super) fn rewrite(b: &mut Builder, e: &Expr, ty: Ty, span: Span) -> Option<(Rewrite, Reason)> {
    use Rewrite::{New, Use};
    let same = |b: &Builder, h: H| b.ty(h) == ty;
    if ty == Ty::Vec3 {
        if let Some(scalar) = of_splats(b, e, span) {
            return Some((New(Expr::Splat(scalar, Ty::Vec3)), Reason::SplatOperation));
        }
    }
    match *e {
        Expr::Binary(op, x, y) if b.ty(x) == Ty::Int && ty == Ty::Int => {
            int_rule(b, op, x, y, span)
        }
        Expr::Binary(op, x, y) if b.ty(x) == Ty::Int => {
            // Comparisons of integers.
            if x == y {
                let truth = matches!(op, BinaryOp::Eq | BinaryOp::Le | BinaryOp::Ge);
                return Some((New(Expr::Bool(truth)), Reason::IntegerComparisonSelf));
            }
            bit_test(b, op, x, y, span)
        }
        Expr::Binary(BinaryOp::Or, x, y) if one_bit_apart(b, x, y).is_some() => {
            let (p, a, bit) = one_bit_apart(b, x, y)?;
            // p == a || p == a | bit  is  p & !bit == a: when p is itself
            // masked by a constant, one mask does both.
            let (base, mask) = match *b.expr(p) {
                Expr::Binary(BinaryOp::BitAnd, v, m) => match int(b, m) {
                    Some(m) => (v, m & !bit),
                    None => (p, !bit),
                },
                _ => (p, !bit),
            };
            let mask = b.int(mask, span);
            let masked = b.binary(BinaryOp::BitAnd, base, mask, span);
            let want = b.int(a & !bit, span);
            Some((
                New(Expr::Binary(BinaryOp::Eq, masked, want)),
                Reason::TwoEqualitiesOneBitApart,
            ))
        }
        Expr::Binary(op @ (BinaryOp::And | BinaryOp::Or), x, y) if ty == Ty::Bool => {
            for (c, other) in [(x, y), (y, x)] {
                let (Some(v), true) = (boolean(b, c), b.ty(other) == Ty::Bool) else {
                    continue;
                };
                return Some(match (op, v) {
                    (BinaryOp::And, true) | (BinaryOp::Or, false) => {
                        (Use(other), Reason::AndOrTrueFalse)
                    }
                    _ => (New(Expr::Bool(v)), Reason::AndOrFalseTrue),
                });
            }
            (x == y && b.ty(x) == Ty::Bool).then_some((Use(x), Reason::AndOrSelf))
        }
        Expr::Binary(BinaryOp::Mul, x, y) => {
            if is_bits(float(b, y), 1.0) && same(b, x) {
                Some((Use(x), Reason::FloatMultiplyByOne))
            } else if is_bits(float(b, x), 1.0) && same(b, y) {
                Some((Use(y), Reason::FloatMultiplyByOne))
            } else {
                None
            }
        }
        Expr::Binary(BinaryOp::Div, x, y) => {
            if is_bits(float(b, y), 1.0) && same(b, x) {
                return Some((Use(x), Reason::FloatDivideByOne));
            }
            // x / 2^k is x * 2^-k: both round the same real number, in f32
            // and f64, for every x (the reciprocal is a normal f32).
            let reciprocal = float(b, y).filter(|v| is_normal_power_of_two(*v))?.recip();
            let mut r = b.float(reciprocal, span);
            if b.ty(y) == Ty::Vec3 {
                r = b.push(Expr::Splat(r, Ty::Vec3), span);
            }
            Some((
                New(Expr::Binary(BinaryOp::Mul, x, r)),
                Reason::FloatDivideByPowerOfTwo,
            ))
        }
        Expr::Binary(BinaryOp::Add, x, y) => {
            if is_bits(float(b, y), -0.0) && same(b, x) {
                Some((Use(x), Reason::FloatAddOfNegativeZero))
            } else if is_bits(float(b, x), -0.0) && same(b, y) {
                Some((Use(y), Reason::FloatAddOfNegativeZero))
            } else {
                None
            }
        }
        Expr::Binary(BinaryOp::Sub, x, y) => (is_bits(float(b, y), 0.0) && same(b, x))
            .then_some((Use(x), Reason::FloatSubtractOfPositiveZero)),
        Expr::Unary(op, x) => match *b.expr(x) {
            Expr::Unary(inner, y) if inner == op => Some((Use(y), Reason::DoubleNegation)),
            _ => None,
        },
        Expr::Select {
            cond,
            accept,
            reject,
        } => {
            if accept == reject {
                return Some((Use(accept), Reason::SelectOfEqualValues));
            }
            if let Some(c) = boolean(b, cond) {
                return Some((
                    Use(if c { accept } else { reject }),
                    Reason::SelectOnConstant,
                ));
            }
            if let Some(flip) = sign_flip(b, cond, accept, reject, span) {
                return Some((New(flip), Reason::SelectOfNegationByBit));
            }
            match *b.expr(cond) {
                Expr::Unary(UnaryOp::Not, c) => Some((
                    New(Expr::Select {
                        cond: c,
                        accept: reject,
                        reject: accept,
                    }),
                    Reason::SelectOnNegatedCondition,
                )),
                _ => None,
            }
        }
        Expr::Math(MathFn::Min | MathFn::Max, ref args) if args[0] == args[1] => {
            Some((Use(args[0]), Reason::MinMaxSelf))
        }
        Expr::Extract(v, i) => match b.expr(v) {
            Expr::Compose(parts) => Some((Use(parts[i as usize]), Reason::ComponentOfComposed)),
            Expr::Splat(s, Ty::Vec3) => Some((Use(*s), Reason::ComponentOfSplat)),
            _ => None,
        },
        Expr::Table(t, index) => table_index(b, t, index),
        Expr::Binary(BinaryOp::FlipSign, x, s) => match int(b, s)? {
            s if s < 0 => Some((
                New(Expr::Unary(UnaryOp::Neg, x)),
                Reason::SignFlipByConstant,
            )),
            _ => Some((Use(x), Reason::SignFlipByConstant)),
        },
        _ => None,
    }
}

/// `select(bit k of h, a, b)` where one arm is the other negated, as
/// `FlipSign(c, h << (31 - k))` with `c` the arm taken where the bit is
/// clear (`-c` is the other, since negation flips only the sign bit):
/// Perlin's gradient signs in two operations instead of a mask, a test,
/// a negation and a select. Bit tests are `(h & 2^k) != 0` or `== 2^k`
/// (set), `== 0` or `!= 2^k` (clear), and `h < 0` (bit 31).
fn sign_flip(b: &mut Builder, cond: H, accept: H, reject: H, span: Span) -> Option<Expr> {
    if b.ty(accept) != Ty::Float {
        return None;
    }
    let negation_of = |b: &Builder, n: H, x: H| *b.expr(n) == Expr::Unary(UnaryOp::Neg, x);
    if !negation_of(b, accept, reject) && !negation_of(b, reject, accept) {
        return None;
    }
    let Expr::Binary(test, tested, than) = *b.expr(cond) else {
        return None;
    };
    let than = int(b, than)?;
    if test == BinaryOp::Lt && than == 0 && b.ty(tested) == Ty::Int {
        return Some(Expr::Binary(BinaryOp::FlipSign, reject, tested));
    }
    let Expr::Binary(BinaryOp::BitAnd, h, mask) = *b.expr(tested) else {
        return None;
    };
    let mask = int(b, mask)?;
    if mask.count_ones() != 1 {
        return None;
    }
    let accept_when_set = match (test, than == 0, than == mask) {
        (BinaryOp::Ne, true, _) | (BinaryOp::Eq, _, true) => true,
        (BinaryOp::Eq, true, _) | (BinaryOp::Ne, _, true) => false,
        _ => return None,
    };
    let clear = if accept_when_set { reject } else { accept };
    let k = b.int(31 - mask.trailing_zeros() as i32, span);
    let signs = b.binary(BinaryOp::Shl, h, k, span);
    Some(Expr::Binary(BinaryOp::FlipSign, clear, signs))
}

/// `op(splat a, splat b)` as the float `op(a, b)`, built, when `e` is a
/// component-wise triple operation whose triple operands are all splats
/// (a float operand, as in `v * f`, counts as its own splat): every
/// component computes the same value from the same operands, so the
/// value is computed once and splatted (specular's `pow` of a splatted
/// cosine, `1 - t` in `mix`).
fn of_splats(b: &mut Builder, e: &Expr, span: Span) -> Option<H> {
    let scalar = |b: &Builder, h: H| match b.ty(h) {
        Ty::Float => Some(h),
        Ty::Vec3 => match *b.expr(h) {
            Expr::Splat(a, Ty::Vec3) if b.ty(a) == Ty::Float => Some(a),
            _ => None,
        },
        Ty::Int | Ty::Bool | Ty::Mat4 | Ty::Str => None,
    };
    let op = match e {
        Expr::Binary(
            op @ (BinaryOp::Add | BinaryOp::Sub | BinaryOp::Mul | BinaryOp::Div | BinaryOp::Mod),
            x,
            y,
        ) => Expr::Binary(*op, scalar(b, *x)?, scalar(b, *y)?),
        Expr::Unary(UnaryOp::Neg, x) => Expr::Unary(UnaryOp::Neg, scalar(b, *x)?),
        Expr::Math(f, args) if !matches!(f, MathFn::Dot | MathFn::Cross | MathFn::Length) => {
            let args = args
                .iter()
                .map(|a| scalar(b, *a))
                .collect::<Option<Vec<H>>>()?;
            Expr::Math(*f, args)
        }
        Expr::Select {
            cond,
            accept,
            reject,
        } if b.ty(*cond) == Ty::Bool => Expr::Select {
            cond: *cond,
            accept: scalar(b, *accept)?,
            reject: scalar(b, *reject)?,
        },
        _ => return None,
    };
    Some(b.push(op, span))
}

/// `(p, a, bit)` when `x` is `p == a` and `y` is `p == a ^ bit` (or the
/// other way round) for integer constants one bit apart.
fn one_bit_apart(b: &Builder, x: H, y: H) -> Option<(H, i32, i32)> {
    let (Expr::Binary(BinaryOp::Eq, p, c), Expr::Binary(BinaryOp::Eq, q, d)) =
        (b.expr(x), b.expr(y))
    else {
        return None;
    };
    let (a, other) = (int(b, *c)?, int(b, *d)?);
    let bit = a ^ other;
    (p == q && b.ty(*p) == Ty::Int && bit.count_ones() == 1).then_some((*p, a.min(other), bit))
}

/// Rules on integer operations yielding integers.
fn int_rule(b: &mut Builder, op: BinaryOp, x: H, y: H, span: Span) -> Option<(Rewrite, Reason)> {
    use Rewrite::{New, Use};
    let (cx, cy) = (int(b, x), int(b, y));
    let zero = || New(Expr::Int(0));
    match op {
        BinaryOp::BitAnd => {
            if cy == Some(-1) {
                return Some((Use(x), Reason::AndAllOnes));
            }
            if cx == Some(-1) {
                return Some((Use(y), Reason::AndAllOnes));
            }
            if cx == Some(0) || cy == Some(0) {
                return Some((zero(), Reason::AndZero));
            }
            if x == y {
                return Some((Use(x), Reason::AndSelf));
            }
            // (v & inner) & outer: one mask.
            for (masked, outer) in [(x, cy), (y, cx)] {
                let (Some(outer), Expr::Binary(BinaryOp::BitAnd, v, m)) =
                    (outer, b.expr(masked).clone())
                else {
                    continue;
                };
                let Some(inner) = int(b, m) else { continue };
                if inner & outer == inner {
                    return Some((Use(masked), Reason::MaskOfMasked));
                }
                let m = b.int(inner & outer, span);
                return Some((
                    New(Expr::Binary(BinaryOp::BitAnd, v, m)),
                    Reason::MaskOfMasked,
                ));
            }
            None
        }
        BinaryOp::BitXor if cy == Some(0) => Some((Use(x), Reason::XorZero)),
        BinaryOp::BitXor if cx == Some(0) => Some((Use(y), Reason::XorZero)),
        BinaryOp::BitXor if x == y => Some((zero(), Reason::XorSelf)),
        BinaryOp::Shr | BinaryOp::Shl if cy.is_some_and(|s| s & 31 == 0) => {
            Some((Use(x), Reason::ShiftByZero))
        }
        BinaryOp::Add if cy == Some(0) => Some((Use(x), Reason::IntegerAddZero)),
        BinaryOp::Add if cx == Some(0) => Some((Use(y), Reason::IntegerAddZero)),
        BinaryOp::Sub if cy == Some(0) => Some((Use(x), Reason::IntegerSubtractZero)),
        BinaryOp::Sub if x == y => Some((zero(), Reason::IntegerSubtractSelf)),
        BinaryOp::Mul if cy == Some(1) => Some((Use(x), Reason::IntegerMultiplyByOne)),
        BinaryOp::Mul if cx == Some(1) => Some((Use(y), Reason::IntegerMultiplyByOne)),
        BinaryOp::Mul if cx == Some(0) || cy == Some(0) => {
            Some((zero(), Reason::IntegerMultiplyByZero))
        }
        BinaryOp::Div if cy == Some(1) => Some((Use(x), Reason::IntegerDivideByOne)),
        _ => None,
    }
}

/// `((v >> k) & m) != 0` is `(v & (m << k)) != 0`, and the same for
/// `== 0` and (with `m` = 1) `== 1`: one operation fewer (Perlin's
/// gradient sign bits, of a permutation pair's high half too).
fn bit_test(b: &mut Builder, op: BinaryOp, x: H, y: H, span: Span) -> Option<(Rewrite, Reason)> {
    let Expr::Binary(BinaryOp::BitAnd, shifted, m) = *b.expr(x) else {
        return None;
    };
    let m = int(b, m)? as u32;
    let test = match (op, int(b, y)?) {
        (BinaryOp::Eq | BinaryOp::Ne, 0) => op,
        (BinaryOp::Eq, 1) if m == 1 => BinaryOp::Ne,
        _ => return None,
    };
    let Expr::Binary(BinaryOp::Shr, v, k) = *b.expr(shifted) else {
        return None;
    };
    // `>>` is logical: the bits of `m` that `<< k` drops would have
    // met only the zeros shifted in.
    let wide = m << (int(b, k)? & 31);
    let wide = b.int(wide as i32, span);
    let zero = b.int(0, span);
    let masked = b.binary(BinaryOp::BitAnd, v, wide, span);
    Some((
        Rewrite::New(Expr::Binary(test, masked, zero)),
        Reason::BitTestOfShifted,
    ))
}

/// A table read wraps its index into the table, so masking (or taking
/// `mod`) by the table's length first is redundant.
fn table_index(b: &Builder, t: u32, index: H) -> Option<(Rewrite, Reason)> {
    let len = b.kernel().tables()[t as usize].data.len() as i32;
    let Expr::Binary(op, v, m) = *b.expr(index) else {
        return None;
    };
    let m = int(b, m)?;
    let redundant = match op {
        BinaryOp::BitAnd => len > 0 && len & (len - 1) == 0 && m & (len - 1) == len - 1,
        BinaryOp::Mod => m == len,
        _ => false,
    };
    redundant.then_some((Rewrite::New(Expr::Table(t, v)), Reason::TableIndexWraps))
}
