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
mod shade;

/// The status of a point stopped by a `Fail` statement: this plus the
/// failure's number in [`Kernel::failures`].
pub const FAIL_STATUS: u32 = 2;
mod module;

pub use layout::{Layout, ParamsLayout};
pub use shade::input_field;

use crate::ir::Kernel;
use module::ModuleBuilder;
use std::fmt;

/// Why a kernel cannot run on the GPU (yet), or an internal failure.
#[derive(Clone, Debug, PartialEq)]
pub enum GpuError {
    /// The kernel uses something the GPU backend does not implement.
    Unsupported(String),
    /// The same, for an operation of the shader's source: where it is.
    UnsupportedAt {
        what: String,
        span: crate::diag::Span,
    },
    /// naga rejected the module: a bug in Salt; carries naga's message.
    Invalid(String),
    /// A function module's bindings cannot go where they were asked to.
    Binding(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::Unsupported(w) | GpuError::UnsupportedAt { what: w, .. } => {
                write!(f, "the GPU backend does not support {w} yet")
            }
            GpuError::Invalid(m) => write!(
                f,
                "internal error: the generated module failed naga validation: {m}"
            ),
            GpuError::Binding(m) => write!(f, "cannot bind the module as asked: {m}"),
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
    let layout = layout_with(k, placement);
    b.declare_globals(k, &layout);
    let functions = helpers(&mut b, k)?;
    b.entry(k, &layout, &functions)?;
    finish(b, layout, String::new())
}

/// The last binding number a function module's resources may take
/// (WebGPU's `maxBindingsPerBindGroup` is 1000).
pub const MAX_BINDING: u32 = 999;
/// The last bind group (the most any WebGPU adapter offers is 8).
pub const MAX_GROUP: u32 = 7;

/// How a function module is bound and bounded.
#[derive(Clone, Debug, PartialEq)]
pub struct ModuleOptions {
    /// The bind group of its noise textures, images and tables.
    pub group: u32,
    /// The binding of the first of them (the rest follow in the compute
    /// form's order: noise texture t and its sampler, the images, the
    /// tables).
    pub first_binding: u32,
    pub tables: TablePlacement,
    /// Loop iterations (all loops together) before a point stops with
    /// status 1.
    pub budget: u32,
    /// A `#define_import_path` line (naga_oil's, as Bevy imports modules).
    pub import_path: Option<String>,
    /// The values of the kernel's parameter inputs, by input name
    /// (`Lowered::param_inputs`): the header documents them as
    /// `SaltParams`' defaults.
    pub param_values: Vec<(String, Vec<f64>)>,
}

/// The kernel as a function module: `fn salt_shade(g: SaltInputs) ->
/// SaltOutputs` (see [`input_field`] for the fields), no entry point, no
/// buffers of Salt's own; its resources where `opts` puts them, listed
/// in a comment at the top of the text.
pub fn emit_module(k: &Kernel, opts: &ModuleOptions) -> Result<GpuModule, GpuError> {
    let layout = layout_with(k, opts.tables);
    let has_params = k
        .inputs()
        .iter()
        .any(|i| matches!(i.kind, crate::ir::InputKind::Param(_)));
    let count = 2 * layout.noise_textures
        + layout.images.len() as u32
        + u32::from(layout.table_binding.is_some())
        + u32::from(has_params);
    if u64::from(opts.first_binding) + u64::from(count) > u64::from(MAX_BINDING) + 1 {
        return Err(GpuError::Binding(format!(
            "its {count} resource(s) from binding {} pass {MAX_BINDING}, WebGPU's last binding",
            opts.first_binding
        )));
    }
    if opts.group > MAX_GROUP {
        return Err(GpuError::Binding(format!(
            "bind group {} (WebGPU devices have at most {} groups, 0 to {MAX_GROUP})",
            opts.group,
            MAX_GROUP + 1
        )));
    }
    let mut b = ModuleBuilder::new();
    b.resources_at = Some((opts.group, opts.first_binding));
    b.declare_resources(k, &layout);
    let functions = helpers(&mut b, k)?;
    b.shade_function(k, &functions, opts.budget, params_binding(&layout))?;
    let header = module_header(k, &layout, opts);
    let mut layout = layout;
    layout.params = params_layout(&b.m, opts.first_binding + params_binding(&layout) - 6);
    finish(b, layout, header)
}

/// The `SaltParams` struct's field offsets and size, where the module has one.
fn params_layout(m: &naga::Module, binding: u32) -> Option<ParamsLayout> {
    m.types.iter().find_map(|(_, t)| match (&t.name, &t.inner) {
        (Some(name), naga::TypeInner::Struct { members, span }) if name == "SaltParams" => {
            Some(ParamsLayout {
                binding,
                fields: members
                    .iter()
                    .map(|f| (f.name.clone().unwrap_or_default(), f.offset))
                    .collect(),
                size: *span,
            })
        }
        _ => None,
    })
}

/// The compute-form number of a function module's `salt_params` binding:
/// after its other resources.
fn params_binding(layout: &Layout) -> u32 {
    layout.image_binding + layout.images.len() as u32 + u32::from(layout.table_binding.is_some())
}

/// The comment (and import path) a function module's text starts with:
/// the contract its caller programs against.
fn module_header(k: &Kernel, layout: &Layout, opts: &ModuleOptions) -> String {
    let mut h = String::new();
    if let Some(path) = &opts.import_path {
        h.push_str(&format!("#define_import_path {path}\n\n"));
    }
    h.push_str("// Salt function module: `fn salt_shade(g: SaltInputs) -> SaltOutputs`.\n");
    h.push_str("// SaltInputs (RenderMan's names; matrices row-major as WGSL columns):\n");
    let is_param = |i: &&crate::ir::Input| matches!(i.kind, crate::ir::InputKind::Param(_));
    for i in k.inputs().iter().filter(|i| !is_param(i)) {
        h.push_str(&format!(
            "//   {}: {}\n",
            input_field(&i.kind),
            wgsl_type(i.ty)
        ));
    }
    if k.uses_point_ids() {
        h.push_str("//   point_id: u32 (seeds random(); distinct per point)\n");
    }
    if k.inputs().is_empty() && !k.uses_point_ids() {
        h.push_str("//   unused: u32 (the kernel reads nothing; WGSL has no empty structs)\n");
    }
    h.push_str("// SaltOutputs:\n");
    for o in k.outputs() {
        h.push_str(&format!("//   {}: {}\n", o.name, wgsl_type(o.ty)));
    }
    if k.can_stop() {
        h.push_str(&format!(
            "//   status: u32 (0; 1 past {} loop iterations; {FAIL_STATUS} + k at failure k)\n",
            opts.budget
        ));
    }
    let at = |b: u32| opts.first_binding + b - 6;
    let mut bound = Vec::new();
    for (t, nt) in k.noise_textures().iter().enumerate() {
        let t = t as u32;
        let sampler = if k.samples_noise_texture(t) {
            format!(
                ", @binding({}) noise_sampler{t}: a repeating linear sampler",
                at(7 + 2 * t)
            )
        } else {
            format!(
                " (read texel by texel: binding {} is left free)",
                at(7 + 2 * t)
            )
        };
        bound.push(format!(
            "//   @binding({}) noise_texture{t}: texture_2d<f32> (rgba32float), Olano's texture of {} texels per lattice unit (salt_compiler::noise::reference::texture){sampler}",
            at(6 + 2 * t),
            nt.texels_per_unit,
        ));
    }
    for (i, file) in layout.images.iter().enumerate() {
        bound.push(format!(
            "//   @binding({}) image{i}: texture_2d<f32> (rgba32float) of \"{}\"",
            at(layout.image_binding + i as u32),
            k.strings()[*file as usize]
        ));
    }
    if let Some(b) = layout.table_binding {
        bound.push(format!(
            "//   @binding({}) salt_tables: array<u32>, a read-only storage buffer of these {} words:",
            at(b),
            layout.tables.len()
        ));
        for row in layout.tables.chunks(12) {
            let words: Vec<String> = row.iter().map(|w| format!("{w:#010x}")).collect();
            bound.push(format!("//     {}", words.join(" ")));
        }
    }
    let params: Vec<&crate::ir::Input> = k.inputs().iter().filter(is_param).collect();
    if !params.is_empty() {
        bound.push(format!(
            "//   @binding({}) salt_params: a uniform buffer of struct SaltParams, the shader's parameters (default values):",
            at(params_binding(layout))
        ));
        for i in params {
            let name = i.kind.name();
            let value = match opts.param_values.iter().find(|(n, _)| *n == name) {
                Some((_, v)) => {
                    let parts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
                    format!(" = {}", parts.join(", "))
                }
                None => String::new(),
            };
            bound.push(format!(
                "//     {}: {}{value}",
                input_field(&i.kind),
                wgsl_type(i.ty)
            ));
        }
    }
    if bound.is_empty() {
        h.push_str("// Resources: none.\n");
    } else {
        h.push_str(&format!("// Resources, @group({}):\n", opts.group));
        for line in bound {
            h.push_str(&line);
            h.push('\n');
        }
    }
    h.push('\n');
    h
}

/// How WGSL spells an input's or output's type.
fn wgsl_type(ty: crate::ir::Ty) -> &'static str {
    use crate::ir::Ty;
    match ty {
        Ty::Float => "f32",
        Ty::Vec3 => "vec3<f32>",
        Ty::Mat4 => "mat4x4<f32>",
        Ty::Int | Ty::Str => "i32",
        Ty::Bool => "bool",
    }
}

fn layout_with(k: &Kernel, placement: TablePlacement) -> Layout {
    let mut layout = Layout::of(k);
    if placement == TablePlacement::Private {
        layout.tables.clear();
        layout.table_offsets.clear();
        layout.table_binding = None;
    }
    layout
}

/// One naga function per IR helper.
fn helpers(
    b: &mut ModuleBuilder,
    k: &Kernel,
) -> Result<Vec<naga::Handle<naga::Function>>, GpuError> {
    b.collect_nonfinite(k);
    k.functions().iter().map(|f| b.helper(f)).collect()
}

/// Validates the module and writes its WGSL after `header`.
fn finish(b: ModuleBuilder, layout: Layout, header: String) -> Result<GpuModule, GpuError> {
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
        wgsl: header + &wgsl,
        layout,
    })
}
