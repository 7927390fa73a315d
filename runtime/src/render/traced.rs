//! Shading with `trace`: rays that shade what they hit. A kernel with
//! trace sites (`ir::rays::trace_from`) runs twice on its points. The
//! first run leaves each site's ray in its outputs (its colour input
//! black); the rays are cast against the scene's exact geometry (the
//! camera rays' [`World`]), each hit is shaded by its own object's kernel
//! (tracing in turn, one bounce deeper, up to the scene's depth limit,
//! past which a ray sees black), and the second run reads the colours
//! seen as the sites' inputs. Each run is an ordinary run on whichever
//! backend shades, so every backend traces.
//!
//! A site records one ray per point: a `trace` the shader runs more than
//! once per point (in a loop) casts the last one (the compiler warns).

use super::{by_object, point_colors, SampleHit, ShadingPoints, Surface};
use crate::kernel::Values;
use crate::scene::world::World;
use crate::scene::{cross, dot};
use rayon::prelude::*;
use salt_compiler::ir::{rays, InputKind, Kernel};
use std::ops::Range;

/// One `trace` call of a kernel: where its ray's start and direction are
/// among the outputs, and the name of its colour input.
struct Site {
    from: usize,
    dir: usize,
    /// A hemisphere site's ray count (`indirectdiffuse`).
    samples: Option<usize>,
    color: String,
}

/// The kernel's trace sites, in order.
fn sites(k: &Kernel, offsets: &[u32]) -> Vec<Site> {
    let at = |name: &str| {
        k.outputs()
            .iter()
            .position(|o| o.name == name)
            .map(|i| offsets[i] as usize)
    };
    (0u32..)
        .map_while(|s| {
            Some(Site {
                from: at(&rays::trace_from(s))?,
                dir: at(&rays::trace_dir(s))?,
                samples: at(&rays::trace_samples(s)),
                color: rays::trace_color(s),
            })
        })
        .collect()
}

/// Whether kernel `k` traces rays that shade what they hit.
pub fn traces(k: &Kernel) -> bool {
    k.outputs().iter().any(|o| rays::is_trace_site(&o.name))
}

/// Each site's colours at every point: (input name, 3 rows of `n`).
pub type Seen = Vec<(String, Vec<f64>)>;

/// The colours each site saw at points `range` of `n`, and `raylevel()`
/// (`depth`), as parameter values ([`crate::kernel::WithParams`]'s
/// `params`).
pub fn seen_values(
    seen: &Seen,
    depth: u32,
    n: usize,
    name: &str,
    range: Range<usize>,
) -> Option<Values> {
    if name == rays::RAY_LEVEL {
        return Some(Values::Uniform(vec![f64::from(depth)]));
    }
    let (_, rows) = seen.iter().find(|(s, _)| s == name)?;
    Some(Values::Varying(
        (0..3)
            .flat_map(|c| rows[c * n + range.start..c * n + range.end].to_vec())
            .collect(),
    ))
}

/// A ray to cast: (site, point, origin, direction, its weight in the
/// colour the site sees).
type Ray = (usize, usize, [f64; 3], [f64; 3], f64);

/// The scene a traced ray may hit: its geometry, its objects' kernels
/// and surfaces, and how deep rays go.
pub struct TraceScene<'a> {
    pub world: &'a World,
    /// Per object: whether traced rays see it (`Attribute "visibility"
    /// "trace"`).
    pub visible: &'a [bool],
    pub kernels: &'a [Kernel],
    pub surfaces: &'a [Surface],
    pub max_depth: u32,
}

/// How a backend runs object `o`'s kernel at points `pts` `depth`
/// bounces deep with the colours `seen`: its outputs (structure of
/// arrays) and each output's first row.
pub type RunObject<'r, E> =
    dyn Fn(usize, &ShadingPoints, u32, &Seen) -> Result<(Vec<f32>, Vec<u32>), E> + 'r;

/// Each point's `Ci` and `Oi` for object `object` at `pts`, tracing its
/// `trace` calls `depth` bounces deep (0: from the camera).
pub fn shade<E>(
    scene: &TraceScene,
    object: usize,
    pts: &ShadingPoints,
    depth: u32,
    run: &RunObject<E>,
) -> Result<Vec<[f32; 6]>, E> {
    let k = &scene.kernels[object];
    let n = pts.hits.len();
    let black: Seen = k
        .inputs()
        .iter()
        .filter_map(|i| match &i.kind {
            InputKind::Param(name) if rays::is_trace_site(name) => {
                Some((name.clone(), vec![0.0; 3 * n]))
            }
            _ => None,
        })
        .collect();
    let (first, offsets) = run(object, pts, depth, &black)?;
    let sites = sites(k, &offsets);
    if sites.is_empty() || depth >= scene.max_depth {
        return Ok(point_colors(k, &first, &offsets, n));
    }
    // Every site's ray at every point where the call ran.
    let row = |base: usize, i: usize| -> [f64; 3] {
        std::array::from_fn(|c| f64::from(first[(base + c) * n + i]))
    };
    // One ray per trace site, `samples` over the hemisphere for the others.
    let mut asked: Vec<Ray> = Vec::new();
    for (s, site) in sites.iter().enumerate() {
        for i in 0..n {
            let (o, d) = (row(site.from, i), row(site.dir, i));
            if d == [0.0; 3] {
                continue;
            }
            match site.samples {
                None => asked.push((s, i, o, d, 1.0)),
                Some(at) => {
                    let count = (first[at * n + i] as i64).clamp(1, rays::MAX_RAY_SAMPLES as i64);
                    let weight = 1.0 / count as f64;
                    asked.extend(hemisphere(d, count as usize).map(|r| (s, i, o, r, weight)));
                }
            }
        }
    }
    let hits: Vec<Option<SampleHit>> = asked
        .par_iter()
        .map(|&(_, i, o, d, _)| {
            scene.world.cast_ray(o, d, scene.visible).map(|h| {
                (
                    h.object,
                    pts.pixel[i],
                    pts.sample[i],
                    h.hit,
                    0.0,
                    0.0,
                    h.depth,
                )
            })
        })
        .collect();
    // Where each hit lands among its object's points.
    let mut count = vec![0usize; scene.surfaces.len()];
    let placed: Vec<Option<(usize, usize)>> = hits
        .iter()
        .map(|h| {
            h.as_ref().map(|h| {
                count[h.0] += 1;
                (h.0, count[h.0] - 1)
            })
        })
        .collect();
    let per_object = by_object(
        scene.world,
        pts.samples,
        scene.surfaces,
        &pts.window,
        vec![hits.into_iter().flatten().collect()],
    );
    let mut colors: Vec<Vec<[f32; 6]>> = Vec::with_capacity(per_object.len());
    for (o, hit_pts) in per_object.iter().enumerate() {
        colors.push(if hit_pts.hits.is_empty() {
            Vec::new()
        } else {
            shade(scene, o, hit_pts, depth + 1, run)?
        });
    }
    let mut seen = black;
    for (&(s, i, _, _, weight), at) in asked.iter().zip(&placed) {
        // A site whose colour the optimizer found unused has no input.
        let Some(rows) = seen.iter_mut().find(|(name, _)| *name == sites[s].color) else {
            continue;
        };
        if let Some((o, m)) = at {
            for (c, v) in colors[*o][*m][..3].iter().enumerate() {
                rows.1[c * n + i] += weight * f64::from(*v);
            }
        }
    }
    let (second, offsets) = run(object, pts, depth, &seen)?;
    Ok(point_colors(k, &second, &offsets, n))
}

/// `count` cosine-weighted directions about `normal`: Vogel's spiral on
/// the unit disc lifted to the hemisphere, the pattern `ir::rays`'
/// `occlusion` casts (so a point's rays depend on the point alone).
fn hemisphere(normal: [f64; 3], count: usize) -> impl Iterator<Item = [f64; 3]> {
    let len = dot(normal, normal).sqrt();
    let n = normal.map(|c| c / len);
    let pick = if n[0].abs() > 0.9 {
        [0.0, 1.0, 0.0]
    } else {
        [1.0, 0.0, 0.0]
    };
    let t = cross(pick, n);
    let tl = dot(t, t).sqrt();
    let t = t.map(|c| c / tl);
    let s = cross(n, t);
    (0..count).map(move |i| {
        let u = (i as f64 + 0.5) / count as f64;
        let r = u.sqrt();
        let phi = i as f64 * rays::GOLDEN_ANGLE;
        let (x, y, z) = (r * phi.cos(), r * phi.sin(), (1.0 - u).max(0.0).sqrt());
        std::array::from_fn(|c| t[c] * x + s[c] * y + n[c] * z)
    })
}
