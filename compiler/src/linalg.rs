//! 4x4 matrices in RenderMan's convention: row vectors, `p' = p * M`,
//! row-major storage (`m[4 * row + col]`), translation in the last row.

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

/// What [`transform`] transforms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transform {
    /// w = 1, with the perspective divide.
    Point,
    /// w = 0.
    Vector,
    /// By the inverse transpose.
    Normal,
}

/// Transforms a point, a vector or a normal (RenderMan's rules; the IR's
/// own transforms are in `ir::library`, this is for values the compiler
/// and the scenes know in advance).
pub fn transform(f: Transform, m: &Mat, p: [f64; 3]) -> [f64; 3] {
    match f {
        Transform::Point => {
            let v: [f64; 4] = std::array::from_fn(|c| {
                p[0] * m[c] + p[1] * m[4 + c] + p[2] * m[8 + c] + m[12 + c]
            });
            let w = if v[3] != 0.0 { v[3] } else { 1.0 };
            [v[0] / w, v[1] / w, v[2] / w]
        }
        Transform::Normal => {
            let inv = inverse(m);
            // n' = n * (M^-1)^T
            std::array::from_fn(|c| {
                p[0] * inv[4 * c] + p[1] * inv[4 * c + 1] + p[2] * inv[4 * c + 2]
            })
        }
        Transform::Vector => {
            std::array::from_fn(|c| p[0] * m[c] + p[1] * m[4 + c] + p[2] * m[8 + c])
        }
    }
}

pub fn translate(t: [f64; 3]) -> Mat {
    let mut m = IDENTITY;
    m[12] = t[0];
    m[13] = t[1];
    m[14] = t[2];
    m
}
