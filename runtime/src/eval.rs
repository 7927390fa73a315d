//! Evaluating a kernel at user-supplied points (`salt eval`, tests,
//! benchmarks): rows of float inputs in, one output value per row out.

use crate::interp::{Batch, InputData, Machine, Real, RunError, RunOptions};
use crate::render::BATCH;
use rayon::prelude::*;
use salt_compiler::ir::Kernel;

/// Runs `kernel` (float inputs, one float output) on every row; row `i`
/// gives the inputs in `Kernel::inputs` order.
pub fn eval_rows<R: Real>(
    kernel: &Kernel,
    rows: &[Vec<f64>],
    opts: &RunOptions,
) -> Result<Vec<f64>, RunError> {
    let chunks: Vec<&[Vec<f64>]> = rows.chunks(BATCH).collect();
    let parts: Vec<Result<Vec<f64>, RunError>> = chunks
        .par_iter()
        .enumerate()
        .map_init(
            || Machine::<R>::new(kernel, opts.clone()),
            |m, (ci, chunk)| {
                let n = chunk.len();
                let inputs = (0..kernel.inputs().len())
                    .map(|j| {
                        InputData::Varying(
                            chunk
                                .iter()
                                .map(|r| R::of(r.get(j).copied().unwrap_or(0.0)))
                                .collect(),
                        )
                    })
                    .collect();
                let point_ids = (0..n).map(|i| (ci * BATCH + i) as u32).collect();
                let res = m.run(&Batch {
                    n,
                    inputs,
                    point_ids,
                })?;
                Ok(res.outputs[0].iter().map(|v| v.to_f64()).collect())
            },
        )
        .collect();
    let mut out = Vec::with_capacity(rows.len());
    for p in parts {
        out.extend(p?);
    }
    Ok(out)
}

/// Parses CSV rows of numbers; a first line that is not numeric is a
/// header. Returns (header, rows) or a message naming the bad line.
pub fn parse_csv(text: &str, columns: usize) -> Result<(Option<String>, Vec<Vec<f64>>), String> {
    let mut header = None;
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let nums: Result<Vec<f64>, _> = cells
            .iter()
            .take(columns)
            .map(|c| c.parse::<f64>())
            .collect();
        match nums {
            Ok(v) if v.len() == columns => rows.push(v),
            // A first line with a non-numeric cell is a header.
            _ if i == 0 && cells.iter().any(|c| c.parse::<f64>().is_err()) => {
                header = Some(line.to_string())
            }
            _ => {
                return Err(format!(
                    "line {}: expected {columns} numbers, got `{line}`",
                    i + 1
                ))
            }
        }
    }
    Ok((header, rows))
}
