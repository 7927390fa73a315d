//! The reader's state: the graphics state stack (transforms and
//! attributes per block), declarations, object definitions, and where
//! geometry goes.

use super::syntax::Arg;
use super::{Attributes, Geometry, Object, RibScene, ShaderRef};
use crate::linalg::{self, Mat};
use salt_compiler::diag::Code;
use salt_compiler::diag::{Diagnostic, Diagnostics, SourceMap, Span};
use std::collections::{HashMap, HashSet};
use std::path::PathBuf;

/// Requests that do not change a shading-focused render: parsed, then
/// reported once as ignored.
pub(super) const NO_EFFECT: &[&str] = &[
    "ShadingInterpolation",
    "Hider",
    "GeometricRepresentation",
    "PixelFilter",
    "PixelVariance",
    "Quantize",
    "DepthOfField",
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
    "MakeTexture",
    "MakeShadow",
    "MakeCubeFaceEnvironment",
    "MakeLatLongEnvironment",
    "Perspective",
    "Skew",
    "Deformation",
    "Interior",
    "Exterior",
    "Blobby",
    "Procedural",
    "NuCurves",
    "Geometry",
];

/// The most primitives a scene may hold, counting those inside object
/// definitions (instances of instances multiply).
pub const MAX_PRIMITIVES: usize = 100_000;

/// How deeply `ReadArchive`s may nest (an archive that reads itself
/// stops here).
pub const MAX_ARCHIVE_DEPTH: usize = 16;

/// The most `ReadArchive`s one scene may read (an archive read twice
/// counts twice).
pub const MAX_ARCHIVE_READS: usize = 10_000;

/// The most RIB text one scene may read, its archives included (each file
/// is also within the source limit).
pub const MAX_SCENE_BYTES: usize = 64 * 1024 * 1024;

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
    /// Every file read so far (the RIB, then its archives).
    pub(super) sources: &'a mut SourceMap,
    /// The RIB's folder: archive names and search paths resolve here.
    pub(super) folder: PathBuf,
    pub(super) allow_any_input: bool,
    /// `Option "searchpath" "archive"` entries.
    pub(super) archive_paths: Vec<String>,
    /// How many `ReadArchive`s are being read, one inside the other.
    pub(super) archives_open: usize,
    /// Bytes of RIB text read so far, archives included.
    pub(super) bytes_read: usize,
    /// Archives read so far.
    pub(super) archives_read: usize,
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
    /// The frame to read (`None`: the first), whether one was read, and
    /// how deep in frames being skipped the reader is.
    pub(super) frame: Option<i64>,
    pub(super) frame_taken: bool,
    pub(super) skipping: usize,
    /// Primitives made so far, in the scene and in definitions.
    pub(super) primitives: usize,
}

impl Reader<'_> {
    pub(super) fn error(
        &mut self,
        code: Code,
        span: Span,
        msg: impl Into<String>,
    ) -> &mut Diagnostic {
        self.diags.report(Diagnostic::error(code, span, msg))
    }

    /// Tokens into (request, span, arguments).
    pub(super) fn shader(&mut self, name: &str, span: Span, args: &[Arg]) -> Option<ShaderRef> {
        let shader = self.string(name, span, args)?;
        let params = self.params(&args[1..]);
        Some(ShaderRef {
            name: shader,
            params,
            span: args[0].span(),
            to_camera: self.ctm,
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
                    Code::RibNesting,
                    span,
                    format!("{}End closes a {}Begin", b.name(), open.name()),
                )
                .add_secondary(ospan, format!("this {}Begin is still open", open.name()));
                self.stack.push((open, ospan, ctm, attrs));
            }
            None => {
                self.error(
                    Code::RibNesting,
                    span,
                    format!("{}End without {}Begin", b.name(), b.name()),
                );
            }
        }
    }

    pub(super) fn ignore(&mut self, name: &str, span: Span) {
        if self.ignored.insert(name.to_string()) {
            self.diags.push(Diagnostic::warning(
                Code::RibRequest,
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
        if self.primitives == MAX_PRIMITIVES {
            self.error(Code::RibLimit,
                span,
                format!("the scene has more than {MAX_PRIMITIVES} primitives; this one and the rest are left out"),
            )
            .add_note("help: each primitive is shaded by its own kernel; Salt bounds their number so a scene cannot exhaust memory (a mesh is one primitive)");
        }
        self.primitives += 1;
        if self.primitives > MAX_PRIMITIVES {
            return;
        }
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

    /// The entries of a search path (`a:b:&`; `&` is the previous value,
    /// kept, and `@` the default, resolved later). Unless any input is
    /// allowed, an entry that leaves the scene's folder is skipped with a
    /// warning: the scene still renders, with what its folder holds.
    pub(super) fn search_entries(&mut self, kind: &str, value: &str, span: Span) -> Vec<String> {
        let mut kept = Vec::new();
        for entry in value.split(':').filter(|e| !e.is_empty() && *e != "&") {
            if entry == "@" || self.allow_any_input || super::stays_inside(entry) {
                kept.push(entry.to_string());
            } else {
                self.diags.report(
                    Diagnostic::warning(Code::RibOutside,
                        span,
                        format!("{kind} search path `{entry}` is outside the scene's folder and is skipped"),
                    )
                    .with_label("named here")
                    .with_note(ALLOW_ANY_INPUT),
                );
            }
        }
        kept
    }

    /// `ReadArchive "name"`: the archive's requests, read in place as if
    /// its text stood here (found in the scene's folder, then in the
    /// archive search path).
    pub(super) fn read_archive(&mut self, name: &str, span: Span) {
        if !self.allow_any_input && !super::stays_inside(name) {
            self.error(
                Code::RibOutside,
                span,
                format!("`ReadArchive \"{name}\"` would read outside the scene's folder"),
            )
            .set_label("named here")
            .add_note(ALLOW_ANY_INPUT);
            return;
        }
        if self.archives_open >= MAX_ARCHIVE_DEPTH {
            self.error(
                Code::RibLimit,
                span,
                format!("archives read one inside the other more than {MAX_ARCHIVE_DEPTH} deep"),
            )
            .set_label("does this archive read itself?");
            return;
        }
        if self.archives_read >= MAX_ARCHIVE_READS {
            self.error(
                Code::RibLimit,
                span,
                format!("the scene reads more than {MAX_ARCHIVE_READS} archives"),
            )
            .set_label("one too many");
            return;
        }
        self.archives_read += 1;
        let mut candidates = vec![self.folder.join(name)];
        candidates.extend(
            self.archive_paths
                .iter()
                .map(|d| self.folder.join(d).join(name)),
        );
        let Some(path) = candidates.iter().find(|p| p.exists()) else {
            self.error(
                Code::RibMissing,
                span,
                format!("archive `{name}` not found"),
            )
            .set_label("named here")
            .add_note(format!(
                "looked for {}",
                candidates
                    .iter()
                    .map(|p| format!("`{}`", p.display()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            return;
        };
        let text = match salt_compiler::source::read_source(path) {
            Ok(read) => {
                if let Some(w) = read.latin1_warning(path) {
                    self.diags
                        .push(Diagnostic::warning(Code::Lenient, span, w).with_label("read here"));
                }
                read.text
            }
            Err(e) => {
                self.error(Code::RibMissing, span, e.to_string())
                    .set_label("named here");
                return;
            }
        };
        self.bytes_read += text.len();
        if self.bytes_read > MAX_SCENE_BYTES {
            self.error(
                Code::RibLimit,
                span,
                format!(
                    "the scene and its archives hold more than {} MiB of RIB",
                    MAX_SCENE_BYTES >> 20
                ),
            )
            .set_label("this archive crosses the limit");
            return;
        }
        let file = self.sources.add(path.display().to_string(), text.as_str());
        let requests = self.requests(file, &text);
        self.archives_open += 1;
        for (request, at, args) in requests {
            self.request(&request, at, args);
        }
        self.archives_open -= 1;
    }
}

/// How to lift the rule that a scene reads only under its folder.
const ALLOW_ANY_INPUT: &str =
    "help: pass --allow-any-input to read where the scene says (as PRMan does)";
