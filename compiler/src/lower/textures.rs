//! Texture lookups: `texture`, `environment`, `shadow`, `bump` with their
//! parameter pairs, and `textureinfo`.

use super::builtins::Special;
use super::types::{Base, SlTy};
use super::{Lowerer, Val, H};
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
        let (name_expr, channel) = name_and_channel(first);
        let nv = self.expr(name_expr, Some(SlTy::STRING))?;
        if nv.ty.base != Base::String {
            // str_arg's error: a name must be a string.
            self.str_arg(&nv, name_expr)?;
        }
        let files = self.texture_names(&nv, sp, name_expr.span);
        let ch = match channel {
            Some(c) => self.expr_as(c, SlTy::FLOAT)?.h,
            None => self.fconst(0.0, span),
        };
        let (pos, params) = split_params(&args[1..]);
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
        let ty = match want {
            Some(w) if w.is_float() => SlTy::FLOAT,
            Some(w) if w.base == Base::Color => SlTy::COLOR,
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
                let width = ty.ir().width() as u8;
                let h = self.lookup_by_name(&files, ty, span, |this, fid| {
                    this.b.image_lookup(fid, width, ch, s, t, span)
                });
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
                if matches!(files, TextureNames::Known(f) if self.b.kernel().strings()[f as usize] == "raytrace")
                {
                    let h = self.raytraced_environment(d.h, ty, span)?;
                    return Some(self.val(h, ty));
                }
                let width = ty.ir().width() as u8;
                let h = self.lookup_by_name(&files, ty, span, |this, fid| {
                    this.b.environment(fid, width, ch, d.h, span)
                });
                Some(self.val(h, ty))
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

/// A lookup's first argument: `name`, or `name[channel]`.
pub(super) fn name_and_channel(first: &ast::Expr) -> (&ast::Expr, Option<&ast::Expr>) {
    match &first.kind {
        ExprKind::Index { base, index } => (&**base, Some(&**index)),
        _ => (first, None),
    }
}

/// A call's positional arguments, then its parameter list (from the
/// first string literal on).
pub(super) fn split_params(args: &[ast::Expr]) -> (&[ast::Expr], &[ast::Expr]) {
    let n = args
        .iter()
        .position(|a| matches!(a.kind, ExprKind::Str(_)))
        .unwrap_or(args.len());
    args.split_at(n)
}

/// The image files a texture call may read.
enum TextureNames {
    /// Known as the shader compiles (the id of the name).
    Known(u32),
    /// Chosen at run time by the string `id` holds: one of `candidates`,
    /// or none (the lookup gives 0).
    RunTime { id: H, candidates: Vec<u32> },
}

impl<'a> Lowerer<'a> {
    /// The files a lookup of name `nv` may read. A name chosen at run
    /// time selects among the kernel's strings that name an image file
    /// the scene's texture search finds (the kernel's set of images); a
    /// warning says so once, and names the case where there is none.
    fn texture_names(&mut self, nv: &Val, sp: Special, span: Span) -> TextureNames {
        if let Some(file) = self.str_const(nv.h) {
            return TextureNames::Known(self.string_id(&file));
        }
        let candidates: Vec<u32> = match &self.opts.texture_files {
            Some(files) => {
                let strings = self.b.kernel().strings();
                (0..strings.len() as u32)
                    .filter(|&i| files.0.facts(&strings[i as usize]).is_some())
                    .collect()
            }
            None => Vec::new(),
        };
        if matches!(sp, Special::Texture | Special::Environment) && !self.checking_uncalled {
            let names: Vec<String> = candidates
                .iter()
                .map(|&i| format!("{:?}", self.b.kernel().strings()[i as usize]))
                .collect();
            let msg = if names.is_empty() {
                "this texture is named by a string chosen at run time, and no string of the shader names an image file the scene's texture search finds: the lookup gives 0".to_string()
            } else {
                format!(
                    "this texture is named by a string chosen at run time: the lookup reads whichever of {} it names, and 0 for any other name",
                    names.join(", ")
                )
            };
            self.warn_once(Code::TextureFile, "run-time-texture", span, &msg);
        }
        TextureNames::RunTime {
            id: nv.h,
            candidates,
        }
    }

    /// A lookup (`read` of one file) of the file `files` names: for a
    /// name chosen at run time, the candidates' lookups chosen by the id
    /// (0 where it names none of them).
    fn lookup_by_name(
        &mut self,
        files: &TextureNames,
        ty: SlTy,
        span: Span,
        mut read: impl FnMut(&mut Self, u32) -> H,
    ) -> H {
        let (id, candidates) = match files {
            TextureNames::Known(fid) => return read(self, *fid),
            TextureNames::RunTime { id, candidates } => (*id, candidates.clone()),
        };
        let zero = self.fconst(0.0, span);
        let mut out = if ty.is_float() {
            zero
        } else {
            self.push_expr(Expr::Splat(zero, ty.ir()), span)
        };
        for fid in candidates {
            let value = read(self, fid);
            let want = self.push_expr(Expr::Str(fid), span);
            let is = self.push_expr(Expr::Binary(BinaryOp::Eq, id, want), span);
            out = self.push_expr(
                Expr::Select {
                    cond: is,
                    accept: value,
                    reject: out,
                },
                span,
            );
        }
        out
    }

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
