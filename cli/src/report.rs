//! What `salt` tells its user on stderr, in the form `--message-format`
//! chose: diagnostics (`human`: codespan's excerpts; `short`: one
//! `file:line:col: severity: message [CODE]` line each; `json`: one
//! object per line in the shape of rustc's JSON diagnostics), lines of
//! prose (notes, warnings, errors; objects too in `json`), and progress
//! bars, drawn only on a terminal in the human form and never with
//! `--quiet` (which also drops the notes).

use clap::ValueEnum;
use salt_compiler::diag::{Diagnostic, Diagnostics, Severity, SourceMap, Span};
use serde_json::{json, Value};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, OnceLock};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub(crate) enum MessageFormat {
    /// Excerpts of the source with labels (codespan-reporting's form).
    #[default]
    Human,
    /// `file:line:col: severity: message [CODE]`, one line each.
    Short,
    /// One JSON object per line (docs/diagnostics.md has the fields).
    Json,
}

struct Settings {
    format: MessageFormat,
    quiet: bool,
}

static SETTINGS: OnceLock<Settings> = OnceLock::new();
/// Set while a verb runs another on its behalf (`salt gallery` rendering
/// each shader): its notes are not the user's business.
static MUTED: AtomicBool = AtomicBool::new(false);

/// Chooses the form, once, before any verb runs.
pub(crate) fn init(format: MessageFormat, quiet: bool) {
    let _ = SETTINGS.set(Settings { format, quiet });
}

fn settings() -> &'static Settings {
    SETTINGS.get_or_init(|| Settings {
        format: MessageFormat::Human,
        quiet: false,
    })
}

pub(crate) fn format() -> MessageFormat {
    settings().format
}

/// Runs `f` with the notes of what it calls left out (errors still go
/// to the caller, as values).
pub(crate) fn muted<T>(f: impl FnOnce() -> T) -> T {
    let was = MUTED.swap(true, Ordering::SeqCst);
    let out = f();
    MUTED.store(was, Ordering::SeqCst);
    out
}

/// Diagnostics in the chosen form.
pub(crate) fn render(list: &Diagnostics, sources: &SourceMap) -> String {
    match format() {
        MessageFormat::Human => list.render(sources),
        MessageFormat::Short => list.render_short(sources),
        MessageFormat::Json => list
            .list
            .iter()
            .map(|d| format!("{}\n", diagnostic_json(d, sources)))
            .collect(),
    }
}

/// Prints diagnostics on stderr in the chosen form (warnings and notes
/// too: `--quiet` leaves a compiler's diagnostics alone).
pub(crate) fn diagnostics(list: &Diagnostics, sources: &SourceMap) {
    if MUTED.load(Ordering::SeqCst) {
        return;
    }
    let text = render(list, sources);
    if !text.is_empty() {
        write_line(text.trim_end_matches('\n'));
    }
}

/// Writes text already in the chosen form (diagnostics rendered with
/// [`render`], a summary object) as it is.
pub(crate) fn formatted(text: &str) {
    if !text.is_empty() {
        write_line(text.trim_end_matches('\n'));
    }
}

/// Prints one diagnostic (see [`diagnostics`]).
pub(crate) fn diagnostic(d: Diagnostic, sources: &SourceMap) {
    let mut one = Diagnostics::default();
    one.push(d);
    diagnostics(&one, sources);
}

/// A line of prose on stderr. Its leading `error:`, `warning:` or
/// `note:` is its severity (a line without one is a note); `--quiet`
/// and a muted verb drop notes; `json` writes an object.
pub(crate) fn line(text: &str) {
    let (severity, message) = severity_of(text);
    let dropped = severity == "note" && (settings().quiet || MUTED.load(Ordering::SeqCst));
    if dropped {
        return;
    }
    match format() {
        MessageFormat::Human | MessageFormat::Short => write_line(text),
        MessageFormat::Json => write_line(
            &json!({ "type": "message", "severity": severity, "message": message }).to_string(),
        ),
    }
}

/// Lines of a verb's report (`salt compile --explain`), each through
/// [`line`].
pub(crate) fn text(text: &str) {
    for l in text.lines() {
        line(l);
    }
}

/// `say!("note: {x}")`: [`line`] with `format!` arguments.
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::report::line(&format!($($arg)*))
    };
}
pub(crate) use say;

fn severity_of(text: &str) -> (&'static str, &str) {
    for severity in ["error", "warning", "note"] {
        if let Some(rest) = text
            .strip_prefix(severity)
            .and_then(|r| r.strip_prefix(": "))
        {
            return (severity, rest);
        }
    }
    ("note", text)
}

/// The bar being drawn, if any: lines of prose are written above it.
static ACTIVE: Mutex<Option<indicatif::ProgressBar>> = Mutex::new(None);

/// A progress bar on stderr (see [`progress`]); cleared when dropped.
pub(crate) struct Progress {
    bar: indicatif::ProgressBar,
}

impl Progress {
    pub(crate) fn inc(&self, n: u64) {
        self.bar.inc(n);
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
        if let Ok(mut active) = ACTIVE.lock() {
            *active = None;
        }
    }
}

/// A bar for `len` `units` of `what` (`"rendering"`, 512x512 `"samples"`)
/// on stderr: drawn when stderr is a terminal, the form is human and
/// `--quiet` is off; hidden otherwise (so never inside JSON or a log
/// file).
pub(crate) fn progress(len: u64, what: &str, units: &str) -> Progress {
    let shown = format() == MessageFormat::Human
        && !settings().quiet
        && !MUTED.load(Ordering::SeqCst)
        && std::io::stderr().is_terminal();
    if !shown {
        return Progress {
            bar: indicatif::ProgressBar::hidden(),
        };
    }
    let bar = indicatif::ProgressBar::new(len);
    let style = indicatif::ProgressStyle::with_template(
        "{prefix} [{bar:30}] {human_pos}/{human_len} {msg} ({per_sec}, {eta} left)",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
    .progress_chars("=> ");
    bar.set_style(style);
    bar.set_prefix(what.to_string());
    bar.set_message(units.to_string());
    bar.tick();
    if let Ok(mut active) = ACTIVE.lock() {
        *active = Some(bar.clone());
    }
    Progress { bar }
}

/// Writes a line on stderr, above the bar being drawn.
fn write_line(text: &str) {
    let active = ACTIVE.lock().ok().and_then(|a| a.clone());
    match active {
        Some(bar) => bar.suspend(|| eprintln!("{text}")),
        None => eprintln!("{text}"),
    }
}

/// A place in a source as the JSON form gives it: 1-based line, 1-based
/// column in UTF-8 bytes and in UTF-16 code units (what LSP clients and
/// browsers count).
fn position(sources: &SourceMap, span: Span, offset: u32) -> Value {
    let text = sources.text(span.file);
    let at = (offset as usize).min(text.len());
    let at = (0..=at)
        .rev()
        .find(|&i| text.is_char_boundary(i))
        .unwrap_or(0);
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let line = text[..at].matches('\n').count() + 1;
    let before = &text[line_start..at];
    json!({
        "line": line,
        "column": before.len() + 1,
        "column_utf16": before.encode_utf16().count() + 1,
    })
}

fn range(sources: &SourceMap, span: Span) -> Value {
    json!({
        "start": position(sources, span, span.start),
        "end": position(sources, span, span.end),
    })
}

/// One diagnostic as a JSON object: `code` (stable, docs/diagnostics.md)
/// and its `name`, `severity`, `message`, `file` and `range`, the
/// `labels` (the primary first), `notes`, `help` and the human form as
/// `rendered`.
pub(crate) fn diagnostic_json(d: &Diagnostic, sources: &SourceMap) -> Value {
    let severity = match d.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
        Severity::Note => "note",
    };
    let mut labels = vec![json!({
        "file": sources.name(d.span.file),
        "range": range(sources, d.span),
        "message": d.label,
        "primary": true,
    })];
    labels.extend(d.secondary.iter().map(|(span, message)| {
        json!({
            "file": sources.name(span.file),
            "range": range(sources, *span),
            "message": message,
            "primary": false,
        })
    }));
    let (help, notes): (Vec<&str>, Vec<&str>) = d
        .notes
        .iter()
        .map(String::as_str)
        .partition(|n| n.starts_with("help: "));
    let help: Vec<&str> = help.iter().map(|h| &h["help: ".len()..]).collect();
    let notes: Vec<&str> = notes
        .iter()
        .map(|n| n.strip_prefix("note: ").unwrap_or(n))
        .collect();
    let mut one = Diagnostics::default();
    one.push(d.clone());
    json!({
        "type": "diagnostic",
        "code": d.code.id(),
        "name": d.code.name(),
        "severity": severity,
        "message": d.message,
        "file": sources.name(d.span.file),
        "range": range(sources, d.span),
        "labels": labels,
        "notes": notes,
        "help": help,
        "rendered": one.render(sources),
    })
}
