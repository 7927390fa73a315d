//! A RIB camera: raster positions to camera-space rays, the screen, NDC
//! and raster coordinate systems, and each hit's pixel footprint.
//!
//! Conventions of the RenderMan Interface: camera space looks down +z
//! with y up; the screen window defaults to [-a, a] x [-1, 1] for a frame
//! aspect a >= 1 (the shorter side spans [-1, 1]); `fov` spans [-1, 1].

use super::geometry::{Projection, View};
use super::{cross, dot, sub, Hit};
use crate::linalg::{self, Mat};

#[derive(Clone, Debug)]
pub struct Camera {
    pub width: usize,
    pub height: usize,
    /// Screen window: left, right, bottom, top.
    pub window: [f64; 4],
    /// `tan(fov / 2)` of a perspective camera; `None` is orthographic.
    pub tan_half_fov: Option<f64>,
    pub near: f64,
    pub far: f64,
}

impl Camera {
    /// The camera of a view.
    pub fn new(scene: &View) -> Camera {
        let aspect = scene.width as f64 * scene.pixel_aspect / scene.height as f64;
        let window = scene.screen_window.unwrap_or(if aspect >= 1.0 {
            [-aspect, aspect, -1.0, 1.0]
        } else {
            [-1.0, 1.0, -1.0 / aspect, 1.0 / aspect]
        });
        let tan_half_fov = match scene.projection {
            Projection::Perspective { fov } => {
                Some((fov.clamp(1e-3, 179.9).to_radians() / 2.0).tan())
            }
            Projection::Orthographic => None,
        };
        Camera {
            width: scene.width,
            height: scene.height,
            window,
            tan_half_fov,
            near: scene.clipping.0.max(1e-9),
            far: scene.clipping.1,
        }
    }

    /// The ray (origin, direction with z = 1) through raster position
    /// (x, y); its parameter t is the camera-space depth.
    pub fn ray(&self, x: f64, y: f64) -> ([f64; 3], [f64; 3]) {
        let [l, r, b, t] = self.window;
        let sx = l + (r - l) * x / self.width as f64;
        let sy = t - (t - b) * y / self.height as f64;
        match self.tan_half_fov {
            Some(k) => ([0.0; 3], [sx * k, sy * k, 1.0]),
            None => ([sx, sy, 0.0], [0.0, 0.0, 1.0]),
        }
    }

    /// Camera to screen space (a projective matrix for perspective).
    fn camera_to_screen(&self) -> Mat {
        let (n, f) = (self.near, self.far);
        // Depth maps near..far to 0..1 (infinite far: the limit).
        let (a, b) = if f.is_finite() {
            (f / (f - n), -f * n / (f - n))
        } else {
            (1.0, -n)
        };
        match self.tan_half_fov {
            Some(k) => {
                // x/z and y/z scaled: w takes z (row vectors, so column 3).
                let mut m = affine([1.0 / k, 1.0 / k, a], [0.0, 0.0, b]);
                m[11] = 1.0;
                m[15] = 0.0;
                m
            }
            None => {
                let (za, zb) = if f.is_finite() {
                    (1.0 / (f - n), -n / (f - n))
                } else {
                    (1.0, 0.0)
                };
                affine([1.0, 1.0, za], [0.0, 0.0, zb])
            }
        }
    }

    /// The "screen", "NDC" and "raster" coordinate systems, each as a
    /// space-to-camera matrix.
    pub fn spaces(&self) -> Vec<(String, Mat)> {
        let [l, r, b, t] = self.window;
        let screen_to_ndc = affine(
            [1.0 / (r - l), -1.0 / (t - b), 1.0],
            [-l / (r - l), t / (t - b), 0.0],
        );
        let ndc_to_raster = affine([self.width as f64, self.height as f64, 1.0], [0.0; 3]);
        let to_screen = self.camera_to_screen();
        let to_ndc = linalg::mul(&to_screen, &screen_to_ndc);
        let to_raster = linalg::mul(&to_ndc, &ndc_to_raster);
        vec![
            ("screen".into(), linalg::inverse(&to_screen)),
            ("NDC".into(), linalg::inverse(&to_ndc)),
            ("raster".into(), linalg::inverse(&to_raster)),
        ]
    }

    /// The change in (u, v) from one pixel to the next at a hit seen
    /// through raster position (x, y): the rays through the neighbouring
    /// pixels meet the hit's tangent plane, and the offsets are solved
    /// for in the (dPdu, dPdv) basis (ray differentials). Returns
    /// (du, dv), each the larger of its x and y changes.
    pub fn footprint(&self, hit: &Hit, x: f64, y: f64) -> (f64, f64) {
        let n = cross(hit.dpdu, hit.dpdv);
        let on_plane = |(o, d): ([f64; 3], [f64; 3])| {
            let den = dot(d, n);
            (den.abs() > 1e-300).then(|| {
                let t = dot(sub(hit.p, o), n) / den;
                sub([o[0] + d[0] * t, o[1] + d[1] * t, o[2] + d[2] * t], hit.p)
            })
        };
        let (a, bb, c) = (
            dot(hit.dpdu, hit.dpdu),
            dot(hit.dpdu, hit.dpdv),
            dot(hit.dpdv, hit.dpdv),
        );
        let det = a * c - bb * bb;
        let solve = |dp: [f64; 3]| {
            let (r1, r2) = (dot(hit.dpdu, dp), dot(hit.dpdv, dp));
            ((c * r1 - bb * r2) / det, (a * r2 - bb * r1) / det)
        };
        let mut du: f64 = 0.0;
        let mut dv: f64 = 0.0;
        for ray in [self.ray(x + 1.0, y), self.ray(x, y + 1.0)] {
            if let (Some(dp), true) = (on_plane(ray), det > 1e-300) {
                let (a, b) = solve(dp);
                du = du.max(a.abs());
                dv = dv.max(b.abs());
            }
        }
        // Grazing hits (the plane nearly along the ray) are clamped.
        let clamp = |x: f64| {
            if x.is_finite() {
                x.clamp(1e-6, 1.0)
            } else {
                1.0
            }
        };
        (clamp(du), clamp(dv))
    }
}

/// Scales by `s` along the axes, then translates by `t` (row vectors).
fn affine(s: [f64; 3], t: [f64; 3]) -> Mat {
    let mut m = linalg::IDENTITY;
    for c in 0..3 {
        m[5 * c] = s[c];
        m[12 + c] = t[c];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(fov: f64) -> Camera {
        Camera::new(&View {
            width: 200,
            height: 100,
            pixel_aspect: 1.0,
            projection: Projection::Perspective { fov },
            screen_window: None,
            clipping: (1e-9, f64::INFINITY),
        })
    }

    /// The raster space matrix maps a camera-space point to its pixel.
    #[test]
    fn raster_space_inverts_the_ray() {
        let cam = camera(60.0);
        let raster = cam
            .spaces()
            .into_iter()
            .find(|(n, _)| n == "raster")
            .expect("raster")
            .1;
        let to_raster = linalg::inverse(&raster);
        let (_, d) = cam.ray(37.5, 81.25);
        let p = crate::scene::scale(d, 4.0);
        let r = linalg::transform(linalg::Transform::Point, &to_raster, p);
        assert!(
            (r[0] - 37.5).abs() < 1e-9 && (r[1] - 81.25).abs() < 1e-9,
            "{r:?}"
        );
    }

    /// On a plane facing the camera at depth z, a pixel spans
    /// 2 tan(fov/2) z / height units: du of a plane with dPdu = (1,0,0)
    /// is exactly that.
    #[test]
    fn footprint_of_a_facing_plane() {
        let cam = camera(90.0);
        let z = 3.0;
        let hit = Hit {
            p: [0.0, 0.0, z],
            dpdu: [1.0, 0.0, 0.0],
            dpdv: [0.0, 1.0, 0.0],
            ..Hit::default()
        };
        let (du, dv) = cam.footprint(&hit, 100.0, 50.0);
        let expect = 2.0 * z / 100.0;
        assert!(
            (du - expect).abs() < 1e-12 && (dv - expect).abs() < 1e-12,
            "{du} {dv}"
        );
    }
}
