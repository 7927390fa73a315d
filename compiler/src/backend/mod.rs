//! Backends written in the compiler: the WGSL writer, and the same module
//! in GLSL, HLSL, Metal and SPIR-V through naga's writers (the
//! interpreter, the oracle, is in salt-runtime).

pub mod languages;
pub mod wgsl;
