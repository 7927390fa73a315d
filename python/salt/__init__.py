"""Salt from Python: a RenderMan-style shading language compiler for
procedural noise, over NumPy arrays.

    import salt, numpy as np
    v = salt.noise("perlin02", np.random.rand(1000, 3) * 8)      # (1000,)
    sh = salt.compile("surface s(float f = 4) { Ci = noise(P * f); }")
    out = sh(P=np.random.rand(10, 3))                             # {"Ci": (10, 3), ...}
    img = salt.render(sh, size=(128, 128))                        # (128, 128, 4)
    frame = salt.render("scene.rib")                              # a RIB scene

Backends: "cpu" (native code; "auto" picks it), "cpu-scalar", "interp"
(the interpreter, Salt's oracle) and "gpu" (any wgpu adapter). Runs
release the GIL. `salt.dask` spreads renders over a Dask cluster.
"""

from __future__ import annotations

import functools
import json
import os
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from ._salt import CompileError, Scene, Shader
from . import _salt

__all__ = [
    "CompileError",
    "Scene",
    "Shader",
    "compile",
    "debug_pixel",
    "load_rib",
    "noise",
    "render",
    "render_tile",
]

_DIMS = (1, 2, 3, 4)


def noise(
    method: str,
    points,
    kind: str = "snoise",
    periods=None,
    backend: str = "cpu",
    opt: int = 2,
) -> np.ndarray:
    """Noise `method` (a preset such as "perlin02", "olano", "value", or a
    spec such as "olano:eval=texture-hw") of `kind` ("snoise", "noise",
    "pnoise", "cellnoise") at each row of `points`, an `(n, d)` array
    (d = 1..4; a 1-D array is n points of one coordinate). "pnoise"
    takes `periods`: `d` numbers, or an `(n, d)` array. Returns `(n,)`
    float32 values, those of `salt eval` (bit for bit on "cpu" and
    "interp"; "gpu" as `salt eval --backend gpu`)."""
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 1:
        p = p[:, None]
    if p.ndim != 2 or p.shape[1] not in _DIMS:
        raise ValueError(f"points are an (n, d) array with d in 1..4, not shape {p.shape}")
    n, d = p.shape
    if kind == "pnoise":
        if periods is None:
            raise ValueError('kind="pnoise" needs periods')
        per = np.broadcast_to(np.asarray(periods, dtype=np.float64), (n, d))
        p = np.concatenate([p, per], axis=1)
    elif periods is not None:
        raise ValueError(f'periods are for kind="pnoise", not {kind!r}')
    return _salt.noise(method, np.ascontiguousarray(p), d, kind, backend, opt)


def _source(source: Union[str, os.PathLike]) -> Tuple[str, str]:
    """A shader's (text, path): `source` is the text, or the path of a
    `.sl` file, read as the CLI reads it (UTF-8, else Latin-1 byte for
    character)."""
    text = os.fspath(source)
    if text.endswith(".sl") and "\n" not in text and os.path.isfile(text):
        with open(text, "rb") as f:
            raw = f.read()
        try:
            return raw.decode("utf-8"), text
        except UnicodeDecodeError:
            return raw.decode("latin-1"), text
    return text, "<python>.sl"


def compile(
    source: Union[str, os.PathLike],
    params: Optional[Mapping[str, Any]] = None,
    include: Sequence[Union[str, os.PathLike]] = (),
    defines: Optional[Mapping[str, Any]] = None,
    opt: int = 2,
    path: Optional[str] = None,
) -> Shader:
    """Compiles a shader: `source` is its text, or the path of a `.sl`
    file. `params` binds parameter values (numbers, 3-sequences for
    triples, 16 for matrices, strings); `include` adds `#include`
    folders; `defines` are `#define`s (`{"NAME": value}`, `None` for a
    bare name). Raises `CompileError` with the diagnostics."""
    text, found = _source(source)
    path = path or found
    defs = []
    for name, value in (defines or {}).items():
        defs.append(name if value is None else f"{name}={value}")
    return _salt.compile(
        text,
        path,
        [os.fspath(i) for i in include],
        defs,
        list((params or {}).items()),
        opt,
    )


def _call(self: Shader, backend: str = "cpu", **globals_: Any) -> Dict[str, np.ndarray]:
    """Runs the shader at points given by its globals (`P=(n, 3)`,
    `s=(n,)`, ...; scalars and single triples broadcast; missing globals
    take RSL's defaults). Returns each output as an `(n,)` or `(n, 3)`
    float32 array."""
    # A global's width is the kernel's (a float, or a triple); one the
    # kernel does not read is a float unless it is given as triples.
    widths = dict(self.globals)
    arrays = {k: np.asarray(v, dtype=np.float32) for k, v in globals_.items()}
    triple = {
        k: widths.get(k, 3 if v.ndim == 2 else 1) == 3 for k, v in arrays.items()
    }
    n = 1
    for k, v in arrays.items():
        if v.ndim == (2 if triple[k] else 1):
            n = max(n, v.shape[0])
    floats, triples = [], []
    for name, v in arrays.items():
        shape = (n, 3) if triple[name] else (n,)
        try:
            v = np.ascontiguousarray(np.broadcast_to(v, shape))
        except ValueError:
            kind = "a triple: (n, 3) or (3,)" if triple[name] else "a float: (n,) or a number"
            raise ValueError(f"`{name}` has shape {v.shape}; it is {kind}") from None
        (triples if triple[name] else floats).append((name, v))
    return self.run(n, floats, triples, backend)


Shader.__call__ = _call


@functools.lru_cache(maxsize=16)
def _scene(path: str, mtime: float, shader_paths: Tuple[str, ...]) -> Scene:
    return Scene.load(path, list(shader_paths))


def load_rib(path: Union[str, os.PathLike], shader_paths: Sequence[str] = ()) -> Scene:
    """The RIB scene at `path`, compiled once per process (and again when
    the file changes): what each Dask worker keeps."""
    p = os.path.abspath(os.fspath(path))
    return _scene(p, os.path.getmtime(p), tuple(os.fspath(s) for s in shader_paths))


def render(
    shader_or_rib: Union[Shader, str, os.PathLike],
    size: Tuple[int, int] = (256, 256),
    backend: str = "cpu",
    primitive: str = "sphere",
    progress: Optional[Callable[[int, int], Any]] = None,
    samples: int = 1,
) -> np.ndarray:
    """An image as an `(height, width, 4)` float32 array (RGBA,
    premultiplied as RenderMan's): a `Shader` on Salt's default scene at
    `size = (width, height)` with `samples` x `samples` samples a pixel,
    or a RIB scene (its own `Format` and `PixelSamples`). For a scene,
    `progress(rows_done, rows)` is called as bands of rows finish (the
    image is the same: a band's pixels are the frame's)."""
    if isinstance(shader_or_rib, Shader):
        w, h = size
        return shader_or_rib.render(w, h, samples, primitive, backend)
    scene = load_rib(shader_or_rib)
    w, h = scene.size
    if progress is None:
        return scene.render(0, w, 0, h, backend)
    image = np.empty((h, w, 4), dtype=np.float32)
    band = max(1, min(h, 65536 // max(w, 1)))
    for y0 in range(0, h, band):
        y1 = min(h, y0 + band)
        image[y0:y1] = scene.render(0, w, y0, y1, backend)
        progress(y1, h)
    return image


def render_tile(
    rib: Union[str, os.PathLike, Scene],
    window: Tuple[int, int, int, int],
    backend: str = "cpu",
) -> np.ndarray:
    """Columns `x0..x1` and rows `y0..y1` of a RIB scene's frame,
    `window = (x0, x1, y0, y1)`: the same pixels as the whole frame's."""
    scene = rib if isinstance(rib, Scene) else load_rib(rib)
    x0, x1, y0, y1 = window
    return scene.render(x0, x1, y0, y1, backend)


def debug_pixel(
    shader: Shader,
    pixel: Tuple[int, int],
    size: Tuple[int, int] = (256, 256),
    primitive: str = "sphere",
) -> Dict[str, Any]:
    """Every statement pixel `(x, y)` of a `size` render of `shader` on the
    default scene executes, traced by the interpreter, as `salt debug
    --pixel X,Y --json` gives it: `{"pixel", "events": [{"kind", "file",
    "line", "col", ...}], "outputs"}`. Compile with `opt=0` to see every
    statement as written."""
    x, y = pixel
    w, h = size
    return json.loads(shader.debug_pixel(x, y, w, h, primitive))
