//! `salt debug`: the interpreter's trace of one pixel (`--pixel X,Y`),
//! or the pixels whose outputs are not finite and where the first bad
//! value came from (`--nan`).

use crate::args::{parse_pixel, parse_size, RibOverrides, ShadeArgs, SourceArgs};
use crate::common::{check_image_output, is_rib, load_rib, prepare, runtime_error, scene_error};
use salt_runtime::interp::RunOptions;
use salt_runtime::render;
use salt_runtime::rib::render as rib_render;
use std::path::Path;

#[allow(clippy::too_many_arguments)] // the verb's flags
pub(crate) fn run(
    file: &Path,
    pixel: Option<String>,
    nan: bool,
    watch: &[String],
    json: bool,
    output: &Path,
    size: Option<&str>,
    shade: &ShadeArgs,
) -> Result<(), String> {
    if nan {
        check_image_output(output)?;
    }
    if is_rib(file) {
        let target = match (pixel, nan) {
            (Some(p), false) => Some(parse_pixel(&p)?),
            (None, true) => None,
            _ => {
                return Err("error: `salt debug` needs exactly one of --pixel X,Y and --nan".into())
            }
        };
        let ov = RibOverrides::from_flags(size, None, shade)?;
        return debug_rib(file, target, output, watch, json, &shade.src, ov);
    }
    let (w, h) = parse_size(size.unwrap_or("256x256"))?;
    let (c, scene, opts) = prepare(file, shade)?;
    let kernel = &c.shader.as_ref().expect("ok").kernel;
    let pts = render::shading_points(&scene, w, h, 1);
    let target = match (pixel, nan) {
        (Some(p), false) => parse_pixel(&p)?,
        (None, true) => {
            let (bad, mask) = salt_runtime::debug::nonfinite_pixels(kernel, &scene, &pts, &opts)
                .map_err(|e| runtime_error(&c, &e))?;
            mask.save_png(output).map_err(|e| format!("error: {e}"))?;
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
        _ => return Err("error: `salt debug` needs exactly one of --pixel X,Y and --nan".into()),
    };
    let t =
        salt_runtime::debug::trace_pixel(kernel, &scene, &pts, target, &opts).map_err(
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
            salt_runtime::debug::to_json(&t, kernel, &c.sources, watch)
        );
    } else {
        print!(
            "{}",
            salt_runtime::debug::format_text(&t, kernel, &c.sources, watch)
        );
    }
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
    let points = rib_render::visibility(&cs).map_err(scene_error)?;
    let (w, h) = (cs.scene.width, cs.scene.height);
    let opts = RunOptions {
        textures: cs.textures.clone(),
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
