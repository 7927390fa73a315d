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
use crate::kernel::{Source, Values};
use crate::scene::world::World;
use rayon::prelude::*;
use salt_compiler::ir::{rays, InputKind, Kernel};
use std::ops::Range;

/// One `trace` call of a kernel: where its ray's start and direction are
/// among the outputs, and the name of its colour input.
struct Site {
    from: usize,
    dir: usize,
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

/// A source with the colours each site saw beside another source's
/// values.
pub struct WithSeen<'a> {
    pub inner: &'a dyn Source,
    pub seen: &'a Seen,
    pub n: usize,
}

impl Source for WithSeen<'_> {
    fn global(&self, name: &str, width: usize, range: Range<usize>) -> Option<Values> {
        self.inner.global(name, width, range)
    }
    fn tangent(&self, of: &str, wrt_v: bool, width: usize, range: Range<usize>) -> Option<Values> {
        self.inner.tangent(of, wrt_v, width, range)
    }
    fn global_f32(&self, name: &str, width: usize, range: Range<usize>) -> Option<Values> {
        self.inner.global_f32(name, width, range)
    }
    fn tangent_f32(
        &self,
        of: &str,
        wrt_v: bool,
        width: usize,
        range: Range<usize>,
    ) -> Option<Values> {
        self.inner.tangent_f32(of, wrt_v, width, range)
    }
    fn space(&self, name: &str) -> Option<crate::linalg::Mat> {
        self.inner.space(name)
    }
    fn param(&self, name: &str, range: Range<usize>) -> Option<Values> {
        match self.seen.iter().find(|(n, _)| n == name) {
            Some((_, rows)) => Some(Values::Varying(
                (0..3)
                    .flat_map(|c| rows[c * self.n + range.start..c * self.n + range.end].to_vec())
                    .collect(),
            )),
            None => self.inner.param(name, range),
        }
    }
}

/// The scene a traced ray may hit: its geometry, its objects' kernels
/// and surfaces, and how deep rays go.
pub struct TraceScene<'a> {
    pub world: &'a World,
    pub kernels: &'a [Kernel],
    pub surfaces: &'a [Surface],
    pub max_depth: u32,
}

/// How a backend runs object `o`'s kernel at points `pts` with the
/// colours `seen`: its outputs (structure of arrays) and each output's
/// first row.
pub type RunObject<'r, E> =
    dyn Fn(usize, &ShadingPoints, &Seen) -> Result<(Vec<f32>, Vec<u32>), E> + 'r;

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
    let (first, offsets) = run(object, pts, &black)?;
    let sites = sites(k, &offsets);
    if sites.is_empty() || depth >= scene.max_depth {
        return Ok(point_colors(k, &first, &offsets, n));
    }
    // Every site's ray at every point where the call ran.
    let row = |base: usize, i: usize| -> [f64; 3] {
        std::array::from_fn(|c| f64::from(first[(base + c) * n + i]))
    };
    let asked: Vec<(usize, usize)> = (0..sites.len())
        .flat_map(|s| (0..n).map(move |i| (s, i)))
        .filter(|&(s, i)| row(sites[s].dir, i) != [0.0; 3])
        .collect();
    let hits: Vec<Option<SampleHit>> = asked
        .par_iter()
        .map(|&(s, i)| {
            let o = row(sites[s].from, i);
            let d = row(sites[s].dir, i);
            scene.world.cast_ray(o, d).map(|h| {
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
    for (&(s, i), at) in asked.iter().zip(&placed) {
        // A site whose colour the optimizer found unused has no input.
        let Some(rows) = seen.iter_mut().find(|(name, _)| *name == sites[s].color) else {
            continue;
        };
        if let Some((o, m)) = at {
            for (c, v) in colors[*o][*m][..3].iter().enumerate() {
                rows.1[c * n + i] = f64::from(*v);
            }
        }
    }
    let (second, offsets) = run(object, pts, &seen)?;
    Ok(point_colors(k, &second, &offsets, n))
}
