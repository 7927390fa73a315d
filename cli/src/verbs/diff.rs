//! `salt diff`: a shader or a RIB scene on both backends, compared per
//! pixel, with a heat map of where they differ.

use crate::args::{parse_size, RibOverrides, ShadeArgs};
use crate::common::{check_image_output, is_rib, load_rib, prepare, runtime_error, scene_error};
use crate::report::say;
use salt_runtime::backend::{Backend, LOOP_BUDGET};
use salt_runtime::gpu::Gpu;
use salt_runtime::render;
use salt_runtime::rib::render as rib_render;
use std::path::Path;

/// `salt diff`: a shader on the default scene, or a RIB scene, on both
/// backends.
pub(crate) fn run(
    file: &Path,
    output: &Path,
    size: Option<&str>,
    shade: &ShadeArgs,
) -> Result<(), String> {
    check_image_output(output)?;
    let gpu = Gpu::new().map_err(|e| format!("error: {e}"))?;
    let (a, b) = if is_rib(file) {
        let cs = load_rib(
            file,
            &shade.src,
            false,
            RibOverrides::from_flags(size, None, shade)?,
        )?;
        (
            rib_render::render(&cs, Backend::Gpu(&gpu)).map_err(scene_error(&cs))?,
            rib_render::render(&cs, Backend::Interpreter).map_err(scene_error(&cs))?,
        )
    } else {
        let (w, h) = parse_size(size.unwrap_or("128x128"))?;
        let (c, scene, opts) = prepare(file, shade, (w, h))?;
        let kernel = &c.shader.as_ref().expect("ok").kernel;
        let pts = render::shading_points(&scene, w, h, 1);
        let a = render::shade_gpu(
            &gpu,
            kernel,
            &scene,
            &pts,
            LOOP_BUDGET,
            Some(&opts.textures),
        )
        .map_err(|e| format!("error: {e}"))?;
        let b = render::shade_cpu::<f32>(kernel, &scene, &pts, &opts)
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
    say!("wrote {}", output.display());
    Ok(())
}
