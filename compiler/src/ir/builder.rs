//! The one way to build IR: lowering, `ir::deriv`, the noise expansion
//! and the [`library`](super::library) all append through a [`Builder`].
//!
//! - **Types are inferred**: [`Builder::push`] asks the
//!   [`typifier`](super::typifier) for the type an expression yields. An
//!   ill-typed expression is recorded (the first error is kept) and
//!   reported by [`Builder::finish`]'s validation, never a panic.
//! - **Value numbering**: pushing an expression equal to one already
//!   emitted from the same source position, in the current block or an
//!   enclosing one, returns that one ([`Expr`]'s equality compares floats
//!   by bits). So a library function's or a noise expansion's repeated
//!   parts are built once, while expressions from different positions stay
//!   apart, and the debugger's spans stay exact (merging those is the
//!   optimizer's value numbering). Loads are never shared (a store may
//!   come between them); nothing emitted in a block that has ended is
//!   reused (it is out of scope there).
//! - **Emission**: expressions are emitted in ranges; a statement
//!   ([`Builder::stmt`]) or a block boundary closes the pending range,
//!   so every expression is covered by exactly one `Emit`.

use super::typifier::{self, Context, TypeError};
use super::{
    Block, Expr, Expression, Function, Handle, Input, InputKind, Kernel, Local, MathFn,
    NoiseTexture, Output, Stmt, Table, Ty,
};
use crate::diag::Span;
use std::collections::HashMap;

type H = Handle<Expression>;

/// A kernel under construction and where its code is being appended.
#[derive(Clone)]
pub struct Builder {
    k: Kernel,
    /// Open blocks, innermost last.
    blocks: Vec<Block>,
    /// First expression not yet covered by an `Emit`.
    emit_start: u32,
    numbered: HashMap<(Expr, Span), H>,
    /// Expressions numbered in each open block (forgotten when it ends).
    numbered_in: Vec<Vec<(Expr, Span)>>,
    /// The first ill-typed expression pushed.
    type_error: Option<(u32, TypeError)>,
    /// Number equal expressions from different source positions as one
    /// (the optimizer's global value numbering); the first one's span
    /// is kept.
    merge_positions: bool,
}

impl Builder {
    /// A builder for kernel (or helper function body) `name`.
    pub fn new(name: impl Into<String>) -> Builder {
        Builder {
            k: Kernel {
                name: name.into(),
                ..Kernel::default()
            },
            blocks: vec![Vec::new()],
            emit_start: 0,
            numbered: HashMap::new(),
            numbered_in: vec![Vec::new()],
            type_error: None,
            merge_positions: false,
        }
    }

    /// The kernel as built so far.
    pub fn kernel(&self) -> &Kernel {
        &self.k
    }

    pub fn ty(&self, h: H) -> Ty {
        self.k.exprs[h].ty
    }

    pub fn expr(&self, h: H) -> &Expr {
        &self.k.exprs[h].expr
    }

    /// Appends `expr` (or returns the equal expression already in scope).
    pub fn push(&mut self, expr: Expr, span: Span) -> H {
        let numbered = !matches!(expr, Expr::Load(_) | Expr::LoadElem(..));
        let key_span = if self.merge_positions {
            Span::default()
        } else {
            span
        };
        let key = (expr, key_span);
        if numbered {
            if let Some(h) = self.numbered.get(&key) {
                return *h;
            }
        }
        let expr = key.0;
        let ty = self.type_of(&expr);
        let h = self.k.exprs.append(
            Expression {
                expr: expr.clone(),
                ty,
            },
            span,
        );
        if numbered {
            self.numbered.insert((expr.clone(), key_span), h);
            self.numbered_in
                .last_mut()
                .expect("a block")
                .push((expr, key_span));
        }
        h
    }

    fn type_of(&mut self, expr: &Expr) -> Ty {
        let ctx = Context { kernel: &self.k };
        match typifier::type_of(&ctx, expr) {
            Ok(t) => t,
            Err(e) => {
                if self.type_error.is_none() {
                    self.type_error = Some((self.k.exprs.len() as u32, e));
                }
                Ty::Float
            }
        }
    }

    /// Appends an expression outside the current emission (not numbered),
    /// with the `Emit` that computes it: for code the caller places
    /// elsewhere (lowering's prologue, which runs before everything).
    pub fn detached(&mut self, expr: Expr, span: Span) -> (H, Stmt) {
        self.flush();
        let ty = self.type_of(&expr);
        let h = self.k.exprs.append(Expression { expr, ty }, span);
        self.emit_start = self.k.exprs.len() as u32;
        let i = h.index() as u32;
        (h, Stmt::Emit(i, i + 1))
    }

    /// Closes the pending `Emit` range.
    pub fn flush(&mut self) {
        let len = self.k.exprs.len() as u32;
        if len > self.emit_start {
            let s = self.emit_start;
            self.blocks
                .last_mut()
                .expect("a block")
                .push(Stmt::Emit(s, len));
            self.emit_start = len;
        }
    }

    /// Appends a statement after what is emitted so far.
    pub fn stmt(&mut self, s: Stmt) {
        self.flush();
        self.blocks.last_mut().expect("a block").push(s);
    }

    /// Opens a nested block (the arm of an `if`, a loop body).
    pub fn begin_block(&mut self) {
        self.flush();
        self.blocks.push(Vec::new());
        self.numbered_in.push(Vec::new());
    }

    /// Closes the innermost block and returns it; what it numbered goes
    /// out of scope.
    pub fn end_block(&mut self) -> Block {
        self.flush();
        for e in self.numbered_in.pop().unwrap_or_default() {
            self.numbered.remove(&e);
        }
        if self.numbered_in.is_empty() {
            self.numbered_in.push(Vec::new());
        }
        let b = self.blocks.pop().unwrap_or_default();
        if self.blocks.is_empty() {
            self.blocks.push(Vec::new());
        }
        b
    }

    pub fn local(&mut self, name: &str, ty: Ty, len: Option<u32>, span: Span) -> Handle<Local> {
        self.k.locals.append(
            Local {
                name: name.to_string(),
                ty,
                len,
            },
            span,
        )
    }

    /// The index of the input of this kind, added on first use.
    pub fn input(&mut self, kind: InputKind, ty: Ty) -> u32 {
        match self.k.input_index(&kind) {
            Some(i) => i as u32,
            None => {
                self.k.inputs.push(Input { kind, ty });
                (self.k.inputs.len() - 1) as u32
            }
        }
    }

    /// A new parameter (a helper function's), even if one of that name
    /// exists.
    pub fn param(&mut self, name: &str, ty: Ty) -> u32 {
        self.k.inputs.push(Input {
            kind: InputKind::Param(name.to_string()),
            ty,
        });
        (self.k.inputs.len() - 1) as u32
    }

    pub fn output(&mut self, name: &str, ty: Ty, local: Handle<Local>) {
        self.k.outputs.push(Output {
            name: name.to_string(),
            ty,
            local,
        });
    }

    pub fn has_output(&self, name: &str) -> bool {
        self.k.outputs.iter().any(|o| o.name == name)
    }

    /// Keeps only the outputs `keep` accepts.
    pub fn retain_outputs(&mut self, keep: impl Fn(&Output) -> bool) {
        self.k.outputs.retain(keep);
    }

    /// The index of string `s`, added on first use.
    pub fn string(&mut self, s: &str) -> u32 {
        match self.k.strings.iter().position(|x| x == s) {
            Some(i) => i as u32,
            None => {
                self.k.strings.push(s.to_string());
                (self.k.strings.len() - 1) as u32
            }
        }
    }

    /// The index of table `name`, made by `data` on first use.
    pub fn table(&mut self, name: &str, ty: Ty, data: impl FnOnce() -> Vec<f64>) -> u32 {
        if let Some(i) = self.k.tables.iter().position(|t| t.name == name) {
            return i as u32;
        }
        self.k.tables.push(Table {
            name: name.into(),
            ty,
            data: data(),
        });
        (self.k.tables.len() - 1) as u32
    }

    /// The index of a noise texture, added on first use.
    pub fn noise_texture(&mut self, t: NoiseTexture) -> u32 {
        match self.k.noise_textures.iter().position(|x| *x == t) {
            Some(i) => i as u32,
            None => {
                self.k.noise_textures.push(t);
                (self.k.noise_textures.len() - 1) as u32
            }
        }
    }

    /// The index of helper function `name`, if the kernel has it.
    pub fn function_index(&self, name: &str) -> Option<u32> {
        self.k
            .functions
            .iter()
            .position(|f| f.name == name)
            .map(|i| i as u32)
    }

    /// Adds a helper function whose body `body` built; its value is
    /// `result`. An ill-typed expression in the body stays in it, for the
    /// validator to report.
    pub fn add_function(&mut self, body: Builder, result: H) -> u32 {
        let name = body.k.name.clone();
        let fbody = body.finish_block();
        self.k.functions.push(Function {
            name,
            body: fbody,
            result,
        });
        (self.k.functions.len() - 1) as u32
    }

    /// The first ill-typed expression pushed, if any (its index and why).
    pub fn type_error(&self) -> Option<&(u32, TypeError)> {
        self.type_error.as_ref()
    }

    /// The finished kernel, with `body` as its code (what is open is
    /// discarded: the caller has closed its blocks and assembled them).
    pub fn finish(mut self, body: Block) -> Kernel {
        self.k.body = body;
        self.k
    }

    /// Closes the outermost block and finishes the kernel with it.
    pub fn finish_block(mut self) -> Kernel {
        let b = self.end_block();
        self.finish(b)
    }

    // ---- shorthands -------------------------------------------------------

    pub fn float(&mut self, v: f64, span: Span) -> H {
        self.push(Expr::Float(v), span)
    }

    pub fn int(&mut self, v: i32, span: Span) -> H {
        self.push(Expr::Int(v), span)
    }

    pub fn binary(&mut self, op: super::BinaryOp, a: H, b: H, span: Span) -> H {
        self.push(Expr::Binary(op, a, b), span)
    }

    pub fn select(&mut self, cond: H, accept: H, reject: H, span: Span) -> H {
        self.push(
            Expr::Select {
                cond,
                accept,
                reject,
            },
            span,
        )
    }

    /// A float widened to a `Vec3` (anything else unchanged).
    pub fn widen(&mut self, a: H, to: Ty, span: Span) -> H {
        if self.ty(a) == Ty::Float && to == Ty::Vec3 {
            self.push(Expr::Splat(a, Ty::Vec3), span)
        } else {
            a
        }
    }

    /// A math function, with float arguments splatted beside triples.
    pub fn math(&mut self, f: MathFn, args: &[H], span: Span) -> H {
        let componentwise = !matches!(f, MathFn::Dot | MathFn::Cross | MathFn::Length);
        let to = if componentwise && args.iter().any(|a| self.ty(*a) == Ty::Vec3) {
            Ty::Vec3
        } else {
            Ty::Float
        };
        let args = args.iter().map(|a| self.widen(*a, to, span)).collect();
        self.push(Expr::Math(f, args), span)
    }
}

/// What a [`Builder`] held at one moment, to go back to with
/// [`Builder::rollback`] (an optimizer's attempt that did not pay).
pub(super) struct Checkpoint {
    exprs: usize,
    blocks: usize,
    stmts: usize,
    emit_start: u32,
    numbered: usize,
    typed: bool,
    locals: usize,
    inputs: usize,
    strings: usize,
    tables: usize,
    noise_textures: usize,
    functions: usize,
}

impl Builder {
    /// Where the builder is now, in its innermost open block.
    pub(super) fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            exprs: self.k.exprs.len(),
            blocks: self.blocks.len(),
            stmts: self.blocks.last().map_or(0, Vec::len),
            emit_start: self.emit_start,
            numbered: self.numbered_in.last().map_or(0, Vec::len),
            typed: self.type_error.is_some(),
            locals: self.k.locals.len(),
            inputs: self.k.inputs.len(),
            strings: self.k.strings.len(),
            tables: self.k.tables.len(),
            noise_textures: self.k.noise_textures.len(),
            functions: self.k.functions.len(),
        }
    }

    /// Forgets everything appended since `c`, whose block must be the
    /// innermost open one again (blocks opened since have ended). Costs
    /// what was appended, not the kernel's size.
    pub(super) fn rollback(&mut self, c: Checkpoint) {
        debug_assert_eq!(self.blocks.len(), c.blocks, "rollback in another block");
        if let Some(list) = self.numbered_in.last_mut() {
            for key in list.drain(c.numbered.min(list.len())..) {
                self.numbered.remove(&key);
            }
        }
        if let Some(b) = self.blocks.last_mut() {
            b.truncate(c.stmts);
        }
        self.emit_start = c.emit_start;
        self.k.exprs.truncate(c.exprs);
        if !c.typed {
            self.type_error = None;
        }
        self.k.locals.truncate(c.locals);
        self.k.inputs.truncate(c.inputs);
        self.k.strings.truncate(c.strings);
        self.k.tables.truncate(c.tables);
        self.k.noise_textures.truncate(c.noise_textures);
        self.k.functions.truncate(c.functions);
    }

    /// A builder that re-emits `k`'s code: it keeps the kernel's locals,
    /// inputs, outputs, strings, functions and tables, and returns the
    /// old expressions and body for an IR-to-IR pass to translate.
    pub(super) fn rebuild(mut k: Kernel) -> (Builder, super::Arena<Expression>, Block) {
        let exprs = std::mem::take(&mut k.exprs);
        let body = std::mem::take(&mut k.body);
        let mut b = Builder::new(k.name.clone());
        b.k = k;
        (b, exprs, body)
    }

    /// Numbers equal expressions as one whatever their source positions
    /// (see [`Builder::push`]).
    pub(super) fn merge_positions(&mut self) {
        self.merge_positions = true;
    }

    /// Adds a finished function (a pass's output, e.g. a tangent twin).
    pub(super) fn push_function(&mut self, f: Function) -> u32 {
        self.k.functions.push(f);
        (self.k.functions.len() - 1) as u32
    }

    /// The kernel's functions (a pass reads them while adding more).
    pub(super) fn functions(&self) -> &[Function] {
        &self.k.functions
    }
}
