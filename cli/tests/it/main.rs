//! The integration suites of `salt-cli`, one module per suite in one test
//! binary: the `salt` binary's verbs, exit codes and messages (`cli`),
//! the language server over stdio and in Neovim (`lsp`), the playground
//! in Chromium (`playground`), and the library's bench and stability
//! studies (`bench`, `stability`).

mod bench;
mod cli;
mod lsp;
mod playground;
mod stability;
