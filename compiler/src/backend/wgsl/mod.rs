//! The WGSL backend: IR -> `naga::Module` -> validation -> WGSL text.
//!
//! `layout` says where inputs and outputs live in the buffers (the API
//! boundary embedders rely on), `module` declares the module's globals,
//! helper functions and entry point, `function` translates statements
//! and keeps naga's emission rules, `expr` translates each IR operation.
//!
//! The module has one compute entry point, `main`, over a batch of shading
//! points (one invocation per point), and one naga function per IR helper
//! function (the noise expansions, e.g. `salt_snoise_olano_3`).
//!
//! Binding layout (group 0), documented in the README for embedders:
//!
//! | binding | resource | contents |
//! |---|---|---|
//! | 0 | `var<uniform> info: SaltInfo` | `n` points, `row` invocations per dispatch row, `budget` loop iterations |
//! | 1 | `var<storage, read> inputs: array<f32>` | varying inputs, structure of arrays: component c of input i at `(base_i + c) * n + point` |
//! | 2 | `var<storage, read> uniforms: array<f32>` | uniform inputs (coordinate-system matrices, 16 floats each, row-major) |
//! | 3 | `var<storage, read_write> outputs: array<f32>` | outputs, structure of arrays like the inputs |
//! | 4 | `var<storage, read> point_ids: array<u32>` | per-point ids for `random()` (only when the kernel calls it: [`Layout::point_ids`]) |
//! | 5 | `var<storage, read_write> status: array<u32>` | per point: 0, 1 if a loop ran past the budget, [`FAIL_STATUS`] + k if the kernel's failure k ([`Kernel::failures`]) stopped it (only when a point can stop: [`Layout::status`]) |
//! | 6 + 2t, 7 + 2t | `texture_2d<f32>`, `sampler` | noise texture t (rgba32float: zconst, zgrad, wgrad) |
//! | 6 + 2T + i | `texture_2d<f32>` | image i of [`Layout::images`] (rgba32float, read with `textureLoad`; `ir::library` filters it) |
//! | 6 + 2T + I | `var<storage, read> salt_tables: array<u32>` | the constant tables, [`Layout::tables`] (only when the kernel has tables: [`Layout::table_binding`]) |
//!
//! [`Layout`] gives the offsets. Matrices follow RenderMan's row-vector
//! convention: WGSL column j holds row j, so `M_wgsl * v` is `v * M`.

mod expr;
mod function;
mod layout;

/// The status of a point stopped by a `Fail` statement: this plus the
/// failure's number in [`Kernel::failures`].
pub const FAIL_STATUS: u32 = 2;
mod module;

pub use layout::Layout;

use crate::ir::Kernel;
use module::ModuleBuilder;
use std::fmt;

/// Why a kernel cannot run on the GPU (yet), or an internal failure.
#[derive(Clone, Debug, PartialEq)]
pub enum GpuError {
    /// The kernel uses something the GPU backend does not implement.
    Unsupported(String),
    /// naga rejected the module: a bug in Salt; carries naga's message.
    Invalid(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::Unsupported(w) => write!(f, "the GPU backend does not support {w} yet"),
            GpuError::Invalid(m) => write!(
                f,
                "internal error: the generated module failed naga validation: {m}"
            ),
        }
    }
}

impl std::error::Error for GpuError {}

/// A validated module and its WGSL text.
pub struct GpuModule {
    pub module: naga::Module,
    pub info: naga::valid::ModuleInfo,
    pub wgsl: String,
    pub layout: Layout,
}

/// Where the constant tables (noise permutations and gradients) live.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TablePlacement {
    /// One read-only storage buffer bound once ([`Layout::tables`]): what
    /// GPUs want (a private array with an initializer is materialised per
    /// invocation, spilled to local memory). [`emit`]'s choice.
    #[default]
    Storage,
    /// `var<private>` arrays with initializers: faster on CPU Vulkan
    /// drivers (lavapipe compiles them to constant arrays), so the runtime
    /// uses them on a CPU adapter.
    Private,
}

/// Builds, validates and writes the module for a kernel (tables in a
/// storage buffer).
pub fn emit(k: &Kernel) -> Result<GpuModule, GpuError> {
    emit_with(k, TablePlacement::Storage)
}

/// [`emit`] with the tables where `placement` says.
pub fn emit_with(k: &Kernel, placement: TablePlacement) -> Result<GpuModule, GpuError> {
    let mut b = ModuleBuilder::new();
    let mut layout = Layout::of(k);
    if placement == TablePlacement::Private {
        layout.tables.clear();
        layout.table_offsets.clear();
        layout.table_binding = None;
    }
    b.declare_globals(k, &layout);
    b.collect_nonfinite(k);
    let mut functions = Vec::new();
    for f in k.functions() {
        let h = b.helper(f)?;
        functions.push(h);
    }
    b.entry(k, &layout, &functions)?;
    let mut validator = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    );
    let info = validator
        .validate(&b.m)
        .map_err(|e| GpuError::Invalid(format!("{:?}", e.into_inner())))?;
    let wgsl = naga::back::wgsl::write_string(&b.m, &info, naga::back::wgsl::WriterFlags::empty())
        .map_err(|e| GpuError::Invalid(e.to_string()))?;
    Ok(GpuModule {
        module: b.m,
        info,
        wgsl,
        layout,
    })
}
