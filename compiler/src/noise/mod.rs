//! Noise: the independent f64 reference implementations. (The expansion
//! of noise intrinsics into IR arrives with the noise issue; until then
//! both backends evaluate intrinsics with these functions.)

pub mod expand;
pub mod reference;
pub mod spec;
