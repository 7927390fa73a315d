//! The textual IR (`salt compile --emit ir`, and the `tests/ir/*.ir` file
//! tests): what [`print_kernel`] writes, [`super::parse::parse_kernel`]
//! reads back to the same kernel.
//!
//! ```text
//! fn salt_noise_value_1(p0: float) -> %11 {   ; helper functions first
//!   table salt_perm int [151, 160, ...]
//!   emit {
//!     %0: float = input p0
//!     %1: float = floor %0
//!     ...
//!   }
//! }
//! kernel NAME {
//!   noise_texture 4                           ; texels per lattice unit
//!   string "grid.png"                         ; strings, in index order
//!   input global P: vec3                      ; global, param, space,
//!   input du P: vec3                          ; space_inv, du, dv
//!   local %l0 Ci: vec3                        ; arrays: float[4]
//!   output Ci = %l0
//!   emit {
//!     %0: vec3 = input P
//!   }
//!   store %l0 = %0
//!   if %3 { ... } else { ... }
//!   loop { ... } continuing { ... }
//! }
//! ```
//!
//! Every expression line is `%N: TYPE = OPERATION OPERANDS`; an operand
//! is `%N` (an expression), `%lN` (a local), a number, a type, or a name
//! (inputs, tables, functions and strings by name). `;` starts a comment.

use super::{BinaryOp, Block, Expr, InputKind, Kernel, Stmt, Ty, UnaryOp};
use std::fmt::Write;

pub fn print_kernel(k: &Kernel) -> String {
    let mut out = String::new();
    for f in &k.functions {
        let params: Vec<String> = f
            .body
            .inputs
            .iter()
            .map(|i| format!("{}: {}", i.name(), ty_name(i.ty)))
            .collect();
        let _ = writeln!(
            out,
            "fn {}({}) -> {:?} {{",
            f.name,
            params.join(", "),
            f.result
        );
        declarations(&f.body, false, &mut out);
        block(&f.body, &f.body.body, 1, &mut out);
        out.push_str("}\n");
    }
    let _ = writeln!(out, "kernel {} {{", k.name);
    declarations(k, true, &mut out);
    block(k, &k.body, 1, &mut out);
    out.push_str("}\n");
    out
}

/// The spelling of a type.
pub(super) fn ty_name(t: Ty) -> &'static str {
    match t {
        Ty::Bool => "bool",
        Ty::Int => "int",
        Ty::Float => "float",
        Ty::Vec3 => "vec3",
        Ty::Mat4 => "mat4",
        Ty::Str => "str",
    }
}

/// The spelling of a binary operator.
pub(super) fn binary_name(op: BinaryOp) -> &'static str {
    match op {
        BinaryOp::Add => "add",
        BinaryOp::Sub => "sub",
        BinaryOp::Mul => "mul",
        BinaryOp::Div => "div",
        BinaryOp::Mod => "mod",
        BinaryOp::Eq => "eq",
        BinaryOp::Ne => "ne",
        BinaryOp::Lt => "lt",
        BinaryOp::Le => "le",
        BinaryOp::Gt => "gt",
        BinaryOp::Ge => "ge",
        BinaryOp::And => "and",
        BinaryOp::Or => "or",
        BinaryOp::BitAnd => "bitand",
        BinaryOp::BitXor => "bitxor",
        BinaryOp::Shr => "shr",
        BinaryOp::Shl => "shl",
        BinaryOp::FlipSign => "flipsign",
    }
}

/// Every binary operator, for the parser.
pub(super) const BINARY_OPS: [BinaryOp; 18] = [
    BinaryOp::Add,
    BinaryOp::Sub,
    BinaryOp::Mul,
    BinaryOp::Div,
    BinaryOp::Mod,
    BinaryOp::Eq,
    BinaryOp::Ne,
    BinaryOp::Lt,
    BinaryOp::Le,
    BinaryOp::Gt,
    BinaryOp::Ge,
    BinaryOp::And,
    BinaryOp::Or,
    BinaryOp::BitAnd,
    BinaryOp::BitXor,
    BinaryOp::Shr,
    BinaryOp::Shl,
    BinaryOp::FlipSign,
];

/// The declaration keyword and name of an input.
pub(super) fn input_decl(kind: &InputKind) -> (&'static str, &str) {
    match kind {
        InputKind::Global(n) => ("global", n),
        InputKind::Param(n) => ("param", n),
        InputKind::Space {
            name,
            inverse: false,
        } => ("space", name),
        InputKind::Space {
            name,
            inverse: true,
        } => ("space_inv", name),
        InputKind::Tangent { of, wrt_v: false } => ("du", of),
        InputKind::Tangent { of, wrt_v: true } => ("dv", of),
    }
}

fn declarations(k: &Kernel, top: bool, out: &mut String) {
    for t in &k.tables {
        let data: Vec<String> = t
            .data
            .iter()
            .map(|v| {
                if t.ty == Ty::Int {
                    format!("{}", *v as i64)
                } else {
                    format!("{v:?}")
                }
            })
            .collect();
        let _ = writeln!(
            out,
            "  table {} {} [{}]",
            t.name,
            ty_name(t.ty),
            data.join(", ")
        );
    }
    for s in &k.strings {
        let _ = writeln!(out, "  string {s:?}");
    }
    if top {
        for t in &k.noise_textures {
            let _ = writeln!(out, "  noise_texture {}", t.texels_per_unit);
        }
        for i in &k.inputs {
            let (kw, name) = input_decl(&i.kind);
            let _ = writeln!(out, "  input {kw} {name}: {}", ty_name(i.ty));
        }
    }
    for (h, l) in k.locals.iter() {
        let len = l.len.map(|n| format!("[{n}]")).unwrap_or_default();
        let _ = writeln!(
            out,
            "  local %l{} {}: {}{len}",
            h.index(),
            l.name,
            ty_name(l.ty)
        );
    }
    for o in &k.outputs {
        let _ = writeln!(out, "  output {} = %l{}", o.name, o.local.index());
    }
}

fn block(k: &Kernel, b: &Block, depth: usize, out: &mut String) {
    let pad = "  ".repeat(depth);
    for s in b {
        match s {
            Stmt::Emit(a, e) => {
                let _ = writeln!(out, "{pad}emit {{");
                for i in *a..*e {
                    let h = super::Handle::<super::Expression>::new(i as usize);
                    match k.exprs.items.get(i as usize) {
                        Some(x) => {
                            let _ = writeln!(
                                out,
                                "{pad}  {h:?}: {} = {}",
                                ty_name(x.ty),
                                expr(k, &x.expr)
                            );
                        }
                        None => {
                            let _ = writeln!(out, "{pad}  {h:?}: ? = ?");
                        }
                    }
                }
                let _ = writeln!(out, "{pad}}}");
            }
            Stmt::Store { local, value } => {
                let _ = writeln!(out, "{pad}store %l{} = {value:?}", local.index());
            }
            Stmt::StoreElem {
                local,
                index,
                value,
            } => {
                let _ = writeln!(out, "{pad}store %l{}[{index:?}] = {value:?}", local.index());
            }
            Stmt::If {
                cond,
                accept,
                reject,
            } => {
                let _ = writeln!(out, "{pad}if {cond:?} {{");
                block(k, accept, depth + 1, out);
                if !reject.is_empty() {
                    let _ = writeln!(out, "{pad}}} else {{");
                    block(k, reject, depth + 1, out);
                }
                let _ = writeln!(out, "{pad}}}");
            }
            Stmt::Loop {
                body, continuing, ..
            } => {
                let _ = writeln!(out, "{pad}loop {{");
                block(k, body, depth + 1, out);
                if !continuing.is_empty() {
                    let _ = writeln!(out, "{pad}}} continuing {{");
                    block(k, continuing, depth + 1, out);
                }
                let _ = writeln!(out, "{pad}}}");
            }
            Stmt::Break => {
                let _ = writeln!(out, "{pad}break");
            }
            Stmt::Continue => {
                let _ = writeln!(out, "{pad}continue");
            }
            Stmt::Printf { format, args } => {
                let args: Vec<String> = args.iter().map(|a| format!(" {a:?}")).collect();
                let _ = writeln!(out, "{pad}printf {format:?}{}", args.concat());
            }
            Stmt::Fail { message, at } => {
                let _ = writeln!(out, "{pad}fail {message:?} {at:?}");
            }
        }
    }
}

fn list(hs: &[super::Handle<super::Expression>]) -> String {
    hs.iter().map(|h| format!(" {h:?}")).collect()
}

fn expr(k: &Kernel, e: &Expr) -> String {
    // Names through `get`: an invalid kernel prints too (with `?`).
    let s = |i: &u32| {
        format!(
            "{:?}",
            k.strings.get(*i as usize).map_or("?", String::as_str)
        )
    };
    match e {
        Expr::Float(v) => format!("float {v:?}"),
        Expr::Int(v) => format!("int {v}"),
        Expr::Bool(v) => format!("bool {v}"),
        Expr::Str(i) => format!("str {}", s(i)),
        Expr::Compose(c) => format!("compose{}", list(c)),
        Expr::Splat(a, t) => format!("splat {a:?} {}", ty_name(*t)),
        Expr::Extract(a, i) => format!("extract {a:?} {i}"),
        Expr::Input(i) => format!(
            "input {}",
            k.inputs.get(*i as usize).map_or("?".into(), |i| i.name())
        ),
        Expr::Load(l) => format!("load %l{}", l.index()),
        Expr::LoadElem(l, i) => format!("load_elem %l{} {i:?}", l.index()),
        Expr::Unary(UnaryOp::Neg, a) => format!("neg {a:?}"),
        Expr::Unary(UnaryOp::Not, a) => format!("not {a:?}"),
        Expr::Binary(op, a, b) => format!("{} {a:?} {b:?}", binary_name(*op)),
        Expr::Select {
            cond,
            accept,
            reject,
        } => format!("select {cond:?} {accept:?} {reject:?}"),
        Expr::Math(f, args) => format!("{}{}", f.name(), list(args)),
        Expr::Convert(a, t) => format!("convert {a:?} {}", ty_name(*t)),
        Expr::Call(f, args) => format!(
            "call {}{}",
            k.functions
                .get(*f as usize)
                .map_or("?", |f| f.name.as_str()),
            list(args)
        ),
        Expr::Table(t, i) => format!(
            "table {} {i:?}",
            k.tables.get(*t as usize).map_or("?", |t| t.name.as_str())
        ),
        Expr::NoiseTexel { texture, x, y } => format!("noise_texel {texture} {x:?} {y:?}"),
        Expr::NoiseSample { texture, x, y } => format!("noise_sample {texture} {x:?} {y:?}"),
        Expr::PointId => "point_id".to_string(),
        Expr::SceneWords { at, width } => format!("scene_words {width} {at:?}"),
        Expr::ImageSize { file, axis } => format!("image_size {} {axis}", s(file)),
        Expr::Format { format, args } => format!("format {}{}", s(format), list(args)),
        Expr::ImageTexel {
            file,
            channels,
            channel,
            x,
            y,
        } => format!("image_texel {} {channels} {channel:?} {x:?} {y:?}", s(file)),
        Expr::Deriv { value, wrt_v } => {
            format!("deriv_{} {value:?}", if *wrt_v { "v" } else { "u" })
        }
    }
}
