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
//!   positions when `merge` is set (-O2).

use super::super::{Arena, Block, Builder, Expr, Expression, Handle, Kernel, Local, Stmt};
use super::fold;
use super::rules::{self, Rewrite};
use super::Counts;
use std::collections::{HashMap, HashSet};

type H = Handle<Expression>;

/// Rewrites `k` (and the handle `result` of a helper's value).
pub(super) fn run(
    k: Kernel,
    result: Option<H>,
    merge: bool,
    counts: &mut Counts,
) -> (Kernel, Option<H>) {
    let (mut b, old, body) = Builder::rebuild(k);
    if merge {
        b.merge_positions();
    }
    let mut s = Simplify {
        map: vec![None; old.len()],
        old: &old,
        b,
        known: HashMap::new(),
        counts,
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

    fn expr(&mut self, h: H) {
        let e = &self.old[h];
        let span = self.old.span(h);
        let ty = e.ty;
        if let Expr::Load(l) = e.expr {
            if let Some(v) = self.known.get(&l) {
                self.map[h.index()] = Some(*v);
                self.counts.add("load of a known value");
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
            self.counts.add("constant folded");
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
            self.counts.add("equal to an earlier expression");
        }
        h
    }

    fn block(&mut self, body: &Block) {
        for s in body {
            match s {
                Stmt::Emit(start, end) => {
                    for i in *start..*end {
                        self.expr(Handle::new(i as usize));
                    }
                }
                Stmt::Store { local, value } => {
                    let value = self.m(*value);
                    if self.known.get(local) == Some(&value) {
                        self.counts.add("store of the value the local holds");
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
                        self.counts.add("if on a constant condition");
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
                        self.counts.add("if with empty arms");
                        continue;
                    }
                    self.b.stmt(Stmt::If {
                        cond: c,
                        accept: a,
                        reject: r,
                    });
                }
                Stmt::Loop { body, continuing } => {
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
                    });
                }
                Stmt::Break | Stmt::Continue | Stmt::Printf { .. } | Stmt::Fail { .. } => {
                    if let Some(s) = s.map_leaf(|h| self.m(h)) {
                        self.b.stmt(s);
                    }
                }
            }
        }
    }
}
