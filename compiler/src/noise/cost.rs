//! The hardware-independent cost of a noise expansion: operations of the
//! emitted code, counted from the IR of its helper function ([`cost`]) or
//! of a whole evaluation kernel and its helpers ([`kernel_cost`]).

use crate::ir::{Expr, Function, Kernel};

/// Per evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Cost {
    /// Arithmetic, comparisons, selects, conversions and math built-ins.
    pub alu: usize,
    /// Constant-table reads (permutation, gradient tables).
    pub table_lookups: usize,
    /// Texture reads: exact texel loads plus filtered samples.
    pub texture_fetches: usize,
}

/// Counts the operations of a helper function (constants, parameters and
/// component extractions are free).
pub fn cost(f: &Function) -> Cost {
    let mut c = Cost::default();
    add_body(&mut c, &f.body);
    c
}

/// The operations of kernel `k` and of its helpers, calls not counted:
/// what a noise evaluation kernel costs whether its helper is a call or
/// was inlined by the optimizer.
pub fn kernel_cost(k: &Kernel) -> Cost {
    let mut c = Cost::default();
    add_body(&mut c, k);
    for f in k.functions() {
        add_body(&mut c, &f.body);
    }
    c
}

fn add_body(c: &mut Cost, body: &Kernel) {
    for (_, e) in body.exprs().iter() {
        match e.expr {
            Expr::Table(..) => c.table_lookups += 1,
            Expr::NoiseTexel { .. } | Expr::NoiseSample { .. } | Expr::ImageTexel { .. } => {
                c.texture_fetches += 1
            }
            Expr::Call(..) => {}
            _ if e.expr.is_alu() => c.alu += 1,
            _ => {}
        }
    }
}
