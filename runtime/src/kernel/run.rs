//! Running a kernel over many points on the interpreter.

use super::bind::{bind_all, Source};
use crate::interp::{Batch, Machine, Real, RunError, RunOptions};
use rayon::prelude::*;
use salt_compiler::ir::Kernel;

/// Lanes per interpreter batch.
pub const BATCH: usize = 1024;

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
/// spread over the cores; point i's `random()` id is `id(i)`.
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
    let chunks: Vec<usize> = (0..n.div_ceil(BATCH)).collect();
    let parts = chunks
        .par_iter()
        .map_init(
            || Machine::<R>::new(kernel, opts.clone()),
            |m, &c| {
                let range = c * BATCH..((c + 1) * BATCH).min(n);
                let inputs = bind_all::<R>(kernel, src, range.clone())
                    .map_err(|e| RunError::MissingInput(e.to_string()))?;
                let batch = Batch {
                    n: range.len(),
                    inputs,
                    point_ids: range.clone().map(id).collect(),
                };
                m.run(&batch).map(|r| (range, r))
            },
        )
        .collect::<Result<Vec<_>, RunError>>()?;
    let mut values = vec![R::default(); total as usize * n];
    let mut printed = Vec::new();
    for (range, part) in parts {
        let len = range.len();
        for (o, w) in widths.iter().enumerate() {
            let b = offsets[o] as usize;
            for c in 0..*w {
                values[(b + c) * n + range.start..(b + c) * n + range.end]
                    .copy_from_slice(&part.outputs[o][c * len..(c + 1) * len]);
            }
        }
        printed.extend(
            part.printed
                .into_iter()
                .map(|(lane, s)| (range.start + lane, s)),
        );
    }
    Ok(Run {
        values,
        offsets,
        printed,
        n,
    })
}
