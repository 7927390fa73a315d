//! The shader library shipped inside the compiler: headers found by
//! `#include` after the user's own directories, under `<stdlib/NAME>`.

const FILES: &[(&str, &str)] = &[
    ("filterwidth.h", include_str!("../../stdlib/filterwidth.h")),
    ("noises.h", include_str!("../../stdlib/noises.h")),
    ("noises.sl", include_str!("../../stdlib/noises.sl")),
    ("patterns.h", include_str!("../../stdlib/patterns.h")),
];

/// RSL's lighting functions (`diffuse`, `specular`, `phong`) in RSL; every
/// shader is compiled with them.
pub const PRELUDE: &str = include_str!("../../stdlib/prelude.sl");

/// The text of a stdlib header.
pub fn lookup(name: &str) -> Option<&'static str> {
    FILES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Names of every stdlib file (for tests that check them like user code).
pub fn names() -> impl Iterator<Item = &'static str> {
    FILES.iter().map(|(n, _)| *n)
}
