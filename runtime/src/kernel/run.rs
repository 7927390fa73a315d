//! Running a kernel over many points on the CPU: the interpreter, or the
//! native backend ([`crate::cpu`]) where [`RunOptions::backend`] asks.

use super::bind::{bind_all, Source};
use super::{RunError, RunOptions};
use crate::backend::Backend;
use crate::cpu;
use crate::interp::{Batch, Machine, Real};
use rayon::prelude::*;
use salt_compiler::ir::Kernel;
use std::any::{Any, TypeId};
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
    let mut values = vec![R::default(); total as usize * n];
    let on_native = runs_native::<R>(kernel, opts);
    // The native code writes f32 (`runs_native` holds only when R is f32).
    let native_values = (&mut values as &mut dyn Any).downcast_mut::<Vec<f32>>();
    let printed: Vec<Vec<(usize, String)>> = match native_values {
        Some(values) if on_native => {
            let lanes = if matches!(opts.backend, Backend::CpuScalar) {
                cpu::Lanes::One
            } else {
                cpu::Lanes::Four
            };
            let native =
                cpu::compiled(kernel, lanes).map_err(|e| RunError::Internal(e.to_string()))?;
            batch_rows(values, n, &chunks)
                .into_par_iter()
                .zip(&chunks)
                .map(|(mut rows, range)| {
                    let inputs = bind_all::<f32>(kernel, src, range.clone())
                        .map_err(|e| RunError::MissingInput(e.to_string()))?;
                    let views: Vec<cpu::InputView> =
                        inputs.iter().map(cpu::InputView::of).collect();
                    let ids: Vec<u32> = range.clone().map(id).collect();
                    native.run_into(&views, &ids, range.len(), opts, &mut rows)?;
                    Ok(Vec::new())
                })
                .collect::<Result<_, RunError>>()?
        }
        _ => {
            // Every thread holds a machine's working memory at once.
            let threads = rayon::current_num_threads().min(chunks.len()).max(1);
            let needed =
                crate::interp::working_memory::<R>(kernel, n.min(BATCH)).saturating_mul(threads);
            if needed > opts.max_memory {
                return Err(RunError::Memory {
                    needed,
                    limit: opts.max_memory,
                });
            }
            batch_rows(&mut values, n, &chunks)
                .into_par_iter()
                .zip(&chunks)
                .map_init(
                    || Machine::<R>::new(kernel, opts.clone()),
                    |m, (mut rows, range)| {
                        let batch = Batch {
                            n: range.len(),
                            inputs: bind(range.clone())?,
                            point_ids: range.clone().map(id).collect(),
                        };
                        let r = m.run(&batch)?;
                        let components = r.outputs.iter().flat_map(|o| o.chunks_exact(range.len()));
                        for (row, part) in rows.iter_mut().zip(components) {
                            row.copy_from_slice(part);
                        }
                        let start = range.start;
                        Ok(r.printed
                            .into_iter()
                            .map(|(lane, s)| (start + lane, s))
                            .collect())
                    },
                )
                .collect::<Result<_, RunError>>()?
        }
    };
    let printed = printed.into_iter().flatten().collect();
    Ok(Run {
        values,
        offsets,
        printed,
        n,
    })
}

/// Every batch's part of every output row of `values` (rows of `n`
/// values): per batch in `chunks`, its range of each row in row order.
fn batch_rows<'a, V>(
    values: &'a mut [V],
    n: usize,
    chunks: &[Range<usize>],
) -> Vec<Vec<&'a mut [V]>> {
    let mut per_batch: Vec<Vec<&mut [V]>> = chunks.iter().map(|_| Vec::new()).collect();
    if n == 0 {
        return per_batch;
    }
    for row in values.chunks_mut(n) {
        for (batch, part) in per_batch.iter_mut().zip(row.chunks_mut(BATCH)) {
            batch.push(part);
        }
    }
    per_batch
}

/// Whether a run goes to the native CPU backend: asked for, in f32, and
/// needing nothing only the interpreter does (`printf` output, traces,
/// local arrays past the native stack's share, [`cpu::fits_stack`]).
pub fn runs_native<R: Real>(kernel: &Kernel, opts: &RunOptions) -> bool {
    opts.backend.is_native()
        && TypeId::of::<R>() == TypeId::of::<f32>()
        && !opts.trace
        && !(opts.printf && kernel.uses_printf())
        && cpu::fits_stack(kernel)
}
