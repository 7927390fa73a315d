//! Text form of the IR (`salt compile --emit ir`): one line per expression
//! inside the `emit` that computes it, blocks indented.

use super::{Block, Expr, Kernel, Stmt};
use std::fmt::Write;

pub fn print_kernel(k: &Kernel) -> String {
    let mut out = String::new();
    for f in &k.functions {
        let params: Vec<String> = f
            .body
            .inputs
            .iter()
            .map(|i| format!("{}: {:?}", i.name(), i.ty))
            .collect();
        let _ = writeln!(
            out,
            "fn {}({}) -> {:?} = {:?} {{",
            f.name,
            params.join(", "),
            f.body.exprs[f.result].ty,
            f.result
        );
        block(&f.body, &f.body.body, 1, &mut out);
        out.push_str("}\n");
    }
    let _ = writeln!(out, "kernel {} {{", k.name);
    for (i, input) in k.inputs.iter().enumerate() {
        let _ = writeln!(out, "  input #{i} {}: {:?}", input.name(), input.ty);
    }
    for (h, l) in k.locals.iter() {
        let len = l.len.map(|n| format!("[{n}]")).unwrap_or_default();
        let _ = writeln!(out, "  local {h:?} {}: {:?}{len}", l.name, l.ty);
    }
    for o in &k.outputs {
        let _ = writeln!(out, "  output {} = {:?}", o.name, o.local);
    }
    block(k, &k.body, 1, &mut out);
    out.push_str("}\n");
    out
}

fn block(k: &Kernel, b: &Block, depth: usize, out: &mut String) {
    let pad = "  ".repeat(depth);
    for s in b {
        match s {
            Stmt::Emit(a, e) => {
                for i in *a..*e {
                    let h = super::Handle::new(i as usize);
                    let x = &k.exprs[h];
                    let _ = writeln!(out, "{pad}{h:?}: {:?} = {}", x.ty, expr(k, &x.expr));
                }
            }
            Stmt::Store { local, value } => {
                let _ = writeln!(
                    out,
                    "{pad}store {local:?} ({}) = {value:?}",
                    k.locals[*local].name
                );
            }
            Stmt::StoreElem {
                local,
                index,
                value,
            } => {
                let _ = writeln!(out, "{pad}store {local:?}[{index:?}] = {value:?}");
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
            Stmt::Loop { body, continuing } => {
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
                let _ = writeln!(out, "{pad}printf {format:?} {args:?}");
            }
        }
    }
}

fn expr(k: &Kernel, e: &Expr) -> String {
    match e {
        Expr::Float(v) => format!("{v:?}"),
        Expr::Int(v) => format!("{v}i"),
        Expr::Bool(v) => format!("{v}"),
        Expr::Str(i) => format!("{:?}", k.strings[*i as usize]),
        Expr::Compose(c) => format!("compose{c:?}"),
        Expr::Splat(a, t) => format!("splat {a:?} to {t:?}"),
        Expr::Extract(a, i) => format!("{a:?}.{i}"),
        Expr::Input(i) => format!("input {}", k.inputs[*i as usize].name()),
        Expr::Load(l) => format!("load {l:?} ({})", k.locals[*l].name),
        Expr::LoadElem(l, i) => format!("load {l:?}[{i:?}]"),
        Expr::Unary(op, a) => format!("{op:?} {a:?}"),
        Expr::Binary(op, a, b) => format!("{op:?} {a:?} {b:?}"),
        Expr::Select {
            cond,
            accept,
            reject,
        } => format!("select {cond:?} ? {accept:?} : {reject:?}"),
        Expr::Math(f, args) => format!("{}{args:?}", f.name()),
        Expr::Convert(a, t) => format!("convert {a:?} to {t:?}"),
        Expr::Call(f, args) => format!(
            "call {}{args:?}",
            k.functions
                .get(*f as usize)
                .map(|f| f.name.as_str())
                .unwrap_or("?")
        ),
        Expr::Table(t, i) => format!(
            "{}[{i:?}]",
            k.tables
                .get(*t as usize)
                .map(|t| t.name.as_str())
                .unwrap_or("?")
        ),
        Expr::NoiseTexel { texture, x, y } => format!("texel noise_texture{texture}({x:?}, {y:?})"),
        Expr::NoiseSample { texture, x, y } => {
            format!("sample noise_texture{texture}({x:?}, {y:?})")
        }
        Expr::PointId => "point_id".to_string(),
        Expr::ImageSize { file, axis } => {
            format!("image_size {:?} {axis}", k.strings[*file as usize])
        }
        Expr::ImageTexel {
            file,
            channels,
            channel,
            x,
            y,
        } => format!(
            "image_texel {:?} {channels} [{channel:?}] ({x:?}, {y:?})",
            k.strings[*file as usize]
        ),
        Expr::Deriv { value, wrt_v } => format!("D{}({value:?})", if *wrt_v { "v" } else { "u" }),
    }
}
