//! The embedding API (`salt_compiler::CompiledShader`, `salt_runtime::api`):
//! errors with spans, parameter binding, bad input, and the two backends
//! on the same user-supplied points.

use salt_compiler::{CompileOptions, CompiledShader, ParamValue};
use salt_runtime::api::{run, Backend, Error, Points};

fn shader(src: &str) -> CompiledShader {
    CompiledShader::compile("api.sl", src, &CompileOptions::default()).unwrap()
}

#[test]
fn compile_errors_render_as_diagnostics() {
    let e = CompiledShader::compile(
        "bad.sl",
        "surface s() {\n  Ci = 1 +;\n}",
        &CompileOptions::default(),
    )
    .err()
    .unwrap();
    let text = e.to_string();
    assert!(text.contains("bad.sl:2:"), "{text}");
    let _: &dyn std::error::Error = &e;
    let s = shader("surface s(float Kd = 1) { Ci = Kd; }");
    let e = s
        .with_params(&[("Kx", ParamValue::Float(2.0))])
        .err()
        .unwrap();
    assert!(
        e.to_string()
            .contains("`Kx` is not a parameter of shader `s`"),
        "{e}"
    );
    assert!(e.to_string().contains("its parameters: Kd"), "{e}");
}

#[test]
fn parameters_bind_and_bad_points_are_errors() {
    let s = shader("surface s(float Kd = 1; color c = 1) { Ci = Kd * c * s; }");
    assert_eq!(
        s.params()
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>(),
        ["Kd", "c"]
    );
    let bound = s
        .with_params(&[
            ("Kd", ParamValue::Float(0.5)),
            ("c", ParamValue::Triple([1.0, 2.0, 4.0])),
        ])
        .unwrap();
    let mut pts = Points::new(3);
    pts.set_float("s", &[1.0, 2.0, 3.0]).unwrap();
    let out = run(&bound, &pts, Backend::Interpreter).unwrap();
    assert_eq!(out.triple("Ci", 2), Some([1.5, 3.0, 6.0]));
    assert!(matches!(pts.set_float("t", &[1.0]), Err(Error::Input(_))));
    let mut wrong = Points::new(3);
    wrong.set_triple("s", &[[0.0; 3]; 3]).unwrap();
    let e = run(&bound, &wrong, Backend::Interpreter).unwrap_err();
    assert!(e.to_string().contains("`s` is a float"), "{e}");
}

#[test]
fn endless_loops_are_errors_with_a_span() {
    let s = shader("surface s() {\n  float i = 0;\n  while (i >= 0) i += 1;\n  Ci = i;\n}");
    let e = run(&s, &Points::new(4), Backend::Interpreter).unwrap_err();
    assert!(e.to_string().contains("api.sl:3:"), "{e}");
}

/// Several shaders on the same 5,000 user points on both backends.
#[test]
fn gpu_and_interpreter_agree_on_user_points() {
    let Some(gpu) = salt_tests::gpu() else {
        return;
    };
    let n = 5000;
    let p: Vec<[f32; 3]> = (0..n)
        .map(|i| {
            let x = i as f32 * 0.37;
            [x.sin() * 9.0, x.cos() * 5.0, x * 0.01 - 20.0]
        })
        .collect();
    let mut pts = Points::new(n);
    pts.set_triple("P", &p).unwrap();
    pts.set_triple("N", &vec![[0.0, 0.0, -1.0]; n]).unwrap();
    pts.set_triple("I", &p).unwrap();
    pts.set_float(
        "s",
        &(0..n).map(|i| i as f32 / n as f32).collect::<Vec<_>>(),
    )
    .unwrap();
    for src in [
        "surface a() { Ci = color noise(P) * float snoise(\"olano\", P * 0.5); }",
        "surface b(float k = 3) { Ci = mix(color(1, 0, 0), color(0, 0, 1), smoothstep(0, 1, s * k)) * (1 + random()); }",
        "surface c() { normal Nf = faceforward(normalize(N), I); Ci = diffuse(Nf) + Du(s * s) * 0.1; }",
    ] {
        let s = shader(src);
        let a = run(&s, &pts, Backend::Interpreter).unwrap();
        let b = run(&s, &pts, Backend::Gpu(gpu)).unwrap();
        let (x, y) = (a.get("Ci").unwrap(), b.get("Ci").unwrap());
        let worst = x.iter().zip(y).map(|(p, q)| (p - q).abs()).fold(0.0f32, f32::max);
        let spread = x.iter().fold(0.0f32, |m, v| m.max(v.abs()));
        assert!(spread > 0.05, "{src}: Ci is flat");
        println!("{}: max |GPU - interp| = {worst:e}, max |Ci| = {spread}", s.name());
        assert!(worst <= 1e-4, "{src}: {worst}");
    }
}

/// `api::render` composites as scenes do: on the default sphere a surface
/// of `Oi` = 0.5 shows its far side, 0.5 + 0.25 at the centre, on every
/// backend.
#[test]
fn render_shows_the_far_side_through_a_transparent_surface() {
    let shader = CompiledShader::compile(
        "half.sl",
        "surface half() { Oi = 0.5; Ci = Oi * color(0, 0, 1); }",
        &CompileOptions::default(),
    )
    .unwrap();
    let mut backends = vec![Backend::Interpreter, Backend::Cpu];
    if let Some(g) = salt_tests::gpu() {
        backends.push(Backend::Gpu(g));
    }
    for backend in backends {
        let image = salt_runtime::api::render(
            &shader,
            9,
            9,
            salt_runtime::scene::Primitive::Sphere,
            backend,
        )
        .unwrap();
        let centre = image.rgba[4 * 9 + 4];
        assert!(
            (centre[2] - 0.75).abs() < 1e-5 && (centre[3] - 0.75).abs() < 1e-5,
            "{centre:?}"
        );
    }
}

/// Compiled with its parameters as inputs, a shader bound to different
/// strings (and numbers) keeps one kernel: `with_params` gives the same
/// IR, which the CPU backend and the GPU compile once, and each binding
/// shades by its own values through `run` and `render`, on every
/// backend. A string no literal of the shader holds equals none of them.
#[test]
fn parameters_bound_as_inputs_keep_one_kernel() {
    let mut opts = CompileOptions::default();
    opts.lower.params_as_inputs = true;
    opts.lower.params = vec![
        ("kind".into(), ParamValue::Str("red".into())),
        ("gain".into(), ParamValue::Float(1.0)),
    ];
    let src = "surface pick(string kind = \"plain\"; float gain = 1) {
        color c = 0.25;
        if (kind == \"red\") c = color(1, 0, 0);
        else if (kind == \"green\") c = color(0, 1, 0);
        Ci = c * gain;
        Oi = 1;
    }";
    let red = CompiledShader::compile("pick.sl", src, &opts).unwrap();
    let green = red
        .with_params(&[
            ("kind", ParamValue::Str("green".into())),
            ("gain", ParamValue::Float(0.5)),
        ])
        .unwrap();
    let other = red
        .with_params(&[("kind", ParamValue::Str("blue".into()))])
        .unwrap();
    assert!(
        red.ir() == green.ir() && red.ir() == other.ir(),
        "one kernel"
    );
    let mut backends = vec![Backend::Interpreter, Backend::Cpu, Backend::CpuScalar];
    backends.extend(salt_tests::gpu().map(Backend::Gpu));
    let points = Points::new(2);
    for backend in backends {
        for (shader, want) in [
            (&red, [1.0, 0.0, 0.0]),
            (&green, [0.0, 0.5, 0.0]),
            (&other, [0.25, 0.25, 0.25]),
        ] {
            let out = run(shader, &points, backend).unwrap();
            assert_eq!(out.triple("Ci", 1), Some(want), "{backend:?}");
            let image = salt_runtime::api::render(
                shader,
                2,
                2,
                salt_runtime::scene::Primitive::Plane,
                backend,
            )
            .unwrap();
            assert_eq!(&image.rgba[0][..3], &want, "{backend:?}: render");
        }
    }
}
