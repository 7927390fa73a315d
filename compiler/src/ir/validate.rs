//! The IR validator: the contract between the passes that build kernels
//! (lowering, `ir::deriv`, the noise and library expansion) and the
//! backends that run them (the interpreter, the WGSL writer).
//!
//! **The promise** (naga's, for its own modules): a kernel that validates
//! is run by the interpreter and written by the WGSL backend without a
//! panic. The backends may index arenas, tables and functions without
//! checking, and may assume every operand has the type its operation
//! expects.
//!
//! What is checked, in order (so later rules may index without fear):
//! 1. **Handles**: every expression's operands come before it; locals,
//!    inputs, strings, tables, noise textures and functions referenced
//!    exist; outputs name existing locals of their type.
//! 2. **Emission**: every expression is covered by exactly one
//!    [`Stmt::Emit`], ranges are in order and in bounds, and every use
//!    (by an expression or a statement) sees a value emitted earlier in
//!    its own block or an enclosing one.
//! 3. **Types**: each expression's `ty` is the one [`super::typifier`]
//!    derives from its operands; stores match their local; conditions
//!    are `Bool`; `Break`/`Continue` are inside a loop.
//! 4. **Stage**: after [`super::deriv::differentiate`] no `Deriv` is left.
//! 5. **Calls**: helper functions exist, take as many arguments as they
//!    have parameters, of the parameters' types; their bodies validate
//!    too (as functions: no outputs, a result emitted in the body, no
//!    helpers of their own and no calls: only the top-level kernel
//!    calls, so a `Call`'s index always means the kernel's function).

use super::typifier::{self, TypeError};
use super::{Block, Expr, Handle, Kernel, Stmt, Ty};
use std::fmt;

/// Which pass produced the kernel being validated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Straight from lowering: `Deriv` expressions are allowed.
    Lowered,
    /// After `ir::deriv` and every later pass: what backends accept.
    Final,
}

/// What is wrong with a kernel, and where (function, expression or
/// statement).
#[derive(Clone, Debug, PartialEq)]
pub struct ValidationError {
    /// The kernel or helper function the error is in.
    pub function: String,
    pub kind: ErrorKind,
}

/// The rule a kernel breaks.
#[derive(Clone, Debug, PartialEq)]
pub enum ErrorKind {
    /// An expression uses an operand that is not before it.
    ForwardOperand { expr: u32, operand: u32 },
    /// A reference to something that does not exist (`what` names it).
    BadReference {
        expr: Option<u32>,
        what: &'static str,
        index: u32,
    },
    /// An `Emit` range out of order or past the arena.
    BadEmitRange { start: u32, end: u32 },
    /// An expression covered by two `Emit`s.
    EmittedTwice { expr: u32 },
    /// An expression no `Emit` covers.
    NeverEmitted { expr: u32 },
    /// A value used where it has not been emitted (not yet, or in a block
    /// that has ended).
    NotInScope { used: u32, by: String },
    /// An expression whose operand types its operation does not take, or
    /// whose recorded type differs from what the operation yields.
    Type { expr: u32, error: TypeError },
    /// A statement whose operand has the wrong type.
    StatementType {
        statement: &'static str,
        detail: String,
    },
    /// `Break` or `Continue` outside a loop.
    JumpOutsideLoop,
    /// A `Deriv` left in a kernel after `ir::deriv`.
    DerivAfterDifferentiation { expr: u32 },
    /// An output that names a local of another type.
    OutputType { output: String },
    /// A helper function's result is not computed by its body.
    FunctionResult,
    /// A table that is empty or of a type tables cannot hold.
    BadTable { table: u32 },
    /// A helper function's body calls a function, or holds functions of
    /// its own.
    CallInHelper { expr: Option<u32> },
}

impl fmt::Display for ValidationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "in `{}`: ", self.function)?;
        match &self.kind {
            ErrorKind::ForwardOperand { expr, operand } => {
                write!(f, "%{expr} uses %{operand}, which is not before it")
            }
            ErrorKind::BadReference { expr, what, index } => match expr {
                Some(e) => write!(f, "%{e} refers to {what} {index}, which does not exist"),
                None => write!(
                    f,
                    "a statement refers to {what} {index}, which does not exist"
                ),
            },
            ErrorKind::BadEmitRange { start, end } => {
                write!(f, "emit range {start}..{end} is out of order or bounds")
            }
            ErrorKind::EmittedTwice { expr } => write!(f, "%{expr} is emitted twice"),
            ErrorKind::NeverEmitted { expr } => write!(f, "%{expr} is never emitted"),
            ErrorKind::NotInScope { used, by } => {
                write!(f, "%{used} is used by {by} where it is not in scope")
            }
            ErrorKind::Type { expr, error } => write!(f, "%{expr}: {error}"),
            ErrorKind::StatementType { statement, detail } => {
                write!(f, "{statement}: {detail}")
            }
            ErrorKind::JumpOutsideLoop => f.write_str("`break` or `continue` outside a loop"),
            ErrorKind::DerivAfterDifferentiation { expr } => {
                write!(f, "%{expr} is a `Deriv` after differentiation")
            }
            ErrorKind::OutputType { output } => {
                write!(f, "output `{output}` does not have its local's type")
            }
            ErrorKind::FunctionResult => {
                f.write_str("the function's result is not emitted by its body")
            }
            ErrorKind::BadTable { table } => {
                write!(f, "table {table} is empty or not of Int or Float")
            }
            ErrorKind::CallInHelper { expr: Some(e) } => {
                write!(
                    f,
                    "%{e} calls a function inside a helper (only the kernel calls)"
                )
            }
            ErrorKind::CallInHelper { expr: None } => {
                f.write_str("a helper holds functions of its own")
            }
        }
    }
}

impl std::error::Error for ValidationError {}

/// Checks a kernel and its helper functions against the IR's rules.
pub fn validate(k: &Kernel, stage: Stage) -> Result<(), ValidationError> {
    for body in std::iter::once(k).chain(k.functions.iter().map(|f| &f.body)) {
        for (i, t) in body.tables.iter().enumerate() {
            if t.data.is_empty() || !matches!(t.ty, Ty::Int | Ty::Float) {
                return Err(ValidationError {
                    function: body.name.clone(),
                    kind: ErrorKind::BadTable { table: i as u32 },
                });
            }
        }
    }
    for f in &k.functions {
        Checker::new(k, &f.body, stage)
            .function(f.result)
            .map_err(|kind| ValidationError {
                function: f.name.clone(),
                kind,
            })?;
    }
    Checker::new(k, k, stage)
        .kernel()
        .map_err(|kind| ValidationError {
            function: k.name.clone(),
            kind,
        })
}

/// Validates one body: the top-level kernel or a helper's.
struct Checker<'k> {
    /// The top-level kernel: functions, tables, noise textures.
    top: &'k Kernel,
    /// The body being checked.
    k: &'k Kernel,
    stage: Stage,
    /// Per expression: emitted yet?
    emitted: Vec<bool>,
    /// Per expression: the depth of the block that emitted it while that
    /// block is open (`None` once it has closed or before emission).
    scope: Vec<Option<usize>>,
    /// Expressions emitted by each open block.
    open: Vec<Vec<u32>>,
    loops: usize,
}

type Res = Result<(), ErrorKind>;

impl<'k> Checker<'k> {
    fn new(top: &'k Kernel, k: &'k Kernel, stage: Stage) -> Checker<'k> {
        Checker {
            top,
            k,
            stage,
            emitted: vec![false; k.exprs.len()],
            scope: vec![None; k.exprs.len()],
            open: Vec::new(),
            loops: 0,
        }
    }

    fn kernel(mut self) -> Res {
        self.handles()?;
        for o in &self.k.outputs {
            if o.local.index() >= self.k.locals.len() {
                return Err(ErrorKind::BadReference {
                    expr: None,
                    what: "local",
                    index: o.local.index() as u32,
                });
            }
            let l = &self.k.locals[o.local];
            if l.ty != o.ty || l.len.is_some() {
                return Err(ErrorKind::OutputType {
                    output: o.name.clone(),
                });
            }
        }
        self.block(&self.k.body)?;
        self.all_emitted()
    }

    fn function(mut self, result: Handle<super::Expression>) -> Res {
        if !self.k.functions.is_empty() {
            return Err(ErrorKind::CallInHelper { expr: None });
        }
        if let Some((h, _)) = self
            .k
            .exprs
            .iter()
            .find(|(_, e)| matches!(e.expr, Expr::Call(..)))
        {
            return Err(ErrorKind::CallInHelper {
                expr: Some(h.index() as u32),
            });
        }
        self.handles()?;
        if result.index() >= self.k.exprs.len() {
            return Err(ErrorKind::FunctionResult);
        }
        // The result is read after the body, in the body's scope.
        self.open.push(Vec::new());
        self.block_items(&self.k.body)?;
        let in_scope = self.scope[result.index()].is_some();
        self.close();
        if !in_scope {
            return Err(ErrorKind::FunctionResult);
        }
        self.all_emitted()
    }

    fn all_emitted(&self) -> Res {
        match self.emitted.iter().position(|e| !e) {
            Some(i) => Err(ErrorKind::NeverEmitted { expr: i as u32 }),
            None => Ok(()),
        }
    }

    /// Rule 1: references and operand order, before anything indexes.
    fn handles(&self) -> Res {
        let k = self.k;
        for (h, e) in k.exprs.iter() {
            let i = h.index() as u32;
            for o in e.expr.operands() {
                if o.index() >= h.index() {
                    return Err(ErrorKind::ForwardOperand {
                        expr: i,
                        operand: o.index() as u32,
                    });
                }
            }
            let bad = |what: &'static str, index: u32, len: usize| {
                if index as usize >= len {
                    Err(ErrorKind::BadReference {
                        expr: Some(i),
                        what,
                        index,
                    })
                } else {
                    Ok(())
                }
            };
            match &e.expr {
                Expr::Str(s) => bad("string", *s, k.strings.len())?,
                Expr::Input(x) => bad("input", *x, k.inputs.len())?,
                Expr::Load(l) | Expr::LoadElem(l, _) => {
                    bad("local", l.index() as u32, k.locals.len())?
                }
                Expr::Call(f, _) => bad("function", *f, k.functions.len())?,
                Expr::Table(t, _) => bad("table", *t, k.tables.len())?,
                Expr::NoiseTexel { texture, .. } | Expr::NoiseSample { texture, .. } => {
                    bad("noise texture", *texture, self.top.noise_textures.len())?
                }
                Expr::ImageSize { file, .. }
                | Expr::ImageTexel { file, .. }
                | Expr::Format { format: file, .. } => bad("string", *file, k.strings.len())?,
                Expr::Float(_)
                | Expr::Int(_)
                | Expr::Bool(_)
                | Expr::Compose(_)
                | Expr::Splat(..)
                | Expr::Extract(..)
                | Expr::Unary(..)
                | Expr::Binary(..)
                | Expr::Select { .. }
                | Expr::Math(..)
                | Expr::Convert(..)
                | Expr::PointId
                | Expr::SceneWords { .. }
                | Expr::Deriv { .. } => {}
            }
        }
        Ok(())
    }

    fn local(&self, l: Handle<super::Local>) -> Res {
        if l.index() >= self.k.locals.len() {
            return Err(ErrorKind::BadReference {
                expr: None,
                what: "local",
                index: l.index() as u32,
            });
        }
        Ok(())
    }

    fn use_value(&self, h: Handle<super::Expression>, by: impl FnOnce() -> String) -> Res {
        if h.index() >= self.k.exprs.len() {
            return Err(ErrorKind::BadReference {
                expr: None,
                what: "expression",
                index: h.index() as u32,
            });
        }
        if self.scope[h.index()].is_none() {
            return Err(ErrorKind::NotInScope {
                used: h.index() as u32,
                by: by(),
            });
        }
        Ok(())
    }

    fn ty(&self, h: Handle<super::Expression>) -> Ty {
        self.k.exprs[h].ty
    }

    fn close(&mut self) {
        for e in self.open.pop().unwrap_or_default() {
            self.scope[e as usize] = None;
        }
    }

    fn block(&mut self, b: &Block) -> Res {
        self.open.push(Vec::new());
        let r = self.block_items(b);
        self.close();
        r
    }

    fn block_items(&mut self, b: &Block) -> Res {
        for s in b {
            self.stmt(s)?;
        }
        Ok(())
    }

    fn stmt(&mut self, s: &Stmt) -> Res {
        match s {
            Stmt::Emit(start, end) => {
                if start > end || *end as usize > self.k.exprs.len() {
                    return Err(ErrorKind::BadEmitRange {
                        start: *start,
                        end: *end,
                    });
                }
                for i in *start..*end {
                    self.emit(i)?;
                }
            }
            Stmt::Store { local, value } => {
                self.local(*local)?;
                self.use_value(*value, || "a store".into())?;
                let l = &self.k.locals[*local];
                if l.len.is_some() || l.ty != self.ty(*value) {
                    return Err(ErrorKind::StatementType {
                        statement: "store",
                        detail: format!(
                            "a {:?} stored into local `{}` of {:?}{}",
                            self.ty(*value),
                            l.name,
                            l.ty,
                            if l.len.is_some() { " (an array)" } else { "" }
                        ),
                    });
                }
            }
            Stmt::StoreElem {
                local,
                index,
                value,
            } => {
                self.local(*local)?;
                self.use_value(*index, || "an element store".into())?;
                self.use_value(*value, || "an element store".into())?;
                let l = &self.k.locals[*local];
                if l.len.is_none() || l.ty != self.ty(*value) || self.ty(*index) != Ty::Int {
                    return Err(ErrorKind::StatementType {
                        statement: "element store",
                        detail: format!(
                            "a {:?} stored at a {:?} index of local `{}` of {:?}{}",
                            self.ty(*value),
                            self.ty(*index),
                            l.name,
                            l.ty,
                            if l.len.is_none() {
                                " (not an array)"
                            } else {
                                ""
                            }
                        ),
                    });
                }
            }
            Stmt::If {
                cond,
                accept,
                reject,
            } => {
                self.use_value(*cond, || "an `if`".into())?;
                if self.ty(*cond) != Ty::Bool {
                    return Err(ErrorKind::StatementType {
                        statement: "if",
                        detail: format!("the condition is a {:?}, not a Bool", self.ty(*cond)),
                    });
                }
                self.block(accept)?;
                self.block(reject)?;
            }
            Stmt::Loop {
                body, continuing, ..
            } => {
                self.loops += 1;
                // `continuing` runs in the body's scope (as in naga).
                self.open.push(Vec::new());
                let r = self.block_items(body).and_then(|_| self.block(continuing));
                self.close();
                self.loops -= 1;
                r?;
            }
            Stmt::Break | Stmt::Continue => {
                if self.loops == 0 {
                    return Err(ErrorKind::JumpOutsideLoop);
                }
            }
            Stmt::Printf { args, .. } => {
                for a in args {
                    self.use_value(*a, || "a printf".into())?;
                }
            }
            Stmt::Fail { at, .. } => self.use_value(*at, || "a fail".into())?,
        }
        Ok(())
    }

    fn emit(&mut self, i: u32) -> Res {
        let h = Handle::new(i as usize);
        if self.emitted[i as usize] {
            return Err(ErrorKind::EmittedTwice { expr: i });
        }
        let e = &self.k.exprs[h];
        for o in e.expr.operands() {
            self.use_value(o, || format!("%{i}"))?;
        }
        if let (Expr::Deriv { .. }, Stage::Final) = (&e.expr, self.stage) {
            return Err(ErrorKind::DerivAfterDifferentiation { expr: i });
        }
        let ctx = typifier::Context { kernel: self.k };
        match typifier::type_of(&ctx, &e.expr) {
            Ok(t) if t == e.ty => {}
            Ok(t) => {
                return Err(ErrorKind::Type {
                    expr: i,
                    error: TypeError::Recorded {
                        recorded: e.ty,
                        derived: t,
                    },
                })
            }
            Err(error) => return Err(ErrorKind::Type { expr: i, error }),
        }
        self.emitted[i as usize] = true;
        self.scope[i as usize] = Some(self.open.len());
        self.open.last_mut().expect("a block is open").push(i);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    //! One hand-built kernel per rule, each breaking it once.
    use super::*;
    use crate::diag::Span;
    use crate::ir::{BinaryOp, Expression, Function, Input, Local, Output, Table};

    /// A kernel with one float input `x`, one float local `r` (the output)
    /// and the given expressions and body.
    fn kernel(exprs: Vec<(Expr, Ty)>, body: Block) -> Kernel {
        let mut k = Kernel {
            name: "test".into(),
            ..Kernel::default()
        };
        k.inputs.push(Input {
            kind: crate::ir::InputKind::Param("x".into()),
            ty: Ty::Float,
        });
        let r = k.locals.append(
            Local {
                name: "r".into(),
                ty: Ty::Float,
                len: None,
            },
            Span::default(),
        );
        k.outputs.push(Output {
            name: "r".into(),
            ty: Ty::Float,
            local: r,
        });
        for (expr, ty) in exprs {
            k.exprs.append(Expression { expr, ty }, Span::default());
        }
        k.body = body;
        k
    }

    fn h(i: usize) -> Handle<Expression> {
        Handle::new(i)
    }

    fn r() -> Handle<Local> {
        Handle::new(0)
    }

    fn err(k: &Kernel, stage: Stage) -> ErrorKind {
        validate(k, stage)
            .expect_err("the kernel breaks a rule")
            .kind
    }

    fn store(v: usize) -> Stmt {
        Stmt::Store {
            local: r(),
            value: h(v),
        }
    }

    #[test]
    fn a_valid_kernel_validates() {
        let k = kernel(
            vec![
                (Expr::Input(0), Ty::Float),
                (Expr::Float(2.0), Ty::Float),
                (Expr::Binary(BinaryOp::Mul, h(0), h(1)), Ty::Float),
            ],
            vec![Stmt::Emit(0, 3), store(2)],
        );
        assert_eq!(validate(&k, Stage::Final), Ok(()));
    }

    #[test]
    fn operands_come_before_their_use() {
        let k = kernel(
            vec![
                (Expr::Binary(BinaryOp::Add, h(1), h(1)), Ty::Float),
                (Expr::Float(1.0), Ty::Float),
            ],
            vec![Stmt::Emit(0, 2), store(0)],
        );
        assert_eq!(
            err(&k, Stage::Final),
            ErrorKind::ForwardOperand {
                expr: 0,
                operand: 1
            }
        );
    }

    #[test]
    fn references_exist() {
        let k = kernel(vec![(Expr::Input(3), Ty::Float)], vec![Stmt::Emit(0, 1)]);
        assert_eq!(
            err(&k, Stage::Final),
            ErrorKind::BadReference {
                expr: Some(0),
                what: "input",
                index: 3
            }
        );
        let k = kernel(
            vec![(Expr::Call(0, vec![]), Ty::Float)],
            vec![Stmt::Emit(0, 1)],
        );
        assert!(matches!(
            err(&k, Stage::Final),
            ErrorKind::BadReference {
                what: "function",
                ..
            }
        ));
    }

    #[test]
    fn emit_ranges_are_in_bounds() {
        let k = kernel(vec![(Expr::Float(1.0), Ty::Float)], vec![Stmt::Emit(0, 2)]);
        assert_eq!(
            err(&k, Stage::Final),
            ErrorKind::BadEmitRange { start: 0, end: 2 }
        );
    }

    #[test]
    fn every_expression_is_emitted_exactly_once() {
        let k = kernel(
            vec![(Expr::Float(1.0), Ty::Float)],
            vec![Stmt::Emit(0, 1), Stmt::Emit(0, 1)],
        );
        assert_eq!(err(&k, Stage::Final), ErrorKind::EmittedTwice { expr: 0 });
        let k = kernel(
            vec![(Expr::Float(1.0), Ty::Float), (Expr::Float(2.0), Ty::Float)],
            vec![Stmt::Emit(0, 1)],
        );
        assert_eq!(err(&k, Stage::Final), ErrorKind::NeverEmitted { expr: 1 });
    }

    #[test]
    fn values_are_used_only_in_scope() {
        // %1 is emitted inside the `if`, then stored after it.
        let k = kernel(
            vec![(Expr::Bool(true), Ty::Bool), (Expr::Float(1.0), Ty::Float)],
            vec![
                Stmt::Emit(0, 1),
                Stmt::If {
                    cond: h(0),
                    accept: vec![Stmt::Emit(1, 2)],
                    reject: vec![],
                },
                store(1),
            ],
        );
        assert_eq!(
            err(&k, Stage::Final),
            ErrorKind::NotInScope {
                used: 1,
                by: "a store".into()
            }
        );
        // Used before it is emitted.
        let k = kernel(
            vec![(Expr::Float(1.0), Ty::Float)],
            vec![store(0), Stmt::Emit(0, 1)],
        );
        assert!(matches!(
            err(&k, Stage::Final),
            ErrorKind::NotInScope { used: 0, .. }
        ));
    }

    #[test]
    fn operations_take_their_operand_types() {
        let k = kernel(
            vec![
                (Expr::Float(1.0), Ty::Float),
                (Expr::Int(1), Ty::Int),
                (Expr::Binary(BinaryOp::Add, h(0), h(1)), Ty::Float),
            ],
            vec![Stmt::Emit(0, 3)],
        );
        assert_eq!(
            err(&k, Stage::Final),
            ErrorKind::Type {
                expr: 2,
                error: TypeError::Operands {
                    op: "Add".into(),
                    operands: vec![Ty::Float, Ty::Int]
                }
            }
        );
        // Bit operations are for integers only.
        let k = kernel(
            vec![
                (Expr::Float(1.0), Ty::Float),
                (Expr::Binary(BinaryOp::BitAnd, h(0), h(0)), Ty::Float),
            ],
            vec![Stmt::Emit(0, 2)],
        );
        assert!(matches!(
            err(&k, Stage::Final),
            ErrorKind::Type {
                expr: 1,
                error: TypeError::Operands { .. }
            }
        ));
    }

    #[test]
    fn recorded_types_are_the_derived_ones() {
        let k = kernel(
            vec![
                (Expr::Float(1.0), Ty::Float),
                (Expr::Binary(BinaryOp::Lt, h(0), h(0)), Ty::Float),
            ],
            vec![Stmt::Emit(0, 2)],
        );
        assert_eq!(
            err(&k, Stage::Final),
            ErrorKind::Type {
                expr: 1,
                error: TypeError::Recorded {
                    recorded: Ty::Float,
                    derived: Ty::Bool
                }
            }
        );
    }

    #[test]
    fn stores_and_conditions_have_their_types() {
        let k = kernel(
            vec![(Expr::Int(1), Ty::Int)],
            vec![Stmt::Emit(0, 1), store(0)],
        );
        assert!(matches!(
            err(&k, Stage::Final),
            ErrorKind::StatementType {
                statement: "store",
                ..
            }
        ));
        let k = kernel(
            vec![(Expr::Float(1.0), Ty::Float)],
            vec![
                Stmt::Emit(0, 1),
                Stmt::If {
                    cond: h(0),
                    accept: vec![],
                    reject: vec![],
                },
            ],
        );
        assert!(matches!(
            err(&k, Stage::Final),
            ErrorKind::StatementType {
                statement: "if",
                ..
            }
        ));
    }

    #[test]
    fn jumps_are_inside_loops() {
        let k = kernel(vec![], vec![Stmt::Break]);
        assert_eq!(err(&k, Stage::Final), ErrorKind::JumpOutsideLoop);
        let k = kernel(
            vec![],
            vec![Stmt::Loop {
                body: vec![Stmt::Break],
                continuing: vec![],
                span: Span::default(),
            }],
        );
        assert_eq!(validate(&k, Stage::Final), Ok(()));
    }

    #[test]
    fn no_deriv_after_differentiation() {
        let k = kernel(
            vec![
                (Expr::Input(0), Ty::Float),
                (
                    Expr::Deriv {
                        value: h(0),
                        wrt_v: false,
                    },
                    Ty::Float,
                ),
            ],
            vec![Stmt::Emit(0, 2), store(1)],
        );
        assert_eq!(validate(&k, Stage::Lowered), Ok(()));
        assert_eq!(
            err(&k, Stage::Final),
            ErrorKind::DerivAfterDifferentiation { expr: 1 }
        );
    }

    #[test]
    fn outputs_have_their_locals_type() {
        let mut k = kernel(vec![], vec![]);
        k.outputs[0].ty = Ty::Vec3;
        assert_eq!(
            err(&k, Stage::Final),
            ErrorKind::OutputType { output: "r".into() }
        );
    }

    /// A kernel calling helper `f(a: Float) -> Float`, whose body is `body`.
    fn with_helper(body: Kernel, result: usize, args: Vec<(Expr, Ty)>) -> Kernel {
        let n = args.len();
        let call = (Expr::Call(0, (0..n).map(h).collect()), Ty::Float);
        let mut exprs = args;
        exprs.push(call);
        let mut k = kernel(exprs, vec![Stmt::Emit(0, n as u32 + 1), store(n)]);
        k.functions.push(Function {
            name: "f".into(),
            body,
            result: h(result),
        });
        k
    }

    fn helper_body(exprs: Vec<(Expr, Ty)>, body: Block) -> Kernel {
        let mut b = kernel(exprs, body);
        b.outputs.clear();
        b.locals = Default::default();
        b.name = "f".into();
        b
    }

    #[test]
    fn calls_match_their_function() {
        let f = helper_body(vec![(Expr::Input(0), Ty::Float)], vec![Stmt::Emit(0, 1)]);
        let ok = with_helper(f.clone(), 0, vec![(Expr::Float(1.0), Ty::Float)]);
        assert_eq!(validate(&ok, Stage::Final), Ok(()));
        let k = with_helper(f.clone(), 0, vec![]);
        assert!(matches!(
            err(&k, Stage::Final),
            ErrorKind::Type {
                error: TypeError::Arity {
                    expected: 1,
                    got: 0,
                    ..
                },
                ..
            }
        ));
        let k = with_helper(f, 0, vec![(Expr::Int(1), Ty::Int)]);
        assert!(matches!(
            err(&k, Stage::Final),
            ErrorKind::Type {
                error: TypeError::Operands { .. },
                ..
            }
        ));
    }

    #[test]
    fn a_functions_result_is_emitted_by_its_body() {
        let f = helper_body(vec![(Expr::Input(0), Ty::Float)], vec![]);
        let k = with_helper(f, 0, vec![(Expr::Float(1.0), Ty::Float)]);
        let e = validate(&k, Stage::Final).unwrap_err();
        assert_eq!(e.function, "f");
        assert_eq!(e.kind, ErrorKind::FunctionResult);
    }

    #[test]
    fn helpers_call_nothing_and_hold_no_functions() {
        let f = helper_body(vec![(Expr::Input(0), Ty::Float)], vec![Stmt::Emit(0, 1)]);
        // A helper calling (itself, here): refused at the call.
        let calling = helper_body(
            vec![
                (Expr::Input(0), Ty::Float),
                (Expr::Call(0, vec![h(0)]), Ty::Float),
            ],
            vec![Stmt::Emit(0, 2)],
        );
        let k = with_helper(calling, 1, vec![(Expr::Float(1.0), Ty::Float)]);
        let e = validate(&k, Stage::Final).unwrap_err();
        assert_eq!(
            (e.function.as_str(), e.kind),
            ("f", ErrorKind::CallInHelper { expr: Some(1) })
        );
        // A helper holding one of its own.
        let mut owning = f.clone();
        owning.functions.push(Function {
            name: "g".into(),
            body: f,
            result: h(0),
        });
        let k = with_helper(owning, 0, vec![(Expr::Float(1.0), Ty::Float)]);
        assert_eq!(
            err(&k, Stage::Final),
            ErrorKind::CallInHelper { expr: None }
        );
    }

    #[test]
    fn tables_hold_numbers() {
        let mut k = kernel(vec![], vec![]);
        k.tables.push(Table {
            name: "perm".into(),
            ty: Ty::Int,
            data: vec![],
        });
        assert_eq!(err(&k, Stage::Final), ErrorKind::BadTable { table: 0 });
    }

    #[test]
    fn errors_name_the_function_and_the_rule() {
        let k = kernel(vec![], vec![Stmt::Break]);
        let e = validate(&k, Stage::Final).unwrap_err();
        assert_eq!(
            e.to_string(),
            "in `test`: `break` or `continue` outside a loop"
        );
    }
}
