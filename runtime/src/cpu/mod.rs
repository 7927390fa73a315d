//! The native CPU backend: a validated kernel compiled with Cranelift
//! into machine code that shades a batch of points, bit for bit as the
//! interpreter does (f32 mode).
//!
//! - [`codegen`] turns each kernel body into a Cranelift function
//!   (structured control flow onto blocks, locals onto SSA variables,
//!   every operation as `ir::scalar` defines it).
//! - [`externs`] are the Rust functions the code calls: the elementary
//!   functions (the interpreter's own, so results match bit for bit),
//!   noise textures, image files, the deadline.
//! - [`CpuKernel::run`] runs one batch: a [`Frame`] points the code at the
//!   inputs, outputs and point ids; four points run at once in SIMD lanes
//!   with lane masks ([`Lanes::Four`]), or one at a time, scalar
//!   ([`Lanes::One`], which `salt bench --scenes` times beside it).
//! - [`compiled`] caches compiled kernels, found by comparing kernels
//!   structurally (as the GPU caches pipelines by their WGSL).
//!
//! Differences from the interpreter, by design: the loop budget
//! ([`RunOptions::max_loop_iterations`]) counts the iterations of four
//! points together (one point's, scalar; the interpreter counts a batch
//! of 1024), so a loop the CPU backend stops the interpreter stops too;
//! the deadline is checked every 16384 iterations; `printf` and traces run on the interpreter (see
//! `kernel::run`), and so do kernels whose local arrays would take more
//! than [`MAX_ARRAY_BYTES`] of the native stack ([`fits_stack`]: the code
//! keeps arrays in its stack frame, and a thread's stack is 2 MiB).

mod codegen;
mod externs;

pub use codegen::CompileError;

use crate::interp::InputData;
use crate::kernel::{RunError, RunOptions};
use crate::texture::Texture;
pub use codegen::Lanes;
use codegen::{Site, Unit, STATUS_DEADLINE, STATUS_FIRST_SITE};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_jit::{JITBuilder, JITModule};
use salt_compiler::ir::{Kernel, MathFn};
use salt_compiler::noise::reference::OlanoTexture;
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

/// One input of the batch as the code reads it: component c of point i
/// is `ptr[c * component_stride + i * lane_stride]`.
#[repr(C)]
struct InputSlot {
    ptr: *const f32,
    component_stride: u64,
    lane_stride: u64,
}

/// What the compiled code reads and writes for one batch.
#[repr(C)]
struct Frame {
    inputs: *const InputSlot,
    /// One row per output component (component c of output o is row
    /// `first_o + c`), point i at `rows[r][i]`.
    outputs: *const *mut f32,
    point_ids: *const u32,
    n: u64,
    env: *const Env,
    /// Loop iterations of the current point (all loops together).
    iterations: u64,
    budget: u64,
    /// The ray scene's words (at least one), read in place by
    /// `SceneWords`.
    rays: *const f32,
    rays_len: u64,
}

/// Byte offsets of the frame's fields, for the code generator.
mod frame {
    use super::{Frame, InputSlot};
    use std::mem::{offset_of, size_of};
    pub const INPUTS: i32 = offset_of!(Frame, inputs) as i32;
    pub const OUTPUTS: i32 = offset_of!(Frame, outputs) as i32;
    pub const POINT_IDS: i32 = offset_of!(Frame, point_ids) as i32;
    pub const N: i32 = offset_of!(Frame, n) as i32;
    pub const ENV: i32 = offset_of!(Frame, env) as i32;
    pub const ITERATIONS: i32 = offset_of!(Frame, iterations) as i32;
    pub const BUDGET: i32 = offset_of!(Frame, budget) as i32;
    pub const RAYS: i32 = offset_of!(Frame, rays) as i32;
    pub const RAYS_LEN: i32 = offset_of!(Frame, rays_len) as i32;
    pub const INPUT_SLOT_BYTES: usize = size_of::<InputSlot>();
    pub const SLOT_PTR: i32 = offset_of!(InputSlot, ptr) as i32;
    pub const SLOT_COMPONENT_STRIDE: i32 = offset_of!(InputSlot, component_stride) as i32;
    pub const SLOT_LANE_STRIDE: i32 = offset_of!(InputSlot, lane_stride) as i32;
}

/// What the runtime functions of one run need.
struct Env {
    noise_textures: Vec<Arc<OlanoTexture>>,
    /// By the kernel's image slot.
    images: Vec<Arc<Texture>>,
    quantize: bool,
    deadline: Option<Instant>,
    /// The kernel's `format` calls by slot, and the strings they build.
    formats: Arc<[codegen::FormatCall]>,
    strings: crate::kernel::strings::RunStrings,
    /// 1 + the slot of the first `format` past the run's string limit.
    strings_overflow: std::sync::atomic::AtomicU32,
    /// What rays cast from shaders meet (the frame points at its words).
    rays: crate::scene::rays::RayScene,
}

/// The values of one input for [`CpuKernel::run_views`], as
/// [`InputData`] holds them: `width * n` (component-major) or `width`.
#[derive(Clone, Copy)]
pub enum InputView<'a> {
    Varying(&'a [f32]),
    Uniform(&'a [f32]),
}

impl<'a> InputView<'a> {
    /// The view of bound input values.
    pub fn of(data: &'a InputData<f32>) -> InputView<'a> {
        match data {
            InputData::Varying(v) => InputView::Varying(v),
            InputData::Uniform(v) => InputView::Uniform(v),
        }
    }
}

/// A kernel compiled to native code.
pub struct CpuKernel {
    lanes: Lanes,
    /// Owns the code; freed on drop.
    module: Option<JITModule>,
    entry: unsafe extern "C" fn(*mut Frame) -> u32,
    sites: Vec<Site>,
    /// Read by the code at fixed addresses.
    _tables: Vec<Box<[u32]>>,
    image_names: Vec<String>,
    formats: Arc<[codegen::FormatCall]>,
    /// The kernel's strings, which built strings are interned with.
    strings: Vec<String>,
    noise_textures: Vec<u32>,
    input_widths: Vec<usize>,
    input_names: Vec<String>,
    output_widths: Vec<usize>,
    /// How long IR to machine code took.
    pub compile_time: Duration,
}

// SAFETY: after `finalize_definitions` the module's code and the tables
// are never written again; running the code reads them and writes only
// the frame and buffers of its own call, so sharing across threads is
// sound.
unsafe impl Send for CpuKernel {}
unsafe impl Sync for CpuKernel {}

impl Drop for CpuKernel {
    fn drop(&mut self) {
        if let Some(m) = self.module.take() {
            // SAFETY: no code of this module can run any more: `entry` is
            // reachable only through `self`, which is being dropped.
            unsafe { m.free_memory() };
        }
    }
}

fn host_module() -> Result<JITModule, CompileError> {
    let cerr = |e: &dyn std::fmt::Display| CompileError(e.to_string());
    let mut flags = settings::builder();
    flags.set("opt_level", "speed").map_err(|e| cerr(&e))?;
    flags
        .set("use_colocated_libcalls", "false")
        .map_err(|e| cerr(&e))?;
    flags.set("is_pic", "false").map_err(|e| cerr(&e))?;
    let isa = cranelift_native::builder()
        .map_err(|e| cerr(&e))?
        .finish(settings::Flags::new(flags))
        .map_err(|e| cerr(&e))?;
    let mut b = JITBuilder::with_isa(isa, cranelift_module::default_libcall_names());
    for f in MathFn::ALL {
        if let Some(e) = externs::math_extern(f) {
            b.symbol(e.name, e.address());
        }
    }
    for (name, ptr) in externs::runtime_symbols() {
        b.symbol(name, ptr);
    }
    Ok(JITModule::new(b))
}

impl CpuKernel {
    /// Compiles a validated kernel, four points per pass.
    pub fn compile(k: &Kernel) -> Result<CpuKernel, CompileError> {
        CpuKernel::compile_with(k, Lanes::Four, Isa::host())
    }

    /// Compiles a validated kernel with `lanes` points per pass (the
    /// bench compares them; runs use four).
    pub fn compile_with(k: &Kernel, lanes: Lanes, isa: Isa) -> Result<CpuKernel, CompileError> {
        let start = Instant::now();
        let mut unit = Unit::new(host_module()?, isa);
        let id = codegen::compile_kernel(&mut unit, k, lanes)?;
        unit.module
            .finalize_definitions()
            .map_err(|e| CompileError(e.to_string()))?;
        let code = unit.module.get_finalized_function(id);
        // SAFETY: `id` was compiled with the signature `fn(*mut Frame) ->
        // u32` (codegen::compile_kernel).
        let entry = unsafe {
            std::mem::transmute::<*const u8, unsafe extern "C" fn(*mut Frame) -> u32>(code)
        };
        Ok(CpuKernel {
            lanes,
            module: Some(unit.module),
            entry,
            sites: unit.sites,
            _tables: unit.tables,
            image_names: unit.image_names,
            formats: unit.formats.into(),
            strings: k.strings().to_vec(),
            noise_textures: k
                .noise_textures()
                .iter()
                .map(|t| t.texels_per_unit)
                .collect(),
            input_widths: k.inputs().iter().map(|i| i.ty.width()).collect(),
            input_names: k.inputs().iter().map(|i| i.name()).collect(),
            output_widths: k.outputs().iter().map(|o| o.ty.width()).collect(),
            compile_time: start.elapsed(),
        })
    }

    /// Whether the code shades four points at once (SIMD), or one.
    pub fn is_vectorized(&self) -> bool {
        self.lanes == Lanes::Four
    }

    /// Components of all outputs together.
    pub fn output_components(&self) -> usize {
        self.output_widths.iter().sum()
    }

    /// Runs `n` points: `inputs` in `Kernel::inputs` order (as the
    /// interpreter takes them), `point_ids` one per point. Returns every
    /// output, structure of arrays: component c of output o at point i is
    /// `[(first_o + c) * n + i]`, `first_o` the components before o.
    pub fn run(
        &self,
        inputs: &[InputData<f32>],
        point_ids: &[u32],
        n: usize,
        opts: &RunOptions,
    ) -> Result<Vec<f32>, RunError> {
        let views: Vec<InputView> = inputs.iter().map(InputView::of).collect();
        self.run_views(&views, point_ids, n, opts)
    }

    /// [`CpuKernel::run`] on borrowed inputs (what a caller holding its
    /// points as structure-of-arrays slices passes without copying).
    pub fn run_views(
        &self,
        inputs: &[InputView],
        point_ids: &[u32],
        n: usize,
        opts: &RunOptions,
    ) -> Result<Vec<f32>, RunError> {
        let mut out = vec![0f32; self.output_components() * n];
        let mut rows: Vec<&mut [f32]> = out.chunks_mut(n.max(1)).collect();
        self.run_into(inputs, point_ids, n, opts, &mut rows)?;
        Ok(out)
    }

    /// [`CpuKernel::run_views`] writing each output component's values
    /// of the `n` points into its row of `rows` (in output order, each
    /// at least `n` long), as a caller filling one buffer for many
    /// batches passes the batch's part of every row.
    pub fn run_into(
        &self,
        inputs: &[InputView],
        point_ids: &[u32],
        n: usize,
        opts: &RunOptions,
        rows: &mut [&mut [f32]],
    ) -> Result<(), RunError> {
        if n == 0 {
            return Ok(());
        }
        if rows.len() != self.output_components() || rows.iter().any(|r| r.len() < n) {
            return Err(RunError::Internal(format!(
                "{} output rows for {} components of {n} points",
                rows.len(),
                self.output_components()
            )));
        }
        if opts.deadline.is_some_and(|d| Instant::now() > d) {
            return Err(RunError::TimeLimit);
        }
        if point_ids.len() < n {
            return Err(RunError::Internal(format!(
                "{} point ids for {n} points",
                point_ids.len()
            )));
        }
        if self.lanes == Lanes::Four {
            return self.run_four(inputs, point_ids, n, opts, rows);
        }
        self.run_slots(inputs, point_ids, n, opts, rows)
    }

    /// Runs the code on the frame of these inputs (for four-lane code,
    /// every input varying or [`SlotData::Quad`], and `n` a multiple of
    /// 4), writing `rows` (checked by the caller: one per output
    /// component, `n` long).
    fn run_slots<'a>(
        &self,
        inputs: &[impl Into<SlotData<'a>> + Copy],
        point_ids: &[u32],
        n: usize,
        opts: &RunOptions,
        rows: &mut [&mut [f32]],
    ) -> Result<(), RunError> {
        let mut slots = Vec::with_capacity(self.input_widths.len());
        for (i, w) in self.input_widths.iter().enumerate() {
            let Some(data) = inputs.get(i) else {
                return Err(RunError::MissingInput(self.input_names[i].clone()));
            };
            let (v, need, slot) = match (*data).into() {
                SlotData::View(InputView::Varying(v)) => (v, w * n, (n as u64, 1)),
                SlotData::View(InputView::Uniform(v)) => (v, *w, (1, 0)),
                SlotData::Quad(v) => (v, 4 * w, (4, 0)),
            };
            if v.len() < need {
                return Err(RunError::Internal(format!(
                    "input `{}` has {} values, not {need}",
                    self.input_names[i],
                    v.len()
                )));
            }
            slots.push(InputSlot {
                ptr: v.as_ptr(),
                component_stride: slot.0,
                lane_stride: slot.1,
            });
        }
        let env = Env {
            noise_textures: self
                .noise_textures
                .iter()
                .map(|t| salt_compiler::noise::reference::texture(*t))
                .collect(),
            images: self
                .image_names
                .iter()
                .map(|name| opts.textures.get(name))
                .collect(),
            quantize: opts.quantize_filter_weights,
            deadline: opts.deadline,
            rays: opts.rays.clone(),
            formats: self.formats.clone(),
            strings: if self.formats.is_empty() {
                Default::default()
            } else {
                crate::kernel::strings::RunStrings::new(&self.strings)
            },
            strings_overflow: Default::default(),
        };
        let row_ptrs: Vec<*mut f32> = rows.iter_mut().map(|r| r.as_mut_ptr()).collect();
        let mut frame = Frame {
            inputs: slots.as_ptr(),
            outputs: row_ptrs.as_ptr(),
            point_ids: point_ids.as_ptr(),
            n: n as u64,
            env: &env,
            iterations: 0,
            budget: opts.max_loop_iterations,
            rays: env.rays.words().as_ptr(),
            rays_len: env.rays.words().len() as u64,
        };
        // SAFETY: the frame points at live buffers of the sizes the code
        // reads and writes (checked above: every input has its values;
        // checked by the callers: a row of at least `n` values per output
        // component), for the whole call.
        let status = unsafe { (self.entry)(&mut frame) };
        let overflow = env
            .strings_overflow
            .load(std::sync::atomic::Ordering::Relaxed);
        if overflow > 0 {
            let span = self.formats[overflow as usize - 1].span;
            return Err(crate::kernel::strings::too_many(span));
        }
        match status {
            0 => Ok(()),
            STATUS_DEADLINE => Err(RunError::TimeLimit),
            s => match self.sites.get((s - STATUS_FIRST_SITE) as usize) {
                Some(Site::Loop(span)) => Err(RunError::EndlessLoop {
                    span: *span,
                    limit: opts.max_loop_iterations,
                }),
                Some(Site::Fail { span, message }) => Err(RunError::Failed {
                    span: *span,
                    message: message.clone(),
                }),
                None => Err(RunError::Internal(format!("unknown status {s}"))),
            },
        }
    }
}

impl CpuKernel {
    /// Four-lane code reads four consecutive points of every input: the
    /// varying inputs as buffers of a multiple of 4 points (the last
    /// point repeated into the padding), each uniform value four times
    /// (read in place for every point, [`SlotData::Quad`]), the outputs of
    /// the padding dropped.
    fn run_four(
        &self,
        inputs: &[InputView],
        point_ids: &[u32],
        n: usize,
        opts: &RunOptions,
        rows: &mut [&mut [f32]],
    ) -> Result<(), RunError> {
        let padded = n.div_ceil(4) * 4;
        if padded == n && inputs.iter().all(|i| matches!(i, InputView::Varying(_))) {
            return self.run_slots(inputs, point_ids, n, opts, rows);
        }
        // Only what four-lane code cannot read in place is copied.
        let mut buffers: Vec<Option<Vec<f32>>> = Vec::with_capacity(inputs.len());
        for (i, w) in self.input_widths.iter().enumerate() {
            let Some(data) = inputs.get(i) else {
                return Err(RunError::MissingInput(self.input_names[i].clone()));
            };
            let short = || RunError::Internal(format!("input `{}` is short", self.input_names[i]));
            let buffer = match *data {
                InputView::Varying(_) if padded == n => None,
                InputView::Varying(v) => {
                    let v = v.get(..w * n).ok_or_else(short)?;
                    let mut b = vec![0f32; w * padded];
                    for (dst, src) in b.chunks_exact_mut(padded).zip(v.chunks_exact(n)) {
                        dst[..n].copy_from_slice(src);
                        dst[n..].fill(src[n - 1]);
                    }
                    Some(b)
                }
                InputView::Uniform(v) => {
                    let v = v.get(..*w).ok_or_else(short)?;
                    Some(v.iter().flat_map(|x| [*x; 4]).collect())
                }
            };
            buffers.push(buffer);
        }
        let slots: Vec<SlotData> = buffers
            .iter()
            .zip(inputs)
            .map(|(b, data)| match (b, data) {
                (Some(b), InputView::Uniform(_)) => SlotData::Quad(b),
                (Some(b), InputView::Varying(_)) => SlotData::View(InputView::Varying(b)),
                (None, _) => SlotData::View(*data),
            })
            .collect();
        if padded == n {
            return self.run_slots(&slots, point_ids, n, opts, rows);
        }
        let ids: Vec<u32> = (0..padded).map(|p| point_ids[p.min(n - 1)]).collect();
        let mut out = vec![0f32; rows.len() * padded];
        let mut padded_rows: Vec<&mut [f32]> = out.chunks_mut(padded).collect();
        self.run_slots(&slots, &ids, padded, opts, &mut padded_rows)?;
        for (row, full) in rows.iter_mut().zip(&padded_rows) {
            row[..n].copy_from_slice(&full[..n]);
        }
        Ok(())
    }
}

/// An input as [`CpuKernel::run_slots`] hands it to the code.
#[derive(Clone, Copy)]
enum SlotData<'a> {
    View(InputView<'a>),
    /// A uniform value's components, each four times: four-lane code
    /// loads a component's four copies at every point (component stride
    /// 4, lane stride 0).
    Quad(&'a [f32]),
}

impl<'a> From<InputView<'a>> for SlotData<'a> {
    fn from(v: InputView<'a>) -> SlotData<'a> {
        SlotData::View(v)
    }
}

/// Which instructions the generated code may use beyond Cranelift's
/// portable ones. Each x86-64 instruction Salt emits (`blendvps` for a
/// select on a sign, `cvttps2dq` for conversions and per-lane shifts) has
/// a portable path beside it, which other hosts take and which the
/// suites run on x86-64 too, so both are tested.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    X86,
    Portable,
}

impl Isa {
    /// This host's: [`Isa::X86`] on x86-64, [`Isa::Portable`] elsewhere.
    pub fn host() -> Isa {
        if cfg!(target_arch = "x86_64") {
            Isa::X86
        } else {
            Isa::Portable
        }
    }
}

/// Compiled kernels kept at most (the least recently compiled go first).
const CACHE_SIZE: usize = 64;

/// The most bytes of local arrays a kernel keeps in its native stack
/// frame (four lanes of each element): an eighth of the 2 MiB a thread
/// has (rayon's workers included).
pub const MAX_ARRAY_BYTES: u64 = 256 << 10;

/// Whether `k`'s local arrays fit the native stack frame (four lanes of
/// each element) within [`MAX_ARRAY_BYTES`]; the interpreter runs a
/// kernel that does not, with the same results.
pub fn fits_stack(k: &Kernel) -> bool {
    let bytes: u64 = k
        .locals()
        .iter()
        .filter_map(|(_, l)| l.len.map(|n| u64::from(n) * l.ty.width() as u64 * 16))
        .sum();
    bytes <= MAX_ARRAY_BYTES
}

/// `k` compiled for `lanes`, from the cache when the same IR (spans
/// included, `Kernel`'s structural identity) was compiled so before. A
/// lookup compares kernels, which costs far less than printing one as a
/// key (0.02-0.12 ms for each of spots' kernels, on every shade).
pub fn compiled(k: &Kernel, lanes: Lanes) -> Result<Arc<CpuKernel>, CompileError> {
    compiled_for(k, lanes, Isa::host())
}

/// [`compiled`] for the instructions of `isa`.
pub fn compiled_for(k: &Kernel, lanes: Lanes, isa: Isa) -> Result<Arc<CpuKernel>, CompileError> {
    /// Oldest first.
    type Cache = Mutex<Vec<((Lanes, Isa), Kernel, Arc<CpuKernel>)>>;
    static CACHE: OnceLock<Cache> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    let same = |(l, kernel, _): &((Lanes, Isa), Kernel, Arc<CpuKernel>)| {
        *l == (lanes, isa) && kernel.exprs().len() == k.exprs().len() && kernel == k
    };
    if let Some((_, _, c)) = cache
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .iter()
        .find(|e| same(e))
    {
        return Ok(c.clone());
    }
    let c = Arc::new(CpuKernel::compile_with(k, lanes, isa)?);
    let mut entries = cache.lock().unwrap_or_else(|e| e.into_inner());
    if entries.len() >= CACHE_SIZE {
        entries.remove(0);
    }
    entries.push(((lanes, isa), k.clone(), c.clone()));
    Ok(c)
}
