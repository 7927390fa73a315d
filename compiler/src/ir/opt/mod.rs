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
mod reason;
mod rules;
mod simplify;

pub use reason::Reason;

use super::validate::{validate, Stage, ValidationError};
use super::{Expression, Handle, Kernel};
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
pub struct Counts(pub BTreeMap<Reason, usize>);

impl Counts {
    fn add(&mut self, reason: Reason) {
        *self.0.entry(reason).or_default() += 1;
    }

    /// The rewrites counted under `reason`.
    pub fn of(&self, reason: Reason) -> usize {
        self.0.get(&reason).copied().unwrap_or(0)
    }

    pub fn total(&self) -> usize {
        self.0.values().sum()
    }

    fn merge(&mut self, other: &Counts) {
        for (k, v) in &other.0 {
            *self.0.entry(*k).or_default() += v;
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

/// What the optimizer does, by name: what a level turns on
/// ([`Options::at`]), or any mix of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// The level reported (and what it turns on, by default).
    pub level: OptLevel,
    /// Run the passes at all (every level but -O0).
    pub simplify: bool,
    /// Number equal expressions as one across source positions (a
    /// debugger's span may then point at the first).
    pub merge_positions: bool,
    /// Unroll loops of a constant trip count.
    pub unroll: bool,
    /// Compute loop-invariant expressions before their loop.
    pub hoist: bool,
    /// Rounds of the passes at most (a round that rewrites nothing ends
    /// them).
    pub rounds: usize,
}

impl Options {
    /// What `level` turns on: at -O1 one round of folding, exact algebra,
    /// known loads, constant `if`s and dead code; at -O2 as many as
    /// [`MAX_ROUNDS`], with value numbering across positions, unrolling
    /// and hoisting.
    pub fn at(level: OptLevel) -> Options {
        let o2 = level == OptLevel::O2;
        Options {
            level,
            simplify: level != OptLevel::O0,
            merge_positions: o2,
            unroll: o2,
            hoist: o2,
            rounds: if o2 { MAX_ROUNDS } else { 1 },
        }
    }
}

/// Optimizes `k` at `level` ([`Options::at`]; see [`optimize_with`]).
pub fn optimize(k: &mut Kernel, level: OptLevel, stop: &Stop) -> Result<Report, OptError> {
    optimize_with(k, &Options::at(level), stop)
}

/// Optimizes `k` as `options` say, validating after every pass, until
/// `stop` says to give up. An error leaves the kernel as it was.
pub fn optimize_with(k: &mut Kernel, options: &Options, stop: &Stop) -> Result<Report, OptError> {
    let mut report = Report {
        level: options.level,
        before: Size::of(k),
        ..Report::default()
    };
    if !options.simplify {
        report.after = report.before;
        return Ok(report);
    }
    let mut simplified = Counts::default();
    let mut dead = Counts::default();
    let mut out = k.clone();
    for round in 0..options.rounds {
        let s = each_body(&mut out, |body, result, counts| {
            simplify::run(body, result, options, stop, counts)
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
    // Helpers call nothing (the validator's rule), so each is a body of
    // its own, whose builder needs no other function.
    for f in &mut k.functions {
        let (body, result) = pass(std::mem::take(&mut f.body), Some(f.result), &mut counts);
        f.body = body;
        f.result = result.expect("a helper keeps its value");
    }
    let (body, _) = pass(std::mem::take(k), None, &mut counts);
    *k = body;
    counts
}
