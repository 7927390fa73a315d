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
pub mod render;

use crate::linalg::{self, Mat};
use lexer::Token;
use logos::Logos;
use salt_compiler::diag::{Diagnostic, Diagnostics, FileId, SourceMap, Span};
use salt_compiler::ParamValue;
use std::collections::HashMap;

/// A shader named by `Surface`, `LightSource`, ... with its parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct ShaderRef {
    pub name: String,
    pub params: Vec<(String, ParamValue)>,
    pub span: Span,
}

pub use crate::scene::geometry::{Geometry, Projection, View};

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
    pub to_camera: Mat,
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
    pub lights: Vec<Light>,
    pub objects: Vec<Object>,
    pub imager: Option<ShaderRef>,
    /// `CoordinateSystem` spaces, as space-to-camera matrices.
    pub spaces: HashMap<String, Mat>,
    /// `Option "searchpath" "shader"` entries.
    pub shader_paths: Vec<String>,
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

    /// What the camera sees: the frame and the projection.
    pub fn view(&self) -> View {
        View {
            width: self.width,
            height: self.height,
            pixel_aspect: self.pixel_aspect,
            projection: self.projection.clone(),
            screen_window: self.screen_window,
            clipping: self.clipping,
        }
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
            lights: Vec::new(),
            objects: Vec::new(),
            imager: None,
            spaces: HashMap::new(),
            shader_paths: Vec::new(),
        }
    }
}

/// One RIB argument.
#[derive(Clone, Debug, PartialEq)]
enum Arg {
    Num(f64, Span),
    Str(String, Span),
    Array(Vec<Arg>, Span),
}

impl Arg {
    fn span(&self) -> Span {
        match self {
            Arg::Num(_, s) | Arg::Str(_, s) | Arg::Array(_, s) => *s,
        }
    }
    fn kind(&self) -> &'static str {
        match self {
            Arg::Num(..) => "a number",
            Arg::Str(..) => "a string",
            Arg::Array(..) => "an array",
        }
    }
}

/// Requests that do not change a shading-focused render: parsed, then
/// reported once as ignored.
const NO_EFFECT: &[&str] = &[
    "ShadingRate",
    "ShadingInterpolation",
    "Hider",
    "GeometricRepresentation",
    "Attribute",
    "PixelFilter",
    "PixelVariance",
    "Quantize",
    "FrameAspectRatio",
    "CropWindow",
    "DepthOfField",
    "Shutter",
    "Basis",
    "PatchMesh",
    "NuPatch",
    "TrimCurve",
    "Bound",
    "Detail",
    "DetailRange",
    "RelativeDetail",
    "MotionBegin",
    "MotionEnd",
    "SolidBegin",
    "SolidEnd",
    "ColorSamples",
    "Matte",
    "TextureCoordinates",
    "MakeTexture",
    "MakeShadow",
    "MakeCubeFaceEnvironment",
    "MakeLatLongEnvironment",
    "ReadArchive",
    "Perspective",
    "Skew",
    "Deformation",
    "Interior",
    "Exterior",
    "Points",
    "Curves",
    "Blobby",
    "Procedural",
    "NuCurves",
    "SubdivisionMesh",
    "Geometry",
];

/// Largest image side `Format` accepts.
pub const MAX_SIDE: usize = 16384;

/// A block the reader tracks for balance.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Block {
    Frame,
    World,
    Attribute,
    Transform,
    Object,
}

impl Block {
    fn name(self) -> &'static str {
        match self {
            Block::Frame => "Frame",
            Block::World => "World",
            Block::Attribute => "Attribute",
            Block::Transform => "Transform",
            Block::Object => "Object",
        }
    }
}

struct Reader<'a> {
    file: FileId,
    text: &'a str,
    diags: Diagnostics,
    scene: RibScene,
    /// Current transform: current space to camera (before WorldBegin the
    /// camera's own transform is being built).
    ctm: Mat,
    world_to_camera: Mat,
    attrs: Attributes,
    stack: Vec<(Block, Span, Mat, Attributes)>,
    declared: HashMap<String, String>,
    ignored: Vec<String>,
    /// `ObjectBegin` definitions: handle -> geometry in the object's space.
    definitions: HashMap<String, Vec<(Geometry, Mat, Span)>>,
    defining: Option<String>,
    frames: usize,
}

/// Parses RIB text (`path` names it in diagnostics). Returns the scene
/// and the diagnostics (errors mean the scene must not be rendered).
pub fn read(sources: &mut SourceMap, path: &str, text: &str) -> (RibScene, Diagnostics) {
    let file = sources.add(path, text);
    let mut r = Reader {
        file,
        text,
        diags: Diagnostics::default(),
        scene: RibScene::default(),
        ctm: linalg::IDENTITY,
        world_to_camera: linalg::IDENTITY,
        attrs: Attributes::default(),
        stack: Vec::new(),
        declared: HashMap::new(),
        ignored: Vec::new(),
        definitions: HashMap::new(),
        defining: None,
        frames: 0,
    };
    let requests = r.requests();
    for (name, span, args) in requests {
        r.request(&name, span, args);
    }
    for (b, span, _, _) in std::mem::take(&mut r.stack).into_iter().rev() {
        r.diags.push(
            Diagnostic::error(span, format!("{}Begin is never closed", b.name()))
                .with_label("opened here")
                .with_note(format!("help: add {}End", b.name())),
        );
    }
    (r.scene, r.diags)
}

impl<'a> Reader<'a> {
    fn span(&self, r: std::ops::Range<usize>) -> Span {
        Span::new(self.file, r.start, r.end)
    }

    fn error(&mut self, span: Span, msg: impl Into<String>) -> &mut Diagnostic {
        self.diags.push(Diagnostic::error(span, msg));
        let i = self.diags.list.len() - 1;
        &mut self.diags.list[i]
    }

    /// Tokens into (request, span, arguments).
    fn requests(&mut self) -> Vec<(String, Span, Vec<Arg>)> {
        let mut out: Vec<(String, Span, Vec<Arg>)> = Vec::new();
        let lex = Token::lexer(self.text).spanned();
        let mut array: Option<(Vec<Arg>, usize)> = None;
        for (tok, range) in lex {
            let span = self.span(range.clone());
            let arg = match tok {
                Ok(Token::Name(n)) => {
                    if let Some((_, start)) = array.take() {
                        let s = self.span(start..start + 1);
                        self.error(s, "this array is not closed before the next request")
                            .set_label("opened here");
                    }
                    out.push((n, span, Vec::new()));
                    continue;
                }
                Ok(Token::Number(v)) => Arg::Num(v, span),
                Ok(Token::Str(s)) => Arg::Str(s, span),
                Ok(Token::UnterminatedStr) => {
                    self.error(span, "unterminated string")
                        .set_label("no closing quote");
                    continue;
                }
                Ok(Token::Open) => {
                    if array.is_some() {
                        self.error(span, "RIB arrays do not nest");
                        continue;
                    }
                    array = Some((Vec::new(), range.start));
                    continue;
                }
                Ok(Token::Close) => match array.take() {
                    Some((items, start)) => Arg::Array(items, self.span(start..range.end)),
                    None => {
                        self.error(span, "`]` without `[`");
                        continue;
                    }
                },
                Err(()) => {
                    self.error(span, format!("unexpected `{}` in RIB", &self.text[range]))
                        .set_label("not a number, string, bracket or request name");
                    continue;
                }
            };
            match (&mut array, out.last_mut()) {
                (Some((items, _)), _) if !matches!(arg, Arg::Array(..)) => items.push(arg),
                (_, Some(req)) => req.2.push(arg),
                (_, None) => {
                    self.error(arg.span(), "a value before any request");
                }
            }
        }
        if let Some((_, start)) = array {
            let s = self.span(start..start + 1);
            self.error(s, "the file ends inside this array")
                .set_label("opened here");
        }
        out
    }

    /// `n` numbers, inline or as one array.
    fn numbers(&mut self, name: &str, span: Span, args: &[Arg], n: usize) -> Option<Vec<f64>> {
        let flat: Vec<&Arg> = match args {
            [Arg::Array(v, _)] => v.iter().collect(),
            _ => args.iter().collect(),
        };
        let nums: Option<Vec<f64>> = flat
            .iter()
            .map(|a| match a {
                Arg::Num(v, _) => Some(*v),
                _ => None,
            })
            .collect();
        match nums {
            Some(v) if v.len() == n => Some(v),
            _ => {
                let got = args.iter().map(Arg::kind).collect::<Vec<_>>().join(", ");
                self.error(
                    span,
                    format!("`{name}` takes {n} number{}", if n == 1 { "" } else { "s" }),
                )
                .set_label(if got.is_empty() {
                    "no arguments".to_string()
                } else {
                    format!("got {got}")
                });
                None
            }
        }
    }

    /// An object or light handle: a number or a string.
    fn handle(&mut self, name: &str, span: Span, arg: Option<&Arg>) -> Option<String> {
        match arg {
            Some(Arg::Num(v, _)) => Some(v.to_string()),
            Some(Arg::Str(s, _)) => Some(s.clone()),
            _ => {
                self.error(
                    span,
                    format!("`{name}` needs a handle (a number or a string)"),
                );
                None
            }
        }
    }

    /// The leading string argument (a shader or file name).
    fn string(&mut self, name: &str, span: Span, args: &[Arg]) -> Option<String> {
        match args.first() {
            Some(Arg::Str(s, _)) => Some(s.clone()),
            Some(Arg::Array(v, _)) if matches!(v.first(), Some(Arg::Str(..))) => match &v[0] {
                Arg::Str(s, _) => Some(s.clone()),
                _ => None,
            },
            other => {
                let sp = other.map_or(span, Arg::span);
                self.error(sp, format!("`{name}` needs a name (a string) first"));
                None
            }
        }
    }

    /// A parameter list: "type name" / "name" then a value or array.
    fn params(&mut self, args: &[Arg]) -> Vec<(String, ParamValue)> {
        let mut out = Vec::new();
        let mut i = 0;
        while i < args.len() {
            let Arg::Str(key, kspan) = &args[i] else {
                self.error(
                    args[i].span(),
                    format!(
                        "expected a parameter name (a string), found {}",
                        args[i].kind()
                    ),
                );
                i += 1;
                continue;
            };
            let Some(value) = args.get(i + 1) else {
                self.error(*kspan, format!("parameter \"{key}\" has no value"));
                break;
            };
            let words: Vec<&str> = key.split_whitespace().collect();
            let (ty, pname) = match words.as_slice() {
                [.., ty, name] if is_type(ty) => (Some(ty.to_string()), name.to_string()),
                [name] => (None, name.to_string()),
                _ => (None, key.clone()),
            };
            let ty = ty
                .or_else(|| self.declared.get(&pname).cloned())
                .or_else(|| standard_type(&pname).map(str::to_string));
            if let Some(v) = self.value(&pname, ty.as_deref(), value) {
                out.push((pname, v));
            }
            i += 2;
        }
        out
    }

    fn value(&mut self, name: &str, ty: Option<&str>, v: &Arg) -> Option<ParamValue> {
        let items: Vec<&Arg> = match v {
            Arg::Array(items, _) => items.iter().collect(),
            other => vec![other],
        };
        let strings: Vec<&str> = items
            .iter()
            .filter_map(|a| match a {
                Arg::Str(s, _) => Some(s.as_str()),
                _ => None,
            })
            .collect();
        let nums: Vec<f64> = items
            .iter()
            .filter_map(|a| match a {
                Arg::Num(x, _) => Some(*x),
                _ => None,
            })
            .collect();
        let base = ty.map(|t| t.split('[').next().unwrap_or(t).trim().to_string());
        let want_string = base.as_deref() == Some("string");
        if want_string || (base.is_none() && !strings.is_empty()) {
            if strings.len() != items.len() || strings.is_empty() {
                self.error(
                    v.span(),
                    format!("parameter \"{name}\" is a string, not {}", v.kind()),
                );
                return None;
            }
            return Some(ParamValue::Str(strings[0].to_string()));
        }
        if nums.len() != items.len() || nums.is_empty() {
            let what = base.as_deref().unwrap_or("number");
            self.error(
                v.span(),
                format!("parameter \"{name}\" is a {what}, not a string"),
            )
            .set_label("wrong type");
            return None;
        }
        let width = match base.as_deref() {
            Some("color" | "point" | "vector" | "normal") => 3,
            Some("matrix") => 16,
            _ => 1,
        };
        Some(match (width, nums.len()) {
            (1, 1) => ParamValue::Float(nums[0]),
            (3, 3) => ParamValue::Triple([nums[0], nums[1], nums[2]]),
            (16, 16) => ParamValue::Matrix(std::array::from_fn(|i| nums[i])),
            _ => ParamValue::Array(nums),
        })
    }

    fn shader(&mut self, name: &str, span: Span, args: &[Arg]) -> Option<ShaderRef> {
        let shader = self.string(name, span, args)?;
        let params = self.params(&args[1..]);
        Some(ShaderRef {
            name: shader,
            params,
            span: args[0].span(),
        })
    }

    fn push(&mut self, b: Block, span: Span) {
        self.stack.push((b, span, self.ctm, self.attrs.clone()));
    }

    fn pop(&mut self, b: Block, span: Span) {
        match self.stack.pop() {
            Some((open, _, ctm, attrs)) if open == b => {
                self.ctm = ctm;
                if matches!(b, Block::Attribute | Block::World | Block::Frame) {
                    self.attrs = attrs;
                }
            }
            Some((open, ospan, ctm, attrs)) => {
                self.error(
                    span,
                    format!("{}End closes a {}Begin", b.name(), open.name()),
                )
                .add_secondary(ospan, format!("this {}Begin is still open", open.name()));
                self.stack.push((open, ospan, ctm, attrs));
            }
            None => {
                self.error(span, format!("{}End without {}Begin", b.name(), b.name()));
            }
        }
    }

    fn ignore(&mut self, name: &str, span: Span) {
        if !self.ignored.iter().any(|n| n == name) {
            self.ignored.push(name.to_string());
            self.diags.push(Diagnostic::warning(
                span,
                format!("`{name}` has no effect on Salt's render and is ignored"),
            ));
        }
    }

    /// Pre-multiplies the current transform (RIB's transforms apply to
    /// what follows, in object space).
    fn transform(&mut self, m: Mat) {
        self.ctm = linalg::mul(&m, &self.ctm);
    }

    fn add_geometry(&mut self, g: Geometry, span: Span) {
        if let Some(h) = self.defining.clone() {
            self.definitions
                .entry(h)
                .or_default()
                .push((g, self.ctm, span));
            return;
        }
        self.scene.objects.push(Object {
            geometry: g,
            to_camera: self.ctm,
            attributes: self.attrs.clone(),
            span,
        });
    }

    fn request(&mut self, name: &str, span: Span, args: Vec<Arg>) {
        match name {
            // The RIB version line says nothing about the scene.
            "version" => {}
            "FrameBegin" => {
                self.frames += 1;
                if self.frames > 1 {
                    self.ignore("FrameBegin (frames after the first)", span);
                }
                self.push(Block::Frame, span)
            }
            "FrameEnd" => self.pop(Block::Frame, span),
            "WorldBegin" => {
                self.world_to_camera = self.ctm;
                self.scene.spaces.insert("world".into(), self.ctm);
                self.push(Block::World, span);
            }
            "WorldEnd" => self.pop(Block::World, span),
            "AttributeBegin" => self.push(Block::Attribute, span),
            "AttributeEnd" => self.pop(Block::Attribute, span),
            "TransformBegin" => self.push(Block::Transform, span),
            "TransformEnd" => self.pop(Block::Transform, span),
            "ObjectBegin" => {
                let Some(handle) = self.handle(name, span, args.first()) else {
                    return;
                };
                self.push(Block::Object, span);
                // A definition is in its own space: instances place it.
                self.ctm = linalg::IDENTITY;
                self.defining = Some(handle);
            }
            "ObjectEnd" => {
                self.pop(Block::Object, span);
                self.defining = None;
            }
            "ObjectInstance" => {
                let Some(handle) = self.handle(name, span, args.first()) else {
                    return;
                };
                match self.definitions.get(&handle).cloned() {
                    Some(parts) => {
                        for (g, m, _) in parts {
                            let saved = self.ctm;
                            self.ctm = linalg::mul(&m, &self.ctm);
                            self.add_geometry(g, span);
                            self.ctm = saved;
                        }
                    }
                    None => {
                        self.error(
                            span,
                            format!("no object \"{handle}\" was defined (ObjectBegin)"),
                        );
                    }
                }
            }
            "Format" => {
                if let Some(v) = self.numbers(name, span, &args, 3) {
                    let (w, h) = (v[0], v[1]);
                    if !(1.0..=MAX_SIDE as f64).contains(&w)
                        || !(1.0..=MAX_SIDE as f64).contains(&h)
                    {
                        self.error(
                            span,
                            format!("Format {w} x {h} is out of range (1..{MAX_SIDE} per side)"),
                        );
                        return;
                    }
                    self.scene.width = w as usize;
                    self.scene.height = h as usize;
                    self.scene.pixel_aspect = if v[2] > 0.0 { v[2] } else { 1.0 };
                }
            }
            "Projection" => {
                let Some(kind) = self.string(name, span, &args) else {
                    return;
                };
                let params = self.params(&args[1..]);
                self.scene.projection = match kind.as_str() {
                    "perspective" => Projection::Perspective {
                        fov: params
                            .iter()
                            .find_map(|(n, v)| match (n.as_str(), v) {
                                ("fov", ParamValue::Float(f)) => Some(*f),
                                _ => None,
                            })
                            .unwrap_or(90.0),
                    },
                    "orthographic" => Projection::Orthographic,
                    other => {
                        self.error(args[0].span(), format!("unknown projection \"{other}\""))
                            .add_note("help: Salt knows \"perspective\" and \"orthographic\"");
                        return;
                    }
                };
            }
            "ScreenWindow" => {
                if let Some(v) = self.numbers(name, span, &args, 4) {
                    self.scene.screen_window = Some([v[0], v[1], v[2], v[3]]);
                }
            }
            "Clipping" => {
                if let Some(v) = self.numbers(name, span, &args, 2) {
                    self.scene.clipping = (v[0], v[1]);
                }
            }
            "PixelSamples" => {
                if let Some(v) = self.numbers(name, span, &args, 2) {
                    self.scene.pixel_samples = (v[0].clamp(1.0, 16.0), v[1].clamp(1.0, 16.0));
                }
            }
            "Exposure" => {
                if let Some(v) = self.numbers(name, span, &args, 2) {
                    self.scene.exposure = (v[0], v[1]);
                }
            }
            "Display" => {
                if let Some(f) = self.string(name, span, &args) {
                    if self.scene.display.is_none() {
                        self.scene.display = Some(f);
                    }
                }
            }
            "Identity" => {
                self.ctm = if self.stack.iter().any(|b| b.0 == Block::World) {
                    self.world_to_camera
                } else {
                    linalg::IDENTITY
                }
            }
            "Transform" => {
                if let Some(v) = self.numbers(name, span, &args, 16) {
                    let m: Mat = std::array::from_fn(|i| v[i]);
                    let base = if self.stack.iter().any(|b| b.0 == Block::World) {
                        self.world_to_camera
                    } else {
                        linalg::IDENTITY
                    };
                    self.ctm = linalg::mul(&m, &base);
                }
            }
            "ConcatTransform" => {
                if let Some(v) = self.numbers(name, span, &args, 16) {
                    self.transform(std::array::from_fn(|i| v[i]));
                }
            }
            "Translate" => {
                if let Some(v) = self.numbers(name, span, &args, 3) {
                    self.transform(linalg::translate([v[0], v[1], v[2]]));
                }
            }
            "Scale" => {
                if let Some(v) = self.numbers(name, span, &args, 3) {
                    let mut m = linalg::IDENTITY;
                    m[0] = v[0];
                    m[5] = v[1];
                    m[10] = v[2];
                    self.transform(m);
                }
            }
            "Rotate" => {
                if let Some(v) = self.numbers(name, span, &args, 4) {
                    self.transform(rotate(v[0], [v[1], v[2], v[3]]));
                }
            }
            "CoordinateSystem" => {
                if let Some(n) = self.string(name, span, &args) {
                    self.scene.spaces.insert(n, self.ctm);
                }
            }
            "Declare" => match args.as_slice() {
                [Arg::Str(n, _), Arg::Str(t, _)] => {
                    self.declared.insert(
                        n.clone(),
                        t.split_whitespace()
                            .rfind(|w| is_type(w) || w.contains('['))
                            .unwrap_or(t)
                            .to_string(),
                    );
                }
                _ => {
                    self.error(span, "`Declare` takes a name and a type (two strings)");
                }
            },
            "LightSource" | "AreaLightSource" => {
                let Some(shader) = self.string(name, span, &args) else {
                    return;
                };
                // An optional handle (number or string) precedes the
                // parameter pairs.
                let rest = &args[1..];
                let (handle, params) = if rest.len() % 2 == 1 {
                    let h = match &rest[0] {
                        Arg::Num(v, _) => v.to_string(),
                        Arg::Str(s, _) => s.clone(),
                        a => {
                            self.error(a.span(), "a light handle is a number or a string");
                            return;
                        }
                    };
                    (h, self.params(&rest[1..]))
                } else {
                    (self.scene.lights.len().to_string(), self.params(rest))
                };
                let idx = self.scene.lights.len();
                self.scene.lights.push(Light {
                    shader: ShaderRef {
                        name: shader,
                        params,
                        span: args[0].span(),
                    },
                    to_camera: self.ctm,
                    handle,
                });
                self.attrs.lights.push(idx);
            }
            "Illuminate" => {
                let (h, on) = match args.as_slice() {
                    [Arg::Num(h, _), Arg::Num(on, _)] => (h.to_string(), *on != 0.0),
                    [Arg::Str(h, _), Arg::Num(on, _)] => (h.clone(), *on != 0.0),
                    _ => {
                        self.error(span, "`Illuminate` takes a light handle and 0 or 1");
                        return;
                    }
                };
                match self.scene.lights.iter().position(|l| l.handle == h) {
                    Some(i) => {
                        self.attrs.lights.retain(|x| *x != i);
                        if on {
                            self.attrs.lights.push(i);
                        }
                    }
                    None => {
                        self.error(span, format!("no light with handle {h}"));
                    }
                }
            }
            "Surface" => self.attrs.surface = self.shader(name, span, &args),
            "Displacement" => self.attrs.displacement = self.shader(name, span, &args),
            "Atmosphere" => self.attrs.atmosphere = self.shader(name, span, &args),
            "Imager" => self.scene.imager = self.shader(name, span, &args),
            "Color" => {
                if let Some(v) = self.numbers(name, span, &args, 3) {
                    self.attrs.color = [v[0], v[1], v[2]];
                }
            }
            "Opacity" => {
                if let Some(v) = self.numbers(name, span, &args, 3) {
                    self.attrs.opacity = [v[0], v[1], v[2]];
                }
            }
            "Sides" => {
                if let Some(v) = self.numbers(name, span, &args, 1) {
                    self.attrs.two_sided = v[0] != 1.0;
                }
            }
            "ReverseOrientation" => self.attrs.reversed = !self.attrs.reversed,
            "Orientation" => {
                if let Some(o) = self.string(name, span, &args) {
                    self.attrs.reversed = matches!(o.as_str(), "inside" | "lh");
                }
            }
            "Option" => {
                let params = self.params(&args[1..]);
                if matches!(args.first(), Some(Arg::Str(s, _)) if s == "searchpath") {
                    for (n, v) in params {
                        if let ("shader", ParamValue::Str(p)) = (n.as_str(), v) {
                            self.scene.shader_paths.extend(
                                p.split(':')
                                    .filter(|s| !s.is_empty() && *s != "&")
                                    .map(str::to_string),
                            );
                        }
                    }
                } else {
                    self.ignore("Option", span);
                }
            }
            "Sphere" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(4)], 4) {
                    self.params(&args[4..]);
                    self.add_geometry(
                        Geometry::Sphere {
                            radius: v[0],
                            zmin: v[1],
                            zmax: v[2],
                            thetamax: v[3],
                        },
                        span,
                    );
                }
            }
            "Disk" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(3)], 3) {
                    self.add_geometry(
                        Geometry::Disk {
                            height: v[0],
                            radius: v[1],
                            thetamax: v[2],
                        },
                        span,
                    );
                }
            }
            "Cylinder" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(4)], 4) {
                    self.add_geometry(
                        Geometry::Cylinder {
                            radius: v[0],
                            zmin: v[1],
                            zmax: v[2],
                            thetamax: v[3],
                        },
                        span,
                    );
                }
            }
            "Cone" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(3)], 3) {
                    self.add_geometry(
                        Geometry::Cone {
                            height: v[0],
                            radius: v[1],
                            thetamax: v[2],
                        },
                        span,
                    );
                }
            }
            "Hyperboloid" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(7)], 7) {
                    self.add_geometry(
                        Geometry::Hyperboloid {
                            p1: [v[0], v[1], v[2]],
                            p2: [v[3], v[4], v[5]],
                            thetamax: v[6],
                        },
                        span,
                    );
                }
            }
            "Torus" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(5)], 5) {
                    self.add_geometry(
                        Geometry::Torus {
                            major: v[0],
                            minor: v[1],
                            phimin: v[2],
                            phimax: v[3],
                            thetamax: v[4],
                        },
                        span,
                    );
                }
            }
            "Patch" => {
                let Some(kind) = self.string(name, span, &args) else {
                    return;
                };
                let params = self.params(&args[1..]);
                if kind != "bilinear" {
                    self.ignore("Patch \"bicubic\"", span);
                    return;
                }
                match points(&params, "P") {
                    Some(p) if p.len() == 4 => self.add_geometry(
                        Geometry::Patch {
                            p: [p[0], p[1], p[2], p[3]],
                        },
                        span,
                    ),
                    _ => {
                        self.error(
                            span,
                            "a bilinear Patch needs \"P\" with 4 points (12 numbers)",
                        );
                    }
                }
            }
            "Polygon" => {
                let params = self.params(&args);
                match points(&params, "P") {
                    Some(p) if p.len() >= 3 => {
                        let faces = vec![(0..p.len()).collect()];
                        self.mesh(faces, p, &params, span);
                    }
                    _ => {
                        self.error(span, "a Polygon needs \"P\" with at least 3 points");
                    }
                }
            }
            "PointsPolygons" | "PointsGeneralPolygons" => {
                let general = name == "PointsGeneralPolygons";
                let fixed = if general { 3 } else { 2 };
                let arrays: Vec<Vec<f64>> = args
                    .iter()
                    .take(fixed)
                    .map(|a| match a {
                        Arg::Array(v, _) => v
                            .iter()
                            .filter_map(|x| match x {
                                Arg::Num(n, _) => Some(*n),
                                _ => None,
                            })
                            .collect(),
                        Arg::Num(n, _) => vec![*n],
                        _ => Vec::new(),
                    })
                    .collect();
                if arrays.len() < fixed {
                    self.error(
                        span,
                        format!("`{name}` needs {fixed} arrays before its parameters"),
                    );
                    return;
                }
                let params = self.params(&args[fixed..]);
                let Some(p) = points(&params, "P") else {
                    self.error(span, format!("`{name}` needs \"P\""));
                    return;
                };
                // nloops per polygon (general), then nverts per loop, then
                // indices. Per polygon: (outer loop's vertices, vertices of
                // its holes); holes are skipped, only outer loops are kept.
                let (nverts, verts): (Vec<(f64, usize)>, _) = if general {
                    let mut nv = Vec::new();
                    let mut li = 0;
                    for loops in &arrays[0] {
                        let loops = (*loops).max(0.0) as usize;
                        let count = |i: usize| arrays[1].get(i).copied().unwrap_or(0.0).max(0.0);
                        let holes: f64 = (li + 1..li + loops).map(count).sum();
                        nv.push((count(li), holes as usize));
                        li += loops;
                    }
                    (nv, &arrays[2])
                } else {
                    (arrays[0].iter().map(|n| (*n, 0)).collect(), &arrays[1])
                };
                let mut faces = Vec::new();
                let mut at = 0usize;
                let mut bad = false;
                for (n, holes) in &nverts {
                    let n = *n as usize;
                    let face: Vec<usize> =
                        verts.iter().skip(at).take(n).map(|v| *v as usize).collect();
                    if face.len() != n || face.iter().any(|v| *v >= p.len()) {
                        bad = true;
                    }
                    faces.push(face);
                    at += n + holes;
                }
                if bad {
                    self.error(
                        span,
                        format!(
                            "`{name}`: vertex indices run past \"P\" ({} points)",
                            p.len()
                        ),
                    );
                    return;
                }
                self.mesh(faces, p, &params, span);
            }
            n if NO_EFFECT.contains(&n) => self.ignore(n, span),
            other => {
                if !self.ignored.iter().any(|n| n == other) {
                    self.ignored.push(other.to_string());
                    self.diags.push(
                        Diagnostic::warning(
                            span,
                            format!("unknown RIB request `{other}` is ignored"),
                        )
                        .with_label("not a request Salt knows"),
                    );
                }
            }
        }
    }

    fn mesh(
        &mut self,
        faces: Vec<Vec<usize>>,
        p: Vec<[f64; 3]>,
        params: &[(String, ParamValue)],
        span: Span,
    ) {
        let n = points(params, "N").filter(|v| v.len() == p.len());
        let st = params.iter().find_map(|(k, v)| match (k.as_str(), v) {
            ("st", ParamValue::Array(a)) if a.len() == 2 * p.len() => {
                Some(a.chunks(2).map(|c| [c[0], c[1]]).collect())
            }
            _ => None,
        });
        self.add_geometry(Geometry::Mesh { faces, p, n, st }, span);
    }
}

/// A point-valued parameter as points.
fn points(params: &[(String, ParamValue)], name: &str) -> Option<Vec<[f64; 3]>> {
    params.iter().find_map(|(k, v)| {
        if k != name {
            return None;
        }
        match v {
            ParamValue::Array(a) if a.len() % 3 == 0 => {
                Some(a.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
            }
            ParamValue::Triple(t) => Some(vec![*t]),
            _ => None,
        }
    })
}

fn is_type(w: &str) -> bool {
    let base = w.split('[').next().unwrap_or(w);
    matches!(
        base,
        "float"
            | "integer"
            | "int"
            | "color"
            | "point"
            | "vector"
            | "normal"
            | "matrix"
            | "string"
            | "hpoint"
    )
}

/// RIB's standard declarations of common parameter names.
fn standard_type(name: &str) -> Option<&'static str> {
    Some(match name {
        "P" | "from" | "to" | "Pz" => "point",
        "N" => "normal",
        "Cs" | "Os" | "lightcolor" | "specularcolor" | "color" | "background" => "color",
        "st" | "s" | "t" | "Ka" | "Kd" | "Ks" | "roughness" | "intensity" | "fov" | "coneangle"
        | "conedeltaangle" | "beamdistribution" | "mindistance" | "maxdistance" | "Km" => "float",
        "texturename" | "shadowname" | "mapname" | "shader" | "texture" | "archive" => "string",
        _ => return None,
    })
}

/// Rotation by `deg` degrees about `axis` (RenderMan's row-vector matrix).
pub fn rotate(deg: f64, axis: [f64; 3]) -> Mat {
    let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    if len == 0.0 {
        return linalg::IDENTITY;
    }
    let [x, y, z] = axis.map(|a| a / len);
    let (s, c) = deg.to_radians().sin_cos();
    let t = 1.0 - c;
    // The column-vector rotation matrix, transposed for row vectors.
    let r = [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ];
    let mut m = linalg::IDENTITY;
    for i in 0..3 {
        for j in 0..3 {
            m[4 * i + j] = r[j][i];
        }
    }
    m
}
