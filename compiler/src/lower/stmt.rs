//! Statements: declarations, control flow and light loops (user functions'
//! inlining is `functions.rs`).

use super::types::{Base, SlTy};
use super::{Frame, FrameKind, LightSpec, LightVars, Lowerer, Sym, Val, H};
use crate::ast::{self, LightLoopKind, ShaderKind, Stmt as S};
use crate::diag::Code;
use crate::diag::Span;
use crate::ir::{BinaryOp, Expr, Handle, Local, MathFn, Stmt, Ty};
use std::collections::HashMap;

/// `else if` chains up to this many arms lower to nested IR `if`s; longer
/// ones to a flat sequence (see [`Lowerer::if_chain`]), so IR nesting does
/// not grow with a chain.
const NESTED_ARMS: usize = 8;

impl<'a> Lowerer<'a> {
    /// Arms `i..` of an `if` chain as IR `if`s nested in each `else`.
    fn if_nested(
        &mut self,
        arms: &'a std::collections::VecDeque<(ast::Expr, Box<S>)>,
        i: usize,
        otherwise: Option<&'a S>,
    ) {
        let (cond, then) = &arms[i];
        let Some(c) = self.condition(cond) else {
            return;
        };
        let before = self.string_values();
        self.begin_block();
        self.scoped(then);
        let accept = self.end_block();
        let after_accept = self.string_values();
        self.set_string_values(&before);
        self.begin_block();
        if i + 1 < arms.len() {
            self.if_nested(arms, i + 1, otherwise);
        } else if let Some(o) = otherwise {
            self.scoped(o);
        }
        let reject = self.end_block();
        let after_reject = self.string_values();
        // A condition known now leaves one way through.
        let ways = match self.b.expr(c) {
            Expr::Bool(true) => vec![after_accept],
            Expr::Bool(false) => vec![after_reject],
            _ => vec![after_accept, after_reject],
        };
        self.join_string_values(&ways);
        self.push_stmt(Stmt::If {
            cond: c,
            accept,
            reject,
        });
    }

    /// A long `else if` chain, flat: a `taken` flag, then per arm
    /// `if (!taken) { if (cond) { taken = 1; arm } }`, then
    /// `if (!taken) { else }`. Each condition is evaluated only while no
    /// arm before it was taken, as in the nested form; IR size and depth
    /// are linear and constant in the chain's length.
    fn if_chain(
        &mut self,
        arms: &'a std::collections::VecDeque<(ast::Expr, Box<S>)>,
        otherwise: Option<&'a S>,
    ) {
        let span = arms[0].0.span;
        let before = self.string_values();
        let mut ways = Vec::new();
        let taken = self.new_local("salt_taken", Ty::Bool, None, span);
        let f = self.push_expr(Expr::Bool(false), span);
        self.store(taken, f);
        let not_taken = |me: &mut Self| {
            let t = me.push_expr(Expr::Load(taken), span);
            me.push_expr(Expr::Unary(crate::ir::UnaryOp::Not, t), span)
        };
        for (cond, then) in arms {
            let open = not_taken(self);
            self.begin_block();
            if let Some(c) = self.condition(cond) {
                self.begin_block();
                let t = self.push_expr(Expr::Bool(true), span);
                self.store(taken, t);
                self.scoped(then);
                ways.push(self.string_values());
                self.set_string_values(&before);
                let accept = self.end_block();
                self.push_stmt(Stmt::If {
                    cond: c,
                    accept,
                    reject: Vec::new(),
                });
            }
            let body = self.end_block();
            self.push_stmt(Stmt::If {
                cond: open,
                accept: body,
                reject: Vec::new(),
            });
        }
        if let Some(o) = otherwise {
            let open = not_taken(self);
            self.begin_block();
            self.scoped(o);
            ways.push(self.string_values());
            let body = self.end_block();
            self.push_stmt(Stmt::If {
                cond: open,
                accept: body,
                reject: Vec::new(),
            });
        } else {
            ways.push(before);
        }
        self.join_string_values(&ways);
    }

    pub(super) fn stmt(&mut self, s: &'a S) {
        if self.stopping() || self.too_large {
            return;
        }
        self.lower_stmt(s);
        // Whatever grew the kernel (a declaration's zeroed array, a long
        // expression), the size limit holds at every statement, not only
        // where calls are inlined.
        let at = match s {
            S::Decl { ty_span, .. } => Some(*ty_span),
            S::Expr(e) => Some(e.span),
            S::Return { span, .. } => Some(*span),
            _ => None,
        };
        if let Some(span) = at {
            if !self.too_large && self.b.kernel().exprs().len() > super::MAX_KERNEL_EXPRESSIONS {
                self.too_large = true;
                self.error(
                    Code::KernelTooLarge,
                    span,
                    format!(
                        "the shader grows past {} operations here",
                        super::MAX_KERNEL_EXPRESSIONS
                    ),
                )
                .add_note("note: a local array is zeroed element by element: each element counts");
            }
        }
    }

    fn lower_stmt(&mut self, s: &'a S) {
        match s {
            S::Empty => {}
            S::Expr(e) => {
                self.expr(e, None);
            }
            S::Block { body: v, .. } => {
                self.scopes.push(HashMap::new());
                for s in v {
                    self.stmt(s);
                }
                self.scopes.pop();
            }
            S::Decl {
                external,
                ty,
                vars,
                ty_span,
                ..
            } => {
                for v in vars {
                    if *external {
                        self.extern_decl(&v.name, SlTy::from_ast(*ty), *ty_span);
                    } else {
                        self.local_decl(v, SlTy::from_ast(*ty), *ty_span);
                    }
                }
            }
            S::If {
                arms, otherwise, ..
            } if arms.len() <= NESTED_ARMS => self.if_nested(arms, 0, otherwise.as_deref()),
            S::If {
                arms, otherwise, ..
            } => self.if_chain(arms, otherwise.as_deref()),
            S::While {
                cond, body, span, ..
            } => {
                let changed = self.loop_strings(body, &[cond]);
                self.loop_stmt(Some(cond), None, body, *span);
                self.forget_strings(&changed);
            }
            S::For {
                init,
                cond,
                step,
                body,
                span,
                ..
            } => {
                if let Some(i) = init {
                    // The initializer runs once, before the loop.
                    self.expr(i, None);
                }
                let also: Vec<&ast::Expr> = [cond, step].into_iter().flatten().collect();
                let changed = self.loop_strings(body, &also);
                self.loop_stmt(cond.as_ref(), step.as_ref(), body, *span);
                self.forget_strings(&changed);
            }
            S::Break { levels, span } | S::Continue { levels, span } => {
                let is_continue = matches!(s, S::Continue { .. });
                let n = levels.unwrap_or(1.0);
                if n < 1.0 || n.fract() != 0.0 {
                    self.error(
                        Code::ControlFlow,
                        *span,
                        "the level of `break`/`continue` must be a whole number >= 1",
                    );
                    return;
                }
                let mut remaining = n as usize;
                let mut target = None;
                for (i, f) in self.frames.iter().enumerate().rev() {
                    if f.kind != FrameKind::Loop {
                        break;
                    }
                    remaining -= 1;
                    if remaining == 0 {
                        target = Some(i);
                        break;
                    }
                }
                let word = if is_continue { "continue" } else { "break" };
                match target {
                    Some(t) => self.jump(t, is_continue, *span),
                    None if n as usize == 1 => {
                        self.error(Code::ControlFlow, *span, format!("`{word}` outside a loop"));
                    }
                    None => {
                        self.error(
                            Code::ControlFlow,
                            *span,
                            format!("`{word} {n}` leaves more loops than enclose it"),
                        );
                    }
                }
            }
            S::Return { value, span } => self.return_stmt(value.as_ref(), *span),
            S::Function(f) => {
                let idx = self.funcs.len();
                self.funcs.push(f);
                self.func_called.push(true); // checked where it is called
                let mut list = match self.scopes.last().and_then(|s| s.get(&f.name.name)) {
                    Some(Sym::Funcs(v)) => v.clone(),
                    _ => Vec::new(),
                };
                list.push(idx);
                self.declare(&f.name.name, Sym::Funcs(list));
            }
            S::LightLoop {
                kind,
                args,
                body,
                span,
                ..
            } => {
                // Once per light, or (illuminate, solar) once or not at all.
                let changed = self.loop_strings(body, &[]);
                self.light_loop(*kind, args, body, *span);
                self.forget_strings(&changed);
            }
        }
    }

    fn scoped(&mut self, s: &'a S) {
        self.scopes.push(HashMap::new());
        self.stmt(s);
        self.scopes.pop();
    }

    /// A condition: a comparison, or a float tested against 0.
    pub(super) fn condition(&mut self, e: &'a ast::Expr) -> Option<H> {
        let v = self.expr(e, None)?;
        self.truth(v, e.span)
    }

    pub(super) fn truth(&mut self, v: Val, span: Span) -> Option<H> {
        match v.ty.base {
            Base::Bool if v.ty.array.is_none() => Some(v.h),
            Base::Float if v.ty.array.is_none() => {
                let z = self.fconst(0.0, span);
                Some(self.push_expr(Expr::Binary(BinaryOp::Ne, v.h, z), span))
            }
            _ => {
                self.error(
                    Code::TypeMismatch,
                    span,
                    format!("a condition must be a comparison, not a {}", v.ty),
                )
                .set_label("not a condition");
                None
            }
        }
    }

    fn local_decl(&mut self, v: &'a ast::VarDecl, base: SlTy, ty_span: Span) {
        if base.base == Base::Void {
            self.error(Code::ArrayUse, ty_span, "variables cannot be `void`");
            return;
        }
        let len = match &v.array {
            Some(Some(e)) => match self.const_len(e) {
                Some(n) => Some(n),
                None => return,
            },
            // Resizable (PRMan 13): room for the most elements Salt
            // allows, the initializer's length to begin with.
            Some(None) => match &v.init {
                Some(ast::Expr {
                    kind: ast::ExprKind::ArrayLit(items),
                    ..
                }) => Some((items.len() as u32).max(super::MAX_RESIZABLE_ARRAY)),
                _ => Some(super::MAX_RESIZABLE_ARRAY),
            },
            None => None,
        };
        let ty = SlTy { array: len, ..base };
        let local = self.new_local(&v.name.name, ty.ir(), len, v.name.span);
        if matches!(v.array, Some(None)) {
            let initial = match &v.init {
                Some(ast::Expr {
                    kind: ast::ExprKind::ArrayLit(items),
                    ..
                }) => items.len(),
                _ => 0,
            };
            let length = self.new_local(
                &format!("{}.length", v.name.name),
                crate::ir::Ty::Float,
                None,
                v.name.span,
            );
            let h = self.fconst(initial as f64, v.name.span);
            self.store(length, h);
            self.lengths.insert(local, length);
        }
        let str_value = match &v.init {
            Some(init) => {
                let value = self.init_local(local, ty, init);
                self.string_value(ty, value)
            }
            // Every backend starts locals at zero, so a resizable array's
            // elements past its length read 0.
            None if self.lengths.contains_key(&local) => None,
            None => {
                self.zero_local(local, ty, v.name.span);
                if ty.base == Base::String {
                    Some(String::new())
                } else {
                    None
                }
            }
        };
        self.declare(
            &v.name.name,
            Sym::Var {
                decl: v.name.span,
                local,
                ty,
                writable: true,
                str_value,
            },
        );
    }

    fn loop_stmt(
        &mut self,
        cond: Option<&'a ast::Expr>,
        step: Option<&'a ast::Expr>,
        body: &'a S,
        span: Span,
    ) {
        let id = self.next_frame_id;
        self.next_frame_id += 1;
        self.frames.push(Frame {
            kind: FrameKind::Loop,
            id,
            needs_check: false,
            ret: None,
        });
        self.begin_block();
        if let Some(c) = cond {
            if let Some(h) = self.condition(c) {
                let not = self.push_expr(Expr::Unary(crate::ir::UnaryOp::Not, h), c.span);
                self.push_stmt(Stmt::If {
                    cond: not,
                    accept: vec![Stmt::Break],
                    reject: Vec::new(),
                });
            }
        }
        self.scoped(body);
        let b = self.end_block();
        self.begin_block();
        if let Some(s) = step {
            self.expr(s, None);
        }
        let continuing = self.end_block();
        // The loop's diagnostics point at its condition, else at it.
        self.close_loop(b, continuing, cond.map_or(span, |c| c.span));
    }

    fn light_loop(&mut self, kind: LightLoopKind, args: &'a [ast::Expr], body: &'a S, span: Span) {
        match kind {
            LightLoopKind::Illuminance => {
                if !matches!(self.kind, ShaderKind::Surface | ShaderKind::Volume) {
                    self.error(Code::ShaderTypeStatement, span, format!("`illuminance` is only allowed in surface and volume shaders, not in a {} shader", self.kind.name()))
                        .notes
                        .push("help: light shaders use `illuminate` or `solar`".into());
                    return;
                }
                self.illuminance(args, body, span);
            }
            LightLoopKind::Illuminate | LightLoopKind::Solar => {
                let word = if kind == LightLoopKind::Solar {
                    "solar"
                } else {
                    "illuminate"
                };
                if self.kind != ShaderKind::Light {
                    self.error(
                        Code::ShaderTypeStatement,
                        span,
                        format!(
                            "`{word}` is only allowed in light shaders, not in a {} shader",
                            self.kind.name()
                        ),
                    );
                    return;
                }
                self.emitter(kind, args, body, span);
            }
        }
    }

    /// `illuminance([category,] P [, axis, angle])`: a loop over the
    /// scene's non-ambient lights; the body sees `L` (surface to light) and
    /// `Cl`, and runs for lights inside the cone around `axis`.
    fn illuminance(&mut self, args: &'a [ast::Expr], body: &'a S, span: Span) {
        let mut vals = Vec::new();
        for a in args {
            vals.push(self.expr(a, None));
        }
        let mut rest: &[Option<Val>] = &vals;
        if let Some(Some(first)) = rest.first() {
            if first.ty.base == Base::String {
                rest = &rest[1..]; // light categories: every light matches
            }
        }
        if rest.is_empty() || rest.len() == 2 || rest.len() > 3 {
            self.error(Code::WrongArguments, span, "`illuminance` takes (position), or (position, axis, angle), after an optional category");
            return;
        }
        if rest.iter().any(Option::is_none) {
            return;
        }
        let pos = self.coerce(rest[0].expect("checked"), SlTy::POINT, args[0].span);
        let cone = if rest.len() == 3 {
            let axis = self.coerce(rest[1].expect("checked"), SlTy::VECTOR, span);
            let angle = self.coerce(rest[2].expect("checked"), SlTy::FLOAT, span);
            match (axis, angle) {
                (Some(a), Some(b)) => Some((a.h, b.h)),
                _ => return,
            }
        } else {
            None
        };
        let Some(pos) = pos else { return };
        let network = self.network_lights(false);
        let lights: Vec<LightSpec> = self
            .opts
            .lights
            .iter()
            .filter(|l| !matches!(l, LightSpec::Ambient { .. }))
            .cloned()
            .collect();
        let count = network.as_ref().map_or(lights.len(), Vec::len);
        if count == 0 {
            // No light reaches the body; it is still checked.
            self.begin_block();
            let (l, cl) = self.light_locals(span);
            self.light_vars.push(LightVars {
                l,
                cl,
                counter: None,
                params: Vec::new(),
            });
            self.scoped(body);
            self.light_vars.pop();
            let b = self.end_block();
            let f = self.push_expr(Expr::Bool(false), span);
            self.push_stmt(Stmt::If {
                cond: f,
                accept: b,
                reject: Vec::new(),
            });
            return;
        }
        let (l_local, cl_local) = self.light_locals(span);
        let counter = self.new_local("salt_light", Ty::Int, None, span);
        let zero = self.push_expr(Expr::Int(0), span);
        self.store(counter, zero);
        let id = self.next_frame_id;
        self.next_frame_id += 1;
        self.frames.push(Frame {
            kind: FrameKind::Loop,
            id,
            needs_check: false,
            ret: None,
        });
        self.begin_block();
        let i = self.push_expr(Expr::Load(counter), span);
        let n = self.push_expr(Expr::Int(count as i32), span);
        let done = self.push_expr(Expr::Binary(BinaryOp::Ge, i, n), span);
        self.push_stmt(Stmt::If {
            cond: done,
            accept: vec![Stmt::Break],
            reject: Vec::new(),
        });
        let params = match network {
            Some(network) => {
                // Light shader i runs in its own branch.
                let mut params = Vec::new();
                for (k, light) in network.iter().enumerate() {
                    let kc = self.push_expr(Expr::Int(k as i32), span);
                    let is = self.push_expr(Expr::Binary(BinaryOp::Eq, i, kc), span);
                    self.begin_block();
                    let (l, cl, p) = self.inline_light(light, pos.h, span);
                    self.store(l_local, l);
                    self.store(cl_local, cl);
                    let accept = self.end_block();
                    self.push_stmt(Stmt::If {
                        cond: is,
                        accept,
                        reject: Vec::new(),
                    });
                    params.push(p);
                }
                params
            }
            None => {
                self.scene_light_values(&lights, i, pos.h, l_local, cl_local, span);
                Vec::new()
            }
        };
        self.light_vars.push(LightVars {
            l: l_local,
            cl: cl_local,
            counter: Some(counter),
            params,
        });
        match cone {
            Some((axis, angle)) => {
                let lv = self.push_expr(Expr::Load(l_local), span);
                self.inside_cone(lv, axis, angle, body, span);
            }
            None => self.scoped(body),
        }
        self.light_vars.pop();
        let b = self.end_block();
        self.begin_block();
        let i2 = self.push_expr(Expr::Load(counter), span);
        let one = self.push_expr(Expr::Int(1), span);
        let next = self.push_expr(Expr::Binary(BinaryOp::Add, i2, one), span);
        self.store(counter, next);
        let continuing = self.end_block();
        self.close_loop(b, continuing, span);
    }

    /// Stores `L` and `Cl` of scene light `i` (of `lights`), chosen by a
    /// select chain.
    fn scene_light_values(
        &mut self,
        lights: &[LightSpec],
        i: H,
        pos: H,
        l_local: Handle<Local>,
        cl_local: Handle<Local>,
        span: Span,
    ) {
        let mut l_val: Option<H> = None;
        let mut cl_val: Option<H> = None;
        for (idx, light) in lights.iter().enumerate().rev() {
            let (l, cl) = self.light_values(light, pos, span);
            let (nl, ncl) = match (l_val, cl_val) {
                (Some(pl), Some(pcl)) => {
                    let k = self.push_expr(Expr::Int(idx as i32), span);
                    let is = self.push_expr(Expr::Binary(BinaryOp::Eq, i, k), span);
                    (
                        self.push_expr(
                            Expr::Select {
                                cond: is,
                                accept: l,
                                reject: pl,
                            },
                            span,
                        ),
                        self.push_expr(
                            Expr::Select {
                                cond: is,
                                accept: cl,
                                reject: pcl,
                            },
                            span,
                        ),
                    )
                }
                _ => (l, cl),
            };
            l_val = Some(nl);
            cl_val = Some(ncl);
        }
        self.store(l_local, l_val.expect("a light"));
        self.store(cl_local, cl_val.expect("a light"));
    }

    /// Emits a loop whose frame is on top and pops the frame (continuing a
    /// multi-level jump that went through it).
    fn close_loop(&mut self, body: crate::ir::Block, continuing: crate::ir::Block, span: Span) {
        self.push_stmt(Stmt::Loop {
            body,
            continuing,
            span,
        });
        let frame = self.frames.pop().expect("frame");
        if frame.needs_check {
            self.after_loop_check();
        }
    }

    fn light_locals(&mut self, span: Span) -> (Handle<Local>, Handle<Local>) {
        let l = self.new_local("L", Ty::Vec3, None, span);
        let cl = self.new_local("Cl", Ty::Vec3, None, span);
        (l, cl)
    }

    /// (L, Cl) of one scene light at surface point `p`.
    fn light_values(&mut self, light: &LightSpec, p: H, span: Span) -> (H, H) {
        match light {
            LightSpec::Distant { dir, color } => {
                let l = self.vconst3([-dir[0], -dir[1], -dir[2]], span);
                (l, self.vconst3(*color, span))
            }
            LightSpec::Point { pos, color } => {
                let lp = self.vconst3(*pos, span);
                let l = self.push_expr(Expr::Binary(BinaryOp::Sub, lp, p), span);
                let d2 = self.push_expr(Expr::Math(MathFn::Dot, vec![l, l]), span);
                let c = self.vconst3(*color, span);
                (l, self.push_expr(Expr::Binary(BinaryOp::Div, c, d2), span))
            }
            LightSpec::Ambient { color } => {
                let z = self.vconst3([0.0; 3], span);
                (z, self.vconst3(*color, span))
            }
        }
    }

    /// `illuminate(pos [, axis, angle])` and `solar([axis, angle])` in a
    /// light shader: sets `L` (from the light to the surface point `Ps`)
    /// and runs the body when `Ps` is inside the cone.
    fn emitter(&mut self, kind: LightLoopKind, args: &'a [ast::Expr], body: &'a S, span: Span) {
        let solar = kind == LightLoopKind::Solar;
        let expected = if solar { [0usize, 2] } else { [1, 3] };
        if !expected.contains(&args.len()) {
            let form = if solar {
                "`solar()` or `solar(axis, angle)`"
            } else {
                "`illuminate(position)` or `illuminate(position, axis, angle)`"
            };
            self.error(Code::WrongArguments, span, format!("expected {form}"));
            return;
        }
        let Some((l_local, _, _)) = self.global("L", span) else {
            return;
        };
        self.written.insert(l_local);
        let mut at = None;
        let l = if solar {
            if args.is_empty() {
                None
            } else {
                let Some(axis) = self.expr_as(&args[0], SlTy::VECTOR) else {
                    return;
                };
                Some(axis.h)
            }
        } else {
            let Some(pos) = self.expr_as(&args[0], SlTy::POINT) else {
                return;
            };
            at = Some(pos.h);
            let Some((ps, _, _)) = self.global("Ps", span) else {
                return;
            };
            let psv = self.push_expr(Expr::Load(ps), span);
            Some(self.push_expr(Expr::Binary(BinaryOp::Sub, psv, pos.h), span))
        };
        if let Some(l) = l {
            self.store(l_local, l);
        }
        self.emitters.push(match (solar, args) {
            (true, []) => super::rays::Emitter::Everywhere,
            (true, _) => l.map_or(
                super::rays::Emitter::Everywhere,
                super::rays::Emitter::Along,
            ),
            (false, _) => at.map_or(super::rays::Emitter::Everywhere, super::rays::Emitter::At),
        });
        self.emitter_body(solar, args, l, body, span);
        self.emitters.pop();
    }

    /// The body of an `illuminate`/`solar` block, inside its cone.
    fn emitter_body(
        &mut self,
        solar: bool,
        args: &'a [ast::Expr],
        l: Option<H>,
        body: &'a S,
        span: Span,
    ) {
        if solar {
            // Light travels along the axis to every point: the angle (the
            // size of the source) is checked but gates nothing.
            if args.len() == 2 {
                self.expr_as(&args[1], SlTy::FLOAT);
            }
            self.scoped(body);
            return;
        }
        if args.len() == 3 {
            let axis = self.expr_as(&args[1], SlTy::VECTOR);
            let angle = self.expr_as(&args[2], SlTy::FLOAT);
            let (Some(axis), Some(angle), Some(lh)) = (axis, angle, l) else {
                return;
            };
            self.inside_cone(lh, axis.h, angle.h, body, span);
        } else {
            self.scoped(body);
        }
    }

    /// Runs `body` where the angle between `l` and `axis` is within `angle`.
    fn inside_cone(&mut self, l: H, axis: H, angle: H, body: &'a S, span: Span) {
        let ln = self.b.normalize(l, span);
        let an = self.b.normalize(axis, span);
        let d = self.push_expr(Expr::Math(MathFn::Dot, vec![ln, an]), span);
        let c = self.push_expr(Expr::Math(MathFn::Cos, vec![angle]), span);
        let inside = self.push_expr(Expr::Binary(BinaryOp::Ge, d, c), span);
        self.begin_block();
        self.scoped(body);
        let b = self.end_block();
        self.push_stmt(Stmt::If {
            cond: inside,
            accept: b,
            reject: Vec::new(),
        });
    }
}
