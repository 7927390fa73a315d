//! Reading source files (shaders, their includes, RIB scenes) with the
//! limits a file from elsewhere needs: only regular files, at most
//! [`MAX_SOURCE_BYTES`], valid UTF-8 (the error says where it is not).
//! A FIFO, a device or `/dev/zero` is refused before it is read, so no
//! read blocks or grows without bound.

use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest source file Salt reads: 16 MiB.
pub const MAX_SOURCE_BYTES: u64 = 16 * 1024 * 1024;

/// Why a source file cannot be read.
#[derive(Clone, Debug, PartialEq)]
pub enum SourceError {
    NotFound(PathBuf),
    /// Not a regular file: what it is ("a directory", "a FIFO", ...).
    NotAFile {
        path: PathBuf,
        kind: &'static str,
    },
    TooLarge {
        path: PathBuf,
    },
    /// The first byte that is not UTF-8.
    NotUtf8 {
        path: PathBuf,
        offset: usize,
    },
    Io {
        path: PathBuf,
        message: String,
    },
}

impl fmt::Display for SourceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SourceError::NotFound(p) => write!(f, "cannot read `{}`: no such file", p.display()),
            SourceError::NotAFile { path, kind } => {
                write!(
                    f,
                    "cannot read `{}`: it is {kind}, not a file",
                    path.display()
                )
            }
            SourceError::TooLarge { path } => write!(
                f,
                "cannot read `{}`: it is larger than {} MiB, the most Salt reads",
                path.display(),
                MAX_SOURCE_BYTES / (1024 * 1024)
            ),
            SourceError::NotUtf8 { path, offset } => write!(
                f,
                "cannot read `{}`: it is not UTF-8 text (byte {offset} is not valid UTF-8)",
                path.display()
            ),
            SourceError::Io { path, message } => {
                write!(f, "cannot read `{}`: {message}", path.display())
            }
        }
    }
}

impl std::error::Error for SourceError {}

/// What a path that is not a regular file is.
fn kind(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// Reads a source file as text, within the limits above.
pub fn read_source(path: &Path) -> Result<String, SourceError> {
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(SourceError::NotFound(path.to_path_buf()))
        }
        Err(e) => {
            return Err(SourceError::Io {
                path: path.to_path_buf(),
                message: e.to_string(),
            })
        }
    };
    if !meta.is_file() {
        return Err(SourceError::NotAFile {
            path: path.to_path_buf(),
            kind: kind(&meta),
        });
    }
    if meta.len() > MAX_SOURCE_BYTES {
        return Err(SourceError::TooLarge {
            path: path.to_path_buf(),
        });
    }
    let io = |e: std::io::Error| SourceError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_SOURCE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_SOURCE_BYTES {
        return Err(SourceError::TooLarge {
            path: path.to_path_buf(),
        });
    }
    String::from_utf8(bytes).map_err(|e| SourceError::NotUtf8 {
        path: path.to_path_buf(),
        offset: e.utf8_error().valid_up_to(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_what_is_not_a_text_file() {
        let dir = std::env::temp_dir().join(format!("salt-source-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert!(matches!(
            read_source(&dir),
            Err(SourceError::NotAFile {
                kind: "a directory",
                ..
            })
        ));
        let bad = dir.join("latin1.sl");
        std::fs::write(&bad, b"surface s() { Ci = 1; } // caf\xe9\n").unwrap();
        assert_eq!(
            read_source(&bad),
            Err(SourceError::NotUtf8 {
                path: bad.clone(),
                offset: 30
            })
        );
        let big = dir.join("big.sl");
        std::fs::File::create(&big)
            .unwrap()
            .set_len(MAX_SOURCE_BYTES + 1)
            .unwrap();
        assert!(matches!(
            read_source(&big),
            Err(SourceError::TooLarge { .. })
        ));
        std::fs::File::create(&big)
            .unwrap()
            .set_len(MAX_SOURCE_BYTES)
            .unwrap();
        assert!(matches!(read_source(&big), Ok(t) if t.len() as u64 == MAX_SOURCE_BYTES));
        #[cfg(unix)]
        assert!(matches!(
            read_source(Path::new("/dev/zero")),
            Err(SourceError::NotAFile {
                kind: "a device",
                ..
            })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
