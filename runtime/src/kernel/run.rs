//! Running a kernel over many points on the CPU: the interpreter, or the
//! native backend ([`crate::cpu`]) where [`RunOptions::engine`] asks.

use super::bind::{bind_all, Source};
use crate::cpu;
use crate::interp::{Batch, Engine, Machine, Real, RunError, RunOptions};
use rayon::prelude::*;
use salt_compiler::ir::Kernel;
use std::ops::Range;

/// Lanes per interpreter batch.
pub const BATCH: usize = 1024;

/// The batches a run over `n` points is cut into, in order: `BATCH`
/// points each, the last one shorter.
pub fn batches(n: usize) -> Vec<Range<usize>> {
    (0..n.div_ceil(BATCH))
        .map(|c| c * BATCH..((c + 1) * BATCH).min(n))
        .collect()
}

/// The outputs of a run over `n` points.
pub struct Run<R> {
    pub n: usize,
    /// Every output, structure of arrays: component c of output o at
    /// point i is `values[(offsets[o] + c) * n + i]` (the GPU's layout).
    pub values: Vec<R>,
    /// Per kernel output: its first component.
    pub offsets: Vec<u32>,
    /// `printf` lines, by point.
    pub printed: Vec<(usize, String)>,
}

impl<R> Run<R> {
    /// The components of output `o` of `width` components (all of
    /// component 0, then 1, ...).
    pub fn output(&self, o: usize, width: usize) -> &[R] {
        let b = self.offsets[o] as usize;
        &self.values[b * self.n..(b + width) * self.n]
    }
}

/// Runs `kernel` on points `0..n` of `src`, in batches of [`BATCH`] lanes
/// spread over the cores; point i's `random()` id is `id(i)`. The
/// interpreter or the native backend runs them (see [`runs_native`]).
pub fn run_batched<R: Real>(
    kernel: &Kernel,
    n: usize,
    src: &dyn Source,
    id: &(dyn Fn(usize) -> u32 + Sync),
    opts: &RunOptions,
) -> Result<Run<R>, RunError> {
    let widths: Vec<usize> = kernel.outputs().iter().map(|o| o.ty.width()).collect();
    let mut offsets = Vec::with_capacity(widths.len());
    let mut total = 0u32;
    for w in &widths {
        offsets.push(total);
        total += *w as u32;
    }
    let chunks = batches(n);
    let bind = |range: Range<usize>| {
        bind_all::<R>(kernel, src, range).map_err(|e| RunError::MissingInput(e.to_string()))
    };
    // Per batch: its points, every output component after another (each
    // `len` values), and its printf lines.
    type Part<R> = (Range<usize>, Vec<R>, Vec<(usize, String)>);
    let parts: Vec<Part<R>> = if runs_native::<R>(kernel, opts) {
        let lanes = if opts.engine == Engine::NativeScalar {
            cpu::Lanes::One
        } else {
            cpu::Lanes::Four
        };
        let native = cpu::compiled(kernel, lanes).map_err(|e| RunError::Internal(e.to_string()))?;
        chunks
            .par_iter()
            .map(|range| {
                let range = range.clone();
                let inputs = bind_all::<f32>(kernel, src, range.clone())
                    .map_err(|e| RunError::MissingInput(e.to_string()))?;
                let ids: Vec<u32> = range.clone().map(id).collect();
                let out = native.run(&inputs, &ids, range.len(), opts)?;
                let out = out.into_iter().map(|v| R::of(f64::from(v))).collect();
                Ok((range, out, Vec::new()))
            })
            .collect::<Result<_, RunError>>()?
    } else {
        chunks
            .par_iter()
            .map_init(
                || Machine::<R>::new(kernel, opts.clone()),
                |m, range| {
                    let range = range.clone();
                    let batch = Batch {
                        n: range.len(),
                        inputs: bind(range.clone())?,
                        point_ids: range.clone().map(id).collect(),
                    };
                    let r = m.run(&batch)?;
                    Ok((range, r.outputs.concat(), r.printed))
                },
            )
            .collect::<Result<_, RunError>>()?
    };
    let mut values = vec![R::default(); total as usize * n];
    let mut printed = Vec::new();
    for (range, part, lines) in parts {
        let len = range.len();
        for row in 0..total as usize {
            values[row * n + range.start..row * n + range.end]
                .copy_from_slice(&part[row * len..(row + 1) * len]);
        }
        printed.extend(lines.into_iter().map(|(lane, s)| (range.start + lane, s)));
    }
    Ok(Run {
        values,
        offsets,
        printed,
        n,
    })
}

/// Whether a run goes to the native CPU backend: asked for, in f32, and
/// needing nothing only the interpreter does (`printf` output, traces).
pub fn runs_native<R: Real>(kernel: &Kernel, opts: &RunOptions) -> bool {
    matches!(opts.engine, Engine::Native | Engine::NativeScalar)
        && std::mem::size_of::<R>() == 4
        && !opts.trace
        && !(opts.printf && kernel.uses_printf())
}
