//! Connecting shaders: the displacement, surface, light and atmosphere
//! shaders bound to one object are lowered into one kernel (the seed's
//! "the system connects procedures").
//!
//! The shaders run in the pipeline order of the RenderMan shading model,
//! as segments of one body:
//!
//! ```text
//! displacement (P, N) -> surface (Ci, Oi) <-> lights -> atmosphere (Ci, Oi)
//! ```
//!
//! Connection rules, each with a test in `tests/tests/it/connection.rs`:
//! - The segments share the shading globals, so what one writes the next
//!   reads: the displaced `P` and `N` are the surface's, the surface's
//!   `Ci`/`Oi` are the atmosphere's input.
//! - Light shaders are inlined into every `illuminance` loop and
//!   `ambient()` call: for light `k` the light's body runs with `Ps` set to
//!   the illuminated point, and the loop body sees `L` pointing from the
//!   surface to the light (the light's `L` reversed) and its `Cl`. A light
//!   with no `illuminate`/`solar` statement is ambient: it only adds to
//!   `ambient()`. A point outside an `illuminate` cone gets `Cl = 0`.
//! - A shader's `P` in a light shader is the origin of the light's shader
//!   space (where `LightSource` placed it).
//! - Parameter values the scene gives are constants (folded), or with
//!   `LowerOptions::params_as_inputs` float and triple values are uniform
//!   inputs `InputKind::Param("ROLE.NAME")` (ROLE `surface`, `light0`, ...); a float
//!   given for a triple parameter is promoted; a missing one keeps the
//!   shader's default. `Oi` starts as `Os`, `Ci` as black.
//! - Message passing reads the other shaders' parameters (output or not)
//!   as they are at that point: `displacement("n", v)` in the surface and
//!   atmosphere, `surface("n", v)` in lights and the atmosphere,
//!   `atmosphere("n", v)` in the lights an atmosphere's own `illuminance`
//!   loops run (the only code lowered after the atmosphere's parameters), and
//!   `lightsource("n", v)` in an `illuminance` loop for the light being
//!   visited. Each returns 1 and converts the value to `v`'s type when the
//!   parameter exists, and returns 0 and leaves `v` unchanged otherwise.
//! - Each shader's "shader" space is the one given with it (the object's
//!   for surfaces, the light's for lights).

use super::types::SlTy;
use super::{Lowered, Lowerer, ParamValue, Sym};
use crate::ast::{self, FuncDef, LightLoopKind, ShaderDef, ShaderKind, Stmt as S};
use crate::diag::Code;
use crate::diag::{Diagnostic, Diagnostics, Span};
use crate::ir::{Expr, Handle, Local, Ty};
use std::collections::HashMap;

/// One shader bound in a scene.
#[derive(Clone, Debug)]
pub struct Instance<'p> {
    /// The parsed file (with the prelude).
    pub program: &'p ast::Program,
    /// Which shader of the file (default: the first).
    pub shader: Option<String>,
    pub params: Vec<(String, ParamValue)>,
    /// Shader space to current (camera) space, row vectors; `None` leaves
    /// "shader" space a kernel input.
    pub shader_space: Option<[f64; 16]>,
    /// Where the scene binds it (a RIB request), for binding errors.
    pub span: Option<Span>,
}

/// The shaders of one object.
#[derive(Clone, Debug, Default)]
pub struct Network<'p> {
    pub displacement: Option<Instance<'p>>,
    pub surface: Option<Instance<'p>>,
    pub lights: Vec<Instance<'p>>,
    pub atmosphere: Option<Instance<'p>>,
}

/// A shader's parameters by name, as message passing reads them.
pub(super) type ParamMap = HashMap<String, (Handle<Local>, SlTy)>;

/// A light of the network, resolved.
#[derive(Clone)]
pub(super) struct NetLight<'a> {
    pub def: &'a ShaderDef,
    pub funcs: Vec<&'a FuncDef>,
    pub inst: &'a Instance<'a>,
    /// No `illuminate` or `solar`: the light only adds to `ambient()`.
    pub ambient: bool,
    /// `light` and its index among the network's lights (see
    /// [`super::LowerOptions::params_as_inputs`]).
    pub role: String,
}

/// What a segment switch saves of the lowerer.
pub(super) struct SavedSegment<'a> {
    kind: ShaderKind,
    funcs: Vec<&'a FuncDef>,
    func_called: Vec<bool>,
    scopes: Vec<HashMap<String, Sym>>,
    caller_scopes: Vec<Vec<HashMap<String, Sym>>>,
    inline_stack: Vec<String>,
    frames: Vec<super::Frame>,
    light_vars: Vec<super::LightVars>,
    caller_light_vars: Vec<Vec<super::LightVars>>,
    globals: HashMap<String, Handle<Local>>,
    shader_space: Option<[f64; 16]>,
    bind_span: Option<Span>,
    param_role: String,
}

/// The functions of a program, in order.
pub(super) fn program_funcs(program: &ast::Program) -> Vec<&FuncDef> {
    program
        .items
        .iter()
        .filter_map(|i| match i {
            ast::Item::Function(f) => Some(f),
            _ => None,
        })
        .collect()
}

/// The shader `name` of a program (or its first).
pub(super) fn find_shader<'p>(
    program: &'p ast::Program,
    name: Option<&str>,
) -> Option<&'p ShaderDef> {
    program
        .items
        .iter()
        .filter_map(|i| match i {
            ast::Item::Shader(s) => Some(s),
            _ => None,
        })
        .find(|s| name.is_none_or(|n| s.name.name == n))
}

/// Whether a light body emits light (has `illuminate` or `solar`).
fn emits_light(body: &[S]) -> bool {
    fn any(s: &S) -> bool {
        match s {
            S::LightLoop { kind, body, .. } => {
                matches!(kind, LightLoopKind::Illuminate | LightLoopKind::Solar) || any(body)
            }
            S::If {
                arms, otherwise, ..
            } => arms.iter().any(|(_, s)| any(s)) || otherwise.as_deref().is_some_and(any),
            S::While { body, .. } | S::For { body, .. } => any(body),
            S::Block { body: v, .. } => v.iter().any(any),
            _ => false,
        }
    }
    body.iter().any(any)
}

/// The shader an instance names, if it is of kind `want`.
fn resolve<'p>(
    inst: &Instance<'p>,
    want: ShaderKind,
    role: &str,
    diags: &mut Diagnostics,
) -> Option<&'p ShaderDef> {
    let Some(def) = find_shader(inst.program, inst.shader.as_deref()) else {
        let name = inst.shader.as_deref().unwrap_or("(first)");
        diags.push(Diagnostic::error(
            Code::Network,
            inst.span.unwrap_or_default(),
            format!("no shader `{name}` to use as the {role}"),
        ));
        return None;
    };
    if def.kind != want {
        diags.push(
            Diagnostic::error(
                Code::Network,
                inst.span.unwrap_or(def.name.span),
                format!(
                    "`{}` is a {} shader, but it is bound as the {role}",
                    def.name.name,
                    def.kind.name()
                ),
            )
            .with_note(format!(
                "help: the {role} must be a `{}` shader",
                want.name()
            )),
        );
        return None;
    }
    Some(def)
}

/// Lowers the shaders of one object into one surface kernel whose outputs
/// are `Ci` and `Oi`.
pub fn lower_network<'a>(
    net: &'a Network<'a>,
    opts: &'a super::LowerOptions,
) -> (Option<Lowered>, Diagnostics) {
    let mut diags = Diagnostics::default();
    // The pipeline's segments in order, each (instance, its shader, role).
    let mut segments = Vec::new();
    for (inst, kind, role) in [
        (&net.displacement, ShaderKind::Displacement, "displacement"),
        (&net.surface, ShaderKind::Surface, "surface"),
        (&net.atmosphere, ShaderKind::Volume, "atmosphere"),
    ] {
        if let Some(inst) = inst {
            if let Some(def) = resolve(inst, kind, role, &mut diags) {
                segments.push((inst, def, role));
            }
        }
    }
    let mut lights = Vec::new();
    for inst in &net.lights {
        if let Some(def) = resolve(inst, ShaderKind::Light, "light source", &mut diags) {
            lights.push(NetLight {
                def,
                funcs: program_funcs(inst.program),
                inst,
                ambient: !emits_light(&def.body),
                role: format!("light{}", lights.len()),
            });
        }
    }
    if diags.has_errors() {
        return (None, diags);
    }
    let surface = segments
        .iter()
        .find(|(_, d, _)| d.kind == ShaderKind::Surface)
        .map(|(_, d, _)| &d.name);
    let name = surface.map_or_else(|| "network".into(), |n| n.name.clone());
    let mut lw = Lowerer::new(opts, ShaderKind::Surface, Vec::new());
    lw.network_lights = Some(lights);
    // Ci and Oi start as a surface's do (black, Os) whichever shader first
    // touches them, and exist even when none writes them; their starting
    // values are placed at the surface's name.
    let at = surface.map(|n| n.span).unwrap_or_default();
    lw.global("Ci", at);
    lw.global("Oi", at);
    for (inst, def, role) in segments {
        lw.switch_program(def.kind, program_funcs(inst.program), inst);
        lw.param_role = role.to_string();
        lw.segment(def, &inst.params);
    }
    let body = lw.end_block();
    let mut full = std::mem::take(&mut lw.prologue);
    full.extend(body);
    lw.body = full;
    lw.b.retain_outputs(|o| {
        o.name == "Ci" || o.name == "Oi" || crate::ir::rays::is_trace_site(&o.name)
    });
    let mut param_inputs = std::mem::take(&mut lw.param_inputs);
    let string_inputs = std::mem::take(&mut lw.string_inputs);
    let noise = std::mem::take(&mut lw.noise_uses);
    lw.report_stop(at);
    let mut kernel = lw.finish();
    diags.extend(lw.diags);
    kernel.set_name(name.clone());
    let kernel = super::finish_kernel(kernel, &mut diags, at, opts);
    (
        kernel.map(|(kernel, optimization)| Lowered {
            kind: ShaderKind::Surface,
            name,
            param_inputs: {
                super::resolve_string_inputs(&kernel, &string_inputs, &mut param_inputs);
                param_inputs
            },
            kernel,
            params: Vec::new(),
            optimization,
            noise,
            reads: Vec::new(),
            writes: Vec::new(),
        }),
        diags,
    )
}

impl<'a> Lowerer<'a> {
    /// Makes `funcs` the visible functions and `inst` the shader being
    /// lowered (its kind, shader space and binding span).
    pub(super) fn switch_program(
        &mut self,
        kind: ShaderKind,
        funcs: Vec<&'a FuncDef>,
        inst: &Instance<'_>,
    ) {
        self.kind = kind;
        self.func_called = vec![false; funcs.len()];
        self.scopes = vec![super::function_scope(&funcs)];
        self.funcs = funcs;
        self.shader_space = inst.shader_space;
        self.bind_span = inst.span;
    }

    /// Saves the lowerer's per-shader state before lowering another shader
    /// in the middle of this one (a light inside an `illuminance` loop).
    fn enter_segment(
        &mut self,
        kind: ShaderKind,
        funcs: Vec<&'a FuncDef>,
        inst: &Instance<'_>,
    ) -> SavedSegment<'a> {
        let saved = SavedSegment {
            kind: self.kind,
            funcs: std::mem::take(&mut self.funcs),
            func_called: std::mem::take(&mut self.func_called),
            scopes: std::mem::take(&mut self.scopes),
            caller_scopes: std::mem::take(&mut self.caller_scopes),
            inline_stack: std::mem::take(&mut self.inline_stack),
            frames: std::mem::take(&mut self.frames),
            light_vars: std::mem::take(&mut self.light_vars),
            caller_light_vars: std::mem::take(&mut self.caller_light_vars),
            globals: std::mem::take(&mut self.globals),
            shader_space: self.shader_space,
            bind_span: self.bind_span,
            param_role: std::mem::take(&mut self.param_role),
        };
        self.switch_program(kind, funcs, inst);
        saved
    }

    fn leave_segment(&mut self, s: SavedSegment<'a>) {
        self.kind = s.kind;
        self.funcs = s.funcs;
        self.func_called = s.func_called;
        self.scopes = s.scopes;
        self.caller_scopes = s.caller_scopes;
        self.inline_stack = s.inline_stack;
        self.frames = s.frames;
        self.light_vars = s.light_vars;
        self.caller_light_vars = s.caller_light_vars;
        self.globals = s.globals;
        self.shader_space = s.shader_space;
        self.bind_span = s.bind_span;
        self.param_role = s.param_role;
    }

    /// Lowers one shader's parameters and body into the current block;
    /// returns its parameters for message passing.
    pub(super) fn segment(
        &mut self,
        def: &'a ShaderDef,
        bound: &[(String, ParamValue)],
    ) -> ParamMap {
        self.scopes.push(HashMap::new());
        self.shader_params(def, bound);
        let params: ParamMap = self
            .scopes
            .last()
            .expect("scope")
            .iter()
            .filter_map(|(n, s)| match s {
                Sym::Var { local, ty, .. } => Some((n.clone(), (*local, *ty))),
                Sym::Funcs(_) => None,
            })
            .collect();
        if def.kind != ShaderKind::Light {
            self.messages.insert(def.kind, params.clone());
        }
        let wrap = super::functions::has_return(&def.body);
        self.body_frame(wrap, None, &def.body, true);
        self.scopes.pop();
        params
    }

    /// The network's lights that `illuminance` visits (`ambient: false`)
    /// or that `ambient()` sums (`ambient: true`).
    pub(super) fn network_lights(&self, ambient: bool) -> Option<Vec<NetLight<'a>>> {
        self.network_lights
            .as_ref()
            .map(|l| l.iter().filter(|l| l.ambient == ambient).cloned().collect())
    }

    /// Lowers a light shader for the illuminated point `ps` into the
    /// current block. Returns `L` from the surface towards the light, `Cl`,
    /// and the light's parameters.
    pub(super) fn inline_light(
        &mut self,
        light: &NetLight<'a>,
        ps: super::H,
        span: Span,
    ) -> (super::H, super::H, ParamMap) {
        let saved = self.enter_segment(ShaderKind::Light, light.funcs.clone(), light.inst);
        self.param_role = light.role.clone();
        let origin = match self.shader_space {
            Some(m) => [m[12], m[13], m[14]],
            None => [0.0; 3],
        };
        let p = self.vconst3(origin, span);
        let zero = self.vconst3([0.0; 3], span);
        for (name, value) in [
            ("Ps", ps),
            ("P", p),
            ("L", zero),
            ("Cl", zero),
            ("Ol", zero),
        ] {
            let local = self.new_local(name, Ty::Vec3, None, span);
            self.store(local, value);
            self.globals.insert(name.to_string(), local);
        }
        let params = self.segment(light.def, &light.inst.params);
        let l_local = self.globals["L"];
        let cl_local = self.globals["Cl"];
        let l = self.push_expr(Expr::Load(l_local), span);
        let l = self.push_expr(Expr::Unary(crate::ir::UnaryOp::Neg, l), span);
        let cl = self.push_expr(Expr::Load(cl_local), span);
        self.leave_segment(saved);
        (l, cl, params)
    }
}
