//! The integration suites of `salt-cli`, one module per suite in one test
//! binary: the `salt` binary's verbs, exit codes and messages (`cli`),
//! the language server over stdio and in Neovim (`lsp`), the playground
//! in Chromium (`playground`), and the library's stability studies
//! (`stability`). The bench's test (`tests/bench.rs`) is a binary of its
//! own: it compares timings, which other suites running beside it in
//! one process would disturb.

mod cli;
mod lsp;
mod playground;
mod stability;
