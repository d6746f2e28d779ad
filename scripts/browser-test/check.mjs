// Loads scriber report pages in headless chromium and checks what a reader would:
// no console errors, no network requests, the 3D replay renders and advances when played,
// #t= opens at that time, and a screenshot is not blank.
//
//   node check.mjs [--screenshot OUT.png] REPORT.html [REPORT.html ...]
import { chromium } from "playwright-core";
import { writeFileSync } from "node:fs";
import { resolve } from "node:path";
import { pathToFileURL } from "node:url";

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

// The 3D view's pixels, shrunk: how many distinct colours (a blank view has one or two) and
// a hash (to see that playing changed the picture).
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
  try {
    await page.waitForFunction(() => window.scriber && window.scriber.ready && window.scriber.frames > 0, null, { timeout: 30000 });
  } catch (e) {
    fail(file, `the page did not render its replay; console errors: ${errors.join(" | ") || "none"}`);
    await context.close();
    continue;
  }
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

  // Hovering a torque plot moves the arm to the time under the pointer.
  const plot = page.locator(".plot .u-over").first();
  await plot.scrollIntoViewIfNeeded();
  const area = await plot.boundingBox();
  await page.mouse.move(area.x + area.width * 0.2, area.y + area.height / 2);
  await page.mouse.move(area.x + area.width * 0.25, area.y + area.height / 2, { steps: 3 });
  await page.waitForTimeout(200);
  const hovered = await page.evaluate(() => ({ time: scriber.time, hash: scriber.armHash }));
  if (Math.abs(hovered.time - played.time) < 1e-9 || hovered.hash === played.hash)
    fail(file, `hovering a plot did not move the arm (t = ${hovered.time})`);
  await page.mouse.move(0, 0);

  // #t=T opens at T.
  const target = Math.round(start.duration * 0.9 * 100) / 100;
  await page.goto(url + `#t=${target}`, { waitUntil: "load" });
  await page.reload({ waitUntil: "load" });
  await page.waitForFunction(() => window.scriber && window.scriber.ready && window.scriber.frames > 0, null, { timeout: 30000 });
  const opened = await page.evaluate(() => scriber.time);
  if (Math.abs(opened - target) > 1e-9) fail(file, `#t=${target} opened at t = ${opened}`);

  const shot = await page.screenshot({ fullPage: false });
  const raw = await page.locator("#view3d").screenshot();
  if (raw.length < 8000 || shot.length < 20000) fail(file, `the screenshot looks blank (${raw.length} bytes)`);
  if (screenshotOut && file === pages[0]) {
    // The replay section: the arm, the wall and the trace, and the drawing beside them.
    writeFileSync(screenshotOut, await page.locator("section").first().screenshot());
    console.log(`wrote ${screenshotOut}`);
  }
  if (errors.length) fail(file, `console errors: ${errors.join(" | ")}`);
  if (requests.length) fail(file, `network requests: ${requests.join(" ")}`);
  console.log(`checked ${file}: played t ${start.time} -> ${played.time.toFixed(2)} s (arm ${start.hash} -> ${played.hash}), ` +
    `hover -> t ${hovered.time.toFixed(2)} s, ${playedPixels.colours} colours in the 3D view, #t=${target} -> ${opened}, screenshot ${shot.length} bytes`);
  await context.close();
}
await browser.close();
console.log(failures.length ? `${failures.length} check(s) failed` : "all browser checks passed");
process.exit(failures.length ? 1 : 0);
