//! Binding kernel inputs to the values of shading points.

use crate::interp::{InputData, Real};
use crate::linalg::{self, Mat};
use salt_compiler::ir::{Input, InputKind, Kernel};
use std::fmt;
use std::ops::Range;

/// Values a source gives for one input over a range of points: one value
/// for all of them, or one per point (structure of arrays: all of
/// component 0, then component 1, ...).
pub enum Values {
    Uniform(Vec<f64>),
    Varying(Vec<f64>),
    /// Varying values that are f32 already: a source's own f32 data (the
    /// frame's pixels), or what [`Source::global_f32`] rounds as it
    /// gathers. An f32 kernel takes them as they are.
    VaryingF32(Vec<f32>),
}

/// Where shading points come from. Each method returns `None` where the
/// source has no value, and the binder applies RSL's default.
pub trait Source: Sync {
    /// Global `name` (`width` components) at points `range`.
    fn global(&self, name: &str, width: usize, range: Range<usize>) -> Option<Values>;
    /// The derivative of global `of` along u (or v when `wrt_v`).
    fn tangent(&self, of: &str, wrt_v: bool, width: usize, range: Range<usize>) -> Option<Values>;
    /// [`Source::global`] for an f32 kernel: a source that keeps f64
    /// values may round them in the pass that gathers them
    /// ([`Values::VaryingF32`]), saving the binder a pass.
    fn global_f32(&self, name: &str, width: usize, range: Range<usize>) -> Option<Values> {
        self.global(name, width, range)
    }
    /// [`Source::tangent`] for an f32 kernel, as [`Source::global_f32`].
    fn tangent_f32(
        &self,
        of: &str,
        wrt_v: bool,
        width: usize,
        range: Range<usize>,
    ) -> Option<Values> {
        self.tangent(of, wrt_v, width, range)
    }
    /// Coordinate system `name` to current (camera) space, RenderMan's
    /// row-vector convention.
    fn space(&self, name: &str) -> Option<Mat>;
    /// Parameter `name`: evaluation kernels' coordinates, and the
    /// parameter values of kernels lowered with parameters as inputs.
    fn param(&self, _name: &str, _range: Range<usize>) -> Option<Values> {
        None
    }
}

/// Parameters beside another source's values: where `src` has no value
/// for a parameter, `params` gives it (a shader's parameter inputs in the
/// embedding API, the colours `trace` calls saw in `render::traced`).
pub struct WithParams<'a> {
    pub src: &'a dyn Source,
    pub params: &'a (dyn Fn(&str, Range<usize>) -> Option<Values> + Sync),
}

impl Source for WithParams<'_> {
    fn global(&self, name: &str, width: usize, range: Range<usize>) -> Option<Values> {
        self.src.global(name, width, range)
    }
    fn tangent(&self, of: &str, wrt_v: bool, width: usize, range: Range<usize>) -> Option<Values> {
        self.src.tangent(of, wrt_v, width, range)
    }
    fn global_f32(&self, name: &str, width: usize, range: Range<usize>) -> Option<Values> {
        self.src.global_f32(name, width, range)
    }
    fn tangent_f32(
        &self,
        of: &str,
        wrt_v: bool,
        width: usize,
        range: Range<usize>,
    ) -> Option<Values> {
        self.src.tangent_f32(of, wrt_v, width, range)
    }
    fn space(&self, name: &str) -> Option<Mat> {
        self.src.space(name)
    }
    fn param(&self, name: &str, range: Range<usize>) -> Option<Values> {
        self.src
            .param(name, range.clone())
            .or_else(|| (self.params)(name, range))
    }
}

/// Why an input has no value.
#[derive(Clone, Debug, PartialEq)]
pub enum BindError {
    /// A coordinate system the source does not define.
    UnknownSpace(String),
    /// A parameter the source does not supply.
    MissingParam(String),
    /// A value with the wrong number of components.
    Width {
        input: String,
        expected: usize,
        got: usize,
    },
}

impl fmt::Display for BindError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BindError::UnknownSpace(s) => write!(f, "coordinate system \"{s}\" is not defined"),
            BindError::MissingParam(p) => write!(f, "no value for `{p}`"),
            BindError::Width {
                input,
                expected,
                got,
            } => write!(
                f,
                "`{input}` is a {} here but was given {got} component(s) per point",
                match expected {
                    1 => "float",
                    3 => "triple",
                    _ => "matrix",
                }
            ),
        }
    }
}

impl std::error::Error for BindError {}

/// RSL's value of a global a source does not set: `Cs`, `Os` and `alpha`
/// are 1, `ncomps` 3, everything else 0.
fn default_global(name: &str) -> f64 {
    match name {
        "Cs" | "Os" | "alpha" => 1.0,
        "ncomps" => 3.0,
        _ => 0.0,
    }
}

/// The parametric convention for derivatives a source does not give: u
/// and s grow along u, v and t along v, at unit rate.
fn default_tangent(of: &str, wrt_v: bool) -> f64 {
    match (of, wrt_v) {
        ("u" | "s", false) | ("v" | "t", true) => 1.0,
        _ => 0.0,
    }
}

/// The values of `input` at points `range` of `src`, as the interpreter
/// takes them.
pub fn bind<R: Real>(
    input: &Input,
    src: &dyn Source,
    range: Range<usize>,
) -> Result<InputData<R>, BindError> {
    let w = input.ty.width();
    let n = range.len();
    let f32_kernel = std::any::TypeId::of::<R>() == std::any::TypeId::of::<f32>();
    let values = match &input.kind {
        InputKind::Global(name) => if f32_kernel {
            src.global_f32(name, w, range)
        } else {
            src.global(name, w, range)
        }
        .unwrap_or_else(|| Values::Uniform(vec![default_global(name); w])),
        InputKind::Tangent { of, wrt_v } => if f32_kernel {
            src.tangent_f32(of, *wrt_v, w, range)
        } else {
            src.tangent(of, *wrt_v, w, range)
        }
        .unwrap_or_else(|| Values::Uniform(vec![default_tangent(of, *wrt_v); w])),
        InputKind::Space { name, inverse } => {
            let m = match (src.space(name), name.as_str()) {
                (Some(m), _) => m,
                (None, "current" | "camera" | "world" | "object" | "shader") => linalg::IDENTITY,
                (None, _) => return Err(BindError::UnknownSpace(name.clone())),
            };
            let m = if *inverse { linalg::inverse(&m) } else { m };
            Values::Uniform(m.to_vec())
        }
        InputKind::Param(name) => match src.param(name, range) {
            Some(v) => v,
            // A `trace` whose ray no one cast: black; a ray from the
            // camera: level 0 (`render::traced` binds both in RIB renders).
            None if name.starts_with("trace:") || name == salt_compiler::ir::rays::RAY_LEVEL => {
                Values::Uniform(vec![0.0; w])
            }
            None => return Err(BindError::MissingParam(name.clone())),
        },
    };
    let (len, expected) = match &values {
        Values::Uniform(v) => (v.len(), w),
        Values::Varying(v) => (v.len(), w * n),
        Values::VaryingF32(v) => (v.len(), w * n),
    };
    if len != expected {
        return Err(BindError::Width {
            input: input.name(),
            expected: w,
            got: len
                / if matches!(values, Values::Uniform(_)) {
                    1
                } else {
                    n.max(1)
                },
        });
    }
    Ok(match values {
        Values::Uniform(v) => InputData::Uniform(v.into_iter().map(R::of).collect()),
        Values::Varying(v) => InputData::Varying(v.into_iter().map(R::of).collect()),
        Values::VaryingF32(v) => {
            // An f32 kernel takes the rows as they are; an f64 one widens
            // them (exactly).
            match (Box::new(v) as Box<dyn std::any::Any>).downcast::<Vec<R>>() {
                Ok(rows) => InputData::Varying(*rows),
                Err(v) => InputData::Varying(
                    v.downcast::<Vec<f32>>()
                        .expect("the rows are f32")
                        .into_iter()
                        .map(|x| R::of(f64::from(x)))
                        .collect(),
                ),
            }
        }
    })
}

/// Every input of `kernel` at points `range`.
pub fn bind_all<R: Real>(
    kernel: &Kernel,
    src: &dyn Source,
    range: Range<usize>,
) -> Result<Vec<InputData<R>>, BindError> {
    kernel
        .inputs()
        .iter()
        .map(|i| bind(i, src, range.clone()))
        .collect()
}
