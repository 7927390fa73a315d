//! The wgpu backend: adapter selection, pipelines cached per compiled
//! kernel, buffers sized to the device's limits (large batches are tiled),
//! noise textures, and readback.
//!
//! It runs the WGSL that `salt_compiler::backend::wgsl` writes, with the binding
//! layout documented there, so an embedding application can do the same.

use crate::scene::rays::RayScene;
use crate::texture::TextureCache;
use salt_compiler::backend::wgsl::{self, GpuModule, Layout};
use salt_compiler::ir::Kernel;
use std::collections::HashMap;
use std::fmt;
use std::sync::{Arc, Mutex};
use wgpu::util::DeviceExt;

/// Why a GPU run could not happen.
#[derive(Clone, Debug, PartialEq)]
pub enum GpuError {
    /// No adapter: the message names the fix.
    NoAdapter(String),
    /// The kernel uses something the GPU backend does not implement yet.
    Unsupported(String),
    /// wgpu or naga rejected something Salt made: an internal error.
    Internal(String),
    /// A loop ran past the iteration budget on some point.
    EndlessLoop { limit: u32 },
    /// The shader stopped itself on some point (see
    /// `salt_compiler::ir::Stmt::Fail`): its message and source.
    Failed {
        message: String,
        span: salt_compiler::diag::Span,
    },
    /// The kernel uses something the GPU backend does not implement, at
    /// this place of the source.
    UnsupportedAt {
        message: String,
        span: salt_compiler::diag::Span,
    },
}

impl GpuError {
    /// The error as a diagnostic at its source, where it has one (what
    /// `salt render` prints with the file, line and column).
    pub fn diagnostic(&self) -> Option<salt_compiler::diag::Diagnostic> {
        use salt_compiler::diag::{Code, Diagnostic};
        match self {
            GpuError::UnsupportedAt { message, span } => Some(
                Diagnostic::error(Code::Unsupported, *span, message.clone())
                    .with_label("the GPU backend cannot run this")
                    .with_note("help: use --backend cpu or --backend interp"),
            ),
            GpuError::Failed { span, .. } => Some(
                Diagnostic::error(Code::ShaderFailed, *span, self.to_string())
                    .with_label("here, while shading"),
            ),
            GpuError::NoAdapter(_)
            | GpuError::Unsupported(_)
            | GpuError::Internal(_)
            | GpuError::EndlessLoop { .. } => None,
        }
    }
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter(m) => f.write_str(m),
            GpuError::Unsupported(m) => f.write_str(m),
            GpuError::Internal(m) => write!(f, "internal GPU error: {m}"),
            GpuError::EndlessLoop { limit } => write!(
                f,
                "a loop ran more than {limit} iterations on the GPU (an endless loop?)"
            ),
            GpuError::Failed { message, .. } => write!(f, "{message} (on the GPU)"),
            GpuError::UnsupportedAt { message, .. } => f.write_str(message),
        }
    }
}

impl std::error::Error for GpuError {}

impl From<wgsl::GpuError> for GpuError {
    fn from(e: wgsl::GpuError) -> GpuError {
        match e {
            wgsl::GpuError::Unsupported(_) => GpuError::Unsupported(e.to_string()),
            wgsl::GpuError::UnsupportedAt { span, .. } => GpuError::UnsupportedAt {
                message: e.to_string(),
                span,
            },
            // The runtime emits the compute form, whose bindings are fixed.
            wgsl::GpuError::Invalid(_) | wgsl::GpuError::Binding(_) => {
                GpuError::Internal(e.to_string())
            }
        }
    }
}

struct Pipeline {
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    textures: Vec<(wgpu::TextureView, wgpu::Sampler)>,
    /// The kernel's constant tables ([`Layout::tables`]), uploaded once,
    /// and their binding (`None`: the module holds them in private arrays).
    tables: Option<wgpu::Buffer>,
    table_binding: Option<u32>,
    /// The dispatch buffers, kept from one dispatch to the next (and
    /// replaced by larger ones when a batch outgrows them); the lock also
    /// serializes dispatches of the pipeline.
    buffers: Mutex<Buffers>,
}

/// One buffer of a [`Buffers`] set, with its size in bytes.
type Slot = Option<(wgpu::Buffer, u64)>;

/// The buffers a dispatch binds or reads back.
#[derive(Default)]
struct Buffers {
    info: Slot,
    inputs: Slot,
    uniforms: Slot,
    outputs: Slot,
    point_ids: Slot,
    status: Slot,
    readback: Slot,
    status_readback: Slot,
}

/// The buffer in `slot`, made (or made again, larger) when it holds fewer
/// than `size` bytes. Sizes grow to a power of two (at least 256 bytes,
/// and no more than `cap` unless `size` is), so batches of similar sizes
/// share buffers; every size is a multiple of 8 (wgpu's map alignment).
fn ensure<'s>(
    d: &wgpu::Device,
    slot: &'s mut Slot,
    label: &str,
    size: u64,
    cap: u64,
    usage: wgpu::BufferUsages,
) -> &'s wgpu::Buffer {
    let size = size.next_multiple_of(8);
    if slot.as_ref().is_none_or(|(_, have)| *have < size) {
        let rounded = size.max(256).next_power_of_two();
        let size = if rounded > cap { size } else { rounded };
        let b = d.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage,
            mapped_at_creation: false,
        });
        *slot = Some((b, size));
    }
    &slot.as_ref().expect("made above").0
}

/// A wgpu device and the pipelines made on it.
pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub adapter: wgpu::AdapterInfo,
    filterable_f32: bool,
    max_binding: u64,
    /// Where this device's pipelines keep the constant tables: in private
    /// arrays on a CPU adapter (measured faster on lavapipe), in the
    /// storage buffer the module was emitted with otherwise.
    pub tables: wgsl::TablePlacement,
    pipelines: Mutex<HashMap<String, Arc<Pipeline>>>,
    /// The ray scene last uploaded, and its buffer (a render's tiles
    /// share one scene).
    rays: Mutex<Option<(RayScene, wgpu::Buffer)>>,
}

/// Inputs of one GPU run, laid out as [`Layout`] says.
pub struct GpuBatch<'a> {
    pub n: usize,
    /// `layout.input_components * n` floats, structure of arrays.
    pub inputs: &'a [f32],
    pub uniforms: &'a [f32],
    pub point_ids: &'a [u32],
    /// Where `texture()`/`environment()` files are found (`None`: the
    /// current directory only).
    pub textures: Option<&'a TextureCache>,
    /// What rays cast from shaders meet (`None`: nothing).
    pub rays: Option<&'a RayScene>,
}

const HELP: &str = "help: install a Vulkan driver (on Debian/Ubuntu, `apt-get install mesa-vulkan-drivers libvulkan1` gives lavapipe, a CPU Vulkan device), or use --backend interp";

impl Gpu {
    /// Opens the first adapter wgpu finds (honouring `WGPU_*` variables).
    /// Whether the adapter is a CPU emulation (lavapipe, SwiftShader,
    /// WARP), not a GPU.
    pub fn is_cpu_emulation(&self) -> bool {
        self.adapter.device_type == wgpu::DeviceType::Cpu
    }

    pub fn new() -> Result<Gpu, GpuError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|e| GpuError::NoAdapter(format!("no GPU adapter found ({e})\n  {HELP}")))?;
        let info = adapter.get_info();
        let filterable_f32 = adapter
            .features()
            .contains(wgpu::Features::FLOAT32_FILTERABLE);
        let required_features = if filterable_f32 {
            wgpu::Features::FLOAT32_FILTERABLE
        } else {
            wgpu::Features::empty()
        };
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("salt"),
            required_features,
            required_limits: limits.clone(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| {
            GpuError::NoAdapter(format!(
                "cannot open the GPU device {} ({e})\n  {HELP}",
                info.name
            ))
        })?;
        let max_binding =
            (limits.max_storage_buffer_binding_size as u64).min(limits.max_buffer_size);
        let tables = if info.device_type == wgpu::DeviceType::Cpu {
            wgsl::TablePlacement::Private
        } else {
            wgsl::TablePlacement::Storage
        };
        Ok(Gpu {
            device,
            queue,
            adapter: info,
            filterable_f32,
            max_binding,
            tables,
            pipelines: Mutex::default(),
            rays: Mutex::default(),
        })
    }

    /// "name (driver, backend)" for reports.
    pub fn describe(&self) -> String {
        format!(
            "{} ({}, {:?})",
            self.adapter.name, self.adapter.driver_info, self.adapter.backend
        )
    }

    /// Creates (and caches) the pipeline of a kernel ahead of its first run.
    pub fn prepare(&self, k: &Kernel, m: &GpuModule) -> Result<(), GpuError> {
        self.pipeline(k, m).map(|_| ())
    }

    /// Drops cached pipelines (benchmarks measure their creation).
    pub fn forget_pipelines(&self) {
        if let Ok(mut p) = self.pipelines.lock() {
            p.clear();
        }
    }

    fn pipeline(&self, k: &Kernel, m: &GpuModule) -> Result<Arc<Pipeline>, GpuError> {
        if let Some(p) = self
            .pipelines
            .lock()
            .map_err(|_| GpuError::Internal("pipeline cache poisoned".into()))?
            .get(&m.wgsl)
        {
            return Ok(p.clone());
        }
        // The module with the tables where this device wants them (the
        // cache stays keyed by the module the caller emitted).
        let placed;
        let m_key = m;
        let m = if self.tables == wgsl::TablePlacement::Private && m.layout.table_binding.is_some()
        {
            placed = wgsl::emit_with(k, wgsl::TablePlacement::Private)?;
            &placed
        } else {
            m
        };
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = self
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(k.name()),
                source: wgpu::ShaderSource::Wgsl(m.wgsl.as_str().into()),
            });
        let entries = bind_group_layout_entries(&m.layout, self.filterable_f32);
        let textures = k
            .noise_textures()
            .iter()
            .map(|nt| self.noise_texture(nt.texels_per_unit))
            .collect();
        let layout = self
            .device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("salt"),
                entries: &entries,
            });
        let pl = self
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("salt"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
        let pipeline = self
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(k.name()),
                layout: Some(&pl),
                module: &module,
                entry_point: Some("main"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                cache: None,
            });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Internal(format!("{e}\n--- WGSL ---\n{}", m.wgsl)));
        }
        let tables = (!m.layout.tables.is_empty()).then(|| {
            self.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("salt tables"),
                    contents: bytemuck::cast_slice(&m.layout.tables),
                    usage: wgpu::BufferUsages::STORAGE,
                })
        });
        let p = Arc::new(Pipeline {
            pipeline,
            layout,
            textures,
            tables,
            table_binding: m.layout.table_binding,
            buffers: Mutex::new(Buffers::default()),
        });
        self.pipelines
            .lock()
            .map_err(|_| GpuError::Internal("pipeline cache poisoned".into()))?
            .insert(m_key.wgsl.clone(), p.clone());
        Ok(p)
    }

    /// A sampled rgba32float texture holding `data` (RGBA rows, top first).
    fn rgba32f_texture(
        &self,
        label: &str,
        width: u32,
        height: u32,
        data: &[f32],
    ) -> wgpu::TextureView {
        self.device
            .create_texture_with_data(
                &self.queue,
                &wgpu::TextureDescriptor {
                    label: Some(label),
                    size: wgpu::Extent3d {
                        width,
                        height,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: wgpu::TextureFormat::Rgba32Float,
                    usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                    view_formats: &[],
                },
                wgpu::util::TextureDataOrder::LayerMajor,
                bytemuck::cast_slice(data),
            )
            .create_view(&wgpu::TextureViewDescriptor::default())
    }

    /// Olano's factored texture at a density: rgba32float (zconst, zgrad, wgrad, 0).
    fn noise_texture(&self, texels: u32) -> (wgpu::TextureView, wgpu::Sampler) {
        let tex = salt_compiler::noise::reference::texture(texels);
        let size = tex.size as u32;
        let data = tex.rgba32f();
        let view = self.rgba32f_texture("salt noise texture", size, size, &data);
        let filter = if self.filterable_f32 {
            wgpu::FilterMode::Linear
        } else {
            wgpu::FilterMode::Nearest
        };
        let sampler = self.device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("salt noise sampler"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            address_mode_w: wgpu::AddressMode::Repeat,
            mag_filter: filter,
            min_filter: filter,
            mipmap_filter: wgpu::MipmapFilterMode::Nearest,
            ..Default::default()
        });
        (view, sampler)
    }

    /// The kernel's image files as textures (one that could not be
    /// loaded is one black texel, as in the interpreter).
    fn images(
        &self,
        k: &Kernel,
        layout: &Layout,
        cache: Option<&TextureCache>,
    ) -> Result<Vec<wgpu::TextureView>, GpuError> {
        if layout.images.len() > 32 {
            return Err(GpuError::Unsupported(format!(
                "{} image files in one shader (the GPU backend binds at most 32)",
                layout.images.len()
            )));
        }
        let default = TextureCache::default();
        let cache = cache.unwrap_or(&default);
        Ok(layout
            .images
            .iter()
            .map(|file| {
                let t = cache.get(&k.strings()[*file as usize]);
                let (w, h) = t.size();
                self.rgba32f_texture("salt image", w as u32, h as u32, &t.rgba32f())
            })
            .collect())
    }

    /// The storage buffer of a ray scene (an empty one without it),
    /// uploaded once while the same scene is shaded.
    fn rays_buffer(&self, scene: Option<&RayScene>) -> Result<wgpu::Buffer, GpuError> {
        let empty = RayScene::default();
        let scene = scene.unwrap_or(&empty);
        let bytes = 4 * scene.words().len() as u64;
        if bytes > self.max_binding {
            return Err(GpuError::Unsupported(format!(
                "a ray scene of {bytes} bytes ({} triangles), more than this device binds ({} bytes)",
                scene.triangles(),
                self.max_binding
            )));
        }
        let mut held = self
            .rays
            .lock()
            .map_err(|_| GpuError::Internal("ray scene poisoned".into()))?;
        if let Some((s, b)) = held.as_ref() {
            if s.same(scene) {
                return Ok(b.clone());
            }
        }
        let b = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("salt rays"),
                contents: bytemuck::cast_slice(scene.words()),
                usage: wgpu::BufferUsages::STORAGE,
            });
        *held = Some((scene.clone(), b.clone()));
        Ok(b)
    }

    /// Points per dispatch: limited by the largest binding and by one
    /// dispatch row of 65,535 workgroups.
    fn tile(&self, layout: &Layout) -> usize {
        let per_point = 4 * layout.input_components.max(layout.output_components).max(1) as u64;
        let by_binding = (self.max_binding / per_point) as usize;
        let by_dispatch = 65_535 * layout.workgroup_size as usize;
        by_binding
            .min(by_dispatch)
            .max(layout.workgroup_size as usize)
    }

    /// Runs a kernel on a batch; returns the outputs (structure of arrays,
    /// `layout.output_components * n`).
    pub fn run(
        &self,
        k: &Kernel,
        m: &GpuModule,
        batch: &GpuBatch,
        budget: u32,
    ) -> Result<Vec<f32>, GpuError> {
        let p = self.pipeline(k, m)?;
        let layout = &m.layout;
        let images = self.images(k, layout, batch.textures)?;
        let rays = match layout.rays_binding {
            Some(_) => Some(self.rays_buffer(batch.rays)?),
            None => None,
        };
        let n = batch.n;
        let tile = self.tile(layout);
        let mut out = vec![0f32; layout.output_components as usize * n];
        let mut start = 0;
        while start < n {
            let len = tile.min(n - start);
            let inputs = slice_soa(
                batch.inputs,
                layout.input_components as usize,
                n,
                start,
                len,
            );
            let ids = if !layout.point_ids {
                Vec::new()
            } else if batch.point_ids.is_empty() {
                vec![0u32; len]
            } else {
                batch.point_ids[start..start + len].to_vec()
            };
            let res = self.dispatch(
                &p,
                k,
                layout,
                len,
                &inputs,
                batch.uniforms,
                &ids,
                &images,
                rays.as_ref(),
                budget,
            )?;
            for c in 0..layout.output_components as usize {
                out[c * n + start..c * n + start + len]
                    .copy_from_slice(&res[c * len..(c + 1) * len]);
            }
            start += len;
        }
        Ok(out)
    }

    #[allow(clippy::too_many_arguments)]
    fn dispatch(
        &self,
        p: &Pipeline,
        k: &Kernel,
        layout: &Layout,
        n: usize,
        inputs: &[f32],
        uniforms: &[f32],
        ids: &[u32],
        images: &[wgpu::TextureView],
        rays: Option<&wgpu::Buffer>,
        budget: u32,
    ) -> Result<Vec<f32>, GpuError> {
        let d = &self.device;
        let q = &self.queue;
        let workgroups = n.div_ceil(layout.workgroup_size as usize) as u32;
        let info = [n as u32, workgroups * layout.workgroup_size, budget, 0];
        let mut guard = p
            .buffers
            .lock()
            .map_err(|_| GpuError::Internal("dispatch buffers poisoned".into()))?;
        let bufs = &mut *guard;
        let storage = wgpu::BufferUsages::STORAGE;
        let copy_dst = wgpu::BufferUsages::COPY_DST;
        let cap = self.max_binding;
        let scope = d.push_error_scope(wgpu::ErrorFilter::Validation);
        // Uploads the bytes into a buffer at least as large (bindings see
        // the whole buffer; the kernel reads only what `info.n` covers).
        let upload = |slot: &mut Slot, label: &str, bytes: &[u8], usage| {
            let b = ensure(d, slot, label, bytes.len() as u64, cap, usage | copy_dst);
            if !bytes.is_empty() {
                q.write_buffer(b, 0, bytes);
            }
        };
        upload(
            &mut bufs.info,
            "info",
            bytemuck::cast_slice(&info),
            wgpu::BufferUsages::UNIFORM,
        );
        upload(
            &mut bufs.inputs,
            "inputs",
            bytemuck::cast_slice(inputs),
            storage,
        );
        upload(
            &mut bufs.uniforms,
            "uniforms",
            bytemuck::cast_slice(uniforms),
            storage,
        );
        if layout.point_ids {
            upload(
                &mut bufs.point_ids,
                "point_ids",
                bytemuck::cast_slice(ids),
                storage,
            );
        }
        let out_size = (4 * layout.output_components as u64 * n as u64).max(16);
        let status_size = (4 * n as u64).max(16);
        let copy_src = wgpu::BufferUsages::COPY_SRC;
        let read = wgpu::BufferUsages::MAP_READ | copy_dst;
        ensure(
            d,
            &mut bufs.outputs,
            "outputs",
            out_size,
            cap,
            storage | copy_src,
        );
        ensure(d, &mut bufs.readback, "readback", out_size, cap, read);
        if layout.status {
            ensure(
                d,
                &mut bufs.status,
                "status",
                status_size,
                cap,
                storage | copy_src | copy_dst,
            );
            ensure(
                d,
                &mut bufs.status_readback,
                "status readback",
                status_size,
                cap,
                read,
            );
        }
        fn get(slot: &Slot) -> &wgpu::Buffer {
            &slot.as_ref().expect("ensured above").0
        }
        let (info_b, in_b, uni_b, out_b) = (
            get(&bufs.info),
            get(&bufs.inputs),
            get(&bufs.uniforms),
            get(&bufs.outputs),
        );
        let read_b = get(&bufs.readback);
        // Status and its readback, when the kernel has them.
        let status_bufs = layout
            .status
            .then(|| (get(&bufs.status), get(&bufs.status_readback)));
        let mut entries = vec![
            wgpu::BindGroupEntry {
                binding: 0,
                resource: info_b.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: in_b.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: uni_b.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 3,
                resource: out_b.as_entire_binding(),
            },
        ];
        if layout.point_ids {
            entries.push(wgpu::BindGroupEntry {
                binding: 4,
                resource: get(&bufs.point_ids).as_entire_binding(),
            });
        }
        if let Some((status_b, _)) = status_bufs {
            entries.push(wgpu::BindGroupEntry {
                binding: 5,
                resource: status_b.as_entire_binding(),
            });
        }
        for (t, (view, sampler)) in p.textures.iter().enumerate() {
            entries.push(wgpu::BindGroupEntry {
                binding: 6 + 2 * t as u32,
                resource: wgpu::BindingResource::TextureView(view),
            });
            entries.push(wgpu::BindGroupEntry {
                binding: 7 + 2 * t as u32,
                resource: wgpu::BindingResource::Sampler(sampler),
            });
        }
        for (i, view) in images.iter().enumerate() {
            entries.push(wgpu::BindGroupEntry {
                binding: layout.image_binding + i as u32,
                resource: wgpu::BindingResource::TextureView(view),
            });
        }
        if let (Some(binding), Some(tables)) = (p.table_binding, &p.tables) {
            entries.push(wgpu::BindGroupEntry {
                binding,
                resource: tables.as_entire_binding(),
            });
        }
        if let (Some(binding), Some(rays)) = (layout.rays_binding, rays) {
            entries.push(wgpu::BindGroupEntry {
                binding,
                resource: rays.as_entire_binding(),
            });
        }
        let bg = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("salt"),
            layout: &p.layout,
            entries: &entries,
        });
        let mut enc = d.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("salt"),
        });
        if let Some((status_b, _)) = status_bufs {
            enc.clear_buffer(status_b, 0, Some(status_size));
        }
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("salt"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&p.pipeline);
            pass.set_bind_group(0, &bg, &[]);
            pass.dispatch_workgroups(workgroups, 1, 1);
        }
        enc.copy_buffer_to_buffer(out_b, 0, read_b, 0, out_size);
        if let Some((status_b, status_read)) = status_bufs {
            enc.copy_buffer_to_buffer(status_b, 0, status_read, 0, status_size);
        }
        self.queue.submit([enc.finish()]);
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Internal(e.to_string()));
        }
        let out = self.read(read_b, out_size)?;
        let status: Vec<u32> = match status_bufs {
            Some((_, status_read)) => self.read_u32(status_read, status_size)?,
            None => Vec::new(),
        };
        // The first point's failure, if any; a loop past the budget.
        if let Some(&code) = status.iter().take(n).find(|s| **s >= wgsl::FAIL_STATUS) {
            let (message, span) = k
                .failures()
                .get((code - wgsl::FAIL_STATUS) as usize)
                .cloned()
                .unwrap_or_else(|| {
                    (
                        format!("the shader stopped (status {code})"),
                        Default::default(),
                    )
                });
            return Err(GpuError::Failed { message, span });
        }
        if status.iter().take(n).any(|s| *s != 0) {
            return Err(GpuError::EndlessLoop { limit: budget });
        }
        Ok(out[..layout.output_components as usize * n].to_vec())
    }

    /// The first `len` bytes of a readback buffer (whose size is a
    /// multiple of 8, as mapping needs).
    fn map(&self, b: &wgpu::Buffer, len: u64) -> Result<Vec<u8>, GpuError> {
        let (tx, rx) = std::sync::mpsc::channel();
        let mapped = len.next_multiple_of(8);
        b.slice(..mapped).map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Internal(e.to_string()))?;
        rx.recv()
            .map_err(|e| GpuError::Internal(e.to_string()))?
            .map_err(|e| GpuError::Internal(e.to_string()))?;
        let view = b
            .slice(..mapped)
            .get_mapped_range()
            .map_err(|e| GpuError::Internal(e.to_string()))?;
        let bytes = view[..len as usize].to_vec();
        drop(view);
        b.unmap();
        Ok(bytes)
    }

    fn read(&self, b: &wgpu::Buffer, len: u64) -> Result<Vec<f32>, GpuError> {
        Ok(bytemuck::pod_collect_to_vec(&self.map(b, len)?))
    }

    fn read_u32(&self, b: &wgpu::Buffer, len: u64) -> Result<Vec<u32>, GpuError> {
        Ok(bytemuck::pod_collect_to_vec(&self.map(b, len)?))
    }
}

/// The bind group layout entries (group 0) of a Salt kernel with this
/// layout: what an application needs to dispatch Salt's WGSL on its own
/// wgpu device (see the README's binding table). `filterable`: whether
/// the device has `FLOAT32_FILTERABLE` (the noise textures' samplers
/// filter then; otherwise texture-hw methods read nearest texels).
pub fn bind_group_layout_entries(
    layout: &Layout,
    filterable: bool,
) -> Vec<wgpu::BindGroupLayoutEntry> {
    let entry = |binding: u32, ty: wgpu::BindingType| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty,
        count: None,
    };
    let buffer = |ty: wgpu::BufferBindingType| wgpu::BindingType::Buffer {
        ty,
        has_dynamic_offset: false,
        min_binding_size: None,
    };
    let storage = |read_only: bool| buffer(wgpu::BufferBindingType::Storage { read_only });
    let texture = |filterable: bool| wgpu::BindingType::Texture {
        sample_type: wgpu::TextureSampleType::Float { filterable },
        view_dimension: wgpu::TextureViewDimension::D2,
        multisampled: false,
    };
    let mut entries = vec![
        entry(0, buffer(wgpu::BufferBindingType::Uniform)),
        entry(1, storage(true)),
        entry(2, storage(true)),
        entry(3, storage(false)),
    ];
    if layout.point_ids {
        entries.push(entry(4, storage(true)));
    }
    if layout.status {
        entries.push(entry(5, storage(false)));
    }
    for t in 0..layout.noise_textures {
        entries.push(entry(6 + 2 * t, texture(filterable)));
        entries.push(entry(
            7 + 2 * t,
            wgpu::BindingType::Sampler(if filterable {
                wgpu::SamplerBindingType::Filtering
            } else {
                wgpu::SamplerBindingType::NonFiltering
            }),
        ));
    }
    for i in 0..layout.images.len() as u32 {
        entries.push(entry(layout.image_binding + i, texture(false)));
    }
    if let Some(binding) = layout.table_binding {
        entries.push(entry(binding, storage(true)));
    }
    if let Some(binding) = layout.rays_binding {
        entries.push(entry(binding, storage(true)));
    }
    entries
}

/// Lanes `start..start + len` of a structure-of-arrays buffer.
fn slice_soa(data: &[f32], comps: usize, n: usize, start: usize, len: usize) -> Vec<f32> {
    let mut out = Vec::with_capacity(comps * len);
    for c in 0..comps {
        out.extend_from_slice(&data[c * n + start..c * n + start + len]);
    }
    out
}

/// Whether GPU tests must fail (not skip) without an adapter.
pub fn gpu_required() -> bool {
    std::env::var("SALT_REQUIRE_GPU").is_ok_and(|v| v == "1")
}
