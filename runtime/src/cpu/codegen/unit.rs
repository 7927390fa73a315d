//! Module plumbing: the JIT module a kernel compiles into, its imports,
//! stop sites and tables ([`Unit`]), and each function declared, built
//! and defined once ([`compile_kernel`]).

use super::*;

/// What every function of one kernel shares while it is compiled.
pub(crate) struct Unit {
    pub module: JITModule,
    pub sites: Vec<Site>,
    /// Table contents as 32-bit patterns (f32 or i32), at stable addresses.
    pub tables: Vec<Box<[u32]>>,
    /// Image files by slot (the `Env`'s `images`).
    pub image_names: Vec<String>,
    /// `format` calls by slot (the `Env`'s `formats`).
    pub formats: Vec<FormatCall>,
    /// Imported runtime functions by symbol.
    imports: HashMap<&'static str, FuncId>,
    /// Which instructions the code may use.
    pub isa: super::super::Isa,
    functions: usize,
}

impl Unit {
    pub fn new(module: JITModule, isa: super::super::Isa) -> Unit {
        Unit {
            module,
            isa,
            sites: Vec::new(),
            tables: Vec::new(),
            image_names: Vec::new(),
            formats: Vec::new(),
            imports: HashMap::new(),
            functions: 0,
        }
    }

    pub(super) fn ptr(&self) -> Type {
        self.module.target_config().pointer_type()
    }

    pub(super) fn import(
        &mut self,
        name: &'static str,
        params: &[Type],
        ret: Option<Type>,
    ) -> Res<FuncId> {
        if let Some(id) = self.imports.get(name) {
            return Ok(*id);
        }
        let mut sig = self.module.make_signature();
        sig.params.extend(params.iter().map(|t| AbiParam::new(*t)));
        sig.returns.extend(ret.map(AbiParam::new));
        let id = self
            .module
            .declare_function(name, Linkage::Import, &sig)
            .map_err(|e| CompileError(e.to_string()))?;
        self.imports.insert(name, id);
        Ok(id)
    }

    pub(super) fn image_slot(&mut self, name: &str) -> u32 {
        match self.image_names.iter().position(|n| n == name) {
            Some(i) => i as u32,
            None => {
                self.image_names.push(name.to_string());
                self.image_names.len() as u32 - 1
            }
        }
    }

    pub(super) fn format_slot(&mut self, call: FormatCall) -> u32 {
        self.formats.push(call);
        self.formats.len() as u32 - 1
    }

    pub(super) fn site(&mut self, s: Site) -> u32 {
        self.sites.push(s);
        STATUS_FIRST_SITE + self.sites.len() as u32 - 1
    }

    pub(super) fn define(&mut self, id: FuncId, func: cranelift_codegen::ir::Function) -> Res<()> {
        let mut ctx = self.module.make_context();
        ctx.func = func;
        if std::env::var_os("SALT_CPU_DUMP").is_some() {
            ctx.set_disasm(true);
        }
        self.module
            .define_function(id, &mut ctx)
            .map_err(|e| CompileError(format!("{e:?}")))?;
        if let Some(code) = ctx.compiled_code().and_then(|c| c.vcode.as_ref()) {
            eprintln!("{code}");
        }
        Ok(())
    }

    pub(super) fn fresh_name(&mut self, what: &str) -> String {
        self.functions += 1;
        format!("salt_{what}_{}", self.functions)
    }
}

/// Compiles kernel `k` and its helpers; returns the entry function.
pub(crate) fn compile_kernel(unit: &mut Unit, k: &Kernel, lanes: Lanes) -> Res<FuncId> {
    // Helpers call nothing (the validator's rule): they compile first,
    // each alone, and only the kernel's body calls them.
    let mut helpers = Vec::new();
    for f in k.functions() {
        let mut params = vec![unit.ptr(), clif_in(lanes, Ty::Int), unit.ptr()];
        for i in f.body.inputs() {
            params.extend(std::iter::repeat_n(clif_in(lanes, i.ty), i.ty.width()));
        }
        let name = unit.fresh_name(&f.name);
        let id = build(unit, &name, Linkage::Local, &params, |unit, b| {
            let mut g = Gen::new(unit, &f.body, b, Vec::new(), lanes);
            g.helper(f.result)?;
            g.finish();
            Ok(())
        })?;
        helpers.push(id);
    }
    let name = unit.fresh_name("kernel");
    let params = [unit.ptr()];
    build(unit, &name, Linkage::Export, &params, |unit, b| {
        let mut g = Gen::new(unit, k, b, helpers, lanes);
        g.top()?;
        g.finish();
        Ok(())
    })
}

/// Declares function `name` (`params` in, a `u32` status out), builds its
/// body with `body` (given the unit and the function's builder, which it
/// finishes with [`Gen::finish`]) and defines it: the one sequence every
/// function of a kernel goes through.
fn build(
    unit: &mut Unit,
    name: &str,
    linkage: Linkage,
    params: &[Type],
    body: impl FnOnce(&mut Unit, FunctionBuilder) -> Res<()>,
) -> Res<FuncId> {
    let mut sig = unit.module.make_signature();
    sig.params.extend(params.iter().map(|t| AbiParam::new(*t)));
    sig.returns.push(AbiParam::new(types::I32));
    let id = unit
        .module
        .declare_function(name, linkage, &sig)
        .map_err(|e| CompileError(e.to_string()))?;
    let mut func = cranelift_codegen::ir::Function::with_name_signature(Default::default(), sig);
    let mut fctx = FunctionBuilderContext::new();
    body(unit, FunctionBuilder::new(&mut func, &mut fctx))?;
    unit.define(id, func)?;
    Ok(id)
}
