//! Dead code: expressions nothing uses, stores to locals nothing reads
//! (a local that is not an output and that no live expression loads),
//! stores overwritten in the same block before any load of the local
//! (both run under the same lanes), and `if`s left without an effect. Loops stay (an endless one must
//! still reach the loop budget's error), as do `printf`, `Fail`, `break`
//! and `continue`.

use super::super::{Block, Builder, Expr, Expression, Handle, Kernel, Local, Stmt};
use super::Counts;
use super::Reason;
use std::collections::HashSet;

type H = Handle<Expression>;

/// A statement's place in a preorder walk of the body (a statement before
/// the blocks nested in it): every walk of this pass counts statements
/// alike, dropped ones included, so an id names one statement in all of
/// them (where an address would depend on where the body lives).
type StmtId = usize;

/// The statements of `b`, nested ones included.
fn count(b: &Block) -> usize {
    b.iter().map(|s| 1 + nested(s)).sum()
}

/// The statements nested in `s`.
fn nested(s: &Stmt) -> usize {
    match s {
        Stmt::If { accept, reject, .. } => count(accept) + count(reject),
        Stmt::Loop {
            body, continuing, ..
        } => count(body) + count(continuing),
        Stmt::Emit(..)
        | Stmt::Store { .. }
        | Stmt::StoreElem { .. }
        | Stmt::Break
        | Stmt::Continue
        | Stmt::Printf { .. }
        | Stmt::Fail { .. } => 0,
    }
}

/// Whether a statement of `b` (whose first statement is `first`) has an
/// effect, given the locals read and the stores overwritten.
fn effects(
    read: &HashSet<Handle<Local>>,
    dead: &HashSet<StmtId>,
    b: &Block,
    first: StmtId,
) -> bool {
    let mut id = first;
    for s in b {
        let this = id;
        id += 1;
        let effect = match s {
            Stmt::Store { local, .. } | Stmt::StoreElem { local, .. } => {
                read.contains(local) && !dead.contains(&this)
            }
            Stmt::If { accept, reject, .. } => {
                effects(read, dead, accept, id) || effects(read, dead, reject, id + count(accept))
            }
            Stmt::Loop { .. }
            | Stmt::Break
            | Stmt::Continue
            | Stmt::Printf { .. }
            | Stmt::Fail { .. } => true,
            Stmt::Emit(..) => false,
        };
        if effect {
            return true;
        }
        id += nested(s);
    }
    false
}

/// The stores of `b` (first statement `first`; nested blocks included)
/// that a later store of the same block overwrites with no load of the
/// local between; any other statement between them keeps the first (it
/// may read the local).
fn overwritten(k: &Kernel, b: &Block, first: StmtId, out: &mut HashSet<StmtId>) {
    let mut pending: std::collections::HashMap<Handle<Local>, StmtId> = Default::default();
    let mut id = first;
    for s in b {
        let this = id;
        id += 1;
        match s {
            Stmt::Emit(start, end) => {
                for i in *start as usize..*end as usize {
                    if let Expr::Load(l) | Expr::LoadElem(l, _) = k.exprs[Handle::new(i)].expr {
                        pending.remove(&l);
                    }
                }
            }
            Stmt::Store { local, .. } if k.locals[*local].len.is_none() => {
                if let Some(earlier) = pending.insert(*local, this) {
                    out.insert(earlier);
                }
            }
            Stmt::If { accept, reject, .. } => {
                overwritten(k, accept, id, out);
                overwritten(k, reject, id + count(accept), out);
                pending.clear();
            }
            Stmt::Loop {
                body, continuing, ..
            } => {
                overwritten(k, body, id, out);
                overwritten(k, continuing, id + count(body), out);
                pending.clear();
            }
            Stmt::Store { .. }
            | Stmt::StoreElem { .. }
            | Stmt::Break
            | Stmt::Continue
            | Stmt::Printf { .. }
            | Stmt::Fail { .. } => pending.clear(),
        }
        id += nested(s);
    }
}

struct Liveness<'a> {
    k: &'a Kernel,
    /// Stores a later one overwrites.
    overwritten: &'a HashSet<StmtId>,
    live: Vec<bool>,
    read: HashSet<Handle<Local>>,
}

impl Liveness<'_> {
    fn mark(&mut self, h: H) {
        let mut stack = vec![h];
        while let Some(h) = stack.pop() {
            if std::mem::replace(&mut self.live[h.index()], true) {
                continue;
            }
            stack.extend(self.k.exprs[h].expr.operands());
        }
    }

    /// Marks what the effects of `b` (first statement `first`) need.
    fn roots(&mut self, b: &Block, first: StmtId) {
        let mut id = first;
        for s in b {
            let this = id;
            id += 1;
            match s {
                Stmt::Store { local, value }
                    if self.read.contains(local) && !self.overwritten.contains(&this) =>
                {
                    self.mark(*value)
                }
                Stmt::StoreElem {
                    local,
                    index,
                    value,
                } if self.read.contains(local) => {
                    self.mark(*index);
                    self.mark(*value);
                }
                Stmt::If {
                    cond,
                    accept,
                    reject,
                } => {
                    let r = id + count(accept);
                    if effects(&self.read, self.overwritten, accept, id)
                        || effects(&self.read, self.overwritten, reject, r)
                    {
                        self.mark(*cond);
                        self.roots(accept, id);
                        self.roots(reject, r);
                    }
                }
                Stmt::Loop {
                    body, continuing, ..
                } => {
                    self.roots(body, id);
                    self.roots(continuing, id + count(body));
                }
                Stmt::Printf { args, .. } => args.iter().for_each(|a| self.mark(*a)),
                Stmt::Fail { at, .. } => self.mark(*at),
                Stmt::Store { .. }
                | Stmt::StoreElem { .. }
                | Stmt::Emit(..)
                | Stmt::Break
                | Stmt::Continue => {}
            }
            id += nested(s);
        }
    }
}

/// Removes `k`'s dead code (`result`: a helper's value, which is live).
pub(super) fn run(k: Kernel, result: Option<H>, counts: &mut Counts) -> (Kernel, Option<H>) {
    let outputs: HashSet<Handle<Local>> = k.outputs.iter().map(|o| o.local).collect();
    let loaded = |live: &[bool]| -> HashSet<Handle<Local>> {
        let mut read = outputs.clone();
        for (h, e) in k.exprs.iter() {
            if let (true, Expr::Load(l) | Expr::LoadElem(l, _)) = (live[h.index()], &e.expr) {
                read.insert(*l);
            }
        }
        read
    };
    let mut dead_stores = HashSet::new();
    overwritten(&k, &k.body, 0, &mut dead_stores);
    let mut lv = Liveness {
        k: &k,
        overwritten: &dead_stores,
        live: vec![true; k.exprs.len()],
        read: HashSet::new(),
    };
    lv.read = loaded(&lv.live);
    // Fewer locals read means fewer live stores, and so fewer live
    // expressions: iterate to the fixed point.
    loop {
        lv.live = vec![false; k.exprs.len()];
        if let Some(r) = result {
            lv.mark(r);
        }
        lv.roots(&k.body, 0);
        let read = loaded(&lv.live);
        if read == lv.read {
            break;
        }
        lv.read = read;
    }
    let (live, read) = (lv.live, lv.read);
    let (b, old, body) = Builder::rebuild(k);
    let mut r = Rebuild {
        old: &old,
        b,
        map: vec![None; old.len()],
        live: &live,
        read: &read,
        overwritten: &dead_stores,
        counts,
    };
    r.block(&body, 0);
    let result = result.map(|h| r.map[h.index()].expect("the result is live"));
    (r.b.finish_block(), result)
}

struct Rebuild<'a, 'c> {
    old: &'a super::super::Arena<Expression>,
    b: Builder,
    map: Vec<Option<H>>,
    live: &'a [bool],
    read: &'a HashSet<Handle<Local>>,
    overwritten: &'a HashSet<StmtId>,
    counts: &'c mut Counts,
}

impl Rebuild<'_, '_> {
    fn m(&self, h: H) -> H {
        self.map[h.index()].expect("operands of live code are live")
    }

    /// Re-emits the live code of `body` (first statement `first`).
    fn block(&mut self, body: &Block, first: StmtId) {
        let mut id = first;
        for s in body {
            let this = id;
            id += 1;
            self.stmt(s, this, id);
            id += nested(s);
        }
    }

    /// Re-emits statement `s` (id `this`; its nested statements start at
    /// `inner`) if it is live.
    fn stmt(&mut self, s: &Stmt, this: StmtId, inner: StmtId) {
        match s {
            Stmt::Emit(start, end) => {
                for i in *start as usize..*end as usize {
                    if !self.live[i] {
                        self.counts.add(Reason::UnusedExpression);
                        continue;
                    }
                    let h = Handle::new(i);
                    let e = self.old[h].expr.map_operands(|o| self.m(o));
                    self.map[i] = Some(self.b.push(e, self.old.span(h)));
                }
            }
            Stmt::Store { local, value } => {
                if !self.read.contains(local) {
                    self.counts.add(Reason::UnreadStore);
                    return;
                }
                if self.overwritten.contains(&this) {
                    self.counts.add(Reason::OverwrittenStore);
                    return;
                }
                let value = self.m(*value);
                self.b.stmt(Stmt::Store {
                    local: *local,
                    value,
                });
            }
            Stmt::StoreElem {
                local,
                index,
                value,
            } => {
                if !self.read.contains(local) {
                    self.counts.add(Reason::UnreadStore);
                    return;
                }
                let (index, value) = (self.m(*index), self.m(*value));
                self.b.stmt(Stmt::StoreElem {
                    local: *local,
                    index,
                    value,
                });
            }
            Stmt::If {
                cond,
                accept,
                reject,
            } => {
                let r = inner + count(accept);
                if !effects(self.read, self.overwritten, accept, inner)
                    && !effects(self.read, self.overwritten, reject, r)
                {
                    self.counts.add(Reason::IfWithoutEffect);
                    return;
                }
                let cond = self.m(*cond);
                self.b.begin_block();
                self.block(accept, inner);
                let a = self.b.end_block();
                self.b.begin_block();
                self.block(reject, r);
                let r = self.b.end_block();
                self.b.stmt(Stmt::If {
                    cond,
                    accept: a,
                    reject: r,
                });
            }
            Stmt::Loop {
                body,
                continuing,
                span,
            } => {
                self.b.begin_block();
                self.block(body, inner);
                let bd = self.b.end_block();
                self.b.begin_block();
                self.block(continuing, inner + count(body));
                let ct = self.b.end_block();
                self.b.stmt(Stmt::Loop {
                    body: bd,
                    continuing: ct,
                    span: *span,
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

/// Removes the helper functions that nothing calls any more (every call
/// folded away or dead), and renumbers the kernel's calls of those that
/// stay. A backend would
/// otherwise compile them (the CPU backend and the GPU's shader compiler
/// both do), and `Size` would count their operations.
pub(super) fn dead_helpers(k: &mut Kernel, counts: &mut Counts) {
    // Only the kernel calls (helpers call nothing: the validator's rule).
    let mut live = vec![false; k.functions.len()];
    for (_, e) in k.exprs.iter() {
        if let Expr::Call(f, _) = e.expr {
            live[f as usize] = true;
        }
    }
    if live.iter().all(|l| *l) {
        return;
    }
    let mut renumbered = vec![None; live.len()];
    let mut next = 0;
    for (f, l) in live.iter().enumerate() {
        if *l {
            renumbered[f] = Some(next);
            next += 1;
        } else {
            counts.add(Reason::UncalledHelper);
        }
    }
    for e in &mut k.exprs.items {
        if let Expr::Call(f, _) = &mut e.expr {
            *f = renumbered[*f as usize].expect("a called helper is live");
        }
    }
    let mut f = 0;
    k.functions.retain(|_| {
        f += 1;
        live[f - 1]
    });
}
