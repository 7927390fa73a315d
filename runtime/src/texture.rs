//! Image textures for `texture()` and `environment()`: files read with
//! the image crate; the IR reads their texels (`ImageTexel`) and filters
//! them itself (`ir::library`).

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

    /// Texel (x, y), RGBA, coordinates clamped to the image (y = 0 is the
    /// top row): the IR's `ImageTexel`.
    pub fn texel(&self, x: i32, y: i32) -> [f64; 4] {
        if self.texels.is_empty() {
            return [0.0; 4];
        }
        let x = x.clamp(0, self.width as i32 - 1) as usize;
        let y = y.clamp(0, self.height as i32 - 1) as usize;
        self.texels[y * self.width + x]
    }

    /// The texels as f32 RGBA, row-major, top row first.
    pub fn rgba32f(&self) -> Vec<f32> {
        self.texels.iter().flatten().map(|v| *v as f32).collect()
    }
}

/// The largest texture side Salt reads.
pub const MAX_TEXTURE_SIDE: u32 = 16384;

/// The most memory one texture may take while decoded (its RGBA f32 texels
/// are held twice, as f64 for the interpreter and f32 for the GPU).
pub const MAX_TEXTURE_BYTES: u64 = 1 << 30;

/// Why a texture file cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub enum TextureError {
    NotFound(String),
    Unreadable { name: String, reason: String },
}

impl std::fmt::Display for TextureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TextureError::NotFound(n) => write!(f, "texture file `{n}` not found"),
            TextureError::Unreadable { name, reason } => {
                write!(f, "cannot read texture `{name}`: {reason}")
            }
        }
    }
}

impl std::error::Error for TextureError {}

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

    /// The texture file `name` (loaded on first use, searched in the
    /// current directory, then the search directories).
    pub fn get(&self, name: &str) -> Result<Arc<Texture>, TextureError> {
        let mut map = self.loaded.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(t) = map.get(name) {
            return Ok(t.clone());
        }
        let mut candidates = vec![PathBuf::from(name)];
        candidates.extend(self.dirs.iter().map(|d| d.join(name)));
        let path = candidates
            .iter()
            .find(|p| p.is_file())
            .ok_or_else(|| TextureError::NotFound(name.to_string()))?;
        let unreadable = |e: image::ImageError| TextureError::Unreadable {
            name: name.to_string(),
            reason: e.to_string(),
        };
        // The decoder's limits keep a small file that declares a huge
        // image from allocating it.
        let mut reader = image::ImageReader::open(path)
            .map_err(|e| unreadable(e.into()))?
            .with_guessed_format()
            .map_err(|e| unreadable(e.into()))?;
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(MAX_TEXTURE_SIDE);
        limits.max_image_height = Some(MAX_TEXTURE_SIDE);
        limits.max_alloc = Some(MAX_TEXTURE_BYTES);
        reader.limits(limits);
        let img = reader.decode().map_err(unreadable)?.to_rgba32f();
        if img.width() as u64 * img.height() as u64 * 32 > MAX_TEXTURE_BYTES {
            return Err(TextureError::Unreadable {
                name: name.to_string(),
                reason: format!(
                    "{}x{} texels are more than Salt holds ({MAX_TEXTURE_SIDE} a side, {} MiB)",
                    img.width(),
                    img.height(),
                    MAX_TEXTURE_BYTES >> 20
                ),
            });
        }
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
