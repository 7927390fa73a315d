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
use crate::ir::{Builder, Expr, Kernel, NoiseKind, Stmt, Ty};

/// A kernel that evaluates one noise function at points given as float
/// inputs `x`, `y`, `z`, `w` (the first `dim`) and, for `pnoise`, periods
/// `px`..`pw`; its output `value` is the noise value. `salt eval` and the
/// tests run it.
pub fn eval_kernel(spec: &spec::Spec, kind: NoiseKind, dim: usize) -> Kernel {
    eval_kernel_with(spec, kind, dim, true)
}

/// [`eval_kernel`] optimized at `level` (an error is a bug in a pass).
pub fn eval_kernel_at(
    spec: &spec::Spec,
    kind: NoiseKind,
    dim: usize,
    level: crate::ir::opt::OptLevel,
) -> Result<Kernel, crate::ir::opt::OptError> {
    let mut k = eval_kernel(spec, kind, dim);
    crate::ir::opt::optimize(&mut k, level, &crate::stop::Stop::default())?;
    Ok(k)
}

/// [`eval_kernel`] of the unscaled lattice sum when `scaled` is false.
pub fn eval_kernel_with(spec: &spec::Spec, kind: NoiseKind, dim: usize, scaled: bool) -> Kernel {
    let mut b = Builder::new(format!("eval_{}_{dim}", spec.ident()));
    let names = ["x", "y", "z", "w"];
    let mut params: Vec<String> = names[..dim].iter().map(|n| n.to_string()).collect();
    if kind == NoiseKind::Pnoise {
        params.extend(names[..dim].iter().map(|n| format!("p{n}")));
    }
    let at = Span::default();
    let args: Vec<_> = params
        .iter()
        .map(|name| {
            let i = b.param(name, Ty::Float);
            b.push(Expr::Input(i), at)
        })
        .collect();
    let f = expand::function_with(&mut b, spec, kind, dim, scaled);
    let call = b.push(Expr::Call(f, args), at);
    let local = b.local("value", Ty::Float, None, at);
    b.stmt(Stmt::Store { local, value: call });
    b.output("value", Ty::Float, local);
    b.finish_block()
}
