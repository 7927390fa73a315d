//! `salt eval`: a noise function at points, CSV in and CSV out.

use crate::args::{EvalKind, Precision};
use crate::common::{open_gpu, read};
use salt_runtime::backend::Choice;
use salt_runtime::kernel::RunOptions;
use std::path::Path;

#[allow(clippy::too_many_arguments)] // the verb's flags
pub(crate) fn run(
    noise: &str,
    dim: usize,
    kind: EvalKind,
    points: Option<&Path>,
    precision: Precision,
    backend: Choice,
    quantize: bool,
    level: salt_compiler::ir::opt::OptLevel,
) -> Result<(), String> {
    use salt_compiler::ir::NoiseKind;
    if !(1..=4).contains(&dim) {
        return Err(format!("error: --dim must be 1, 2, 3 or 4, not {dim}"));
    }
    let spec = salt_compiler::noise::spec::Spec::parse(noise).map_err(|e| format!("error: {e}"))?;
    let kind = match kind {
        EvalKind::Snoise => NoiseKind::Snoise,
        EvalKind::Noise => NoiseKind::Noise,
        EvalKind::Pnoise => NoiseKind::Pnoise,
        EvalKind::Cellnoise => NoiseKind::Cell,
    };
    let text = match points {
        Some(p) => read(p)?,
        None => {
            let mut s = String::new();
            std::io::Read::read_to_string(&mut std::io::stdin(), &mut s)
                .map_err(|e| format!("error: cannot read standard input: {e}"))?;
            s
        }
    };
    let columns = if kind == NoiseKind::Pnoise {
        2 * dim
    } else {
        dim
    };
    let (header, rows) = salt_runtime::eval::parse_csv(&text, columns).map_err(|e| {
        format!(
            "error: {}: {e}",
            points
                .map(|p| p.display().to_string())
                .unwrap_or("<stdin>".into())
        )
    })?;
    let kernel = salt_compiler::noise::eval_kernel_at(&spec, kind, dim, level)
        .map_err(|e| format!("error: internal error: invalid IR {e} (a bug in Salt)"))?;
    let opts = RunOptions {
        backend: backend.on_cpu(),
        quantize_filter_weights: quantize,
        ..RunOptions::default()
    };
    let gpu = match (backend, precision) {
        (Choice::Interpreter | Choice::Cpu, _) => None,
        (Choice::Gpu, Precision::F64) => {
            return Err(
                "error: --precision f64 runs on the interpreter only (use --backend interp)".into(),
            )
        }
        (Choice::Auto, Precision::F64) => None,
        (b, _) => open_gpu(b, "evaluating on the CPU backend")?,
    };
    let values = match (&gpu, precision) {
        (Some(g), _) => {
            let src = salt_runtime::eval::Rows::new(&kernel, &rows);
            salt_runtime::eval::eval_on_gpu(g, &kernel, &src, rows.len())
                .map_err(|e| format!("error: {e}"))?
                .into_iter()
                .map(f64::from)
                .collect()
        }
        (None, Precision::F32) => salt_runtime::eval::eval_rows::<f32>(&kernel, &rows, &opts)
            .map_err(|e| format!("error: {e}"))?,
        (None, Precision::F64) => salt_runtime::eval::eval_rows::<f64>(&kernel, &rows, &opts)
            .map_err(|e| format!("error: {e}"))?,
    };
    let mut out = String::new();
    let names = ["x", "y", "z", "w"];
    let head = header
        .map(|h| h.split(',').take(columns).collect::<Vec<_>>().join(","))
        .unwrap_or_else(|| {
            let mut v: Vec<String> = names[..dim].iter().map(|s| s.to_string()).collect();
            if kind == NoiseKind::Pnoise {
                v.extend(names[..dim].iter().map(|s| format!("p{s}")));
            }
            v.join(",")
        });
    out.push_str(&format!("{head},value\n"));
    for (r, v) in rows.iter().zip(values) {
        let cells: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
        out.push_str(&format!("{},{v:?}\n", cells.join(",")));
    }
    crate::common::print_stdout(&out)
}
