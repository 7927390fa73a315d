//! The default scene: a perspective camera at the origin of camera
//! ("current") space looking down +z, and one analytic primitive (a unit
//! sphere with its poles up, or a square plane facing the camera).
//!
//! Visibility runs here, on the CPU, and produces the shading points that
//! every backend shades; this module never shades. RIB scenes use the same
//! [`Hit`]s: [`camera`] (projections and the pixel footprint), [`shapes`]
//! (RenderMan's primitives in object space) and [`world`] (objects in
//! camera space and ray casting).

pub mod bvh;
pub mod camera;
pub mod geometry;
pub mod shapes;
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
                .camera(1, 1)
                .spaces()
                .into_iter()
                .find(|(n, _)| n == name)
                .map(|(_, m)| m),
            _ => None,
        }
    }

    /// The scene's camera for a w x h image: the shorter image side spans
    /// the field of view (as RenderMan's default screen window does).
    pub fn camera(&self, w: usize, h: usize) -> camera::Camera {
        let aspect = w as f64 / h as f64;
        let (a, b) = if aspect >= 1.0 {
            (aspect, 1.0)
        } else {
            (1.0, 1.0 / aspect)
        };
        camera::Camera {
            width: w,
            height: h,
            window: [-a, a, -b, b],
            tan_half_fov: Some((self.fov.to_radians() / 2.0).tan()),
            near: 1e-3,
            far: f64::INFINITY,
        }
    }

    /// Intersects a camera ray (from the origin) with the primitive.
    pub fn intersect(&self, d: [f64; 3]) -> Option<Hit> {
        match self.primitive {
            Primitive::Sphere => {
                let c = [0.0, 0.0, SPHERE_DISTANCE];
                let a = dot(d, d);
                let b = -2.0 * dot(d, c);
                let cc = dot(c, c) - 1.0;
                let disc = b * b - 4.0 * a * cc;
                if disc < 0.0 {
                    return None;
                }
                let t = (-b - disc.sqrt()) / (2.0 * a);
                let p = [d[0] * t, d[1] * t, d[2] * t];
                // To object space: undo the translation, then the rotation
                // (its inverse is its transpose).
                let q = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
                let obj = [q[0], q[2], q[1]];
                let theta = obj[1].atan2(obj[0]).rem_euclid(2.0 * std::f64::consts::PI);
                let phi = obj[2].clamp(-1.0, 1.0).asin();
                let u = theta / (2.0 * std::f64::consts::PI);
                let v = (phi + std::f64::consts::FRAC_PI_2) / std::f64::consts::PI;
                let two_pi = 2.0 * std::f64::consts::PI;
                let dpdu_obj = [-two_pi * obj[1], two_pi * obj[0], 0.0];
                let pi = std::f64::consts::PI;
                let dpdv_obj = [
                    -phi.sin() * theta.cos() * pi,
                    -phi.sin() * theta.sin() * pi,
                    phi.cos() * pi,
                ];
                let to_cam = |v: [f64; 3]| [v[0], v[2], v[1]];
                Some(Hit {
                    dpdu: to_cam(dpdu_obj),
                    dpdv: to_cam(dpdv_obj),
                    // n = P - centre on a unit sphere.
                    dndu: to_cam(dpdu_obj),
                    dndv: to_cam(dpdv_obj),
                    ..Hit::parametric(p, q, u, v)
                })
            }
            Primitive::Plane => {
                if d[2] <= 0.0 {
                    return None;
                }
                let t = PLANE_DISTANCE / d[2];
                let p = [d[0] * t, d[1] * t, PLANE_DISTANCE];
                if p[0].abs() > 1.0 || p[1].abs() > 1.0 {
                    return None;
                }
                let u = (p[0] + 1.0) / 2.0;
                let v = (1.0 - p[1]) / 2.0;
                Some(Hit {
                    dpdu: [2.0, 0.0, 0.0],
                    dpdv: [0.0, -2.0, 0.0],
                    ..Hit::parametric(p, [0.0, 0.0, -1.0], u, v)
                })
            }
        }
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
