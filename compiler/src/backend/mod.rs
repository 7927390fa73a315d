//! Backends written in the compiler: the WGSL writer (the interpreter,
//! the oracle, is in salt-runtime).

pub mod wgsl;
