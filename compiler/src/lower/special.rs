//! The built-ins that check their own arguments: the dispatch over them,
//! and noise, spline, message passing, printf/format, fresnel and
//! `match` (textures, renderer queries and resizable arrays have their
//! own modules).

use super::builtins::{Special, Untraced};

use super::types::{conversion_cost, Base, SlTy};
use super::{Lowerer, Val, H};
use crate::ast::{self, ExprKind};
use crate::diag::Code;
use crate::diag::{Diagnostic, Span};
use crate::ir::library::SPLINE_BASES;
use crate::ir::{BinaryOp, Expr, Handle, Local, MathFn, NoiseKind, Stmt};
use crate::noise::{expand, spec::Spec};

impl<'a> Lowerer<'a> {
    pub(super) fn special(
        &mut self,
        sp: Special,
        name: &'a ast::Ident,
        args: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        match sp {
            Special::Noise(kind) => self.noise(kind, name, args, want, span),
            Special::Random => {
                if !args.is_empty() {
                    self.error(Code::WrongArguments, span, "`random` takes no arguments");
                    return None;
                }
                let ty = want.filter(|w| w.is_triple()).unwrap_or(SlTy::FLOAT);
                let site = self.random_sites;
                self.random_sites += 1;
                let h = self.b.random(site, ty.ir(), span);
                Some(self.val(h, ty))
            }
            Special::Transform | Special::VTransform | Special::NTransform => {
                let base = match sp {
                    Special::Transform => SlTy::POINT,
                    Special::VTransform => SlTy::VECTOR,
                    _ => SlTy::NORMAL,
                };
                self.transform_call(base, name, args, span)
            }
            Special::CTransform => {
                let mut vals = Vec::new();
                for a in args {
                    vals.push(self.expr(a, Some(SlTy::COLOR)));
                }
                let vals: Option<Vec<Val>> = vals.into_iter().collect();
                let vals = vals?;
                let (from, to, c) = match vals.len() {
                    2 => (
                        "rgb".to_string(),
                        self.str_arg(&vals[0], &args[0])?,
                        vals[1],
                    ),
                    3 => (
                        self.str_arg(&vals[0], &args[0])?,
                        self.str_arg(&vals[1], &args[1])?,
                        vals[2],
                    ),
                    _ => {
                        self.error(
                            Code::WrongArguments,
                            span,
                            "`ctransform` takes (tospace, color) or (fromspace, tospace, color)",
                        );
                        return None;
                    }
                };
                let from = self.color_space(&from, span)?;
                let to = self.color_space(&to, span)?;
                let c = self.coerce(c, SlTy::COLOR, span)?;
                let rgb = self.color_to_rgb(c, from, span);
                Some(self.rgb_to_space(rgb, to, span))
            }
            Special::Spline => self.spline(args, want, span),
            Special::Texture | Special::Environment | Special::Bump => {
                self.texture_call(sp, args, want, span)
            }
            Special::Shadow => self.shadow_call(args, want, span),
            Special::Transmission => self.transmission_call(args, want, span),
            Special::Occlusion => self.occlusion_call(args, span),
            Special::IndirectDiffuse => self.indirectdiffuse_call(args, span),
            Special::Trace => self.trace_call(args, want, span),
            Special::Untraced(what) => {
                for a in args {
                    self.expr(a, None)?;
                }
                // The key warns once per function.
                let (key, ty, why) = match what {
                    Untraced::Bake => ("bake", SlTy::FLOAT, "Salt writes no bake files yet"),
                    Untraced::Bake3d => ("bake3d", SlTy::FLOAT, "Salt writes no point clouds yet"),
                };
                self.warn_once(
                    Code::Unsupported,
                    key,
                    span,
                    &format!("`{}` gives 0: {why}", name.name),
                );
                let z = self.fconst(0.0, span);
                Some(if ty.is_float() {
                    self.val(z, ty)
                } else {
                    self.op(Expr::Splat(z, ty.ir()), ty, span)
                })
            }
            Special::Gather => self.gather(args, span),
            Special::ArrayLength => self.array_length(args, span),
            Special::Array(op) => self.array_op(op, args, span),
            Special::TextureInfo => self.texture_info(args, span),
            Special::Concat => {
                let mut vals = Vec::new();
                for a in args {
                    let v = self.expr(a, Some(SlTy::STRING))?;
                    if v.ty.base != Base::String || v.arr.is_some() {
                        self.str_arg(&v, a)?;
                    }
                    vals.push(v.h);
                }
                let known: Option<Vec<String>> = vals.iter().map(|h| self.str_const(*h)).collect();
                if let Some(parts) = known {
                    let id = self.string_id(&parts.concat());
                    return Some(self.op(Expr::Str(id), SlTy::STRING, span));
                }
                // Built as the shader runs: `format("%s%s...")`.
                let format = self.string_id(&"%s".repeat(vals.len()));
                Some(self.op(Expr::Format { format, args: vals }, SlTy::STRING, span))
            }
            Special::Format => {
                let Some(first) = args.first() else {
                    self.error(Code::WrongArguments, span, "`format` needs a format string");
                    return None;
                };
                let f = self.expr(first, Some(SlTy::STRING))?;
                let fmt = self.str_arg(&f, first)?;
                if let Err(e) = crate::format::check(&fmt) {
                    self.error(Code::FormatField, first.span, e);
                    return None;
                }
                // Folded where every argument is a constant (a string or
                // a float), else built as the shader runs.
                let mut consts: Vec<(Option<String>, [f64; 1])> = Vec::new();
                let mut vals = Vec::new();
                for a in &args[1..] {
                    let v = self.expr(a, None)?;
                    if v.arr.is_some() || matches!(v.ty.base, Base::Void) {
                        self.error(
                            Code::WrongArguments,
                            a.span,
                            format!(
                                "`format` prints strings, floats, triples and matrices, not {}",
                                v.ty
                            ),
                        );
                        return None;
                    }
                    vals.push(v.h);
                    match self.b.expr(v.h) {
                        Expr::Float(x) => consts.push((None, [*x])),
                        Expr::Str(i) => consts
                            .push((Some(self.b.kernel().strings()[*i as usize].clone()), [0.0])),
                        _ => {}
                    }
                }
                if consts.len() < vals.len() {
                    let format = self.string_id(&fmt);
                    return Some(self.op(Expr::Format { format, args: vals }, SlTy::STRING, span));
                }
                let fargs: Vec<crate::format::Arg> = consts
                    .iter()
                    .map(|(s, n)| match s {
                        Some(s) => crate::format::Arg::Str(s),
                        None => crate::format::Arg::Num(n),
                    })
                    .collect();
                let s = crate::format::format(&fmt, &fargs);
                let id = self.string_id(&s);
                Some(self.op(Expr::Str(id), SlTy::STRING, span))
            }
            Special::Match => {
                if args.len() != 2 {
                    self.error(
                        Code::WrongArguments,
                        span,
                        "`match` takes (pattern, subject)",
                    );
                    return None;
                }
                let p = self.expr(&args[0], Some(SlTy::STRING))?;
                let s = self.expr(&args[1], Some(SlTy::STRING))?;
                let (p, s) = (self.str_arg(&p, &args[0])?, self.str_arg(&s, &args[1])?);
                let m = regex_match(&p, &s);
                Some(self.op(Expr::Float(if m { 1.0 } else { 0.0 }), SlTy::FLOAT, span))
            }
            Special::Printf => {
                let Some(first) = args.first() else {
                    self.error(Code::WrongArguments, span, "`printf` needs a format string");
                    return None;
                };
                let f = self.expr(first, Some(SlTy::STRING))?;
                let fmt = self.str_arg(&f, first)?;
                if let Err(e) = crate::format::check(&fmt) {
                    self.error(Code::FormatField, first.span, e);
                    return None;
                }
                let mut hs = Vec::new();
                for a in &args[1..] {
                    let v = self.expr(a, None)?;
                    hs.push(v.h);
                }
                self.push_stmt(Stmt::Printf {
                    format: fmt,
                    args: hs,
                });
                let z = self.push_expr(Expr::Float(0.0), span);
                Some(Val {
                    h: z,
                    ty: SlTy::VOID,
                    arr: None,
                })
            }
            Special::Message => self.message(&name.name, args, span),
            Special::Ambient => {
                if !args.is_empty() {
                    self.error(Code::WrongArguments, span, "`ambient` takes no arguments");
                    return None;
                }
                if let Some(lights) = self.network_lights(true) {
                    let p = self.global_load("P", span)?;
                    let mut sum = self.vconst3([0.0; 3], span);
                    for light in &lights {
                        let (_, cl, _) = self.inline_light(light, p, span);
                        sum = self.push_expr(Expr::Binary(BinaryOp::Add, sum, cl), span);
                    }
                    return Some(self.val(sum, SlTy::COLOR));
                }
                let mut c = [0.0; 3];
                for l in &self.opts.lights {
                    if let super::LightSpec::Ambient { color } = l {
                        for i in 0..3 {
                            c[i] += color[i];
                        }
                    }
                }
                let h = self.vconst3(c, span);
                Some(self.val(h, SlTy::COLOR))
            }
            Special::Fresnel => self.fresnel(args, span),
        }
    }

    /// Message passing: `surface("name", v)`, `displacement(...)`,
    /// `atmosphere(...)` and, in an `illuminance` loop, `lightsource(...)`
    /// read a parameter of another shader of the network (see
    /// `network.rs`): 1 and `v` set when it exists, else 0.
    pub(super) fn message(&mut self, func: &str, args: &'a [ast::Expr], span: Span) -> Option<Val> {
        if args.len() != 2 {
            self.error(
                Code::WrongArguments,
                span,
                format!("`{func}` takes (name, output variable)"),
            );
            return None;
        }
        let n = self.expr(&args[0], None)?;
        let param = self.str_arg(&n, &args[0])?;
        let answer = match func {
            "option" => Some(self.opts.queries.option(&param).cloned()),
            "attribute" => Some(self.opts.queries.attribute(&param).cloned()),
            "rendererinfo" => Some(super::renderer_info(&param)),
            _ => None,
        };
        if let Some(answer) = answer {
            return self.answer_query(answer, &args[1], span);
        }
        let (local, ty, index) = self.lvalue(&args[1])?;
        let elem = ty.elem();
        // (condition, value) pairs; the first true one is taken.
        let mut sources: Vec<(Option<H>, Handle<Local>, SlTy)> = Vec::new();
        if func == "lightsource" {
            if let Some(lv) = self.light_vars.last().cloned() {
                if let Some(counter) = lv.counter {
                    for (k, params) in lv.params.iter().enumerate() {
                        if let Some(&(l, t)) = params.get(&param) {
                            let i = self.push_expr(Expr::Load(counter), span);
                            let kc = self.push_expr(Expr::Int(k as i32), span);
                            let is = self.push_expr(Expr::Binary(BinaryOp::Eq, i, kc), span);
                            sources.push((Some(is), l, t));
                        }
                    }
                }
            }
        } else {
            let kind = match func {
                "surface" => crate::ast::ShaderKind::Surface,
                "displacement" => crate::ast::ShaderKind::Displacement,
                _ => crate::ast::ShaderKind::Volume,
            };
            if kind != self.kind {
                if let Some(&(l, t)) = self.messages.get(&kind).and_then(|m| m.get(&param)) {
                    sources.push((None, l, t));
                }
            }
        }
        // Only values that convert to the variable's type are passed.
        sources.retain(|(_, _, t)| {
            t.array.is_none() && elem.base != Base::String && conversion_cost(*t, elem).is_some()
        });
        if sources.is_empty() {
            return Some(self.op(Expr::Float(0.0), SlTy::FLOAT, span));
        }
        let current = match index {
            Some(i) => self.op(Expr::LoadElem(local, i), elem, span),
            None => self.op(Expr::Load(local), elem, span),
        };
        let mut value = current.h;
        let mut found = self.push_expr(Expr::Bool(false), span);
        for (cond, l, t) in sources.into_iter().rev() {
            let v = self.op(Expr::Load(l), t, span);
            let v = self.coerce(v, elem, span)?;
            match cond {
                Some(c) => {
                    value = self.push_expr(
                        Expr::Select {
                            cond: c,
                            accept: v.h,
                            reject: value,
                        },
                        span,
                    );
                    found = self.push_expr(Expr::Binary(BinaryOp::Or, c, found), span);
                }
                None => {
                    value = v.h;
                    found = self.push_expr(Expr::Bool(true), span);
                }
            }
        }
        self.store_at(local, index, value);
        let one = self.push_expr(Expr::Float(1.0), span);
        let zero = self.push_expr(Expr::Float(0.0), span);
        let r = self.push_expr(
            Expr::Select {
                cond: found,
                accept: one,
                reject: zero,
            },
            span,
        );
        Some(self.val(r, SlTy::FLOAT))
    }

    pub(super) fn str_arg(&mut self, v: &Val, a: &ast::Expr) -> Option<String> {
        if v.ty.base != Base::String {
            self.error(
                Code::NotKnownAtCompileTime,
                a.span,
                format!("expected a string, found {}", v.ty),
            );
            return None;
        }
        match self.str_const(v.h) {
            Some(s) => Some(s),
            None => {
                self.error(
                    Code::NotKnownAtCompileTime,
                    a.span,
                    "this string is chosen at run time, but this use needs its value as the shader compiles",
                )
                .add_note("note: a string chosen at run time (assigned under a condition or in a loop) can be compared, chosen with `?:`, passed to functions, joined by `concat` and `format`, and name a coordinate system or a texture; format strings and the names queries take need strings known when the shader compiles");
                None
            }
        }
    }

    /// The evaluation `--noise auto` chooses for a call (see
    /// [`crate::noise::auto`]); a note says why when explaining.
    pub(super) fn auto_noise(
        &mut self,
        base: &Spec,
        dim: usize,
        scope: crate::noise::auto::Scope,
        span: Span,
    ) -> Option<Spec> {
        use crate::noise::auto;
        // The table is parsed once per compilation, at the first `auto`.
        let opts = self.opts;
        let table = self.auto_table.get_or_init(|| {
            auto::parse_table(opts.noise_table.as_deref().unwrap_or(auto::DEFAULT_TABLE))
        });
        let chosen = match table {
            Ok(t) => auto::choose(base, dim, self.opts.tolerance, scope, t),
            Err(e) => Err(e.clone()),
        };
        match chosen {
            Ok(c) => {
                if self.opts.explain_noise {
                    self.diags.push(Diagnostic::note(
                        Code::NoiseChoice,
                        span,
                        format!(
                            "noise: `{}` chosen: {}",
                            c.method.replace(';', ","),
                            c.reason
                        ),
                    ));
                }
                Some(c.spec)
            }
            Err(m) => {
                self.error(
                    Code::UnknownOption,
                    span,
                    format!("cannot choose a noise method: {m}"),
                );
                None
            }
        }
    }

    /// `noise`, `snoise`, `pnoise`, `cellnoise`: domain float, (float,
    /// float), point or (point, float); result float or triple by context;
    /// an optional leading method name (`noise("perlin02", P)`).
    pub(super) fn noise(
        &mut self,
        kind: NoiseKind,
        name: &ast::Ident,
        args: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        let mut method_text = self.opts.noise_method.clone();
        let mut method_span = span;
        let mut args = args;
        if let Some(ast::Expr {
            kind: ExprKind::Str(m),
            span: mspan,
            ..
        }) = args.first()
        {
            if kind == NoiseKind::Cell {
                self.error(
                    Code::WrongArguments,
                    *mspan,
                    "`cellnoise` takes no method name",
                );
                return None;
            }
            method_text = m.clone();
            method_span = *mspan;
            args = &args[1..];
        }
        let auto = crate::noise::auto::request(&method_text);
        if let Some((base, _)) = &auto {
            method_text = base.clone();
        }
        let mut spec = match Spec::parse(&method_text) {
            Ok(s) => s,
            Err(msg) => {
                let (head, help) = match msg.split_once("; ") {
                    Some((h, rest)) => (h.to_string(), format!("help: {rest}")),
                    None => (msg.clone(), String::new()),
                };
                let d = self.error(Code::UnknownOption, method_span, head);
                d.set_label("not a noise method");
                if !help.is_empty() {
                    d.add_note(help);
                }
                return None;
            }
        };
        let mut vals = Vec::new();
        for a in args {
            vals.push(self.expr(a, None));
        }
        let vals: Option<Vec<Val>> = vals.into_iter().collect();
        let vals = vals?;
        let shape: Vec<SlTy> = vals.iter().map(|v| v.ty).collect();
        let periodic = kind == NoiseKind::Pnoise;
        let n = if periodic {
            shape.len() / 2
        } else {
            shape.len()
        };
        let domain = &vals[..n.min(vals.len())];
        let dim = match domain.iter().map(|v| v.ty).collect::<Vec<_>>().as_slice() {
            [a] if a.is_float() => 1,
            [a, b] if a.is_float() && b.is_float() => 2,
            [a] if a.is_geometric() => 3,
            [a, b] if a.is_geometric() && b.is_float() => 4,
            _ => 0,
        };
        let periods_ok = !periodic
            || (shape.len() == 2 * n
                && (0..n).all(|i| {
                    shape[n + i] == shape[i]
                        || (shape[i].is_geometric() && shape[n + i].is_geometric())
                }));
        if dim == 0 || !periods_ok {
            let got: Vec<String> = shape.iter().map(|t| t.to_string()).collect();
            let forms = if periodic {
                "(float, float), (float, float, float, float), (point, point), (point, float, point, float)"
            } else {
                "(float), (float, float), (point), (point, float)"
            };
            self.error(
                Code::NoMatchingForm,
                span,
                format!("no form of `{}` takes ({})", name.name, got.join(", ")),
            )
            .set_label("wrong arguments")
            .notes
            .push(format!("forms: {}{forms}", name.name));
            return None;
        }
        let ty = match want {
            Some(w) if w.is_triple() => w,
            _ => SlTy::FLOAT,
        };
        // The domain and periods as floats.
        let flat = |this: &mut Self, vs: &[Val]| -> Vec<H> {
            let mut out = Vec::new();
            for v in vs {
                if v.ty.is_float() {
                    out.push(v.h);
                } else {
                    for c in 0..3 {
                        out.push(this.push_expr(Expr::Extract(v.h, c), span));
                    }
                }
            }
            out
        };
        let domain = flat(self, &vals[..n]);
        let periods = if periodic {
            flat(self, &vals[n..])
        } else {
            Vec::new()
        };
        if let Some((_, scope)) = auto {
            spec = self.auto_noise(&spec, dim as usize, scope, method_span)?;
        }
        let func = expand::function(&mut self.b, &spec, kind, dim as usize);
        let helper = &self.b.kernel().functions()[func as usize].name;
        if !self.noise_uses.iter().any(|n| n.helper == *helper) {
            self.noise_uses.push(super::NoiseUse {
                helper: helper.clone(),
                method: spec.to_string(),
                kind,
                dim: dim as usize,
            });
        }
        let mut channels = Vec::new();
        for c in 0..ty.ir().width() {
            let mut args: Vec<H> = domain
                .iter()
                .enumerate()
                .map(|(j, x)| {
                    let off = expand::CHANNEL_OFFSETS[c][j];
                    if off == 0.0 {
                        *x
                    } else {
                        let o = self.fconst(off, span);
                        self.push_expr(Expr::Binary(BinaryOp::Add, *x, o), span)
                    }
                })
                .collect();
            args.extend(periods.iter().copied());
            channels.push(self.push_expr(Expr::Call(func, args), span));
        }
        if channels.len() == 1 {
            return Some(self.val(channels[0], ty));
        }
        Some(self.op(Expr::Compose(channels), ty, span))
    }

    /// `spline([basis,] t, v0, v1, ..., vn)` or `spline([basis,] t, array)`.
    pub(super) fn spline(
        &mut self,
        args: &'a [ast::Expr],
        want: Option<SlTy>,
        span: Span,
    ) -> Option<Val> {
        let mut args = args;
        let mut basis = "catmull-rom".to_string();
        if let Some(ast::Expr {
            kind: ExprKind::Str(b),
            span: bspan,
            ..
        }) = args.first()
        {
            basis = b.clone();
            if !SPLINE_BASES.iter().any(|(n, _, _)| *n == basis) {
                let names: Vec<&str> = SPLINE_BASES.iter().map(|b| b.0).collect();
                self.error(
                    Code::UnknownOption,
                    *bspan,
                    format!("unknown spline basis \"{basis}\""),
                )
                .notes
                .push(format!("help: valid bases are {}", names.join(", ")));
                return None;
            }
            args = &args[1..];
        }
        if args.len() < 2 {
            self.error(
                Code::WrongArguments,
                span,
                "`spline` needs a parameter and at least 4 knots (or an array)",
            );
            return None;
        }
        let t = self.expr_as(&args[0], SlTy::FLOAT)?;
        // The knots, in an array local.
        let (arr, elem, n) = if args.len() == 2 {
            let a = self.expr(&args[1], want)?;
            match (a.arr, a.ty.array) {
                (Some(l), Some(n)) => (l, a.ty.elem(), n),
                _ => {
                    self.error(
                        Code::WrongArguments,
                        args[1].span,
                        "`spline` with one knot argument needs an array",
                    );
                    return None;
                }
            }
        } else {
            let mut knots = Vec::new();
            for a in &args[1..] {
                knots.push(self.expr(a, want)?);
            }
            let elem = knots
                .iter()
                .map(|k| k.ty)
                .find(|t| !t.is_float())
                .or(want.filter(|w| w.is_triple()))
                .unwrap_or(SlTy::FLOAT);
            let local = self.new_local("salt_knots", elem.ir(), Some(knots.len() as u32), span);
            for (i, k) in knots.iter().enumerate() {
                let kv = self.coerce(*k, elem, args[i + 1].span)?;
                let idx = self.push_expr(Expr::Int(i as i32), span);
                self.push_stmt(Stmt::StoreElem {
                    local,
                    index: idx,
                    value: kv.h,
                });
            }
            (local, elem, knots.len() as u32)
        };
        let index = SPLINE_BASES
            .iter()
            .position(|(b, _, _)| *b == basis)
            .expect("validated");
        if basis == "linear" {
            let h = self.b.linear_spline(arr, n, t.h, span);
            return Some(self.val(h, elem));
        }
        let step = SPLINE_BASES[index].1;
        if n < 4 || (n - 4) % step != 0 {
            self.error(
                Code::WrongArguments,
                span,
                format!("a {basis} spline needs 4 + {step}k knots, not {n}"),
            );
            return None;
        }
        let h = self.b.spline(index, arr, n, t.h, span);
        Some(self.val(h, elem))
    }

    /// `fresnel(I, N, eta, Kr, Kt [, R, T])`: Schlick-free exact dielectric
    /// Fresnel terms written to the output arguments.
    pub(super) fn fresnel(&mut self, args: &'a [ast::Expr], span: Span) -> Option<Val> {
        if args.len() != 5 && args.len() != 7 {
            self.error(
                Code::WrongArguments,
                span,
                "`fresnel` takes (I, N, eta, Kr, Kt) or (I, N, eta, Kr, Kt, R, T)",
            );
            return None;
        }
        let i = self.expr_as(&args[0], SlTy::VECTOR)?;
        let n = self.expr_as(&args[1], SlTy::NORMAL)?;
        let eta = self.expr_as(&args[2], SlTy::FLOAT)?;
        // c = |I.N| / |I|; g^2 = 1/eta^2 - 1 + c^2;
        // Kr = 0.5 ((g-c)/(g+c))^2 (1 + ((c(g+c)-1)/(c(g-c)+1))^2), 1 if g^2 < 0
        let il = self.b.normalize(i.h, span);
        let nl = self.b.normalize(n.h, span);
        let d = self.push_expr(Expr::Math(MathFn::Dot, vec![il, nl]), span);
        let c = self.push_expr(Expr::Math(MathFn::Abs, vec![d]), span);
        let one = self.fconst(1.0, span);
        let e2 = self.push_expr(Expr::Binary(BinaryOp::Mul, eta.h, eta.h), span);
        let inv = self.push_expr(Expr::Binary(BinaryOp::Div, one, e2), span);
        let c2 = self.push_expr(Expr::Binary(BinaryOp::Mul, c, c), span);
        let g2a = self.push_expr(Expr::Binary(BinaryOp::Sub, inv, one), span);
        let g2 = self.push_expr(Expr::Binary(BinaryOp::Add, g2a, c2), span);
        let z = self.fconst(0.0, span);
        let g2c = self.push_expr(Expr::Math(MathFn::Max, vec![g2, z]), span);
        let g = self.push_expr(Expr::Math(MathFn::Sqrt, vec![g2c]), span);
        let gmc = self.push_expr(Expr::Binary(BinaryOp::Sub, g, c), span);
        let gpc = self.push_expr(Expr::Binary(BinaryOp::Add, g, c), span);
        let r1 = self.push_expr(Expr::Binary(BinaryOp::Div, gmc, gpc), span);
        let r1s = self.push_expr(Expr::Binary(BinaryOp::Mul, r1, r1), span);
        let a = self.push_expr(Expr::Binary(BinaryOp::Mul, c, gpc), span);
        let a = self.push_expr(Expr::Binary(BinaryOp::Sub, a, one), span);
        let b = self.push_expr(Expr::Binary(BinaryOp::Mul, c, gmc), span);
        let b = self.push_expr(Expr::Binary(BinaryOp::Add, b, one), span);
        let r2 = self.push_expr(Expr::Binary(BinaryOp::Div, a, b), span);
        let r2s = self.push_expr(Expr::Binary(BinaryOp::Mul, r2, r2), span);
        let t = self.push_expr(Expr::Binary(BinaryOp::Add, one, r2s), span);
        let half = self.fconst(0.5, span);
        let kr = self.push_expr(Expr::Binary(BinaryOp::Mul, r1s, t), span);
        let kr = self.push_expr(Expr::Binary(BinaryOp::Mul, kr, half), span);
        let tir = self.push_expr(Expr::Binary(BinaryOp::Lt, g2, z), span);
        let kr = self.push_expr(
            Expr::Select {
                cond: tir,
                accept: one,
                reject: kr,
            },
            span,
        );
        let kr = self.b.clamp(kr, z, one, span);
        let kt = self.push_expr(Expr::Binary(BinaryOp::Sub, one, kr), span);
        let (krl, _, kri) = self.lvalue(&args[3])?;
        self.store_maybe_elem(krl, kri, kr);
        let (ktl, _, kti) = self.lvalue(&args[4])?;
        self.store_maybe_elem(ktl, kti, kt);
        if args.len() == 7 {
            let rv = self.reflect_vals(i.h, nl, span);
            let (rl, _, ri) = self.lvalue(&args[5])?;
            self.store_maybe_elem(rl, ri, rv);
            let tv = self.refract(il, nl, eta.h, span);
            let (tl, _, ti) = self.lvalue(&args[6])?;
            self.store_maybe_elem(tl, ti, tv.h);
        }
        let zz = self.push_expr(Expr::Float(0.0), span);
        Some(Val {
            h: zz,
            ty: SlTy::VOID,
            arr: None,
        })
    }
}

/// `match(pattern, subject)`: a regular expression search supporting
/// literals, `.`, `*`, `+`, `?`, `^` and `$` (what shaders use it for).
pub fn regex_match(pattern: &str, subject: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let s: Vec<char> = subject.chars().collect();
    fn here(p: &[char], s: &[char]) -> bool {
        if p.is_empty() {
            return true;
        }
        if p[0] == '$' && p.len() == 1 {
            return s.is_empty();
        }
        if p.len() >= 2 && matches!(p[1], '*' | '+' | '?') {
            let min = if p[1] == '+' { 1 } else { 0 };
            let max = if p[1] == '?' { 1 } else { usize::MAX };
            let mut n = 0;
            while n < s.len() && n < max && (p[0] == '.' || p[0] == s[n]) {
                n += 1;
            }
            loop {
                if n >= min && here(&p[2..], &s[n..]) {
                    return true;
                }
                if n == 0 || n <= min {
                    return false;
                }
                n -= 1;
            }
        }
        !s.is_empty() && (p[0] == '.' || p[0] == s[0]) && here(&p[1..], &s[1..])
    }
    if p.first() == Some(&'^') {
        return here(&p[1..], &s);
    }
    (0..=s.len()).any(|i| here(&p, &s[i..]))
}
