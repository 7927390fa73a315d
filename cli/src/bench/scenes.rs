//! `salt bench --scenes`: whole RIB scenes timed by phase, on each
//! backend: compiling the scene's shaders (front end and connection, per
//! object), visibility (CPU ray casting, with each sample's footprint) and
//! shading (every object's kernel on its points, the imager, exposure).
//! Shading is the median of 3 runs after one warm-up, so GPU pipelines
//! are built outside the timing; the GPU figure is wall clock around
//! upload, dispatch and readback.
//!
//! Specialization is measured per scene: the kernels as rendering
//! compiles them ("on": the scene's parameter values and coordinate
//! systems folded as constants, `-O2`) and unspecialized ("off": float
//! and triple parameter values and the coordinate systems read as
//! uniform inputs, `-O0`, so no folding and no dead-output removal),
//! their operation counts and shading times on the same shading points.
//!
//! Rays cast from shaders are measured by what they cost: a scene whose
//! kernels cast rays is shaded again with its ray scene emptied (every
//! ray then goes free at once), so `shade_ms - shade_without_rays_ms` is
//! the time its shadows and occlusion take; `ray_triangles` is the size
//! of what the rays meet.

use salt_compiler::diag::SourceMap;
use salt_runtime::backend::Backend;
use salt_runtime::gpu::Gpu;
use salt_runtime::rib::{self, render as rib_render};
use std::path::Path;
use std::time::Instant;

/// One scene on one backend.
#[derive(Clone, Debug)]
pub struct SceneRow {
    pub scene: String,
    /// `gpu`, `interp`, `cpu` (the native CPU backend, four SIMD lanes)
    /// or `cpu-scalar` (the same, one point at a time).
    pub backend: &'static str,
    pub device: String,
    pub pixels: usize,
    pub samples: usize,
    /// Shading points (samples that hit an object).
    pub points: usize,
    pub objects: usize,
    /// IR expressions over all the scene's kernels.
    pub kernel_exprs: usize,
    /// Operations over all the kernels and their helpers, at `-O2` and at
    /// `-O0` ([`salt_compiler::ir::opt::Size`]).
    pub kernel_ops: usize,
    pub kernel_ops_off: usize,
    pub compile_ms: f64,
    pub visibility_ms: f64,
    pub shade_ms: f64,
    pub shade_min_ms: f64,
    /// The median shading time of the `-O0` kernels.
    pub shade_off_ms: f64,
    /// The longest compilation of one of the scene's kernels to machine
    /// code (the CPU backend's; every row carries it).
    pub cpu_compile_ms: f64,
    /// Binding every kernel's inputs at its points alone (all threads, as
    /// the backends bind): the part of shading no backend speeds up.
    pub bind_ms: f64,
    /// Triangles in the scene's ray scene (0: no kernel casts rays).
    pub ray_triangles: usize,
    /// The median shading time with the ray scene emptied (`shade_ms`
    /// itself where no kernel casts rays).
    pub shade_without_rays_ms: f64,
}

/// The median of 3 timed runs of `f` after one warm-up.
fn median_ms<E>(mut f: impl FnMut() -> Result<(), E>) -> Result<(f64, f64), E> {
    f()?;
    let mut times = Vec::new();
    for _ in 0..3 {
        let t = Instant::now();
        f()?;
        times.push(ms(t));
    }
    times.sort_by(f64::total_cmp);
    Ok((times[1], times[0]))
}

/// Binds every kernel's inputs at its points, batch by batch on all
/// threads as `kernel::run_batched` does, and drops them.
fn bind_only(
    cs: &rib_render::CompiledScene,
    points: &[salt_runtime::render::ShadingPoints],
) -> Result<(), String> {
    use rayon::prelude::*;
    use salt_runtime::kernel::{bind_all, run::batches};
    for ((kernel, pts), uniforms) in cs.kernels.iter().zip(points).zip(&cs.uniforms) {
        let src = salt_runtime::render::ScenePoints { pts, uniforms };
        batches(pts.hits.len())
            .into_par_iter()
            .try_for_each(|range| bind_all::<f32>(kernel, &src, range).map(|_| ()))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

fn ops(cs: &rib_render::CompiledScene) -> usize {
    cs.kernels
        .iter()
        .map(|k| salt_compiler::ir::opt::Size::of(k).ops)
        .sum()
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Times each scene on the interpreter and the CPU backend (when
/// `interp`) and the GPU (when given).
pub fn run(
    scenes: &[&Path],
    gpu: Option<&Gpu>,
    interp: bool,
    opts: &rib_render::SceneOptions,
) -> Result<Vec<SceneRow>, String> {
    let mut rows = Vec::new();
    for path in scenes {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("error: cannot read `{}`: {e}", path.display()))?;
        let t = Instant::now();
        let mut sources = SourceMap::new();
        let (scene, d) = rib::read(&mut sources, &path.display().to_string(), &text);
        if d.has_errors() {
            return Err(d.render(&sources));
        }
        let mut cs =
            rib_render::compile_scene(scene, path, sources, opts).map_err(|(s, d)| d.render(&s))?;
        let compile_ms = ms(t);
        // Specialization off: parameters and coordinate systems read as
        // inputs, no optimizer (so no dead-output removal either).
        let mut off_opts = opts.clone();
        off_opts.compile.lower.opt_level = salt_compiler::ir::opt::OptLevel::O0;
        off_opts.specialize = false;
        let mut sources = SourceMap::new();
        let (scene, _) = rib::read(&mut sources, &path.display().to_string(), &text);
        let off = rib_render::compile_scene(scene, path, sources, &off_opts)
            .map_err(|(s, d)| d.render(&s))?;
        let t = Instant::now();
        // One tile of the whole frame: visibility and shading timed apart.
        let frame = salt_runtime::render::Window::full(cs.scene.width, cs.scene.height);
        let points = rib_render::visibility(&cs, &frame).map_err(crate::scene_error)?;
        let visibility_ms = ms(t);
        let (sx, sy) = rib_render::samples(&cs.scene);
        let mut cpu_compile_ms = 0f64;
        for k in &cs.kernels {
            let native = salt_runtime::cpu::CpuKernel::compile(k)
                .map_err(|e| format!("error: {}: {e}", path.display()))?;
            cpu_compile_ms = cpu_compile_ms.max(native.compile_time.as_secs_f64() * 1e3);
        }
        let (bind_ms, _) = median_ms(|| bind_only(&cs, &points))?;
        let mut backends: Vec<(&'static str, String, Backend)> = Vec::new();
        if interp {
            let cpu = format!("cpu ({} threads)", rayon::current_num_threads());
            backends.push(("interp", cpu.clone(), Backend::Interpreter));
            backends.push(("cpu", cpu.clone(), Backend::Cpu));
            backends.push(("cpu-scalar", cpu, Backend::CpuScalar));
        }
        if let Some(g) = gpu {
            backends.push(("gpu", g.adapter.name.clone(), Backend::Gpu(g)));
        }
        for (name, device, backend) in backends {
            let shade = |cs: &rib_render::CompiledScene| {
                median_ms(|| rib_render::shade(cs, &points, backend).map(|_| ()))
                    .map_err(crate::scene_error)
            };
            let (shade_ms, shade_min_ms) = shade(&cs)?;
            let (shade_off_ms, _) = shade(&off)?;
            let shade_without_rays_ms = if cs.rays.triangles() > 0 {
                let rays = std::mem::take(&mut cs.rays);
                let without = shade(&cs);
                cs.rays = rays;
                without?.0
            } else {
                shade_ms
            };
            rows.push(SceneRow {
                scene: path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                backend: name,
                device,
                pixels: cs.scene.width * cs.scene.height,
                samples: sx * sy,
                points: points.iter().map(|p| p.hits.len()).sum(),
                objects: cs.kernels.len(),
                kernel_exprs: cs.kernels.iter().map(|k| k.exprs().len()).sum(),
                kernel_ops: ops(&cs),
                kernel_ops_off: ops(&off),
                compile_ms,
                visibility_ms,
                shade_ms,
                shade_min_ms,
                shade_off_ms,
                cpu_compile_ms,
                bind_ms,
                ray_triangles: cs.rays.triangles(),
                shade_without_rays_ms,
            });
        }
    }
    Ok(rows)
}

/// The rows as CSV (with shading points per second).
pub fn csv(rows: &[SceneRow]) -> String {
    let mut out = String::from(
        "scene,backend,device,pixels,samples,points,objects,kernel_exprs,compile_ms,visibility_ms,shade_ms,shade_min_ms,points_per_s,kernel_ops,kernel_ops_off,shade_off_ms,specialization_speedup,cpu_compile_ms,bind_ms,ray_triangles,shade_without_rays_ms\n",
    );
    for r in rows {
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{},{:.2},{:.2},{:.2},{:.2},{:.0},{},{},{:.2},{:.3},{:.2},{:.2},{},{:.2}\n",
            r.scene,
            r.backend,
            r.device.replace(',', ";"),
            r.pixels,
            r.samples,
            r.points,
            r.objects,
            r.kernel_exprs,
            r.compile_ms,
            r.visibility_ms,
            r.shade_ms,
            r.shade_min_ms,
            r.points as f64 / (r.shade_ms / 1e3),
            r.kernel_ops,
            r.kernel_ops_off,
            r.shade_off_ms,
            r.shade_off_ms / r.shade_ms,
            r.cpu_compile_ms,
            r.bind_ms,
            r.ray_triangles,
            r.shade_without_rays_ms,
        ));
    }
    out
}
