//! The optimizer: IR-to-IR passes between `ir::deriv` and the backends,
//! each exact (a kernel computes the same bits before and after, on the
//! interpreter in either precision) and each followed by
//! [`validate`](super::validate::validate). OSL's runtime optimizer is the
//! model: every rewrite is counted under its reason ([`Report`]), which
//! `salt compile --explain` prints.
//!
//! - `-O0`: nothing (the kernel as lowered; what `salt debug` traces).
//! - `-O1`: [`fold`] (constants), [`rules`] (exact algebra), known loads,
//!   constant `if`s, then dead code ([`dce`]).
//! - `-O2` (the default): as `-O1` with value numbering across source
//!   positions (equal expressions from different lines become one, so a
//!   debugger's span may point at the first), repeated until a round
//!   changes nothing (at most [`MAX_ROUNDS`]).
//!
//! Helper functions (noise expansions, tangent twins) are optimized the
//! same way, each on its own, in the same rounds as the kernel.

mod dce;
mod fold;
mod rules;
mod simplify;

use super::validate::{validate, Stage, ValidationError};
use super::{Expr, Expression, Handle, Kernel};
use crate::stop::{Stop, Stopped};
use std::collections::BTreeMap;
use std::fmt;

/// How hard to optimize (`-O0`, `-O1`, `-O2`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum OptLevel {
    O0,
    O1,
    #[default]
    O2,
}

impl OptLevel {
    pub const ALL: [OptLevel; 3] = [OptLevel::O0, OptLevel::O1, OptLevel::O2];

    /// The level of `-ON`.
    pub fn from_number(n: u32) -> Option<OptLevel> {
        OptLevel::ALL.get(n as usize).copied()
    }

    pub fn number(self) -> u32 {
        self as u32
    }
}

impl fmt::Display for OptLevel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "-O{}", self.number())
    }
}

/// Rounds of `-O2` at most (each round simplifies, then removes dead
/// code; a round that rewrites nothing ends it).
pub const MAX_ROUNDS: usize = 4;

/// Rewrites by reason.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Counts(pub BTreeMap<&'static str, usize>);

impl Counts {
    fn add(&mut self, reason: &'static str) {
        *self.0.entry(reason).or_default() += 1;
    }

    pub fn total(&self) -> usize {
        self.0.values().sum()
    }

    fn merge(&mut self, other: &Counts) {
        for (k, v) in &other.0 {
            *self.0.entry(k).or_default() += v;
        }
    }
}

/// How big a kernel is: its expressions and statements, and the
/// operations it executes (arithmetic, comparisons, selects, conversions,
/// math, loads, calls: what `noise::cost` counts as ALU), helpers included.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Size {
    pub exprs: usize,
    pub stmts: usize,
    pub ops: usize,
}

impl Size {
    pub fn of(k: &Kernel) -> Size {
        let own = Size {
            exprs: k.exprs.len(),
            stmts: k.stmt_count(),
            ops: k.exprs.iter().filter(|(_, e)| e.expr.is_alu()).count(),
        };
        k.functions.iter().fold(own, |s, f| {
            let g = Size::of(&f.body);
            Size {
                exprs: s.exprs + g.exprs,
                stmts: s.stmts + g.stmts,
                ops: s.ops + g.ops,
            }
        })
    }
}

/// What the optimizer did to one kernel.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Report {
    pub level: OptLevel,
    /// Rewrites per pass, in pipeline order: `simplify`, `dead code`.
    pub passes: Vec<(&'static str, Counts)>,
    pub rounds: usize,
    pub before: Size,
    pub after: Size,
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "optimizer {}: {} rounds; {} -> {} expressions, {} -> {} statements, {} -> {} operations",
            self.level,
            self.rounds,
            self.before.exprs,
            self.after.exprs,
            self.before.stmts,
            self.after.stmts,
            self.before.ops,
            self.after.ops
        )?;
        for (pass, counts) in &self.passes {
            writeln!(f, "  {pass}: {} rewrites", counts.total())?;
            for (reason, n) in &counts.0 {
                writeln!(f, "    {n:6}  {reason}")?;
            }
        }
        Ok(())
    }
}

impl Expr {
    /// Whether the expression is an operation a backend executes
    /// (constants, inputs and component extractions are free; table and
    /// texture reads are counted apart).
    pub fn is_alu(&self) -> bool {
        match self {
            Expr::Float(_)
            | Expr::Int(_)
            | Expr::Bool(_)
            | Expr::Str(_)
            | Expr::Input(_)
            | Expr::PointId
            | Expr::Extract(..)
            | Expr::Table(..)
            | Expr::NoiseTexel { .. }
            | Expr::NoiseSample { .. }
            | Expr::ImageTexel { .. } => false,
            Expr::Compose(_)
            | Expr::Splat(..)
            | Expr::Load(_)
            | Expr::LoadElem(..)
            | Expr::Unary(..)
            | Expr::Binary(..)
            | Expr::Select { .. }
            | Expr::Math(..)
            | Expr::Convert(..)
            | Expr::Call(..)
            | Expr::ImageSize { .. }
            | Expr::Deriv { .. } => true,
        }
    }
}

/// Why [`optimize`] did not finish.
#[derive(Clone, Debug, PartialEq)]
pub enum OptError {
    /// A pass produced invalid IR: a bug in the pass.
    Invalid(ValidationError),
    /// [`Stop`] said so (between passes, or in an unrolling attempt).
    Stopped(Stopped),
}

impl fmt::Display for OptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptError::Invalid(e) => e.fmt(f),
            OptError::Stopped(why) => why.fmt(f),
        }
    }
}

impl std::error::Error for OptError {}

/// Optimizes `k` at `level`, validating after every pass, until `stop`
/// says to give up. An error leaves the kernel as it was.
pub fn optimize(k: &mut Kernel, level: OptLevel, stop: &Stop) -> Result<Report, OptError> {
    let mut report = Report {
        level,
        before: Size::of(k),
        ..Report::default()
    };
    if level == OptLevel::O0 {
        report.after = report.before;
        return Ok(report);
    }
    let mut simplified = Counts::default();
    let mut dead = Counts::default();
    let mut out = k.clone();
    let max_rounds = if level == OptLevel::O2 { MAX_ROUNDS } else { 1 };
    let merge = level == OptLevel::O2;
    for round in 0..max_rounds {
        let s = each_body(&mut out, |body, result, counts| {
            simplify::run(body, result, merge, stop, counts)
        });
        stop.check().map_err(OptError::Stopped)?;
        validate(&out, Stage::Final).map_err(OptError::Invalid)?;
        let mut d = each_body(&mut out, dce::run);
        dce::dead_helpers(&mut out, &mut d);
        validate(&out, Stage::Final).map_err(OptError::Invalid)?;
        stop.check().map_err(OptError::Stopped)?;
        report.rounds = round + 1;
        let changed = s.total() + d.total() > 0;
        simplified.merge(&s);
        dead.merge(&d);
        if !changed {
            break;
        }
    }
    report.passes = vec![("simplify", simplified), ("dead code", dead)];
    report.after = Size::of(&out);
    *k = out;
    Ok(report)
}

/// Runs `pass` on each helper function's body, then on the top-level
/// kernel's own body; the rewrites it counted.
fn each_body(
    k: &mut Kernel,
    mut pass: impl FnMut(
        Kernel,
        Option<Handle<Expression>>,
        &mut Counts,
    ) -> (Kernel, Option<Handle<Expression>>),
) -> Counts {
    let mut counts = Counts::default();
    for f in &mut k.functions {
        // A helper that calls helpers is typed against the top-level
        // kernel's functions, which its own builder lacks: left as it is.
        if f.body
            .exprs
            .iter()
            .any(|(_, e)| matches!(e.expr, Expr::Call(..)))
        {
            continue;
        }
        let (body, result) = pass(std::mem::take(&mut f.body), Some(f.result), &mut counts);
        f.body = body;
        f.result = result.expect("a helper keeps its value");
    }
    let (body, _) = pass(std::mem::take(k), None, &mut counts);
    *k = body;
    counts
}
