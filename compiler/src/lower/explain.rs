//! What a kernel was specialized to and holds (`salt compile --explain`,
//! `salt.Shader.explain()`): the parameters folded, the noise code and
//! textures emitted, the derivative code, the size, and the optimizer's
//! report.

use super::Lowered;
use crate::ir::Kernel;

/// The optimizer's report under an explanation's heading.
pub fn indent(text: &str) -> String {
    text.lines().map(|l| format!("  {l}\n")).collect()
}

/// `salt compile --explain` of one shader: what its kernel holds and what
/// it left out.
pub fn shader(sh: &Lowered) -> String {
    parts(sh.kind, &sh.name, &sh.params, &sh.kernel, &sh.optimization)
}

/// [`shader`] from its parts (what `crate::CompiledShader` keeps).
pub fn parts(
    kind: crate::ast::ShaderKind,
    name: &str,
    params: &[super::ParamInfo],
    k: &Kernel,
    optimization: &crate::ir::opt::Report,
) -> String {
    let mut out = format!("explain: {} shader `{name}`\n", kind.name());
    let params: Vec<String> = params
        .iter()
        .map(|p| format!("{}{}", p.name, if p.bound { " (bound)" } else { "" }))
        .collect();
    out.push_str(&format!(
        "  parameters folded into the kernel as constants: {}\n",
        if params.is_empty() {
            "none".into()
        } else {
            params.join(", ")
        }
    ));
    out.push_str(&kernel(k));
    out.push_str(&indent(&optimization.to_string()));
    out
}

/// The noise code, textures, derivative code and size of a kernel.
pub fn kernel(k: &Kernel) -> String {
    let mut out = String::new();
    let (twins, helpers): (Vec<&str>, Vec<&str>) = k
        .functions()
        .iter()
        .map(|f| f.name.as_str())
        .partition(|n| n.ends_with("_d"));
    out.push_str(&format!(
        "  noise code emitted (only the method x kind x dimension the shader calls): {}\n",
        if helpers.is_empty() {
            "none".into()
        } else {
            helpers.join(", ")
        }
    ));
    let textures: Vec<String> = k
        .noise_textures()
        .iter()
        .map(|t| {
            format!(
                "{0}x{0} texels ({1} per lattice unit)",
                61 * t.texels_per_unit,
                t.texels_per_unit
            )
        })
        .collect();
    out.push_str(&format!(
        "  noise textures created: {}\n",
        if textures.is_empty() {
            "none".into()
        } else {
            textures.join(", ")
        }
    ));
    let tangents: Vec<String> = k
        .inputs()
        .iter()
        .filter(|i| matches!(i.kind, crate::ir::InputKind::Tangent { .. }))
        .map(|i| i.name())
        .collect();
    if tangents.is_empty() && twins.is_empty() {
        out.push_str("  derivatives: none needed (no tangent code)\n");
    } else {
        out.push_str(&format!(
            "  derivatives: tangent inputs {}; tangent twins of noise code: {}\n",
            if tangents.is_empty() {
                "none".into()
            } else {
                tangents.join(", ")
            },
            if twins.is_empty() {
                "none".into()
            } else {
                twins.join(", ")
            }
        ));
    }
    out.push_str(&format!(
        "  kernel: {} expressions, {} statements, {} inputs, {} outputs\n",
        k.exprs().len(),
        k.stmt_count(),
        k.inputs().len(),
        k.outputs().len()
    ));
    out
}
