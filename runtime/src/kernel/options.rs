//! What a run on the CPU is given besides its points ([`RunOptions`]:
//! the backend, limits and side channels) and how it can fail
//! ([`RunError`]), for the interpreter and the CPU backend alike.

use crate::backend::Backend;
use crate::scene::rays::RayScene;
use crate::texture::TextureCache;
use salt_compiler::diag::Code;
use salt_compiler::diag::Span;
use std::fmt;

/// Limits and side channels of a run.
#[derive(Clone)]
pub struct RunOptions {
    /// What runs the batches: the interpreter, or the CPU backend's native
    /// code ([`Backend::Cpu`], [`Backend::CpuScalar`]; the GPU's CPU work
    /// is the interpreter's, [`Backend::on_cpu`]).
    pub backend: Backend<'static>,
    /// Loop iterations a batch may run, all loops together (nested loops
    /// count every inner iteration), before the run fails.
    pub max_loop_iterations: u64,
    /// Collect `printf` output (lane, text).
    pub printf: bool,
    pub textures: TextureCache,
    /// What rays cast from shaders meet (`shadow`, `occlusion`, ...):
    /// empty unless the caller builds one (a RIB render does, for the
    /// kernels that cast rays).
    pub rays: RayScene,
    /// Round bilinear filter weights of noise textures to 8 bits, as most
    /// GPU texture units do (lavapipe filters exactly).
    pub quantize_filter_weights: bool,
    /// Record a [`crate::interp::TraceEvent`] list for lane 0 (the debugger's view).
    pub trace: bool,
    /// Fail with [`RunError::TimeLimit`] once this instant has passed
    /// (checked as each batch starts and at every loop iteration): the
    /// bound of a service that shades other people's shaders.
    pub deadline: Option<std::time::Instant>,
    /// The most bytes of working memory a run may take: the
    /// interpreter's registers and locals for the points it shades at
    /// once, on every thread ([`crate::interp::working_memory`]). Past it the run fails
    /// with [`RunError::Memory`] before it allocates.
    pub max_memory: usize,
    /// The most events a trace records ([`RunOptions::trace`]); past it
    /// the trace ends with [`crate::interp::TraceEvent::Truncated`] (the first
    /// non-finite value is still recorded).
    pub max_trace_events: usize,
}

/// The default of [`RunOptions::max_memory`]: 4 GiB.
pub const MAX_MEMORY: usize = 4 << 30;

/// The default of [`RunOptions::max_trace_events`].
pub const MAX_TRACE_EVENTS: usize = 100_000;

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            backend: Backend::Interpreter,
            max_loop_iterations: crate::backend::LOOP_BUDGET as u64,
            printf: false,
            textures: TextureCache::default(),
            rays: RayScene::default(),
            quantize_filter_weights: false,
            trace: false,
            deadline: None,
            max_memory: MAX_MEMORY,
            max_trace_events: MAX_TRACE_EVENTS,
        }
    }
}

/// A failure while running a kernel.
#[derive(Clone, Debug, PartialEq)]
pub enum RunError {
    /// A loop exceeded the iteration budget; the span is inside the loop.
    EndlessLoop { span: Span, limit: u64 },
    /// The shader stopped itself (a `Fail`: a resizable array grown past
    /// its capacity); the span is the operation's.
    Failed { span: Span, message: String },
    /// The kernel needs an input the caller did not supply.
    MissingInput(String),
    /// The run went past [`RunOptions::deadline`].
    TimeLimit,
    /// The run would need `needed` bytes of working memory, more than
    /// [`RunOptions::max_memory`] (`limit`).
    Memory { needed: usize, limit: usize },
    /// A broken invariant of the IR (a bug in Salt, not in the shader).
    Internal(String),
}

impl RunError {
    /// The error as a diagnostic at its source, where it has one (an
    /// endless loop points into the loop).
    pub fn diagnostic(&self) -> Option<salt_compiler::diag::Diagnostic> {
        match self {
            RunError::EndlessLoop { span, .. } => Some(
                salt_compiler::diag::Diagnostic::error(Code::EndlessLoop, *span, self.to_string())
                    .with_label("in this loop")
                    .with_note(
                        "help: check the loop condition; the budget is RunOptions::max_loop_iterations",
                    ),
            ),
            RunError::Failed { span, .. } => Some(
                salt_compiler::diag::Diagnostic::error(Code::ShaderFailed, *span, self.to_string())
                    .with_label("here, while shading"),
            ),
            RunError::MissingInput(_)
            | RunError::TimeLimit
            | RunError::Memory { .. }
            | RunError::Internal(_) => None,
        }
    }

    /// The diagnostic rendered against `sources`, where the error has
    /// one (see [`RunError::diagnostic`]).
    pub fn render(&self, sources: &salt_compiler::diag::SourceMap) -> Option<String> {
        let d = self.diagnostic()?;
        let mut ds = salt_compiler::diag::Diagnostics::default();
        ds.push(d);
        Some(ds.render(sources))
    }
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::EndlessLoop { limit, .. } => {
                write!(
                    f,
                    "a loop ran more than {limit} iterations (an endless loop?)"
                )
            }
            RunError::Failed { message, .. } => f.write_str(message),
            RunError::MissingInput(n) => write!(
                f,
                "the kernel needs input `{n}`, which the scene does not provide"
            ),
            RunError::TimeLimit => f.write_str("shading took longer than its time limit"),
            RunError::Memory { needed, limit } => write!(
                f,
                "shading would take {} MiB of working memory (values and locals of every point shaded at once), more than the limit of {} MiB",
                needed.div_ceil(1 << 20),
                limit >> 20
            ),
            RunError::Internal(m) => write!(f, "internal error: {m}"),
        }
    }
}

impl std::error::Error for RunError {}
