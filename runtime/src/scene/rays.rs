//! The ray scene: what rays cast from shaders (`shadow`, `transmission`,
//! `occlusion`) meet, packed into the f32 words `ir::rays` defines and
//! every backend reads through `SceneWords`. Each casting object is
//! diced into triangles in camera space (quadrics on a parametric grid,
//! patches and meshes by their own faces), and one hierarchy over all of
//! them ([`Bvh`], threaded) orders them.
//!
//! The dicing is what the rays see, not the exact surface the camera's
//! rays meet: a sphere is [`QUADRIC_DICE`] facets around, whose flat
//! faces lie within about r/500 of the sphere (its sagitta); the `"bias"`
//! that starts a shadow ray (0.01 by default) keeps a surface from
//! shadowing itself across that gap.

use super::bvh::{Bvh, Threaded};
use super::shapes::Shape;
use super::world::World;
use super::{bounding_box, cross, sub};
use crate::linalg;
use salt_compiler::ir::rays::{HEADER_WORDS, MAX_NODES, NODE_WORDS};
use std::sync::Arc;

/// Facets around a quadric (in u, over 360 degrees), and half as many
/// along v.
pub const QUADRIC_DICE: usize = 48;

/// The most triangles a ray scene holds; a scene with more casts no
/// shadows (a warning says so), so the words stay within what a GPU
/// binds.
pub const MAX_RAY_TRIANGLES: usize = 500_000;

/// How one object takes part in the rays shaders cast.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Caster {
    /// `Attribute "visibility" "transmission"`: whether rays meet it.
    pub visible: bool,
    /// The light it lets through per channel: 1 - its `Opacity`.
    pub transmittance: [f64; 3],
}

impl Default for Caster {
    fn default() -> Self {
        Caster {
            visible: true,
            transmittance: [0.0; 3],
        }
    }
}

/// The packed words (word 0 the node count; an empty scene is `[0]`).
#[derive(Clone, Debug, PartialEq)]
pub struct RayScene {
    words: Arc<[f32]>,
    triangles: usize,
}

impl Default for RayScene {
    fn default() -> Self {
        RayScene {
            words: Arc::from([0.0f32].as_slice()),
            triangles: 0,
        }
    }
}

/// Why a ray scene could not be built.
#[derive(Clone, Debug, PartialEq)]
pub enum RaySceneError {
    TooManyTriangles { triangles: usize, limit: usize },
}

impl std::fmt::Display for RaySceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RaySceneError::TooManyTriangles { triangles, limit } => write!(
                f,
                "the scene dices into {triangles} triangles for the rays shaders cast, more than {limit}: shadows and occlusion see nothing"
            ),
        }
    }
}

impl RayScene {
    /// The scene of `world`'s objects, each as `casters` says (an object
    /// past the end of `casters` casts, opaque).
    pub fn build(world: &World, casters: &[Caster]) -> Result<RayScene, RaySceneError> {
        let mut triangles: Vec<([[f64; 3]; 3], [f64; 3])> = Vec::new();
        for (i, obj) in world.objects.iter().enumerate() {
            let caster = casters.get(i).copied().unwrap_or_default();
            if !caster.visible {
                continue;
            }
            let to_camera =
                |p: [f64; 3]| linalg::transform(linalg::Transform::Point, &obj.to_camera, p);
            for shape in &obj.shapes {
                dice(shape, &mut |t: [[f64; 3]; 3]| {
                    triangles.push((t.map(to_camera), caster.transmittance));
                });
                if triangles.len() > MAX_RAY_TRIANGLES {
                    return Err(RaySceneError::TooManyTriangles {
                        triangles: triangles.len(),
                        limit: MAX_RAY_TRIANGLES,
                    });
                }
            }
        }
        Ok(RayScene::of_triangles(&triangles))
    }

    /// The scene of these camera-space triangles and the light each lets
    /// through.
    pub fn of_triangles(triangles: &[([[f64; 3]; 3], [f64; 3])]) -> RayScene {
        let bounds: Vec<([f64; 3], [f64; 3])> = triangles
            .iter()
            .map(|(p, _)| {
                let (lo, hi) = bounding_box(p);
                // Boxes hold the triangles as f32 rounds them.
                let pad = |x: f64| 1e-6 * x.abs().max(1.0);
                (
                    std::array::from_fn(|c| lo[c] - pad(lo[c])),
                    std::array::from_fn(|c| hi[c] + pad(hi[c])),
                )
            })
            .collect();
        let nodes = Bvh::build(&bounds).threaded();
        debug_assert!(nodes.len() <= MAX_NODES);
        let mut words =
            Vec::with_capacity(HEADER_WORDS as usize + nodes.len() * NODE_WORDS as usize);
        words.push(nodes.len() as f32);
        for node in &nodes {
            let start = words.len();
            match *node {
                Threaded::Box { lo, hi, skip } => {
                    words.push(skip as f32);
                    words.extend(lo.iter().chain(&hi).map(|v| *v as f32));
                }
                Threaded::Face(f) => {
                    let ([a, b, c], through) = triangles[f];
                    let (a32, b32, c32) = (f32s(a), f32s(b), f32s(c));
                    words.push(-1.0);
                    words.extend(a32);
                    words.extend((0..3).map(|i| b32[i] - a32[i]));
                    words.extend((0..3).map(|i| c32[i] - a32[i]));
                    words.extend(through.map(|v| v.clamp(0.0, 1.0) as f32));
                }
            }
            words.resize(start + NODE_WORDS as usize, 0.0);
        }
        RayScene {
            words: Arc::from(words),
            triangles: triangles.len(),
        }
    }

    /// The words, as `SceneWords` reads them.
    pub fn words(&self) -> &[f32] {
        &self.words
    }

    /// Word `i`, 0 past the end.
    pub fn word(&self, i: i64) -> f32 {
        usize::try_from(i)
            .ok()
            .and_then(|i| self.words.get(i))
            .copied()
            .unwrap_or(0.0)
    }

    /// Whether `other` is this very scene (the same words, shared), not
    /// merely an equal one: what a device's upload cache compares.
    pub fn same(&self, other: &RayScene) -> bool {
        Arc::ptr_eq(&self.words, &other.words)
    }

    /// Triangles in the scene.
    pub fn triangles(&self) -> usize {
        self.triangles
    }
}

fn f32s(p: [f64; 3]) -> [f32; 3] {
    p.map(|v| v as f32)
}

/// The triangles of one shape in object space.
fn dice(shape: &Shape, out: &mut impl FnMut([[f64; 3]; 3])) {
    match shape {
        Shape::Patches(patches, _) => {
            for p in patches {
                // Corners in u-major order: 0 (0,0), 1 (1,0), 2 (0,1), 3 (1,1).
                facet(out, [p.p[0], p.p[1], p.p[3]]);
                facet(out, [p.p[0], p.p[3], p.p[2]]);
            }
        }
        Shape::Triangles(ts, _) => {
            for t in ts {
                facet(out, t.p);
            }
        }
        Shape::Sphere { thetamax, .. }
        | Shape::Disk { thetamax, .. }
        | Shape::Cylinder { thetamax, .. }
        | Shape::Cone { thetamax, .. }
        | Shape::Hyperboloid { thetamax, .. }
        | Shape::Paraboloid { thetamax, .. }
        | Shape::Torus { thetamax, .. } => {
            let turn = (thetamax.abs() / std::f64::consts::TAU).min(1.0);
            let nu = ((QUADRIC_DICE as f64 * turn).ceil() as usize).max(4);
            let nv = if matches!(shape, Shape::Torus { .. }) {
                QUADRIC_DICE
            } else {
                QUADRIC_DICE / 2
            };
            let at =
                |i: usize, j: usize| shape.eval(0, i as f64 / nu as f64, j as f64 / nv as f64).p;
            for j in 0..nv {
                for i in 0..nu {
                    let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
                    facet(out, [a, b, d]);
                    facet(out, [a, d, c]);
                }
            }
        }
    }
}

/// A triangle, unless it has no area (a pole's facets).
fn facet(out: &mut impl FnMut([[f64; 3]; 3]), t: [[f64; 3]; 3]) {
    let n = cross(sub(t[1], t[0]), sub(t[2], t[0]));
    if n.iter().any(|c| *c != 0.0) {
        out(t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every box's skip link points past its subtree, forward, and every
    /// triangle is reachable exactly once.
    #[test]
    fn the_threaded_hierarchy_covers_each_triangle_once() {
        let tris: Vec<([[f64; 3]; 3], [f64; 3])> = (0..300)
            .map(|i| {
                let x = (i % 17) as f64;
                let y = (i / 17) as f64;
                (
                    [[x, y, 1.0], [x + 1.0, y, 1.0], [x, y + 1.0, 1.5]],
                    [0.0; 3],
                )
            })
            .collect();
        let scene = RayScene::of_triangles(&tris);
        let n = scene.word(0) as usize;
        let mut faces = 0;
        for i in 0..n {
            let base = (HEADER_WORDS + i as u32 * NODE_WORDS) as i64;
            let tag = scene.word(base);
            if tag < 0.0 {
                faces += 1;
            } else {
                assert!(
                    tag as usize > i && tag as usize <= n,
                    "node {i} skips to {tag}"
                );
            }
        }
        assert_eq!(faces, 300);
        assert_eq!(scene.triangles(), 300);
        assert_eq!(RayScene::default().word(0), 0.0);
        assert_eq!(scene.word(-1), 0.0);
        assert_eq!(scene.word(1 << 40), 0.0);
    }
}
