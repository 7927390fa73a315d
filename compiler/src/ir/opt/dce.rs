//! Dead code: expressions nothing uses, stores to locals nothing reads
//! (a local that is not an output and that no live expression loads),
//! stores overwritten in the same block before any load of the local
//! (both run under the same lanes), and `if`s left without an effect. Loops stay (an endless one must
//! still reach the loop budget's error), as do `printf`, `Fail`, `break`
//! and `continue`.

use super::super::{Block, Builder, Expr, Expression, Handle, Kernel, Local, Stmt};
use super::Counts;
use std::collections::HashSet;

type H = Handle<Expression>;

/// Whether a statement of `b` has an effect, given the locals read.
fn effects(read: &HashSet<Handle<Local>>, dead: &HashSet<*const Stmt>, b: &Block) -> bool {
    b.iter().any(|s| match s {
        Stmt::Store { local, .. } | Stmt::StoreElem { local, .. } => {
            read.contains(local) && !dead.contains(&(s as *const Stmt))
        }
        Stmt::If { accept, reject, .. } => {
            effects(read, dead, accept) || effects(read, dead, reject)
        }
        Stmt::Loop { .. }
        | Stmt::Break
        | Stmt::Continue
        | Stmt::Printf { .. }
        | Stmt::Fail { .. } => true,
        Stmt::Emit(..) => false,
    })
}

/// The stores of `b` (and its nested blocks) that a later store of the
/// same block overwrites with no load of the local between; any other
/// statement between them keeps the first (it may read the local).
fn overwritten(k: &Kernel, b: &Block, out: &mut HashSet<*const Stmt>) {
    let mut pending: std::collections::HashMap<Handle<Local>, *const Stmt> = Default::default();
    for s in b {
        match s {
            Stmt::Emit(start, end) => {
                for i in *start as usize..*end as usize {
                    if let Expr::Load(l) | Expr::LoadElem(l, _) = k.exprs[Handle::new(i)].expr {
                        pending.remove(&l);
                    }
                }
            }
            Stmt::Store { local, .. } if k.locals[*local].len.is_none() => {
                if let Some(first) = pending.insert(*local, s as *const Stmt) {
                    out.insert(first);
                }
            }
            Stmt::If { accept, reject, .. } => {
                overwritten(k, accept, out);
                overwritten(k, reject, out);
                pending.clear();
            }
            Stmt::Loop {
                body, continuing, ..
            } => {
                overwritten(k, body, out);
                overwritten(k, continuing, out);
                pending.clear();
            }
            Stmt::Store { .. }
            | Stmt::StoreElem { .. }
            | Stmt::Break
            | Stmt::Continue
            | Stmt::Printf { .. }
            | Stmt::Fail { .. } => pending.clear(),
        }
    }
}

struct Liveness<'a> {
    k: &'a Kernel,
    /// Stores a later one overwrites.
    overwritten: &'a HashSet<*const Stmt>,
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

    fn roots(&mut self, b: &Block) {
        for s in b {
            match s {
                Stmt::Store { local, value }
                    if self.read.contains(local)
                        && !self.overwritten.contains(&(s as *const Stmt)) =>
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
                    if effects(&self.read, self.overwritten, accept)
                        || effects(&self.read, self.overwritten, reject)
                    {
                        self.mark(*cond);
                        self.roots(accept);
                        self.roots(reject);
                    }
                }
                Stmt::Loop {
                    body, continuing, ..
                } => {
                    self.roots(body);
                    self.roots(continuing);
                }
                Stmt::Printf { args, .. } => args.iter().for_each(|a| self.mark(*a)),
                Stmt::Fail { at, .. } => self.mark(*at),
                Stmt::Store { .. }
                | Stmt::StoreElem { .. }
                | Stmt::Emit(..)
                | Stmt::Break
                | Stmt::Continue => {}
            }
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
    overwritten(&k, &k.body, &mut dead_stores);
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
        lv.roots(&k.body);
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
    r.block(&body);
    let result = result.map(|h| r.map[h.index()].expect("the result is live"));
    (r.b.finish_block(), result)
}

struct Rebuild<'a, 'c> {
    old: &'a super::super::Arena<Expression>,
    b: Builder,
    map: Vec<Option<H>>,
    live: &'a [bool],
    read: &'a HashSet<Handle<Local>>,
    overwritten: &'a HashSet<*const Stmt>,
    counts: &'c mut Counts,
}

impl Rebuild<'_, '_> {
    fn m(&self, h: H) -> H {
        self.map[h.index()].expect("operands of live code are live")
    }

    fn block(&mut self, body: &Block) {
        for s in body {
            match s {
                Stmt::Emit(start, end) => {
                    for i in *start as usize..*end as usize {
                        if !self.live[i] {
                            self.counts.add("unused expression");
                            continue;
                        }
                        let h = Handle::new(i);
                        let e = self.old[h].expr.map_operands(|o| self.m(o));
                        self.map[i] = Some(self.b.push(e, self.old.span(h)));
                    }
                }
                Stmt::Store { local, value } => {
                    if !self.read.contains(local) {
                        self.counts.add("store to a local nothing reads");
                        continue;
                    }
                    if self.overwritten.contains(&(s as *const Stmt)) {
                        self.counts.add("store overwritten before a load");
                        continue;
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
                        self.counts.add("store to a local nothing reads");
                        continue;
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
                    if !effects(self.read, self.overwritten, accept)
                        && !effects(self.read, self.overwritten, reject)
                    {
                        self.counts.add("if without an effect");
                        continue;
                    }
                    let cond = self.m(*cond);
                    self.b.begin_block();
                    self.block(accept);
                    let a = self.b.end_block();
                    self.b.begin_block();
                    self.block(reject);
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
                    self.block(body);
                    let bd = self.b.end_block();
                    self.b.begin_block();
                    self.block(continuing);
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
}

/// Removes the helper functions that nothing calls any more (every call
/// folded away or dead), from the kernel's body down through the helpers
/// it calls, and renumbers the calls of those that stay. A backend would
/// otherwise compile them (the CPU backend and the GPU's shader compiler
/// both do), and `Size` would count their operations.
pub(super) fn dead_helpers(k: &mut Kernel, counts: &mut Counts) {
    fn calls(body: &Kernel) -> Vec<usize> {
        body.exprs
            .iter()
            .filter_map(|(_, e)| match e.expr {
                Expr::Call(f, _) => Some(f as usize),
                _ => None,
            })
            .collect()
    }
    let mut live = vec![false; k.functions.len()];
    let mut pending = calls(k);
    while let Some(f) = pending.pop() {
        if !std::mem::replace(&mut live[f], true) {
            pending.extend(calls(&k.functions[f].body));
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
            counts.add("helper nothing calls");
        }
    }
    let renumber = |body: &mut Kernel| {
        for e in &mut body.exprs.items {
            if let Expr::Call(f, _) = &mut e.expr {
                *f = renumbered[*f as usize].expect("a called helper is live");
            }
        }
    };
    renumber(k);
    let mut f = 0;
    k.functions.retain(|_| {
        f += 1;
        live[f - 1]
    });
    for f in &mut k.functions {
        renumber(&mut f.body);
    }
}
