//! The shader library shipped inside the compiler: headers found by
//! `#include` after the user's own directories, under `<stdlib/NAME>`,
//! and the standard shaders every RenderMan renderer has, which a RIB
//! scene may name without a file.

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

/// The standard shaders (`stdlib/shaders/NAME.sl`), by shader name.
const SHADERS: &[(&str, &str)] = &[
    ("constant", include_str!("../../stdlib/shaders/constant.sl")),
    ("matte", include_str!("../../stdlib/shaders/matte.sl")),
    ("metal", include_str!("../../stdlib/shaders/metal.sl")),
    (
        "shinymetal",
        include_str!("../../stdlib/shaders/shinymetal.sl"),
    ),
    ("plastic", include_str!("../../stdlib/shaders/plastic.sl")),
    (
        "paintedplastic",
        include_str!("../../stdlib/shaders/paintedplastic.sl"),
    ),
    (
        "defaultsurface",
        include_str!("../../stdlib/shaders/defaultsurface.sl"),
    ),
    (
        "ambientlight",
        include_str!("../../stdlib/shaders/ambientlight.sl"),
    ),
    (
        "distantlight",
        include_str!("../../stdlib/shaders/distantlight.sl"),
    ),
    (
        "pointlight",
        include_str!("../../stdlib/shaders/pointlight.sl"),
    ),
    (
        "spotlight",
        include_str!("../../stdlib/shaders/spotlight.sl"),
    ),
    (
        "shadowspot",
        include_str!("../../stdlib/shaders/shadowspot.sl"),
    ),
    (
        "shadowpoint",
        include_str!("../../stdlib/shaders/shadowpoint.sl"),
    ),
    (
        "shadowdistant",
        include_str!("../../stdlib/shaders/shadowdistant.sl"),
    ),
    ("fog", include_str!("../../stdlib/shaders/fog.sl")),
    ("depthcue", include_str!("../../stdlib/shaders/depthcue.sl")),
    ("bumpy", include_str!("../../stdlib/shaders/bumpy.sl")),
    (
        "background",
        include_str!("../../stdlib/shaders/background.sl"),
    ),
];

/// The source of a standard shader.
pub fn standard_shader(name: &str) -> Option<&'static str> {
    SHADERS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Names of the standard shaders.
pub fn standard_shader_names() -> impl Iterator<Item = &'static str> {
    SHADERS.iter().map(|(n, _)| *n)
}
