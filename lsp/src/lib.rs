//! salt-lsp: the language server behind `salt lsp`.
//!
//! [`analysis`] is the editor-independent part (compile a document with the
//! compiler's own front end, index its declarations, answer queries);
//! [`server`] speaks the Language Server Protocol with `lsp-server`'s
//! message types (synchronous, as rust-analyzer: each document's analysis
//! runs on a thread of its own, so an async runtime would add weight and
//! no speed) and `lsp-types`, over [`transport`]'s framing (which, unlike
//! `lsp-server`'s, survives malformed frames); [`config`] reads the
//! `-I`/`-D` settings.

pub mod analysis;
pub mod config;
pub mod server;
mod text;
pub mod transport;

pub use server::{run_stdio, Exit};
