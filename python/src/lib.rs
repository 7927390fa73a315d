//! `salt._salt`: Salt's embedding API for Python (PyO3), over NumPy
//! arrays. The package `salt` (python/salt) wraps it with the Pythonic
//! signatures (defaults, broadcasting, dtype conversions); this module
//! takes arrays already shaped and typed:
//! - [`noise`]: a noise preset at `(n, columns)` float64 points, as `salt
//!   eval` evaluates it (the same kernel, bit for bit on the CPU backend);
//! - [`compile`] gives a [`Shader`], run over arrays of globals
//!   ([`Shader::run`], `salt_runtime::api::run`) or rendered on the
//!   default scene ([`Shader::render`]);
//! - [`Scene`]: a RIB scene compiled once, rendered whole or by windows
//!   (a tile's pixels are the whole frame's, bit for bit);
//! - errors: `salt.CompileError` (the rendered codespan text, and
//!   `.diagnostics` with file, line, column, code and message) and
//!   `RuntimeError`/`ValueError` for runs and bad arguments.
//!
//! Every run releases the interpreter's lock (`Python::detach`).

use numpy::{IntoPyArray, PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use salt_compiler::diag::{Diagnostics, SourceMap};
use salt_compiler::ir::opt::OptLevel;
use salt_compiler::ir::NoiseKind;
use salt_compiler::{CompileOptions, CompiledShader, ParamValue};
use salt_runtime::api::{self, Backend, Points};
use salt_runtime::gpu::Gpu;
use salt_runtime::kernel::RunOptions;
use salt_runtime::render::{Image, Window};
use salt_runtime::rib;
use std::path::Path;
use std::sync::OnceLock;

pyo3::create_exception!(
    _salt,
    CompileError,
    pyo3::exceptions::PyException,
    "A shader or scene that does not compile: str() is the rendered diagnostics; .diagnostics lists them (file, line, column, severity, code, message)."
);

/// The one GPU of the process, opened on first use.
fn gpu() -> PyResult<&'static Gpu> {
    static GPU: OnceLock<Result<Gpu, String>> = OnceLock::new();
    GPU.get_or_init(|| Gpu::new().map_err(|e| e.to_string()))
        .as_ref()
        .map_err(|e| PyRuntimeError::new_err(format!("no GPU: {e}")))
}

/// A backend by name: "cpu" (the native CPU backend, also what "auto"
/// picks), "cpu-scalar", "interp" (the interpreter, Salt's oracle) or
/// "gpu" (any wgpu adapter).
fn backend(name: &str) -> PyResult<Backend<'static>> {
    Ok(match name {
        "cpu" | "auto" => Backend::Cpu,
        "cpu-scalar" => Backend::CpuScalar,
        "interp" => Backend::Interpreter,
        "gpu" => Backend::Gpu(gpu()?),
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown backend {other:?}: one of \"auto\", \"cpu\", \"cpu-scalar\", \"interp\", \"gpu\""
            )))
        }
    })
}

fn opt_level(opt: u8) -> PyResult<OptLevel> {
    match opt {
        0 => Ok(OptLevel::O0),
        1 => Ok(OptLevel::O1),
        2 => Ok(OptLevel::O2),
        _ => Err(PyValueError::new_err(format!(
            "opt must be 0, 1 or 2, not {opt}"
        ))),
    }
}

/// `salt.CompileError` for `diagnostics`, rendered against `sources`.
fn compile_error(py: Python<'_>, sources: &SourceMap, diagnostics: &Diagnostics) -> PyErr {
    let err = CompileError::new_err(diagnostics.render(sources).trim_end().to_string());
    let list: Vec<Bound<'_, PyDict>> = diagnostics
        .list
        .iter()
        .filter_map(|d| {
            let (line, column) = sources.line_col(d.span);
            let dict = PyDict::new(py);
            let items = [
                (
                    "file",
                    sources.name(d.span.file).into_pyobject(py).ok()?.into_any(),
                ),
                ("line", line.into_pyobject(py).ok()?.into_any()),
                ("column", column.into_pyobject(py).ok()?.into_any()),
                (
                    "severity",
                    format!("{:?}", d.severity)
                        .to_lowercase()
                        .into_pyobject(py)
                        .ok()?
                        .into_any(),
                ),
                ("code", d.code.id().into_pyobject(py).ok()?.into_any()),
                (
                    "message",
                    d.message.as_str().into_pyobject(py).ok()?.into_any(),
                ),
            ];
            for (k, v) in items {
                dict.set_item(k, v).ok()?;
            }
            Some(dict)
        })
        .collect();
    if let Ok(list) = PyList::new(py, list) {
        // An attribute of the exception value; failing to set it leaves
        // the message.
        let _ = err.value(py).setattr("diagnostics", list);
    }
    err
}

/// A parameter value from Python: a number, a sequence of 3 (a triple),
/// 16 (a matrix) or other count (an array) of numbers, or a string.
fn param_value(v: &Bound<'_, PyAny>) -> PyResult<ParamValue> {
    if let Ok(s) = v.extract::<String>() {
        return Ok(ParamValue::Str(s));
    }
    if let Ok(x) = v.extract::<f64>() {
        return Ok(ParamValue::Float(x));
    }
    let xs: Vec<f64> = v.extract().map_err(|_| {
        PyValueError::new_err(format!(
            "a parameter value is a number, a string or a sequence of numbers, not {}",
            v.get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default()
        ))
    })?;
    Ok(match xs.len() {
        3 => ParamValue::Triple([xs[0], xs[1], xs[2]]),
        16 => ParamValue::Matrix(xs.try_into().expect("16 values")),
        _ => ParamValue::Array(xs),
    })
}

/// The image as an `(height, width, 4)` float32 array.
fn image_array<'py>(py: Python<'py>, image: Image) -> PyResult<Bound<'py, PyAny>> {
    let (w, h) = (image.width, image.height);
    let flat: Vec<f32> = image.rgba.into_iter().flatten().collect();
    Ok(flat.into_pyarray(py).reshape([h, w, 4])?.into_any())
}

/// `method` noise of `kind` ("snoise", "noise", "pnoise", "cellnoise")
/// in `dim` dimensions at each row of `rows` (its `dim` coordinates, then
/// for "pnoise" its `dim` periods), as `salt eval` computes it: float32
/// values.
#[pyfunction]
#[pyo3(signature = (method, rows, dim, kind, backend_name, opt))]
fn noise<'py>(
    py: Python<'py>,
    method: &str,
    rows: PyReadonlyArray2<'py, f64>,
    dim: usize,
    kind: &str,
    backend_name: &str,
    opt: u8,
) -> PyResult<Bound<'py, PyArray1<f32>>> {
    let kind = match kind {
        "snoise" => NoiseKind::Snoise,
        "noise" => NoiseKind::Noise,
        "pnoise" => NoiseKind::Pnoise,
        "cellnoise" => NoiseKind::Cell,
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown kind {other:?}: one of \"snoise\", \"noise\", \"pnoise\", \"cellnoise\""
            )))
        }
    };
    if !(1..=4).contains(&dim) {
        return Err(PyValueError::new_err(format!(
            "points have 1 to 4 coordinates, not {dim}"
        )));
    }
    let kernel = noise_kernel(method, kind, dim, opt_level(opt)?)?;
    let view = rows.as_array();
    let src = Columns {
        view,
        names: kernel.inputs().iter().map(|i| i.name()).collect(),
    };
    let on_cpu = match backend(backend_name)? {
        Backend::Gpu(g) => {
            let values = py
                .detach(|| salt_runtime::eval::eval_on_gpu(g, &kernel, &src, view.nrows()))
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
            return Ok(values.into_pyarray(py));
        }
        b => b.on_cpu(),
    };
    let opts = RunOptions {
        backend: on_cpu,
        ..RunOptions::default()
    };
    let run = py
        .detach(|| {
            salt_runtime::kernel::run_batched::<f32>(
                &kernel,
                view.nrows(),
                &src,
                &|i| i as u32,
                &opts,
            )
        })
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(run.output(0, 1).to_vec().into_pyarray(py))
}

/// The evaluation kernel of a noise (`salt eval`'s), compiled once per
/// process for each method, kind, dimension and level.
fn noise_kernel(
    method: &str,
    kind: NoiseKind,
    dim: usize,
    level: OptLevel,
) -> PyResult<std::sync::Arc<salt_compiler::ir::Kernel>> {
    type Cache = std::sync::Mutex<
        std::collections::HashMap<
            (String, NoiseKind, usize, OptLevel),
            std::sync::Arc<salt_compiler::ir::Kernel>,
        >,
    >;
    static KERNELS: OnceLock<Cache> = OnceLock::new();
    let key = (method.to_string(), kind, dim, level);
    let cache = KERNELS.get_or_init(Default::default);
    if let Some(k) = cache.lock().unwrap_or_else(|e| e.into_inner()).get(&key) {
        return Ok(k.clone());
    }
    let spec = salt_compiler::noise::spec::Spec::parse(method).map_err(PyValueError::new_err)?;
    let kernel = salt_compiler::noise::eval_kernel_at(&spec, kind, dim, level)
        .map_err(|e| PyRuntimeError::new_err(format!("internal error: {e} (a bug in Salt)")))?;
    let kernel = std::sync::Arc::new(kernel);
    cache
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .insert(key, kernel.clone());
    Ok(kernel)
}

/// The columns of an `(n, columns)` array as a kernel's inputs, in
/// `Kernel::inputs` order, read in place (what `salt_runtime::eval::Rows`
/// is for rows of numbers), rounded to f32 as they are gathered.
struct Columns<'a> {
    view: numpy::ndarray::ArrayView2<'a, f64>,
    names: Vec<String>,
}

impl salt_runtime::kernel::Source for Columns<'_> {
    fn global(
        &self,
        _: &str,
        _: usize,
        _: std::ops::Range<usize>,
    ) -> Option<salt_runtime::kernel::Values> {
        None
    }

    fn tangent(
        &self,
        _: &str,
        _: bool,
        _: usize,
        _: std::ops::Range<usize>,
    ) -> Option<salt_runtime::kernel::Values> {
        None
    }

    fn space(&self, _: &str) -> Option<salt_runtime::linalg::Mat> {
        None
    }

    fn param(
        &self,
        name: &str,
        range: std::ops::Range<usize>,
    ) -> Option<salt_runtime::kernel::Values> {
        let j = self.names.iter().position(|c| c == name)?;
        let column = self.view.column(j);
        Some(salt_runtime::kernel::Values::VaryingF32(
            range.map(|i| column[i] as f32).collect(),
        ))
    }
}

/// A compiled shader.
#[pyclass(frozen, module = "salt")]
struct Shader {
    shader: CompiledShader,
}

#[pymethods]
impl Shader {
    /// The shader's name (`surface NAME(...)`).
    #[getter]
    fn name(&self) -> &str {
        self.shader.name()
    }

    /// "surface", "displacement", "light", "volume" or "imager".
    #[getter]
    fn kind(&self) -> &'static str {
        self.shader.kind().name()
    }

    /// The parameters: name, type, whether an output, and the default
    /// where it is a constant (numbers as a list, or a string).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        use salt_compiler::lower::DefaultValue;
        let mut out = Vec::new();
        for p in self.shader.params() {
            let d = PyDict::new(py);
            d.set_item("name", &p.name)?;
            d.set_item("type", &p.ty)?;
            d.set_item("output", p.output)?;
            match &p.default {
                Some(DefaultValue::Numbers(v)) => d.set_item("default", v.clone())?,
                Some(DefaultValue::String(s)) => d.set_item("default", s)?,
                None => d.set_item("default", py.None())?,
            }
            out.push(d);
        }
        Ok(out)
    }

    /// The kernel's inputs by name (globals such as `P`, `s`; spaces as
    /// `space:NAME`).
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.shader.ir().inputs().iter().map(|i| i.name()).collect()
    }

    /// The shader globals the kernel reads, each with its width (1 for a
    /// float, 3 for a triple): what a call takes.
    #[getter]
    fn globals(&self) -> Vec<(String, usize)> {
        self.shader
            .ir()
            .inputs()
            .iter()
            .filter_map(|i| match &i.kind {
                salt_compiler::ir::InputKind::Global(name) => Some((name.clone(), i.ty.width())),
                _ => None,
            })
            .collect()
    }

    /// The outputs by name (`Ci`, `Oi`, output parameters).
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.shader
            .ir()
            .outputs()
            .iter()
            .map(|o| o.name.clone())
            .collect()
    }

    /// The WGSL the GPU runs.
    fn wgsl(&self) -> PyResult<String> {
        self.shader
            .wgsl()
            .map(|m| m.wgsl.clone())
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// The IR as text (`salt compile --emit ir`).
    fn ir(&self) -> String {
        self.shader.ir_text()
    }

    /// What the kernel was specialized to and holds (`salt compile
    /// --explain`).
    fn explain(&self) -> String {
        self.shader.explain()
    }

    /// Runs the shader at `n` points: `floats` and `triples` map globals
    /// to float32 arrays of shape `(n,)` and `(n, 3)`. Returns each output
    /// as an `(n,)` or `(n, 3)` float32 array.
    #[pyo3(signature = (n, floats, triples, backend_name))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        n: usize,
        floats: Vec<(String, PyReadonlyArray1<'py, f32>)>,
        triples: Vec<(String, PyReadonlyArray2<'py, f32>)>,
        backend_name: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let bad = |e: api::Error| PyValueError::new_err(e.to_string());
        let mut points = Points::new(n);
        for (name, v) in &floats {
            let v = v.as_array();
            let v: Vec<f32> = v.iter().copied().collect();
            points.set_float(name, &v).map_err(bad)?;
        }
        for (name, v) in &triples {
            let v = v.as_array();
            if v.ncols() != 3 {
                return Err(PyValueError::new_err(format!(
                    "`{name}` has {} columns, not 3",
                    v.ncols()
                )));
            }
            let v: Vec<[f32; 3]> = v.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
            points.set_triple(name, &v).map_err(bad)?;
        }
        let b = backend(backend_name)?;
        let out = py
            .detach(|| api::run(&self.shader, &points, b))
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        let dict = PyDict::new(py);
        for name in out.names() {
            let values = out.get(name).unwrap_or_default();
            let width = values.len() / n.max(1);
            // Structure of arrays (component c of point i at c * n + i)
            // to rows of components.
            let rows: Vec<f32> = (0..n)
                .flat_map(|i| (0..width).map(move |c| values[c * n + i]))
                .collect();
            let array = rows.into_pyarray(py);
            if width == 1 {
                dict.set_item(name, array)?;
            } else {
                dict.set_item(name, array.reshape([n, width])?)?;
            }
        }
        Ok(dict)
    }

    /// Traces pixel (x, y) of a `width` x `height` render on the default
    /// scene with the interpreter (`salt debug --pixel X,Y --json`): the
    /// trace as JSON text (`{pixel, events, outputs}`).
    #[pyo3(signature = (x, y, width, height, primitive))]
    fn debug_pixel(
        &self,
        py: Python<'_>,
        x: usize,
        y: usize,
        width: usize,
        height: usize,
        primitive: &str,
    ) -> PyResult<String> {
        let scene = salt_runtime::scene::Scene::new(primitive_named(primitive)?);
        if width == 0 || height == 0 || width * height > salt_runtime::render::MAX_POINTS {
            return Err(PyValueError::new_err(format!(
                "image size {width}x{height} is out of range"
            )));
        }
        let k = self.shader.ir();
        let trace = py.detach(|| {
            let pts = salt_runtime::render::shading_points(&scene, width, height, 1);
            salt_runtime::debug::trace_pixel(k, &scene, &pts, (x, y), &RunOptions::default())
        });
        let trace = trace.map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(salt_runtime::debug::to_json(
            &trace,
            k,
            self.shader.sources(),
            &[],
        ))
    }

    /// Renders the shader on Salt's default scene ("sphere" or "plane",
    /// `samples` x `samples` a pixel): an `(height, width, 4)` float32
    /// array.
    #[pyo3(signature = (width, height, samples, primitive, backend_name))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        width: usize,
        height: usize,
        samples: usize,
        primitive: &str,
        backend_name: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let primitive = primitive_named(primitive)?;
        let b = backend(backend_name)?;
        let image = py
            .detach(|| api::render_sampled(&self.shader, width, height, samples, primitive, b))
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        image_array(py, image)
    }
}

/// The default scene's primitive by name.
fn primitive_named(name: &str) -> PyResult<salt_runtime::scene::Primitive> {
    use salt_runtime::scene::Primitive;
    match name {
        "sphere" => Ok(Primitive::Sphere),
        "plane" => Ok(Primitive::Plane),
        other => Err(PyValueError::new_err(format!(
            "unknown primitive {other:?}: \"sphere\" or \"plane\""
        ))),
    }
}

/// Compiles shader `text` (named `path` in diagnostics; `#include`
/// searches its folder, then `include`), with `defines` (`NAME` or
/// `NAME=VALUE`) and parameter values `params` bound.
#[pyfunction]
#[pyo3(signature = (text, path, include, defines, params, opt))]
fn compile(
    py: Python<'_>,
    text: &str,
    path: &str,
    include: Vec<String>,
    defines: Vec<String>,
    params: Vec<(String, Bound<'_, PyAny>)>,
    opt: u8,
) -> PyResult<Shader> {
    let mut options = CompileOptions {
        defines,
        include_dirs: include.into_iter().map(Into::into).collect(),
        ..CompileOptions::default()
    };
    options.lower.opt_level = opt_level(opt)?;
    for (name, v) in &params {
        options.lower.params.push((name.clone(), param_value(v)?));
    }
    let compiled = py.detach(|| CompiledShader::compile(path, text, &options));
    match compiled {
        Ok(shader) => Ok(Shader { shader }),
        Err(e) => Err(compile_error(py, &e.sources, &e.diagnostics)),
    }
}

/// A RIB scene, read and compiled once (its shaders found beside it and
/// in `shader_paths`).
#[pyclass(frozen, module = "salt")]
struct Scene {
    scene: rib::render::CompiledScene,
}

#[pymethods]
impl Scene {
    /// Reads and compiles the RIB file at `path`.
    #[staticmethod]
    #[pyo3(signature = (path, shader_paths))]
    fn load(py: Python<'_>, path: &str, shader_paths: Vec<String>) -> PyResult<Scene> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| PyValueError::new_err(format!("cannot read `{path}`: {e}")))?;
        let mut sources = SourceMap::new();
        let (scene, diags) = rib::read(&mut sources, path, &text);
        if diags.has_errors() {
            return Err(compile_error(py, &sources, &diags));
        }
        let opts = rib::render::SceneOptions {
            shader_paths: shader_paths.into_iter().map(Into::into).collect(),
            ..Default::default()
        };
        let compiled =
            py.detach(|| rib::render::compile_scene(scene, Path::new(path), sources, &opts));
        match compiled {
            Ok(scene) => Ok(Scene { scene }),
            Err((sources, diags)) => Err(compile_error(py, &sources, &diags)),
        }
    }

    /// The frame's (width, height) in pixels.
    #[getter]
    fn size(&self) -> (usize, usize) {
        (self.scene.scene.width, self.scene.scene.height)
    }

    /// Renders the pixels of columns `x0..x1` and rows `y0..y1` of the
    /// frame (each pixel as the whole frame's render gives it): an
    /// `(y1 - y0, x1 - x0, 4)` float32 array.
    #[pyo3(signature = (x0, x1, y0, y1, backend_name))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        x0: usize,
        x1: usize,
        y0: usize,
        y1: usize,
        backend_name: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (w, h) = self.size();
        if x0 >= x1 || y0 >= y1 || x1 > w || y1 > h {
            return Err(PyValueError::new_err(format!(
                "window ({x0}, {x1}, {y0}, {y1}) is not inside the {w}x{h} frame"
            )));
        }
        let b = backend(backend_name)?;
        let window = Window {
            columns: x0..x1,
            rows: y0..y1,
        };
        let cs = &self.scene;
        let image = py
            .detach(|| {
                let points = rib::render::visibility(cs, &window)?;
                rib::render::shade(cs, &points, b)
            })
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        image_array(py, image)
    }
}

#[pymodule]
fn _salt(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(noise, m)?)?;
    m.add_function(wrap_pyfunction!(compile, m)?)?;
    m.add_class::<Shader>()?;
    m.add_class::<Scene>()?;
    m.add("CompileError", m.py().get_type::<CompileError>())?;
    Ok(())
}
