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

/// A diagnostic's kind, stable across releases: tools and tests match on
/// it (or on its [`Code::id`]), never on a message's text.
/// docs/diagnostics.md has a section per code with an example.
macro_rules! codes {
    ($($(#[$doc:meta])* $name:ident => ($id:literal, $slug:literal),)*) => {
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Code {
            $($(#[$doc])* $name,)*
        }

        impl Code {
            /// Every code, in the order docs/diagnostics.md lists them.
            pub const ALL: &'static [Code] = &[$(Code::$name,)*];

            /// The code as tools print it (`T001`).
            pub fn id(self) -> &'static str {
                match self {
                    $(Code::$name => $id,)*
                }
            }

            /// Its name (`type-mismatch`).
            pub fn name(self) -> &'static str {
                match self {
                    $(Code::$name => $slug,)*
                }
            }
        }
    };
}

codes! {
    /// A comment or string literal that never closes.
    Unterminated => ("P001", "unterminated"),
    /// A character that begins no token of RSL.
    UnexpectedCharacter => ("P002", "unexpected-character"),
    /// A preprocessor directive that is malformed, unknown or out of place (#elif without #if, ...).
    Directive => ("P003", "directive"),
    /// An #include that is malformed, nested too deeply, or names a file that cannot be found or read.
    Include => ("P004", "include"),
    /// An #if expression that cannot be evaluated (an unexpected token, a division by zero).
    IfExpression => ("P005", "if-expression"),
    /// A macro call with the wrong number of arguments, arguments that do not close, or an expansion past the token limit.
    MacroExpansion => ("P006", "macro-expansion"),
    /// An #error directive.
    UserError => ("P007", "user-error"),
    /// A #warning directive.
    UserWarning => ("P008", "user-warning"),
    /// A syntax error: an unexpected token or the end of the file.
    Syntax => ("S001", "syntax"),
    /// Expressions, brackets or statements nested past 256 levels.
    Nesting => ("S002", "nesting"),
    /// A name that no variable, parameter, function, global or built-in declares.
    UnknownName => ("N001", "unknown-name"),
    /// A variable called as a function, a function used as a value, or assigned to.
    NotAFunction => ("N002", "not-a-function"),
    /// An `extern` that names no variable of the caller and no global, or one of another type.
    ExternNeeded => ("N003", "extern"),
    /// A global variable the shader's type does not have (Ci in a light shader, L outside illuminance).
    GlobalUnavailable => ("N004", "global-unavailable"),
    /// A value bound to a parameter the shader lacks, or of the wrong type.
    ParameterBinding => ("N005", "parameter-binding"),
    /// Operands or values of types that do not combine or convert.
    TypeMismatch => ("T001", "type-mismatch"),
    /// A call whose arguments match no form of the function (built-in or the shader's own).
    NoMatchingForm => ("T002", "no-matching-form"),
    /// A built-in called with arguments it does not take (their number, order or kind).
    WrongArguments => ("T003", "wrong-arguments"),
    /// An assignment to something that cannot be assigned (a read-only global, an expression).
    NotAssignable => ("T004", "not-assignable"),
    /// An array declared or used wrongly (its size, its initializer, an index of a non-array).
    ArrayUse => ("T005", "array"),
    /// A value that must be known at compile time and is not (a string chosen at run time used as a format string or a query's name).
    NotKnownAtCompileTime => ("T006", "compile-time-value"),
    /// A coordinate or colour system that is not known (a space the scene must define).
    UnknownSpace => ("T007", "unknown-space"),
    /// An unknown noise method, spline basis or texture parameter.
    UnknownOption => ("T008", "unknown-option"),
    /// break, continue or return where it cannot go.
    ControlFlow => ("C001", "control-flow"),
    /// illuminance, illuminate or solar in a shader type that cannot have it.
    ShaderTypeStatement => ("C002", "shader-type-statement"),
    /// A function that calls itself, or calls nested past 64 deep (functions are inlined).
    Recursion => ("C003", "recursion"),
    /// A shader whose IR grows past 500,000 operations.
    KernelTooLarge => ("L001", "kernel-too-large"),
    /// A printf/format width or precision past 100 characters.
    FormatField => ("L002", "format-field"),
    /// A compilation stopped by its deadline or cancelled (a service's limit).
    CompilationStopped => ("L003", "compilation-stopped"),
    /// A file without the shader asked for (or without any).
    NoShader => ("H001", "no-shader"),
    /// A file with more than one shader: only the first is compiled.
    ExtraShader => ("H002", "extra-shader"),
    /// A shader bound in a role it cannot play, or missing, in a RIB object's network.
    Network => ("H003", "network"),
    /// A call Salt runs without its full effect (trace, shadow, bump, gather, ctransform to hsv), said once.
    Unsupported => ("W001", "unsupported"),
    /// A texture file that cannot be used: its lookups read 0.
    TextureFile => ("W002", "texture-file"),
    /// Why `auto` chose a noise method (--explain-noise).
    NoiseChoice => ("W003", "noise-choice"),
    /// An old or lenient spelling accepted as PRMan accepted it (a global read in a function without extern, Ps in a surface, I in a light, the "eye" space, a Latin-1 file).
    Lenient => ("W004", "lenient"),
    /// A broken invariant of Salt's IR: a bug in Salt.
    Internal => ("I001", "internal"),
    /// A loop that ran past the iteration budget while shading.
    EndlessLoop => ("X001", "endless-loop"),
    /// A shader that stopped itself while shading (an array grown past its capacity).
    ShaderFailed => ("X002", "shader-failed"),
    /// Where the first NaN or infinite value of a pixel appeared (salt debug --nan).
    NonFinite => ("X003", "non-finite"),
    /// RIB that does not tokenize or whose arguments have the wrong shape.
    RibSyntax => ("R001", "rib-syntax"),
    /// A RIB request that is unknown, ignored, or given values out of range.
    RibRequest => ("R002", "rib-request"),
    /// A primitive whose counts, arrays or parameters do not agree.
    RibPrimitive => ("R003", "rib-primitive"),
    /// A Begin without its End, or an End without its Begin.
    RibNesting => ("R004", "rib-nesting"),
    /// A scene past one of its limits (primitives, archives, RIB size, diced vertices).
    RibLimit => ("R005", "rib-limit"),
    /// A name that would read or write outside the scene's folder.
    RibOutside => ("R006", "rib-outside"),
    /// A shader, archive, object or light the scene names and does not have.
    RibMissing => ("R007", "rib-missing"),
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id())
    }
}

/// One message for the user: a primary span, optional secondary labels and
/// notes ("help: ..."), and its kind ([`Code`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    pub severity: Severity,
    pub code: Code,
    pub message: String,
    pub span: Span,
    pub label: String,
    pub secondary: Vec<(Span, String)>,
    pub notes: Vec<String>,
}

impl Diagnostic {
    pub fn error(code: Code, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            span,
            label: String::new(),
            secondary: Vec::new(),
            notes: Vec::new(),
        }
    }

    pub fn warning(code: Code, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(code, span, message)
        }
    }

    pub fn note(code: Code, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Note,
            ..Diagnostic::error(code, span, message)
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
            .with_code(self.code.id())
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
            let cs = d.to_codespan();
            let rendered = match Excerpts::of(sources, &cs) {
                Some((excerpts, cut)) => term::emit_into_string(&config, &excerpts, &cut),
                None => term::emit_into_string(&config, &sources.files, &cs),
            };
            match rendered {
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

    /// One line per diagnostic: `file:line:col: severity: message [CODE]`
    /// (what editors' error formats and `grep` read).
    pub fn render_short(&self, sources: &SourceMap) -> String {
        let mut out = String::new();
        for d in &self.list {
            let sev = match d.severity {
                Severity::Error => "error",
                Severity::Warning => "warning",
                Severity::Note => "note",
            };
            out.push_str(&format!(
                "{}: {}: {} [{}]\n",
                sources.location(d.span),
                sev,
                d.message,
                d.code
            ));
        }
        out
    }
}

/// A source line longer than this (in bytes) is shown cut around its
/// labels, with `...` where text is left out (as rustc does), so that a
/// diagnostic on a RIB exporter's 2 MB line is a few hundred bytes.
pub const MAX_SHOWN_LINE: usize = 240;

/// Bytes of a cut line shown before its first label.
const SHOWN_BEFORE: usize = 60;

/// The files a diagnostic points into, with its long lines cut: each
/// labelled line longer than [`MAX_SHOWN_LINE`] keeps a window around its
/// first label. Line numbers are the file's, and columns are counted in
/// the whole line, so the `file:line:col` header stays exact.
struct Excerpts<'s> {
    sources: &'s SourceMap,
    /// The files that have cut lines, by id.
    cut: std::collections::HashMap<usize, Excerpt>,
}

/// One file's text with its long labelled lines cut.
struct Excerpt {
    text: String,
    /// Where each line starts in `text`.
    starts: Vec<usize>,
    /// Per line: where its window starts in the original text and how
    /// many bytes of `...` precede it, for the lines that are cut.
    windows: std::collections::HashMap<usize, (usize, usize)>,
    /// Where each line starts in the original text.
    original_starts: Vec<usize>,
}

impl Excerpt {
    /// `text`, with the lines in `windows` (line index -> original byte
    /// range) cut to their window.
    fn new(text: &str, starts: Vec<usize>, keep: &[(usize, std::ops::Range<usize>)]) -> Excerpt {
        let mut out = String::new();
        let mut new_starts = Vec::with_capacity(starts.len());
        let mut windows = std::collections::HashMap::new();
        for (line, start) in starts.iter().enumerate() {
            let end = starts.get(line + 1).copied().unwrap_or(text.len());
            new_starts.push(out.len());
            let full = &text[*start..end];
            match keep.iter().find(|(l, _)| *l == line) {
                Some((_, w)) => {
                    let body_end = start + full.trim_end_matches(['\n', '\r']).len();
                    let prefix = if w.start > *start { "..." } else { "" };
                    out.push_str(prefix);
                    out.push_str(&text[w.clone()]);
                    if w.end < body_end {
                        out.push_str("...");
                    }
                    out.push_str(&text[body_end..end]);
                    windows.insert(line, (w.start, prefix.len()));
                }
                None => out.push_str(full),
            }
        }
        Excerpt {
            text: out,
            starts: new_starts,
            windows,
            original_starts: starts,
        }
    }

    /// The line of an original byte offset.
    fn original_line(&self, offset: usize) -> usize {
        self.original_starts
            .partition_point(|s| *s <= offset)
            .saturating_sub(1)
    }

    /// Where an original byte offset is in the cut text (clamped into its
    /// line's window).
    fn map(&self, offset: usize) -> usize {
        let line = self.original_line(offset);
        let (original, cut) = (self.original_starts[line], self.starts[line]);
        match self.windows.get(&line) {
            None => cut + (offset - original),
            Some(&(window, prefix)) => {
                let next = self
                    .starts
                    .get(line + 1)
                    .copied()
                    .unwrap_or(self.text.len());
                (cut + prefix + offset.saturating_sub(window)).min(next)
            }
        }
    }
}

/// The largest char boundary of `text` at or below `i`.
fn floor_boundary(text: &str, mut i: usize) -> usize {
    i = i.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

impl<'s> Excerpts<'s> {
    /// The diagnostic `d` over files with its long lines cut, or `None`
    /// when none of its labels is on a long line.
    fn of(
        sources: &'s SourceMap,
        d: &CsDiagnostic<usize>,
    ) -> Option<(Excerpts<'s>, CsDiagnostic<usize>)> {
        let mut keep: std::collections::HashMap<usize, Vec<(usize, std::ops::Range<usize>)>> =
            Default::default();
        let mut starts_of: std::collections::HashMap<usize, Vec<usize>> = Default::default();
        for label in &d.labels {
            let text = sources.text(label.file_id as FileId);
            let starts = starts_of
                .entry(label.file_id)
                .or_insert_with(|| codespan_reporting::files::line_starts(text).collect());
            for at in [label.range.start, label.range.end] {
                let at = at.min(text.len());
                let line = starts.partition_point(|s| *s <= at).saturating_sub(1);
                let (start, end) = (
                    starts[line],
                    starts.get(line + 1).copied().unwrap_or(text.len()),
                );
                if end - start <= MAX_SHOWN_LINE {
                    continue;
                }
                let lines = keep.entry(label.file_id).or_default();
                if lines.iter().any(|(l, _)| *l == line) {
                    continue;
                }
                let from = floor_boundary(text, at.saturating_sub(SHOWN_BEFORE).max(start));
                let to = floor_boundary(text, (from + MAX_SHOWN_LINE).min(end));
                lines.push((line, from..to));
            }
        }
        if keep.is_empty() {
            return None;
        }
        let cut: std::collections::HashMap<usize, Excerpt> = keep
            .into_iter()
            .map(|(file, lines)| {
                let text = sources.text(file as FileId);
                let starts = starts_of.remove(&file).unwrap_or_default();
                (file, Excerpt::new(text, starts, &lines))
            })
            .collect();
        let mut d = d.clone();
        for label in &mut d.labels {
            if let Some(e) = cut.get(&label.file_id) {
                let start = e.map(label.range.start);
                label.range = start..e.map(label.range.end).max(start);
            }
        }
        Some((Excerpts { sources, cut }, d))
    }
}

impl<'a> codespan_reporting::files::Files<'a> for Excerpts<'_> {
    type FileId = usize;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: usize) -> Result<&'a str, codespan_reporting::files::Error> {
        Ok(self.sources.name(id as FileId))
    }

    fn source(&'a self, id: usize) -> Result<&'a str, codespan_reporting::files::Error> {
        Ok(match self.cut.get(&id) {
            Some(e) => &e.text,
            None => self.sources.text(id as FileId),
        })
    }

    fn line_index(
        &'a self,
        id: usize,
        byte: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        match self.cut.get(&id) {
            Some(e) => Ok(e.starts.partition_point(|s| *s <= byte).saturating_sub(1)),
            None => self.sources.files.line_index(id, byte),
        }
    }

    fn line_range(
        &'a self,
        id: usize,
        line: usize,
    ) -> Result<std::ops::Range<usize>, codespan_reporting::files::Error> {
        match self.cut.get(&id) {
            Some(e) => {
                let start =
                    *e.starts
                        .get(line)
                        .ok_or(codespan_reporting::files::Error::LineTooLarge {
                            given: line,
                            max: e.starts.len().saturating_sub(1),
                        })?;
                Ok(start..e.starts.get(line + 1).copied().unwrap_or(e.text.len()))
            }
            None => self.sources.files.line_range(id, line),
        }
    }

    /// Columns count characters from the start of the whole line, cut or
    /// not.
    fn column_number(
        &'a self,
        id: usize,
        line: usize,
        byte: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        let Some((e, &(window, prefix))) = self
            .cut
            .get(&id)
            .and_then(|e| Some((e, e.windows.get(&line)?)))
        else {
            let source = self.source(id)?;
            let range = self.line_range(id, line)?;
            return Ok(codespan_reporting::files::column_index(source, range, byte) + 1);
        };
        let original = self.sources.text(id as FileId);
        let at = floor_boundary(
            original,
            window + byte.saturating_sub(e.starts[line] + prefix),
        );
        Ok(original[e.original_starts[line]..at].chars().count() + 1)
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}
