//! The module: types, the globals of the binding layout, constant
//! tables, one naga function per helper and the `main` entry point.

use super::function::{FnBuilder, Source};
use super::{GpuError, Layout};
use crate::ir::{self, Kernel, Ty};
use naga::{
    AddressSpace, BinaryOperator as NB, Binding, BuiltIn, EntryPoint, Expression as E, Function,
    FunctionArgument, FunctionResult, GlobalVariable, Handle, ImageClass, ImageDimension, Literal,
    LocalVariable, MemoryDecorations, Module, ResourceBinding, Scalar, ScalarKind, ShaderStage,
    Span, Statement, StorageAccess, StructMember, Type, TypeInner, VectorSize,
};
use std::collections::HashMap;

#[derive(Default)]
pub(super) struct Globals {
    pub(super) info: Option<Handle<GlobalVariable>>,
    pub(super) inputs: Option<Handle<GlobalVariable>>,
    pub(super) uniforms: Option<Handle<GlobalVariable>>,
    pub(super) outputs: Option<Handle<GlobalVariable>>,
    pub(super) point_ids: Option<Handle<GlobalVariable>>,
    pub(super) status: Option<Handle<GlobalVariable>>,
    /// The read-only buffer of every constant table.
    pub(super) tables: Option<Handle<GlobalVariable>>,
    /// The read-only ray scene (`ir::rays`' words).
    pub(super) rays: Option<Handle<GlobalVariable>>,
    /// (texture, its sampler, texels per side) per noise texture; a
    /// function module declares the sampler only where the kernel samples
    /// through it ([`Kernel::samples_noise_texture`]).
    pub(super) textures: Vec<(Handle<GlobalVariable>, Option<Handle<GlobalVariable>>, u32)>,
    /// (string index, image) per image file.
    pub(super) images: Vec<(u32, Handle<GlobalVariable>)>,
    /// A function module's `salt_params: SaltParams` uniform.
    pub(super) params: Option<Handle<GlobalVariable>>,
}

pub(super) struct ModuleBuilder {
    pub(super) m: Module,
    pub(super) types: HashMap<&'static str, Handle<Type>>,
    pub(super) globals: Globals,
    pub(super) tables: HashMap<String, (Handle<GlobalVariable>, usize)>,
    /// Offsets of the kernel's tables in the tables buffer, by name.
    pub(super) table_offsets: HashMap<String, u32>,
    /// The bits of the kernel's constants that are not finite in f32, in
    /// the order of the `salt_nonfinite` table (see [`Self::nonfinite`]).
    pub(super) nonfinite: Vec<u32>,
    /// Where a function module's resources go: (group, the binding of the
    /// compute form's first resource, binding 6). `None`: the compute
    /// form's group 0 layout.
    pub(super) resources_at: Option<(u32, u32)>,
}

pub(super) const F32: Scalar = Scalar {
    kind: ScalarKind::Float,
    width: 4,
};
pub(super) const I32: Scalar = Scalar {
    kind: ScalarKind::Sint,
    width: 4,
};
pub(super) const U32: Scalar = Scalar {
    kind: ScalarKind::Uint,
    width: 4,
};
/// Read-only storage.
const READ: AddressSpace = AddressSpace::Storage {
    access: StorageAccess::LOAD,
};

pub(super) const BOOL: Scalar = Scalar {
    kind: ScalarKind::Bool,
    width: 1,
};

impl ModuleBuilder {
    pub(super) fn new() -> ModuleBuilder {
        ModuleBuilder {
            m: Module::default(),
            types: HashMap::new(),
            globals: Globals::default(),
            tables: HashMap::new(),
            table_offsets: HashMap::new(),
            nonfinite: Vec::new(),
            resources_at: None,
        }
    }

    /// The binding of the compute form's binding `b` (the buffers 0-5
    /// exist only there; the resources from 6 on move where a function
    /// module's caller puts them).
    fn binding(&self, b: u32) -> ResourceBinding {
        match self.resources_at {
            None => ResourceBinding {
                group: 0,
                binding: b,
            },
            Some((group, first)) => ResourceBinding {
                group,
                binding: first + b - 6,
            },
        }
    }

    pub(super) fn ty_inner(&mut self, key: &'static str, inner: TypeInner) -> Handle<Type> {
        if let Some(h) = self.types.get(key) {
            return *h;
        }
        let h = self
            .m
            .types
            .insert(Type { name: None, inner }, Span::UNDEFINED);
        self.types.insert(key, h);
        h
    }
    pub(super) fn f32(&mut self) -> Handle<Type> {
        self.ty_inner("f32", TypeInner::Scalar(F32))
    }
    pub(super) fn u32(&mut self) -> Handle<Type> {
        self.ty_inner("u32", TypeInner::Scalar(U32))
    }
    pub(super) fn ty(&mut self, t: Ty) -> Handle<Type> {
        match t {
            Ty::Float => self.f32(),
            Ty::Int | Ty::Str => self.ty_inner("i32", TypeInner::Scalar(I32)),
            Ty::Bool => self.ty_inner("bool", TypeInner::Scalar(BOOL)),
            Ty::Vec3 => self.ty_inner(
                "vec3",
                TypeInner::Vector {
                    size: VectorSize::Tri,
                    scalar: F32,
                },
            ),
            Ty::Mat4 => self.ty_inner(
                "mat4",
                TypeInner::Matrix {
                    columns: VectorSize::Quad,
                    rows: VectorSize::Quad,
                    scalar: F32,
                },
            ),
        }
    }
    /// `array<u32>`, runtime-sized.
    fn u32_array(&mut self) -> Handle<Type> {
        let u32t = self.u32();
        self.ty_inner(
            "array_u32",
            TypeInner::Array {
                base: u32t,
                size: naga::ArraySize::Dynamic,
                stride: 4,
            },
        )
    }

    fn f32_array(&mut self) -> Handle<Type> {
        let f32t = self.f32();
        self.ty_inner(
            "array_f32",
            TypeInner::Array {
                base: f32t,
                size: naga::ArraySize::Dynamic,
                stride: 4,
            },
        )
    }

    pub(super) fn vec4(&mut self) -> Handle<Type> {
        self.ty_inner(
            "vec4",
            TypeInner::Vector {
                size: VectorSize::Quad,
                scalar: F32,
            },
        )
    }
    pub(super) fn vec2(&mut self) -> Handle<Type> {
        self.ty_inner(
            "vec2",
            TypeInner::Vector {
                size: VectorSize::Bi,
                scalar: F32,
            },
        )
    }
    pub(super) fn ivec2(&mut self) -> Handle<Type> {
        self.ty_inner(
            "ivec2",
            TypeInner::Vector {
                size: VectorSize::Bi,
                scalar: I32,
            },
        )
    }

    pub(super) fn global(
        &mut self,
        name: &str,
        space: AddressSpace,
        binding: u32,
        ty: Handle<Type>,
    ) -> Handle<GlobalVariable> {
        self.m.global_variables.append(
            GlobalVariable {
                name: Some(name.into()),
                space,
                binding: Some(self.binding(binding)),
                ty,
                init: None,
                memory_decorations: MemoryDecorations::empty(),
            },
            Span::UNDEFINED,
        )
    }

    pub(super) fn declare_globals(&mut self, k: &Kernel, layout: &Layout) {
        let u32t = self.u32();
        let info_ty = self.m.types.insert(
            Type {
                name: Some("SaltInfo".into()),
                inner: TypeInner::Struct {
                    members: ["n", "row", "budget"]
                        .iter()
                        .enumerate()
                        .map(|(i, n)| StructMember {
                            name: Some((*n).into()),
                            ty: u32t,
                            binding: None,
                            offset: 4 * i as u32,
                        })
                        .collect(),
                    span: 12,
                },
            },
            Span::UNDEFINED,
        );
        self.globals.info = Some(self.global("info", AddressSpace::Uniform, 0, info_ty));
        let farr = self.f32_array();
        let uarr = self.u32_array();
        let rw = AddressSpace::Storage {
            access: StorageAccess::LOAD | StorageAccess::STORE,
        };
        self.globals.inputs = Some(self.global("inputs", READ, 1, farr));
        self.globals.uniforms = Some(self.global("uniforms", READ, 2, farr));
        self.globals.outputs = Some(self.global("outputs", rw, 3, farr));
        if layout.point_ids {
            self.globals.point_ids = Some(self.global("point_ids", READ, 4, uarr));
        }
        if layout.status {
            self.globals.status = Some(self.global("status", rw, 5, uarr));
        }
        self.declare_resources(k, layout);
    }

    /// The noise textures, images and the tables buffer (bindings 6 on in
    /// the compute form).
    pub(super) fn declare_resources(&mut self, k: &Kernel, layout: &Layout) {
        let uarr = self.u32_array();
        let img = self.ty_inner(
            "texture2d",
            TypeInner::Image {
                dim: ImageDimension::D2,
                arrayed: false,
                class: ImageClass::Sampled {
                    kind: ScalarKind::Float,
                    multi: false,
                },
            },
        );
        let samp = self.ty_inner("sampler", TypeInner::Sampler { comparison: false });
        for (t, nt) in k.noise_textures().iter().enumerate() {
            let tex = self.global(
                &format!("noise_texture{t}"),
                AddressSpace::Handle,
                6 + 2 * t as u32,
                img,
            );
            let sampled = self.resources_at.is_none() || k.samples_noise_texture(t as u32);
            let s = sampled.then(|| {
                self.global(
                    &format!("noise_sampler{t}"),
                    AddressSpace::Handle,
                    7 + 2 * t as u32,
                    samp,
                )
            });
            self.globals
                .textures
                .push((tex, s, 61 * nt.texels_per_unit));
        }
        for (i, file) in layout.images.iter().enumerate() {
            let g = self.global(
                &format!("image{i}"),
                AddressSpace::Handle,
                layout.image_binding + i as u32,
                img,
            );
            self.globals.images.push((*file, g));
        }
        if let Some(binding) = layout.table_binding {
            self.globals.tables = Some(self.global("salt_tables", READ, binding, uarr));
            self.table_offsets = layout.table_offsets.iter().cloned().collect();
        }
        if let Some(binding) = layout.rays_binding {
            let farr = self.f32_array();
            self.globals.rays = Some(self.global("salt_rays", READ, binding, farr));
        }
    }

    /// Where table `name` lives when the tables are in a buffer: the
    /// buffer and the table's offset in it (`None`: private arrays).
    pub(super) fn table_in_buffer(&self, name: &str) -> Option<(Handle<GlobalVariable>, u32)> {
        let g = self.globals.tables?;
        let offset = self
            .table_offsets
            .get(name)
            .expect("Layout::of lists every table");
        Some((g, *offset))
    }

    /// The global of image file `strings[file]`.
    pub(super) fn image(&self, file: u32) -> Handle<GlobalVariable> {
        self.globals
            .images
            .iter()
            .find(|(f, _)| *f == file)
            .expect("Layout::of lists every image")
            .1
    }

    /// Collects the constants of `k` and its helpers that are infinite or
    /// NaN in f32. naga accepts no such literal (and its WGSL front end
    /// folds constant bitcasts back into one), so they are read from a
    /// private table and bitcast at run time.
    pub(super) fn collect_nonfinite(&mut self, k: &Kernel) {
        let bodies = std::iter::once(k).chain(k.functions().iter().map(|f| &f.body));
        for body in bodies {
            for (_, e) in body.exprs().iter() {
                if let ir::Expr::Float(v) = e.expr {
                    let bits = (v as f32).to_bits();
                    if !(v as f32).is_finite() && !self.nonfinite.contains(&bits) {
                        self.nonfinite.push(bits);
                    }
                }
            }
        }
    }

    /// The table of the non-finite constants, and the index of `bits`.
    pub(super) fn nonfinite(&mut self, bits: u32) -> (Handle<GlobalVariable>, usize) {
        let i = self
            .nonfinite
            .iter()
            .position(|b| *b == bits)
            .expect("collect_nonfinite saw every constant");
        let table = ir::Table {
            name: "salt_nonfinite".into(),
            ty: Ty::Int,
            data: self.nonfinite.iter().map(|b| *b as i32 as f64).collect(),
        };
        (self.table(&table).0, i)
    }

    /// A private global holding a constant table.
    pub(super) fn table(&mut self, t: &ir::Table) -> (Handle<GlobalVariable>, usize) {
        if let Some(v) = self.tables.get(&t.name) {
            return *v;
        }
        let elem = self.ty(t.ty);
        let arr = self.m.types.insert(
            Type {
                name: None,
                inner: TypeInner::Array {
                    base: elem,
                    size: naga::ArraySize::Constant(
                        std::num::NonZeroU32::new(t.data.len() as u32).expect("non-empty table"),
                    ),
                    stride: 4,
                },
            },
            Span::UNDEFINED,
        );
        let comps: Vec<Handle<E>> = t
            .data
            .iter()
            .map(|v| {
                let lit = if t.ty == Ty::Int {
                    Literal::I32(*v as i32)
                } else {
                    Literal::F32(*v as f32)
                };
                self.m
                    .global_expressions
                    .append(E::Literal(lit), Span::UNDEFINED)
            })
            .collect();
        let init = self.m.global_expressions.append(
            E::Compose {
                ty: arr,
                components: comps,
            },
            Span::UNDEFINED,
        );
        let g = self.m.global_variables.append(
            GlobalVariable {
                name: Some(t.name.clone()),
                space: AddressSpace::Private,
                binding: None,
                ty: arr,
                init: Some(init),
                memory_decorations: MemoryDecorations::empty(),
            },
            Span::UNDEFINED,
        );
        self.tables.insert(t.name.clone(), (g, t.data.len()));
        (g, t.data.len())
    }

    pub(super) fn helper(&mut self, f: &ir::Function) -> Result<Handle<Function>, GpuError> {
        let mut func = Function {
            name: Some(f.name.clone()),
            ..Default::default()
        };
        for i in f.body.inputs() {
            let ty = self.ty(i.ty);
            func.arguments.push(FunctionArgument {
                name: Some(i.name()),
                ty,
                binding: None,
            });
        }
        let rty = self.ty(f.body.exprs()[f.result].ty);
        func.result = Some(FunctionResult {
            ty: rty,
            binding: None,
        });
        let mut fb = FnBuilder::new(func, Source::Arguments, &f.body);
        fb.block(self, f.body.body())?;
        let r = fb.value(f.result);
        fb.flush();
        fb.push(Statement::Return { value: Some(r) });
        let func = fb.finish();
        Ok(self.m.functions.append(func, Span::UNDEFINED))
    }

    pub(super) fn entry(
        &mut self,
        k: &Kernel,
        layout: &Layout,
        functions: &[Handle<Function>],
    ) -> Result<(), GpuError> {
        let uvec3 = self.ty_inner(
            "uvec3",
            TypeInner::Vector {
                size: VectorSize::Tri,
                scalar: U32,
            },
        );
        let mut func = Function {
            name: Some("main".into()),
            ..Default::default()
        };
        func.arguments.push(FunctionArgument {
            name: Some("gid".into()),
            ty: uvec3,
            binding: Some(Binding::BuiltIn(BuiltIn::GlobalInvocationId)),
        });
        let u32t = self.u32();
        let idx_var = func.local_variables.append(
            LocalVariable {
                name: Some("point".into()),
                ty: u32t,
                init: None,
            },
            Span::UNDEFINED,
        );
        let mut fb = FnBuilder::new(func, Source::Buffers(layout.clone()), k);
        fb.point = Some(idx_var);
        // point = gid.x + gid.y * info.row; if point >= info.n { return; }
        let gid = fb.add(E::FunctionArgument(0));
        let gx = fb.add(E::AccessIndex {
            base: gid,
            index: 0,
        });
        let gy = fb.add(E::AccessIndex {
            base: gid,
            index: 1,
        });
        let row = fb.info_field(self, 1);
        let m = fb.add(E::Binary {
            op: NB::Multiply,
            left: gy,
            right: row,
        });
        let p = fb.add(E::Binary {
            op: NB::Add,
            left: gx,
            right: m,
        });
        let pv = fb.add(E::LocalVariable(idx_var));
        fb.push(Statement::Store {
            pointer: pv,
            value: p,
        });
        let n = fb.info_field(self, 0);
        let p2 = fb.load_point();
        let out_of_range = fb.add(E::Binary {
            op: NB::GreaterEqual,
            left: p2,
            right: n,
        });
        fb.flush();
        let mut ret = naga::Block::new();
        ret.push(Statement::Return { value: None }, Span::UNDEFINED);
        fb.push(Statement::If {
            condition: out_of_range,
            accept: ret,
            reject: naga::Block::new(),
        });
        self.kernel_locals(&mut fb, k);
        fb.functions = functions.to_vec();
        fb.block(self, k.body())?;
        // Outputs.
        for (o, base) in k.outputs().iter().zip(&layout.outputs) {
            let lv = fb.locals[&o.local.index()];
            let ptr = fb.add(E::LocalVariable(lv));
            let v = fb.add(E::Load { pointer: ptr });
            for c in 0..o.ty.width() {
                let comp = if o.ty.width() == 1 {
                    v
                } else {
                    fb.add(E::AccessIndex {
                        base: v,
                        index: c as u32,
                    })
                };
                let idx = fb.soa_index(self, base + c as u32);
                let buf = fb.add(E::GlobalVariable(self.globals.outputs.expect("declared")));
                let slot = fb.add(E::Access {
                    base: buf,
                    index: idx,
                });
                fb.push(Statement::Store {
                    pointer: slot,
                    value: comp,
                });
            }
        }
        let func = fb.finish();
        self.m.entry_points.push(EntryPoint {
            name: "main".into(),
            stage: ShaderStage::Compute,
            early_depth_test: None,
            workgroup_size: [layout.workgroup_size, 1, 1],
            workgroup_size_overrides: None,
            function: func,
            mesh_info: None,
            task_payload: None,
            incoming_ray_payload: None,
        });
        Ok(())
    }

    /// One naga local per kernel local (arrays with WGSL's strides).
    pub(super) fn kernel_locals(&mut self, fb: &mut FnBuilder, k: &Kernel) {
        for (h, l) in k.locals().iter() {
            let mut ty = self.ty(l.ty);
            if let Some(len) = l.len {
                let stride = (l.ty.width() as u32 * 4).max(4);
                let stride = if l.ty == Ty::Vec3 {
                    16
                } else if l.ty == Ty::Mat4 {
                    64
                } else {
                    stride
                };
                ty = self.m.types.insert(
                    Type {
                        name: None,
                        inner: TypeInner::Array {
                            base: ty,
                            size: naga::ArraySize::Constant(
                                std::num::NonZeroU32::new(len).expect("len"),
                            ),
                            stride,
                        },
                    },
                    Span::UNDEFINED,
                );
            }
            let lv = fb.f.local_variables.append(
                LocalVariable {
                    name: Some(sanitize(&l.name)),
                    ty,
                    init: None,
                },
                Span::UNDEFINED,
            );
            fb.locals.insert(h.index(), lv);
        }
    }
}

pub(super) fn sanitize(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("v_{s}")
}
