//! Forward-mode derivatives (`salt_compiler::ir::deriv`) against analytic
//! values and finite differences, and the two backends against each other.
//!
//! Shaders write what they measure into `Ci`; each pixel of a 24x24
//! render holds one shading point, so a pixel's value pairs with its hit.

use salt_compiler::{compile_source, CompileOptions};
use salt_runtime::interp::Real;
use salt_runtime::kernel::RunOptions;
use salt_runtime::render::{shade_cpu, shade_gpu, shading_points};
use salt_runtime::scene::{Hit, Primitive, Scene};

const SIZE: usize = 24;

fn kernel(src: &str, method: &str) -> salt_compiler::ir::Kernel {
    let mut opts = CompileOptions::default();
    opts.lower.noise_method = method.into();
    let c = compile_source("d.sl", src, &opts);
    assert!(c.ok(), "{}", c.render_diagnostics());
    assert!(
        !c.shader
            .as_ref()
            .unwrap()
            .kernel
            .exprs()
            .iter()
            .any(|(_, e)| matches!(e.expr, salt_compiler::ir::Expr::Deriv { .. })),
        "differentiate() leaves no Deriv behind"
    );
    c.shader.unwrap().kernel
}

/// (hit, Ci) of every covered shading point, shaded by the interpreter.
fn shade<R: Real>(src: &str, method: &str, prim: Primitive) -> Vec<(Hit, [f64; 3])> {
    let k = kernel(src, method);
    let scene = Scene::new(prim);
    let pts = shading_points(&scene, SIZE, SIZE, 1);
    let (img, _) = shade_cpu::<R>(&k, &scene, &pts, &RunOptions::default()).unwrap();
    (0..pts.hits.len())
        .map(|i| {
            let c = img.rgba[pts.pixel[i]];
            (pts.hits.get(i), [c[0] as f64, c[1] as f64, c[2] as f64])
        })
        .collect()
}

fn close(got: f64, want: f64, rel: f64) -> bool {
    (got - want).abs() <= rel * want.abs().max(1.0)
}

#[test]
fn du_dv_of_polynomials_and_transcendentals_are_analytic() {
    let src = "surface d() {
        float f = s * s * t + 3 * s;
        Ci = color(Du(f), Dv(f), Du(sin(s) * exp(t)));
        Oi = 1;
    }";
    for prim in [Primitive::Plane, Primitive::Sphere] {
        let pts = shade::<f64>(src, "perlin02", prim);
        assert!(pts.len() > 100);
        for (h, c) in pts {
            let (u, v) = (h.u, h.v);
            let want = [2.0 * u * v + 3.0, u * u, u.cos() * v.exp()];
            for k in 0..3 {
                assert!(
                    close(c[k], want[k], 1e-6),
                    "{prim:?} at (u, v) = ({u}, {v}): channel {k} = {}, expected {}",
                    c[k],
                    want[k]
                );
            }
        }
    }
}

#[test]
fn derivatives_flow_through_locals_loops_branches_and_functions() {
    let src = "
    float horner(float x) { float y = 0; uniform float i; for (i = 0; i < 3; i += 1) y = y * x + 1; return y; }
    surface d() {
        float y = horner(s);            /* s^2 + s + 1 */
        if (t > 0.5) y *= t; else y = y + t * t;
        float z = 0;
        while (z < 2) z += 1;           /* a loop with no derivative */
        Ci = color(Du(y), Dv(y), Du(z));
        Oi = 1;
    }";
    for (h, c) in shade::<f64>(src, "perlin02", Primitive::Plane) {
        let (u, v) = (h.u, h.v);
        let q = u * u + u + 1.0;
        let want = if v > 0.5 {
            [(2.0 * u + 1.0) * v, q, 0.0]
        } else {
            [2.0 * u + 1.0, 2.0 * v, 0.0]
        };
        for k in 0..3 {
            assert!(
                close(c[k], want[k], 1e-6),
                "at ({u}, {v}): channel {k} = {}, expected {}",
                c[k],
                want[k]
            );
        }
    }
}

/// `Du(noise(P))` (through each method's tangent twin) against a central
/// difference of the same noise along dPdu, in f64.
#[test]
fn noise_derivatives_match_central_differences_for_every_method() {
    let src = "surface d() {
        point q = P * 3.7;
        float h = 1e-6;
        float a = Du(snoise(q));
        float b = (snoise(q + 3.7 * h * dPdu) - snoise(q - 3.7 * h * dPdu)) / (2 * h);
        float c = Dv(noise(q)) - (noise(q + 3.7 * h * dPdv) - noise(q - 3.7 * h * dPdv)) / (2 * h);
        Ci = color(a, b, c);
        Oi = 1;
    }";
    for m in salt_compiler::noise::spec::PRESETS
        .iter()
        .copied()
        .chain(["olano:eval=texture-hw", "perlin02:hash=pcg"])
    {
        let pts = shade::<f64>(src, m, Primitive::Sphere);
        let mut worst: f64 = 0.0;
        let mut bad = 0;
        let mut nonzero = 0;
        for (_, c) in &pts {
            let e = (c[0] - c[1]).abs().max(c[2].abs());
            if c[0].abs() > 1e-3 {
                nonzero += 1;
            }
            // A lattice face between the two difference points (where a
            // C0 method's derivative jumps) spoils the difference.
            if e > 1e-4 * c[0].abs().max(1.0) {
                bad += 1;
            } else {
                worst = worst.max(e);
            }
        }
        println!(
            "{m}: max |Du - central difference| = {worst:e}, {bad} of {} points at a crease",
            pts.len()
        );
        assert!(
            bad <= pts.len() / 100,
            "{m}: {bad} of {} points disagree",
            pts.len()
        );
        if m != "cell" {
            assert!(nonzero > pts.len() / 2, "{m}: derivatives are mostly zero");
        } else {
            assert_eq!(nonzero, 0, "cellnoise is flat inside a cell");
        }
    }
}

/// The standard sphere in camera space at surface parameters (u, v).
fn sphere(u: f64, v: f64) -> [f64; 3] {
    let (th, ph) = (
        2.0 * std::f64::consts::PI * u,
        std::f64::consts::PI * v - std::f64::consts::FRAC_PI_2,
    );
    let o = [th.cos() * ph.cos(), th.sin() * ph.cos(), ph.sin()];
    [o[0], o[2], o[1] + 3.5]
}

/// (N is RenderMan's dPdu x dPdv, not unit length: the displacement
/// normalizes it, as shaders do.)
#[test]
fn calculatenormal_of_a_displaced_sphere_matches_finite_differences() {
    let src = "surface d() {
        point Pd = P + normalize(N) * 0.05 * sin(20 * u) * cos(9 * v);
        normal n = calculatenormal(Pd);
        Ci = color(xcomp(n), ycomp(n), zcomp(n));
        Oi = 1;
    }";
    let displaced = |u: f64, v: f64| {
        let p = sphere(u, v);
        let n = [p[0], p[1], p[2] - 3.5];
        let k = 0.05 * (20.0 * u).sin() * (9.0 * v).cos();
        [p[0] + n[0] * k, p[1] + n[1] * k, p[2] + n[2] * k]
    };
    let h = 1e-6;
    let pts = shade::<f64>(src, "perlin02", Primitive::Sphere);
    assert!(pts.len() > 100);
    for (hit, c) in pts {
        let (u, v) = (hit.u, hit.v);
        let d = |a: [f64; 3], b: [f64; 3]| {
            [
                (a[0] - b[0]) / (2.0 * h),
                (a[1] - b[1]) / (2.0 * h),
                (a[2] - b[2]) / (2.0 * h),
            ]
        };
        let pu = d(displaced(u + h, v), displaced(u - h, v));
        let pv = d(displaced(u, v + h), displaced(u, v - h));
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        // calculatenormal turns as the primitive turns Ng against
        // dPdu ^ dPdv (the default sphere's object space is a mirror).
        let own = cross(hit.dpdu, hit.dpdv);
        let flip = if (0..3).map(|k| hit.ng[k] * own[k]).sum::<f64>() < 0.0 {
            -1.0
        } else {
            1.0
        };
        let want = cross(pu, pv).map(|x| x * flip);
        let scale = want.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for k in 0..3 {
            assert!(
                (c[k] - want[k]).abs() <= 1e-5 * scale,
                "at ({u}, {v}): calculatenormal = {c:?}, finite differences {want:?}"
            );
        }
    }
}

/// The same derivative shaders on the GPU and the interpreter (f32).
#[test]
fn derivatives_agree_between_the_backends() {
    let Some(g) = salt_tests::gpu() else {
        return;
    };
    let src = "#include \"filterwidth.h\"
    surface d() {
        point q = P * 3.7;
        float f = s * s * t;
        Ci = color(Du(snoise(q)), Dv(noise(q)) + Du(f), filterwidth(t * 8) * 100);
        Oi = 1;
    }";
    for m in ["perlin02", "olano", "olano-texture", "value"] {
        let k = kernel(src, m);
        let scene = Scene::new(Primitive::Sphere);
        let pts = shading_points(&scene, SIZE, SIZE, 1);
        let (a, _) = shade_cpu::<f32>(&k, &scene, &pts, &RunOptions::default()).unwrap();
        let b = shade_gpu(g, &k, &scene, &pts, 100_000, None).unwrap();
        let mut worst: f32 = 0.0;
        for (x, y) in a.rgba.iter().zip(&b.rgba) {
            for c in 0..3 {
                worst = worst.max((x[c] - y[c]).abs() / x[c].abs().max(1.0));
            }
        }
        println!("{m}: max relative |GPU - interp| of derivatives = {worst:e}");
        assert!(worst <= 1e-4, "{m}: {worst}");
    }
}

/// RIB scenes take `du` and `dv` from ray differentials: on a sphere and a
/// torus seen in perspective, the footprint at a pixel equals the change
/// of (u, v) between its neighbours' hits (central differences, to 5%:
/// the curvature across one pixel), where the surface faces the camera
/// within 60 degrees.
#[test]
fn the_pixel_footprint_is_the_parameter_step_to_the_next_pixel() {
    let text = "Format 200 150 1\nProjection \"perspective\" \"fov\" [40]\nTranslate 0 0 6\n\
                WorldBegin\nTranslate -1 0 0\nRotate 30 1 1 0\nSphere 1 -1 1 360\n\
                Translate 2.2 0 0\nTorus 0.7 0.3 0 360 360\nWorldEnd\n";
    let mut sources = salt_compiler::diag::SourceMap::new();
    let (scene, d) = salt_runtime::rib::read(&mut sources, "f.rib", text);
    assert!(!d.has_errors(), "{}", d.render(&sources));
    let world = scene.world();
    let mut checked = [0; 2];
    for (x, y) in
        (0..20).flat_map(|i| (0..15).map(move |j| (i as f64 * 10.0 + 0.5, j as f64 * 10.0 + 0.5)))
    {
        let Some(h) = world.trace(x, y) else { continue };
        // Central differences over the neighbours on both sides, where
        // all four see the same object away from its u = 0 seam.
        let near: Vec<_> = [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)]
            .iter()
            .filter_map(|(dx, dy)| world.trace(x + dx, y + dy))
            .filter(|n| n.object == h.object && (n.hit.u - h.hit.u).abs() < 0.1)
            .collect();
        let (i, n) = (h.hit.i, h.hit.ng);
        let facing = (i[0] * n[0] + i[1] * n[1] + i[2] * n[2]).abs()
            / ((i[0] * i[0] + i[1] * i[1] + i[2] * i[2])
                * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]))
                .sqrt();
        // Near the silhouette one pixel spans a curved stretch the tangent
        // plane does not follow.
        if near.len() < 4 || facing < 0.5 {
            continue;
        }
        let d = |a: f64, b: f64| (a - b).abs() / 2.0;
        let want_u = d(near[0].hit.u, near[1].hit.u).max(d(near[2].hit.u, near[3].hit.u));
        let want_v = d(near[0].hit.v, near[1].hit.v).max(d(near[2].hit.v, near[3].hit.v));
        let (du, dv) = world.camera.footprint(&h.hit, x, y);
        assert!(
            (du - want_u).abs() <= 0.05 * want_u,
            "({x}, {y}): du {du} vs {want_u}"
        );
        assert!(
            (dv - want_v).abs() <= 0.05 * want_v,
            "({x}, {y}): dv {dv} vs {want_v}"
        );
        checked[h.object] += 1;
    }
    assert!(checked.iter().all(|c| *c >= 10), "{checked:?}");
}
