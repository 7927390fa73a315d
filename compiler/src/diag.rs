//! Diagnostics: every user-facing error of every phase is a [`Diagnostic`]
//! with a primary [`Span`] in an original source file, rendered through
//! codespan-reporting.
//!
//! The [`SourceMap`] owns the text of every file the preprocessor opened
//! (shader, includes, the embedded stdlib under `<stdlib/...>` names), so a
//! span can always be shown with its file name, line and column.

use codespan_reporting::diagnostic::{Diagnostic as CsDiagnostic, Label};
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term;
use std::fmt;

/// Index of a file in the [`SourceMap`].
pub type FileId = u32;

/// A byte range in one source file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Span {
    pub file: FileId,
    pub start: u32,
    pub end: u32,
}

impl Span {
    pub fn new(file: FileId, start: usize, end: usize) -> Span {
        Span {
            file,
            start: start as u32,
            end: end as u32,
        }
    }

    /// The smallest span covering both, if they are in the same file and in
    /// order; otherwise `self` (tokens from different files or macro
    /// expansions cannot be merged into one range).
    pub fn to(self, other: Span) -> Span {
        if self.file == other.file && other.end >= self.start {
            Span {
                file: self.file,
                start: self.start,
                end: other.end.max(self.end),
            }
        } else {
            self
        }
    }
}

/// All source files seen in one compilation.
#[derive(Default)]
pub struct SourceMap {
    files: SimpleFiles<String, String>,
    paths: Vec<String>,
}

impl SourceMap {
    pub fn new() -> SourceMap {
        SourceMap::default()
    }

    /// Adds a file (CRLF line endings are kept: spans index the text as read).
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> FileId {
        let name = name.into();
        self.paths.push(name.clone());
        self.files.add(name, text.into()) as FileId
    }

    pub fn text(&self, file: FileId) -> &str {
        self.files
            .get(file as usize)
            .map(|f| f.source().as_str())
            .unwrap_or("")
    }

    pub fn name(&self, file: FileId) -> &str {
        self.paths
            .get(file as usize)
            .map(String::as_str)
            .unwrap_or("<unknown>")
    }

    /// Every file, in the order added.
    pub fn files(&self) -> impl Iterator<Item = FileId> {
        0..self.paths.len() as FileId
    }

    /// Index of an already-loaded file with this name.
    pub fn find(&self, name: &str) -> Option<FileId> {
        self.paths
            .iter()
            .position(|p| p == name)
            .map(|i| i as FileId)
    }

    /// 1-based line and column of a byte offset.
    pub fn line_col(&self, span: Span) -> (usize, usize) {
        let text = self.text(span.file);
        let start = (span.start as usize).min(text.len());
        let before = &text[..start];
        let line = before.matches('\n').count() + 1;
        let col = before.rfind('\n').map(|i| start - i).unwrap_or(start + 1);
        (line, col)
    }

    /// `file:line:col` of the span's start.
    pub fn location(&self, span: Span) -> String {
        let (l, c) = self.line_col(span);
        format!("{}:{}:{}", self.name(span.file), l, c)
    }

    /// The source text a span covers.
    pub fn snippet(&self, span: Span) -> &str {
        let text = self.text(span.file);
        let s = (span.start as usize).min(text.len());
        let e = (span.end as usize).clamp(s, text.len());
        text.get(s..e).unwrap_or("")
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    Error,
    Warning,
    Note,
}

/// One message for the user: a primary span, optional secondary labels and
/// notes ("help: ...").
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    pub severity: Severity,
    pub message: String,
    pub span: Span,
    pub label: String,
    pub secondary: Vec<(Span, String)>,
    pub notes: Vec<String>,
}

impl Diagnostic {
    pub fn error(span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            message: message.into(),
            span,
            label: String::new(),
            secondary: Vec::new(),
            notes: Vec::new(),
        }
    }

    pub fn warning(span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(span, message)
        }
    }

    pub fn note(span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Note,
            ..Diagnostic::error(span, message)
        }
    }

    pub fn with_label(mut self, label: impl Into<String>) -> Diagnostic {
        self.label = label.into();
        self
    }

    pub fn with_secondary(mut self, span: Span, label: impl Into<String>) -> Diagnostic {
        self.secondary.push((span, label.into()));
        self
    }

    pub fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }

    /// In-place forms of the builders, for diagnostics already collected.
    pub fn set_label(&mut self, label: impl Into<String>) -> &mut Diagnostic {
        self.label = label.into();
        self
    }

    pub fn add_secondary(&mut self, span: Span, label: impl Into<String>) -> &mut Diagnostic {
        self.secondary.push((span, label.into()));
        self
    }

    pub fn add_note(&mut self, note: impl Into<String>) -> &mut Diagnostic {
        self.notes.push(note.into());
        self
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    fn to_codespan(&self) -> CsDiagnostic<usize> {
        let d = match self.severity {
            Severity::Error => CsDiagnostic::error(),
            Severity::Warning => CsDiagnostic::warning(),
            Severity::Note => CsDiagnostic::note(),
        };
        let mut labels = vec![Label::primary(
            self.span.file as usize,
            self.span.start as usize..self.span.end as usize,
        )
        .with_message(self.label.clone())];
        for (s, m) in &self.secondary {
            labels.push(
                Label::secondary(s.file as usize, s.start as usize..s.end as usize)
                    .with_message(m.clone()),
            );
        }
        d.with_message(self.message.clone())
            .with_labels(labels)
            .with_notes(self.notes.clone())
    }
}

/// How many diagnostics of one file are shown before the rest are only
/// counted ("and N more"); all of them still count as errors.
pub const MAX_SHOWN_PER_FILE: usize = 100;

/// Diagnostics collected by one phase or a whole compilation.
#[derive(Clone, Debug, Default)]
pub struct Diagnostics {
    pub list: Vec<Diagnostic>,
    dedup: Box<Dedup>,
}

/// What keeps [`Diagnostics`] free of repeats.
#[derive(Clone, Debug, Default)]
struct Dedup {
    /// (span, message) of every diagnostic in the list.
    seen: std::collections::HashSet<(Span, String)>,
    /// Where [`Diagnostics::report`] puts a repeat (not kept).
    repeat: Option<Diagnostic>,
}

impl Diagnostics {
    /// Adds a diagnostic; the same message at the same place is reported
    /// once (user functions are checked at every call site).
    pub fn push(&mut self, d: Diagnostic) {
        self.push_new(d);
    }

    /// Adds a diagnostic and returns it, to add notes to; a repeat (see
    /// [`Diagnostics::push`]) is returned too but not kept.
    pub fn report(&mut self, d: Diagnostic) -> &mut Diagnostic {
        if self.dedup.seen.insert((d.span, d.message.clone())) {
            self.list.push(d);
            return self.list.last_mut().expect("just pushed");
        }
        self.dedup.repeat.insert(d)
    }

    fn push_new(&mut self, d: Diagnostic) {
        if self.dedup.seen.insert((d.span, d.message.clone())) {
            self.list.push(d);
        }
    }

    pub fn has_errors(&self) -> bool {
        self.list.iter().any(Diagnostic::is_error)
    }

    pub fn error_count(&self) -> usize {
        self.list.iter().filter(|d| d.is_error()).count()
    }

    pub fn extend(&mut self, other: Diagnostics) {
        for d in other.list {
            self.push(d);
        }
    }

    /// Renders every diagnostic as codespan-reporting does on a terminal
    /// without colours (the form snapshot tests compare).
    ///
    /// At most [`MAX_SHOWN_PER_FILE`] per file are shown; a last line
    /// counts the rest.
    pub fn render(&self, sources: &SourceMap) -> String {
        let config = term::Config::default();
        let mut out = String::new();
        let mut shown: std::collections::HashMap<FileId, usize> = Default::default();
        let mut hidden: std::collections::BTreeMap<FileId, (usize, usize)> = Default::default();
        for d in &self.list {
            let n = shown.entry(d.span.file).or_default();
            if *n >= MAX_SHOWN_PER_FILE {
                let h = hidden.entry(d.span.file).or_default();
                if d.is_error() {
                    h.0 += 1;
                } else {
                    h.1 += 1;
                }
                continue;
            }
            *n += 1;
            match term::emit_into_string(&config, &sources.files, &d.to_codespan()) {
                Ok(s) => out.push_str(&s),
                Err(_) => out.push_str(&format!("{}: {}\n", sources.location(d.span), d.message)),
            }
        }
        for (file, (errors, others)) in hidden {
            out.push_str(&format!(
                "and {errors} more error{} and {others} more warning{} in {}\n",
                if errors == 1 { "" } else { "s" },
                if others == 1 { "" } else { "s" },
                sources.name(file)
            ));
        }
        out
    }

    /// One line per diagnostic: `file:line:col: severity: message`.
    pub fn render_short(&self, sources: &SourceMap) -> String {
        let mut out = String::new();
        for d in &self.list {
            let sev = match d.severity {
                Severity::Error => "error",
                Severity::Warning => "warning",
                Severity::Note => "note",
            };
            out.push_str(&format!(
                "{}: {}: {}\n",
                sources.location(d.span),
                sev,
                d.message
            ));
        }
        out
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}
