//! Where each kernel input and output lives in the buffers: the binding
//! layout embedders program against (the table is in the module doc).

use crate::ir::{Kernel, Ty};

/// Where each kernel input and output lives in the buffers.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Layout {
    /// Per kernel input: (`uniform` buffer?, base component index).
    pub inputs: Vec<(bool, u32)>,
    /// Components per point in the `inputs` buffer.
    pub input_components: u32,
    pub uniform_components: u32,
    /// Per kernel output: base component index in `outputs`.
    pub outputs: Vec<u32>,
    pub output_components: u32,
    /// Whether binding 4, `point_ids`, exists: the kernel calls
    /// `random()` ([`Kernel::uses_point_ids`]).
    pub point_ids: bool,
    /// Whether binding 5, `status`, exists: a point can stop, in a loop
    /// past the budget or at a failure ([`Kernel::can_stop`]).
    pub status: bool,
    /// Image files read by `texture()`/`environment()` (indices into
    /// `Kernel::strings`), in binding order after the noise textures.
    pub images: Vec<u32>,
    /// Noise textures (bindings 6 + 2t and 7 + 2t).
    pub noise_textures: u32,
    /// Binding of the first image.
    pub image_binding: u32,
    /// The kernel's constant tables (permutations, gradients), each once
    /// by name, as 32-bit patterns (`Int` tables as i32, `Float` tables
    /// as f32), bound read-only at [`Layout::table_binding`]; the module
    /// reads table t at its offset here.
    pub tables: Vec<u32>,
    /// Each table's name and offset in [`Layout::tables`].
    pub table_offsets: Vec<(String, u32)>,
    /// Binding of the tables buffer (after the images), when there are
    /// tables.
    pub table_binding: Option<u32>,
    /// Binding of the ray scene (`salt_rays`, read-only f32 words in
    /// `ir::rays`' layout, after the tables), when the kernel casts rays
    /// ([`Kernel::uses_rays`]).
    pub rays_binding: Option<u32>,
    /// Workgroup size of `main`.
    pub workgroup_size: u32,
    /// A function module's `SaltParams` uniform (`--params uniform`), as
    /// its caller packs it.
    pub params: Option<ParamsLayout>,
}

/// The byte layout of a function module's `SaltParams` (WGSL's uniform
/// layout: an `f32` on 4 bytes, a `vec3<f32>` on 16).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParamsLayout {
    /// The uniform's binding (in the module's bind group).
    pub binding: u32,
    /// Each field's name and byte offset, in order.
    pub fields: Vec<(String, u32)>,
    /// The struct's size in bytes.
    pub size: u32,
}

impl Layout {
    pub fn of(k: &Kernel) -> Layout {
        let mut l = Layout {
            workgroup_size: 64,
            ..Layout::default()
        };
        for i in k.inputs() {
            if i.ty == Ty::Mat4 {
                l.inputs.push((true, l.uniform_components));
                l.uniform_components += 16;
            } else {
                l.inputs.push((false, l.input_components));
                l.input_components += i.ty.width() as u32;
            }
        }
        for o in k.outputs() {
            l.outputs.push(l.output_components);
            l.output_components += o.ty.width() as u32;
        }
        l.point_ids = k.uses_point_ids();
        l.status = k.can_stop();
        l.images = k.image_files().into_iter().map(|(file, _)| file).collect();
        l.noise_textures = k.noise_textures().len() as u32;
        l.image_binding = 6 + 2 * l.noise_textures;
        let bodies = std::iter::once(k).chain(k.functions().iter().map(|f| &f.body));
        for t in bodies.flat_map(|b| b.tables()) {
            if l.table_offsets.iter().any(|(n, _)| *n == t.name) {
                continue;
            }
            l.table_offsets
                .push((t.name.clone(), l.tables.len() as u32));
            l.tables.extend(t.data.iter().map(|v| match t.ty {
                Ty::Float => (*v as f32).to_bits(),
                _ => *v as i32 as u32,
            }));
        }
        if !l.tables.is_empty() {
            l.table_binding = Some(l.image_binding + l.images.len() as u32);
        }
        if k.uses_rays() {
            l.rays_binding = Some(
                l.table_binding
                    .map_or(l.image_binding + l.images.len() as u32, |t| t + 1),
            );
        }
        l
    }

    /// The offset of table `name` in [`Layout::tables`].
    pub fn table_offset(&self, name: &str) -> Option<u32> {
        self.table_offsets
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, o)| *o)
    }
}
