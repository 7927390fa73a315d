//! Rendering an image: visibility (CPU) -> a buffer of shading points ->
//! the kernel on a backend -> pixels.

use crate::interp::{self, Batch, InputData, Machine, Real, RunError, RunOptions};
use crate::scene::{Hit, Scene};
use rayon::prelude::*;
use salt_compiler::ir::{Kernel, Ty};

/// Lanes per interpreter batch.
pub const BATCH: usize = 1024;

/// The largest image Salt renders (pixels times samples).
pub const MAX_POINTS: usize = 64 * 1024 * 1024;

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

    pub fn save_png(&self, path: &std::path::Path) -> Result<(), String> {
        image::save_buffer(
            path,
            &self.to_rgba8(),
            self.width as u32,
            self.height as u32,
            image::ColorType::Rgba8,
        )
        .map_err(|e| format!("cannot write `{}`: {e}", path.display()))
    }
}

/// The shading points of one image: per point, the hit (a default one for
/// samples that see nothing) and whether it is covered.
pub struct ShadingPoints {
    pub width: usize,
    pub height: usize,
    /// Samples per pixel.
    pub samples: usize,
    pub hits: Vec<Hit>,
    pub covered: Vec<bool>,
    /// Pixel index of each point.
    pub pixel: Vec<usize>,
    pub du: Vec<f64>,
    pub dv: Vec<f64>,
    /// The object's `Cs` and `Os` (RIB `Color` and `Opacity`).
    pub color: [f64; 3],
    pub opacity: [f64; 3],
}

impl ShadingPoints {
    /// No points yet, for an image of `width` x `height` pixels with
    /// `samples` samples each.
    pub fn empty(width: usize, height: usize, samples: usize) -> ShadingPoints {
        ShadingPoints {
            width,
            height,
            samples,
            hits: Vec::new(),
            covered: Vec::new(),
            pixel: Vec::new(),
            du: Vec::new(),
            dv: Vec::new(),
            color: [1.0; 3],
            opacity: [1.0; 3],
        }
    }
}

/// Casts the camera rays of a w x h image with `samples` x `samples`
/// stratified samples per pixel, in raster order per sample; `du`/`dv` are
/// each hit's pixel footprint from ray differentials (as for RIB scenes).
/// Pixels that see nothing get a point too (not covered), so the buffer
/// has one point per pixel and sample.
pub fn shading_points(scene: &Scene, width: usize, height: usize, samples: usize) -> ShadingPoints {
    let camera = scene.camera(width, height);
    let mut pts = ShadingPoints::empty(width, height, samples * samples);
    for sy in 0..samples {
        for sx in 0..samples {
            let ox = (sx as f64 + 0.5) / samples as f64;
            let oy = (sy as f64 + 0.5) / samples as f64;
            for py in 0..height {
                for px in 0..width {
                    let (x, y) = (px as f64 + ox, py as f64 + oy);
                    let hit = scene.intersect(camera.ray(x, y).1);
                    let (du, dv) = hit.map_or((1e-6, 1e-6), |h| camera.footprint(&h, x, y));
                    pts.hits.push(hit.unwrap_or_default());
                    pts.covered.push(hit.is_some());
                    pts.pixel.push(py * width + px);
                    pts.du.push(du);
                    pts.dv.push(dv);
                }
            }
        }
    }
    pts
}

/// Named coordinate systems (space-to-camera matrices) for the `space:`
/// inputs of a kernel.
pub trait Spaces: Sync {
    fn space(&self, name: &str) -> Option<crate::linalg::Mat>;
}

impl Spaces for Scene {
    fn space(&self, name: &str) -> Option<crate::linalg::Mat> {
        Scene::space(self, name)
    }
}

impl Spaces for std::collections::HashMap<String, crate::linalg::Mat> {
    fn space(&self, name: &str) -> Option<crate::linalg::Mat> {
        match name {
            "current" | "camera" => Some(crate::linalg::IDENTITY),
            _ => self.get(name).copied(),
        }
    }
}

/// A shading-point input by name, for lanes `range` of the points
/// (coordinate systems come from the scene).
pub fn input_for<R: Real>(
    name: &str,
    ty: Ty,
    pts: &ShadingPoints,
    range: std::ops::Range<usize>,
    scene: &dyn Spaces,
    n: usize,
) -> Result<InputData<R>, RunError> {
    if let Some(space) = name
        .strip_prefix("space:")
        .or_else(|| name.strip_prefix("space_inv:"))
    {
        let Some(m) = scene.space(space) else {
            return Err(RunError::MissingInput(format!(
                "coordinate system \"{space}\""
            )));
        };
        let m = if name.starts_with("space_inv:") {
            crate::linalg::inverse(&m)
        } else {
            m
        };
        return Ok(InputData::Uniform(m.iter().map(|v| R::of(*v)).collect()));
    }
    let w = ty.width();
    let mut out = vec![R::default(); w * n];
    let field: fn(&ShadingPoints, usize) -> [f64; 3] = match name {
        // Tangent inputs (see salt_compiler::ir::deriv): d/du and d/dv of
        // the geometry.
        "Du:P" | "Du:Ps" | "Du:I" => |p, i| p.hits[i].dpdu,
        "Dv:P" | "Dv:Ps" | "Dv:I" => |p, i| p.hits[i].dpdv,
        "Du:N" | "Du:Ng" => |p, i| p.hits[i].dndu,
        "Dv:N" | "Dv:Ng" => |p, i| p.hits[i].dndv,
        "Du:u" | "Dv:v" => |_, _| [1.0; 3],
        "Du:v" | "Dv:u" => |_, _| [0.0; 3],
        "Du:s" => |p, i| [p.hits[i].dsdu; 3],
        "Dv:s" => |p, i| [p.hits[i].dsdv; 3],
        "Du:t" => |p, i| [p.hits[i].dtdu; 3],
        "Dv:t" => |p, i| [p.hits[i].dtdv; 3],
        "P" | "Ps" => |p, i| p.hits[i].p,
        "I" => |p, i| p.hits[i].i,
        "N" => |p, i| p.hits[i].n,
        "Ng" => |p, i| p.hits[i].ng,
        "E" | "Ci" | "Oi" | "L" | "Cl" | "Ol" | "time" | "dtime" => |_, _| [0.0; 3],
        "s" => |p, i| [p.hits[i].s; 3],
        "t" => |p, i| [p.hits[i].t; 3],
        "u" => |p, i| [p.hits[i].u; 3],
        "v" => |p, i| [p.hits[i].v; 3],
        "du" => |p, i| [p.du[i]; 3],
        "dv" => |p, i| [p.dv[i]; 3],
        "dPdu" => |p, i| p.hits[i].dpdu,
        "dPdv" => |p, i| p.hits[i].dpdv,
        "Cs" => |p, _| p.color,
        "Os" => |p, _| p.opacity,
        "alpha" => |_, _| [1.0; 3],
        "ncomps" => |_, _| [3.0; 3],
        other => return Err(RunError::MissingInput(other.to_string())),
    };
    for (lane, i) in range.enumerate() {
        let v = field(pts, i);
        for c in 0..w {
            out[c * n + lane] = R::of(v[c]);
        }
    }
    Ok(InputData::Varying(out))
}

/// The pixels of one batch and its printf lines.
type BatchPixels = (Vec<[f32; 4]>, Vec<(usize, String)>);

/// Shades every point with the interpreter and resolves pixels. Returns the
/// image and the printf lines (pixel, text).
pub fn shade_interp<R: Real>(
    kernel: &Kernel,
    scene: &dyn Spaces,
    pts: &ShadingPoints,
    opts: &RunOptions,
) -> Result<(Image, Vec<(usize, String)>), RunError> {
    let total = pts.hits.len();
    let ci = kernel.outputs().iter().position(|o| o.name == "Ci");
    let oi = kernel.outputs().iter().position(|o| o.name == "Oi");
    let chunks: Vec<usize> = (0..total.div_ceil(BATCH)).collect();
    let ids = point_ids(pts);
    let results: Vec<Result<BatchPixels, RunError>> = chunks
        .par_iter()
        .map_init(
            || Machine::<R>::new(kernel, opts.clone()),
            |m, &c| {
                let start = c * BATCH;
                let end = (start + BATCH).min(total);
                let n = end - start;
                let mut inputs = Vec::new();
                for inp in kernel.inputs() {
                    inputs.push(input_for::<R>(
                        &inp.name,
                        inp.ty,
                        pts,
                        start..end,
                        scene,
                        n,
                    )?);
                }
                let point_ids = ids[start..end].to_vec();
                let batch = Batch {
                    n,
                    inputs,
                    point_ids,
                };
                let res = m.run(&batch)?;
                let mut px = Vec::with_capacity(n);
                for lane in 0..n {
                    let get = |o: Option<usize>, c: usize| {
                        o.map(|o| res.outputs[o][c * n + lane].to_f64() as f32)
                    };
                    let rgb = [
                        get(ci, 0).unwrap_or(0.0),
                        get(ci, 1).unwrap_or(0.0),
                        get(ci, 2).unwrap_or(0.0),
                    ];
                    let a = match oi {
                        Some(_) => {
                            (get(oi, 0).unwrap_or(1.0)
                                + get(oi, 1).unwrap_or(1.0)
                                + get(oi, 2).unwrap_or(1.0))
                                / 3.0
                        }
                        None => 1.0,
                    };
                    px.push([rgb[0], rgb[1], rgb[2], a]);
                }
                let printed = res
                    .printed
                    .into_iter()
                    .map(|(lane, s)| (pts.pixel[start + lane], s))
                    .collect();
                Ok((px, printed))
            },
        )
        .collect();
    let mut rgba = vec![[0.0f32; 4]; pts.width * pts.height];
    let mut printed = Vec::new();
    let weight = 1.0 / pts.samples as f32;
    for (c, r) in results.into_iter().enumerate() {
        let (px, pr) = r?;
        printed.extend(pr);
        for (lane, p) in px.iter().enumerate() {
            let i = c * BATCH + lane;
            if !pts.covered[i] {
                continue;
            }
            let dst = &mut rgba[pts.pixel[i]];
            for k in 0..4 {
                dst[k] += p[k] * weight;
            }
        }
    }
    Ok((
        Image {
            width: pts.width,
            height: pts.height,
            rgba,
        },
        printed,
    ))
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
    shade_interp::<f32>(kernel, scene, &pts, opts).map(|r| r.0)
}

pub use interp::texture::TextureCache;

/// Lays out the kernel's inputs for all points as the GPU backend reads them.
pub fn gpu_inputs(
    kernel: &Kernel,
    layout: &salt_compiler::naga_out::Layout,
    scene: &dyn Spaces,
    pts: &ShadingPoints,
) -> Result<(Vec<f32>, Vec<f32>), RunError> {
    let n = pts.hits.len();
    let mut inputs = vec![0f32; layout.input_components as usize * n];
    let mut uniforms = vec![0f32; layout.uniform_components as usize];
    for (i, inp) in kernel.inputs().iter().enumerate() {
        let (uniform, base) = layout.inputs[i];
        match input_for::<f32>(&inp.name, inp.ty, pts, 0..n, scene, n)? {
            InputData::Uniform(v) if uniform => {
                uniforms[base as usize..base as usize + v.len()].copy_from_slice(&v)
            }
            InputData::Varying(v) => {
                inputs[base as usize * n..base as usize * n + v.len()].copy_from_slice(&v)
            }
            InputData::Uniform(v) => {
                // A uniform value of a varying slot: repeat it per point.
                for (c, x) in v.iter().enumerate() {
                    inputs[(base as usize + c) * n..(base as usize + c + 1) * n].fill(*x);
                }
            }
        }
    }
    Ok((inputs, uniforms))
}

/// The point ids `random()` sees (the same on both backends).
pub fn point_ids(pts: &ShadingPoints) -> Vec<u32> {
    (0..pts.hits.len()).map(|i| point_id(pts, i)).collect()
}

/// The id of point `i`: its pixel and sample.
pub fn point_id(pts: &ShadingPoints, i: usize) -> u32 {
    let per_sample = (pts.width * pts.height).max(1);
    (pts.pixel[i] as u32)
        .wrapping_mul(61)
        .wrapping_add((i / per_sample) as u32)
}

/// Resolves per-point Ci/Oi (structure of arrays, `n` points) to pixels.
pub fn resolve(kernel: &Kernel, outputs: &[f32], offsets: &[u32], pts: &ShadingPoints) -> Image {
    let n = pts.hits.len();
    let find = |name: &str| {
        kernel
            .outputs()
            .iter()
            .position(|o| o.name == name)
            .map(|i| offsets[i] as usize)
    };
    let (ci, oi) = (find("Ci"), find("Oi"));
    let mut rgba = vec![[0.0f32; 4]; pts.width * pts.height];
    let weight = 1.0 / pts.samples as f32;
    for i in 0..n {
        if !pts.covered[i] {
            continue;
        }
        let get = |o: Option<usize>, c: usize, default: f32| {
            o.map(|b| outputs[(b + c) * n + i]).unwrap_or(default)
        };
        let a = match oi {
            Some(_) => (get(oi, 0, 1.0) + get(oi, 1, 1.0) + get(oi, 2, 1.0)) / 3.0,
            None => 1.0,
        };
        let p = [get(ci, 0, 0.0), get(ci, 1, 0.0), get(ci, 2, 0.0), a];
        let dst = &mut rgba[pts.pixel[i]];
        for k in 0..4 {
            dst[k] += p[k] * weight;
        }
    }
    Image {
        width: pts.width,
        height: pts.height,
        rgba,
    }
}

/// Shades every point on the GPU.
pub fn shade_gpu(
    gpu: &crate::gpu::Gpu,
    kernel: &Kernel,
    scene: &dyn Spaces,
    pts: &ShadingPoints,
    budget: u32,
    textures: Option<&interp::TextureCache>,
) -> Result<Image, crate::gpu::GpuError> {
    let m = salt_compiler::naga_out::emit(kernel)?;
    let (inputs, uniforms) = gpu_inputs(kernel, &m.layout, scene, pts)
        .map_err(|e| crate::gpu::GpuError::Unsupported(e.to_string()))?;
    let ids = point_ids(pts);
    let batch = crate::gpu::GpuBatch {
        n: pts.hits.len(),
        inputs: &inputs,
        uniforms: &uniforms,
        point_ids: &ids,
        textures,
    };
    let out = gpu.run(kernel, &m, &batch, budget)?;
    Ok(resolve(kernel, &out, &m.layout.outputs, pts))
}
