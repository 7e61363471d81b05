// Static server of the replay page (docs/viewer.md): the page and its node_modules at /, the run
// directory at /run/. Listens on 127.0.0.1 only; port 0 picks a free one. Prints the page URL.
//   node serve.mjs OUTDIR [PORT]
import { createServer } from "node:http";
import { createReadStream, statSync } from "node:fs";
import { extname, join, resolve, sep } from "node:path";
import { fileURLToPath } from "node:url";

const pageRoot = resolve(fileURLToPath(new URL(".", import.meta.url)));
const [outDir, portArg] = process.argv.slice(2);
if (!outDir) {
  console.error("usage: serve.mjs OUTDIR [PORT]");
  process.exit(2);
}
const runRoot = resolve(outDir);
const types = {
  ".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8",
  ".mjs": "text/javascript; charset=utf-8", ".css": "text/css; charset=utf-8",
  ".json": "application/json", ".csv": "text/csv; charset=utf-8", ".png": "image/png",
  ".mcap": "application/octet-stream", ".yaml": "text/yaml; charset=utf-8",
};

function fileFor(urlPath) {
  const path = decodeURIComponent(urlPath.split("?")[0]);
  const [root, rest] = path.startsWith("/run/") ? [runRoot, path.slice(5)] : [pageRoot, path.slice(1) || "index.html"];
  const file = resolve(join(root, rest));
  return file === root || file.startsWith(root + sep) ? file : null;
}

const server = createServer((req, res) => {
  let file = null;
  try {
    file = fileFor(req.url ?? "/");
  } catch {
    file = null;
  }
  let stat = null;
  try {
    stat = file ? statSync(file) : null;
  } catch {
    stat = null;
  }
  if (req.method !== "GET" || !stat || !stat.isFile()) {
    res.writeHead(req.method !== "GET" ? 405 : 404, { "content-type": "text/plain" });
    res.end(req.method !== "GET" ? "method not allowed\n" : "not found\n");
    return;
  }
  res.writeHead(200, { "content-type": types[extname(file)] ?? "application/octet-stream",
    "content-length": stat.size, "cache-control": "no-store" });
  createReadStream(file).pipe(res);
});
server.listen(Number(portArg ?? 8765), "127.0.0.1", () => {
  const { port } = server.address();
  console.log(`mrnav-viewer: serving ${runRoot} at http://127.0.0.1:${port}/?run=0`);
});
for (const signal of ["SIGINT", "SIGTERM"]) process.on(signal, () => server.close(() => process.exit(0)));
