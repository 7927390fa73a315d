//! The shading library, written once as IR: everything RSL offers beyond
//! the primitive operations ([`MathFn`], arithmetic, comparisons,
//! selects, conversions, texel loads) is expanded here, in place, into
//! primitives. Every backend runs the same expansion, and `ir::deriv`
//! differentiates it like any other code, so there is one definition of
//! each function's numbers (OSL's `stdosl.h` plays this part for OSL).
//!
//! Conventions the expansions keep (the backends' old hand-written
//! versions kept them too, so results did not move):
//! - `round` is half away from zero; `normalize(0)` is 0; `step(e, x)` is
//!   1 where `x >= e` or either is NaN; `mix(a, b, t)` is
//!   `a (1 - t) + b t`; `smoothstep` is `t^2 (3 - 2t)` between the edges.
//! - Matrices are row-major with row vectors (RenderMan's convention):
//!   `transform_point(m, p)` is `[p 1] M` with the perspective divide
//!   (w = 0 divides by 1); the inverse of a singular or non-finite
//!   matrix is all zeros.
//! - Image lookups are bilinear and repeating, texel centres at
//!   half-integers, t = 0 the top row; non-finite coordinates read 0.
//!
//! Each function takes the span its expressions carry (the call site).

use super::{BinaryOp, Builder, Expr, Expression, Handle, Local, MathFn, Ty, UnaryOp};
use crate::diag::Span;

type H = Handle<Expression>;

/// Spline bases: name, knots per segment step, and the basis matrix
/// (rows: coefficients of u^3, u^2, u, 1 for the 4 knots of a segment).
pub const SPLINE_BASES: &[(&str, u32, [[f64; 4]; 4])] = &[
    (
        "catmull-rom",
        1,
        [
            [-0.5, 1.5, -1.5, 0.5],
            [1.0, -2.5, 2.0, -0.5],
            [-0.5, 0.0, 0.5, 0.0],
            [0.0, 1.0, 0.0, 0.0],
        ],
    ),
    (
        "bspline",
        1,
        [
            [-1.0 / 6.0, 0.5, -0.5, 1.0 / 6.0],
            [0.5, -1.0, 0.5, 0.0],
            [-0.5, 0.0, 0.5, 0.0],
            [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0, 0.0],
        ],
    ),
    (
        "b-spline",
        1,
        [
            [-1.0 / 6.0, 0.5, -0.5, 1.0 / 6.0],
            [0.5, -1.0, 0.5, 0.0],
            [-0.5, 0.0, 0.5, 0.0],
            [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0, 0.0],
        ],
    ),
    (
        "bezier",
        3,
        [
            [-1.0, 3.0, -3.0, 1.0],
            [3.0, -6.0, 3.0, 0.0],
            [-3.0, 3.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
        ],
    ),
    (
        "hermite",
        2,
        [
            [2.0, 1.0, -2.0, 1.0],
            [-3.0, -2.0, 3.0, -1.0],
            [0.0, 1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0, 0.0],
        ],
    ),
    (
        "linear",
        1,
        [
            [0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0],
            [0.0, -1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
        ],
    ),
];

/// The largest finite f32: coordinates beyond it are not finite.
const MAX_FINITE: f64 = f32::MAX as f64;

impl Builder {
    pub(super) fn f(&mut self, v: f64, span: Span) -> H {
        self.float(v, span)
    }

    pub(super) fn bin(&mut self, op: BinaryOp, a: H, b: H, span: Span) -> H {
        self.binary(op, a, b, span)
    }

    pub(super) fn extract(&mut self, v: H, i: u8, span: Span) -> H {
        self.push(Expr::Extract(v, i), span)
    }

    pub(super) fn compose(&mut self, parts: Vec<H>, span: Span) -> H {
        self.push(Expr::Compose(parts), span)
    }

    /// `scalar` applied to each component of a triple (or to a float).
    fn per_component(
        &mut self,
        args: &[H],
        span: Span,
        scalar: impl Fn(&mut Builder, &[H]) -> H,
    ) -> H {
        if args.iter().all(|a| self.ty(*a) == Ty::Float) {
            return scalar(self, args);
        }
        let parts = (0..3)
            .map(|c| {
                let comps: Vec<H> = args
                    .iter()
                    .map(|a| {
                        if self.ty(*a) == Ty::Vec3 {
                            self.extract(*a, c, span)
                        } else {
                            *a
                        }
                    })
                    .collect();
                scalar(self, &comps)
            })
            .collect();
        self.compose(parts, span)
    }

    /// `1 / sqrt(x)`.
    pub fn inversesqrt(&mut self, x: H, span: Span) -> H {
        let s = self.math(MathFn::Sqrt, &[x], span);
        let one = self.f(1.0, span);
        let one = self.widen(one, self.ty(x), span);
        self.bin(BinaryOp::Div, one, s, span)
    }

    /// C's `pow`, which every RenderMan renderer inherits: `|x|^y`, negated
    /// where `x < 0` and `y` is an odd integer (`pow(-2, 3)` is -8). For
    /// `x < 0` and a fractional `y`, where C's answer is NaN and WGSL's
    /// `pow` is undefined, it is 0, so a pixel stays finite and the
    /// backends agree. [`MathFn::Pow`] itself is only reached with
    /// `x >= 0`.
    pub fn pow(&mut self, x: H, y: H, span: Span) -> H {
        self.per_component(&[x, y], span, |b, a| {
            let (x, y) = (a[0], a[1]);
            let ax = b.math(MathFn::Abs, &[x], span);
            let p = b.math(MathFn::Pow, &[ax, y], span);
            let (zero, half) = (b.f(0.0, span), b.f(0.5, span));
            let fl = b.math(MathFn::Floor, &[y], span);
            let integral = b.bin(BinaryOp::Eq, y, fl, span);
            let hy = b.bin(BinaryOp::Mul, y, half, span);
            let fh = b.math(MathFn::Floor, &[hy], span);
            let odd = b.bin(BinaryOp::Ne, hy, fh, span);
            let minus = b.push(Expr::Unary(UnaryOp::Neg, p), span);
            let signed = b.select(odd, minus, p, span);
            let negative = b.select(integral, signed, zero, span);
            let below = b.bin(BinaryOp::Lt, x, zero, span);
            b.select(below, negative, p, span)
        })
    }

    /// RGB to HSV, hue in [0, 1) (0 for greys), as Foley and van Dam give
    /// it and RenderMan renderers use.
    pub fn rgb_to_hsv(&mut self, c: H, span: Span) -> H {
        let (mx, mn, hue) = self.hue(c, span);
        let zero = self.f(0.0, span);
        let d = self.bin(BinaryOp::Sub, mx, mn, span);
        let ratio = self.bin(BinaryOp::Div, d, mx, span);
        let positive = self.bin(BinaryOp::Gt, mx, zero, span);
        let sat = self.select(positive, ratio, zero, span);
        self.compose(vec![hue, sat, mx], span)
    }

    /// RGB to HSL: the hue of [`Builder::rgb_to_hsv`], lightness the mean
    /// of the largest and smallest component.
    pub fn rgb_to_hsl(&mut self, c: H, span: Span) -> H {
        let (mx, mn, hue) = self.hue(c, span);
        let (zero, half, one, two) = (
            self.f(0.0, span),
            self.f(0.5, span),
            self.f(1.0, span),
            self.f(2.0, span),
        );
        let d = self.bin(BinaryOp::Sub, mx, mn, span);
        let sum = self.bin(BinaryOp::Add, mx, mn, span);
        let light = self.bin(BinaryOp::Mul, sum, half, span);
        let two_minus = self.bin(BinaryOp::Sub, two, sum, span);
        let dark = self.bin(BinaryOp::Le, light, half, span);
        let under = self.select(dark, sum, two_minus, span);
        // A grey has no saturation (and `under` may be 0 there).
        let grey = self.bin(BinaryOp::Le, d, zero, span);
        let safe = self.select(grey, one, under, span);
        let ratio = self.bin(BinaryOp::Div, d, safe, span);
        let sat = self.select(grey, zero, ratio, span);
        self.compose(vec![hue, sat, light], span)
    }

    /// The largest and smallest component of `c` and its hue in [0, 1).
    fn hue(&mut self, c: H, span: Span) -> (H, H, H) {
        let (r, g, b) = (
            self.extract(c, 0, span),
            self.extract(c, 1, span),
            self.extract(c, 2, span),
        );
        let gb = self.math(MathFn::Max, &[g, b], span);
        let mx = self.math(MathFn::Max, &[r, gb], span);
        let gb_min = self.math(MathFn::Min, &[g, b], span);
        let mn = self.math(MathFn::Min, &[r, gb_min], span);
        let (zero, one, two, four, sixth) = (
            self.f(0.0, span),
            self.f(1.0, span),
            self.f(2.0, span),
            self.f(4.0, span),
            self.f(1.0 / 6.0, span),
        );
        let d = self.bin(BinaryOp::Sub, mx, mn, span);
        let grey = self.bin(BinaryOp::Le, d, zero, span);
        let safe = self.select(grey, one, d, span);
        // Sectors: red largest, green largest, blue largest.
        let g_b = self.bin(BinaryOp::Sub, g, b, span);
        let from_red = self.bin(BinaryOp::Div, g_b, safe, span);
        let b_r = self.bin(BinaryOp::Sub, b, r, span);
        let q = self.bin(BinaryOp::Div, b_r, safe, span);
        let from_green = self.bin(BinaryOp::Add, two, q, span);
        let r_g = self.bin(BinaryOp::Sub, r, g, span);
        let q = self.bin(BinaryOp::Div, r_g, safe, span);
        let from_blue = self.bin(BinaryOp::Add, four, q, span);
        let green_max = self.bin(BinaryOp::Eq, g, mx, span);
        let h = self.select(green_max, from_green, from_blue, span);
        let red_max = self.bin(BinaryOp::Eq, r, mx, span);
        let h = self.select(red_max, from_red, h, span);
        let h = self.bin(BinaryOp::Mul, h, sixth, span);
        let wrapped = self.bin(BinaryOp::Add, h, one, span);
        let below = self.bin(BinaryOp::Lt, h, zero, span);
        let h = self.select(below, wrapped, h, span);
        (mx, mn, self.select(grey, zero, h, span))
    }

    /// CIE XYZ to chromaticity and luminance (x, y, Y); black is 0.
    pub fn xyz_to_xyy(&mut self, c: H, span: Span) -> H {
        let (x, y) = (self.extract(c, 0, span), self.extract(c, 1, span));
        let z = self.extract(c, 2, span);
        let (zero, one) = (self.f(0.0, span), self.f(1.0, span));
        let xy = self.bin(BinaryOp::Add, x, y, span);
        let sum = self.bin(BinaryOp::Add, xy, z, span);
        let black = self.bin(BinaryOp::Eq, sum, zero, span);
        let safe = self.select(black, one, sum, span);
        let cx = self.bin(BinaryOp::Div, x, safe, span);
        let cy = self.bin(BinaryOp::Div, y, safe, span);
        self.compose(vec![cx, cy, y], span)
    }

    /// (x, y, Y) to CIE XYZ; y = 0 is black.
    pub fn xyy_to_xyz(&mut self, c: H, span: Span) -> H {
        let (x, y) = (self.extract(c, 0, span), self.extract(c, 1, span));
        let lum = self.extract(c, 2, span);
        let (zero, one) = (self.f(0.0, span), self.f(1.0, span));
        let none = self.bin(BinaryOp::Eq, y, zero, span);
        let safe = self.select(none, one, y, span);
        let scale = self.bin(BinaryOp::Div, lum, safe, span);
        let scale = self.select(none, zero, scale, span);
        let big_x = self.bin(BinaryOp::Mul, x, scale, span);
        let omx = self.bin(BinaryOp::Sub, one, x, span);
        let zc = self.bin(BinaryOp::Sub, omx, y, span);
        let big_z = self.bin(BinaryOp::Mul, zc, scale, span);
        let big_y = self.select(none, zero, lum, span);
        self.compose(vec![big_x, big_y, big_z], span)
    }

    /// `log(x) / log(base)`.
    pub fn log_base(&mut self, x: H, base: H, span: Span) -> H {
        let a = self.math(MathFn::Log, &[x], span);
        let b = self.math(MathFn::Log, &[base], span);
        self.bin(BinaryOp::Div, a, b, span)
    }

    /// -1, 0 or 1 (0 for 0 and NaN).
    pub fn sign(&mut self, x: H, span: Span) -> H {
        self.per_component(&[x], span, |b, a| {
            let (z, one, minus) = (b.f(0.0, span), b.f(1.0, span), b.f(-1.0, span));
            let neg = b.bin(BinaryOp::Lt, a[0], z, span);
            let s = b.select(neg, minus, z, span);
            let pos = b.bin(BinaryOp::Gt, a[0], z, span);
            b.select(pos, one, s, span)
        })
    }

    /// Rounding half away from zero (RSL's `round`); exact for every f32.
    pub fn round(&mut self, x: H, span: Span) -> H {
        self.per_component(&[x], span, |b, a| {
            // x - trunc(x) is exact, so the halfway test is too.
            let t = b.math(MathFn::Trunc, &[a[0]], span);
            let d = b.bin(BinaryOp::Sub, a[0], t, span);
            let (half, mhalf, one) = (b.f(0.5, span), b.f(-0.5, span), b.f(1.0, span));
            let down = b.bin(BinaryOp::Le, d, mhalf, span);
            let tm = b.bin(BinaryOp::Sub, t, one, span);
            let r = b.select(down, tm, t, span);
            let up = b.bin(BinaryOp::Ge, d, half, span);
            let tp = b.bin(BinaryOp::Add, t, one, span);
            b.select(up, tp, r, span)
        })
    }

    /// `min(max(x, lo), hi)`.
    pub fn clamp(&mut self, x: H, lo: H, hi: H, span: Span) -> H {
        let m = self.math(MathFn::Max, &[x, lo], span);
        self.math(MathFn::Min, &[m, hi], span)
    }

    /// `a (1 - t) + b t`.
    pub fn mix(&mut self, a: H, b: H, t: H, span: Span) -> H {
        let to = if [a, b, t].iter().any(|h| self.ty(*h) == Ty::Vec3) {
            Ty::Vec3
        } else {
            Ty::Float
        };
        let (a, b) = (self.widen(a, to, span), self.widen(b, to, span));
        let one = self.f(1.0, span);
        let one = self.widen(one, self.ty(t), span);
        let omt = self.bin(BinaryOp::Sub, one, t, span);
        let x = self.bin(BinaryOp::Mul, a, omt, span);
        let y = self.bin(BinaryOp::Mul, b, t, span);
        self.bin(BinaryOp::Add, x, y, span)
    }

    /// Per component: `if_less` where `a < b`, else `otherwise` (the
    /// choice `min`/`max` make, for their derivatives).
    pub fn select_less(&mut self, a: H, b: H, if_less: H, otherwise: H, span: Span) -> H {
        let to = if [a, b, if_less, otherwise]
            .iter()
            .any(|h| self.ty(*h) == Ty::Vec3)
        {
            Ty::Vec3
        } else {
            Ty::Float
        };
        let args: Vec<H> = [a, b, if_less, otherwise]
            .iter()
            .map(|h| self.widen(*h, to, span))
            .collect();
        self.per_component(&args, span, |bl, x| {
            let less = bl.bin(BinaryOp::Lt, x[0], x[1], span);
            bl.select(less, x[2], x[3], span)
        })
    }

    /// 0 where `x < edge`, else 1.
    pub fn step(&mut self, edge: H, x: H, span: Span) -> H {
        self.per_component(&[edge, x], span, |b, a| {
            let below = b.bin(BinaryOp::Lt, a[1], a[0], span);
            let (z, one) = (b.f(0.0, span), b.f(1.0, span));
            b.select(below, z, one, span)
        })
    }

    /// 0 below `e0`, 1 from `e1`, `t^2 (3 - 2t)` between, `t = (x - e0) / (e1 - e0)`.
    pub fn smoothstep(&mut self, e0: H, e1: H, x: H, span: Span) -> H {
        self.per_component(&[e0, e1, x], span, |b, a| {
            let (e0, e1, x) = (a[0], a[1], a[2]);
            let num = b.bin(BinaryOp::Sub, x, e0, span);
            let den = b.bin(BinaryOp::Sub, e1, e0, span);
            let t = b.bin(BinaryOp::Div, num, den, span);
            let (two, three) = (b.f(2.0, span), b.f(3.0, span));
            let t2 = b.bin(BinaryOp::Mul, t, t, span);
            let tt = b.bin(BinaryOp::Mul, two, t, span);
            let k = b.bin(BinaryOp::Sub, three, tt, span);
            let poly = b.bin(BinaryOp::Mul, t2, k, span);
            let (z, one) = (b.f(0.0, span), b.f(1.0, span));
            let above = b.bin(BinaryOp::Ge, x, e1, span);
            let r = b.select(above, one, poly, span);
            let below = b.bin(BinaryOp::Lt, x, e0, span);
            b.select(below, z, r, span)
        })
    }

    /// `v / length(v)`, and 0 for a zero vector.
    pub fn normalize(&mut self, v: H, span: Span) -> H {
        let l = self.math(MathFn::Length, &[v], span);
        let (z, one) = (self.f(0.0, span), self.f(1.0, span));
        let inv = self.bin(BinaryOp::Div, one, l, span);
        let pos = self.bin(BinaryOp::Gt, l, z, span);
        let k = self.select(pos, inv, z, span);
        self.bin(BinaryOp::Mul, v, k, span)
    }

    /// `i - 2 (i . n) n`.
    pub fn reflect(&mut self, i: H, n: H, span: Span) -> H {
        let d = self.math(MathFn::Dot, &[i, n], span);
        let two = self.f(2.0, span);
        let d2 = self.bin(BinaryOp::Mul, d, two, span);
        let s = self.bin(BinaryOp::Mul, n, d2, span);
        self.bin(BinaryOp::Sub, i, s, span)
    }

    /// Component i of matrix m (row-major).
    fn m(&mut self, m: H, i: usize, span: Span) -> H {
        self.extract(m, i as u8, span)
    }

    /// `sum_r v[r] * m[4 r + c]` over the rows `0..3`, plus `m[12 + c]`
    /// when `w1`.
    fn row_times(&mut self, v: H, m: H, c: usize, w1: bool, span: Span) -> H {
        let mut acc = None;
        for r in 0..3 {
            let x = self.extract(v, r as u8, span);
            let e = self.m(m, 4 * r + c, span);
            let p = self.bin(BinaryOp::Mul, x, e, span);
            acc = Some(match acc {
                Some(a) => self.bin(BinaryOp::Add, a, p, span),
                None => p,
            });
        }
        let acc = acc.expect("three rows");
        if w1 {
            let t = self.m(m, 12 + c, span);
            self.bin(BinaryOp::Add, acc, t, span)
        } else {
            acc
        }
    }

    /// `[p 1] M` divided by its w (w = 0 divides by 1).
    pub fn transform_point(&mut self, m: H, p: H, span: Span) -> H {
        let h: Vec<H> = (0..4)
            .map(|c| self.row_times(p, m, c, true, span))
            .collect();
        let (z, one) = (self.f(0.0, span), self.f(1.0, span));
        let is0 = self.bin(BinaryOp::Eq, h[3], z, span);
        let w = self.select(is0, one, h[3], span);
        let parts = (0..3)
            .map(|c| self.bin(BinaryOp::Div, h[c], w, span))
            .collect();
        self.compose(parts, span)
    }

    /// `[v 0] M`.
    pub fn transform_vector(&mut self, m: H, v: H, span: Span) -> H {
        let parts = (0..3)
            .map(|c| self.row_times(v, m, c, false, span))
            .collect();
        self.compose(parts, span)
    }

    /// `n (M^-1)^T`: normals transform by the inverse transpose.
    pub fn transform_normal(&mut self, m: H, n: H, span: Span) -> H {
        let inv = self.inverse(m, span);
        let parts = (0..3)
            .map(|c| {
                let mut acc = None;
                for k in 0..3 {
                    let x = self.extract(n, k as u8, span);
                    let e = self.m(inv, 4 * c + k, span);
                    let p = self.bin(BinaryOp::Mul, x, e, span);
                    acc = Some(match acc {
                        Some(a) => self.bin(BinaryOp::Add, a, p, span),
                        None => p,
                    });
                }
                acc.expect("three terms")
            })
            .collect();
        self.compose(parts, span)
    }

    /// The matrix product `a b`.
    pub fn matmul(&mut self, a: H, b: H, span: Span) -> H {
        let parts = (0..16)
            .map(|i| {
                let (r, c) = (i / 4, i % 4);
                let mut acc = None;
                for k in 0..4 {
                    let x = self.m(a, 4 * r + k, span);
                    let y = self.m(b, 4 * k + c, span);
                    let p = self.bin(BinaryOp::Mul, x, y, span);
                    acc = Some(match acc {
                        Some(s) => self.bin(BinaryOp::Add, s, p, span),
                        None => p,
                    });
                }
                acc.expect("four terms")
            })
            .collect();
        self.compose(parts, span)
    }

    pub fn transpose(&mut self, m: H, span: Span) -> H {
        let parts = (0..16)
            .map(|i| self.m(m, 4 * (i % 4) + i / 4, span))
            .collect();
        self.compose(parts, span)
    }

    /// The cofactor of element (r, c): the signed 3x3 minor, expanded over
    /// its six permutations.
    fn cofactor(&mut self, m: H, r: usize, c: usize, span: Span) -> H {
        const PERMS: [([usize; 3], bool); 6] = [
            ([0, 1, 2], true),
            ([1, 2, 0], true),
            ([2, 0, 1], true),
            ([0, 2, 1], false),
            ([2, 1, 0], false),
            ([1, 0, 2], false),
        ];
        let others = |k: usize| -> [usize; 3] {
            let mut o = [0; 3];
            for (slot, i) in o.iter_mut().zip((0..4).filter(|i| *i != k)) {
                *slot = i;
            }
            o
        };
        let (rows, cols) = (others(r), others(c));
        let mut acc: Option<H> = None;
        for (p, even) in PERMS {
            let a = self.m(m, 4 * rows[0] + cols[p[0]], span);
            let b = self.m(m, 4 * rows[1] + cols[p[1]], span);
            let d = self.m(m, 4 * rows[2] + cols[p[2]], span);
            let x = self.bin(BinaryOp::Mul, a, b, span);
            let x = self.bin(BinaryOp::Mul, x, d, span);
            // The cofactor's sign (-1)^(r+c) folds into the term's.
            let plus = even == (r + c).is_multiple_of(2);
            acc = Some(match acc {
                Some(s) => self.bin(if plus { BinaryOp::Add } else { BinaryOp::Sub }, s, x, span),
                None if plus => x,
                None => self.push(Expr::Unary(UnaryOp::Neg, x), span),
            });
        }
        acc.expect("six terms")
    }

    /// The determinant, expanded along the first row.
    fn determinant_of(&mut self, m: H, cof: &[[H; 4]; 4], span: Span) -> H {
        let mut det = None;
        for (c, cof_c) in cof[0].iter().enumerate() {
            let a = self.m(m, c, span);
            let t = self.bin(BinaryOp::Mul, a, *cof_c, span);
            det = Some(match det {
                Some(d) => self.bin(BinaryOp::Add, d, t, span),
                None => t,
            });
        }
        det.expect("four terms")
    }

    fn cofactors(&mut self, m: H, span: Span) -> [[H; 4]; 4] {
        let mut cof = [[m; 4]; 4];
        for (r, row) in cof.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = self.cofactor(m, r, c, span);
            }
        }
        cof
    }

    pub fn determinant(&mut self, m: H, span: Span) -> H {
        let cof = self.cofactors(m, span);
        self.determinant_of(m, &cof, span)
    }

    /// The adjugate over the determinant; all zeros where the determinant
    /// is 0 or not finite.
    pub fn inverse(&mut self, m: H, span: Span) -> H {
        let cof = self.cofactors(m, span);
        let det = self.determinant_of(m, &cof, span);
        let (z, one, big) = (
            self.f(0.0, span),
            self.f(1.0, span),
            self.f(MAX_FINITE, span),
        );
        let inv_det = self.bin(BinaryOp::Div, one, det, span);
        let nonzero = self.bin(BinaryOp::Ne, det, z, span);
        let ad = self.math(MathFn::Abs, &[det], span);
        let finite = self.bin(BinaryOp::Le, ad, big, span);
        let ok = self.bin(BinaryOp::And, nonzero, finite, span);
        let k = self.select(ok, inv_det, z, span);
        let parts = (0..16)
            .map(|i| {
                let (r, c) = (i / 4, i % 4);
                self.bin(BinaryOp::Mul, cof[c][r], k, span)
            })
            .collect();
        self.compose(parts, span)
    }

    /// `random()` at call site `site`: a PCG-style integer hash of
    /// (point id, site, channel) mapped to [0, 1) with 24 bits (exact in
    /// f32), per channel of a `Float` or `Vec3`.
    pub fn random(&mut self, site: u32, ty: Ty, span: Span) -> H {
        let id = self.push(Expr::PointId, span);
        let channel = |b: &mut Builder, c: u32| {
            let mut v = [
                id,
                b.int((site.wrapping_mul(0x9E37_79B9) ^ c) as i32, span),
                b.int(c.wrapping_add(0x632B_E5AB) as i32, span),
            ];
            let (mul, add) = (b.int(1664525, span), b.int(1013904223, span));
            let sixteen = b.int(16, span);
            for _ in 0..2 {
                for x in v.iter_mut() {
                    let m = b.bin(BinaryOp::Mul, *x, mul, span);
                    *x = b.bin(BinaryOp::Add, m, add, span);
                }
                let m = b.bin(BinaryOp::Mul, v[1], v[2], span);
                v[0] = b.bin(BinaryOp::Add, v[0], m, span);
                let m = b.bin(BinaryOp::Mul, v[2], v[0], span);
                v[1] = b.bin(BinaryOp::Add, v[1], m, span);
                let m = b.bin(BinaryOp::Mul, v[0], v[1], span);
                v[2] = b.bin(BinaryOp::Add, v[2], m, span);
                for x in v.iter_mut() {
                    let s = b.bin(BinaryOp::Shr, *x, sixteen, span);
                    *x = b.bin(BinaryOp::BitXor, *x, s, span);
                }
            }
            let eight = b.int(8, span);
            let top = b.bin(BinaryOp::Shr, v[0], eight, span);
            let f = b.push(Expr::Convert(top, Ty::Float), span);
            let den = b.f(16_777_216.0, span);
            b.bin(BinaryOp::Div, f, den, span)
        };
        if ty == Ty::Vec3 {
            let parts = (0..3).map(|c| channel(self, c)).collect();
            self.compose(parts, span)
        } else {
            channel(self, 0)
        }
    }

    /// Whether a float is finite (|x| <= the largest f32; NaN is not).
    fn finite(&mut self, x: H, span: Span) -> H {
        let a = self.math(MathFn::Abs, &[x], span);
        let big = self.f(MAX_FINITE, span);
        self.bin(BinaryOp::Le, a, big, span)
    }

    /// Bilinear, repeating lookup of image `strings[file]` at (s, t),
    /// `channels` (1 or 3) channels from `channel` (a float) on.
    pub fn image_lookup(
        &mut self,
        file: u32,
        channels: u8,
        channel: H,
        s: H,
        t: H,
        span: Span,
    ) -> H {
        let ch = self.push(Expr::Convert(channel, Ty::Int), span);
        // Per axis: (fraction, lower texel, upper texel), wrapped.
        let axis = |b: &mut Builder, c: H, axis: u8| {
            let n = b.push(Expr::ImageSize { file, axis }, span);
            let nf = b.push(Expr::Convert(n, Ty::Float), span);
            let fl = b.math(MathFn::Floor, &[c], span);
            let fr = b.bin(BinaryOp::Sub, c, fl, span);
            let scaled = b.bin(BinaryOp::Mul, fr, nf, span);
            let half = b.f(0.5, span);
            let x = b.bin(BinaryOp::Sub, scaled, half, span);
            let x0 = b.math(MathFn::Floor, &[x], span);
            let f = b.bin(BinaryOp::Sub, x, x0, span);
            let xi = b.push(Expr::Convert(x0, Ty::Int), span);
            let one = b.int(1, span);
            let lo = b.bin(BinaryOp::Mod, xi, n, span);
            let xi1 = b.bin(BinaryOp::Add, xi, one, span);
            let hi = b.bin(BinaryOp::Mod, xi1, n, span);
            (f, lo, hi)
        };
        let (fx, x0, x1) = axis(self, s, 0);
        let (fy, y0, y1) = axis(self, t, 1);
        let texel = |b: &mut Builder, x: H, y: H| {
            b.push(
                Expr::ImageTexel {
                    file,
                    channels,
                    channel: ch,
                    x,
                    y,
                },
                span,
            )
        };
        let (a, b) = (texel(self, x0, y0), texel(self, x1, y0));
        let (c, d) = (texel(self, x0, y1), texel(self, x1, y1));
        // p + (q - p) w
        let lerp = |bl: &mut Builder, p: H, q: H, w: H| {
            let d = bl.bin(BinaryOp::Sub, q, p, span);
            let dw = bl.bin(BinaryOp::Mul, d, w, span);
            bl.bin(BinaryOp::Add, p, dw, span)
        };
        let top = lerp(self, a, b, fx);
        let bot = lerp(self, c, d, fx);
        let v = lerp(self, top, bot, fy);
        let (fs, ft) = (self.finite(s, span), self.finite(t, span));
        let ok = self.bin(BinaryOp::And, fs, ft, span);
        let z = self.f(0.0, span);
        let z = self.widen(z, self.ty(v), span);
        self.select(ok, v, z, span)
    }

    /// `environment()`: a latitude-longitude image looked up in direction
    /// `dir` (s from the azimuth around +y, t from the polar angle).
    pub fn environment(&mut self, file: u32, channels: u8, channel: H, dir: H, span: Span) -> H {
        let (x, y, z) = (
            self.extract(dir, 0, span),
            self.extract(dir, 1, span),
            self.extract(dir, 2, span),
        );
        let len = self.math(MathFn::Length, &[dir], span);
        let tiny = self.f(1e-30, span);
        let len = self.math(MathFn::Max, &[len, tiny], span);
        let az = self.math(MathFn::Atan2, &[x, z], span);
        let (tau, half) = (self.f(std::f64::consts::TAU, span), self.f(0.5, span));
        let sa = self.bin(BinaryOp::Div, az, tau, span);
        let s = self.bin(BinaryOp::Add, half, sa, span);
        let cy = self.bin(BinaryOp::Div, y, len, span);
        let (lo, hi) = (self.f(-1.0, span), self.f(1.0, span));
        let cy = self.clamp(cy, lo, hi, span);
        let polar = self.math(MathFn::Acos, &[cy], span);
        let pi = self.f(std::f64::consts::PI, span);
        let t = self.bin(BinaryOp::Div, polar, pi, span);
        self.image_lookup(file, channels, channel, s, t, span)
    }

    /// A cubic spline of `basis` (one of [`SPLINE_BASES`], not "linear")
    /// through the `n` knots of array local `knots` at parameter `t`
    /// (clamped to [0, 1]): `(n - 4) / step + 1` segments.
    pub fn spline(&mut self, basis: usize, knots: Handle<Local>, n: u32, t: H, span: Span) -> H {
        let (_, step, m) = SPLINE_BASES[basis];
        let nseg = (n - 4) / step + 1;
        // x = clamp(t, 0, 1) * nseg; seg = min(floor(x), nseg - 1); u = x - seg
        let (z, o) = (self.f(0.0, span), self.f(1.0, span));
        let tc = self.clamp(t, z, o, span);
        let ns = self.f(nseg as f64, span);
        let x = self.bin(BinaryOp::Mul, tc, ns, span);
        let fl = self.math(MathFn::Floor, &[x], span);
        let last = self.f((nseg - 1) as f64, span);
        let seg = self.math(MathFn::Min, &[fl, last], span);
        let u = self.bin(BinaryOp::Sub, x, seg, span);
        let stp = self.f(step as f64, span);
        let first = self.bin(BinaryOp::Mul, seg, stp, span);
        let u2 = self.bin(BinaryOp::Mul, u, u, span);
        let u3 = self.bin(BinaryOp::Mul, u2, u, span);
        let powers = [u3, u2, u, o];
        let mut acc: Option<H> = None;
        #[allow(clippy::needless_range_loop)] // j indexes the basis columns and the knots
        for j in 0..4 {
            // weight_j = sum_i powers[i] * m[i][j]
            let mut w: Option<H> = None;
            for (i, pw) in powers.iter().enumerate() {
                let c = m[i][j];
                if c == 0.0 {
                    continue;
                }
                let ch = self.f(c, span);
                let term = self.bin(BinaryOp::Mul, *pw, ch, span);
                w = Some(match w {
                    Some(p) => self.bin(BinaryOp::Add, p, term, span),
                    None => term,
                });
            }
            let Some(w) = w else { continue };
            let off = self.f(j as f64, span);
            let ix = self.bin(BinaryOp::Add, first, off, span);
            let ixi = self.push(Expr::Convert(ix, Ty::Int), span);
            let knot = self.push(Expr::LoadElem(knots, ixi), span);
            let term = self.bin(BinaryOp::Mul, knot, w, span);
            acc = Some(match acc {
                Some(p) => self.bin(BinaryOp::Add, p, term, span),
                None => term,
            });
        }
        acc.expect("a basis has weights")
    }

    /// The "linear" spline: knots 1..n-2 interpolated piecewise linearly
    /// (the end knots are the curve's tangent controls, as for the other
    /// bases; with fewer than 4 knots all are interpolated).
    pub fn linear_spline(&mut self, knots: Handle<Local>, n: u32, t: H, span: Span) -> H {
        let inner = n.saturating_sub(2).max(2);
        let nseg = inner - 1;
        let (z, o) = (self.f(0.0, span), self.f(1.0, span));
        let tc = self.clamp(t, z, o, span);
        let ns = self.f(nseg as f64, span);
        let x = self.bin(BinaryOp::Mul, tc, ns, span);
        let fl = self.math(MathFn::Floor, &[x], span);
        let last = self.f((nseg - 1) as f64, span);
        let seg = self.math(MathFn::Min, &[fl, last], span);
        let u = self.bin(BinaryOp::Sub, x, seg, span);
        let b = self.f(if n >= 4 { 1.0 } else { 0.0 }, span);
        let i0 = self.bin(BinaryOp::Add, seg, b, span);
        let i1 = self.bin(BinaryOp::Add, i0, o, span);
        let i0 = self.push(Expr::Convert(i0, Ty::Int), span);
        let i1 = self.push(Expr::Convert(i1, Ty::Int), span);
        let a = self.push(Expr::LoadElem(knots, i0), span);
        let c = self.push(Expr::LoadElem(knots, i1), span);
        self.mix(a, c, u, span)
    }
}
