//! A shader's parameters: declared with the values a scene binds or their
//! defaults, described for tools ([`ParamInfo`], defaults folded).

use super::types::{self, SlTy};
use super::{DefaultValue, Lowerer, ParamInfo, ParamValue, Sym, H};
use crate::ast;
use crate::diag::{Code, Span};
use crate::ir::{Expr, Handle, InputKind, Local, Stmt, Ty};
use std::collections::HashMap;

impl<'a> Lowerer<'a> {
    // ---- the shader -----------------------------------------------------

    pub(super) fn shader(&mut self, sh: &'a ast::ShaderDef) -> Vec<ParamInfo> {
        self.scopes.push(HashMap::new());
        let infos = self.shader_params(sh, &self.opts.params);
        let wrap = super::functions::has_return(&sh.body);
        self.body_frame(wrap, None, &sh.body, true);
        let body = self.end_block();
        let mut full = std::mem::take(&mut self.prologue);
        full.extend(body);
        self.body = full;
        infos
    }

    /// Declares a shader's parameters in the current scope, with the
    /// values `bound` gives (an error names a value for no parameter).
    pub(super) fn shader_params(
        &mut self,
        sh: &'a ast::ShaderDef,
        bound_values: &[(String, ParamValue)],
    ) -> Vec<ParamInfo> {
        let mut infos = Vec::new();
        for p in &sh.params {
            let bound = bound_values
                .iter()
                .find(|(n, _)| *n == p.name.name)
                .map(|(_, v)| v.clone());
            let is_bound = bound.is_some();
            let (array, default) = self.shader_param(p, bound);
            infos.push(ParamInfo {
                name: p.name.name.clone(),
                ty: SlTy::from_ast(p.ty).to_string(),
                varying: p.detail == Some(ast::Detail::Varying),
                array,
                output: p.output,
                bound: is_bound,
                default,
                span: p.name.span,
            });
        }
        for (name, _) in bound_values {
            if !sh.params.iter().any(|p| p.name.name == *name) {
                let names: Vec<&str> = sh.params.iter().map(|p| p.name.name.as_str()).collect();
                self.error(
                    Code::ParameterBinding,
                    self.bind_span.unwrap_or(sh.name.span),
                    format!("`{name}` is not a parameter of shader `{}`", sh.name.name),
                )
                .add_note(if names.is_empty() {
                    "it has no parameters".to_string()
                } else {
                    format!("its parameters: {}", names.join(", "))
                });
            }
        }
        infos
    }

    /// Declares one parameter; returns its array length and its folded
    /// default (when it is not bound).
    fn shader_param(
        &mut self,
        p: &'a ast::Param,
        bound: Option<ParamValue>,
    ) -> (Option<u32>, Option<DefaultValue>) {
        let base = SlTy::from_ast(p.ty);
        let len = match &p.array {
            Some(Some(e)) => self.const_len(e),
            Some(None) => match &p.default {
                Some(ast::Expr {
                    kind: ast::ExprKind::ArrayLit(v),
                    ..
                }) => Some(v.len() as u32),
                _ => None,
            },
            None => None,
        };
        if p.array.is_some() && len.is_none() {
            self.error(
                Code::ArrayUse,
                p.name.span,
                "array parameter needs a constant size or an initializer",
            );
            return (None, None);
        }
        let ty = SlTy { array: len, ..base };
        let local = self.new_local(&p.name.name, ty.ir(), len, p.name.span);
        let mut str_value = None;
        let mut default = None;
        match (bound, &p.default) {
            (Some(ParamValue::Str(s)), _)
                if self.opts.params_as_inputs
                    && base.base == types::Base::String
                    && ty.array.is_none() =>
            {
                // At the declaration, not the binding: objects bound at
                // different requests share the kernel.
                self.string_param_as_input(local, &p.name.name, &s, p.name.span);
            }
            (Some(v), _) => {
                let at = self.bind_span.unwrap_or(p.name.span);
                if let Some(s) = self.bind_param_value(local, &p.name.name, ty, &v, at) {
                    str_value = Some(s);
                }
            }
            (None, Some(d)) => {
                let value = self.init_local(local, ty, d);
                str_value = self.string_value(ty, value);
                default = match &str_value {
                    Some(s) => Some(DefaultValue::String(s.clone())),
                    None => value
                        .and_then(|h| self.folded(h))
                        .map(DefaultValue::Numbers),
                };
                if let Some(DefaultValue::Numbers(vals)) = &default {
                    if self.opts.defaults_as_inputs && !p.output && self.param_role.is_empty() {
                        self.param_as_input(local, &p.name.name, ty, vals.clone(), p.name.span);
                    }
                }
            }
            (None, None) => {
                if base.base == types::Base::String {
                    str_value = Some(String::new());
                }
                self.zero_local(local, ty, p.name.span)
            }
        }
        if p.output {
            self.b.output(&p.name.name, ty.ir(), local);
        }
        self.declare(
            &p.name.name,
            Sym::Var {
                decl: p.name.span,
                local,
                ty,
                writable: true,
                str_value,
            },
        );
        (len, default)
    }

    /// Reads parameter `name` (of type `ty`, value `vals`) from a uniform
    /// kernel input instead of folding it, where its type allows (a float
    /// or a triple, not an array): the input `ROLE.NAME` in a network,
    /// `NAME` in a lone shader. Returns whether it did.
    fn param_as_input(
        &mut self,
        local: Handle<Local>,
        name: &str,
        ty: SlTy,
        vals: Vec<f64>,
        span: Span,
    ) -> bool {
        let ir_ty = ty.ir();
        if ty.array.is_some() || !matches!(ir_ty, Ty::Float | Ty::Vec3) {
            return false;
        }
        // A float given for a triple is promoted, as when folded.
        let vals = if vals.len() == 1 {
            vec![vals[0]; ir_ty.width()]
        } else {
            vals
        };
        let input = if self.param_role.is_empty() {
            name.to_string()
        } else {
            format!("{}.{name}", self.param_role)
        };
        let idx = self.b.input(InputKind::Param(input.clone()), ir_ty);
        if !self.param_inputs.iter().any(|(n, _)| *n == input) {
            self.param_inputs.push((input, vals));
        }
        let h = self.push_expr(Expr::Input(idx), span);
        self.store(local, h);
        true
    }

    /// Reads string parameter `name`, bound to `value`, from a uniform
    /// kernel input holding the string's id (its value is known to the
    /// runtime, not to the lowering), so that objects that bind different
    /// strings share one kernel. A value that names an image file the
    /// scene's texture search finds joins the kernel's strings, so that a
    /// lookup by this parameter can read it.
    fn string_param_as_input(&mut self, local: Handle<Local>, name: &str, value: &str, span: Span) {
        let input = if self.param_role.is_empty() {
            name.to_string()
        } else {
            format!("{}.{name}", self.param_role)
        };
        let names_a_file = self
            .opts
            .texture_files
            .as_ref()
            .is_some_and(|files| files.0.facts(value).is_some());
        if names_a_file {
            self.string_id(value);
        }
        let idx = self.b.input(InputKind::Param(input.clone()), Ty::Str);
        if !self.string_inputs.iter().any(|(n, _)| *n == input) {
            self.string_inputs.push((input, value.to_string()));
        }
        let h = self.push_expr(Expr::Input(idx), span);
        self.store(local, h);
    }

    fn bind_param_value(
        &mut self,
        local: Handle<Local>,
        name: &str,
        ty: SlTy,
        v: &ParamValue,
        span: Span,
    ) -> Option<String> {
        let vals: Vec<f64> = match v {
            ParamValue::Float(f) => vec![*f],
            ParamValue::Triple(t) => t.to_vec(),
            ParamValue::Matrix(m) => m.to_vec(),
            ParamValue::Array(a) => a.clone(),
            ParamValue::Str(s) => {
                if ty.base != types::Base::String {
                    self.error(
                        Code::ParameterBinding,
                        span,
                        format!(
                            "parameter `{name}` is a {ty}, but the value given is the string {s:?}"
                        ),
                    );
                    return None;
                }
                let id = self.string_id(s);
                let h = self.push_expr(Expr::Str(id), span);
                self.store(local, h);
                return Some(s.clone());
            }
        };
        let width = ty.ir().width();
        let count = ty.array.unwrap_or(1) as usize;
        // Points, vectors and normals a scene gives are in the shader's
        // space (RenderMan's rule for parameter lists).
        let vals = match (self.shader_space, ty.base, ty.array, vals.len()) {
            (Some(m), types::Base::Point | types::Base::Vector | types::Base::Normal, None, 3) => {
                let f = match ty.base {
                    types::Base::Point => crate::linalg::Transform::Point,
                    types::Base::Vector => crate::linalg::Transform::Vector,
                    _ => crate::linalg::Transform::Normal,
                };
                crate::linalg::transform(f, &m, [vals[0], vals[1], vals[2]]).to_vec()
            }
            _ => vals,
        };
        let ok = vals.len() == width * count || (vals.len() == 1 && count == 1);
        if !ok || ty.base == types::Base::String {
            self.error(
                Code::ParameterBinding,
                span,
                format!(
                    "the value given for `{name}` ({}) does not fit its type {ty}",
                    v.describe()
                ),
            );
            return None;
        }
        if self.opts.params_as_inputs && self.param_as_input(local, name, ty, vals.clone(), span) {
            return None;
        }
        for i in 0..count {
            let h = if vals.len() == 1 {
                self.fconst_ty(vals[0], ty.elem(), span)
            } else {
                let comps: Vec<H> = (0..width)
                    .map(|c| self.fconst(vals[i * width + c], span))
                    .collect();
                if width == 1 {
                    comps[0]
                } else {
                    self.push_expr(Expr::Compose(comps), span)
                }
            };
            if ty.array.is_some() {
                let idx = self.push_expr(Expr::Int(i as i32), span);
                self.push_stmt(Stmt::StoreElem {
                    local,
                    index: idx,
                    value: h,
                });
            } else {
                self.store(local, h);
            }
        }
        None
    }

    /// The components of a value built from constants only, folded as the
    /// optimizer would (what a tool shows as a parameter's default).
    fn folded(&self, h: H) -> Option<Vec<f64>> {
        use crate::ir::scalar::{real_binary, real_math};
        use crate::ir::UnaryOp;
        let scalar = |h: H| match self.folded(h)?.as_slice() {
            [x] => Some(*x),
            _ => None,
        };
        Some(match self.b.expr(h) {
            Expr::Float(x) => vec![*x],
            Expr::Int(i) => vec![f64::from(*i)],
            Expr::Compose(parts) => parts.iter().map(|&p| scalar(p)).collect::<Option<_>>()?,
            Expr::Splat(x, Ty::Vec3) => vec![scalar(*x)?; 3],
            Expr::Splat(x, Ty::Mat4) => {
                let x = scalar(*x)?;
                (0..16).map(|i| if i % 5 == 0 { x } else { 0.0 }).collect()
            }
            Expr::Unary(UnaryOp::Neg, x) => self.folded(*x)?.iter().map(|v| -v).collect(),
            Expr::Binary(op, a, b) => {
                let (a, b) = (self.folded(*a)?, self.folded(*b)?);
                let n = a.len().max(b.len());
                let at = |v: &[f64], i: usize| if v.len() == 1 { v[0] } else { v[i] };
                if a.len() != b.len() && a.len().min(b.len()) != 1 {
                    return None;
                }
                (0..n)
                    .map(|i| real_binary(*op, at(&a, i), at(&b, i)))
                    .collect::<Option<_>>()?
            }
            Expr::Math(f, args) if f.arity() == args.len() && args.len() <= 3 => {
                let mut xs = [0.0; 3];
                for (x, &a) in xs.iter_mut().zip(args) {
                    *x = scalar(a)?;
                }
                vec![real_math(*f, xs)?]
            }
            Expr::Convert(x, Ty::Float) => vec![scalar(*x)?],
            _ => return None,
        })
    }
}
