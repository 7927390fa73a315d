//! The protocol loop: documents open in the editor, their diagnostics
//! (published on open, and [`DEBOUNCE`] after the last change), and the
//! requests an editor sends (hover, definition, document symbols,
//! completion, shutdown).

// `lsp_types::Uri` caches parsed parts in a `Cell`, but its `Hash` and
// `Eq` read only the URI's text, which never changes: a sound map key.
#![allow(clippy::mutable_key_type)]

use crate::analysis::{self, Analysis, CompletionKind, SymbolKind};
use crate::config::{workspace_settings, ClientSettings};
use crate::text::{offset, path_to_uri, range, uri_to_path};
use lsp_server::{Connection, ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types::{
    CompletionItem, CompletionItemKind, CompletionOptions, DiagnosticRelatedInformation,
    DiagnosticSeverity, DocumentSymbol, Documentation, Hover, HoverContents, InitializeParams,
    Location, MarkupContent, MarkupKind, OneOf, Position, PublishDiagnosticsParams, Range,
    ServerCapabilities, TextDocumentSyncCapability, TextDocumentSyncKind, Uri,
};
use salt_compiler::diag::{Diagnostic, Severity, Span};
use salt_compiler::preprocess::{FsResolver, IncludeResolver};
use salt_compiler::source::SourceError;
use salt_compiler::CompileOptions;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How long after the last change a document is compiled (an editor sends
/// a change per keystroke).
pub const DEBOUNCE: Duration = Duration::from_millis(150);

/// Serves one client over stdin/stdout until it sends `exit`.
pub fn run_stdio() -> Result<(), String> {
    let (connection, io_threads) = Connection::stdio();
    serve(connection)?;
    io_threads
        .join()
        .map_err(|e| format!("error: language server I/O: {e}"))
}

/// Serves one client over `connection` (stdio, or an in-memory pair in
/// tests) until it sends `exit` or hangs up.
pub fn serve(connection: Connection) -> Result<(), String> {
    let protocol = |e: lsp_server::ProtocolError| format!("error: language server protocol: {e}");
    let (id, params) = connection.initialize_start().map_err(protocol)?;
    let init: InitializeParams = serde_json::from_value(params).unwrap_or_default();
    let client = init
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
    connection.initialize_finish(id, result).map_err(protocol)?;
    let mut server = Server {
        connection: &connection,
        client,
        docs: HashMap::new(),
        published: HashMap::new(),
    };
    loop {
        let message = match server.next_deadline() {
            Some(deadline) => {
                let wait = deadline.saturating_duration_since(Instant::now());
                match connection.receiver.recv_timeout(wait) {
                    Ok(m) => m,
                    Err(crossbeam_timeout) if crossbeam_timeout.is_timeout() => {
                        server.check_due();
                        continue;
                    }
                    Err(_) => return Ok(()),
                }
            }
            None => match connection.receiver.recv() {
                Ok(m) => m,
                Err(_) => return Ok(()),
            },
        };
        match message {
            Message::Request(req) => {
                if connection.handle_shutdown(&req).map_err(protocol)? {
                    return Ok(());
                }
                server.request(req);
            }
            Message::Notification(n) => {
                if n.method == "exit" {
                    return Ok(());
                }
                server.notification(n);
            }
            Message::Response(_) => {}
        }
    }
}

struct Document {
    text: String,
    version: i32,
    /// The last analysis of a text that parsed (queries use it while the
    /// user's text has a syntax error).
    index: Option<Analysis>,
    /// Changed and not yet compiled since.
    changed_at: Option<Instant>,
}

struct Server<'a> {
    connection: &'a Connection,
    client: ClientSettings,
    docs: HashMap<Uri, Document>,
    /// For each open document, the files its last diagnostics went to
    /// (a file that no longer has any is sent an empty list).
    published: HashMap<Uri, HashSet<Uri>>,
}

/// Open documents before the file system, so an unsaved header is what a
/// shader including it sees.
struct OverlayResolver<'a> {
    fs: FsResolver,
    open: HashMap<PathBuf, &'a str>,
}

impl IncludeResolver for OverlayResolver<'_> {
    fn resolve(
        &self,
        name: &str,
        including_dir: Option<&Path>,
    ) -> Result<(String, String), SourceError> {
        let dirs = including_dir
            .map(Path::to_path_buf)
            .into_iter()
            .chain(self.fs.include_dirs.iter().cloned());
        for d in dirs {
            let p = d.join(name);
            if let Some(text) = self.open.get(&p) {
                return Ok((p.display().to_string(), text.to_string()));
            }
            if p.symlink_metadata().is_ok() {
                break;
            }
        }
        self.fs.resolve(name, including_dir)
    }

    fn searched(&self, including_dir: Option<&Path>) -> Vec<String> {
        self.fs.searched(including_dir)
    }
}

impl Server<'_> {
    fn send(&self, message: Message) {
        // The client hanging up ends the loop at the next receive.
        let _ = self.connection.sender.send(message);
    }

    fn next_deadline(&self) -> Option<Instant> {
        self.docs
            .values()
            .filter_map(|d| d.changed_at)
            .min()
            .map(|t| t + DEBOUNCE)
    }

    fn check_due(&mut self) {
        let now = Instant::now();
        let due: Vec<Uri> = self
            .docs
            .iter()
            .filter(|(_, d)| d.changed_at.is_some_and(|t| t + DEBOUNCE <= now))
            .map(|(u, _)| u.clone())
            .collect();
        for uri in due {
            self.check(&uri);
        }
    }

    fn notification(&mut self, n: Notification) {
        match n.method.as_str() {
            "textDocument/didOpen" => {
                let Ok(p) =
                    serde_json::from_value::<lsp_types::DidOpenTextDocumentParams>(n.params)
                else {
                    return;
                };
                let doc = p.text_document;
                self.docs.insert(
                    doc.uri.clone(),
                    Document {
                        text: doc.text,
                        version: doc.version,
                        index: None,
                        changed_at: None,
                    },
                );
                self.check(&doc.uri);
                self.recheck_others(&doc.uri);
            }
            "textDocument/didChange" => {
                let Ok(p) =
                    serde_json::from_value::<lsp_types::DidChangeTextDocumentParams>(n.params)
                else {
                    return;
                };
                // Full synchronization: the last change is the whole text.
                if let (Some(doc), Some(change)) = (
                    self.docs.get_mut(&p.text_document.uri),
                    p.content_changes.into_iter().last(),
                ) {
                    doc.text = change.text;
                    doc.version = p.text_document.version;
                    doc.changed_at = Some(Instant::now());
                }
                // Shaders including this file see its new text too.
                let now = Instant::now();
                for d in self.docs.values_mut() {
                    d.changed_at.get_or_insert(now);
                }
            }
            "textDocument/didClose" => {
                let Ok(p) =
                    serde_json::from_value::<lsp_types::DidCloseTextDocumentParams>(n.params)
                else {
                    return;
                };
                let uri = p.text_document.uri;
                self.docs.remove(&uri);
                for file in self.published.remove(&uri).unwrap_or_default() {
                    self.publish(file, Vec::new(), None);
                }
            }
            _ => {}
        }
    }

    /// Other open documents may include the one just opened.
    fn recheck_others(&mut self, opened: &Uri) {
        let now = Instant::now();
        for (uri, d) in self.docs.iter_mut() {
            if uri != opened {
                d.changed_at.get_or_insert(now);
            }
        }
    }

    /// Compiles a document and publishes its diagnostics.
    fn check(&mut self, uri: &Uri) {
        let Some(doc) = self.docs.get(uri) else {
            return;
        };
        let path = uri_to_path(uri).unwrap_or_else(|| uri.as_str().to_string());
        let (opts, config_error) = self.compile_options(&path);
        let resolver = OverlayResolver {
            fs: FsResolver {
                include_dirs: opts.include_dirs.clone(),
            },
            open: self
                .docs
                .iter()
                .filter_map(|(u, d)| Some((PathBuf::from(uri_to_path(u)?), d.text.as_str())))
                .collect(),
        };
        let analysis = analysis::analyze(&path, &doc.text, &opts, &resolver);
        let version = doc.version;

        let mut by_file: HashMap<Uri, Vec<lsp_types::Diagnostic>> = HashMap::new();
        by_file.insert(uri.clone(), Vec::new());
        if let Some(e) = config_error {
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
        for d in &analysis.diagnostics {
            let (file_uri, lsp) = to_lsp(&analysis, d, uri);
            by_file.entry(file_uri).or_default().push(lsp);
        }
        let files: HashSet<Uri> = by_file.keys().cloned().collect();
        for stale in self.published.get(uri).into_iter().flatten() {
            if !files.contains(stale) {
                by_file.entry(stale.clone()).or_default();
            }
        }
        for (file, diags) in by_file {
            let v = (&file == uri).then_some(version);
            self.publish(file, diags, v);
        }
        self.published.insert(uri.clone(), files);

        let doc = self.docs.get_mut(uri).expect("checked above");
        doc.changed_at = None;
        if analysis.parsed || doc.index.is_none() {
            doc.index = Some(analysis);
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

    fn request(&mut self, req: Request) {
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
        if self.docs.get(&uri).is_some_and(|d| d.changed_at.is_some()) {
            self.check(&uri);
        }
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
        match index.hover(word, off as u32) {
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

    fn definition(&self, uri: &Uri, doc: &Document, off: usize) -> serde_json::Value {
        let path = uri_to_path(uri);
        let dir = path.as_deref().and_then(|p| Path::new(p).parent());
        let resolver = FsResolver {
            include_dirs: self
                .compile_options(path.as_deref().unwrap_or(""))
                .0
                .include_dirs,
        };
        if let Some(target) = analysis::include_target(&doc.text, off, dir, &resolver) {
            let target = Path::new(&target)
                .canonicalize()
                .map(|p| p.display().to_string())
                .unwrap_or(target);
            return match path_to_uri(&target) {
                Some(u) => json(Location::new(u, Range::default())),
                None => serde_json::Value::Null,
            };
        }
        let (Some((_, word)), Some(index)) = (analysis::word_at(&doc.text, off), &doc.index) else {
            return serde_json::Value::Null;
        };
        match index.definition(word, off as u32) {
            Some((file, span)) => match location(index, &file, span) {
                Some(l) => json(l),
                None => serde_json::Value::Null,
            },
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
                index
                    .completions(off as u32)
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
        if self.docs.get(uri).is_some_and(|d| d.changed_at.is_some()) {
            self.check(uri);
        }
        let Some(index) = self.docs.get(uri).and_then(|d| d.index.as_ref()) else {
            return serde_json::Value::Null;
        };
        let text = index.sources.text(index.file);
        let symbol = |s: &analysis::Symbol, children: Option<Vec<DocumentSymbol>>| {
            let r = range(text, s.span.start as usize, s.span.end as usize);
            #[allow(deprecated)] // `deprecated` is a required field of the type.
            DocumentSymbol {
                name: s.name.clone(),
                detail: Some(s.detail.clone()),
                kind: match s.kind {
                    SymbolKind::Shader(_) => lsp_types::SymbolKind::CLASS,
                    SymbolKind::Function => lsp_types::SymbolKind::FUNCTION,
                    SymbolKind::Param => lsp_types::SymbolKind::FIELD,
                    SymbolKind::Local => lsp_types::SymbolKind::VARIABLE,
                    SymbolKind::Macro => lsp_types::SymbolKind::CONSTANT,
                },
                tags: None,
                deprecated: None,
                range: r,
                selection_range: r,
                children,
            }
        };
        let out: Vec<DocumentSymbol> = index
            .outline()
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
fn to_lsp(index: &Analysis, d: &Diagnostic, doc: &Uri) -> (Uri, lsp_types::Diagnostic) {
    let name = index.sources.name(d.span.file);
    let real = !name.starts_with('<');
    let file_uri = if real {
        path_to_uri(name).unwrap_or_else(|| doc.clone())
    } else {
        doc.clone()
    };
    let text = index.sources.text(d.span.file);
    let r = if real {
        range(text, d.span.start as usize, d.span.end as usize)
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
