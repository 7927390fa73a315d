// Drives the playground in Debian's Chromium with playwright-core:
// loads the page, types an error into a shader and reads the diagnostic,
// fixes it, reads back the canvas, and traces a pixel. Prints one JSON
// object on stdout for the Rust test (cli/tests/it/playground.rs) to check.
//
//   node playground.mjs URL SHADER_FILE [--webgpu]
import { chromium } from "playwright-core";
import { readFileSync } from "node:fs";

const [url, shaderFile, mode] = process.argv.slice(2);
const shader = readFileSync(shaderFile, "utf8");
const args = ["--no-sandbox", "--headless=new"];
// SwiftShader's WebGPU adapter is behind this flag on machines without a GPU.
if (mode === "--webgpu") args.push("--enable-unsafe-webgpu");
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args,
});
const result = {};
try {
  const page = await browser.newPage();
  page.on("pageerror", (e) => { result.pageErrors = (result.pageErrors || []).concat(String(e)); });
  await page.goto(url);
  result.step = 1;
  await page.waitForFunction(() => window.saltState && window.saltState.drawn >= 1, null, { timeout: 60000 });

  // Replace the example with the test's shader, then type an error at the
  // end of its first `Ci =` line, as a user would.
  await page.evaluate((src) => document.querySelector(".CodeMirror").CodeMirror.setValue(src), shader);
  result.step = 2;
  await page.waitForFunction(() => window.saltState.drawn >= 2, null, { timeout: 60000 });
  // What the editor highlights, with the words the server gave it.
  result.highlighted = await page.evaluate(() => {
    const texts = (style) => Array.from(document.querySelectorAll(".CodeMirror .cm-" + style)).map((e) => e.textContent);
    return { keyword: texts("keyword"), type: texts("type"), builtin: texts("builtin"), atom: texts("atom") };
  });
  const lines = shader.split("\n");
  const line = lines.findIndex((l) => l.includes("Ci ="));
  const ch = lines[line].lastIndexOf(";");
  await page.evaluate(([line, ch]) => {
    const cm = document.querySelector(".CodeMirror").CodeMirror;
    cm.focus();
    cm.setCursor({ line, ch });
  }, [line, ch]);
  const typed = " * nosuch";
  await page.keyboard.type(typed);
  result.step = 3;
  await page.waitForFunction(() => window.saltState.diagnostics.length > 0, null, { timeout: 60000 });
  result.diagnostics = await page.evaluate(() => window.saltState.diagnostics);
  result.diagnosticText = await page.locator("#diagnostics .diag").first().textContent();
  result.errorLine = line + 1;
  result.errorCol = ch + 4; // 1-based column of `nosuch`

  // Fix it again and wait for the next picture.
  const before = await page.evaluate(() => window.saltState.drawn);
  for (let i = 0; i < typed.length; i++) await page.keyboard.press("Backspace");
  result.step = 4;
  await page.waitForFunction((n) => window.saltState.drawn > n && window.saltState.diagnostics.length === 0,
    before, { timeout: 60000 });
  result.path = await page.evaluate(() => window.saltState.path);
  const picture = await page.evaluate(() => {
    const c = document.getElementById("picture");
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height);
    return { width: c.width, height: c.height, rgba: Array.from(d.data) };
  });
  result.picture = picture;

  // Click the middle of the canvas: the trace of that pixel.
  const box = await page.locator("#picture").boundingBox();
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  result.step = 5;
  await page.waitForFunction(() => window.saltState.traced, null, { timeout: 60000 });
  result.trace = await page.evaluate(() => ({
    pixel: window.saltState.traced.trace.pixel,
    events: window.saltState.traced.trace.events.length,
    highlighted: document.querySelectorAll(".salt-traced").length,
  }));
} catch (e) {
  result.error = String(e);
} finally {
  await browser.close();
}
console.log(JSON.stringify(result));
