//! Bounds of integer values: what a kernel's integer expressions can be,
//! where it follows from their operands. A backend uses them for cheaper
//! sequences (the CPU backend's division by a constant of a dividend
//! known to be small, and its shifts by amounts known to be in range),
//! and an IR pass can ask the same question.
//!
//! Computed in handle order (an operand comes before its uses), in one
//! pass: constants, `mod` by a positive constant (Euclidean, in `[0, c -
//! 1]`), masks by a non-negative constant, logical right shifts, entries
//! of integer tables, and sums, differences and products that cannot
//! wrap. Every other integer is unbounded (`None`).

use super::{BinaryOp, Expr, Kernel, Ty};

/// `(low, high)` of every expression of `k` (its own body, not its
/// helpers'), by handle index; `None` where nothing is known or the
/// value is not an integer.
pub fn int_ranges(k: &Kernel) -> Vec<Option<(i64, i64)>> {
    let tables: Vec<Option<(i64, i64)>> = k
        .tables()
        .iter()
        .map(|t| {
            let lo = t.data.iter().copied().reduce(f64::min)?;
            let hi = t.data.iter().copied().reduce(f64::max)?;
            Some((lo as i64, hi as i64))
        })
        .collect();
    let mut out: Vec<Option<(i64, i64)>> = Vec::with_capacity(k.exprs().len());
    for (_, e) in k.exprs().iter() {
        let range = if e.ty == Ty::Int {
            let constant = |x: super::Handle<super::Expression>| match k.exprs()[x].expr {
                Expr::Int(c) => Some(i64::from(c)),
                _ => None,
            };
            let of = |x: super::Handle<super::Expression>| out[x.index()];
            range_of(&e.expr, &tables, constant, of)
        } else {
            None
        };
        out.push(range);
    }
    out
}

/// One integer expression's range, from its operands' (`of`), the
/// constants among them and the tables' entries.
fn range_of(
    e: &Expr,
    tables: &[Option<(i64, i64)>],
    constant: impl Fn(super::Handle<super::Expression>) -> Option<i64>,
    of: impl Fn(super::Handle<super::Expression>) -> Option<(i64, i64)>,
) -> Option<(i64, i64)> {
    let fits = |lo: i64, hi: i64| {
        (lo >= i64::from(i32::MIN) && hi <= i64::from(i32::MAX)).then_some((lo, hi))
    };
    match *e {
        Expr::Int(c) => Some((i64::from(c), i64::from(c))),
        Expr::Table(t, _) => {
            let (lo, hi) = (*tables.get(t as usize)?)?;
            fits(lo, hi)
        }
        Expr::Binary(op, x, y) => match op {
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

#[cfg(test)]
mod tests {
    use super::int_ranges;
    use crate::diag::Span;
    use crate::ir::{BinaryOp, Builder, Expr, Ty};

    #[test]
    fn ranges_follow_from_constants_masks_and_sums() {
        let mut b = Builder::new("r");
        let at = Span::default();
        let x = b.param("x", Ty::Int);
        let x = b.push(Expr::Input(x), at);
        let c = b.int(255, at);
        let masked = b.binary(BinaryOp::BitAnd, x, c, at);
        let seven = b.int(7, at);
        let m = b.binary(BinaryOp::Mod, x, seven, at);
        let sum = b.binary(BinaryOp::Add, masked, m, at);
        let product = b.binary(BinaryOp::Mul, sum, sum, at);
        let shifted = b.binary(BinaryOp::Shr, x, seven, at);
        let k = b.finish_block();
        let r = int_ranges(&k);
        assert_eq!(r[x.index()], None);
        assert_eq!(r[masked.index()], Some((0, 255)));
        assert_eq!(r[m.index()], Some((0, 6)));
        assert_eq!(r[sum.index()], Some((0, 261)));
        assert_eq!(r[product.index()], Some((0, 261 * 261)));
        assert_eq!(r[shifted.index()], Some((0, i64::from(u32::MAX >> 7))));
    }
}
