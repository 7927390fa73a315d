//! The objects of a RIB scene in camera space, and ray casting against
//! them: a flat list with a bounding sphere per object (scenes from shader
//! collections hold a handful of primitives; a BVH would model more than
//! they need).

use super::camera::Camera;
use super::geometry::Geometry;
use super::shapes::{Local, Shape};
use super::{dot, scale, sub, Hit};
use crate::linalg::{self, Mat};

/// One primitive of the scene, placed.
#[derive(Clone, Debug)]
pub struct Placed {
    pub shapes: Vec<Shape>,
    /// Object to camera, and back.
    pub to_camera: Mat,
    pub from_camera: Mat,
    /// Normals flip (`ReverseOrientation`).
    pub reversed: bool,
    pub two_sided: bool,
    /// Whether hits carry the normal's derivatives (only when the object's
    /// shaders differentiate N; see [`Shape::hit_geometry`]).
    pub normal_derivatives: bool,
    /// Bounding sphere in camera space (centre, radius).
    bound: ([f64; 3], f64),
}

/// Where an object of a scene description is and how it faces.
pub struct Placement<'a> {
    pub geometry: &'a Geometry,
    /// Object to camera space.
    pub to_camera: Mat,
    pub reversed: bool,
    pub two_sided: bool,
}

/// Everything primary rays see.
#[derive(Clone, Debug)]
pub struct World {
    pub camera: Camera,
    /// One per placement, in the same order.
    pub objects: Vec<Placed>,
}

/// A hit of a primary ray: which object, where, and its geometry.
#[derive(Clone, Copy, Debug)]
pub struct WorldHit {
    pub object: usize,
    pub depth: f64,
    pub hit: Hit,
}

impl World {
    /// The world of `camera` and the objects placed in it.
    pub fn new<'a>(camera: Camera, placements: impl IntoIterator<Item = Placement<'a>>) -> World {
        let objects = placements
            .into_iter()
            .map(|o| {
                let shapes = Shape::from_geometry(o.geometry);
                let corners: Vec<[f64; 3]> = shapes
                    .iter()
                    .flat_map(Shape::bound_points)
                    .map(|p| linalg::transform(linalg::Transform::Point, &o.to_camera, p))
                    .collect();
                Placed {
                    shapes,
                    to_camera: o.to_camera,
                    from_camera: linalg::inverse(&o.to_camera),
                    reversed: o.reversed,
                    two_sided: o.two_sided,
                    normal_derivatives: true,
                    bound: bounding_sphere(&corners),
                }
            })
            .collect();
        World { camera, objects }
    }

    /// The nearest visible hit through raster position (x, y).
    pub fn trace(&self, x: f64, y: f64) -> Option<WorldHit> {
        let (o, d) = self.camera.ray(x, y);
        self.cast(o, d)
    }

    /// The nearest visible hit beyond depth `after` of the camera ray
    /// through raster position (x, y): where a ray goes on through a
    /// transparent surface (a relative margin past `after` keeps it off
    /// the surface it left).
    pub fn trace_beyond(&self, x: f64, y: f64, after: f64) -> Option<WorldHit> {
        let (o, d) = self.camera.ray(x, y);
        let from = (after + after.abs() * 1e-9 + 1e-12).max(self.camera.near);
        self.cast_from(o, d, from)
    }

    /// The nearest visible hit of the camera-space ray `o + t d` between
    /// the clipping planes (t is the depth for the camera's rays).
    pub fn cast(&self, o: [f64; 3], d: [f64; 3]) -> Option<WorldHit> {
        self.cast_from(o, d, self.camera.near)
    }

    /// The nearest hit of a ray cast from a shader (`trace`): `o + t d`
    /// for any t > 0, the clipping planes aside, on the objects
    /// `visible` says (an object past its end is visible).
    pub fn cast_ray(&self, o: [f64; 3], d: [f64; 3], visible: &[bool]) -> Option<WorldHit> {
        let seen = |i: usize| visible.get(i).copied().unwrap_or(true);
        self.cast_within(o, d, 1e-9, f64::INFINITY, &seen)
    }

    /// [`World::cast`] from t = `tmin` on.
    fn cast_from(&self, o: [f64; 3], d: [f64; 3], tmin: f64) -> Option<WorldHit> {
        self.cast_within(o, d, tmin, self.camera.far, &|_| true)
    }

    /// The nearest hit with t in (tmin, far) on the objects `seen` keeps.
    fn cast_within(
        &self,
        o: [f64; 3],
        d: [f64; 3],
        tmin: f64,
        far: f64,
        seen: &dyn Fn(usize) -> bool,
    ) -> Option<WorldHit> {
        let mut best: Option<WorldHit> = None;
        for (idx, obj) in self.objects.iter().enumerate() {
            if !seen(idx) {
                continue;
            }
            let tmax = best.map_or(far, |b| b.depth);
            if !hits_sphere(obj.bound, o, d, tmin, tmax) {
                continue;
            }
            if let Some((t, hit)) = obj.intersect(o, d, tmin, tmax) {
                best = Some(WorldHit {
                    object: idx,
                    depth: t,
                    hit,
                });
            }
        }
        best
    }
}

impl Placed {
    /// The nearest hit with t in (tmin, tmax); one-sided objects skip
    /// hits seen from behind.
    fn intersect(&self, o: [f64; 3], d: [f64; 3], tmin: f64, tmax: f64) -> Option<(f64, Hit)> {
        let oo = linalg::transform(linalg::Transform::Point, &self.from_camera, o);
        let od = linalg::transform(linalg::Transform::Vector, &self.from_camera, d);
        let mut best: Option<(f64, Hit)> = None;
        for shape in &self.shapes {
            let mut lo = tmin;
            // A one-sided object may hide its back faces in front of a
            // front face: look again behind each skipped hit.
            for _ in 0..8 {
                let hi = best.map_or(tmax, |b| b.0);
                let Some(rh) = shape.intersect(oo, od, lo, hi) else {
                    break;
                };
                let local = shape.hit_geometry(rh.face, rh.u, rh.v, self.normal_derivatives);
                let hit = self.to_hit(&local, scale(d, rh.t));
                if self.two_sided || dot(hit.ng, hit.i) < 0.0 {
                    best = Some((rh.t, hit));
                    break;
                }
                lo = rh.t * (1.0 + 1e-12) + 1e-12;
            }
        }
        best
    }

    /// Object-space geometry to a camera-space [`Hit`].
    fn to_hit(&self, l: &Local, incident: [f64; 3]) -> Hit {
        let point = |p| linalg::transform(linalg::Transform::Point, &self.to_camera, p);
        let vector = |v| linalg::transform(linalg::Transform::Vector, &self.to_camera, v);
        // n' = n (M^-1)^T, with M^-1 = from_camera.
        let m = &self.from_camera;
        let flip = if self.reversed { -1.0 } else { 1.0 };
        let normal = |n: [f64; 3]| -> [f64; 3] {
            std::array::from_fn(|c| {
                flip * (n[0] * m[4 * c] + n[1] * m[4 * c + 1] + n[2] * m[4 * c + 2])
            })
        };
        let (n, dndu, dndv) = if l.n_given {
            (normal(l.n), normal(l.dndu), normal(l.dndv))
        } else {
            unit_normal(normal(l.n), normal(l.dndu), normal(l.dndv))
        };
        let (ng, _, _) = unit_normal(normal(l.ng), [0.0; 3], [0.0; 3]);
        Hit {
            p: point(l.p),
            n,
            ng,
            u: l.u,
            v: l.v,
            s: l.st[0],
            t: l.st[1],
            dsdu: l.dstdu[0],
            dtdu: l.dstdu[1],
            dsdv: l.dstdv[0],
            dtdv: l.dstdv[1],
            dpdu: vector(l.dpdu),
            dpdv: vector(l.dpdv),
            dndu,
            dndv,
            i: incident,
            cs: l.cs,
            os: l.os,
        }
    }
}

/// A geometric normal at creation: unit length (README, "Choices where
/// RSL is silent"), with its derivatives along u and v those of the unit vector,
/// d(n/|n|) = (dn - n^ (n^ . dn)) / |n|. A zero normal (a pole) stays zero.
fn unit_normal(n: [f64; 3], dndu: [f64; 3], dndv: [f64; 3]) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let len = dot(n, n).sqrt();
    if len == 0.0 || !len.is_finite() {
        return (n, dndu, dndv);
    }
    let unit = scale(n, 1.0 / len);
    let along = |d: [f64; 3]| scale(sub(d, scale(unit, dot(unit, d))), 1.0 / len);
    (unit, along(dndu), along(dndv))
}

fn bounding_sphere(points: &[[f64; 3]]) -> ([f64; 3], f64) {
    if points.is_empty() {
        return ([0.0; 3], 0.0);
    }
    let (lo, hi) = super::bounding_box(points);
    let centre = scale([lo[0] + hi[0], lo[1] + hi[1], lo[2] + hi[2]], 0.5);
    let r = points
        .iter()
        .map(|p| dot(sub(*p, centre), sub(*p, centre)).sqrt())
        .fold(0.0, f64::max);
    (centre, r * (1.0 + 1e-9) + 1e-9)
}

fn hits_sphere((c, r): ([f64; 3], f64), o: [f64; 3], d: [f64; 3], tmin: f64, tmax: f64) -> bool {
    let oc = sub(o, c);
    let a = dot(d, d);
    let b = dot(oc, d);
    let cc = dot(oc, oc) - r * r;
    let disc = b * b - a * cc;
    if disc < 0.0 {
        return false;
    }
    let s = disc.sqrt();
    let (t0, t1) = ((-b - s) / a, (-b + s) / a);
    t1 >= tmin && t0 <= tmax
}
