//! `salt bench`: every noise method's speed and accuracy, or RIB scenes
//! timed by phase (`--scenes`).

use crate::common::open_gpu;
use crate::report::{self, say};
use salt_runtime::backend::Choice;
use std::path::{Path, PathBuf};

/// `salt bench --scenes`.
pub(crate) fn scenes(out: &Path, scenes: &[PathBuf], backend: Choice) -> Result<(), String> {
    let gpu = open_gpu(backend, "no GPU rows")?;
    let bar = report::progress(scenes.len() as u64, "timing", "scenes");
    let mut rows = Vec::new();
    for path in scenes {
        rows.extend(salt_cli::bench::scenes::run(
            &[path.as_path()],
            gpu.as_ref(),
            backend != Choice::Gpu,
            &Default::default(),
        )?);
        bar.inc(1);
    }
    drop(bar);
    std::fs::create_dir_all(out)
        .map_err(|e| format!("error: cannot create `{}`: {e}", out.display()))?;
    let file = out.join("scenes.csv");
    std::fs::write(&file, salt_cli::bench::scenes::csv(&rows))
        .map_err(|e| format!("error: cannot write `{}`: {e}", file.display()))?;
    say!(
        "{:<10} {:<10} {:>9} {:>10} {:>12} {:>10} {:>8} {:>12} {:>14} {:>12} {:>8} {:>12}",
        "scene",
        "backend",
        "points",
        "compile ms",
        "visibility ms",
        "shade ms",
        "bind ms",
        "points/s",
        "ops -O0 -> -O2",
        "-O0 shade ms",
        "speed-up",
        "rays ms"
    );
    for r in &rows {
        say!(
            "{:<10} {:<10} {:>9} {:>10.1} {:>12.1} {:>10.1} {:>8.1} {:>12.0} {:>14} {:>12.1} {:>7.2}x {:>12.1}",
            r.scene,
            r.backend,
            r.points,
            r.compile_ms,
            r.visibility_ms,
            r.shade_ms,
            r.bind_ms,
            r.points as f64 / (r.shade_ms / 1e3),
            format!("{} -> {}", r.kernel_ops_off, r.kernel_ops),
            r.shade_off_ms,
            r.shade_off_ms / r.shade_ms,
            r.shade_ms - r.shade_without_rays_ms
        );
    }
    say!("wrote {}", file.display());
    Ok(())
}

pub(crate) fn run(
    out: &Path,
    quick: bool,
    backend: Choice,
    dims: &[usize],
    table: Option<&Path>,
    level: salt_compiler::ir::opt::OptLevel,
) -> Result<(), String> {
    use salt_cli::bench;
    if dims.is_empty() || dims.iter().any(|d| !(1..=4).contains(d)) {
        return Err("error: --dims takes dimensions 1 to 4 (e.g. 1,2,3,4)".into());
    }
    let gpu = open_gpu(backend, "no GPU rows")?;
    std::fs::create_dir_all(out)
        .map_err(|e| format!("error: cannot create `{}`: {e}", out.display()))?;
    let opts = bench::BenchOptions {
        quick,
        gpu: gpu.is_some(),
        interp: backend != Choice::Gpu,
        cpu: backend != Choice::Gpu,
        dims: dims.to_vec(),
        level,
    };
    let rows = bench::run(&opts, gpu.as_ref());
    let write = |p: PathBuf, text: String| {
        std::fs::write(&p, text).map_err(|e| format!("error: cannot write `{}`: {e}", p.display()))
    };
    write(out.join("bench.csv"), bench::csv(&rows))?;
    if let Some(t) = table {
        write(t.to_path_buf(), bench::auto_table(&rows))?;
    }
    match bench::chart::write(out, &rows, dims) {
        Ok(()) => say!(
            "wrote {0}/bench.csv ({1} rows), {0}/speed_vs_accuracy.svg and .png{2}",
            out.display(),
            rows.len(),
            if dims.contains(&3) {
                format!(", {}/speed_vs_quality.svg and .png", out.display())
            } else {
                String::new()
            }
        ),
        Err(e) => say!(
            "wrote {}/bench.csv ({} rows); no chart: {e}",
            out.display(),
            rows.len()
        ),
    }
    for &d in dims {
        let front = bench::chart::pareto(&bench::chart::points(&rows, d));
        let names: Vec<String> = front.iter().map(|p| p.0.replace(';', ",")).collect();
        say!(
            "Pareto front {d}D ({}): {}",
            bench::chart::speed_backend(&rows),
            names.join(" < ")
        );
    }
    Ok(())
}
