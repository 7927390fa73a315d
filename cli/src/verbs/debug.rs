//! `salt debug`: the interpreter's trace of one pixel (`--pixel X,Y`),
//! or the pixels whose outputs are not finite and where the first bad
//! value came from (`--nan`).

use crate::args::{parse_pixel, parse_size, RibOverrides, ShadeArgs, SourceArgs};
use crate::common::{check_image_output, is_rib, load_rib, prepare, runtime_error, scene_error};
use crate::report::{self, say};
use salt_runtime::kernel::RunOptions;
use salt_runtime::render::{self, Window};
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
    // The trace follows the source line by line: the kernel as lowered
    // unless -O asks otherwise.
    let mut shade = shade.clone();
    shade.src.opt.level.get_or_insert(0);
    let shade = &shade;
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
    let (c, scene, opts) = prepare(file, shade, (w, h))?;
    let kernel = &c.shader.as_ref().expect("ok").kernel;
    let target = match (pixel, nan) {
        (Some(p), false) => {
            let (x, y) = parse_pixel(&p)?;
            if x >= w || y >= h {
                return Err(format!(
                    "error: pixel ({x}, {y}) is outside the {w}x{h} image"
                ));
            }
            (x, y)
        }
        (None, true) => {
            let first = scan_nonfinite(w, h, 1, output, |tile| {
                let pts = render::scene_points(&scene, w, h, 1, tile);
                salt_runtime::debug::nonfinite_pixels(kernel, &scene, &pts, &opts)
                    .map_err(|e| runtime_error(&c, &e))
            })?;
            match first {
                Some(p) => p,
                None => return Ok(()),
            }
        }
        _ => return Err("error: `salt debug` needs exactly one of --pixel X,Y and --nan".into()),
    };
    // Only the traced pixel is shaded.
    let pts = render::scene_points(&scene, w, h, 1, &Window::pixel(target.0, target.1));
    let t =
        salt_runtime::debug::trace_pixel(kernel, &scene, &pts, target, &opts).map_err(
            |e| match e {
                salt_runtime::debug::DebugError::Run(e) => runtime_error(&c, &e),
                e => format!("error: {e}"),
            },
        )?;
    if nan {
        if let Some(d) = salt_runtime::debug::nonfinite_diagnostic(&t) {
            report::diagnostic(d, &c.sources);
        }
    }
    let text = if json {
        salt_runtime::debug::to_json(&t, kernel, &c.sources, watch) + "\n"
    } else {
        salt_runtime::debug::format_text(&t, kernel, &c.sources, watch)
    };
    crate::common::print_stdout(&text)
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
    let (w, h) = (cs.scene.width, cs.scene.height);
    let opts = RunOptions {
        textures: cs.textures.clone(),
        ..RunOptions::default()
    };
    let (x, y) = match target {
        Some((x, y)) => {
            if x >= w || y >= h {
                return Err(format!(
                    "error: pixel ({x}, {y}) is outside the {w}x{h} image"
                ));
            }
            (x, y)
        }
        None => {
            let (sx, sy) = rib_render::samples(&cs.scene);
            let first = scan_nonfinite(w, h, sx * sy, mask, |tile| {
                let points = rib_render::visibility(&cs, tile).map_err(scene_error(&cs))?;
                let mut bad = Vec::new();
                for (object, pts) in points.iter().enumerate() {
                    bad.extend(
                        salt_runtime::debug::nonfinite_pixels(
                            &cs.kernels[object],
                            &cs.uniforms[object],
                            pts,
                            &opts,
                        )
                        .map_err(|e| format!("error: {e}"))?,
                    );
                }
                Ok(bad)
            })?;
            match first {
                Some(p) => p,
                None => return Ok(()),
            }
        }
    };
    // Only the traced pixel is cast and shaded.
    let points = rib_render::visibility(&cs, &Window::pixel(x, y)).map_err(scene_error(&cs))?;
    let Some(object) = points.iter().position(|p| !p.hits.is_empty()) else {
        return Err(format!("error: pixel ({x}, {y}) sees no object"));
    };
    let kernel = &cs.kernels[object];
    say!(
        "pixel ({x}, {y}) sees object {} ({})",
        object + 1,
        cs.sources.location(cs.scene.objects[object].span)
    );
    let t = salt_runtime::debug::trace_pixel(
        kernel,
        &cs.uniforms[object],
        &points[object],
        (x, y),
        &opts,
    )
    .map_err(|e| format!("error: {e}"))?;
    if target.is_none() {
        if let Some(d) = salt_runtime::debug::nonfinite_diagnostic(&t) {
            report::diagnostic(d, &cs.sources);
        }
    }
    let text = if json {
        salt_runtime::debug::to_json(&t, kernel, &cs.sources, watch) + "\n"
    } else {
        salt_runtime::debug::format_text(&t, kernel, &cs.sources, watch)
    };
    crate::common::print_stdout(&text)
}

/// Looks for non-finite pixels tile by tile (`bad_in` gives those of one
/// tile): writes the mask (white where not finite) a strip at a time,
/// says how many there are, and returns the first in raster order.
fn scan_nonfinite(
    w: usize,
    h: usize,
    samples: usize,
    mask: &Path,
    mut bad_in: impl FnMut(&Window) -> Result<Vec<(usize, usize)>, String>,
) -> Result<Option<(usize, usize)>, String> {
    let mut png = render::PngRows::create(mask, w, h).map_err(|e| format!("error: {e}"))?;
    let mut strips = render::Strips::new(w);
    let (mut count, mut first) = (0, None::<(usize, usize)>);
    for tile in render::tiles(w, h, samples) {
        let mut image = render::Image {
            width: tile.width(),
            height: tile.height(),
            rgba: vec![[0.0, 0.0, 0.0, 1.0]; tile.width() * tile.height()],
        };
        let mut bad = bad_in(&tile)?;
        bad.sort_by_key(|(x, y)| (*y, *x));
        bad.dedup();
        for (x, y) in &bad {
            image.rgba[tile.local(y * w + x, w)] = [1.0; 4];
        }
        count += bad.len();
        if let Some(b) = bad
            .first()
            .filter(|b| first.is_none_or(|f| (b.1, b.0) < (f.1, f.0)))
        {
            first = Some(*b);
        }
        if let Some((_, strip)) = strips.add(&tile, &image) {
            png.write(&strip).map_err(|e| format!("error: {e}"))?;
        }
    }
    png.finish().map_err(|e| format!("error: {e}"))?;
    say!(
        "{count} of {} pixels are not finite; mask written to {}",
        w * h,
        mask.display()
    );
    Ok(first)
}
