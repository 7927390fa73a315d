//! Image textures for `texture()` and `environment()`: PNG files read with
//! the image crate, sampled bilinearly with wrap-around.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

pub struct Texture {
    width: usize,
    height: usize,
    /// RGBA in [0, 1], row-major, top row first.
    texels: Vec<[f64; 4]>,
}

impl Texture {
    /// (width, height) in texels.
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// The texels as f32 RGBA, row-major, top row first.
    pub fn rgba32f(&self) -> Vec<f32> {
        self.texels.iter().flatten().map(|v| *v as f32).collect()
    }

    /// Bilinear lookup at (s, t) in [0, 1) (repeating); t = 0 is the top row.
    pub fn sample(&self, s: f64, t: f64) -> [f64; 4] {
        if !s.is_finite() || !t.is_finite() || self.texels.is_empty() {
            return [0.0; 4];
        }
        let x = s.rem_euclid(1.0) * self.width as f64 - 0.5;
        let y = t.rem_euclid(1.0) * self.height as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let at = |xi: f64, yi: f64| {
            let xi = (xi as i64).rem_euclid(self.width as i64) as usize;
            let yi = (yi as i64).rem_euclid(self.height as i64) as usize;
            self.texels[yi * self.width + xi]
        };
        let (a, b, c, d) = (
            at(x0, y0),
            at(x0 + 1.0, y0),
            at(x0, y0 + 1.0),
            at(x0 + 1.0, y0 + 1.0),
        );
        std::array::from_fn(|i| {
            let top = a[i] + (b[i] - a[i]) * fx;
            let bot = c[i] + (d[i] - c[i]) * fx;
            top + (bot - top) * fy
        })
    }
}

/// Loaded textures, shared between threads; file names resolve against
/// the search directories.
#[derive(Clone, Default)]
pub struct TextureCache {
    pub dirs: Vec<PathBuf>,
    loaded: Arc<Mutex<HashMap<String, Arc<Texture>>>>,
}

impl TextureCache {
    pub fn new(dirs: Vec<PathBuf>) -> TextureCache {
        TextureCache {
            dirs,
            loaded: Arc::default(),
        }
    }

    pub fn get(&self, name: &str) -> Result<Arc<Texture>, String> {
        let mut map = self
            .loaded
            .lock()
            .map_err(|_| "texture cache poisoned".to_string())?;
        if let Some(t) = map.get(name) {
            return Ok(t.clone());
        }
        let mut candidates = vec![PathBuf::from(name)];
        candidates.extend(self.dirs.iter().map(|d| d.join(name)));
        let path = candidates
            .iter()
            .find(|p| p.is_file())
            .ok_or_else(|| format!("texture file `{name}` not found"))?;
        let img = image::open(path)
            .map_err(|e| format!("cannot read texture `{name}`: {e}"))?
            .to_rgba32f();
        let (w, h) = img.dimensions();
        let texels = img
            .pixels()
            .map(|p| [p[0] as f64, p[1] as f64, p[2] as f64, p[3] as f64])
            .collect();
        let t = Arc::new(Texture {
            width: w as usize,
            height: h as usize,
            texels,
        });
        map.insert(name.to_string(), t.clone());
        Ok(t)
    }
}
