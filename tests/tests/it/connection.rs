//! The connection step (compiler/src/lower/network.rs): one test per rule,
//! each a tiny RIB scene (an orthographic camera looking at a plane at
//! depth 5, 2x2 pixels, one sample) whose pixel holds the value the rule
//! decides, on both backends, and the same unspecialized (parameter
//! values and spaces read as inputs); then the scene rules shaders see
//! (shader lookup, named spaces, sides, mesh normals).

use salt_runtime::api::Backend;
use salt_runtime::rib::{self, render as rib_render};
use salt_tests::{gpu, value_bits};

/// Writes `shaders` (name, source) beside a RIB scene whose world block
/// is `world` followed by the plane, renders it, and returns pixel (0, 0)
/// (shaded at P = (-0.5, 0.5, 5)), checking the GPU gives the same.
fn pixel(test: &str, shaders: &[(&str, &str)], world: &str) -> [f32; 4] {
    pixel_with_options(test, shaders, "", world)
}

/// [`pixel`] with `options` (requests before `WorldBegin`).
fn pixel_with_options(
    test: &str,
    shaders: &[(&str, &str)],
    options: &str,
    world: &str,
) -> [f32; 4] {
    let dir = std::env::temp_dir().join(format!("salt-connection-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in shaders {
        let file = dir.join(format!("{name}.sl"));
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        std::fs::write(file, text).unwrap();
    }
    let rib_text = format!(
        "Format 2 2 1\nPixelSamples 1 1\nScreenWindow -1 1 -1 1\n{options}\nWorldBegin\n{world}\n\
         Patch \"bilinear\" \"P\" [-2 2 5  2 2 5  -2 -2 5  2 -2 5]\nWorldEnd\n"
    );
    let path = dir.join("scene.rib");
    std::fs::write(&path, &rib_text).unwrap();
    let mut sources = salt_compiler::diag::SourceMap::new();
    let (scene, d) = rib::read(&mut sources, &path.display().to_string(), &rib_text);
    assert!(!d.has_errors(), "{}", d.render(&sources));
    let cs = rib_render::compile_scene(scene, &path, sources, &Default::default())
        .unwrap_or_else(|(s, d)| panic!("{}", d.render(&s)));
    let interp = rib_render::render(&cs, Backend::Interpreter).unwrap().rgba[0];
    let native = rib_render::render(&cs, Backend::Cpu).unwrap().rgba[0];
    assert_eq!(
        native.map(value_bits),
        interp.map(value_bits),
        "{test}: CPU backend {native:?} vs interpreter {interp:?}"
    );
    if let Some(g) = gpu() {
        let on_gpu = rib_render::render(&cs, Backend::Gpu(g)).unwrap().rgba[0];
        for c in 0..4 {
            assert!(
                (on_gpu[c] - interp[c]).abs() <= 1e-5 * interp[c].abs().max(1.0),
                "{test}: GPU {on_gpu:?} vs interpreter {interp:?}"
            );
        }
    }
    // Unspecialized (parameter values and spaces read as inputs, -O0),
    // every rule gives the same pixel.
    let mut off = rib_render::SceneOptions {
        specialize: false,
        ..Default::default()
    };
    off.compile.lower.opt_level = salt_compiler::ir::opt::OptLevel::O0;
    let mut sources = salt_compiler::diag::SourceMap::new();
    let (scene, _) = rib::read(&mut sources, &path.display().to_string(), &rib_text);
    let cs = rib_render::compile_scene(scene, &path, sources, &off)
        .unwrap_or_else(|(s, d)| panic!("{}", d.render(&s)));
    let mut backends = vec![("interpreter", Backend::Interpreter), ("cpu", Backend::Cpu)];
    backends.extend(gpu().map(|g| ("gpu", Backend::Gpu(g))));
    for (label, backend) in backends {
        let unspecialized = rib_render::render(&cs, backend).unwrap().rgba[0];
        for c in 0..4 {
            assert!(
                (unspecialized[c] - interp[c]).abs() <= 1e-5 * interp[c].abs().max(1.0),
                "{test}: unspecialized on the {label} {unspecialized:?} vs specialized {interp:?}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).ok();
    interp
}

fn close(got: [f32; 4], want: [f32; 4]) {
    for c in 0..4 {
        assert!(
            (got[c] - want[c]).abs() < 1e-5,
            "got {got:?}, want {want:?}"
        );
    }
}

#[test]
fn displacement_output_is_the_surface_input() {
    let lift = "displacement lift() { P += vector(0, 0, -0.25); N = normal(0, 3, 0); }";
    let show = "surface show() { Ci = color(zcomp(P), ycomp(normalize(N)), xcomp(P)); }";
    let got = pixel(
        "disp",
        &[("lift", lift), ("show", show)],
        "Displacement \"lift\"\nSurface \"show\"",
    );
    close(got, [4.75, 1.0, -0.5, 1.0]);
}

#[test]
fn a_float_value_promotes_to_a_color_parameter() {
    let tint = "surface tint(color c = 0) { Ci = c; }";
    let got = pixel(
        "promote",
        &[("tint", tint)],
        "Surface \"tint\" \"float c\" [0.25]",
    );
    close(got, [0.25, 0.25, 0.25, 1.0]);
}

#[test]
fn missing_parameters_keep_defaults_and_oi_starts_as_os() {
    let half = "surface half(float k = 0.5; color c = color(0.1, 0.2, 0.3)) { Ci = c * k; }";
    let got = pixel(
        "defaults",
        &[("half", half)],
        "Opacity [0.5 0.5 0.5]\nColor [1 0 0]\nSurface \"half\"",
    );
    close(got, [0.05, 0.1, 0.15, 0.5]);
}

#[test]
fn cs_and_os_come_from_color_and_opacity() {
    let cs = "surface cs() { Ci = Cs; Oi = Os; }";
    let got = pixel(
        "csos",
        &[("cs", cs)],
        "Color [0.2 0.4 0.6]\nOpacity [0.25 0.25 0.25]\nSurface \"cs\"",
    );
    close(got, [0.2, 0.4, 0.6, 0.25]);
}

#[test]
fn lights_are_summed_in_illuminance_and_ambient_lights_only_in_ambient() {
    let sum = "surface sum() { Ci = ambient() * 100; illuminance(P) { Ci += Cl; } }";
    let got = pixel(
        "lights",
        &[("sum", sum)],
        "LightSource \"ambientlight\" 1 \"intensity\" [0.01]\n\
         LightSource \"distantlight\" 2 \"intensity\" [0.3]\n\
         LightSource \"distantlight\" 3 \"intensity\" [0.4]\nSurface \"sum\"",
    );
    close(got, [1.7, 1.7, 1.7, 1.0]);
}

#[test]
fn illuminance_sees_l_from_the_surface_to_the_light() {
    let dir = "surface dir() { illuminance(P) { Ci = color normalize(L); } }";
    let got = pixel(
        "ldir",
        &[("dir", dir)],
        "LightSource \"pointlight\" 1 \"from\" [-0.5 0.5 1]\nSurface \"dir\"",
    );
    close(got, [0.0, 0.0, -1.0, 1.0]);
}

#[test]
fn a_point_outside_the_illuminate_cone_gets_no_light() {
    let sum = "surface sum() { Ci = 0.5; illuminance(P) { Ci += Cl; } }";
    let got = pixel(
        "cone",
        &[("sum", sum)],
        "LightSource \"spotlight\" 1 \"from\" [0 0 0] \"to\" [10 0 1] \"coneangle\" [0.2]\n\
         Surface \"sum\"",
    );
    close(got, [0.5, 0.5, 0.5, 1.0]);
}

#[test]
fn a_light_sits_at_its_shader_space_origin_and_its_points_are_in_that_space() {
    let at = "light at(point from = point \"shader\" (0, 0, 0)) { \
              illuminate(P) { Cl = color(P) + 10 * color(from); } }";
    let show = "surface show() { illuminance(P) { Ci = Cl; } }";
    let got = pixel(
        "lightspace",
        &[("at", at), ("show", show)],
        "TransformBegin\nTranslate 1 2 3\nLightSource \"at\" 1 \"from\" [0 0 1]\nTransformEnd\n\
         Surface \"show\"",
    );
    // P = (1, 2, 3); from = (0, 0, 1) in the light's space = (1, 2, 4).
    close(got, [11.0, 22.0, 43.0, 1.0]);
}

#[test]
fn the_surface_shader_space_is_the_object_space() {
    let local = "surface local() { Ci = color transform(\"shader\", P); }";
    let got = pixel(
        "shaderspace",
        &[("local", local)],
        "Translate 0 0 1\nSurface \"local\"",
    );
    // The plane is at depth 5 in its own space and 6 in the camera's; the
    // ray through pixel (0, 0) meets it at (-0.5, 0.5).
    close(got, [-0.5, 0.5, 5.0, 1.0]);
}

#[test]
fn the_atmosphere_takes_the_surface_outputs() {
    let white = "surface white() { Ci = 0.8; Oi = 0.5; }";
    let halve = "volume halve() { Ci *= 0.5; Oi *= 2; }";
    let got = pixel(
        "atmosphere",
        &[("white", white), ("halve", halve)],
        "Surface \"white\"\nAtmosphere \"halve\"",
    );
    close(got, [0.4, 0.4, 0.4, 1.0]);
}

#[test]
fn the_atmosphere_sees_oi_as_os_when_the_surface_leaves_it() {
    let plain = "surface plain() { Ci = 0.8; }";
    let halve = "volume halve() { Ci *= 0.5; Oi *= 2; }";
    let got = pixel(
        "oi_default",
        &[("plain", plain), ("halve", halve)],
        "Opacity [0.25 0.25 0.25]\nSurface \"plain\"\nAtmosphere \"halve\"",
    );
    close(got, [0.4, 0.4, 0.4, 0.5]);
}

#[test]
fn an_object_without_a_surface_gets_defaultsurface() {
    // defaultsurface: Cs * (Ka + Kd * facing), facing = 1 head on.
    let got = pixel("default", &[], "Color [0.5 0.5 0.5]");
    close(got, [0.5, 0.5, 0.5, 1.0]);
}

#[test]
fn message_passing_reads_the_other_shaders_parameters() {
    let dent = "displacement dent(float amount = 0.3) { P += amount * normalize(N); }";
    let probe = "light probe(float tag = 0) { \
                 float k = -1; surface(\"Kd\", k); \
                 illuminate(P) { Cl = k; } }";
    let surf = "surface surf(float Kd = 0.25) { \
                float a = -1, missing = 7, t; \
                float found = displacement(\"amount\", a) + displacement(\"nothing\", missing); \
                color fromlights = 0, tags = 0; \
                illuminance(P) { \
                  fromlights += Cl; \
                  if (lightsource(\"tag\", t) == 1) tags += t; } \
                Ci = color(a + 10 * found + 100 * missing, comp(fromlights, 0), comp(tags, 0)); }";
    let got = pixel(
        "messages",
        &[("dent", dent), ("probe", probe), ("surf", surf)],
        "LightSource \"probe\" 1 \"tag\" [2]\nLightSource \"probe\" 2 \"tag\" [5]\n\
         LightSource \"distantlight\" 3 \"intensity\" [0]\n\
         Displacement \"dent\" \"amount\" [0.5]\nSurface \"surf\"",
    );
    // displacement("amount") = 0.5 found (1), "nothing" absent (0, and
    // `missing` stays 7); each probe light read the surface's Kd (0.25);
    // only the two probes have a tag (2 + 5).
    close(got, [0.5 + 10.0 + 700.0, 0.5, 7.0, 1.0]);
}

#[test]
fn the_atmosphere_reads_surface_parameters_and_specular_skips_nonspecular_lights() {
    let shiny = "surface shiny(float Kd = 0.75) { \
                 normal Nf = faceforward(normalize(N), I); \
                 Ci = specular(Nf, -normalize(I), 0.1); }";
    let tell = "volume tell() { float k = 0; surface(\"Kd\", k); Ci += color(0, 0, k); }";
    let lights = "LightSource \"distantlight\" 1 \"from\" [0 0 0] \"to\" [0 0 1]";
    let lit = pixel(
        "specular",
        &[("shiny", shiny), ("tell", tell)],
        &format!("{lights}\nSurface \"shiny\"\nAtmosphere \"tell\""),
    );
    // Head-on light and viewer: the highlight is Cl = 1.
    close(lit, [1.0, 1.0, 1.75, 1.0]);
    let gobo = "light quiet(float __nonspecular = 1) { solar(vector(0, 0, 1), 0) { Cl = 1; } }";
    let unlit = pixel(
        "nonspecular",
        &[("shiny", shiny), ("tell", tell), ("quiet", gobo)],
        "LightSource \"quiet\" 1\nSurface \"shiny\"\nAtmosphere \"tell\"",
    );
    close(unlit, [0.0, 0.0, 0.75, 1.0]);
}

#[test]
fn shaders_are_found_in_the_searchpath() {
    let tint = "surface tint(color c = 0.5) { Ci = c; }";
    let got = pixel(
        "searchpath",
        &[("lib/shaders/tint", tint)],
        "Option \"searchpath\" \"shader\" [\"nowhere:lib/shaders:&\"]\nSurface \"tint\"",
    );
    close(got, [0.5, 0.5, 0.5, 1.0]);
}

#[test]
fn coordinate_systems_are_named_spaces() {
    let lamp = "surface lamp() { Ci = color transform(\"lamp\", P); }";
    let got = pixel(
        "coordsys",
        &[("lamp", lamp)],
        "TransformBegin\nTranslate 0 0 2\nCoordinateSystem \"lamp\"\nTransformEnd\nSurface \"lamp\"",
    );
    close(got, [-0.5, 0.5, 3.0, 1.0]);
}

#[test]
fn one_sided_surfaces_hide_their_back() {
    let white = "surface white() { Ci = 1; }";
    let front = pixel("front", &[("white", white)], "Sides 1\nSurface \"white\"");
    close(front, [1.0, 1.0, 1.0, 1.0]);
    let back = pixel(
        "back",
        &[("white", white)],
        "Sides 1\nReverseOrientation\nSurface \"white\"",
    );
    close(back, [0.0; 4]);
    let both = pixel(
        "both",
        &[("white", white)],
        "ReverseOrientation\nSurface \"white\"",
    );
    close(both, [1.0, 1.0, 1.0, 1.0]);
}

#[test]
fn mesh_normals_interpolate_and_ng_stays_geometric() {
    let show = "surface show() { Ci = color normalize(N) + 10 * color normalize(Ng); }";
    let got = pixel(
        "meshn",
        &[("show", show)],
        "AttributeBegin\nSurface \"show\"\n\
         PointsPolygons [3] [0 1 2] \"P\" [-2 2 4  2 2 4  -2 -2 4] \"N\" [0 1 0  0 1 0  1 0 0]\n\
         AttributeEnd",
    );
    // Pixel (0, 0) at (-0.5, 0.5): barycentric weights 0.25, 0.375, 0.375
    // of the corners' normals; Ng faces the camera.
    let n = [0.375f32, 0.625, 0.0];
    let len = (n[0] * n[0] + n[1] * n[1]).sqrt();
    close(got, [n[0] / len, n[1] / len, -10.0, 1.0]);
}

/// A shader's "shader" space is the coordinate system current at its
/// request (RISpec), not the object's: `Surface` before a `Translate`
/// keeps the shader's space where it was while the object moves.
#[test]
fn shader_space_is_the_one_current_at_the_request() {
    let spaces = "surface spaces() { Ci = color(transform(\"shader\", P)) - color(transform(\"object\", P)); }";
    let got = pixel(
        "shaderspace",
        &[("spaces", spaces)],
        "Surface \"spaces\"\nTranslate 1 0 0",
    );
    close(got, [1.0, 0.0, 0.0, 1.0]);
    let light = "light lamp() { solar() { Cl = color(transform(\"shader\", point 0)); } }";
    let show = "surface show() { Ci = 0; illuminance(P) { Ci += Cl; } }";
    let got = pixel(
        "lightspace",
        &[("lamp", light), ("show", show)],
        "TransformBegin\nTranslate 0 0 2\nLightSource \"lamp\" 1\nTransformEnd\nSurface \"show\"\nTranslate 1 0 0",
    );
    close(got, [0.0, 0.0, -2.0, 1.0]);
}

/// option() and attribute() answer from the RIB: user options and
/// attributes, the identifier, the shading rate, the crop window.
#[test]
fn queries_answer_from_the_scene() {
    let ask = r#"surface ask() {
        float quality = 0, weight = 0, rate = 0, crop[4];
        string name = "";
        option("user:quality", quality);
        attribute("user:weight", weight);
        attribute("ShadingRate", rate);
        attribute("identifier:name", name);
        option("CropWindow", crop);
        Ci = color(quality + weight, rate + crop[1], name == "ball" ? 1 : 0);
    }"#;
    let got = pixel(
        "queries",
        &[("ask", ask)],
        "Option \"user\" \"float quality\" [3]\nAttribute \"user\" \"float weight\" [0.5]\n\
         Attribute \"identifier\" \"name\" \"ball\"\nShadingRate 4\nSurface \"ask\"",
    );
    close(got, [3.5, 5.0, 1.0, 1.0]);
}

/// An imager that finds the frame's corners from option("Format"): P is
/// the pixel's raster position, so the first pixel's centre over the
/// resolution is (0.25, 0.25) in the 2x2 frame.
#[test]
fn an_imager_reads_the_format() {
    let corners = r#"imager corners() {
        uniform float res[3];
        option("Format", res);
        Ci = color(xcomp(P) / res[0], ycomp(P) / res[1], res[2]);
        Oi = 1;
    }"#;
    let got = pixel_with_options("format", &[("corners", corners)], "Imager \"corners\"", "");
    close(got, [0.25, 0.25, 1.0, 1.0]);
}

/// textureinfo() looks at the image file through the scene's texture
/// search: its resolution and channels, 1; a missing file, 0.
#[test]
fn textureinfo_reads_the_file() {
    let dir = std::env::temp_dir().join(format!("salt-connection-texinfo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    image::RgbImage::new(6, 4)
        .save(dir.join("tex.png"))
        .unwrap();
    let ask = r#"surface ask() {
        float res[2], channels = 0, missing[2] = { 7, 7 };
        string kind = "";
        float found = textureinfo("tex.png", "resolution", res)
                    * textureinfo("tex.png", "channels", channels)
                    * textureinfo("tex.png", "type", kind);
        float none = textureinfo("nope.png", "resolution", missing);
        Ci = color(res[0] * 10 + res[1], channels, found + none + missing[0]
                   + (kind == "texture" ? 100 : 0));
    }"#;
    let got = pixel("texinfo", &[("ask", ask)], "Surface \"ask\"");
    close(got, [64.0, 3.0, 108.0, 1.0]);
}

/// Varying Cs on a mesh interpolates to the shading point (here a quad
/// in front of the plane: bilinear in its corners' colours), on both
/// backends; a patch mesh's varying Cs does the same across each patch.
#[test]
fn vertex_colours_interpolate_to_the_shading_point() {
    let show = "surface show() { Ci = Cs; }";
    let got = pixel(
        "vertexcs",
        &[("show", show)],
        "Surface \"show\"\nPolygon \"P\" [-2 2 4  2 2 4  2 -2 4  -2 -2 4] \"Cs\" [1 0 0  0 1 0  0 0 1  0 0 0]",
    );
    close(got, [0.390625, 0.234375, 0.140625, 1.0]);
    let got = pixel(
        "patchcs",
        &[("show", show)],
        "Surface \"show\"\nPatchMesh \"bilinear\" 2 \"nonperiodic\" 2 \"nonperiodic\" \"P\" [-2 2 4  2 2 4  -2 -2 4  2 -2 4] \"Cs\" [1 0 0  0 1 0  0 0 0  0 0 1]",
    );
    close(got, [0.390625, 0.234375, 0.140625, 1.0]);
}

/// TextureCoordinates maps a patch's default s, t (bilinear in the four
/// corners' values), derivatives included.
#[test]
fn texture_coordinates_map_the_default_st() {
    let show = "surface show() { Ci = color(s, t, Du(s) + Dv(t) * 10); }";
    let got = pixel(
        "texcoords",
        &[("show", show)],
        "Surface \"show\"\nTextureCoordinates 0 0 2 0 0 2 2 2",
    );
    close(got, [0.75, 0.75, 22.0, 1.0]);
}

/// A diced patch mesh reports RISpec's parameterization: (u, v) from 0 to
/// 1 over the whole mesh (two bezier patches side by side here), and
/// dPdu, dPdv along them, not along the facet hit.
#[test]
fn a_patch_mesh_has_its_own_parameters() {
    let mut p = String::new();
    for j in 0..4 {
        for i in 0..7 {
            p.push_str(&format!(
                "{} {} 4  ",
                -2.0 + 4.0 * i as f64 / 6.0,
                2.0 - 4.0 * j as f64 / 3.0
            ));
        }
    }
    let show = "surface show() { Ci = color(u, v, xcomp(dPdu) + ycomp(dPdv) * 10); }";
    let got = pixel(
        "patchuv",
        &[("show", show)],
        &format!("Surface \"show\"\nPatchMesh \"bicubic\" 7 \"nonperiodic\" 4 \"nonperiodic\" \"P\" [{p}]"),
    );
    for (c, want) in [0.375, 0.375, 4.0 - 40.0].into_iter().enumerate() {
        assert!((got[c] - want).abs() < 1e-4, "{got:?}");
    }
}

/// The -O2 kernel of the one object of the [`pixel`] scene with `world`.
fn object_kernel_ops(test: &str, shaders: &[(&str, &str)], world: &str) -> usize {
    let dir = std::env::temp_dir().join(format!("salt-connection-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in shaders {
        std::fs::write(dir.join(format!("{name}.sl")), text).unwrap();
    }
    let rib_text = format!(
        "Format 2 2 1\nWorldBegin\n{world}\nPatch \"bilinear\" \"P\" [-2 2 5  2 2 5  -2 -2 5  2 -2 5]\nWorldEnd\n"
    );
    let path = dir.join("scene.rib");
    let mut sources = salt_compiler::diag::SourceMap::new();
    let (scene, d) = rib::read(&mut sources, &path.display().to_string(), &rib_text);
    assert!(!d.has_errors(), "{}", d.render(&sources));
    let cs = rib_render::compile_scene(scene, &path, sources, &Default::default())
        .unwrap_or_else(|(s, d)| panic!("{}", d.render(&s)));
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(cs.kernels.len(), 1);
    let outputs: Vec<&str> = cs.kernels[0]
        .outputs()
        .iter()
        .map(|o| o.name.as_str())
        .collect();
    assert_eq!(outputs, ["Ci", "Oi"], "{test}");
    salt_compiler::ir::opt::Size::of(&cs.kernels[0]).ops
}

/// An object's kernel outputs `Ci` and `Oi` only, so what only an output
/// parameter no other segment reads needs is dead code at -O2; read by
/// the atmosphere (`surface("extra", v)`), it stays.
#[test]
fn output_parameters_no_segment_reads_are_dead_code() {
    let with_output = "surface tagged(output varying float extra = 0) { \
                       extra = noise(P * 7) + noise(P * 13); Ci = Cs; }";
    let without = "surface tagged() { Ci = Cs; }";
    let reader = "volume reader() { float e = 0; surface(\"extra\", e); Ci += e; }";
    let keep_none = "volume reader() { Ci += 0.5; }";
    let dead = object_kernel_ops(
        "dead-output",
        &[("tagged", with_output)],
        "Surface \"tagged\"",
    );
    let plain = object_kernel_ops("no-output", &[("tagged", without)], "Surface \"tagged\"");
    assert_eq!(dead, plain, "the unread output's noise is gone");
    let read = object_kernel_ops(
        "read-output",
        &[("tagged", with_output), ("reader", reader)],
        "Atmosphere \"reader\"\nSurface \"tagged\"",
    );
    let unread = object_kernel_ops(
        "unread-output",
        &[("tagged", with_output), ("reader", keep_none)],
        "Atmosphere \"reader\"\nSurface \"tagged\"",
    );
    assert!(
        read > unread + 20,
        "the atmosphere reads it: {read} vs {unread} ops"
    );
    let got = pixel(
        "read-output-pixel",
        &[("tagged", with_output), ("reader", reader)],
        "Atmosphere \"reader\"\nSurface \"tagged\"",
    );
    assert!(got[0] != 1.0, "the atmosphere added the noise: {got:?}");
}
