//! The compile settings of a workspace: `include_dirs` and `defines` from
//! a `salt.toml` in the document's folder or the nearest one above it
//! (paths relative to that file), then the client's initialization
//! options `{"includeDirs": [...], "defines": [...]}` added after them.
//!
//! ```toml
//! include_dirs = ["include", "../shared/shaders"]
//! defines = ["QUALITY=2", "DEBUG"]
//! ```

use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    #[serde(default)]
    pub include_dirs: Vec<PathBuf>,
    #[serde(default)]
    pub defines: Vec<String>,
}

/// The client's initialization options (camelCase, as editors write JSON).
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(rename_all = "camelCase")]
pub struct ClientSettings {
    #[serde(default)]
    pub include_dirs: Vec<PathBuf>,
    #[serde(default)]
    pub defines: Vec<String>,
}

/// The nearest `salt.toml` at or above `dir`, parsed, with its
/// `include_dirs` made absolute; an unreadable or invalid file is an error
/// the server shows as a message (and then compiles without it).
pub fn workspace_settings(dir: &Path) -> Result<Option<(PathBuf, Settings)>, String> {
    for d in dir.ancestors() {
        let file = d.join("salt.toml");
        if !file.is_file() {
            continue;
        }
        let text = std::fs::read_to_string(&file)
            .map_err(|e| format!("{}: cannot read: {e}", file.display()))?;
        let mut s: Settings =
            toml::from_str(&text).map_err(|e| format!("{}: {e}", file.display()))?;
        for inc in &mut s.include_dirs {
            if inc.is_relative() {
                *inc = d.join(&*inc);
            }
        }
        return Ok(Some((file, s)));
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn salt_toml_is_found_above_and_paths_resolved_against_it() {
        let root = std::env::temp_dir().join(format!("salt-lsp-config-{}", std::process::id()));
        let sub = root.join("shaders/wood");
        std::fs::create_dir_all(&sub).unwrap();
        std::fs::write(
            root.join("salt.toml"),
            "include_dirs = [\"include\"]\ndefines = [\"QUALITY=2\"]\n",
        )
        .unwrap();
        let (file, s) = workspace_settings(&sub).unwrap().unwrap();
        assert_eq!(file, root.join("salt.toml"));
        assert_eq!(s.include_dirs, [root.join("include")]);
        assert_eq!(s.defines, ["QUALITY=2"]);
        std::fs::write(root.join("salt.toml"), "include = 3\n").unwrap();
        let e = workspace_settings(&sub).unwrap_err();
        assert!(e.contains("unknown field `include`"), "{e}");
        std::fs::remove_dir_all(&root).unwrap();
    }
}
