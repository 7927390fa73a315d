//! Integer division and `mod` by constants and by bounded dividends
//! (Hacker's Delight's multiply-high, Cranelift's own
//! `divconst_magic_numbers` being private), with their exhaustive-edge
//! tests.

use super::*;

/// How a four-lane `a / d` or `a mod d` (`d >= 2`) is computed for a
/// dividend known to lie in `[0, high]`.
#[derive(Clone, Copy)]
pub(super) enum BoundedDivision {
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
pub(super) fn small_divisor_magic(d: u64, high: u64) -> Option<(u32, u32)> {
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
pub(super) struct DivisorMagic {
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

impl<'a, 'f> Gen<'a, 'f> {
    /// For a four-lane `a / d` or `a mod d` with `d >= 2` constant and `a`
    /// known to lie in `[0, high]`: `d` and the cheapest exact way
    /// ([`BoundedDivision`]).
    pub(super) fn bounded_division(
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
    pub(super) fn int_div_mod_bounded(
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
                if self.x86() {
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
    pub(super) fn int_div_mod_by_lanes(&mut self, a: Value, d: i32, modulo: bool) -> Value {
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

    /// [`Gen::int_div_mod`] by a constant `d > 0` (no zero divisor, no
    /// overflow).
    pub(super) fn int_div_mod_by(&mut self, a: Value, d: i64, modulo: bool) -> Value {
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
    pub(super) fn int_div_mod(&mut self, a: Value, b: Value, modulo: bool) -> Value {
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
