//! Checking and lowering in one pass: the AST of one shader is resolved
//! (scopes, RSL's types and promotions, shader-type globals, overloads) and
//! lowered to one IR [`Kernel`], with user functions inlined at each call.
//!
//! Why one pass: RSL functions are inlined (there is no recursion) and
//! overloads of built-ins are chosen by the argument types, so the type of
//! every expression is known exactly where its IR is built. Errors are
//! collected and lowering goes on after them (an erroneous expression
//! yields `None` and nothing more is reported about it), so one run reports
//! many errors. Functions that are never called are still checked, once,
//! against their declared parameter types.

mod arrays;
mod builtins;
mod calls;
pub mod explain;
mod expr;
mod functions;
pub mod globals;
mod network;
mod operators;
mod options;
mod params;
mod queries;
mod rays;
mod spaces;
mod special;
mod stmt;
mod strings;
mod textures;
pub mod types;

use crate::ast::{self, FuncDef, ShaderKind};
use crate::diag::Code;
use crate::diag::{Diagnostic, Diagnostics, Span};
use crate::ir::opt::Report;
use crate::ir::{Block, Builder, Expr, Expression, Handle, InputKind, Kernel, Local, Stmt, Ty};
use crate::model::{Meaning, Use};
use std::collections::HashMap;
use types::SlTy;

pub use builtins::{builtin_doc, builtin_names, is_builtin, BuiltinDoc};
pub use network::{lower_network, Instance, Network};
pub use options::{
    default_lights, renderer_info, DefaultValue, LightSpec, LowerOptions, Lowered, NoiseUse,
    ParamInfo, ParamValue, SceneQueries, TextureFacts, TextureFiles, TextureSource,
};

type H = Handle<Expression>;

/// The most IR operations one shader (or one RIB object's network) may
/// lower to. Functions are inlined, so a shader can grow exponentially
/// with its source (`f(x) = g(x) + g(x)`, `g(x) = h(x) + h(x)`, ...); the
/// size is checked at every call as it is inlined.
pub const MAX_KERNEL_EXPRESSIONS: usize = 500_000;

/// The most elements a resizable array (`float a[]`, PRMan 13) holds:
/// every backend keeps this many behind a length; growing past it stops
/// the run with an error at the operation.
pub const MAX_RESIZABLE_ARRAY: u32 = 256;

#[derive(Clone, Debug)]
enum Sym {
    Var {
        /// Where the source declares it (a parameter, a local, an
        /// `extern`): what a use of it means to a tool.
        decl: Span,
        local: Handle<Local>,
        ty: SlTy,
        writable: bool,
        str_value: Option<String>,
    },
    Funcs(Vec<usize>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FrameKind {
    Loop,
    /// A function or shader body wrapped in a run-once loop so that
    /// `return` can leave it.
    Once,
    /// A function body that needs no wrapping (its only `return` is last).
    Plain,
}

/// The `L` and `Cl` of an `illuminance` loop being lowered, its light
/// counter and, per light it visits, that light's parameters (for
/// `lightsource()`).
#[derive(Clone)]
struct LightVars {
    l: Handle<Local>,
    cl: Handle<Local>,
    counter: Option<Handle<Local>>,
    params: Vec<network::ParamMap>,
}

struct Frame {
    kind: FrameKind,
    id: i32,
    needs_check: bool,
    ret: Option<(Handle<Local>, SlTy)>,
}

#[derive(Clone, Copy)]
struct Val {
    h: H,
    ty: SlTy,
    /// For whole-array references: the array local.
    arr: Option<Handle<Local>>,
}

struct Lowerer<'a> {
    opts: &'a LowerOptions,
    kind: ShaderKind,
    b: Builder,
    /// The finished body (prologue, then the shader's code).
    body: Block,
    diags: Diagnostics,
    funcs: Vec<&'a FuncDef>,
    func_called: Vec<bool>,
    scopes: Vec<HashMap<String, Sym>>,
    /// Scope stacks of the callers of the functions being inlined.
    caller_scopes: Vec<Vec<HashMap<String, Sym>>>,
    prologue: Block,
    frames: Vec<Frame>,
    next_frame_id: i32,
    pending: Option<Handle<Local>>,
    globals: HashMap<String, Handle<Local>>,
    inline_stack: Vec<String>,
    /// Set once the kernel passes [`MAX_KERNEL_EXPRESSIONS`] (reported once).
    too_large: bool,
    /// Set once [`LowerOptions::stop`] says so: nothing more is lowered.
    stopped: Option<crate::stop::Stopped>,
    /// While uncalled functions are checked: calls are typed, not inlined.
    checking_uncalled: bool,
    random_sites: u32,
    /// `L` and `Cl` of the innermost illuminance loop.
    light_vars: Vec<LightVars>,
    /// The light of each `illuminate`/`solar` block being lowered
    /// (innermost last): what a ray-traced `shadow` aims at.
    emitters: Vec<rays::Emitter>,
    /// `trace` calls lowered so far (each a site: an output pair and an
    /// input, `ir::rays::trace_from`).
    trace_sites: u32,
    /// The light loops of each caller of the function being inlined
    /// (innermost last), for `extern vector L` in the callee.
    caller_light_vars: Vec<Vec<LightVars>>,
    /// Each resizable array (`float a[]`) and the local holding its
    /// length.
    lengths: HashMap<Handle<Local>, Handle<Local>>,
    warned: Vec<&'static str>,
    /// The lights of a connected network (`None`: the scene's
    /// [`LightSpec`]s are inlined instead).
    network_lights: Option<Vec<network::NetLight<'a>>>,
    /// Parameters of the shaders already lowered into this kernel, for
    /// message passing.
    messages: HashMap<ShaderKind, network::ParamMap>,
    /// Shader space of the shader being lowered, when known.
    shader_space: Option<[f64; 16]>,
    /// Where the scene binds the shader being lowered.
    bind_span: Option<Span>,
    /// The role of the network's shader being lowered (`surface`,
    /// `light2`, ...): what its parameter inputs' names start with.
    param_role: String,
    /// The parameter inputs made so far, with their values.
    param_inputs: Vec<(String, Vec<f64>)>,
    /// The string parameter inputs made so far, with the strings bound:
    /// their ids are the final kernel's ([`resolve_string_inputs`]).
    string_inputs: Vec<(String, String)>,
    /// What each name written in the source was resolved to (once per
    /// place, though inlining lowers a function's body once per call).
    uses: HashMap<Span, Meaning>,
    /// The noise expansions made, once each.
    noise_uses: Vec<NoiseUse>,
    /// The locals the shader's code reads by name, and those it assigns
    /// (what `salt info` says of the globals).
    read: std::collections::HashSet<Handle<Local>>,
    written: std::collections::HashSet<Handle<Local>>,
    /// The `--noise auto` bench table, parsed at its first use.
    auto_table: std::cell::OnceCell<Result<Vec<crate::noise::auto::Measured>, String>>,
}

/// The global scope of a program: its functions by name.
fn function_scope(funcs: &[&FuncDef]) -> HashMap<String, Sym> {
    let mut by_name: HashMap<String, Vec<usize>> = HashMap::new();
    for (i, f) in funcs.iter().enumerate() {
        by_name.entry(f.name.name.clone()).or_default().push(i);
    }
    by_name
        .into_iter()
        .map(|(n, v)| (n, Sym::Funcs(v)))
        .collect()
}

/// What lowering a program gives: the shader (`None` where there is none
/// or the compilation was stopped), every diagnostic, and what each name
/// the lowerer met was resolved to.
pub struct Lowering {
    pub shader: Option<Lowered>,
    pub diagnostics: Diagnostics,
    /// Sorted by place.
    pub uses: Vec<Use>,
}

/// Lowers the shader of `program` (the first shader definition, or the one
/// named `shader`).
pub fn lower_program(
    program: &ast::Program,
    opts: &LowerOptions,
    shader: Option<&str>,
) -> Lowering {
    let mut diags = Diagnostics::default();
    let shaders: Vec<&ast::ShaderDef> = program
        .items
        .iter()
        .filter_map(|i| match i {
            ast::Item::Shader(s) => Some(s),
            _ => None,
        })
        .collect();
    let funcs = network::program_funcs(program);
    let chosen = network::find_shader(program, shader);
    let mut lw = Lowerer::new(
        opts,
        chosen.map(|s| s.kind).unwrap_or(ShaderKind::Surface),
        funcs,
    );
    let Some(sh) = chosen else {
        lw.check_uncalled_functions();
        diags.extend(std::mem::take(&mut lw.diags));
        let span = Span::default();
        let msg = match shader {
            Some(n) => format!("no shader named `{n}` in this file"),
            None => "no shader definition in this file".to_string(),
        };
        diags.push(Diagnostic::error(Code::NoShader, span, msg).with_note(
            "help: a shader starts with `surface`, `displacement`, `light`, `volume` or `imager`, then its name",
        ));
        return Lowering {
            shader: None,
            diagnostics: diags,
            uses: lw.take_uses(),
        };
    };
    for extra in shaders.iter().skip(1) {
        if shader.is_none() {
            diags.push(
                Diagnostic::warning(
                    Code::ExtraShader,
                    extra.name.span,
                    format!(
                        "only the first shader is compiled; `{}` is ignored",
                        extra.name.name
                    ),
                )
                .with_secondary(sh.name.span, "this shader is compiled"),
            );
        }
    }
    let params = lw.shader(sh);
    lw.check_uncalled_functions();
    lw.report_stop(sh.name.span);
    let mut kernel = lw.finish();
    diags.extend(std::mem::take(&mut lw.diags));
    let uses = lw.take_uses();
    let noise = std::mem::take(&mut lw.noise_uses);
    let mut param_inputs = std::mem::take(&mut lw.param_inputs);
    let string_inputs = std::mem::take(&mut lw.string_inputs);
    let (reads, writes) = (lw.globals_in(&lw.read), lw.globals_in(&lw.written));
    kernel.set_name(sh.name.name.clone());
    let kernel = finish_kernel(kernel, &mut diags, sh.name.span, opts);
    Lowering {
        shader: kernel.map(|(kernel, optimization)| Lowered {
            kind: sh.kind,
            name: sh.name.name.clone(),
            param_inputs: {
                resolve_string_inputs(&kernel, &string_inputs, &mut param_inputs);
                param_inputs
            },
            kernel,
            params,
            optimization,
            noise,
            reads,
            writes,
        }),
        diagnostics: diags,
        uses,
    }
}

/// Differentiates and optimizes a lowered kernel, validating it before
/// and after each pass ([`crate::ir::validate`]). A kernel that fails
/// validation is a bug in Salt, reported as an internal error at `at`
/// (never a panic); a kernel from erroneous source is neither validated
/// nor optimized (it was lowered only to find more errors).
/// The values of string parameter inputs (`(input, string bound)`), as
/// ids into `kernel`'s strings, appended to `param_inputs`. A string the
/// kernel does not hold (no literal of the shader is that string) gets a
/// fresh id past the table, one per distinct string, so that it equals
/// only itself.
pub(crate) fn resolve_string_inputs(
    kernel: &Kernel,
    string_inputs: &[(String, String)],
    param_inputs: &mut Vec<(String, Vec<f64>)>,
) {
    let strings = kernel.strings();
    let mut fresh: Vec<&str> = Vec::new();
    for (input, value) in string_inputs {
        let id = match strings.iter().position(|s| s == value) {
            Some(i) => i,
            None => {
                let k = match fresh.iter().position(|s| s == value) {
                    Some(k) => k,
                    None => {
                        fresh.push(value);
                        fresh.len() - 1
                    }
                };
                strings.len() + k
            }
        };
        param_inputs.push((input.clone(), vec![id as f64]));
    }
}

pub(crate) fn finish_kernel(
    mut kernel: Kernel,
    diags: &mut Diagnostics,
    at: Span,
    opts: &LowerOptions,
) -> Option<(Kernel, Report)> {
    use crate::ir::opt::OptError;
    use crate::ir::validate::{validate, Stage};
    if diags.has_errors() {
        return Some((kernel, Report::default()));
    }
    let checked = validate(&kernel, Stage::Lowered)
        .map_err(OptError::Invalid)
        .and_then(|_| {
            crate::ir::deriv::differentiate(&mut kernel);
            validate(&kernel, Stage::Final).map_err(OptError::Invalid)?;
            crate::ir::opt::optimize(&mut kernel, opts.opt_level, &opts.stop)
        });
    match checked {
        Ok(report) => Some((kernel, report)),
        Err(OptError::Stopped(why)) => {
            diags.push(stopped_diagnostic(why, at));
            None
        }
        Err(OptError::Invalid(e)) => {
            diags.push(
                Diagnostic::error(
                    Code::Internal,
                    at,
                    format!("internal error: invalid IR {e}"),
                )
                .with_note("this is a bug in Salt; please report it with the shader"),
            );
            None
        }
    }
}

/// The error of a compilation that [`LowerOptions::stop`] ended, at the
/// shader's name.
pub(crate) fn stopped_diagnostic(why: crate::stop::Stopped, at: Span) -> Diagnostic {
    Diagnostic::error(Code::CompilationStopped, at, why.to_string()).with_note(match why {
        crate::stop::Stopped::Deadline => {
            "help: the service compiling this shader bounds the time a compilation may take"
        }
        crate::stop::Stopped::Cancelled => "the text changed before the compilation finished",
    })
}

impl<'a> Lowerer<'a> {
    fn new(opts: &'a LowerOptions, kind: ShaderKind, funcs: Vec<&'a FuncDef>) -> Lowerer<'a> {
        let global_scope = function_scope(&funcs);
        let n = funcs.len();
        Lowerer {
            opts,
            kind,
            b: Builder::new(""),
            body: Vec::new(),
            diags: Diagnostics::default(),
            funcs,
            func_called: vec![false; n],
            scopes: vec![global_scope],
            caller_scopes: Vec::new(),
            prologue: Vec::new(),
            frames: Vec::new(),
            next_frame_id: 1,
            pending: None,
            globals: HashMap::new(),
            inline_stack: Vec::new(),
            too_large: false,
            stopped: None,
            checking_uncalled: false,
            random_sites: 0,
            light_vars: Vec::new(),
            emitters: Vec::new(),
            trace_sites: 0,
            caller_light_vars: Vec::new(),
            warned: Vec::new(),
            lengths: HashMap::new(),
            network_lights: None,
            messages: HashMap::new(),
            shader_space: None,
            bind_span: None,
            param_role: String::new(),
            param_inputs: Vec::new(),
            string_inputs: Vec::new(),
            uses: HashMap::new(),
            noise_uses: Vec::new(),
            read: Default::default(),
            written: Default::default(),
            auto_table: std::cell::OnceCell::new(),
        }
    }

    /// Reports an error, and returns it for notes (a repeat of one already
    /// reported, from another call of the same function, is not kept).
    fn error(&mut self, code: Code, span: Span, msg: impl Into<String>) -> &mut Diagnostic {
        self.diags.report(Diagnostic::error(code, span, msg))
    }

    /// Whether lowering must stop now ([`LowerOptions::stop`]); once it
    /// has, every later statement and call is skipped.
    fn stopping(&mut self) -> bool {
        if self.stopped.is_none() {
            self.stopped = self.opts.stop.check().err();
        }
        self.stopped.is_some()
    }

    /// The error of a lowering that stopped, at `at`.
    fn report_stop(&mut self, at: Span) {
        if let Some(why) = self.stopped {
            self.diags.push(stopped_diagnostic(why, at));
        }
    }

    /// The kernel lowered so far, with the assembled body; an ill-typed
    /// expression the builder met is left in it for the validator.
    fn finish(&mut self) -> Kernel {
        let b = std::mem::replace(&mut self.b, Builder::new(""));
        b.finish(std::mem::take(&mut self.body))
    }

    fn warn_once(&mut self, code: Code, key: &'static str, span: Span, msg: &str) {
        if !self.warned.contains(&key) {
            self.warned.push(key);
            self.diags.push(Diagnostic::warning(code, span, msg));
        }
    }

    // ---- emission -------------------------------------------------------

    /// Appends an expression (typed and value numbered by the builder).
    fn push_expr(&mut self, expr: Expr, span: Span) -> H {
        self.b.push(expr, span)
    }

    fn push_stmt(&mut self, s: Stmt) {
        self.b.stmt(s);
    }

    fn begin_block(&mut self) {
        self.b.begin_block();
    }

    fn end_block(&mut self) -> Block {
        self.b.end_block()
    }

    fn new_local(&mut self, name: &str, ty: Ty, len: Option<u32>, span: Span) -> Handle<Local> {
        self.b.local(name, ty, len, span)
    }

    fn store(&mut self, local: Handle<Local>, value: H) {
        self.push_stmt(Stmt::Store { local, value });
    }

    /// Stores `value` in `local`, or in its element `index`.
    fn store_at(&mut self, local: Handle<Local>, index: Option<H>, value: H) {
        match index {
            Some(index) => self.push_stmt(Stmt::StoreElem {
                local,
                index,
                value,
            }),
            None => self.store(local, value),
        }
    }

    /// Adds `Store(local, expr)` to the kernel prologue (for globals and
    /// flags created in the middle of lowering).
    fn prologue_store(&mut self, local: Handle<Local>, expr: Expr, span: Span) {
        let (h, emit) = self.b.detached(expr, span);
        self.prologue.push(emit);
        self.prologue.push(Stmt::Store { local, value: h });
    }

    /// The input of global `name`.
    fn input(&mut self, name: &str, ty: Ty) -> u32 {
        self.b.input(InputKind::Global(name.to_string()), ty)
    }

    // ---- scopes ---------------------------------------------------------

    fn lookup(&self, name: &str) -> Option<&Sym> {
        self.scopes.iter().rev().find_map(|s| s.get(name))
    }

    /// Records what the name written at `span` means (the first
    /// resolution of a place stands: every inlined copy resolves it alike).
    fn note_use(&mut self, span: Span, meaning: Meaning) {
        self.uses.entry(span).or_insert(meaning);
    }

    /// The names of the shader globals among `locals`, sorted.
    fn globals_in(&self, locals: &std::collections::HashSet<Handle<Local>>) -> Vec<String> {
        let mut v: Vec<String> = self
            .globals
            .iter()
            .filter(|(_, l)| locals.contains(l))
            .map(|(n, _)| n.clone())
            .collect();
        v.sort_unstable();
        v
    }

    /// The uses recorded, by place.
    fn take_uses(&mut self) -> Vec<Use> {
        let mut uses: Vec<Use> = std::mem::take(&mut self.uses)
            .into_iter()
            .map(|(span, meaning)| Use { span, meaning })
            .collect();
        uses.sort_by_key(|u| u.span);
        uses
    }

    fn declare(&mut self, name: &str, sym: Sym) {
        self.scopes
            .last_mut()
            .expect("scope")
            .insert(name.to_string(), sym);
    }

    /// The local holding shader global `name`, created on first use.
    fn global(&mut self, name: &str, span: Span) -> Option<(Handle<Local>, SlTy, bool)> {
        let (ty, access) = globals::lookup(self.kind, name)?;
        if let Some(&l) = self.globals.get(name) {
            return Some((l, ty, access == globals::Access::Write));
        }
        let local = self.new_local(name, ty.ir(), None, span);
        self.globals.insert(name.to_string(), local);
        let init = match (self.kind, name) {
            (ShaderKind::Surface, "Ci") | (ShaderKind::Light, "L" | "Cl" | "Ol") => None,
            (ShaderKind::Surface, "Oi") => Some("Os"),
            _ => Some(name),
        };
        match init {
            Some(src) => {
                let idx = self.input(src, ty.ir());
                self.prologue_store(local, Expr::Input(idx), span);
            }
            None => {
                let z = self.prologue_zero(ty.ir(), span);
                self.prologue.push(Stmt::Store { local, value: z });
            }
        }
        if globals::outputs(self.kind).contains(&name) && !self.b.has_output(name) {
            self.b.output(name, ty.ir(), local);
        }
        Some((local, ty, access == globals::Access::Write))
    }

    fn prologue_zero(&mut self, ty: Ty, span: Span) -> H {
        let (z, emit) = self.b.detached(Expr::Float(0.0), span);
        self.prologue.push(emit);
        if ty == Ty::Float {
            return z;
        }
        let (h, emit) = self.b.detached(Expr::Splat(z, ty), span);
        self.prologue.push(emit);
        h
    }

    /// The kernel's "pending jump" flag for multi-level exits.
    fn pending_flag(&mut self, span: Span) -> Handle<Local> {
        if let Some(p) = self.pending {
            return p;
        }
        let l = self.new_local("salt_jump", Ty::Int, None, span);
        self.prologue_store(l, Expr::Int(0), span);
        self.pending = Some(l);
        l
    }

    fn fconst(&mut self, v: f64, span: Span) -> H {
        self.push_expr(Expr::Float(v), span)
    }

    /// A float constant of a float, triple or matrix type (matrices get it
    /// on the diagonal).
    fn fconst_ty(&mut self, v: f64, ty: SlTy, span: Span) -> H {
        let f = self.fconst(v, span);
        if ty.ir() == Ty::Float {
            f
        } else {
            self.push_expr(Expr::Splat(f, ty.ir()), span)
        }
    }

    fn string_id(&mut self, s: &str) -> u32 {
        self.b.string(s)
    }

    fn zero_local(&mut self, local: Handle<Local>, ty: SlTy, span: Span) {
        if ty.base == types::Base::String {
            let id = self.string_id("");
            let h = self.push_expr(Expr::Str(id), span);
            self.store(local, h);
            return;
        }
        match ty.array {
            None => {
                let z = self.fconst_ty(0.0, ty, span);
                let z = if ty.base == types::Base::Matrix {
                    self.zero_matrix(span)
                } else {
                    z
                };
                self.store(local, z);
            }
            Some(n) => {
                let z = self.fconst_ty(0.0, ty.elem(), span);
                for i in 0..n {
                    let idx = self.push_expr(Expr::Int(i as i32), span);
                    self.push_stmt(Stmt::StoreElem {
                        local,
                        index: idx,
                        value: z,
                    });
                }
            }
        }
    }

    fn zero_matrix(&mut self, span: Span) -> H {
        let z = self.fconst(0.0, span);
        self.push_expr(Expr::Compose(vec![z; 16]), span)
    }

    /// Evaluates an initializer into a local. Returns the value stored in
    /// a local that is not an array.
    fn init_local(&mut self, local: Handle<Local>, ty: SlTy, init: &'a ast::Expr) -> Option<H> {
        if let (Some(n), ast::ExprKind::ArrayLit(items)) = (ty.array, &init.kind) {
            // A resizable array's initializer sets its length.
            if items.len() as u32 != n && !self.lengths.contains_key(&local) {
                self.error(
                    Code::ArrayUse,
                    init.span,
                    format!(
                        "array of {n} elements initialized with {} values",
                        items.len()
                    ),
                );
            }
            for (i, item) in items.iter().enumerate().take(n as usize) {
                if let Some(v) = self.expr_as(item, ty.elem()) {
                    let idx = self.push_expr(Expr::Int(i as i32), item.span);
                    self.push_stmt(Stmt::StoreElem {
                        local,
                        index: idx,
                        value: v.h,
                    });
                }
            }
            return None;
        }
        if ty.array.is_some() {
            self.error(
                Code::ArrayUse,
                init.span,
                "an array is initialized with `{ ... }`",
            );
            return None;
        }
        let v = self.expr_as(init, ty)?;
        self.store(local, v.h);
        Some(v.h)
    }

    /// The constant string a value of type `ty` is, if it is one.
    fn string_value(&self, ty: SlTy, value: Option<H>) -> Option<String> {
        value
            .filter(|_| ty.base == types::Base::String && ty.array.is_none())
            .and_then(|h| self.str_const(h))
    }

    fn const_len(&mut self, e: &ast::Expr) -> Option<u32> {
        match e.kind {
            ast::ExprKind::Number(n) if n >= 1.0 && n.fract() == 0.0 && n <= 65536.0 => {
                Some(n as u32)
            }
            _ => {
                self.error(
                    Code::ArrayUse,
                    e.span,
                    "array size must be a positive whole number",
                );
                None
            }
        }
    }

    /// The constant string an expression evaluates to, if known.
    fn str_const(&self, h: H) -> Option<String> {
        match self.b.expr(h) {
            Expr::Str(i) => Some(self.b.kernel().strings()[*i as usize].clone()),
            _ => None,
        }
    }

    /// Lowers a function or shader body inside a frame (wrapped in a
    /// run-once loop when `return` must be able to leave it early).
    fn body_frame(
        &mut self,
        wrap: bool,
        ret: Option<(Handle<Local>, SlTy)>,
        body: &'a [ast::Stmt],
        shader: bool,
    ) {
        let id = self.next_frame_id;
        self.next_frame_id += 1;
        let kind = if wrap {
            FrameKind::Once
        } else {
            FrameKind::Plain
        };
        self.frames.push(Frame {
            kind,
            id,
            needs_check: false,
            ret,
        });
        if wrap {
            self.begin_block();
        }
        self.scopes.push(HashMap::new());
        for s in body {
            self.stmt(s);
        }
        self.scopes.pop();
        if wrap {
            self.push_stmt(Stmt::Break);
            let b = self.end_block();
            self.push_stmt(Stmt::Loop {
                body: b,
                continuing: Vec::new(),
                // One trip at most: the loop budget never stops it.
                span: crate::diag::Span::default(),
            });
        }
        let frame = self.frames.pop().expect("frame");
        if wrap && frame.needs_check && !shader {
            self.after_loop_check();
        }
    }

    /// After a loop that a multi-level jump went through: continue the jump
    /// in the enclosing frame.
    fn after_loop_check(&mut self) {
        // Plain frames add no IR loop, so `break` here leaves the nearest
        // frame that does.
        let Some(parent) = self
            .frames
            .iter()
            .rev()
            .find(|f| f.kind != FrameKind::Plain)
        else {
            return;
        };
        let (pid, pkind) = (parent.id, parent.kind);
        let span = Span::default();
        let flag = self.pending_flag(span);
        let load = self.push_expr(Expr::Load(flag), span);
        let zero = self.push_expr(Expr::Int(0), span);
        let set = self.push_expr(Expr::Binary(crate::ir::BinaryOp::Ne, load, zero), span);
        self.begin_block();
        let brk = self.push_expr(Expr::Int(pid * 2), span);
        let is_brk = self.push_expr(Expr::Binary(crate::ir::BinaryOp::Eq, load, brk), span);
        self.begin_block();
        let z = self.push_expr(Expr::Int(0), span);
        self.store(flag, z);
        self.push_stmt(Stmt::Break);
        let accept = self.end_block();
        self.begin_block();
        if pkind == FrameKind::Loop {
            let cont = self.push_expr(Expr::Int(pid * 2 + 1), span);
            let is_cont = self.push_expr(Expr::Binary(crate::ir::BinaryOp::Eq, load, cont), span);
            self.begin_block();
            let z = self.push_expr(Expr::Int(0), span);
            self.store(flag, z);
            self.push_stmt(Stmt::Continue);
            let a2 = self.end_block();
            self.push_stmt(Stmt::If {
                cond: is_cont,
                accept: a2,
                reject: vec![Stmt::Break],
            });
        } else if pkind == FrameKind::Once {
            self.push_stmt(Stmt::Break);
        }
        let reject = self.end_block();
        self.push_stmt(Stmt::If {
            cond: is_brk,
            accept,
            reject,
        });
        let outer = self.end_block();
        self.push_stmt(Stmt::If {
            cond: set,
            accept: outer,
            reject: Vec::new(),
        });
    }

    /// Jumps out of frames until frame `target` (an index into `frames`),
    /// then breaks it or continues it.
    fn jump(&mut self, target: usize, is_continue: bool, span: Span) {
        let inner = self
            .frames
            .iter()
            .rposition(|f| f.kind != FrameKind::Plain)
            .expect("a loop frame");
        if target == inner {
            self.push_stmt(if is_continue {
                Stmt::Continue
            } else {
                Stmt::Break
            });
            return;
        }
        let code = self.frames[target].id * 2 + is_continue as i32;
        let flag = self.pending_flag(span);
        let c = self.push_expr(Expr::Int(code), span);
        self.store(flag, c);
        for f in &mut self.frames[target + 1..] {
            f.needs_check = true;
        }
        self.push_stmt(Stmt::Break);
    }

    fn check_uncalled_functions(&mut self) {
        // Last first: a function is defined before its callers, so checking
        // a caller marks what it calls, and a chain is checked once, not
        // once per link.
        for i in (0..self.funcs.len()).rev() {
            if self.func_called[i] {
                continue;
            }
            if self.stopping() {
                return;
            }
            let f = self.funcs[i];
            // Library headers are checked by their own tests, not in every shader.
            if f.name.span.file != 0 {
                continue;
            }
            let saved_b = std::mem::replace(&mut self.b, Builder::new(""));
            let saved_pro = std::mem::take(&mut self.prologue);
            let saved_globals = std::mem::take(&mut self.globals);
            let saved_pending = self.pending.take();
            let saved_kind = self.kind;
            let mut args = Vec::new();
            for p in &f.params {
                let ty = SlTy {
                    array: p.array.as_ref().map(|_| 1),
                    ..SlTy::from_ast(p.ty)
                };
                let l = self.new_local(&p.name.name, ty.ir(), ty.array, p.name.span);
                args.push((l, ty, None));
            }
            self.checking_uncalled = true;
            self.inline_body(i, &args, f.name.span);
            self.checking_uncalled = false;
            self.b = saved_b;
            self.prologue = saved_pro;
            self.globals = saved_globals;
            self.pending = saved_pending;
            self.kind = saved_kind;
        }
    }
}
