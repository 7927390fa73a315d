//! The runtime's embedding API: run a [`CompiledShader`] on the
//! application's own shading points ([`Points`] in, [`Outputs`] out) with
//! the interpreter or the GPU, or render the default scene to RGBA.
//!
//! ```
//! use salt_compiler::{CompiledShader, CompileOptions};
//! use salt_runtime::api::{run, Backend, Points};
//!
//! let src = "surface grad() { Ci = color(s, t, noise(P * 4)); }";
//! let shader = CompiledShader::compile("grad.sl", src, &CompileOptions::default()).unwrap();
//! let mut pts = Points::new(2);
//! pts.set_float("s", &[0.25, 0.75]).unwrap();
//! pts.set_float("t", &[0.5, 0.5]).unwrap();
//! pts.set_triple("P", &[[0.1, 0.2, 0.3], [1.5, 2.5, 3.5]]).unwrap();
//! let out = run(&shader, &pts, Backend::Interpreter).unwrap();
//! let ci = out.triple("Ci", 1).unwrap();
//! assert_eq!((ci[0], ci[1]), (0.75, 0.5));
//! // On a GPU, when there is one, the same call gives the same values.
//! if let Ok(gpu) = salt_runtime::gpu::Gpu::new() {
//!     let g = run(&shader, &pts, Backend::Gpu(&gpu)).unwrap();
//!     assert!((g.triple("Ci", 1).unwrap()[2] - ci[2]).abs() < 1e-5);
//! }
//! ```
//!
//! Inputs a shader reads but the application does not set take RSL's
//! defaults: `Cs`, `Os`, `alpha` are 1, `ncomps` 3, other globals 0,
//! coordinate systems the identity (world = camera) unless set with
//! [`Points::set_space`]. Derivative inputs (`Du:P`, ...) default to the
//! parametric convention: dP/du is `dPdu`, dP/dv is `dPdv`, s and u grow
//! along u, t and v along v.

#![deny(missing_docs)]

use crate::gpu::{GpuBatch, GpuError};
use crate::kernel::{self, Values};
use crate::kernel::{RunError, RunOptions};
use crate::linalg;
use crate::render::{self, Image};
use crate::scene::{Primitive, Scene};
use crate::texture::TextureCache;
use salt_compiler::CompiledShader;
use std::collections::HashMap;
use std::fmt;
use std::ops::Range;

/// The one backend type and loop budget ([`crate::backend`]), here for
/// embedders.
pub use crate::backend::{Backend, LOOP_BUDGET};

/// Why a run failed. Displays as a rendered diagnostic where it has a span.
#[derive(Debug)]
pub enum Error {
    /// Bad input from the application (wrong length, unknown space).
    Input(String),
    /// The interpreter stopped (e.g. an endless loop); `rendered` points
    /// at the source.
    Run {
        /// The interpreter's error.
        error: RunError,
        /// The error as a codespan diagnostic, or its message.
        rendered: String,
    },
    /// The GPU backend failed.
    Gpu(GpuError),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input(m) => f.write_str(m),
            Error::Run { rendered, .. } => f.write_str(rendered.trim_end()),
            Error::Gpu(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for Error {}

fn run_error(shader: &CompiledShader, error: RunError) -> Error {
    let rendered = error
        .render(shader.sources())
        .unwrap_or_else(|| error.to_string());
    Error::Run { error, rendered }
}

/// Shading points supplied by the application: per global, one value per
/// point.
#[derive(Clone, Debug, Default)]
pub struct Points {
    n: usize,
    values: HashMap<String, (usize, Vec<f32>)>,
    spaces: HashMap<String, linalg::Mat>,
    /// The id `random()` sees for each point (by default its index).
    ids: Option<Vec<u32>>,
}

impl Points {
    /// `n` points with nothing set.
    pub fn new(n: usize) -> Points {
        Points {
            n,
            ..Points::default()
        }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Sets a float global (`s`, `t`, `u`, ...), one value per point.
    pub fn set_float(&mut self, name: &str, v: &[f32]) -> Result<&mut Points, Error> {
        self.check(name, v.len())?;
        self.values.insert(name.into(), (1, v.to_vec()));
        Ok(self)
    }

    /// Sets a triple global (`P`, `N`, `Cs`, `dPdu`, ...), one per point.
    pub fn set_triple(&mut self, name: &str, v: &[[f32; 3]]) -> Result<&mut Points, Error> {
        self.check(name, v.len())?;
        let soa = (0..3).flat_map(|c| v.iter().map(move |p| p[c])).collect();
        self.values.insert(name.into(), (3, soa));
        Ok(self)
    }

    /// Sets the id `random()` sees for each point (by default point i is
    /// id i): a renderer's points of one tile use their frame's ids.
    pub fn set_ids(&mut self, ids: &[u32]) -> Result<&mut Points, Error> {
        self.check("point ids", ids.len())?;
        self.ids = Some(ids.to_vec());
        Ok(self)
    }

    /// The id of point `i`.
    fn id(&self, i: usize) -> u32 {
        self.ids.as_ref().map_or(i as u32, |ids| ids[i])
    }

    /// Sets coordinate system `name` as a matrix from that space to camera
    /// ("current") space, row-major, RenderMan's row-vector convention.
    pub fn set_space(&mut self, name: &str, to_camera: [f64; 16]) -> &mut Points {
        self.spaces.insert(name.into(), to_camera);
        self
    }

    fn check(&self, name: &str, len: usize) -> Result<(), Error> {
        if len != self.n {
            return Err(Error::Input(format!(
                "`{name}` has {len} values for {} points",
                self.n
            )));
        }
        Ok(())
    }
}

impl kernel::Source for Points {
    fn global(&self, name: &str, _width: usize, range: Range<usize>) -> Option<Values> {
        let name = if name == "Ps" && !self.values.contains_key("Ps") {
            "P"
        } else {
            name
        };
        self.slice(name, range)
    }

    fn tangent(&self, of: &str, wrt_v: bool, _width: usize, range: Range<usize>) -> Option<Values> {
        // dP/du is dPdu, dP/dv is dPdv; others take the binder's defaults.
        match (of, wrt_v) {
            ("P" | "Ps" | "I", false) => self.slice("dPdu", range),
            ("P" | "Ps" | "I", true) => self.slice("dPdv", range),
            _ => None,
        }
    }

    fn space(&self, name: &str) -> Option<linalg::Mat> {
        self.spaces.get(name).copied()
    }
}

impl Points {
    /// Points `range` of a set value.
    fn slice(&self, name: &str, range: Range<usize>) -> Option<Values> {
        let (w, v) = self.values.get(name)?;
        let part = (0..*w)
            .flat_map(|c| v[c * self.n + range.start..c * self.n + range.end].iter())
            .map(|x| *x as f64)
            .collect();
        Some(Values::Varying(part))
    }
}

/// The outputs of a run: per output, its components as structure of
/// arrays (component c of point i at `c * n + i`).
#[derive(Clone, Debug)]
pub struct Outputs {
    n: usize,
    values: Vec<(String, Vec<f32>)>,
}

impl Outputs {
    /// Output names (`Ci`, `Oi`, output parameters), in kernel order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.values.iter().map(|(n, _)| n.as_str())
    }

    /// All components of an output (structure of arrays).
    pub fn get(&self, name: &str) -> Option<&[f32]> {
        self.values
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// A float output at point `i`.
    pub fn float(&self, name: &str, i: usize) -> Option<f32> {
        self.get(name)?.get(i).copied()
    }

    /// A triple output at point `i`.
    pub fn triple(&self, name: &str, i: usize) -> Option<[f32; 3]> {
        let v = self.get(name)?;
        if v.len() < 3 * self.n || i >= self.n {
            return None;
        }
        Some([v[i], v[self.n + i], v[2 * self.n + i]])
    }
}

/// Runs a shader on the points with the chosen backend. `random()` sees
/// the points' ids ([`Points::set_ids`]) on both backends.
pub fn run(shader: &CompiledShader, points: &Points, backend: Backend) -> Result<Outputs, Error> {
    run_with(shader, points, backend, &TextureCache::default())
}

/// [`run`] with the image textures of `textures` (a RIB scene's, say).
pub fn run_with(
    shader: &CompiledShader,
    points: &Points,
    backend: Backend,
    textures: &TextureCache,
) -> Result<Outputs, Error> {
    let n = points.n;
    let (values, offsets) = run_source(shader, points, n, &|i| points.id(i), backend, textures)?;
    let values = shader
        .ir()
        .outputs()
        .iter()
        .zip(&offsets)
        .map(|(o, base)| {
            let (b, w) = (*base as usize, o.ty.width());
            (o.name.clone(), values[b * n..(b + w) * n].to_vec())
        })
        .collect();
    Ok(Outputs { n, values })
}

/// Runs a shader's kernel on points `0..n` of any source, point i with
/// `random()` id `id(i)`: every output component as a row of `n` values,
/// and the row each output starts at (the runtime's own callers, such as
/// an imager reading the frame in place, use it without [`Points`]).
pub(crate) fn run_source(
    shader: &CompiledShader,
    src: &dyn kernel::Source,
    n: usize,
    id: &(dyn Fn(usize) -> u32 + Sync),
    backend: Backend,
    textures: &TextureCache,
) -> Result<(Vec<f32>, Vec<u32>), Error> {
    let k = shader.ir();
    let params = |name: &str, _: Range<usize>| {
        shader
            .param_inputs()
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| Values::Uniform(v.clone()))
    };
    let with_params = kernel::WithParams {
        src,
        params: &params,
    };
    let src: &dyn kernel::Source = &with_params;
    let input_error = |e: kernel::BindError| Error::Input(e.to_string());
    // Bind every input once up front, so a bad input is an `Input` error.
    kernel::bind_all::<f32>(k, src, 0..n.min(1)).map_err(input_error)?;
    match backend {
        Backend::Interpreter | Backend::Cpu | Backend::CpuScalar => {
            let opts = RunOptions {
                backend: backend.on_cpu(),
                textures: textures.clone(),
                ..RunOptions::default()
            };
            let run = kernel::run_batched::<f32>(k, n, src, id, &opts)
                .map_err(|e| run_error(shader, e))?;
            Ok((run.values, run.offsets))
        }
        Backend::Gpu(gpu) => {
            let m = shader.wgsl().map_err(|e| Error::Gpu(e.into()))?;
            let (varying, uniforms) = kernel::pack(k, &m.layout, src, n).map_err(input_error)?;
            let ids: Vec<u32> = (0..n).map(id).collect();
            let out = gpu
                .run(
                    k,
                    m,
                    &GpuBatch {
                        n,
                        inputs: &varying,
                        uniforms: &uniforms,
                        point_ids: &ids,
                        textures: Some(textures),
                        rays: None,
                    },
                    LOOP_BUDGET,
                )
                .map_err(Error::Gpu)?;
            Ok((out, m.layout.outputs.clone()))
        }
    }
}

/// The default scene's coordinate systems and the values of the
/// shader's parameter inputs.
struct SceneWithParams<'a> {
    scene: &'a Scene,
    params: &'a [(String, Vec<f64>)],
}

impl render::Uniforms for SceneWithParams<'_> {
    fn space(&self, name: &str) -> Option<linalg::Mat> {
        self.scene.space(name)
    }

    fn param(&self, name: &str) -> Option<&[f64]> {
        self.params
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }
}

/// Renders a surface shader on Salt's default scene (a sphere or a plane
/// in front of the camera, one sample per pixel). `Image::to_rgba8` gives
/// 8-bit RGBA.
pub fn render(
    shader: &CompiledShader,
    width: usize,
    height: usize,
    primitive: Primitive,
    backend: Backend,
) -> Result<Image, Error> {
    render_sampled(shader, width, height, 1, primitive, backend)
}

/// [`render`] with `samples` x `samples` samples a pixel (their mean).
pub fn render_sampled(
    shader: &CompiledShader,
    width: usize,
    height: usize,
    samples: usize,
    primitive: Primitive,
    backend: Backend,
) -> Result<Image, Error> {
    let points = width
        .saturating_mul(height)
        .saturating_mul(samples.saturating_mul(samples));
    if width == 0 || height == 0 || samples == 0 || points > render::MAX_POINTS {
        return Err(Error::Input(format!(
            "image size {width}x{height} with {samples}x{samples} samples is out of range (at most {} shading points)",
            render::MAX_POINTS
        )));
    }
    let scene = Scene::new(primitive);
    let pts = render::shading_points(&scene, width, height, samples);
    let uniforms = SceneWithParams {
        scene: &scene,
        params: shader.param_inputs(),
    };
    let window = pts.window.clone();
    // The far side shows through a transparent surface.
    let beyond = |rays: &[(usize, u32, f64)]| {
        render::scene_points_beyond(&scene, (width, height, samples), &window, rays)
    };
    match backend {
        Backend::Interpreter | Backend::Cpu | Backend::CpuScalar => {
            let opts = RunOptions {
                backend: backend.on_cpu(),
                ..RunOptions::default()
            };
            let shade = |_: usize, pts: &render::ShadingPoints| {
                render::shade_points::<f32>(shader.ir(), &uniforms, pts, &opts)
                    .map_err(|e| run_error(shader, e))
            };
            render::composite(&[pts], &window, shade, beyond)
        }
        Backend::Gpu(gpu) => {
            let m = shader.wgsl().map_err(|e| Error::Gpu(e.clone().into()))?;
            let shade = |_: usize, pts: &render::ShadingPoints| {
                render::shade_points_gpu(
                    gpu,
                    shader.ir(),
                    m,
                    &uniforms,
                    pts,
                    LOOP_BUDGET,
                    None,
                    None,
                )
                .map_err(Error::Gpu)
            };
            render::composite(&[pts], &window, shade, beyond)
        }
    }
}
