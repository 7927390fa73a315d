//! Expansion of noise calls into IR: one pure helper function per used
//! (method, kind, dimension), built from the parts of [`Spec`]. The
//! structure follows [`super::reference`] step by step (the reference is
//! written separately, in f64 Rust, to check this code).

use super::reference;
use super::spec::{Eval, Fade, Gradient, Hash, Spec};
use crate::diag::Span;
use crate::ir::{
    BinaryOp, Builder as IrBuilder, Expr, Expression, Handle, MathFn, NoiseKind, NoiseTexture, Ty,
};

type H = Handle<Expression>;

/// Domain offsets that decorrelate the channels of triple-valued noise:
/// channel c of `color noise(p)` is `noise(p + CHANNEL_OFFSETS[c])`.
pub const CHANNEL_OFFSETS: [[f64; 4]; 3] = [
    [0.0; 4],
    [31.416, 47.853, 12.679, 23.173],
    [-19.313, 7.219, 61.731, -11.503],
];

/// The index of the helper function for `kind` noise of `spec` in `dim`
/// dimensions, adding it (and its tables and textures) to `kernel` on first use.
pub fn function(kernel: &mut IrBuilder, spec: &Spec, kind: NoiseKind, dim: usize) -> u32 {
    function_with(kernel, spec, kind, dim, true)
}

/// [`function`], optionally without the scale to the documented range
/// (the raw lattice sum, for the exact slice property of corner gradients).
pub fn function_with(
    kernel: &mut IrBuilder,
    spec: &Spec,
    kind: NoiseKind,
    dim: usize,
    scaled: bool,
) -> u32 {
    let kname = match kind {
        NoiseKind::Noise => "noise",
        NoiseKind::Snoise => "snoise",
        NoiseKind::Pnoise => "pnoise",
        NoiseKind::Cell => "cellnoise",
    };
    let raw_tag = if scaled { "" } else { "raw_" };
    let name = if kind == NoiseKind::Cell {
        format!("salt_cellnoise_{dim}")
    } else {
        format!("salt_{kname}_{raw_tag}{}_{dim}", spec.ident())
    };
    if let Some(i) = kernel.function_index(&name) {
        return i;
    }
    let mut b = Expander {
        b: IrBuilder::new(name.clone()),
    };
    let p: Vec<H> = (0..dim).map(|i| b.param(&format!("p{i}"))).collect();
    let periods: Option<Vec<H>> = (kind == NoiseKind::Pnoise)
        .then(|| (0..dim).map(|i| b.param(&format!("period{i}"))).collect());
    let value = if kind == NoiseKind::Cell || spec.gradient == Gradient::Cell {
        let c = b.cell(&p);
        if kind == NoiseKind::Snoise {
            let two = b.f(2.0);
            let one = b.f(1.0);
            let t = b.bin(BinaryOp::Mul, c, two);
            b.bin(BinaryOp::Sub, t, one)
        } else {
            c
        }
    } else {
        let raw = match spec.eval {
            Eval::Alu => b.raw(spec, &p, periods.as_deref()),
            Eval::TextureExact | Eval::TextureHardware if periods.is_none() => {
                let tex = kernel.noise_texture(NoiseTexture {
                    texels_per_unit: spec.texels,
                });
                b.olano_texture(
                    &p,
                    tex,
                    spec.texels as f64,
                    spec.eval == Eval::TextureHardware,
                )
            }
            // Periodic texture noise falls back to the exact ALU sum.
            _ => b.raw(
                &Spec {
                    eval: Eval::Alu,
                    ..*spec
                },
                &p,
                periods.as_deref(),
            ),
        };
        let scale = b.f(if scaled { spec.scale(dim) } else { 1.0 });
        let s = b.bin(BinaryOp::Mul, raw, scale);
        if kind == NoiseKind::Snoise {
            s
        } else {
            let half = b.f(0.5);
            let hs = b.bin(BinaryOp::Mul, s, half);
            b.bin(BinaryOp::Add, hs, half)
        }
    };
    kernel.add_function(b.b, value)
}

/// Whether `spec`'s gradients in `d` dimensions come from the edge
/// selectors ([`edge_selector`]): Perlin's edge gradients up to 3D (4D
/// picks among 32 edges from `h & 31`).
fn reads_edge_selectors(spec: &Spec, d: usize) -> bool {
    spec.gradient == Gradient::Edge && d <= 3
}

/// Perlin's 3D edge gradient of `h & 15` (`reference::grad3`) as a
/// byte that signed comparisons and shifts read: the gradient's two
/// non-zero axes `a < b` in bits 7..6 (`10`: x and y, `11`: x and z,
/// `00`: y and z), the sign of `a`'s term in bit 5 and of `b`'s in bit 4.
/// The permutation tables carry it in their entries' spare bits, so a
/// corner's gradient costs two comparisons, two selects, two shifts, two
/// sign flips and an add ([`Expander::selected_edge`]) instead of a mask
/// and four tests of `h`.
fn edge_selector(perm: u8) -> u8 {
    let h = perm & 15;
    // grad3: u = h < 8 ? x : y; v = h < 4 ? y : h in {12, 14} ? x : z;
    // u negated by bit 0 and v by bit 1.
    let u = if h < 8 { 0 } else { 1 };
    let v = if h < 4 {
        1
    } else if h == 12 || h == 14 {
        0
    } else {
        2
    };
    let (su, sv) = (h & 1, (h >> 1) & 1);
    let ((a, sa), (b, sb)) = if u < v {
        ((u, su), (v, sv))
    } else {
        ((v, sv), (u, su))
    };
    let axes = match (a, b) {
        (0, 1) => 0b10,
        (0, 2) => 0b11,
        (1, 2) => 0b00,
        other => unreachable!("grad3 takes two different axes, not {other:?}"),
    };
    axes << 6 | sa << 5 | sb << 4
}

/// A lattice point's hash as the chain left it, read by the corner's
/// gradient in the form it needs.
#[derive(Clone, Copy)]
enum CornerHash {
    /// A computed hash or a `salt_perm` entry.
    Plain(H),
    /// A `salt_perm_edge` entry: the permutation value in bits 0..7, its
    /// edge selector in bits 24..31.
    Selected(H),
    /// The low half of a `salt_perm_pairs` entry (the value in bits 0..7,
    /// its selector in 8..15).
    PairLow(H),
    /// The high half of a `salt_perm_pairs` entry (bits 16..23, its
    /// selector in 24..31).
    PairHigh(H),
}

impl CornerHash {
    /// The hash value (its low bits are the permutation value).
    fn hash(self, e: &mut Expander) -> H {
        match self {
            CornerHash::Plain(h) | CornerHash::Selected(h) | CornerHash::PairLow(h) => h,
            CornerHash::PairHigh(pair) => e.ibin(BinaryOp::Shr, pair, 16),
        }
    }

    /// A word with the edge selector in bits 24..31, where the hash has one.
    fn edge_word(self, e: &mut Expander) -> Option<H> {
        match self {
            CornerHash::Plain(_) => None,
            CornerHash::Selected(h) | CornerHash::PairHigh(h) => Some(h),
            CornerHash::PairLow(pair) => Some(e.ibin(BinaryOp::Shl, pair, 16)),
        }
    }
}

/// Appends the expressions of one noise function's body (value numbered
/// by [`ir::Builder`], so corners share their hash-chain prefixes as
/// Perlin's reference code shares `A`, `AA`, `AB`...).
struct Expander {
    b: IrBuilder,
}

impl Expander {
    fn push(&mut self, expr: Expr) -> H {
        self.b.push(expr, Span::default())
    }
    fn param(&mut self, name: &str) -> H {
        let i = self.b.param(name, Ty::Float);
        self.push(Expr::Input(i))
    }
    fn f(&mut self, v: f64) -> H {
        self.push(Expr::Float(v))
    }
    fn i(&mut self, v: i32) -> H {
        self.push(Expr::Int(v))
    }
    fn bin(&mut self, op: BinaryOp, a: H, b: H) -> H {
        self.push(Expr::Binary(op, a, b))
    }
    fn ibin(&mut self, op: BinaryOp, a: H, c: i32) -> H {
        let c = self.i(c);
        self.bin(op, a, c)
    }
    fn sel(&mut self, cond: H, accept: H, reject: H) -> H {
        self.push(Expr::Select {
            cond,
            accept,
            reject,
        })
    }
    fn floor(&mut self, a: H) -> H {
        self.push(Expr::Math(MathFn::Floor, vec![a]))
    }
    fn int_of(&mut self, a: H) -> H {
        self.push(Expr::Convert(a, Ty::Int))
    }
    fn float_of(&mut self, a: H) -> H {
        self.push(Expr::Convert(a, Ty::Float))
    }
    /// `x * y + z`, rounded once.
    fn fma(&mut self, x: H, y: H, z: H) -> H {
        self.push(Expr::Math(MathFn::Fma, vec![x, y, z]))
    }
    /// `a + t (b - a)`, the product and sum one fused operation.
    fn lerp(&mut self, t: H, a: H, b: H) -> H {
        let d = self.bin(BinaryOp::Sub, b, a);
        self.fma(t, d, a)
    }
    fn table(&mut self, name: &str, ty: Ty, data: impl FnOnce() -> Vec<f64>) -> u32 {
        self.b.table(name, ty, data)
    }
    fn perm(&mut self, x: H) -> H {
        self.perm_of(false, x)
    }

    /// `perm[x & 255]`, with `selected` from the table whose entries
    /// carry their edge selector in bits 24..31 (for edge gradients
    /// only: `cellnoise` multiplies its permutation values).
    fn perm_of(&mut self, selected: bool, x: H) -> H {
        let t = if selected {
            self.table("salt_perm_edge", Ty::Int, || {
                reference::PERM
                    .iter()
                    .map(|v| (*v as u32 | (edge_selector(*v) as u32) << 24) as i32 as f64)
                    .collect()
            })
        } else {
            self.table("salt_perm", Ty::Int, || {
                reference::PERM.iter().map(|v| *v as f64).collect()
            })
        };
        self.read256(t, x)
    }

    /// Entry `x & 255` of the 256-entry table `t`.
    fn read256(&mut self, t: u32, x: H) -> H {
        let m = self.ibin(BinaryOp::BitAnd, x, 255);
        self.push(Expr::Table(t, m))
    }

    /// The hash (`reference::chain`) of every lattice point `floor(p) + o`
    /// around the cell with floored coordinates `cells`, `o` taken from
    /// `offsets` on each axis: indexed by `sum(k_i * n^i)` for offset
    /// `offsets[k_i]` on axis i, `n = offsets.len()`; `hd - cells.len()`
    /// zero coordinates appended to each point. With `edge`, a perm256
    /// chain reads the permutation table whose entries carry their edge
    /// selectors ([`edge_selector`]).
    fn corner_hashes(
        &mut self,
        hash: Hash,
        cells: &[H],
        offsets: &[i64],
        periods: Option<&[H]>,
        hd: usize,
        edge: bool,
    ) -> Vec<CornerHash> {
        if hash == Hash::Perm256 && periods.is_none() {
            let cells: Vec<H> = cells.iter().map(|c| self.lattice(*c, 0, None)).collect();
            return self.perm_pair_chains(&cells, offsets, hd);
        }
        let n = offsets.len();
        let lattice: Vec<Vec<H>> = cells
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let period = periods.map(|ps| ps[i]);
                offsets
                    .iter()
                    .map(|o| self.lattice(*c, *o, period))
                    .collect()
            })
            .collect();
        let zero = self.i(0);
        let selected = edge && hash == Hash::Perm256;
        (0..n.pow(cells.len() as u32))
            .map(|corner| {
                let mut point = vec![zero; hd];
                let mut k = corner;
                for (axis, l) in lattice.iter().enumerate() {
                    point[axis] = l[k % n];
                    k /= n;
                }
                let h = self.chain(hash, &point, selected);
                if selected {
                    CornerHash::Selected(h)
                } else {
                    CornerHash::Plain(h)
                }
            })
            .collect()
    }

    /// [`Self::corner_hashes`] for perm256 without periods. Offsets come in
    /// pairs `o, o + 1`, and the two points hash the sums `h + c + o` and
    /// `h + c + o + 1`, so one read of the pair table (`perm[i] |
    /// perm[i + 1] << 16`, with each half's edge selector in its spare
    /// bits 8..15) gives both: half the table reads of the chain on every
    /// axis (7 instead of 14 for the 8 corners in 3D). The low half is
    /// used unmasked: every consumer (the next axis's index, a gradient's
    /// `h & 15`, a value's `h & 255`) reads only its low bits, which the
    /// selectors and the high half do not reach.
    fn perm_pair_chains(&mut self, cells: &[H], offsets: &[i64], hd: usize) -> Vec<CornerHash> {
        let pairs = self.table("salt_perm_pairs", Ty::Int, || {
            (0..256)
                .map(|i| {
                    let half = |v: u8| v as u32 | (edge_selector(v) as u32) << 8;
                    (half(reference::PERM[i]) | half(reference::PERM[(i + 1) % 256]) << 16) as i32
                        as f64
                })
                .collect()
        });
        let mut hashes: Vec<CornerHash> = Vec::new();
        let mut stride = 1;
        for (axis, c) in cells.iter().enumerate() {
            let prefixes: Vec<Option<H>> = if axis == 0 {
                vec![None]
            } else {
                hashes.iter().map(|h| Some(h.hash(self))).collect()
            };
            let mut next = vec![CornerHash::Plain(*c); prefixes.len() * offsets.len()];
            for (j, prefix) in prefixes.into_iter().enumerate() {
                for (k, o) in offsets.iter().enumerate().step_by(2) {
                    debug_assert_eq!(offsets[k + 1], o + 1, "offsets come in pairs");
                    let point = if *o == 0 {
                        *c
                    } else {
                        self.ibin(BinaryOp::Add, *c, *o as i32)
                    };
                    let sum = match prefix {
                        Some(h) => self.bin(BinaryOp::Add, h, point),
                        None => point,
                    };
                    let pair = self.read256(pairs, sum);
                    next[j + k * stride] = CornerHash::PairLow(pair);
                    next[j + (k + 1) * stride] = CornerHash::PairHigh(pair);
                }
            }
            hashes = next;
            stride *= offsets.len();
        }
        // Below 3D the edge gradient hashes zero coordinates up to 3D.
        let zero = self.i(0);
        for _ in cells.len()..hd {
            hashes = hashes
                .into_iter()
                .map(|h| {
                    let h = h.hash(self);
                    let s = self.bin(BinaryOp::Add, h, zero);
                    CornerHash::Selected(self.perm_of(true, s))
                })
                .collect();
        }
        hashes
    }

    /// One application of the hash (see `reference::hash1`).
    fn hash1(&mut self, hash: Hash, n: H) -> H {
        self.hash1_of(hash, n, false)
    }

    /// [`Self::hash1`], perm256 reading the selector-carrying table with `selected`.
    fn hash1_of(&mut self, hash: Hash, n: H, selected: bool) -> H {
        match hash {
            Hash::Perm256 => self.perm_of(selected, n),
            Hash::Mod61 => {
                let r = self.ibin(BinaryOp::Mod, n, 61);
                let sq = self.bin(BinaryOp::Mul, r, r);
                self.ibin(BinaryOp::Mod, sq, 61)
            }
            Hash::Mod289 => {
                let x = self.ibin(BinaryOp::Mod, n, 289);
                let a = self.ibin(BinaryOp::Mul, x, 34);
                let a = self.ibin(BinaryOp::Add, a, 10);
                let a = self.bin(BinaryOp::Mul, a, x);
                self.ibin(BinaryOp::Mod, a, 289)
            }
            Hash::Pcg => {
                let s = self.ibin(BinaryOp::Mul, n, 747796405);
                let s = self.ibin(BinaryOp::Add, s, 2891336453u32 as i32);
                let sh = self.ibin(BinaryOp::Shr, s, 28);
                let sh = self.ibin(BinaryOp::Add, sh, 4);
                let w = self.bin(BinaryOp::Shr, s, sh);
                let w = self.bin(BinaryOp::BitXor, w, s);
                let w = self.ibin(BinaryOp::Mul, w, 277803737);
                let hi = self.ibin(BinaryOp::Shr, w, 22);
                self.bin(BinaryOp::BitXor, hi, w)
            }
        }
    }

    /// The hash of a lattice point (see `reference::chain`); perm256 reads
    /// the selector-carrying table with `selected`.
    fn chain(&mut self, hash: Hash, lattice: &[H], selected: bool) -> H {
        if hash == Hash::Perm256 {
            let mut h = self.hash1_of(hash, lattice[0], selected);
            for l in &lattice[1..] {
                let s = self.bin(BinaryOp::Add, h, *l);
                h = self.hash1_of(hash, s, selected);
            }
            return h;
        }
        let mut h = self.hash1(hash, lattice[lattice.len() - 1]);
        for l in lattice[..lattice.len() - 1].iter().rev() {
            let s = self.bin(BinaryOp::Add, *l, h);
            h = self.hash1(hash, s);
        }
        h
    }

    fn fade(&mut self, fade: Fade, t: H) -> H {
        match fade {
            Fade::Linear => t,
            Fade::Cubic => {
                // t * t * (3 - 2t), the inner polynomial fused
                let tt = self.bin(BinaryOp::Mul, t, t);
                let minus_two = self.f(-2.0);
                let three = self.f(3.0);
                let d = self.fma(t, minus_two, three);
                self.bin(BinaryOp::Mul, tt, d)
            }
            Fade::Quintic | Fade::CatmullRom => {
                // t^3 * (t * (6t - 15) + 10), Horner's steps fused
                let six = self.f(6.0);
                let minus_fifteen = self.f(-15.0);
                let ten = self.f(10.0);
                let a = self.fma(t, six, minus_fifteen);
                let a = self.fma(t, a, ten);
                let t2 = self.bin(BinaryOp::Mul, t, t);
                let t3 = self.bin(BinaryOp::Mul, t2, t);
                self.bin(BinaryOp::Mul, t3, a)
            }
        }
    }

    /// The corner's gradient function (see `reference::gradient`).
    fn gradient(&mut self, spec: &Spec, corner: CornerHash, off: &[H]) -> H {
        if reads_edge_selectors(spec, off.len()) {
            if let Some(word) = corner.edge_word(self) {
                return self.selected_edge(word, off);
            }
        }
        let h = corner.hash(self);
        match spec.gradient {
            Gradient::Value | Gradient::Cell => {
                let m = reference::hash_modulus(spec.hash);
                let r = if m == 256 {
                    self.ibin(BinaryOp::BitAnd, h, 255)
                } else {
                    self.ibin(BinaryOp::Mod, h, m as i32)
                };
                let x = self.float_of(r);
                let den = self.f((m - 1) as f64);
                let x = self.bin(BinaryOp::Div, x, den);
                let two = self.f(2.0);
                let x = self.bin(BinaryOp::Mul, x, two);
                let one = self.f(1.0);
                self.bin(BinaryOp::Sub, x, one)
            }
            Gradient::Sphere => {
                let d = off.len();
                let t = self.table(&format!("salt_sphere{d}"), Ty::Float, || {
                    reference::sphere_table(d)
                        .iter()
                        .flat_map(|v| v[..d].to_vec())
                        .collect()
                });
                let m = reference::hash_modulus(spec.hash);
                let r = if m == 256 {
                    h
                } else {
                    self.ibin(BinaryOp::Mod, h, m as i32)
                };
                let r = self.ibin(BinaryOp::BitAnd, r, 255);
                let base = self.ibin(BinaryOp::Mul, r, d as i32);
                let mut sum: Option<H> = None;
                for (i, o) in off.iter().enumerate() {
                    let idx = self.ibin(BinaryOp::Add, base, i as i32);
                    let g = self.push(Expr::Table(t, idx));
                    let term = self.bin(BinaryOp::Mul, *o, g);
                    sum = Some(match sum {
                        Some(s) => self.bin(BinaryOp::Add, s, term),
                        None => term,
                    });
                }
                sum.expect("dimension >= 1")
            }
            Gradient::Edge if off.len() <= 3 => {
                let zero = self.f(0.0);
                let c = |i: usize| off.get(i).copied().unwrap_or(zero);
                let (x, y, z) = (c(0), c(1), c(2));
                let h = self.ibin(BinaryOp::BitAnd, h, 15);
                let eight = self.i(8);
                let lt8 = self.bin(BinaryOp::Lt, h, eight);
                let u = self.sel(lt8, x, y);
                let four = self.i(4);
                let lt4 = self.bin(BinaryOp::Lt, h, four);
                // h == 12 || h == 14, for h in 0..16.
                let h13 = self.ibin(BinaryOp::BitAnd, h, 13);
                let twelve = self.i(12);
                let x_or = self.bin(BinaryOp::Eq, h13, twelve);
                let vz = self.sel(x_or, x, z);
                let v = self.sel(lt4, y, vz);
                self.signed_sum(h, u, v)
            }
            Gradient::Edge => {
                // 4D: the pair of non-zero axes by (h >> 2) % 6, signs by bits 0 and 1.
                const PAIRS: [(usize, usize); 6] = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];
                let h = self.ibin(BinaryOp::BitAnd, h, 31);
                let k = self.ibin(BinaryOp::Shr, h, 2);
                let k = self.ibin(BinaryOp::Mod, k, 6);
                let mut a = off[PAIRS[5].0];
                let mut b = off[PAIRS[5].1];
                for (j, (pa, pb)) in PAIRS.iter().enumerate().take(5).rev() {
                    let kj = self.i(j as i32);
                    let is = self.bin(BinaryOp::Eq, k, kj);
                    a = self.sel(is, off[*pa], a);
                    b = self.sel(is, off[*pb], b);
                }
                self.signed_sum(h, a, b)
            }
            Gradient::Corner => {
                let mut sum: Option<H> = None;
                for (i, o) in off.iter().enumerate() {
                    let term = self.negated_by_bit(*o, h, i as u32);
                    sum = Some(match sum {
                        Some(s) => self.bin(BinaryOp::Add, s, term),
                        None => term,
                    });
                }
                sum.expect("dimension >= 1")
            }
        }
    }

    /// Perlin's 3D edge gradient from a word with the corner's
    /// [`edge_selector`] in bits 24..31: the gradient's two axes `a < b`
    /// by two signed comparisons (`w < 0`: `a` is x; `w < -2^30`: `b` is
    /// y), their signs by bits 29 and 28. The same sum as the
    /// `h & 15` tests give, its terms in axis order (`u + v` commutes).
    fn selected_edge(&mut self, word: H, off: &[H]) -> H {
        let zero = self.f(0.0);
        let c = |i: usize| off.get(i).copied().unwrap_or(zero);
        let (x, y, z) = (c(0), c(1), c(2));
        let izero = self.i(0);
        let a_is_x = self.bin(BinaryOp::Lt, word, izero);
        let a = self.sel(a_is_x, x, y);
        let b_is_y = self.ibin(BinaryOp::Lt, word, -(1 << 30));
        let b = self.sel(b_is_y, y, z);
        let sa = self.ibin(BinaryOp::Shl, word, 2);
        let a = self.bin(BinaryOp::FlipSign, a, sa);
        let sb = self.ibin(BinaryOp::Shl, word, 3);
        let b = self.bin(BinaryOp::FlipSign, b, sb);
        self.bin(BinaryOp::Add, a, b)
    }

    /// `(bit 0 ? -u : u) + (bit 1 ? -v : v)`.
    fn signed_sum(&mut self, h: H, u: H, v: H) -> H {
        let su = self.negated_by_bit(u, h, 0);
        let sv = self.negated_by_bit(v, h, 1);
        self.bin(BinaryOp::Add, su, sv)
    }

    /// `bit i of h ? -x : x`, as `FlipSign(x, h << (31 - i))`.
    fn negated_by_bit(&mut self, x: H, h: H, i: u32) -> H {
        let signs = self.ibin(BinaryOp::Shl, h, 31 - i as i32);
        self.bin(BinaryOp::FlipSign, x, signs)
    }

    /// Integer lattice coordinate `int(cell) + o` (a wrapping integer
    /// add: the neighbours of a cell are integer neighbours), wrapped by
    /// the period.
    fn lattice(&mut self, cell: H, o: i64, period: Option<H>) -> H {
        let c = self.int_of(cell);
        let l = if o == 0 {
            c
        } else {
            self.ibin(BinaryOp::Add, c, o as i32)
        };
        match period {
            Some(p) => {
                let r = self.b.round(p, Span::default());
                let pi = self.int_of(r);
                let one = self.i(1);
                let small = self.bin(BinaryOp::Lt, pi, one);
                let pi = self.sel(small, one, pi);
                self.bin(BinaryOp::Mod, l, pi)
            }
            None => l,
        }
    }

    /// The unscaled lattice sum (see `reference::raw`).
    fn raw(&mut self, spec: &Spec, p: &[H], periods: Option<&[H]>) -> H {
        let d = p.len();
        let cells: Vec<H> = p.iter().map(|x| self.floor(*x)).collect();
        let f: Vec<H> = (0..d)
            .map(|i| self.bin(BinaryOp::Sub, p[i], cells[i]))
            .collect();
        let hd = if spec.gradient == Gradient::Edge && d < 3 {
            3
        } else {
            d
        };
        if spec.fade == Fade::CatmullRom {
            let weights: Vec<[H; 4]> = f.iter().map(|t| self.catmull_rom(*t)).collect();
            let mut sum: Option<H> = None;
            let edge = reads_edge_selectors(spec, d);
            let hashes = self.corner_hashes(spec.hash, &cells, &[-1, 0, 1, 2], periods, hd, edge);
            for (corner, h) in hashes.into_iter().enumerate() {
                let mut w: Option<H> = None;
                for (i, weights) in weights.iter().enumerate() {
                    let k = (corner >> (2 * i)) & 3;
                    w = Some(match w {
                        Some(x) => self.bin(BinaryOp::Mul, x, weights[k]),
                        None => weights[k],
                    });
                }
                let v = self.gradient(spec, h, &[]);
                let term = self.bin(BinaryOp::Mul, w.expect("d >= 1"), v);
                sum = Some(match sum {
                    Some(s) => self.bin(BinaryOp::Add, s, term),
                    None => term,
                });
            }
            return sum.expect("corners");
        }
        let mut offs = Vec::new();
        for fi in &f {
            let one = self.f(1.0);
            offs.push([*fi, self.bin(BinaryOp::Sub, *fi, one)]);
        }
        let edge = reads_edge_selectors(spec, d);
        let hashes = self.corner_hashes(spec.hash, &cells, &[0, 1], periods, hd, edge);
        let mut vals = Vec::with_capacity(1 << d);
        for (corner, h) in hashes.into_iter().enumerate() {
            let off: Vec<H> = (0..d).map(|i| offs[i][(corner >> i) & 1]).collect();
            vals.push(self.gradient(spec, h, &off));
        }
        for fi in f.iter().take(d) {
            let t = self.fade(spec.fade, *fi);
            vals = vals
                .chunks(2)
                .map(|pair| self.lerp(t, pair[0], pair[1]))
                .collect();
        }
        vals[0]
    }

    fn catmull_rom(&mut self, t: H) -> [H; 4] {
        let t2 = self.bin(BinaryOp::Mul, t, t);
        let t3 = self.bin(BinaryOp::Mul, t2, t);
        let half = self.f(0.5);
        let mut poly = |c3: f64, c2: f64, c1: f64, c0: f64| {
            let a = self.f(c3);
            let b = self.f(c2);
            let c = self.f(c1);
            let d = self.f(c0);
            let x = self.bin(BinaryOp::Mul, t3, a);
            let y = self.bin(BinaryOp::Mul, t2, b);
            let z = self.bin(BinaryOp::Mul, t, c);
            let s = self.bin(BinaryOp::Add, x, y);
            let s = self.bin(BinaryOp::Add, s, z);
            let s = self.bin(BinaryOp::Add, s, d);
            self.bin(BinaryOp::Mul, s, half)
        };
        [
            poly(-1.0, 2.0, -1.0, 0.0),
            poly(3.0, -5.0, 0.0, 2.0),
            poly(-3.0, 4.0, 1.0, 0.0),
            poly(1.0, -1.0, 0.0, 0.0),
        ]
    }

    /// `cellnoise` (see `reference::cell`).
    fn cell(&mut self, p: &[H]) -> H {
        let mut h = self.i(0);
        for x in p {
            let c = self.floor(*x);
            let ci = self.int_of(c);
            let ci = self.ibin(BinaryOp::BitAnd, ci, 255);
            let s = self.bin(BinaryOp::Add, h, ci);
            h = self.perm(s);
        }
        // `h * 256 + perm[h + 101]` in one read: `h` is a permutation
        // value, so a 256-entry table holds every outcome.
        let t = self.table("salt_cell_value", Ty::Int, || {
            (0..256)
                .map(|h| (h * 256 + i32::from(reference::PERM[(h as usize + 101) % 256])) as f64)
                .collect()
        });
        let v = self.read256(t, h);
        let v = self.float_of(v);
        let den = self.f(65536.0);
        self.bin(BinaryOp::Div, v, den)
    }

    /// One filtered lookup of the factored texture at (x, y) lattice units.
    fn lookup(&mut self, tex: u32, texels: f64, x: H, y: H, hardware: bool) -> H {
        let n = self.f(texels);
        let u = self.bin(BinaryOp::Mul, x, n);
        let v = self.bin(BinaryOp::Mul, y, n);
        if hardware {
            return self.push(Expr::NoiseSample {
                texture: tex,
                x: u,
                y: v,
            });
        }
        let (i0, j0) = (self.floor(u), self.floor(v));
        let fu = self.bin(BinaryOp::Sub, u, i0);
        let fv = self.bin(BinaryOp::Sub, v, j0);
        let (ii, jj) = (self.int_of(i0), self.int_of(j0));
        let ii1 = self.ibin(BinaryOp::Add, ii, 1);
        let jj1 = self.ibin(BinaryOp::Add, jj, 1);
        let a = self.push(Expr::NoiseTexel {
            texture: tex,
            x: ii,
            y: jj,
        });
        let b = self.push(Expr::NoiseTexel {
            texture: tex,
            x: ii1,
            y: jj,
        });
        let c = self.push(Expr::NoiseTexel {
            texture: tex,
            x: ii,
            y: jj1,
        });
        let d = self.push(Expr::NoiseTexel {
            texture: tex,
            x: ii1,
            y: jj1,
        });
        let vlerp = |s: &mut Self, t: H, p: H, q: H| {
            let dd = s.bin(BinaryOp::Sub, q, p);
            let td = s.bin(BinaryOp::Mul, dd, t);
            s.bin(BinaryOp::Add, p, td)
        };
        let top = vlerp(self, fu, a, b);
        let bot = vlerp(self, fu, c, d);
        vlerp(self, fv, top, bot)
    }

    /// Olano's noise from the factored texture (see `reference::olano_factored`).
    fn olano_texture(&mut self, p: &[H], tex: u32, density: f64, hardware: bool) -> H {
        let zero = self.f(0.0);
        let comp = |s: &mut Self, v: H, c: u8| s.push(Expr::Extract(v, c));
        match p.len() {
            1 | 2 => {
                let y = if p.len() == 2 { p[1] } else { zero };
                let t = self.lookup(tex, density, p[0], y, hardware);
                comp(self, t, 0)
            }
            3 => {
                let z0 = self.floor(p[2]);
                let fz = self.bin(BinaryOp::Sub, p[2], z0);
                let mut layers = Vec::new();
                for k in 0..2 {
                    let zk = self.lattice(z0, k, None);
                    let h = self.hash1(Hash::Mod61, zk);
                    let hf = self.float_of(h);
                    let y = self.bin(BinaryOp::Add, p[1], hf);
                    let t = self.lookup(tex, density, p[0], y, hardware);
                    let zc = comp(self, t, 0);
                    let zg = comp(self, t, 1);
                    let kk = self.f(k as f64);
                    let dz = self.bin(BinaryOp::Sub, fz, kk);
                    let g = self.bin(BinaryOp::Mul, zg, dz);
                    layers.push(self.bin(BinaryOp::Add, zc, g));
                }
                let w = self.fade(Fade::Quintic, fz);
                self.lerp(w, layers[0], layers[1])
            }
            _ => {
                let z0 = self.floor(p[2]);
                let w0 = self.floor(p[3]);
                let fz = self.bin(BinaryOp::Sub, p[2], z0);
                let fw = self.bin(BinaryOp::Sub, p[3], w0);
                let wz = self.fade(Fade::Quintic, fz);
                let ww = self.fade(Fade::Quintic, fw);
                let mut lw = Vec::new();
                for l in 0..2 {
                    let wl = self.lattice(w0, l, None);
                    let hw = self.hash1(Hash::Mod61, wl);
                    let mut lz = Vec::new();
                    for k in 0..2 {
                        let zk = self.lattice(z0, k, None);
                        let s = self.bin(BinaryOp::Add, zk, hw);
                        let h = self.hash1(Hash::Mod61, s);
                        let hf = self.float_of(h);
                        let y = self.bin(BinaryOp::Add, p[1], hf);
                        let t = self.lookup(tex, density, p[0], y, hardware);
                        let zc = comp(self, t, 0);
                        let zg = comp(self, t, 1);
                        let wg = comp(self, t, 2);
                        let kk = self.f(k as f64);
                        let ll = self.f(l as f64);
                        let dz = self.bin(BinaryOp::Sub, fz, kk);
                        let dw = self.bin(BinaryOp::Sub, fw, ll);
                        let a = self.bin(BinaryOp::Mul, zg, dz);
                        let b = self.bin(BinaryOp::Mul, wg, dw);
                        let s = self.bin(BinaryOp::Add, zc, a);
                        lz.push(self.bin(BinaryOp::Add, s, b));
                    }
                    lw.push(self.lerp(wz, lz[0], lz[1]));
                }
                self.lerp(ww, lw[0], lw[1])
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::edge_selector;

    /// Perlin's `grad3` on f32: the reference's f64 sum of two f32 values
    /// is exact, so rounding it gives the f32 sum (zeros' signs included).
    fn grad3(h: u8, x: f32, y: f32, z: f32) -> f32 {
        crate::noise::reference::grad3(i64::from(h), f64::from(x), f64::from(y), f64::from(z))
            as f32
    }

    /// What `Expander::selected_edge` computes from a word whose bits
    /// 24..31 are `selector`.
    fn selected(selector: u8, x: f32, y: f32, z: f32) -> f32 {
        let word = ((selector as u32) << 24 | 0x00ab_cdef) as i32;
        let a = if word < 0 { x } else { y };
        let b = if word < -(1 << 30) { y } else { z };
        let flip = |v: f32, s: i32| f32::from_bits(v.to_bits() ^ (s as u32 & 0x8000_0000));
        flip(a, word << 2) + flip(b, word << 3)
    }

    #[test]
    fn selectors_give_perlins_gradients_bit_for_bit() {
        let values = [
            0.0f32,
            -0.0,
            0.25,
            -0.75,
            1.0,
            0.999_999_9,
            -1.0,
            0.3,
            1e-30,
        ];
        for perm in 0..=255u8 {
            for &x in &values {
                for &y in &values {
                    for &z in &values {
                        let (want, got) =
                            (grad3(perm, x, y, z), selected(edge_selector(perm), x, y, z));
                        assert_eq!(
                            want.to_bits(),
                            got.to_bits(),
                            "perm {perm}: grad3({x}, {y}, {z}) = {want}, selected {got}"
                        );
                    }
                }
            }
        }
    }
}
