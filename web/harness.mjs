// What the browser test and the page measurements share: a static server of web/dist (or
// of the folder of web/ that $DIST names) on a free loopback port, and headless Debian
// chromium (WebGL2 on SwiftShader) launched the way this machine needs (no sandbox as
// root, no background networking).
import { createServer } from "node:http";
import { readFile, writeFile, mkdir } from "node:fs/promises";
import { existsSync } from "node:fs";
import { PNG } from "pngjs";
import { extname, join, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

export const here = dirname(fileURLToPath(import.meta.url));
const dist = join(here, process.env.DIST || "dist");
const types = { ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm", ".png": "image/png" };

/// Serves web/dist; returns the server and its base URL.
export async function serve() {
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
  return { server, base: `http://127.0.0.1:${server.address().port}/` };
}

/// Headless chromium, with `extra` command-line switches.
export function launch(extra = []) {
  return chromium.launch({
    executablePath: "/usr/bin/chromium",
    headless: true,
    args: [
      "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
      "--no-first-run", "--disable-quic", ...extra,
    ],
  });
}

/// Headless chromium as a phone's or a tablet's: 2 device pixels per CSS pixel. A context's
/// emulated `deviceScaleFactor` alone is not enough: the canvas's device-pixel size (which
/// eframe sizes its drawing by) stays the CSS one, and the app would be laid out for half
/// the screen's width; the switch makes the scale the browser's own.
export function launchHiDpi() {
  return launch(["--force-device-scale-factor=2"]);
}

/// A phone's (390 × 844) and a portrait tablet's (820 × 1180) screen, both touch, and a
/// landscape phone's, for `browser.newContext` of a [`launchHiDpi`] browser.
export const devices = {
  phone: { viewport: { width: 390, height: 844 }, deviceScaleFactor: 2, hasTouch: true, isMobile: true },
  tablet: { viewport: { width: 820, height: 1180 }, deviceScaleFactor: 2, hasTouch: true, isMobile: true },
  landscape: { viewport: { width: 844, height: 390 }, deviceScaleFactor: 2, hasTouch: true, isMobile: true },
};

/// Compares the screenshot `shot` (a PNG object) with the reference `name`.png in `dir`
/// (UPDATE_SNAPSHOTS=1 writes it instead): a pixel differs when a channel differs by more
/// than 16, at most 1 % may. Calls `fail` with what differs (and writes name.actual.png
/// and name.diff.png beside it); answers what it did, for the test's report.
export async function matchesReference(shot, dir, name, fail) {
  await mkdir(dir, { recursive: true });
  const refPath = join(dir, name + ".png");
  if (process.env.UPDATE_SNAPSHOTS === "1") {
    await writeFile(refPath, PNG.sync.write(shot));
    return "updated " + refPath;
  }
  if (!existsSync(refPath)) fail(`missing reference ${refPath} (run with UPDATE_SNAPSHOTS=1 and look at it)`);
  const ref = PNG.sync.read(await readFile(refPath));
  if (ref.width !== shot.width || ref.height !== shot.height) {
    await writeFile(join(dir, name + ".actual.png"), PNG.sync.write(shot));
    fail(`${name}: screenshot is ${shot.width}×${shot.height}, reference ${ref.width}×${ref.height}`);
  }
  let differing = 0;
  const diff = new PNG({ width: ref.width, height: ref.height });
  for (let i = 0; i < ref.data.length; i += 4) {
    let d = 0;
    for (let c = 0; c < 3; c++) d = Math.max(d, Math.abs(ref.data[i + c] - shot.data[i + c]));
    const bad = d > 16;
    if (bad) differing++;
    diff.data[i] = bad ? 255 : ref.data[i] / 3 + 170;
    diff.data[i + 1] = bad ? 0 : ref.data[i + 1] / 3 + 170;
    diff.data[i + 2] = bad ? 0 : ref.data[i + 2] / 3 + 170;
    diff.data[i + 3] = 255;
  }
  const frac = differing / (ref.width * ref.height);
  if (frac > 0.01) {
    await writeFile(join(dir, name + ".actual.png"), PNG.sync.write(shot));
    await writeFile(join(dir, name + ".diff.png"), PNG.sync.write(diff));
    fail(`${name} differs from ${refPath} in ${(frac * 100).toFixed(2)} % of pixels; ` +
         `wrote ${name}.actual.png and ${name}.diff.png in ${dir}`);
  }
  return frac;
}

/// The app's state probe of `page` (#app-state, written every frame): `probe()` reads it,
/// `waitFor(what, pred, timeoutMs)` polls it until `pred` holds, calling `fail` on a
/// console or page error collected in `problems` or at the time-out (after
/// `onTimeout()`, e.g. a screenshot, which answers a note for the message).
export function stateProbe(page, problems, fail, onTimeout = async () => "") {
  const probe = async () => {
    const t = await page.locator("#app-state").textContent();
    return t ? JSON.parse(t) : null;
  };
  const waitFor = async (what, pred, timeoutMs) => {
    const t0 = Date.now();
    for (;;) {
      const s = await probe();
      if (s && pred(s)) return s;
      if (problems.length) fail(problems.join("\n"));
      if (Date.now() - t0 > timeoutMs) {
        const note = await onTimeout();
        fail(`timed out waiting for ${what}${note}; last state ${JSON.stringify(s)}`);
      }
      await page.waitForTimeout(50);
    }
  };
  return { probe, waitFor };
}
