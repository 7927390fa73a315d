//! What a compiled shader is, for people and tools, as PRMan's `sloinfo`
//! and OSL's `oslinfo` tell it: its type and name; each parameter's
//! type, storage class, folded default, array length and `output` flag;
//! the globals it reads and writes; the noise it evaluates; the textures
//! it reads; and the kernel's size at the level it was optimized at.
//! `salt info` prints it, the playground answers it with each compile.

use salt_compiler::ir::opt::Size;
use salt_compiler::ir::NoiseKind;
use salt_compiler::lower::{DefaultValue, Lowered};
use serde_json::{json, Value};

/// The facts of one shader, gathered from its lowering and kernel.
pub struct ShaderInfo<'a> {
    pub shader: &'a Lowered,
}

/// A noise expansion still in the kernel.
pub struct NoiseInfo<'a> {
    pub method: &'a str,
    pub kind: &'static str,
    pub dim: usize,
}

fn kind_name(kind: NoiseKind) -> &'static str {
    match kind {
        NoiseKind::Noise => "noise",
        NoiseKind::Snoise => "snoise",
        NoiseKind::Pnoise => "pnoise",
        NoiseKind::Cell => "cellnoise",
    }
}

impl<'a> ShaderInfo<'a> {
    pub fn of(shader: &'a Lowered) -> ShaderInfo<'a> {
        ShaderInfo { shader }
    }

    /// The globals the shader's code reads by name, sorted.
    pub fn reads(&self) -> Vec<&'a str> {
        self.shader.reads.iter().map(String::as_str).collect()
    }

    /// The globals the shader's code assigns, sorted.
    pub fn writes(&self) -> Vec<&'a str> {
        self.shader.writes.iter().map(String::as_str).collect()
    }

    /// The noise expansions the optimized kernel still evaluates.
    pub fn noise(&self) -> Vec<NoiseInfo<'a>> {
        let kept = self.shader.kernel.functions();
        self.shader
            .noise
            .iter()
            .filter(|n| kept.iter().any(|f| f.name == n.helper))
            .map(|n| NoiseInfo {
                method: &n.method,
                kind: kind_name(n.kind),
                dim: n.dim,
            })
            .collect()
    }

    /// The image files the kernel reads, in order of first use.
    pub fn textures(&self) -> Vec<&'a str> {
        let k = &self.shader.kernel;
        let mut v: Vec<&str> = Vec::new();
        for (file, _) in k.image_files() {
            let name = k.strings()[file as usize].as_str();
            if !v.contains(&name) {
                v.push(name);
            }
        }
        v
    }

    pub fn size(&self) -> Size {
        Size::of(&self.shader.kernel)
    }

    /// The facts as one JSON object (docs/cli.md lists the fields).
    pub fn to_json(&self) -> Value {
        let sh = self.shader;
        let params: Vec<Value> = sh
            .params
            .iter()
            .map(|p| {
                json!({
                    "name": p.name,
                    "type": p.ty,
                    "storage": if p.varying { "varying" } else { "uniform" },
                    "default": default_json(p.default.as_ref()),
                    "array": p.array,
                    "output": p.output,
                })
            })
            .collect();
        let size = self.size();
        json!({
            "type": sh.kind.name(),
            "name": sh.name,
            "parameters": params,
            "reads": self.reads(),
            "writes": self.writes(),
            "noise": self.noise().iter().map(|n| json!({
                "method": n.method, "kind": n.kind, "dim": n.dim,
            })).collect::<Vec<_>>(),
            "textures": self.textures(),
            "kernel": {
                "level": sh.optimization.level.number(),
                "expressions": size.exprs,
                "statements": size.stmts,
                "operations": size.ops,
            },
        })
    }

    /// The facts as text, one parameter a line as RSL declares it.
    pub fn to_text(&self) -> String {
        let sh = self.shader;
        let mut out = format!("{} \"{}\"\n", sh.kind.name(), sh.name);
        if sh.params.is_empty() {
            out.push_str("  parameters: none\n");
        } else {
            out.push_str("  parameters:\n");
        }
        for p in &sh.params {
            let array = p.array.map(|n| format!("[{n}]")).unwrap_or_default();
            let default = match &p.default {
                Some(d) => format!(" = {}", default_text(d)),
                None => String::new(),
            };
            out.push_str(&format!(
                "    {}{} {} {}{array}{default}\n",
                if p.output { "output " } else { "" },
                if p.varying { "varying" } else { "uniform" },
                p.ty,
                p.name
            ));
        }
        let list = |v: Vec<&str>| {
            if v.is_empty() {
                "none".to_string()
            } else {
                v.join(", ")
            }
        };
        out.push_str(&format!("  reads: {}\n", list(self.reads())));
        out.push_str(&format!("  writes: {}\n", list(self.writes())));
        let noise: Vec<String> = self
            .noise()
            .iter()
            .map(|n| format!("{} {} {}D", n.method, n.kind, n.dim))
            .collect();
        out.push_str(&format!(
            "  noise: {}\n",
            list(noise.iter().map(String::as_str).collect())
        ));
        out.push_str(&format!("  textures: {}\n", list(self.textures())));
        let size = self.size();
        out.push_str(&format!(
            "  kernel at {}: {} expressions, {} statements, {} operations\n",
            sh.optimization.level, size.exprs, size.stmts, size.ops
        ));
        out
    }
}

fn default_json(d: Option<&DefaultValue>) -> Value {
    match d {
        None => Value::Null,
        Some(DefaultValue::String(s)) => json!(s),
        Some(DefaultValue::Numbers(v)) if v.len() == 1 => json!(v[0]),
        Some(DefaultValue::Numbers(v)) => json!(v),
    }
}

fn default_text(d: &DefaultValue) -> String {
    match d {
        DefaultValue::String(s) => format!("{s:?}"),
        DefaultValue::Numbers(v) if v.len() == 1 => v[0].to_string(),
        DefaultValue::Numbers(v) => format!(
            "({})",
            v.iter().map(f64::to_string).collect::<Vec<_>>().join(", ")
        ),
    }
}
