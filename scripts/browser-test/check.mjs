// Loads scriber report pages in headless chromium and checks what a reader would:
// no console errors, no network requests, the 3D replay renders and advances when played,
// #t= opens at that time, and a screenshot is not blank.
//
//   node check.mjs [--screenshot OUT.png] REPORT.html [REPORT.html ...]
import { chromium } from "playwright-core";
import { mkdtempSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";
import zlib from "node:zlib";

const args = process.argv.slice(2);
let screenshotOut = null;
const pages = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === "--screenshot") screenshotOut = args[++i];
  else pages.push(resolve(args[i]));
}
if (!pages.length) {
  console.error("usage: node check.mjs [--screenshot OUT.png] REPORT.html ...");
  process.exit(2);
}
const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";
const browser = await chromium.launch({
  executablePath,
  headless: true,
  args: [
    "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
  ],
});
const failures = [];
const fail = (page, what) => { failures.push(`${page}: ${what}`); console.error(`FAIL ${page}: ${what}`); };

// Decoded PNG pixels are not needed: a blank image compresses to almost nothing, and its
// raw bytes hold few distinct values. Count distinct colours from the canvas instead.
async function canvasStats(page) {
  return page.evaluate(() => {
    const c = document.querySelector("#view3d canvas");
    const g = document.createElement("canvas");
    g.width = 160; g.height = 100;
    const x = g.getContext("2d");
    x.drawImage(c, 0, 0, g.width, g.height);
    const px = x.getImageData(0, 0, g.width, g.height).data;
    const colours = new Set();
    for (let i = 0; i < px.length; i += 4) colours.add((px[i] >> 3) << 10 | (px[i + 1] >> 3) << 5 | (px[i + 2] >> 3));
    return { colours: colours.size, hash: Array.from(px).reduce((h, v) => (h * 31 + v) % 1000000007, 7) };
  });
}

for (const file of pages) {
  const url = pathToFileURL(file).href;
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  const requests = [];
  const errors = [];
  context.on("request", (r) => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) requests.push(r.url()); });
  const page = await context.newPage();
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url + "#t=0", { waitUntil: "load" });
  await page.waitForFunction(() => window.scriber && window.scriber.ready && window.scriber.frames > 0, null, { timeout: 30000 });
  const start = await page.evaluate(() => ({ time: scriber.time, hash: scriber.armHash, duration: scriber.duration }));
  const startPixels = await canvasStats(page);
  if (start.time !== 0) fail(file, `#t=0 opened at t = ${start.time}`);
  if (startPixels.colours < 20) fail(file, `the 3D view looks blank (${startPixels.colours} colours)`);

  // Play: time advances and the arm moves.
  await page.evaluate(() => { scriber.speed = scriber.duration / 2; scriber.play(); });
  await page.waitForFunction(() => window.scriber.time > window.scriber.duration * 0.3, null, { timeout: 30000 });
  await page.evaluate(() => scriber.pause());
  await page.waitForTimeout(300);
  const played = await page.evaluate(() => ({ time: scriber.time, hash: scriber.armHash }));
  const playedPixels = await canvasStats(page);
  if (!(played.time > start.time)) fail(file, "time did not advance when played");
  if (played.hash === start.hash) fail(file, "the arm did not move when played");
  if (playedPixels.hash === startPixels.hash) fail(file, "the 3D view did not change when played");

  // #t=T opens at T.
  const target = Math.round(start.duration * 0.6 * 100) / 100;
  await page.goto(url + `#t=${target}`, { waitUntil: "load" });
  await page.reload({ waitUntil: "load" });
  await page.waitForFunction(() => window.scriber && window.scriber.ready && window.scriber.frames > 0, null, { timeout: 30000 });
  const opened = await page.evaluate(() => scriber.time);
  if (Math.abs(opened - target) > 1e-9) fail(file, `#t=${target} opened at t = ${opened}`);

  const shot = await page.screenshot({ fullPage: false });
  const raw = await page.locator("#view3d").screenshot();
  if (raw.length < 8000 || shot.length < 20000) fail(file, `the screenshot looks blank (${raw.length} bytes)`);
  if (screenshotOut && file === pages[0]) {
    writeFileSync(screenshotOut, shot);
    console.log(`wrote ${screenshotOut}`);
  }
  if (errors.length) fail(file, `console errors: ${errors.join(" | ")}`);
  if (requests.length) fail(file, `network requests: ${requests.join(" ")}`);
  console.log(`${failures.length ? "checked" : "ok"} ${file}: t ${start.time} -> ${played.time.toFixed(2)} s, arm ${start.hash} -> ${played.hash}, ${playedPixels.colours} colours, #t=${target} -> ${opened}`);
  await context.close();
}
await browser.close();
void mkdtempSync; void tmpdir; void join; void zlib;
process.exit(failures.length ? 1 : 0);
