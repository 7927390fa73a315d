//! Rays cast from shaders (`shadow`, `transmission`, `occlusion`) against
//! a RIB scene's own geometry, on every backend at -O0 and -O2 (the CPU
//! backend bit for bit the interpreter's; the GPU within 1e-4), against
//! analytic values.

use super::rib::render_everywhere;

/// 1 x N frames: pixel i's centre is at x = -4 + (i + 0.5) 8 / N, y = 0.
fn row_scene(n: usize, light: &str, body: &str) -> String {
    format!(
        "Format {n} 1 1\nPixelSamples 1 1\nProjection \"orthographic\"\n\
         ScreenWindow -4 4 {lo} {hi}\nTranslate 0 0 10\nWorldBegin\n{light}\n{body}\nWorldEnd\n",
        lo = -4.0 / n as f64,
        hi = 4.0 / n as f64,
    )
}

fn centre(i: usize, n: usize) -> f64 {
    -4.0 + (i as f64 + 0.5) * 8.0 / n as f64
}

/// A unit sphere 3 below a point light, a plane 5 below it: the light
/// sees the plane's points closer than 5 tan(asin(1/3)) = 1.77 to the
/// axis behind the sphere. Shadowed points are 0; the lit ones get
/// matte's `Cl (N . L^)` = 25/d^2 * 5/d.
const SPHERE_AND_PLANE: &str = "  AttributeBegin\n    Surface \"matte\" \"Kd\" [1] \"Ka\" [0]\n    Translate 0 0 -2\n    Sphere 1 -1 1 360\n  AttributeEnd\n  AttributeBegin\n    Surface \"matte\" \"Kd\" [1] \"Ka\" [0]\n    Polygon \"P\" [-6 -6 0  6 -6 0  6 6 0  -6 6 0]\n  AttributeEnd";

fn lit(x: f64) -> f32 {
    let d2 = x * x + 25.0;
    (25.0 / d2 * 5.0 / d2.sqrt()) as f32
}

#[test]
fn a_sphere_shadows_the_plane_below_it() {
    let n = 32;
    let light = "LightSource \"shadowpoint\" 1 \"intensity\" [25] \"from\" [0 0 -5]";
    let text = row_scene(n, light, SPHERE_AND_PLANE);
    for (on, image) in render_everywhere("sphere_shadow", &text, &[]) {
        let v = |i: usize| image.rgba[i][0];
        // Inside the shadow's ring (1 < r < 1.77): no light.
        for i in [10, 11, 20, 21] {
            assert!(
                v(i).abs() < 1e-6,
                "{on}: pixel {i} at x = {} is {}",
                centre(i, n),
                v(i)
            );
        }
        // Outside it: the unshadowed value.
        for i in [0, 2, 4, 8, 23, 27, 29, 31] {
            let want = lit(centre(i, n));
            assert!(
                (v(i) - want).abs() < 1e-4,
                "{on}: pixel {i} is {}, not {want}",
                v(i)
            );
        }
    }
    // An object rays do not meet casts no shadow.
    let text = row_scene(
        n,
        light,
        &SPHERE_AND_PLANE.replacen(
            "Translate 0 0 -2",
            "Attribute \"visibility\" \"transmission\" [0]\n    Translate 0 0 -2",
            1,
        ),
    );
    for (on, image) in render_everywhere("sphere_no_shadow", &text, &[]) {
        let want = lit(centre(10, n));
        let got = image.rgba[10][0];
        assert!((got - want).abs() < 1e-4, "{on}: {got}, not {want}");
    }
}

/// A soft shadow (16 rays to a disc about the light, radius 0.1 of the
/// distance): from inside the shadow outward, the light grows, never
/// falling by more than one ray's share, through values strictly
/// between dark and lit.
#[test]
fn a_soft_shadow_brightens_steadily_across_its_penumbra() {
    let n = 64;
    let light = "LightSource \"shadowpoint\" 1 \"intensity\" [25] \"from\" [0 0 -5] \"samples\" [16] \"blur\" [0.1]";
    let text = row_scene(n, light, SPHERE_AND_PLANE);
    for (on, image) in render_everywhere("soft_shadow", &text, &[]) {
        // Right of the sphere (x > 1): lit fraction = value / unshadowed.
        let first = (n / 2..n).find(|&i| centre(i, n) > 1.05).unwrap();
        let fraction: Vec<f32> = (first..n)
            .map(|i| image.rgba[i][0] / lit(centre(i, n)))
            .collect();
        assert!(fraction[0] < 0.05, "{on}: {fraction:?}");
        assert!(
            (fraction[fraction.len() - 1] - 1.0).abs() < 1e-3,
            "{on}: {fraction:?}"
        );
        assert!(
            fraction.iter().any(|f| *f > 0.2 && *f < 0.8),
            "{on}: no penumbra: {fraction:?}"
        );
        for w in fraction.windows(2) {
            assert!(w[1] >= w[0] - 1.0 / 16.0 - 1e-4, "{on}: {fraction:?}");
        }
    }
}

/// A card of `Opacity` 0.5 between a distant light (travelling along
/// (1, 0, 1)) and the floor: the floor behind it gets half the light
/// the rest of it gets, on every backend; `transmission` says 0.5.
#[test]
fn a_half_opaque_card_lets_half_the_light_through() {
    let n = 8;
    // The card covers -3 < x < -1 two units above the floor; its shadow
    // falls on -1 < x < 1, which the camera sees past the card.
    let light = "LightSource \"shadowdistant\" 1 \"from\" [0 0 0] \"to\" [1 0 1]";
    let body = "  AttributeBegin\n    Surface \"matte\" \"Kd\" [1] \"Ka\" [0]\n    Polygon \"P\" [-6 -6 0  6 -6 0  6 6 0  -6 6 0]\n  AttributeEnd\n\
                AttributeBegin\n    Opacity [0.5 0.5 0.5]\n    Surface \"matte\" \"Kd\" [1] \"Ka\" [0]\n    Polygon \"P\" [-3 -3 -2  -1 -3 -2  -1 3 -2  -3 3 -2]\n  AttributeEnd";
    let text = row_scene(n, light, body);
    let cos = std::f32::consts::FRAC_1_SQRT_2;
    for (on, image) in render_everywhere("half_card", &text, &[]) {
        // Pixels 3 and 4 (x = -0.5, 0.5): behind the card; 6, 7 in the open.
        for i in [3, 4] {
            let got = image.rgba[i][0];
            assert!((got - 0.5 * cos).abs() < 1e-4, "{on}: pixel {i} is {got}");
        }
        for i in [6, 7] {
            let got = image.rgba[i][0];
            assert!((got - cos).abs() < 1e-4, "{on}: pixel {i} is {got}");
        }
    }
    let probe = "surface probe() { Ci = transmission(P, P - 5 * vector(1, 0, 1)); }";
    let body = body.replacen("\"matte\" \"Kd\" [1] \"Ka\" [0]", "\"probe\"", 1);
    let text = row_scene(n, "", &body);
    for (on, image) in render_everywhere("half_card_probe", &text, &[("probe", probe)]) {
        for (i, want) in [(3, 0.5), (4, 0.5), (6, 1.0), (7, 1.0)] {
            let got = image.rgba[i][0];
            assert!((got - want).abs() < 1e-5, "{on}: pixel {i} is {got}");
        }
    }
}

/// `occlusion` on a floor at the foot of two walls 100 high and wide: in
/// the corner the walls hide 3/4 of the cosine-weighted hemisphere (all
/// directions with x < 0 or y < 0), beside one wall 1/2. 256 rays of a
/// Vogel spiral; the walls' finite size hides slightly less. The sample
/// count is clamped at 1024 (1024 and 5000 rays give the same value).
#[test]
fn occlusion_in_a_corner_is_three_quarters() {
    let probe = "surface probe(float samples = 256) {
        Ci = occlusion(P, faceforward(normalize(N), I), samples);
    }";
    // The floor faces the camera (its normal -z); the walls are x = 0
    // and y = 0, from the floor (z = 100) up to z = 0.
    let walls = "AttributeBegin\n  Surface \"probe\"\n  Polygon \"P\" [-100 -100 100  100 -100 100  100 100 100  -100 100 100]\nAttributeEnd\n\
                 AttributeBegin\n  Surface \"probe\"\n  Polygon \"P\" [0 -100 0  0 100 0  0 100 100  0 -100 100]\nAttributeEnd\n";
    let corner = format!(
        "{walls}AttributeBegin\n  Surface \"probe\"\n  Polygon \"P\" [-100 0 0  100 0 0  100 0 100  -100 0 100]\nAttributeEnd\n"
    );
    let at = |x: f64, y: f64, body: &str| {
        format!(
            "Format 1 1 1\nPixelSamples 1 1\nProjection \"orthographic\"\nScreenWindow {} {} {} {}\nWorldBegin\n{body}WorldEnd\n",
            x - 0.01,
            x + 0.01,
            y - 0.01,
            y + 0.01
        )
    };
    for (name, text, want) in [
        ("corner", at(0.02, 0.02, &corner), 0.75),
        ("wall", at(0.02, 30.0, walls), 0.5),
    ] {
        for (on, image) in render_everywhere(name, &text, &[("probe", probe)]) {
            let got = image.rgba[0][0];
            assert!(
                got <= want + 1e-3 && got > want - 0.02,
                "{name} {on}: occlusion {got}, not {want}"
            );
        }
    }
    let many = |samples: u32| {
        let text = at(
            0.02,
            0.02,
            &corner.replace(
                "Surface \"probe\"",
                &format!("Surface \"probe\" \"samples\" [{samples}]"),
            ),
        );
        render_everywhere(&format!("corner_{samples}"), &text, &[("probe", probe)])
    };
    let (limit, past) = (many(1024), many(5000));
    for ((on, a), (_, b)) in limit.iter().zip(&past) {
        assert_eq!(a.rgba[0][0].to_bits(), b.rgba[0][0].to_bits(), "{on}");
    }
}

/// Random scenes of semi-transparent triangles over a floor whose probe
/// casts a segment to a point light, a distant ray and 16 occlusion
/// rays per pixel: the CPU backend gives the interpreter's bits, and
/// the GPU its values within 1e-4 at all but 1% of the pixels (where a
/// ray grazes an edge, the GPU's own rounding may flip the hit).
#[test]
fn the_gpu_casts_the_interpreters_rays_in_random_scenes() {
    let probe = "surface probe() {
        normal n = faceforward(normalize(N), I);
        color a = transmission(P, point(0.5, -0.3, 0));
        float b = occlusion(P, n, 16, \"maxdist\", 6);
        color c = transmission(P, P + vector(-2, 1, -9));
        Ci = color(comp(a, 0) * comp(c, 1), b, comp(a, 2));
    }";
    for seed in 1..=3u64 {
        let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 33) as f64) / (1u64 << 31) as f64
        };
        let mut body = String::from(
            "AttributeBegin\n  Surface \"probe\"\n  Polygon \"P\" [-5 -5 9  5 -5 9  5 5 9  -5 5 9]\nAttributeEnd\n",
        );
        for _ in 0..40 {
            let o = 0.2 + 0.8 * next();
            body.push_str(&format!(
                "AttributeBegin\n  Opacity [{o} {o} {o}]\n  Surface \"matte\"\n  Polygon \"P\" ["
            ));
            let (cx, cy, cz) = (8.0 * next() - 4.0, 8.0 * next() - 4.0, 2.0 + 6.0 * next());
            for _ in 0..3 {
                let p = [
                    cx + 2.0 * next() - 1.0,
                    cy + 2.0 * next() - 1.0,
                    cz + 2.0 * next() - 1.0,
                ];
                body.push_str(&format!("{} {} {}  ", p[0], p[1], p[2]));
            }
            body.push_str("]\nAttributeEnd\n");
        }
        // Pixels see the floor past the triangles: its points are where
        // the camera's rays end whatever lies before them (the probe is
        // on the floor only; the triangles' own pixels are matte).
        let text = format!(
            "Format 24 24 1\nPixelSamples 1 1\nProjection \"orthographic\"\nScreenWindow -4 4 -4 4\nWorldBegin\n{body}WorldEnd\n"
        );
        let images = render_everywhere(&format!("random_rays_{seed}"), &text, &[("probe", probe)]);
        let interp = &images
            .iter()
            .find(|(on, _)| on == "interpreter -O2")
            .unwrap()
            .1;
        // The rays meet things: shadowed, partly shadowed and free pixels.
        let mut reds: Vec<u32> = interp.rgba.iter().map(|p| (p[0] * 1e4) as u32).collect();
        reds.sort_unstable();
        reds.dedup();
        assert!(reds.len() > 10, "seed {seed}: {reds:?}");
        for (on, image) in &images {
            let far = image
                .rgba
                .iter()
                .zip(&interp.rgba)
                .filter(|(a, b)| (0..3).any(|c| (a[c] - b[c]).abs() > 1e-4))
                .count();
            assert!(
                far * 100 <= image.rgba.len(),
                "seed {seed}, {on}: {far} of {} pixels differ from the interpreter",
                image.rgba.len()
            );
        }
    }
}

/// A scene that dices into more triangles than a ray scene holds (230
/// spheres of 2,208 facets: 507,840) renders, with one warning that says
/// so, and its shadows are gone: rays meet nothing.
#[test]
fn a_scene_past_the_triangle_limit_warns_and_casts_no_shadows() {
    use salt_runtime::api::Backend;
    use salt_runtime::rib::render as rib_render;
    let n = 16;
    let light = "LightSource \"shadowpoint\" 1 \"intensity\" [25] \"from\" [0 0 -5]";
    // The shadowing sphere first, then 229 small ones far off to the side.
    let mut body = SPHERE_AND_PLANE.to_string();
    for i in 0..229 {
        body.push_str(&format!(
            "\n  AttributeBegin\n    Translate {} 40 0\n    Sphere 0.1 -0.1 0.1 360\n  AttributeEnd",
            i as f64 * 0.3
        ));
    }
    let text = row_scene(n, light, &body);
    let dir = super::rib::folder("too_many_triangles");
    let (scene, sources, diags) = super::rib::read_in(&dir, &text, false);
    assert!(!diags.has_errors(), "{}", diags.render(&sources));
    let cs = rib_render::compile_scene(scene, &dir.join("scene.rib"), sources, &Default::default())
        .unwrap_or_else(|(s, d)| panic!("{}", d.render(&s)));
    let warned: Vec<String> = cs.warnings.list.iter().map(|d| d.message.clone()).collect();
    assert!(
        warned
            .iter()
            .any(|m| m.contains("more than 500000")
                && m.contains("shadows and occlusion see nothing")),
        "{warned:?}"
    );
    assert_eq!(cs.rays.triangles(), 0);
    // Pixel 5 (x = -1.25) is in the sphere's shadow when rays see it.
    let image = rib_render::render(&cs, Backend::Cpu).unwrap();
    let want = lit(centre(5, n));
    assert!(
        (image.rgba[5][0] - want).abs() < 1e-4,
        "{}",
        image.rgba[5][0]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A mirror: the colour `trace` sees along the reflected ray.
const MIRROR: &str = "surface mirror() {
    Ci = trace(P, reflect(normalize(I), normalize(N)));
    Oi = 1;
}";

/// Checks of unit size on the wall x = -3, in y and z: 1 or 0 in red.
const CHECKS: &str = "surface checks() {
    float k = mod(floor(ycomp(P)) + floor(zcomp(P)), 2);
    Ci = color(k, 0.25, 1 - k);
    Oi = 1;
}";

/// A unit mirror sphere at z = 10 before an orthographic camera, a
/// wall x = -3 (seen edge on by the camera) to its left.
fn mirror_scene(n: usize, wall_shader: &str, right_wall: bool, depth: Option<u32>) -> String {
    let depth = depth.map_or(String::new(), |d| {
        format!("Option \"trace\" \"maxdepth\" [{d}]\n")
    });
    let right = if right_wall {
        "AttributeBegin\n  Surface \"glow\"\n  Polygon \"P\" [3 -50 -50  3 50 -50  3 50 50  3 -50 50]\nAttributeEnd\n"
    } else {
        ""
    };
    format!(
        "{depth}Format {n} {n} 1\nPixelSamples 1 1\nProjection \"orthographic\"\nScreenWindow -1.2 1.2 -1.2 1.2\nWorldBegin\n\
         AttributeBegin\n  Surface \"mirror\"\n  Translate 0 0 10\n  Sphere 1 -1 1 360\nAttributeEnd\n\
         AttributeBegin\n  Surface \"{wall_shader}\"\n  Polygon \"P\" [-3 -50 -50  -3 50 -50  -3 50 50  -3 -50 50]\nAttributeEnd\n{right}WorldEnd\n"
    )
}

/// The pixel centre (x, y) of pixel (i, j) of an n x n frame over
/// [-1.2, 1.2]^2 (y up).
fn mirror_pixel(i: usize, j: usize, n: usize) -> (f64, f64) {
    let step = 2.4 / n as f64;
    (
        -1.2 + (i as f64 + 0.5) * step,
        1.2 - (j as f64 + 0.5) * step,
    )
}

/// Where the camera ray through (x, y) meets the unit sphere at z = 10,
/// and the direction it reflects to.
fn reflected(x: f64, y: f64) -> Option<([f64; 3], [f64; 3])> {
    let r2 = x * x + y * y;
    if r2 >= 0.95 {
        return None;
    }
    let p = [x, y, 10.0 - (1.0 - r2).sqrt()];
    let n = [p[0], p[1], p[2] - 10.0];
    let d = [0.0, 0.0, 1.0];
    let k = 2.0 * (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]);
    Some((p, [d[0] - k * n[0], d[1] - k * n[1], d[2] - k * n[2]]))
}

/// A mirror sphere reflects a checked wall: at each pixel whose
/// reflected ray meets the wall away from a check's edge, the pixel is
/// that check's colour; rays that miss everything see black.
#[test]
fn a_mirror_sphere_reflects_the_wall_beside_it() {
    let n = 24;
    let text = mirror_scene(n, "checks", false, None);
    let shaders = [("mirror", MIRROR), ("checks", CHECKS)];
    for (on, image) in render_everywhere("mirror", &text, &shaders) {
        let (mut checked, mut missed) = (0, 0);
        for j in 0..n {
            for i in 0..n {
                let (x, y) = mirror_pixel(i, j, n);
                let Some((p, r)) = reflected(x, y) else {
                    continue;
                };
                let got = image.rgba[j * n + i];
                if r[0] >= -1e-3 {
                    // Away from the wall: nothing there.
                    assert!(
                        got[..3].iter().all(|c| c.abs() < 1e-6),
                        "{on}: ({i}, {j}) {got:?}"
                    );
                    missed += 1;
                    continue;
                }
                let t = (-3.0 - p[0]) / r[0];
                let (hy, hz) = (p[1] + t * r[1], p[2] + t * r[2]);
                let edge = |v: f64| (v - v.round()).abs() < 0.05;
                if edge(hy) || edge(hz) {
                    continue;
                }
                let k = (hy.floor() + hz.floor()).rem_euclid(2.0) as f32;
                let want = [k, 0.25, 1.0 - k];
                assert!(
                    (0..3).all(|c| (got[c] - want[c]).abs() < 1e-4),
                    "{on}: pixel ({i}, {j}) is {got:?}, the wall at ({hy:.3}, {hz:.3}) is {want:?}"
                );
                checked += 1;
            }
        }
        assert!(
            checked > 50 && missed > 50,
            "{on}: {checked} checked, {missed} missed"
        );
    }
}

/// Two bounces: the sphere sees a mirror wall, which sees a glowing wall
/// across. `Option "trace" "maxdepth" [1]` stops at the mirror wall (its
/// ray sees black); 2 reaches the glow.
#[test]
fn trace_recursion_stops_at_maxdepth() {
    let n = 24;
    let glow = "surface glow() { Ci = color(1, 1, 0); Oi = 1; }";
    let shaders = [("mirror", MIRROR), ("glow", glow)];
    // Left of the sphere's middle, facing the camera: its reflection
    // goes left and back toward the camera, off the mirror wall and on
    // to the glowing one, never near the sphere again.
    let (i, j) = (7, 12);
    let (x, y) = mirror_pixel(i, j, n);
    let (_, r) = reflected(x, y).unwrap();
    assert!(r[0] < 0.0 && r[2] < 0.0, "{r:?}");
    for (depth, want) in [(1, 0.0), (2, 1.0), (10, 1.0)] {
        let text = mirror_scene(n, "mirror", true, Some(depth));
        for (on, image) in render_everywhere(&format!("maxdepth_{depth}"), &text, &shaders) {
            let got = image.rgba[j * n + i];
            assert!(
                (got[0] - want).abs() < 1e-5 && (got[1] - want).abs() < 1e-5,
                "maxdepth {depth}, {on}: {got:?}"
            );
        }
    }
}

/// `indirectdiffuse` on a floor beside a glowing wall 100 high: the wall
/// fills the half of the cosine-weighted hemisphere with x < 0, so the
/// floor gets half the wall's colour (slightly less: the wall's finite
/// size), from 256 rays that shade the wall where they hit it.
#[test]
fn indirect_light_from_a_glowing_wall_is_half_its_colour() {
    let probe = "surface probe() {
        Ci = indirectdiffuse(P, faceforward(normalize(N), I), 256);
        Oi = 1;
    }";
    let glow = "surface glow() { Ci = color(1, 0.5, 0.25); Oi = 1; }";
    let text = "Format 1 1 1\nPixelSamples 1 1\nProjection \"orthographic\"\nScreenWindow 0.01 0.03 29.99 30.01\nWorldBegin\n\
                AttributeBegin\n  Surface \"probe\"\n  Polygon \"P\" [-100 -100 100  100 -100 100  100 100 100  -100 100 100]\nAttributeEnd\n\
                AttributeBegin\n  Surface \"glow\"\n  Polygon \"P\" [0 -100 0  0 100 0  0 100 100  0 -100 100]\nAttributeEnd\nWorldEnd\n";
    let shaders = [("probe", probe), ("glow", glow)];
    for (on, image) in render_everywhere("indirect", text, &shaders) {
        let got = image.rgba[0];
        for (c, wall) in [1.0f32, 0.5, 0.25].iter().enumerate() {
            let want = 0.5 * wall;
            assert!(
                got[c] <= want + 1e-3 && got[c] > want - 0.02 * wall,
                "{on}: channel {c} is {}, not {want}",
                got[c]
            );
        }
    }
}

/// `raylevel()` is 1 on what a camera-ray point's `trace` hits (0 where
/// the camera sees), and an object under `Attribute "visibility" "trace"
/// [0]` is not seen by traced rays (they go on to black).
#[test]
fn traced_hits_know_their_level_and_hidden_objects_stay_hidden() {
    let n = 24;
    let level = "surface level() { Ci = color(raylevel() + 0.5, 0, 0); Oi = 1; }";
    let shaders = [("mirror", MIRROR), ("level", level)];
    let (i, j) = (7, 12);
    let seen = mirror_scene(n, "level", false, None);
    let hidden = seen.replacen(
        "Surface \"level\"",
        "Attribute \"visibility\" \"trace\" [0]\n  Surface \"level\"",
        1,
    );
    for (name, text, want) in [("level", seen, 1.5f32), ("hidden", hidden, 0.0)] {
        for (on, image) in render_everywhere(name, &text, &shaders) {
            let got = image.rgba[j * n + i][0];
            assert!((got - want).abs() < 1e-5, "{name} {on}: {got}, not {want}");
        }
    }
}
