//! Direct f64 implementations written from the formulas (not generated
//! from the IR), used to check every other evaluation of noise.
//!
//! `perlin02` is Ken Perlin's 2002 improved noise: his permutation table,
//! gradients at the 12 cube-edge centres chosen by the low 4 hash bits, and
//! the quintic fade. 1D and 2D are its slices at z = 0 (and y = 0); 4D uses
//! the 32 edge centres of the 4-cube selected by the low 5 hash bits.

/// Perlin's permutation of 0..255 (from his reference implementation).
pub const PERM: [u8; 256] = [
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69,
    142, 8, 99, 37, 240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219,
    203, 117, 35, 11, 32, 57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175,
    74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122, 60, 211, 133, 230,
    220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216, 80, 73, 209, 76,
    132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173,
    186, 3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206,
    59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163,
    70, 221, 153, 101, 155, 167, 43, 172, 9, 129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232,
    178, 185, 112, 104, 218, 246, 97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162,
    241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157, 184, 84, 204,
    176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141,
    128, 195, 78, 66, 215, 61, 156, 180,
];

fn p(i: i64) -> i64 {
    PERM[(i & 255) as usize] as i64
}

/// The quintic fade `6t^5 - 15t^4 + 10t^3`.
pub fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

fn lerp(t: f64, a: f64, b: f64) -> f64 {
    a + t * (b - a)
}

fn grad3(hash: i64, x: f64, y: f64, z: f64) -> f64 {
    let h = hash & 15;
    let u = if h < 8 { x } else { y };
    let v = if h < 4 {
        y
    } else if h == 12 || h == 14 {
        x
    } else {
        z
    };
    (if h & 1 == 0 { u } else { -u }) + (if h & 2 == 0 { v } else { -v })
}

/// Perlin's improved noise in 3D (signed; about [-1.04, 1.04]).
pub fn perlin02_3(x: f64, y: f64, z: f64) -> f64 {
    let (fx, fy, fz) = (x.floor(), y.floor(), z.floor());
    let (xi, yi, zi) = (fx as i64 & 255, fy as i64 & 255, fz as i64 & 255);
    let (x, y, z) = (x - fx, y - fy, z - fz);
    let (u, v, w) = (fade(x), fade(y), fade(z));
    let a = p(xi) + yi;
    let aa = p(a) + zi;
    let ab = p(a + 1) + zi;
    let b = p(xi + 1) + yi;
    let ba = p(b) + zi;
    let bb = p(b + 1) + zi;
    lerp(
        w,
        lerp(
            v,
            lerp(u, grad3(p(aa), x, y, z), grad3(p(ba), x - 1.0, y, z)),
            lerp(
                u,
                grad3(p(ab), x, y - 1.0, z),
                grad3(p(bb), x - 1.0, y - 1.0, z),
            ),
        ),
        lerp(
            v,
            lerp(
                u,
                grad3(p(aa + 1), x, y, z - 1.0),
                grad3(p(ba + 1), x - 1.0, y, z - 1.0),
            ),
            lerp(
                u,
                grad3(p(ab + 1), x, y - 1.0, z - 1.0),
                grad3(p(bb + 1), x - 1.0, y - 1.0, z - 1.0),
            ),
        ),
    )
}

/// The 32 edge centres of the 4-cube: two zero components, two +-1.
fn grad4(hash: i64, p: [f64; 4]) -> f64 {
    let h = (hash & 31) as usize;
    // Choose which pair of axes is zero (6 pairs), then signs; 32 of the
    // 6 * 4 = 24 distinct vectors plus 8 repeats of the first pairs.
    const PAIRS: [(usize, usize); 6] = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];
    let (a, b) = PAIRS[(h >> 2) % 6];
    let sa = if h & 1 == 0 { 1.0 } else { -1.0 };
    let sb = if h & 2 == 0 { 1.0 } else { -1.0 };
    sa * p[a] + sb * p[b]
}

/// 4D improved noise with the chained perm256 hash.
pub fn perlin02_4(x: f64, y: f64, z: f64, w: f64) -> f64 {
    let c = [x, y, z, w];
    let fl: Vec<f64> = c.iter().map(|v| v.floor()).collect();
    let i: Vec<i64> = fl.iter().map(|v| *v as i64 & 255).collect();
    let f: Vec<f64> = (0..4).map(|k| c[k] - fl[k]).collect();
    let fd: Vec<f64> = f.iter().map(|t| fade(*t)).collect();
    let mut sum = 0.0;
    for corner in 0..16 {
        let o: Vec<i64> = (0..4).map(|k| (corner >> k) & 1).collect();
        let h = p(p(p(p(i[0] + o[0]) + i[1] + o[1]) + i[2] + o[2]) + i[3] + o[3]);
        let d = [
            f[0] - o[0] as f64,
            f[1] - o[1] as f64,
            f[2] - o[2] as f64,
            f[3] - o[3] as f64,
        ];
        let mut wgt = 1.0;
        for k in 0..4 {
            wgt *= if o[k] == 1 { fd[k] } else { 1.0 - fd[k] };
        }
        sum += wgt * grad4(h, d);
    }
    sum
}

/// Signed `perlin02` of dimension 1..=4 (missing coordinates are 0).
pub fn perlin02(p: &[f64]) -> f64 {
    match p.len() {
        1 => perlin02_3(p[0], 0.0, 0.0),
        2 => perlin02_3(p[0], p[1], 0.0),
        3 => perlin02_3(p[0], p[1], p[2]),
        _ => perlin02_4(p[0], p[1], p[2], p[3]),
    }
}

/// `cellnoise`: a value in [0, 1) constant on each unit cell, from the
/// chained perm256 hash of the cell's integer coordinates (two rounds so
/// that 256 * 256 values are possible).
pub fn cell(p: &[f64]) -> f64 {
    let mut h: i64 = 0;
    for c in p {
        h = self::p(h + (c.floor() as i64 & 255));
    }
    let h2 = self::p(h + 101);
    (h as f64 * 256.0 + h2 as f64) / 65536.0
}

/// Periodic `perlin02`: the integer lattice wraps with the given periods
/// (rounded, at least 1) before hashing, so the result repeats exactly.
pub fn perlin02_periodic(p: &[f64], periods: &[f64]) -> f64 {
    let d = p.len().min(4);
    let mut cell = [0.0f64; 4];
    let mut f = [0.0f64; 4];
    for j in 0..d {
        cell[j] = p[j].floor();
        f[j] = p[j] - cell[j];
    }
    let mut sum = 0.0;
    for corner in 0..(1usize << d) {
        let mut lattice = [0i64; 4];
        let mut off = [0.0f64; 4];
        let mut weight = 1.0;
        for j in 0..d {
            let o = ((corner >> j) & 1) as f64;
            let per = periods.get(j).copied().unwrap_or(256.0).round().max(1.0);
            let c = (cell[j] + o).rem_euclid(per);
            lattice[j] = if c.is_finite() { c as i64 } else { 0 };
            off[j] = f[j] - o;
            let t = fade(f[j]);
            weight *= if o == 1.0 { t } else { 1.0 - t };
        }
        let g = if d <= 3 {
            grad3(
                self::p(self::p(self::p(lattice[0]) + lattice[1]) + lattice[2]),
                off[0],
                off[1],
                off[2],
            )
        } else {
            grad4(
                self::p(
                    self::p(self::p(self::p(lattice[0]) + lattice[1]) + lattice[2]) + lattice[3],
                ),
                off,
            )
        };
        sum += weight * g;
    }
    sum
}
