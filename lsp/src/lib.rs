//! salt-lsp: the language server behind `salt lsp`.
//!
//! [`analysis`] is the editor-independent part (compile a document with the
//! compiler's own front end, index its declarations, answer queries);
//! [`server`] speaks the Language Server Protocol over stdio with
//! `lsp-server` (rust-analyzer's synchronous transport: a compiler answers
//! in milliseconds, so an async runtime would add weight and no speed) and
//! `lsp-types`; [`config`] reads the `-I`/`-D` settings.

pub mod analysis;
pub mod config;
pub mod server;
mod text;

pub use server::run_stdio;
