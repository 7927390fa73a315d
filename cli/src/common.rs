//! What the verbs share: compile options from the arguments, reading and
//! compiling files, loading RIB scenes, and the one backend policy.

use crate::args::{parse_params, RibOverrides, SceneKind, ShadeArgs, SourceArgs};
use crate::report::{self, say};
use salt_compiler::diag::{Diagnostics, SourceMap};
use salt_compiler::{compile_source, CompileOptions, ParamValue};
use salt_runtime::backend::{Backend, Choice};
use salt_runtime::gpu::Gpu;
use salt_runtime::kernel::RunOptions;
use salt_runtime::render::TextureCache;
use salt_runtime::rib::render as rib_render;
use salt_runtime::scene::{Primitive, Scene};
use std::path::Path;

pub(crate) const PRINTF_NOTE: &str =
    "note: printf is dropped on the GPU and the CPU backend; `salt debug FILE --pixel X,Y` prints it for one pixel";

pub(crate) fn options(
    src: &SourceArgs,
    params: &[(String, ParamValue)],
) -> Result<CompileOptions, String> {
    let mut o = CompileOptions {
        defines: src.define.clone(),
        include_dirs: src.include.clone(),
        ..Default::default()
    };
    o.lower.noise_method = src.noise.clone();
    o.lower.opt_level = src.opt.or(salt_compiler::ir::opt::OptLevel::O2);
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

/// A shader, scene or table file as text (regular files only, within
/// `salt_compiler::source`'s limits; a file that is not UTF-8 is read as
/// Latin-1 with a warning).
pub(crate) fn read(path: &Path) -> Result<String, String> {
    let read = salt_compiler::source::read_source(path).map_err(|e| format!("error: {e}"))?;
    if let Some(w) = read.latin1_warning(path) {
        report::line(&format!("warning: {w}"));
    }
    Ok(read.text)
}

pub(crate) fn compile(
    path: &Path,
    opts: &CompileOptions,
) -> Result<salt_compiler::Compilation, String> {
    let text = read(path)?;
    let c = compile_source(&path.display().to_string(), &text, opts);
    report::diagnostics(&c.diagnostics, &c.sources);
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

/// The shader compiled with the parameter overrides for a `size` frame
/// of the default scene (what `option("Format")` answers), its scene,
/// and run options whose texture search starts beside the shader.
pub(crate) fn prepare(
    file: &Path,
    shade: &ShadeArgs,
    size: (usize, usize),
) -> Result<(salt_compiler::Compilation, Scene, RunOptions), String> {
    let ps = parse_params(&shade.params)?;
    let textures = TextureCache::new(vec![file
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()]);
    let mut compile_options = options(&shade.src, &ps)?;
    compile_options.lower.queries =
        salt_compiler::lower::SceneQueries::default_scene(size.0, size.1);
    compile_options.lower.texture_files = Some(textures.files());
    let c = compile(file, &compile_options)?;
    let scene = Scene::new(match shade.scene.unwrap_or(SceneKind::Sphere) {
        SceneKind::Sphere => Primitive::Sphere,
        SceneKind::Plane => Primitive::Plane,
    });
    let opts = RunOptions {
        textures,
        ..RunOptions::default()
    };
    if let Some(shader) = &c.shader {
        let mut warnings = salt_compiler::diag::Diagnostics::default();
        for w in opts.textures.warnings(&shader.kernel) {
            warnings.push(w);
        }
        report::diagnostics(&warnings, &c.sources);
    }
    Ok((c, scene, opts))
}

/// An interpreter error as the CLI shows it: the diagnostic at its place
/// in the shader (printed here, in the chosen form), or an `error:` line.
pub(crate) fn runtime_error(
    c: &salt_compiler::Compilation,
    e: &salt_runtime::kernel::RunError,
) -> String {
    run_error(e, &c.sources)
}

fn run_error(
    e: &salt_runtime::kernel::RunError,
    sources: &salt_compiler::diag::SourceMap,
) -> String {
    match e.diagnostic() {
        Some(d) => {
            report::diagnostic(d, sources);
            "error: shading stopped".into()
        }
        None => format!("error: {e}"),
    }
}

/// A scene's error as the CLI shows it: a shading error's diagnostic at
/// its place in a shader (printed here), or an `error:` line.
pub(crate) fn scene_error(
    cs: &rib_render::CompiledScene,
) -> impl Fn(rib_render::SceneError) -> String + '_ {
    move |e| match &e {
        rib_render::SceneError::Run { error, .. } => run_error(error, &cs.sources),
        rib_render::SceneError::Gpu(error) => gpu_error(error, &cs.sources),
        _ => format!("error: {e}"),
    }
}

/// A GPU failure: its diagnostic at the source where it has one (printed
/// here), else the message; with the way around it.
pub(crate) fn gpu_error(
    e: &salt_runtime::gpu::GpuError,
    sources: &salt_compiler::diag::SourceMap,
) -> String {
    use salt_runtime::gpu::GpuError;
    match (e.diagnostic(), e) {
        (Some(d), GpuError::UnsupportedAt { .. }) => {
            report::diagnostic(d, sources);
            "error: the GPU backend cannot render this shader".into()
        }
        (Some(d), _) => {
            report::diagnostic(d, sources);
            "error: shading stopped (on the GPU)".into()
        }
        (None, _) => format!("error: {e}\n  help: use --backend interp"),
    }
}

/// The GPU a `--backend` asks for ([`Choice::open_gpu`]), saying on
/// stderr why `auto` found none and what goes on without it
/// (`fallback`, e.g. "evaluating on the CPU backend").
pub(crate) fn open_gpu(choice: Choice, fallback: &str) -> Result<Option<Gpu>, String> {
    let (gpu, why) = choice.open_gpu().map_err(|e| format!("error: {e}"))?;
    if let Some(why) = why {
        say!("note: {why}; {fallback}");
    }
    Ok(gpu)
}

/// The one backend policy ([`Choice::shade`]) for rendering, its notes on
/// stderr.
pub(crate) fn shade_with<T>(
    choice: Choice,
    on_gpu: impl FnOnce(&Gpu) -> Result<T, String>,
    on_cpu: impl FnOnce(Backend<'static>) -> Result<T, String>,
) -> Result<T, String> {
    choice.shade("rendering", on_gpu, on_cpu, &mut |note| say!("{note}"))
}

pub(crate) fn is_rib(path: &Path) -> bool {
    path.extension().is_some_and(|e| e == "rib")
}

/// Reads a RIB scene and compiles its shaders; diagnostics are printed
/// (with `explain_noise`, each `auto` noise choice too).
pub(crate) fn load_rib(
    path: &Path,
    src: &SourceArgs,
    explain_noise: bool,
    ov: RibOverrides,
) -> Result<rib_render::CompiledScene, String> {
    let text = read(path)?;
    load_rib_text(path, &text, src, explain_noise, ov, |_| {})
}

/// [`load_rib`] of a scene's text (`path` names it and places its
/// shader and texture search); `adjust` changes the scene read before
/// its shaders are compiled.
pub(crate) fn load_rib_text(
    path: &Path,
    text: &str,
    src: &SourceArgs,
    explain_noise: bool,
    ov: RibOverrides,
    adjust: impl FnOnce(&mut salt_runtime::rib::RibScene),
) -> Result<rib_render::CompiledScene, String> {
    let mut print = |d: &Diagnostics, s: &SourceMap| report::diagnostics(d, s);
    load_rib_into(path, text, src, explain_noise, ov, adjust, &mut print)
}

/// [`load_rib_text`] with the diagnostics given to `sink` instead of
/// printed.
pub(crate) fn load_rib_into(
    path: &Path,
    text: &str,
    src: &SourceArgs,
    explain_noise: bool,
    ov: RibOverrides,
    adjust: impl FnOnce(&mut salt_runtime::rib::RibScene),
    sink: &mut dyn FnMut(&Diagnostics, &SourceMap),
) -> Result<rib_render::CompiledScene, String> {
    let mut sources = salt_compiler::diag::SourceMap::new();
    let read_options = salt_runtime::rib::ReadOptions {
        allow_any_input: src.allow_any_input,
        frame: ov.frame,
    };
    let (mut scene, diags) = salt_runtime::rib::read_with(
        &mut sources,
        &path.display().to_string(),
        text,
        &read_options,
    );
    adjust(&mut scene);
    if let Some(f) = ov.frame.filter(|f| !scene.frames.contains(f)) {
        let known: Vec<String> = scene.frames.iter().map(i64::to_string).collect();
        return Err(format!(
            "error: {} has no frame {f} (its frames: {})",
            path.display(),
            if known.is_empty() {
                "none named".to_string()
            } else {
                known.join(", ")
            }
        ));
    }
    if let Some((w, h)) = ov.size {
        scene.resize(w, h);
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
    sink(&diags, &sources);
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
        allow_any_input: src.allow_any_input,
        specialize: true,
    };
    match rib_render::compile_scene(scene, path, sources, &opts) {
        Ok(cs) => {
            sink(&cs.warnings, &cs.sources);
            Ok(cs)
        }
        Err((sources, diags)) => {
            sink(&diags, &sources);
            Err(failed(diags.error_count()))
        }
    }
}

/// A kernel's WGSL (its IR with the error when naga rejects the module).
/// The kernel's validated GPU module (its WGSL, and the naga module the
/// other languages are written from).
pub(crate) fn emit_gpu_module(
    kernel: &salt_compiler::ir::Kernel,
) -> Result<salt_compiler::backend::wgsl::GpuModule, String> {
    if kernel.uses_printf() {
        say!("{PRINTF_NOTE}");
    }
    match salt_compiler::backend::wgsl::emit(kernel) {
        Ok(m) => Ok(m),
        Err(e @ salt_compiler::backend::wgsl::GpuError::Invalid(_)) => Err(format!(
            "{}\nerror: {e}",
            salt_compiler::ir::print_kernel(kernel)
        )),
        Err(e) => Err(format!("error: {e}")),
    }
}

pub(crate) fn write_or_print(output: Option<&Path>, text: &str) -> Result<(), String> {
    match output {
        Some(p) => std::fs::write(p, text)
            .map_err(|e| format!("error: cannot write `{}`: {e}", p.display())),
        None => print_stdout(text),
    }
}

/// Writes `text` to standard output. A reader that stops early (`salt
/// eval ... | head`) is not an error: the rest is dropped, as Unix tools
/// do, where `print!` would panic on the closed pipe.
pub(crate) fn print_stdout(text: &str) -> Result<(), String> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(format!("error: cannot write to standard output: {e}"))
        }
        _ => Ok(()),
    }
}

/// Checks, before any work, that an image can be written to `path`: its
/// extension names a format Salt writes, and it is not a directory.
pub(crate) fn check_image_output(path: &Path) -> Result<(), String> {
    if path.is_dir() {
        return Err(format!(
            "error: `{}` is a directory; name the image file (e.g. `{}`)",
            path.display(),
            path.join("out.png").display()
        ));
    }
    let formats = salt_runtime::render::ImageFormat::EXTENSIONS;
    match (salt_runtime::render::ImageFormat::of(path), path.extension().and_then(|e| e.to_str())) {
        (Some(_), _) => Ok(()),
        (None, Some(e)) => Err(format!(
            "error: cannot write `{}`: Salt writes {formats}, not .{e}",
            path.display()
        )),
        (None, None) => Err(format!(
            "error: cannot write `{}`: the image format is chosen by the extension; Salt writes {formats}",
            path.display()
        )),
    }
}
