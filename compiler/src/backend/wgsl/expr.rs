//! Each IR operation in naga's terms. IR operations are primitives
//! (`ir::library` writes everything else in them), so each maps onto a
//! WGSL built-in or a short sequence with the IR's exact semantics
//! (integer division by 0, Euclidean `mod`, logical shifts, clamped
//! texel coordinates).

use super::function::{Field, FnBuilder, Source};
use super::module::ModuleBuilder;
use super::GpuError;
use crate::ir::{self, BinaryOp, Expr, MathFn, Ty, UnaryOp};
use naga::{
    BinaryOperator as NB, Expression as E, Handle, Literal, MathFunction as MF, RelationalFunction,
    SampleLevel, ScalarKind, Statement, UnaryOperator as NU,
};

impl FnBuilder<'_> {
    /// A `mat4x4<f32>` of four `vec4<f32>` columns.
    fn matrix_of_columns(&mut self, mb: &mut ModuleBuilder, columns: Vec<Handle<E>>) -> Handle<E> {
        let mt = mb.ty(Ty::Mat4);
        self.add(E::Compose {
            ty: mt,
            components: columns,
        })
    }

    pub(super) fn expr(&mut self, mb: &mut ModuleBuilder, i: usize) -> Result<Handle<E>, GpuError> {
        let h = ir::Handle::<ir::Expression>::new(i);
        let e = &self.k.exprs()[h];
        let ty = e.ty;
        Ok(match &e.expr {
            Expr::Float(v) if (*v as f32).is_finite() => self.lit_f(*v as f32),
            Expr::Float(v) => {
                // Infinity or NaN in f32: its bits from a table, bitcast.
                let (g, i) = mb.nonfinite((*v as f32).to_bits());
                let table = self.add(E::GlobalVariable(g));
                let ix = self.lit_u(i as u32);
                let slot = self.add(E::Access {
                    base: table,
                    index: ix,
                });
                let bits = self.add(E::Load { pointer: slot });
                self.add(E::As {
                    expr: bits,
                    kind: ScalarKind::Float,
                    convert: None,
                })
            }
            Expr::Int(v) => self.lit_i(*v),
            Expr::Bool(v) => self.add(E::Literal(Literal::Bool(*v))),
            Expr::Str(v) => self.lit_i(*v as i32),
            Expr::Compose(cs) => {
                let comps: Vec<Handle<E>> = cs.iter().map(|c| self.value(*c)).collect();
                if ty == Ty::Mat4 {
                    let v4 = mb.vec4();
                    let cols: Vec<Handle<E>> = comps
                        .chunks(4)
                        .map(|r| {
                            self.add(E::Compose {
                                ty: v4,
                                components: r.to_vec(),
                            })
                        })
                        .collect();
                    self.matrix_of_columns(mb, cols)
                } else {
                    let t = mb.ty(ty);
                    self.add(E::Compose {
                        ty: t,
                        components: comps,
                    })
                }
            }
            Expr::Splat(a, _) => {
                let v = self.value(*a);
                if ty == Ty::Mat4 {
                    let z = self.lit_f(0.0);
                    let v4 = mb.vec4();
                    let cols: Vec<Handle<E>> = (0..4)
                        .map(|c| {
                            let comps = (0..4).map(|r| if r == c { v } else { z }).collect();
                            self.add(E::Compose {
                                ty: v4,
                                components: comps,
                            })
                        })
                        .collect();
                    let mt = mb.ty(Ty::Mat4);
                    self.add(E::Compose {
                        ty: mt,
                        components: cols,
                    })
                } else {
                    self.splat3(v)
                }
            }
            Expr::Extract(a, c) => {
                let v = self.value(*a);
                if self.ty_of(*a) == Ty::Mat4 {
                    let col = self.add(E::AccessIndex {
                        base: v,
                        index: *c as u32 / 4,
                    });
                    self.add(E::AccessIndex {
                        base: col,
                        index: *c as u32 % 4,
                    })
                } else {
                    self.add(E::AccessIndex {
                        base: v,
                        index: *c as u32,
                    })
                }
            }
            Expr::Input(idx) => match &self.src {
                Source::Arguments => self.add(E::FunctionArgument(*idx)),
                Source::Fields { fields, .. } => match fields[*idx as usize] {
                    Field::Input(index) => {
                        let g = self.add(E::FunctionArgument(0));
                        self.add(E::AccessIndex { base: g, index })
                    }
                    Field::Param(index) => {
                        let params = mb.globals.params.expect("declared with SaltParams");
                        let params = self.add(E::GlobalVariable(params));
                        let field = self.add(E::AccessIndex {
                            base: params,
                            index,
                        });
                        self.add(E::Load { pointer: field })
                    }
                },
                Source::Buffers(layout) => {
                    let (uniform, base) = layout.inputs[*idx as usize];
                    if uniform {
                        let buf =
                            self.add(E::GlobalVariable(mb.globals.uniforms.expect("declared")));
                        let v4 = mb.vec4();
                        let mut cols = Vec::new();
                        for r in 0..4 {
                            let mut comps = Vec::new();
                            for c in 0..4 {
                                let ix = self.lit_u(base + 4 * r + c);
                                let slot = self.add(E::Access {
                                    base: buf,
                                    index: ix,
                                });
                                comps.push(self.add(E::Load { pointer: slot }));
                            }
                            cols.push(self.add(E::Compose {
                                ty: v4,
                                components: comps,
                            }));
                        }
                        let mt = mb.ty(Ty::Mat4);
                        self.add(E::Compose {
                            ty: mt,
                            components: cols,
                        })
                    } else {
                        let mut comps = Vec::new();
                        for c in 0..ty.width() as u32 {
                            let ix = self.soa_index(mb, base + c);
                            let buf =
                                self.add(E::GlobalVariable(mb.globals.inputs.expect("declared")));
                            let slot = self.add(E::Access {
                                base: buf,
                                index: ix,
                            });
                            comps.push(self.add(E::Load { pointer: slot }));
                        }
                        match (comps.len(), ty) {
                            // The buffer holds f32: an id (a string
                            // parameter's) is a small integer in it.
                            (1, Ty::Int | Ty::Str) => self.add(E::As {
                                expr: comps[0],
                                kind: naga::ScalarKind::Sint,
                                convert: Some(4),
                            }),
                            (1, _) => comps[0],
                            _ => {
                                let t = mb.ty(ty);
                                self.add(E::Compose {
                                    ty: t,
                                    components: comps,
                                })
                            }
                        }
                    }
                }
            },
            Expr::Load(l) => {
                let p = self.add(E::LocalVariable(self.locals[&l.index()]));
                self.add(E::Load { pointer: p })
            }
            Expr::LoadElem(l, idx) => {
                let p = self.add(E::LocalVariable(self.locals[&l.index()]));
                let len = self.k.locals()[*l].len.unwrap_or(1) as i32;
                let i = self.clamp_index(self.value(*idx), len);
                let a = self.add(E::Access { base: p, index: i });
                self.add(E::Load { pointer: a })
            }
            Expr::Unary(op, a) => {
                let v = self.value(*a);
                let op = match op {
                    UnaryOp::Neg => NU::Negate,
                    UnaryOp::Not => NU::LogicalNot,
                };
                self.add(E::Unary { op, expr: v })
            }
            Expr::Binary(op, a, b) => self.binary(*op, *a, *b, ty),
            Expr::Select {
                cond,
                accept,
                reject,
            } => {
                let c = self.value(*cond);
                let (a, r) = (self.value(*accept), self.value(*reject));
                if ty == Ty::Mat4 {
                    // WGSL's select takes no matrices: column by column.
                    let cols: Vec<Handle<E>> = (0..4)
                        .map(|i| {
                            let ca = self.add(E::AccessIndex { base: a, index: i });
                            let cr = self.add(E::AccessIndex { base: r, index: i });
                            self.select(c, ca, cr)
                        })
                        .collect();
                    self.matrix_of_columns(mb, cols)
                } else {
                    self.select(c, a, r)
                }
            }
            Expr::Math(f, args) => self.math(*f, args),
            Expr::Convert(a, _) => {
                let v = self.value(*a);
                let kind = match ty {
                    Ty::Int => ScalarKind::Sint,
                    Ty::Float => ScalarKind::Float,
                    Ty::Bool | Ty::Vec3 | Ty::Mat4 | Ty::Str => {
                        unreachable!("the validator admits conversions to Int and Float only")
                    }
                };
                self.add(E::As {
                    expr: v,
                    kind,
                    convert: Some(4),
                })
            }
            Expr::Call(f, args) => {
                let fh = self.functions[*f as usize];
                let args: Vec<Handle<E>> = args.iter().map(|a| self.value(*a)).collect();
                self.flush();
                let r = self.add(E::CallResult(fh));
                self.push(Statement::Call {
                    function: fh,
                    arguments: args,
                    result: Some(r),
                });
                r
            }
            Expr::Table(t, idx) => {
                let table = &self.k.tables()[*t as usize];
                let len = table.data.len();
                let i = self.value(*idx);
                let i = if len.is_power_of_two() {
                    let m = self.lit_i(len as i32 - 1);
                    self.bin(NB::And, i, m)
                } else {
                    self.euclid_mod_const(i, len as i32)
                };
                let Some((g, offset)) = mb.table_in_buffer(&table.name) else {
                    // A private array: table[wrap(idx)].
                    let (g, _) = mb.table(table);
                    let gp = self.add(E::GlobalVariable(g));
                    let a = self.add(E::Access { base: gp, index: i });
                    return Ok(self.add(E::Load { pointer: a }));
                };
                // The tables buffer: tables[offset + wrap(idx)], bitcast
                // from the u32 pattern.
                let i = if offset == 0 {
                    i
                } else {
                    let o = self.lit_i(offset as i32);
                    self.bin(NB::Add, i, o)
                };
                let i = self.add(E::As {
                    expr: i,
                    kind: ScalarKind::Uint,
                    convert: None,
                });
                let gp = self.add(E::GlobalVariable(g));
                let a = self.add(E::Access { base: gp, index: i });
                let bits = self.add(E::Load { pointer: a });
                self.add(E::As {
                    expr: bits,
                    kind: if table.ty == Ty::Int {
                        ScalarKind::Sint
                    } else {
                        ScalarKind::Float
                    },
                    convert: None,
                })
            }
            Expr::NoiseTexel { texture, x, y } => {
                let (tex, _, size) = mb.globals.textures[*texture as usize];
                let xs = self.euclid_mod_const(self.value(*x), size as i32);
                let ys = self.euclid_mod_const(self.value(*y), size as i32);
                let iv2 = mb.ivec2();
                let coord = self.add(E::Compose {
                    ty: iv2,
                    components: vec![xs, ys],
                });
                let img = self.add(E::GlobalVariable(tex));
                let level = self.lit_i(0);
                let t = self.add(E::ImageLoad {
                    image: img,
                    coordinate: coord,
                    array_index: None,
                    sample: None,
                    level: Some(level),
                });
                self.xyz(t)
            }
            Expr::NoiseSample { texture, x, y } => {
                let (tex, samp, size) = mb.globals.textures[*texture as usize];
                let samp = samp.expect("declared where the kernel samples");
                // Texel i's centre is at (i + 0.5) / size in texture coordinates.
                let half = self.lit_f(0.5);
                let sz = self.lit_f(size as f32);
                let xv = self.value(*x);
                let yv = self.value(*y);
                let xh = self.bin(NB::Add, xv, half);
                let yh = self.bin(NB::Add, yv, half);
                let u = self.bin(NB::Divide, xh, sz);
                let v = self.bin(NB::Divide, yh, sz);
                let v2 = mb.vec2();
                let coord = self.add(E::Compose {
                    ty: v2,
                    components: vec![u, v],
                });
                let img = self.add(E::GlobalVariable(tex));
                let s = self.add(E::GlobalVariable(samp));
                let t = self.add(E::ImageSample {
                    image: img,
                    sampler: s,
                    gather: None,
                    coordinate: coord,
                    array_index: None,
                    offset: None,
                    level: SampleLevel::Zero,
                    depth_ref: None,
                    clamp_to_edge: false,
                });
                self.xyz(t)
            }
            Expr::PointId => {
                let id = match &self.src {
                    Source::Fields { fields, .. } => {
                        // `SaltInputs.point_id`, after the inputs read from it.
                        let index = fields
                            .iter()
                            .filter(|f| matches!(f, Field::Input(_)))
                            .count() as u32;
                        let g = self.add(E::FunctionArgument(0));
                        self.add(E::AccessIndex { base: g, index })
                    }
                    Source::Arguments | Source::Buffers(_) => {
                        let ids =
                            self.add(E::GlobalVariable(mb.globals.point_ids.expect("declared")));
                        let p = self.load_point();
                        let slot = self.add(E::Access {
                            base: ids,
                            index: p,
                        });
                        self.add(E::Load { pointer: slot })
                    }
                };
                self.add(E::As {
                    expr: id,
                    kind: ScalarKind::Sint,
                    convert: None,
                })
            }
            Expr::Format { .. } => {
                return Err(GpuError::UnsupportedAt {
                    what: "building a string as the shader runs (`format` or `concat` of a string chosen at run time; the interpreter and the CPU backend do)".into(),
                    span: self.k.exprs().span(h),
                })
            }
            Expr::ImageSize { file, axis } => {
                let img = self.add(E::GlobalVariable(mb.image(*file)));
                let level = self.lit_i(0);
                let dims = self.add(E::ImageQuery {
                    image: img,
                    query: naga::ImageQuery::Size { level: Some(level) },
                });
                let n = self.add(E::AccessIndex {
                    base: dims,
                    index: *axis as u32,
                });
                let n = self.add(E::As {
                    expr: n,
                    kind: ScalarKind::Sint,
                    convert: Some(4),
                });
                // At least 1, as the IR defines `ImageSize`.
                let one = self.lit_i(1);
                self.math2(MF::Max, n, one)
            }
            Expr::ImageTexel {
                file,
                channels,
                channel,
                x,
                y,
            } => {
                let (c, x, y) = (self.value(*channel), self.value(*x), self.value(*y));
                self.image_texel(mb, *file, *channels, c, x, y)
            }
            Expr::SceneWords { at, width } => {
                let at = self.value(*at);
                self.scene_words(mb, at, *width)
            }
            Expr::Deriv { .. } => {
                return Err(GpuError::Unsupported(
                    "an undifferentiated `Deriv` (ir::deriv::differentiate removes them)".into(),
                ))
            }
        })
    }

    /// Euclidean `x mod m` for a positive constant m.
    pub(super) fn euclid_mod_const(&mut self, x: Handle<E>, m: i32) -> Handle<E> {
        let mm = self.lit_i(m);
        let r = self.bin(NB::Modulo, x, mm);
        let z = self.lit_i(0);
        let neg = self.bin(NB::Less, r, z);
        let rp = self.bin(NB::Add, r, mm);
        self.select(neg, rp, r)
    }

    pub(super) fn binary(
        &mut self,
        op: BinaryOp,
        a: ir::Handle<ir::Expression>,
        b: ir::Handle<ir::Expression>,
        ty: Ty,
    ) -> Handle<E> {
        let (ta, tb) = (self.ty_of(a), self.ty_of(b));
        let (x, y) = (self.value(a), self.value(b));
        if ta == Ty::Int {
            return match op {
                BinaryOp::Add => self.bin(NB::Add, x, y),
                BinaryOp::Sub => self.bin(NB::Subtract, x, y),
                BinaryOp::Mul => self.bin(NB::Multiply, x, y),
                BinaryOp::Div => {
                    // x / 0 = 0, as the IR defines integer division.
                    let z = self.lit_i(0);
                    let one = self.lit_i(1);
                    let is0 = self.bin(NB::Equal, y, z);
                    let safe = self.select(is0, one, y);
                    let q = self.bin(NB::Divide, x, safe);
                    self.select(is0, z, q)
                }
                BinaryOp::Mod => {
                    // Euclidean: r = x % |y| adjusted into [0, |y|); y = 0 gives 0.
                    let z = self.lit_i(0);
                    let one = self.lit_i(1);
                    let ay = self.math1(MF::Abs, y);
                    let is0 = self.bin(NB::Equal, ay, z);
                    let safe = self.select(is0, one, ay);
                    let r = self.bin(NB::Modulo, x, safe);
                    let neg = self.bin(NB::Less, r, z);
                    let rp = self.bin(NB::Add, r, safe);
                    let r = self.select(neg, rp, r);
                    self.select(is0, z, r)
                }
                BinaryOp::BitAnd => self.bin(NB::And, x, y),
                BinaryOp::BitXor => self.bin(NB::ExclusiveOr, x, y),
                BinaryOp::Shr | BinaryOp::Shl => {
                    // A logical shift of the 32-bit pattern by (y mod 32):
                    // a constant amount is written reduced.
                    let ux = self.add(E::As {
                        expr: x,
                        kind: ScalarKind::Uint,
                        convert: None,
                    });
                    let uy = match self.k.exprs()[b].expr {
                        Expr::Int(amount) => self.lit_u(amount as u32 & 31),
                        _ => {
                            let uy = self.add(E::As {
                                expr: y,
                                kind: ScalarKind::Uint,
                                convert: None,
                            });
                            let m = self.lit_u(31);
                            self.bin(NB::And, uy, m)
                        }
                    };
                    let s = self.bin(
                        if op == BinaryOp::Shr {
                            NB::ShiftRight
                        } else {
                            NB::ShiftLeft
                        },
                        ux,
                        uy,
                    );
                    self.add(E::As {
                        expr: s,
                        kind: ScalarKind::Sint,
                        convert: None,
                    })
                }
                BinaryOp::Eq => self.bin(NB::Equal, x, y),
                BinaryOp::Ne => self.bin(NB::NotEqual, x, y),
                BinaryOp::Lt => self.bin(NB::Less, x, y),
                BinaryOp::Le => self.bin(NB::LessEqual, x, y),
                BinaryOp::Gt => self.bin(NB::Greater, x, y),
                BinaryOp::Ge => self.bin(NB::GreaterEqual, x, y),
                BinaryOp::And => self.bin(NB::LogicalAnd, x, y),
                BinaryOp::Or => self.bin(NB::LogicalOr, x, y),
                BinaryOp::FlipSign => unreachable!("the validator types FlipSign's x as Float"),
            };
        }
        match op {
            BinaryOp::Add | BinaryOp::Sub => {
                let x = self.match_width(x, ta, ty);
                let y = self.match_width(y, tb, ty);
                self.bin(
                    if op == BinaryOp::Add {
                        NB::Add
                    } else {
                        NB::Subtract
                    },
                    x,
                    y,
                )
            }
            // WGSL multiplies vectors (and matrices) by scalars natively.
            BinaryOp::Mul => self.bin(NB::Multiply, x, y),
            BinaryOp::Div => {
                // naga divides vectors by vectors only.
                let x = self.match_width(x, ta, ty);
                let y = self.match_width(y, tb, ty);
                self.bin(NB::Divide, x, y)
            }
            BinaryOp::Mod => {
                // a - b * floor(a / b)
                let x = self.match_width(x, ta, ty);
                let y = self.match_width(y, tb, ty);
                let q = self.bin(NB::Divide, x, y);
                let f = self.math1(MF::Floor, q);
                let p = self.bin(NB::Multiply, y, f);
                self.bin(NB::Subtract, x, p)
            }
            BinaryOp::Eq | BinaryOp::Ne if ta == Ty::Vec3 => {
                let c = self.bin(
                    if op == BinaryOp::Eq {
                        NB::Equal
                    } else {
                        NB::NotEqual
                    },
                    x,
                    y,
                );
                let fun = if op == BinaryOp::Eq {
                    RelationalFunction::All
                } else {
                    RelationalFunction::Any
                };
                self.add(E::Relational { fun, argument: c })
            }
            BinaryOp::Eq => self.bin(NB::Equal, x, y),
            BinaryOp::Ne => self.bin(NB::NotEqual, x, y),
            BinaryOp::Lt => self.bin(NB::Less, x, y),
            BinaryOp::Le => self.bin(NB::LessEqual, x, y),
            BinaryOp::Gt => self.bin(NB::Greater, x, y),
            BinaryOp::Ge => self.bin(NB::GreaterEqual, x, y),
            BinaryOp::And => self.bin(NB::LogicalAnd, x, y),
            BinaryOp::Or => self.bin(NB::LogicalOr, x, y),
            BinaryOp::FlipSign => {
                // bitcast<f32>(bitcast<u32>(x) ^ (bitcast<u32>(s) & 0x80000000u))
                let bits = |e: &mut Self, expr, kind| {
                    e.add(E::As {
                        expr,
                        kind,
                        convert: None,
                    })
                };
                let ux = bits(self, x, ScalarKind::Uint);
                let us = bits(self, y, ScalarKind::Uint);
                let sign = self.lit_u(0x8000_0000);
                let s = self.bin(NB::And, us, sign);
                let flipped = self.bin(NB::ExclusiveOr, ux, s);
                bits(self, flipped, ScalarKind::Float)
            }
            BinaryOp::BitAnd | BinaryOp::BitXor | BinaryOp::Shr | BinaryOp::Shl => {
                unreachable!("the validator admits bit operations on Int only")
            }
        }
    }

    pub(super) fn math(&mut self, f: MathFn, args: &[ir::Handle<ir::Expression>]) -> Handle<E> {
        let v: Vec<Handle<E>> = args.iter().map(|a| self.value(*a)).collect();
        let fun = match f {
            MathFn::Sin => MF::Sin,
            MathFn::Cos => MF::Cos,
            MathFn::Tan => MF::Tan,
            MathFn::Asin => MF::Asin,
            MathFn::Acos => MF::Acos,
            MathFn::Atan => MF::Atan,
            MathFn::Atan2 => MF::Atan2,
            MathFn::Pow => MF::Pow,
            MathFn::Exp => MF::Exp,
            MathFn::Log => MF::Log,
            MathFn::Sqrt => MF::Sqrt,
            MathFn::Abs => MF::Abs,
            MathFn::Floor => MF::Floor,
            MathFn::Ceil => MF::Ceil,
            MathFn::Trunc => MF::Trunc,
            MathFn::Min => MF::Min,
            MathFn::Max => MF::Max,
            MathFn::Dot => MF::Dot,
            MathFn::Cross => MF::Cross,
            MathFn::Length => MF::Length,
            MathFn::Fma => MF::Fma,
        };
        self.add(E::Math {
            fun,
            arg: v[0],
            arg1: v.get(1).copied(),
            arg2: v.get(2).copied(),
            arg3: None,
        })
    }

    /// Texel (x, y) of image `file`, coordinates clamped to the image,
    /// One float as itself, three as a `vec3`.
    fn float_or_vec3(&mut self, mb: &mut ModuleBuilder, comps: Vec<Handle<E>>) -> Handle<E> {
        if comps.len() == 1 {
            comps[0]
        } else {
            let t3 = mb.ty(Ty::Vec3);
            self.add(E::Compose {
                ty: t3,
                components: comps,
            })
        }
    }

    /// Words `at .. at + width` of `salt_rays`, 0 outside it (a float, or
    /// a `vec3` of three).
    fn scene_words(&mut self, mb: &mut ModuleBuilder, at: Handle<E>, width: u8) -> Handle<E> {
        let g = mb.globals.rays.expect("Layout::of binds the ray scene");
        let gp = self.add(E::GlobalVariable(g));
        let len = self.add(E::ArrayLength(gp));
        let comps: Vec<Handle<E>> = (0..i32::from(width))
            .map(|c| {
                let k = self.lit_i(c);
                let i = self.bin(NB::Add, at, k);
                let z = self.lit_i(0);
                let from_start = self.bin(NB::GreaterEqual, i, z);
                let iu = self.add(E::As {
                    expr: i,
                    kind: ScalarKind::Uint,
                    convert: None,
                });
                let before_end = self.bin(NB::Less, iu, len);
                let inside = self.bin(NB::LogicalAnd, from_start, before_end);
                let zu = self.lit_u(0);
                let safe = self.select(inside, iu, zu);
                let a = self.add(E::Access {
                    base: gp,
                    index: safe,
                });
                let v = self.add(E::Load { pointer: a });
                let zf = self.lit_f(0.0);
                self.select(inside, v, zf)
            })
            .collect();
        self.float_or_vec3(mb, comps)
    }

    /// `channels` channels from `channel` (clamped to RGBA). An image the
    /// runtime could not load is bound as one black texel.
    pub(super) fn image_texel(
        &mut self,
        mb: &mut ModuleBuilder,
        file: u32,
        channels: u8,
        channel: Handle<E>,
        x: Handle<E>,
        y: Handle<E>,
    ) -> Handle<E> {
        let slot = mb
            .globals
            .images
            .iter()
            .position(|(f, _)| *f == file)
            .expect("Layout::of lists every image");
        let g = mb.globals.images[slot].1;
        let img = self.add(E::GlobalVariable(g));
        let level = self.lit_i(0);
        let dims = self.add(E::ImageQuery {
            image: img,
            query: naga::ImageQuery::Size { level: Some(level) },
        });
        let clamp_axis = |b: &mut Self, c: Handle<E>, i: u32| {
            let n = b.add(E::AccessIndex {
                base: dims,
                index: i,
            });
            let n = b.add(E::As {
                expr: n,
                kind: ScalarKind::Sint,
                convert: Some(4),
            });
            let one = b.lit_i(1);
            let hi = b.bin(NB::Subtract, n, one);
            let lo = b.lit_i(0);
            b.add(E::Math {
                fun: MF::Clamp,
                arg: c,
                arg1: Some(lo),
                arg2: Some(hi),
                arg3: None,
            })
        };
        let xc = clamp_axis(self, x, 0);
        let yc = clamp_axis(self, y, 1);
        let iv2 = mb.ivec2();
        let coord = self.add(E::Compose {
            ty: iv2,
            components: vec![xc, yc],
        });
        let level = self.lit_i(0);
        let v = self.add(E::ImageLoad {
            image: img,
            coordinate: coord,
            array_index: None,
            sample: None,
            level: Some(level),
        });
        let (z, three) = (self.lit_i(0), self.lit_i(3));
        let ch = self.math2(MF::Max, channel, z);
        let comps: Vec<Handle<E>> = (0..channels as i32)
            .map(|c| {
                let k = self.lit_i(c);
                let i = self.bin(NB::Add, ch, k);
                let i = self.math2(MF::Min, i, three);
                let i = self.add(E::As {
                    expr: i,
                    kind: ScalarKind::Uint,
                    convert: None,
                });
                self.add(E::Access { base: v, index: i })
            })
            .collect();
        self.float_or_vec3(mb, comps)
    }
}
