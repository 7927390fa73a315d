//! Noise: methods named by [`spec::Spec`] (presets and combinations of
//! parts), their expansion into IR helper functions ([`expand`]), and the
//! independent f64 reference implementations ([`reference`]) that check
//! the expansion.

pub mod auto;
pub mod cost;
pub mod expand;
pub mod reference;
pub mod spec;

use crate::diag::Span;
use crate::ir::{Expr, Expression, Input, Kernel, Local, NoiseKind, Output, Stmt, Ty};

/// A kernel that evaluates one noise function at points given as float
/// inputs `x`, `y`, `z`, `w` (the first `dim`) and, for `pnoise`, periods
/// `px`..`pw`; its output `value` is the noise value. `salt eval` and the
/// tests run it.
pub fn eval_kernel(spec: &spec::Spec, kind: NoiseKind, dim: usize) -> Kernel {
    eval_kernel_with(spec, kind, dim, true)
}

/// [`eval_kernel`] of the unscaled lattice sum when `scaled` is false.
pub fn eval_kernel_with(spec: &spec::Spec, kind: NoiseKind, dim: usize, scaled: bool) -> Kernel {
    let mut k = Kernel {
        name: format!("eval_{}_{dim}", spec.ident()),
        ..Kernel::default()
    };
    let names = ["x", "y", "z", "w"];
    let mut params: Vec<String> = names[..dim].iter().map(|n| n.to_string()).collect();
    if kind == NoiseKind::Pnoise {
        params.extend(names[..dim].iter().map(|n| format!("p{n}")));
    }
    let mut args = Vec::new();
    for name in params {
        k.inputs.push(Input {
            name,
            ty: Ty::Float,
        });
        let i = k.inputs.len() as u32 - 1;
        args.push(k.exprs.append(
            Expression {
                expr: Expr::Input(i),
                ty: Ty::Float,
            },
            Span::default(),
        ));
    }
    let f = expand::function_with(&mut k, spec, kind, dim, scaled);
    let call = k.exprs.append(
        Expression {
            expr: Expr::Call(f, args),
            ty: Ty::Float,
        },
        Span::default(),
    );
    let local = k.locals.append(
        Local {
            name: "value".into(),
            ty: Ty::Float,
            len: None,
        },
        Span::default(),
    );
    k.body = vec![
        Stmt::Emit(0, k.exprs.len() as u32),
        Stmt::Store { local, value: call },
    ];
    k.outputs.push(Output {
        name: "value".into(),
        ty: Ty::Float,
        local,
    });
    k
}
