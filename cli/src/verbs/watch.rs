//! `salt watch`: `salt render` again whenever a shader, header or RIB
//! file changes in the input's folder or the `-I` / `--shader-path`
//! folders (the `notify` crate: inotify on Linux), printing the
//! diagnostics or the render time each time.

use crate::args::RenderArgs;
use crate::report::{self, say};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Files whose change re-renders: shaders, headers, scenes.
fn is_source(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| matches!(e.to_ascii_lowercase().as_str(), "sl" | "h" | "slh" | "rib"))
}

/// Renders, then waits for a change and renders again; after
/// `max_renders` renders (when given) it stops.
pub(crate) fn run(
    file: &Path,
    args: &RenderArgs,
    max_renders: Option<usize>,
) -> Result<(), String> {
    let mut folders = vec![file
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)];
    folders.extend(args.shade.src.include.iter().cloned());
    folders.extend(args.shade.src.shader_path.iter().cloned());
    let (tx, rx) = mpsc::channel();
    let mut watcher =
        notify::recommended_watcher(tx).map_err(|e| format!("error: cannot watch files: {e}"))?;
    for folder in &folders {
        use notify::Watcher;
        watcher
            .watch(folder, notify::RecursiveMode::NonRecursive)
            .map_err(|e| format!("error: cannot watch `{}`: {e}", folder.display()))?;
    }
    let mut renders = 0;
    loop {
        let start = Instant::now();
        let result = super::render::run(file, args);
        match result {
            Ok(()) => say!(
                "watch: rendered in {:.2} s; waiting for changes (Ctrl-C stops)",
                start.elapsed().as_secs_f64()
            ),
            Err(msg) => report::text(&format!("{msg}\nwatch: waiting for changes (Ctrl-C stops)")),
        }
        renders += 1;
        if max_renders.is_some_and(|m| renders >= m) {
            return Ok(());
        }
        // The next change to a source file, then a short quiet spell so
        // an editor's several writes make one render.
        loop {
            let event = rx
                .recv()
                .map_err(|_| "error: the file watcher stopped".to_string())?;
            if let Ok(event) = event {
                let changes = matches!(
                    event.kind,
                    notify::EventKind::Create(_)
                        | notify::EventKind::Modify(_)
                        | notify::EventKind::Remove(_)
                );
                if changes && event.paths.iter().any(|p| is_source(p)) {
                    break;
                }
            }
        }
        std::thread::sleep(Duration::from_millis(150));
        while rx.try_recv().is_ok() {}
    }
}
