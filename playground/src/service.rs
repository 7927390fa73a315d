//! The shader service behind the page: each request compiles the user's
//! source (only the embedded stdlib can be `#include`d: a service reads
//! no files of the machine it runs on), and answers diagnostics, a PNG
//! rendered on the CPU, the data the page needs to shade on WebGPU itself,
//! or a pixel's trace. Every answer is bounded: source size and nesting by
//! the compiler's limits, image size by [`MAX_SIDE`], loops by the
//! interpreter's budget, a trace by [`MAX_TRACE_EVENTS`], time (compiling
//! and shading) and memory by the server ([`crate::Limits`]). Texture
//! lookups read no file: the playground's shaders see black textures,
//! with a warning.

use salt_compiler::diag::{Diagnostic, Severity, SourceMap};
use salt_compiler::ir::opt::OptLevel;
use salt_compiler::lower::{DefaultValue, ParamValue, SceneQueries};
use salt_compiler::preprocess::SearchPath;
use salt_compiler::{Compilation, CompileOptions};
use salt_runtime::backend::LOOP_BUDGET;
use salt_runtime::kernel::{RunError, RunOptions};
use salt_runtime::render;
use salt_runtime::scene::{Primitive, Scene};
use salt_runtime::texture::TextureCache;
use serde_json::{json, Value};

/// The largest image side the service renders.
pub const MAX_SIDE: usize = 512;
/// The name the user's source has in diagnostics.
pub const SOURCE_NAME: &str = "playground.sl";
/// The most events a debug trace holds (a trace past it ends with a
/// `truncated` event): about 10 MB of JSON.
pub const MAX_TRACE_EVENTS: usize = 100_000;

/// A request the page sends: the source, parameter values, the image.
pub struct Job {
    pub source: String,
    pub params: Vec<(String, ParamValue)>,
    pub width: usize,
    pub height: usize,
    /// When compiling and shading must stop ([`RunOptions::deadline`]).
    pub deadline: Option<std::time::Instant>,
    /// The most working memory shading may take ([`RunOptions::max_memory`];
    /// `None`: the runtime's default).
    pub memory: Option<usize>,
}

/// An answer: a status code, a content type and the body.
pub struct Reply {
    pub status: u16,
    pub content_type: &'static str,
    pub body: Vec<u8>,
    /// Which path shaded the picture (`X-Salt-Path`), for renders.
    pub path: Option<&'static str>,
}

impl Reply {
    pub fn json(status: u16, v: Value) -> Reply {
        Reply {
            status,
            content_type: "application/json",
            body: v.to_string().into_bytes(),
            path: None,
        }
    }

    pub fn error(status: u16, message: impl Into<String>) -> Reply {
        Reply::json(status, json!({ "error": message.into() }))
    }
}

impl Job {
    /// Reads `{"source": ..., "params": {name: value}, "width", "height"}`.
    pub fn parse(v: &Value) -> Result<Job, String> {
        let source = v["source"]
            .as_str()
            .ok_or("the request needs a \"source\" string")?
            .to_string();
        let side = |key: &str| -> Result<usize, String> {
            match &v[key] {
                Value::Null => Ok(128),
                n => n
                    .as_u64()
                    .filter(|n| (1..=MAX_SIDE as u64).contains(n))
                    .map(|n| n as usize)
                    .ok_or_else(|| {
                        format!("\"{key}\" must be a whole number from 1 to {MAX_SIDE}")
                    }),
            }
        };
        let map = match &v["params"] {
            Value::Null => &serde_json::Map::new(),
            Value::Object(map) => map,
            _ => return Err("\"params\" must be an object of {name: value}".into()),
        };
        let mut params = Vec::new();
        for (name, value) in map {
            let wrong =
                || format!("parameter `{name}`: a number, a string or [r, g, b] of numbers");
            let p = match value {
                Value::Number(n) => ParamValue::Float(n.as_f64().ok_or_else(wrong)?),
                Value::String(s) => ParamValue::Str(s.clone()),
                Value::Array(a) if a.len() == 3 => {
                    let mut t = [0.0; 3];
                    for (slot, x) in t.iter_mut().zip(a) {
                        *slot = x.as_f64().ok_or_else(wrong)?;
                    }
                    ParamValue::Triple(t)
                }
                Value::Array(_) | Value::Null | Value::Bool(_) | Value::Object(_) => {
                    return Err(wrong())
                }
            };
            params.push((name.clone(), p));
        }
        Ok(Job {
            source,
            params,
            width: side("width")?,
            height: side("height")?,
            deadline: None,
            memory: None,
        })
    }

    fn compile(&self) -> Compilation {
        self.compile_at(OptLevel::default())
    }

    /// The compilation at optimization level `level` (the debugger traces
    /// the kernel as lowered, `-O0`, as `salt debug` does).
    fn compile_at(&self, level: OptLevel) -> Compilation {
        let mut opts = CompileOptions::default();
        opts.lower.opt_level = level;
        opts.lower.params = self.params.clone();
        opts.lower.queries = SceneQueries::default_scene(self.width, self.height);
        opts.lower.stop.deadline = self.deadline;
        let stdlib = SearchPath::stdlib_only();
        salt_compiler::compile_with(SOURCE_NAME, &self.source, &opts, &stdlib)
    }
}

/// The diagnostics as the page shows them: 1-based line and column of
/// each start and end in the user's source, and the codespan text.
fn diagnostics_json(c: &Compilation) -> Value {
    let list: Vec<Value> = c
        .diagnostics
        .list
        .iter()
        .map(|d| diagnostic_json(d, &c.sources))
        .collect();
    json!({ "list": list, "text": c.render_diagnostics() })
}

fn diagnostic_json(d: &Diagnostic, sources: &SourceMap) -> Value {
    let own = sources.name(d.span.file) == SOURCE_NAME;
    let (line, col) = sources.line_col(d.span);
    let end = salt_compiler::diag::Span {
        start: d.span.end,
        ..d.span
    };
    let (end_line, end_col) = sources.line_col(end);
    json!({
        "severity": match d.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
            Severity::Note => "note",
        },
        "message": d.message,
        "file": sources.name(d.span.file),
        // Diagnostics in a stdlib header are shown at the top.
        "line": if own { line } else { 1 },
        "col": if own { col } else { 1 },
        "end_line": if own { end_line } else { 1 },
        "end_col": if own { end_col } else { 1 },
        "notes": d.notes,
    })
}

/// The compiled shader's float parameters with a constant default, as
/// sliders: name, default and a range that holds it.
fn sliders(c: &Compilation) -> Vec<Value> {
    let Some(shader) = &c.shader else {
        return Vec::new();
    };
    shader
        .params
        .iter()
        .filter(|p| !p.output && p.ty == "float" && p.array.is_none())
        .filter_map(|p| {
            let value = match p.default.as_ref()? {
                DefaultValue::Numbers(v) => match v.as_slice() {
                    [v] if v.is_finite() => *v,
                    _ => return None,
                },
                DefaultValue::String(_) => return None,
            };
            let max = if value > 0.0 { value * 4.0 } else { 1.0 };
            let min = if value < 0.0 { value * 4.0 } else { 0.0 };
            Some(json!({ "name": p.name, "value": value, "min": min, "max": max }))
        })
        .collect()
}

/// The keywords that head a statement with a body (the editor indents
/// after them).
const BLOCK_WORDS: &[&str] = &[
    "if",
    "else",
    "while",
    "for",
    "illuminance",
    "illuminate",
    "solar",
    "gather",
];

/// The words the page highlights, from the compiler: the lexer's
/// keywords and type names, the built-in functions and the shader
/// globals.
pub fn language() -> Value {
    use salt_compiler::lexer::{KEYWORDS, STATEMENT_WORDS, TYPE_WORDS};
    let keywords: Vec<&str> = KEYWORDS.iter().chain(STATEMENT_WORDS).copied().collect();
    let mut globals: Vec<&str> = [
        salt_compiler::ast::ShaderKind::Surface,
        salt_compiler::ast::ShaderKind::Displacement,
        salt_compiler::ast::ShaderKind::Light,
        salt_compiler::ast::ShaderKind::Volume,
        salt_compiler::ast::ShaderKind::Imager,
    ]
    .into_iter()
    .flat_map(salt_compiler::lower::globals::names)
    .collect();
    globals.sort_unstable();
    globals.dedup();
    // The built-ins of the registry, and the functions the stdlib's
    // prelude writes in RSL (`diffuse`, `specular`, ...), as the compiler
    // declares them for an empty file.
    let empty = salt_compiler::model::analyze(
        SOURCE_NAME,
        "",
        &CompileOptions::default(),
        &SearchPath::stdlib_only(),
    );
    let mut builtins: Vec<&str> = salt_compiler::lower::builtin_names().collect();
    builtins.extend(
        empty
            .model
            .decls
            .iter()
            .filter(|d| d.kind == salt_compiler::model::DeclKind::Function && d.scope.is_none())
            .map(|d| d.name.as_str()),
    );
    builtins.sort_unstable();
    builtins.dedup();
    json!({
        "keywords": keywords,
        "types": TYPE_WORDS,
        "builtins": builtins,
        "globals": globals,
        "blocks": BLOCK_WORDS,
    })
}

/// Compiled and checked to be a surface shader, or the reply to send.
fn surface(job: &Job, level: OptLevel) -> Result<Compilation, Reply> {
    let c = job.compile_at(level);
    if !c.ok() {
        return Err(Reply::json(
            422,
            json!({ "error": "the shader has errors", "diagnostics": diagnostics_json(&c) }),
        ));
    }
    let kind = c.shader.as_ref().expect("ok").kind;
    if kind != salt_compiler::ast::ShaderKind::Surface {
        return Err(Reply::error(
            422,
            format!(
                "the playground shades surface shaders on a sphere; this is a {} shader (salt render previews it)",
                kind.name()
            ),
        ));
    }
    Ok(c)
}

/// A surface shader on the default scene's sphere: the compilation, the
/// scene and its shading points (one sample per pixel).
fn on_sphere(
    job: &Job,
    level: OptLevel,
) -> Result<(Compilation, Scene, render::ShadingPoints), Reply> {
    let c = surface(job, level)?;
    let scene = Scene::new(Primitive::Sphere);
    let pts = render::shading_points(&scene, job.width, job.height, 1);
    Ok((c, scene, pts))
}

/// The service's textures: none (it reads no file of the machine it runs
/// on, as its `#include` reads only Salt's own headers).
fn textures() -> TextureCache {
    TextureCache::no_files("the playground reads no image files")
}

fn run_options(job: &Job) -> RunOptions {
    let defaults = RunOptions::default();
    RunOptions {
        deadline: job.deadline,
        max_memory: job.memory.unwrap_or(defaults.max_memory),
        max_trace_events: MAX_TRACE_EVENTS,
        textures: textures(),
        ..defaults
    }
}

/// The reply for a run that failed.
fn run_failed(e: &RunError) -> Reply {
    match e {
        RunError::TimeLimit => Reply::error(
            503,
            "the shader took longer than the playground's limit per request",
        ),
        RunError::Memory { .. } => Reply::error(413, e.to_string()),
        other => Reply::error(422, format!("the shader failed: {other}")),
    }
}

/// Diagnostics and sliders for the editor.
pub fn compile(job: &Job) -> Reply {
    let mut c = job.compile();
    if let Some(shader) = &c.shader {
        for w in textures().warnings(&shader.kernel) {
            c.diagnostics.push(w);
        }
    }
    let kind = c.shader.as_ref().map(|s| s.kind.name());
    // What `salt info --json` says of the shader.
    let info = c
        .shader
        .as_ref()
        .filter(|_| c.ok())
        .map(|s| salt_runtime::info::ShaderInfo::of(s).to_json());
    Reply::json(
        200,
        json!({
            "ok": c.ok(),
            "kind": kind,
            "diagnostics": diagnostics_json(&c),
            "sliders": sliders(&c),
            "info": info,
        }),
    )
}

/// The default scene (a sphere) shaded with the interpreter, as PNG.
pub fn render_png(job: &Job) -> Reply {
    let (c, scene, pts) = match on_sphere(job, OptLevel::O2) {
        Ok(v) => v,
        Err(r) => return r,
    };
    let kernel = &c.shader.as_ref().expect("ok").kernel;
    let image = match render::shade_cpu::<f32>(kernel, &scene, &pts, &run_options(job)) {
        Ok((image, _)) => image,
        Err(e) => return run_failed(&e),
    };
    let mut png = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut png, image.width as u32, image.height as u32);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        let written = enc
            .write_header()
            .and_then(|mut w| w.write_image_data(&image.to_rgba8()));
        if let Err(e) = written {
            return Reply::error(500, format!("PNG encoding failed: {e}"));
        }
    }
    Reply {
        status: 200,
        content_type: "image/png",
        body: png,
        path: Some("server interpreter (PNG)"),
    }
}

/// What the page needs to shade the sphere with Salt's WGSL on WebGPU:
/// one binary body, `u32` length of a JSON header, the header (the WGSL,
/// the buffer sizes, where Ci and Oi are among the outputs), padding to
/// 4 bytes, then the inputs (f32, structure of arrays), the uniforms
/// (f32), the point ids (u32) and each point's pixel (u32). The page
/// binds them as `salt render` does (README, "Using Salt's WGSL").
/// Kernels that sample textures are answered 409: the page falls back to
/// the PNG.
pub fn frame(job: &Job) -> Reply {
    let (c, scene, pts) = match on_sphere(job, OptLevel::O2) {
        Ok(v) => v,
        Err(r) => return r,
    };
    let kernel = &c.shader.as_ref().expect("ok").kernel;
    let m = match salt_compiler::backend::wgsl::emit(kernel) {
        Ok(m) => m,
        Err(e) => return Reply::error(409, format!("no WGSL for this kernel: {e}")),
    };
    let layout = &m.layout;
    if layout.noise_textures > 0 || !layout.images.is_empty() || kernel.uses_printf() {
        return Reply::error(
            409,
            "the kernel samples textures or prints, which the page's WebGPU path does not bind",
        );
    }
    let n = pts.hits.len();
    let src = render::ScenePoints {
        pts: &pts,
        uniforms: &scene,
    };
    let (inputs, uniforms) = match salt_runtime::kernel::pack(kernel, layout, &src, n) {
        Ok(v) => v,
        Err(e) => return Reply::error(409, format!("cannot pack the inputs: {e}")),
    };
    let output = |name: &str| {
        kernel
            .outputs()
            .iter()
            .position(|o| o.name == name)
            .map(|i| layout.outputs[i])
    };
    let header = json!({
        "wgsl": m.wgsl,
        "width": job.width,
        "height": job.height,
        "points": n,
        "input_components": layout.input_components,
        "uniform_count": uniforms.len(),
        "output_components": layout.output_components,
        "workgroup_size": layout.workgroup_size,
        "budget": LOOP_BUDGET,
        "ci": output("Ci"),
        "oi": output("Oi"),
        "table_count": layout.tables.len(),
        "table_binding": layout.table_binding,
    })
    .to_string();
    let mut body = Vec::with_capacity(header.len() + 4 * (inputs.len() + uniforms.len() + 2 * n));
    body.extend_from_slice(&(header.len() as u32).to_le_bytes());
    body.extend_from_slice(header.as_bytes());
    while body.len() % 4 != 0 {
        body.push(b' ');
    }
    for v in inputs.iter().chain(&uniforms) {
        body.extend_from_slice(&v.to_le_bytes());
    }
    for i in 0..n {
        body.extend_from_slice(&render::point_id(&pts, i).to_le_bytes());
    }
    for p in &pts.pixel {
        body.extend_from_slice(&(*p as u32).to_le_bytes());
    }
    for t in &layout.tables {
        body.extend_from_slice(&t.to_le_bytes());
    }
    Reply {
        status: 200,
        content_type: "application/octet-stream",
        body,
        path: Some("WebGPU in the page"),
    }
}

/// The trace of pixel (x, y) as `salt debug --pixel --json` prints it,
/// with where the first non-finite value appeared.
pub fn debug(job: &Job, x: usize, y: usize) -> Reply {
    let (c, scene, pts) = match on_sphere(job, OptLevel::O0) {
        Ok(v) => v,
        Err(r) => return r,
    };
    let kernel = &c.shader.as_ref().expect("ok").kernel;
    match salt_runtime::debug::trace_pixel(kernel, &scene, &pts, (x, y), &run_options(job)) {
        Ok(t) => {
            let trace: Value =
                serde_json::from_str(&salt_runtime::debug::to_json(&t, kernel, &c.sources, &[]))
                    .unwrap_or(Value::Null);
            let nonfinite = salt_runtime::debug::explain_nonfinite(&t, &c.sources);
            Reply::json(200, json!({ "trace": trace, "nonfinite": nonfinite }))
        }
        Err(salt_runtime::debug::DebugError::Run(e)) => run_failed(&e),
        Err(e) => Reply::error(422, e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job(source: &str) -> Job {
        Job {
            source: source.into(),
            params: Vec::new(),
            width: 16,
            height: 16,
            deadline: None,
            memory: None,
        }
    }

    #[test]
    fn diagnostics_carry_line_and_column() {
        let r = compile(&job("surface s() {\n  Ci = nosuch;\n}\n"));
        let v: Value = serde_json::from_slice(&r.body).unwrap();
        assert_eq!(v["ok"], false);
        let d = &v["diagnostics"]["list"][0];
        assert_eq!((d["line"].as_u64(), d["col"].as_u64()), (Some(2), Some(8)));
        assert!(d["message"].as_str().unwrap().contains("nosuch"));
    }

    #[test]
    fn image_sides_are_accepted_to_the_limit_and_refused_one_past() {
        let at = |w: usize| Job::parse(&json!({"source": "", "width": w, "height": 1}));
        assert_eq!(at(MAX_SIDE).unwrap().width, MAX_SIDE);
        let e = at(MAX_SIDE + 1).err().unwrap();
        assert_eq!(e, "\"width\" must be a whole number from 1 to 512");
        assert!(at(0).is_err());
    }

    #[test]
    fn sliders_come_from_float_defaults() {
        let r = compile(&job(
            "surface s(float Kd = 0.5, off = -1; color c = 1; output float o = 0) { Ci = Kd; }",
        ));
        let v: Value = serde_json::from_slice(&r.body).unwrap();
        let names: Vec<&str> = v["sliders"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["name"].as_str().unwrap())
            .collect();
        assert_eq!(names, ["Kd", "off"]);
        assert_eq!(v["sliders"][1]["min"], -4.0);
    }

    #[test]
    fn sliders_belong_to_the_shader_compiled_of_two() {
        let source = "surface first(float Ka = 0.3; float turns = 2 * PI; float low = -(1 + 1)) { Ci = Ka; }\nsurface second(float Kb = 0.7) { Ci = Kb; }\n";
        let j = job(source);
        assert_eq!(j.compile().shader.unwrap().name, "first");
        let v: Value = serde_json::from_slice(&compile(&j).body).unwrap();
        let sliders = v["sliders"].as_array().unwrap();
        let names: Vec<&str> = sliders
            .iter()
            .map(|s| s["name"].as_str().unwrap())
            .collect();
        assert_eq!(names, ["Ka", "turns", "low"], "{v}");
        let turns = sliders[1]["value"].as_f64().unwrap();
        assert!((turns - std::f64::consts::TAU).abs() < 1e-12, "{turns}");
        assert_eq!(sliders[2]["value"], -2.0);
        assert_eq!(v["info"]["name"], "first");
        assert_eq!(v["info"]["parameters"][0]["default"], 0.3);
        // A slider moved shades the shader shown.
        let mut moved = job(source);
        moved.params = vec![("Ka".into(), ParamValue::Float(1.0))];
        assert_eq!(render_png(&moved).status, 200);
    }

    #[test]
    fn the_page_gets_its_words_from_the_compiler() {
        let v = language();
        let has = |key: &str, w: &str| v[key].as_array().unwrap().iter().any(|x| x == w);
        assert!(has("keywords", "illuminance") && has("keywords", "gather"));
        assert!(has("types", "normal") && !has("keywords", "normal"));
        assert!(has("builtins", "smoothstep") && has("builtins", "noise"));
        assert!(has("builtins", "diffuse"), "the prelude's functions too");
        assert!(has("globals", "Ci") && has("globals", "L"));
        for w in v["blocks"].as_array().unwrap() {
            assert!(has("keywords", w.as_str().unwrap()), "{w}");
        }
        let page = include_str!("../assets/app.js");
        for w in ["illuminance", "displacement", "smoothstep", "matrix"] {
            assert!(!page.contains(w), "app.js spells out `{w}`");
        }
    }

    #[test]
    fn includes_reach_only_the_stdlib() {
        let r = compile(&job("#include \"/etc/passwd\"\nsurface s() { Ci = 1; }"));
        let v: Value = serde_json::from_slice(&r.body).unwrap();
        assert_eq!(v["ok"], false);
        let text = v["diagnostics"]["text"].as_str().unwrap();
        assert!(text.contains("only Salt's own headers"), "{text}");
        let r = compile(&job(
            "#include \"noises.h\"\nsurface s() { Ci = fBm(P, 4, 2, 0.5); }",
        ));
        let v: Value = serde_json::from_slice(&r.body).unwrap();
        assert_eq!(v["ok"], true, "{v}");
    }

    #[test]
    fn frame_packs_every_point_and_png_matches_its_size() {
        let j = job("surface s(float Kd = 0.5) { Ci = Kd * noise(P * 4); }");
        let r = frame(&j);
        assert_eq!(r.status, 200);
        let len = u32::from_le_bytes(r.body[..4].try_into().unwrap()) as usize;
        let header: Value = serde_json::from_slice(&r.body[4..4 + len]).unwrap();
        let n = header["points"].as_u64().unwrap() as usize;
        assert!(n > 0 && n < 256, "{n} of 256 pixels see the sphere");
        let data = (4 + len).div_ceil(4) * 4;
        let floats = header["input_components"].as_u64().unwrap() as usize * n
            + header["uniform_count"].as_u64().unwrap() as usize;
        let tables = header["table_count"].as_u64().unwrap() as usize;
        assert!(
            tables >= 256,
            "noise() reads its permutation table: {tables} words"
        );
        assert_eq!(r.body.len(), data + 4 * (floats + 2 * n + tables));
        assert!(header["wgsl"].as_str().unwrap().contains("@compute"));
        let png = render_png(&j);
        assert_eq!(png.status, 200);
        assert_eq!(&png.body[1..4], b"PNG");
    }

    #[test]
    fn non_surfaces_and_errors_are_explained() {
        let r = render_png(&job("light l() { Cl = 1; }"));
        assert_eq!(r.status, 422);
        assert!(String::from_utf8_lossy(&r.body).contains("light shader"));
        let r = render_png(&job("surface s() { Ci = ; }"));
        assert_eq!(r.status, 422);
        let r = debug(&job("surface s() { float x = 0; Ci = 1 / x; }"), 8, 8);
        let v: Value = serde_json::from_slice(&r.body).unwrap();
        assert!(v["nonfinite"].as_str().is_some(), "{v}");
        assert!(!v["trace"]["events"].as_array().unwrap().is_empty(), "{v}");
    }
}
