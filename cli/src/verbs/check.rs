//! `salt check PATH...`: shaders, headers and RIB scenes, given as files
//! or found in folders (recursively: `.sl` shaders, `.slh` and `.h`
//! headers checked as headers, `.rib` scenes), checked in parallel. Each
//! file searches its own folder first for `#include`, then the `-I`
//! folders. Diagnostics come out in the files' order; more than one file
//! ends with a summary (counts, the most frequent diagnostics by code,
//! the slowest files). Exit 1 if any file failed.

use crate::args::{RibOverrides, SourceArgs};
use crate::common::{load_rib_into, options, read};
use crate::report::{self, MessageFormat};
use rayon::prelude::*;
use salt_compiler::diag::{Code, Diagnostics, SourceMap};
use salt_compiler::preprocess::SearchPath;
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How many codes and slow files the summary lists.
const SUMMARY_ROWS: usize = 5;

#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    Shader,
    Header,
    Scene,
}

impl Kind {
    /// What a file found in a folder is, by its extension (`None`: not
    /// checked). A file named on the command line is a shader unless its
    /// extension says otherwise.
    fn of(path: &Path) -> Option<Kind> {
        match path.extension().and_then(|e| e.to_str()) {
            Some("sl") => Some(Kind::Shader),
            Some("slh" | "h") => Some(Kind::Header),
            Some("rib") => Some(Kind::Scene),
            _ => None,
        }
    }
}

/// One file's outcome: its diagnostics as the chosen form writes them,
/// lines of prose after them, their codes (each with its place and
/// message), and how long it took.
struct Checked {
    path: PathBuf,
    diagnostics: String,
    lines: Vec<String>,
    passed: bool,
    codes: Vec<(Code, String)>,
    elapsed: Duration,
}

/// The files named on the command line and found in its folders.
pub(super) struct Found {
    pub(super) files: Vec<(PathBuf, Kind)>,
    /// Paths that name nothing.
    pub(super) missing: Vec<PathBuf>,
    /// Whether a folder was given.
    pub(super) folders: bool,
}

/// The files of `paths`: each file as named, each folder's files found
/// recursively (sorted within the folder).
pub(super) fn find(paths: &[PathBuf]) -> Result<Found, String> {
    let mut found = Found {
        files: Vec::new(),
        missing: Vec::new(),
        folders: false,
    };
    for p in paths {
        if p.is_dir() {
            found.folders = true;
            let before = found.files.len();
            collect(p, &mut found.files)
                .map_err(|e| format!("error: cannot read `{}`: {e}", p.display()))?;
            found.files[before..].sort_by(|a, b| a.0.cmp(&b.0));
        } else if p.exists() {
            found
                .files
                .push((p.clone(), Kind::of(p).unwrap_or(Kind::Shader)));
        } else {
            found.missing.push(p.clone());
        }
    }
    Ok(found)
}

pub(crate) fn run(paths: &[PathBuf], src: &SourceArgs, jobs: Option<usize>) -> Result<(), String> {
    if paths.is_empty() {
        return Err("error: `salt check` needs at least one shader file or folder".into());
    }
    let Found {
        files,
        missing,
        folders,
    } = find(paths)?;
    if folders && files.is_empty() && missing.is_empty() {
        return Err(format!(
            "error: no shaders (.sl), headers (.slh, .h) or scenes (.rib) under {}",
            paths
                .iter()
                .map(|p| format!("`{}`", p.display()))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let threads = jobs.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    if threads == 0 {
        return Err("error: --jobs must be at least 1".into());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("error: cannot start {threads} threads: {e}"))?;
    let bar = report::progress(files.len() as u64, "checking", "files");
    let mut results: Vec<Checked> = pool.install(|| {
        files
            .par_iter()
            .map(|(path, kind)| {
                let r = check_one(path, *kind, src);
                bar.inc(1);
                r
            })
            .collect()
    });
    drop(bar);
    for path in missing {
        results.push(Checked {
            diagnostics: String::new(),
            lines: vec![format!(
                "error: cannot read `{}`: no such file or folder",
                path.display()
            )],
            path,
            passed: false,
            codes: Vec::new(),
            elapsed: Duration::ZERO,
        });
    }
    for r in &results {
        report::formatted(&r.diagnostics);
        for l in &r.lines {
            report::line(l);
        }
    }
    let failed = results.iter().filter(|r| !r.passed).count();
    if results.len() > 1 || folders {
        summary(&results);
    }
    if failed > 0 {
        return Err(format!(
            "error: {failed} of {} file(s) failed",
            results.len()
        ));
    }
    Ok(())
}

/// The files under `dir` that `salt check` reads, with their kinds
/// (symbolic links to folders are not followed, so a loop cannot recur).
fn collect(dir: &Path, out: &mut Vec<(PathBuf, Kind)>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let path = entry.path();
        let ty = entry.file_type()?;
        if ty.is_dir() {
            collect(&path, out)?;
        } else if let Some(kind) = Kind::of(&path) {
            out.push((path, kind));
        }
    }
    Ok(())
}

fn check_one(path: &Path, kind: Kind, src: &SourceArgs) -> Checked {
    let start = Instant::now();
    let mut diagnostics = String::new();
    let mut codes = Vec::new();
    let mut note = |d: &Diagnostics, s: &SourceMap| {
        diagnostics.push_str(&report::render(d, s));
        for diag in &d.list {
            codes.push((
                diag.code,
                format!("{}: {}", s.location(diag.span), diag.message),
            ));
        }
    };
    let passed = match kind {
        Kind::Scene => check_rib(path, src, &mut note),
        Kind::Shader | Kind::Header => check_source(path, kind, src, &mut note),
    };
    let (passed, lines) = match passed {
        Ok(line) => (true, line.into_iter().collect()),
        Err(e) => (false, vec![e]),
    };
    Checked {
        path: path.to_path_buf(),
        diagnostics,
        lines,
        passed,
        codes,
        elapsed: start.elapsed(),
    }
}

/// A shader compiled as `salt compile` would, or a header whose functions
/// are checked (it is not asked for a shader).
fn check_source(
    path: &Path,
    kind: Kind,
    src: &SourceArgs,
    note: &mut dyn FnMut(&Diagnostics, &SourceMap),
) -> Result<Option<String>, String> {
    let text = read(path)?;
    let opts = options(src, &[])?;
    let name = path.display().to_string();
    let (diagnostics, sources, ok) = if kind == Kind::Header {
        let a = salt_compiler::model::analyze(
            &name,
            &text,
            &opts,
            &SearchPath::files(opts.include_dirs.clone()),
        );
        let mut diagnostics = Diagnostics::default();
        for d in a.diagnostics {
            diagnostics.push(d);
        }
        let ok = !diagnostics.has_errors();
        (diagnostics, a.sources, ok)
    } else {
        let c = salt_compiler::compile_source(&name, &text, &opts);
        let ok = c.ok();
        (c.diagnostics, c.sources, ok)
    };
    note(&diagnostics, &sources);
    if !ok {
        let n = diagnostics.error_count();
        return Err(format!(
            "error: {} failed with {n} error{}",
            path.display(),
            if n == 1 { "" } else { "s" }
        ));
    }
    Ok(None)
}

/// A RIB scene read and its shaders compiled; a line describes it.
fn check_rib(
    path: &Path,
    src: &SourceArgs,
    note: &mut dyn FnMut(&Diagnostics, &SourceMap),
) -> Result<Option<String>, String> {
    let text = read(path)?;
    let cs = load_rib_into(
        path,
        &text,
        src,
        false,
        RibOverrides::default(),
        |_| {},
        note,
    )?;
    let scene = &cs.scene;
    Ok(Some(format!(
        "{}: {}x{}, {} light(s), {} object(s), output {}",
        path.display(),
        scene.width,
        scene.height,
        scene.lights.len(),
        scene.objects.len(),
        scene.display.as_deref().unwrap_or("(none)")
    )))
}

/// Files checked, passed and failed; the most frequent diagnostics by
/// code, each with a count and its first place; the slowest files.
fn summary(results: &[Checked]) {
    let failed = results.iter().filter(|r| !r.passed).count();
    let mut by_code: BTreeMap<Code, (usize, &str)> = BTreeMap::new();
    for r in results {
        for (code, example) in &r.codes {
            by_code.entry(*code).or_insert((0, example.as_str())).0 += 1;
        }
    }
    let mut codes: Vec<(Code, usize, &str)> =
        by_code.into_iter().map(|(c, (n, e))| (c, n, e)).collect();
    codes.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    codes.truncate(SUMMARY_ROWS);
    let mut slowest: Vec<&Checked> = results.iter().collect();
    slowest.sort_by_key(|r| std::cmp::Reverse(r.elapsed));
    slowest.truncate(SUMMARY_ROWS.min(results.len()));
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    if report::format() == MessageFormat::Json {
        let line = json!({
            "type": "summary",
            "files": results.len(),
            "passed": results.len() - failed,
            "failed": failed,
            "codes": codes.iter().map(|(c, n, e)| json!({
                "code": c.id(), "name": c.name(), "count": n, "example": e,
            })).collect::<Vec<_>>(),
            "slowest": slowest.iter().map(|r| json!({
                "file": r.path.display().to_string(), "ms": ms(r.elapsed),
            })).collect::<Vec<_>>(),
        });
        report::formatted(&line.to_string());
        return;
    }
    let mut out = format!(
        "checked {} file(s): {} passed, {failed} failed\n",
        results.len(),
        results.len() - failed
    );
    if !codes.is_empty() {
        out.push_str("most frequent diagnostics:\n");
        for (c, n, e) in &codes {
            out.push_str(&format!("  {c} {}: {n} (first: {e})\n", c.name()));
        }
    }
    out.push_str("slowest:\n");
    for r in &slowest {
        out.push_str(&format!("  {} {:.1} ms\n", r.path.display(), ms(r.elapsed)));
    }
    report::formatted(&out);
}
