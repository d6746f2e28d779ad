// Loads scriber report pages in headless chromium and checks what a reader would, three ways:
//
// - with WebGL (software GL, SwiftShader): no console errors, no network requests, the 3D
//   replay renders and advances when played, the TCP axes are drawn at the pen tip with their
//   labels and move with it, hovering a plot moves the arm, #t= opens at that time, and a
//   screenshot is not blank;
// - with WebGL off (--disable-webgl --disable-3d-apis), and with WebGL on but the 3D renderer
//   failing as it starts: no page error, the 3D view's place says why it is missing, and the
//   rest works: the banner and tables, the torque plots and the drawing on the wall drew,
//   the slider and Play move the time readout, hovering a plot moves the time.
//
//   node check.mjs [--screenshot OUT.png] [--shots DIR] REPORT.html [REPORT.html ...]
//
// --screenshot saves the first page's replay section (with WebGL); --shots DIR saves a
// screenshot of every page in every run as DIR/<report's folder>-<run>.png.
import { chromium } from "playwright-core";
import { mkdirSync, writeFileSync } from "node:fs";
import { basename, dirname, join, resolve } from "node:path";
import { pathToFileURL } from "node:url";

const args = process.argv.slice(2);
let screenshotOut = null;
let shotsDir = null;
const pages = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === "--screenshot") screenshotOut = args[++i];
  else if (args[i] === "--shots") shotsDir = args[++i];
  else pages.push(resolve(args[i]));
}
if (!pages.length) {
  console.error("usage: node check.mjs [--screenshot OUT.png] [--shots DIR] REPORT.html ...");
  process.exit(2);
}
if (shotsDir) mkdirSync(shotsDir, { recursive: true });
const executablePath = process.env.CHROMIUM || "/usr/bin/chromium";
const common = [
  "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync",
];
const withGl = await chromium.launch({
  executablePath, headless: true,
  args: [...common, "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
});
const withoutGl = await chromium.launch({
  executablePath, headless: true, args: [...common, "--disable-webgl", "--disable-3d-apis"],
});
const failures = [];
const fail = (page, what) => { failures.push(`${page}: ${what}`); console.error(`FAIL ${page}: ${what}`); };

// A canvas's pixels, shrunk: how many distinct colours (a blank canvas has one or two) and
// a hash (to see that something changed the picture).
async function canvasStats(page, selector) {
  return page.evaluate((selector) => {
    const c = document.querySelector(selector);
    if (!c) return { colours: 0, hash: 0 };
    const g = document.createElement("canvas");
    g.width = 160; g.height = 100;
    const x = g.getContext("2d");
    x.drawImage(c, 0, 0, g.width, g.height);
    const px = x.getImageData(0, 0, g.width, g.height).data;
    const colours = new Set();
    for (let i = 0; i < px.length; i += 4) colours.add((px[i] >> 3) << 10 | (px[i + 1] >> 3) << 5 | (px[i + 2] >> 3));
    return { colours: colours.size, hash: Array.from(px).reduce((h, v) => (h * 31 + v) % 1000000007, 7) };
  }, selector);
}

// What a 2D canvas drew, at full resolution: how many pixels have ink (the plots' canvases
// are transparent where nothing is drawn), how many distinct colours, and a hash.
async function drawnStats(page, selector) {
  return page.evaluate((selector) => {
    const c = document.querySelector(selector);
    if (!c || !c.width || !c.height) return { inked: 0, colours: 0, hash: 0 };
    const px = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    let inked = 0, hash = 7;
    for (let i = 0; i < px.length; i += 4) {
      if (px[i + 3] > 0) inked++;
      colours.add(px[i] << 24 | px[i + 1] << 16 | px[i + 2] << 8 | px[i + 3]);
      hash = (hash * 31 + px[i] + 3 * px[i + 1] + 7 * px[i + 2] + 11 * px[i + 3]) % 1000000007;
    }
    return { inked, colours: colours.size, hash };
  }, selector);
}

// A new page on `browser` that records console errors, page errors and network requests.
async function open(browser, initScript) {
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  const requests = [];
  const errors = [];
  context.on("request", (r) => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) requests.push(r.url()); });
  if (initScript) await context.addInitScript(initScript);
  const page = await context.newPage();
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(`uncaught: ${e}`));
  return { context, page, requests, errors };
}

async function saveShot(page, file, run) {
  if (!shotsDir) return;
  const out = join(shotsDir, `${basename(dirname(file))}-${run}.png`);
  writeFileSync(out, await page.screenshot({ fullPage: true }));
  console.log(`wrote ${out}`);
}

// Hovers the first torque plot at a share of its width; the time the page is at then.
async function hoverPlot(page, share) {
  const plot = page.locator(".plot .u-over").first();
  await plot.scrollIntoViewIfNeeded();
  const area = await plot.boundingBox();
  await page.mouse.move(area.x + area.width * (share - 0.05), area.y + area.height / 2);
  await page.mouse.move(area.x + area.width * share, area.y + area.height / 2, { steps: 3 });
  await page.waitForTimeout(200);
  const t = await page.evaluate(() => scriber.time);
  await page.mouse.move(0, 0);
  return t;
}

// The TCP axes at the current time: drawn where the data puts them, labelled, and their
// labels visible on the canvas in the axis's colour. Returns the labels' positions.
async function checkTcpAxes(page, file, when) {
  const frames = await page.evaluate(() => scriber.frames);
  await page.waitForFunction((f) => window.scriber.frames > f, frames, { timeout: 10000 }).catch(() => {});
  const got = await page.evaluate(() => {
    const D = JSON.parse(document.getElementById("scriber-data").textContent);
    const R = D.replay, K = R.points_per_sample, i = scriber.index;
    const tip = R.chain.slice(3 * (K * i + K - 1), 3 * (K * i + K));
    const axes = [0, 1, 2].map((a) => R.tcp_axes.slice(9 * i + 3 * a, 9 * i + 3 * a + 3));
    const c = document.querySelector("#view3d canvas");
    const ratio = c.width / c.clientWidth;
    const g = c.getContext("webgl2");
    const shown = scriber.tcpAxes().map((x) => {
      // Pixels around the label's centre (WebGL rows run bottom-up) close to the axis colour.
      const want = [1, 3, 5].map((k) => parseInt(x.colour.slice(k, k + 2), 16));
      const half = Math.max(2, Math.round(5 * ratio));
      const cx = Math.round(x.screen[0] * ratio), cy = c.height - Math.round(x.screen[1] * ratio);
      const px = new Uint8Array(4 * (2 * half + 1) ** 2);
      g.readPixels(cx - half, cy - half, 2 * half + 1, 2 * half + 1, g.RGBA, g.UNSIGNED_BYTE, px);
      // The disc in the axis's colour, and its white letter (nothing else in the scene is
      // that white: the background is #eef1f5, the wall and the arm are shaded).
      let match = 0, white = 0;
      for (let k = 0; k < px.length; k += 4) {
        if (Math.abs(px[k] - want[0]) + Math.abs(px[k + 1] - want[1]) + Math.abs(px[k + 2] - want[2]) < 90) match++;
        if (px[k] >= 250 && px[k + 1] >= 250 && px[k + 2] >= 250) white++;
      }
      return { ...x, match, white, of: px.length / 4 };
    });
    return { tip, axes, shown, scale: R.scale, legend: document.getElementById("tcp-legend").textContent.replace(/\s+/g, " ") };
  });
  const near = (a, b, tol) => a.every((v, k) => Math.abs(v - b[k]) <= tol);
  if (got.legend !== "TCP axes: x red, y green, z blue (z is the pen).") fail(file, `the TCP legend reads "${got.legend}"`);
  if (got.shown.length !== 3) { fail(file, `${got.shown.length} TCP axes drawn`); return []; }
  got.shown.forEach((x, a) => {
    const unit = got.axes[a].map((v) => v / Math.hypot(...got.axes[a]));
    if (!near(x.tip, got.tip, 1e-9)) fail(file, `${when}: the TCP axes are at ${x.tip}, the pen tip at ${got.tip}`);
    if (!near(x.direction, unit, 1e-6)) fail(file, `${when}: TCP ${x.axis} points along ${x.direction}, the data says ${unit}`);
    const expected = got.tip.map((v, k) => v + unit[k] * x.length);
    if (!near(x.label, expected, 1e-6 * got.scale)) fail(file, `${when}: the ${x.axis} label is at ${x.label}, not past the ${x.axis} arrow's tip (${expected})`);
    // A share only: another label may overlap this one where an axis points at the camera.
    if (x.match < x.of / 8 || x.white < 4)
      fail(file, `${when}: the ${x.axis} label does not show on the canvas (of ${x.of} pixels at ${x.screen.map((v) => v.toFixed(0))}, ` +
        `${x.match} in ${x.colour} and ${x.white} white)`);
    if (process.env.VERBOSE) console.log(`${when}: ${x.axis} label at ${x.screen.map((v) => v.toFixed(0))}: ${x.match} of ${x.of} pixels in ${x.colour}, ${x.white} white`);
  });
  return got.shown.map((x) => x.label);
}

async function checkWith3d(file) {
  const url = pathToFileURL(file).href;
  const { context, page, requests, errors } = await open(withGl);
  await page.goto(url + "#t=0", { waitUntil: "load" });
  try {
    await page.waitForFunction(() => window.scriber && window.scriber.ready && window.scriber.frames > 0, null, { timeout: 30000 });
  } catch (e) {
    fail(file, `the page did not render its replay; console errors: ${errors.join(" | ") || "none"}; ` +
      `no-3D reason: ${await page.evaluate(() => window.scriber && window.scriber.no3d).catch(() => "?")}`);
    await context.close();
    return;
  }
  const start = await page.evaluate(() => ({ time: scriber.time, hash: scriber.armHash, duration: scriber.duration }));
  const startPixels = await canvasStats(page, "#view3d canvas");
  if (start.time !== 0) fail(file, `#t=0 opened at t = ${start.time}`);
  if (startPixels.colours < 20) fail(file, `the 3D view looks blank (${startPixels.colours} colours)`);
  if (await page.locator("#no3d").count()) fail(file, "the no-WebGL message shows although WebGL works");

  // The TCP axes sit at the pen tip, labelled, and move with it.
  await page.evaluate(() => scriber.setTime(scriber.duration * 0.3));
  const early = await checkTcpAxes(page, file, "at 30 %");
  await page.evaluate(() => scriber.setTime(scriber.duration * 0.7));
  const later = await checkTcpAxes(page, file, "at 70 %");
  if (early.length && later.length && early.every((p, a) => p.every((v, k) => Math.abs(v - later[a][k]) < 1e-9)))
    fail(file, "the TCP axes' labels did not move with the pen");
  await page.evaluate(() => scriber.setTime(0));

  // Play: time advances and the arm moves.
  await page.evaluate(() => { scriber.speed = scriber.duration / 2; scriber.play(); });
  await page.waitForFunction(() => window.scriber.time > window.scriber.duration * 0.3, null, { timeout: 30000 });
  await page.evaluate(() => scriber.pause());
  await page.waitForTimeout(300);
  const played = await page.evaluate(() => ({ time: scriber.time, hash: scriber.armHash }));
  const playedPixels = await canvasStats(page, "#view3d canvas");
  if (!(played.time > start.time)) fail(file, "time did not advance when played");
  if (played.hash === start.hash) fail(file, "the arm did not move when played");
  if (playedPixels.hash === startPixels.hash) fail(file, "the 3D view did not change when played");

  // Hovering a torque plot moves the arm to the time under the pointer.
  const hoveredTime = await hoverPlot(page, 0.25);
  const hovered = await page.evaluate(() => ({ time: scriber.time, hash: scriber.armHash }));
  if (Math.abs(hoveredTime - played.time) < 1e-9 || hovered.hash === played.hash)
    fail(file, `hovering a plot did not move the arm (t = ${hovered.time})`);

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
  await saveShot(page, file, "webgl");
  if (errors.length) fail(file, `console errors: ${errors.join(" | ")}`);
  if (requests.length) fail(file, `network requests: ${requests.join(" ")}`);
  console.log(`checked ${file} with WebGL: played t ${start.time} -> ${played.time.toFixed(2)} s (arm ${start.hash} -> ${played.hash}), ` +
    `hover -> t ${hovered.time.toFixed(2)} s, ${playedPixels.colours} colours in the 3D view, TCP axes labelled, ` +
    `#t=${target} -> ${opened}, screenshot ${shot.length} bytes`);
  await context.close();
}

// Makes three.js's WebGLRenderer throw as it is made, although WebGL itself works: the page's
// guard around the renderer, not its up-front check, must catch it.
function failingRenderer() {
  let three;
  Object.defineProperty(window, "THREE", {
    configurable: true,
    get: () => three,
    set: (v) => {
      three = v;
      v.WebGLRenderer = function () { throw new Error("Error creating WebGL context (planted by the test)"); };
    },
  });
}

// Everything but the 3D view works, and the 3D view's place says why it is missing.
async function checkWithout3d(file, browser, run, initScript) {
  const url = pathToFileURL(file).href;
  const { context, page, requests, errors } = await open(browser, initScript);
  const name = `${file} (${run})`;
  await page.goto(url + "#t=0", { waitUntil: "load" });
  try {
    await page.waitForFunction(() => window.scriber && window.scriber.ready, null, { timeout: 30000 });
  } catch (e) {
    fail(name, `the page did not start; errors: ${errors.join(" | ") || "none"}`);
    await context.close();
    return;
  }
  const view = await page.evaluate(() => {
    const box = document.getElementById("no3d");
    const r = box && box.getBoundingClientRect();
    return {
      webgl: scriber.webgl, reason: scriber.no3d,
      message: box ? box.textContent.replace(/\s+/g, " ") : null,
      inView: !!box && !!box.closest("#view3d") && r.width > 200 && r.height > 100,
      canvases: document.querySelectorAll("#view3d canvas").length,
      hint: !document.getElementById("hint3d").hidden,
      verdict: document.getElementById("verdict").textContent,
      rows: document.querySelectorAll("#summary tr").length,
      scenarioRows: document.querySelectorAll("#scenario dt").length,
      joints: JSON.parse(document.getElementById("scriber-data").textContent).torques.joints.length,
      plots: document.querySelectorAll("#plots .plot canvas").length,
      clock: document.getElementById("clock").textContent,
    };
  });
  if (view.webgl !== false) fail(name, `the page says it has WebGL (${view.webgl})`);
  if (!view.message) fail(name, `no message in the 3D view's place (reason: ${view.reason})`);
  else {
    for (const words of ["needs WebGL", "Everything else in this report is live", "hardware acceleration", "Reason:"])
      if (!view.message.includes(words)) fail(name, `the 3D view's message lacks "${words}": ${view.message}`);
    if (!view.inView) fail(name, "the message is not in the 3D view's place, or is too small to read");
  }
  if (view.canvases) fail(name, `${view.canvases} canvas(es) left in the 3D view`);
  if (view.hint) fail(name, "the orbit and zoom hint shows without a 3D view");
  if (!/samples over/.test(view.verdict)) fail(name, `the banner reads "${view.verdict}"`);
  if (view.rows !== view.joints + 1) fail(name, `the summary table has ${view.rows} rows for ${view.joints} joints`);
  if (!view.scenarioRows) fail(name, "the scenario is not described");
  if (view.plots < view.joints) fail(name, `${view.plots} plot canvases for ${view.joints} joints`);
  for (let j = 0; j < view.joints; j++) {
    const p = await drawnStats(page, `#plots .plot:nth-child(${j + 1}) canvas`);
    if (p.inked < 1000 || p.colours < 20) fail(name, `joint ${j + 1}'s torque plot looks blank (${p.inked} pixels drawn, ${p.colours} colours)`);
  }
  const wall0 = await drawnStats(page, "#wallview");
  if (wall0.inked < 1000 || wall0.colours < 20) fail(name, `the drawing on the wall looks blank (${wall0.inked} pixels drawn, ${wall0.colours} colours)`);
  if (!view.clock.startsWith("t = 0.00 s")) fail(name, `the time readout starts at "${view.clock}"`);

  // The slider, dragged by the mouse, moves the time readout, the drawing and the plots' cursor.
  const cursorAt = () => page.evaluate(() => document.querySelector(".tcursor").style.left);
  const cursor0 = await cursorAt();
  const slider = page.locator("#slider");
  await slider.scrollIntoViewIfNeeded();
  const box = await slider.boundingBox();
  await page.mouse.click(box.x + box.width * 0.6, box.y + box.height / 2);
  await page.waitForTimeout(100);
  const slid = await page.evaluate(() => ({ time: scriber.time, clock: document.getElementById("clock").textContent }));
  const wall1 = await drawnStats(page, "#wallview");
  if (!(slid.time > 0) || slid.clock === view.clock) fail(name, `the slider did not move the time readout ("${slid.clock}")`);
  if (wall1.hash === wall0.hash) fail(name, "the slider did not move the drawing on the wall");
  if ((await cursorAt()) === cursor0) fail(name, "the slider did not move the plots' time cursor");

  // Play advances the time readout; the button pauses it again.
  await page.evaluate(() => { scriber.setTime(0); scriber.speed = scriber.duration / 2; });
  await page.locator("#play").click();
  await page.waitForFunction(() => window.scriber.time > window.scriber.duration * 0.2, null, { timeout: 10000 })
    .catch(() => fail(name, "Play did not advance the time"));
  await page.locator("#play").click();
  const played = await page.evaluate(() => ({ playing: scriber.playing, clock: document.getElementById("clock").textContent }));
  if (played.playing) fail(name, "the Play button did not pause");
  if (played.clock.startsWith("t = 0.00 s")) fail(name, `Play did not move the time readout ("${played.clock}")`);

  // Hovering a plot moves the time there.
  const before = await page.evaluate(() => scriber.time);
  const hovered = await hoverPlot(page, 0.25);
  if (Math.abs(hovered - before) < 1e-9) fail(name, `hovering a plot did not move the time (t = ${hovered})`);

  // Resizing the window redraws what there is, and nothing reaches for a renderer.
  await page.setViewportSize({ width: 1000, height: 900 });
  await page.waitForTimeout(200);
  await page.evaluate(() => scriber.setTime(scriber.duration * 0.5));
  await page.waitForTimeout(200);

  await saveShot(page, file, run.replace(/\W+/g, "-"));
  if (errors.length) fail(name, `errors: ${errors.join(" | ")}`);
  if (requests.length) fail(name, `network requests: ${requests.join(" ")}`);
  console.log(`checked ${name}: message in the 3D view (${view.reason}), ${view.plots} plots and the wall drawn, ` +
    `slider -> "${slid.clock}", Play -> "${played.clock}", hover -> t ${hovered.toFixed(2)} s`);
  await context.close();
}

for (const file of pages) {
  await checkWith3d(file);
  await checkWithout3d(file, withoutGl, "no WebGL");
  await checkWithout3d(file, withGl, "renderer fails", failingRenderer);
}
await withGl.close();
await withoutGl.close();
console.log(failures.length ? `${failures.length} check(s) failed` : "all browser checks passed");
process.exit(failures.length ? 1 : 0);
