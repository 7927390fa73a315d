"""The Python package against Salt's own tools: `salt eval`'s values bit
for bit, `salt render`'s pictures within 1/255, tiles equal to the whole
frame, errors as exceptions, and a Dask cluster's frame equal to one
process's. Run by `cargo test` (cli/tests/it/python.rs) with SALT_BIN
the CLI just built."""

import os
import struct
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest

import salt

ROOT = Path(__file__).resolve().parents[2]
SALT_BIN = os.environ.get("SALT_BIN", str(ROOT / "target" / "debug" / "salt"))
PRESETS = ["value", "value-cubic", "perlin85", "perlin02", "olano", "olano-texture", "cell"]


def salt_cli(*args, cwd=ROOT, stderr=False):
    out = subprocess.run([SALT_BIN, *args], cwd=cwd, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stderr if stderr else out.stdout


def _has_gpu():
    try:
        salt.noise("value", np.zeros((1, 1)), backend="gpu")
        return True
    except RuntimeError:
        return False


# Every test that runs one backend runs them all: the GPU where there is
# one (required under SALT_REQUIRE_GPU, as the Rust suites require it).
GPU = bool(os.environ.get("SALT_REQUIRE_GPU")) or _has_gpu()
BACKENDS = ["cpu", "cpu-scalar", "interp"] + (["gpu"] if GPU else [])


@pytest.mark.parametrize("method", PRESETS)
@pytest.mark.parametrize("dim", [1, 2, 3, 4])
def test_noise_is_salt_evals_bit_for_bit(tmp_path, method, dim):
    rng = np.random.default_rng(dim * 31 + len(method))
    points = rng.uniform(-16, 16, size=(200, dim))
    csv = tmp_path / "points.csv"
    csv.write_text("\n".join(",".join(repr(float(x)) for x in row) for row in points) + "\n")
    lines = salt_cli("eval", "--noise", method, "--dim", str(dim), "--points", str(csv),
                     "--backend", "cpu").splitlines()[1:]
    want = np.array([float(line.rsplit(",", 1)[1]) for line in lines])
    got = salt.noise(method, points, backend="cpu")
    assert got.dtype == np.float32 and got.shape == (200,)
    assert np.array_equal(got.astype(np.float64), want)
    # The interpreter gives the same bits (the CPU backend is its twin),
    # and the GPU `salt eval --backend gpu`'s where there is one.
    assert np.array_equal(salt.noise(method, points, backend="interp"), got)
    if GPU:
        lines = salt_cli("eval", "--noise", method, "--dim", str(dim), "--points", str(csv),
                         "--backend", "gpu").splitlines()[1:]
        want = np.array([float(line.rsplit(",", 1)[1]) for line in lines])
        assert np.array_equal(salt.noise(method, points, backend="gpu").astype(np.float64), want)


def test_periodic_noise_repeats():
    p = np.array([[0.25, 1.75, 2.5], [4.25, 1.75, 2.5]])
    v = salt.noise("perlin02", p, kind="pnoise", periods=[4, 4, 4])
    assert v[0] == v[1]
    with pytest.raises(ValueError, match="needs periods"):
        salt.noise("perlin02", p, kind="pnoise")
    with pytest.raises(ValueError, match="unknown"):
        salt.noise("nosuch", p)


def test_a_shader_runs_over_arrays():
    sh = salt.compile("surface s(float gain = 2) { Ci = color(P) * gain + s; Oi = 1; }",
                      params={"gain": 3})
    assert sh.name == "s" and sh.kind == "surface"
    assert [p["name"] for p in sh.params] == ["gain"]
    assert "Ci" in sh.outputs and "P" in sh.inputs
    assert {"P": 3, "s": 1}.items() <= dict(sh.globals).items()
    P = np.arange(12, dtype=np.float32).reshape(4, 3)
    for backend in BACKENDS:
        out = sh(P=P, s=0.5, backend=backend)
        assert out["Ci"].shape == (4, 3)
        assert np.array_equal(out["Ci"], P * 3 + 0.5), backend
        # Three points of a float global are three floats, not a triple.
        three = sh(P=P[:3], s=[0.0, 1.0, 2.0], backend=backend)["Ci"]
        assert np.array_equal(three, P[:3] * 3 + np.array([[0.0], [1.0], [2.0]], np.float32))
    with pytest.raises(ValueError, match="it is a triple"):
        sh(P=np.zeros((4, 2)))
    assert "fn " in sh.wgsl() and "kernel s" in sh.ir()
    wood = ROOT / "examples" / "wood.sl"
    cli = salt_cli("compile", str(wood), "--explain", stderr=True)
    assert salt.compile(wood).explain().strip() == cli.strip()
    explained = sh.explain()
    assert explained.startswith("explain: surface shader `s`")
    assert "parameters folded into the kernel as constants: gain (bound)" in explained


def _png_rgba(path):
    """The pixels of an 8-bit RGBA PNG (what `salt render` writes)."""
    data = Path(path).read_bytes()
    pos, chunks, width, height = 8, [], 0, 0
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert (depth, colour) == (8, 6), "8-bit RGBA"
        elif kind == b"IDAT":
            chunks.append(body)
        pos += 12 + length
    raw = zlib.decompress(b"".join(chunks))
    stride, bpp = width * 4, 4
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.int32)
    for y in range(height):
        f, line = raw[y * (stride + 1)], np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1).astype(np.int32)
        cur = np.zeros(stride, dtype=np.int32)
        for x in range(stride):
            a = cur[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 0:
                pred = 0
            elif f == 1:
                pred = a
            elif f == 2:
                pred = b
            elif f == 3:
                pred = (a + b) // 2
            else:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            cur[x] = (line[x] + pred) & 255
        out[y] = cur
        prev = cur
    return out.reshape(height, width, 4)


@pytest.mark.parametrize("name", ["checker", "marble", "matte", "noise3d", "plastic", "screen",
                                  "spots", "turbulence", "wood"])
def test_render_is_salt_renders(tmp_path, name):
    src = ROOT / "examples" / f"{name}.sl"
    png = tmp_path / "out.png"
    salt_cli("render", str(src), "--size", "48x40", "-o", str(png), "--backend", "cpu")
    want = _png_rgba(png).astype(np.int32)
    shader = salt.compile(src)
    for backend in BACKENDS:
        img = salt.render(shader, size=(48, 40), backend=backend)
        assert img.shape == (40, 48, 4) and img.dtype == np.float32
        got = (np.clip(img, 0, 1) * 255 + 0.5).astype(np.int32)
        # The GPU within the bound the Rust suites give it (2/255).
        assert np.abs(got - want).max() <= (2 if backend == "gpu" else 1), backend
    png = tmp_path / "sampled.png"
    salt_cli("render", str(src), "--size", "24x20", "--samples", "3", "-o", str(png),
             "--backend", "cpu")
    want = _png_rgba(png).astype(np.int32)
    img = salt.render(salt.compile(src), size=(24, 20), samples=3, backend="cpu")
    got = (np.clip(img, 0, 1) * 255 + 0.5).astype(np.int32)
    assert np.abs(got - want).max() <= 1, "3x3 samples a pixel"


@pytest.mark.parametrize("backend", BACKENDS)
def test_tiles_are_the_whole_frames_pixels(backend):
    rib = ROOT / "examples" / "spots.rib"
    whole = salt.render(rib, backend=backend)
    h, w, _ = whole.shape
    for x0, x1, y0, y1 in [(0, w // 2, 0, h // 3), (w // 3, w, h // 2, h), (5, 6, 7, 8)]:
        tile = salt.render_tile(rib, (x0, x1, y0, y1), backend=backend)
        assert np.array_equal(tile, whole[y0:y1, x0:x1])
    with pytest.raises(ValueError, match="not inside"):
        salt.render_tile(rib, (0, w + 1, 0, 1))
    seen = []
    banded = salt.render(rib, backend=backend,
                         progress=lambda done, total: seen.append((done, total)))
    assert np.array_equal(banded, whole)
    assert len(seen) > 1 and seen[-1] == (h, h)
    assert all(a[0] < b[0] for a, b in zip(seen, seen[1:])), "rows done only grow"


def test_debug_pixel_is_salt_debugs_trace():
    src = ROOT / "examples" / "wood.sl"
    want = __import__("json").loads(
        salt_cli("debug", str(src), "--pixel", "100,120", "--size", "200x200", "--json"))
    got = salt.debug_pixel(salt.compile(src, opt=0), (100, 120), size=(200, 200))
    assert got["pixel"] == want["pixel"] and got["outputs"] == want["outputs"]
    assert [(e["kind"], e["line"]) for e in got["events"]] == \
        [(e["kind"], e["line"]) for e in want["events"]]
    assert any(e["kind"] == "assign" for e in got["events"])
    with pytest.raises(ValueError, match="sees no surface"):
        salt.debug_pixel(salt.compile(src), (0, 0), size=(200, 200))


def test_errors_are_exceptions_with_places():
    with pytest.raises(salt.CompileError) as e:
        salt.compile("surface s() {\n  Ci = 1 +;\n}", path="bad.sl")
    d = e.value.diagnostics[0]
    assert (d["file"], d["line"], d["severity"]) == ("bad.sl", 2, "error")
    assert "bad.sl:2:" in str(e.value)
    with pytest.raises(salt.CompileError, match="unknown identifier"):
        salt.compile("surface s() { Ci = nosuch; }")
    # A hostile shader raises; the process lives on.
    endless = salt.compile("surface s() { float i = 0; while (1) { i += 1; } Ci = i; }")
    with pytest.raises(RuntimeError, match="loop"):
        endless(P=np.zeros((4, 3)))
    with pytest.raises(salt.CompileError):
        salt.compile("surface s() { Ci = " + "(" * 5000 + "1" + ")" * 5000 + "; }")
    with pytest.raises(ValueError, match="unknown backend"):
        salt.noise("perlin02", np.zeros((1, 3)), backend="tpu")
    # More of the robustness families: a string grown without bound, an
    # image past the size limit, an array past the IR limit, NaN.
    grow = salt.compile('surface s() { string t = ""; float i; '
                        'for (i = 0; i < 5000; i += 1) t = concat(t, "x"); Ci = t == "" ? 1 : 0; }')
    with pytest.raises(RuntimeError, match="different strings"):
        grow(P=np.zeros((2, 3)))
    with pytest.raises(RuntimeError, match="out of range"):
        salt.render(salt.compile("surface s() { Ci = 1; }"), size=(100_000, 100_000))
    with pytest.raises(salt.CompileError):
        salt.compile("surface s() { float a[100000000]; Ci = a[1]; }")
    nan = salt.compile("surface s() { Ci = sqrt(-1) + 1 / 0; }")(P=np.zeros((3, 3)))
    assert np.isnan(nan["Ci"]).all()


def test_a_dask_cluster_renders_the_same_frame(tmp_path):
    """Two worker processes render a 512x512 frame in 16 tiles and a
    parameter sweep, each identical to one process's render."""
    distributed = pytest.importorskip("dask.distributed")
    import re

    import salt.dask

    rib = tmp_path / "frame.rib"
    text = (ROOT / "examples" / "spots.rib").read_text()
    rib.write_text(re.sub(r"^Format .*$", "Format 512 512 1", text, count=1, flags=re.M))
    examples = [str(ROOT / "examples")]
    grid = [{"ringscale": r} for r in (4, 12, 30)]
    wood = ROOT / "examples" / "wood.sl"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        frame = salt.dask.render(rib, tiles=(4, 4), client=client, shader_paths=examples)
        images = salt.dask.sweep(wood, grid, size=(32, 24), client=client)
    assert frame.shape == (512, 512, 4)
    whole = salt.render_tile(salt.load_rib(rib, shader_paths=examples), (0, 512, 0, 512))
    assert np.array_equal(frame, whole)
    assert len(salt.dask.windows(512, 512, (4, 4))) == 16
    assert len(images) == 3
    for params, image in zip(grid, images):
        local = salt.render(salt.compile(wood, params=params), size=(32, 24))
        assert np.array_equal(image, local)
    assert not np.array_equal(images[0], images[2]), "the parameter changes the picture"


def test_a_frame_survives_a_worker_killed_mid_render(tmp_path):
    """The first worker to start a tile dies (a plugin ends its process);
    its nanny restarts it, Dask runs the lost tile again, and the frame
    is still the one-process render."""
    distributed = pytest.importorskip("dask.distributed")
    import sys

    import cloudpickle
    from distributed.diagnostics.plugin import WorkerPlugin

    import salt.dask

    class DieOnFirstTile(WorkerPlugin):
        def __init__(self, marker):
            self.marker = marker

        def transition(self, key, start, finish, **kwargs):
            name = key if isinstance(key, str) else str(key)
            if finish == "executing" and name.startswith("salt-tile"):
                try:
                    fd = os.open(self.marker, os.O_CREAT | os.O_EXCL)
                except FileExistsError:
                    return
                os.close(fd)
                os._exit(1)

    # The workers unpickle the plugin without importing this file.
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    marker = tmp_path / "died"
    rib = ROOT / "examples" / "spots.rib"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        client.register_plugin(DieOnFirstTile(str(marker)))
        frame = salt.dask.render(rib, tiles=(4, 4), client=client)
    assert marker.exists(), "a worker died"
    assert np.array_equal(frame, salt.render(rib))
