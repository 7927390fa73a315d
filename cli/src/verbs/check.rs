//! `salt check`: diagnostics only; exit 1 on any error.

use crate::args::{RibOverrides, SourceArgs};
use crate::common::{compile, is_rib, load_rib, options};
use std::path::{Path, PathBuf};

pub(crate) fn run(files: &[PathBuf], src: &SourceArgs) -> Result<(), String> {
    if files.is_empty() {
        return Err("error: `salt check` needs at least one shader file".into());
    }
    let mut failed = 0;
    for f in files {
        if is_rib(f) {
            if let Err(e) = check_rib(f, src) {
                eprintln!("{e}");
                failed += 1;
            }
            continue;
        }
        if let Err(e) = compile(f, &options(src, &[])?) {
            eprintln!("{e}");
            failed += 1;
        }
    }
    if failed > 0 {
        return Err(format!("error: {failed} of {} file(s) failed", files.len()));
    }
    Ok(())
}

pub(crate) fn check_rib(path: &Path, src: &SourceArgs) -> Result<(), String> {
    let cs = load_rib(path, src, false, RibOverrides::default())?;
    let scene = &cs.scene;
    eprintln!(
        "{}: {}x{}, {} light(s), {} object(s), output {}",
        path.display(),
        scene.width,
        scene.height,
        scene.lights.len(),
        scene.objects.len(),
        scene.display.as_deref().unwrap_or("(none)")
    );
    Ok(())
}
