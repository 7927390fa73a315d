//! The RIB reader: RenderMan Interface Bytestream scenes into a
//! [`RibScene`] (camera, lights, objects with their attributes and
//! shaders), with codespan diagnostics for bad scenes.
//!
//! Requests are parsed into positional arguments and parameter lists
//! (`"Ka" [0.5]`, `"float Kd" 0.7`, types from `Declare` or inline, RIB's
//! standard declarations otherwise). Requests with no effect on a
//! shading-focused render (`ShadingRate`, `Hider`, `PixelFilter`, ...)
//! and requests Salt does not know are reported once each as ignored,
//! never as errors. Errors (exit 1 from `salt check`): unbalanced or
//! mismatched blocks, arguments of the wrong kind or count, an
//! unterminated string or array, a parameter value of the wrong type, a
//! `Format` beyond 16384 pixels a side.

mod lexer;
pub mod preview;
mod primitives;
mod reader;
pub mod render;
mod requests;
mod syntax;

use crate::linalg::{self, Mat};
use reader::Reader;
use salt_compiler::diag::Code;
use salt_compiler::diag::{Diagnostic, Diagnostics, SourceMap, Span};
use salt_compiler::ParamValue;
use std::collections::{HashMap, HashSet};

/// A shader named by `Surface`, `LightSource`, ... with its parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct ShaderRef {
    pub name: String,
    pub params: Vec<(String, ParamValue)>,
    pub span: Span,
    /// Its "shader" space: the coordinate system current at the request
    /// (RISpec), to camera space. `Surface "wood"` before a `Translate`
    /// keeps the grain in place while the object moves through it.
    pub to_camera: Mat,
}

pub use crate::scene::geometry::{Geometry, Projection, VertexColors, View};
pub use reader::{MAX_ARCHIVE_DEPTH, MAX_ARCHIVE_READS, MAX_PRIMITIVES, MAX_SCENE_BYTES, MAX_SIDE};

/// The attributes of an object when it was declared.
#[derive(Clone, Debug, PartialEq)]
pub struct Attributes {
    pub surface: Option<ShaderRef>,
    pub displacement: Option<ShaderRef>,
    pub atmosphere: Option<ShaderRef>,
    pub color: [f64; 3],
    pub opacity: [f64; 3],
    pub two_sided: bool,
    /// `ReverseOrientation`/`Orientation "inside"` flips normals.
    pub reversed: bool,
    /// Lights on for this object (by index into [`RibScene::lights`]).
    pub lights: Vec<usize>,
    /// `ShadingRate` (Salt shades per sample; shaders may ask).
    pub shading_rate: f64,
    /// `Attribute "identifier" "name"`.
    pub identifier: Option<String>,
    /// `Attribute "displacementbound" "sphere"` (object space).
    pub displacement_bound: f64,
    /// `Attribute "user" ...` values, for `attribute("user:NAME", v)`.
    pub user: Vec<(String, ParamValue)>,
    /// `Basis` (u, v) for bicubic patches and cubic curves.
    pub basis: [crate::scene::tessellate::Basis; 2],
    /// Whether rays cast from shaders (`shadow`, `transmission`,
    /// `occlusion`) meet the object: `Attribute "visibility"
    /// "transmission"` (1 or 0; or "opaque"/"Os" and "transparent", the
    /// older spelling) or BMRT's `Attribute "render" "casts_shadows"`
    /// ("none" turns it off). On by default, as in BMRT.
    pub casts_shadows: bool,
    /// `Attribute "visibility" "trace"` (1 or 0): whether `trace` rays
    /// see the object. On by default, as `casts_shadows` is.
    pub trace_visible: bool,
    /// `TextureCoordinates`: s, t at the parametric corners (0, 0),
    /// (1, 0), (0, 1), (1, 1) of quadrics and patches.
    pub texture_coordinates: [[f64; 2]; 4],
}

/// The deepest `Option "trace" "maxdepth"` a scene may ask for.
pub const MAX_TRACE_DEPTH: u32 = 32;

/// RenderMan's default texture coordinates: s = u, t = v.
pub const DEFAULT_TEXTURE_COORDINATES: [[f64; 2]; 4] =
    [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];

/// Where default texture coordinates (s0, t0) go under
/// `TextureCoordinates` `tc` (bilinear in the corners), and the
/// derivatives of (s, t) with respect to (s0, t0): [[ds/ds0, ds/dt0],
/// [dt/ds0, dt/dt0]].
pub fn map_texture_coordinates(tc: &[[f64; 2]; 4], s0: f64, t0: f64) -> ([f64; 2], [[f64; 2]; 2]) {
    let w = [
        (1.0 - s0) * (1.0 - t0),
        s0 * (1.0 - t0),
        (1.0 - s0) * t0,
        s0 * t0,
    ];
    let dw_ds = [-(1.0 - t0), 1.0 - t0, -t0, t0];
    let dw_dt = [-(1.0 - s0), -s0, 1.0 - s0, s0];
    let blend = |c: usize, w: &[f64; 4]| (0..4).map(|k| tc[k][c] * w[k]).sum::<f64>();
    (
        [blend(0, &w), blend(1, &w)],
        [
            [blend(0, &dw_ds), blend(0, &dw_dt)],
            [blend(1, &dw_ds), blend(1, &dw_dt)],
        ],
    )
}

impl Default for Attributes {
    fn default() -> Self {
        Attributes {
            surface: None,
            displacement: None,
            atmosphere: None,
            color: [1.0; 3],
            opacity: [1.0; 3],
            two_sided: true,
            reversed: false,
            lights: Vec::new(),
            shading_rate: 1.0,
            identifier: None,
            displacement_bound: 0.0,
            user: Vec::new(),
            basis: [crate::scene::tessellate::Basis::BEZIER; 2],
            texture_coordinates: DEFAULT_TEXTURE_COORDINATES,
            casts_shadows: true,
            trace_visible: true,
        }
    }
}

/// One object: geometry, object-to-camera transform, attributes.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub geometry: Geometry,
    pub to_camera: Mat,
    pub attributes: Attributes,
    pub span: Span,
}

/// A light source and where it was declared.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    pub shader: ShaderRef,
    /// The light's handle (a number or a name), for `Illuminate`.
    pub handle: String,
}

/// A parsed RIB scene (the first frame).
#[derive(Clone, Debug, PartialEq)]
pub struct RibScene {
    pub width: usize,
    pub height: usize,
    pub pixel_aspect: f64,
    pub projection: Projection,
    pub screen_window: Option<[f64; 4]>,
    pub clipping: (f64, f64),
    pub pixel_samples: (f64, f64),
    /// (gain, gamma).
    pub exposure: (f64, f64),
    /// `Display` file name (the default output).
    pub display: Option<String>,
    /// Where the `Display` request is.
    pub display_span: Option<Span>,
    pub lights: Vec<Light>,
    pub objects: Vec<Object>,
    pub imager: Option<ShaderRef>,
    /// `CoordinateSystem` spaces, as space-to-camera matrices.
    pub spaces: HashMap<String, Mat>,
    /// `Option "searchpath" "shader"` entries.
    pub shader_paths: Vec<String>,
    /// `Option "searchpath" "texture"` entries.
    pub texture_paths: Vec<String>,
    /// `CropWindow` (xmin, xmax, ymin, ymax in NDC).
    pub crop_window: [f64; 4],
    /// `FrameAspectRatio`, when given.
    pub frame_aspect: Option<f64>,
    /// `Shutter` (open, close).
    pub shutter: [f64; 2],
    /// `Option "user" ...` values, for `option("user:NAME", v)`.
    pub user_options: Vec<(String, ParamValue)>,
    /// `Option "trace" "maxdepth"`: how many bounces `trace` follows
    /// (PRMan's default, 10; at most [`MAX_TRACE_DEPTH`]). A ray past it
    /// sees black.
    pub trace_max_depth: u32,
    /// The number of every `FrameBegin`, in order (empty: one unnamed
    /// frame).
    pub frames: Vec<i64>,
}

impl RibScene {
    /// The scene's objects placed before its camera, for ray casting.
    pub fn world(&self) -> crate::scene::world::World {
        use crate::scene::world::{Placement, World};
        let placements = self.objects.iter().map(|o| Placement {
            geometry: &o.geometry,
            to_camera: o.to_camera,
            reversed: o.attributes.reversed,
            two_sided: o.attributes.two_sided,
        });
        World::new(crate::scene::camera::Camera::new(&self.view()), placements)
    }

    /// What `option()` and `attribute()` answer for the shaders of an
    /// object with attributes `a` (RISpec's names; PRMan's for the
    /// attributes beyond it). The imager sees the default attributes.
    pub fn queries(&self, a: &Attributes) -> salt_compiler::lower::SceneQueries {
        let (w, h) = (self.width as f64, self.height as f64);
        let mut options = vec![
            (
                "Format".to_string(),
                ParamValue::Array(vec![w, h, self.pixel_aspect]),
            ),
            (
                "DeviceResolution".to_string(),
                ParamValue::Array(vec![w, h, self.pixel_aspect]),
            ),
            (
                "FrameAspectRatio".to_string(),
                ParamValue::Float(self.frame_aspect.unwrap_or(w * self.pixel_aspect / h)),
            ),
            (
                "CropWindow".to_string(),
                ParamValue::Array(self.crop_window.to_vec()),
            ),
            (
                "Shutter".to_string(),
                ParamValue::Array(self.shutter.to_vec()),
            ),
            (
                "Clipping".to_string(),
                ParamValue::Array(vec![self.clipping.0, self.clipping.1]),
            ),
        ];
        options.extend(
            self.user_options
                .iter()
                .map(|(n, v)| (format!("user:{n}"), v.clone())),
        );
        let mut attributes = vec![
            ("ShadingRate".to_string(), ParamValue::Float(a.shading_rate)),
            (
                "Sides".to_string(),
                ParamValue::Float(if a.two_sided { 2.0 } else { 1.0 }),
            ),
            (
                "displacementbound:sphere".to_string(),
                ParamValue::Float(a.displacement_bound),
            ),
        ];
        if let Some(name) = &a.identifier {
            attributes.push(("identifier:name".to_string(), ParamValue::Str(name.clone())));
        }
        attributes.extend(a.user.iter().map(|(n, v)| (format!("user:{n}"), v.clone())));
        salt_compiler::lower::SceneQueries {
            options,
            attributes,
        }
    }

    /// What the camera sees: the frame and the projection.
    pub fn view(&self) -> View {
        View {
            width: self.width,
            height: self.height,
            pixel_aspect: self.pixel_aspect,
            projection: self.projection.clone(),
            screen_window: self.framed_window(),
            clipping: self.clipping,
        }
    }

    /// The screen window the scene gives: `ScreenWindow`, or RISpec's
    /// default for its `FrameAspectRatio` (the shorter side spans
    /// [-1, 1]); `None` when neither is given (the frame's own aspect).
    fn framed_window(&self) -> Option<[f64; 4]> {
        self.screen_window.or_else(|| {
            self.frame_aspect.map(|a| {
                if a >= 1.0 {
                    [-a, a, -1.0, 1.0]
                } else {
                    [-1.0, 1.0, -1.0 / a, 1.0 / a]
                }
            })
        })
    }

    /// A new frame size (`--size` over `Format`) that keeps what the
    /// scene frames without stretching it: a screen window the scene set
    /// (or its `FrameAspectRatio`) is widened or heightened about its
    /// centre to the new frame's aspect, as RenderMan renderers do when
    /// only the resolution changes.
    pub fn resize(&mut self, width: usize, height: usize) {
        let aspect = width as f64 * self.pixel_aspect / height.max(1) as f64;
        if let Some([l, r, b, t]) = self.framed_window() {
            let (cx, cy) = ((l + r) / 2.0, (b + t) / 2.0);
            let (mut hw, mut hh) = ((r - l) / 2.0, (t - b) / 2.0);
            let framed = (hw / hh).abs();
            if framed.is_finite() && framed > 0.0 {
                let ratio = aspect / framed;
                if ratio >= 1.0 {
                    hw *= ratio;
                } else {
                    hh /= ratio;
                }
                self.screen_window = Some([cx - hw, cx + hw, cy - hh, cy + hh]);
            }
            self.frame_aspect = None;
        }
        self.width = width;
        self.height = height;
    }
}

impl Default for RibScene {
    fn default() -> Self {
        RibScene {
            width: 640,
            height: 480,
            pixel_aspect: 1.0,
            projection: Projection::Orthographic,
            screen_window: None,
            clipping: (f64::EPSILON, f64::INFINITY),
            pixel_samples: (2.0, 2.0),
            exposure: (1.0, 1.0),
            display: None,
            display_span: None,
            lights: Vec::new(),
            objects: Vec::new(),
            imager: None,
            spaces: HashMap::new(),
            shader_paths: Vec::new(),
            texture_paths: Vec::new(),
            crop_window: [0.0, 1.0, 0.0, 1.0],
            frame_aspect: None,
            shutter: [0.0, 0.0],
            user_options: Vec::new(),
            trace_max_depth: 10,
            frames: Vec::new(),
        }
    }
}

/// How a scene may reach the file system as it is read.
#[derive(Clone, Debug, Default)]
pub struct ReadOptions {
    /// Let `ReadArchive` names and search paths be absolute or contain
    /// `..` (as PRMan does). By default a RIB, being data from elsewhere,
    /// reads only under its own folder.
    pub allow_any_input: bool,
    /// The frame to read (`FrameBegin N`); `None` reads the first. The
    /// other frames' requests are skipped (their numbers are still listed
    /// in [`RibScene::frames`]).
    pub frame: Option<i64>,
}

/// Whether a file name from a scene stays under the folder it is resolved
/// against: relative, with no `..` (nor a root or drive prefix).
pub fn stays_inside(name: &str) -> bool {
    let path = std::path::Path::new(name);
    !path.is_absolute()
        && path.components().all(|c| {
            matches!(
                c,
                std::path::Component::Normal(_) | std::path::Component::CurDir
            )
        })
}

/// Parses RIB text (`path` names it in diagnostics, and its folder is
/// where `ReadArchive` looks). Returns the scene and the diagnostics
/// (errors mean the scene must not be rendered).
pub fn read(sources: &mut SourceMap, path: &str, text: &str) -> (RibScene, Diagnostics) {
    read_with(sources, path, text, &ReadOptions::default())
}

/// [`read`] under `opts`.
pub fn read_with(
    sources: &mut SourceMap,
    path: &str,
    text: &str,
    opts: &ReadOptions,
) -> (RibScene, Diagnostics) {
    let file = sources.add(path, text);
    let mut r = Reader {
        sources,
        folder: std::path::Path::new(path)
            .parent()
            .map(std::path::Path::to_path_buf)
            .unwrap_or_default(),
        allow_any_input: opts.allow_any_input,
        archive_paths: Vec::new(),
        archives_open: 0,
        bytes_read: text.len(),
        archives_read: 0,
        diags: Diagnostics::default(),
        scene: RibScene::default(),
        ctm: linalg::IDENTITY,
        world_to_camera: linalg::IDENTITY,
        attrs: Attributes::default(),
        stack: Vec::new(),
        declared: HashMap::new(),
        ignored: HashSet::new(),
        definitions: HashMap::new(),
        defining: None,
        frame: opts.frame,
        frame_taken: false,
        skipping: 0,
        primitives: 0,
    };
    for (name, span, args) in r.requests(file, text) {
        r.request(&name, span, args);
    }
    for (b, span, _, _) in std::mem::take(&mut r.stack).into_iter().rev() {
        r.diags.push(
            Diagnostic::error(
                Code::RibNesting,
                span,
                format!("{}Begin is never closed", b.name()),
            )
            .with_label("opened here")
            .with_note(format!("help: add {}End", b.name())),
        );
    }
    (r.scene, r.diags)
}
