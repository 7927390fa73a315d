//! Which backend shades, and the one policy that picks it.
//!
//! [`Backend`] is what runs a kernel, for the embedding API, the renderer,
//! the `salt` command and the playground alike; [`Choice`] is what a user
//! asks for (`--backend auto|gpu|cpu|interp`), and [`Choice::shade`] the
//! policy that turns it into a backend: `auto` takes a hardware GPU when
//! one opens and runs the work, and otherwise the CPU backend, with a
//! note saying why (a CPU emulation of a GPU, such as lavapipe, is no
//! faster than the CPU backend on the same cores, so `auto` passes it
//! by; `gpu` takes any adapter).

use crate::gpu::{Gpu, GpuError};

/// Loop iterations a point may run before its run fails, all loops
/// together (the GPU's budget per point, the CPU backend's per four
/// points, the interpreter's per batch: see [`crate::kernel::RunOptions`]).
pub const LOOP_BUDGET: u32 = 1_000_000;

/// What shades a kernel.
#[derive(Clone, Copy)]
pub enum Backend<'g> {
    /// The IR interpreter: the oracle, and the only backend with `printf`
    /// output, traces and f64.
    Interpreter,
    /// The kernel compiled to machine code ([`crate::cpu`]), four points
    /// at a time in SIMD lanes: the interpreter's results, bit for bit.
    Cpu,
    /// The same, one point at a time (scalar; `salt bench --scenes`
    /// compares it with [`Backend::Cpu`]).
    CpuScalar,
    /// A wgpu device opened with [`Gpu::new`].
    Gpu(&'g Gpu),
}

impl Backend<'_> {
    /// The backend of this one's work on the CPU: itself, or for the GPU
    /// (whose traces, f64 and `printf` runs are the CPU's) the
    /// interpreter.
    pub fn on_cpu(&self) -> Backend<'static> {
        match self {
            Backend::Interpreter | Backend::Gpu(_) => Backend::Interpreter,
            Backend::Cpu => Backend::Cpu,
            Backend::CpuScalar => Backend::CpuScalar,
        }
    }

    /// Whether its CPU work runs native code.
    pub fn is_native(&self) -> bool {
        matches!(self.on_cpu(), Backend::Cpu | Backend::CpuScalar)
    }

    /// What it is called in messages.
    pub fn name(&self) -> String {
        match self {
            Backend::Interpreter => "the interpreter".into(),
            Backend::Cpu => "the CPU backend".into(),
            Backend::CpuScalar => "the CPU backend (one lane)".into(),
            Backend::Gpu(g) => format!("the GPU ({})", g.adapter.name),
        }
    }
}

impl std::fmt::Debug for Backend<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}

/// What a user asks for: a backend, or `auto`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Choice {
    /// A hardware GPU when wgpu finds one that runs the work, otherwise
    /// the CPU backend.
    Auto,
    /// Any wgpu adapter, a CPU emulation such as lavapipe included.
    Gpu,
    /// The CPU backend.
    Cpu,
    /// The interpreter.
    Interpreter,
}

impl Choice {
    /// Every choice, in the order `--help` lists them.
    pub const ALL: [Choice; 4] = [Choice::Auto, Choice::Gpu, Choice::Cpu, Choice::Interpreter];

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Choice::Auto => "auto",
            Choice::Gpu => "gpu",
            Choice::Cpu => "cpu",
            Choice::Interpreter => "interp",
        }
    }

    /// The choice a command-line name stands for.
    pub fn from_name(name: &str) -> Option<Choice> {
        Choice::ALL.into_iter().find(|c| c.name() == name)
    }

    /// One line of help.
    pub fn describe(self) -> &'static str {
        match self {
            Choice::Auto => "a hardware GPU when wgpu finds one, otherwise the native CPU backend (saying which on stderr)",
            Choice::Gpu => "any wgpu adapter, a CPU emulation such as lavapipe included",
            Choice::Cpu => "the kernel compiled to machine code (Cranelift): the interpreter's results bit for bit",
            Choice::Interpreter => "the IR interpreter, Salt's oracle",
        }
    }

    /// The backend of this choice's work on the CPU (all of it, or what
    /// `auto` falls back to, or the GPU's traces and `printf`).
    pub fn on_cpu(self) -> Backend<'static> {
        match self {
            Choice::Interpreter | Choice::Gpu => Backend::Interpreter,
            Choice::Cpu | Choice::Auto => Backend::Cpu,
        }
    }

    /// The GPU this choice shades on: none for `interp` and `cpu`, the
    /// error for `gpu` without an adapter, and for `auto` a hardware GPU
    /// or, without one, a note of why not (its first line).
    pub fn open_gpu(self) -> Result<(Option<Gpu>, Option<String>), GpuError> {
        match self {
            Choice::Interpreter | Choice::Cpu => Ok((None, None)),
            Choice::Gpu => Gpu::new().map(|g| (Some(g), None)),
            Choice::Auto => Ok(match Gpu::new() {
                Ok(g) if g.is_cpu_emulation() => {
                    let why = format!(
                        "the only GPU adapter is {}, a CPU emulation (--backend gpu uses it)",
                        g.adapter.name
                    );
                    (None, Some(why))
                }
                Ok(g) => (Some(g), None),
                Err(e) => (
                    None,
                    Some(e.to_string().lines().next().unwrap_or("").into()),
                ),
            }),
        }
    }

    /// The one policy: runs `on_gpu` on the GPU this choice opens, and
    /// `on_cpu` with [`Choice::on_cpu`] when it opens none, or when `auto`'s
    /// GPU run fails. Each fallback's reason goes to `note`, with what
    /// goes on (`doing`, e.g. "rendering", on the CPU backend); the caller
    /// shows it, the runtime prints nothing.
    pub fn shade<T>(
        self,
        doing: &str,
        on_gpu: impl FnOnce(&Gpu) -> Result<T, String>,
        on_cpu: impl FnOnce(Backend<'static>) -> Result<T, String>,
        note: &mut dyn FnMut(&str),
    ) -> Result<T, String> {
        let fallback = format!("{doing} on {}", self.on_cpu().name());
        let (gpu, why) = self.open_gpu().map_err(|e| format!("error: {e}"))?;
        if let Some(why) = why {
            note(&format!("note: {why}; {fallback}"));
        }
        let Some(gpu) = gpu else {
            return on_cpu(self.on_cpu());
        };
        match on_gpu(&gpu) {
            Ok(v) => Ok(v),
            Err(e) if self == Choice::Auto => {
                let why = e.trim_start_matches("error: ");
                note(&format!(
                    "note: {}; {fallback}",
                    why.lines().next().unwrap_or("")
                ));
                on_cpu(self.on_cpu())
            }
            Err(e) => Err(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn choices_have_names_and_fall_back_to_the_cpu() {
        for c in Choice::ALL {
            assert_eq!(Choice::from_name(c.name()), Some(c));
        }
        assert_eq!(Choice::from_name("vulkan"), None);
        assert!(matches!(Choice::Auto.on_cpu(), Backend::Cpu));
        assert!(matches!(Choice::Gpu.on_cpu(), Backend::Interpreter));
        let mut notes = Vec::new();
        let r = Choice::Cpu.shade(
            "testing",
            |_| Ok("gpu"),
            |b| Ok(if b.is_native() { "cpu" } else { "interp" }),
            &mut |n| notes.push(n.to_string()),
        );
        assert_eq!(r, Ok("cpu"));
        assert!(notes.is_empty());
    }
}
