//! The `salt` command line: check, compile and render RenderMan shaders.

use clap::{Args, Parser, Subcommand, ValueEnum};
use salt_compiler::{compile_source, CompileOptions, ParamValue};
use salt_runtime::gpu::{Gpu, GpuBatch, GpuError};
use salt_runtime::interp::RunOptions;

const PRINTF_NOTE: &str =
    "note: printf is dropped on the GPU; `salt debug FILE --pixel X,Y` prints it for one pixel";

/// Iterations one loop may run per point on the GPU.
const GPU_LOOP_BUDGET: u32 = 1_000_000;
use salt_runtime::render::{self, TextureCache};
use salt_runtime::rib::render as rib_render;
use salt_runtime::scene::{Primitive, Scene};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "salt",
    version,
    about = "Salt: a RenderMan-style shading language compiler for procedural noise"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Options of every verb that reads shaders (as cpp takes them).
#[derive(Args, Clone)]
struct SourceArgs {
    /// Add a directory to the #include search path.
    #[arg(short = 'I', value_name = "DIR")]
    include: Vec<PathBuf>,
    /// Define a preprocessor macro: NAME or NAME=VALUE.
    #[arg(short = 'D', value_name = "NAME[=VALUE]")]
    define: Vec<String>,
    /// Default noise method for noise calls that name none (`auto`:
    /// the fastest measured evaluation within --tolerance).
    #[arg(long, default_value = "perlin02")]
    noise: String,
    /// Max error (vs the exact f64 function) an `auto` noise method must meet.
    #[arg(long, default_value_t = 1e-3)]
    tolerance: f64,
    /// A `salt bench` CSV for `auto` instead of the committed table.
    #[arg(long, value_name = "CSV")]
    noise_table: Option<PathBuf>,
    /// Add a directory where RIB scenes' shaders are found (after the
    /// RIB's own directory; -I directories are searched too).
    #[arg(long = "shader-path", value_name = "DIR")]
    shader_path: Vec<PathBuf>,
}

/// What the verbs that shade a scene (render, diff, debug) share.
#[derive(Args, Clone)]
struct ShadeArgs {
    /// Override a shader parameter: NAME=VALUE (a number, 3 or 16 numbers separated by commas, or a string).
    #[arg(long = "param", value_name = "NAME=VALUE")]
    params: Vec<String>,
    /// The default scene's primitive (default: sphere).
    #[arg(long, value_enum)]
    scene: Option<SceneKind>,
    #[command(flatten)]
    src: SourceArgs,
}

/// What `--size` and `--samples` change in a RIB scene (its `Format` and
/// `PixelSamples`).
#[derive(Clone, Copy, Default)]
struct RibOverrides {
    size: Option<(usize, usize)>,
    samples: Option<usize>,
}

impl RibOverrides {
    /// The overrides a shading verb's flags give a RIB scene; the flags
    /// that only make sense for one shader are errors.
    fn from_flags(
        size: Option<&str>,
        samples: Option<usize>,
        shade: &ShadeArgs,
    ) -> Result<RibOverrides, String> {
        if !shade.params.is_empty() || shade.scene.is_some() {
            return Err("error: --param and --scene are for a single shader; a RIB scene gives its shaders' parameters and its geometry itself".into());
        }
        Ok(RibOverrides {
            size: size.map(parse_size).transpose()?,
            samples: samples.map(check_samples).transpose()?,
        })
    }
}

fn check_samples(n: usize) -> Result<usize, String> {
    if n == 0 || n > 16 {
        return Err("error: --samples must be between 1 and 16".into());
    }
    Ok(n)
}

#[derive(Subcommand)]
enum Command {
    /// Check shaders and print diagnostics (exit 1 on any error).
    Check {
        files: Vec<PathBuf>,
        #[command(flatten)]
        src: SourceArgs,
    },
    /// Compile a shader and print or write an intermediate form.
    Compile {
        file: PathBuf,
        #[arg(short, long)]
        output: Option<PathBuf>,
        #[arg(long, value_enum, default_value = "ir")]
        emit: Emit,
        /// Say which method each `auto` noise call got, and why.
        #[arg(long)]
        explain_noise: bool,
        /// List what the kernel was specialized to (folded parameters,
        /// emitted noise code and textures, derivatives), with
        /// --explain-noise's notes.
        #[arg(long)]
        explain: bool,
        #[command(flatten)]
        src: SourceArgs,
    },
    /// Measure every noise method's speed and accuracy: DIR/bench.csv and
    /// the chart DIR/speed_vs_accuracy.svg/.png.
    Bench {
        #[arg(long, default_value = "bench")]
        out: PathBuf,
        /// Small batches (65,536 points) for a run of under 2 minutes.
        #[arg(long)]
        quick: bool,
        /// auto: the GPU when there is one, and the interpreter.
        #[arg(long, value_enum, default_value = "auto")]
        backend: Backend,
        #[arg(long, value_delimiter = ',', default_value = "1,2,3,4")]
        dims: Vec<usize>,
        /// Also write the table `--noise auto` reads to this file.
        #[arg(long, value_name = "CSV")]
        write_table: Option<PathBuf>,
        /// Time these RIB scenes by phase instead (compile, visibility,
        /// shading per backend): DIR/scenes.csv.
        #[arg(long, value_name = "RIB", num_args = 1..)]
        scenes: Vec<PathBuf>,
    },
    /// Render a surface shader on the default scene, or a RIB scene, to a
    /// PNG (with alpha).
    Render {
        /// A shader (.sl) or a scene (.rib).
        file: PathBuf,
        /// The PNG to write (default: out.png; for a RIB scene, its
        /// Display name with .png).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Image size, WxH (default 256x256; replaces a RIB scene's Format).
        #[arg(long)]
        size: Option<String>,
        #[arg(long, value_enum, default_value = "auto")]
        backend: Backend,
        /// Samples per pixel along each axis, N x N (default 1; replaces a
        /// RIB scene's PixelSamples).
        #[arg(long)]
        samples: Option<usize>,
        #[command(flatten)]
        shade: ShadeArgs,
    },
    /// Render a shader on the GPU and the interpreter and compare them per
    /// pixel: max and RMS difference, and a heat map of where they differ.
    Diff {
        file: PathBuf,
        /// Heat-map PNG (black = equal, up to white at the largest difference).
        #[arg(short, long, default_value = "diff.png")]
        output: PathBuf,
        /// Image size, WxH (default 128x128; replaces a RIB scene's Format).
        #[arg(long)]
        size: Option<String>,
        #[command(flatten)]
        shade: ShadeArgs,
    },
    /// Where each noise method breaks down: coordinate magnitude, texture
    /// density, smoothness, periods. CSVs and charts under DIR.
    Stability {
        #[arg(long, default_value = "stability")]
        out: PathBuf,
        /// Fewer points per measurement (under 2 minutes).
        #[arg(long)]
        quick: bool,
    },
    /// Trace a shader with the interpreter: every statement one pixel
    /// executes (`--pixel X,Y`), or the pixels whose outputs are NaN or
    /// infinite and where the first bad value came from (`--nan`).
    Debug {
        file: PathBuf,
        /// The pixel to trace, X,Y (0,0 is the top left).
        #[arg(long, value_name = "X,Y")]
        pixel: Option<String>,
        /// Find non-finite pixels, write their mask and explain the first.
        #[arg(long)]
        nan: bool,
        /// Only list assignments to these variables (comma-separated).
        #[arg(long, value_delimiter = ',')]
        watch: Vec<String>,
        /// Print the trace as JSON.
        #[arg(long)]
        json: bool,
        /// The mask PNG written by --nan.
        #[arg(short, long, default_value = "nan_mask.png")]
        output: PathBuf,
        /// Image size, WxH (default 256x256; replaces a RIB scene's Format).
        #[arg(long)]
        size: Option<String>,
        #[command(flatten)]
        shade: ShadeArgs,
    },
    /// Evaluate a noise function at points: CSV in (x[,y[,z[,w]]], then
    /// periods for pnoise), CSV out (the inputs and the value).
    Eval {
        /// Noise method: a preset or a combination (e.g. olano:hash=perm256).
        #[arg(long, default_value = "perlin02")]
        noise: String,
        #[arg(long, default_value_t = 3)]
        dim: usize,
        /// Which function: snoise (signed, default), noise, pnoise, cellnoise.
        #[arg(long, value_enum, default_value = "snoise")]
        kind: EvalKind,
        /// The points; standard input when absent.
        #[arg(long)]
        points: Option<PathBuf>,
        #[arg(long, value_enum, default_value = "f32")]
        precision: Precision,
        #[arg(long, value_enum, default_value = "auto")]
        backend: Backend,
        /// Round noise-texture filter weights to 8 bits (as most GPUs do).
        #[arg(long)]
        quantize_filter: bool,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum EvalKind {
    Snoise,
    Noise,
    Pnoise,
    Cellnoise,
}

#[derive(Clone, Copy, ValueEnum, PartialEq)]
enum Precision {
    F32,
    F64,
}

#[derive(Clone, Copy, ValueEnum)]
enum Emit {
    Ast,
    Ir,
    Wgsl,
}

#[derive(Clone, Copy, ValueEnum, PartialEq)]
enum Backend {
    Auto,
    Gpu,
    Interp,
}

#[derive(Clone, Copy, ValueEnum)]
enum SceneKind {
    Sphere,
    Plane,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            if !msg.is_empty() {
                eprintln!("{msg}");
            }
            ExitCode::from(1)
        }
    }
}

fn options(src: &SourceArgs, params: &[(String, ParamValue)]) -> Result<CompileOptions, String> {
    let mut o = CompileOptions {
        defines: src.define.clone(),
        include_dirs: src.include.clone(),
        ..Default::default()
    };
    o.lower.noise_method = src.noise.clone();
    o.lower.params = params.to_vec();
    if !(src.tolerance > 0.0 && src.tolerance.is_finite()) {
        return Err(format!(
            "error: --tolerance must be a positive number, not {}",
            src.tolerance
        ));
    }
    o.lower.tolerance = src.tolerance;
    o.lower.noise_table = src.noise_table.as_deref().map(read).transpose()?;
    Ok(o)
}

fn read(path: &Path) -> Result<String, String> {
    std::fs::read(path)
        .map(|b| String::from_utf8_lossy(&b).into_owned())
        .map_err(|e| format!("error: cannot read `{}`: {e}", path.display()))
}

fn compile(path: &Path, opts: &CompileOptions) -> Result<salt_compiler::Compilation, String> {
    let text = read(path)?;
    let c = compile_source(&path.display().to_string(), &text, opts);
    eprint!("{}", c.render_diagnostics());
    if !c.ok() {
        let n = c.diagnostics.error_count();
        return Err(format!(
            "error: {} failed with {n} error{}",
            path.display(),
            if n == 1 { "" } else { "s" }
        ));
    }
    Ok(c)
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Check { files, src } => {
            if files.is_empty() {
                return Err("error: `salt check` needs at least one shader file".into());
            }
            let mut failed = 0;
            for f in &files {
                if is_rib(f) {
                    if let Err(e) = check_rib(f, &src) {
                        eprintln!("{e}");
                        failed += 1;
                    }
                    continue;
                }
                if let Err(e) = compile(f, &options(&src, &[])?) {
                    eprintln!("{e}");
                    failed += 1;
                }
            }
            if failed > 0 {
                return Err(format!("error: {failed} of {} file(s) failed", files.len()));
            }
            Ok(())
        }
        Command::Stability { out, quick } => stability_command(&out, quick),
        Command::Bench {
            out,
            quick,
            backend,
            dims,
            write_table,
            scenes,
        } => {
            if scenes.is_empty() {
                bench_command(&out, quick, backend, &dims, write_table.as_deref())
            } else {
                bench_scenes_command(&out, &scenes, backend)
            }
        }
        Command::Compile {
            file,
            output,
            emit,
            explain_noise,
            explain,
            src,
        } => {
            if is_rib(&file) {
                return compile_rib(&file, output.as_deref(), emit, explain, explain_noise, &src);
            }
            let mut opts = options(&src, &[])?;
            opts.lower.explain_noise = explain_noise || explain;
            let c = compile(&file, &opts)?;
            if explain {
                eprint!("{}", explain_shader(c.shader.as_ref().expect("ok")));
            }
            let kernel = &c.shader.as_ref().expect("ok").kernel;
            let text = match emit {
                Emit::Ast => format!("{:#?}\n", c.ast.as_ref().map(|a| &a.items)),
                Emit::Ir => salt_compiler::ir::print_kernel(kernel),
                Emit::Wgsl => emit_wgsl(kernel)?,
            };
            write_or_print(output.as_deref(), &text)
        }
        Command::Diff {
            file,
            output,
            size,
            shade,
        } => diff_command(&file, &output, size.as_deref(), &shade),
        Command::Debug {
            file,
            pixel,
            nan,
            watch,
            json,
            output,
            size,
            shade,
        } => {
            if is_rib(&file) {
                let target = match (pixel, nan) {
                    (Some(p), false) => Some(parse_pixel(&p)?),
                    (None, true) => None,
                    _ => {
                        return Err(
                            "error: `salt debug` needs exactly one of --pixel X,Y and --nan".into(),
                        )
                    }
                };
                let ov = RibOverrides::from_flags(size.as_deref(), None, &shade)?;
                return debug_rib(&file, target, &output, &watch, json, &shade.src, ov);
            }
            let (w, h) = parse_size(size.as_deref().unwrap_or("256x256"))?;
            let (c, scene, opts) = prepare(&file, &shade)?;
            let kernel = &c.shader.as_ref().expect("ok").kernel;
            let pts = render::shading_points(&scene, w, h, 1);
            let target = match (pixel, nan) {
                (Some(p), false) => parse_pixel(&p)?,
                (None, true) => {
                    let (bad, mask) =
                        salt_runtime::debug::nonfinite_pixels(kernel, &scene, &pts, &opts)
                            .map_err(|e| runtime_error(&c, &e))?;
                    mask.save_png(&output).map_err(|e| format!("error: {e}"))?;
                    eprintln!(
                        "{} of {} pixels are not finite; mask written to {}",
                        bad.len(),
                        w * h,
                        output.display()
                    );
                    match bad.first() {
                        Some(p) => *p,
                        None => return Ok(()),
                    }
                }
                _ => {
                    return Err(
                        "error: `salt debug` needs exactly one of --pixel X,Y and --nan".into(),
                    )
                }
            };
            let t = salt_runtime::debug::trace_pixel(kernel, &scene, &pts, target, &opts).map_err(
                |e| match e {
                    salt_runtime::debug::DebugError::Run(e) => runtime_error(&c, &e),
                    e => format!("error: {e}"),
                },
            )?;
            if nan {
                if let Some(d) = salt_runtime::debug::explain_nonfinite(&t, &c.sources) {
                    eprint!("{d}");
                }
            }
            if json {
                println!(
                    "{}",
                    salt_runtime::debug::to_json(&t, kernel, &c.sources, &watch)
                );
            } else {
                print!(
                    "{}",
                    salt_runtime::debug::format_text(&t, kernel, &c.sources, &watch)
                );
            }
            Ok(())
        }
        Command::Eval {
            noise,
            dim,
            kind,
            points,
            precision,
            backend,
            quantize_filter,
        } => eval_command(
            &noise,
            dim,
            kind,
            points.as_deref(),
            precision,
            backend,
            quantize_filter,
        ),
        Command::Render {
            file,
            output,
            size,
            backend,
            samples,
            shade,
        } => {
            if is_rib(&file) {
                let ov = RibOverrides::from_flags(size.as_deref(), samples, &shade)?;
                return render_rib(&file, output, backend, &shade.src, ov);
            }
            let output = output.unwrap_or_else(|| PathBuf::from("out.png"));
            let (w, h) = parse_size(size.as_deref().unwrap_or("256x256"))?;
            let samples = check_samples(samples.unwrap_or(1))?;
            if w * h * samples * samples > render::MAX_POINTS {
                return Err(format!("error: {w}x{h} with {samples}x{samples} samples is more than {} shading points", render::MAX_POINTS));
            }
            let (c, scene, opts) = prepare(&file, &shade)?;
            let shader = c.shader.as_ref().expect("ok");
            let pts = render::shading_points(&scene, w, h, samples);
            if backend != Backend::Interp && shader.kernel.uses_printf() {
                eprintln!("{PRINTF_NOTE}");
            }
            let gpu_image = match backend {
                Backend::Interp => None,
                Backend::Gpu => {
                    let gpu = Gpu::new().map_err(|e| format!("error: {e}"))?;
                    let img = render::shade_gpu(
                        &gpu,
                        &shader.kernel,
                        &scene,
                        &pts,
                        GPU_LOOP_BUDGET,
                        Some(&opts.textures),
                    )
                    .map_err(|e| format!("error: {e}\n  help: use --backend interp"))?;
                    Some(img)
                }
                Backend::Auto => match Gpu::new() {
                    Ok(gpu) => {
                        match render::shade_gpu(
                            &gpu,
                            &shader.kernel,
                            &scene,
                            &pts,
                            GPU_LOOP_BUDGET,
                            Some(&opts.textures),
                        ) {
                            Ok(img) => Some(img),
                            Err(GpuError::Unsupported(why)) => {
                                eprintln!("note: {why}; rendering with the interpreter");
                                None
                            }
                            Err(e) => return Err(format!("error: {e}")),
                        }
                    }
                    Err(e) => {
                        let first = e.to_string().lines().next().unwrap_or("").to_string();
                        eprintln!("note: {first}; rendering with the interpreter");
                        None
                    }
                },
            };
            let img = match gpu_image {
                Some(img) => img,
                None => {
                    render::shade_interp::<f32>(&shader.kernel, &scene, &pts, &opts)
                        .map_err(|e| runtime_error(&c, &e))?
                        .0
                }
            };
            img.save_png(&output).map_err(|e| format!("error: {e}"))?;
            eprintln!("wrote {} ({w}x{h})", output.display());
            Ok(())
        }
    }
}

fn eval_command(
    noise: &str,
    dim: usize,
    kind: EvalKind,
    points: Option<&Path>,
    precision: Precision,
    backend: Backend,
    quantize: bool,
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
    let kernel = salt_compiler::noise::eval_kernel(&spec, kind, dim);
    let opts = RunOptions {
        quantize_filter_weights: quantize,
        ..RunOptions::default()
    };
    let gpu = match (backend, precision) {
        (Backend::Interp, _) => None,
        (Backend::Gpu, Precision::F64) => {
            return Err(
                "error: --precision f64 runs on the interpreter only (use --backend interp)".into(),
            )
        }
        (Backend::Auto, Precision::F64) => None,
        (b, _) => open_gpu(b, "evaluating with the interpreter")?,
    };
    let values = match (&gpu, precision) {
        (Some(g), _) => gpu_eval(g, &kernel, &rows).map_err(|e| format!("error: {e}"))?,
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
    print!("{out}");
    Ok(())
}

fn parse_params(params: &[String]) -> Result<Vec<(String, ParamValue)>, String> {
    params
        .iter()
        .map(|p| match p.split_once('=') {
            Some((n, v)) => Ok((n.trim().to_string(), ParamValue::parse(v))),
            None => Err(format!("error: --param expects NAME=VALUE, got `{p}`")),
        })
        .collect()
}

/// The shader compiled with the parameter overrides, its scene, and run
/// options whose texture search starts beside the shader.
fn prepare(
    file: &Path,
    shade: &ShadeArgs,
) -> Result<(salt_compiler::Compilation, Scene, RunOptions), String> {
    let ps = parse_params(&shade.params)?;
    let c = compile(file, &options(&shade.src, &ps)?)?;
    let scene = Scene::new(match shade.scene.unwrap_or(SceneKind::Sphere) {
        SceneKind::Sphere => Primitive::Sphere,
        SceneKind::Plane => Primitive::Plane,
    });
    let opts = RunOptions {
        textures: TextureCache::new(vec![file
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()]),
        ..RunOptions::default()
    };
    Ok((c, scene, opts))
}

/// `salt diff`: a shader on the default scene, or a RIB scene, on both
/// backends.
fn diff_command(
    file: &Path,
    output: &Path,
    size: Option<&str>,
    shade: &ShadeArgs,
) -> Result<(), String> {
    let gpu = Gpu::new().map_err(|e| format!("error: {e}"))?;
    let (a, b) = if is_rib(file) {
        let cs = load_rib(
            file,
            &shade.src,
            false,
            RibOverrides::from_flags(size, None, shade)?,
        )?;
        let points = rib_render::visibility(&cs)?;
        (
            rib_render::shade(&cs, &points, salt_runtime::api::Backend::Gpu(&gpu))?,
            rib_render::shade(&cs, &points, salt_runtime::api::Backend::Interpreter)?,
        )
    } else {
        let (w, h) = parse_size(size.unwrap_or("128x128"))?;
        let (c, scene, opts) = prepare(file, shade)?;
        let kernel = &c.shader.as_ref().expect("ok").kernel;
        let pts = render::shading_points(&scene, w, h, 1);
        let a = render::shade_gpu(
            &gpu,
            kernel,
            &scene,
            &pts,
            GPU_LOOP_BUDGET,
            Some(&opts.textures),
        )
        .map_err(|e| format!("error: {e}"))?;
        let b = render::shade_interp::<f32>(kernel, &scene, &pts, &opts)
            .map_err(|e| runtime_error(&c, &e))?
            .0;
        (a, b)
    };
    let (w, h) = (a.width, a.height);
    let per_pixel: Vec<f32> = a
        .rgba
        .iter()
        .zip(&b.rgba)
        .map(|(x, y)| (0..4).map(|i| (x[i] - y[i]).abs()).fold(0.0, f32::max))
        .collect();
    let (worst, max) =
        per_pixel.iter().enumerate().fold(
            (0, 0.0f32),
            |acc, (i, d)| if *d > acc.1 { (i, *d) } else { acc },
        );
    let rms = (per_pixel.iter().map(|d| (*d as f64).powi(2)).sum::<f64>() / per_pixel.len() as f64)
        .sqrt();
    let heat: Vec<u8> = per_pixel
        .iter()
        .flat_map(|d| {
            let t = if max > 0.0 { d / max } else { 0.0 };
            let r = (t * 3.0).min(1.0);
            let g = (t * 3.0 - 1.0).clamp(0.0, 1.0);
            let bl = (t * 3.0 - 2.0).clamp(0.0, 1.0);
            [
                (r * 255.0) as u8,
                (g * 255.0) as u8,
                (bl * 255.0) as u8,
                255,
            ]
        })
        .collect();
    image::save_buffer(output, &heat, w as u32, h as u32, image::ColorType::Rgba8)
        .map_err(|e| format!("error: cannot write `{}`: {e}", output.display()))?;
    println!("device: {}", gpu.describe());
    println!(
        "max |GPU - interp| = {max:e} at pixel ({}, {}); RMS {rms:e} over {} pixels",
        worst % w,
        worst / w,
        per_pixel.len()
    );
    eprintln!("wrote {}", output.display());
    Ok(())
}

/// Evaluates a float-input, one-output kernel on the GPU.
fn gpu_eval(
    g: &Gpu,
    kernel: &salt_compiler::ir::Kernel,
    rows: &[Vec<f64>],
) -> Result<Vec<f64>, GpuError> {
    let m = salt_compiler::naga_out::emit(kernel)?;
    let n = rows.len();
    let comps = m.layout.input_components as usize;
    let mut inputs = vec![0f32; comps * n];
    for (i, r) in rows.iter().enumerate() {
        for c in 0..comps {
            inputs[c * n + i] = r.get(c).copied().unwrap_or(0.0) as f32;
        }
    }
    let ids: Vec<u32> = (0..n as u32).collect();
    let out = g.run(
        kernel,
        &m,
        &GpuBatch {
            n,
            inputs: &inputs,
            uniforms: &[],
            point_ids: &ids,
            textures: None,
        },
        GPU_LOOP_BUDGET,
    )?;
    Ok(out[..n].iter().map(|v| *v as f64).collect())
}

fn runtime_error(c: &salt_compiler::Compilation, e: &salt_runtime::interp::RunError) -> String {
    e.render(&c.sources)
}

/// The GPU a `--backend` asks for: none for `interp`, an error for `gpu`
/// without an adapter, and for `auto` without one a note that the work
/// (`fallback`, e.g. "rendering with the interpreter") goes on without it.
fn open_gpu(backend: Backend, fallback: &str) -> Result<Option<Gpu>, String> {
    match backend {
        Backend::Interp => Ok(None),
        Backend::Gpu => Gpu::new().map(Some).map_err(|e| format!("error: {e}")),
        Backend::Auto => Ok(Gpu::new()
            .map_err(|e| {
                let first = e.to_string().lines().next().unwrap_or("").to_string();
                eprintln!("note: {first}; {fallback}");
            })
            .ok()),
    }
}

fn is_rib(path: &Path) -> bool {
    path.extension().is_some_and(|e| e == "rib")
}

/// Reads a RIB scene and compiles its shaders; diagnostics are printed
/// (with `explain_noise`, each `auto` noise choice too).
fn load_rib(
    path: &Path,
    src: &SourceArgs,
    explain_noise: bool,
    ov: RibOverrides,
) -> Result<rib_render::CompiledScene, String> {
    let text = read(path)?;
    let mut sources = salt_compiler::diag::SourceMap::new();
    let (mut scene, diags) =
        salt_runtime::rib::read(&mut sources, &path.display().to_string(), &text);
    if let Some((w, h)) = ov.size {
        (scene.width, scene.height) = (w, h);
    }
    if let Some(n) = ov.samples {
        scene.pixel_samples = (n as f64, n as f64);
    }
    let failed = |n: usize| {
        format!(
            "error: {} failed with {n} error{}",
            path.display(),
            if n == 1 { "" } else { "s" }
        )
    };
    eprint!("{}", diags.render(&sources));
    if diags.has_errors() {
        return Err(failed(diags.error_count()));
    }
    let mut shader_paths = src.shader_path.clone();
    shader_paths.extend(src.include.iter().cloned());
    let mut compile = options(src, &[])?;
    compile.lower.explain_noise = explain_noise;
    let opts = rib_render::SceneOptions {
        shader_paths,
        compile,
    };
    match rib_render::compile_scene(scene, path, sources, &opts) {
        Ok(cs) => {
            eprint!("{}", cs.warnings.render(&cs.sources));
            Ok(cs)
        }
        Err((sources, diags)) => {
            eprint!("{}", diags.render(&sources));
            Err(failed(diags.error_count()))
        }
    }
}

fn check_rib(path: &Path, src: &SourceArgs) -> Result<(), String> {
    let cs = load_rib(path, src, false, RibOverrides::default())?;
    let scene = &cs.scene;
    eprintln!(
        "{}: {}x{}, {} light(s), {} object(s), output {}",
        path.display(),
        scene.width,
        scene.height,
        scene.lights.len(),
        scene.objects.len(),
        scene.display.as_deref().unwrap_or("(none)")
    );
    Ok(())
}

/// `salt debug SCENE.rib`: with a pixel, the trace of its first sample
/// through its object's connected shaders; without, the pixels of any
/// object whose outputs are not finite (the mask goes to `mask`), and the
/// trace of the first one with where its bad value came from.
fn debug_rib(
    path: &Path,
    target: Option<(usize, usize)>,
    mask: &Path,
    watch: &[String],
    json: bool,
    src: &SourceArgs,
    ov: RibOverrides,
) -> Result<(), String> {
    let cs = load_rib(path, src, false, ov)?;
    let points = rib_render::visibility(&cs)?;
    let (w, h) = (cs.scene.width, cs.scene.height);
    let opts = RunOptions {
        textures: TextureCache::new(cs.texture_dirs.clone()),
        ..RunOptions::default()
    };
    let (x, y, object) = match target {
        Some((x, y)) => {
            if x >= w || y >= h {
                return Err(format!(
                    "error: pixel ({x}, {y}) is outside the {w}x{h} image"
                ));
            }
            let pixel = y * w + x;
            let Some(object) = points.iter().position(|p| p.pixel.contains(&pixel)) else {
                return Err(format!("error: pixel ({x}, {y}) sees no object"));
            };
            (x, y, object)
        }
        None => {
            // (raster index, object) of every non-finite pixel.
            let mut bad = Vec::new();
            for (object, pts) in points.iter().enumerate() {
                let (b, _) = salt_runtime::debug::nonfinite_pixels(
                    &cs.kernels[object],
                    &cs.spaces[object],
                    pts,
                    &opts,
                )
                .map_err(|e| format!("error: {e}"))?;
                bad.extend(b.into_iter().map(|(x, y)| (y * w + x, object)));
            }
            bad.sort();
            bad.dedup_by_key(|b| b.0);
            let mut img = render::Image {
                width: w,
                height: h,
                rgba: vec![[0.0, 0.0, 0.0, 1.0]; w * h],
            };
            for (i, _) in &bad {
                img.rgba[*i] = [1.0; 4];
            }
            img.save_png(mask).map_err(|e| format!("error: {e}"))?;
            eprintln!(
                "{} of {} pixels are not finite; mask written to {}",
                bad.len(),
                w * h,
                mask.display()
            );
            match bad.first() {
                Some((i, object)) => (i % w, i / w, *object),
                None => return Ok(()),
            }
        }
    };
    let kernel = &cs.kernels[object];
    eprintln!(
        "pixel ({x}, {y}) sees object {} ({})",
        object + 1,
        cs.sources.location(cs.scene.objects[object].span)
    );
    let t = salt_runtime::debug::trace_pixel(
        kernel,
        &cs.spaces[object],
        &points[object],
        (x, y),
        &opts,
    )
    .map_err(|e| format!("error: {e}"))?;
    if target.is_none() {
        if let Some(d) = salt_runtime::debug::explain_nonfinite(&t, &cs.sources) {
            eprint!("{d}");
        }
    }
    if json {
        println!(
            "{}",
            salt_runtime::debug::to_json(&t, kernel, &cs.sources, watch)
        );
    } else {
        print!(
            "{}",
            salt_runtime::debug::format_text(&t, kernel, &cs.sources, watch)
        );
    }
    Ok(())
}

/// `salt render SCENE.rib`.
fn render_rib(
    path: &Path,
    output: Option<PathBuf>,
    backend: Backend,
    src: &SourceArgs,
    ov: RibOverrides,
) -> Result<(), String> {
    let cs = load_rib(path, src, false, ov)?;
    let output = output.unwrap_or_else(|| rib_render::default_output(&cs.scene));
    let gpu = open_gpu(backend, "rendering with the interpreter")?;
    let start = std::time::Instant::now();
    let img = match &gpu {
        Some(g) => rib_render::render(&cs, salt_runtime::api::Backend::Gpu(g)),
        None => rib_render::render(&cs, salt_runtime::api::Backend::Interpreter),
    }?;
    img.save_png(&output).map_err(|e| format!("error: {e}"))?;
    let (sx, sy) = rib_render::samples(&cs.scene);
    eprintln!(
        "wrote {} ({}x{}, {sx}x{sy} samples, {} object(s), {:.2} s)",
        output.display(),
        img.width,
        img.height,
        cs.scene.objects.len(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// A kernel's WGSL (its IR with the error when naga rejects the module).
fn emit_wgsl(kernel: &salt_compiler::ir::Kernel) -> Result<String, String> {
    if kernel.uses_printf() {
        eprintln!("{PRINTF_NOTE}");
    }
    match salt_compiler::naga_out::emit(kernel) {
        Ok(m) => Ok(m.wgsl),
        Err(e @ salt_compiler::naga_out::GpuError::Invalid(_)) => Err(format!(
            "{}\nerror: {e}",
            salt_compiler::ir::print_kernel(kernel)
        )),
        Err(e) => Err(format!("error: {e}")),
    }
}

fn write_or_print(output: Option<&Path>, text: &str) -> Result<(), String> {
    match output {
        Some(p) => std::fs::write(p, text)
            .map_err(|e| format!("error: cannot write `{}`: {e}", p.display())),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

/// `salt compile SCENE.rib`: each object's connected kernel (IR or WGSL,
/// one after the other), and with `--explain` what each was specialized
/// to by the scene.
fn compile_rib(
    path: &Path,
    output: Option<&Path>,
    emit: Emit,
    explain: bool,
    explain_noise: bool,
    src: &SourceArgs,
) -> Result<(), String> {
    let cs = load_rib(path, src, explain || explain_noise, RibOverrides::default())?;
    let mut text = String::new();
    for (i, (o, kernel)) in cs.scene.objects.iter().zip(&cs.kernels).enumerate() {
        let at = cs.sources.location(o.span);
        if explain {
            eprint!("{}", explain_object(&cs, i));
        }
        let body = match emit {
            Emit::Ast => return Err("error: --emit ast is for one shader, not a RIB scene".into()),
            Emit::Ir => salt_compiler::ir::print_kernel(kernel),
            Emit::Wgsl => emit_wgsl(kernel)?,
        };
        text.push_str(&format!("// object {} ({at})\n{body}\n", i + 1));
    }
    write_or_print(output, &text)
}

/// What object `i`'s kernel connects and what the scene folded into it.
fn explain_object(cs: &rib_render::CompiledScene, i: usize) -> String {
    let o = &cs.scene.objects[i];
    let a = &o.attributes;
    let mut out = format!(
        "explain: object {} ({})\n",
        i + 1,
        cs.sources.location(o.span)
    );
    let shaders: Vec<(&str, &salt_runtime::rib::ShaderRef)> = [
        ("displacement", a.displacement.as_ref()),
        ("surface", a.surface.as_ref()),
        ("atmosphere", a.atmosphere.as_ref()),
    ]
    .into_iter()
    .filter_map(|(role, r)| r.map(|r| (role, r)))
    .chain(
        a.lights
            .iter()
            .map(|&l| ("light", &cs.scene.lights[l].shader)),
    )
    .collect();
    if a.surface.is_none() {
        out.push_str("  surface: defaultsurface (the object names none)\n");
    }
    for (role, r) in shaders {
        let show = |v: &ParamValue| match v {
            ParamValue::Float(f) => f.to_string(),
            ParamValue::Str(s) => format!("{s:?}"),
            ParamValue::Triple(t) => format!("({}, {}, {})", t[0], t[1], t[2]),
            ParamValue::Matrix(m) => format!("{m:?}"),
            ParamValue::Array(a) => format!("{a:?}"),
        };
        let values: Vec<String> = r
            .params
            .iter()
            .map(|(n, v)| format!("{n} = {}", show(v)))
            .collect();
        out.push_str(&format!(
            "  {role} `{}`: values folded as constants: {}\n",
            r.name,
            if values.is_empty() {
                "none (defaults)".into()
            } else {
                values.join(", ")
            }
        ));
    }
    let mut spaces: Vec<&str> = cs.spaces[i].keys().map(String::as_str).collect();
    spaces.sort_unstable();
    out.push_str(&format!(
        "  coordinate systems folded as constants: {}\n",
        spaces.join(", ")
    ));
    out.push_str(&explain_kernel(&cs.kernels[i]));
    out
}

/// `salt compile --explain`: what the kernel holds and what it left out.
fn explain_shader(sh: &salt_compiler::lower::Lowered) -> String {
    let mut out = format!("explain: {} shader `{}`\n", sh.kind.name(), sh.name);
    let params: Vec<String> = sh
        .params
        .iter()
        .map(|p| format!("{}{}", p.name, if p.bound { " (bound)" } else { "" }))
        .collect();
    out.push_str(&format!(
        "  parameters folded into the kernel as constants: {}\n",
        if params.is_empty() {
            "none".into()
        } else {
            params.join(", ")
        }
    ));
    out.push_str(&explain_kernel(&sh.kernel));
    out
}

/// The noise code, textures, derivative code and size of a kernel.
fn explain_kernel(k: &salt_compiler::ir::Kernel) -> String {
    let mut out = String::new();
    let (twins, helpers): (Vec<&str>, Vec<&str>) = k
        .functions()
        .iter()
        .map(|f| f.name.as_str())
        .partition(|n| n.ends_with("_d"));
    out.push_str(&format!(
        "  noise code emitted (only the method x kind x dimension the shader calls): {}\n",
        if helpers.is_empty() {
            "none".into()
        } else {
            helpers.join(", ")
        }
    ));
    let textures: Vec<String> = k
        .noise_textures()
        .iter()
        .map(|t| {
            format!(
                "{0}x{0} texels ({1} per lattice unit)",
                61 * t.texels_per_unit,
                t.texels_per_unit
            )
        })
        .collect();
    out.push_str(&format!(
        "  noise textures created: {}\n",
        if textures.is_empty() {
            "none".into()
        } else {
            textures.join(", ")
        }
    ));
    let tangents: Vec<String> = k
        .inputs()
        .iter()
        .filter(|i| matches!(i.kind, salt_compiler::ir::InputKind::Tangent { .. }))
        .map(|i| i.name())
        .collect();
    if tangents.is_empty() && twins.is_empty() {
        out.push_str("  derivatives: none needed (no tangent code)\n");
    } else {
        out.push_str(&format!(
            "  derivatives: tangent inputs {}; tangent twins of noise code: {}\n",
            if tangents.is_empty() {
                "none".into()
            } else {
                tangents.join(", ")
            },
            if twins.is_empty() {
                "none".into()
            } else {
                twins.join(", ")
            }
        ));
    }
    out.push_str(&format!(
        "  kernel: {} expressions, {} statements, {} inputs, {} outputs\n",
        k.exprs().len(),
        k.stmt_count(),
        k.inputs().len(),
        k.outputs().len()
    ));
    out
}

/// The methods of the spectrum and statistics study.
const SPECTRUM_METHODS: &[&str] = &["value", "value-cubic", "perlin85", "perlin02", "olano"];

/// The methods of the magnitude study.
const MAGNITUDE_METHODS: &[&str] = &[
    "perlin02",
    "perlin85",
    "value",
    "olano",
    "perlin02:hash=mod289",
    "perlin02:hash=pcg",
];

fn stability_command(out: &Path, quick: bool) -> Result<(), String> {
    use salt_runtime::stability as st;
    std::fs::create_dir_all(out)
        .map_err(|e| format!("error: cannot create `{}`: {e}", out.display()))?;
    let write = |name: &str, text: String| {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|e| format!("error: cannot write `{}`: {e}", p.display()))
    };
    let gpu = Gpu::new()
        .map_err(|e| {
            eprintln!(
                "note: {}; interpreter only",
                e.to_string().lines().next().unwrap_or("")
            )
        })
        .ok();
    let n = if quick { 2_000 } else { 20_000 };
    let mag = st::magnitude(MAGNITUDE_METHODS, n, gpu.as_ref());
    let mut csv = String::from("method,backend,magnitude,mitigated,rms_error,max_error\n");
    for r in &mag {
        csv.push_str(&format!(
            "{},{},{:e},{},{:e},{:e}\n",
            r.method, r.backend, r.magnitude, r.mitigated, r.rms, r.max
        ));
    }
    write("magnitude.csv", csv)?;
    eprintln!("magnitude where the f32 RMS error first exceeds 1e-3 / 1e-1 (plain; reduced by the period):");
    let show = |m: Option<f64>| m.map_or("> 1e8".to_string(), |v| format!("{v:.0e}"));
    for m in MAGNITUDE_METHODS {
        let has_period = mag.iter().any(|r| r.method == *m && r.mitigated);
        let b = |mit, t| {
            if mit && !has_period {
                "n/a (no period)".to_string()
            } else {
                show(st::breakdown(&mag, m, "interp", mit, t))
            }
        };
        eprintln!(
            "  {m:<22} {} / {};  {} / {}",
            b(false, 1e-3),
            b(false, 1e-1),
            b(true, 1e-3),
            b(true, 1e-1)
        );
    }
    let tex = st::texture_rate(if quick { 5_000 } else { 50_000 }, gpu.as_ref());
    let mut csv = String::from("texels,mode,rms_error,max_error\n");
    for r in &tex {
        csv.push_str(&format!(
            "{},{},{:e},{:e}\n",
            r.texels, r.mode, r.rms, r.max
        ));
    }
    write("texture_rate.csv", csv)?;
    let lines = if quick { 20 } else { 200 };
    let mut csv = String::from("method,fade,max_second_derivative_jump\n");
    for (m, fade) in [("perlin85", "cubic"), ("perlin02", "quintic")] {
        let j = st::second_derivative_jump(m, lines);
        eprintln!("second-derivative jump across cell faces, {m} ({fade} fade): {j:.3e}");
        csv.push_str(&format!("{m},{fade},{j:e}\n"));
    }
    write("smoothness.csv", csv)?;
    let mut csv = String::from("method,hash,period_x,period_y,period_z\n");
    for (m, hash) in [
        ("perlin02", "perm256"),
        ("olano", "mod61"),
        ("perlin02:hash=mod289", "mod289"),
        ("perlin02:hash=pcg", "pcg"),
    ] {
        let p: Vec<String> = (0..3)
            .map(|axis| st::measured_period(m, axis, 300).map_or("none".into(), |p| p.to_string()))
            .collect();
        eprintln!(
            "period along x, y, z of {m} ({hash}): {} (none: not up to 300)",
            p.join(", ")
        );
        csv.push_str(&format!("{},{hash},{}\n", m.replace(',', ";"), p.join(",")));
    }
    write("periods.csv", csv)?;
    let mut csv = String::from("method,hash,corr_1d_noise_x_noise_minus_x\n");
    for (m, hash) in [
        ("perlin02", "perm256"),
        ("olano", "mod61"),
        ("perlin02:hash=mod61", "mod61"),
        ("perlin02:hash=pcg", "pcg"),
    ] {
        let c = st::mirror_correlation(m, n);
        eprintln!("corr(noise(x), noise(-x)) in 1D of {m} ({hash}): {c:+.3}");
        csv.push_str(&format!("{},{hash},{c}\n", m.replace(',', ";")));
    }
    eprintln!(
        "x^2 mod 61 takes {} distinct values on 0..61",
        st::mod61_range()
    );
    write("mirror.csv", csv)?;
    let mut spectra = Vec::new();
    let mut csv = String::from("method,dim,frequency,power\n");
    let mut summary = String::from(
        "method,dim,power_below_0.25,power_above_1,anisotropy_axes_over_diagonals,mean,variance,min,max\n",
    );
    let mut hist = String::from("method,dim,bin_low,count\n");
    for m in SPECTRUM_METHODS {
        for dim in 1..=4 {
            let stats = st::statistics(m, dim, n);
            for (b, c) in stats.histogram.iter().enumerate() {
                hist.push_str(&format!("{m},{dim},{:.1},{c}\n", -1.2 + 0.1 * b as f64));
            }
            // Spectra of 2D slices exist from 2D noise up.
            let (low, high, aniso) = if dim >= 2 {
                let power = st::power_spectrum(m, dim);
                let radial = st::radial(&power);
                for (f, p) in &radial {
                    csv.push_str(&format!("{m},{dim},{f},{p:e}\n"));
                }
                if dim == 3 {
                    spectra.push((m.to_string(), radial));
                }
                (
                    st::power_below(&power, 0.25),
                    1.0 - st::power_below(&power, 1.0),
                    st::anisotropy(&power),
                )
            } else {
                (f64::NAN, f64::NAN, f64::NAN)
            };
            if dim == 3 {
                eprintln!(
                    "{m:<12} 3D: power below 0.25 cycles/unit {low:.3}, above 1 {high:.4}; anisotropy {aniso:.3}; mean {:+.4} variance {:.4} range [{:.3}, {:.3}]",
                    stats.mean, stats.variance, stats.min, stats.max
                );
            }
            summary.push_str(&format!(
                "{m},{dim},{low},{high},{aniso},{},{},{},{}\n",
                stats.mean, stats.variance, stats.min, stats.max
            ));
        }
    }
    write("spectrum.csv", csv)?;
    write("spectrum_summary.csv", summary)?;
    write("histogram.csv", hist)?;
    let special = st::special_inputs(gpu.as_ref());
    let mut csv = String::from("method,input,interp,gpu,agree\n");
    let mut disagree = 0;
    for r in &special {
        let ok = r.gpu.is_none_or(|g| st::agree(r.interp, g));
        disagree += usize::from(!ok);
        csv.push_str(&format!(
            "{},{},{},{},{}\n",
            r.method,
            r.input,
            r.interp,
            r.gpu.map_or("-".into(), |g| g.to_string()),
            ok
        ));
    }
    write("special_inputs.csv", csv)?;
    eprintln!(
        "special inputs: {} results, {disagree} where the backends disagree{}",
        special.len(),
        if gpu.is_none() { " (no GPU)" } else { "" }
    );
    let size = if quick { 128 } else { 384 };
    for m in ["perlin85", "perlin02"] {
        st::bump_image(m, size)?
            .save_png(&out.join(format!("bump_{m}.png")))
            .map_err(|e| format!("error: {e}"))?;
    }
    match st::chart::magnitude(out, &mag, MAGNITUDE_METHODS)
        .and_then(|_| st::chart::texture_rate(out, &tex))
        .and_then(|_| st::chart::spectrum(out, &spectra))
    {
        Ok(()) => eprintln!(
            "wrote the studies' CSVs, charts and bump images under {}",
            out.display()
        ),
        Err(e) => eprintln!(
            "wrote the studies' CSVs and bump images under {}; no charts: {e}",
            out.display()
        ),
    }
    Ok(())
}

/// `salt bench --scenes`.
fn bench_scenes_command(out: &Path, scenes: &[PathBuf], backend: Backend) -> Result<(), String> {
    let gpu = open_gpu(backend, "no GPU rows")?;
    let paths: Vec<&Path> = scenes.iter().map(PathBuf::as_path).collect();
    let rows = salt_runtime::bench::scenes::run(
        &paths,
        gpu.as_ref(),
        backend != Backend::Gpu,
        &Default::default(),
    )?;
    std::fs::create_dir_all(out)
        .map_err(|e| format!("error: cannot create `{}`: {e}", out.display()))?;
    let file = out.join("scenes.csv");
    std::fs::write(&file, salt_runtime::bench::scenes::csv(&rows))
        .map_err(|e| format!("error: cannot write `{}`: {e}", file.display()))?;
    eprintln!(
        "{:<10} {:<7} {:>9} {:>10} {:>12} {:>10} {:>12}",
        "scene", "backend", "points", "compile ms", "visibility ms", "shade ms", "points/s"
    );
    for r in &rows {
        eprintln!(
            "{:<10} {:<7} {:>9} {:>10.1} {:>12.1} {:>10.1} {:>12.0}",
            r.scene,
            r.backend,
            r.points,
            r.compile_ms,
            r.visibility_ms,
            r.shade_ms,
            r.points as f64 / (r.shade_ms / 1e3)
        );
    }
    eprintln!("wrote {}", file.display());
    Ok(())
}

fn bench_command(
    out: &Path,
    quick: bool,
    backend: Backend,
    dims: &[usize],
    table: Option<&Path>,
) -> Result<(), String> {
    use salt_runtime::bench;
    if dims.is_empty() || dims.iter().any(|d| !(1..=4).contains(d)) {
        return Err("error: --dims takes dimensions 1 to 4 (e.g. 1,2,3,4)".into());
    }
    let gpu = open_gpu(backend, "no GPU rows")?;
    std::fs::create_dir_all(out)
        .map_err(|e| format!("error: cannot create `{}`: {e}", out.display()))?;
    let opts = bench::BenchOptions {
        quick,
        gpu: gpu.is_some(),
        interp: backend != Backend::Gpu,
        dims: dims.to_vec(),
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
        Ok(()) => eprintln!(
            "wrote {0}/bench.csv ({1} rows), {0}/speed_vs_accuracy.svg and .png",
            out.display(),
            rows.len()
        ),
        Err(e) => eprintln!(
            "wrote {}/bench.csv ({} rows); no chart: {e}",
            out.display(),
            rows.len()
        ),
    }
    for &d in dims {
        let front = bench::chart::pareto(&bench::chart::points(&rows, d));
        let names: Vec<String> = front.iter().map(|p| p.0.replace(';', ",")).collect();
        eprintln!(
            "Pareto front {d}D ({}): {}",
            bench::chart::speed_backend(&rows),
            names.join(" < ")
        );
    }
    Ok(())
}

fn parse_pixel(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("error: --pixel expects X,Y (e.g. 128,64), got `{s}`");
    let (a, b) = s.split_once(',').ok_or_else(bad)?;
    Ok((
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    ))
}

fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("error: --size expects WxH (e.g. 256x256), got `{s}`");
    let (a, b) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: usize = a.trim().parse().map_err(|_| bad())?;
    let h: usize = b.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 || w > 16384 || h > 16384 {
        return Err(format!(
            "error: image size {w}x{h} is out of range (1..16384 per side)"
        ));
    }
    Ok((w, h))
}
