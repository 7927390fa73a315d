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
/// The colour spaces of RISpec, for colour casts and `ctransform`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ColorSpace {
    Rgb,
    Hsv,
    Hsl,
    /// CIE XYZ (RISpec spells it `xyz` and `XYZ`).
    Xyz,
    /// CIE chromaticity x, y and luminance Y.
    XyY,
    /// NTSC's luminance and chrominance.
    Yiq,
}

/// The names, as the "valid color spaces" help lists them.
const COLOR_SPACES: &[&str] = &["rgb", "hsv", "hsl", "xyz", "XYZ", "xyY", "YIQ"];

impl ColorSpace {
    pub(super) fn parse(name: &str) -> Option<ColorSpace> {
        Some(match name {
            "rgb" => ColorSpace::Rgb,
            "hsv" => ColorSpace::Hsv,
            "hsl" => ColorSpace::Hsl,
            "xyz" | "XYZ" => ColorSpace::Xyz,
            "xyY" => ColorSpace::XyY,
            "YIQ" => ColorSpace::Yiq,
            _ => return None,
        })
    }
}

/// CIE XYZ (D65 white) from linear RGB with Rec. 709 primaries, and its
/// inverse (to 9 digits, so that a round trip gives the colour back).
const XYZ_FROM_RGB: [[f64; 3]; 3] = [
    [0.412453, 0.357580, 0.180423],
    [0.212671, 0.715160, 0.072169],
    [0.019334, 0.119193, 0.950227],
];
const RGB_FROM_XYZ: [[f64; 3]; 3] = [
    [3.240481343, -1.537151516, -0.498536326],
    [-0.969254950, 1.875990001, 0.041555927],
    [0.055646639, -0.204041338, 1.057311070],
];
/// NTSC's YIQ from RGB, and its inverse.
const YIQ_FROM_RGB: [[f64; 3]; 3] = [
    [0.299, 0.587, 0.114],
    [0.596, -0.275, -0.321],
    [0.212, -0.523, 0.311],
];
const RGB_FROM_YIQ: [[f64; 3]; 3] = [
    [1.0, 0.955688060, 0.619858094],
    [1.0, -0.271581797, -0.646873816],
    [1.0, -1.108177327, 1.705064560],
];

/// A coordinate system named by a string argument.
enum Space {
    /// "current", the one every transform starts from or ends in.
    Current,
    Named(String),
    /// The id a string holds at run time.
    RunTime(H),
}

impl<'a> Lowerer<'a> {
    /// [`Lowerer::space_matrix`] without its warnings (for spaces Salt
    /// lists itself).
    fn space_matrix_quietly(&mut self, space: &str, inverse: bool, span: Span) -> Option<H> {
        if matches!(space, "current" | "camera" | "eye") {
            return None;
        }
        self.space_matrix(space, inverse, span)
    }

    pub(super) fn space_matrix(&mut self, space: &str, inverse: bool, span: Span) -> Option<H> {
        if space == "eye" {
            self.warn_once(
                Code::Lenient,
                "eye-space",
                span,
                "\"eye\" is RenderMan's old name for \"camera\" space, and means it here",
            );
        }
        if matches!(space, "current" | "camera" | "eye") {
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
    /// A space argument: its name where the string is known, else the id
    /// it holds at run time.
    fn space_arg(&mut self, v: &Val, a: &ast::Expr) -> Option<Space> {
        if v.ty.base == Base::String {
            if let Some(name) = self.str_const(v.h) {
                return Some(Space::Named(name));
            }
            return Some(Space::RunTime(v.h));
        }
        self.str_arg(v, a).map(Space::Named)
    }

    /// `v` from space `from` to space `to`.
    fn transform_named(&mut self, v: Val, from: &Space, to: &Space, span: Span) -> Val {
        let mut h = v.h;
        for (space, inverse) in [(from, false), (to, true)] {
            let m = match space {
                Space::Current => None,
                Space::Named(name) => self.space_matrix(name, inverse, span),
                Space::RunTime(id) => Some(self.space_matrix_at_run_time(*id, inverse, span)),
            };
            if let Some(m) = m {
                h = self.transform_by(v.ty.base, m, h, span);
            }
        }
        self.val(h, v.ty)
    }

    /// The matrix of the space whose name string `id` holds at run time:
    /// a choice among every space the kernel can reach (RSL's, the
    /// scene's, the shader's). A name that is none of them is "current".
    fn space_matrix_at_run_time(&mut self, id: H, inverse: bool, span: Span) -> H {
        let identity: Vec<H> = (0..16)
            .map(|i| self.fconst(if i % 5 == 0 { 1.0 } else { 0.0 }, span))
            .collect();
        let mut m = self.push_expr(Expr::Compose(identity), span);
        let mut names: Vec<String> = SPACES.iter().map(|s| s.to_string()).collect();
        names.extend(self.opts.spaces.iter().map(|(n, _)| n.clone()));
        names.push("eye".into());
        names.dedup();
        // (An uncalled function is checked with its arguments unknown:
        // nothing chooses its strings at run time.)
        if !self.checking_uncalled {
            self.warn_once(
            Code::UnknownSpace,
            "run-time-space",
            span,
            &format!(
                "this coordinate system is named by a string chosen at run time: it is whichever of {} the string names, and \"current\" for any other name",
                names
                    .iter()
                    .map(|n| format!("{n:?}"))
                    .collect::<Vec<_>>()
                    .join(", ")
                ),
            );
        }
        for name in names {
            // "current", "camera" and "eye" are the identity.
            let Some(matrix) = self.space_matrix_quietly(&name, inverse, span) else {
                continue;
            };
            let sid = self.string_id(&name);
            let want = self.push_expr(Expr::Str(sid), span);
            let is = self.push_expr(Expr::Binary(BinaryOp::Eq, id, want), span);
            m = self.push_expr(
                Expr::Select {
                    cond: is,
                    accept: matrix,
                    reject: m,
                },
                span,
            );
        }
        m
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
            let space = self.color_space(name, *sspan)?;
            return Some(self.color_to_rgb(v, space, span));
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
            let from = Space::Named(name.clone());
            return Some(self.transform_named(v, &from, &Space::Current, span));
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

    /// The colour space `name`, or an error at `span` listing them.
    pub(super) fn color_space(&mut self, name: &str, span: Span) -> Option<ColorSpace> {
        let space = ColorSpace::parse(name);
        if space.is_none() {
            self.error(
                Code::UnknownSpace,
                span,
                format!("unknown color space \"{name}\""),
            )
            .notes
            .push(format!(
                "help: valid color spaces are {}",
                COLOR_SPACES.join(", ")
            ));
        }
        space
    }

    /// Converts a colour given in `space` to RGB.
    pub(super) fn color_to_rgb(&mut self, v: Val, space: ColorSpace, span: Span) -> Val {
        let h = match space {
            ColorSpace::Rgb => v.h,
            ColorSpace::Hsv => self.hsv_to_rgb(v.h, span),
            ColorSpace::Hsl => {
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
            ColorSpace::Xyz => self.rgb_matrix(v.h, RGB_FROM_XYZ, span),
            ColorSpace::XyY => {
                let xyz = self.b.xyy_to_xyz(v.h, span);
                self.rgb_matrix(xyz, RGB_FROM_XYZ, span)
            }
            ColorSpace::Yiq => self.rgb_matrix(v.h, RGB_FROM_YIQ, span),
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
    pub(super) fn rgb_to_space(&mut self, v: Val, space: ColorSpace, span: Span) -> Val {
        let h = match space {
            ColorSpace::Rgb => v.h,
            ColorSpace::Hsv => self.b.rgb_to_hsv(v.h, span),
            ColorSpace::Hsl => self.b.rgb_to_hsl(v.h, span),
            ColorSpace::Xyz => self.rgb_matrix(v.h, XYZ_FROM_RGB, span),
            ColorSpace::XyY => {
                let xyz = self.rgb_matrix(v.h, XYZ_FROM_RGB, span);
                self.b.xyz_to_xyy(xyz, span)
            }
            ColorSpace::Yiq => self.rgb_matrix(v.h, YIQ_FROM_RGB, span),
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
                let to = self.space_arg(&vals[0], &args[0])?;
                Some(self.transform_named(p, &Space::Current, &to, span))
            }
            3 if vals[1].ty.base == Base::Matrix => {
                let from = self.space_arg(&vals[0], &args[0])?;
                let q = self.transform_named(p, &from, &Space::Current, span);
                let h = self.transform_by(base.base, vals[1].h, q.h, span);
                Some(self.val(h, p.ty))
            }
            3 => {
                let from = self.space_arg(&vals[0], &args[0])?;
                let to = self.space_arg(&vals[1], &args[1])?;
                Some(self.transform_named(p, &from, &to, span))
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
