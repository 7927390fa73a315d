//! What the lowering knows of string variables' values. A string whose
//! value is known where it is read folds to its id (a texture or space
//! name resolved as the shader compiles); one that is not is read from its
//! local at run time. Knowledge must not outlive the control flow that
//! made it: after an `if`, a string keeps its value only where every arm
//! that can run leaves the same one; a loop forgets, before its body and
//! after it, every string its body assigns (the body may run again, or
//! not at all).

use super::types::Base;
use super::{Lowerer, Sym};
use crate::ast::{self, ExprKind, Stmt as S};
use crate::ir::{Handle, Local};
use std::collections::HashSet;

/// The known value of each string variable in scope: (scope index, name,
/// value).
pub(super) type StringValues = Vec<(usize, String, Option<String>)>;

impl<'a> Lowerer<'a> {
    pub(super) fn string_values(&self) -> StringValues {
        let mut out = Vec::new();
        // The first scope holds the global functions only (there are no
        // global variables in RSL): skipped, so an `if` costs the
        // variables in scope, not the program's size.
        for (i, scope) in self.scopes.iter().enumerate().skip(1) {
            for (name, sym) in scope {
                if let Sym::Var { ty, str_value, .. } = sym {
                    if ty.base == Base::String && ty.array.is_none() {
                        out.push((i, name.clone(), str_value.clone()));
                    }
                }
            }
        }
        out
    }

    pub(super) fn set_string_values(&mut self, values: &StringValues) {
        for (i, name, value) in values {
            if let Some(Sym::Var { str_value, .. }) =
                self.scopes.get_mut(*i).and_then(|s| s.get_mut(name))
            {
                str_value.clone_from(value);
            }
        }
    }

    /// After branches that leave `arms` (one snapshot per way through):
    /// a value survives where all agree.
    pub(super) fn join_string_values(&mut self, arms: &[StringValues]) {
        let Some((first, rest)) = arms.split_first() else {
            return;
        };
        let mut joined = first.clone();
        for (i, name, value) in &mut joined {
            let agree = rest.iter().all(|arm| {
                arm.iter()
                    .find(|(j, n, _)| j == i && n == name)
                    .is_some_and(|(_, _, v)| v == value)
            });
            if !agree {
                *value = None;
            }
        }
        self.set_string_values(&joined);
    }

    /// The string variables a loop over `body` (with `also`, its condition
    /// and step) may change: their values are forgotten now (the body may
    /// run again), and must be again after the loop.
    pub(super) fn loop_strings(&mut self, body: &S, also: &[&ast::Expr]) -> HashSet<String> {
        let names = assigned_names(body, also, |callee, i| match self.lookup(callee) {
            Some(Sym::Funcs(list)) => list
                .iter()
                .any(|f| self.funcs[*f].params.get(i).is_some_and(|p| p.output)),
            _ => false,
        });
        self.forget_strings(&names);
        names
    }

    /// Forgets the value of the caller's string variable `name` (one a
    /// callee names with `extern`, and may assign).
    pub(super) fn forget_caller_string(&mut self, name: &str) {
        if let Some(scopes) = self.caller_scopes.last_mut() {
            if let Some(Sym::Var { str_value, .. }) =
                scopes.iter_mut().rev().find_map(|s| s.get_mut(name))
            {
                *str_value = None;
            }
        }
    }

    /// Forgets the value of the string variable held in `local` (one a
    /// call's output argument wrote).
    pub(super) fn forget_string_in(&mut self, local: Handle<Local>) {
        for scope in &mut self.scopes {
            for sym in scope.values_mut() {
                if let Sym::Var {
                    local: l,
                    str_value,
                    ..
                } = sym
                {
                    if *l == local {
                        *str_value = None;
                    }
                }
            }
        }
    }

    /// Forgets the values of the string variables named `names` (a loop's
    /// assignments).
    pub(super) fn forget_strings(&mut self, names: &HashSet<String>) {
        for scope in &mut self.scopes {
            for name in names {
                if let Some(Sym::Var { str_value, .. }) = scope.get_mut(name) {
                    *str_value = None;
                }
            }
        }
    }
}

/// The variables `s` (and the expressions `also`) assign, by name: the
/// targets of `=` and `op=`, indexed or not, and the arguments a call
/// passes where `output_at(function, position)` says the callee writes
/// them. Iterative, since chains of operators can be long.
pub(super) fn assigned_names(
    s: &S,
    also: &[&ast::Expr],
    output_at: impl Fn(&str, usize) -> bool,
) -> HashSet<String> {
    enum Node<'s> {
        Stmt(&'s S),
        Expr(&'s ast::Expr),
    }
    let mut names = HashSet::new();
    let mut todo: Vec<Node> = vec![Node::Stmt(s)];
    todo.extend(also.iter().map(|e| Node::Expr(e)));
    while let Some(node) = todo.pop() {
        match node {
            Node::Stmt(s) => match s {
                S::Decl { vars, .. } => {
                    for v in vars {
                        if let Some(init) = &v.init {
                            todo.push(Node::Expr(init));
                        }
                    }
                }
                S::Expr(e) => todo.push(Node::Expr(e)),
                S::If {
                    arms, otherwise, ..
                } => {
                    for (cond, arm) in arms {
                        todo.push(Node::Expr(cond));
                        todo.push(Node::Stmt(arm));
                    }
                    if let Some(o) = otherwise {
                        todo.push(Node::Stmt(o));
                    }
                }
                S::While { cond, body, .. } => {
                    todo.push(Node::Expr(cond));
                    todo.push(Node::Stmt(body));
                }
                S::For {
                    init,
                    cond,
                    step,
                    body,
                    ..
                } => {
                    todo.extend([init, cond, step].into_iter().flatten().map(Node::Expr));
                    todo.push(Node::Stmt(body));
                }
                S::Return { value, .. } => todo.extend(value.iter().map(Node::Expr)),
                S::Block { body, .. } => todo.extend(body.iter().map(Node::Stmt)),
                S::LightLoop { args, body, .. } => {
                    todo.extend(args.iter().map(Node::Expr));
                    todo.push(Node::Stmt(body));
                }
                // A nested function's body runs where it is called.
                S::Function(_) | S::Break { .. } | S::Continue { .. } | S::Empty => {}
            },
            Node::Expr(e) => match &e.kind {
                ExprKind::Assign { target, value, .. } => {
                    let mut t: &ast::Expr = target;
                    while let ExprKind::Index { base, index } = &t.kind {
                        todo.push(Node::Expr(index));
                        t = base;
                    }
                    if let ExprKind::Ident(name) = &t.kind {
                        names.insert(name.clone());
                    }
                    todo.push(Node::Expr(value));
                }
                ExprKind::Call { name: callee, args } => {
                    for (i, a) in args.iter().enumerate() {
                        if let ExprKind::Ident(name) = &a.kind {
                            if output_at(&callee.name, i) {
                                names.insert(name.clone());
                            }
                        }
                        todo.push(Node::Expr(a));
                    }
                }
                ExprKind::Index { base, index } => {
                    todo.push(Node::Expr(base));
                    todo.push(Node::Expr(index));
                }
                ExprKind::Unary { operand, .. } | ExprKind::Cast { operand, .. } => {
                    todo.push(Node::Expr(operand))
                }
                ExprKind::Binary { lhs, rhs, .. } => {
                    todo.push(Node::Expr(lhs));
                    todo.push(Node::Expr(rhs));
                }
                ExprKind::Cond {
                    cond,
                    then,
                    otherwise,
                } => {
                    todo.push(Node::Expr(cond));
                    todo.push(Node::Expr(then));
                    todo.push(Node::Expr(otherwise));
                }
                ExprKind::Tuple(v) | ExprKind::ArrayLit(v) => todo.extend(v.iter().map(Node::Expr)),
                ExprKind::Number(_) | ExprKind::Str(_) | ExprKind::Ident(_) => {}
            },
        }
    }
    names
}
