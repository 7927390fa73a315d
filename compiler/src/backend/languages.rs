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
        Language::Hlsl => {
            let options = hlsl::Options {
                binding_map: bindings(module)
                    .map(|(r, b)| {
                        let target = hlsl::BindTarget {
                            register: b,
                            ..Default::default()
                        };
                        (r, target)
                    })
                    .collect(),
                ..Default::default()
            };
            let pipeline = hlsl::PipelineOptions { entry_point: None };
            let mut text = String::new();
            hlsl::Writer::new(&mut text, &options, &pipeline)
                .write(m, info, None)
                .map_err(|e| failed("HLSL", &e))?;
            Ok(Translated::Text(text))
        }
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
    // The contract, as the WGSL module's header says it (its types are
    // WGSL's spelling of GLSL's float, vec3 and mat4).
    let header: String = module
        .wgsl
        .lines()
        .take_while(|l| l.starts_with("//") || l.is_empty() || l.starts_with("#define_import_path"))
        .filter(|l| l.starts_with("//"))
        .map(|l| format!("{l}\n"))
        .collect();
    let kept: Vec<&str> = body
        .lines()
        .filter(|l| !l.starts_with("#version"))
        .collect();
    Ok(format!("{header}\n{}\n", kept.join("\n").trim()))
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

/// Every resource the module binds, with its binding number.
fn bindings(module: &GpuModule) -> impl Iterator<Item = (ResourceBinding, u32)> + '_ {
    module
        .module
        .global_variables
        .iter()
        .filter_map(|(_, g)| g.binding)
        .map(|r| (r, r.binding))
}
