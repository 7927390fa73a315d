//! The RIB reader (`salt_runtime::rib`): a scene with the requests classic
//! shader collections use (`tests/rib/scene.rib`), and bad scenes that
//! must give a diagnostic at the right line and column.

use salt_compiler::diag::{Severity, SourceMap};
use salt_compiler::ParamValue;
use salt_runtime::rib::{self, Geometry, Projection};

fn read(text: &str) -> (rib::RibScene, SourceMap, salt_compiler::diag::Diagnostics) {
    let mut sources = SourceMap::new();
    let (scene, diags) = rib::read(&mut sources, "t.rib", text);
    (scene, sources, diags)
}

fn param<'a>(p: &'a [(String, ParamValue)], name: &str) -> &'a ParamValue {
    &p.iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no {name}"))
        .1
}

#[test]
fn reads_the_classic_requests() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/rib/scene.rib")).unwrap();
    let (s, sources, diags) = read(&text);
    assert!(!diags.has_errors(), "{}", diags.render(&sources));
    assert_eq!((s.width, s.height), (320, 240));
    assert_eq!(s.projection, Projection::Perspective { fov: 40.0 });
    assert_eq!(s.screen_window, Some([-1.333, 1.333, -1.0, 1.0]));
    assert_eq!(
        (s.clipping, s.pixel_samples, s.exposure),
        ((0.1, 100.0), (2.0, 2.0), (1.0, 2.2))
    );
    assert_eq!(s.display.as_deref(), Some("scene.tif"));
    assert_eq!(s.shader_paths, ["shaders"]);
    // Lights, their handles and parameters.
    assert_eq!(s.lights.len(), 2);
    assert_eq!(s.lights[0].shader.name, "ambientlight");
    assert_eq!(
        *param(&s.lights[0].shader.params, "intensity"),
        ParamValue::Float(0.1)
    );
    assert_eq!(s.lights[1].handle, "2");
    assert_eq!(
        *param(&s.lights[1].shader.params, "from"),
        ParamValue::Triple([0.0, 0.0, -1.0])
    );
    // Objects with their attributes.
    assert_eq!(s.objects.len(), 5);
    let sphere = &s.objects[0];
    assert!(matches!(sphere.geometry, Geometry::Sphere { radius, .. } if radius == 1.0));
    let wood = sphere.attributes.surface.as_ref().unwrap();
    assert_eq!(wood.name, "wood");
    assert_eq!(
        *param(&wood.params, "ringscale"),
        ParamValue::Float(12.0),
        "Declare'd type"
    );
    assert_eq!(
        *param(&wood.params, "Kd"),
        ParamValue::Float(0.7),
        "inline type"
    );
    assert_eq!(
        *param(&wood.params, "lightwood"),
        ParamValue::Triple([0.6, 0.3, 0.1])
    );
    assert_eq!(sphere.attributes.color, [1.0, 0.5, 0.2]);
    assert_eq!(sphere.attributes.lights, [0, 1]);
    // The sphere's pole (object z) lands 1 unit from its centre at z = 5.
    let m = sphere.to_camera;
    let pole = [m[8] + m[12], m[9] + m[13], m[10] + m[14]];
    assert!(
        (pole[0]).abs() < 1e-12
            && (pole[1].abs() - 1.0).abs() < 1e-12
            && (pole[2] - 5.0).abs() < 1e-12,
        "{pole:?}"
    );
    let poly = &s.objects[1];
    assert_eq!(
        poly.attributes.lights,
        [0],
        "Illuminate 2 0 turned the second light off"
    );
    assert_eq!(poly.attributes.opacity, [0.5; 3]);
    assert!(!poly.attributes.two_sided && poly.attributes.reversed);
    assert_eq!(
        poly.attributes.displacement.as_ref().unwrap().name,
        "dented"
    );
    assert!(
        matches!(&poly.geometry, Geometry::Mesh { faces, st: Some(st), .. } if faces.len() == 1 && st.len() == 4)
    );
    // The attribute block restored the color and lights.
    let disk = &s.objects[2];
    assert!(matches!(disk.geometry, Geometry::Disk { .. }));
    assert_eq!(disk.attributes.color, [1.0; 3]);
    assert_eq!(
        (disk.to_camera[12], disk.to_camera[14]),
        (-2.0, 5.0),
        "instanced under its transform"
    );
    assert!(matches!(&s.objects[3].geometry, Geometry::Mesh { faces, .. } if faces.len() == 2));
    assert!(matches!(s.objects[4].geometry, Geometry::Patch { .. }));
    assert_eq!(s.imager.as_ref().unwrap().name, "background");
    assert!(s.spaces.contains_key("worldspace") && s.spaces.contains_key("world"));
    // Ignored requests are reported once each, as warnings.
    let warnings: Vec<String> = diags
        .list
        .iter()
        .filter(|d| d.severity == Severity::Warning)
        .map(|d| d.message.clone())
        .collect();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings.iter().any(|w| w.contains("`Frobnicate`")));
    // ShadingRate is kept, for attribute("ShadingRate").
    assert!(s.objects.iter().all(|o| o.attributes.shading_rate == 1.0));
}

/// (RIB text, line, column, message start) of the first error.
#[test]
fn bad_scenes_are_diagnosed_at_line_and_column() {
    let cases: &[(&str, usize, usize, &str)] = &[
        (
            "WorldBegin\nAttributeBegin\nSphere 1 -1 1 360\nWorldEnd\n",
            4,
            1,
            "WorldEnd closes a AttributeBegin",
        ),
        (
            "WorldBegin\nAttributeEnd\nWorldEnd\n",
            2,
            1,
            "AttributeEnd closes a WorldBegin",
        ),
        (
            "AttributeEnd\n",
            1,
            1,
            "AttributeEnd without AttributeBegin",
        ),
        (
            "WorldBegin\n  AttributeBegin\n",
            2,
            3,
            "AttributeBegin is never closed",
        ),
        (
            "Surface \"plastic\" \"float Kd\" \"red\"\n",
            1,
            30,
            "parameter \"Kd\" is a float, not a string",
        ),
        (
            "Surface \"plastic\" \"Kd\" [0.5\n",
            1,
            24,
            "the file ends inside this array",
        ),
        ("Display \"out.tif\n", 1, 9, "unterminated string"),
        (
            "Format 100000 100000 1\n",
            1,
            1,
            "Format 100000 x 100000 is out of range",
        ),
        ("Translate 1 2\n", 1, 1, "`Translate` takes 3 numbers"),
        (
            "WorldBegin\nObjectInstance 3\nWorldEnd\n",
            2,
            1,
            "no object \"3\" was defined",
        ),
        ("Illuminate 4 1\n", 1, 1, "no light with handle 4"),
        (
            "Projection \"fisheye\"\n",
            1,
            12,
            "unknown projection \"fisheye\"",
        ),
        ("Sphere 1 -1 1 360 } \n", 1, 19, "unexpected `}` in RIB"),
        (
            "WorldBegin\nPointsGeneralPolygons [1e12] [3] [0 1 2] \"P\" [0 0 0 1 0 0 0 1 0]\n",
            2,
            1,
            "`PointsGeneralPolygons`: loop counts must be whole numbers from 0 to 10^9",
        ),
        (
            "WorldBegin\nPointsGeneralPolygons [2] [3] [0 1 2] \"P\" [0 0 0 1 0 0 0 1 0]\n",
            2,
            1,
            "`PointsGeneralPolygons`: the loop counts add up to 2, but 1 vertex counts are given",
        ),
        (
            "WorldBegin\nPointsPolygons [4] [0 1 2] \"P\" [0 0 0 1 0 0 0 1 0]\n",
            2,
            1,
            "`PointsPolygons`: the vertex counts add up to 4, but 3 vertex indices are given",
        ),
        (
            "WorldBegin\nPointsPolygons [-3] [0 1 2] \"P\" [0 0 0 1 0 0 0 1 0]\n",
            2,
            1,
            "`PointsPolygons`: vertex counts must be whole numbers",
        ),
        (
            "WorldBegin\nPointsPolygons [3] [0 1 7] \"P\" [0 0 0 1 0 0 0 1 0]\n",
            2,
            1,
            "`PointsPolygons`: vertex index 7 is not one of \"P\"'s 3 points",
        ),
    ];
    for (text, line, col, msg) in cases {
        let (_, sources, diags) = read(text);
        assert_first_error(text, &sources, &diags, (*line, *col), msg);
    }
}

/// The first error of `diags` starts with `msg` and is at `at`.
fn assert_first_error(
    text: &str,
    sources: &SourceMap,
    diags: &salt_compiler::diag::Diagnostics,
    at: (usize, usize),
    msg: &str,
) {
    let d = diags
        .list
        .iter()
        .find(|d| d.severity == Severity::Error)
        .unwrap_or_else(|| panic!("no error for {text:?}"));
    assert!(d.message.starts_with(msg), "{text:?}: {}", d.message);
    assert_eq!(sources.line_col(d.span), at, "{text:?}: {}", d.message);
}

/// Shaders a scene names are found and bound when it is compiled; what
/// does not fit is an error at the RIB request (line, column, message
/// start).
#[test]
fn bad_shader_bindings_are_diagnosed_at_the_request() {
    let cases: &[(&str, usize, usize, &str)] = &[
        ("Surface \"nosuch\"\n", 3, 9, "cannot find shader `nosuch`"),
        (
            "Surface \"plastic\" \"color Kd\" [1 0 0]\n",
            3,
            9,
            "the value given for `Kd` (3 numbers [1 0 0]) does not fit its type float",
        ),
        (
            "Surface \"plastic\" \"Kz\" [1]\n",
            3,
            9,
            "`Kz` is not a parameter of shader `plastic`",
        ),
        (
            "Surface \"matte\" \"string Kd\" \"x\"\n",
            3,
            9,
            "parameter `Kd` is a float, but the value given is the string \"x\"",
        ),
        (
            "Surface \"pointlight\"\n",
            3,
            9,
            "`pointlight` is a light shader, but it is bound as the surface",
        ),
        (
            "Displacement \"plastic\"\n",
            3,
            14,
            "`plastic` is a surface shader, but it is bound as the displacement",
        ),
        ("Imager \"nosuch\"\n", 3, 8, "cannot find shader `nosuch`"),
        (
            "Imager \"plastic\"\n",
            3,
            8,
            "`plastic` is a surface shader, but it is bound as the imager",
        ),
        (
            "LightSource \"fog\" 1\n",
            3,
            13,
            "`fog` is a volume shader, but it is bound as the light source",
        ),
    ];
    for (bind, line, col, msg) in cases {
        let text = format!(
            "WorldBegin\nLightSource \"distantlight\" 9\n{bind}Sphere 1 -1 1 360\nWorldEnd\n"
        );
        let (scene, sources, diags) = read(&text);
        assert!(!diags.has_errors(), "{}", diags.render(&sources));
        let err = match salt_runtime::rib::render::compile_scene(
            scene,
            std::path::Path::new("t.rib"),
            sources,
            &Default::default(),
        ) {
            Ok(_) => panic!("{text:?} compiled"),
            Err(e) => e,
        };
        let (sources, diags) = err;
        assert_first_error(&text, &sources, &diags, (*line, *col), msg);
    }
}

/// `PointsGeneralPolygons` keeps each polygon's outer loop and skips the
/// indices of its holes.
#[test]
fn general_polygons_skip_their_holes() {
    let text = "WorldBegin\nPointsGeneralPolygons [2 1] [4 4 3] [0 1 2 3  4 5 6 7  8 9 10] \"P\" [\
                0 0 0  4 0 0  4 4 0  0 4 0  1 1 0  3 1 0  3 3 0  1 3 0  5 0 0  6 0 0  5 1 0]\nWorldEnd\n";
    let (s, sources, diags) = read(text);
    assert!(!diags.has_errors(), "{}", diags.render(&sources));
    match &s.objects[0].geometry {
        Geometry::Mesh { faces, p, .. } => {
            assert_eq!(faces, &vec![vec![0, 1, 2, 3], vec![8, 9, 10]]);
            assert_eq!(p.len(), 11);
        }
        g => panic!("{g:?}"),
    }
}

/// Every request Salt reads, with every argument shape (none, a number,
/// a string, an array, many numbers, mixed strings and arrays, an empty
/// array), inside and outside the world block: the reader reports errors,
/// never panics.
#[test]
fn every_request_survives_every_argument_shape() {
    const REQUESTS: &[&str] = &[
        "AreaLightSource",
        "Atmosphere",
        "AttributeBegin",
        "AttributeEnd",
        "Clipping",
        "Color",
        "ConcatTransform",
        "Cone",
        "CoordinateSystem",
        "Cylinder",
        "Declare",
        "Disk",
        "Displacement",
        "Display",
        "Exposure",
        "Format",
        "FrameBegin",
        "FrameEnd",
        "Hyperboloid",
        "Identity",
        "Illuminate",
        "Imager",
        "LightSource",
        "ObjectBegin",
        "ObjectEnd",
        "ObjectInstance",
        "Opacity",
        "Option",
        "Orientation",
        "Patch",
        "PixelSamples",
        "PointsGeneralPolygons",
        "PointsPolygons",
        "Polygon",
        "Projection",
        "ReverseOrientation",
        "Rotate",
        "Scale",
        "ScreenWindow",
        "Sides",
        "Sphere",
        "Surface",
        "Torus",
        "Transform",
        "TransformBegin",
        "TransformEnd",
        "Translate",
        "WorldBegin",
        "WorldEnd",
        "version",
        "ShadingRate",
        "Attribute",
        "CropWindow",
        "FrameAspectRatio",
        "Shutter",
        "PatchMesh",
        "NuPatch",
        "ReadArchive",
        "Points",
        "Curves",
    ];
    const SHAPES: &[&str] = &[
        "",
        "1",
        "\"a\"",
        "[1 -1 1 360]",
        "1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17",
        "\"P\" [0 0 0 1 0 0 0 1 0]",
        "[]",
        "\"float Kd\" [0.5] \"uniform string x\" [\"y\"] 3",
        "[\"a\" 1] [2 3]",
        "-1 -1 -1 -1",
        "1e308 1e308 1e308",
        "[3] [0 1 2] \"P\" [0 0 0]",
        "[1] [4] [0 1 2 3] \"P\" []",
    ];
    let mut n = 0;
    for r in REQUESTS {
        for shape in SHAPES {
            for world in [false, true] {
                let text = if world {
                    format!("WorldBegin\n{r} {shape}\nWorldEnd\n")
                } else {
                    format!("{r} {shape}\n")
                };
                let mut sources = SourceMap::new();
                let _ = salt_runtime::rib::read(&mut sources, "fuzz.rib", &text);
                n += 1;
            }
        }
    }
    assert_eq!(n, REQUESTS.len() * SHAPES.len() * 2);
}

/// Instances of instances multiply: 30 levels would make 2^30 spheres.
/// The reader stops at its primitive limit, with an error at the
/// instance that crosses it, at once.
#[test]
fn an_instance_bomb_stops_at_the_primitive_limit() {
    let mut text = String::from("ObjectBegin \"o0\"\nSphere 1 -1 1 360\nObjectEnd\n");
    for k in 1..=30 {
        let p = k - 1;
        text.push_str(&format!(
            "ObjectBegin \"o{k}\"\nObjectInstance \"o{p}\"\nObjectInstance \"o{p}\"\nObjectEnd\n"
        ));
    }
    text.push_str("WorldBegin\nObjectInstance \"o30\"\nWorldEnd\n");
    let start = std::time::Instant::now();
    let (scene, sources, diags) = read(&text);
    assert!(start.elapsed().as_secs() < 10);
    let e = diags
        .list
        .iter()
        .find(|d| d.severity == Severity::Error)
        .expect("an error");
    assert!(
        e.message
            .contains(&format!("more than {} primitives", rib::MAX_PRIMITIVES)),
        "{}",
        diags.render(&sources)
    );
    assert!(scene.objects.len() <= rib::MAX_PRIMITIVES);
    // Under the limit: 15 levels hold 2^16 - 1 = 65,535 primitives in
    // definitions, and the world's instance adds 2^15 = 32,768 spheres.
    let mut text = String::from("ObjectBegin \"o0\"\nSphere 1 -1 1 360\nObjectEnd\n");
    for k in 1..=15 {
        let p = k - 1;
        text.push_str(&format!(
            "ObjectBegin \"o{k}\"\nObjectInstance \"o{p}\"\nObjectInstance \"o{p}\"\nObjectEnd\n"
        ));
    }
    text.push_str("WorldBegin\nObjectInstance \"o15\"\nWorldEnd\n");
    let (scene, _, diags) = read(&text);
    assert!(!diags.has_errors());
    assert_eq!(scene.objects.len(), 1 << 15);
}

/// Plain primitives count toward the same limit: the one past it is an
/// error at its request, and it and the rest are left out.
#[test]
fn primitives_past_the_limit_are_an_error_at_the_first_one_left_out() {
    let scene_of = |n: usize| {
        let mut text = String::from("WorldBegin\n");
        for _ in 0..n {
            text.push_str("Sphere 1 -1 1 360\n");
        }
        text + "WorldEnd\n"
    };
    let (scene, _, diags) = read(&scene_of(rib::MAX_PRIMITIVES));
    assert!(!diags.has_errors());
    assert_eq!(scene.objects.len(), rib::MAX_PRIMITIVES);
    let text = scene_of(rib::MAX_PRIMITIVES + 2);
    let (scene, _, diags) = read(&text);
    assert_eq!(scene.objects.len(), rib::MAX_PRIMITIVES);
    let errors: Vec<_> = diags
        .list
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .collect();
    assert_eq!(errors.len(), 1, "one error for all that are left out");
    assert_eq!(
        errors[0].message,
        format!(
            "the scene has more than {} primitives; this one and the rest are left out",
            rib::MAX_PRIMITIVES
        )
    );
    let line = "Sphere 1 -1 1 360\n".len();
    let at = "WorldBegin\n".len() + rib::MAX_PRIMITIVES * line;
    assert_eq!(errors[0].span.start as usize, at);
}

/// 100,000 distinct unknown requests are each warned about once, in
/// linear time (the set of reported names was a list searched per
/// request: 27 s).
#[test]
fn many_unknown_requests_are_read_in_linear_time() {
    let mut text = String::from("WorldBegin\n");
    for k in 0..100_000 {
        text.push_str(&format!("Unknown{k} 1 2\n"));
    }
    text.push_str("WorldEnd\n");
    let start = std::time::Instant::now();
    let (_, _, diags) = read(&text);
    assert!(start.elapsed().as_secs() < 10, "{:?}", start.elapsed());
    assert_eq!(diags.list.len(), 100_000);
    assert_eq!(
        diags.list[99_999].message,
        "unknown RIB request `Unknown99999` is ignored"
    );
}

/// A convex `Polygon` of 300,000 corners (a disk filling half the frame)
/// is traced in O(log n) per ray: 49,152 rays take 0.4 s, where a fan of
/// slivers that all overlapped at corner 0 took 17 s (and 146 s at
/// 640x480 with 2x2 samples).
#[test]
fn a_polygon_of_many_corners_is_traced_quickly() {
    let n = 300_000;
    let mut text =
        String::from("Format 256 192 1\nPixelSamples 1 1\nProjection \"perspective\" \"fov\" 40\nTranslate 0 0 3\nWorldBegin\nPolygon \"P\" [");
    for k in 0..n {
        let a = k as f64 * std::f64::consts::TAU / n as f64;
        text.push_str(&format!("{:.6} {:.6} 0 ", a.cos(), a.sin()));
    }
    text.push_str("]\nWorldEnd\n");
    let dir = std::env::temp_dir().join(format!("salt-rib-polygon-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("disk.rib");
    let (scene, sources, diags) = read(&text);
    assert!(!diags.has_errors(), "{}", diags.render(&sources));
    let cs = rib::render::compile_scene(scene, &path, sources, &Default::default())
        .unwrap_or_else(|(s, d)| panic!("{}", d.render(&s)));
    let start = std::time::Instant::now();
    let frame = salt_runtime::render::Window::full(256, 192);
    let points = rib::render::visibility(&cs, &frame).unwrap();
    assert!(start.elapsed().as_secs() < 10, "{:?}", start.elapsed());
    // The disk of radius 1 at distance 3, under a 40-degree field of
    // view across the 192 rows, is a circle of 96 (1/3) / tan 20 = 87.9
    // pixels' radius: 24,286 pixels of one sample each.
    let hits = points[0].hits.len();
    assert!((24_000..24_600).contains(&hits), "{hits} hits");
}

/// A scratch folder for a test's scene files.
pub(crate) fn folder(test: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("salt-rib-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Reads `text` as the file `scene.rib` in `dir`.
pub(crate) fn read_in(
    dir: &std::path::Path,
    text: &str,
    allow_any_input: bool,
) -> (rib::RibScene, SourceMap, salt_compiler::diag::Diagnostics) {
    let mut sources = SourceMap::new();
    let path = dir.join("scene.rib").display().to_string();
    let opts = rib::ReadOptions {
        allow_any_input,
        frame: None,
    };
    let (scene, diags) = rib::read_with(&mut sources, &path, text, &opts);
    (scene, sources, diags)
}

/// `ReadArchive` reads another RIB file in place: found beside the scene
/// or in the archive search path, nested, its errors at its own lines.
#[test]
fn archives_are_read_in_place() {
    let dir = folder("archive");
    std::fs::create_dir_all(dir.join("parts")).unwrap();
    std::fs::write(
        dir.join("ball.rib"),
        "Sphere 1 -1 1 360\nReadArchive \"floor.rib\"\n",
    )
    .unwrap();
    std::fs::write(dir.join("parts/floor.rib"), "Disk 0 5 360\nTranslate 0 0\n").unwrap();
    let text = "Option \"searchpath\" \"archive\" [\"parts\"]\nWorldBegin\nColor 1 0 0\n\
                ReadArchive \"ball.rib\"\nWorldEnd\n";
    let (scene, sources, diags) = read_in(&dir, text, false);
    assert_eq!(scene.objects.len(), 2, "{}", diags.render(&sources));
    assert!(matches!(scene.objects[0].geometry, Geometry::Sphere { .. }));
    assert!(matches!(scene.objects[1].geometry, Geometry::Disk { .. }));
    // The archive sees the graphics state where it is read.
    assert_eq!(scene.objects[1].attributes.color, [1.0, 0.0, 0.0]);
    let e = diags
        .list
        .iter()
        .find(|d| d.severity == Severity::Error)
        .expect("the bad Translate in floor.rib");
    assert!(
        sources.location(e.span).ends_with("floor.rib:2:1"),
        "{}",
        sources.location(e.span)
    );
    // Missing: an error at the name.
    let (_, sources, diags) = read_in(
        &dir,
        "WorldBegin\nReadArchive \"nope.rib\"\nWorldEnd\n",
        false,
    );
    let e = &diags.list[0];
    assert_eq!(e.message, "archive `nope.rib` not found");
    assert!(sources.location(e.span).ends_with("scene.rib:2:13"));
    std::fs::remove_dir_all(&dir).ok();
}

/// An archive that reads itself stops at the nesting limit, at once; one
/// that reads itself three times (3^16 reads) stops at the count of
/// archives a scene may read.
#[test]
fn an_archive_reading_itself_stops_at_the_depth_limit() {
    let dir = folder("self");
    std::fs::write(
        dir.join("loop.rib"),
        "Sphere 1 -1 1 360\nReadArchive \"loop.rib\"\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("bomb.rib"),
        "Sphere 1 -1 1 360\nReadArchive \"bomb.rib\"\nReadArchive \"bomb.rib\"\nReadArchive \"bomb.rib\"\n",
    )
    .unwrap();
    let first_error = |diags: &salt_compiler::diag::Diagnostics| {
        diags
            .list
            .iter()
            .find(|d| d.severity == Severity::Error)
            .map(|d| d.message.clone())
    };
    let (scene, _, diags) = read_in(
        &dir,
        "WorldBegin\nReadArchive \"loop.rib\"\nWorldEnd\n",
        false,
    );
    assert_eq!(
        first_error(&diags),
        Some(format!(
            "archives read one inside the other more than {} deep",
            rib::MAX_ARCHIVE_DEPTH
        ))
    );
    assert_eq!(scene.objects.len(), rib::MAX_ARCHIVE_DEPTH);
    let start = std::time::Instant::now();
    let (scene, _, diags) = read_in(
        &dir,
        "WorldBegin\nReadArchive \"bomb.rib\"\nWorldEnd\n",
        false,
    );
    assert!(start.elapsed().as_secs() < 10, "{:?}", start.elapsed());
    assert!(diags.list.iter().any(|d| d.message
        == format!(
            "the scene reads more than {} archives",
            rib::MAX_ARCHIVE_READS
        )));
    assert_eq!(scene.objects.len(), rib::MAX_ARCHIVE_READS);
    assert!(scene.objects.len() <= rib::MAX_PRIMITIVES);
    // At the limit: 16 archives, one inside the other, are read.
    for k in 1..=rib::MAX_ARCHIVE_DEPTH {
        let next = if k < rib::MAX_ARCHIVE_DEPTH {
            format!("ReadArchive \"a{}.rib\"\n", k + 1)
        } else {
            String::new()
        };
        std::fs::write(
            dir.join(format!("a{k}.rib")),
            format!("Sphere 1 -1 1 360\n{next}"),
        )
        .unwrap();
    }
    let (scene, sources, diags) = read_in(
        &dir,
        "WorldBegin\nReadArchive \"a1.rib\"\nWorldEnd\n",
        false,
    );
    assert!(!diags.has_errors(), "{}", diags.render(&sources));
    assert_eq!(scene.objects.len(), rib::MAX_ARCHIVE_DEPTH);
    // One more is an error.
    std::fs::write(dir.join("a0.rib"), "ReadArchive \"a1.rib\"\n").unwrap();
    let (_, _, diags) = read_in(
        &dir,
        "WorldBegin\nReadArchive \"a0.rib\"\nWorldEnd\n",
        false,
    );
    assert_eq!(
        diags
            .list
            .iter()
            .find(|d| d.severity == Severity::Error)
            .map(|d| d.message.clone()),
        Some(format!(
            "archives read one inside the other more than {} deep",
            rib::MAX_ARCHIVE_DEPTH
        ))
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A RIB reads only under its folder unless any input is allowed: an
/// absolute or `..` archive is an error at its name, such a search path
/// entry a warning (and skipped).
#[test]
fn a_scene_reads_only_under_its_folder() {
    let dir = folder("confined");
    let outside = dir.join("outside.rib");
    std::fs::write(&outside, "Sphere 1 -1 1 360\n").unwrap();
    std::fs::create_dir_all(dir.join("scene")).unwrap();
    let inner = dir.join("scene");
    for name in [outside.display().to_string(), "../outside.rib".to_string()] {
        let text = format!("WorldBegin\nReadArchive \"{name}\"\nWorldEnd\n");
        let (scene, sources, diags) = read_in(&inner, &text, false);
        assert!(scene.objects.is_empty());
        let e = &diags.list[0];
        assert_eq!(
            e.message,
            format!("`ReadArchive \"{name}\"` would read outside the scene's folder")
        );
        assert!(sources.location(e.span).ends_with("scene.rib:2:13"));
        assert!(e.notes.iter().any(|n| n.contains("--allow-any-input")));
        let (scene, sources, diags) = read_in(&inner, &text, true);
        assert!(!diags.has_errors(), "{}", diags.render(&sources));
        assert_eq!(scene.objects.len(), 1);
    }
    let text = "Option \"searchpath\" \"shader\" [\"/usr/share:..:shaders:@\"]\n";
    let (scene, _, diags) = read_in(&inner, text, false);
    assert_eq!(scene.shader_paths, ["shaders", "@"]);
    let warnings: Vec<&str> = diags.list.iter().map(|d| d.message.as_str()).collect();
    assert_eq!(
        warnings,
        [
            "shader search path `/usr/share` is outside the scene's folder and is skipped",
            "shader search path `..` is outside the scene's folder and is skipped"
        ]
    );
    let (scene, _, diags) = read_in(&inner, text, true);
    assert_eq!(scene.shader_paths, ["/usr/share", "..", "shaders", "@"]);
    assert!(diags.list.is_empty());
    std::fs::remove_dir_all(&dir).ok();
}

/// A RIB scene's shaders find textures in its folder and its texture
/// search path; a name that leaves the folder is a warning at the lookup
/// (the lookups read 0) unless any input is allowed.
#[test]
fn a_scenes_textures_stay_under_its_folder() {
    let dir = folder("textures");
    std::fs::create_dir_all(dir.join("maps")).unwrap();
    let red = [255u8, 0, 0, 255].repeat(4);
    image::save_buffer(
        dir.join("maps/red.png"),
        &red,
        2,
        2,
        image::ColorType::Rgba8,
    )
    .unwrap();
    // Beside the scene's folder, not in it.
    let beside = format!("salt-red-{}.png", std::process::id());
    let outside = std::env::temp_dir().join(&beside);
    image::save_buffer(&outside, &red, 2, 2, image::ColorType::Rgba8).unwrap();
    let escaping = format!("../{beside}");
    std::fs::write(
        dir.join("lookup.sl"),
        "surface lookup(string map = \"\") {\n  Ci = texture(map, s, t);\n}\n",
    )
    .unwrap();
    let path = dir.join("scene.rib");
    let compiled = |map: &str, allow_any_input: bool| {
        let text = format!(
            "Option \"searchpath\" \"texture\" [\"maps\"]\nFormat 2 2 1\nWorldBegin\n\
             Surface \"lookup\" \"map\" \"{map}\"\nPatch \"bilinear\" \"P\" [-2 2 5  2 2 5  -2 -2 5  2 -2 5]\nWorldEnd\n"
        );
        let (scene, sources, diags) = read_in(&dir, &text, allow_any_input);
        assert!(!diags.has_errors(), "{}", diags.render(&sources));
        let opts = rib::render::SceneOptions {
            allow_any_input,
            ..Default::default()
        };
        rib::render::compile_scene(scene, &path, sources, &opts)
            .unwrap_or_else(|(s, d)| panic!("{}", d.render(&s)))
    };
    let red_pixel = |cs: &rib::render::CompiledScene| {
        rib::render::render(cs, salt_runtime::api::Backend::Interpreter)
            .unwrap()
            .rgba[0]
    };
    let cs = compiled("red.png", false);
    assert!(
        cs.warnings.list.is_empty(),
        "{}",
        cs.warnings.render(&cs.sources)
    );
    assert_eq!(red_pixel(&cs)[..3], [1.0, 0.0, 0.0]);
    let cs = compiled(&escaping, false);
    let w = &cs.warnings.list[0];
    assert_eq!(
        w.message,
        format!("texture file `{escaping}` is outside the scene's folder")
    );
    assert!(
        cs.sources.location(w.span).ends_with("lookup.sl:2:8"),
        "{}",
        cs.sources.location(w.span)
    );
    assert_eq!(red_pixel(&cs)[..3], [0.0, 0.0, 0.0]);
    let cs = compiled(&escaping, true);
    assert!(
        cs.warnings.list.is_empty(),
        "{}",
        cs.warnings.render(&cs.sources)
    );
    assert_eq!(red_pixel(&cs)[..3], [1.0, 0.0, 0.0]);
    std::fs::remove_dir_all(&dir).ok();
    std::fs::remove_file(&outside).ok();
}

/// Orientation "lh"/"rh" is relative to the current coordinate system's
/// handedness (camera space is left-handed): "rh" is inside-out under a
/// transform that keeps handedness, outside under one that mirrors.
#[test]
fn orientation_follows_the_handedness_of_the_current_transform() {
    let reversed = |setup: &str| {
        let (s, sources, diags) = read(&format!(
            "WorldBegin\n{setup}\nSphere 1 -1 1 360\nWorldEnd\n"
        ));
        assert!(!diags.has_errors(), "{}", diags.render(&sources));
        s.objects[0].attributes.reversed
    };
    assert!(!reversed(""));
    assert!(!reversed("Orientation \"outside\""));
    assert!(reversed("Orientation \"inside\""));
    assert!(!reversed("Orientation \"lh\""));
    assert!(reversed("Orientation \"rh\""));
    assert!(!reversed("Scale 1 1 -1\nOrientation \"rh\""));
    assert!(reversed("Scale 1 1 -1\nOrientation \"lh\""));
    assert!(!reversed("Orientation \"rh\"\nReverseOrientation"));
    let (_, _, diags) = read("WorldBegin\nOrientation \"sideways\"\nWorldEnd\n");
    let error = diags.list.iter().find(|d| d.severity == Severity::Error);
    assert_eq!(
        error.map(|d| d.message.as_str()),
        Some("unknown orientation \"sideways\"")
    );
}

/// The diced primitives check their counts against their arrays before
/// building anything, and a mesh of many patches dices coarser to stay
/// under the vertex limit.
#[test]
fn diced_primitives_check_their_counts_and_stay_bounded() {
    let error = |text: &str| {
        let (_, _, diags) = read(&format!("WorldBegin\n{text}\nWorldEnd\n"));
        diags
            .list
            .iter()
            .find(|d| d.severity == Severity::Error)
            .map(|d| d.message.clone())
            .unwrap_or_default()
    };
    assert_eq!(
        error("PatchMesh \"bicubic\" 4 \"nonperiodic\" 4 \"nonperiodic\" \"P\" [0 0 0]"),
        "`PatchMesh`: 4 x 4 control points need 16 in \"P\", not 1"
    );
    assert_eq!(
        error("PatchMesh \"bicubic\" 1e7 \"nonperiodic\" 4 \"nonperiodic\" \"P\" [0 0 0]"),
        "`PatchMesh`: nu must be a whole number from 2 to 10^6"
    );
    let five = "0 0 0 ".repeat(20);
    assert_eq!(
        error(&format!(
            "PatchMesh \"bicubic\" 5 \"nonperiodic\" 4 \"nonperiodic\" \"P\" [{five}]"
        )),
        "`PatchMesh`: 5 x 4 control points do not make whole patches with steps 3 and 3"
    );
    assert!(
        error("NuPatch 2 2 [0 0 1] 0 1 2 2 [0 0 1 1] 0 1 \"P\" [0 0 0 1 0 0 0 1 0 1 1 0]")
            .starts_with("`NuPatch`: 2 control points of order 2 need 4 knots, not 3")
    );
    assert_eq!(
        error("SubdivisionMesh \"catmull-clark\" [4] [0 1 2 9] \"P\" [0 0 0 1 0 0 1 1 0 0 1 0]"),
        "`SubdivisionMesh`: a vertex index is not one of \"P\"'s 4 points"
    );
    assert_eq!(
        error("Curves \"linear\" [3] \"nonperiodic\" \"P\" [0 0 0 1 0 0]"),
        "`Curves`: the vertex counts (2 or more each) must add up to \"P\"'s 2 points"
    );
    assert_eq!(
        error("Basis \"wobbly\" 1 \"bezier\" 3"),
        "unknown basis \"wobbly\""
    );
    // 100 x 100 bicubic (b-spline) patches: 10,000 patches dice at 13 a
    // side.
    let n = 103;
    let mut text = format!(
        "WorldBegin\nBasis \"b-spline\" 1 \"b-spline\" 1\nPatchMesh \"bicubic\" {n} \"nonperiodic\" {n} \"nonperiodic\" \"P\" ["
    );
    for j in 0..n {
        for i in 0..n {
            text.push_str(&format!("{i} {j} 0 "));
        }
    }
    text.push_str("]\nWorldEnd\n");
    let start = std::time::Instant::now();
    let (scene, sources, diags) = read(&text);
    assert!(!diags.has_errors(), "{}", diags.render(&sources));
    assert!(start.elapsed().as_secs() < 10);
    let Geometry::Mesh { p, faces, .. } = &scene.objects[0].geometry else {
        panic!("a mesh");
    };
    assert!(
        p.len() <= salt_runtime::scene::tessellate::MAX_VERTICES,
        "{}",
        p.len()
    );
    assert_eq!(faces.len(), 10_000 * 13 * 13);
}

/// FrameAspectRatio gives the default screen window; a new size keeps
/// what the scene frames (a square window rendered 200x150 is widened,
/// not stretched); CropWindow picks pixels by RISpec's rounding.
#[test]
fn framing_follows_frame_aspect_size_and_crop() {
    let (s, _, _) = read("Format 100 100 1\nFrameAspectRatio 2\nWorldBegin\nWorldEnd\n");
    assert_eq!(s.view().screen_window, Some([-2.0, 2.0, -1.0, 1.0]));
    let (mut s, _, _) = read("Format 100 100 1\nScreenWindow -1 1 -1 1\nWorldBegin\nWorldEnd\n");
    s.resize(200, 150);
    let w = s.view().screen_window.unwrap();
    assert!((w[0] + 4.0 / 3.0).abs() < 1e-12 && (w[1] - 4.0 / 3.0).abs() < 1e-12);
    assert_eq!((w[2], w[3]), (-1.0, 1.0));
    s.resize(100, 200);
    let w = s.view().screen_window.unwrap();
    assert!(
        (w[1] - 4.0 / 3.0).abs() < 1e-12 && (w[3] - 8.0 / 3.0).abs() < 1e-12,
        "{w:?}"
    );
    let (mut s, _, _) = read("Format 100 100 1\nWorldBegin\nWorldEnd\n");
    s.resize(200, 150);
    assert_eq!(s.view().screen_window, None, "the frame's own aspect");
    let (s, _, _) = read("Format 240 160 1\nCropWindow 0.25 0.75 0 0.5\nWorldBegin\nWorldEnd\n");
    let crop = rib::render::crop_window(&s);
    assert_eq!((crop.columns, crop.rows), (60..180, 0..80));
    let (s, _, _) = read("Format 10 10 1\nCropWindow 0.33 0.34 0.9 1\nWorldBegin\nWorldEnd\n");
    let crop = rib::render::crop_window(&s);
    assert_eq!((crop.columns, crop.rows), (4..4 + 1, 9..10));
}

/// Points are diced 8 vertices each: as many as fit the diced-vertex
/// limit are read, one more is an error at the request.
#[test]
fn points_stop_at_the_diced_vertex_limit() {
    let max = salt_runtime::scene::tessellate::MAX_VERTICES / 8;
    let scene_of = |n: usize| {
        let mut text = String::from("WorldBegin\nPoints \"P\" [");
        for i in 0..n {
            text.push_str(&format!("{i} 0 0 "));
        }
        text + "] \"constantwidth\" [0.1]\nWorldEnd\n"
    };
    let (scene, sources, diags) = read(&scene_of(max));
    assert!(!diags.has_errors(), "{}", diags.render(&sources));
    assert_eq!(scene.objects.len(), 1);
    let (scene, _, diags) = read(&scene_of(max + 1));
    let e = diags
        .list
        .iter()
        .find(|d| d.severity == Severity::Error)
        .expect("an error");
    assert_eq!(
        e.message,
        format!("`Points`: {} points are more than {max}", max + 1)
    );
    assert_eq!(e.span.start as usize, "WorldBegin\n".len());
    assert!(scene.objects.is_empty());
}

/// Renders `text` (with the shaders `(name, source)` beside it) on every
/// backend (the GPU where there is one) at -O0 and -O2: the images, each
/// named by its backend and level. The CPU backend's must be the
/// interpreter's bits.
pub(crate) fn render_everywhere(
    test: &str,
    text: &str,
    shaders: &[(&str, &str)],
) -> Vec<(String, salt_runtime::render::Image)> {
    render_everywhere_with(test, text, shaders, &Default::default(), |_| ())
}

/// [`render_everywhere`] with scene options `base` (the level set
/// apart), calling `check` with each compiled scene.
fn render_everywhere_with(
    test: &str,
    text: &str,
    shaders: &[(&str, &str)],
    base: &rib::render::SceneOptions,
    check: impl Fn(&rib::render::CompiledScene),
) -> Vec<(String, salt_runtime::render::Image)> {
    use salt_compiler::ir::opt::OptLevel;
    use salt_runtime::api::Backend;
    use salt_runtime::rib::render as rib_render;
    let dir = folder(test);
    for (name, source) in shaders {
        std::fs::write(dir.join(format!("{name}.sl")), source).unwrap();
    }
    let mut out = Vec::new();
    for level in salt_tests::LEVELS {
        let (scene, sources, diags) = read_in(&dir, text, false);
        assert!(!diags.has_errors(), "{}", diags.render(&sources));
        let mut opts = base.clone();
        opts.compile.lower.opt_level = level;
        let cs = rib_render::compile_scene(scene, &dir.join("scene.rib"), sources, &opts)
            .unwrap_or_else(|(s, d)| panic!("{}", d.render(&s)));
        check(&cs);
        let interp = rib_render::render(&cs, Backend::Interpreter).unwrap();
        let cpu = rib_render::render(&cs, Backend::Cpu).unwrap();
        let bits = |i: &salt_runtime::render::Image| -> Vec<u32> {
            i.rgba.iter().flatten().map(|v| v.to_bits()).collect()
        };
        assert_eq!(
            bits(&interp),
            bits(&cpu),
            "{test}: the CPU backend at {level:?}"
        );
        let at = if level == OptLevel::O0 { "-O0" } else { "-O2" };
        if let Some(gpu) = salt_tests::gpu() {
            out.push((
                format!("gpu {at}"),
                rib_render::render(&cs, Backend::Gpu(gpu)).unwrap(),
            ));
        }
        out.push((format!("interpreter {at}"), interp));
    }
    std::fs::remove_dir_all(&dir).unwrap();
    out
}

/// N and Ng are unit length where shading starts, on every primitive
/// (README's choice, as Aqsis measures them); a given "N" is kept as
/// given. A 9x9 frame looks at each primitive's middle. (Aqsis gives
/// |N| = 2.96 on this paraboloid: it alone is not normalized there.)
#[test]
fn normals_are_unit_length_where_shading_starts() {
    let shader = "surface nlen() { Ci = color(length(N), length(Ng), 0); Oi = 1; }";
    let quad = "[-1 1 0 1 1 0 1 -1 0 -1 -1 0]";
    for (primitive, n) in [
        ("Sphere 1 -1 1 360".to_string(), 1.0),
        ("Disk 0 1 360".into(), 1.0),
        ("Cone 2 1 360".into(), 1.0),
        ("Cylinder 1 -1 1 360".into(), 1.0),
        ("Hyperboloid 1 -1 -1 1 1 1 360".into(), 1.0),
        ("Paraboloid 1 0 2 360".into(), 1.0),
        ("Torus 1 0.5 0 360 360".into(), 1.0),
        (
            "Patch \"bilinear\" \"P\" [-1 1 0 1 1 0 -1 -1 0 1 -1 0]".into(),
            1.0,
        ),
        (format!("Polygon \"P\" {quad}"), 1.0),
        (
            "NuPatch 2 2 [0 0 1 1] 0 1 2 2 [0 0 1 1] 0 1 \"P\" [-1 -1 0 1 -1 0 -1 1 0 1 1 0]"
                .into(),
            1.0,
        ),
        (
            format!("Polygon \"P\" {quad} \"N\" [0 0 -3 0 0 -3 0 0 -3 0 0 -3]"),
            3.0,
        ),
    ] {
        // The tubes are seen from the side, the others face on.
        let tube = ["Torus", "Cylinder", "Hyperboloid"];
        let turn = if tube.iter().any(|t| primitive.starts_with(t)) {
            "Rotate 90 1 0 0"
        } else {
            "Rotate 20 1 0 0"
        };
        let text = format!(
            "Format 9 9 1\nProjection \"perspective\" \"fov\" 10\nTranslate 0 0 8\nWorldBegin\nSurface \"nlen\"\n{turn}\n{primitive}\nWorldEnd\n"
        );
        for (on, image) in render_everywhere("nlen", &text, &[("nlen", shader)]) {
            let [len_n, len_ng, _, alpha] = image.rgba[4 * 9 + 4];
            assert_eq!(alpha, 1.0, "{primitive} on {on}: the middle pixel misses");
            assert!(
                (len_n - n).abs() < 1e-4 && (len_ng - 1.0).abs() < 1e-4,
                "{primitive} on {on}: |N| = {len_n}, |Ng| = {len_ng}"
            );
        }
    }
}

/// `depth(P)` is 0 at the near and 1 at the far clipping plane (RISpec):
/// a wall 6 units away reads 0.5 between `Clipping 1 11`, and 0 under
/// RenderMan's default clipping (near epsilon, far infinity).
#[test]
fn depth_follows_the_clipping_planes() {
    let shader = "surface showdepth() { Ci = depth(P); Oi = 1; }";
    let wall = "Surface \"showdepth\"\nPolygon \"P\" [-9 9 6 9 9 6 9 -9 6 -9 -9 6]\nWorldEnd\n";
    for (clipping, want) in [("Clipping 1 11\n", 0.5), ("", 0.0)] {
        let text = format!(
            "Format 3 3 1\n{clipping}Projection \"perspective\" \"fov\" 10\nWorldBegin\n{wall}"
        );
        for (on, image) in render_everywhere("depth", &text, &[("showdepth", shader)]) {
            let d = image.rgba[4][0];
            assert!((d - want).abs() < 1e-5, "{clipping:?} on {on}: depth {d}");
        }
    }
}

/// The standard shaders draw as a reference renderer draws them: each on
/// the scene of `salt fidelity` (docs/fidelity.md), five pixels against
/// the values Aqsis 1.8 rendered from the same RIB (float output), within
/// 2/255, on every backend at -O0 and -O2.
#[test]
fn standard_shaders_draw_as_aqsis_draws() {
    const HEAD: &str = "Format 64 64 1\nPixelSamples 1 1\nProjection \"perspective\" \"fov\" 40\nTranslate 0 0 3.5\nWorldBegin\nLightSource \"ambientlight\" 1 \"intensity\" 0.1\n";
    const DISTANT: &str = "LightSource \"distantlight\" 2 \"from\" [0 0 0] \"to\" [0.5 -0.6 0.8]\n";
    const SPHERE: &str =
        "AttributeBegin\nSurface \"SURFACE\"\nRotate -90 1 0 0\nSphere 1 -1 1 360\nAttributeEnd\n";
    let surface = |name: &str| format!("{DISTANT}{}", SPHERE.replace("SURFACE", name));
    let light = |light: &str| {
        format!(
            "TransformBegin\nTranslate -2 2 -2\nLightSource {light}\nTransformEnd\n{}",
            SPHERE.replace("SURFACE", "matte")
        )
    };
    let volume = |name: &str| {
        format!(
            "{DISTANT}Atmosphere \"{name}\"\n{}AttributeBegin\nSurface \"matte\"\nTranslate 0 0 3\nPolygon \"P\" [-5 5 0 5 5 0 5 -5 0 -5 -5 0]\nAttributeEnd\n",
            SPHERE.replace("SURFACE", "matte")
        )
    };
    // At pixels (32, 32), (24, 20), (40, 40), (28, 44) and (5, 5): grey
    // values (every shader here is grey), 0 where the pixel is empty.
    let plastic = [0.4512, 0.8509, 0.3131, 0.3555, 0.0];
    let metal = [0.1011, 0.6672, 0.1, 0.1, 0.0];
    let matte = [0.8013, 1.0346, 0.5262, 0.6111, 0.0];
    let cases: [(&str, String, [f32; 5]); 11] = [
        ("constant", surface("constant"), [1.0, 1.0, 1.0, 1.0, 0.0]),
        ("matte", surface("matte"), matte),
        ("metal", surface("metal"), metal),
        ("shinymetal", surface("shinymetal"), metal),
        ("plastic", surface("plastic"), plastic),
        ("paintedplastic", surface("paintedplastic"), plastic),
        (
            "distantlight",
            light("\"distantlight\" 2 \"to\" [2 -2 2]"),
            [0.6607, 0.9507, 0.3544, 0.4817, 0.0],
        ),
        (
            "pointlight",
            light("\"pointlight\" 2"),
            [0.1343, 0.2028, 0.1, 0.1097, 0.0],
        ),
        (
            "spotlight",
            light("\"spotlight\" 2 \"to\" [2 -2 2]"),
            [0.1317, 0.1988, 0.1, 0.1089, 0.0],
        ),
        (
            "fog",
            volume("fog"),
            [0.0657, 0.0756, 0.0396, 0.0452, 0.0007],
        ),
        (
            "depthcue",
            volume("depthcue"),
            [0.8013, 1.0346, 0.5262, 0.6111, 0.8155],
        ),
    ];
    let pixels = [(32, 32), (24, 20), (40, 40), (28, 44), (5, 5)];
    for (name, body, want) in cases {
        let text = format!("{HEAD}{body}WorldEnd\n");
        for (on, image) in render_everywhere(name, &text, &[]) {
            for ((x, y), want) in pixels.iter().zip(want) {
                let got = image.rgba[y * 64 + x];
                assert!(
                    (0..3).all(|c| (got[c] - want).abs() <= 2.0 / 255.0),
                    "{name} on {on}: pixel ({x}, {y}) is {got:?}, Aqsis drew {want}"
                );
            }
        }
    }
}

/// Surfaces composite front to back along each sample (RenderMan's
/// "over", premultiplied): a half-transparent blue card before a red
/// wall gives their mix, a card of `Oi` = 0 lets the wall through, three
/// cards of 0.5 leave 1/8 of the wall; on every backend at -O0 and -O2,
/// and a crop window of the frame has the same bits as those pixels of
/// the whole frame.
#[test]
fn transparent_surfaces_show_what_lies_behind() {
    let card = "surface card(float opacity = 0.5) { Oi = opacity; Ci = Oi * color(0, 0, 1); }";
    let quad = |z: f64| format!("Polygon \"P\" [-9 9 {z} 9 9 {z} 9 -9 {z} -9 -9 {z}]");
    let wall = format!(
        "AttributeBegin\nColor [1 0 0]\nSurface \"constant\"\n{}\nAttributeEnd\n",
        quad(20.0)
    );
    let cards = |opacities: &[f64]| -> String {
        opacities
            .iter()
            .enumerate()
            .map(|(i, o)| {
                format!(
                    "AttributeBegin\nSurface \"card\" \"opacity\" {o}\n{}\nAttributeEnd\n",
                    quad(4.0 + i as f64)
                )
            })
            .collect()
    };
    // At the limit a ray composites 16 surfaces: behind 15 cards the
    // wall is the 16th and shows; behind 16 it is past the limit.
    let fifteen = [0.5; 15];
    let sixteen = [0.5; 16];
    let half15 = 0.5f32.powi(15);
    let half16 = 0.5f32.powi(16);
    assert_eq!(salt_runtime::render::MAX_LAYERS, 16);
    for (opacities, want) in [
        (&[0.5][..], [0.5, 0.0, 0.5, 1.0]),
        (&[0.0][..], [1.0, 0.0, 0.0, 1.0]),
        (&[0.5, 0.5, 0.5][..], [0.125, 0.0, 0.875, 1.0]),
        (&fifteen[..], [half15, 0.0, 1.0 - half15, 1.0]),
        (&sixteen[..], [0.0, 0.0, 1.0 - half16, 1.0 - half16]),
    ] {
        // The wall comes first in the file: order does not matter.
        let text = format!(
            "Format 6 4 1\nProjection \"perspective\" \"fov\" 10\nWorldBegin\n{wall}{}WorldEnd\n",
            cards(opacities)
        );
        for (on, image) in render_everywhere("layers", &text, &[("card", card)]) {
            for p in &image.rgba {
                assert!(
                    (0..4).all(|c| (p[c] - want[c]).abs() < 1e-6),
                    "{opacities:?} on {on}: {p:?}, expected {want:?}"
                );
            }
        }
    }
    // A crop window of a frame with a transparent sphere before the wall.
    let dir = folder("layers-crop");
    std::fs::write(dir.join("card.sl"), card).unwrap();
    let text = format!(
        "Format 16 12 1\nPixelSamples 2 2\nProjection \"perspective\" \"fov\" 30\nWorldBegin\n{wall}AttributeBegin\nSurface \"card\"\nTranslate 0 0 6\nSphere 1 -1 1 360\nAttributeEnd\nWorldEnd\n"
    );
    let (scene, sources, diags) = read_in(&dir, &text, false);
    assert!(!diags.has_errors(), "{}", diags.render(&sources));
    let mut cs = salt_runtime::rib::render::compile_scene(
        scene,
        &dir.join("scene.rib"),
        sources,
        &Default::default(),
    )
    .unwrap_or_else(|(s, d)| panic!("{}", d.render(&s)));
    let whole = salt_runtime::rib::render::render(&cs, salt_runtime::api::Backend::Cpu).unwrap();
    // The sphere's back shows through its front: two layers of 0.5 blue.
    let centre = whole.rgba[6 * 16 + 8];
    assert!(
        (centre[2] - 0.75).abs() < 1e-4 && (centre[0] - 0.25).abs() < 1e-4,
        "{centre:?}"
    );
    cs.scene.crop_window = [0.25, 0.75, 0.25, 0.75];
    let part = salt_runtime::rib::render::render(&cs, salt_runtime::api::Backend::Cpu).unwrap();
    let crop = salt_runtime::rib::render::crop_window(&cs.scene);
    for (i, p) in part.rgba.iter().enumerate() {
        let (x, y) = (
            crop.columns.start + i % part.width,
            crop.rows.start + i / part.width,
        );
        let w = whole.rgba[y * 16 + x];
        assert_eq!(p.map(f32::to_bits), w.map(f32::to_bits), "pixel ({x}, {y})");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A string parameter bound per object without recompiling: with the
/// parameters read as inputs (specialization off), two objects that bind
/// different strings get the same kernel (what the CPU backend's and the
/// GPU's caches are keyed on), and each draws by its own string, as a
/// comparison and as a coordinate system, on every backend at -O0 and
/// -O2. A string no literal of the shader holds equals none of them.
#[test]
fn string_parameters_bound_per_object_share_one_kernel() {
    let shader = "surface pick(string kind = \"plain\"; string space = \"current\") {
        color c = 0.25;
        if (kind == \"red\") c = color(1, 0, 0);
        else if (kind == \"green\") c = color(0, 1, 0);
        point q = transform(space, P);
        Ci = c + color(0, 0, zcomp(q) / 100);
        Oi = 1;
    }";
    let text =
        "Format 3 1 1\nProjection \"orthographic\"\nScreenWindow -1.5 1.5 -0.5 0.5\nWorldBegin\n\
        AttributeBegin\nSurface \"pick\" \"kind\" \"red\" \"space\" \"world\"\nTranslate -1 0 5\n\
        Polygon \"P\" [-0.5 0.5 0  0.5 0.5 0  0.5 -0.5 0  -0.5 -0.5 0]\nAttributeEnd\n\
        AttributeBegin\nSurface \"pick\" \"kind\" \"blue\" \"space\" \"object\"\nTranslate 1 0 5\n\
        Polygon \"P\" [-0.5 0.5 0  0.5 0.5 0  0.5 -0.5 0  -0.5 -0.5 0]\nAttributeEnd\nWorldEnd\n";
    let opts = rib::render::SceneOptions {
        specialize: false,
        ..Default::default()
    };
    let one_kernel = |cs: &rib::render::CompiledScene| {
        assert_eq!(cs.kernels.len(), 2);
        assert!(
            cs.kernels[0] == cs.kernels[1],
            "one kernel for both objects"
        );
        let kind = |o: usize| {
            cs.uniforms[o]
                .params
                .iter()
                .find(|(n, _)| n == "surface.kind")
                .map(|(_, v)| v.clone())
        };
        assert_ne!(kind(0), kind(1), "each object binds its own id");
        let spaces: Vec<&str> = cs
            .warnings
            .list
            .iter()
            .map(|d| d.message.as_str())
            .filter(|m| m.contains("coordinate system is named by a string chosen at run time"))
            .collect();
        assert_eq!(spaces.len(), 1, "said once");
        assert!(spaces[0].contains("\"object\""), "{}", spaces[0]);
    };
    for (on, image) in
        render_everywhere_with("strings", text, &[("pick", shader)], &opts, one_kernel)
    {
        let [left, middle, right] = [image.rgba[0], image.rgba[1], image.rgba[2]];
        // Left: "red", its z in world space (the camera sits at the
        // world's origin here: 5). Right: "blue" is no literal of the
        // shader, so the colour stays 0.25; z in object space is 0.
        assert_eq!(middle[3], 0.0, "{on}: the gap between the squares");
        for (got, want) in [(left, [1.0, 0.0, 0.05]), (right, [0.25, 0.25, 0.25])] {
            for c in 0..3 {
                assert!(
                    (got[c] - want[c]).abs() < 1e-5,
                    "{on}: {got:?} where {want:?}"
                );
            }
        }
    }
}

/// A texture named by a string chosen at run time reads the image the
/// string names among the kernel's strings that name files (here two),
/// with one warning that lists them, on every backend at -O0 and -O2.
#[test]
fn a_texture_named_at_run_time_reads_the_image_it_names() {
    let dir = folder("runtime-texture");
    for (name, px) in [
        ("red.png", [255u8, 0, 0, 255]),
        ("blue.png", [0, 0, 255, 255]),
    ] {
        image::save_buffer(dir.join(name), &px.repeat(4), 2, 2, image::ColorType::Rgba8).unwrap();
    }
    let shader = "surface either() {
        string m = s > 0.5 ? \"red.png\" : \"blue.png\";
        Ci = texture(m, 0.5, 0.5);
        Oi = 1;
    }";
    let text = "Format 2 1 1\nProjection \"orthographic\"\nScreenWindow -1 1 -0.5 0.5\nWorldBegin\nSurface \"either\"\n\
        Patch \"bilinear\" \"P\" [-1 0.5 5  1 0.5 5  -1 -0.5 5  1 -0.5 5]\nWorldEnd\n";
    let warned = |cs: &rib::render::CompiledScene| {
        let w: Vec<_> = cs
            .warnings
            .list
            .iter()
            .filter(|d| d.message.contains("chosen at run time"))
            .collect();
        assert_eq!(w.len(), 1);
        assert!(
            w[0].message.contains("\"red.png\", \"blue.png\""),
            "{}",
            w[0].message
        );
    };
    for (on, image) in render_everywhere_with(
        "runtime-texture",
        text,
        &[("either", shader)],
        &Default::default(),
        warned,
    ) {
        assert_eq!(
            &image.rgba[0][..3],
            &[0.0, 0.0, 1.0],
            "{on}: s < 0.5 reads blue"
        );
        assert_eq!(
            &image.rgba[1][..3],
            &[1.0, 0.0, 0.0],
            "{on}: s > 0.5 reads red"
        );
    }
}

/// A light in the manner of uberlight's blockers: a spotlight placed in
/// "eye" space (RenderMan's old name for "camera") whose superellipse
/// blocker, measured in a coordinate system named by a string parameter,
/// darkens the middle of a wall and leaves its sides lit by `diffuse`
/// (cos of the light's angle there), on every backend at -O0 and -O2.
#[test]
fn a_light_with_a_blocker_in_eye_space_renders() {
    let light = "float superellipse(point Q; float a, b, roundness) {
        float x = abs(xcomp(Q)) / a, y = abs(ycomp(Q)) / b;
        float r = 2 / max(roundness, 0.01);
        return pow(pow(x, r) + pow(y, r), 1 / r);
    }
    light blocked(float intensity = 1; string blockercoords = \"shader\";
                  float blockwidth = 0.3, blockheight = 0.3;
                  point from = point \"eye\" (0, 0, 0); point to = point \"eye\" (0, 0, 1)) {
        illuminate(from, normalize(to - from), 0.6) {
            point Pb = transform(blockercoords, Ps);
            float inside = 1 - smoothstep(0.9, 1.0, superellipse(Pb, blockwidth, blockheight, 1));
            Cl = intensity * (1 - inside);
        }
    }";
    let text =
        "Format 5 1 1\nPixelSamples 1 1\nProjection \"orthographic\"\nScreenWindow -2 2 -0.4 0.4\nWorldBegin\n\
        LightSource \"blocked\" 1\nSurface \"matte\"\n\
        Polygon \"P\" [-9 9 5  9 9 5  9 -9 5  -9 -9 5]\nWorldEnd\n";
    for (on, image) in render_everywhere("blocker", text, &[("blocked", light)]) {
        let middle = image.rgba[2][0];
        assert!(
            middle.abs() < 1e-6,
            "{on}: the blocker's shadow is {middle}"
        );
        // x = +-0.8 on the wall 5 away: diffuse gives cos = 5 / |(0.8, 0, 5)|.
        let lit = 5.0 / (0.8f32 * 0.8 + 25.0).sqrt();
        for x in [1, 3] {
            let got = image.rgba[x][0];
            assert!(
                (got - lit).abs() < 1e-4,
                "{on}: pixel {x} is {got}, not {lit}"
            );
        }
    }
}
