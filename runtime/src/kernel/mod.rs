//! The typed kernel interface: how a kernel's inputs
//! ([`salt_compiler::ir::InputKind`]) get their values and how a kernel
//! runs over many points. One of each, used by the embedding API, the
//! renderer, `salt eval` and the debugger:
//! - [`bind`]: a [`Source`] of shading points (the renderer's hits, an
//!   application's [`crate::api::Points`], rows of numbers) gives each
//!   input its values; RSL's defaults for what a source lacks live there.
//! - [`run`]: batches over rayon on the interpreter, outputs as one
//!   structure-of-arrays buffer, the layout the GPU writes.
//! - [`pack`]: the inputs of all points in the GPU's buffer layout.
//! - [`strings`]: the strings a run builds (`format`/`concat` of strings
//!   chosen at run time), interned with the kernel's.
//! - [`options`]: what a CPU run is given ([`RunOptions`]: its backend,
//!   limits and side channels) and how it fails ([`RunError`]).

pub mod bind;
pub mod options;
pub mod pack;
pub mod run;
pub mod strings;

pub use bind::{bind, bind_all, BindError, Source, Values, WithParams};
pub use options::{RunError, RunOptions, MAX_MEMORY, MAX_TRACE_EVENTS};
pub use pack::pack;
pub use run::{run_batched, Run};
