//! The compiler's embedding API: [`CompiledShader`], a shader compiled from
//! source with everything an application needs (its IR, WGSL, binding
//! layout and parameters), and [`CompileError`], which renders as
//! codespan diagnostics. `salt_runtime::api` runs a `CompiledShader`.
//!
//! ```
//! use salt_compiler::{CompiledShader, CompileOptions, ParamValue};
//!
//! let src = "surface tint(float Kd = 0.5; color base = 1) { Ci = Kd * base; }";
//! let shader = CompiledShader::compile("tint.sl", src, &CompileOptions::default()).unwrap();
//! assert_eq!(shader.name(), "tint");
//! assert_eq!(shader.params().len(), 2);
//! // Parameter values are compile-time constants: binding recompiles.
//! let red = shader.with_params(&[("base", ParamValue::Triple([1.0, 0.0, 0.0]))]).unwrap();
//! assert!(red.wgsl().unwrap().wgsl.contains("@compute"));
//! // Errors carry spans and render like the CLI's.
//! let err = CompiledShader::compile("bad.sl", "surface s() { Ci = nope; }", &CompileOptions::default())
//!     .err()
//!     .unwrap();
//! assert!(err.to_string().contains("bad.sl:1:20"));
//! ```

#![deny(missing_docs)]

use crate::ast::ShaderKind;
use crate::backend::wgsl::{self, GpuModule};
use crate::diag::{Diagnostics, SourceMap};
use crate::ir::Kernel;
use crate::lower::{ParamInfo, ParamValue};
use crate::preprocess::{IncludeResolver, SearchPath};
use crate::CompileOptions;
use std::fmt;
use std::sync::{Arc, OnceLock};

/// An include resolver a [`CompiledShader`] can keep (to recompile when
/// parameters are bound).
pub type SharedResolver = Arc<dyn IncludeResolver + Send + Sync>;

/// A shader that compiled without errors.
pub struct CompiledShader {
    path: String,
    text: String,
    options: CompileOptions,
    resolver: SharedResolver,
    sources: SourceMap,
    warnings: Diagnostics,
    kind: ShaderKind,
    name: String,
    kernel: Kernel,
    params: Vec<ParamInfo>,
    /// With `LowerOptions::params_as_inputs`, the values of the bound
    /// parameters the kernel reads as inputs (`Lowered::param_inputs`).
    param_inputs: Vec<(String, Vec<f64>)>,
    /// What the optimizer did (for [`CompiledShader::explain`]).
    optimization: crate::ir::opt::Report,
    /// The validated module, emitted on first use.
    module: OnceLock<Result<GpuModule, wgsl::GpuError>>,
}

/// A compilation that failed: its diagnostics and the sources they point into.
pub struct CompileError {
    /// Every file the diagnostics refer to.
    pub sources: SourceMap,
    /// Errors (and any warnings) in source order.
    pub diagnostics: Diagnostics,
}

impl fmt::Display for CompileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.diagnostics.render(&self.sources).trim_end())
    }
}

impl fmt::Debug for CompileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl std::error::Error for CompileError {}

impl CompiledShader {
    /// Compiles `text` (named `path` in diagnostics; `#include` searches
    /// its folder, `options.include_dirs`, then Salt's stdlib).
    pub fn compile(
        path: &str,
        text: &str,
        options: &CompileOptions,
    ) -> Result<CompiledShader, CompileError> {
        let resolver = Arc::new(SearchPath::files(options.include_dirs.clone()));
        CompiledShader::compile_with(path, text, options, resolver)
    }

    /// [`CompiledShader::compile`] with the application's own include
    /// resolver (e.g. headers from memory or an asset system).
    pub fn compile_with(
        path: &str,
        text: &str,
        options: &CompileOptions,
        resolver: SharedResolver,
    ) -> Result<CompiledShader, CompileError> {
        let c = crate::compile_with(path, text, options, resolver.as_ref());
        if !c.ok() {
            return Err(CompileError {
                sources: c.sources,
                diagnostics: c.diagnostics,
            });
        }
        let lowered = c.shader.expect("ok() means a shader");
        Ok(CompiledShader {
            path: path.to_string(),
            text: text.to_string(),
            options: options.clone(),
            resolver,
            sources: c.sources,
            warnings: c.diagnostics,
            kind: lowered.kind,
            name: lowered.name,
            kernel: lowered.kernel,
            params: lowered.params,
            param_inputs: lowered.param_inputs,
            optimization: lowered.optimization,
            module: OnceLock::new(),
        })
    }

    /// The same shader with parameter values bound. Salt folds parameter
    /// values into the kernel as constants, so this recompiles; a name that
    /// is not a parameter, or a value of the wrong type, is a diagnostic.
    /// Compiled with `LowerOptions::params_as_inputs`, the bound floats,
    /// triples and strings are inputs instead: shaders that differ only
    /// in those values have the same kernel, which the CPU backend and
    /// the GPU compile once (their caches compare kernels).
    pub fn with_params(
        &self,
        values: &[(&str, ParamValue)],
    ) -> Result<CompiledShader, CompileError> {
        let mut options = self.options.clone();
        for (name, v) in values {
            options.lower.params.retain(|(n, _)| n != name);
            options.lower.params.push((name.to_string(), v.clone()));
        }
        CompiledShader::compile_with(&self.path, &self.text, &options, self.resolver.clone())
    }

    /// The shader's name (`surface NAME(...)`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Surface, displacement, light, volume or imager.
    pub fn kind(&self) -> ShaderKind {
        self.kind
    }

    /// The shader's parameters, in declaration order.
    pub fn params(&self) -> &[ParamInfo] {
        &self.params
    }

    /// The values of the parameter inputs (`InputKind::Param`) of a
    /// shader compiled with `LowerOptions::params_as_inputs`: a string's
    /// is its id in this kernel.
    pub fn param_inputs(&self) -> &[(String, Vec<f64>)] {
        &self.param_inputs
    }

    /// Warnings of the compilation (it had no errors).
    pub fn warnings(&self) -> &Diagnostics {
        &self.warnings
    }

    /// The sources the diagnostics and the IR's spans point into.
    pub fn sources(&self) -> &SourceMap {
        &self.sources
    }

    /// The IR kernel both backends run.
    pub fn ir(&self) -> &Kernel {
        &self.kernel
    }

    /// What the kernel was specialized to and holds (`salt compile
    /// --explain`).
    pub fn explain(&self) -> String {
        crate::lower::explain::parts(
            self.kind,
            &self.name,
            &self.params,
            &self.kernel,
            &self.optimization,
        )
    }

    /// The IR as text (`salt compile --emit ir`).
    pub fn ir_text(&self) -> String {
        crate::ir::print_kernel(&self.kernel)
    }

    /// The validated naga module, its WGSL text and binding
    /// [`Layout`](wgsl::Layout) (see the README's binding table),
    /// emitted once and kept.
    pub fn wgsl(&self) -> Result<&GpuModule, wgsl::GpuError> {
        self.module
            .get_or_init(|| wgsl::emit(&self.kernel))
            .as_ref()
            .map_err(Clone::clone)
    }
}
