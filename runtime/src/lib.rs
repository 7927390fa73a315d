//! salt-runtime: everything that runs a compiled Salt kernel. The
//! embedding API ([`api`]), the IR
//! interpreter ([`interp`]), the debugger built on it ([`debug`]), the
//! wgpu backend ([`gpu`]), the default scene and its ray caster
//! ([`scene`]), rendering to images ([`render`]), and the `salt` CLI
//! (`src/main.rs`).

pub mod api;
pub mod bench;
pub mod debug;
pub mod eval;
pub mod gpu;
pub mod interp;
pub mod kernel;
pub use salt_compiler::linalg;
pub mod plot;
pub mod render;
pub mod rib;
pub mod scene;
pub mod stability;
