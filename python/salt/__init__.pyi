"""Type stubs of the `salt` package (docs/python.md)."""

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

Backend = str  # "auto" | "cpu" | "cpu-scalar" | "interp" | "gpu"
PathLike = Union[str, os.PathLike]

class CompileError(Exception):
    diagnostics: List[Dict[str, Any]]

class Shader:
    @property
    def name(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def params(self) -> List[Dict[str, Any]]: ...
    @property
    def inputs(self) -> List[str]: ...
    @property
    def globals(self) -> List[Tuple[str, int]]: ...
    @property
    def outputs(self) -> List[str]: ...
    def wgsl(self) -> str: ...
    def ir(self) -> str: ...
    def explain(self) -> str: ...
    def __call__(self, backend: Backend = "cpu", **globals_: npt.ArrayLike) -> Dict[str, np.ndarray]: ...
    def run(
        self,
        n: int,
        floats: Sequence[Tuple[str, np.ndarray]],
        triples: Sequence[Tuple[str, np.ndarray]],
        backend_name: Backend,
    ) -> Dict[str, np.ndarray]: ...
    def render(
        self, width: int, height: int, samples: int, primitive: str, backend_name: Backend
    ) -> np.ndarray: ...
    def debug_pixel(self, x: int, y: int, width: int, height: int, primitive: str) -> str: ...

class Scene:
    @staticmethod
    def load(path: str, shader_paths: List[str]) -> "Scene": ...
    @property
    def size(self) -> Tuple[int, int]: ...
    def render(self, x0: int, x1: int, y0: int, y1: int, backend_name: Backend) -> np.ndarray: ...

def noise(
    method: str,
    points: npt.ArrayLike,
    kind: str = "snoise",
    periods: Optional[npt.ArrayLike] = None,
    backend: Backend = "cpu",
    opt: int = 2,
) -> np.ndarray: ...
def compile(
    source: PathLike,
    params: Optional[Mapping[str, Any]] = None,
    include: Sequence[PathLike] = (),
    defines: Optional[Mapping[str, Any]] = None,
    opt: int = 2,
    path: Optional[str] = None,
) -> Shader: ...
def load_rib(path: PathLike, shader_paths: Sequence[str] = ()) -> Scene: ...
def render(
    shader_or_rib: Union[Shader, PathLike],
    size: Tuple[int, int] = (256, 256),
    backend: Backend = "cpu",
    primitive: str = "sphere",
    progress: Optional[Callable[[int, int], Any]] = None,
    samples: int = 1,
) -> np.ndarray: ...
def render_tile(
    rib: Union[PathLike, Scene],
    window: Tuple[int, int, int, int],
    backend: Backend = "cpu",
) -> np.ndarray: ...
def debug_pixel(
    shader: Shader,
    pixel: Tuple[int, int],
    size: Tuple[int, int] = (256, 256),
    primitive: str = "sphere",
) -> Dict[str, Any]: ...
