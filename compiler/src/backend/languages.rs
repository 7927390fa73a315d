//! The WGSL backend's module in the other languages naga writes: GLSL,
//! HLSL, Metal and SPIR-V, for pipelines that are not wgpu's. The module
//! is the one `wgsl::emit` built and validated (the same compute entry
//! point `main`, the same bindings, all in group 0, numbered as
//! `wgsl::Layout` documents); only the writer differs.

use super::wgsl::{GpuError, GpuModule};
use naga::back::{glsl, hlsl, msl, spv};
use naga::{ResourceBinding, ShaderStage};

/// A language naga writes besides WGSL.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Language {
    Glsl(GlslVersion),
    /// HLSL for shader model 5.1.
    Hlsl,
    /// Metal Shading Language 2.0.
    Msl,
    /// SPIR-V 1.0, for Vulkan.
    SpirV,
}

/// The GLSL dialects Salt writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GlslVersion {
    /// Desktop GLSL 4.50 (`#version 450 core`).
    Core450,
    /// GLSL ES 3.10, the first ES with compute shaders (`#version 310 es`).
    Es310,
    /// GLSL ES 3.00, WebGL 2's: function modules only (it has no compute
    /// shaders and no storage buffers, so the tables must be private).
    Es300,
}

impl GlslVersion {
    fn naga(self) -> glsl::Version {
        match self {
            GlslVersion::Core450 => glsl::Version::Desktop(450),
            GlslVersion::Es310 => glsl::Version::new_gles(310),
            GlslVersion::Es300 => glsl::Version::Embedded {
                version: 300,
                is_webgl: true,
            },
        }
    }
}

/// A translation: text, or SPIR-V's binary words as bytes (little-endian).
#[derive(Clone, Debug, PartialEq)]
pub enum Translated {
    Text(String),
    Binary(Vec<u8>),
}

/// `module` written in `language`. A writer that cannot express
/// something says what, in its own words.
pub fn translate(module: &GpuModule, language: Language) -> Result<Translated, GpuError> {
    let (m, info) = (&module.module, &module.info);
    let failed = |what: &str, e: &dyn std::fmt::Display| {
        GpuError::Unsupported(format!("this kernel in {what} (naga's {what} writer: {e})"))
    };
    match language {
        Language::Glsl(version) => {
            if version == GlslVersion::Es300 {
                return Err(GpuError::Unsupported(
                    "a compute kernel in GLSL ES 3.00 (it has no compute shaders: emit a function module, --emit glsl-module)".into(),
                ));
            }
            let options = glsl_options(module, version, glsl::WriterFlags::empty())?;
            let pipeline = glsl::PipelineOptions {
                shader_stage: ShaderStage::Compute,
                entry_point: "main".into(),
                multiview: None,
            };
            let mut text = String::new();
            let mut w = glsl::Writer::new(
                &mut text,
                m,
                info,
                &options,
                &pipeline,
                naga::proc::BoundsCheckPolicies::default(),
            )
            .map_err(|e| failed("GLSL", &e))?;
            w.write().map_err(|e| failed("GLSL", &e))?;
            Ok(Translated::Text(text))
        }
        Language::Hlsl => hlsl_text(module, "this kernel").map(Translated::Text),
        Language::Msl => {
            // Buffer, texture or sampler slot b for binding b; the sizes
            // of runtime-sized buffers in the last slot Metal has.
            let resources = m
                .global_variables
                .iter()
                .filter_map(|(_, g)| g.binding.map(|r| (r, g)))
                .map(|(r, g)| {
                    // Metal has 31 buffer slots; the last holds the sizes.
                    let slot = u8::try_from(r.binding)
                        .ok()
                        .filter(|s| *s < 30)
                        .ok_or_else(|| {
                            GpuError::Binding(format!(
                                "binding {} in Metal (slots 0 to 29; 30 holds the buffer sizes)",
                                r.binding
                            ))
                        })?;
                    let target = match m.types[g.ty].inner {
                        naga::TypeInner::Image { .. } => msl::BindTarget {
                            texture: Some(slot),
                            ..Default::default()
                        },
                        naga::TypeInner::Sampler { .. } => msl::BindTarget {
                            sampler: Some(msl::BindSamplerTarget::Resource(slot)),
                            ..Default::default()
                        },
                        _ => msl::BindTarget {
                            buffer: Some(slot),
                            mutable: matches!(
                                g.space,
                                naga::AddressSpace::Storage { access }
                                    if access.contains(naga::StorageAccess::STORE)
                            ),
                            ..Default::default()
                        },
                    };
                    Ok((r, target))
                })
                .collect::<Result<_, GpuError>>()?;
            let entry = msl::EntryPointResources {
                resources,
                immediates_buffer: None,
                sizes_buffer: Some(30),
            };
            let options = msl::Options {
                lang_version: (2, 0),
                per_entry_point_map: [("main".to_string(), entry)].into_iter().collect(),
                fake_missing_bindings: false,
                ..Default::default()
            };
            let pipeline = msl::PipelineOptions::default();
            let (text, _) =
                msl::write_string(m, info, &options, &pipeline).map_err(|e| failed("MSL", &e))?;
            Ok(Translated::Text(text))
        }
        Language::SpirV => {
            let options = spv::Options {
                flags: spv::WriterFlags::empty(),
                ..Default::default()
            };
            let words =
                spv::write_vec(m, info, &options, None).map_err(|e| failed("SPIR-V", &e))?;
            Ok(Translated::Binary(
                words.iter().flat_map(|w| w.to_le_bytes()).collect(),
            ))
        }
    }
}

/// A function module (`wgsl::emit_module`) in `language`, headed by the
/// WGSL module's contract comment: GLSL to paste into your own shader
/// after its `#version` line (see [`glsl_function_module`]); HLSL with
/// the module's resources at `register(tB, spaceG)` as WGSL's
/// `@group(G) @binding(B)`; Metal, where naga passes a function the
/// resources it reads as trailing parameters (`salt_shade(g,
/// salt_tables, ...)`: the caller binds and passes them). SPIR-V is
/// refused: a SPIR-V module with no entry point is only linkable with the
/// `Linkage` capability, which naga does not write.
pub fn function_module(module: &GpuModule, language: Language) -> Result<String, GpuError> {
    let (m, info) = (&module.module, &module.info);
    let failed = |what: &str, e: &dyn std::fmt::Display| {
        GpuError::Unsupported(format!(
            "this function module in {what} (naga's {what} writer: {e})"
        ))
    };
    let body = match language {
        Language::Glsl(version) => return glsl_function_module(module, version),
        Language::SpirV => {
            return Err(GpuError::Unsupported(
                "a function module in SPIR-V (a module with no entry point links only with the Linkage capability, which naga does not write: compile the GLSL or WGSL module with your own entry point)".into(),
            ))
        }
        Language::Hlsl => hlsl_text(module, "this function module")?,
        Language::Msl => {
            let private_tables = module.module.global_variables.iter().any(|(_, g)| {
                g.space == naga::AddressSpace::Private && g.init.is_some()
            });
            if private_tables {
                return Err(GpuError::Unsupported(
                    "private noise tables in a Metal function module (naga passes a private array to a function as a `thread` parameter, leaving its values to the entry point the module lacks): keep them in a buffer, --tables storage".into(),
                ));
            }
            let options = msl::Options {
                lang_version: (2, 0),
                fake_missing_bindings: false,
                ..Default::default()
            };
            let pipeline = msl::PipelineOptions::default();
            msl::write_string(m, info, &options, &pipeline)
                .map_err(|e| failed("MSL", &e))?
                .0
        }
    };
    Ok(format!("{}\n{}\n", contract_comment(module), body.trim()))
}

/// A function module (`wgsl::emit_module`) as GLSL to paste into your
/// own shader after its `#version` line: the structs, `salt_shade` and the
/// module's resources, with neither `#version` nor a `main`. (naga's GLSL
/// writer needs an entry point: an empty fragment stage is added for it
/// and left out of the text.)
pub fn glsl_function_module(module: &GpuModule, version: GlslVersion) -> Result<String, GpuError> {
    let failed = |e: &dyn std::fmt::Display| {
        GpuError::Unsupported(format!(
            "this function module in GLSL (naga's GLSL writer: {e})"
        ))
    };
    if version == GlslVersion::Es300 && module.layout.table_binding.is_some() {
        return Err(GpuError::Unsupported(
            "noise tables in a storage buffer in GLSL ES 3.00, which has none (--tables private keeps them in the module)".into(),
        ));
    }
    if version == GlslVersion::Es300 && module.layout.rays_binding.is_some() {
        return Err(GpuError::Unsupported(
            "a shader that casts rays (`shadow`, `transmission`, `occlusion`) in GLSL ES 3.00: the ray scene is a storage buffer, which GLSL ES 3.00 has none of (GLSL 4.50, HLSL, MSL and WGSL have)".into(),
        ));
    }
    let mut m = module.module.clone();
    m.entry_points.push(naga::EntryPoint {
        name: ENTRY.into(),
        stage: ShaderStage::Fragment,
        early_depth_test: None,
        workgroup_size: [0; 3],
        workgroup_size_overrides: None,
        function: naga::Function::default(),
        mesh_info: None,
        task_payload: None,
        incoming_ray_payload: None,
    });
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&m)
    .map_err(|e| GpuError::Invalid(format!("{:?}", e.into_inner())))?;
    let options = glsl_options(module, version, glsl::WriterFlags::INCLUDE_UNUSED_ITEMS)?;
    let pipeline = glsl::PipelineOptions {
        shader_stage: ShaderStage::Fragment,
        entry_point: ENTRY.into(),
        multiview: None,
    };
    let mut text = String::new();
    glsl::Writer::new(
        &mut text,
        &m,
        &info,
        &options,
        &pipeline,
        naga::proc::BoundsCheckPolicies::default(),
    )
    .map_err(|e| failed(&e))?
    .write()
    .map_err(|e| failed(&e))?;
    // The entry point is written last, as `void main()`.
    let body = match text.rfind("\nvoid main()") {
        Some(at) => &text[..at + 1],
        None => return Err(GpuError::Invalid("naga wrote no `void main()`".into())),
    };
    let kept: Vec<&str> = body
        .lines()
        .filter(|l| !l.starts_with("#version"))
        .collect();
    Ok(format!(
        "{}\n{}\n",
        contract_comment(module),
        kept.join("\n").trim()
    ))
}

/// The contract, as the WGSL module's header comment says it (its types
/// are WGSL's spelling of float, vec3 and mat4 in the other languages).
fn contract_comment(module: &GpuModule) -> String {
    module
        .wgsl
        .lines()
        .take_while(|l| l.starts_with("//") || l.is_empty() || l.starts_with("#define_import_path"))
        .filter(|l| l.starts_with("//"))
        .map(|l| format!("{l}\n"))
        .collect()
}

/// The empty entry point naga's GLSL writer is given for a function module.
const ENTRY: &str = "salt_unused_entry";

/// naga's GLSL options: `layout(binding = b)` as WGSL's `@binding(b)`
/// (naga's GLSL binding map holds bindings up to 255).
fn glsl_options(
    module: &GpuModule,
    version: GlslVersion,
    writer_flags: glsl::WriterFlags,
) -> Result<glsl::Options, GpuError> {
    let binding_map = bindings(module)
        .map(|(r, b)| {
            u8::try_from(b).map(|b| (r, b)).map_err(|_| {
                GpuError::Binding(format!(
                    "binding {b} in GLSL (naga writes GLSL bindings up to 255)"
                ))
            })
        })
        .collect::<Result<_, _>>()?;
    Ok(glsl::Options {
        version: version.naga(),
        writer_flags,
        binding_map,
        zero_initialize_workgroup_memory: false,
    })
}

/// The module in HLSL, each resource at `register(xB, spaceG)` for
/// `@group(G) @binding(B)`, with whatever entry point it has (the compute
/// form's `main`, none in a function module); `what` names it in errors.
fn hlsl_text(module: &GpuModule, what: &str) -> Result<String, GpuError> {
    let options = hlsl::Options {
        binding_map: hlsl_bindings(module)?,
        ..Default::default()
    };
    let pipeline = hlsl::PipelineOptions { entry_point: None };
    let mut text = String::new();
    hlsl::Writer::new(&mut text, &options, &pipeline)
        .write(&module.module, &module.info, None)
        .map_err(|e| GpuError::Unsupported(format!("{what} in HLSL (naga's HLSL writer: {e})")))?;
    Ok(text)
}

/// HLSL's registers: `@group(G) @binding(B)` as register B of space G.
fn hlsl_bindings(module: &GpuModule) -> Result<hlsl::BindingMap, GpuError> {
    bindings(module)
        .map(|(r, b)| {
            let space = u8::try_from(r.group).map_err(|_| {
                GpuError::Binding(format!("bind group {} in HLSL (spaces up to 255)", r.group))
            })?;
            let target = hlsl::BindTarget {
                register: b,
                space,
                ..Default::default()
            };
            Ok((r, target))
        })
        .collect()
}

/// Every resource the module binds, with its binding number.
fn bindings(module: &GpuModule) -> impl Iterator<Item = (ResourceBinding, u32)> + '_ {
    module
        .module
        .global_variables
        .iter()
        .filter_map(|(_, g)| g.binding)
        .map(|r| (r, r.binding))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::backend::wgsl::{emit_module, ModuleOptions};

    /// SPIR-V has no function module: the refusal says why and what works.
    #[test]
    fn spirv_refuses_a_function_module() {
        let c = crate::compile_source(
            "t.sl",
            "surface t() { Ci = noise(P); }",
            &crate::CompileOptions::default(),
        );
        let kernel = &c.shader.expect("compiles").kernel;
        let opts = ModuleOptions {
            group: 0,
            first_binding: 0,
            tables: crate::backend::wgsl::TablePlacement::Storage,
            budget: 1000,
            import_path: None,
            param_values: Vec::new(),
        };
        let module = emit_module(kernel, &opts).expect("a module");
        let err = function_module(&module, Language::SpirV).unwrap_err();
        assert!(err.to_string().contains("Linkage capability"), "{err}");
        let hlsl = function_module(&module, Language::Hlsl).expect("HLSL");
        assert!(
            hlsl.contains("SaltOutputs salt_shade(SaltInputs g)"),
            "{hlsl}"
        );
    }
}
