//! salt-runtime: everything that runs a compiled Salt kernel, and what an
//! application embeds. The embedding API ([`api`]), which backend shades
//! and the policy that picks it ([`backend`]), the typed kernel
//! interface ([`kernel`]: binding inputs, batched runs, GPU buffers), the
//! IR interpreter ([`interp`]), the debugger built on it ([`debug`]), the
//! wgpu backend ([`gpu`]), visibility ([`scene`]), RIB scenes ([`rib`])
//! and rendering to images ([`render`]). The `salt` command and its tools
//! are the `salt-cli` crate.

pub mod api;
pub mod backend;
pub mod cpu;
pub mod debug;
pub mod eval;
pub mod gpu;
pub mod info;
pub mod interp;
pub mod kernel;
pub use salt_compiler::linalg;
pub mod render;
pub mod rib;
pub mod scene;
pub mod texture;
