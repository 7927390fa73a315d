//! The global variables of each shader type and whether a shader may
//! write them (RenderMan Interface Specification, "Predefined variables").

use super::types::SlTy;
use crate::ast::ShaderKind;

/// (name, type, shader types that see it as "r" read-only or "w" writable:
/// one letter per kind in the order surface, displacement, light, volume,
/// imager; `-` absent).
const GLOBALS: &[(&str, SlTy, &str)] = &[
    ("P", SlTy::POINT, "wwrrr"),
    ("N", SlTy::NORMAL, "wwr--"),
    ("Ng", SlTy::NORMAL, "rrr--"),
    ("I", SlTy::VECTOR, "rr-r-"),
    ("E", SlTy::POINT, "rrrr-"),
    ("s", SlTy::FLOAT, "rrr--"),
    ("t", SlTy::FLOAT, "rrr--"),
    ("u", SlTy::FLOAT, "rrr--"),
    ("v", SlTy::FLOAT, "rrr--"),
    ("du", SlTy::FLOAT, "rrr--"),
    ("dv", SlTy::FLOAT, "rrr--"),
    ("dPdu", SlTy::VECTOR, "rrr--"),
    ("dPdv", SlTy::VECTOR, "rrr--"),
    ("Cs", SlTy::COLOR, "r----"),
    ("Os", SlTy::COLOR, "r----"),
    ("Ci", SlTy::COLOR, "w--ww"),
    ("Oi", SlTy::COLOR, "w--ww"),
    ("Ps", SlTy::POINT, "--r--"),
    ("L", SlTy::VECTOR, "--w--"),
    ("Cl", SlTy::COLOR, "--w--"),
    ("Ol", SlTy::COLOR, "--w--"),
    ("alpha", SlTy::FLOAT, "----w"),
    ("time", SlTy::FLOAT, "rrrrr"),
    ("dtime", SlTy::FLOAT, "rrrrr"),
    ("ncomps", SlTy::FLOAT, "rrrrr"),
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    Read,
    Write,
}

fn column(kind: ShaderKind) -> usize {
    match kind {
        ShaderKind::Surface => 0,
        ShaderKind::Displacement => 1,
        ShaderKind::Light => 2,
        ShaderKind::Volume => 3,
        ShaderKind::Imager => 4,
    }
}

/// The global `name` as a shader of `kind` sees it.
pub fn lookup(kind: ShaderKind, name: &str) -> Option<(SlTy, Access)> {
    let (_, ty, access) = GLOBALS.iter().find(|(n, _, _)| *n == name)?;
    match access.as_bytes()[column(kind)] {
        b'r' => Some((*ty, Access::Read)),
        b'w' => Some((*ty, Access::Write)),
        _ => None,
    }
}

/// The globals a shader of `kind` sees.
pub fn names(kind: ShaderKind) -> impl Iterator<Item = &'static str> {
    GLOBALS
        .iter()
        .filter(move |(_, _, access)| access.as_bytes()[column(kind)] != b'-')
        .map(|(n, _, _)| *n)
}

/// Whether `name` is a global of some other shader type (for a helpful
/// "not available in this shader type" message).
pub fn exists_elsewhere(name: &str) -> bool {
    GLOBALS.iter().any(|(n, _, _)| *n == name)
}

/// Kinds whose shaders see the global, for notes.
pub fn kinds_with(name: &str) -> Vec<&'static str> {
    let names = ["surface", "displacement", "light", "volume", "imager"];
    GLOBALS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, _, a)| {
            a.bytes()
                .zip(names)
                .filter(|(b, _)| *b != b'-')
                .map(|(_, n)| n)
                .collect()
        })
        .unwrap_or_default()
}

/// Globals whose values the shader type produces (kernel outputs) when the
/// shader writes or reads them.
pub fn outputs(kind: ShaderKind) -> &'static [&'static str] {
    match kind {
        ShaderKind::Surface => &["Ci", "Oi", "N"],
        ShaderKind::Displacement => &["P", "N"],
        ShaderKind::Light => &["Cl", "L", "Ol"],
        ShaderKind::Volume => &["Ci", "Oi"],
        ShaderKind::Imager => &["Ci", "Oi", "alpha"],
    }
}
