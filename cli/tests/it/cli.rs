//! The `salt` binary: exit codes and messages for good and bad use.

use std::process::Command;

use super::salt;

#[test]
fn check_reports_errors_with_exit_1() {
    let (code, _, err) = salt(&["check", "tests/conformance/err_unknown_ident.sl"]);
    assert_eq!(code, 1);
    assert!(err.contains("err_unknown_ident.sl:2:29"), "{err}");
    let (code, _, _) = salt(&["check", "examples/plastic.sl"]);
    assert_eq!(code, 0);
}

#[test]
fn missing_files_and_bad_flags_are_errors_not_panics() {
    let (code, _, err) = salt(&["check", "no/such/file.sl"]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot read `no/such/file.sl`"), "{err}");
    let (code, _, err) = salt(&["render", "examples/plastic.sl", "--size", "100000x100000"]);
    assert_eq!(code, 1);
    assert!(err.contains("out of range"), "{err}");
    let (code, _, err) = salt(&["render", "examples/plastic.sl", "--size", "banana"]);
    assert_eq!(code, 1);
    assert!(err.contains("WxH"), "{err}");
    let (code, _, err) = salt(&[
        "eval",
        "--noise",
        "perlin03",
        "--dim",
        "3",
        "--points",
        "examples/plastic.sl",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("valid methods are"), "{err}");
    let (code, _, _) = salt(&["render", "--frobnicate"]);
    assert_eq!(code, 2, "clap's usage error");
}

#[test]
fn eval_prints_csv() {
    let dir = super::scratch("cli");
    let pts = dir.join("p.csv");
    std::fs::write(&pts, "x,y,z\n3.14,42,7\n-4.2,10,6\n").unwrap();
    let (code, out, err) = salt(&[
        "eval",
        "--noise",
        "perlin02",
        "--dim",
        "3",
        "--precision",
        "f64",
        "--backend",
        "interp",
        "--points",
        pts.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "x,y,z,value");
    let v: f64 = lines[1].rsplit(',').next().unwrap().parse().unwrap();
    assert!((v - 0.13691995878400012).abs() < 1e-12, "{v}");
    // `--backend cpu` prints the f32 interpreter's values, digit for digit.
    let f32_on = |backend: &str| {
        let (code, out, err) = salt(&[
            "eval",
            "--noise",
            "olano",
            "--backend",
            backend,
            "--points",
            pts.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{backend}: {err}");
        out
    };
    assert_eq!(f32_on("cpu"), f32_on("interp"));
}

/// `salt render --backend cpu` writes the interpreter's image.
#[test]
fn the_cpu_backend_renders_the_interpreters_image() {
    let dir = super::scratch("cli-cpu");
    let render = |backend: &str| {
        let out = dir.join(format!("{backend}.png"));
        let (code, _, err) = salt(&[
            "render",
            "examples/noises.rib",
            "--size",
            "64x64",
            "--backend",
            backend,
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{backend}: {err}");
        image::open(&out).unwrap().to_rgba8().into_raw()
    };
    assert!(render("cpu") == render("interp"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn diff_compares_the_backends() {
    let (code, out, err) = salt(&[
        "diff",
        "examples/plastic.sl",
        "--size",
        "32x32",
        "-o",
        "/tmp/salt-diff-test.png",
    ]);
    if code != 0
        && err.contains("no GPU adapter")
        && std::env::var("SALT_REQUIRE_GPU").as_deref() != Ok("1")
    {
        eprintln!("skipping: {err}");
        return;
    }
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("max |GPU - interp|"), "{out}");
    assert!(std::path::Path::new("/tmp/salt-diff-test.png").exists());
    // A RIB scene: every object's kernel on both backends.
    let (code, out, err) = salt(&[
        "diff",
        "examples/spots.rib",
        "--size",
        "40x30",
        "-o",
        "/tmp/salt-diff-rib.png",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("over 1200 pixels"), "{out}");
    let max: f64 = out
        .split("max |GPU - interp| = ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(max < 1e-4, "{out}");
}

#[test]
fn debug_traces_a_pixel_and_rejects_bad_use() {
    let (code, out, err) = salt(&[
        "debug",
        "examples/wood.sl",
        "--pixel",
        "128,128",
        "--watch",
        "r",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("examples/wood.sl:16:9") && out.contains("r = "),
        "{out}"
    );
    assert!(
        out.contains("outputs:\n") && out.contains("\n  Ci = ("),
        "{out}"
    );
    let (code, out, _) = salt(&["debug", "examples/wood.sl", "--pixel", "128,128", "--json"]);
    assert_eq!(code, 0);
    assert!(
        out.trim_start().starts_with('{') && out.contains("\"kind\": \"assign\""),
        "{out}"
    );
    for (args, msg) in [
        (vec!["--pixel", "banana"], "--pixel expects X,Y"),
        (vec!["--pixel", "0,0"], "sees no surface"),
        (vec!["--pixel", "999,3"], "outside the 256x256 image"),
        (vec![], "exactly one of --pixel X,Y and --nan"),
    ] {
        let mut a = vec!["debug", "examples/wood.sl"];
        a.extend(args);
        let (code, _, err) = salt(&a);
        assert_eq!(code, 1, "{a:?}");
        assert!(err.contains(msg), "{a:?}: {err}");
    }
}

#[test]
fn stability_quick_writes_every_study() {
    let dir = std::env::temp_dir().join(format!("salt-stability-{}", std::process::id()));
    let (code, _, err) = salt(&["stability", "--quick", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for f in [
        "magnitude.csv",
        "texture_rate.csv",
        "smoothness.csv",
        "periods.csv",
        "mirror.csv",
        "bump_perlin85.png",
        "bump_perlin02.png",
    ] {
        let len = std::fs::metadata(dir.join(f)).map(|m| m.len()).unwrap_or(0);
        assert!(len > 50, "{f}: {len} bytes\n{err}");
    }
    assert!(
        err.contains("period along x, y, z of olano (mod61): 61, 61, 61"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn check_reads_rib_scenes() {
    // Its shaders are the gallery's (wood, dented) and standard ones.
    let (code, _, err) = salt(&["check", "tests/rib/scene.rib"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("error[R007]: cannot find shader `wood`"),
        "{err}"
    );
    assert!(err.contains("scene.rib:22:13"), "{err}");
    let (code, _, err) = salt(&["check", "tests/rib/scene.rib", "--shader-path", "examples"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("320x240, 2 light(s), 5 object(s), output scene.tif"),
        "{err}"
    );
    let dir = super::scratch("rib");
    let bad = dir.join("bad.rib");
    std::fs::write(&bad, "WorldBegin\nAttributeBegin\nSphere 1 -1 1 360\n").unwrap();
    let (code, _, err) = salt(&["check", bad.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("bad.rib:2:1") && err.contains("AttributeBegin is never closed"),
        "{err}"
    );
    let (code, _, err) = salt(&["check", "no/such/scene.rib"]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot read"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn new_option_errors_have_locations_and_exit_1() {
    // An unknown parameter is a diagnostic at the shader's name.
    let (code, _, err) = salt(&[
        "render",
        "examples/plastic.sl",
        "--param",
        "bogus=1",
        "-o",
        "/dev/null",
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains("examples/plastic.sl:2:9") && err.contains("`bogus` is not a parameter"),
        "{err}"
    );
    // A noise table without the columns `auto` needs: a diagnostic at the call.
    let dir = super::scratch("auto");
    let (sl, table) = (dir.join("a.sl"), dir.join("table.csv"));
    std::fs::write(&sl, "surface a() {\n    Ci = noise(\"auto\", P);\n}\n").unwrap();
    std::fs::write(&table, "method,dim\nolano,3\n").unwrap();
    let (code, _, err) = salt(&[
        "check",
        sl.to_str().unwrap(),
        "--noise-table",
        table.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains("a.sl:2:16") && err.contains("cannot choose a noise method"),
        "{err}"
    );
    let (code, _, err) = salt(&["check", sl.to_str().unwrap(), "--tolerance", "0"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("--tolerance must be a positive number"),
        "{err}"
    );
    let (code, _, err) = salt(&["bench", "--dims", "5", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("--dims takes dimensions 1 to 4"), "{err}");
    // -O takes 0, 1 or 2; one past the last level is refused by the flag parser.
    let (code, _, err) = salt(&["check", sl.to_str().unwrap(), "-O3"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("'-O <LEVEL>'") && err.contains("0..=2"),
        "{err}"
    );
    let (code, _, err) = salt(&["check", sl.to_str().unwrap(), "-O2", "--tolerance", "0"]);
    assert_eq!(code, 1, "-O2 is accepted: {err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn render_debug_and_bench_rib_scenes() {
    let dir = super::scratch("rib-render");
    // A scene without an imager keeps its background transparent.
    let rib = dir.join("ball.rib");
    std::fs::write(
        &rib,
        "Format 64 48 1\nDisplay \"ball.tif\" \"file\" \"rgba\"\nProjection \"perspective\" \"fov\" [30]\n\
         Translate 0 0 5\nWorldBegin\nLightSource \"distantlight\" 1\nSurface \"plastic\"\n\
         Sphere 1 -1 1 360\nWorldEnd\n",
    )
    .unwrap();
    let png = dir.join("ball.png");
    let (code, _, err) = salt(&[
        "render",
        rib.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--backend",
        "interp",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("64x48, 2x2 samples, 1 object(s)"), "{err}");
    let img = image::open(&png).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (64, 48));
    assert_eq!(img.get_pixel(0, 0)[3], 0, "background is transparent");
    assert_eq!(img.get_pixel(32, 24)[3], 255, "the sphere is opaque");
    // An edge pixel is partly covered: its alpha is between (antialiasing).
    assert!(img.pixels().any(|p| p[3] > 0 && p[3] < 255));
    // --size and --samples replace Format and PixelSamples; --param is for
    // one shader.
    let (code, _, err) = salt(&[
        "render",
        rib.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--backend",
        "interp",
        "--size",
        "20x10",
        "--samples",
        "3",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("20x10, 3x3 samples"), "{err}");
    let (code, _, err) = salt(&["render", rib.to_str().unwrap(), "--param", "Kd=1"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("--param and --scene are for a single shader"),
        "{err}"
    );

    let (code, out, err) = salt(&[
        "debug",
        "examples/spots.rib",
        "--pixel",
        "100,150",
        "--watch",
        "inside",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("pixel (100, 150) sees object 1 (examples/spots.rib:"),
        "{err}"
    );
    assert!(
        out.contains("spots.sl:") && out.contains("inside ="),
        "{out}"
    );
    let (code, _, err) = salt(&["debug", "examples/spots.rib", "--pixel", "2,2"]);
    assert_eq!(code, 1);
    assert!(err.contains("pixel (2, 2) sees no object"), "{err}");

    // --nan finds the pixels of a planted sqrt(-x) through the scene.
    std::fs::write(
        dir.join("nanshader.sl"),
        "surface nanshader()\n{\n    float b = xcomp(P);\n    Ci = sqrt(b);\n}\n",
    )
    .unwrap();
    let nan_rib = dir.join("nan.rib");
    std::fs::write(
        &nan_rib,
        "Format 40 30 1\nProjection \"perspective\" \"fov\" [40]\nTranslate 0 0 5\nWorldBegin\n\
         Surface \"nanshader\"\nSphere 1 -1 1 360\nWorldEnd\n",
    )
    .unwrap();
    let mask = dir.join("mask.png");
    let (code, _, err) = salt(&[
        "debug",
        nan_rib.to_str().unwrap(),
        "--nan",
        "-o",
        mask.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("pixels are not finite") && err.contains("nanshader.sl:4:10"),
        "{err}"
    );
    let mask = image::open(&mask).unwrap().to_rgba8();
    // Only the left half of the sphere (x < 0) is bad.
    let bad: Vec<u32> = mask
        .enumerate_pixels()
        .filter(|p| p.2[0] == 255)
        .map(|p| p.0)
        .collect();
    assert!(!bad.is_empty() && bad.iter().all(|x| *x < 20), "{bad:?}");

    let wgsl = dir.join("dented.wgsl");
    let (code, _, err) = salt(&[
        "compile",
        "examples/dented.rib",
        "--explain",
        "--emit",
        "wgsl",
        "-o",
        wgsl.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("explain: object 3 (examples/dented.rib:35:5)"),
        "{err}"
    );
    assert!(
        err.contains(
            "displacement `dented`: values folded as constants: Km = 0.6, frequency = 1.5"
        ),
        "{err}"
    );
    let wgsl = std::fs::read_to_string(&wgsl).unwrap();
    assert_eq!(
        wgsl.matches("// object ").count(),
        3,
        "one kernel per object"
    );

    // An endless loop in a scene's shader stops the render at the loop.
    std::fs::write(
        dir.join("forever.sl"),
        "surface forever()\n{\n    float i = 0;\n    while (1) { i += 1; }\n    Ci = i;\n}\n",
    )
    .unwrap();
    let forever = dir.join("forever.rib");
    std::fs::write(&forever, "Format 4 4 1\nTranslate 0 0 5\nWorldBegin\nSurface \"forever\"\nSphere 1 -1 1 360\nWorldEnd\n").unwrap();
    let (code, _, err) = salt(&[
        "render",
        forever.to_str().unwrap(),
        "--backend",
        "interp",
        "-o",
        dir.join("f.png").to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("a loop ran more than") && err.contains("forever.sl:4:12"),
        "{err}"
    );

    let (code, _, err) = salt(&["render", "no/such/scene.rib"]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot read `no/such/scene.rib`"), "{err}");

    let out_dir = dir.join("bench");
    let (code, _, err) = salt(&[
        "bench",
        "--scenes",
        "examples/spots.rib",
        "--backend",
        "interp",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(out_dir.join("scenes.csv")).unwrap();
    let row: Vec<&str> = csv.lines().nth(1).expect("a row").split(',').collect();
    assert_eq!(
        (row[0], row[1], row[3], row[4]),
        ("spots", "interp", "120000", "4"),
        "{csv}"
    );
    assert!(row[10].parse::<f64>().unwrap() > 0.0, "{csv}");
    // Specialization on (-O2) and off (-O0): fewer operations, and never
    // slower beyond this machine's noise.
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| {
        let i = header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}: {csv}"));
        row[i].parse::<f64>().unwrap()
    };
    assert!(col("kernel_ops") < col("kernel_ops_off"), "{csv}");
    assert!(col("shade_off_ms") > 0.0, "{csv}");
    assert!(col("specialization_speedup") >= 0.9, "{csv}");
    // The CPU backend's row, and its compile time (reported, not bounded).
    let cpu: Vec<&str> = csv.lines().nth(2).expect("a cpu row").split(',').collect();
    assert_eq!((cpu[0], cpu[1]), ("spots", "cpu"), "{csv}");
    assert!(cpu[10].parse::<f64>().unwrap() > 0.0, "{csv}");
    assert!(col("cpu_compile_ms") > 0.0, "{csv}");
    // Binding alone is part of shading, so it takes less time.
    assert!(col("bind_ms") > 0.0, "{csv}");
    // spots casts no rays: nothing is diced for them, and shading
    // without them is shading.
    assert_eq!(col("ray_triangles"), 0.0, "{csv}");
    assert_eq!(col("shade_without_rays_ms"), col("shade_ms"), "{csv}");
    assert!(col("bind_ms") < row[10].parse::<f64>().unwrap(), "{csv}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Images go only where they can be written, as PNG, and a failed write
/// leaves no file; a RIB's `Display` name stays under the output
/// directory unless allowed.
#[test]
fn outputs_are_checked_before_rendering_and_stay_where_asked() {
    let dir = super::scratch("cli-out");
    let d = dir.display().to_string();
    let render = |out: &str| {
        salt(&[
            "render",
            "examples/plastic.sl",
            "--size",
            "8x8",
            "--backend",
            "interp",
            "-o",
            out,
        ])
    };
    let (code, _, err) = render(&format!("{d}/x"));
    assert_eq!(code, 1);
    assert!(
        err.contains("the image format is chosen by the extension; Salt writes .png, .tif/.tiff (16-bit), .exr (float), .hdr (float)"),
        "{err}"
    );
    let (code, _, err) = render(&d);
    assert_eq!(code, 1);
    assert!(err.contains("is a directory; name the image file"), "{err}");
    let jpg = format!("{d}/x.jpg");
    let (code, _, err) = render(&jpg);
    assert_eq!(code, 1);
    assert!(
        err.contains("Salt writes .png, .tif/.tiff (16-bit), .exr (float), .hdr (float), not .jpg"),
        "{err}"
    );
    assert!(
        !std::path::Path::new(&jpg).exists(),
        "a failed render left {jpg}"
    );
    let (code, _, err) = render(&format!("{d}/ok.png"));
    assert_eq!(code, 0, "{err}");
    assert!(dir.join("ok.png").is_file());
    // A RIB naming an absolute Display: an error at the request...
    let rib = dir.join("escape.rib");
    std::fs::write(
        &rib,
        "Format 8 8 1\nDisplay \"/etc/salt-should-not-write.tif\" \"file\" \"rgba\"\nWorldBegin\nSphere 1 -1 1 360\nWorldEnd\n",
    )
    .unwrap();
    let r = rib.display().to_string();
    let (code, _, err) = salt(&["render", &r, "--backend", "interp"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("escape.rib:2:1") && err.contains("would write outside the output directory"),
        "{err}"
    );
    assert!(!std::path::Path::new("/etc/salt-should-not-write.png").exists());
    // ...and a relative one lands under --out-dir.
    std::fs::write(
        &rib,
        "Format 8 8 1\nDisplay \"frames/ball.tif\" \"file\" \"rgba\"\nWorldBegin\nSphere 1 -1 1 360\nWorldEnd\n",
    )
    .unwrap();
    let (code, _, err) = salt(&["render", &r, "--backend", "interp", "--out-dir", &d]);
    assert_eq!(code, 0, "{err}");
    // The Display name's format is kept: a TIFF, as the scene asks.
    assert!(dir.join("frames/ball.tif").is_file(), "{err}");
    let tiff = image::open(dir.join("frames/ball.tif")).unwrap();
    assert_eq!((tiff.width(), tiff.height()), (8, 8));
    std::fs::remove_dir_all(&dir).ok();
}

/// `salt eval`: a header is a line of names; anything else that is not
/// numbers is an error with its line.
#[test]
fn eval_headers_are_names_and_bad_rows_are_errors() {
    let dir = super::scratch("cli-eval");
    let pts = dir.join("p.csv");
    std::fs::write(&pts, "1;2;3\n").unwrap();
    let p = pts.display().to_string();
    let (code, _, err) = salt(&["eval", "--dim", "3", "--backend", "interp", "--points", &p]);
    assert_eq!(code, 1);
    assert!(
        err.contains("line 1: expected 3 numbers, got `1;2;3`"),
        "{err}"
    );
    std::fs::write(&pts, "x,y,z\n0.5,0.25,0.125\n").unwrap();
    let (code, out, err) = salt(&["eval", "--dim", "3", "--backend", "interp", "--points", &p]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 2, "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A reader that stops early (`salt eval | head -1`) ends the output, not
/// the program: exit 0 and no panic on the closed pipe.
#[test]
fn eval_into_a_closed_pipe_is_not_a_panic() {
    use std::io::{Read, Write};
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_salt"))
        .args(["eval", "--dim", "1", "--backend", "interp"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("salt runs");
    // Far more output than a pipe buffers, so the writer meets the
    // closed end.
    let points: String = (0..200_000).map(|i| format!("{}.5\n", i % 1000)).collect();
    let mut stdin = child.stdin.take().unwrap();
    stdin.write_all(points.as_bytes()).unwrap();
    drop(stdin);
    let mut stdout = child.stdout.take().unwrap();
    let mut first = [0u8; 16];
    stdout.read_exact(&mut first).unwrap();
    drop(stdout);
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let status = child.wait().unwrap();
    assert_eq!(
        &first[..6],
        b"x,valu",
        "{}",
        String::from_utf8_lossy(&first)
    );
    assert!(status.success(), "{status}: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// Standard output that cannot be written (a full disk) is an error with
/// exit 1, not a panic and not a silent success.
#[test]
fn eval_into_a_full_device_is_an_error() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // no /dev/full on this system
    };
    let pts = std::env::temp_dir().join(format!("salt-cli-full-{}.csv", std::process::id()));
    std::fs::write(&pts, "0.5\n1.25\n2.75\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_salt"))
        .args(["eval", "--dim", "1", "--backend", "interp", "--points"])
        .arg(&pts)
        .stdout(full)
        .output()
        .expect("salt runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("error: cannot write to standard output"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    std::fs::remove_file(&pts).ok();
}

/// A missing texture warns (at the lookup, once) and the render goes on,
/// on either backend, as RenderMan renderers do.
#[test]
fn a_missing_texture_warns_and_the_render_goes_on() {
    let dir = super::scratch("cli-tex");
    let shader = dir.join("lookup.sl");
    std::fs::write(
        &shader,
        "surface lookup() {\n  Ci = 0.5 + texture(\"gone.tif\", s, t);\n  Oi = 1;\n}\n",
    )
    .unwrap();
    let out = dir.join("out.png");
    for backend in ["interp", "auto"] {
        let (code, _, err) = salt(&[
            "render",
            &shader.display().to_string(),
            "--size",
            "4x4",
            "--backend",
            backend,
            "-o",
            &out.display().to_string(),
        ]);
        assert_eq!(code, 0, "{backend}: {err}");
        assert_eq!(
            err.matches("warning[W002]: texture file `gone.tif` not found")
                .count(),
            1,
            "{err}"
        );
        assert!(err.contains("lookup.sl:2:14"), "{err}");
        let img = image::open(&out).unwrap().to_rgba8();
        assert!(
            img.pixels().all(|p| p[0] == 128 || p[0] == 0),
            "0.5 where the sphere is"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `--backend auto` shades on the CPU backend, saying why, when there is
/// no hardware GPU or the GPU cannot run the shader (here: 33 image
/// files, one more than the GPU backend binds); `--backend gpu` fails
/// with the reason.
#[test]
fn auto_falls_back_to_the_cpu_backend() {
    let dir = super::scratch("cli-auto");
    let shader = dir.join("many.sl");
    let lookups: String = (0..33)
        .map(|i| format!("  Ci += texture(\"t{i}.png\", s, t);\n"))
        .collect();
    std::fs::write(
        &shader,
        format!("surface many() {{\n  Ci = 0.25;\n{lookups}  Oi = 1;\n}}\n"),
    )
    .unwrap();
    let out = dir.join("out.png").display().to_string();
    let shader = shader.display().to_string();
    let run = |backend: &str| {
        salt(&[
            "render",
            &shader,
            "--size",
            "4x4",
            "--backend",
            backend,
            "-o",
            &out,
        ])
    };
    let (code, _, err) = run("auto");
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("; rendering on the CPU backend"), "{err}");
    let gpu_required = std::env::var_os("SALT_REQUIRE_GPU").is_some_and(|v| v == "1");
    if gpu_required {
        let why = "33 image files in one shader (the GPU backend binds at most 32)";
        let (code, _, err) = run("gpu");
        assert_eq!(code, 1);
        assert!(err.contains(why), "{err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Runs salt in `dir` under an address-space limit of `kib` KiB (the
/// shell's `ulimit -v`), so that a regression to unbounded memory fails
/// here instead of taking the machine down. Returns (exit code, stderr).
fn salt_limited(kib: u64, dir: &std::path::Path, args: &[&str]) -> (i32, String) {
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_salt"))
        .args(args)
        .current_dir(dir)
        .env("XDG_RUNTIME_DIR", "/tmp")
        .output()
        .expect("sh runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// The inputs that used to need gigabytes (an inlining bomb 5.9 GB, a
/// macro-argument bomb until allocation failed, a 4096x4096 render 5 GB,
/// tracing one pixel of a 16384x16384 frame 4 GB, a mesh count of 1e12
/// minutes of work) run under a 1 GB address-space limit: each ends
/// with its diagnostic, or renders, within it.
#[test]
fn hostile_inputs_run_under_a_one_gigabyte_limit() {
    let dir = super::scratch("cli-ulimit");
    let mut inlining = String::from("float f0(float x) { return x * 1.5; }\n");
    for k in 1..=22 {
        inlining.push_str(&format!(
            "float f{k}(float x) {{ return f{p}(x) + f{p}(x); }}\n",
            p = k - 1
        ));
    }
    inlining.push_str("surface s() { Ci = f22(s); }\n");
    std::fs::write(dir.join("inlining.sl"), inlining).unwrap();
    let mut macros: String = (0..30)
        .map(|k| format!("#define m{k}(x) m{}(x x)\n", k + 1))
        .collect();
    macros.push_str("#define m30(x) x\nsurface s() { float a = 1; Ci = m0(a); }\n");
    std::fs::write(dir.join("macros.sl"), macros).unwrap();
    std::fs::write(
        dir.join("mesh.rib"),
        "WorldBegin\nPointsGeneralPolygons [1e12] [3] [0 1 2] \"P\" [0 0 0 1 0 0 0 1 0]\nWorldEnd\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("flat.sl"),
        "surface flat() { Ci = color(s, t, 0.5); Oi = 1; }\n",
    )
    .unwrap();
    const LIMIT_KIB: u64 = 1 << 20;
    for (args, message) in [
        (
            &["check", "inlining.sl"][..],
            "error[L001]: the shader grows past 500000 operations while inlining",
        ),
        (&["check", "macros.sl"], "error[P006]: macro expansion too large"),
        (
            &["check", "mesh.rib"],
            "error[R003]: `PointsGeneralPolygons`: loop counts must be whole numbers from 0 to 10^9",
        ),
    ] {
        let (code, err) = salt_limited(LIMIT_KIB, &dir, args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(err.contains(message), "{args:?}: {err}");
    }
    let (code, err) = salt_limited(
        LIMIT_KIB,
        &dir,
        &[
            "debug",
            "flat.sl",
            "--pixel",
            "8192,8192",
            "--size",
            "16384x16384",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let (code, err) = salt_limited(
        LIMIT_KIB,
        &dir,
        &[
            "render",
            "flat.sl",
            "--size",
            "4096x4096",
            "--backend",
            "interp",
            "-o",
            "big.png",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let image = image::open(dir.join("big.png")).unwrap();
    assert_eq!((image.width(), image.height()), (4096, 4096));
    std::fs::remove_dir_all(&dir).ok();
}

/// A shader that is not a surface renders in its preview scene, saying
/// what was added; partners are for single shaders only.
#[test]
fn every_shader_type_renders_on_its_own() {
    let dir = super::scratch("cli-preview");
    for (file, says) in [
        (
            "examples/dented.sl",
            "is a displacement shader; shown on the default scene with surface `plastic`",
        ),
        (
            "stdlib/shaders/spotlight.sl",
            "is a light shader; shown on the default scene with surface `matte`",
        ),
        (
            "stdlib/shaders/fog.sl",
            "is a volume shader; shown on the default scene with surface `matte`, a wall behind",
        ),
        (
            "examples/vignette.sl",
            "is an imager shader; shown on the default scene with surface `matte`",
        ),
    ] {
        let out = dir.join("preview.png");
        let (code, _, err) = salt(&[
            "render",
            file,
            "--size",
            "16x16",
            "--backend",
            "interp",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{file}: {err}");
        assert!(err.contains(says), "{file}: {err}");
        assert_eq!(image::open(&out).unwrap().width(), 16);
    }
    let out = dir.join("partners.png");
    let (code, _, err) = salt(&[
        "render",
        "examples/plastic.sl",
        "--light",
        "spotlight",
        "--displacement",
        "dented",
        "--size",
        "16x16",
        "--backend",
        "interp",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("with light `spotlight`, displacement `dented`"),
        "{err}"
    );
    let (code, _, err) = salt(&["render", "examples/spots.rib", "--surface", "matte"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("--surface, --displacement and --light are for a single shader"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A RIB of several frames renders each to its own Display name, or the
/// one --frame names; a frame it does not have is an error that lists
/// those it has.
#[test]
fn frames_render_one_by_one_or_as_asked() {
    let dir = super::scratch("cli-frames");
    let mut rib = String::from("Format 8 8 1\nProjection \"perspective\" \"fov\" [40]\n");
    for (n, c) in [(1, "1 0 0"), (2, "0 1 0"), (5, "0 0 1")] {
        rib.push_str(&format!(
            "FrameBegin {n}\nDisplay \"frame{n}.png\" \"file\" \"rgba\"\nWorldBegin\nTranslate 0 0 5\nColor [{c}]\nSurface \"constant\"\nSphere 3 -3 3 360\nWorldEnd\nFrameEnd\n"
        ));
    }
    let scene = dir.join("frames.rib");
    std::fs::write(&scene, rib).unwrap();
    let (s, d) = (scene.to_str().unwrap(), dir.to_str().unwrap());
    let (code, _, err) = salt(&["render", s, "--backend", "interp", "--out-dir", d]);
    assert_eq!(code, 0, "{err}");
    let centre = |n: u32| {
        let img = image::open(dir.join(format!("frame{n}.png")))
            .unwrap()
            .to_rgba8();
        img.get_pixel(4, 4).0
    };
    assert_eq!(
        (centre(1), centre(2), centre(5)),
        ([255, 0, 0, 255], [0, 255, 0, 255], [0, 0, 255, 255])
    );
    for n in [1, 2, 5] {
        std::fs::remove_file(dir.join(format!("frame{n}.png"))).unwrap();
    }
    let (code, _, err) = salt(&[
        "render",
        s,
        "--backend",
        "interp",
        "--frame",
        "2",
        "--out-dir",
        d,
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(centre(2), [0, 255, 0, 255]);
    assert!(!dir.join("frame1.png").exists() && !dir.join("frame5.png").exists());
    let (code, _, err) = salt(&["render", s, "--frame", "3"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("has no frame 3 (its frames: 1, 2, 5)"),
        "{err}"
    );
    let (code, _, err) = salt(&["render", s, "-o", "x.png"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("has 3 frames; name one with --frame N"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// On a fresh machine (no XDG_RUNTIME_DIR) the first command's stderr is
/// Salt's own: no "error:" line from the window-system probe; and the
/// output's extension picks its format.
#[test]
fn stderr_is_quiet_and_outputs_take_their_format_from_the_extension() {
    let dir = super::scratch("cli-formats");
    let out = dir.join("noises.png");
    let run = Command::new(env!("CARGO_BIN_EXE_salt"))
        .args(["render", "examples/noises.rib", "--size", "40x40", "-o"])
        .arg(&out)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .expect("salt runs");
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{err}");
    assert!(!err.lines().any(|l| l.starts_with("error:")), "{err}");
    for (name, kind) in [
        ("ball.exr", image::ImageFormat::OpenExr),
        ("ball.tif", image::ImageFormat::Tiff),
        ("ball.hdr", image::ImageFormat::Hdr),
    ] {
        let file = dir.join(name);
        let (code, _, err) = salt(&[
            "render",
            "examples/plastic.sl",
            "--size",
            "16x12",
            "--backend",
            "interp",
            "-o",
            file.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        let reader = image::ImageReader::open(&file)
            .unwrap()
            .with_guessed_format()
            .unwrap();
        assert_eq!(reader.format(), Some(kind), "{name}");
        assert_eq!(reader.decode().unwrap().width(), 16, "{name}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `salt --version`, shell completions, and `salt compile -o x.wgsl`
/// choosing WGSL by the extension.
#[test]
fn version_completions_and_compile_by_extension() {
    let (code, out, _) = salt(&["--version"]);
    assert_eq!(code, 0);
    assert_eq!(out.trim(), format!("salt {}", env!("CARGO_PKG_VERSION")));
    let (code, out, err) = salt(&["completions", "bash"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("render") && out.contains("--frame"), "{out}");
    let dir = super::scratch("cli-compile");
    let wgsl = dir.join("plastic.wgsl");
    let (code, _, err) = salt(&[
        "compile",
        "examples/plastic.sl",
        "-o",
        wgsl.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&wgsl).unwrap();
    assert!(text.contains("@compute"), "{text}");
    let ir = dir.join("plastic.ir");
    let (code, _, err) = salt(&["compile", "examples/plastic.sl", "-o", ir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(!std::fs::read_to_string(&ir).unwrap().contains("@compute"));
    std::fs::remove_dir_all(&dir).ok();
}

/// `salt watch` renders, then renders again when the shader changes.
#[test]
fn watch_renders_again_when_the_shader_changes() {
    let dir = super::scratch("cli-watch");
    let shader = dir.join("flat.sl");
    std::fs::write(&shader, "surface flat() { Ci = 0.25; Oi = 1; }\n").unwrap();
    let out = dir.join("out.png");
    let mut child = Command::new(env!("CARGO_BIN_EXE_salt"))
        .args([
            "watch",
            "flat.sl",
            "-o",
            "out.png",
            "--size",
            "8x8",
            "--backend",
            "interp",
        ])
        .args(["--max-renders", "2"])
        .current_dir(&dir)
        .env("XDG_RUNTIME_DIR", "/tmp")
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("salt runs");
    let centre = || {
        image::open(&out)
            .ok()
            .map(|i| i.to_rgba8().get_pixel(4, 4).0[0])
    };
    let start = std::time::Instant::now();
    while centre().is_none() {
        assert!(start.elapsed().as_secs() < 60, "no first render");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert_eq!(centre(), Some(64));
    std::fs::write(&shader, "surface flat() { Ci = 0.75; Oi = 1; }\n").unwrap();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success());
            break;
        }
        if start.elapsed().as_secs() > 60 {
            child.kill().ok();
            panic!("no second render");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert_eq!(centre(), Some(191));
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    assert_eq!(err.matches("watch: rendered in").count(), 2, "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `salt fidelity` against a stand-in for Aqsis whose `aqsis` is Salt
/// itself (and whose `aqsl` only writes the compiled file): every shader
/// compares `exact`, imagers are skipped, and a folder without Aqsis in
/// it is an error that says what `--aqsis` wants.
#[test]
fn fidelity_compares_each_shader_with_a_reference_renderer() {
    use std::os::unix::fs::PermissionsExt;
    let (code, _, err) = salt(&["fidelity", "examples/matte.sl", "--aqsis", "/nonexistent"]);
    assert_eq!(code, 1);
    assert!(err.contains("has no `aqsis`"), "{err}");
    let bin = super::scratch("fidelity-bin");
    let salt_exe = env!("CARGO_BIN_EXE_salt");
    for (tool, script) in [
        (
            "aqsl",
            "#!/bin/sh\nwhile [ $# -gt 0 ]; do [ \"$1\" = -o ] && touch \"$2\"; shift; done\n"
                .to_string(),
        ),
        (
            "aqsis",
            format!("#!/bin/sh\nexec \"{salt_exe}\" render scene.rib -o aqsis.tif\n"),
        ),
    ] {
        let path = bin.join(tool);
        std::fs::write(&path, script).unwrap();
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    let (code, table, err) = salt(&[
        "fidelity",
        "stdlib/shaders/plastic.sl",
        "stdlib/shaders/spotlight.sl",
        "examples/vignette.sl",
        "--aqsis",
        bin.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    for row in [
        "| plastic | surface | 1.000 |",
        "| spotlight | light | 1.000 |",
    ] {
        let line = table
            .lines()
            .find(|l| l.starts_with(row))
            .unwrap_or_else(|| panic!("{table}"));
        assert!(line.ends_with("| 0.0 | 0.0% | exact |"), "{line}");
    }
    assert!(table.contains("| vignette | imager |"), "{table}");
    assert!(
        table.ends_with("3 shaders; exact: 2, skipped: 1\n"),
        "{table}"
    );
    std::fs::remove_dir_all(&bin).unwrap();
}

/// A shader the GPU backend cannot run (it builds strings as it runs)
/// is refused on `--backend gpu` with a diagnostic at the call, file,
/// line and column, and exit 1; the CPU backend renders it.
#[test]
fn the_gpu_refuses_a_string_built_at_run_time_at_its_place() {
    let shader = "tests/conformance/strings_built_at_run_time.sl";
    let out = std::env::temp_dir().join(format!("salt-refuse-{}.png", std::process::id()));
    let out = out.to_str().unwrap();
    let (code, _, err) = salt(&["render", shader, "--backend", "cpu", "-o", out]);
    assert_eq!(code, 0, "{err}");
    if std::env::var_os("SALT_REQUIRE_GPU").is_some_and(|v| v == "1") {
        let (code, _, err) = salt(&["render", shader, "--backend", "gpu", "-o", out]);
        assert_eq!(code, 1, "{err}");
        assert!(err.contains("error[W001]: the GPU backend does not support building a string as the shader runs"), "{err}");
        assert!(
            err.contains(&format!("{shader}:12:16")),
            "at `concat(`: {err}"
        );
        assert!(
            err.contains("help: use --backend cpu or --backend interp"),
            "{err}"
        );
    }
    std::fs::remove_file(out).ok();
}
