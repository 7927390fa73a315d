//! 4x4 matrices in RenderMan's convention: row vectors, `p' = p * M`,
//! row-major storage (`m[4 * row + col]`), translation in the last row.

use crate::ir::MathFn;

pub type Mat = [f64; 16];

pub const IDENTITY: Mat = [
    1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.,
];

pub fn mul(a: &Mat, b: &Mat) -> Mat {
    std::array::from_fn(|i| {
        let (r, c) = (i / 4, i % 4);
        (0..4).map(|k| a[4 * r + k] * b[4 * k + c]).sum()
    })
}

pub fn transpose(m: &Mat) -> Mat {
    std::array::from_fn(|i| m[4 * (i % 4) + i / 4])
}

pub fn determinant(m: &Mat) -> f64 {
    let inv = cofactors(m);
    (0..4).map(|c| m[c] * inv[4 * c]).sum()
}

/// Adjugate (transposed cofactor matrix).
fn cofactors(m: &Mat) -> Mat {
    let minor = |r: usize, c: usize| {
        let mut s = [0.0; 9];
        let mut k = 0;
        for i in 0..4 {
            for j in 0..4 {
                if i != r && j != c {
                    s[k] = m[4 * i + j];
                    k += 1;
                }
            }
        }
        s[0] * (s[4] * s[8] - s[5] * s[7]) - s[1] * (s[3] * s[8] - s[5] * s[6])
            + s[2] * (s[3] * s[7] - s[4] * s[6])
    };
    std::array::from_fn(|i| {
        let (r, c) = (i / 4, i % 4);
        let sign = if (r + c) % 2 == 0 { 1.0 } else { -1.0 };
        sign * minor(c, r)
    })
}

/// The inverse; a singular matrix gives all zeros.
pub fn inverse(m: &Mat) -> Mat {
    let adj = cofactors(m);
    let det: f64 = (0..4).map(|c| m[c] * adj[4 * c]).sum();
    if det == 0.0 || !det.is_finite() {
        return [0.0; 16];
    }
    adj.map(|v| v / det)
}

/// Transforms a point (w = 1, with the perspective divide), a vector
/// (w = 0) or a normal (by the inverse transpose).
pub fn transform(f: MathFn, m: &Mat, p: [f64; 3]) -> [f64; 3] {
    match f {
        MathFn::TransformPoint => {
            let v: [f64; 4] = std::array::from_fn(|c| {
                p[0] * m[c] + p[1] * m[4 + c] + p[2] * m[8 + c] + m[12 + c]
            });
            let w = if v[3] != 0.0 { v[3] } else { 1.0 };
            [v[0] / w, v[1] / w, v[2] / w]
        }
        MathFn::TransformNormal => {
            let inv = inverse(m);
            // n' = n * (M^-1)^T
            std::array::from_fn(|c| {
                p[0] * inv[4 * c] + p[1] * inv[4 * c + 1] + p[2] * inv[4 * c + 2]
            })
        }
        _ => std::array::from_fn(|c| p[0] * m[c] + p[1] * m[4 + c] + p[2] * m[8 + c]),
    }
}

pub fn translate(t: [f64; 3]) -> Mat {
    let mut m = IDENTITY;
    m[12] = t[0];
    m[13] = t[1];
    m[14] = t[2];
    m
}
