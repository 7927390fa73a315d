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
