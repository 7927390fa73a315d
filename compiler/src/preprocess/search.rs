//! Where `#include` finds files: the resolver trait and [`SearchPath`],
//! the one resolver Salt's tools use.

use crate::source::{read_source, SourceError, SourceText};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Finds `#include`d files. The compiler does no file I/O of its own beyond
/// what a resolver does; [`SearchPath`] is the one Salt's tools use.
pub trait IncludeResolver {
    /// Returns `(name to show in diagnostics, text)` for `name`, searched
    /// relative to `including_dir` first (the including file's folder):
    /// [`SourceError::NotFound`] where no candidate exists, another error
    /// where the first that exists cannot be read.
    fn resolve(
        &self,
        name: &str,
        including_dir: Option<&Path>,
    ) -> Result<(String, SourceText), SourceError>;
    /// Where it looked, for the "not found" note.
    fn searched(&self, including_dir: Option<&Path>) -> Vec<String>;
}

/// Where files may come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reach {
    /// Folders on disk (and the overlays standing in for their files),
    /// then the embedded stdlib.
    Files,
    /// The embedded stdlib headers only: nothing of the machine is read
    /// (the playground).
    StdlibOnly,
}

/// The include resolver Salt's tools use: the including file's folder,
/// then the `-I` folders, then the embedded stdlib. An overlay (an
/// editor's unsaved buffer) stands in for the file at its path.
#[derive(Clone, Debug)]
pub struct SearchPath {
    pub reach: Reach,
    pub include_dirs: Vec<PathBuf>,
    /// Texts read in place of the files at these paths.
    pub overlays: HashMap<PathBuf, std::sync::Arc<str>>,
    /// Whether a file named without a folder (`a.sl`) has its own folder,
    /// the working directory, searched. An editor's `untitled:` buffer
    /// names no folder: its includes come from `-I` and the stdlib.
    pub working_dir: bool,
}

impl Default for SearchPath {
    fn default() -> SearchPath {
        SearchPath {
            reach: Reach::Files,
            include_dirs: Vec::new(),
            overlays: HashMap::new(),
            working_dir: true,
        }
    }
}

impl SearchPath {
    /// The including folder, then `include_dirs`, then the stdlib.
    pub fn files(include_dirs: Vec<PathBuf>) -> SearchPath {
        SearchPath {
            include_dirs,
            ..SearchPath::default()
        }
    }

    /// The stdlib headers and nothing else.
    pub fn stdlib_only() -> SearchPath {
        SearchPath {
            reach: Reach::StdlibOnly,
            ..SearchPath::default()
        }
    }

    /// The folders searched, in order.
    fn folders(&self, including_dir: Option<&Path>) -> Vec<PathBuf> {
        if self.reach == Reach::StdlibOnly {
            return Vec::new();
        }
        let own = including_dir.filter(|d| self.working_dir || !d.as_os_str().is_empty());
        own.map(Path::to_path_buf)
            .into_iter()
            .chain(self.include_dirs.iter().cloned())
            .collect()
    }
}

impl IncludeResolver for SearchPath {
    fn resolve(
        &self,
        name: &str,
        including_dir: Option<&Path>,
    ) -> Result<(String, SourceText), SourceError> {
        for d in self.folders(including_dir) {
            let p = d.join(name);
            if let Some(text) = self.overlays.get(&p) {
                return Ok((p.display().to_string(), SourceText::utf8(text.to_string())));
            }
            if p.symlink_metadata().is_ok() {
                return read_source(&p).map(|text| (p.display().to_string(), text));
            }
        }
        crate::stdlib::lookup(name)
            .map(|t| (format!("<stdlib/{name}>"), SourceText::utf8(t.to_string())))
            .ok_or_else(|| SourceError::NotFound(PathBuf::from(name)))
    }

    fn searched(&self, including_dir: Option<&Path>) -> Vec<String> {
        let mut v: Vec<String> = self
            .folders(including_dir)
            .iter()
            .map(|d| d.display().to_string())
            .collect();
        v.push(match self.reach {
            Reach::Files => "<stdlib>".into(),
            Reach::StdlibOnly => "<stdlib> (only Salt's own headers: no file is read)".into(),
        });
        v
    }
}
