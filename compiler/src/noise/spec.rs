//! Noise methods as orthogonal parts (gradient set x fade x hash x
//! evaluation) and the names users give them: presets (`olano`) and
//! combinations (`olano:hash=perm256`, `gradient=corner,fade=quintic,hash=mod289`).

use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Gradient {
    /// A value per corner in [-1, 1] (value noise).
    Value,
    /// 256 unit vectors on the d-sphere, indexed by the hash (Perlin 1985).
    Sphere,
    /// Cube edge centres chosen by hash bits (Perlin 2002).
    Edge,
    /// Cube corners (+-1, ..., +-1), one hash bit per axis (Olano 2005).
    Corner,
    /// A constant per unit cell (`cellnoise`).
    Cell,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Fade {
    Linear,
    /// `3t^2 - 2t^3` (C1).
    Cubic,
    /// `6t^5 - 15t^4 + 10t^3` (C2).
    Quintic,
    /// Catmull-Rom through 4 lattice values per axis (value noise only).
    CatmullRom,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Hash {
    /// Perlin's permutation table, `perm[i & 255]`, chained x innermost.
    Perm256,
    /// `((n mod 61)^2) mod 61`, chained with the last coordinate innermost.
    Mod61,
    /// webgl-noise's `((34x + 10) x) mod 289`, last coordinate innermost.
    Mod289,
    /// PCG-RXS-M-XS 32-bit integer hash, last coordinate innermost.
    Pcg,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Eval {
    /// Arithmetic and table lookups only.
    Alu,
    /// Olano's factorization into 2D texture lookups, bilinear filtering
    /// computed exactly from 4 texel loads.
    TextureExact,
    /// The same, with the texture unit's bilinear filter.
    TextureHardware,
}

/// A complete noise method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Spec {
    pub gradient: Gradient,
    pub fade: Fade,
    pub hash: Hash,
    pub eval: Eval,
    /// Texels per lattice unit of the factored texture.
    pub texels: u32,
}

/// Preset names, in the order the docs list them.
pub const PRESETS: &[&str] = &[
    "value",
    "value-cubic",
    "perlin85",
    "perlin02",
    "olano",
    "olano-texture",
    "cell",
];

impl Spec {
    pub fn preset(name: &str) -> Option<Spec> {
        use Fade::*;
        use Gradient::*;
        use Hash::*;
        let s = |gradient, fade, hash| Spec {
            gradient,
            fade,
            hash,
            eval: Eval::Alu,
            texels: 4,
        };
        Some(match name {
            "value" => s(Value, Linear, Perm256),
            "value-cubic" => s(Value, CatmullRom, Perm256),
            "perlin85" => s(Sphere, Cubic, Perm256),
            "perlin02" => s(Edge, Quintic, Perm256),
            "olano" => s(Corner, Quintic, Mod61),
            "olano-texture" => Spec {
                eval: Eval::TextureExact,
                ..s(Corner, Quintic, Mod61)
            },
            "cell" => s(Cell, Linear, Perm256),
            _ => return None,
        })
    }

    /// Parses `preset`, `preset:key=value,...` or `key=value,...` (keys
    /// `gradient fade hash eval texels`; a bare key list starts from `perlin02`).
    pub fn parse(text: &str) -> Result<Spec, String> {
        let (base, rest) = match text.split_once(':') {
            Some((b, r)) => (b, Some(r)),
            None if text.contains('=') => ("perlin02", Some(text)),
            None => (text, None),
        };
        let mut spec = Spec::preset(base.trim()).ok_or_else(|| {
            format!(
                "unknown noise method \"{base}\"; valid methods are {}",
                PRESETS.join(", ")
            )
        })?;
        // Keys are separated by `,` (or `;`, as CSV files write them).
        for kv in rest
            .unwrap_or("")
            .split([',', ';'])
            .map(str::trim)
            .filter(|s| !s.is_empty())
        {
            let (k, v) = kv
                .split_once('=')
                .ok_or_else(|| format!("expected key=value in noise method, got \"{kv}\""))?;
            let bad = |valid: &str| format!("unknown {k} \"{v}\"; valid values are {valid}");
            match k.trim() {
                "gradient" => {
                    spec.gradient = match v {
                        "value" => Gradient::Value,
                        "sphere" => Gradient::Sphere,
                        "edge" => Gradient::Edge,
                        "corner" => Gradient::Corner,
                        _ => return Err(bad("value, sphere, edge, corner")),
                    }
                }
                "fade" => {
                    spec.fade = match v {
                        "linear" => Fade::Linear,
                        "cubic" => Fade::Cubic,
                        "quintic" => Fade::Quintic,
                        "catmull-rom" => Fade::CatmullRom,
                        _ => return Err(bad("linear, cubic, quintic, catmull-rom")),
                    }
                }
                "hash" => {
                    spec.hash = match v {
                        "perm256" => Hash::Perm256,
                        "mod61" => Hash::Mod61,
                        "mod289" => Hash::Mod289,
                        "pcg" => Hash::Pcg,
                        _ => return Err(bad("perm256, mod61, mod289, pcg")),
                    }
                }
                "eval" => {
                    spec.eval = match v {
                        "alu" => Eval::Alu,
                        "texture" | "texture-exact" => Eval::TextureExact,
                        "texture-hw" | "hardware" => Eval::TextureHardware,
                        _ => return Err(bad("alu, texture, texture-hw")),
                    }
                }
                "texels" => {
                    spec.texels = v.parse().ok().filter(|n| (1..=64).contains(n)).ok_or_else(|| bad("1 to 64"))?;
                }
                other => return Err(format!("unknown noise option \"{other}\"; valid options are gradient, fade, hash, eval, texels")),
            }
        }
        if spec.fade == Fade::CatmullRom && spec.gradient != Gradient::Value {
            return Err("the catmull-rom fade interpolates values: it needs gradient=value".into());
        }
        if spec.eval != Eval::Alu && (spec.gradient != Gradient::Corner || spec.hash != Hash::Mod61)
        {
            return Err(
                "texture evaluation factors Olano's noise: it needs gradient=corner and hash=mod61"
                    .into(),
            );
        }
        Ok(spec)
    }

    /// A short identifier for function names (`olano`, `perlin02_hmod61`).
    pub fn ident(&self) -> String {
        for p in PRESETS {
            if Spec::preset(p) == Some(*self) {
                return p.replace('-', "_");
            }
        }
        format!(
            "g{:?}_f{:?}_h{:?}_e{:?}_t{}",
            self.gradient, self.fade, self.hash, self.eval, self.texels
        )
        .to_lowercase()
    }

    /// The factor from the raw lattice sum to the documented signed range.
    pub fn scale(&self, dim: usize) -> f64 {
        match self.gradient {
            Gradient::Corner => 2.0 / dim as f64,
            Gradient::Sphere => 2.0 / (dim as f64).sqrt(),
            _ => 1.0,
        }
    }
}

impl fmt::Display for Spec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.ident())
    }
}
