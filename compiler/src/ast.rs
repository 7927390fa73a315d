//! The syntax tree the grammar builds. Every node that a diagnostic can
//! point at carries a [`Span`] in an original file.

use crate::diag::Span;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ShaderKind {
    Surface,
    Displacement,
    Light,
    Volume,
    Imager,
}

impl ShaderKind {
    pub fn name(self) -> &'static str {
        match self {
            ShaderKind::Surface => "surface",
            ShaderKind::Displacement => "displacement",
            ShaderKind::Light => "light",
            ShaderKind::Volume => "volume",
            ShaderKind::Imager => "imager",
        }
    }
}

/// The base type keywords of RSL.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseType {
    Float,
    Point,
    Vector,
    Normal,
    Color,
    Matrix,
    String,
    Void,
}

impl BaseType {
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Float => "float",
            BaseType::Point => "point",
            BaseType::Vector => "vector",
            BaseType::Normal => "normal",
            BaseType::Color => "color",
            BaseType::Matrix => "matrix",
            BaseType::String => "string",
            BaseType::Void => "void",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Detail {
    Uniform,
    Varying,
}

#[derive(Debug)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

#[derive(Debug)]
pub struct Program {
    pub items: Vec<Item>,
}

#[derive(Debug)]
pub enum Item {
    Shader(ShaderDef),
    Function(FuncDef),
}

#[derive(Debug)]
pub struct ShaderDef {
    pub kind: ShaderKind,
    pub kind_span: Span,
    pub name: Ident,
    pub params: Vec<Param>,
    pub body: Vec<Stmt>,
    /// The whole definition, through its closing brace.
    pub span: Span,
}

/// A formal parameter of a shader or function; one per name (the grammar
/// splits `float a = 1, b = 2` groups).
#[derive(Debug)]
pub struct Param {
    pub output: bool,
    pub detail: Option<Detail>,
    pub ty: BaseType,
    pub ty_span: Span,
    pub name: Ident,
    /// `Some(None)` for `float a[]`, `Some(Some(n))` for `float a[n]`.
    pub array: Option<Option<Box<Expr>>>,
    pub default: Option<Expr>,
}

#[derive(Debug)]
pub struct FuncDef {
    pub ret: BaseType,
    pub ret_span: Span,
    pub name: Ident,
    pub params: Vec<Param>,
    pub body: Vec<Stmt>,
    /// The whole definition, through its closing brace.
    pub span: Span,
}

#[derive(Debug)]
pub struct VarDecl {
    pub name: Ident,
    pub array: Option<Option<Box<Expr>>>,
    pub init: Option<Expr>,
}

#[derive(Debug)]
pub enum Stmt {
    Decl {
        external: bool,
        detail: Option<Detail>,
        ty: BaseType,
        ty_span: Span,
        vars: Vec<VarDecl>,
    },
    Expr(Expr),
    /// `if (c1) s1 else if (c2) s2 ... else s`: an `else if` chain is one
    /// statement with an arm per condition (not an `if` nested in each
    /// `else`), so a chain of any length nests no deeper than one `if`.
    If {
        arms: std::collections::VecDeque<(Expr, Box<Stmt>)>,
        otherwise: Option<Box<Stmt>>,
        /// Statement nesting (see [`Stmt::depth`]).
        depth: u32,
    },
    While {
        cond: Expr,
        body: Box<Stmt>,
        span: Span,
        depth: u32,
    },
    For {
        init: Option<Expr>,
        cond: Option<Expr>,
        step: Option<Expr>,
        body: Box<Stmt>,
        span: Span,
        depth: u32,
    },
    Break {
        levels: Option<f64>,
        span: Span,
    },
    Continue {
        levels: Option<f64>,
        span: Span,
    },
    Return {
        value: Option<Expr>,
        span: Span,
    },
    /// `{ ... }`: its declarations are visible to its end.
    Block {
        body: Vec<Stmt>,
        span: Span,
    },
    Function(Box<FuncDef>),
    /// `illuminance`, `illuminate` and `solar` with their arguments.
    LightLoop {
        kind: LightLoopKind,
        args: Vec<Expr>,
        body: Box<Stmt>,
        span: Span,
        depth: u32,
    },
    Empty,
}

impl Stmt {
    /// How deeply statements nest in this one (a simple statement is 1).
    /// Control statements keep theirs, so this recurses only through
    /// nested blocks (whose braces the parser bounds).
    pub fn depth(&self) -> u32 {
        match self {
            Stmt::If { depth, .. }
            | Stmt::While { depth, .. }
            | Stmt::For { depth, .. }
            | Stmt::LightLoop { depth, .. } => *depth,
            Stmt::Block { body: v, .. } => 1 + v.iter().map(Stmt::depth).max().unwrap_or(0),
            Stmt::Decl { .. }
            | Stmt::Expr(_)
            | Stmt::Break { .. }
            | Stmt::Continue { .. }
            | Stmt::Return { .. }
            | Stmt::Function(_)
            | Stmt::Empty => 1,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightLoopKind {
    Illuminance,
    Illuminate,
    Solar,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Dot,
    Cross,
    Eq,
    Ne,
    Lt,
    Gt,
    Le,
    Ge,
    And,
    Or,
}

impl BinOp {
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Dot => ".",
            BinOp::Cross => "^",
            BinOp::Eq => "==",
            BinOp::Ne => "!=",
            BinOp::Lt => "<",
            BinOp::Gt => ">",
            BinOp::Le => "<=",
            BinOp::Ge => ">=",
            BinOp::And => "&&",
            BinOp::Or => "||",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnOp {
    Neg,
    Not,
}

/// An expression. A chain of binary operators leaning left (`a + b - c
/// ...`, `x * y / z`: what generated code writes, as long as the source)
/// is handled in loops, not by recursion: [`Expr::chain`] walks it, the
/// lowering folds over it, and dropping and printing it take no stack
/// per link. Every other kind of nesting counts in [`Expr::depth`].
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
    /// Nesting depth of this node, not counting the left operands of
    /// binary operators (the parser refuses trees deeper than
    /// [`crate::parse::MAX_DEPTH`], so later recursive passes cannot
    /// overflow the stack).
    pub depth: u32,
}

/// The right operands of a left-leaning chain of binary operators, first
/// applied first: each operator, its right operand and the span of the
/// node it makes (see [`Expr::chain`]).
pub type ChainLinks<'e> = Vec<(BinOp, &'e Expr, Span)>;

#[derive(Debug)]
pub enum ExprKind {
    Number(f64),
    Str(String),
    Ident(String),
    Call {
        name: Ident,
        args: Vec<Expr>,
    },
    Index {
        base: Box<Expr>,
        index: Box<Expr>,
    },
    Unary {
        op: UnOp,
        operand: Box<Expr>,
    },
    Binary {
        op: BinOp,
        lhs: Box<Expr>,
        rhs: Box<Expr>,
    },
    /// `=` (op `None`) and compound assignments.
    Assign {
        op: Option<BinOp>,
        target: Box<Expr>,
        value: Box<Expr>,
    },
    Cond {
        cond: Box<Expr>,
        then: Box<Expr>,
        otherwise: Box<Expr>,
    },
    /// `(a, b, c)` triples and 16-element matrices.
    Tuple(Vec<Expr>),
    /// `{a, b, c}` array initializers.
    ArrayLit(Vec<Expr>),
    /// `point "object" (...)`, `color "hsv" (...)`, `float (x)`.
    Cast {
        ty: BaseType,
        space: Option<(String, Span)>,
        operand: Box<Expr>,
    },
}

impl Expr {
    /// The leftmost operand of the chain of binary operators this
    /// expression heads, and the links after it in the order they apply
    /// (an expression that is not a binary operation is its own first
    /// operand, with no links).
    pub fn chain(&self) -> (&Expr, ChainLinks<'_>) {
        let mut links = Vec::new();
        let mut first = self;
        while let ExprKind::Binary { op, lhs, rhs } = &first.kind {
            links.push((*op, &**rhs, first.span));
            first = lhs;
        }
        links.reverse();
        (first, links)
    }

    pub fn new(kind: ExprKind, span: Span) -> Expr {
        let depth = 1 + match &kind {
            ExprKind::Number(_) | ExprKind::Str(_) | ExprKind::Ident(_) => 0,
            ExprKind::Call { args, .. } | ExprKind::Tuple(args) | ExprKind::ArrayLit(args) => {
                args.iter().map(|a| a.depth).max().unwrap_or(0)
            }
            ExprKind::Index { base, index } => base.depth.max(index.depth),
            ExprKind::Unary { operand, .. } | ExprKind::Cast { operand, .. } => operand.depth,
            // The left operand is the chain's, at this node's level.
            ExprKind::Binary { lhs, rhs, .. } => (lhs.depth - 1).max(rhs.depth),
            ExprKind::Assign { target, value, .. } => target.depth.max(value.depth),
            ExprKind::Cond {
                cond,
                then,
                otherwise,
            } => cond.depth.max(then.depth).max(otherwise.depth),
        };
        Expr { kind, span, depth }
    }
}

impl Drop for Expr {
    /// Takes a chain of binary operators apart link by link, so dropping
    /// a long one does not recurse along it.
    fn drop(&mut self) {
        let leaf = || Expr {
            kind: ExprKind::Number(0.0),
            span: Span::default(),
            depth: 1,
        };
        let ExprKind::Binary { lhs, .. } = &mut self.kind else {
            return;
        };
        let mut next = std::mem::replace(&mut **lhs, leaf());
        while let ExprKind::Binary { lhs, .. } = &mut next.kind {
            // The node replaced here is dropped with a leaf on its left.
            next = std::mem::replace(&mut **lhs, leaf());
        }
    }
}

impl std::fmt::Debug for Expr {
    /// A chain of two or more binary operators prints flat, as its first
    /// operand and its links (so printing a long one does not recurse
    /// along it).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (first, links) = self.chain();
        if links.len() < 2 {
            return f
                .debug_struct("Expr")
                .field("kind", &self.kind)
                .field("span", &self.span)
                .finish();
        }
        f.debug_struct("Chain")
            .field("first", first)
            .field("links", &links)
            .field("span", &self.span)
            .finish()
    }
}
