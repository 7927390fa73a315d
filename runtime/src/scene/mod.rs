//! Visibility, never shading: [`geometry`] (how a scene describes its
//! primitives and view), [`camera`] (projections and the pixel
//! footprint), [`shapes`] (RenderMan's primitives in object space),
//! [`world`] (objects in camera space and ray casting), [`bvh`], and
//! [`rays`] (the scene packed for the rays shaders cast).
//!
//! The default scene ([`Scene`]) is a built-in scene of one RenderMan
//! primitive, a unit sphere with its poles up (`Sphere 1 -1 1 360`) or a
//! 2x2 bilinear patch facing the camera, before a 40-degree perspective
//! camera at the origin of camera ("current") space looking down +z. It
//! becomes a [`world::World`] like any RIB scene, so both are seen by the
//! same rays and give the same [`Hit`]s.

pub mod bvh;
pub mod camera;
pub mod geometry;
pub mod rays;
pub mod shapes;
pub mod tessellate;
pub mod world;

use crate::linalg::{self, Mat};

/// Which primitive the default scene holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Primitive {
    Sphere,
    Plane,
}

/// The geometry of one shading point, in camera space.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hit {
    pub p: [f64; 3],
    /// Shading normal (interpolated on meshes with `"N"`).
    pub n: [f64; 3],
    /// Geometric normal.
    pub ng: [f64; 3],
    pub u: f64,
    pub v: f64,
    /// Texture coordinates and their derivatives in u and v.
    pub s: f64,
    pub t: f64,
    pub dsdu: f64,
    pub dsdv: f64,
    pub dtdu: f64,
    pub dtdv: f64,
    pub dpdu: [f64; 3],
    pub dpdv: [f64; 3],
    /// Derivatives of the (unnormalized) normal `n`.
    pub dndu: [f64; 3],
    pub dndv: [f64; 3],
    /// The incident ray direction (unnormalized), eye to `p`.
    pub i: [f64; 3],
    /// `Cs` and `Os` interpolated from a mesh's vertices, where it has them.
    pub cs: Option<[f64; 3]>,
    pub os: Option<[f64; 3]>,
}

impl Hit {
    /// A hit whose texture coordinates are its parameters (`s = u`,
    /// `t = v`), as on RenderMan's quadrics, seen from the origin.
    pub fn parametric(p: [f64; 3], n: [f64; 3], u: f64, v: f64) -> Hit {
        Hit {
            p,
            n,
            ng: n,
            u,
            v,
            s: u,
            t: v,
            dsdu: 1.0,
            dtdv: 1.0,
            i: p,
            ..Hit::default()
        }
    }
}

/// Camera and primitive placement.
#[derive(Clone, Debug)]
pub struct Scene {
    pub primitive: Primitive,
    /// Full vertical field of view, degrees.
    pub fov: f64,
    /// Object to camera space (row vectors).
    pub object_to_camera: Mat,
}

const SPHERE_DISTANCE: f64 = 3.5;
const PLANE_DISTANCE: f64 = 2.5;

impl Scene {
    pub fn new(primitive: Primitive) -> Scene {
        let object_to_camera = match primitive {
            // Object z (the sphere's pole) is camera up; object y points
            // away from the camera.
            Primitive::Sphere => {
                let rot: Mat = [
                    1., 0., 0., 0., 0., 0., 1., 0., 0., 1., 0., 0., 0., 0., 0., 1.,
                ];
                linalg::mul(&rot, &linalg::translate([0.0, 0.0, SPHERE_DISTANCE]))
            }
            Primitive::Plane => linalg::translate([0.0, 0.0, PLANE_DISTANCE]),
        };
        Scene {
            primitive,
            fov: 40.0,
            object_to_camera,
        }
    }

    /// Named coordinate systems as (space -> camera) matrices. World,
    /// object and shader space coincide in the default scene; its screen
    /// spaces are those of a square frame, and raster space is NDC (the
    /// default scene has no fixed image size).
    pub fn space(&self, name: &str) -> Option<Mat> {
        match name {
            "current" | "camera" => Some(linalg::IDENTITY),
            "world" | "object" | "shader" => Some(self.object_to_camera),
            "screen" | "NDC" | "raster" => self
                .world(1, 1)
                .camera
                .spaces()
                .into_iter()
                .find(|(n, _)| n == name)
                .map(|(_, m)| m),
            _ => None,
        }
    }

    /// The scene for a w x h image as a world of one object: the sphere
    /// (RenderMan's `Sphere 1 -1 1 360`) or the plane (a bilinear patch),
    /// seen by a camera with the scene's field of view.
    pub fn world(&self, w: usize, h: usize) -> world::World {
        let view = geometry::View {
            width: w,
            height: h,
            pixel_aspect: 1.0,
            projection: geometry::Projection::Perspective { fov: self.fov },
            screen_window: None,
            clipping: (1e-3, f64::INFINITY),
        };
        let geometry = match self.primitive {
            Primitive::Sphere => geometry::Geometry::Sphere {
                radius: 1.0,
                zmin: -1.0,
                zmax: 1.0,
                thetamax: 360.0,
            },
            Primitive::Plane => geometry::Geometry::Patch {
                p: [
                    [-1.0, 1.0, 0.0],
                    [1.0, 1.0, 0.0],
                    [-1.0, -1.0, 0.0],
                    [1.0, -1.0, 0.0],
                ],
            },
        };
        let placement = world::Placement {
            geometry: &geometry,
            to_camera: self.object_to_camera,
            reversed: false,
            two_sided: true,
        };
        world::World::new(camera::Camera::new(&view), [placement])
    }

    /// The nearest hit of a camera ray from the origin along `d`.
    pub fn intersect(&self, d: [f64; 3]) -> Option<Hit> {
        self.world(1, 1).cast([0.0; 3], d).map(|h| h.hit)
    }
}

pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The box (lo, hi) around some points (a bilinear patch lies in its
/// corners' box).
pub fn bounding_box(points: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for q in points {
        for c in 0..3 {
            lo[c] = lo[c].min(q[c]);
            hi[c] = hi[c].max(q[c]);
        }
    }
    (lo, hi)
}

pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn scale(a: [f64; 3], k: f64) -> [f64; 3] {
    [a[0] * k, a[1] * k, a[2] * k]
}
