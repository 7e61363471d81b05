// Screenshot of the replay page in headless Chromium (docs/viewer.md):
//   node tools/viewer/screenshot.mjs OUTDIR -o FILE.(png|jpg) [--run K] [--frame N | --peak-density]
//                                    [--select ROBOT] [--chromium EXE] [--size WxH]
// --peak-density picks the frame where the robots are closest together (smallest mean distance
// between all pairs). Prints the frame and its time.
import { spawn } from "node:child_process";
import { mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { createRequire } from "node:module";

const here = dirname(fileURLToPath(import.meta.url));
const { chromium } = createRequire(join(here, "package.json"))("playwright-core");
const argv = process.argv.slice(2);
const opt = (name, fallback) => { const i = argv.indexOf(name); return i >= 0 ? argv[i + 1] : fallback; };
const outDir = argv[0];
const file = opt("-o");
if (!outDir || !file) {
  console.error("usage: screenshot.mjs OUTDIR -o FILE [--run K] [--frame N | --peak-density] [--select R]");
  process.exit(2);
}
const run = Number(opt("--run", "0"));
const scene = JSON.parse(readFileSync(join(outDir, `scene_${run}.json`), "utf8"));
let frame = Number(opt("--frame", "0"));
if (argv.includes("--peak-density")) {
  let best = Infinity;
  scene.frames.positions.forEach((p, k) => {
    const n = p.length / 3;
    let sum = 0;
    for (let i = 0; i < n; ++i) {
      for (let j = i + 1; j < n; ++j) {
        sum += Math.hypot(p[3 * i] - p[3 * j], p[3 * i + 1] - p[3 * j + 1], p[3 * i + 2] - p[3 * j + 2]);
      }
    }
    const mean = sum / ((n * (n - 1)) / 2);
    if (mean < best) { best = mean; frame = k; }
  });
}
const [width, height] = opt("--size", "1200x760").split("x").map(Number);
const server = spawn(process.execPath, [join(here, "serve.mjs"), outDir, "0"], { stdio: ["ignore", "pipe", "inherit"] });
const url = await new Promise((resolve, reject) => {
  let text = "";
  server.stdout.on("data", (c) => { text += c; const m = text.match(/http:\/\/127\.0\.0\.1:\d+\//); if (m) resolve(m[0]); });
  server.on("exit", (code) => reject(new Error(`server exited with ${code}`)));
});
const userDataDir = mkdtempSync(join(tmpdir(), "mrnav-viewer-shot-"));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: opt("--chromium", "/usr/bin/chromium"), headless: true, viewport: { width, height },
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
});
try {
  const page = context.pages()[0] ?? await context.newPage();
  await page.goto(`${url}?run=${run}`);
  await page.waitForFunction(() => document.body.dataset.ready !== undefined, null, { timeout: 120000 });
  if (await page.evaluate(() => document.body.dataset.ready) !== "1") throw new Error(await page.locator("#status").textContent());
  const select = opt("--select");
  await page.evaluate(([k, r]) => {
    const v = window.mrnavViewer;
    if (r !== undefined) v.select(Number(r));
    v.setFrame(k);
  }, [frame, select]);
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const jpeg = /\.jpe?g$/i.test(file);
  await page.screenshot({ path: file, type: jpeg ? "jpeg" : "png", ...(jpeg ? { quality: 80 } : {}) });
  console.log(`screenshot.mjs: frame ${frame} (t = ${scene.frames.t[frame]} s) -> ${file}`);
} finally {
  await context.close();
  server.kill("SIGTERM");
  rmSync(userDataDir, { recursive: true, force: true });
}
