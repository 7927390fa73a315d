//! The integration suites of `salt-cli`, one module per suite in one test
//! binary: the `salt` binary's verbs, exit codes and messages (`cli`),
//! kernels in GLSL, HLSL, Metal and SPIR-V checked by their own tools
//! (`languages`), a shader library checked, described and shown (`library`), the
//! language server over stdio and in Neovim (`lsp`), the playground
//! in Chromium (`playground`), the Python package's pytest suite
//! (`python`), and the library's stability studies (`stability`). The bench's test (`tests/bench.rs`) is a binary of its
//! own: it compares timings, which other suites running beside it in
//! one process would disturb.

mod cli;
mod languages;
mod library;
mod lsp;
mod playground;
mod python;
mod stability;

use std::path::PathBuf;
use std::process::Command;

/// Runs the `salt` binary from the repository root: (exit code, stdout,
/// stderr).
fn salt(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_salt"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .env("XDG_RUNTIME_DIR", "/tmp")
        .output()
        .expect("salt runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// A fresh folder under the system's temporary one, named by the test
/// (`tag`) and this process, for files a test writes.
fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("salt-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
