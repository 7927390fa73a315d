// The playground page: the editor, diagnostics as the user types, the
// picture (Salt's WGSL on WebGPU where the browser has it, else a PNG the
// server shades with the interpreter), parameter sliders, and the pixel
// debugger. The server compiles; this page only binds and draws.
"use strict";

// The words to highlight come from the compiler (`/api/language`), so
// the page never holds a copy of the lexer's keywords or the built-ins.
async function defineLanguage() {
  const lang = await (await fetch("/api/language")).json();
  CodeMirror.defineMIME("text/x-rsl", {
    name: "clike",
    keywords: words(lang.keywords),
    types: words(lang.types),
    builtin: words(lang.builtins),
    atoms: words(lang.globals.concat(["PI"])),
    blockKeywords: words(lang.blocks),
    hooks: { "#": (stream) => { stream.skipToEnd(); return "meta"; } },
  });
  editor.setOption("mode", "text/x-rsl");
}

function words(list) {
  const o = {};
  for (const w of list) o[w] = true;
  return o;
}

// What the browser test reads: the path that drew the last picture, the
// last diagnostics, and a counter of pictures drawn.
const state = { path: null, diagnostics: [], drawn: 0, compiled: 0, error: null };
window.saltState = state;

const editor = CodeMirror(document.getElementById("editor"), {
  mode: "text/x-rsl",
  lineNumbers: true,
  indentUnit: 4,
});
const canvas = document.getElementById("picture");
const ctx = canvas.getContext("2d");
let marks = [];
let traced = [];
let sliders = {};
let timer = null;
let generation = 0;

async function post(path, body) {
  // The server takes JSON only (a page of another site cannot send it
  // without the browser asking first, which the server never allows).
  return fetch(path, {
    method: "POST",
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify(body),
  });
}

function request() {
  const params = {};
  for (const [name, input] of Object.entries(sliders)) params[name] = Number(input.value);
  return { source: editor.getValue(), params, width: canvas.width, height: canvas.height };
}

editor.on("change", () => {
  clearTimeout(timer);
  timer = setTimeout(check, 250);
});

async function check() {
  const mine = ++generation;
  // Without parameter values: the sliders may still be the last shader's.
  const reply = await post("/api/compile", { ...request(), params: {} });
  const v = await reply.json();
  if (mine !== generation) return; // a newer edit is on its way
  showDiagnostics(v.diagnostics ? v.diagnostics.list : [], v.error);
  state.compiled++;
  if (v.ok) {
    updateSliders(v.sliders || []);
    await draw(mine);
  }
}

function showDiagnostics(list, error) {
  state.diagnostics = list;
  for (const m of marks) m.clear();
  marks = [];
  const box = document.getElementById("diagnostics");
  box.textContent = error || "";
  for (const d of list) {
    const div = document.createElement("div");
    div.className = "diag " + d.severity;
    div.textContent = `${d.line}:${d.col}: ${d.severity}: ${d.message}` +
      (d.notes.length ? "\n  " + d.notes.join("\n  ") : "");
    div.onclick = () => { editor.setCursor({ line: d.line - 1, ch: d.col - 1 }); editor.focus(); };
    box.appendChild(div);
    const from = { line: d.line - 1, ch: d.col - 1 };
    let to = { line: d.end_line - 1, ch: d.end_col - 1 };
    if (to.line === from.line && to.ch <= from.ch) to = { line: from.line, ch: from.ch + 1 };
    marks.push(editor.markText(from, to, { className: "cm-salt-" + d.severity, title: d.message }));
  }
  if (!list.length && !error) box.textContent = "no errors";
}

function updateSliders(list) {
  const box = document.getElementById("sliders");
  const old = sliders;
  sliders = {};
  box.textContent = "";
  for (const s of list) {
    const label = document.createElement("label");
    const input = document.createElement("input");
    input.type = "range";
    input.min = s.min;
    input.max = s.max;
    input.step = (s.max - s.min) / 200;
    // A value the user set survives edits, unless the default changed
    // (another shader, or a new default typed in).
    const kept = old[s.name] && Number(old[s.name].dataset.default) === s.value;
    input.dataset.default = s.value;
    input.value = kept ? old[s.name].value : s.value;
    const shown = document.createElement("span");
    shown.textContent = ` ${s.name} = ${Number(input.value).toFixed(3)}`;
    input.oninput = () => {
      shown.textContent = ` ${s.name} = ${Number(input.value).toFixed(3)}`;
      clearTimeout(timer);
      timer = setTimeout(() => draw(++generation), 100);
    };
    label.append(input, shown);
    box.appendChild(label);
    sliders[s.name] = input;
  }
}

let gpu = null; // { device } once WebGPU is known to work, false if not

async function webgpu() {
  if (gpu !== null) return gpu;
  gpu = false;
  try {
    if (navigator.gpu) {
      const adapter = await navigator.gpu.requestAdapter();
      if (adapter) {
        const device = await adapter.requestDevice();
        gpu = { device };
      }
    }
  } catch (e) {
    gpu = false;
  }
  return gpu;
}

async function draw(mine) {
  const req = request();
  const g = await webgpu();
  let why = "this browser has no WebGPU";
  if (g) {
    const reply = await post("/api/frame", req);
    if (reply.ok) {
      const data = await reply.arrayBuffer();
      if (mine !== generation) return;
      const err = await shadeOnWebGPU(g.device, data);
      if (!err) {
        finish("WebGPU in the page");
        return;
      }
      why = err;
    } else {
      why = (await reply.json()).error;
    }
  }
  const reply = await post("/api/render", req);
  if (mine !== generation) return;
  if (!reply.ok) {
    const v = await reply.json();
    showDiagnostics(v.diagnostics ? v.diagnostics.list : [], v.error);
    return;
  }
  const blob = await reply.blob();
  const bitmap = await createImageBitmap(blob);
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  ctx.drawImage(bitmap, 0, 0);
  finish(`${reply.headers.get("X-Salt-Path")} — ${why}`);
}

function finish(path) {
  state.path = path;
  state.drawn++;
  document.getElementById("path").textContent = "drawn by: " + path;
}

// Binds the packed frame as `salt render` binds a kernel (bindings 0-5:
// info, inputs, uniforms, outputs, point ids, status; then the constant
// tables at `table_binding` when the kernel has them), runs it, and
// resolves Ci/Oi into the canvas as the renderer does. Returns an error
// text, or null on success.
async function shadeOnWebGPU(device, data) {
  const view = new DataView(data);
  const len = view.getUint32(0, true);
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(data, 4, len)));
  let at = Math.ceil((4 + len) / 4) * 4;
  const n = header.points;
  const take = (count, Type) => {
    const a = new Type(data.slice(at, at + 4 * count));
    at += 4 * count;
    return a;
  };
  const inputs = take(header.input_components * n, Float32Array);
  const uniforms = take(header.uniform_count, Float32Array);
  const ids = take(n, Uint32Array);
  const pixels = take(n, Uint32Array);
  const tables = take(header.table_count, Uint32Array);
  const wg = header.workgroup_size;
  const groups = Math.max(1, Math.ceil(n / wg));

  device.pushErrorScope("validation");
  const module = device.createShaderModule({ code: header.wgsl });
  const entry = (binding, type) => ({ binding, visibility: GPUShaderStage.COMPUTE, buffer: { type } });
  const layoutEntries = [
    entry(0, "uniform"), entry(1, "read-only-storage"), entry(2, "read-only-storage"),
    entry(3, "storage"), entry(4, "read-only-storage"), entry(5, "storage"),
  ];
  if (header.table_binding !== null) layoutEntries.push(entry(header.table_binding, "read-only-storage"));
  const layout = device.createBindGroupLayout({ entries: layoutEntries });
  const pipeline = device.createComputePipeline({
    layout: device.createPipelineLayout({ bindGroupLayouts: [layout] }),
    compute: { module, entryPoint: "main" },
  });
  const buffer = (array, usage) => {
    const size = Math.max(16, Math.ceil(array.byteLength / 4) * 4);
    const b = device.createBuffer({ size, usage, mappedAtCreation: true });
    new Uint8Array(b.getMappedRange()).set(new Uint8Array(array.buffer, array.byteOffset, array.byteLength));
    b.unmap();
    return b;
  };
  const S = GPUBufferUsage;
  const outBytes = Math.max(16, 4 * header.output_components * n);
  const info = buffer(new Uint32Array([n, groups * wg, header.budget, 0]), S.UNIFORM);
  const inB = buffer(inputs, S.STORAGE);
  const uniB = buffer(uniforms, S.STORAGE);
  const outB = device.createBuffer({ size: outBytes, usage: S.STORAGE | S.COPY_SRC });
  const idB = buffer(ids, S.STORAGE);
  const statusB = buffer(new Uint32Array(Math.max(4, n)), S.STORAGE | S.COPY_SRC);
  const readOut = device.createBuffer({ size: outBytes, usage: S.MAP_READ | S.COPY_DST });
  const readStatus = device.createBuffer({ size: Math.max(16, 4 * n), usage: S.MAP_READ | S.COPY_DST });
  const groupEntries = [info, inB, uniB, outB, idB, statusB].map((b, i) => ({ binding: i, resource: { buffer: b } }));
  if (header.table_binding !== null) {
    groupEntries.push({ binding: header.table_binding, resource: { buffer: buffer(tables, S.STORAGE) } });
  }
  const group = device.createBindGroup({ layout, entries: groupEntries });
  const enc = device.createCommandEncoder();
  const pass = enc.beginComputePass();
  pass.setPipeline(pipeline);
  pass.setBindGroup(0, group);
  pass.dispatchWorkgroups(groups);
  pass.end();
  enc.copyBufferToBuffer(outB, 0, readOut, 0, outBytes);
  enc.copyBufferToBuffer(statusB, 0, readStatus, 0, Math.max(16, 4 * n));
  device.queue.submit([enc.finish()]);
  const invalid = await device.popErrorScope();
  if (invalid) return "WebGPU refused the kernel: " + invalid.message;
  await readOut.mapAsync(GPUMapMode.READ);
  await readStatus.mapAsync(GPUMapMode.READ);
  const out = new Float32Array(readOut.getMappedRange().slice(0));
  const status = new Uint32Array(readStatus.getMappedRange().slice(0));
  readOut.unmap();
  readStatus.unmap();
  for (const b of [info, inB, uniB, outB, idB, statusB, readOut, readStatus]) b.destroy();
  for (let i = 0; i < n; i++) {
    if (status[i] !== 0) return `the kernel stopped on the GPU (status ${status[i]})`;
  }
  const image = ctx.createImageData(header.width, header.height);
  const byte = (c) => Math.floor(Math.min(Math.max(c, 0), 1) * 255 + 0.5);
  const get = (base, c, i, fallback) => (base === null ? fallback : out[(base + c) * n + i]);
  for (let i = 0; i < n; i++) {
    const a = header.oi === null ? 1 :
      (get(header.oi, 0, i, 1) + get(header.oi, 1, i, 1) + get(header.oi, 2, i, 1)) / 3;
    const p = 4 * pixels[i];
    image.data[p] = byte(get(header.ci, 0, i, 0));
    image.data[p + 1] = byte(get(header.ci, 1, i, 0));
    image.data[p + 2] = byte(get(header.ci, 2, i, 0));
    image.data[p + 3] = byte(a);
  }
  ctx.putImageData(image, 0, 0);
  return null;
}

canvas.addEventListener("click", async (e) => {
  const r = canvas.getBoundingClientRect();
  const x = Math.floor((e.clientX - r.left) * canvas.width / r.width);
  const y = Math.floor((e.clientY - r.top) * canvas.height / r.height);
  const reply = await post("/api/debug", { ...request(), x, y });
  const v = await reply.json();
  const box = document.getElementById("trace");
  box.textContent = "";
  for (const l of traced) editor.removeLineClass(l, "background", "salt-traced");
  traced = [];
  if (!reply.ok) {
    box.textContent = `pixel (${x}, ${y}): ${v.error}`;
    return;
  }
  const head = document.createElement("div");
  head.textContent = `pixel (${x}, ${y}): ` +
    Object.entries(v.trace.outputs).map(([k, val]) => `${k} = ${val.join(" ")}`).join(", ");
  box.appendChild(head);
  if (v.nonfinite) {
    const nf = document.createElement("pre");
    nf.className = "event nonfinite";
    nf.textContent = v.nonfinite;
    box.appendChild(nf);
  }
  for (const ev of v.trace.events) {
    const div = document.createElement("div");
    div.className = "event " + ev.kind;
    const what = ev.kind === "assign" ? `${ev.name} = ${ev.value.join(" ")}` :
      ev.kind === "branch" || ev.kind === "loop_test" ? `${ev.kind} ${ev.taken ? "taken" : "not taken"}` :
      ev.kind === "loop" ? `loop ran ${ev.iterations} times` :
      ev.kind === "nonfinite" ? `non-finite: ${ev.value.join(" ")}` : ev.text;
    div.textContent = ev.line && ev.file === "playground.sl" ? `${ev.line}: ${what}` : what;
    if (ev.line && ev.file === "playground.sl") {
      const line = editor.addLineClass(ev.line - 1, "background", "salt-traced");
      traced.push(line);
      div.onclick = () => editor.setCursor({ line: ev.line - 1, ch: ev.col - 1 });
    }
    box.appendChild(div);
  }
  state.traced = v;
});

async function start() {
  await defineLanguage();
  const examples = await (await fetch("/api/examples")).json();
  const select = document.getElementById("examples");
  for (const ex of examples) {
    const o = document.createElement("option");
    o.value = ex.name;
    o.textContent = ex.name;
    select.appendChild(o);
  }
  select.onchange = () => editor.setValue(examples.find((e) => e.name === select.value).source);
  editor.setValue(examples[0].source);
}

start();
