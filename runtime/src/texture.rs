//! Image textures for `texture()` and `environment()`: files read with
//! the image crate; the IR reads their texels (`ImageTexel`) and filters
//! them itself (`ir::library`).

use salt_compiler::diag::Code;
use salt_compiler::diag::Diagnostic;
use salt_compiler::ir::Kernel;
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
    /// A RIB scene's texture named by an absolute path or one with `..`.
    Outside(String),
    /// A cache that reads no files ([`TextureCache::no_files`]) was asked
    /// for one; the reason is the cache's.
    Refused {
        name: String,
        reason: &'static str,
    },
    Unreadable {
        name: String,
        reason: String,
    },
}

impl std::fmt::Display for TextureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TextureError::NotFound(n) => write!(f, "texture file `{n}` not found"),
            TextureError::Outside(n) => {
                write!(f, "texture file `{n}` is outside the scene's folder")
            }
            TextureError::Refused { name, reason } => {
                write!(f, "texture file `{name}` is not read: {reason}")
            }
            TextureError::Unreadable { name, reason } => {
                write!(f, "cannot read texture `{name}`: {reason}")
            }
        }
    }
}

impl std::error::Error for TextureError {}

/// A texture as the cache holds it: loaded, or the error and the 1x1
/// black texture that stands in for it.
struct Entry {
    texture: Arc<Texture>,
    error: Option<TextureError>,
    warned: bool,
}

/// Loaded textures, shared between threads; file names resolve against
/// the search directories.
///
/// As RenderMan renderers do, a texture that cannot be used (missing,
/// unreadable, too large, or outside a RIB scene's folder) is a warning,
/// not an error: [`TextureCache::warnings`] reports it once, at the
/// shader's first lookup of it, and every lookup of it reads 0 on every
/// backend.
#[derive(Clone, Default)]
pub struct TextureCache {
    dirs: Vec<PathBuf>,
    /// Only names that stay under the search directories are read.
    confined: bool,
    /// No name is read, for this reason (a service's cache).
    refused: Option<&'static str>,
    loaded: Arc<Mutex<HashMap<String, Entry>>>,
}

impl TextureCache {
    /// Textures found in the current directory, then in `dirs`.
    pub fn new(dirs: Vec<PathBuf>) -> TextureCache {
        TextureCache {
            dirs,
            confined: false,
            refused: None,
            loaded: Arc::default(),
        }
    }

    /// A cache that reads no file at all (every lookup reads 0, with the
    /// warning `reason`): a service's, which must not show the files of
    /// the machine it runs on.
    pub fn no_files(reason: &'static str) -> TextureCache {
        TextureCache {
            refused: Some(reason),
            ..TextureCache::new(Vec::new())
        }
    }

    /// Textures found only in `dirs`, under names that stay there (no
    /// absolute names, no `..`): a RIB scene's.
    pub fn confined(dirs: Vec<PathBuf>) -> TextureCache {
        TextureCache {
            confined: true,
            ..TextureCache::new(dirs)
        }
    }

    /// The texture file `name`, loaded on first use; a texture that
    /// cannot be used reads as one black texel.
    pub fn get(&self, name: &str) -> Arc<Texture> {
        let mut map = self.loaded.lock().unwrap_or_else(|e| e.into_inner());
        map.entry(name.to_string())
            .or_insert_with(|| match self.load(name) {
                Ok(t) => Entry {
                    texture: Arc::new(t),
                    error: None,
                    warned: false,
                },
                Err(e) => Entry {
                    texture: Arc::new(Texture {
                        width: 1,
                        height: 1,
                        texels: vec![[0.0; 4]],
                    }),
                    error: Some(e),
                    warned: false,
                },
            })
            .texture
            .clone()
    }

    /// Loads the image files `kernel` reads: a warning at the first
    /// lookup of each that cannot be used (once per cache, whichever
    /// kernel reads it).
    pub fn warnings(&self, kernel: &Kernel) -> Vec<Diagnostic> {
        let mut out = Vec::new();
        for (file, span) in kernel.image_files() {
            let name = &kernel.strings()[file as usize];
            self.get(name);
            let mut map = self.loaded.lock().unwrap_or_else(|e| e.into_inner());
            let Some(entry) = map.get_mut(name.as_str()) else {
                continue;
            };
            if let (Some(e), false) = (&entry.error, entry.warned) {
                entry.warned = true;
                let mut d = Diagnostic::warning(Code::TextureFile, span, e.to_string())
                    .with_label("its lookups read 0");
                if let TextureError::Outside(_) = e {
                    d = d.with_note(
                        "help: pass --allow-any-input to read where the shader says (as PRMan does)",
                    );
                }
                out.push(d);
            }
        }
        out
    }

    /// The file a texture name stands for: the name itself (unless
    /// confined), then under each search directory.
    fn locate(&self, name: &str) -> Result<PathBuf, TextureError> {
        if let Some(reason) = self.refused {
            return Err(TextureError::Refused {
                name: name.to_string(),
                reason,
            });
        }
        let mut candidates = Vec::new();
        if self.confined {
            if !crate::rib::stays_inside(name) {
                return Err(TextureError::Outside(name.to_string()));
            }
        } else {
            candidates.push(PathBuf::from(name));
        }
        candidates.extend(self.dirs.iter().map(|d| d.join(name)));
        candidates
            .into_iter()
            .find(|p| p.is_file())
            .ok_or_else(|| TextureError::NotFound(name.to_string()))
    }

    fn load(&self, name: &str) -> Result<Texture, TextureError> {
        let path = self.locate(name)?;
        // PRMan's own texture files are not images the decoders know.
        let prman = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("tex") || e.eq_ignore_ascii_case("tx"));
        let unreadable = |e: image::ImageError| TextureError::Unreadable {
            name: name.to_string(),
            reason: if prman {
                format!("{e} (PRMan's .tex/.tx textures cannot be read: give Salt the source image, PNG, JPEG, TIFF, EXR or HDR)")
            } else {
                e.to_string()
            },
        };
        // The decoder's limits keep a small file that declares a huge
        // image from allocating it.
        let mut reader = image::ImageReader::open(&path)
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
        Ok(Texture {
            width: w as usize,
            height: h as usize,
            texels: img
                .pixels()
                .map(|p| [p[0] as f64, p[1] as f64, p[2] as f64, p[3] as f64])
                .collect(),
        })
    }
}

/// `textureinfo()` sees the files the lookups would read: the size and
/// channels from the file's header, without decoding it.
impl salt_compiler::lower::TextureSource for TextureCache {
    fn facts(&self, name: &str) -> Option<salt_compiler::lower::TextureFacts> {
        use image::ImageDecoder;
        let path = self.locate(name).ok()?;
        let decoder = image::ImageReader::open(path)
            .ok()?
            .with_guessed_format()
            .ok()?
            .into_decoder()
            .ok()?;
        let (width, height) = decoder.dimensions();
        Some(salt_compiler::lower::TextureFacts {
            width: width as usize,
            height: height as usize,
            channels: decoder.color_type().channel_count() as usize,
        })
    }
}

impl TextureCache {
    /// This cache as `textureinfo()`'s view of the files.
    pub fn files(&self) -> salt_compiler::lower::TextureFiles {
        salt_compiler::lower::TextureFiles(Arc::new(self.clone()))
    }
}
