//! Rendering an image: visibility (CPU) -> a buffer of shading points ->
//! the kernel on a backend -> pixels, one tile at a time ([`tiles`]),
//! written out a band of rows at a time ([`output`]).

pub mod hits;
pub mod layers;
pub mod output;
pub mod tiles;
pub mod traced;

use crate::interp::Real;
use crate::kernel::{self, Values};
use crate::kernel::{RunError, RunOptions};
use crate::scene::world::World;
use crate::scene::{Hit, Scene};
pub use hits::HitColumns;
use hits::{rows1, rows3};
pub use layers::{composite, MAX_LAYERS};
use rayon::prelude::*;
use salt_compiler::backend::wgsl::GpuModule;
use salt_compiler::ir::Kernel;
use std::ops::Range;

pub use kernel::run::BATCH;

pub use output::{ImageFormat, ImageWriter, PngRows, SaveError, MAX_WHOLE_FRAME};
pub use tiles::{tiles, tiles_in, Strips, Window, POINTS_PER_TILE};

/// The most samples (pixels times samples per pixel) one frame may have:
/// 8192 x 8192 pixels with 4 x 4 samples. Memory is bounded by the tile;
/// this bounds the time a render may take.
pub const MAX_POINTS: usize = 1 << 30;

/// A rendered RGBA image, linear, row-major.
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub rgba: Vec<[f32; 4]>,
}

impl Image {
    /// 8-bit PNG bytes (values clamped to [0, 1]).
    pub fn to_rgba8(&self) -> Vec<u8> {
        self.rgba
            .iter()
            .flat_map(|p| p.map(|c| (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8))
            .collect()
    }
}

/// The shading points of one object in an image: the samples whose
/// nearest hit is that object, each with its hit, pixel, sample number
/// and pixel footprint (`du`, `dv`). Every scene, the default one and RIB
/// scenes, produces them the same way ([`visibility`]).
pub struct ShadingPoints {
    /// The frame's size.
    pub width: usize,
    pub height: usize,
    /// The pixels the points were cast through.
    pub window: Window,
    /// Samples per pixel.
    pub samples: usize,
    pub hits: HitColumns,
    /// Pixel index (row-major) of each point.
    pub pixel: Vec<usize>,
    /// Which sample of its pixel each point is.
    pub sample: Vec<u32>,
    pub du: Vec<f64>,
    pub dv: Vec<f64>,
    /// How far along its camera ray each point is (where a ray that
    /// goes on through a transparent surface starts looking again).
    pub depth: Vec<f64>,
    /// The object's `Cs` and `Os` (RIB `Color` and `Opacity`).
    pub color: [f64; 3],
    pub opacity: [f64; 3],
}

impl ShadingPoints {
    /// No points yet, for the whole of an image of `width` x `height`
    /// pixels with `samples` samples each.
    pub fn empty(width: usize, height: usize, samples: usize) -> ShadingPoints {
        ShadingPoints {
            width,
            height,
            window: Window::full(width, height),
            samples,
            hits: HitColumns::default(),
            pixel: Vec::new(),
            sample: Vec::new(),
            du: Vec::new(),
            dv: Vec::new(),
            depth: Vec::new(),
            color: [1.0; 3],
            opacity: [1.0; 3],
        }
    }
}

/// What visibility needs to know of an object besides its geometry.
#[derive(Clone, Copy, Debug)]
pub struct Surface {
    pub color: [f64; 3],
    pub opacity: [f64; 3],
    /// Whether its shaders read `du`/`dv` (the footprint costs a ray
    /// differential per sample).
    pub footprint: bool,
}

/// Casts the camera rays through the pixels of `window` with `sx` x `sy`
/// stratified samples per pixel: the shading points of each object
/// (`surfaces[i]` describes object i).
pub fn visibility(
    world: &World,
    (sx, sy): (usize, usize),
    surfaces: &[Surface],
    window: &Window,
) -> Vec<ShadingPoints> {
    let w = world.camera.width;
    let rows: Vec<Vec<SampleHit>> = window
        .rows
        .clone()
        .into_par_iter()
        .map(|y| {
            // At most one hit per sample: no growth while tracing.
            let mut out = Vec::with_capacity(window.columns.len() * sx * sy);
            for x in window.columns.clone() {
                for sample in 0..(sx * sy) as u32 {
                    out.extend(cast_sample(
                        world,
                        (sx, sy),
                        surfaces,
                        y * w + x,
                        sample,
                        None,
                    ));
                }
            }
            out
        })
        .collect();
    by_object(world, sx * sy, surfaces, window, rows)
}

/// The rays of `window` that go on past a transparent surface: for each
/// (pixel, sample, depth), the nearest hit beyond that depth along the
/// sample's camera ray, as shading points of each object.
pub fn visibility_beyond(
    world: &World,
    (sx, sy): (usize, usize),
    surfaces: &[Surface],
    window: &Window,
    rays: &[(usize, u32, f64)],
) -> Vec<ShadingPoints> {
    let rows: Vec<Vec<SampleHit>> = rays
        .par_chunks(1024)
        .map(|chunk| {
            chunk
                .iter()
                .filter_map(|&(pixel, sample, depth)| {
                    cast_sample(world, (sx, sy), surfaces, pixel, sample, Some(depth))
                })
                .collect()
        })
        .collect();
    by_object(world, sx * sy, surfaces, window, rows)
}

/// A sample's hit: (object, pixel, sample, hit, du, dv, depth).
pub(crate) type SampleHit = (usize, usize, u32, Hit, f64, f64, f64);

/// The nearest hit of sample `sample` of `pixel` (beyond depth `after`,
/// where given), with its footprint where the object's shaders read it.
fn cast_sample(
    world: &World,
    (sx, sy): (usize, usize),
    surfaces: &[Surface],
    pixel: usize,
    sample: u32,
    after: Option<f64>,
) -> Option<SampleHit> {
    let w = world.camera.width;
    let (x, y) = (pixel % w, pixel / w);
    let (i, j) = (sample as usize % sx, sample as usize / sx);
    let rx = x as f64 + (i as f64 + 0.5) / sx as f64;
    let ry = y as f64 + (j as f64 + 0.5) / sy as f64;
    let hit = match after {
        None => world.trace(rx, ry)?,
        Some(depth) => world.trace_beyond(rx, ry, depth)?,
    };
    let (du, dv) = if surfaces[hit.object].footprint {
        world.camera.footprint(&hit.hit, rx, ry)
    } else {
        (0.0, 0.0)
    };
    Some((hit.object, pixel, sample, hit.hit, du, dv, hit.depth))
}

/// Sample hits, in order, as each object's shading points.
pub(crate) fn by_object(
    world: &World,
    samples: usize,
    surfaces: &[Surface],
    window: &Window,
    rows: Vec<Vec<SampleHit>>,
) -> Vec<ShadingPoints> {
    let (w, h) = (world.camera.width, world.camera.height);
    let mut per_object: Vec<ShadingPoints> = surfaces
        .iter()
        .map(|s| ShadingPoints {
            color: s.color,
            opacity: s.opacity,
            window: window.clone(),
            ..ShadingPoints::empty(w, h, samples)
        })
        .collect();
    // Per object: its points, and whether any has a vertex colour
    // (opacity), which gives the object those columns.
    let mut counts = vec![(0usize, false, false); surfaces.len()];
    for (object, _, _, hit, _, _, _) in rows.iter().flatten() {
        let c = &mut counts[*object];
        *c = (c.0 + 1, c.1 || hit.cs.is_some(), c.2 || hit.os.is_some());
    }
    for (p, (n, colors, opacities)) in per_object.iter_mut().zip(counts) {
        p.hits = HitColumns::with_capacity(n, colors, opacities);
        p.pixel.reserve_exact(n);
        p.sample.reserve_exact(n);
        p.du.reserve_exact(n);
        p.dv.reserve_exact(n);
        p.depth.reserve_exact(n);
    }
    for (object, pixel, sample, hit, du, dv, depth) in rows.into_iter().flatten() {
        let p = &mut per_object[object];
        p.hits.push(&hit, p.color, p.opacity);
        p.pixel.push(pixel);
        p.sample.push(sample);
        p.du.push(du);
        p.dv.push(dv);
        p.depth.push(depth);
    }
    per_object
}

/// The default scene's shading points for a w x h image with `samples`
/// x `samples` samples per pixel ([`visibility`] of its one object).
pub fn shading_points(scene: &Scene, width: usize, height: usize, samples: usize) -> ShadingPoints {
    scene_points(scene, width, height, samples, &Window::full(width, height))
}

/// The default scene's shading points in `window` of a w x h image.
pub fn scene_points(
    scene: &Scene,
    width: usize,
    height: usize,
    samples: usize,
    window: &Window,
) -> ShadingPoints {
    let world = scene.world(width, height);
    visibility(&world, (samples, samples), &[DEFAULT_SURFACE], window)
        .pop()
        .expect("one object")
}

/// The default scene's hits past each ray's `(pixel, sample, depth)` in
/// `window` of a w x h image (where a transparent surface lets the rays
/// go on: [`composite`]).
pub fn scene_points_beyond(
    scene: &Scene,
    (width, height, samples): (usize, usize, usize),
    window: &Window,
    rays: &[(usize, u32, f64)],
) -> Vec<ShadingPoints> {
    let world = scene.world(width, height);
    visibility_beyond(&world, (samples, samples), &[DEFAULT_SURFACE], window, rays)
}

/// The default scene's one object: white, opaque, its footprint cast.
const DEFAULT_SURFACE: Surface = Surface {
    color: [1.0; 3],
    opacity: [1.0; 3],
    footprint: true,
};

/// What a kernel reads that is the same at every point: named coordinate
/// systems (space-to-camera matrices) for its `space:` inputs and, for a
/// kernel lowered with its parameters as inputs
/// (`LowerOptions::params_as_inputs`), the parameter values.
pub trait Uniforms: Sync {
    fn space(&self, name: &str) -> Option<crate::linalg::Mat>;
    fn param(&self, _name: &str) -> Option<&[f64]> {
        None
    }
}

impl Uniforms for Scene {
    fn space(&self, name: &str) -> Option<crate::linalg::Mat> {
        Scene::space(self, name)
    }
}

/// One scene object's [`Uniforms`].
#[derive(Clone, Debug, Default)]
pub struct ObjectUniforms {
    /// Named coordinate systems, also folded into the kernel when it was
    /// specialized ("current" and "camera" are the identity).
    pub spaces: std::collections::HashMap<String, crate::linalg::Mat>,
    /// Parameter inputs' values (`Lowered::param_inputs`).
    pub params: Vec<(String, Vec<f64>)>,
}

impl Uniforms for ObjectUniforms {
    fn space(&self, name: &str) -> Option<crate::linalg::Mat> {
        match name {
            "current" | "camera" => Some(crate::linalg::IDENTITY),
            _ => self.spaces.get(name).copied(),
        }
    }

    fn param(&self, name: &str) -> Option<&[f64]> {
        self.params
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }
}

/// The shading points of an image with the coordinate systems of their
/// scene: the renderer's [`kernel::Source`].
pub struct ScenePoints<'a> {
    pub pts: &'a ShadingPoints,
    pub uniforms: &'a dyn Uniforms,
}

impl kernel::Source for ScenePoints<'_> {
    fn global(&self, name: &str, width: usize, range: Range<usize>) -> Option<Values> {
        self.global_rows::<f64>(name, width, range)
    }

    fn tangent(&self, of: &str, wrt_v: bool, width: usize, range: Range<usize>) -> Option<Values> {
        self.tangent_rows::<f64>(of, wrt_v, width, range)
    }

    fn global_f32(&self, name: &str, width: usize, range: Range<usize>) -> Option<Values> {
        self.global_rows::<f32>(name, width, range)
    }

    fn tangent_f32(
        &self,
        of: &str,
        wrt_v: bool,
        width: usize,
        range: Range<usize>,
    ) -> Option<Values> {
        self.tangent_rows::<f32>(of, wrt_v, width, range)
    }

    fn space(&self, name: &str) -> Option<crate::linalg::Mat> {
        self.uniforms.space(name)
    }

    fn param(&self, name: &str, _range: Range<usize>) -> Option<Values> {
        self.uniforms
            .param(name)
            .map(|v| Values::Uniform(v.to_vec()))
    }
}

impl ScenePoints<'_> {
    /// Global `name` with its varying rows gathered as `T`.
    fn global_rows<T: Row>(&self, name: &str, width: usize, range: Range<usize>) -> Option<Values> {
        let p = self.pts;
        let h = &p.hits;
        let r = range.clone();
        let repeat = |v: &[f64]| {
            let row: Vec<T> = v.iter().map(|x| T::of(*x)).collect();
            T::values(row.repeat(width))
        };
        Some(match name {
            "P" | "Ps" => varying::<T>(rows3(&h.p, r), width),
            "I" => varying::<T>(rows3(&h.i, r), width),
            "N" => varying::<T>(rows3(&h.n, r), width),
            "Ng" => varying::<T>(rows3(&h.ng, r), width),
            "s" => varying::<T>(rows1(&h.s, r), width),
            "t" => varying::<T>(rows1(&h.t, r), width),
            "u" => varying::<T>(rows1(&h.u, r), width),
            "v" => varying::<T>(rows1(&h.v, r), width),
            "du" => repeat(&p.du[range]),
            "dv" => repeat(&p.dv[range]),
            "dPdu" => varying::<T>(rows3(&h.dpdu, r), width),
            "dPdv" => varying::<T>(rows3(&h.dpdv, r), width),
            // A mesh's vertex colours where the object has them (the
            // points without hold the object's), else the object's.
            "Cs" => match &h.cs {
                Some(cs) => varying::<T>(rows3(cs, r), width),
                None => Values::Uniform(p.color[..width].to_vec()),
            },
            "Os" => match &h.os {
                Some(os) => varying::<T>(rows3(os, r), width),
                None => Values::Uniform(p.opacity[..width].to_vec()),
            },
            // E, time, dtime, alpha, ncomps, and the outputs' starting
            // values: RSL's defaults.
            _ => return None,
        })
    }

    /// d/du and d/dv of the geometry (see salt_compiler::ir::deriv), its
    /// rows gathered as `T`.
    fn tangent_rows<T: Row>(
        &self,
        of: &str,
        wrt_v: bool,
        width: usize,
        range: Range<usize>,
    ) -> Option<Values> {
        let h = &self.pts.hits;
        let r = range;
        Some(match (of, wrt_v) {
            ("P" | "Ps" | "I", false) => varying::<T>(rows3(&h.dpdu, r), width),
            ("P" | "Ps" | "I", true) => varying::<T>(rows3(&h.dpdv, r), width),
            ("N" | "Ng", false) => varying::<T>(rows3(&h.dndu, r), width),
            ("N" | "Ng", true) => varying::<T>(rows3(&h.dndv, r), width),
            ("s", false) => varying::<T>(rows1(&h.dsdu, r), width),
            ("s", true) => varying::<T>(rows1(&h.dsdv, r), width),
            ("t", false) => varying::<T>(rows1(&h.dtdu, r), width),
            ("t", true) => varying::<T>(rows1(&h.dtdv, r), width),
            // u and v: the parametric convention.
            _ => return None,
        })
    }
}

/// The element type binding gathers a hit field's rows into: f64, or f32
/// for an f32 kernel (rounded in the same pass).
trait Row: Copy {
    fn of(v: f64) -> Self;
    fn values(rows: Vec<Self>) -> Values;
}

impl Row for f64 {
    fn of(v: f64) -> f64 {
        v
    }
    fn values(rows: Vec<f64>) -> Values {
        Values::Varying(rows)
    }
}

impl Row for f32 {
    fn of(v: f64) -> f32 {
        v as f32
    }
    fn values(rows: Vec<f32>) -> Values {
        Values::VaryingF32(rows)
    }
}

/// The first `width` of a field's component columns, one after another
/// (structure of arrays), as `T`.
fn varying<T: Row>(columns: [&[f64]; 3], width: usize) -> Values {
    let mut out = Vec::with_capacity(width * columns[0].len());
    for col in &columns[..width] {
        out.extend(col.iter().map(|x| T::of(*x)));
    }
    T::values(out)
}

/// Shades every point on the CPU (the interpreter, or the CPU backend
/// where `opts.backend` says) and resolves pixels from each sample's one
/// surface (no compositing: the debugger's and `salt diff`'s view; a
/// render composites, [`composite`]). Returns the image and the printf
/// lines (pixel, text).
pub fn shade_cpu<R: Real>(
    kernel: &Kernel,
    scene: &dyn Uniforms,
    pts: &ShadingPoints,
    opts: &RunOptions,
) -> Result<(Image, Vec<(usize, String)>), RunError> {
    let src = ScenePoints {
        pts,
        uniforms: scene,
    };
    let run = kernel::run_batched::<R>(kernel, pts.hits.len(), &src, &|i| point_id(pts, i), opts)?;
    let window = &pts.window;
    let mut image = Image {
        width: window.width(),
        height: window.height(),
        rgba: vec![[0.0f32; 4]; window.width() * window.height()],
    };
    accumulate(kernel, &run.values, &run.offsets, pts, &mut image.rgba);
    let printed = run
        .printed
        .into_iter()
        .map(|(i, s)| (pts.pixel[i], s))
        .collect();
    Ok((image, printed))
}

/// Where `Ci` and `Oi` start among a kernel's outputs at `offsets`
/// (`None` where it has no such output).
fn colour_outputs(kernel: &Kernel, offsets: &[u32]) -> (Option<usize>, Option<usize>) {
    let find = |name: &str| {
        kernel
            .outputs()
            .iter()
            .position(|o| o.name == name)
            .map(|i| offsets[i] as usize)
    };
    (find("Ci"), find("Oi"))
}

/// Each point's `Ci` and `Oi` (RGB each; `Ci` 0 and `Oi` 1 where the
/// kernel has no such output), read from a kernel's outputs (structure of
/// arrays over `n` points at `offsets`).
pub fn point_colors<V: Real>(
    kernel: &Kernel,
    outputs: &[V],
    offsets: &[u32],
    n: usize,
) -> Vec<[f32; 6]> {
    let (ci, oi) = colour_outputs(kernel, offsets);
    (0..n)
        .map(|i| {
            let get = |o: Option<usize>, c: usize, default: f32| {
                o.map(|b| outputs[(b + c) * n + i].to_f64() as f32)
                    .unwrap_or(default)
            };
            [
                get(ci, 0, 0.0),
                get(ci, 1, 0.0),
                get(ci, 2, 0.0),
                get(oi, 0, 1.0),
                get(oi, 1, 1.0),
                get(oi, 2, 1.0),
            ]
        })
        .collect()
}

/// Shades every point on the CPU (the interpreter, or the CPU backend
/// where `opts.backend` says): each point's `Ci` and `Oi`
/// ([`point_colors`]).
pub fn shade_points<R: Real>(
    kernel: &Kernel,
    scene: &dyn Uniforms,
    pts: &ShadingPoints,
    opts: &RunOptions,
) -> Result<Vec<[f32; 6]>, RunError> {
    let src = ScenePoints {
        pts,
        uniforms: scene,
    };
    let n = pts.hits.len();
    let run = kernel::run_batched::<R>(kernel, n, &src, &|i| point_id(pts, i), opts)?;
    Ok(point_colors(kernel, &run.values, &run.offsets, n))
}

/// Convenience: the default scene, interpreter, f32.
pub fn render_default(
    kernel: &Kernel,
    scene: &Scene,
    width: usize,
    height: usize,
    samples: usize,
    opts: &RunOptions,
) -> Result<Image, RunError> {
    let pts = shading_points(scene, width, height, samples);
    shade_cpu::<f32>(kernel, scene, &pts, opts).map(|r| r.0)
}

pub use crate::texture::TextureCache;

/// The point ids `random()` sees (the same on both backends).
pub fn point_ids(pts: &ShadingPoints) -> Vec<u32> {
    (0..pts.hits.len()).map(|i| point_id(pts, i)).collect()
}

/// The id of point `i`: its pixel and sample.
pub fn point_id(pts: &ShadingPoints, i: usize) -> u32 {
    (pts.pixel[i] as u32)
        .wrapping_mul(61)
        .wrapping_add(pts.sample[i])
}

/// Resolves per-point Ci/Oi (structure of arrays, `n` points) to the
/// pixels of their window.
pub fn resolve(kernel: &Kernel, outputs: &[f32], offsets: &[u32], pts: &ShadingPoints) -> Image {
    let window = &pts.window;
    let mut rgba = vec![[0.0f32; 4]; window.width() * window.height()];
    accumulate(kernel, outputs, offsets, pts, &mut rgba);
    Image {
        width: window.width(),
        height: window.height(),
        rgba,
    }
}

/// [`resolve`] adding into the window's pixels `rgba`, from outputs of
/// any precision (read in place, without a converted copy).
///
/// Points in pixel order (as [`visibility`] writes them) are added in
/// parallel: the runs they are cut into end between pixels, so each
/// writes its own pixels, and every pixel sums its samples in the same
/// order as one pass would (the same bits).
fn accumulate<V: Real>(
    kernel: &Kernel,
    outputs: &[V],
    offsets: &[u32],
    pts: &ShadingPoints,
    rgba: &mut [[f32; 4]],
) {
    let n = pts.hits.len();
    let (ci, oi) = colour_outputs(kernel, offsets);
    let window = &pts.window;
    let indexing = window.indexing(pts.width);
    let local = |i: usize| indexing.local(pts.pixel[i]);
    let weight = 1.0 / pts.samples as f32;
    // Adds points `range` into `pixels`, the window's pixels from `first`.
    let add = |range: Range<usize>, pixels: &mut [[f32; 4]], first: usize| {
        for i in range {
            let get = |o: Option<usize>, c: usize, default: f32| {
                o.map(|b| outputs[(b + c) * n + i].to_f64() as f32)
                    .unwrap_or(default)
            };
            let a = match oi {
                Some(_) => (get(oi, 0, 1.0) + get(oi, 1, 1.0) + get(oi, 2, 1.0)) / 3.0,
                None => 1.0,
            };
            let p = [get(ci, 0, 0.0), get(ci, 1, 0.0), get(ci, 2, 0.0), a];
            let dst = &mut pixels[local(i) - first];
            for k in 0..4 {
                dst[k] += p[k] * weight;
            }
        }
    };
    let in_order = pts.pixel.windows(2).all(|w| w[0] <= w[1]);
    if !in_order || n < 2 * ACCUMULATE_RUN {
        add(0..n, rgba, 0);
        return;
    }
    // Runs of about ACCUMULATE_RUN points, each ending where the pixel
    // changes, with the window's pixels from the run's first to its last.
    let mut runs = Vec::new();
    let (mut start, mut rest, mut taken) = (0, rgba, 0);
    while start < n {
        let mut end = (start + ACCUMULATE_RUN).min(n);
        while end < n && pts.pixel[end] == pts.pixel[end - 1] {
            end += 1;
        }
        let (first, last) = (local(start), local(end - 1));
        let (_, from_first) = std::mem::take(&mut rest).split_at_mut(first - taken);
        let (mine, after) = from_first.split_at_mut(last + 1 - first);
        runs.push((start..end, mine, first));
        (rest, taken, start) = (after, last + 1, end);
    }
    runs.into_par_iter()
        .for_each(|(range, pixels, first)| add(range, pixels, first));
}

/// Points per parallel run of [`accumulate`].
const ACCUMULATE_RUN: usize = 16 * 1024;

/// Shades every point on the GPU.
pub fn shade_gpu(
    gpu: &crate::gpu::Gpu,
    kernel: &Kernel,
    scene: &dyn Uniforms,
    pts: &ShadingPoints,
    budget: u32,
    textures: Option<&TextureCache>,
) -> Result<Image, crate::gpu::GpuError> {
    let m = salt_compiler::backend::wgsl::emit(kernel)?;
    let out = run_gpu(gpu, kernel, &m, scene, pts, budget, textures, None)?;
    Ok(resolve(kernel, &out, &m.layout.outputs, pts))
}

/// The kernel's outputs at every point, on the GPU.
#[allow(clippy::too_many_arguments)]
fn run_gpu(
    gpu: &crate::gpu::Gpu,
    kernel: &Kernel,
    m: &GpuModule,
    scene: &dyn Uniforms,
    pts: &ShadingPoints,
    budget: u32,
    textures: Option<&TextureCache>,
    rays: Option<&crate::scene::rays::RayScene>,
) -> Result<Vec<f32>, crate::gpu::GpuError> {
    let src = ScenePoints {
        pts,
        uniforms: scene,
    };
    run_source_gpu(gpu, kernel, m, &src, pts, budget, textures, rays)
}

/// The kernel's outputs at every point of `pts`, its inputs from `src`,
/// on the GPU.
#[allow(clippy::too_many_arguments)]
pub fn run_source_gpu(
    gpu: &crate::gpu::Gpu,
    kernel: &Kernel,
    m: &GpuModule,
    src: &dyn kernel::Source,
    pts: &ShadingPoints,
    budget: u32,
    textures: Option<&TextureCache>,
    rays: Option<&crate::scene::rays::RayScene>,
) -> Result<Vec<f32>, crate::gpu::GpuError> {
    let (inputs, uniforms) = kernel::pack(kernel, &m.layout, src, pts.hits.len())
        .map_err(|e| crate::gpu::GpuError::Unsupported(e.to_string()))?;
    let ids = point_ids(pts);
    let batch = crate::gpu::GpuBatch {
        n: pts.hits.len(),
        inputs: &inputs,
        uniforms: &uniforms,
        point_ids: &ids,
        textures,
        rays,
    };
    gpu.run(kernel, m, &batch, budget)
}

/// Shades every point on the GPU with the kernel's module (emitted once
/// for all the tiles of a render): each point's `Ci` and `Oi`
/// ([`point_colors`]); rays cast from the shader meet `rays`.
#[allow(clippy::too_many_arguments)]
pub fn shade_points_gpu(
    gpu: &crate::gpu::Gpu,
    kernel: &Kernel,
    m: &GpuModule,
    scene: &dyn Uniforms,
    pts: &ShadingPoints,
    budget: u32,
    textures: Option<&TextureCache>,
    rays: Option<&crate::scene::rays::RayScene>,
) -> Result<Vec<[f32; 6]>, crate::gpu::GpuError> {
    let out = run_gpu(gpu, kernel, m, scene, pts, budget, textures, rays)?;
    Ok(point_colors(
        kernel,
        &out,
        &m.layout.outputs,
        pts.hits.len(),
    ))
}
