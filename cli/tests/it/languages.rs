//! `salt compile --emit glsl|hlsl|msl|spv`: every gallery shader and
//! standard shader's kernel in each language naga writes, GLSL checked by
//! Khronos' reference compiler (`glslangValidator`, Debian's
//! glslang-tools) and SPIR-V by `spirv-val` (spirv-tools); HLSL and Metal,
//! which no tool here compiles, through naga's writers with their entry
//! point and bindings.

use super::salt;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The shaders: the gallery's and the standard ones, and one reading a
/// noise texture and its sampler (`olano-texture`).
/// (`tag` names the test's own scratch folder for it.)
fn shaders(tag: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let textured = super::scratch(tag).join("textured.sl");
    std::fs::write(
        &textured,
        "surface textured() { Ci = noise(\"olano-texture\", P * 3); }\n",
    )
    .unwrap();
    let mut out = vec![textured];
    for dir in ["examples", "stdlib/shaders"] {
        for e in std::fs::read_dir(root.join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "sl") {
                out.push(p);
            }
        }
    }
    out.sort();
    assert!(out.len() > 20, "{out:?}");
    out
}

/// Whether `tool` runs here; panics where CI requires it.
fn have(tool: &str) -> bool {
    if Command::new(tool).arg("--version").output().is_ok() {
        return true;
    }
    assert!(
        std::env::var_os("SALT_REQUIRE_CLIENTS").is_none(),
        "SALT_REQUIRE_CLIENTS is set but `{tool}` is missing (apt-get install glslang-tools spirv-tools)"
    );
    eprintln!("skipped: needs {tool}");
    false
}

/// `salt compile ARGS` exits 1 with an error that says `says`.
fn refused(args: &[&str], says: &str) {
    let (code, _, err) = salt(args);
    assert_eq!(code, 1, "{args:?}");
    assert!(err.contains(says), "{args:?}: {err}");
}

fn compile_to(shader: &Path, out: &Path, extra: &[&str]) {
    let mut args = vec![
        "compile",
        shader.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    let (code, _, err) = salt(&args);
    assert_eq!(code, 0, "{}: {err}", shader.display());
}

#[test]
fn every_shader_is_valid_glsl_and_spirv() {
    let dir = super::scratch("languages");
    let (glslang, spirv_val) = (have("glslangValidator"), have("spirv-val"));
    for shader in shaders("languages-textured") {
        let name = shader.file_stem().unwrap().to_str().unwrap().to_string();
        // GLSL 4.50 and ES 3.10, by extension and by flag.
        for (file, extra) in [
            (format!("{name}.comp"), vec![]),
            (format!("{name}.es.comp"), vec!["--glsl-version", "310es"]),
        ] {
            let out = dir.join(file);
            compile_to(&shader, &out, &extra);
            let text = std::fs::read_to_string(&out).unwrap();
            let version = if extra.is_empty() {
                "#version 450 core"
            } else {
                "#version 310 es"
            };
            assert!(
                text.starts_with(version),
                "{name}: {}",
                &text[..40.min(text.len())]
            );
            if glslang {
                let run = Command::new("glslangValidator").arg(&out).output().unwrap();
                assert!(
                    run.status.success(),
                    "{name}: glslangValidator refuses {}:\n{}",
                    out.display(),
                    String::from_utf8_lossy(&run.stdout)
                );
            }
        }
        let spv = dir.join(format!("{name}.spv"));
        compile_to(&shader, &spv, &[]);
        let bytes = std::fs::read(&spv).unwrap();
        assert_eq!(
            &bytes[..4],
            &0x0723_0203u32.to_le_bytes(),
            "{name}: the SPIR-V magic"
        );
        if spirv_val {
            let run = Command::new("spirv-val").arg(&spv).output().unwrap();
            assert!(
                run.status.success(),
                "{name}: spirv-val refuses {}:\n{}",
                spv.display(),
                String::from_utf8_lossy(&run.stderr)
            );
        }
        // HLSL and Metal: the entry point and the storage bindings.
        for (ext, entry, binding) in [
            ("hlsl", "void main(", "register(u3)"),
            ("metal", "kernel void main_(", "& outputs [[buffer(3)]]"),
        ] {
            let out = dir.join(format!("{name}.{ext}"));
            compile_to(&shader, &out, &[]);
            let text = std::fs::read_to_string(&out).unwrap();
            assert!(text.contains(entry), "{name}.{ext} has no `{entry}`");
            assert!(text.contains(binding), "{name}.{ext} has no `{binding}`");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Binary SPIR-V needs a file, and a scene of several objects cannot be
/// one SPIR-V module: both are said, with exit 1.
#[test]
fn spirv_needs_a_file_and_one_kernel() {
    let (code, out, err) = salt(&["compile", "stdlib/shaders/matte.sl", "--emit", "spv"]);
    assert_eq!(code, 1);
    assert!(out.is_empty());
    assert_eq!(
        err,
        "error: --emit spv writes binary SPIR-V: name a file with -o\n"
    );
    let dir = super::scratch("languages-rib");
    let out = dir.join("scene.spv");
    refused(
        &[
            "compile",
            "examples/noises.rib",
            "-o",
            out.to_str().unwrap(),
        ],
        "one kernel per file",
    );
    // GLSL of a scene: each object's kernel, one after the other.
    let (code, text, err) = salt(&["compile", "examples/noises.rib", "--emit", "glsl"]);
    assert_eq!(code, 0, "{err}");
    assert!(text.matches("#version 450 core").count() > 1, "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Parses and validates WGSL with naga, as wgpu would.
fn naga_accepts(wgsl: &str) -> Result<(), String> {
    let module = naga::front::wgsl::parse_str(wgsl).map_err(|e| e.emit_to_string(wgsl))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map(|_| ())
    .map_err(|e| format!("{e:?}"))
}

/// Every shader as a function module validates on its own, with its
/// resources where the flags put them and nothing of Salt's bound at
/// group 0 besides.
#[test]
fn every_shader_is_a_function_module() {
    for shader in shaders("modules-textured") {
        let (code, wgsl, err) = salt(&[
            "compile",
            shader.to_str().unwrap(),
            "--emit",
            "wgsl-module",
            "--bind-group",
            "2",
            "--first-binding",
            "4",
        ]);
        let name = shader.display();
        assert_eq!(code, 0, "{name}: {err}");
        assert!(
            wgsl.contains("fn salt_shade(g: SaltInputs) -> SaltOutputs"),
            "{name}"
        );
        assert!(!wgsl.contains("@compute"), "{name}: an entry point");
        assert!(
            !wgsl.contains("@group(0)"),
            "{name}: a binding of Salt's in group 0"
        );
        for line in wgsl.lines().filter(|l| l.starts_with("@group")) {
            assert!(line.starts_with("@group(2) @binding("), "{name}: {line}");
        }
        naga_accepts(&wgsl).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

/// The contract: a fragment shader written against the documented
/// `SaltInputs` fields calls `salt_shade` and reads `SaltOutputs.Ci`,
/// beside a binding of its own in group 0; with `--tables private` the
/// noise tables need no binding at all.
#[test]
fn a_fragment_shader_calls_salt_shade() {
    let fragment = "
@group(0) @binding(0) var<uniform> to_shader: mat4x4<f32>;

struct Varyings {
    @builtin(position) position: vec4<f32>,
    @location(0) p: vec3<f32>,
    @location(1) n: vec3<f32>,
}

@fragment
fn fs_main(v: Varyings) -> @location(0) vec4<f32> {
    var g: SaltInputs;
    g.P = v.p;
    g.N = v.n;
    g.Ng = v.n;
    g.I = v.p;
    g.Os = vec3<f32>(1.0);
    g.space_inv_shader = to_shader;
    let o = salt_shade(g);
    return vec4<f32>(o.Ci, 1.0);
}
";
    for extra in [&["--bind-group", "1"][..], &["--tables", "private"][..]] {
        let mut args = vec!["compile", "examples/marble.sl", "--emit", "wgsl-module"];
        args.extend(extra);
        let (code, module, err) = salt(&args);
        assert_eq!(code, 0, "{err}");
        let header: Vec<&str> = module.lines().take_while(|l| l.starts_with("//")).collect();
        for field in [
            "P: vec3<f32>",
            "space_inv_shader: mat4x4<f32>",
            "Ci: vec3<f32>",
        ] {
            assert!(
                header
                    .iter()
                    .any(|l| l.trim_start_matches("//").trim() == field),
                "the header lists `{field}`: {header:#?}"
            );
        }
        let private = extra.contains(&"private");
        assert_eq!(
            module.contains("salt_tables: array<u32>"),
            !private,
            "{module}"
        );
        naga_accepts(&format!("{module}\n{fragment}")).unwrap_or_else(|e| panic!("{extra:?}: {e}"));
    }
    // An import path for naga_oil comes first.
    let (code, module, _) = salt(&[
        "compile",
        "stdlib/shaders/matte.sl",
        "--emit",
        "wgsl-module",
        "--import-path",
        "salt::matte",
    ]);
    assert_eq!(code, 0);
    assert!(
        module.starts_with("#define_import_path salt::matte\n"),
        "{module}"
    );
}

/// Bindings past WebGPU's limits (and past u32) are refused with exit 1,
/// never a panic; the last binding that fits is taken.
#[test]
fn module_bindings_stay_within_webgpu_limits() {
    let module = |flag: &str, value: &str| {
        salt(&[
            "compile",
            "examples/marble.sl",
            "--emit",
            "wgsl-module",
            flag,
            value,
        ])
    };
    let (code, out, _) = module("--first-binding", "999");
    assert_eq!(code, 0);
    assert!(out.contains("@group(0) @binding(999)"), "{out}");
    for (flag, value, says) in [
        (
            "--first-binding",
            "1000",
            "its 1 resource(s) from binding 1000 pass 999",
        ),
        (
            "--first-binding",
            "4294967295",
            "its 1 resource(s) from binding 4294967295 pass 999",
        ),
        (
            "--bind-group",
            "8",
            "bind group 8 (WebGPU devices have at most 8 groups",
        ),
    ] {
        let (code, out, err) = module(flag, value);
        assert_eq!(code, 1, "{flag} {value}: {err}");
        assert!(out.is_empty());
        assert!(
            err.starts_with(&format!("error: cannot bind the module as asked: {says}")),
            "{flag} {value}: {err}"
        );
    }
    // GLSL's bindings (naga's map) end at 255: a module bound past it is
    // refused rather than truncated.
    for (first, ok) in [("255", true), ("256", false)] {
        let (code, out, err) = salt(&[
            "compile",
            "examples/marble.sl",
            "--emit",
            "glsl-module",
            "--first-binding",
            first,
        ]);
        if ok {
            assert_eq!(code, 0, "{err}");
            assert!(out.contains("binding = 255"), "{out}");
        } else {
            assert_eq!(code, 1);
            assert_eq!(
                err,
                "error: cannot bind the module as asked: binding 256 in GLSL (naga writes GLSL bindings up to 255)\n"
            );
        }
    }
}

/// The function module in GLSL, pasted after a shader's own `#version`
/// and before its own `main`, compiles with glslangValidator: GLSL 4.50
/// for every shader, and GLSL ES 3.00 (WebGL 2) with the tables private,
/// but for shaders that cast rays: their ray scene is a storage buffer,
/// which GLSL ES 3.00 lacks, and they are refused with that reason.
#[test]
fn every_shader_is_a_glsl_function_module() {
    if !have("glslangValidator") {
        return;
    }
    let dir = super::scratch("glsl-modules");
    let mut refused_for_rays = Vec::new();
    for shader in shaders("glsl-modules-textured") {
        let name = shader.file_stem().unwrap().to_str().unwrap().to_string();
        for (version, extra, prelude) in [
            ("450", vec![], "#version 450 core\n"),
            (
                "300es",
                vec!["--tables", "private"],
                "#version 300 es\nprecision highp float;\nprecision highp int;\n",
            ),
        ] {
            let mut args = vec![
                "compile",
                shader.to_str().unwrap(),
                "--emit",
                "glsl-module",
                "--glsl-version",
                version,
            ];
            args.extend(extra);
            let (code, module, err) = salt(&args);
            if version == "300es" && err.contains("casts rays") {
                let source = std::fs::read_to_string(&shader).unwrap();
                assert!(
                    ["shadow(", "occlusion(", "transmission("]
                        .iter()
                        .any(|call| source.contains(call)),
                    "{name} casts no rays: {err}"
                );
                assert_eq!(code, 1, "{name}: {err}");
                refused_for_rays.push(name.clone());
                continue;
            }
            assert_eq!(code, 0, "{name} {version}: {err}");
            assert!(!module.contains("#version"), "{name}: {module}");
            assert!(
                module.contains("SaltOutputs salt_shade(SaltInputs g)"),
                "{name}"
            );
            let text = format!(
                "{prelude}{module}\nlayout(location = 0) out vec4 color;\nvoid main() {{\n    SaltInputs g;\n    SaltOutputs o = salt_shade(g);\n    color = vec4(1.0);\n}}\n"
            );
            let file = dir.join(format!("{name}.{version}.frag"));
            std::fs::write(&file, text).unwrap();
            let run = Command::new("glslangValidator")
                .arg(&file)
                .output()
                .unwrap();
            assert!(
                run.status.success(),
                "{name} {version}: glslangValidator refuses {}:\n{}",
                file.display(),
                String::from_utf8_lossy(&run.stdout)
            );
        }
    }
    assert!(
        refused_for_rays.contains(&"shadowpoint".to_string()),
        "{refused_for_rays:?}"
    );
    // `-o x.frag` asks for the function module by its extension.
    let frag = dir.join("marble.frag");
    compile_to(Path::new("examples/marble.sl"), &frag, &[]);
    let text = std::fs::read_to_string(&frag).unwrap();
    assert!(
        text.contains("SaltOutputs salt_shade(SaltInputs g)"),
        "{text}"
    );
    assert!(!text.contains("#version"), "{text}");
    // ES 3.00 has no storage buffers: a module whose tables need one says so.
    refused(
        &[
            "compile",
            "examples/marble.sl",
            "--emit",
            "glsl-module",
            "--glsl-version",
            "300es",
        ],
        "--tables private",
    );
    // Nor compute shaders: the kernel form is refused, naming the module.
    refused(
        &[
            "compile",
            "stdlib/shaders/matte.sl",
            "--emit",
            "glsl",
            "--glsl-version",
            "300es",
        ],
        "--emit glsl-module",
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The function module in HLSL and Metal, through naga's writers (no tool
/// here compiles either): HLSL's resources in the register space of the
/// bind group asked for, Metal's as `salt_shade`'s trailing parameters;
/// neither has an entry point. Metal refuses private tables, naming the
/// flag that works.
#[test]
fn every_shader_is_an_hlsl_and_metal_function_module() {
    for shader in shaders("hlsl-msl-modules-textured") {
        let name = shader.display();
        let at = ["--bind-group", "2", "--first-binding", "4"];
        let mut args = vec!["compile", shader.to_str().unwrap(), "--emit", "hlsl-module"];
        args.extend(at);
        let (code, hlsl, err) = salt(&args);
        assert_eq!(code, 0, "{name}: {err}");
        assert!(
            hlsl.contains("SaltOutputs salt_shade(SaltInputs g)"),
            "{name}"
        );
        assert!(!hlsl.contains("[numthreads"), "{name}: an entry point");
        for line in hlsl.lines().filter(|l| l.contains(": register(")) {
            assert!(line.contains(", space2)"), "{name}: {line}");
        }
        args[3] = "msl-module";
        let (code, msl, err) = salt(&args);
        assert_eq!(code, 0, "{name}: {err}");
        assert!(
            msl.contains("SaltOutputs salt_shade(\n    SaltInputs g"),
            "{name}"
        );
        assert!(!msl.contains("kernel void"), "{name}: an entry point");
        if msl.contains("salt_tables") {
            assert!(msl.contains(" const& salt_tables,"), "{name}");
        }
    }
    refused(
        &[
            "compile",
            "examples/marble.sl",
            "--emit",
            "msl-module",
            "--tables",
            "private",
        ],
        "--tables storage",
    );
    let (code, hlsl, err) = salt(&[
        "compile",
        "examples/marble.sl",
        "--emit",
        "hlsl-module",
        "--tables",
        "private",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!hlsl.contains("register("), "{hlsl}");
}

/// `--params uniform`: the shader's float and triple parameters are the
/// fields of `SaltParams`, read from a uniform bound after the module's
/// other resources, its defaults listed in the header; the module
/// validates in WGSL and compiles as GLSL. Only function modules of one
/// shader file take the flag.
#[test]
fn params_uniform_reads_saltparams() {
    let (code, wgsl, err) = salt(&[
        "compile",
        "stdlib/shaders/plastic.sl",
        "--emit",
        "wgsl-module",
        "--params",
        "uniform",
        "--bind-group",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    for line in [
        "//   @binding(0) salt_params: a uniform buffer of struct SaltParams",
        "//     Kd: f32 = 0.5",
        "//     specularcolor: vec3<f32> = 1, 1, 1",
        "@group(1) @binding(0) \nvar<uniform> salt_params: SaltParams;",
    ] {
        assert!(wgsl.contains(line), "{line}\n{wgsl}");
    }
    assert!(wgsl.contains("salt_params.roughness"), "{wgsl}");
    let inputs = &wgsl[wgsl.find("struct SaltInputs").unwrap()..];
    let inputs = &inputs[..inputs.find('}').unwrap()];
    assert!(!inputs.contains("Kd"), "{inputs}");
    naga_accepts(&wgsl).unwrap();
    if have("glslangValidator") {
        let (code, glsl, err) = salt(&[
            "compile",
            "examples/marble.sl",
            "--emit",
            "glsl-module",
            "--params",
            "uniform",
        ]);
        assert_eq!(code, 0, "{err}");
        let dir = super::scratch("params-uniform");
        let file = dir.join("marble.frag");
        let main = "layout(location = 0) out vec4 color;\nvoid main() {\n    SaltInputs g;\n    color = vec4(salt_shade(g).Ci, 1.0);\n}\n";
        std::fs::write(&file, format!("#version 450 core\n{glsl}\n{main}")).unwrap();
        let run = Command::new("glslangValidator")
            .arg(&file)
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stdout)
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
    refused(
        &[
            "compile",
            "examples/marble.sl",
            "--emit",
            "wgsl",
            "--params",
            "uniform",
        ],
        "is for the function modules",
    );
    refused(
        &[
            "compile",
            "examples/noises.rib",
            "--emit",
            "wgsl-module",
            "--params",
            "uniform",
        ],
        "is for one shader file",
    );
}
