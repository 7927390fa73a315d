//! The inputs of all points in the GPU backend's buffers.

use super::bind::{bind, BindError, Source};
use crate::interp::InputData;
use salt_compiler::backend::wgsl::Layout;
use salt_compiler::ir::Kernel;

/// The `inputs` (varying, structure of arrays) and `uniforms` buffers of
/// `n` points of `src`, laid out as `layout` says.
pub fn pack(
    kernel: &Kernel,
    layout: &Layout,
    src: &dyn Source,
    n: usize,
) -> Result<(Vec<f32>, Vec<f32>), BindError> {
    let mut varying = vec![0f32; layout.input_components as usize * n];
    let mut uniforms = vec![0f32; layout.uniform_components as usize];
    for (i, input) in kernel.inputs().iter().enumerate() {
        let (uniform, base) = layout.inputs[i];
        let base = base as usize;
        match bind::<f32>(input, src, 0..n)? {
            InputData::Uniform(v) if uniform => uniforms[base..base + v.len()].copy_from_slice(&v),
            // A value shared by every point of a varying slot: repeated.
            InputData::Uniform(v) => {
                for (c, x) in v.iter().enumerate() {
                    varying[(base + c) * n..(base + c + 1) * n].fill(*x);
                }
            }
            InputData::Varying(v) => varying[base * n..base * n + v.len()].copy_from_slice(&v),
        }
    }
    Ok((varying, uniforms))
}
