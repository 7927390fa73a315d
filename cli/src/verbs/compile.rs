//! `salt compile`: a shader's or a RIB scene's kernels as IR, WGSL (or
//! GLSL, HLSL, MSL, SPIR-V through naga) or AST, and `--explain`: what
//! each kernel was specialized to.

use crate::args::{Emit, GlslVersion, Params, RibOverrides, SourceArgs};
use crate::common::{compile, emit_gpu_module, is_rib, load_rib, options, write_or_print};
use crate::report;
use salt_compiler::backend::languages::{self, Language, Translated};
use salt_compiler::backend::wgsl::ModuleOptions;
use salt_compiler::ir::Kernel;
use salt_compiler::ParamValue;
use salt_runtime::rib::render as rib_render;
use std::path::{Path, PathBuf};

/// What `salt compile` writes.
#[derive(Clone)]
pub(crate) struct Form {
    pub emit: Emit,
    pub glsl_version: GlslVersion,
    /// How `--emit wgsl-module` binds its resources.
    pub module: ModuleOptions,
    pub params: Params,
}

impl Form {
    /// The language naga writes for this form, if it is one of those.
    fn glsl(&self) -> languages::GlslVersion {
        match self.glsl_version {
            GlslVersion::Core450 => languages::GlslVersion::Core450,
            GlslVersion::Es310 => languages::GlslVersion::Es310,
            GlslVersion::Es300 => languages::GlslVersion::Es300,
        }
    }

    fn language(&self) -> Option<Language> {
        match self.emit {
            Emit::Ast
            | Emit::Ir
            | Emit::Wgsl
            | Emit::WgslModule
            | Emit::GlslModule
            | Emit::HlslModule
            | Emit::MslModule => None,
            Emit::Glsl => Some(Language::Glsl(self.glsl())),
            Emit::Hlsl => Some(Language::Hlsl),
            Emit::Msl => Some(Language::Msl),
            Emit::Spv => Some(Language::SpirV),
        }
    }

    /// The kernel's function module in `language`.
    fn function_module(&self, kernel: &Kernel, language: Language) -> Result<Translated, String> {
        salt_compiler::backend::wgsl::emit_module(kernel, &self.module)
            .and_then(|m| languages::function_module(&m, language))
            .map(Translated::Text)
            .map_err(|e| format!("error: {e}"))
    }

    /// A kernel in this form (IR, WGSL or a translation of the WGSL
    /// module).
    fn kernel(&self, kernel: &Kernel) -> Result<Translated, String> {
        match self.emit {
            Emit::Ir => return Ok(Translated::Text(salt_compiler::ir::print_kernel(kernel))),
            Emit::WgslModule => {
                return salt_compiler::backend::wgsl::emit_module(kernel, &self.module)
                    .map(|m| Translated::Text(m.wgsl))
                    .map_err(|e| format!("error: {e}"));
            }
            Emit::GlslModule => return self.function_module(kernel, Language::Glsl(self.glsl())),
            Emit::HlslModule => return self.function_module(kernel, Language::Hlsl),
            Emit::MslModule => return self.function_module(kernel, Language::Msl),
            Emit::Ast | Emit::Wgsl | Emit::Glsl | Emit::Hlsl | Emit::Msl | Emit::Spv => {}
        }
        let module = emit_gpu_module(kernel)?;
        match self.language() {
            None => Ok(Translated::Text(module.wgsl)),
            Some(language) => {
                languages::translate(&module, language).map_err(|e| format!("error: {e}"))
            }
        }
    }
}

pub(crate) fn run(
    file: &Path,
    output: Option<PathBuf>,
    form: Form,
    explain_noise: bool,
    explain: bool,
    src: &SourceArgs,
) -> Result<(), String> {
    if matches!(form.emit, Emit::Spv) && output.is_none() {
        return Err("error: --emit spv writes binary SPIR-V: name a file with -o".into());
    }
    if is_rib(file) {
        return compile_rib(file, output.as_deref(), form, explain, explain_noise, src);
    }
    let mut opts = options(src, &[])?;
    opts.lower.explain_noise = explain_noise || explain;
    let mut form = form;
    if form.params == Params::Uniform {
        match form.emit {
            Emit::Ir | Emit::WgslModule | Emit::GlslModule | Emit::HlslModule | Emit::MslModule => {
            }
            Emit::Ast | Emit::Wgsl | Emit::Glsl | Emit::Hlsl | Emit::Msl | Emit::Spv => {
                return Err("error: --params uniform is for the function modules (--emit wgsl-module, glsl-module, hlsl-module or msl-module)".into());
            }
        }
        opts.lower.defaults_as_inputs = true;
    }
    let c = compile(file, &opts)?;
    let lowered = c.shader.as_ref().expect("ok");
    if explain {
        report::text(&salt_compiler::lower::explain::shader(lowered));
    }
    form.module.param_values = lowered.param_inputs.clone();
    let kernel = &lowered.kernel;
    let out = match form.emit {
        Emit::Ast => Translated::Text(format!("{:#?}\n", c.ast.as_ref().map(|a| &a.items))),
        _ => form.kernel(kernel)?,
    };
    match out {
        Translated::Text(text) => write_or_print(output.as_deref(), &text),
        Translated::Binary(bytes) => {
            let path = output.as_deref().expect("checked above");
            std::fs::write(path, bytes)
                .map_err(|e| format!("error: cannot write `{}`: {e}", path.display()))
        }
    }
}

/// `salt compile SCENE.rib`: each object's connected kernel (IR or WGSL,
/// one after the other), and with `--explain` what each was specialized
/// to by the scene.
pub(crate) fn compile_rib(
    path: &Path,
    output: Option<&Path>,
    form: Form,
    explain: bool,
    explain_noise: bool,
    src: &SourceArgs,
) -> Result<(), String> {
    if form.params == Params::Uniform {
        return Err("error: --params uniform is for one shader file; a RIB scene's objects fold the values it gives them".into());
    }
    match form.emit {
        Emit::Ast => return Err("error: --emit ast is for one shader, not a RIB scene".into()),
        Emit::Spv => {
            return Err(
                "error: --emit spv writes one kernel per file; a RIB scene has one per object (emit GLSL, or compile each shader)".into(),
            )
        }
        Emit::Ir
        | Emit::Wgsl
        | Emit::WgslModule
        | Emit::Glsl
        | Emit::GlslModule
        | Emit::Hlsl
        | Emit::HlslModule
        | Emit::Msl
        | Emit::MslModule => {}
    }
    let cs = load_rib(path, src, explain || explain_noise, RibOverrides::default())?;
    let mut text = String::new();
    for (i, (o, kernel)) in cs.scene.objects.iter().zip(&cs.kernels).enumerate() {
        let at = cs.sources.location(o.span);
        if explain {
            report::text(&explain_object(&cs, i));
        }
        let Translated::Text(body) = form.kernel(kernel)? else {
            unreachable!("binary forms are refused above");
        };
        text.push_str(&format!("// object {} ({at})\n{body}\n", i + 1));
    }
    write_or_print(output, &text)
}

/// What object `i`'s kernel connects and what the scene folded into it.
fn explain_object(cs: &rib_render::CompiledScene, i: usize) -> String {
    let o = &cs.scene.objects[i];
    let a = &o.attributes;
    let mut out = format!(
        "explain: object {} ({})\n",
        i + 1,
        cs.sources.location(o.span)
    );
    let shaders: Vec<(&str, &salt_runtime::rib::ShaderRef)> = [
        ("displacement", a.displacement.as_ref()),
        ("surface", a.surface.as_ref()),
        ("atmosphere", a.atmosphere.as_ref()),
    ]
    .into_iter()
    .filter_map(|(role, r)| r.map(|r| (role, r)))
    .chain(
        a.lights
            .iter()
            .map(|&l| ("light", &cs.scene.lights[l].shader)),
    )
    .collect();
    if a.surface.is_none() {
        out.push_str("  surface: defaultsurface (the object names none)\n");
    }
    for (role, r) in shaders {
        let show = |v: &ParamValue| match v {
            ParamValue::Float(f) => f.to_string(),
            ParamValue::Str(s) => format!("{s:?}"),
            ParamValue::Triple(t) => format!("({}, {}, {})", t[0], t[1], t[2]),
            ParamValue::Matrix(m) => format!("{m:?}"),
            ParamValue::Array(a) => format!("{a:?}"),
        };
        let values: Vec<String> = r
            .params
            .iter()
            .map(|(n, v)| format!("{n} = {}", show(v)))
            .collect();
        out.push_str(&format!(
            "  {role} `{}`: values folded as constants: {}\n",
            r.name,
            if values.is_empty() {
                "none (defaults)".into()
            } else {
                values.join(", ")
            }
        ));
    }
    let mut spaces: Vec<&str> = cs.uniforms[i].spaces.keys().map(String::as_str).collect();
    spaces.sort_unstable();
    out.push_str(&format!(
        "  coordinate systems folded as constants: {}\n",
        spaces.join(", ")
    ));
    out.push_str(&salt_compiler::lower::explain::kernel(&cs.kernels[i]));
    out.push_str(&salt_compiler::lower::explain::indent(
        &cs.optimizations[i].to_string(),
    ));
    out
}
