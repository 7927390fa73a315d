// Opens a `salt gallery` page in Debian's Chromium with playwright-core,
// with the network off (the page must need none), and prints one JSON
// object on stdout for the Rust test (cli/tests/it/library.rs): each
// card's name, type, whether it failed, its error and its picture's
// size; then what the filter and the sort leave visible.
//
//   node gallery.mjs INDEX_HTML
import { chromium } from "playwright-core";
import { pathToFileURL } from "node:url";

const [index] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--no-sandbox", "--headless=new"],
});
const result = { requests: [] };
try {
  const context = await browser.newContext({ offline: true });
  const page = await context.newPage();
  page.on("pageerror", (e) => { result.pageErrors = (result.pageErrors || []).concat(String(e)); });
  page.on("request", (r) => { if (!r.url().startsWith("file:")) result.requests.push(r.url()); });
  await page.goto(pathToFileURL(index).href);
  await page.waitForLoadState("load");
  const cards = () => page.evaluate(() => Array.from(document.querySelectorAll("figure.shader")).map((f) => {
    const img = f.querySelector("img");
    const error = f.querySelector("pre.error");
    return {
      name: f.dataset.name,
      type: f.dataset.type,
      failed: f.classList.contains("failed"),
      error: error ? error.textContent : null,
      width: img ? img.naturalWidth : 0,
      hidden: f.hidden,
    };
  }));
  result.cards = await cards();
  await page.fill("#filter", "light");
  await page.dispatchEvent("#filter", "input");
  result.filtered = (await cards()).filter((c) => !c.hidden).map((c) => c.name);
  await page.fill("#filter", "");
  await page.selectOption("#sort", "failed");
  await page.dispatchEvent("#sort", "input");
  result.failedFirst = (await cards()).map((c) => c.failed);
} catch (e) {
  result.error = String(e);
} finally {
  await browser.close();
}
console.log(JSON.stringify(result));
