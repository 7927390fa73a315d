//! Source-level types of RSL and the conversions between them.

use crate::ast::BaseType;
use crate::ir::Ty;
use std::fmt;

/// A source-level base type; `Bool` is the type of comparisons (RSL has no
/// boolean variables).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Base {
    Float,
    Point,
    Vector,
    Normal,
    Color,
    Matrix,
    String,
    Void,
    Bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SlTy {
    pub base: Base,
    pub array: Option<u32>,
}

impl SlTy {
    pub const FLOAT: SlTy = SlTy::scalar(Base::Float);
    pub const POINT: SlTy = SlTy::scalar(Base::Point);
    pub const VECTOR: SlTy = SlTy::scalar(Base::Vector);
    pub const NORMAL: SlTy = SlTy::scalar(Base::Normal);
    pub const COLOR: SlTy = SlTy::scalar(Base::Color);
    pub const MATRIX: SlTy = SlTy::scalar(Base::Matrix);
    pub const STRING: SlTy = SlTy::scalar(Base::String);
    pub const VOID: SlTy = SlTy::scalar(Base::Void);
    pub const BOOL: SlTy = SlTy::scalar(Base::Bool);

    pub const fn scalar(base: Base) -> SlTy {
        SlTy { base, array: None }
    }

    pub fn from_ast(b: BaseType) -> SlTy {
        SlTy::scalar(match b {
            BaseType::Float => Base::Float,
            BaseType::Point => Base::Point,
            BaseType::Vector => Base::Vector,
            BaseType::Normal => Base::Normal,
            BaseType::Color => Base::Color,
            BaseType::Matrix => Base::Matrix,
            BaseType::String => Base::String,
            BaseType::Void => Base::Void,
        })
    }

    pub fn is_triple(self) -> bool {
        self.array.is_none()
            && matches!(
                self.base,
                Base::Point | Base::Vector | Base::Normal | Base::Color
            )
    }

    /// Point, vector or normal.
    pub fn is_geometric(self) -> bool {
        self.array.is_none() && matches!(self.base, Base::Point | Base::Vector | Base::Normal)
    }

    pub fn is_float(self) -> bool {
        self == SlTy::FLOAT
    }

    pub fn elem(self) -> SlTy {
        SlTy {
            array: None,
            ..self
        }
    }

    /// The IR type of one element.
    pub fn ir(self) -> Ty {
        match self.base {
            Base::Float | Base::Void => Ty::Float,
            Base::Point | Base::Vector | Base::Normal | Base::Color => Ty::Vec3,
            Base::Matrix => Ty::Mat4,
            Base::String => Ty::Str,
            Base::Bool => Ty::Bool,
        }
    }
}

impl fmt::Display for SlTy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let b = match self.base {
            Base::Float => "float",
            Base::Point => "point",
            Base::Vector => "vector",
            Base::Normal => "normal",
            Base::Color => "color",
            Base::Matrix => "matrix",
            Base::String => "string",
            Base::Void => "void",
            Base::Bool => "boolean",
        };
        match self.array {
            Some(n) => write!(f, "{b}[{n}]"),
            None => f.write_str(b),
        }
    }
}

/// How an argument of type `from` converts to a parameter of type `to`:
/// `None` if it cannot, else a cost (0 exact, 1 among point/vector/normal,
/// 2 float to triple or matrix).
pub fn conversion_cost(from: SlTy, to: SlTy) -> Option<u32> {
    if from == to {
        return Some(0);
    }
    if from.array.is_some() || to.array.is_some() {
        return None;
    }
    if from.is_geometric() && to.is_geometric() {
        return Some(1);
    }
    if from.is_float() && (to.is_triple() || to.base == Base::Matrix) {
        return Some(2);
    }
    None
}
