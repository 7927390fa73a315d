//! Rays cast from shaders, written once as IR like the rest of the
//! library ([`super::library`]): `shadow`, `transmission` and `occlusion`
//! expand here into a traversal of the run's ray scene, read word by
//! word with [`Expr::SceneWords`]. Every backend runs this one traversal;
//! the runtime only packs and binds the scene (`salt_runtime::scene::rays`).
//!
//! # The ray scene's layout
//! An array of f32 words. Word 0 is the node count `n` (0: an empty
//! scene, where every ray goes free). Node `i` takes the
//! [`NODE_WORDS`] words from `HEADER_WORDS + i * NODE_WORDS`, in the
//! depth-first order of a bounding-volume hierarchy whose links are
//! threaded (no stack: the traversal moves forward only, so it ends
//! within `n` steps):
//! - a **box**: word 0 the node to go to when the ray misses the box
//!   (its `skip`, past the subtree; a hit goes on to the next node),
//!   words 1-3 its low corner, 4-6 its high corner;
//! - a **triangle**: word 0 is -1; words 1-3 a corner `v0`, 4-6 and 7-9
//!   the edges `v1 - v0` and `v2 - v0`, 10-12 the light it lets through
//!   per channel (1 - its opacity). The next node follows.
//!
//! Integers (counts, links) are f32 words, exact below 2^24
//! ([`MAX_NODES`]). Positions are in the shading space ("current",
//! camera space), as `P` is.
//!
//! # Semantics
//! A ray `o + t d` meets every triangle (both faces) with `t` in
//! `(tmin, tmax)`; what it carries is the product of their
//! transmittances, in any order (the product commutes, so the traversal
//! may stop once every channel is 0). Sampled rays follow fixed
//! patterns (Vogel's spiral on a disc, its cosine-weighted lift to a
//! hemisphere), so a point's result depends on the point alone: tiled
//! renders stay bit-identical.

use super::{BinaryOp, Builder, Expr, Expression, Handle, MathFn, Stmt, Ty};
use crate::diag::Span;

type H = Handle<Expression>;

/// Words before the first node.
pub const HEADER_WORDS: u32 = 1;
/// Words per node.
pub const NODE_WORDS: u32 = 13;
/// The most nodes a ray scene holds (indices stay exact in f32).
pub const MAX_NODES: usize = 1 << 22;
/// The most rays one call casts (`"samples"`, `occlusion`'s samples):
/// larger counts are clamped to it.
pub const MAX_RAY_SAMPLES: i32 = 1024;
/// The output where trace site `k` (the k-th `trace` call lowered)
/// leaves the start of its ray (`Vec3`, current space), and the one with
/// its direction (0 where the call did not run): what the runtime casts.
/// The colour seen along it comes back as the `Param` input
/// [`trace_color`]`(k)`, in a second run of the kernel.
pub fn trace_from(k: u32) -> String {
    format!("trace:{k}:from")
}

/// See [`trace_from`].
pub fn trace_dir(k: u32) -> String {
    format!("trace:{k}:dir")
}

/// The output with the number of rays a hemisphere site casts
/// (`indirectdiffuse`: cosine-weighted about its direction, the normal,
/// as [`Builder::occlusion`] casts them); a plain `trace` site has none.
pub fn trace_samples(k: u32) -> String {
    format!("trace:{k}:samples")
}

/// See [`trace_from`].
pub fn trace_color(k: u32) -> String {
    format!("trace:{k}")
}

/// The `Param` input `raylevel()` reads: how many bounces of `trace`
/// the ray being shaded took (0 from the camera, and wherever no one
/// binds it).
pub const RAY_LEVEL: &str = "ray:level";

/// Whether an output or input `name` is a trace site's ([`trace_from`],
/// [`trace_dir`], [`trace_color`]): a network keeps such outputs beside
/// `Ci` and `Oi`.
pub fn is_trace_site(name: &str) -> bool {
    name.starts_with("trace:")
}

/// The golden angle, radians: successive samples of Vogel's spiral.
pub const GOLDEN_ANGLE: f64 = 2.399_963_229_728_653;

impl Builder {
    fn scene_word(&mut self, at: H, width: u8, span: Span) -> H {
        self.push(Expr::SceneWords { at, width }, span)
    }

    fn int_add(&mut self, a: H, k: i32, span: Span) -> H {
        let kk = self.int(k, span);
        self.bin(BinaryOp::Add, a, kk, span)
    }

    /// What the ray `o + t d` carries from `t = tmin` to `t = tmax` (a
    /// colour): 1 per channel where nothing is in the way, times the
    /// transmittance of every triangle it meets between.
    pub fn transmittance(&mut self, o: H, d: H, tmin: H, tmax: H, span: Span) -> H {
        let one = self.f(1.0, span);
        let ones = self.push(Expr::Splat(one, Ty::Vec3), span);
        let carried = self.local("ray_carried", Ty::Vec3, None, span);
        self.stmt(Stmt::Store {
            local: carried,
            value: ones,
        });
        let node = self.local("ray_node", Ty::Int, None, span);
        let zero_i = self.int(0, span);
        self.stmt(Stmt::Store {
            local: node,
            value: zero_i,
        });
        let count = self.scene_word(zero_i, 1, span);
        let count = self.push(Expr::Convert(count, Ty::Int), span);
        // 1 / d with each component kept off 0, so the slab test meets no
        // 0 * inf.
        let tiny = self.f(1e-20, span);
        let zero = self.f(0.0, span);
        let inv: Vec<H> = (0..3)
            .map(|c| {
                let x = self.extract(d, c, span);
                let ax = self.math(MathFn::Abs, &[x], span);
                let small = self.bin(BinaryOp::Lt, ax, tiny, span);
                let neg = self.bin(BinaryOp::Lt, x, zero, span);
                let ntiny = self.f(-1e-20, span);
                let off = self.select(neg, ntiny, tiny, span);
                let x = self.select(small, off, x, span);
                self.bin(BinaryOp::Div, one, x, span)
            })
            .collect();

        self.begin_block();
        let at = self.push(Expr::Load(node), span);
        let inside = self.bin(BinaryOp::Lt, at, count, span);
        self.begin_block();
        self.stmt(Stmt::Break);
        let leave = self.end_block();
        self.stmt(Stmt::If {
            cond: inside,
            accept: Vec::new(),
            reject: leave,
        });
        let words = self.int(NODE_WORDS as i32, span);
        let base = self.bin(BinaryOp::Mul, at, words, span);
        let base = self.int_add(base, HEADER_WORDS as i32, span);
        let tag = self.scene_word(base, 1, span);
        let a = self.int_add(base, 1, span);
        let a = self.scene_word(a, 3, span);
        let b = self.int_add(base, 4, span);
        let b = self.scene_word(b, 3, span);
        let is_triangle = self.bin(BinaryOp::Lt, tag, zero, span);
        let next = self.int_add(at, 1, span);

        // A triangle (Moller-Trumbore, both faces): v0 = a, e1 = b.
        self.begin_block();
        let e2 = self.int_add(base, 7, span);
        let e2 = self.scene_word(e2, 3, span);
        let pvec = self.math(MathFn::Cross, &[d, e2], span);
        let det = self.math(MathFn::Dot, &[b, pvec], span);
        let inv_det = self.bin(BinaryOp::Div, one, det, span);
        let tvec = self.bin(BinaryOp::Sub, o, a, span);
        let u = self.math(MathFn::Dot, &[tvec, pvec], span);
        let u = self.bin(BinaryOp::Mul, u, inv_det, span);
        let qvec = self.math(MathFn::Cross, &[tvec, b], span);
        let v = self.math(MathFn::Dot, &[d, qvec], span);
        let v = self.bin(BinaryOp::Mul, v, inv_det, span);
        let t = self.math(MathFn::Dot, &[e2, qvec], span);
        let t = self.bin(BinaryOp::Mul, t, inv_det, span);
        let uv = self.bin(BinaryOp::Add, u, v, span);
        let tests = [
            self.bin(BinaryOp::Ge, u, zero, span),
            self.bin(BinaryOp::Ge, v, zero, span),
            self.bin(BinaryOp::Le, uv, one, span),
            self.bin(BinaryOp::Gt, t, tmin, span),
            self.bin(BinaryOp::Lt, t, tmax, span),
        ];
        let hit = tests[1..]
            .iter()
            .fold(tests[0], |acc, x| self.bin(BinaryOp::And, acc, *x, span));
        self.begin_block();
        let through = self.int_add(base, 10, span);
        let through = self.scene_word(through, 3, span);
        let was = self.push(Expr::Load(carried), span);
        let now = self.bin(BinaryOp::Mul, was, through, span);
        self.stmt(Stmt::Store {
            local: carried,
            value: now,
        });
        let r = self.extract(now, 0, span);
        let g = self.extract(now, 1, span);
        let bl = self.extract(now, 2, span);
        let most = self.math(MathFn::Max, &[r, g], span);
        let most = self.math(MathFn::Max, &[most, bl], span);
        let dark = self.bin(BinaryOp::Le, most, zero, span);
        self.begin_block();
        self.stmt(Stmt::Break);
        let stop = self.end_block();
        self.stmt(Stmt::If {
            cond: dark,
            accept: stop,
            reject: Vec::new(),
        });
        let met = self.end_block();
        self.stmt(Stmt::If {
            cond: hit,
            accept: met,
            reject: Vec::new(),
        });
        self.stmt(Stmt::Store {
            local: node,
            value: next,
        });
        let triangle = self.end_block();

        // A box (the slab test): lo = a, hi = b.
        self.begin_block();
        let mut near = tmin;
        let mut far = tmax;
        for c in 0..3u8 {
            let (lo, hi, oc) = (
                self.extract(a, c, span),
                self.extract(b, c, span),
                self.extract(o, c, span),
            );
            let t0 = self.bin(BinaryOp::Sub, lo, oc, span);
            let t0 = self.bin(BinaryOp::Mul, t0, inv[c as usize], span);
            let t1 = self.bin(BinaryOp::Sub, hi, oc, span);
            let t1 = self.bin(BinaryOp::Mul, t1, inv[c as usize], span);
            let (small, large) = (
                self.math(MathFn::Min, &[t0, t1], span),
                self.math(MathFn::Max, &[t0, t1], span),
            );
            near = self.math(MathFn::Max, &[near, small], span);
            far = self.math(MathFn::Min, &[far, large], span);
        }
        let enters = self.bin(BinaryOp::Le, near, far, span);
        let skip = self.push(Expr::Convert(tag, Ty::Int), span);
        let to = self.select(enters, next, skip, span);
        self.stmt(Stmt::Store {
            local: node,
            value: to,
        });
        let boxed = self.end_block();
        self.stmt(Stmt::If {
            cond: is_triangle,
            accept: triangle,
            reject: boxed,
        });
        let body = self.end_block();
        self.stmt(Stmt::Loop {
            body,
            continuing: Vec::new(),
            span,
        });
        self.push(Expr::Load(carried), span)
    }

    /// The mean of a colour's channels: how much of a ray gets through.
    fn mean_channel(&mut self, c: H, span: Span) -> H {
        let (r, g, b) = (
            self.extract(c, 0, span),
            self.extract(c, 1, span),
            self.extract(c, 2, span),
        );
        let s = self.bin(BinaryOp::Add, r, g, span);
        let s = self.bin(BinaryOp::Add, s, b, span);
        let third = self.f(1.0 / 3.0, span);
        self.bin(BinaryOp::Mul, s, third, span)
    }

    /// `samples` (an `Int`) clamped to 1..=[`MAX_RAY_SAMPLES`].
    fn sample_count(&mut self, samples: H, span: Span) -> H {
        let lo = self.int(1, span);
        let hi = self.int(MAX_RAY_SAMPLES, span);
        let below = self.bin(BinaryOp::Lt, samples, lo, span);
        let n = self.select(below, lo, samples, span);
        let above = self.bin(BinaryOp::Gt, n, hi, span);
        self.select(above, hi, n, span)
    }

    /// Two unit vectors perpendicular to unit `n` and to each other.
    fn basis(&mut self, n: H, span: Span) -> (H, H) {
        let nx = self.extract(n, 0, span);
        let ax = self.math(MathFn::Abs, &[nx], span);
        let k = self.f(0.9, span);
        let steep = self.bin(BinaryOp::Gt, ax, k, span);
        let (z, o) = (self.f(0.0, span), self.f(1.0, span));
        let ey = self.compose(vec![z, o, z], span);
        let ex = self.compose(vec![o, z, z], span);
        let pick = self.select(steep, ey, ex, span);
        let t = self.math(MathFn::Cross, &[pick, n], span);
        let t = self.normalize(t, span);
        let s = self.math(MathFn::Cross, &[n, t], span);
        (t, s)
    }

    /// Adds `sample(b, i, n)` (a value of type `ty`) over i in 0..n for
    /// `samples` clamped to 1..=[`MAX_RAY_SAMPLES`] (i and n as floats)
    /// and divides by n: the mean over the samples.
    fn sample_mean(
        &mut self,
        samples: H,
        ty: Ty,
        span: Span,
        mut sample: impl FnMut(&mut Builder, H, H) -> H,
    ) -> H {
        let n = self.sample_count(samples, span);
        let nf = self.push(Expr::Convert(n, Ty::Float), span);
        let zero = self.f(0.0, span);
        let zero = self.widen(zero, ty, span);
        let sum = self.local("ray_sum", ty, None, span);
        self.stmt(Stmt::Store {
            local: sum,
            value: zero,
        });
        let i = self.local("ray_sample", Ty::Int, None, span);
        let zi = self.int(0, span);
        self.stmt(Stmt::Store {
            local: i,
            value: zi,
        });
        self.begin_block();
        let iv = self.push(Expr::Load(i), span);
        let more = self.bin(BinaryOp::Lt, iv, n, span);
        self.begin_block();
        self.stmt(Stmt::Break);
        let leave = self.end_block();
        self.stmt(Stmt::If {
            cond: more,
            accept: Vec::new(),
            reject: leave,
        });
        let fi = self.push(Expr::Convert(iv, Ty::Float), span);
        let got = sample(self, fi, nf);
        let was = self.push(Expr::Load(sum), span);
        let now = self.bin(BinaryOp::Add, was, got, span);
        self.stmt(Stmt::Store {
            local: sum,
            value: now,
        });
        let next = self.int_add(iv, 1, span);
        self.stmt(Stmt::Store {
            local: i,
            value: next,
        });
        let body = self.end_block();
        self.stmt(Stmt::Loop {
            body,
            continuing: Vec::new(),
            span,
        });
        let total = self.push(Expr::Load(sum), span);
        self.bin(BinaryOp::Div, total, nf, span)
    }

    /// Point `i` of `n` of Vogel's spiral on the unit disc: (r cos, r sin)
    /// with r = sqrt((i + 0.5) / n) and the golden angle between points.
    fn spiral(&mut self, i: H, n: H, span: Span) -> (H, H, H) {
        let half = self.f(0.5, span);
        let u = self.bin(BinaryOp::Add, i, half, span);
        let u = self.bin(BinaryOp::Div, u, n, span);
        let r = self.math(MathFn::Sqrt, &[u], span);
        let g = self.f(GOLDEN_ANGLE, span);
        let phi = self.bin(BinaryOp::Mul, i, g, span);
        let (c, s) = (
            self.math(MathFn::Cos, &[phi], span),
            self.math(MathFn::Sin, &[phi], span),
        );
        let x = self.bin(BinaryOp::Mul, r, c, span);
        let y = self.bin(BinaryOp::Mul, r, s, span);
        (x, y, u)
    }

    /// The fraction of light from `to` that reaches `from` (a colour,
    /// `transmission`, and `1 - shadow` for a ray-traced shadow): one ray
    /// from `from + bias` along the segment, or, with `blur > 0`,
    /// `samples` rays to points of a disc about `to` facing `from`, of
    /// radius `blur` times the distance (a cone of half-angle
    /// `atan(blur)`), averaged (one ray, to `to` itself, where `samples`
    /// is 1).
    pub fn segment_transmittance(
        &mut self,
        from: H,
        to: H,
        samples: H,
        blur: H,
        bias: H,
        span: Span,
    ) -> H {
        let d = self.bin(BinaryOp::Sub, to, from, span);
        let len = self.math(MathFn::Length, &[d], span);
        let one = self.f(1.0, span);
        let tiny = self.f(1e-30, span);
        let safe = self.math(MathFn::Max, &[len, tiny], span);
        let tmin = self.bin(BinaryOp::Div, bias, safe, span);
        let zero = self.f(0.0, span);
        let wide = self.bin(BinaryOp::Gt, blur, zero, span);
        let one_i = self.int(1, span);
        let many = self.bin(BinaryOp::Gt, samples, one_i, span);
        let soft = self.bin(BinaryOp::And, wide, many, span);
        let out = self.local("ray_through", Ty::Vec3, None, span);
        self.begin_block();
        let hard = self.transmittance(from, d, tmin, one, span);
        self.stmt(Stmt::Store {
            local: out,
            value: hard,
        });
        let sharp = self.end_block();
        self.begin_block();
        let axis = self.normalize(d, span);
        let (t, s) = self.basis(axis, span);
        let radius = self.bin(BinaryOp::Mul, blur, len, span);
        let mean = self.sample_mean(samples, Ty::Vec3, span, |b, i, n| {
            let (x, y, _) = b.spiral(i, n, span);
            let x = b.bin(BinaryOp::Mul, x, radius, span);
            let y = b.bin(BinaryOp::Mul, y, radius, span);
            let ox = b.bin(BinaryOp::Mul, t, x, span);
            let oy = b.bin(BinaryOp::Mul, s, y, span);
            let off = b.bin(BinaryOp::Add, ox, oy, span);
            let target = b.bin(BinaryOp::Add, to, off, span);
            let dd = b.bin(BinaryOp::Sub, target, from, span);
            let l = b.math(MathFn::Length, &[dd], span);
            let l = b.math(MathFn::Max, &[l, tiny], span);
            let tm = b.bin(BinaryOp::Div, bias, l, span);
            b.transmittance(from, dd, tm, one, span)
        });
        self.stmt(Stmt::Store {
            local: out,
            value: mean,
        });
        let blurred = self.end_block();
        self.stmt(Stmt::If {
            cond: soft,
            accept: blurred,
            reject: sharp,
        });
        self.push(Expr::Load(out), span)
    }

    /// The fraction of light from direction `dir` (unnormalized, a
    /// distant light) that reaches `from`: one ray, unbounded.
    pub fn direction_transmittance(&mut self, from: H, dir: H, bias: H, span: Span) -> H {
        let d = self.normalize(dir, span);
        let far = self.f(f32::MAX as f64, span);
        self.transmittance(from, d, bias, far, span)
    }

    /// `occlusion(P, N, samples)`: the fraction of the hemisphere about
    /// `n` (cosine-weighted, as diffuse light arrives) that the scene
    /// hides within `maxdist` of `p`, from `samples` rays.
    pub fn occlusion(&mut self, p: H, n: H, samples: H, maxdist: H, bias: H, span: Span) -> H {
        let n = self.normalize(n, span);
        let (t, s) = self.basis(n, span);
        self.sample_mean(samples, Ty::Float, span, |b, i, count| {
            let (x, y, u) = b.spiral(i, count, span);
            let one = b.f(1.0, span);
            let zz = b.bin(BinaryOp::Sub, one, u, span);
            let zero = b.f(0.0, span);
            let zz = b.math(MathFn::Max, &[zz, zero], span);
            let z = b.math(MathFn::Sqrt, &[zz], span);
            let ox = b.bin(BinaryOp::Mul, t, x, span);
            let oy = b.bin(BinaryOp::Mul, s, y, span);
            let oz = b.bin(BinaryOp::Mul, n, z, span);
            let d = b.bin(BinaryOp::Add, ox, oy, span);
            let d = b.bin(BinaryOp::Add, d, oz, span);
            let c = b.transmittance(p, d, bias, maxdist, span);
            let through = b.mean_channel(c, span);
            b.bin(BinaryOp::Sub, one, through, span)
        })
    }
}
