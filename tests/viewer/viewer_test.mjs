// The replay page in headless Chromium (docs/viewer.md, "Tests"):
//   node viewer_test.mjs --run-dir DIR --out DIR [--chromium /usr/bin/chromium]
// RUN-DIR is an output directory of `mrnav-experiment run ... --mcap` whose run 0 has at least one
// collision. The test serves it with tools/viewer/serve.mjs, loads the page, checks that the
// page's event list is summary.json's collision_events of run 0, drives the slider to the first
// event (and the event list's jump), takes screenshots, and checks that the canvas is not blank
// and shows colliding (red) robots at the event but none at t = 0; then clicks a robot and checks
// its failure list against scene_0.json. Exit 0 on success, 1 with a message otherwise.
import { spawn } from "node:child_process";
import { mkdtempSync, mkdirSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { createRequire } from "node:module";
import { tmpdir } from "node:os";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { decodePng, pixelStats } from "./png.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const viewerRoot = process.env.MRNAV_VIEWER_DIR ?? join(here, "../../tools/viewer");
const require = createRequire(join(viewerRoot, "package.json"));
const { chromium } = require("playwright-core");

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => {
  if (a.startsWith("--")) acc.push([a.slice(2), all[i + 1]]);
  return acc;
}, []));
const runDir = args["run-dir"];
const outDir = args.out;
const executablePath = args.chromium ?? "/usr/bin/chromium";
if (!runDir || !outDir) {
  console.error("usage: viewer_test.mjs --run-dir DIR --out DIR [--chromium EXE]");
  process.exit(2);
}
mkdirSync(outDir, { recursive: true });

let server;
let context;
const userDataDir = mkdtempSync(join(tmpdir(), "mrnav-viewer-chromium-"));
function check(condition, message) {
  if (!condition) throw new Error(message);
}
async function cleanup() {
  if (context) await context.close().catch(() => {});
  if (server) server.kill("SIGTERM");
  rmSync(userDataDir, { recursive: true, force: true });
}

async function startServer() {
  server = spawn(process.execPath, [join(viewerRoot, "serve.mjs"), runDir, "0"], { stdio: ["ignore", "pipe", "inherit"] });
  return new Promise((resolve, reject) => {
    let text = "";
    const timer = setTimeout(() => reject(new Error("server did not start in 10 s")), 10000);
    server.stdout.on("data", (chunk) => {
      text += chunk;
      const m = text.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (m) { clearTimeout(timer); resolve(m[0]); }
    });
    server.on("exit", (code) => reject(new Error(`server exited with ${code}`)));
  });
}

const isRed = (r, g, b) => r > 140 && g < 80 && b < 80;

async function shot(page, name) {
  // Two animation frames so that the frame set last is rendered.
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const png = await page.locator("#view canvas").screenshot();
  writeFileSync(join(outDir, name), png);
  return pixelStats(decodePng(png), isRed);
}

async function main() {
  const summary = JSON.parse(readFileSync(join(runDir, "summary.json"), "utf8"));
  const scene = JSON.parse(readFileSync(join(runDir, "scene_0.json"), "utf8"));
  const expected = summary.collision_events.filter((e) => e.run === 0);
  check(expected.length > 0, "the run has no collision event: the test needs one");

  const url = await startServer();
  context = await chromium.launchPersistentContext(userDataDir, {
    executablePath,
    headless: true,
    viewport: { width: 1100, height: 700 },
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
      "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
  });
  const page = context.pages()[0] ?? await context.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  // Nothing outside the local server may be fetched.
  await page.route("**/*", (route) => (route.request().url().startsWith(url) ? route.continue() : route.abort()));
  await page.goto(`${url}?run=0`);
  await page.waitForFunction(() => document.body.dataset.ready !== undefined, null, { timeout: 60000 });
  const ready = await page.evaluate(() => document.body.dataset.ready);
  check(ready === "1", `page failed to load: ${await page.locator("#status").textContent()} ${errors.join("; ")}`);

  // 1. The event list is summary.json's collision_events of run 0, in order.
  const listed = await page.$$eval("#events li", (items) => items.map((li) => ({
    kind: li.dataset.kind, robots: li.dataset.robots.split(",").map(Number),
    start_s: Number(li.dataset.start), end_s: Number(li.dataset.end), text: li.textContent })));
  check(listed.length === expected.length, `page lists ${listed.length} events, summary.json has ${expected.length}`);
  expected.forEach((e, i) => {
    const l = listed[i];
    check(l.kind === e.kind && JSON.stringify(l.robots) === JSON.stringify(e.robots) &&
      l.start_s === e.start_s && l.end_s === e.end_s,
      `event ${i}: page ${JSON.stringify(l)}, summary.json ${JSON.stringify(e)}`);
  });
  const colliding = new Set(summary.per_robot.filter((o) => o.run === 0 && o.collided).map((o) => o.robot));
  const inEvents = new Set(expected.flatMap((e) => e.robots));
  check(JSON.stringify([...colliding].sort()) === JSON.stringify([...inEvents].sort()),
    `robots in events ${[...inEvents]} differ from colliding robots ${[...colliding]}`);

  // 2. t = 0: not blank, no colliding robot.
  const first = expected[0];
  const target = scene.frames.t.findIndex((t) => t >= first.start_s - 1e-9);
  check(target > 0, `no frame after the first event at ${first.start_s} s`);
  const slider = page.locator("#slider");
  await slider.fill("0");
  const atStart = await shot(page, "viewer_start.png");
  check(atStart.variance > 50 && atStart.colours > 30, `canvas at t = 0 looks blank: ${JSON.stringify(atStart)}`);
  check(atStart.red === 0, `red (colliding) pixels at t = 0: ${atStart.red}`);

  // 3. Drive the slider to the first event's frame.
  await slider.fill(String(target));
  check(await page.evaluate(() => Number(document.body.dataset.frame)) === target, "slider did not move the page to the event frame");
  const states = scene.frames.states[target];
  for (const r of first.robots) check(states[r] === 4, `robot ${r} is not drawn colliding at frame ${target}`);
  const atEvent = await shot(page, "viewer_event.png");
  check(atEvent.variance > 50 && atEvent.colours > 30, `canvas at the event looks blank: ${JSON.stringify(atEvent)}`);
  check(atEvent.red > 30, `no colliding robot visible at the event: ${JSON.stringify(atEvent)}`);
  const timeLabel = await page.locator("#time").textContent();
  check(timeLabel.includes(scene.frames.t[target].toFixed(2)), `time label ${timeLabel}`);

  // 4. The event list jumps too (last event), selecting the event's first robot.
  const last = expected.length - 1;
  await slider.fill("0");
  await page.locator(`#events li[data-index="${last}"]`).click();
  const lastFrame = scene.frames.t.findIndex((t) => t >= expected[last].start_s - 1e-9);
  check(await slider.inputValue() === String(lastFrame), `event click moved the slider to ${await slider.inputValue()}, expected ${lastFrame}`);
  check(await page.locator("#robot-panel").isVisible(), "event click did not open the robot panel");

  // 5. Click a robot on the canvas: its panel lists its planning failures from scene_0.json.
  const robot = [...new Set(scene.failures.map((f) => f.robot))][0] ?? 0;
  await slider.fill("0");
  const point = await page.evaluate((r) => {
    const v = window.mrnavViewer;
    const p = v.robots[r].position.clone().project(v.camera);
    const rect = v.renderer.domElement.getBoundingClientRect();
    return { x: rect.left + ((p.x + 1) / 2) * rect.width, y: rect.top + ((1 - p.y) / 2) * rect.height };
  }, robot);
  await page.mouse.click(point.x, point.y);
  const title = await page.locator("#robot-title").textContent();
  check(title.startsWith(`Robot ${robot}:`), `clicked robot ${robot}, panel shows "${title}"`);
  const failures = await page.locator("#failures li").count();
  const expectedFailures = scene.failures.filter((f) => f.robot === robot).length;
  check(failures === expectedFailures, `robot ${robot}: panel lists ${failures} failures, scene_0.json ${expectedFailures}`);
  check(errors.length === 0, `page errors: ${errors.join("; ")}`);
  console.log(JSON.stringify({ events: listed.length, event_frame: target, start: atStart, event: atEvent, robot, failures }));
}

main().then(cleanup, async (e) => {
  console.error(`viewer_test: ${e.message}`);
  await cleanup();
  process.exit(1);
});
