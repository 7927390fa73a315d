//! Casts and spaces: coordinate-system names folded or read as matrices,
//! `transform`/`vtransform`/`ntransform`, and colour spaces.

use super::types::{Base, SlTy};
use super::{Lowerer, Val, H};
use crate::ast::{self};
use crate::diag::Code;
use crate::diag::Span;
use crate::ir::{BinaryOp, Expr, MathFn, Ty};

/// The coordinate systems RSL names.
pub(super) const SPACES: &[&str] = &[
    "current", "camera", "world", "object", "shader", "screen", "raster", "NDC",
];
/// The colour spaces of colour casts.
pub(super) const COLOR_SPACES: &[&str] = &["rgb", "hsv", "hsl", "XYZ", "YIQ"];

impl<'a> Lowerer<'a> {
    pub(super) fn space_matrix(&mut self, space: &str, inverse: bool, span: Span) -> Option<H> {
        if space == "current" || space == "camera" {
            return None;
        }
        let known = match (space, self.shader_space) {
            ("shader", Some(m)) => Some(m),
            _ => self
                .opts
                .spaces
                .iter()
                .find(|(n, _)| n == space)
                .map(|(_, m)| *m),
        };
        if let Some(m) = known {
            // Folded: the scene fixes this space for the whole kernel.
            let m = if inverse {
                crate::linalg::inverse(&m)
            } else {
                m
            };
            let comps: Vec<H> = m.iter().map(|x| self.fconst(*x, span)).collect();
            return Some(self.push_expr(Expr::Compose(comps), span));
        }
        if !SPACES.contains(&space) {
            self.warn_once(
                Code::UnknownSpace,
                "space",
                span,
                &format!(
                    "coordinate system \"{space}\" must be defined by the scene (CoordinateSystem)"
                ),
            );
        }
        let kind = crate::ir::InputKind::Space {
            name: space.to_string(),
            inverse,
        };
        let idx = self.b.input(kind, Ty::Mat4);
        Some(self.push_expr(Expr::Input(idx), span))
    }

    /// Transforms a point, vector or normal (by `base`) by matrix `m`.
    pub(super) fn transform_by(&mut self, base: Base, m: H, v: H, span: Span) -> H {
        match base {
            Base::Point => self.b.transform_point(m, v, span),
            Base::Normal => self.b.transform_normal(m, v, span),
            _ => self.b.transform_vector(m, v, span),
        }
    }

    /// Transforms a triple between named spaces (`from` to `to`).
    pub(super) fn transform_between(&mut self, v: Val, from: &str, to: &str, span: Span) -> Val {
        let mut h = v.h;
        if let Some(m) = self.space_matrix(from, false, span) {
            h = self.transform_by(v.ty.base, m, h, span);
        }
        if let Some(m) = self.space_matrix(to, true, span) {
            h = self.transform_by(v.ty.base, m, h, span);
        }
        self.val(h, v.ty)
    }

    pub(super) fn cast(
        &mut self,
        ty: SlTy,
        space: Option<&(String, Span)>,
        operand: &'a ast::Expr,
        span: Span,
    ) -> Option<Val> {
        let v = self.expr(operand, Some(ty))?;
        if ty.base == Base::Void || ty.base == Base::String {
            self.error(Code::TypeMismatch, span, format!("cannot cast to {ty}"));
            return None;
        }
        let v = if v.ty.is_triple() && ty.is_triple() {
            Val { ty, ..v }
        } else {
            self.coerce(v, ty, operand.span)?
        };
        let Some((name, sspan)) = space else {
            return Some(v);
        };
        if ty.base == Base::Color {
            if !COLOR_SPACES.contains(&name.as_str()) {
                self.error(
                    Code::UnknownSpace,
                    *sspan,
                    format!("unknown color space \"{name}\""),
                )
                .notes
                .push(format!(
                    "help: valid color spaces are {}",
                    COLOR_SPACES.join(", ")
                ));
                return None;
            }
            return Some(self.color_to_rgb(v, name, span));
        }
        if ty.is_geometric() || ty.base == Base::Matrix {
            if ty.base == Base::Matrix {
                // matrix "space" (m): m given in `space`, to current.
                return match self.space_matrix(name, false, span) {
                    Some(m) => Some({
                        let h = self.b.matmul(v.h, m, span);
                        self.val(h, ty)
                    }),
                    None => Some(v),
                };
            }
            return Some(self.transform_between(v, name, "current", span));
        }
        self.error(
            Code::TypeMismatch,
            *sspan,
            format!("a {ty} cast takes no space name"),
        );
        None
    }

    pub(super) fn rgb_matrix(&mut self, v: H, rows: [[f64; 3]; 3], span: Span) -> H {
        let mut comps = Vec::new();
        for r in rows {
            let row = self.vconst3(r, span);
            comps.push(self.push_expr(Expr::Math(MathFn::Dot, vec![row, v]), span));
        }
        self.push_expr(Expr::Compose(comps), span)
    }

    pub(super) fn vconst3(&mut self, v: [f64; 3], span: Span) -> H {
        let c: Vec<H> = v.iter().map(|x| self.fconst(*x, span)).collect();
        self.push_expr(Expr::Compose(c), span)
    }

    /// Converts a colour given in `space` to RGB.
    pub(super) fn color_to_rgb(&mut self, v: Val, space: &str, span: Span) -> Val {
        let h = match space {
            "hsv" => self.hsv_to_rgb(v.h, span),
            "hsl" => {
                // hsl -> hsv: v = l + s*min(l, 1-l); s' = v == 0 ? 0 : 2(1 - l/v)
                let hh = self.push_expr(Expr::Extract(v.h, 0), span);
                let s = self.push_expr(Expr::Extract(v.h, 1), span);
                let l = self.push_expr(Expr::Extract(v.h, 2), span);
                let one = self.fconst(1.0, span);
                let oml = self.push_expr(Expr::Binary(BinaryOp::Sub, one, l), span);
                let m = self.push_expr(Expr::Math(MathFn::Min, vec![l, oml]), span);
                let sm = self.push_expr(Expr::Binary(BinaryOp::Mul, s, m), span);
                let vv = self.push_expr(Expr::Binary(BinaryOp::Add, l, sm), span);
                let ratio = self.push_expr(Expr::Binary(BinaryOp::Div, l, vv), span);
                let omr = self.push_expr(Expr::Binary(BinaryOp::Sub, one, ratio), span);
                let two = self.fconst(2.0, span);
                let s2 = self.push_expr(Expr::Binary(BinaryOp::Mul, two, omr), span);
                let zero = self.fconst(0.0, span);
                let isz = self.push_expr(Expr::Binary(BinaryOp::Le, vv, zero), span);
                let s3 = self.push_expr(
                    Expr::Select {
                        cond: isz,
                        accept: zero,
                        reject: s2,
                    },
                    span,
                );
                let hsv = self.push_expr(Expr::Compose(vec![hh, s3, vv]), span);
                self.hsv_to_rgb(hsv, span)
            }
            "XYZ" => self.rgb_matrix(
                v.h,
                [
                    [3.240479, -1.537150, -0.498535],
                    [-0.969256, 1.875992, 0.041556],
                    [0.055648, -0.204043, 1.057311],
                ],
                span,
            ),
            "YIQ" => self.rgb_matrix(
                v.h,
                [
                    [1.0, 0.956, 0.621],
                    [1.0, -0.272, -0.647],
                    [1.0, -1.105, 1.702],
                ],
                span,
            ),
            _ => v.h,
        };
        self.val(h, SlTy::COLOR)
    }

    /// HSV (hue in [0,1)) to RGB: `v * mix(1, clamp(|fract(h + k) * 6 - 3| - 1, 0, 1), s)`
    /// with k = (1, 2/3, 1/3).
    pub(super) fn hsv_to_rgb(&mut self, c: H, span: Span) -> H {
        let h = self.push_expr(Expr::Extract(c, 0), span);
        let s = self.push_expr(Expr::Extract(c, 1), span);
        let v = self.push_expr(Expr::Extract(c, 2), span);
        let k = self.vconst3([1.0, 2.0 / 3.0, 1.0 / 3.0], span);
        let hv = self.push_expr(Expr::Splat(h, Ty::Vec3), span);
        let hk = self.push_expr(Expr::Binary(BinaryOp::Add, hv, k), span);
        let one = self.fconst(1.0, span);
        let ones = self.push_expr(Expr::Splat(one, Ty::Vec3), span);
        let fr = self.push_expr(Expr::Binary(BinaryOp::Mod, hk, ones), span);
        let six = self.fconst(6.0, span);
        let f6 = self.push_expr(Expr::Binary(BinaryOp::Mul, fr, six), span);
        let three = self.fconst(3.0, span);
        let t3 = self.push_expr(Expr::Splat(three, Ty::Vec3), span);
        let d = self.push_expr(Expr::Binary(BinaryOp::Sub, f6, t3), span);
        let a = self.push_expr(Expr::Math(MathFn::Abs, vec![d]), span);
        let am1 = self.push_expr(Expr::Binary(BinaryOp::Sub, a, ones), span);
        let zero = self.fconst(0.0, span);
        let zeros = self.push_expr(Expr::Splat(zero, Ty::Vec3), span);
        let cl = self.b.clamp(am1, zeros, ones, span);
        let sv = self.push_expr(Expr::Splat(s, Ty::Vec3), span);
        let mixed = self.b.mix(ones, cl, sv, span);
        self.push_expr(Expr::Binary(BinaryOp::Mul, mixed, v), span)
    }

    /// RGB to a colour space (for `ctransform`).
    pub(super) fn rgb_to_space(&mut self, v: Val, space: &str, span: Span) -> Val {
        let h = match space {
            "XYZ" => self.rgb_matrix(
                v.h,
                [
                    [0.412453, 0.357580, 0.180423],
                    [0.212671, 0.715160, 0.072169],
                    [0.019334, 0.119193, 0.950227],
                ],
                span,
            ),
            "YIQ" => self.rgb_matrix(
                v.h,
                [
                    [0.299, 0.587, 0.114],
                    [0.596, -0.275, -0.321],
                    [0.212, -0.523, 0.311],
                ],
                span,
            ),
            "hsv" | "hsl" => {
                self.warn_once(
                    Code::Unsupported,
                    "ctransform",
                    span,
                    "ctransform to hsv/hsl is not supported; the colour is returned as rgb",
                );
                v.h
            }
            _ => v.h,
        };
        self.val(h, SlTy::COLOR)
    }

    pub(super) fn transform_call(
        &mut self,
        base: SlTy,
        name: &ast::Ident,
        args: &'a [ast::Expr],
        span: Span,
    ) -> Option<Val> {
        let mut vals = Vec::new();
        for a in args {
            vals.push(self.expr(a, Some(base)));
        }
        let vals: Option<Vec<Val>> = vals.into_iter().collect();
        let vals = vals?;
        let last = *vals.last()?;
        if !last.ty.is_geometric() && !last.ty.is_float() {
            self.error(
                Code::TypeMismatch,
                args[args.len() - 1].span,
                format!(
                    "`{}` transforms a point, vector or normal, not a {}",
                    name.name, last.ty
                ),
            );
            return None;
        }
        let p = self.coerce(
            last,
            if last.ty.is_geometric() {
                last.ty
            } else {
                base
            },
            span,
        )?;
        let p = if base.base != Base::Point {
            Val { ty: base, ..p }
        } else {
            p
        };
        match vals.len() {
            2 if vals[0].ty.base == Base::Matrix => {
                let h = self.transform_by(base.base, vals[0].h, p.h, span);
                Some(self.val(h, p.ty))
            }
            2 => {
                let to = self.str_arg(&vals[0], &args[0])?;
                Some(self.transform_between(p, "current", &to, span))
            }
            3 if vals[1].ty.base == Base::Matrix => {
                let from = self.str_arg(&vals[0], &args[0])?;
                let q = self.transform_between(p, &from, "current", span);
                let h = self.transform_by(base.base, vals[1].h, q.h, span);
                Some(self.val(h, p.ty))
            }
            3 => {
                let from = self.str_arg(&vals[0], &args[0])?;
                let to = self.str_arg(&vals[1], &args[1])?;
                Some(self.transform_between(p, &from, &to, span))
            }
            _ => {
                self.error(
                    Code::WrongArguments,
                    span,
                    format!(
                        "`{}` takes (tospace, p), (fromspace, tospace, p) or (matrix, p)",
                        name.name
                    ),
                );
                None
            }
        }
    }
}
