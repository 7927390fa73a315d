//! The reader's state: the graphics state stack (transforms and
//! attributes per block), declarations, object definitions, and where
//! geometry goes.

use super::syntax::Arg;
use super::{Attributes, Geometry, Object, RibScene, ShaderRef};
use crate::linalg::{self, Mat};
use salt_compiler::diag::{Diagnostic, Diagnostics, FileId, Span};
use std::collections::{HashMap, HashSet};

/// Requests that do not change a shading-focused render: parsed, then
/// reported once as ignored.
pub(super) const NO_EFFECT: &[&str] = &[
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

/// The most primitives a scene may hold, counting those inside object
/// definitions (instances of instances multiply).
pub const MAX_PRIMITIVES: usize = 100_000;

/// Largest image side `Format` accepts.
pub const MAX_SIDE: usize = 16384;

/// A block the reader tracks for balance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Block {
    Frame,
    World,
    Attribute,
    Transform,
    Object,
}

impl Block {
    pub(super) fn name(self) -> &'static str {
        match self {
            Block::Frame => "Frame",
            Block::World => "World",
            Block::Attribute => "Attribute",
            Block::Transform => "Transform",
            Block::Object => "Object",
        }
    }
}

pub(super) struct Reader<'a> {
    pub(super) file: FileId,
    pub(super) text: &'a str,
    pub(super) diags: Diagnostics,
    pub(super) scene: RibScene,
    /// Current transform: current space to camera (before WorldBegin the
    /// camera's own transform is being built).
    pub(super) ctm: Mat,
    pub(super) world_to_camera: Mat,
    pub(super) attrs: Attributes,
    pub(super) stack: Vec<(Block, Span, Mat, Attributes)>,
    pub(super) declared: HashMap<String, String>,
    pub(super) ignored: HashSet<String>,
    /// `ObjectBegin` definitions: handle -> geometry in the object's space.
    pub(super) definitions: HashMap<String, Vec<(Geometry, Mat, Span)>>,
    pub(super) defining: Option<String>,
    pub(super) frames: usize,
    /// Primitives made so far, in the scene and in definitions.
    pub(super) primitives: usize,
}

impl Reader<'_> {
    pub(super) fn span(&self, r: std::ops::Range<usize>) -> Span {
        Span::new(self.file, r.start, r.end)
    }

    pub(super) fn error(&mut self, span: Span, msg: impl Into<String>) -> &mut Diagnostic {
        self.diags.report(Diagnostic::error(span, msg))
    }

    /// Tokens into (request, span, arguments).
    pub(super) fn shader(&mut self, name: &str, span: Span, args: &[Arg]) -> Option<ShaderRef> {
        let shader = self.string(name, span, args)?;
        let params = self.params(&args[1..]);
        Some(ShaderRef {
            name: shader,
            params,
            span: args[0].span(),
        })
    }

    pub(super) fn push(&mut self, b: Block, span: Span) {
        self.stack.push((b, span, self.ctm, self.attrs.clone()));
    }

    pub(super) fn pop(&mut self, b: Block, span: Span) {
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

    pub(super) fn ignore(&mut self, name: &str, span: Span) {
        if self.ignored.insert(name.to_string()) {
            self.diags.push(Diagnostic::warning(
                span,
                format!("`{name}` has no effect on Salt's render and is ignored"),
            ));
        }
    }

    /// Pre-multiplies the current transform (RIB's transforms apply to
    /// what follows, in object space).
    pub(super) fn transform(&mut self, m: Mat) {
        self.ctm = linalg::mul(&m, &self.ctm);
    }

    pub(super) fn add_geometry(&mut self, g: Geometry, span: Span) {
        self.primitives += 1;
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
}
