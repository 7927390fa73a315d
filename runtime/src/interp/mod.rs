//! The IR interpreter: runs a kernel over a batch of shading points at
//! once, structure-of-arrays, with lane masks for divergent control flow.
//!
//! It is the oracle the GPU backend is checked against, so it follows the
//! IR semantics of `salt_compiler::ir` exactly: f32 arithmetic by default
//! (f64 on request), `mod(a, b) = a - b * floor(a / b)`, clamped array
//! indices, IEEE division. Where it cannot match a GPU bit for bit
//! (transcendentals, fused multiply-add) the differential tests bound the
//! difference.
//!
//! Speed: every expression owns a register of `width * lanes` values, or
//! `width` values when it is the same in every lane (constants, uniform
//! parameters and what is computed from them only); each operation is one
//! tight loop over the lanes, so dispatch costs are paid once per batch.
//! Registers and locals are allocated once per machine and reused.

// Lane loops index several SoA arrays by the same lane; iterator chains
// over four or five zipped slices would hide that.
#![allow(clippy::needless_range_loop)]

mod eval;

pub use salt_compiler::ir::scalar::Real;

use crate::kernel::strings::RunStrings;
use crate::kernel::{RunError, RunOptions};
use salt_compiler::diag::Span;
use salt_compiler::ir::{Block, Expr, Expression, Handle, Kernel, Local, Stmt, Ty, UnaryOp};
use salt_compiler::noise::reference::OlanoTexture;
use std::sync::Arc;

/// Values of one kernel input for a batch.
#[derive(Clone, Debug)]
pub enum InputData<R> {
    /// `width * n` values, component-major (all x, then all y, ...).
    Varying(Vec<R>),
    /// `width` values shared by every lane.
    Uniform(Vec<R>),
}

/// A batch of shading points (lanes are independent: derivatives come
/// from tangent inputs, not from neighbouring lanes).
pub struct Batch<R> {
    pub n: usize,
    /// One entry per kernel input, in `Kernel::inputs` order.
    pub inputs: Vec<InputData<R>>,
    /// A stable id per lane (pixel index * samples + sample) for `random()`.
    pub point_ids: Vec<u32>,
}

/// One step of lane 0's execution, in order (see [`RunOptions::trace`]).
#[derive(Clone, Debug, PartialEq)]
pub enum TraceEvent {
    /// A store to a local; `span` is the stored expression's.
    Assign {
        local: Handle<Local>,
        /// The element, for arrays.
        index: Option<i32>,
        span: Span,
        value: Vec<f64>,
    },
    /// An `if` and the way it went; for a loop's test (`loop_test`),
    /// `taken` means the loop goes on.
    Branch {
        span: Span,
        taken: bool,
        loop_test: bool,
    },
    /// A loop finished after `iterations` passes of its body.
    Loop { span: Span, iterations: u64 },
    /// The first expression whose value was NaN or infinite.
    NonFinite { span: Span, value: Vec<f64> },
    /// A `printf` line.
    Print(String),
    /// The trace stopped recording here, after `limit` events
    /// ([`RunOptions::max_trace_events`]).
    Truncated { limit: usize },
}

/// The outputs of a batch: one SoA vector per `Kernel::outputs` entry, and
/// `printf` lines.
pub struct BatchResult<R> {
    pub outputs: Vec<Vec<R>>,
    pub printed: Vec<(usize, String)>,
    /// Lane 0's trace when [`RunOptions::trace`] is set.
    pub trace: Vec<TraceEvent>,
}

#[derive(Default, Clone)]
pub(crate) struct Reg<R> {
    vals: Vec<R>,
    ints: Vec<i32>,
    uniform: bool,
}

struct LoopState {
    broke: Vec<bool>,
    continued: Vec<bool>,
}

/// Reusable interpreter state for one kernel (one per thread).
pub struct Machine<'k, R> {
    k: &'k Kernel,
    n: usize,
    regs: Vec<Reg<R>>,
    locals: Vec<Reg<R>>,
    loops: Vec<LoopState>,
    opts: RunOptions,
    printed: Vec<(usize, String)>,
    point_ids: Vec<u32>,
    /// Machines for the kernel's helper functions, created on first call.
    subs: Vec<Option<Box<Machine<'k, R>>>>,
    /// The noise textures of the top-level kernel.
    noise_tex: Vec<Arc<OlanoTexture>>,
    trace: Vec<TraceEvent>,
    seen_nonfinite: bool,
    /// Loop iterations of this run so far (all loops together).
    iterations: u64,
    /// The kernel's strings and those built as it runs (shared with the
    /// helper functions' machines).
    pub(crate) strings: Arc<RunStrings>,
}

/// The bytes of working memory a machine running `k` over `n` lanes of
/// `R` takes at most: a register per expression and each local, at
/// their full width in every lane, for the kernel and each helper it
/// calls (each helper has its machine).
pub fn working_memory<R: Real>(k: &Kernel, n: usize) -> usize {
    fn values(k: &Kernel) -> usize {
        let regs: usize = k.exprs().iter().map(|(_, e)| e.ty.width().max(1)).sum();
        let locals: usize = k
            .locals()
            .iter()
            .map(|(_, l)| l.ty.width().max(1) * l.len.unwrap_or(1) as usize)
            .sum();
        let helpers: usize = k.functions().iter().map(|f| values(&f.body)).sum();
        regs + locals + helpers
    }
    values(k)
        .saturating_mul(n)
        .saturating_mul(std::mem::size_of::<R>().max(std::mem::size_of::<i32>()))
}

/// Runs a kernel on one batch.
pub fn run<R: Real>(
    k: &Kernel,
    batch: &Batch<R>,
    opts: &RunOptions,
) -> Result<BatchResult<R>, RunError> {
    Machine::new(k, opts.clone()).run(batch)
}

impl<'k, R: Real> Machine<'k, R> {
    pub fn new(k: &'k Kernel, opts: RunOptions) -> Machine<'k, R> {
        Machine {
            k,
            n: 0,
            regs: vec![
                Reg {
                    vals: Vec::new(),
                    ints: Vec::new(),
                    uniform: true
                };
                k.exprs().len()
            ],
            locals: vec![Reg::default(); k.locals().len()],
            loops: Vec::new(),
            opts,
            printed: Vec::new(),
            point_ids: Vec::new(),
            subs: Vec::new(),
            noise_tex: k
                .noise_textures()
                .iter()
                .map(|t| salt_compiler::noise::reference::texture(t.texels_per_unit))
                .collect(),
            trace: Vec::new(),
            seen_nonfinite: false,
            iterations: 0,
            strings: Arc::new(RunStrings::new(k.strings())),
        }
    }

    /// Runs a helper function's body and returns its result register.
    pub(crate) fn run_function(
        &mut self,
        batch: &Batch<R>,
        result: usize,
    ) -> Result<Reg<R>, RunError> {
        self.n = batch.n;
        let mut mask = vec![true; batch.n];
        let body = self.k.body();
        self.exec(body, &mut mask, batch)?;
        Ok(self.regs[result].clone())
    }

    fn check_deadline(&self) -> Result<(), RunError> {
        match self.opts.deadline {
            Some(d) if std::time::Instant::now() > d => Err(RunError::TimeLimit),
            Some(_) | None => Ok(()),
        }
    }

    pub fn run(&mut self, batch: &Batch<R>) -> Result<BatchResult<R>, RunError> {
        let n = batch.n;
        self.n = n;
        self.printed.clear();
        self.trace.clear();
        self.seen_nonfinite = false;
        self.iterations = 0;
        self.point_ids.clear();
        self.point_ids.extend_from_slice(&batch.point_ids);
        self.check_deadline()?;
        let needed = working_memory::<R>(self.k, n);
        if needed > self.opts.max_memory {
            return Err(RunError::Memory {
                needed,
                limit: self.opts.max_memory,
            });
        }
        if batch.inputs.len() < self.k.inputs().len() {
            return Err(RunError::MissingInput(
                self.k.inputs()[batch.inputs.len()].name(),
            ));
        }
        for (h, l) in self.k.locals().iter() {
            let size = l.ty.width() * l.len.unwrap_or(1) as usize * n;
            let reg = &mut self.locals[h.index()];
            if l.ty == Ty::Int {
                reg.ints.clear();
                reg.ints.resize(size, 0);
            } else {
                reg.vals.clear();
                reg.vals.resize(size, R::default());
            }
            reg.uniform = false;
        }
        let mut mask = vec![true; n];
        let body = self.k.body();
        self.exec(body, &mut mask, batch)?;
        let mut outputs = Vec::new();
        for o in self.k.outputs() {
            outputs.push(self.locals[o.local.index()].vals.clone());
        }
        Ok(BatchResult {
            outputs,
            printed: std::mem::take(&mut self.printed),
            trace: std::mem::take(&mut self.trace),
        })
    }

    fn exec(
        &mut self,
        block: &'k Block,
        mask: &mut Vec<bool>,
        batch: &Batch<R>,
    ) -> Result<(), RunError> {
        for s in block {
            if !mask.iter().any(|m| *m) {
                return Ok(());
            }
            match s {
                Stmt::Emit(a, b) => {
                    for i in *a..*b {
                        self.eval(i as usize, batch)?;
                        if self.opts.trace && !self.seen_nonfinite && mask[0] {
                            self.check_finite(i as usize);
                        }
                    }
                }
                Stmt::Store { local, value } => {
                    self.store(local.index(), None, value.index(), mask);
                    if self.opts.trace && mask[0] {
                        self.trace_assign(*local, None, *value);
                    }
                }
                Stmt::StoreElem {
                    local,
                    index,
                    value,
                } => {
                    self.store(local.index(), Some(index.index()), value.index(), mask);
                    if self.opts.trace && mask[0] {
                        let r = &self.regs[index.index()];
                        let i = r.ints[0];
                        self.trace_assign(*local, Some(i), *value);
                    }
                }
                Stmt::If {
                    cond,
                    accept,
                    reject,
                } => {
                    let c = &self.regs[cond.index()];
                    let mut m1: Vec<bool> =
                        (0..self.n).map(|i| mask[i] && eval::truth(c, i)).collect();
                    let mut m2: Vec<bool> = (0..self.n).map(|i| mask[i] && !m1[i]).collect();
                    if self.opts.trace && mask[0] {
                        // A loop's test is lowered as `if (!cond) break`.
                        let test = match (&self.k.exprs()[*cond].expr, accept.as_slice()) {
                            (Expr::Unary(UnaryOp::Not, c), [Stmt::Break]) => Some(*c),
                            _ => None,
                        };
                        self.record(TraceEvent::Branch {
                            span: self.k.exprs().span(test.unwrap_or(*cond)),
                            taken: m1[0] != test.is_some(),
                            loop_test: test.is_some(),
                        });
                    }
                    if m1.iter().any(|b| *b) {
                        self.exec(accept, &mut m1, batch)?;
                    }
                    if m2.iter().any(|b| *b) {
                        self.exec(reject, &mut m2, batch)?;
                    }
                    for i in 0..self.n {
                        mask[i] = m1[i] || m2[i];
                    }
                }
                Stmt::Loop {
                    body,
                    continuing,
                    span,
                } => {
                    let n = self.n;
                    self.loops.push(LoopState {
                        broke: vec![false; n],
                        continued: vec![false; n],
                    });
                    let mut active = mask.clone();
                    let mut lane0 = 0u64;
                    while active.iter().any(|b| *b) {
                        // One budget for every iteration of every loop in
                        // the run, so nested loops are bounded too.
                        self.iterations += 1;
                        lane0 += u64::from(active[0]);
                        self.check_deadline()?;
                        if self.iterations > self.opts.max_loop_iterations {
                            self.loops.pop();
                            return Err(RunError::EndlessLoop {
                                span: *span,
                                limit: self.opts.max_loop_iterations,
                            });
                        }
                        self.exec(body, &mut active, batch)?;
                        let st = self.loops.last_mut().expect("loop");
                        for i in 0..n {
                            if st.continued[i] {
                                active[i] = true;
                                st.continued[i] = false;
                            }
                        }
                        if !continuing.is_empty() && active.iter().any(|b| *b) {
                            self.exec(continuing, &mut active, batch)?;
                        }
                    }
                    let st = self.loops.pop().expect("loop");
                    if self.opts.trace && mask[0] {
                        self.record(TraceEvent::Loop {
                            span: *span,
                            iterations: lane0,
                        });
                    }
                    *mask = st.broke;
                }
                Stmt::Break | Stmt::Continue => {
                    let st = self.loops.last_mut().expect("break inside a loop");
                    let target = if matches!(s, Stmt::Break) {
                        &mut st.broke
                    } else {
                        &mut st.continued
                    };
                    for i in 0..self.n {
                        if mask[i] {
                            target[i] = true;
                            mask[i] = false;
                        }
                    }
                }
                Stmt::Fail { message, at } => {
                    if mask.iter().any(|m| *m) {
                        return Err(RunError::Failed {
                            span: self.k.exprs().span(*at),
                            message: message.clone(),
                        });
                    }
                }
                Stmt::Printf { format, args } => {
                    if self.opts.printf {
                        for lane in 0..self.n {
                            if mask[lane] {
                                let text = self.format_lane(format, args, lane);
                                if self.opts.trace && lane == 0 {
                                    self.record(TraceEvent::Print(text.clone()));
                                }
                                self.printed.push((lane, text));
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Adds `e` to the trace, or ends the trace with
    /// [`TraceEvent::Truncated`] once it holds
    /// [`RunOptions::max_trace_events`] events.
    fn record(&mut self, e: TraceEvent) {
        let limit = self.opts.max_trace_events;
        match self.trace.len().cmp(&limit) {
            std::cmp::Ordering::Less => self.trace.push(e),
            std::cmp::Ordering::Equal => self.trace.push(TraceEvent::Truncated { limit }),
            std::cmp::Ordering::Greater => {}
        }
    }

    /// Lane 0's components of a register (floats; ints converted).
    fn lane0(&self, reg: &Reg<R>, width: usize, int: bool) -> Vec<f64> {
        if int {
            return vec![reg.ints.first().copied().unwrap_or(0) as f64];
        }
        let stride = if reg.uniform { 1 } else { self.n };
        (0..width)
            .map(|c| reg.vals.get(c * stride).map_or(0.0, |v| v.to_f64()))
            .collect()
    }

    fn trace_assign(
        &mut self,
        local: Handle<Local>,
        index: Option<i32>,
        value: Handle<Expression>,
    ) {
        let ty = self.k.exprs()[value].ty;
        let v = self.lane0(&self.regs[value.index()], ty.width(), ty == Ty::Int);
        self.record(TraceEvent::Assign {
            local,
            index,
            span: self.k.exprs().span(value),
            value: v,
        });
    }

    fn check_finite(&mut self, i: usize) {
        let h = Handle::<Expression>::new(i);
        let ty = self.k.exprs()[h].ty;
        if !matches!(ty, Ty::Float | Ty::Vec3) {
            return;
        }
        let v = self.lane0(&self.regs[i], ty.width(), false);
        if v.iter().any(|x| !x.is_finite()) {
            self.seen_nonfinite = true;
            self.trace.push(TraceEvent::NonFinite {
                span: self.k.exprs().span(h),
                value: v,
            });
        }
    }

    fn store(&mut self, local: usize, index: Option<usize>, value: usize, mask: &[bool]) {
        let n = self.n;
        let l = &self.k.locals()[salt_compiler::ir::Handle::new(local)];
        let (ty, len) = (l.ty, l.len.unwrap_or(1) as usize);
        let w = ty.width();
        let v = &self.regs[value];
        let dst = &mut self.locals[local];
        if let Some(ix) = index {
            let r = &self.regs[ix];
            for lane in 0..n {
                if !mask[lane] {
                    continue;
                }
                let i = if r.uniform { r.ints[0] } else { r.ints[lane] };
                let e = i.clamp(0, len as i32 - 1) as usize;
                let src = if v.uniform { 0 } else { lane };
                if ty == Ty::Int {
                    dst.ints[e * n + lane] = v.ints[src];
                } else {
                    let vn = if v.uniform { 1 } else { n };
                    for c in 0..w {
                        dst.vals[(e * w + c) * n + lane] = v.vals[c * vn + src];
                    }
                }
            }
            return;
        }
        let full = mask.iter().all(|m| *m);
        if ty == Ty::Int {
            let d = &mut dst.ints[..n];
            match (v.uniform, full) {
                (true, true) => d.fill(v.ints[0]),
                (false, true) => d.copy_from_slice(&v.ints[..n]),
                (u, false) => {
                    for lane in 0..n {
                        if mask[lane] {
                            d[lane] = v.ints[if u { 0 } else { lane }];
                        }
                    }
                }
            }
            return;
        }
        for c in 0..w {
            let d = &mut dst.vals[c * n..(c + 1) * n];
            match (v.uniform, full) {
                (true, true) => d.fill(v.vals[c]),
                (false, true) => d.copy_from_slice(&v.vals[c * n..(c + 1) * n]),
                (true, false) => {
                    let x = v.vals[c];
                    for (o, m) in d.iter_mut().zip(mask) {
                        if *m {
                            *o = x;
                        }
                    }
                }
                (false, false) => {
                    for ((o, x), m) in d.iter_mut().zip(&v.vals[c * n..(c + 1) * n]).zip(mask) {
                        if *m {
                            *o = *x;
                        }
                    }
                }
            }
        }
    }

    fn format_lane(
        &self,
        format: &str,
        args: &[salt_compiler::ir::Handle<salt_compiler::ir::Expression>],
        lane: usize,
    ) -> String {
        self.strings.format(format, &self.lane_args(args, lane))
    }

    /// The values of `args` in `lane`, for a format: a string's id, or
    /// a number's components.
    pub(super) fn lane_args(
        &self,
        args: &[salt_compiler::ir::Handle<salt_compiler::ir::Expression>],
        lane: usize,
    ) -> Vec<Result<usize, Vec<f64>>> {
        args.iter()
            .map(|h| {
                let reg = &self.regs[h.index()];
                let ty = self.k.exprs()[*h].ty;
                let (vn, li) = if reg.uniform { (1, 0) } else { (self.n, lane) };
                match ty {
                    Ty::Str => Ok(reg.vals[li].to_f64() as usize),
                    Ty::Int => Err(vec![reg.ints[li] as f64]),
                    t => Err((0..t.width())
                        .map(|c| reg.vals[c * vn + li].to_f64())
                        .collect()),
                }
            })
            .collect()
    }
}
