// Times the gain map in the page: opens the app on a κ × Φ map of 32 × 32 cells of the
// paper's 10 trials (by its link) in headless Debian chromium and waits until every cell
// is filled. Prints the seconds it took. A measurement, not a test.
//
// Usage: node web/time_gain_map.mjs [COUNT]   (after web/build.sh; COUNT cells a side, 32)
import { createServer } from "node:http";
import { readFile, writeFile, mkdir } from "node:fs/promises";
import { existsSync } from "node:fs";
import { extname, join, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";
import { PNG } from "pngjs";

const here = dirname(fileURLToPath(import.meta.url));
const dist = join(here, "dist");
const snapshots = join(here, "snapshots");
const types = { ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm", ".png": "image/png" };

function fail(msg) {
  console.error("FAIL: " + msg);
  process.exitCode = 1;
  throw new Error(msg);
}

const server = createServer(async (req, res) => {
  const path = new URL(req.url, "http://x").pathname;
  const file = join(dist, path === "/" ? "index.html" : path);
  try {
    const body = await readFile(file);
    res.writeHead(200, { "content-type": types[extname(file)] || "application/octet-stream" });
    res.end(body);
  } catch {
    res.writeHead(404);
    res.end("not found");
  }
});
await new Promise((r) => server.listen(0, "127.0.0.1", r));
const port = server.address().port;
const base = `http://127.0.0.1:${port}/`;

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: [
    "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--no-first-run", "--disable-quic",
  ],
});

const problems = [];
const n = Number(process.argv[2] || 32);
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on("pageerror", (e) => problems.push("page error: " + e.message));
  const link = `#mode=sweep&p=kappa:1:100:log:${n},phi:0.5:50:log:${n},10,0.0001,final`;
  const t0 = Date.now();
  await page.goto(`${base}?backend=webgl&notour${link}`, { waitUntil: "load" });
  for (;;) {
    const t = await page.locator("#app-state").textContent();
    const s = t ? JSON.parse(t) : null;
    if (s && s.mode === "sweep" && (s.mode_done || s.mode_error)) {
      if (s.mode_error) throw new Error(s.mode_error);
      break;
    }
    if (problems.length) throw new Error(problems.join("\n"));
    if (Date.now() - t0 > 900000) throw new Error("the map did not fill in 15 minutes");
    await page.waitForTimeout(200);
  }
  console.log(`gain map ${n} × ${n} cells of 10 trials in the page: ${((Date.now() - t0) / 1000).toFixed(1)} s`);
} finally {
  await browser.close();
  server.close();
}
