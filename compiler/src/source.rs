//! Reading source files (shaders, their includes, RIB scenes) with the
//! limits a file from elsewhere needs: only regular files, at most
//! [`MAX_SOURCE_BYTES`]. Text that is not UTF-8 is read as Latin-1 (the
//! classic shader collections carry Latin-1 bytes in their comments) and
//! says where, for the one warning the caller gives.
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

/// A source file's text.
#[derive(Clone, Debug, PartialEq)]
pub struct SourceText {
    pub text: String,
    /// Where the file stops being UTF-8 (a byte offset into `text`), when
    /// it was read as Latin-1.
    pub latin1_from: Option<usize>,
}

impl SourceText {
    /// Text that was never a file (an editor's buffer, the stdlib).
    pub fn utf8(text: String) -> SourceText {
        SourceText {
            text,
            latin1_from: None,
        }
    }

    /// The warning for a file read as Latin-1.
    pub fn latin1_warning(&self, path: &Path) -> Option<String> {
        self.latin1_from.map(|at| {
            let (line, column) = self.line_column(at);
            format!(
                "`{}` is not UTF-8 (line {line}, column {column}); it is read as Latin-1",
                path.display()
            )
        })
    }

    /// The 1-based line and column of byte `at` of `text` (columns in
    /// bytes, as every diagnostic's).
    fn line_column(&self, at: usize) -> (usize, usize) {
        let before = &self.text[..at.min(self.text.len())];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        (
            before.matches('\n').count() + 1,
            before.len() - line_start + 1,
        )
    }
}

/// UTF-8 text as it is; otherwise each byte is the Latin-1 character of
/// its value (every byte sequence is Latin-1 text).
pub fn decode(bytes: Vec<u8>) -> SourceText {
    match String::from_utf8(bytes) {
        Ok(text) => SourceText::utf8(text),
        Err(e) => {
            let valid = e.utf8_error().valid_up_to();
            let bytes = e.into_bytes();
            let at = bytes[..valid]
                .iter()
                .map(|&b| char::from(b).len_utf8())
                .sum();
            SourceText {
                text: bytes.iter().map(|&b| char::from(b)).collect(),
                latin1_from: Some(at),
            }
        }
    }
}

/// Reads a source file as text, within the limits above.
pub fn read_source(path: &Path) -> Result<SourceText, SourceError> {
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
    Ok(decode(bytes))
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
        let latin1 = read_source(&bad).unwrap();
        assert_eq!(latin1.latin1_from, Some(30));
        assert!(latin1.text.ends_with("// café\n"), "{:?}", latin1.text);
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
        assert!(matches!(read_source(&big), Ok(t) if t.text.len() as u64 == MAX_SOURCE_BYTES));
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
