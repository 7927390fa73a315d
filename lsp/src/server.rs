//! The protocol loop: documents open in the editor, their diagnostics
//! (published on open, and [`DEBOUNCE`] after the last change), and the
//! requests an editor sends (hover, definition, document symbols,
//! completion, shutdown), under LSP 3.17's lifecycle.
//!
//! The loop itself never compiles: each document is analyzed on a thread
//! of its own (at most [`MAX_COMPILES`] at once), with a cancel flag the
//! loop sets when the text changes under it, so a heavy document delays
//! no other and a stale compile stops early. A request about a document
//! whose analysis is due or running waits for that analysis only; the
//! others are answered at once. A change recompiles the document and the
//! open documents whose last analysis read it (its includers), nothing
//! else. A document over [`MAX_DOCUMENT_BYTES`] is not analyzed.

// `lsp_types::Uri` caches parsed parts in a `Cell`, but its `Hash` and
// `Eq` read only the URI's text, which never changes: a sound map key.
#![allow(clippy::mutable_key_type)]

use crate::analysis::{self, Analysis, CompletionKind};
use crate::config::{workspace_settings, ClientSettings};
use crate::text::{offset, path_to_uri, range, uri_to_path, LineIndex};
use crossbeam_channel::Sender;
use lsp_server::{Connection, ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types::{
    CompletionItem, CompletionItemKind, CompletionOptions, DiagnosticRelatedInformation,
    DiagnosticSeverity, DocumentSymbol, Documentation, Hover, HoverContents, InitializeParams,
    Location, MarkupContent, MarkupKind, OneOf, Position, PublishDiagnosticsParams, Range,
    ServerCapabilities, TextDocumentSyncCapability, TextDocumentSyncKind, Uri,
};
use salt_compiler::diag::{Diagnostic, Severity, Span};
use salt_compiler::model::{Decl, DeclKind};
use salt_compiler::preprocess::SearchPath;
use salt_compiler::CompileOptions;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How long after the last change a document is compiled (an editor sends
/// a change per keystroke).
pub const DEBOUNCE: Duration = Duration::from_millis(150);

/// The largest document the server analyzes: the compiler's limit on a
/// source file.
pub const MAX_DOCUMENT_BYTES: usize = salt_compiler::source::MAX_SOURCE_BYTES as usize;

/// Documents analyzed at once.
pub const MAX_COMPILES: usize = 2;

/// The longest one analysis may take before it stops with an error.
pub const ANALYSIS_TIME: Duration = Duration::from_secs(30);

/// How a session ended: LSP asks for exit code 0 after `shutdown` and 1
/// otherwise (an `exit` without it, or the client hanging up).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    AfterShutdown,
    WithoutShutdown,
}

/// Serves one client over stdin/stdout until it sends `exit` or hangs up.
pub fn run_stdio() -> Result<Exit, String> {
    let (connection, io_threads) = crate::transport::stdio();
    let exit = serve(connection);
    io_threads.join()?;
    Ok(exit)
}

/// Where the session is in LSP's lifecycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// Before `initialize`: requests are answered ServerNotInitialized.
    Starting,
    Running,
    /// After `shutdown`: requests are answered InvalidRequest.
    ShuttingDown,
}

/// Serves one client over `connection` (stdio, or an in-memory pair in
/// tests) until it sends `exit` or hangs up.
pub fn serve(connection: Connection) -> Exit {
    let (finished_tx, finished) = crossbeam_channel::unbounded();
    let mut server = Server {
        sender: connection.sender.clone(),
        client: ClientSettings::default(),
        docs: HashMap::new(),
        published: HashMap::new(),
        finished_tx,
        compiling: 0,
        phase: Phase::Starting,
    };
    let shut = |server: &Server| {
        if server.phase == Phase::ShuttingDown {
            Exit::AfterShutdown
        } else {
            Exit::WithoutShutdown
        }
    };
    loop {
        server.start_due();
        let timeout = match server.next_deadline() {
            Some(at) => crossbeam_channel::at(at),
            None => crossbeam_channel::never(),
        };
        crossbeam_channel::select! {
            recv(connection.receiver) -> m => match m {
                Ok(Message::Request(req)) => server.request(req),
                Ok(Message::Notification(n)) if n.method == "exit" => return shut(&server),
                Ok(Message::Notification(n)) => server.notification(n),
                Ok(Message::Response(_)) => {}
                Err(_) => return shut(&server),
            },
            recv(finished) -> f => {
                if let Ok(f) = f {
                    server.finished(f);
                }
            },
            recv(timeout) -> _ => {},
        }
    }
}

/// One open document.
struct Document {
    text: Arc<str>,
    version: i32,
    /// The last analysis of a text that parsed (queries use it while the
    /// user's text has a syntax error).
    index: Option<Analysis>,
    /// Changed (itself or a file it reads) and not analyzed since: due
    /// [`DEBOUNCE`] after this.
    changed_at: Option<Instant>,
    /// Bumped at every change: an analysis of an older generation is
    /// stale.
    generation: u64,
    /// The analysis running, and the flag that cancels it.
    running: Option<Arc<AtomicBool>>,
    /// The files its last analysis read (its includes).
    reads: HashSet<PathBuf>,
    /// Requests waiting for the analysis that is due or running.
    waiting: Vec<Request>,
}

impl Document {
    fn busy(&self) -> bool {
        self.changed_at.is_some() || self.running.is_some()
    }

    /// The text changed (or a file it reads did): the running analysis
    /// is stale, a new one is due.
    fn touch(&mut self, now: Instant) {
        self.generation += 1;
        self.changed_at = Some(now);
        if let Some(cancel) = &self.running {
            cancel.store(true, Ordering::Relaxed);
        }
    }
}

/// An analysis that ended, for the loop.
struct Finished {
    uri: Uri,
    generation: u64,
    version: i32,
    analysis: Analysis,
    config_error: Option<String>,
}

struct Server {
    sender: Sender<Message>,
    client: ClientSettings,
    docs: HashMap<Uri, Document>,
    /// For each open document, the files its last diagnostics went to
    /// (a file that no longer has any is sent an empty list).
    published: HashMap<Uri, HashSet<Uri>>,
    finished_tx: Sender<Finished>,
    /// Analyses running.
    compiling: usize,
    phase: Phase,
}

/// The name a document is compiled under: its path, or for a document
/// with no file (`untitled:...`) its URI, which names no folder.
fn compile_path(uri: &Uri) -> String {
    uri_to_path(uri).unwrap_or_else(|| uri.as_str().to_string())
}

impl Server {
    fn send(&self, message: Message) {
        // The client hanging up ends the loop at the next receive.
        let _ = self.sender.send(message);
    }

    fn next_deadline(&self) -> Option<Instant> {
        self.docs
            .values()
            .filter(|d| d.running.is_none())
            .filter_map(|d| d.changed_at)
            .min()
            .map(|t| t + DEBOUNCE)
    }

    /// Starts the analyses that are due, as many as may run.
    fn start_due(&mut self) {
        let now = Instant::now();
        let mut due: Vec<(Instant, Uri)> = self
            .docs
            .iter()
            .filter(|(_, d)| d.running.is_none())
            .filter_map(|(u, d)| d.changed_at.map(|t| (t, u.clone())))
            .filter(|(t, _)| *t + DEBOUNCE <= now)
            .collect();
        due.sort_by_key(|(t, _)| *t);
        for (_, uri) in due {
            if self.compiling >= MAX_COMPILES {
                return;
            }
            self.start(&uri);
        }
    }

    /// Starts analyzing `uri` on a thread of its own (or, for a document
    /// too large to analyze, publishes why at once).
    fn start(&mut self, uri: &Uri) {
        let path = compile_path(uri);
        let (mut opts, config_error) = self.compile_options(&path);
        let open: HashMap<PathBuf, Arc<str>> = self
            .docs
            .iter()
            .filter_map(|(u, d)| Some((PathBuf::from(uri_to_path(u)?), d.text.clone())))
            .collect();
        let Some(doc) = self.docs.get_mut(uri) else {
            return;
        };
        doc.changed_at = None;
        if doc.text.len() > MAX_DOCUMENT_BYTES {
            let message = format!(
                "this document is {} bytes, more than the {MAX_DOCUMENT_BYTES} Salt analyzes (the compiler's limit on a source file)",
                doc.text.len()
            );
            let version = doc.version;
            let waiting = std::mem::take(&mut doc.waiting);
            let d = lsp_types::Diagnostic {
                range: Range::default(),
                severity: Some(DiagnosticSeverity::ERROR),
                source: Some("salt".into()),
                message,
                ..lsp_types::Diagnostic::default()
            };
            self.publish(uri.clone(), vec![d], Some(version));
            for req in waiting {
                self.answer(req);
            }
            return;
        }
        let cancel = Arc::new(AtomicBool::new(false));
        doc.running = Some(cancel.clone());
        opts.lower.stop = salt_compiler::stop::Stop {
            deadline: Some(Instant::now() + ANALYSIS_TIME),
            cancel: Some(cancel),
        };
        let (text, version, generation) = (doc.text.clone(), doc.version, doc.generation);
        // Open documents stand in for their files, so an unsaved header is
        // what a shader including it sees. A document without a file
        // (`untitled:...`) has no folder: its includes come from the
        // include path only, not the server's working directory.
        let resolver = SearchPath {
            overlays: open,
            working_dir: uri_to_path(uri).is_some(),
            ..SearchPath::files(opts.include_dirs.clone())
        };
        let done = self.finished_tx.clone();
        let uri = uri.clone();
        self.compiling += 1;
        std::thread::spawn(move || {
            let analysis = analysis::analyze(&path, &text, &opts, &resolver);
            let _ = done.send(Finished {
                uri,
                generation,
                version,
                analysis,
                config_error,
            });
        });
    }

    /// An analysis ended: publish it unless the document changed since.
    fn finished(&mut self, f: Finished) {
        self.compiling -= 1;
        let Some(doc) = self.docs.get_mut(&f.uri) else {
            return;
        };
        doc.running = None;
        if doc.generation != f.generation {
            // Stale: the analysis of the new text is due.
            return;
        }
        doc.reads = f
            .analysis
            .sources
            .files()
            .map(|id| f.analysis.sources.name(id))
            .filter(|name| !name.starts_with('<'))
            .map(PathBuf::from)
            .collect();
        let uri = f.uri;
        let mut by_file: HashMap<Uri, Vec<lsp_types::Diagnostic>> = HashMap::new();
        by_file.insert(uri.clone(), Vec::new());
        if let Some(e) = f.config_error {
            by_file
                .entry(uri.clone())
                .or_default()
                .push(lsp_types::Diagnostic {
                    range: Range::default(),
                    severity: Some(DiagnosticSeverity::WARNING),
                    source: Some("salt".into()),
                    message: format!("{e} (compiling without it)"),
                    ..lsp_types::Diagnostic::default()
                });
        }
        let mut lines: HashMap<salt_compiler::diag::FileId, LineIndex> = HashMap::new();
        for d in &f.analysis.diagnostics {
            let (file_uri, lsp) = to_lsp(&f.analysis, d, &uri, &mut lines);
            by_file.entry(file_uri).or_default().push(lsp);
        }
        let files: HashSet<Uri> = by_file.keys().cloned().collect();
        for stale in self.published.get(&uri).into_iter().flatten() {
            if !files.contains(stale) {
                by_file.entry(stale.clone()).or_default();
            }
        }
        for (file, diags) in by_file {
            let v = (file == uri).then_some(f.version);
            self.publish(file, diags, v);
        }
        self.published.insert(uri.clone(), files);
        let doc = self.docs.get_mut(&uri).expect("checked above");
        if f.analysis.parsed || doc.index.is_none() {
            doc.index = Some(f.analysis);
        }
        for req in std::mem::take(&mut doc.waiting) {
            self.answer(req);
        }
    }

    fn notification(&mut self, n: Notification) {
        if self.phase == Phase::Starting {
            // Before `initialize` notifications are dropped (but `exit`).
            return;
        }
        match n.method.as_str() {
            "textDocument/didOpen" => {
                let Ok(p) =
                    serde_json::from_value::<lsp_types::DidOpenTextDocumentParams>(n.params)
                else {
                    return;
                };
                let doc = p.text_document;
                let now = Instant::now();
                let mut d = Document {
                    text: doc.text.into(),
                    version: doc.version,
                    index: None,
                    changed_at: None,
                    generation: 0,
                    running: None,
                    reads: HashSet::new(),
                    waiting: Vec::new(),
                };
                // Analyzed at once, not after the debounce.
                d.touch(now - DEBOUNCE);
                self.docs.insert(doc.uri.clone(), d);
                self.touch_readers(&doc.uri, now);
            }
            "textDocument/didChange" => {
                let Ok(p) =
                    serde_json::from_value::<lsp_types::DidChangeTextDocumentParams>(n.params)
                else {
                    return;
                };
                let uri = p.text_document.uri;
                // Full synchronization: the last change is the whole text.
                let (Some(doc), Some(change)) = (
                    self.docs.get_mut(&uri),
                    p.content_changes.into_iter().last(),
                ) else {
                    return;
                };
                doc.text = change.text.into();
                doc.version = p.text_document.version;
                let now = Instant::now();
                doc.touch(now);
                self.touch_readers(&uri, now);
            }
            "textDocument/didClose" => {
                let Ok(p) =
                    serde_json::from_value::<lsp_types::DidCloseTextDocumentParams>(n.params)
                else {
                    return;
                };
                let uri = p.text_document.uri;
                if let Some(mut doc) = self.docs.remove(&uri) {
                    if let Some(cancel) = &doc.running {
                        cancel.store(true, Ordering::Relaxed);
                    }
                    for req in std::mem::take(&mut doc.waiting) {
                        self.send(Message::Response(Response::new_ok(
                            req.id,
                            serde_json::Value::Null,
                        )));
                    }
                }
                for file in self.published.remove(&uri).unwrap_or_default() {
                    self.publish(file, Vec::new(), None);
                }
                // Its includers read the file on disk again.
                self.touch_readers(&uri, Instant::now());
            }
            "$/cancelRequest" => {
                let Ok(p) = serde_json::from_value::<lsp_types::CancelParams>(n.params) else {
                    return;
                };
                let id: RequestId = match p.id {
                    lsp_types::NumberOrString::Number(n) => n.into(),
                    lsp_types::NumberOrString::String(s) => s.into(),
                };
                let mut cancelled = Vec::new();
                for doc in self.docs.values_mut() {
                    doc.waiting.retain(|r| {
                        let keep = r.id != id;
                        if !keep {
                            cancelled.push(r.id.clone());
                        }
                        keep
                    });
                }
                for id in cancelled {
                    self.reply_error(id, ErrorCode::RequestCanceled, "cancelled".into());
                }
            }
            _ => {}
        }
    }

    /// The open documents whose last analysis read `uri`'s file are due
    /// again (they include it).
    fn touch_readers(&mut self, uri: &Uri, now: Instant) {
        let Some(path) = uri_to_path(uri).map(PathBuf::from) else {
            return;
        };
        for (u, d) in self.docs.iter_mut() {
            if u != uri && d.reads.contains(&path) {
                d.touch(now);
            }
        }
    }

    /// The settings for the document at `path`: its salt.toml, then the
    /// client's; with the error of an invalid salt.toml.
    fn compile_options(&self, path: &str) -> (CompileOptions, Option<String>) {
        let mut opts = CompileOptions::default();
        let mut config_error = None;
        match Path::new(path).parent().map(workspace_settings) {
            Some(Ok(Some((_, s)))) => {
                opts.include_dirs = s.include_dirs;
                opts.defines = s.defines;
            }
            Some(Err(e)) => config_error = Some(e),
            Some(Ok(None)) | None => {}
        }
        opts.include_dirs
            .extend(self.client.include_dirs.iter().cloned());
        opts.defines.extend(self.client.defines.iter().cloned());
        (opts, config_error)
    }

    fn publish(&self, uri: Uri, diagnostics: Vec<lsp_types::Diagnostic>, version: Option<i32>) {
        let params = PublishDiagnosticsParams {
            uri,
            diagnostics,
            version,
        };
        self.send(Message::Notification(Notification::new(
            "textDocument/publishDiagnostics".into(),
            params,
        )));
    }

    /// Answers `initialize`.
    fn initialize(&mut self, req: Request) {
        let init: InitializeParams = serde_json::from_value(req.params).unwrap_or_default();
        self.client = init
            .initialization_options
            .and_then(|o| serde_json::from_value::<ClientSettings>(o).ok())
            .unwrap_or_default();
        let capabilities = ServerCapabilities {
            text_document_sync: Some(TextDocumentSyncCapability::Kind(TextDocumentSyncKind::FULL)),
            hover_provider: Some(lsp_types::HoverProviderCapability::Simple(true)),
            definition_provider: Some(OneOf::Left(true)),
            document_symbol_provider: Some(OneOf::Left(true)),
            completion_provider: Some(CompletionOptions {
                trigger_characters: Some(vec!["\"".into()]),
                ..CompletionOptions::default()
            }),
            ..ServerCapabilities::default()
        };
        let result = serde_json::json!({
            "capabilities": capabilities,
            "serverInfo": { "name": "salt", "version": env!("CARGO_PKG_VERSION") },
        });
        self.phase = Phase::Running;
        self.send(Message::Response(Response::new_ok(req.id, result)));
    }

    /// A request, by where the session is: `initialize` first, nothing
    /// after `shutdown`, and a request about a document whose analysis is
    /// due waits for it.
    fn request(&mut self, req: Request) {
        match (self.phase, req.method.as_str()) {
            (Phase::Starting, "initialize") => self.initialize(req),
            (Phase::Starting, _) => self.reply_error(
                req.id,
                ErrorCode::ServerNotInitialized,
                "the first request must be `initialize`".into(),
            ),
            (Phase::ShuttingDown, method) => self.reply_error(
                req.id,
                ErrorCode::InvalidRequest,
                format!("`{method}` after `shutdown`: the server is shutting down"),
            ),
            (Phase::Running, "initialize") => self.reply_error(
                req.id,
                ErrorCode::InvalidRequest,
                "`initialize` was already answered".into(),
            ),
            (Phase::Running, "shutdown") => {
                self.phase = Phase::ShuttingDown;
                for doc in self.docs.values() {
                    if let Some(cancel) = &doc.running {
                        cancel.store(true, Ordering::Relaxed);
                    }
                }
                self.send(Message::Response(Response::new_ok(
                    req.id,
                    serde_json::Value::Null,
                )));
            }
            (Phase::Running, _) => {
                let doc = document_of(&req).and_then(|u| self.docs.get_mut(&u));
                match doc {
                    Some(doc) if doc.busy() => doc.waiting.push(req),
                    Some(_) | None => self.answer(req),
                }
            }
        }
    }

    /// Answers a request from the documents' last analyses.
    fn answer(&mut self, req: Request) {
        let id = req.id.clone();
        let result = match req.method.as_str() {
            "textDocument/hover" => {
                self.at_position(req, |s, uri, doc, off| s.hover(uri, doc, off))
            }
            "textDocument/definition" => {
                self.at_position(req, |s, uri, doc, off| s.definition(uri, doc, off))
            }
            "textDocument/completion" => {
                self.at_position(req, |s, uri, doc, off| s.completion(uri, doc, off))
            }
            "textDocument/documentSymbol" => {
                match serde_json::from_value::<lsp_types::DocumentSymbolParams>(req.params) {
                    Ok(p) => Ok(self.symbols(&p.text_document.uri)),
                    Err(e) => Err(e.to_string()),
                }
            }
            other => {
                self.reply_error(
                    id,
                    ErrorCode::MethodNotFound,
                    format!("unsupported: {other}"),
                );
                return;
            }
        };
        match result {
            Ok(value) => self.send(Message::Response(Response::new_ok(id, value))),
            Err(e) => self.reply_error(id, ErrorCode::InvalidParams, e),
        }
    }

    fn reply_error(&self, id: RequestId, code: ErrorCode, message: String) {
        self.send(Message::Response(Response::new_err(
            id,
            code as i32,
            message,
        )));
    }

    /// Decodes a request naming a document position, compiles the document
    /// first if it has changed, and answers with `f` (JSON `null` when the
    /// document is not open).
    fn at_position(
        &mut self,
        req: Request,
        f: impl FnOnce(&Self, &Uri, &Document, usize) -> serde_json::Value,
    ) -> Result<serde_json::Value, String> {
        let p: lsp_types::TextDocumentPositionParams = match req.method.as_str() {
            "textDocument/hover" => {
                serde_json::from_value::<lsp_types::HoverParams>(req.params)
                    .map_err(|e| e.to_string())?
                    .text_document_position_params
            }
            "textDocument/definition" => {
                serde_json::from_value::<lsp_types::GotoDefinitionParams>(req.params)
                    .map_err(|e| e.to_string())?
                    .text_document_position_params
            }
            _ => {
                serde_json::from_value::<lsp_types::CompletionParams>(req.params)
                    .map_err(|e| e.to_string())?
                    .text_document_position
            }
        };
        let uri = p.text_document.uri;
        let Some(doc) = self.docs.get(&uri) else {
            return Ok(serde_json::Value::Null);
        };
        let off = offset(&doc.text, p.position);
        Ok(f(self, &uri, doc, off))
    }

    fn hover(&self, _uri: &Uri, doc: &Document, off: usize) -> serde_json::Value {
        let Some((start, word)) = analysis::word_at(&doc.text, off) else {
            return serde_json::Value::Null;
        };
        let Some(index) = &doc.index else {
            return serde_json::Value::Null;
        };
        match analysis::hover(index, word, off as u32) {
            Some(markdown) => json(Hover {
                contents: HoverContents::Markup(MarkupContent {
                    kind: MarkupKind::Markdown,
                    value: markdown,
                }),
                range: Some(range(&doc.text, start, start + word.len())),
            }),
            None => serde_json::Value::Null,
        }
    }

    fn definition(&self, _uri: &Uri, doc: &Document, off: usize) -> serde_json::Value {
        let Some(index) = &doc.index else {
            return serde_json::Value::Null;
        };
        let word = analysis::word_at(&doc.text, off).map(|(_, w)| w);
        let Some((file, span)) = analysis::definition(index, word, off as u32) else {
            return serde_json::Value::Null;
        };
        if index.model.include_at(index.file, off as u32).is_some() {
            // A file URI names an absolute path; a header found relative to
            // the server's folder (a relative -I) is made absolute.
            let target = Path::new(&file)
                .canonicalize()
                .map(|p| p.display().to_string())
                .unwrap_or(file);
            return match path_to_uri(&target) {
                Some(u) => json(Location::new(u, Range::default())),
                None => serde_json::Value::Null,
            };
        }
        match location(index, &file, span) {
            Some(l) => json(l),
            None => serde_json::Value::Null,
        }
    }

    fn completion(&self, _uri: &Uri, doc: &Document, off: usize) -> serde_json::Value {
        let line_start = doc.text[..off].rfind('\n').map_or(0, |i| i + 1);
        let items: Vec<CompletionItem> =
            if analysis::noise_method_context(&doc.text[line_start..off]) {
                analysis::noise_methods()
                    .iter()
                    .map(|m| CompletionItem {
                        label: m.to_string(),
                        kind: Some(CompletionItemKind::ENUM_MEMBER),
                        detail: Some("noise method".into()),
                        ..CompletionItem::default()
                    })
                    .collect()
            } else {
                let Some(index) = &doc.index else {
                    return json(Vec::<CompletionItem>::new());
                };
                analysis::completions(index, off as u32)
                    .into_iter()
                    .map(|c| CompletionItem {
                        label: c.label,
                        kind: Some(match c.kind {
                            CompletionKind::Shader => CompletionItemKind::CLASS,
                            CompletionKind::Function | CompletionKind::Builtin => {
                                CompletionItemKind::FUNCTION
                            }
                            CompletionKind::Variable | CompletionKind::Global => {
                                CompletionItemKind::VARIABLE
                            }
                            CompletionKind::Macro => CompletionItemKind::CONSTANT,
                            CompletionKind::Method => CompletionItemKind::ENUM_MEMBER,
                        }),
                        detail: Some(c.detail),
                        documentation: (!c.documentation.is_empty())
                            .then_some(Documentation::String(c.documentation)),
                        ..CompletionItem::default()
                    })
                    .collect()
            };
        json(items)
    }

    fn symbols(&mut self, uri: &Uri) -> serde_json::Value {
        let Some(index) = self.docs.get(uri).and_then(|d| d.index.as_ref()) else {
            return serde_json::Value::Null;
        };
        let text = index.sources.text(index.file);
        let symbol = |s: &Decl, children: Option<Vec<DocumentSymbol>>| {
            let r = range(text, s.span.start as usize, s.span.end as usize);
            #[allow(deprecated)] // `deprecated` is a required field of the type.
            DocumentSymbol {
                name: s.name.clone(),
                detail: Some(s.detail.clone()),
                kind: match s.kind {
                    DeclKind::Shader(_) => lsp_types::SymbolKind::CLASS,
                    DeclKind::Function => lsp_types::SymbolKind::FUNCTION,
                    DeclKind::Param => lsp_types::SymbolKind::FIELD,
                    DeclKind::Local => lsp_types::SymbolKind::VARIABLE,
                },
                tags: None,
                deprecated: None,
                range: r,
                selection_range: r,
                children,
            }
        };
        let out: Vec<DocumentSymbol> = analysis::outline(index)
            .into_iter()
            .map(|(item, params)| {
                let children = params.into_iter().map(|p| symbol(p, None)).collect();
                symbol(item, Some(children))
            })
            .collect();
        json(out)
    }
}

fn json(v: impl serde::Serialize) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}

fn location(index: &Analysis, file: &str, span: Span) -> Option<Location> {
    let uri = path_to_uri(file)?;
    let text = index.sources.text(span.file);
    Some(Location::new(
        uri,
        range(text, span.start as usize, span.end as usize),
    ))
}

/// A compiler diagnostic as the protocol has it, and the document it
/// belongs to: its own file, or `doc` (at the start) for a diagnostic in a
/// file that has no path (the embedded stdlib).
fn to_lsp(
    index: &Analysis,
    d: &Diagnostic,
    doc: &Uri,
    lines: &mut HashMap<salt_compiler::diag::FileId, LineIndex>,
) -> (Uri, lsp_types::Diagnostic) {
    let name = index.sources.name(d.span.file);
    let real = !name.starts_with('<');
    let file_uri = if real {
        path_to_uri(name).unwrap_or_else(|| doc.clone())
    } else {
        doc.clone()
    };
    let text = index.sources.text(d.span.file);
    let r = if real {
        let at = lines
            .entry(d.span.file)
            .or_insert_with(|| LineIndex::new(text));
        at.range(text, d.span.start as usize, d.span.end as usize)
    } else {
        Range::new(Position::new(0, 0), Position::new(0, 0))
    };
    let mut message = d.message.clone();
    if !real {
        message = format!("{} (in {})", message, index.sources.location(d.span));
    }
    if !d.label.is_empty() && d.label != d.message {
        message.push_str(&format!("\n{}", d.label));
    }
    for n in &d.notes {
        message.push_str(&format!("\n{n}"));
    }
    let related: Vec<DiagnosticRelatedInformation> = d
        .secondary
        .iter()
        .filter_map(|(span, label)| {
            let file = index.sources.name(span.file);
            let location = location(index, file, *span)?;
            Some(DiagnosticRelatedInformation {
                location,
                message: label.clone(),
            })
        })
        .collect();
    (
        file_uri,
        lsp_types::Diagnostic {
            range: r,
            severity: Some(match d.severity {
                Severity::Error => DiagnosticSeverity::ERROR,
                Severity::Warning => DiagnosticSeverity::WARNING,
                Severity::Note => DiagnosticSeverity::INFORMATION,
            }),
            source: Some("salt".into()),
            message,
            related_information: (!related.is_empty()).then_some(related),
            ..lsp_types::Diagnostic::default()
        },
    )
}

/// The document a request is about, where its parameters name one.
fn document_of(req: &Request) -> Option<Uri> {
    let uri = req.params.get("textDocument")?.get("uri")?;
    serde_json::from_value(uri.clone()).ok()
}
