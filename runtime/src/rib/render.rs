//! Rendering a RIB scene: each object's shaders are found, connected into
//! one kernel ([`salt_compiler::lower::lower_network`]) and shaded at the
//! samples primary rays give it; samples are averaged into pixels (Ci
//! premultiplied, alpha from Oi), then the imager and `Exposure` apply.
//!
//! Choices where RenderMan leaves room:
//! - A shader named `NAME` is `NAME.sl` beside the RIB file, then in the
//!   `--shader-path`/`-I` directories, then in the RIB's `Option
//!   "searchpath" "shader"` entries (relative to the RIB file), then
//!   Salt's standard shaders.
//! - An object with no `Surface` gets `defaultsurface`. A surface's
//!   "shader" space is its object's space; a light's is the space where
//!   `LightSource` was called.
//! - Each sample composites its surfaces front to back (premultiplied
//!   "over") while a channel of its opacity is under 1, at most
//!   [`render::MAX_LAYERS`] of them: the rays that go on are cast again
//!   past their last hit ([`render::composite`]).
//! - `Displacement` is bump mapping: the shaders see the displaced P and
//!   N, but the silhouette is the primitive's.

use super::{Geometry, Object, RibScene, ShaderRef};
use crate::api;
use crate::backend::{Backend, LOOP_BUDGET};
use crate::gpu::GpuError;
use crate::kernel::{RunError, RunOptions};
use crate::render::{self, Image, ObjectUniforms, ShadingPoints, Window, MAX_POINTS};
use crate::scene::rays::{Caster, RayScene};
use crate::scene::world::World;
use crate::texture::TextureCache;
use salt_compiler::ast::Program;
use salt_compiler::backend::wgsl::GpuModule;
use salt_compiler::diag::Code;
use salt_compiler::diag::{Diagnostic, Diagnostics, SourceMap, Span};
use salt_compiler::ir::Kernel;
use salt_compiler::lower::{lower_network, Instance, Network};
use salt_compiler::preprocess::SearchPath;
use salt_compiler::source::{read_source, SourceError};
use salt_compiler::{stdlib, CompileOptions, CompiledShader};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Where shaders come from and how they compile.
#[derive(Clone, Debug)]
pub struct SceneOptions {
    /// `--shader-path` and `-I` directories, searched after the RIB's own.
    pub shader_paths: Vec<PathBuf>,
    /// Defines, include directories, noise method, tolerance.
    pub compile: CompileOptions,
    /// Let shaders read textures by absolute names or names with `..`
    /// (by default a scene's textures stay under its folder).
    pub allow_any_input: bool,
    /// Fold each object's parameter values and coordinate systems into
    /// its kernel (what rendering does). `false` reads them as inputs:
    /// the "specialization off" kernels of `salt bench --scenes`.
    pub specialize: bool,
}

impl Default for SceneOptions {
    fn default() -> Self {
        SceneOptions {
            shader_paths: Vec::new(),
            compile: CompileOptions::default(),
            allow_any_input: false,
            specialize: true,
        }
    }
}

/// A scene ready to shade: visibility, one kernel per object, the imager.
pub struct CompiledScene {
    pub scene: RibScene,
    pub world: World,
    /// Per object of [`RibScene::objects`].
    pub kernels: Vec<Kernel>,
    /// Per object, what the optimizer did to its kernel.
    pub optimizations: Vec<salt_compiler::ir::opt::Report>,
    /// Per object, its named coordinate systems (also folded into its
    /// kernel when specialized) and parameter inputs' values.
    pub uniforms: Vec<ObjectUniforms>,
    pub imager: Option<CompiledShader>,
    /// Sources of every shader and the RIB file, for diagnostics.
    pub sources: SourceMap,
    /// Warnings from the shaders.
    pub warnings: Diagnostics,
    /// The scene's image textures: found in the RIB's folder and its
    /// texture search path, loaded once for every backend.
    pub textures: TextureCache,
    /// Per object, whether its kernel reads `du`/`dv` (only then does
    /// visibility compute each sample's footprint).
    pub footprints: Vec<bool>,
    /// What rays cast from shaders meet: the objects that cast, diced
    /// (empty unless a kernel casts rays).
    pub rays: RayScene,
}

/// A shader found on disk or in the standard library.
struct Found {
    path: String,
    text: String,
    /// The warning for a file read as Latin-1.
    latin1: Option<String>,
}

/// Finds shader `name` (see the module docs for the order): the first
/// candidate file that exists decides (read within the source limits).
fn find(name: &str, dirs: &[PathBuf]) -> Result<Found, SourceError> {
    let file = if name.ends_with(".sl") {
        name.to_string()
    } else {
        format!("{name}.sl")
    };
    for d in dirs {
        let p = d.join(&file);
        if p.symlink_metadata().is_ok() {
            return read_source(&p).map(|read| Found {
                path: p.display().to_string(),
                latin1: read.latin1_warning(&p),
                text: read.text,
            });
        }
    }
    stdlib::standard_shader(name)
        .map(|text| Found {
            path: format!("<stdlib/shaders/{name}.sl>"),
            text: text.to_string(),
            latin1: None,
        })
        .ok_or_else(|| SourceError::NotFound(PathBuf::from(file)))
}

/// The diagnostic for a shader `find` did not give.
fn unavailable(e: SourceError, name: &str, span: Span, dirs: &[PathBuf]) -> Diagnostic {
    match e {
        SourceError::NotFound(_) => not_found(name, span, dirs),
        e => Diagnostic::error(
            Code::RibMissing,
            span,
            format!("cannot read shader `{name}`: {e}"),
        )
        .with_label("named here"),
    }
}

/// The directories shaders are searched in, in order.
fn search_dirs(rib_path: &Path, scene: &RibScene, opts: &SceneOptions) -> Vec<PathBuf> {
    let base = rib_path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut dirs = vec![base.clone()];
    dirs.extend(opts.shader_paths.iter().cloned());
    dirs.extend(
        scene
            .shader_paths
            .iter()
            .filter(|p| *p != "@")
            .map(|p| base.join(p)),
    );
    dirs
}

/// The shaders a scene names, each parsed once.
struct Library {
    programs: Vec<Program>,
    /// Index into `programs`; `None` when not found or not parsed.
    by_name: HashMap<String, Option<usize>>,
}

impl Library {
    /// Finds and parses each named shader (with the span naming it, for
    /// the error when it is not found).
    fn load<'r>(
        names: impl Iterator<Item = (&'r str, Option<Span>)>,
        dirs: &[PathBuf],
        sources: &mut SourceMap,
        opts: &CompileOptions,
        diags: &mut Diagnostics,
    ) -> Library {
        let resolver = SearchPath::files(opts.include_dirs.clone());
        let mut lib = Library {
            programs: Vec::new(),
            by_name: HashMap::new(),
        };
        for (name, span) in names {
            if lib.by_name.contains_key(name) {
                continue;
            }
            let index = match find(name, dirs) {
                Err(e) => {
                    diags.push(unavailable(e, name, span.unwrap_or_default(), dirs));
                    None
                }
                Ok(found) => {
                    if let Some(w) = &found.latin1 {
                        diags.push(Diagnostic::warning(
                            Code::Lenient,
                            span.unwrap_or_default(),
                            w.clone(),
                        ));
                    }
                    let parsed = salt_compiler::parse_shader(
                        sources,
                        &found.path,
                        &found.text,
                        opts,
                        &resolver,
                    );
                    diags.extend(parsed.diagnostics);
                    parsed.program.map(|p| {
                        lib.programs.push(p);
                        lib.programs.len() - 1
                    })
                }
            };
            lib.by_name.insert(name.to_string(), index);
        }
        lib
    }

    fn get(&self, name: &str) -> Option<&Program> {
        self.by_name
            .get(name)
            .copied()
            .flatten()
            .map(|i| &self.programs[i])
    }
}

fn not_found(name: &str, span: Span, dirs: &[PathBuf]) -> Diagnostic {
    let searched: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
    Diagnostic::error(
        Code::RibMissing,
        span,
        format!("cannot find shader `{name}`"),
    )
    .with_label("no such shader")
    .with_note(format!(
        "looked for {name}.sl in: {}, and among Salt's standard shaders",
        searched.join(", ")
    ))
    .with_note("help: add its directory with --shader-path DIR")
}

/// What RenderMan renders an object with when it names no surface.
const DEFAULT_SURFACE: &str = "defaultsurface";

/// Compiles every object's shaders. `sources` holds the RIB file (its
/// spans are in `scene`); on failure the diagnostics say why.
pub fn compile_scene(
    scene: RibScene,
    rib_path: &Path,
    mut sources: SourceMap,
    opts: &SceneOptions,
) -> Result<CompiledScene, (SourceMap, Diagnostics)> {
    let mut diags = Diagnostics::default();
    let dirs = search_dirs(rib_path, &scene, opts);
    let mut refs: Vec<&ShaderRef> = Vec::new();
    for o in &scene.objects {
        let a = &o.attributes;
        refs.extend(
            [&a.surface, &a.displacement, &a.atmosphere]
                .into_iter()
                .flatten(),
        );
    }
    refs.extend(scene.lights.iter().map(|l| &l.shader));
    let names = refs
        .iter()
        .map(|r| (r.name.as_str(), Some(r.span)))
        .chain([(DEFAULT_SURFACE, None)]);
    let lib = Library::load(names, &dirs, &mut sources, &opts.compile, &mut diags);
    if diags.has_errors() {
        return Err((sources, diags));
    }
    // Textures first: textureinfo() looks at the files as shaders compile.
    let base = rib_path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut texture_dirs = vec![base.clone()];
    texture_dirs.extend(
        scene
            .texture_paths
            .iter()
            .filter(|p| *p != "@")
            .map(|p| base.join(p)),
    );
    let textures = if opts.allow_any_input {
        TextureCache::new(texture_dirs)
    } else {
        TextureCache::confined(texture_dirs)
    };
    let mut world = scene.world();
    let mut scene_spaces: Vec<(String, [f64; 16])> =
        scene.spaces.iter().map(|(n, m)| (n.clone(), *m)).collect();
    scene_spaces.extend(world.camera.spaces());
    let mut kernels = Vec::new();
    let mut optimizations = Vec::new();
    let mut uniforms = Vec::new();
    for o in &scene.objects {
        let mut lower = opts.compile.lower.clone();
        lower.lights.clear();
        lower.spaces = scene_spaces.clone();
        lower.spaces.push(("object".into(), o.to_camera));
        lower.spaces.push(("shader".into(), o.to_camera));
        lower.queries = scene.queries(&o.attributes);
        lower.texture_files = Some(textures.files());
        let spaces = lower.spaces.iter().cloned().collect();
        if !opts.specialize {
            // Read as inputs, bound from `uniforms` at run time.
            lower.spaces.clear();
            lower.params_as_inputs = true;
        }
        let (lowered, d) = lower_network(&network(&scene, o, &lib), &lower);
        diags.extend(d);
        if let Some(l) = lowered {
            kernels.push(l.kernel);
            optimizations.push(l.optimization);
            uniforms.push(ObjectUniforms {
                spaces,
                params: l.param_inputs,
            });
        }
    }
    // Visibility models only the derivatives the kernels read.
    use salt_compiler::ir::InputKind;
    for (placed, k) in world.objects.iter_mut().zip(&kernels) {
        placed.normal_derivatives = k
            .inputs()
            .iter()
            .any(|i| matches!(&i.kind, InputKind::Tangent { of, .. } if of == "N" || of == "Ng"));
    }
    let footprints = kernels
        .iter()
        .map(|k: &Kernel| {
            k.inputs()
                .iter()
                .any(|i| i.is_global("du") || i.is_global("dv"))
        })
        .collect();
    let imager = scene.imager.as_ref().and_then(|r| {
        let mut compile = opts.compile.clone();
        compile.lower.queries = scene.queries(&Default::default());
        compile_imager(r, &dirs, &compile, &mut diags)
    });
    if diags.has_errors() {
        return Err((sources, diags));
    }
    for k in kernels
        .iter()
        .chain(imager.as_ref().map(CompiledShader::ir))
    {
        for w in textures.warnings(k) {
            diags.push(w);
        }
    }
    let rays = ray_scene(&scene, &world, &kernels, &mut diags);
    Ok(CompiledScene {
        rays,
        world,
        kernels,
        optimizations,
        uniforms,
        imager,
        sources,
        warnings: diags,
        textures,
        footprints,
        scene,
    })
}

/// The scene that rays cast from the kernels meet: the objects that cast
/// shadows, each letting through 1 - its `Opacity`; empty when no kernel
/// casts rays (nothing is diced), or, with a warning, when the scene
/// dices into more triangles than a ray scene holds.
fn ray_scene(
    scene: &RibScene,
    world: &World,
    kernels: &[Kernel],
    diags: &mut Diagnostics,
) -> RayScene {
    if !kernels.iter().any(Kernel::uses_rays) {
        return RayScene::default();
    }
    let casters: Vec<Caster> = scene
        .objects
        .iter()
        .map(|o| Caster {
            visible: o.attributes.casts_shadows,
            transmittance: o.attributes.opacity.map(|a| 1.0 - a),
        })
        .collect();
    RayScene::build(world, &casters).unwrap_or_else(|e| {
        let at = scene.objects.first().map(|o| o.span).unwrap_or_default();
        diags.push(Diagnostic::warning(Code::Unsupported, at, e.to_string()));
        RayScene::default()
    })
}

/// The shaders bound to object `o` (each in its shader space), from the
/// parsed `lib`.
fn network<'l>(scene: &RibScene, o: &Object, lib: &'l Library) -> Network<'l> {
    let instance = |name: &str, params: &[(String, salt_compiler::ParamValue)], space, span| {
        lib.get(name).map(|p| Instance {
            program: p,
            shader: None,
            params: params.to_vec(),
            shader_space: Some(space),
            span,
        })
    };
    let bound = |r: &ShaderRef| instance(&r.name, &r.params, r.to_camera, Some(r.span));
    let a = &o.attributes;
    Network {
        displacement: a.displacement.as_ref().and_then(bound),
        surface: match &a.surface {
            Some(r) => bound(r),
            None => instance(DEFAULT_SURFACE, &[], o.to_camera, None),
        },
        lights: a
            .lights
            .iter()
            .filter_map(|&l| bound(&scene.lights[l].shader))
            .collect(),
        atmosphere: a.atmosphere.as_ref().and_then(bound),
    }
}

/// The scene's imager, compiled on its own (it runs on pixels, not on
/// objects).
fn compile_imager(
    r: &ShaderRef,
    dirs: &[PathBuf],
    opts: &CompileOptions,
    diags: &mut Diagnostics,
) -> Option<CompiledShader> {
    let found = match find(&r.name, dirs) {
        Ok(f) => {
            if let Some(w) = &f.latin1 {
                diags.push(Diagnostic::warning(Code::Lenient, r.span, w.clone()));
            }
            f
        }
        Err(e) => {
            diags.push(unavailable(e, &r.name, r.span, dirs));
            return None;
        }
    };
    let mut o = opts.clone();
    o.lower.params = r.params.clone();
    match CompiledShader::compile(&found.path, &found.text, &o) {
        Ok(s) if s.kind() == salt_compiler::ast::ShaderKind::Imager => Some(s),
        Ok(s) => {
            diags.push(Diagnostic::error(
                Code::Network,
                r.span,
                format!(
                    "`{}` is a {} shader, but it is bound as the imager",
                    r.name,
                    s.kind().name()
                ),
            ));
            None
        }
        Err(e) => {
            diags.push(
                Diagnostic::error(
                    Code::Network,
                    r.span,
                    format!("imager `{}` does not compile", r.name),
                )
                .with_note(e.to_string()),
            );
            None
        }
    }
}

/// Pixel samples along x and y (`PixelSamples`, 1 to 16 each).
pub fn samples(scene: &RibScene) -> (usize, usize) {
    let f = |v: f64| (v.round() as usize).clamp(1, 16);
    (f(scene.pixel_samples.0), f(scene.pixel_samples.1))
}

/// Whether the scene's frame is within [`MAX_POINTS`] samples.
fn check_size(cs: &CompiledScene) -> Result<(), SceneError> {
    let (w, h) = (cs.scene.width, cs.scene.height);
    let (sx, sy) = samples(&cs.scene);
    if w * h * sx * sy > MAX_POINTS {
        return Err(SceneError::TooLarge {
            width: w,
            height: h,
            samples: (sx, sy),
        });
    }
    Ok(())
}

/// The shading points of each object in `window`: every sample of every
/// pixel there whose nearest hit is that object, with its pixel
/// footprint.
pub fn visibility(cs: &CompiledScene, window: &Window) -> Result<Vec<ShadingPoints>, SceneError> {
    check_size(cs)?;
    let mut points = render::visibility(&cs.world, samples(&cs.scene), &surfaces(cs), window);
    map_texture_coordinates(cs, &mut points);
    Ok(points)
}

/// What visibility needs of each object besides its geometry.
fn surfaces(cs: &CompiledScene) -> Vec<render::Surface> {
    cs.scene
        .objects
        .iter()
        .zip(&cs.footprints)
        .map(|(o, footprint)| render::Surface {
            color: o.attributes.color,
            opacity: o.attributes.opacity,
            footprint: *footprint,
        })
        .collect()
}

/// `TextureCoordinates` on the parametric primitives (meshes take theirs
/// when they are read).
fn map_texture_coordinates(cs: &CompiledScene, points: &mut [ShadingPoints]) {
    for (o, pts) in cs.scene.objects.iter().zip(points) {
        let tc = &o.attributes.texture_coordinates;
        if *tc == super::DEFAULT_TEXTURE_COORDINATES || matches!(o.geometry, Geometry::Mesh { .. })
        {
            continue;
        }
        let h = &mut pts.hits;
        for k in 0..h.len() {
            let ([s, t], [[ss, st], [ts, tt]]) = super::map_texture_coordinates(tc, h.s[k], h.t[k]);
            let (dsdu, dsdv, dtdu, dtdv) = (h.dsdu[k], h.dsdv[k], h.dtdu[k], h.dtdv[k]);
            h.s[k] = s;
            h.t[k] = t;
            h.dsdu[k] = ss * dsdu + st * dtdu;
            h.dsdv[k] = ss * dsdv + st * dtdv;
            h.dtdu[k] = ts * dsdu + tt * dtdu;
            h.dtdv[k] = ts * dsdv + tt * dtdv;
        }
    }
}

/// Why a scene does not render.
#[derive(Debug)]
pub enum SceneError {
    /// More shading points than [`MAX_POINTS`].
    TooLarge {
        width: usize,
        height: usize,
        samples: (usize, usize),
    },
    /// An object's kernel stopped (an endless loop); `rendered` shows it
    /// at its place in the shader where it has one.
    Run {
        error: RunError,
        rendered: String,
    },
    Gpu(GpuError),
    /// The imager failed.
    Imager(api::Error),
    /// The image could not be written.
    Output(render::SaveError),
}

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SceneError::TooLarge {
                width,
                height,
                samples: (sx, sy),
            } => write!(
                f,
                "{width}x{height} pixels with {sx}x{sy} samples is more than {MAX_POINTS} shading points"
            ),
            SceneError::Run { rendered, .. } => f.write_str(rendered.trim_end()),
            SceneError::Gpu(e) => write!(f, "{e}"),
            SceneError::Imager(e) => write!(f, "imager: {e}"),
            SceneError::Output(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for SceneError {}

/// Renders the whole frame into one image (see [`render_strips`]).
pub fn render(cs: &CompiledScene, backend: Backend) -> Result<Image, SceneError> {
    let crop = crop_window(&cs.scene);
    let (w, h) = (crop.width(), crop.height());
    let mut image = Image {
        width: w,
        height: h,
        rgba: Vec::with_capacity(w * h),
    };
    render_strips(cs, backend, |_, strip| {
        image.rgba.extend_from_slice(&strip.rgba);
        Ok(())
    })?;
    Ok(image)
}

/// The pixels a scene renders: its `CropWindow` of the frame (RISpec's
/// rounding: from ceil(res * min) to ceil(res * max) - 1), the whole
/// frame by default. The image written is this window.
pub fn crop_window(scene: &RibScene) -> render::Window {
    let [x0, x1, y0, y1] = scene.crop_window;
    let span = |res: usize, lo: f64, hi: f64| {
        let last = res.saturating_sub(1) as f64;
        let first = (res as f64 * lo).ceil().clamp(0.0, last) as usize;
        let end = ((res as f64 * hi).ceil() - 1.0).clamp(0.0, last) as usize + 1;
        first..end.max(first + 1)
    };
    render::Window {
        columns: span(scene.width, x0, x1),
        rows: span(scene.height, y0, y1),
    }
}

/// Renders the scene tile by tile ([`render::tiles`]): visibility, then
/// [`shade`], for each tile; `strip` receives each band of whole rows
/// (its first row and its pixels), top to bottom. Memory is bounded by
/// the tile, whatever the frame's size.
pub fn render_strips(
    cs: &CompiledScene,
    backend: Backend,
    mut strip: impl FnMut(usize, Image) -> Result<(), SceneError>,
) -> Result<(), SceneError> {
    check_size(cs)?;
    let crop = crop_window(&cs.scene);
    let (sx, sy) = samples(&cs.scene);
    let shading = Shading::new(cs, backend)?;
    let mut strips = render::Strips::spanning(crop.columns.clone());
    for tile in render::tiles_in(&crop, sx * sy) {
        let points = visibility(cs, &tile)?;
        let image = shade_prepared(cs, &points, &shading)?;
        if let Some((first_row, done)) = strips.add(&tile, &image) {
            strip(first_row, done)?;
        }
    }
    Ok(())
}

/// Shades each object's points (of one window) on `backend`, then
/// applies the imager and exposure: the window's pixels.
pub fn shade(
    cs: &CompiledScene,
    points: &[ShadingPoints],
    backend: Backend,
) -> Result<Image, SceneError> {
    shade_prepared(cs, points, &Shading::new(cs, backend)?)
}

/// A backend ready to shade a scene's tiles: for the GPU, each kernel's
/// module, emitted once for every tile.
struct Shading<'g> {
    backend: Backend<'g>,
    modules: Vec<GpuModule>,
}

impl<'g> Shading<'g> {
    fn new(cs: &CompiledScene, backend: Backend<'g>) -> Result<Shading<'g>, SceneError> {
        let modules = match backend {
            Backend::Gpu(_) => cs
                .kernels
                .iter()
                .map(salt_compiler::backend::wgsl::emit)
                .collect::<Result<_, _>>()
                .map_err(|e| SceneError::Gpu(e.into()))?,
            Backend::Interpreter | Backend::Cpu | Backend::CpuScalar => Vec::new(),
        };
        Ok(Shading { backend, modules })
    }
}

/// Each point's `Ci` and `Oi` for object `i` at `pts` (a kernel that
/// does not `trace`).
fn shade_one(
    cs: &CompiledScene,
    shading: &Shading,
    i: usize,
    pts: &ShadingPoints,
    opts: &RunOptions,
) -> Result<Vec<[f32; 6]>, SceneError> {
    match shading.backend {
        Backend::Gpu(gpu) => render::shade_points_gpu(
            gpu,
            &cs.kernels[i],
            &shading.modules[i],
            &cs.uniforms[i],
            pts,
            LOOP_BUDGET,
            Some(&cs.textures),
            Some(&cs.rays),
        )
        .map_err(SceneError::Gpu),
        Backend::Interpreter | Backend::Cpu | Backend::CpuScalar => {
            render::shade_points::<f32>(&cs.kernels[i], &cs.uniforms[i], pts, opts).map_err(
                |error| SceneError::Run {
                    rendered: error
                        .render(&cs.sources)
                        .unwrap_or_else(|| error.to_string()),
                    error,
                },
            )
        }
    }
}

/// [`shade`] on a prepared backend.
fn shade_prepared(
    cs: &CompiledScene,
    points: &[ShadingPoints],
    shading: &Shading,
) -> Result<Image, SceneError> {
    let textures = &cs.textures;
    let opts = RunOptions {
        backend: shading.backend.on_cpu(),
        textures: textures.clone(),
        rays: cs.rays.clone(),
        ..RunOptions::default()
    };
    let Some(window) = points.first().map(|p| p.window.clone()) else {
        return Ok(Image {
            width: 0,
            height: 0,
            rgba: Vec::new(),
        });
    };
    let surfaces = surfaces(cs);
    let visible: Vec<bool> = cs
        .scene
        .objects
        .iter()
        .map(|o| o.attributes.trace_visible)
        .collect();
    let trace_scene = render::traced::TraceScene {
        world: &cs.world,
        visible: &visible,
        kernels: &cs.kernels,
        surfaces: &surfaces,
        max_depth: cs.scene.trace_max_depth,
    };
    let run_error = |error: RunError| SceneError::Run {
        rendered: error
            .render(&cs.sources)
            .unwrap_or_else(|| error.to_string()),
        error,
    };
    // One run of object j's kernel with the colours its `trace` calls saw.
    let run_object = |j: usize,
                      pts: &ShadingPoints,
                      depth: u32,
                      seen: &render::traced::Seen|
     -> Result<(Vec<f32>, Vec<u32>), SceneError> {
        let inner = render::ScenePoints {
            pts,
            uniforms: &cs.uniforms[j],
        };
        let n = pts.hits.len();
        let params = |name: &str, range| render::traced::seen_values(seen, depth, n, name, range);
        let src = crate::kernel::WithParams {
            src: &inner,
            params: &params,
        };
        match shading.backend {
            Backend::Gpu(gpu) => {
                let m = &shading.modules[j];
                let out = render::run_source_gpu(
                    gpu,
                    &cs.kernels[j],
                    m,
                    &src,
                    pts,
                    LOOP_BUDGET,
                    Some(textures),
                    Some(&cs.rays),
                )
                .map_err(SceneError::Gpu)?;
                Ok((out, m.layout.outputs.clone()))
            }
            Backend::Interpreter | Backend::Cpu | Backend::CpuScalar => {
                let id = |q: usize| render::point_id(pts, q);
                let run = crate::kernel::run_batched::<f32>(&cs.kernels[j], n, &src, &id, &opts)
                    .map_err(run_error)?;
                Ok((run.values, run.offsets))
            }
        }
    };
    let mut image = render::composite(
        points,
        &window,
        |i, pts| {
            if render::traced::traces(&cs.kernels[i]) {
                return render::traced::shade(&trace_scene, i, pts, 0, &run_object);
            }
            shade_one(cs, shading, i, pts, &opts)
        },
        |rays| {
            let mut next =
                render::visibility_beyond(&cs.world, samples(&cs.scene), &surfaces, &window, rays);
            map_texture_coordinates(cs, &mut next);
            next
        },
    )?;
    if let Some(imager) = &cs.imager {
        apply_imager(imager, &mut image, &window, cs, shading.backend)?;
    }
    let (gain, gamma) = cs.scene.exposure;
    if gain != 1.0 || gamma != 1.0 {
        use rayon::prelude::*;
        image.rgba.par_iter_mut().for_each(|p| {
            for c in &mut p[..3] {
                *c = (c.max(0.0) * gain as f32).powf(1.0 / gamma as f32);
            }
        });
    }
    Ok(image)
}

/// Runs the imager once per pixel: `Ci` (premultiplied), `Oi` and
/// `alpha` in, `P` the raster position of the pixel centre. An imager's
/// current space is raster space, so "screen" and "NDC" are given
/// relative to it.
fn apply_imager(
    imager: &CompiledShader,
    image: &mut Image,
    window: &Window,
    cs: &CompiledScene,
    backend: Backend,
) -> Result<(), SceneError> {
    let camera = &cs.world.camera;
    let spaces = camera.spaces();
    let raster_to_camera = spaces
        .iter()
        .find(|(s, _)| s == "raster")
        .expect("raster")
        .1;
    let camera_to_raster = crate::linalg::inverse(&raster_to_camera);
    let pixels = FramePixels {
        rgba: &image.rgba,
        window,
        spaces: spaces
            .iter()
            .map(|(name, to_camera)| {
                (
                    name.clone(),
                    crate::linalg::mul(to_camera, &camera_to_raster),
                )
            })
            .collect(),
    };
    let n = image.rgba.len();
    // The frame's index of the window's pixel `i` is its `random()` id.
    let indexing = window.indexing(cs.scene.width);
    let (values, offsets) = api::run_source(
        imager,
        &pixels,
        n,
        &|i| indexing.frame_pixel(i) as u32,
        backend,
        &cs.textures,
    )
    .map_err(SceneError::Imager)?;
    let row = |name: &str, width: usize| {
        let o = imager
            .ir()
            .outputs()
            .iter()
            .position(|o| o.name == name && o.ty.width() == width)?;
        let b = offsets[o] as usize;
        Some(&values[b * n..(b + width) * n])
    };
    if let Some(ci) = row("Ci", 3) {
        for (i, p) in image.rgba.iter_mut().enumerate() {
            for c in 0..3 {
                p[c] = ci[c * n + i];
            }
        }
    }
    if let Some(alpha) = row("alpha", 1) {
        for (p, a) in image.rgba.iter_mut().zip(alpha) {
            p[3] = *a;
        }
    }
    Ok(())
}

/// An imager's inputs, read from the frame in place: `Ci` (premultiplied)
/// and `alpha` from the pixels, `Oi` the alpha in every channel, `P` the
/// raster position of the pixel centre; other globals take RSL's
/// defaults. Point i is pixel i of the window, row by row.
struct FramePixels<'a> {
    rgba: &'a [[f32; 4]],
    window: &'a Window,
    /// Space-to-raster matrices (an imager's current space is raster).
    spaces: HashMap<String, crate::linalg::Mat>,
}

impl crate::kernel::Source for FramePixels<'_> {
    fn global(
        &self,
        name: &str,
        width: usize,
        range: std::ops::Range<usize>,
    ) -> Option<crate::kernel::Values> {
        // The frame is f32: its rows are exact in either precision.
        let pixels = &self.rgba[range.clone()];
        let mut values = Vec::with_capacity(width * pixels.len());
        match name {
            "Ci" => {
                for c in 0..width {
                    values.extend(pixels.iter().map(|p| p[c]));
                }
            }
            "Oi" | "alpha" => {
                for _ in 0..width {
                    values.extend(pixels.iter().map(|p| p[3]));
                }
            }
            "P" | "Ps" => {
                // Walk the window's rows from the range's first pixel
                // (no division per pixel).
                let columns = &self.window.columns;
                let (x0, y0) = self.window.position(range.start);
                let (mut x, mut y) = (
                    Vec::with_capacity(range.len()),
                    Vec::with_capacity(range.len()),
                );
                let mut at = (x0, y0);
                for _ in range.clone() {
                    x.push(at.0 as f32 + 0.5);
                    y.push(at.1 as f32 + 0.5);
                    at.0 += 1;
                    if at.0 == columns.end {
                        at = (columns.start, at.1 + 1);
                    }
                }
                for c in 0..width {
                    match c {
                        0 => values.extend_from_slice(&x),
                        1 => values.extend_from_slice(&y),
                        _ => values.resize(values.len() + pixels.len(), 0.0),
                    }
                }
            }
            _ => return None,
        }
        Some(crate::kernel::Values::VaryingF32(values))
    }

    fn tangent(
        &self,
        _of: &str,
        _wrt_v: bool,
        _width: usize,
        _range: std::ops::Range<usize>,
    ) -> Option<crate::kernel::Values> {
        None
    }

    fn space(&self, name: &str) -> Option<crate::linalg::Mat> {
        self.spaces.get(name).copied()
    }
}

/// The file a scene renders to without `-o`: its `Display` name with a
/// `.png` extension (Salt writes PNG whatever the display driver), under
/// `out_dir`. A RIB comes from elsewhere, so unless `allow_any` its name
/// may not leave `out_dir`: an absolute name or one with `..` is an error
/// at the `Display` request.
pub fn default_output(
    scene: &RibScene,
    out_dir: &Path,
    allow_any: bool,
) -> Result<PathBuf, salt_compiler::diag::Diagnostic> {
    let name = scene.display.as_deref().unwrap_or("out.png");
    // A name Salt can write as it is (.tif, .exr, .hdr, .png) is kept;
    // another (a display driver's name, .pic, .jpg) becomes .png.
    let path = match render::ImageFormat::of(Path::new(name)) {
        Some(_) => PathBuf::from(name),
        None => Path::new(name).with_extension("png"),
    };
    let escapes = path.is_absolute()
        || path.components().any(|c| {
            !matches!(
                c,
                std::path::Component::Normal(_) | std::path::Component::CurDir
            )
        });
    if escapes && !allow_any {
        return Err(salt_compiler::diag::Diagnostic::error(Code::RibOutside,
            scene.display_span.unwrap_or_default(),
            format!("`Display \"{name}\"` would write outside the output directory"),
        )
        .with_label("named here")
        .with_note(
            "help: pass -o FILE, or --allow-any-output to write where the scene says (as PRMan does)",
        ));
    }
    Ok(out_dir.join(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Without `-o` a scene renders to its `Display` name: as it is when
    /// Salt writes that format (TIFF, EXR, HDR, PNG), else as PNG.
    #[test]
    fn the_default_output_is_the_display_name() {
        let here = Path::new("");
        let mut scene = RibScene::default();
        assert_eq!(
            default_output(&scene, here, false).unwrap(),
            PathBuf::from("out.png")
        );
        for (display, file) in [
            ("frames/teapot.0001.tif", "renders/frames/teapot.0001.tif"),
            ("beauty.exr", "renders/beauty.exr"),
            ("sky.hdr", "renders/sky.hdr"),
            ("shot.pic", "renders/shot.png"),
            ("framebuffer", "renders/framebuffer.png"),
        ] {
            scene.display = Some(display.into());
            assert_eq!(
                default_output(&scene, Path::new("renders"), false).unwrap(),
                PathBuf::from(file)
            );
        }
    }

    /// A RIB's `Display` stays under the output directory unless allowed.
    #[test]
    fn display_names_do_not_escape_the_output_directory() {
        let here = Path::new("");
        for name in ["/etc/x", "../../x", "/dev/null", "a/../../b.tif"] {
            let scene = RibScene {
                display: Some(name.into()),
                ..RibScene::default()
            };
            let e = default_output(&scene, here, false).unwrap_err();
            assert!(
                e.message
                    .contains("would write outside the output directory"),
                "{name}"
            );
            assert!(default_output(&scene, here, true).is_ok(), "{name}");
        }
    }
}
