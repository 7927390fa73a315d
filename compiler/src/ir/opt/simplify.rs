//! The rewriting pass: the kernel re-emitted through a [`Builder`], each
//! expression folded ([`fold`]), simplified ([`rules`]) or numbered.
//!
//! - Loads whose value is known are replaced by it: a load after a store
//!   to the same local in straight-line code, or a repeated load with no
//!   store between (knowledge flows into nested blocks, and what an `if`
//!   or a loop stores is forgotten after it and, for a loop, inside it).
//! - An `if` on a constant condition becomes the arm it takes; an `if`
//!   whose arms end up empty is dropped.
//! - Value numbering: by the builder, per source position, or across
//!   positions ([`Options::merge_positions`], -O2).
//! - With [`Options::unroll`] (-O2) a loop of a constant trip count (its exit test, the first
//!   statement of its body, folds to a constant in every iteration, as
//!   in `for (i = 0; i < 6; i += 1)`) is unrolled: its body and
//!   continuing block are emitted once per iteration, so what depends on
//!   the counter folds (an octave's `size` becomes 1, 2, 4, ...). The
//!   iterations are emitted where the loop stood and kept only when
//!   every exit test folds within [`MAX_UNROLLED_TRIPS`], the copies stay
//!   under [`MAX_UNROLLED_EXPRS`] expressions and the attempt (loops
//!   nested in it tried too) visits at most [`MAX_UNROLL_WORK`]
//!   expressions; otherwise the builder goes back to where the loop
//!   began (a [`Checkpoint`], whose cost is what the attempt appended,
//!   not the kernel's size). So nested loops that would multiply out
//!   cost a bounded attempt each, not the product of their trip counts.
//! - With [`Options::hoist`] (-O2) a loop that stays a loop has its
//!   loop-invariant expressions ([`loop_invariants`]) computed once
//!   before it.

use super::super::builder::Checkpoint;
use super::super::{Arena, Block, Builder, Expr, Expression, Handle, Kernel, Local, Stmt};
use super::fold;
use super::rules::{self, Rewrite};
use super::Reason;
use super::{Counts, Options};
use crate::stop::Stop;
use std::collections::{HashMap, HashSet};

type H = Handle<Expression>;

/// Iterations of a loop unrolled at most.
pub(super) const MAX_UNROLLED_TRIPS: usize = 16;

/// Expressions an unrolled loop may add at most (its copies together).
pub(super) const MAX_UNROLLED_EXPRS: usize = 4096;

/// Expressions one attempt to unroll a loop may visit at most, the
/// attempts of the loops nested in it included: what bounds the time of
/// an attempt that fails (four visits for each expression an unrolled
/// loop may add).
pub(super) const MAX_UNROLL_WORK: usize = 4 * MAX_UNROLLED_EXPRS;

/// Rewrites `k` (and the handle `result` of a helper's value).
pub(super) fn run(
    k: Kernel,
    result: Option<H>,
    options: &Options,
    stop: &Stop,
    counts: &mut Counts,
) -> (Kernel, Option<H>) {
    let (mut b, old, body) = Builder::rebuild(k);
    if options.merge_positions {
        b.merge_positions();
    }
    let mut s = Simplify {
        map: vec![None; old.len()],
        old: &old,
        b,
        known: HashMap::new(),
        counts,
        unroll: options.unroll,
        hoist: options.hoist,
        hoisted: HashSet::new(),
        work: None,
        stop,
    };
    s.block(&body);
    let result = result.map(|r| s.m(r));
    (s.b.finish_block(), result)
}

struct Simplify<'a, 'c> {
    old: &'a Arena<Expression>,
    b: Builder,
    map: Vec<Option<H>>,
    /// The value each (non-array) local holds here, where known.
    known: HashMap<Handle<Local>, H>,
    counts: &'c mut Counts,
    /// Unroll loops of a constant trip count ([`Options::unroll`]).
    unroll: bool,
    /// Hoist loop-invariant expressions ([`Options::hoist`]).
    hoist: bool,
    /// Expressions of a loop computed before it (their emits in the loop
    /// are skipped).
    hoisted: HashSet<H>,
    /// Expressions the unrolling attempt under way may still visit
    /// ([`MAX_UNROLL_WORK`]); `None` outside attempts. At `Some(0)` the
    /// attempt has failed and every block returns at once.
    work: Option<usize>,
    /// Checked at each unrolled iteration: an attempt that is stopped
    /// fails (and [`super::optimize`] then reports the stop).
    stop: &'c Stop,
}

impl Simplify<'_, '_> {
    fn m(&self, h: H) -> H {
        self.map[h.index()].expect("a validated kernel emits operands before their uses")
    }

    /// Forgets the locals `blocks` store to.
    fn forget(&mut self, blocks: &[&Block]) {
        let mut stores = Vec::new();
        for b in blocks {
            super::super::stores_in(b, &mut stores);
        }
        let locals: HashSet<Handle<Local>> = stores.into_iter().map(|(l, _)| l).collect();
        self.known.retain(|l, _| !locals.contains(l));
    }

    /// Whether the unrolling attempt under way has used up its work.
    fn out_of_work(&self) -> bool {
        self.work == Some(0)
    }

    fn expr(&mut self, h: H) {
        if let Some(w) = &mut self.work {
            if *w == 0 {
                return;
            }
            *w -= 1;
        }
        let e = &self.old[h];
        let span = self.old.span(h);
        let ty = e.ty;
        if let Expr::Load(l) = e.expr {
            if let Some(v) = self.known.get(&l) {
                self.map[h.index()] = Some(*v);
                self.counts.add(Reason::KnownLoad);
                return;
            }
            let n = self.b.push(Expr::Load(l), span);
            if self.b.kernel().locals()[l].len.is_none() {
                self.known.insert(l, n);
            }
            self.map[h.index()] = Some(n);
            return;
        }
        let mapped = e.expr.map_operands(|o| self.m(o));
        let new = if let Some(v) = fold::fold(self.b.kernel(), &mapped, ty) {
            self.counts.add(Reason::ConstantFolded);
            fold::emit(&mut self.b, &v, ty, span)
        } else if let Some((rw, reason)) = rules::rewrite(&mut self.b, &mapped, ty, span) {
            self.counts.add(reason);
            match rw {
                Rewrite::Use(v) => v,
                Rewrite::New(expr) => self.push(expr, span),
            }
        } else {
            self.push(mapped, span)
        };
        self.map[h.index()] = Some(new);
    }

    /// Pushes `e`, counting a merge with an equal expression.
    fn push(&mut self, e: Expr, span: crate::diag::Span) -> H {
        let before = self.b.kernel().exprs().len();
        let h = self.b.push(e, span);
        if h.index() < before
            && !matches!(
                self.b.expr(h),
                Expr::Float(_) | Expr::Int(_) | Expr::Bool(_)
            )
        {
            self.counts.add(Reason::EqualExpression);
        }
        h
    }

    fn block(&mut self, body: &[Stmt]) {
        for s in body {
            if self.out_of_work() {
                return;
            }
            match s {
                Stmt::Emit(start, end) => {
                    for i in *start..*end {
                        let h = Handle::new(i as usize);
                        if !self.hoisted.contains(&h) {
                            self.expr(h);
                        }
                    }
                    if self.out_of_work() {
                        return;
                    }
                }
                Stmt::Store { local, value } => {
                    let value = self.m(*value);
                    if self.known.get(local) == Some(&value) {
                        self.counts.add(Reason::StoreOfHeldValue);
                        continue;
                    }
                    self.b.stmt(Stmt::Store {
                        local: *local,
                        value,
                    });
                    if self.b.kernel().locals()[*local].len.is_none() {
                        self.known.insert(*local, value);
                    }
                }
                Stmt::StoreElem {
                    local,
                    index,
                    value,
                } => {
                    let (index, value) = (self.m(*index), self.m(*value));
                    self.b.stmt(Stmt::StoreElem {
                        local: *local,
                        index,
                        value,
                    });
                    self.known.remove(local);
                }
                Stmt::If {
                    cond,
                    accept,
                    reject,
                } => {
                    let c = self.m(*cond);
                    if let Expr::Bool(taken) = *self.b.expr(c) {
                        self.counts.add(Reason::ConstantIf);
                        self.block(if taken { accept } else { reject });
                        continue;
                    }
                    let saved = self.known.clone();
                    self.b.begin_block();
                    self.block(accept);
                    let a = self.b.end_block();
                    self.known = saved.clone();
                    self.b.begin_block();
                    self.block(reject);
                    let r = self.b.end_block();
                    self.known = saved;
                    self.forget(&[accept, reject]);
                    if a.is_empty() && r.is_empty() {
                        self.counts.add(Reason::EmptyIf);
                        continue;
                    }
                    self.b.stmt(Stmt::If {
                        cond: c,
                        accept: a,
                        reject: r,
                    });
                }
                Stmt::Loop {
                    body,
                    continuing,
                    span,
                } => {
                    if self.unroll && self.try_unroll(body, continuing) {
                        continue;
                    }
                    // What this loop hoists is computed before it, in this
                    // block: once the loop is emitted, a later visit of
                    // the same code (the next iteration of an enclosing
                    // loop being unrolled) must compute it again.
                    let outer_hoisted = self.hoist.then(|| self.hoisted.clone());
                    if self.hoist {
                        self.hoist(&[body, continuing]);
                    }
                    self.forget(&[body, continuing]);
                    let entry = self.known.clone();
                    self.b.begin_block();
                    self.block(body);
                    let bd = self.b.end_block();
                    // `continue` may come from anywhere in the body.
                    self.known = entry.clone();
                    self.b.begin_block();
                    self.block(continuing);
                    let ct = self.b.end_block();
                    self.known = entry;
                    self.b.stmt(Stmt::Loop {
                        body: bd,
                        continuing: ct,
                        span: *span,
                    });
                    if let Some(h) = outer_hoisted {
                        self.hoisted = h;
                    }
                }
                Stmt::Break | Stmt::Continue | Stmt::Printf { .. } | Stmt::Fail { .. } => {
                    if let Some(s) = s.map_leaf(|h| self.m(h)) {
                        self.b.stmt(s);
                    }
                }
            }
        }
    }

    /// Computes before a loop the expressions of its `blocks` that every
    /// iteration computes alike ([`loop_invariants`]), so the loop reads
    /// them. Every expression is pure and total (a division by zero is
    /// 0, a table index wraps), so one computed where an `if` inside the
    /// loop would have skipped it changes no result.
    fn hoist(&mut self, blocks: &[&Block]) {
        for h in loop_invariants(self.old, self.b.kernel(), blocks) {
            // An enclosing loop may have hoisted it already.
            if self.hoisted.contains(&h) {
                continue;
            }
            let free = matches!(
                self.old[h].expr,
                Expr::Float(_) | Expr::Int(_) | Expr::Bool(_) | Expr::Str(_) | Expr::Input(_)
            );
            self.expr(h);
            self.hoisted.insert(h);
            if !free {
                self.counts.add(Reason::LoopInvariantHoisted);
            }
        }
    }

    /// Unrolls `loop { body } continuing { continuing }` when its trip
    /// count is a constant: the iterations are simplified in place, and
    /// undone (the builder rolled back to a [`Checkpoint`], the pass's
    /// state restored) unless every exit test folded within the bounds.
    /// Returns whether it unrolled.
    fn try_unroll(&mut self, body: &Block, continuing: &Block) -> bool {
        let Some((head, exit, rest)) = exit_test(body) else {
            return false;
        };
        if leaves_loop(rest) || leaves_loop(continuing) {
            return false;
        }
        let outermost = self.work.is_none();
        if outermost {
            self.work = Some(MAX_UNROLL_WORK);
        }
        let before = Attempt::start(self, &[body, continuing]);
        let start = self.b.kernel().exprs().len();
        let mut trips = 0;
        let unrolled = loop {
            self.block(head);
            if self.out_of_work() {
                break false;
            }
            match *self.b.expr(self.m(exit)) {
                Expr::Bool(true) => break true,
                Expr::Bool(false) if trips < MAX_UNROLLED_TRIPS => {}
                _ => break false,
            }
            self.block(rest);
            self.block(continuing);
            trips += 1;
            if self.out_of_work()
                || self.b.kernel().exprs().len() - start > MAX_UNROLLED_EXPRS
                || self.stop.check().is_err()
            {
                break false;
            }
        };
        if outermost {
            self.work = None;
        }
        before.end(self, unrolled);
        if unrolled {
            self.counts.add(Reason::LoopUnrolled);
        }
        unrolled
    }
}

/// The state of a [`Simplify`] before an unrolling attempt: enough to
/// undo it, at the cost of the loop's size.
struct Attempt {
    checkpoint: Checkpoint,
    /// The translations of the loop's expressions.
    map: Vec<(H, Option<H>)>,
    known: HashMap<Handle<Local>, H>,
    hoisted: HashSet<H>,
    /// The rewrites counted before the attempt (the attempt's own are
    /// kept only if it unrolls).
    counts: Counts,
}

impl Attempt {
    fn start(s: &mut Simplify, blocks: &[&Block]) -> Attempt {
        let mut inside = Vec::new();
        for b in blocks {
            emitted_in(b, &mut inside);
        }
        Attempt {
            checkpoint: s.b.checkpoint(),
            map: inside.iter().map(|h| (*h, s.map[h.index()])).collect(),
            known: s.known.clone(),
            hoisted: s.hoisted.clone(),
            counts: std::mem::take(&mut *s.counts),
        }
    }

    /// Keeps the attempt's work (`keep`) or undoes it.
    fn end(self, s: &mut Simplify, keep: bool) {
        let attempt = std::mem::replace(&mut *s.counts, self.counts);
        if keep {
            s.counts.merge(&attempt);
            return;
        }
        s.b.rollback(self.checkpoint);
        for (h, v) in self.map {
            s.map[h.index()] = v;
        }
        s.known = self.known;
        s.hoisted = self.hoisted;
    }
}

/// The expressions emitted in a loop's `blocks` (nested blocks
/// included) whose value is the same in every iteration: no load of a
/// local the loop stores, no derivative (its value depends on which
/// lanes run it), no call of a helper that can stop (its loop budget
/// error must come only where the call runs), and every operand computed
/// before the loop or itself invariant. In handle order, operands first.
fn loop_invariants(old: &Arena<Expression>, k: &Kernel, blocks: &[&Block]) -> Vec<H> {
    let mut stores = Vec::new();
    let mut inside = Vec::new();
    for b in blocks {
        super::super::stores_in(b, &mut stores);
        emitted_in(b, &mut inside);
    }
    let stored: HashSet<Handle<Local>> = stores.into_iter().map(|(l, _)| l).collect();
    let emitted: HashSet<H> = inside.iter().copied().collect();
    inside.sort_by_key(|h| h.index());
    let mut invariant = HashSet::new();
    let mut out = Vec::new();
    for h in inside {
        let e = &old[h].expr;
        let movable = match e {
            Expr::Load(l) | Expr::LoadElem(l, _) => !stored.contains(l),
            Expr::Deriv { .. } => false,
            Expr::Call(f, _) => k
                .functions()
                .get(*f as usize)
                .is_some_and(|f| !f.body.can_stop()),
            _ => true,
        };
        if movable
            && e.operands()
                .iter()
                .all(|o| !emitted.contains(o) || invariant.contains(o))
        {
            invariant.insert(h);
            out.push(h);
        }
    }
    out
}

/// The expressions `b`'s emits compute, nested blocks included.
fn emitted_in(b: &[Stmt], out: &mut Vec<H>) {
    super::super::visit_stmts(b, &mut |s| {
        if let Stmt::Emit(start, end) = s {
            out.extend((*start..*end).map(|i| Handle::new(i as usize)));
        }
    });
}

/// A loop body's leading exit test: the emits before it, the condition
/// of its `if c { break }`, and the statements after it.
fn exit_test(body: &Block) -> Option<(&[Stmt], H, &[Stmt])> {
    let at = body.iter().position(|s| !matches!(s, Stmt::Emit(..)))?;
    match &body[at] {
        Stmt::If {
            cond,
            accept,
            reject,
        } if accept.as_slice() == [Stmt::Break] && reject.is_empty() => {
            Some((&body[..at], *cond, &body[at + 1..]))
        }
        _ => None,
    }
}

/// Whether a `break` or `continue` of the enclosing loop is in `b` (not
/// counting those of loops nested in it).
fn leaves_loop(b: &[Stmt]) -> bool {
    b.iter().any(|s| match s {
        Stmt::Break | Stmt::Continue => true,
        Stmt::If { accept, reject, .. } => leaves_loop(accept) || leaves_loop(reject),
        Stmt::Emit(..)
        | Stmt::Store { .. }
        | Stmt::StoreElem { .. }
        | Stmt::Loop { .. }
        | Stmt::Printf { .. }
        | Stmt::Fail { .. } => false,
    })
}
