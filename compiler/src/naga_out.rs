//! IR -> `naga::Module` -> validation -> WGSL text.
//!
//! The module has one compute entry point, `main`, over a batch of shading
//! points (one invocation per point), and one naga function per IR helper
//! function (the noise expansions, e.g. `salt_snoise_olano_3`).
//!
//! Binding layout (group 0), documented in the README for embedders:
//!
//! | binding | resource | contents |
//! |---|---|---|
//! | 0 | `var<uniform> info: SaltInfo` | `n` points, `row` invocations per dispatch row, `budget` loop iterations, `missing` (bit i: image i could not be loaded) |
//! | 1 | `var<storage, read> inputs: array<f32>` | varying inputs, structure of arrays: component c of input i at `(base_i + c) * n + point` |
//! | 2 | `var<storage, read> uniforms: array<f32>` | uniform inputs (coordinate-system matrices, 16 floats each, row-major) |
//! | 3 | `var<storage, read_write> outputs: array<f32>` | outputs, structure of arrays like the inputs |
//! | 4 | `var<storage, read> point_ids: array<u32>` | per-point ids for `random()` |
//! | 5 | `var<storage, read_write> status: array<u32>` | per point: 1 if a loop ran past the budget, 2 if it read a missing image |
//! | 6 + 2t, 7 + 2t | `texture_2d<f32>`, `sampler` | noise texture t (rgba32float: zconst, zgrad, wgrad) |
//! | 6 + 2T + i | `texture_2d<f32>` | image i of [`Layout::images`] (rgba32float, read with `textureLoad`, filtered in code as the interpreter does) |
//!
//! [`Layout`] gives the offsets. Matrices follow RenderMan's row-vector
//! convention: WGSL column j holds row j, so `M_wgsl * v` is `v * M`.

use crate::ir::{self, BinaryOp, Block, Expr, Kernel, MathFn, Stmt, Ty, UnaryOp};
use naga::{
    AddressSpace, BinaryOperator as NB, Binding, BuiltIn, EntryPoint, Expression as E, Function,
    FunctionArgument, FunctionResult, GlobalVariable, Handle, ImageClass, ImageDimension, Literal,
    LocalVariable, MathFunction as MF, MemoryDecorations, Module, RelationalFunction,
    ResourceBinding, SampleLevel, Scalar, ScalarKind, ShaderStage, Span, Statement, StorageAccess,
    StructMember, SwizzleComponent, Type, TypeInner, UnaryOperator as NU, VectorSize,
};
use std::collections::HashMap;
use std::fmt;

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
    pub uses_random: bool,
    /// Image files read by `texture()`/`environment()` (indices into
    /// `Kernel::strings`), in binding order after the noise textures.
    pub images: Vec<u32>,
    /// Noise textures (bindings 6 + 2t and 7 + 2t).
    pub noise_textures: u32,
    /// Binding of the first image.
    pub image_binding: u32,
    /// Workgroup size of `main`.
    pub workgroup_size: u32,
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
        for (_, e) in k.exprs().iter() {
            if let Expr::ImageTexel { file, .. } | Expr::ImageSize { file, .. } = e.expr {
                if !l.images.contains(&file) {
                    l.images.push(file);
                }
            }
        }
        l.noise_textures = k.noise_textures().len() as u32;
        l.image_binding = 6 + 2 * l.noise_textures;
        l
    }
}

/// Why a kernel cannot run on the GPU (yet), or an internal failure.
#[derive(Clone, Debug, PartialEq)]
pub enum GpuError {
    /// The kernel uses something the GPU backend does not implement.
    Unsupported(String),
    /// naga rejected the module: a bug in Salt; carries naga's message.
    Invalid(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::Unsupported(w) => write!(f, "the GPU backend does not support {w} yet"),
            GpuError::Invalid(m) => write!(
                f,
                "internal error: the generated module failed naga validation: {m}"
            ),
        }
    }
}

impl std::error::Error for GpuError {}

/// A validated module and its WGSL text.
pub struct GpuModule {
    pub module: Module,
    pub info: naga::valid::ModuleInfo,
    pub wgsl: String,
    pub layout: Layout,
}

/// Builds, validates and writes the module for a kernel.
pub fn emit(k: &Kernel) -> Result<GpuModule, GpuError> {
    let mut b = ModuleBuilder {
        m: Module::default(),
        types: HashMap::new(),
        globals: Globals::default(),
        tables: HashMap::new(),
    };
    let layout = Layout::of(k);
    b.declare_globals(k, &layout);
    let mut functions = Vec::new();
    for f in k.functions() {
        let h = b.helper(f)?;
        functions.push(h);
    }
    b.entry(k, &layout, &functions)?;
    let mut validator = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    );
    let info = validator
        .validate(&b.m)
        .map_err(|e| GpuError::Invalid(format!("{:?}", e.into_inner())))?;
    let wgsl = naga::back::wgsl::write_string(&b.m, &info, naga::back::wgsl::WriterFlags::empty())
        .map_err(|e| GpuError::Invalid(e.to_string()))?;
    Ok(GpuModule {
        module: b.m,
        info,
        wgsl,
        layout,
    })
}

#[derive(Default)]
struct Globals {
    info: Option<Handle<GlobalVariable>>,
    inputs: Option<Handle<GlobalVariable>>,
    uniforms: Option<Handle<GlobalVariable>>,
    outputs: Option<Handle<GlobalVariable>>,
    point_ids: Option<Handle<GlobalVariable>>,
    status: Option<Handle<GlobalVariable>>,
    textures: Vec<(Handle<GlobalVariable>, Handle<GlobalVariable>, u32)>,
    /// (string index, image) per image file.
    images: Vec<(u32, Handle<GlobalVariable>)>,
}

struct ModuleBuilder {
    m: Module,
    types: HashMap<&'static str, Handle<Type>>,
    globals: Globals,
    tables: HashMap<String, (Handle<GlobalVariable>, usize)>,
}

const F32: Scalar = Scalar {
    kind: ScalarKind::Float,
    width: 4,
};
const I32: Scalar = Scalar {
    kind: ScalarKind::Sint,
    width: 4,
};
const U32: Scalar = Scalar {
    kind: ScalarKind::Uint,
    width: 4,
};
const BOOL: Scalar = Scalar {
    kind: ScalarKind::Bool,
    width: 1,
};

impl ModuleBuilder {
    fn ty_inner(&mut self, key: &'static str, inner: TypeInner) -> Handle<Type> {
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
    fn f32(&mut self) -> Handle<Type> {
        self.ty_inner("f32", TypeInner::Scalar(F32))
    }
    fn u32(&mut self) -> Handle<Type> {
        self.ty_inner("u32", TypeInner::Scalar(U32))
    }
    fn ty(&mut self, t: Ty) -> Handle<Type> {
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
    fn vec4(&mut self) -> Handle<Type> {
        self.ty_inner(
            "vec4",
            TypeInner::Vector {
                size: VectorSize::Quad,
                scalar: F32,
            },
        )
    }
    fn vec2(&mut self) -> Handle<Type> {
        self.ty_inner(
            "vec2",
            TypeInner::Vector {
                size: VectorSize::Bi,
                scalar: F32,
            },
        )
    }
    fn ivec2(&mut self) -> Handle<Type> {
        self.ty_inner(
            "ivec2",
            TypeInner::Vector {
                size: VectorSize::Bi,
                scalar: I32,
            },
        )
    }

    fn global(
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
                binding: Some(ResourceBinding { group: 0, binding }),
                ty,
                init: None,
                memory_decorations: MemoryDecorations::empty(),
            },
            Span::UNDEFINED,
        )
    }

    fn declare_globals(&mut self, k: &Kernel, layout: &Layout) {
        let u32t = self.u32();
        let info_ty = self.m.types.insert(
            Type {
                name: Some("SaltInfo".into()),
                inner: TypeInner::Struct {
                    members: ["n", "row", "budget", "missing"]
                        .iter()
                        .enumerate()
                        .map(|(i, n)| StructMember {
                            name: Some((*n).into()),
                            ty: u32t,
                            binding: None,
                            offset: 4 * i as u32,
                        })
                        .collect(),
                    span: 16,
                },
            },
            Span::UNDEFINED,
        );
        self.globals.info = Some(self.global("info", AddressSpace::Uniform, 0, info_ty));
        let f32t = self.f32();
        let farr = self.ty_inner(
            "array_f32",
            TypeInner::Array {
                base: f32t,
                size: naga::ArraySize::Dynamic,
                stride: 4,
            },
        );
        let uarr = self.ty_inner(
            "array_u32",
            TypeInner::Array {
                base: u32t,
                size: naga::ArraySize::Dynamic,
                stride: 4,
            },
        );
        let read = AddressSpace::Storage {
            access: StorageAccess::LOAD,
        };
        let rw = AddressSpace::Storage {
            access: StorageAccess::LOAD | StorageAccess::STORE,
        };
        self.globals.inputs = Some(self.global("inputs", read, 1, farr));
        self.globals.uniforms = Some(self.global("uniforms", read, 2, farr));
        self.globals.outputs = Some(self.global("outputs", rw, 3, farr));
        self.globals.point_ids = Some(self.global("point_ids", read, 4, uarr));
        self.globals.status = Some(self.global("status", rw, 5, uarr));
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
            let s = self.global(
                &format!("noise_sampler{t}"),
                AddressSpace::Handle,
                7 + 2 * t as u32,
                samp,
            );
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
    }

    /// The global of image file `strings[file]`.
    fn image(&self, file: u32) -> Handle<GlobalVariable> {
        self.globals
            .images
            .iter()
            .find(|(f, _)| *f == file)
            .expect("Layout::of lists every image")
            .1
    }

    /// A private global holding a constant table.
    fn table(&mut self, t: &ir::Table) -> (Handle<GlobalVariable>, usize) {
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

    fn helper(&mut self, f: &ir::Function) -> Result<Handle<Function>, GpuError> {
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

    fn entry(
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
}

fn sanitize(name: &str) -> String {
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

enum Source {
    /// Helper functions: IR inputs are the function's arguments.
    Arguments,
    /// The entry point: IR inputs come from the buffers.
    Buffers(Layout),
}

/// Translates one IR body into a naga function, keeping naga's emit rules:
/// every non-pre-emitted expression is covered by exactly one `Emit`.
struct FnBuilder<'k> {
    f: Function,
    src: Source,
    k: &'k Kernel,
    vals: HashMap<usize, Handle<E>>,
    locals: HashMap<usize, Handle<LocalVariable>>,
    blocks: Vec<naga::Block>,
    emit_start: usize,
    point: Option<Handle<LocalVariable>>,
    functions: Vec<Handle<Function>>,
    loop_counter: u32,
    /// Nesting depth of each expression as the WGSL writer would inline it.
    depth: HashMap<Handle<E>, u32>,
}

/// Expressions nested deeper than this get a `let` name, so the WGSL text
/// stays within WGSL parsers' recursion limits (long noise sums).
const MAX_INLINE_DEPTH: u32 = 24;

fn children(e: &E) -> Vec<Handle<E>> {
    match e {
        E::Binary { left, right, .. } => vec![*left, *right],
        E::Unary { expr, .. } | E::As { expr, .. } => vec![*expr],
        E::Select {
            condition,
            accept,
            reject,
        } => vec![*condition, *accept, *reject],
        E::Math {
            arg,
            arg1,
            arg2,
            arg3,
            ..
        } => [Some(*arg), *arg1, *arg2, *arg3]
            .into_iter()
            .flatten()
            .collect(),
        E::Compose { components, .. } => components.clone(),
        E::Access { base, index } => vec![*base, *index],
        E::AccessIndex { base, .. } => vec![*base],
        E::Splat { value, .. } => vec![*value],
        E::Swizzle { vector, .. } => vec![*vector],
        E::Load { pointer } => vec![*pointer],
        E::Relational { argument, .. } => vec![*argument],
        _ => Vec::new(),
    }
}

fn pre_emitted(e: &E) -> bool {
    matches!(
        e,
        E::Literal(_)
            | E::Constant(_)
            | E::Override(_)
            | E::ZeroValue(_)
            | E::FunctionArgument(_)
            | E::GlobalVariable(_)
            | E::LocalVariable(_)
            | E::CallResult(_)
    )
}

impl<'k> FnBuilder<'k> {
    fn new(f: Function, src: Source, k: &'k Kernel) -> FnBuilder<'k> {
        FnBuilder {
            f,
            src,
            k,
            vals: HashMap::new(),
            locals: HashMap::new(),
            blocks: vec![naga::Block::new()],
            emit_start: 0,
            point: None,
            functions: Vec::new(),
            loop_counter: 0,
            depth: HashMap::new(),
        }
    }

    fn flush(&mut self) {
        let len = self.f.expressions.len();
        if len > self.emit_start {
            let range = self.f.expressions.range_from(self.emit_start);
            self.blocks
                .last_mut()
                .expect("block")
                .push(Statement::Emit(range), Span::UNDEFINED);
        }
        self.emit_start = len;
    }

    fn add(&mut self, e: E) -> Handle<E> {
        if pre_emitted(&e) {
            self.flush();
            let h = self.f.expressions.append(e, Span::UNDEFINED);
            self.emit_start = self.f.expressions.len();
            h
        } else {
            let d = 1 + children(&e)
                .iter()
                .map(|c| self.depth.get(c).copied().unwrap_or(0))
                .max()
                .unwrap_or(0);
            let h = self.f.expressions.append(e, Span::UNDEFINED);
            if d > MAX_INLINE_DEPTH {
                self.f
                    .named_expressions
                    .insert(h, format!("t{}", h.index()));
                self.depth.insert(h, 0);
            } else {
                self.depth.insert(h, d);
            }
            h
        }
    }

    fn push(&mut self, s: Statement) {
        self.flush();
        self.blocks
            .last_mut()
            .expect("block")
            .push(s, Span::UNDEFINED);
    }

    fn finish(mut self) -> Function {
        self.flush();
        self.f.body = self.blocks.pop().expect("body");
        self.f
    }

    fn lit_f(&mut self, v: f32) -> Handle<E> {
        self.add(E::Literal(Literal::F32(v)))
    }
    fn lit_i(&mut self, v: i32) -> Handle<E> {
        self.add(E::Literal(Literal::I32(v)))
    }
    fn lit_u(&mut self, v: u32) -> Handle<E> {
        self.add(E::Literal(Literal::U32(v)))
    }

    fn info_field(&mut self, mb: &ModuleBuilder, i: u32) -> Handle<E> {
        let g = self.add(E::GlobalVariable(mb.globals.info.expect("declared")));
        let a = self.add(E::AccessIndex { base: g, index: i });
        self.add(E::Load { pointer: a })
    }

    fn load_point(&mut self) -> Handle<E> {
        let pv = self.add(E::LocalVariable(self.point.expect("entry point")));
        self.add(E::Load { pointer: pv })
    }

    /// `component * n + point` as a u32 index.
    fn soa_index(&mut self, mb: &ModuleBuilder, component: u32) -> Handle<E> {
        let n = self.info_field(mb, 0);
        let c = self.lit_u(component);
        let cn = self.add(E::Binary {
            op: NB::Multiply,
            left: c,
            right: n,
        });
        let p = self.load_point();
        self.add(E::Binary {
            op: NB::Add,
            left: cn,
            right: p,
        })
    }

    fn value(&self, h: ir::Handle<ir::Expression>) -> Handle<E> {
        self.vals[&h.index()]
    }

    fn block(&mut self, mb: &mut ModuleBuilder, b: &Block) -> Result<(), GpuError> {
        for s in b {
            match s {
                Stmt::Emit(a, e) => {
                    for i in *a..*e {
                        let v = self.expr(mb, i as usize)?;
                        self.vals.insert(i as usize, v);
                    }
                }
                Stmt::Store { local, value } => {
                    let p = self.add(E::LocalVariable(self.locals[&local.index()]));
                    let v = self.value(*value);
                    self.push(Statement::Store {
                        pointer: p,
                        value: v,
                    });
                }
                Stmt::StoreElem {
                    local,
                    index,
                    value,
                } => {
                    let p = self.add(E::LocalVariable(self.locals[&local.index()]));
                    let len = self.k.locals()[*local].len.unwrap_or(1) as i32;
                    let i = self.clamp_index(self.value(*index), len);
                    let a = self.add(E::Access { base: p, index: i });
                    let v = self.value(*value);
                    self.push(Statement::Store {
                        pointer: a,
                        value: v,
                    });
                }
                Stmt::If {
                    cond,
                    accept,
                    reject,
                } => {
                    let c = self.value(*cond);
                    let a = self.sub_block(mb, accept)?;
                    let r = self.sub_block(mb, reject)?;
                    self.push(Statement::If {
                        condition: c,
                        accept: a,
                        reject: r,
                    });
                }
                Stmt::Loop { body, continuing } => {
                    // Bounded: each loop counts its iterations and stops
                    // (flagging `status`) past the budget, so an endless loop
                    // cannot hang the GPU.
                    let u32t = mb.u32();
                    self.loop_counter += 1;
                    let counter = self.f.local_variables.append(
                        LocalVariable {
                            name: Some(format!("salt_iterations{}", self.loop_counter)),
                            ty: u32t,
                            init: None,
                        },
                        Span::UNDEFINED,
                    );
                    let cp = self.add(E::LocalVariable(counter));
                    let zero = self.lit_u(0);
                    self.push(Statement::Store {
                        pointer: cp,
                        value: zero,
                    });
                    self.flush();
                    self.blocks.push(naga::Block::new());
                    let cp = self.add(E::LocalVariable(counter));
                    let cur = self.add(E::Load { pointer: cp });
                    let one = self.lit_u(1);
                    let next = self.add(E::Binary {
                        op: NB::Add,
                        left: cur,
                        right: one,
                    });
                    self.push(Statement::Store {
                        pointer: cp,
                        value: next,
                    });
                    let budget = self.info_field(mb, 2);
                    let over = self.add(E::Binary {
                        op: NB::Greater,
                        left: next,
                        right: budget,
                    });
                    self.flush();
                    self.blocks.push(naga::Block::new());
                    let st = self.add(E::GlobalVariable(mb.globals.status.expect("declared")));
                    let p = self.load_point();
                    let slot = self.add(E::Access { base: st, index: p });
                    let one = self.lit_u(1);
                    self.push(Statement::Store {
                        pointer: slot,
                        value: one,
                    });
                    self.push(Statement::Break);
                    self.flush();
                    let stop = self.blocks.pop().expect("block");
                    self.push(Statement::If {
                        condition: over,
                        accept: stop,
                        reject: naga::Block::new(),
                    });
                    self.block(mb, body)?;
                    self.flush();
                    let nb = self.blocks.pop().expect("block");
                    let nc = self.sub_block(mb, continuing)?;
                    self.push(Statement::Loop {
                        body: nb,
                        continuing: nc,
                        break_if: None,
                    });
                }
                Stmt::Break => self.push(Statement::Break),
                Stmt::Continue => self.push(Statement::Continue),
                // printf has no GPU form; the compiler notes it is dropped.
                Stmt::Printf { .. } => {}
            }
        }
        Ok(())
    }

    /// Translates an IR block into a new naga block.
    fn sub_block(&mut self, mb: &mut ModuleBuilder, b: &Block) -> Result<naga::Block, GpuError> {
        self.flush();
        self.blocks.push(naga::Block::new());
        self.block(mb, b)?;
        self.flush();
        Ok(self.blocks.pop().expect("block"))
    }

    fn clamp_index(&mut self, i: Handle<E>, len: i32) -> Handle<E> {
        let lo = self.lit_i(0);
        let hi = self.lit_i(len - 1);
        self.add(E::Math {
            fun: MF::Clamp,
            arg: i,
            arg1: Some(lo),
            arg2: Some(hi),
            arg3: None,
        })
    }

    fn math1(&mut self, fun: MF, a: Handle<E>) -> Handle<E> {
        self.add(E::Math {
            fun,
            arg: a,
            arg1: None,
            arg2: None,
            arg3: None,
        })
    }
    fn math2(&mut self, fun: MF, a: Handle<E>, b: Handle<E>) -> Handle<E> {
        self.add(E::Math {
            fun,
            arg: a,
            arg1: Some(b),
            arg2: None,
            arg3: None,
        })
    }
    fn bin(&mut self, op: NB, a: Handle<E>, b: Handle<E>) -> Handle<E> {
        self.add(E::Binary {
            op,
            left: a,
            right: b,
        })
    }
    /// `select(reject, accept, condition)` in WGSL's argument order.
    fn select(&mut self, condition: Handle<E>, accept: Handle<E>, reject: Handle<E>) -> Handle<E> {
        self.add(E::Select {
            condition,
            accept,
            reject,
        })
    }
    fn splat3(&mut self, v: Handle<E>) -> Handle<E> {
        self.add(E::Splat {
            size: VectorSize::Tri,
            value: v,
        })
    }
    fn xyz(&mut self, v: Handle<E>) -> Handle<E> {
        use SwizzleComponent::*;
        self.add(E::Swizzle {
            size: VectorSize::Tri,
            vector: v,
            pattern: [X, Y, Z, W],
        })
    }

    fn ty_of(&self, h: ir::Handle<ir::Expression>) -> Ty {
        self.k.exprs()[h].ty
    }

    /// Widens a float to a vector when the other operand is one.
    fn match_width(&mut self, v: Handle<E>, from: Ty, to: Ty) -> Handle<E> {
        if from == Ty::Float && to == Ty::Vec3 {
            self.splat3(v)
        } else {
            v
        }
    }

    fn expr(&mut self, mb: &mut ModuleBuilder, i: usize) -> Result<Handle<E>, GpuError> {
        let h = ir::Handle::<ir::Expression>::new(i);
        let e = &self.k.exprs()[h];
        let ty = e.ty;
        Ok(match &e.expr {
            Expr::Float(v) => self.lit_f(*v as f32),
            Expr::Int(v) => self.lit_i(*v),
            Expr::Bool(v) => self.add(E::Literal(Literal::Bool(*v))),
            Expr::Str(v) => self.lit_i(*v as i32),
            Expr::Compose(cs) => {
                let comps: Vec<Handle<E>> = cs.iter().map(|c| self.value(*c)).collect();
                if ty == Ty::Mat4 {
                    let v4 = mb.vec4();
                    let cols: Vec<Handle<E>> = comps
                        .chunks(4)
                        .map(|r| {
                            self.add(E::Compose {
                                ty: v4,
                                components: r.to_vec(),
                            })
                        })
                        .collect();
                    let mt = mb.ty(Ty::Mat4);
                    self.add(E::Compose {
                        ty: mt,
                        components: cols,
                    })
                } else {
                    let t = mb.ty(ty);
                    self.add(E::Compose {
                        ty: t,
                        components: comps,
                    })
                }
            }
            Expr::Splat(a, _) => {
                let v = self.value(*a);
                if ty == Ty::Mat4 {
                    let z = self.lit_f(0.0);
                    let v4 = mb.vec4();
                    let cols: Vec<Handle<E>> = (0..4)
                        .map(|c| {
                            let comps = (0..4).map(|r| if r == c { v } else { z }).collect();
                            self.add(E::Compose {
                                ty: v4,
                                components: comps,
                            })
                        })
                        .collect();
                    let mt = mb.ty(Ty::Mat4);
                    self.add(E::Compose {
                        ty: mt,
                        components: cols,
                    })
                } else {
                    self.splat3(v)
                }
            }
            Expr::Extract(a, c) => {
                let v = self.value(*a);
                if self.ty_of(*a) == Ty::Mat4 {
                    let col = self.add(E::AccessIndex {
                        base: v,
                        index: *c as u32 / 4,
                    });
                    self.add(E::AccessIndex {
                        base: col,
                        index: *c as u32 % 4,
                    })
                } else {
                    self.add(E::AccessIndex {
                        base: v,
                        index: *c as u32,
                    })
                }
            }
            Expr::Input(idx) => match &self.src {
                Source::Arguments => self.add(E::FunctionArgument(*idx)),
                Source::Buffers(layout) => {
                    let (uniform, base) = layout.inputs[*idx as usize];
                    if uniform {
                        let buf =
                            self.add(E::GlobalVariable(mb.globals.uniforms.expect("declared")));
                        let v4 = mb.vec4();
                        let mut cols = Vec::new();
                        for r in 0..4 {
                            let mut comps = Vec::new();
                            for c in 0..4 {
                                let ix = self.lit_u(base + 4 * r + c);
                                let slot = self.add(E::Access {
                                    base: buf,
                                    index: ix,
                                });
                                comps.push(self.add(E::Load { pointer: slot }));
                            }
                            cols.push(self.add(E::Compose {
                                ty: v4,
                                components: comps,
                            }));
                        }
                        let mt = mb.ty(Ty::Mat4);
                        self.add(E::Compose {
                            ty: mt,
                            components: cols,
                        })
                    } else {
                        let mut comps = Vec::new();
                        for c in 0..ty.width() as u32 {
                            let ix = self.soa_index(mb, base + c);
                            let buf =
                                self.add(E::GlobalVariable(mb.globals.inputs.expect("declared")));
                            let slot = self.add(E::Access {
                                base: buf,
                                index: ix,
                            });
                            comps.push(self.add(E::Load { pointer: slot }));
                        }
                        if comps.len() == 1 {
                            comps[0]
                        } else {
                            let t = mb.ty(ty);
                            self.add(E::Compose {
                                ty: t,
                                components: comps,
                            })
                        }
                    }
                }
            },
            Expr::Load(l) => {
                let p = self.add(E::LocalVariable(self.locals[&l.index()]));
                self.add(E::Load { pointer: p })
            }
            Expr::LoadElem(l, idx) => {
                let p = self.add(E::LocalVariable(self.locals[&l.index()]));
                let len = self.k.locals()[*l].len.unwrap_or(1) as i32;
                let i = self.clamp_index(self.value(*idx), len);
                let a = self.add(E::Access { base: p, index: i });
                self.add(E::Load { pointer: a })
            }
            Expr::Unary(op, a) => {
                let v = self.value(*a);
                let op = match op {
                    UnaryOp::Neg => NU::Negate,
                    UnaryOp::Not => NU::LogicalNot,
                };
                self.add(E::Unary { op, expr: v })
            }
            Expr::Binary(op, a, b) => self.binary(*op, *a, *b, ty),
            Expr::Select {
                cond,
                accept,
                reject,
            } => {
                let c = self.value(*cond);
                let (a, r) = (self.value(*accept), self.value(*reject));
                self.select(c, a, r)
            }
            Expr::Math(f, args) => self.math(*f, args),
            Expr::Convert(a, _) => {
                let v = self.value(*a);
                let kind = match ty {
                    Ty::Int => ScalarKind::Sint,
                    _ => ScalarKind::Float,
                };
                self.add(E::As {
                    expr: v,
                    kind,
                    convert: Some(4),
                })
            }
            Expr::Call(f, args) => {
                let fh = self.functions[*f as usize];
                let args: Vec<Handle<E>> = args.iter().map(|a| self.value(*a)).collect();
                self.flush();
                let r = self.add(E::CallResult(fh));
                self.push(Statement::Call {
                    function: fh,
                    arguments: args,
                    result: Some(r),
                });
                r
            }
            Expr::Table(t, idx) => {
                let table = &self.k.tables()[*t as usize];
                let (g, len) = mb.table(table);
                let i = self.value(*idx);
                let i = if len.is_power_of_two() {
                    let m = self.lit_i(len as i32 - 1);
                    self.bin(NB::And, i, m)
                } else {
                    self.euclid_mod_const(i, len as i32)
                };
                let gp = self.add(E::GlobalVariable(g));
                let a = self.add(E::Access { base: gp, index: i });
                self.add(E::Load { pointer: a })
            }
            Expr::NoiseTexel { texture, x, y } => {
                let (tex, _, size) = mb.globals.textures[*texture as usize];
                let xs = self.euclid_mod_const(self.value(*x), size as i32);
                let ys = self.euclid_mod_const(self.value(*y), size as i32);
                let iv2 = mb.ivec2();
                let coord = self.add(E::Compose {
                    ty: iv2,
                    components: vec![xs, ys],
                });
                let img = self.add(E::GlobalVariable(tex));
                let level = self.lit_i(0);
                let t = self.add(E::ImageLoad {
                    image: img,
                    coordinate: coord,
                    array_index: None,
                    sample: None,
                    level: Some(level),
                });
                self.xyz(t)
            }
            Expr::NoiseSample { texture, x, y } => {
                let (tex, samp, size) = mb.globals.textures[*texture as usize];
                // Texel i's centre is at (i + 0.5) / size in texture coordinates.
                let half = self.lit_f(0.5);
                let sz = self.lit_f(size as f32);
                let xv = self.value(*x);
                let yv = self.value(*y);
                let xh = self.bin(NB::Add, xv, half);
                let yh = self.bin(NB::Add, yv, half);
                let u = self.bin(NB::Divide, xh, sz);
                let v = self.bin(NB::Divide, yh, sz);
                let v2 = mb.vec2();
                let coord = self.add(E::Compose {
                    ty: v2,
                    components: vec![u, v],
                });
                let img = self.add(E::GlobalVariable(tex));
                let s = self.add(E::GlobalVariable(samp));
                let t = self.add(E::ImageSample {
                    image: img,
                    sampler: s,
                    gather: None,
                    coordinate: coord,
                    array_index: None,
                    offset: None,
                    level: SampleLevel::Zero,
                    depth_ref: None,
                    clamp_to_edge: false,
                });
                self.xyz(t)
            }
            Expr::PointId => {
                let ids = self.add(E::GlobalVariable(mb.globals.point_ids.expect("declared")));
                let p = self.load_point();
                let slot = self.add(E::Access {
                    base: ids,
                    index: p,
                });
                let id = self.add(E::Load { pointer: slot });
                self.add(E::As {
                    expr: id,
                    kind: ScalarKind::Sint,
                    convert: None,
                })
            }
            Expr::ImageSize { file, axis } => {
                let img = self.add(E::GlobalVariable(mb.image(*file)));
                let level = self.lit_i(0);
                let dims = self.add(E::ImageQuery {
                    image: img,
                    query: naga::ImageQuery::Size { level: Some(level) },
                });
                let n = self.add(E::AccessIndex {
                    base: dims,
                    index: *axis as u32,
                });
                let n = self.add(E::As {
                    expr: n,
                    kind: ScalarKind::Sint,
                    convert: Some(4),
                });
                // At least 1, as the interpreter's (a missing image is 1x1).
                let one = self.lit_i(1);
                self.math2(MF::Max, n, one)
            }
            Expr::ImageTexel {
                file,
                channels,
                channel,
                x,
                y,
            } => {
                let (c, x, y) = (self.value(*channel), self.value(*x), self.value(*y));
                self.image_texel(mb, *file, *channels, c, x, y)
            }
            Expr::Deriv { .. } => {
                return Err(GpuError::Unsupported(
                    "an undifferentiated `Deriv` (ir::deriv::differentiate removes them)".into(),
                ))
            }
        })
    }

    /// Euclidean `x mod m` for a positive constant m.
    fn euclid_mod_const(&mut self, x: Handle<E>, m: i32) -> Handle<E> {
        let mm = self.lit_i(m);
        let r = self.bin(NB::Modulo, x, mm);
        let z = self.lit_i(0);
        let neg = self.bin(NB::Less, r, z);
        let rp = self.bin(NB::Add, r, mm);
        self.select(neg, rp, r)
    }

    fn binary(
        &mut self,
        op: BinaryOp,
        a: ir::Handle<ir::Expression>,
        b: ir::Handle<ir::Expression>,
        ty: Ty,
    ) -> Handle<E> {
        let (ta, tb) = (self.ty_of(a), self.ty_of(b));
        let (x, y) = (self.value(a), self.value(b));
        if ta == Ty::Int {
            return match op {
                BinaryOp::Add => self.bin(NB::Add, x, y),
                BinaryOp::Sub => self.bin(NB::Subtract, x, y),
                BinaryOp::Mul => self.bin(NB::Multiply, x, y),
                BinaryOp::Div => {
                    // x / 0 = 0, as the interpreter does.
                    let z = self.lit_i(0);
                    let one = self.lit_i(1);
                    let is0 = self.bin(NB::Equal, y, z);
                    let safe = self.select(is0, one, y);
                    let q = self.bin(NB::Divide, x, safe);
                    self.select(is0, z, q)
                }
                BinaryOp::Mod => {
                    // Euclidean: r = x % |y| adjusted into [0, |y|); y = 0 gives 0.
                    let z = self.lit_i(0);
                    let one = self.lit_i(1);
                    let ay = self.math1(MF::Abs, y);
                    let is0 = self.bin(NB::Equal, ay, z);
                    let safe = self.select(is0, one, ay);
                    let r = self.bin(NB::Modulo, x, safe);
                    let neg = self.bin(NB::Less, r, z);
                    let rp = self.bin(NB::Add, r, safe);
                    let r = self.select(neg, rp, r);
                    self.select(is0, z, r)
                }
                BinaryOp::BitAnd => self.bin(NB::And, x, y),
                BinaryOp::BitXor => self.bin(NB::ExclusiveOr, x, y),
                BinaryOp::Shr | BinaryOp::Shl => {
                    // A logical shift of the 32-bit pattern by (y mod 32).
                    let ux = self.add(E::As {
                        expr: x,
                        kind: ScalarKind::Uint,
                        convert: None,
                    });
                    let uy = self.add(E::As {
                        expr: y,
                        kind: ScalarKind::Uint,
                        convert: None,
                    });
                    let m = self.lit_u(31);
                    let uy = self.bin(NB::And, uy, m);
                    let s = self.bin(
                        if op == BinaryOp::Shr {
                            NB::ShiftRight
                        } else {
                            NB::ShiftLeft
                        },
                        ux,
                        uy,
                    );
                    self.add(E::As {
                        expr: s,
                        kind: ScalarKind::Sint,
                        convert: None,
                    })
                }
                BinaryOp::Eq => self.bin(NB::Equal, x, y),
                BinaryOp::Ne => self.bin(NB::NotEqual, x, y),
                BinaryOp::Lt => self.bin(NB::Less, x, y),
                BinaryOp::Le => self.bin(NB::LessEqual, x, y),
                BinaryOp::Gt => self.bin(NB::Greater, x, y),
                BinaryOp::Ge => self.bin(NB::GreaterEqual, x, y),
                BinaryOp::And => self.bin(NB::LogicalAnd, x, y),
                BinaryOp::Or => self.bin(NB::LogicalOr, x, y),
            };
        }
        match op {
            BinaryOp::Add | BinaryOp::Sub => {
                let x = self.match_width(x, ta, ty);
                let y = self.match_width(y, tb, ty);
                self.bin(
                    if op == BinaryOp::Add {
                        NB::Add
                    } else {
                        NB::Subtract
                    },
                    x,
                    y,
                )
            }
            // WGSL multiplies vectors (and matrices) by scalars natively.
            BinaryOp::Mul => self.bin(NB::Multiply, x, y),
            BinaryOp::Div => {
                // naga divides vectors by vectors only.
                let x = self.match_width(x, ta, ty);
                let y = self.match_width(y, tb, ty);
                self.bin(NB::Divide, x, y)
            }
            BinaryOp::Mod => {
                // a - b * floor(a / b)
                let x = self.match_width(x, ta, ty);
                let y = self.match_width(y, tb, ty);
                let q = self.bin(NB::Divide, x, y);
                let f = self.math1(MF::Floor, q);
                let p = self.bin(NB::Multiply, y, f);
                self.bin(NB::Subtract, x, p)
            }
            BinaryOp::Eq | BinaryOp::Ne if ta == Ty::Vec3 => {
                let c = self.bin(
                    if op == BinaryOp::Eq {
                        NB::Equal
                    } else {
                        NB::NotEqual
                    },
                    x,
                    y,
                );
                let fun = if op == BinaryOp::Eq {
                    RelationalFunction::All
                } else {
                    RelationalFunction::Any
                };
                self.add(E::Relational { fun, argument: c })
            }
            BinaryOp::Eq => self.bin(NB::Equal, x, y),
            BinaryOp::Ne => self.bin(NB::NotEqual, x, y),
            BinaryOp::Lt => self.bin(NB::Less, x, y),
            BinaryOp::Le => self.bin(NB::LessEqual, x, y),
            BinaryOp::Gt => self.bin(NB::Greater, x, y),
            BinaryOp::Ge => self.bin(NB::GreaterEqual, x, y),
            BinaryOp::And => self.bin(NB::LogicalAnd, x, y),
            BinaryOp::Or => self.bin(NB::LogicalOr, x, y),
            BinaryOp::BitAnd | BinaryOp::BitXor | BinaryOp::Shr | BinaryOp::Shl => {
                unreachable!("the validator admits bit operations on Int only")
            }
        }
    }

    fn math(&mut self, f: MathFn, args: &[ir::Handle<ir::Expression>]) -> Handle<E> {
        let v: Vec<Handle<E>> = args.iter().map(|a| self.value(*a)).collect();
        let fun = match f {
            MathFn::Sin => MF::Sin,
            MathFn::Cos => MF::Cos,
            MathFn::Tan => MF::Tan,
            MathFn::Asin => MF::Asin,
            MathFn::Acos => MF::Acos,
            MathFn::Atan => MF::Atan,
            MathFn::Atan2 => MF::Atan2,
            MathFn::Pow => MF::Pow,
            MathFn::Exp => MF::Exp,
            MathFn::Log => MF::Log,
            MathFn::Sqrt => MF::Sqrt,
            MathFn::Abs => MF::Abs,
            MathFn::Floor => MF::Floor,
            MathFn::Ceil => MF::Ceil,
            MathFn::Trunc => MF::Trunc,
            MathFn::Min => MF::Min,
            MathFn::Max => MF::Max,
            MathFn::Dot => MF::Dot,
            MathFn::Cross => MF::Cross,
            MathFn::Length => MF::Length,
        };
        match v.len() {
            1 => self.math1(fun, v[0]),
            _ => self.math2(fun, v[0], v[1]),
        }
    }

    /// Texel (x, y) of image `file`, coordinates clamped to the image,
    /// `channels` channels from `channel` (clamped to RGBA). Reading an
    /// image the runtime could not load flags `status` 2.
    fn image_texel(
        &mut self,
        mb: &mut ModuleBuilder,
        file: u32,
        channels: u8,
        channel: Handle<E>,
        x: Handle<E>,
        y: Handle<E>,
    ) -> Handle<E> {
        let slot = mb
            .globals
            .images
            .iter()
            .position(|(f, _)| *f == file)
            .expect("Layout::of lists every image");
        let g = mb.globals.images[slot].1;
        // if ((info.missing >> slot) & 1u) != 0u { status[point] = 2u; }
        let missing = self.info_field(mb, 3);
        let sh = self.lit_u(slot as u32);
        let bits = self.bin(NB::ShiftRight, missing, sh);
        let one = self.lit_u(1);
        let bit = self.bin(NB::And, bits, one);
        let zero = self.lit_u(0);
        let flagged = self.bin(NB::NotEqual, bit, zero);
        self.flush();
        self.blocks.push(naga::Block::new());
        let st = self.add(E::GlobalVariable(mb.globals.status.expect("declared")));
        let p = self.load_point();
        let slot_ptr = self.add(E::Access { base: st, index: p });
        let two = self.lit_u(2);
        self.push(Statement::Store {
            pointer: slot_ptr,
            value: two,
        });
        self.flush();
        let flag = self.blocks.pop().expect("block");
        self.push(Statement::If {
            condition: flagged,
            accept: flag,
            reject: naga::Block::new(),
        });
        let img = self.add(E::GlobalVariable(g));
        let level = self.lit_i(0);
        let dims = self.add(E::ImageQuery {
            image: img,
            query: naga::ImageQuery::Size { level: Some(level) },
        });
        let clamp_axis = |b: &mut Self, c: Handle<E>, i: u32| {
            let n = b.add(E::AccessIndex {
                base: dims,
                index: i,
            });
            let n = b.add(E::As {
                expr: n,
                kind: ScalarKind::Sint,
                convert: Some(4),
            });
            let one = b.lit_i(1);
            let hi = b.bin(NB::Subtract, n, one);
            let lo = b.lit_i(0);
            b.add(E::Math {
                fun: MF::Clamp,
                arg: c,
                arg1: Some(lo),
                arg2: Some(hi),
                arg3: None,
            })
        };
        let xc = clamp_axis(self, x, 0);
        let yc = clamp_axis(self, y, 1);
        let iv2 = mb.ivec2();
        let coord = self.add(E::Compose {
            ty: iv2,
            components: vec![xc, yc],
        });
        let level = self.lit_i(0);
        let v = self.add(E::ImageLoad {
            image: img,
            coordinate: coord,
            array_index: None,
            sample: None,
            level: Some(level),
        });
        let (z, three) = (self.lit_i(0), self.lit_i(3));
        let ch = self.math2(MF::Max, channel, z);
        let comps: Vec<Handle<E>> = (0..channels as i32)
            .map(|c| {
                let k = self.lit_i(c);
                let i = self.bin(NB::Add, ch, k);
                let i = self.math2(MF::Min, i, three);
                let i = self.add(E::As {
                    expr: i,
                    kind: ScalarKind::Uint,
                    convert: None,
                });
                self.add(E::Access { base: v, index: i })
            })
            .collect();
        if comps.len() == 1 {
            comps[0]
        } else {
            let t3 = mb.ty(Ty::Vec3);
            self.add(E::Compose {
                ty: t3,
                components: comps,
            })
        }
    }
}
