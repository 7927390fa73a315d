//! User functions: inlining a call (its parameters bound, the caller's
//! scopes and light loops set aside), `return`, and `extern`.

use super::types::{Base, SlTy};
use super::{FrameKind, Lowerer, Sym};
use crate::ast::{self, Stmt as S};
use crate::diag::Code;
use crate::diag::Span;
use crate::ir::{Handle, Local};
use crate::model::Meaning;
use std::collections::HashMap;

/// Whether a body needs a run-once wrapper: it has a `return` other than
/// as its last top-level statement.
pub fn has_return(body: &[S]) -> bool {
    fn any(s: &S) -> bool {
        match s {
            S::Return { .. } => true,
            S::If {
                arms, otherwise, ..
            } => arms.iter().any(|(_, s)| any(s)) || otherwise.as_deref().is_some_and(any),
            S::While { body, .. } | S::For { body, .. } | S::LightLoop { body, .. } => any(body),
            S::Block { body: v, .. } => v.iter().any(any),
            _ => false,
        }
    }
    match body.split_last() {
        Some((last, rest)) => {
            rest.iter().any(any) || (!matches!(last, S::Return { .. }) && any(last))
        }
        None => false,
    }
}

impl<'a> Lowerer<'a> {
    /// `extern T name;` in a function: the caller's variable or a global;
    /// `L` and `Cl` in or under a light loop name the loop's variables
    /// (the function's own `illuminance`, or the caller's around the call).
    pub(super) fn extern_decl(&mut self, name: &ast::Ident, ty: SlTy, ty_span: Span) {
        let light_var = self
            .light_vars
            .last()
            .or_else(|| self.caller_light_vars.last().and_then(|v| v.last()))
            .and_then(|lv| match name.name.as_str() {
                "L" => Some((lv.l, SlTy::VECTOR)),
                "Cl" => Some((lv.cl, SlTy::COLOR)),
                _ => None,
            });
        if let Some((local, lty)) = light_var {
            self.note_use(name.span, Meaning::Global(name.name.clone()));
            if super::types::conversion_cost(lty, ty).is_none_or(|c| c > 1) {
                self.error(
                    Code::ExternNeeded,
                    ty_span,
                    format!("`extern {ty} {}`, but it is a {lty}", name.name),
                );
            }
            let sym = Sym::Var {
                decl: name.span,
                local,
                ty: lty,
                writable: false,
                str_value: None,
            };
            self.declare(&name.name, sym);
            return;
        }
        let found = self
            .caller_scopes
            .last()
            .and_then(|sc| sc.iter().rev().find_map(|s| s.get(&name.name)).cloned())
            .filter(|s| matches!(s, Sym::Var { .. }));
        let sym = match found {
            Some(Sym::Var {
                decl,
                local,
                ty,
                writable,
                str_value,
            }) => {
                self.note_use(name.span, Meaning::Declared(decl));
                if ty.base == Base::String {
                    // The callee may assign it: after the call, the
                    // caller reads it at run time.
                    self.forget_caller_string(&name.name);
                }
                Sym::Var {
                    decl: name.span,
                    local,
                    ty,
                    writable,
                    str_value,
                }
            }
            Some(Sym::Funcs(_)) | None => match self.global(&name.name, name.span) {
                Some((local, gty, writable)) => {
                    self.note_use(name.span, Meaning::Global(name.name.clone()));
                    Sym::Var {
                        decl: name.span,
                        local,
                        ty: gty,
                        writable,
                        str_value: None,
                    }
                }
                None => {
                    let d = self.error(
                        Code::ExternNeeded,
                        name.span,
                        format!(
                            "`extern {}` names no variable of the caller or global",
                            name.name
                        ),
                    );
                    d.label = "not found".into();
                    return;
                }
            },
        };
        if let Sym::Var { ty: vty, .. } = &sym {
            if super::types::conversion_cost(*vty, ty).is_none_or(|c| c > 1) {
                self.error(
                    Code::ExternNeeded,
                    ty_span,
                    format!("`extern {ty} {}`, but it is a {vty}", name.name),
                );
            }
        }
        self.declare(&name.name, sym);
    }

    pub(super) fn return_stmt(&mut self, value: Option<&'a ast::Expr>, span: Span) {
        let Some(fi) = self.frames.iter().rposition(|f| f.kind != FrameKind::Loop) else {
            self.error(Code::ControlFlow, span, "`return` outside a function");
            return;
        };
        let ret = self.frames[fi].ret;
        match (ret, value) {
            (Some((local, ty)), Some(v)) => {
                if let Some(v) = self.expr_as(v, ty) {
                    self.store(local, v.h);
                }
            }
            (Some((_, ty)), None) => {
                self.error(
                    Code::ControlFlow,
                    span,
                    format!("this function returns a {ty}; `return` needs a value"),
                );
            }
            (None, Some(v)) => {
                let is_shader = self.inline_stack.is_empty();
                let what = if is_shader {
                    "a shader"
                } else {
                    "a void function"
                };
                self.error(
                    Code::ControlFlow,
                    v.span,
                    format!("{what} cannot return a value"),
                );
            }
            (None, None) => {}
        }
        if self.frames[fi].kind == FrameKind::Once {
            self.jump(fi, false, span);
        }
    }

    /// Inlines user function `fi` with its parameters bound to `args`
    /// (locals holding the argument values, one per parameter, and a
    /// string argument's value where it is known). Returns the local
    /// holding the result, if the function returns one.
    pub(super) fn inline_body(
        &mut self,
        fi: usize,
        args: &[(Handle<Local>, SlTy, Option<String>)],
        span: Span,
    ) -> Option<(Handle<Local>, SlTy)> {
        let f = self.funcs[fi];
        self.func_called[fi] = true;
        if self.stopping() {
            return None;
        }
        if self.inline_stack.contains(&f.name.name) {
            self.error(
                Code::Recursion,
                span,
                format!("recursive call of `{}`", f.name.name),
            )
            .notes
            .push("help: RSL functions are inlined and cannot call themselves".into());
            return None;
        }
        if self.inline_stack.len() > 64 {
            self.error(
                Code::Recursion,
                span,
                "functions nested more than 64 calls deep",
            );
            return None;
        }
        if self.b.kernel().exprs().len() > super::MAX_KERNEL_EXPRESSIONS {
            if !self.too_large {
                self.too_large = true;
                let mut chain: Vec<String> = vec![f.name.name.clone()];
                chain.extend(self.inline_stack.iter().rev().cloned());
                self.error(Code::KernelTooLarge,
                    span,
                    format!(
                        "the shader grows past {} operations while inlining `{}`",
                        super::MAX_KERNEL_EXPRESSIONS,
                        f.name.name
                    ),
                )
                .add_note(format!("inlining {}", chain.join(" <- ")))
                .add_note("help: every call inlines the function's body, so calls that repeat inside functions (f(x) + f(x)) multiply");
            }
            return None;
        }
        let ret_ty = SlTy::from_ast(f.ret);
        let ret = if ret_ty.base == Base::Void {
            None
        } else {
            let l = self.new_local(
                &format!("{}_result", f.name.name),
                ret_ty.ir(),
                None,
                f.name.span,
            );
            self.zero_local(l, ret_ty, f.name.span);
            Some((l, ret_ty))
        };
        // The body sees the global functions (the first scope, which holds
        // them only and stays in place: copying it per call made a
        // program of n functions cost n^2), the functions visible where
        // it was defined (approximated by the caller's local ones), and
        // its parameters.
        let mut visible_funcs = HashMap::new();
        for scope in self.scopes.iter().skip(1) {
            for (n, s) in scope {
                if let Sym::Funcs(_) = s {
                    visible_funcs.insert(n.clone(), s.clone());
                }
            }
        }
        let mut params = HashMap::new();
        for (p, (local, ty, str_value)) in f.params.iter().zip(args) {
            params.insert(
                p.name.name.clone(),
                Sym::Var {
                    decl: p.name.span,
                    local: *local,
                    ty: *ty,
                    writable: true,
                    str_value: str_value.clone(),
                },
            );
        }
        let caller = self.scopes.split_off(1.min(self.scopes.len()));
        self.scopes.extend([visible_funcs, params]);
        self.caller_scopes.push(caller);
        self.inline_stack.push(f.name.name.clone());
        let saved_lights = std::mem::take(&mut self.light_vars);
        self.caller_light_vars.push(saved_lights);
        let wrap = has_return(&f.body);
        self.body_frame(wrap, ret, &f.body, false);
        self.light_vars = self.caller_light_vars.pop().expect("pushed above");
        self.inline_stack.pop();
        let caller = self.caller_scopes.pop().expect("caller");
        self.scopes.truncate(1);
        self.scopes.extend(caller);
        ret
    }
}
