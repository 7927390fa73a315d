//! The calls that cast rays into the scene: `shadow` (ray-traced, toward
//! the light of the enclosing `illuminate`/`solar`), `transmission` and
//! `occlusion`, expanded by [`crate::ir::rays`] into a traversal of the
//! run's ray scene.

use super::textures::{name_and_channel, split_params};
use super::types::SlTy;
use super::{Lowerer, Val, H};
use crate::ast::{self, ExprKind};
use crate::diag::{Code, Span};
use crate::ir::{BinaryOp, Expr, Ty, UnaryOp};

/// Where the light of the `illuminate`/`solar` block being lowered is.
#[derive(Clone, Copy, Debug)]
pub(super) enum Emitter {
    /// `illuminate(position)`: a point light.
    At(H),
    /// `solar(axis)`: light travels along `axis`.
    Along(H),
    /// `solar()`: light from everywhere, nothing to aim a ray at.
    Everywhere,
}

/// The default `"bias"`: how far along a ray it starts (in the shading
/// space's units), so the surface it leaves does not shadow itself.
const DEFAULT_BIAS: f64 = 0.01;

/// The parameters `occlusion` and `indirectdiffuse` take (PRMan's;
/// `"maxdist"` and `"bias"` are read, by `occlusion`, the rest accepted).
const OCCLUSION_PARAMS: &[&str] = &[
    "maxdist",
    "bias",
    "coneangle",
    "adaptive",
    "minsamples",
    "falloff",
    "falloffmode",
    "maxvariation",
    "distribution",
    "hitmode",
    "hitsides",
    "label",
    "subset",
    "environmentmap",
    "environmentspace",
    "environmentcolor",
    "pointbased",
    "filename",
];

/// A call's `"name", value` pairs, lowered.
struct RayParams {
    pairs: Vec<(String, Val)>,
}

impl RayParams {
    fn get(&self, name: &str) -> Option<Val> {
        self.pairs.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }
}

impl<'a> Lowerer<'a> {
    /// The parameter pairs after a ray call's positional arguments: each
    /// name a string literal among `known`, each value lowered.
    fn ray_params(
        &mut self,
        call: &str,
        pairs: &'a [ast::Expr],
        known: &[&str],
        span: Span,
    ) -> Option<RayParams> {
        if !pairs.len().is_multiple_of(2) {
            self.error(
                Code::WrongArguments,
                pairs.last().map_or(span, |p| p.span),
                format!("`{call}` parameters come in \"name\", value pairs"),
            );
            return None;
        }
        let mut out = RayParams { pairs: Vec::new() };
        for pair in pairs.chunks(2) {
            let ExprKind::Str(name) = &pair[0].kind else {
                self.error(
                    Code::WrongArguments,
                    pair[0].span,
                    format!("a `{call}` parameter's name must be a string literal"),
                );
                return None;
            };
            let name = name.strip_prefix("uniform ").unwrap_or(name);
            let name = name.rsplit(' ').next().unwrap_or(name);
            if !known.contains(&name) {
                self.error(
                    Code::UnknownOption,
                    pair[0].span,
                    format!("unknown `{call}` parameter \"{name}\""),
                )
                .notes
                .push(format!("help: known parameters are {}", known.join(", ")));
                return None;
            }
            let v = self.expr(&pair[1], None)?;
            out.pairs.push((name.to_string(), v));
        }
        Some(out)
    }

    /// A ray call's two positional arguments, of types `tys`, and its
    /// parameters (`usage` opens the call's form for the error).
    fn two_and_params(
        &mut self,
        call: &str,
        usage: &str,
        args: &'a [ast::Expr],
        tys: [SlTy; 2],
        known: &[&str],
        span: Span,
    ) -> Option<(Val, Val, RayParams)> {
        let (pos, params) = split_params(args);
        if pos.len() != 2 {
            self.error(
                Code::WrongArguments,
                span,
                format!("`{call}` takes {usage} [, \"name\", value ...])"),
            );
            return None;
        }
        let a = self.expr_as(&pos[0], tys[0])?;
        let b = self.expr_as(&pos[1], tys[1])?;
        let params = self.ray_params(call, params, known, span)?;
        Some((a, b, params))
    }

    /// Parameter `name` as a float (its default where the call has none).
    fn float_param(&mut self, p: &RayParams, name: &str, default: f64, span: Span) -> Option<H> {
        match p.get(name) {
            Some(v) => Some(self.coerce(v, SlTy::FLOAT, span)?.h),
            None => Some(self.fconst(default, span)),
        }
    }

    /// Parameter `name` as an integer count (floats truncated).
    fn count_param(&mut self, p: &RayParams, name: &str, default: f64, span: Span) -> Option<H> {
        let f = self.float_param(p, name, default, span)?;
        Some(self.push_expr(Expr::Convert(f, Ty::Int), span))
    }

    /// `1 - c` (a colour), or its channels' mean as a float for `ty`.
    fn shadowed(&mut self, through: H, ty: SlTy, span: Span) -> Val {
        let one = self.fconst(1.0, span);
        let ones = self.push_expr(Expr::Splat(one, Ty::Vec3), span);
        let dark = self.push_expr(Expr::Binary(BinaryOp::Sub, ones, through), span);
        self.as_result(dark, ty, span)
    }

    /// A colour result as `ty` asks: itself, or its channels' mean.
    fn as_result(&mut self, c: H, ty: SlTy, span: Span) -> Val {
        if !ty.is_float() {
            return self.val(c, SlTy::COLOR);
        }
        let parts: Vec<H> = (0..3)
            .map(|i| self.push_expr(Expr::Extract(c, i), span))
            .collect();
        let s = self.push_expr(Expr::Binary(BinaryOp::Add, parts[0], parts[1]), span);
        let s = self.push_expr(Expr::Binary(BinaryOp::Add, s, parts[2]), span);
        let third = self.fconst(1.0 / 3.0, span);
        let m = self.push_expr(Expr::Binary(BinaryOp::Mul, s, third), span);
        self.val(m, SlTy::FLOAT)
    }

    /// `shadow(name[channel], Ps, ...)`: the name and its channel, then
    /// [`Lowerer::raytraced_shadow`].
    pub(super) fn shadow_call(
        &mut self,
        args: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        let Some(first) = args.first() else {
            self.error(Code::WrongArguments, span, "expected a shadow map name");
            return None;
        };
        let (name_expr, channel) = name_and_channel(first);
        let nv = self.expr(name_expr, Some(SlTy::STRING))?;
        if nv.ty.base != super::types::Base::String {
            // str_arg's error: a name must be a string. A name chosen at
            // run time is fine: rays do not read it.
            self.str_arg(&nv, name_expr)?;
        }
        if let Some(c) = channel {
            self.expr_as(c, SlTy::FLOAT)?;
        }
        let name = self.str_const(nv.h);
        let (pos, params) = split_params(&args[1..]);
        let ty = match want {
            Some(w) if w.base == super::types::Base::Color => SlTy::COLOR,
            _ => SlTy::FLOAT,
        };
        self.raytraced_shadow(name, pos, params, ty, span)
    }

    /// `shadow(name, Ps, ...)` cast as a ray from `Ps` toward the light of
    /// the enclosing `illuminate` (or along a `solar` axis). `name` is
    /// not read: `"raytrace"` and `""` ask for rays (BMRT's and PRMan's
    /// spelling); a shadow map's name gets a ray too, with a warning
    /// (Salt reads no depth maps yet).
    fn raytraced_shadow(
        &mut self,
        name: Option<String>,
        pos: &'a [ast::Expr],
        params: &'a [ast::Expr],
        ty: SlTy,
        span: Span,
    ) -> Option<Val> {
        let Some(p) = pos.first() else {
            self.error(
                Code::WrongArguments,
                span,
                "`shadow` takes (name, P [, \"name\", value ...])",
            );
            return None;
        };
        let ps = self.expr_as(p, SlTy::POINT)?;
        for extra in &pos[1..] {
            self.expr(extra, None)?;
        }
        let params = self.ray_params(
            "shadow",
            params,
            &[
                "blur", "sblur", "tblur", "width", "swidth", "twidth", "filter", "samples", "bias",
                "fill", "lerp",
            ],
            span,
        )?;
        // A name chosen at run time (a parameter read as an input) is
        // not a map the shader compiles against: no warning.
        let names_a_map = name
            .as_deref()
            .is_some_and(|n| n != "raytrace" && !n.is_empty());
        if names_a_map && !self.checking_uncalled {
            self.warn_once(
                Code::Unsupported,
                "shadow-map",
                span,
                "Salt reads no shadow maps yet: `shadow` casts a ray toward the light instead, against the scene's geometry",
            );
        }
        let bias = self.float_param(&params, "bias", DEFAULT_BIAS, span)?;
        let samples = self.count_param(&params, "samples", 1.0, span)?;
        let blur = self.float_param(&params, "blur", 0.0, span)?;
        let through = match self.emitters.last().copied() {
            Some(Emitter::At(light)) => self
                .b
                .segment_transmittance(ps.h, light, samples, blur, bias, span),
            Some(Emitter::Along(axis)) => {
                let back = self.push_expr(Expr::Unary(UnaryOp::Neg, axis), span);
                self.b.direction_transmittance(ps.h, back, bias, span)
            }
            Some(Emitter::Everywhere) | None => {
                if !self.checking_uncalled {
                    self.warn_once(
                        Code::Unsupported,
                        "shadow-no-light",
                        span,
                        "this `shadow` is outside an `illuminate(position)` or `solar(axis)` block: there is no light to cast a ray toward, so it gives 0 (unshadowed)",
                    );
                }
                let one = self.fconst(1.0, span);
                self.push_expr(Expr::Splat(one, Ty::Vec3), span)
            }
        };
        Some(self.shadowed(through, ty, span))
    }

    /// `transmission(Psrc, Pdst, ...)`: the light that gets from `Pdst`
    /// to `Psrc` through the scene (a colour; 1 where nothing is between).
    pub(super) fn transmission_call(
        &mut self,
        args: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        let (from, to, params) = self.two_and_params(
            "transmission",
            "(Psrc, Pdst",
            args,
            [SlTy::POINT, SlTy::POINT],
            &[
                "samples",
                "samplecone",
                "bias",
                "blur",
                "hitmode",
                "label",
                "subset",
            ],
            span,
        )?;
        let bias = self.float_param(&params, "bias", DEFAULT_BIAS, span)?;
        let samples = self.count_param(&params, "samples", 1.0, span)?;
        let cone = match params.get("samplecone") {
            Some(_) => self.float_param(&params, "samplecone", 0.0, span)?,
            None => self.float_param(&params, "blur", 0.0, span)?,
        };
        let through = self
            .b
            .segment_transmittance(from.h, to.h, samples, cone, bias, span);
        let ty = want.filter(|w| w.is_float()).unwrap_or(SlTy::COLOR);
        Some(self.as_result(through, ty, span))
    }

    /// `trace(P, R, ...)`: the colour seen along the ray from `P` (moved
    /// `"bias"` along `R`) in direction `R`. The kernel leaves the ray in
    /// the site's outputs; the runtime casts it against the scene,
    /// shades what it hits with that object's own kernel, and runs the
    /// kernel again with the colour as the site's input
    /// (`ir::rays::trace_from`). Black where the ray meets nothing.
    pub(super) fn trace_call(
        &mut self,
        args: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        let (p, r, params) = self.two_and_params(
            "trace",
            "(P, R",
            args,
            [SlTy::POINT, SlTy::VECTOR],
            &[
                "bias",
                "samples",
                "samplecone",
                "maxdist",
                "label",
                "subset",
                "hitmode",
                "hitsides",
                "weight",
            ],
            span,
        )?;
        let bias = self.float_param(&params, "bias", DEFAULT_BIAS, span)?;
        let ty = want.filter(|w| w.is_float()).unwrap_or(SlTy::COLOR);
        Some(self.trace_site(p.h, r.h, bias, None, ty, span))
    }

    /// `indirectdiffuse(P, N, samples, ...)`: the mean colour of what
    /// `samples` rays from `P` see, cosine-weighted about `N` (a trace
    /// site whose rays the runtime spreads over the hemisphere).
    pub(super) fn indirectdiffuse_call(
        &mut self,
        args: &'a [ast::Expr],
        span: Span,
    ) -> Option<Val> {
        let (pos, params) = split_params(args);
        if pos.len() != 3 {
            self.error(
                Code::WrongArguments,
                span,
                "`indirectdiffuse` takes (P, N, samples [, \"name\", value ...])",
            );
            return None;
        }
        let p = self.expr_as(&pos[0], SlTy::POINT)?;
        let n = self.expr_as(&pos[1], SlTy::NORMAL)?;
        let samples = self.expr_as(&pos[2], SlTy::FLOAT)?;
        let params = self.ray_params("indirectdiffuse", params, OCCLUSION_PARAMS, span)?;
        let bias = self.float_param(&params, "bias", DEFAULT_BIAS, span)?;
        Some(self.trace_site(p.h, n.h, bias, Some(samples.h), SlTy::COLOR, span))
    }

    /// `environment("raytrace", R)`, BMRT's spelling of `trace(P, R)`.
    pub(super) fn raytraced_environment(&mut self, dir: H, ty: SlTy, span: Span) -> Option<H> {
        let p = self.global_load("P", span)?;
        let bias = self.fconst(DEFAULT_BIAS, span);
        Some(self.trace_site(p, dir, bias, None, ty, span).h)
    }

    /// A trace site: the ray from `p` (moved `bias` along `r`) along `r`
    /// left in the site's outputs, and the colour seen read from its
    /// input.
    fn trace_site(&mut self, p: H, r: H, bias: H, samples: Option<H>, ty: SlTy, span: Span) -> Val {
        if self.checking_uncalled {
            let z = self.fconst(0.0, span);
            let black = self.push_expr(Expr::Splat(z, Ty::Vec3), span);
            return self.as_result(black, ty, span);
        }
        if self.frames.iter().any(|f| f.kind == super::FrameKind::Loop) {
            self.warn_once(
                Code::Unsupported,
                "trace-in-loop",
                span,
                "`trace` in a loop casts the ray of the loop's last pass only, and every pass sees its colour",
            );
        }
        let k = self.trace_sites;
        self.trace_sites += 1;
        let dir = self.b.normalize(r, span);
        let step = self.push_expr(Expr::Binary(BinaryOp::Mul, dir, bias), span);
        let from = self.push_expr(Expr::Binary(BinaryOp::Add, p, step), span);
        for (name, value) in [
            (crate::ir::rays::trace_from(k), from),
            (crate::ir::rays::trace_dir(k), dir),
        ] {
            let local = self.new_local(&name, Ty::Vec3, None, span);
            let zero = self.prologue_zero(Ty::Vec3, span);
            self.prologue
                .push(crate::ir::Stmt::Store { local, value: zero });
            self.store(local, value);
            self.b.output(&name, Ty::Vec3, local);
        }
        if let Some(samples) = samples {
            let name = crate::ir::rays::trace_samples(k);
            let local = self.new_local(&name, Ty::Float, None, span);
            let zero = self.prologue_zero(Ty::Float, span);
            self.prologue
                .push(crate::ir::Stmt::Store { local, value: zero });
            self.store(local, samples);
            self.b.output(&name, Ty::Float, local);
        }
        let input = self.b.input(
            crate::ir::InputKind::Param(crate::ir::rays::trace_color(k)),
            Ty::Vec3,
        );
        let seen = self.push_expr(Expr::Input(input), span);
        self.as_result(seen, ty, span)
    }

    /// `occlusion(P, N, samples, ...)`: the fraction of the hemisphere
    /// about `N` the scene hides from `P` (cosine-weighted), from
    /// `samples` rays of at most `"maxdist"`.
    pub(super) fn occlusion_call(&mut self, args: &'a [ast::Expr], span: Span) -> Option<Val> {
        let (pos, params) = split_params(args);
        if pos.len() != 3 {
            self.error(
                Code::WrongArguments,
                span,
                "`occlusion` takes (P, N, samples [, \"name\", value ...])",
            );
            return None;
        }
        let p = self.expr_as(&pos[0], SlTy::POINT)?;
        let n = self.expr_as(&pos[1], SlTy::NORMAL)?;
        let samples = self.expr_as(&pos[2], SlTy::FLOAT)?;
        let samples = self.push_expr(Expr::Convert(samples.h, Ty::Int), span);
        let params = self.ray_params("occlusion", params, OCCLUSION_PARAMS, span)?;
        let bias = self.float_param(&params, "bias", DEFAULT_BIAS, span)?;
        let maxdist = self.float_param(&params, "maxdist", f32::MAX as f64, span)?;
        let h = self.b.occlusion(p.h, n.h, samples, maxdist, bias, span);
        Some(self.val(h, SlTy::FLOAT))
    }
}
