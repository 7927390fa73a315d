"""Salt renders spread over a Dask cluster (`pip install salt[dask]`).

    from dask.distributed import Client
    client = Client("tcp://scheduler:8786")      # or a LocalCluster
    image = salt.dask.render("scene.rib", tiles=(4, 4), client=client)

What crosses the wire is the scene's path and each tile's window, not a
compiled kernel: every worker compiles the scene once (`salt.load_rib`
keeps it per process) and renders its tiles; the workers must see the
same files (a shared folder). A tile lost with its worker is computed
again (`retries`); results are keyed by tile, so the frame is the same
whichever worker drew each part.
"""

from __future__ import annotations

import os
from typing import List, Tuple

import numpy as np

from . import _source, load_rib, render_tile


def _tile(path: str, shader_paths, window: Tuple[int, int, int, int], backend: str) -> np.ndarray:
    return render_tile(load_rib(path, shader_paths), window, backend)


def windows(width: int, height: int, tiles: Tuple[int, int]) -> List[Tuple[int, int, int, int]]:
    """The frame split into `tiles = (tx, ty)` windows `(x0, x1, y0, y1)`."""
    tx, ty = tiles
    if tx < 1 or ty < 1:
        raise ValueError(f"tiles are two counts of at least 1, not {tiles}")
    xs = np.linspace(0, width, min(tx, width) + 1).astype(int)
    ys = np.linspace(0, height, min(ty, height) + 1).astype(int)
    return [
        (int(xs[i]), int(xs[i + 1]), int(ys[j]), int(ys[j + 1]))
        for j in range(len(ys) - 1)
        for i in range(len(xs) - 1)
    ]


def render(
    rib,
    tiles=(4, 4),
    client=None,
    backend: str = "cpu",
    shader_paths=(),
    retries: int = 3,
) -> np.ndarray:
    """A RIB scene's frame rendered as `tiles` tasks on the Dask cluster
    of `client` (the current one by default), its shaders found beside it
    and in `shader_paths`: an `(height, width, 4)` float32 array,
    identical to rendering it in one process."""
    from dask.distributed import get_client

    client = client or get_client()
    path = os.path.abspath(os.fspath(rib))
    shader_paths = tuple(os.fspath(p) for p in shader_paths)
    w, h = load_rib(path, shader_paths).size
    parts = windows(w, h, tiles)
    futures = [
        client.submit(
            _tile,
            path,
            shader_paths,
            win,
            backend,
            key=f"salt-tile-{path}-{win[0]}-{win[1]}-{win[2]}-{win[3]}-{backend}",
            retries=retries,
        )
        for win in parts
    ]
    image = np.zeros((h, w, 4), dtype=np.float32)
    for win, part in zip(parts, client.gather(futures)):
        x0, x1, y0, y1 = win
        image[y0:y1, x0:x1] = part
    return image


def _render_shader(text: str, path: str, params, include, size, primitive: str, backend: str):
    from . import compile as compile_shader
    from . import render as render_shader

    shader = compile_shader(text, params=params, include=include, path=path)
    return render_shader(shader, size=size, backend=backend, primitive=primitive)


def sweep(
    shader,
    params_grid,
    size=(256, 256),
    client=None,
    backend: str = "cpu",
    primitive: str = "sphere",
    include=(),
    retries: int = 3,
):
    """Renders shader `shader` (its source text, or a `.sl` path) on
    Salt's default scene once per parameter set of `params_grid` (a
    sequence of dicts), each a task on the cluster of `client`: the
    images in the grid's order, each identical to `salt.render` of the
    shader compiled with that set. What crosses the wire is the source
    text and the parameters."""
    from dask.distributed import get_client

    client = client or get_client()
    text, path = _source(shader)
    include = [os.fspath(i) for i in include]
    futures = [
        client.submit(
            _render_shader,
            text,
            path,
            dict(params),
            include,
            tuple(size),
            primitive,
            backend,
            retries=retries,
            pure=False,
        )
        for params in params_grid
    ]
    return client.gather(futures)
