//! Evaluating a kernel at user-supplied points (`salt eval`, tests,
//! benchmarks): rows of float inputs in, one output value per row out.

use crate::interp::Real;
use crate::kernel::{self, Values};
use crate::kernel::{RunError, RunOptions};
use salt_compiler::ir::Kernel;
use std::ops::Range;

/// Rows of numbers as a [`kernel::Source`]: column j is the kernel's
/// input j (a parameter; globals a kernel reads take their defaults).
pub struct Rows<'a> {
    rows: &'a [Vec<f64>],
    columns: Vec<String>,
}

impl<'a> Rows<'a> {
    /// `rows[i][j]` is input j of `kernel` at point i.
    pub fn new(kernel: &Kernel, rows: &'a [Vec<f64>]) -> Rows<'a> {
        Rows {
            rows,
            columns: kernel.inputs().iter().map(|i| i.name()).collect(),
        }
    }
}

impl kernel::Source for Rows<'_> {
    fn global(&self, _: &str, _: usize, _: Range<usize>) -> Option<Values> {
        None
    }
    fn tangent(&self, _: &str, _: bool, _: usize, _: Range<usize>) -> Option<Values> {
        None
    }
    fn space(&self, _: &str) -> Option<crate::linalg::Mat> {
        None
    }
    fn param(&self, name: &str, range: Range<usize>) -> Option<Values> {
        let j = self.columns.iter().position(|c| c == name)?;
        Some(Values::Varying(
            self.rows[range]
                .iter()
                .map(|r| r.get(j).copied().unwrap_or(0.0))
                .collect(),
        ))
    }
}

/// Runs `kernel` (float inputs, one float output) on every row; row `i`
/// gives the inputs in `Kernel::inputs` order, and is point id `i`.
pub fn eval_rows<R: Real>(
    kernel: &Kernel,
    rows: &[Vec<f64>],
    opts: &RunOptions,
) -> Result<Vec<f64>, RunError> {
    let src = Rows::new(kernel, rows);
    let run = kernel::run_batched::<R>(kernel, rows.len(), &src, &|i| i as u32, opts)?;
    Ok(run.output(0, 1).iter().map(|v| v.to_f64()).collect())
}

/// Runs a float-input, one-output `kernel` on the GPU at the `n` points
/// of `src` (`salt eval --backend gpu`, Python's `salt.noise`): point `i`
/// is id `i`.
pub fn eval_on_gpu(
    gpu: &crate::gpu::Gpu,
    kernel: &Kernel,
    src: &dyn kernel::Source,
    n: usize,
) -> Result<Vec<f32>, crate::gpu::GpuError> {
    use crate::gpu::{GpuBatch, GpuError};
    let m = salt_compiler::backend::wgsl::emit(kernel)?;
    let (inputs, uniforms) = kernel::pack(kernel, &m.layout, src, n)
        .map_err(|e| GpuError::Unsupported(e.to_string()))?;
    let ids: Vec<u32> = (0..n as u32).collect();
    let out = gpu.run(
        kernel,
        &m,
        &GpuBatch {
            n,
            inputs: &inputs,
            uniforms: &uniforms,
            point_ids: &ids,
            textures: None,
            rays: None,
        },
        crate::backend::LOOP_BUDGET,
    )?;
    Ok(out[..n].to_vec())
}

/// A CSV line that is not `columns` numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct CsvError {
    /// 1-based.
    pub line: usize,
    pub columns: usize,
    pub text: String,
}

impl std::fmt::Display for CsvError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "line {}: expected {} numbers, got `{}`",
            self.line, self.columns, self.text
        )
    }
}

impl std::error::Error for CsvError {}

/// Parses CSV rows of numbers; a first line of names (every cell starts
/// with a letter or `_`, as `x,y,z`) is a header. Returns (header, rows)
/// or the first bad line.
pub fn parse_csv(text: &str, columns: usize) -> Result<(Option<String>, Vec<Vec<f64>>), CsvError> {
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
            _ if i == 0 && cells.iter().all(|c| is_name(c)) => header = Some(line.to_string()),
            _ => {
                return Err(CsvError {
                    line: i + 1,
                    columns,
                    text: line.to_string(),
                })
            }
        }
    }
    Ok((header, rows))
}

/// A header cell: a name, not a number or anything else.
fn is_name(cell: &str) -> bool {
    cell.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') && cell.parse::<f64>().is_err()
}
