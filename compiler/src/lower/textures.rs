//! Texture lookups: `texture`, `environment`, `shadow`, `bump` with their
//! parameter pairs, and `textureinfo`.

use super::builtins::Special;
use super::types::{Base, SlTy};
use super::{Lowerer, Val};
use crate::ast::{self, ExprKind};
use crate::diag::Code;
use crate::diag::Span;
use crate::ir::{BinaryOp, Expr};
use crate::lower::ParamValue;

impl<'a> Lowerer<'a> {
    /// `texture`, `environment`, `shadow`, `bump` with optional
    /// `"name", value` parameter pairs (`"blur"`, `"width"`, `"filter"`,
    /// ... are accepted; Salt's filtering is bilinear).
    pub(super) fn texture_call(
        &mut self,
        sp: Special,
        args: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        let Some(first) = args.first() else {
            self.error(Code::WrongArguments, span, "expected a texture file name");
            return None;
        };
        // name or name[channel]
        let (name_expr, channel) = match &first.kind {
            ExprKind::Index { base, index } => (&**base, Some(&**index)),
            _ => (first, None),
        };
        let nv = self.expr(name_expr, Some(SlTy::STRING))?;
        let file = self.str_arg(&nv, name_expr)?;
        let ch = match channel {
            Some(c) => self.expr_as(c, SlTy::FLOAT)?.h,
            None => self.fconst(0.0, span),
        };
        // Positional arguments end at the first string (parameter list).
        let rest = &args[1..];
        let npos = rest
            .iter()
            .position(|a| matches!(a.kind, ExprKind::Str(_)))
            .unwrap_or(rest.len());
        let (pos, params) = rest.split_at(npos);
        if params.len() % 2 != 0 {
            self.error(
                Code::WrongArguments,
                params[params.len() - 1].span,
                "texture parameters come in \"name\", value pairs",
            );
            return None;
        }
        for pair in params.chunks(2) {
            if let ExprKind::Str(pname) = &pair[0].kind {
                const KNOWN: &[&str] = &[
                    "blur", "sblur", "tblur", "width", "swidth", "twidth", "filter", "fill",
                    "samples", "bias", "lerp",
                ];
                if !KNOWN.contains(&pname.as_str()) {
                    self.error(
                        Code::UnknownOption,
                        pair[0].span,
                        format!("unknown texture parameter \"{pname}\""),
                    )
                    .notes
                    .push(format!("help: known parameters are {}", KNOWN.join(", ")));
                    return None;
                }
            }
            self.expr(&pair[1], None)?;
        }
        let fid = self.string_id(&file);
        let ty = match want {
            Some(w) if w.is_float() => SlTy::FLOAT,
            Some(w) if w.base == Base::Color => SlTy::COLOR,
            _ if sp == Special::Shadow => SlTy::FLOAT,
            _ if sp == Special::Bump => SlTy::NORMAL,
            _ => SlTy::FLOAT,
        };
        match sp {
            Special::Texture => {
                let (s, t) = match pos.len() {
                    0 => (self.global_load("s", span)?, self.global_load("t", span)?),
                    2 => (
                        self.expr_as(&pos[0], SlTy::FLOAT)?.h,
                        self.expr_as(&pos[1], SlTy::FLOAT)?.h,
                    ),
                    8 => {
                        // Four corners: sample at their average.
                        let mut ss = Vec::new();
                        for p in pos {
                            ss.push(self.expr_as(p, SlTy::FLOAT)?.h);
                        }
                        let q = self.fconst(0.25, span);
                        let avg = |this: &mut Self, idx: [usize; 4]| {
                            let a = this.push_expr(
                                Expr::Binary(BinaryOp::Add, ss[idx[0]], ss[idx[1]]),
                                span,
                            );
                            let b = this.push_expr(
                                Expr::Binary(BinaryOp::Add, ss[idx[2]], ss[idx[3]]),
                                span,
                            );
                            let c = this.push_expr(Expr::Binary(BinaryOp::Add, a, b), span);
                            this.push_expr(Expr::Binary(BinaryOp::Mul, c, q), span)
                        };
                        (avg(self, [0, 2, 4, 6]), avg(self, [1, 3, 5, 7]))
                    }
                    _ => {
                        self.error(
                            Code::WrongArguments,
                            span,
                            "`texture` takes (name), (name, s, t) or (name, s1, t1, ..., s4, t4)",
                        );
                        return None;
                    }
                };
                let h = self
                    .b
                    .image_lookup(fid, ty.ir().width() as u8, ch, s, t, span);
                Some(self.val(h, ty))
            }
            Special::Environment => {
                if pos.len() != 1 && pos.len() != 4 {
                    self.error(
                        Code::WrongArguments,
                        span,
                        "`environment` takes (name, direction) or (name, D1, D2, D3, D4)",
                    );
                    return None;
                }
                let d = self.expr_as(&pos[0], SlTy::VECTOR)?;
                for p in &pos[1..] {
                    self.expr_as(p, SlTy::VECTOR)?;
                }
                let ty = if ty.is_float() && want.is_none() {
                    SlTy::COLOR
                } else {
                    ty
                };
                let h = self
                    .b
                    .environment(fid, ty.ir().width() as u8, ch, d.h, span);
                Some(self.val(h, ty))
            }
            Special::Shadow => {
                for p in pos {
                    self.expr(p, None)?;
                }
                self.warn_once(
                    Code::Unsupported,
                    "shadow",
                    span,
                    "`shadow` returns 0 (unshadowed): Salt has no shadow maps",
                );
                let z = self.fconst(0.0, span);
                Some(if ty.is_float() {
                    self.val(z, ty)
                } else {
                    self.op(Expr::Splat(z, ty.ir()), ty, span)
                })
            }
            _ => {
                // bump(name, N, dPds, dPdt [, s, t]): without bump maps the
                // normal is returned unchanged.
                let Some(n) = pos.first() else {
                    self.error(
                        Code::WrongArguments,
                        span,
                        "`bump` takes (name, N, dPds, dPdt)",
                    );
                    return None;
                };
                let nv = self.expr_as(n, SlTy::NORMAL)?;
                for p in &pos[1..] {
                    self.expr(p, None)?;
                }
                self.warn_once(
                    Code::Unsupported,
                    "bump",
                    span,
                    "`bump` returns its normal unchanged: Salt has no bump-map files",
                );
                Some(Val {
                    ty: SlTy::NORMAL,
                    ..nv
                })
            }
        }
    }
}

impl<'a> Lowerer<'a> {
    /// `textureinfo(file, name, variable)`: "resolution" (two floats),
    /// "type" ("texture": Salt reads plain images) and "channels" of an
    /// image file, looked at as the shader is compiled; 1, or 0 with the
    /// variable unchanged when the file cannot be used or the name is
    /// another.
    pub(super) fn texture_info(&mut self, args: &'a [ast::Expr], span: Span) -> Option<Val> {
        let [file, name, target] = args else {
            self.error(
                Code::WrongArguments,
                span,
                "`textureinfo` takes (file name, what, output variable)",
            );
            return None;
        };
        let f = self.expr(file, Some(SlTy::STRING))?;
        let file_name = self.str_arg(&f, file)?;
        let n = self.expr(name, Some(SlTy::STRING))?;
        let what = self.str_arg(&n, name)?;
        let facts = match &self.opts.texture_files {
            Some(files) => files.0.facts(&file_name),
            None => {
                self.warn_once(
                    Code::Unsupported,
                    "textureinfo",
                    span,
                    "`textureinfo` answers 0 here: this compilation has no texture search",
                );
                None
            }
        };
        let answer = facts.and_then(|f| match what.as_str() {
            "resolution" => Some(ParamValue::Array(vec![f.width as f64, f.height as f64])),
            "type" => Some(ParamValue::Str("texture".into())),
            "channels" => Some(ParamValue::Float(f.channels as f64)),
            _ => None,
        });
        self.answer_query(answer, target, span)
    }
}
