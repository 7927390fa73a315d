//! `salt render`: a shader on the default scene, or a RIB scene, to a PNG.

use crate::args::{
    check_samples, parse_params, parse_size, OutputPlace, PartnerArgs, RenderArgs, RibOverrides,
    SceneKind, ShadeArgs,
};
use crate::common::{
    check_image_output, is_rib, load_rib, load_rib_text, options, prepare, read, runtime_error,
    scene_error, shade_with, PRINTF_NOTE,
};
use crate::report::{self, say};
use salt_compiler::ast::ShaderKind;
use salt_runtime::backend::{Backend, Choice, LOOP_BUDGET};
use salt_runtime::kernel::RunOptions;
use salt_runtime::render::{self, ImageWriter, Strips, Window};
use salt_runtime::rib::preview;
use salt_runtime::rib::render as rib_render;
use salt_runtime::scene::rays::RayScene;
use salt_runtime::scene::Primitive;
use std::path::{Path, PathBuf};

pub(crate) fn run(file: &Path, args: &RenderArgs) -> Result<(), String> {
    let RenderArgs {
        output,
        size,
        backend,
        samples,
        frame,
        place,
        partners,
        shade,
    } = args;
    let (output, size, backend, samples, frame) =
        (output.clone(), size.as_deref(), *backend, *samples, *frame);
    if is_rib(file) {
        if partners.any() {
            return Err("error: --surface, --displacement and --light are for a single shader; a RIB scene names its shaders itself".into());
        }
        let ov = RibOverrides {
            frame,
            ..RibOverrides::from_flags(size, samples, shade)?
        };
        let cs = load_rib(file, &shade.src, false, ov)?;
        let frames = cs.scene.frames.clone();
        if frame.is_some() || frames.len() < 2 {
            return render_rib(&cs, output, backend, place);
        }
        // Every frame, each to its Display name.
        if output.is_some() {
            return Err(format!(
                "error: {} has {} frames; name one with --frame N, or leave out -o to write each frame's Display",
                file.display(),
                frames.len()
            ));
        }
        drop(cs);
        for f in frames {
            let ov = RibOverrides {
                frame: Some(f),
                ..ov
            };
            let cs = load_rib(file, &shade.src, false, ov)?;
            render_rib(&cs, None, backend, place)?;
        }
        return Ok(());
    }
    if frame.is_some() {
        return Err("error: --frame picks a frame of a RIB scene".into());
    }
    let (w, h) = parse_size(size.unwrap_or("256x256"))?;
    let samples = check_samples(samples.unwrap_or(1))?;
    if w * h * samples * samples > render::MAX_POINTS {
        return Err(format!(
            "error: {w}x{h} with {samples}x{samples} samples is more than {} shading points",
            render::MAX_POINTS
        ));
    }
    let frame = preview::Frame {
        width: w,
        height: h,
        samples,
    };
    if let Some(kind) = previewed_kind(file, partners, shade)? {
        let output = output.unwrap_or_else(|| PathBuf::from("out.png"));
        return render_preview(file, kind, &frame, output, backend, partners, shade);
    }
    let output = output.unwrap_or_else(|| PathBuf::from("out.png"));
    let (c, scene, opts) = prepare(file, shade, (w, h))?;
    // After the shader's diagnostics, before any rendering.
    check_image_output(&output)?;
    let kernel = &c.shader.as_ref().expect("ok").kernel;
    // The default scene's one object, for the rays the shader casts.
    let rays = if kernel.uses_rays() {
        RayScene::build(&scene.world(w, h), &[]).map_err(|e| format!("error: {e}"))?
    } else {
        RayScene::default()
    };
    let opts = RunOptions {
        rays: rays.clone(),
        ..opts
    };
    if backend != Choice::Interpreter && kernel.uses_printf() {
        say!("{PRINTF_NOTE}");
    }
    // Tile by tile, each strip of rows written as it completes.
    let tiled = |shade_tile: &mut dyn FnMut(&Window) -> Result<render::Image, String>| {
        let mut file = ImageWriter::create(&output, w, h).map_err(|e| format!("error: {e}"))?;
        let mut strips = Strips::new(w);
        let per_pixel = (samples * samples) as u64;
        let bar = report::progress((w * h) as u64 * per_pixel, "rendering", "samples");
        for tile in render::tiles(w, h, samples * samples) {
            let image = shade_tile(&tile)?;
            bar.inc((image.width * image.height) as u64 * per_pixel);
            if let Some((_, strip)) = strips.add(&tile, &image) {
                file.write(&strip).map_err(|e| format!("error: {e}"))?;
            }
        }
        file.finish().map_err(|e| format!("error: {e}"))
    };
    // The sphere's far side shows through a transparent surface.
    let points = |tile: &Window| render::scene_points(&scene, w, h, samples, tile);
    let beyond = |tile: &Window, rays: &[(usize, u32, f64)]| {
        render::scene_points_beyond(&scene, (w, h, samples), tile, rays)
    };
    shade_with(
        backend,
        |gpu| {
            let gpu_error =
                |e: salt_runtime::gpu::GpuError| crate::common::gpu_error(&e, &c.sources);
            let module =
                salt_compiler::backend::wgsl::emit(kernel).map_err(|e| gpu_error(e.into()))?;
            tiled(&mut |tile| {
                let textures = Some(&opts.textures);
                render::composite(
                    &[points(tile)],
                    tile,
                    |_, pts| {
                        render::shade_points_gpu(
                            gpu,
                            kernel,
                            &module,
                            &scene,
                            pts,
                            LOOP_BUDGET,
                            textures,
                            Some(&rays),
                        )
                        .map_err(gpu_error)
                    },
                    |rays| beyond(tile, rays),
                )
            })
        },
        |on_cpu| {
            let opts = RunOptions {
                backend: on_cpu,
                ..opts.clone()
            };
            tiled(&mut |tile| {
                render::composite(
                    &[points(tile)],
                    tile,
                    |_, pts| {
                        render::shade_points::<f32>(kernel, &scene, pts, &opts)
                            .map_err(|e| runtime_error(&c, &e))
                    },
                    |rays| beyond(tile, rays),
                )
            })
        },
    )?;
    say!("wrote {} ({w}x{h})", output.display());
    Ok(())
}

/// The type of the shader in `file` when it is shown in a preview scene
/// (it is not a surface, or partners were picked); `None` for a surface
/// on the default scene, and for a shader that does not compile (whose
/// errors the default path reports).
fn previewed_kind(
    file: &Path,
    partners: &PartnerArgs,
    shade: &ShadeArgs,
) -> Result<Option<ShaderKind>, String> {
    let text = read(file)?;
    let c = salt_compiler::compile_source(
        &file.display().to_string(),
        &text,
        &options(&shade.src, &[])?,
    );
    Ok(c.shader
        .as_ref()
        .filter(|_| c.ok())
        .map(|s| s.kind)
        .filter(|k| *k != ShaderKind::Surface || partners.any()))
}

/// `salt render X.sl` for a shader shown with partners: its preview
/// scene, rendered as a RIB scene read from beside the shader.
fn render_preview(
    file: &Path,
    kind: ShaderKind,
    frame: &preview::Frame,
    output: PathBuf,
    backend: Choice,
    partners: &PartnerArgs,
    shade: &ShadeArgs,
) -> Result<(), String> {
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let primitive = match shade.scene.unwrap_or(SceneKind::Sphere) {
        SceneKind::Sphere => Primitive::Sphere,
        SceneKind::Plane => Primitive::Plane,
    };
    let chosen = preview::Partners {
        surface: partners.surface.clone(),
        displacement: partners.displacement.clone(),
        light: partners.light.clone(),
    };
    let shown = preview::preview(kind, &stem, primitive, &chosen, frame);
    let article = if kind == ShaderKind::Imager {
        "an"
    } else {
        "a"
    };
    say!(
        "note: {} is {article} {} shader; shown on the default scene with {} (--surface, --displacement, --light pick others)",
        file.display(),
        kind.name(),
        shown.added.join(", ")
    );
    let params = parse_params(&shade.params)?;
    let scene_path = file.with_file_name(format!("{stem}.preview.rib"));
    let cs = load_rib_text(
        &scene_path,
        &shown.rib,
        &shade.src,
        false,
        RibOverrides::default(),
        |scene| shown.bind(scene, &params),
    )?;
    render_rib(&cs, Some(output.clone()), backend, &OutputPlace::default())?;
    if kind == ShaderKind::Volume && is_flat(&output) {
        say!("{}", flat_volume_note(file, shade));
    }
    Ok(())
}

/// Whether the picture at `path` is one colour (every channel within
/// 1/255): what a volume shows that is opaque everywhere.
fn is_flat(path: &Path) -> bool {
    let Ok(img) = image::open(path) else {
        return false;
    };
    let rgba = img.to_rgba8();
    let mut lo = [u8::MAX; 4];
    let mut hi = [u8::MIN; 4];
    for p in rgba.pixels() {
        for c in 0..4 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    (0..4).all(|c| hi[c].saturating_sub(lo[c]) <= 1)
}

/// What to change when a volume's preview is one flat colour: shaders
/// written for scenes a few units deep integrate to full opacity over
/// the preview's depth at their default density.
fn flat_volume_note(file: &Path, shade: &ShadeArgs) -> String {
    let density = read(file).ok().and_then(|text| {
        let opts = options(&shade.src, &[]).ok()?;
        let c = salt_compiler::compile_source(&file.display().to_string(), &text, &opts);
        c.shader?
            .params
            .iter()
            .map(|p| p.name.clone())
            .find(|n| n.to_ascii_lowercase().contains("dens"))
    });
    let hint = match density {
        Some(name) => format!("a smaller `{name}` shows it (e.g. --param {name}=1)"),
        None => "a smaller value of the parameter that scales its opacity shows it".into(),
    };
    format!(
        "note: the picture is one flat colour: {} is opaque everywhere over the preview's depth at these parameter values; {hint}",
        file.display()
    )
}

/// `salt render SCENE.rib` (or a preview scene).
fn render_rib(
    cs: &rib_render::CompiledScene,
    output: Option<PathBuf>,
    backend: Choice,
    place: &OutputPlace,
) -> Result<(), String> {
    let output = match output {
        Some(o) => o,
        None => {
            let dir = place.out_dir.clone().unwrap_or_default();
            let out = rib_render::default_output(&cs.scene, &dir, place.allow_any_output).map_err(
                |d| {
                    let mut ds = salt_compiler::diag::Diagnostics::default();
                    ds.push(d);
                    ds.render(&cs.sources).trim_end().to_string()
                },
            )?;
            // The Display name's folders, under the output directory.
            if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
                std::fs::create_dir_all(parent)
                    .map_err(|e| format!("error: cannot create `{}`: {e}", parent.display()))?;
            }
            out
        }
    };
    check_image_output(&output)?;
    let start = std::time::Instant::now();
    // The crop window's pixels (the whole frame unless CropWindow).
    let crop = rib_render::crop_window(&cs.scene);
    let (w, h) = (crop.width(), crop.height());
    // Strip by strip into the file: the frame is never held whole.
    let (sx, sy) = rib_render::samples(&cs.scene);
    let tiled = |backend: Backend| {
        let mut file =
            ImageWriter::create(&output, w, h).map_err(rib_render::SceneError::Output)?;
        let per_pixel = (sx * sy) as u64;
        let bar = report::progress((w * h) as u64 * per_pixel, "rendering", "samples");
        rib_render::render_strips(cs, backend, |_, strip| {
            bar.inc((strip.width * strip.height) as u64 * per_pixel);
            file.write(&strip).map_err(rib_render::SceneError::Output)
        })?;
        file.finish().map_err(rib_render::SceneError::Output)
    };
    shade_with(
        backend,
        |g| tiled(Backend::Gpu(g)).map_err(scene_error(cs)),
        |on_cpu| tiled(on_cpu).map_err(scene_error(cs)),
    )?;
    say!(
        "wrote {} ({w}x{h}, {sx}x{sy} samples, {} object(s), {:.2} s)",
        output.display(),
        cs.scene.objects.len(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
