// What the browser test and the page measurements share: a static server of web/dist (or
// of the folder of web/ that $DIST names) on a free loopback port, and headless Debian
// chromium (WebGL2 on SwiftShader) launched the way this machine needs (no sandbox as
// root, no background networking).
import { createServer } from "node:http";
import { readFile } from "node:fs/promises";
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
